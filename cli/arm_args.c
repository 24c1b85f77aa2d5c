#include "arm_args.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void cli_arm_args_init(cli_arm_args *a)
{
    memset(a, 0, sizeof *a);
    a->side = -1;
}

cli_group cli_arm_options(cli_arm_args *a)
{
    const cli_option t[] = {
        {"--model FILE", CLI_STRING, CLI_DEST(a->model_file), "an arm model file (hands.arm-model)"},
        {"--stature H", CLI_DOUBLE, CLI_DEST(a->stature),
         "the body's height (m; default 1.75): the arm's lengths follow it", CLI_POSITIVE},
        {"--shoulder X Y Z", CLI_DOUBLES, CLI_DEST(a->shoulder), "the shoulder (m, world)", .seen = &a->has_shoulder},
        {"--side", CLI_ENUM, CLI_DEST(a->side), "which arm (default right; a left one gets the mirrored shoulder)",
         .names = cli_side_names, .values = cli_side_values},
    };
    return cli_group_of(t, sizeof t / sizeof t[0]);
}

int cli_arm_model(const cli_arm_args *a, const cli_command *cmd, hands_arm_model **m)
{
    hands_arm_params p = hands_arm_params_defaults();
    hands_error err;
    if (a->model_file && hands_arm_params_load(a->model_file, &p, &err) != HANDS_OK)
        return cli_fail(&err);
    if (a->side >= 0 && (int)p.side != a->side) {
        p.side = (hands_arm_side)a->side;
        p.shoulder = hands_arm_default_shoulder(p.side); /* the mirrored default */
    }
    if (a->stature > 0)
        p.stature = a->stature;
    if (a->has_shoulder)
        p.shoulder.pos = (hands_vec3){a->shoulder[0], a->shoulder[1], a->shoulder[2]};
    if (hands_arm_model_create(&p, m, &err) != HANDS_OK)
        return a->model_file ? cli_fail(&err) : cli_usage(cmd, "%s", err.message);
    return CLI_EXIT_OK;
}
