#include "hand_cli.h"

#include <stdio.h>
#include <string.h>

void hand_cli_init(hand_cli *h)
{
    h->params = hands_hand_params_defaults();
    h->model_path = NULL;
    h->json = 0;
    h->side_given = 0;
    h->size_given = 0;
}

int hand_cli_option(hand_cli *h, int argc, char **argv, int *i, const char *usage)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--json")) {
        h->json = 1;
        return 1;
    }
    if (!strcmp(a, "--hand-length") || !strcmp(a, "--hand-breadth")) {
        double v;
        if (cli_take_doubles(argc, argv, i, 1, &v) != 0)
            return cli_usage_text(usage, "%s needs a length in metres", a), -1;
        if (a[7] == 'l')
            h->params.hand_length = v;
        else
            h->params.hand_breadth = v;
        h->size_given = 1;
        return 1;
    }
    if (!strcmp(a, "--side")) {
        const char *s = cli_take_string(argc, argv, i);
        if (s && !strcmp(s, "left"))
            h->params.side = HANDS_LEFT;
        else if (s && !strcmp(s, "right"))
            h->params.side = HANDS_RIGHT;
        else
            return cli_usage_text(usage, "--side takes left or right, not '%s'", s ? s : ""), -1;
        h->side_given = 1;
        return 1;
    }
    if (!strcmp(a, "--preset")) {
        const char *s = cli_take_string(argc, argv, i);
        if (hands_hand_preset_from_name(s, &h->params.preset, NULL) != HANDS_OK)
            return cli_usage_text(usage, "--preset takes anatomical or paper, not '%s'", s ? s : ""), -1;
        return 1;
    }
    if (!strcmp(a, "--model")) {
        h->model_path = cli_take_string(argc, argv, i);
        if (!h->model_path)
            return cli_usage_text(usage, "--model needs a file"), -1;
        return 1;
    }
    return 0;
}

hands_hand_model *hand_cli_model(const hand_cli *h, const char *usage, int *rc)
{
    hands_hand_model *m = NULL;
    hands_error err;
    hands_error_clear(&err);
    hands_status st = h->model_path ? hands_hand_model_load(h->model_path, &m, &err)
                                    : hands_hand_model_create(&h->params, &m, &err);
    if (st != HANDS_OK) {
        *rc = !h->model_path && st == HANDS_ERR_INVALID_ARGUMENT ? cli_usage_text(usage, "%s", err.message)
                                                                 : cli_fail(&err);
        return NULL;
    }
    return m;
}

int hand_cli_numbers(int argc, char **argv, int *i, int max, double *out, const char *usage)
{
    int n = 0;
    const char *opt = argv[*i];
    while (*i + 1 < argc && strncmp(argv[*i + 1], "--", 2) != 0) {
        double v;
        if (cli_parse_double(argv[*i + 1], &v) != 0)
            return cli_usage_text(usage, "%s: '%s' is not a number", opt, argv[*i + 1]), -1;
        if (n == max)
            return cli_usage_text(usage, "%s: more than %d values", opt, max), -1;
        out[n++] = v;
        (*i)++;
    }
    return n;
}
