/* hands fk: forward kinematics of one finger or the thumb. */
#include <stdio.h>
#include <string.h>

#include "hand_cli.h"

static const char *const USAGE =
    "hands fk --finger thumb|index|middle|ring|little --angles q1 q2 q3 [q4 q5] [--hand-length L]"
    " [--hand-breadth B] [--side left|right] [--model FILE] [--json]\n"
    "  a finger takes q1 q2 q3 (radians; q4 follows the coupling), the thumb q1 .. q5";

static void print_text(const char *finger, const double *q, int n, const hands_digit_pose *p)
{
    printf("finger %s\nangles (rad):", finger);
    for (int j = 0; j < n; j++)
        printf(" %.6f", q[j]);
    printf("\ntip (m, palm frame): %.6f %.6f %.6f\n", p->tip.x, p->tip.y, p->tip.z);
    printf("pad normal: %.4f %.4f %.4f\n", p->pad_normal.x, p->pad_normal.y, p->pad_normal.z);
}

static int check_limits(const hands_hand_model *m, hands_finger f, const double *q)
{
    int bad = hands_finger_check_limits(m, f, q, 0);
    if (bad < 0)
        return 0;
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    return cli_usage_text(USAGE, "%s q%d = %g is outside its limits [%g, %g]", hands_finger_name(f), bad + 1,
                     q[bad], d->lower[bad], d->upper[bad]);
}

int cli_cmd_fk(int argc, char **argv)
{
    hand_cli h;
    hand_cli_init(&h);
    const char *finger = NULL;
    double q[HANDS_MAX_DOF + 1];
    int nq = -1;
    for (int i = 1; i < argc; i++) {
        int r = hand_cli_option(&h, argc, argv, &i, USAGE);
        if (r < 0)
            return CLI_EXIT_USAGE;
        if (r > 0)
            continue;
        if (!strcmp(argv[i], "--finger")) {
            if (!(finger = cli_take_string(argc, argv, &i)))
                return cli_usage_text(USAGE, "--finger needs a name");
        } else if (!strcmp(argv[i], "--angles")) {
            if ((nq = hand_cli_numbers(argc, argv, &i, HANDS_MAX_DOF + 1, q, USAGE)) < 0)
                return CLI_EXIT_USAGE;
        } else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: %s\n", USAGE);
            return CLI_EXIT_OK;
        } else {
            return cli_usage_text(USAGE, "unknown argument '%s'", argv[i]);
        }
    }
    hands_finger f;
    hands_error err;
    if (!finger)
        return cli_usage_text(USAGE, "--finger is required");
    if (hands_finger_from_name(finger, &f, &err) != HANDS_OK)
        return cli_usage_text(USAGE, "%s", err.message);
    int want = f == HANDS_THUMB ? HANDS_THUMB_DOF : HANDS_FINGER_DOF - 1;
    if (nq != want)
        return cli_usage_text(USAGE, "the %s takes %d angles (--angles), got %d", finger, want, nq < 0 ? 0 : nq);
    int mrc = 0;
    hands_hand_model *m = hand_cli_model(&h, USAGE, &mrc);
    if (!m)
        return mrc;
    hands_finger_apply_coupling(m, f, q);
    int rc = check_limits(m, f, q);
    hands_digit_pose pose;
    if (rc == 0 && hands_digit_fk(m, f, q, NULL, &pose, &err) != HANDS_OK)
        rc = cli_fail(&err);
    int n = hands_finger_dof(f);
    if (rc == 0 && h.json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "finger", finger);
        cJSON_AddItemToObject(o, "angles", cli_json_doubles(q, n));
        cJSON_AddItemToObject(o, "tip", cli_json_vec3(pose.tip));
        cJSON_AddItemToObject(o, "pad_normal", cli_json_vec3(pose.pad_normal));
        cJSON *frames = cJSON_AddArrayToObject(o, "joints");
        cJSON_AddItemToArray(frames, cli_json_vec3(pose.base.pos));
        for (int j = 0; j < n; j++)
            cJSON_AddItemToArray(frames, cli_json_vec3(pose.frame[j].pos));
        cli_print_json(o);
    } else if (rc == 0) {
        print_text(finger, q, n, &pose);
    }
    hands_hand_model_destroy(m);
    return rc;
}
