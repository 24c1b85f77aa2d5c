/* hands posture import FILE: a hand pose from a rig (WebXR / OpenXR joint names) fitted to the
 * model's joint angles, optionally its size too, and saved to the library with --name. */
#include <stdio.h>
#include <string.h>

#include "posture_cli.h"
#include "rig_cli.h"

static void print_json(const posture_ctx *c, const char *file, hands_side side, const hands_hand_state *s,
                       const hands_posture_fit_result *r)
{
    cJSON *o = cJSON_CreateObject();
    if (c->a->name)
        cJSON_AddStringToObject(o, "name", c->a->name);
    else
        cJSON_AddNullToObject(o, "name");
    cJSON_AddStringToObject(o, "file", file);
    cJSON_AddStringToObject(o, "side", side == HANDS_LEFT ? "left" : "right");
    cJSON_AddItemToObject(o, "angles", posture_json_angles(s->q));
    cJSON_AddNumberToObject(o, "hand_length", r->hand_length);
    cJSON_AddNumberToObject(o, "hand_breadth", r->hand_breadth);
    cJSON *res = cJSON_AddObjectToObject(o, "residuals");
    for (int k = 0; k < HANDS_JOINT_COUNT; k++)
        if (r->residual[k] >= 0)
            cJSON_AddNumberToObject(res, hands_joint_name(k), r->residual[k]);
    cJSON_AddNumberToObject(o, "max_residual", r->max_residual);
    cJSON_AddNumberToObject(o, "rms_residual", r->rms_residual);
    cJSON_AddStringToObject(o, "worst_joint", hands_joint_name(r->worst_joint));
    cJSON *dm = cJSON_AddObjectToObject(o, "digit_max_residual");
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        cJSON_AddNumberToObject(dm, hands_finger_name((hands_finger)f), r->digit_max_residual[f]);
    cli_print_json(o);
}

static void print_text(const posture_ctx *c, const char *file, hands_side side, const hands_hand_state *s,
                       const hands_posture_fit_result *r)
{
    printf("%s (%s hand) fitted on ", file, side == HANDS_LEFT ? "left" : "right");
    if (c->a->fit_size)
        printf("the default model sized to it: length %.4f m, breadth %.4f m\n", r->hand_length, r->hand_breadth);
    else if (c->a->hand.model_path)
        printf("the model %s (length %.4f m, breadth %.4f m)\n", c->a->hand.model_path, r->hand_length,
               r->hand_breadth);
    else
        printf("the default model of length %.4f m, breadth %.4f m\n", r->hand_length, r->hand_breadth);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const double *q = s->q + hands_finger_offset((hands_finger)f);
        printf("  %-6s angles (rad):", hands_finger_name((hands_finger)f));
        for (int j = 0; j < hands_finger_dof((hands_finger)f); j++)
            printf(" %8.5f", q[j]);
        printf("%s  max residual %5.2f mm\n", f == 0 ? "" : "         ", 1e3 * r->digit_max_residual[f]);
    }
    printf("  max residual %.2f mm (%s), rms %.2f mm over the rig's joints\n", 1e3 * r->max_residual,
           hands_joint_name(r->worst_joint), 1e3 * r->rms_residual);
    if (c->a->name)
        printf("saved as '%s' (library: %s)\n", c->a->name, c->library);
}

int posture_cmd_import(const posture_ctx *c, const char *file)
{
    const posture_args *a = c->a;
    if (a->fit_size && (a->hand.model_path || a->hand.size_given))
        return cli_usage(a->cmd, "--fit-size fits the default model's length and breadth; it takes no --model,"
                                " --hand-length or --hand-breadth");
    int rc;
    if (a->name && (rc = posture_check_new_name(c, a->name)) != 0)
        return rc;
    hands_side side;
    hands_rig_joints palm;
    if ((rc = rig_cli_load(file, &a->hand, a->hand.model_path ? c->model : NULL, &side, &palm)) != 0)
        return rc;
    /* the model of the side the rig is read as (the rig's own side when none was asked for) */
    hands_hand_model *own = NULL;
    const hands_hand_model *model = c->model;
    hands_error err;
    hands_error_clear(&err);
    if (!a->fit_size && hands_hand_model_spec(model)->side != side) {
        hands_hand_params p = a->hand.params;
        p.side = side;
        if (hands_hand_model_create(&p, &own, &err) != HANDS_OK)
            return cli_fail(&err);
        model = own;
    }
    hands_hand_state s;
    hands_posture_fit_result r;
    hands_status st = a->fit_size ? hands_posture_fit_size(side, &palm, NULL, NULL, &s, &r, &err)
                                  : hands_posture_fit(model, &palm, NULL, &s, &r, &err);
    hands_hand_model_destroy(own);
    if (st != HANDS_OK)
        return rig_cli_fail(file, &err);
    if (a->name && (rc = posture_store(c, a->name, s.q)) != 0)
        return rc;
    if (a->hand.json)
        print_json(c, file, side, &s, &r);
    else
        print_text(c, file, side, &s, &r);
    return 0;
}
