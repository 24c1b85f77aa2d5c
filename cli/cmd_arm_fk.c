/* hands arm-fk: the palm, elbow and wrist in the world for given arm joint angles. */
#include <stdio.h>
#include <string.h>

#include "arm_args.h"

#define USAGE "hands arm-fk --angles Q1 Q2 Q3 Q4 Q5 Q6 Q7 " CLI_ARM_MODEL_USAGE " [--json]"

static void help(void)
{
    printf("usage: %s\n\n"
           "Forward kinematics of the arm: angles in radians, in the order shoulder-flexion,\n"
           "shoulder-abduction, shoulder-rotation, elbow-flexion, forearm-pronation, wrist-flexion,\n"
           "wrist-deviation (all 0: the arm hangs down, palm to the thigh, thumb forward).\n"
           "Prints the palm frame (position = wrist centre, m; orientation w x y z), the elbow and\n"
           "wrist centres in the world, and whether the angles are within the joint limits.\n",
           USAGE);
}

static cJSON *quat_json(hands_quat q)
{
    double v[4] = {q.w, q.x, q.y, q.z};
    return cli_json_doubles(v, 4);
}

int cli_cmd_arm_fk(int argc, char **argv)
{
    cli_arm_args a;
    cli_arm_args_init(&a);
    double q[HANDS_ARM_JOINTS];
    int has_q = 0, json = 0;
    for (int i = 1; i < argc; i++) {
        int t = cli_arm_args_take(&a, argc, argv, &i, USAGE);
        if (t < 0)
            return CLI_EXIT_USAGE;
        if (t > 0)
            continue;
        if (!strcmp(argv[i], "--angles")) {
            if (cli_take_doubles(argc, argv, &i, HANDS_ARM_JOINTS, q) != 0)
                return cli_usage_text(USAGE, "--angles needs seven numbers (rad)");
            has_q = 1;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            help();
            return CLI_EXIT_OK;
        } else {
            return cli_usage_text(USAGE, "unknown option '%s'", argv[i]);
        }
    }
    if (!has_q)
        return cli_usage_text(USAGE, "--angles is required");
    hands_arm_model *m;
    int rc = cli_arm_model(&a, USAGE, &m);
    if (rc != CLI_EXIT_OK)
        return rc;
    hands_arm_pose ps;
    hands_error err;
    if (hands_arm_fk(m, q, &ps, &err) != HANDS_OK) {
        hands_arm_model_destroy(m);
        return cli_fail(&err);
    }
    int within = hands_arm_within_limits(m, q);
    if (json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddItemToObject(o, "position", cli_json_vec3(ps.palm.pos));
        cJSON_AddItemToObject(o, "orientation", quat_json(ps.palm.rot));
        cJSON_AddItemToObject(o, "shoulder", cli_json_vec3(ps.shoulder));
        cJSON_AddItemToObject(o, "elbow", cli_json_vec3(ps.elbow));
        cJSON_AddItemToObject(o, "wrist", cli_json_vec3(ps.wrist));
        cJSON_AddBoolToObject(o, "within_limits", within);
        cli_print_json(o);
    } else {
        printf("palm position: %.6f %.6f %.6f m\n", ps.palm.pos.x, ps.palm.pos.y, ps.palm.pos.z);
        printf("palm orientation: %.6f %.6f %.6f %.6f (w x y z)\n", ps.palm.rot.w, ps.palm.rot.x, ps.palm.rot.y,
               ps.palm.rot.z);
        printf("shoulder: %.6f %.6f %.6f m\n", ps.shoulder.x, ps.shoulder.y, ps.shoulder.z);
        printf("elbow: %.6f %.6f %.6f m\n", ps.elbow.x, ps.elbow.y, ps.elbow.z);
        printf("wrist: %.6f %.6f %.6f m\n", ps.wrist.x, ps.wrist.y, ps.wrist.z);
        printf("within limits: %s\n", within ? "yes" : "no");
    }
    hands_arm_model_destroy(m);
    return CLI_EXIT_OK;
}
