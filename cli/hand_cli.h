/* Options shared by the hand subcommands (model, fk, ik, posture): the hand's size, side and
 * preset, or a model file. */
#ifndef HANDS_CLI_HAND_CLI_H
#define HANDS_CLI_HAND_CLI_H

#include "cli.h"

typedef struct hand_cli {
    hands_hand_params params;
    const char *model_path; /* --model FILE: load instead of sizing */
    bool json;              /* --json (each command's table has it) */
    bool side_given;        /* --side was given */
    bool size_given;        /* --hand-length or --hand-breadth was given */
} hand_cli;

void hand_cli_init(hand_cli *h);

/* --hand-length, --hand-breadth, --side, --preset, --model into h. */
cli_group hand_cli_options(hand_cli *h);

/* The model the options describe; NULL after printing the error, with *rc = 2 for sizes out of
 * range (bad usage, with cmd's usage line) or 1 for a bad model file. */
hands_hand_model *hand_cli_model(const hand_cli *h, const cli_command *cmd, int *rc);

#endif
