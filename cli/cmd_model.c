/* hands model: the hand model's DH table, joint limits, lengths, capsule radii and reach. */
#include <stdio.h>
#include <string.h>

#include "hand_cli.h"
#include "rig_cli.h"

static const char *const NOTES =
    "The default anatomical hand turns the finger pads toward the thumb and arches the knuckles.\n"
    "--from-rig reads a glTF .glb/.gltf with WebXR hand joint names, or a joint list.";

static cJSON *digit_json(const hands_hand_model *m, hands_finger f)
{
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "dof", d->dof);
    cJSON *base = cJSON_AddObjectToObject(o, "base");
    double r[4] = {d->base.rot.w, d->base.rot.x, d->base.rot.y, d->base.rot.z};
    cJSON_AddItemToObject(base, "position", cli_json_vec3(d->base.pos));
    cJSON_AddItemToObject(base, "rotation", cli_json_doubles(r, 4));
    cJSON_AddItemToObject(o, "metacarpal", cli_json_vec3(d->metacarpal));
    cJSON *links = cJSON_AddArrayToObject(o, "dh");
    double lengths[HANDS_MAX_DOF];
    int nl = 0;
    for (int j = 0; j < d->dof; j++) {
        cJSON *l = cJSON_CreateObject();
        cJSON_AddNumberToObject(l, "a", d->link[j].a);
        cJSON_AddNumberToObject(l, "alpha", d->link[j].alpha);
        cJSON_AddNumberToObject(l, "d", d->link[j].d);
        cJSON_AddNumberToObject(l, "theta", d->link[j].theta);
        cJSON_AddNumberToObject(l, "lower", d->lower[j]);
        cJSON_AddNumberToObject(l, "upper", d->upper[j]);
        cJSON_AddNumberToObject(l, "radius", d->radius[j]);
        cJSON_AddItemToArray(links, l);
        if (d->link[j].a > 0)
            lengths[nl++] = d->link[j].a;
    }
    cJSON_AddItemToObject(o, "lengths", cli_json_doubles(lengths, nl));
    cJSON_AddNumberToObject(o, "reach", hands_digit_reach(m, f));
    if (f != HANDS_THUMB) {
        cJSON_AddNumberToObject(o, "max_spread", hands_hand_max_spread(m, f));
        const hands_coupling *c = &d->coupling;
        cJSON *cj = cJSON_AddObjectToObject(o, "coupling");
        cJSON_AddStringToObject(cj, "kind", c->kind == HANDS_COUPLING_LINEAR ? "linear"
                                            : c->kind == HANDS_COUPLING_TABLE ? "table" : "callback");
        if (c->kind == HANDS_COUPLING_LINEAR)
            cJSON_AddNumberToObject(cj, "ratio", c->ratio);
    }
    return o;
}

static void print_text(const hands_hand_model *m)
{
    const hands_hand_spec *s = hands_hand_model_spec(m);
    printf("%s hand: length %.4f m, breadth %.4f m, palm thickness %.4f m\n",
           s->side == HANDS_LEFT ? "left" : "right", s->hand_length, s->hand_breadth, s->palm_thickness);
    printf("(DH of the right hand in its palm frame; a left hand mirrors y)\n");
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &s->digit[f];
        printf("\n%s: frame 0 at (%.4f, %.4f, %.4f) m, reach %.4f m", hands_finger_name((hands_finger)f),
               d->base.pos.x, d->base.pos.y, d->base.pos.z, hands_digit_reach(m, (hands_finger)f));
        if (f != HANDS_THUMB)
            printf(", max spread with the thumb %.4f m", hands_hand_max_spread(m, (hands_finger)f));
        printf("\n  joint   a (m)     alpha    d (m)    theta   lower   upper   radius (m)\n");
        for (int j = 0; j < d->dof; j++)
            printf("  q%d    %.4f  %7.4f  %7.4f  %7.4f  %6.3f  %6.3f  %.4f%s\n", j + 1, d->link[j].a,
                   d->link[j].alpha, d->link[j].d, d->link[j].theta, d->lower[j], d->upper[j], d->radius[j],
                   f != HANDS_THUMB && j == 3 ? "  (coupled)" : "");
    }
}

int cli_cmd_model(int argc, char **argv)
{
    hand_cli h;
    hand_cli_init(&h);
    const char *save = NULL, *rig = NULL;
    cli_group hand = hand_cli_options(&h);
    const cli_option options[] = {
        {.kind = CLI_GROUP, .group = hand.options},
        {"--from-rig FILE", CLI_STRING, CLI_DEST(rig),
         "the hand of a rig's bind pose: its knuckles and bone lengths, the default axes and limits"},
        {"--save FILE", CLI_STRING, CLI_DEST(save), "write the model to FILE (hands.hand-model)"},
        CLI_JSON_OPTION(h.json),
        {NULL}};
    const cli_command cmd = {"model", .about = cli_about("model"), .notes = NOTES, .options = options};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    if (rig && (h.model_path || h.size_given))
        return cli_usage(&cmd, "--from-rig takes its sizes from the rig: no --model, --hand-length or --hand-breadth");
    int mrc = 0;
    hands_hand_model *m = rig ? rig_cli_model(rig, &h, &mrc) : hand_cli_model(&h, &cmd, &mrc);
    if (!m)
        return mrc;
    hands_error err;
    rc = CLI_EXIT_OK;
    if (save && hands_hand_model_save(m, save, &err) != HANDS_OK)
        rc = cli_fail(&err);
    if (rc == CLI_EXIT_OK && h.json) {
        const hands_hand_spec *s = hands_hand_model_spec(m);
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "side", s->side == HANDS_LEFT ? "left" : "right");
        cJSON_AddNumberToObject(o, "hand_length", s->hand_length);
        cJSON_AddNumberToObject(o, "hand_breadth", s->hand_breadth);
        cJSON_AddNumberToObject(o, "palm_thickness", s->palm_thickness);
        cJSON *fingers = cJSON_AddObjectToObject(o, "fingers");
        for (int f = 0; f < HANDS_FINGER_COUNT; f++)
            cJSON_AddItemToObject(fingers, hands_finger_name((hands_finger)f), digit_json(m, (hands_finger)f));
        cli_print_json(o);
    } else if (rc == CLI_EXIT_OK) {
        print_text(m);
    }
    hands_hand_model_destroy(m);
    return rc;
}
