/* hands ik: place a fingertip (or the thumb tip) on a target in the palm frame. */
#include <stdio.h>
#include <string.h>

#include "hand_cli.h"

typedef struct ik_args {
    hands_finger finger;
    double target[3], dir[3], start[HANDS_THUMB_DOF];
    bool has_dir, has_start;
} ik_args;

static void print(const hand_cli *h, const char *finger, const double *q, int n, const hands_ik_result *r)
{
    if (h->json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "finger", finger);
        cJSON_AddStringToObject(o, "status", hands_ik_status_name(r->status));
        cJSON_AddItemToObject(o, "angles", cli_json_doubles(q, n));
        cJSON_AddItemToObject(o, "tip", cli_json_vec3(r->tip));
        cJSON_AddNumberToObject(o, "error", r->error);
        cJSON_AddNumberToObject(o, "iterations", r->iterations);
        if (r->direction_error > 0)
            cJSON_AddNumberToObject(o, "direction_error", r->direction_error);
        cli_print_json(o);
        return;
    }
    printf("finger %s: %s, error %.3g m\nangles (rad):", finger, hands_ik_status_name(r->status), r->error);
    for (int j = 0; j < n; j++)
        printf(" %.6f", q[j]);
    printf("\ntip (m, palm frame): %.6f %.6f %.6f\n", r->tip.x, r->tip.y, r->tip.z);
}

int cli_cmd_ik(int argc, char **argv)
{
    hand_cli h;
    hand_cli_init(&h);
    ik_args a;
    memset(&a, 0, sizeof a);
    cli_group hand = hand_cli_options(&h);
    const cli_option options[] = {
        {"--finger", CLI_ENUM, CLI_DEST(a.finger), "the digit", .names = cli_finger_names, .required = true},
        {"--target X Y Z", CLI_DOUBLES, CLI_DEST(a.target), "where the tip goes (m, palm frame)", .required = true},
        {"--direction X Y Z", CLI_DOUBLES, CLI_DEST(a.dir), "thumb only: where the pad faces", .seen = &a.has_dir},
        {"--start Q1 .. Q5", CLI_DOUBLES, CLI_DEST(a.start), "thumb only: the solver's start (rad)",
         .seen = &a.has_start},
        {.kind = CLI_GROUP, .group = hand.options},
        CLI_JSON_OPTION(h.json),
        {NULL}};
    const cli_command cmd = {"ik", .about = cli_about("ik"), .options = options};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    hands_finger f = a.finger;
    hands_error err;
    if (f != HANDS_THUMB && (a.has_dir || a.has_start))
        return cli_usage(&cmd, "--direction and --start are for the thumb only");
    int mrc = 0;
    hands_hand_model *m = hand_cli_model(&h, &cmd, &mrc);
    if (!m)
        return mrc;
    hands_vec3 t = {a.target[0], a.target[1], a.target[2]};
    double q[HANDS_MAX_DOF];
    hands_ik_result r;
    hands_status st;
    if (f == HANDS_THUMB) {
        hands_thumb_ik_options o = hands_thumb_ik_options_defaults();
        o.use_direction = a.has_dir;
        o.direction = (hands_vec3){a.dir[0], a.dir[1], a.dir[2]};
        st = hands_thumb_ik(m, t, a.has_start ? a.start : NULL, &o, q, &r, &err);
    } else {
        st = hands_finger_ik(m, f, t, q, &r, &err);
    }
    rc = st == HANDS_OK ? CLI_EXIT_OK : cli_fail(&err);
    if (st == HANDS_OK)
        print(&h, hands_finger_name(f), q, hands_finger_dof(f), &r);
    hands_hand_model_destroy(m);
    return rc;
}
