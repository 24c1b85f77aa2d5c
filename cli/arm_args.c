#include "arm_args.h"

#include <stdio.h>
#include <string.h>

void cli_arm_args_init(cli_arm_args *a)
{
    memset(a, 0, sizeof *a);
    a->side = -1;
}

int cli_arm_args_take(cli_arm_args *a, int argc, char **argv, int *i, const char *usage)
{
    const char *opt = argv[*i];
    if (!strcmp(opt, "--model")) {
        if (!(a->model_file = cli_take_string(argc, argv, i)))
            return cli_usage_text(usage, "--model needs a file"), -1;
    } else if (!strcmp(opt, "--stature")) {
        if (cli_take_doubles(argc, argv, i, 1, &a->stature) != 0 || a->stature <= 0)
            return cli_usage_text(usage, "--stature needs a positive height in metres"), -1;
    } else if (!strcmp(opt, "--shoulder")) {
        if (cli_take_doubles(argc, argv, i, 3, a->shoulder) != 0)
            return cli_usage_text(usage, "--shoulder needs three numbers X Y Z (m)"), -1;
        a->has_shoulder = 1;
    } else if (!strcmp(opt, "--side")) {
        const char *s = cli_take_string(argc, argv, i);
        if (s && !strcmp(s, "right"))
            a->side = HANDS_ARM_RIGHT;
        else if (s && !strcmp(s, "left"))
            a->side = HANDS_ARM_LEFT;
        else
            return cli_usage_text(usage, "--side needs left or right"), -1;
    } else {
        return 0;
    }
    return 1;
}

int cli_arm_model(const cli_arm_args *a, const char *usage, hands_arm_model **m)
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
        return a->model_file ? cli_fail(&err) : cli_usage_text(usage, "%s", err.message);
    return CLI_EXIT_OK;
}
