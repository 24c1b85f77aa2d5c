/* hands arm-ik: the arm's joint angles that put the palm frame at a pose in the world. */
#include <stdio.h>
#include <string.h>

#include "arm_args.h"

static const char *const NOTES =
    "Solves the arm (shoulder 3, elbow, forearm, wrist 2 joints) for a palm pose: the palm\n"
    "frame's origin (the wrist centre, m) and orientation (unit quaternion w x y z) in the\n"
    "world (Z up, table top z = 0). Status \"reached\" (within 1e-5 m and 1e-4 rad) or\n"
    "\"clamped\" (out of reach or beyond the joint limits: the nearest pose found); both\n"
    "exit 0. The default arm: right, stature 1.75 m, shoulder at (-0.30, -0.15, 0.30).";

static void print_text(const hands_arm_model *m, const hands_arm_ik_result *r)
{
    printf("status: %s\n", hands_arm_ik_status_name(r->status));
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        printf("  %-19s %9.4f rad %8.2f deg\n", hands_arm_joint_name(j), r->q[j], r->q[j] * 180 / 3.14159265358979323846);
    printf("position error: %.3g m\nangle error: %.3g rad\n", r->position_error, r->angle_error);
    printf("palm position: %.6f %.6f %.6f m\n", r->palm.pos.x, r->palm.pos.y, r->palm.pos.z);
    printf("palm orientation: %.6f %.6f %.6f %.6f (w x y z)\n", r->palm.rot.w, r->palm.rot.x, r->palm.rot.y,
           r->palm.rot.z);
    printf("arm length %.4f m (shoulder to wrist), hand length %.4f m, reach to the fingertips %.4f m\n",
           hands_arm_length(m), hands_arm_hand_length(m), hands_arm_fingertip_reach(m));
}

static void print_json(const hands_arm_model *m, const hands_arm_ik_result *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "status", hands_arm_ik_status_name(r->status));
    cJSON_AddItemToObject(o, "angles", cli_json_doubles(r->q, HANDS_ARM_JOINTS));
    cJSON *names = cJSON_AddArrayToObject(o, "joints");
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        cJSON_AddItemToArray(names, cJSON_CreateString(hands_arm_joint_name(j)));
    cJSON_AddNumberToObject(o, "position_error", r->position_error);
    cJSON_AddNumberToObject(o, "angle_error", r->angle_error);
    cJSON_AddItemToObject(o, "position", cli_json_vec3(r->palm.pos));
    double q[4] = {r->palm.rot.w, r->palm.rot.x, r->palm.rot.y, r->palm.rot.z};
    cJSON_AddItemToObject(o, "orientation", cli_json_doubles(q, 4));
    cJSON_AddNumberToObject(o, "iterations", r->iterations);
    cJSON_AddStringToObject(o, "side", hands_arm_model_params(m)->side == HANDS_ARM_LEFT ? "left" : "right");
    cJSON_AddNumberToObject(o, "arm_length", hands_arm_length(m));
    cJSON_AddNumberToObject(o, "hand_length", hands_arm_hand_length(m));
    cJSON_AddNumberToObject(o, "fingertip_reach", hands_arm_fingertip_reach(m));
    cli_print_json(o);
}

int cli_cmd_arm_ik(int argc, char **argv)
{
    cli_arm_args a;
    cli_arm_args_init(&a);
    double pos[3], rot[4];
    bool json = false;
    cli_group arm = cli_arm_options(&a);
    const cli_option options[] = {
        {"--position X Y Z", CLI_DOUBLES, CLI_DEST(pos), "the palm frame's origin (m, world)", .required = true},
        {"--orientation QW QX QY QZ", CLI_DOUBLES, CLI_DEST(rot), "its orientation (unit quaternion)",
         .required = true},
        {.kind = CLI_GROUP, .group = arm.options},
        CLI_JSON_OPTION(json),
        {NULL}};
    const cli_command cmd = {"arm-ik", .about = cli_about("arm-ik"), .notes = NOTES, .options = options};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    hands_arm_model *m;
    if ((rc = cli_arm_model(&a, &cmd, &m)) != CLI_EXIT_OK)
        return rc;
    hands_arm_ik_workspace *ws;
    hands_error err;
    hands_transform target = {{rot[0], rot[1], rot[2], rot[3]}, {pos[0], pos[1], pos[2]}};
    hands_arm_ik_result r;
    hands_status st = hands_arm_ik_workspace_create(&ws, &err);
    if (st == HANDS_OK)
        st = hands_arm_ik_solve(m, ws, &target, NULL, &r, &err);
    hands_arm_ik_workspace_destroy(ws);
    if (st == HANDS_OK) {
        if (json)
            print_json(m, &r);
        else
            print_text(m, &r);
    }
    hands_arm_model_destroy(m);
    if (st == HANDS_ERR_INVALID_ARGUMENT) /* a target the library refuses (a non-unit quaternion) */
        return cli_usage(&cmd, "%s", err.message);
    return st == HANDS_OK ? CLI_EXIT_OK : cli_fail(&err);
}
