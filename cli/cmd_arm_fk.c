/* hands arm-fk: the palm, elbow and wrist in the world for given arm joint angles. */
#include <stdio.h>
#include <string.h>

#include "arm_args.h"

static const char *const NOTES =
    "Angles in radians, in the order shoulder-flexion, shoulder-abduction, shoulder-rotation,\n"
    "elbow-flexion, forearm-pronation, wrist-flexion, wrist-deviation (all 0: the arm hangs down,\n"
    "palm to the thigh, thumb forward). Prints the palm frame (position = wrist centre, m;\n"
    "orientation w x y z), the elbow and wrist centres in the world, and whether the angles are\n"
    "within the joint limits.";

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
    bool json = false;
    cli_group arm = cli_arm_options(&a);
    const cli_option options[] = {
        {"--angles Q1 .. Q7", CLI_DOUBLES, CLI_DEST(q), "the arm's joint angles (rad)", .required = true},
        {.kind = CLI_GROUP, .group = arm.options},
        CLI_JSON_OPTION(json),
        {NULL}};
    const cli_command cmd = {"arm-fk", .about = cli_about("arm-fk"), .notes = NOTES, .options = options};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    hands_arm_model *m;
    if ((rc = cli_arm_model(&a, &cmd, &m)) != CLI_EXIT_OK)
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
