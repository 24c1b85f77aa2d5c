#include "hand_cli.h"

#include <stdio.h>
#include <string.h>

void hand_cli_init(hand_cli *h)
{
    memset(h, 0, sizeof *h);
    h->params = hands_hand_params_defaults();
}

static const char *const preset_names[] = {"anatomical", "paper", NULL}; /* hands_hand_preset's order */

cli_group hand_cli_options(hand_cli *h)
{
    /* no range on the sizes: the model's own check names the parameter and its range */
    const cli_option t[] = {
        {"--hand-length L", CLI_DOUBLE, CLI_DEST(h->params.hand_length),
         "the hand's length (m, 0.12 .. 0.25; default 0.19)", .seen = &h->size_given},
        {"--hand-breadth B", CLI_DOUBLE, CLI_DEST(h->params.hand_breadth), "the hand's breadth (m; default 0.085)",
         .seen = &h->size_given},
        {"--side", CLI_ENUM, CLI_DEST(h->params.side), "which hand (default right)", .names = cli_side_names,
         .values = cli_side_values, .seen = &h->side_given},
        {"--preset", CLI_ENUM, CLI_DEST(h->params.preset),
         "paper: the paper's hand, pads square to the flexion plane and a flat palm", .names = preset_names},
        {"--model FILE", CLI_STRING, CLI_DEST(h->model_path), "a hand model file (hands model --save)"},
    };
    return cli_group_of(t, sizeof t / sizeof t[0]);
}

hands_hand_model *hand_cli_model(const hand_cli *h, const cli_command *cmd, int *rc)
{
    hands_hand_model *m = NULL;
    hands_error err;
    hands_error_clear(&err);
    hands_status st = h->model_path ? hands_hand_model_load(h->model_path, &m, &err)
                                    : hands_hand_model_create(&h->params, &m, &err);
    if (st != HANDS_OK) {
        *rc = !h->model_path && st == HANDS_ERR_INVALID_ARGUMENT ? cli_usage(cmd, "%s", err.message)
                                                                 : cli_fail(&err);
        return NULL;
    }
    return m;
}
