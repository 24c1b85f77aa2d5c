/* hands ik: place a fingertip (or the thumb tip) on a target in the palm frame. */
#include <stdio.h>
#include <string.h>

#include "hand_cli.h"

static const char *const USAGE =
    "hands ik --finger thumb|index|middle|ring|little --target x y z [--direction x y z]"
    " [--start q1 .. q5] [--hand-length L] [--hand-breadth B] [--side left|right] [--model FILE]"
    " [--json]\n  target in metres, palm frame; --direction and --start: thumb only";

typedef struct ik_args {
    const char *finger;
    double target[3], dir[3], start[HANDS_THUMB_DOF];
    int has_target, has_dir, has_start;
} ik_args;

static int parse(int argc, char **argv, hand_cli *h, ik_args *a)
{
    for (int i = 1; i < argc; i++) {
        int r = hand_cli_option(h, argc, argv, &i, USAGE);
        if (r < 0)
            return CLI_EXIT_USAGE;
        if (r > 0)
            continue;
        const char *o = argv[i];
        if (!strcmp(o, "--finger")) {
            if (!(a->finger = cli_take_string(argc, argv, &i)))
                return cli_usage_text(USAGE, "--finger needs a name");
        } else if (!strcmp(o, "--target") || !strcmp(o, "--direction")) {
            double *v = o[2] == 't' ? a->target : a->dir;
            double tmp[4];
            int n = hand_cli_numbers(argc, argv, &i, 4, tmp, USAGE);
            if (n < 0)
                return CLI_EXIT_USAGE;
            if (n != 3)
                return cli_usage_text(USAGE, "%s takes 3 numbers, got %d", o, n);
            memcpy(v, tmp, 3 * sizeof *v);
            *(o[2] == 't' ? &a->has_target : &a->has_dir) = 1;
        } else if (!strcmp(o, "--start")) {
            double tmp[HANDS_THUMB_DOF + 1];
            int n = hand_cli_numbers(argc, argv, &i, HANDS_THUMB_DOF + 1, tmp, USAGE);
            if (n < 0)
                return CLI_EXIT_USAGE;
            if (n != HANDS_THUMB_DOF)
                return cli_usage_text(USAGE, "--start takes %d angles, got %d", HANDS_THUMB_DOF, n);
            memcpy(a->start, tmp, sizeof a->start);
            a->has_start = 1;
        } else if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            printf("usage: %s\n", USAGE);
            return -1;
        } else {
            return cli_usage_text(USAGE, "unknown argument '%s'", o);
        }
    }
    return 0;
}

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
    int rc = parse(argc, argv, &h, &a);
    if (rc != 0)
        return rc < 0 ? CLI_EXIT_OK : rc;
    hands_finger f;
    hands_error err;
    if (!a.finger)
        return cli_usage_text(USAGE, "--finger is required");
    if (hands_finger_from_name(a.finger, &f, &err) != HANDS_OK)
        return cli_usage_text(USAGE, "%s", err.message);
    if (!a.has_target)
        return cli_usage_text(USAGE, "--target x y z is required");
    if (f != HANDS_THUMB && (a.has_dir || a.has_start))
        return cli_usage_text(USAGE, "--direction and --start are for the thumb only");
    int mrc = 0;
    hands_hand_model *m = hand_cli_model(&h, USAGE, &mrc);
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
    if (st != HANDS_OK)
        rc = cli_fail(&err);
    else
        print(&h, a.finger, q, hands_finger_dof(f), &r);
    hands_hand_model_destroy(m);
    return rc;
}
