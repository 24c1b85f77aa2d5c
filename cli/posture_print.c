/* Printing of postures for `hands posture`. */
#include <stdio.h>
#include <string.h>

#include "posture_cli.h"

cJSON *posture_json_angles(const double *angles)
{
    cJSON *a = cJSON_CreateObject();
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        cJSON_AddItemToObject(a, hands_finger_name((hands_finger)f),
                              cli_json_doubles(angles + hands_finger_offset((hands_finger)f), hands_finger_dof((hands_finger)f)));
    return a;
}

void posture_json_body(const posture_ctx *c, const double *angles, cJSON *o)
{
    cJSON_AddItemToObject(o, "angles", posture_json_angles(angles));
    hands_hand_state s;
    hands_hand_state_rest(c->model, &s);
    hands_vec3 joints[HANDS_JOINT_COUNT];
    cJSON *t = cJSON_AddObjectToObject(o, "tips");
    if (hands_pose_paste(c->model, angles, HANDS_GROUP_ALL, &s, NULL) != HANDS_OK ||
        hands_hand_joint_positions(c->model, &s, NULL, joints, NULL) != HANDS_OK)
        return;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) /* the tip closes each digit's 4 or 5 joints */
        cJSON_AddItemToObject(t, hands_finger_name((hands_finger)f), cli_json_vec3(joints[4 + 5 * f]));
    /* the 26 WebXR / OpenXR joint poses, for retargeting by joint name (palm frame) */
    hands_joint_pose jp[HANDS_JOINT_COUNT];
    if (hands_hand_joint_poses(c->model, &s, NULL, jp, NULL) != HANDS_OK)
        return;
    cJSON *list = cJSON_AddArrayToObject(o, "joints");
    for (int j = 0; j < HANDS_JOINT_COUNT; j++) {
        cJSON *e = cJSON_CreateObject();
        const hands_quat *q = &jp[j].pose.rot;
        const double wxyz[4] = {q->w, q->x, q->y, q->z};
        cJSON_AddStringToObject(e, "name", hands_joint_name(j));
        cJSON_AddItemToObject(e, "position", cli_json_vec3(jp[j].pose.pos));
        cJSON_AddItemToObject(e, "orientation", cli_json_doubles(wxyz, 4));
        cJSON_AddNumberToObject(e, "radius", jp[j].radius);
        cJSON_AddItemToArray(list, e);
    }
}

const hands_system_postures *posture_system_get(const posture_ctx *c, int *rc)
{
    posture_system *s = c->sys;
    if (s->state == 0) {
        hands_error err;
        s->state = hands_system_postures_compute(c->model, &s->value, &err) == HANDS_OK ? 1 : -1;
        if (s->state < 0)
            cli_fail(&err);
    }
    if (s->state < 0) {
        *rc = CLI_EXIT_FAIL;
        return NULL;
    }
    return &s->value;
}

static const hands_pinch_info *system_pinch(const posture_ctx *c, const posture_view *v)
{
    hands_system_posture p;
    int rc;
    if (!v->name || !v->kind || strcmp(v->kind, "system") || !hands_system_posture_from_name(v->name, &p))
        return NULL;
    hands_finger f = hands_pinch_finger(p);
    const hands_system_postures *sys = f == HANDS_THUMB ? NULL : posture_system_get(c, &rc);
    return sys ? &sys->pinch[f - HANDS_INDEX] : NULL;
}

static void print_text(const posture_ctx *c, const posture_view *v, const hands_pinch_info *pi)
{
    printf("%s%s%s%s\n", v->name ? v->name : "(unsaved)", v->kind ? " (" : "", v->kind ? v->kind : "",
           v->kind ? ")" : "");
    if (v->description && v->description[0])
        printf("  %s\n", v->description);
    hands_hand_state s;
    hands_hand_state_rest(c->model, &s);
    hands_pose_paste(c->model, v->angles, HANDS_GROUP_ALL, &s, NULL);
    hands_vec3 joints[HANDS_JOINT_COUNT];
    hands_hand_joint_positions(c->model, &s, NULL, joints, NULL);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const double *q = v->angles + hands_finger_offset((hands_finger)f);
        printf("  %-6s angles (rad):", hands_finger_name((hands_finger)f));
        for (int j = 0; j < hands_finger_dof((hands_finger)f); j++)
            printf(" %8.5f", q[j]);
        hands_vec3 p = joints[4 + 5 * f];
        printf("%s  tip (m): %.4f %.4f %.4f\n", f == 0 ? "" : "         ", p.x, p.y, p.z);
    }
    if (pi)
        printf("  tip gap %.3g m (least link gap %.3g m), finger flexion %.2f of the fist, pads %.2f rad"
               " from facing\n", pi->tip_gap, pi->min_gap, pi->flexion, pi->direction_error);
}

void posture_print(const posture_ctx *c, const posture_view *v, cJSON *extra)
{
    const hands_pinch_info *pi = system_pinch(c, v);
    if (!c->a->hand.json) {
        print_text(c, v, pi);
        cJSON_Delete(extra);
        return;
    }
    cJSON *o = cJSON_CreateObject();
    if (v->name)
        cJSON_AddStringToObject(o, "name", v->name);
    else
        cJSON_AddNullToObject(o, "name");
    if (v->kind)
        cJSON_AddStringToObject(o, "kind", v->kind);
    if (v->description && v->description[0])
        cJSON_AddStringToObject(o, "description", v->description);
    posture_json_body(c, v->angles, o);
    if (pi) {
        cJSON_AddNumberToObject(o, "tip_gap", pi->tip_gap);
        cJSON_AddNumberToObject(o, "min_gap", pi->min_gap);
        cJSON_AddNumberToObject(o, "flexion", pi->flexion);
        cJSON_AddNumberToObject(o, "pad_angle", pi->direction_error);
    }
    for (cJSON *e = extra ? extra->child : NULL; e; e = e->next)
        cJSON_AddItemToObject(o, e->string, cJSON_Duplicate(e, 1));
    cJSON_Delete(extra);
    cli_print_json(o);
}
