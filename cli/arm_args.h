/* Shared options of the arm subcommands (arm-ik, arm-fk): the arm model from flags. */
#ifndef HANDS_CLI_ARM_ARGS_H
#define HANDS_CLI_ARM_ARGS_H

#include "cli.h"

typedef struct cli_arm_args {
    const char *model_file; /* --model: hands.arm-model JSON, NULL for the defaults */
    double stature;         /* --stature (m), 0 if not given */
    bool has_shoulder;      /* --shoulder given */
    double shoulder[3];     /* its position (m, world) */
    int side;               /* --side: -1 not given, else hands_arm_side */
} cli_arm_args;

void cli_arm_args_init(cli_arm_args *a);

/* --model, --stature, --shoulder, --side into a. */
cli_group cli_arm_options(cli_arm_args *a);

/* Builds the model: the file or the defaults, then the flags on top (a left arm without
 * --shoulder gets the mirrored default shoulder). Returns CLI_EXIT_OK and *m, or the exit code
 * after printing the error (a bad file: 1; a bad flag value: usage, 2). */
int cli_arm_model(const cli_arm_args *a, const cli_command *cmd, hands_arm_model **m);

#endif
