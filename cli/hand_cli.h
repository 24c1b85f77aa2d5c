/* Options shared by the hand subcommands (model, fk, ik): the hand's size and side or a model
 * file, and --json. */
#ifndef HANDS_CLI_HAND_CLI_H
#define HANDS_CLI_HAND_CLI_H

#include "cli.h"

typedef struct hand_cli {
    hands_hand_params params;
    const char *model_path; /* --model FILE: load instead of sizing */
    int json;
    int side_given;         /* --side was given */
    int size_given;         /* --hand-length or --hand-breadth was given */
} hand_cli;

void hand_cli_init(hand_cli *h);

/* If argv[*i] is a shared option, consumes it (and its value) and returns 1; returns -1 after
 * printing a usage error (exit code 2); 0 if argv[*i] is not one of ours. */
int hand_cli_option(hand_cli *h, int argc, char **argv, int *i, const char *usage);

/* The model the options describe; NULL after printing the error, with *rc = 2 for sizes out of
 * range (bad usage) or 1 for a bad model file. */
hands_hand_model *hand_cli_model(const hand_cli *h, const char *usage, int *rc);

/* Reads the numbers after argv[*i] up to the next "--option" into out[max]; returns how many,
 * or -1 after a usage error naming the bad word. */
int hand_cli_numbers(int argc, char **argv, int *i, int max, double *out, const char *usage);

#endif
