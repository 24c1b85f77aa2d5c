#include "rig_cli.h"

#include <stdio.h>
#include <string.h>

int rig_cli_fail(const char *path, const hands_error *err)
{
    const char *m = err->message[0] ? err->message : hands_status_name(err->code);
    size_t n = strlen(path);
    if (!strncmp(m, path, n) && m[n] == ':')
        fprintf(stderr, "hands: %s\n", m);
    else
        fprintf(stderr, "hands: %s: %s\n", path, m);
    return CLI_EXIT_FAIL;
}

static const char *side_name(int s) { return s == HANDS_LEFT ? "left" : "right"; }

int rig_cli_load(const char *path, const hand_cli *h, const hands_hand_model *model, hands_side *side,
                 hands_rig_joints *palm)
{
    hands_rig_joints world;
    hands_error err;
    hands_error_clear(&err);
    if (hands_rig_load(path, &world, &err) != HANDS_OK)
        return rig_cli_fail(path, &err);
    int asked = model ? (int)hands_hand_model_spec(model)->side : h->side_given ? (int)h->params.side : -1;
    if (asked >= 0 && world.side_hint != HANDS_RIG_SIDE_UNKNOWN && world.side_hint != asked) {
        if (model)
            fprintf(stderr, "hands: %s: the rig's names say it is a %s hand, but the model is a %s hand\n", path,
                    side_name(world.side_hint), side_name(asked));
        else
            fprintf(stderr, "hands: %s: the rig's names say it is a %s hand, not a %s one (use --side %s)\n", path,
                    side_name(world.side_hint), side_name(asked), side_name(world.side_hint));
        return CLI_EXIT_FAIL;
    }
    *side = asked >= 0 ? (hands_side)asked : world.side_hint == HANDS_LEFT ? HANDS_LEFT : HANDS_RIGHT;
    if (hands_rig_palm_frame(&world, *side, palm, NULL, &err) != HANDS_OK)
        return rig_cli_fail(path, &err);
    return 0;
}

hands_hand_model *rig_cli_model(const char *path, const hand_cli *h, int *rc)
{
    hands_side side;
    hands_rig_joints palm;
    if ((*rc = rig_cli_load(path, h, NULL, &side, &palm)) != 0)
        return NULL;
    hands_hand_spec spec;
    hands_hand_model *m = NULL;
    hands_error err;
    if (hands_hand_spec_from_rig(&palm, side, &spec, &err) != HANDS_OK ||
        hands_hand_model_create_from_spec(&spec, &m, &err) != HANDS_OK) {
        *rc = rig_cli_fail(path, &err);
        return NULL;
    }
    return m;
}
