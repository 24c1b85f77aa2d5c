/* hands fk: forward kinematics of one finger or the thumb. */
#include <stdio.h>
#include <string.h>

#include "hand_cli.h"

static const char *const NOTES = "A finger takes q1 q2 q3 (radians; q4 follows the coupling), the thumb q1 .. q5.";

static void print_text(const char *finger, const double *q, int n, const hands_digit_pose *p)
{
    printf("finger %s\nangles (rad):", finger);
    for (int j = 0; j < n; j++)
        printf(" %.6f", q[j]);
    printf("\ntip (m, palm frame): %.6f %.6f %.6f\n", p->tip.x, p->tip.y, p->tip.z);
    printf("pad normal: %.4f %.4f %.4f\n", p->pad_normal.x, p->pad_normal.y, p->pad_normal.z);
}

static int check_limits(const cli_command *cmd, const hands_hand_model *m, hands_finger f, const double *q)
{
    int bad = hands_finger_check_limits(m, f, q, 0);
    if (bad < 0)
        return 0;
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    return cli_usage(cmd, "%s q%d = %g is outside its limits [%g, %g]", hands_finger_name(f), bad + 1,
                     q[bad], d->lower[bad], d->upper[bad]);
}

int cli_cmd_fk(int argc, char **argv)
{
    hand_cli h;
    hand_cli_init(&h);
    hands_finger f = HANDS_THUMB;
    int nq = 0;
    double q[HANDS_MAX_DOF];
    cli_group hand = hand_cli_options(&h);
    const cli_option options[] = {
        {"--finger", CLI_ENUM, CLI_DEST(f), "the digit", .names = cli_finger_names, .required = true},
        {"--angles Q1 Q2 Q3 [Q4 Q5]", CLI_SOME_DOUBLES, CLI_DEST(q), "angles (rad)", .counter = &nq, .required = true},
        {.kind = CLI_GROUP, .group = hand.options},
        CLI_JSON_OPTION(h.json),
        {NULL}};
    const cli_command cmd = {"fk", .about = cli_about("fk"), .notes = NOTES, .options = options};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    const char *finger = hands_finger_name(f);
    int want = f == HANDS_THUMB ? HANDS_THUMB_DOF : HANDS_FINGER_DOF - 1;
    if (nq != want)
        return cli_usage(&cmd, "the %s takes %d angles (--angles), got %d", finger, want, nq);
    int mrc = 0;
    hands_hand_model *m = hand_cli_model(&h, &cmd, &mrc);
    if (!m)
        return mrc;
    hands_error err;
    hands_finger_apply_coupling(m, f, q);
    rc = check_limits(&cmd, m, f, q);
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
