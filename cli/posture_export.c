/* hands posture export NAME -o FILE: the hand moving from one posture to another, the arm at its
 * rest pose over the default table, written as glTF (.glb) or BVH (.bvh), so that animators can
 * take postures into their tools before the grasp planner fills whole motions. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "posture_cli.h"

#define DEFAULT_DURATION 1.0 /* s */
#define DEFAULT_FPS 30.0

/* Minimum-jerk easing (Flash & Hogan 1985): 0 -> 1 with zero speed and acceleration at both ends. */
static double ease(double t) { return t * t * t * (10 + t * (-15 + 6 * t)); }

/* Frame i's hand: the two postures blended, couplings re-applied (a table coupling is not
 * linear), the aperture thumb tip to index tip. */
static void fill_hand(const hands_hand_model *m, const double *from, const double *to, double s,
                      hands_timeline_frame *f)
{
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        f->hand.q[j] = from[j] + s * (to[j] - from[j]);
    for (int g = HANDS_INDEX; g < HANDS_FINGER_COUNT; g++)
        hands_finger_apply_coupling(m, (hands_finger)g, f->hand.q + hands_finger_offset((hands_finger)g));
    hands_vec3 j[HANDS_JOINT_COUNT];
    if (hands_hand_joint_positions(m, &f->hand, NULL, j, NULL) == HANDS_OK) {
        double dx = j[4].x - j[9].x, dy = j[4].y - j[9].y, dz = j[4].z - j[9].z;
        f->aperture = sqrt(dx * dx + dy * dy + dz * dz);
    }
}

/* The timeline: frames at fps over the duration, the arm at rest, one "preshape" phase. */
static int make_timeline(const posture_ctx *c, const hands_arm_model *arm, const double *from, const double *to,
                         hands_timeline **out)
{
    const posture_args *a = c->a;
    double duration = a->duration > 0 ? a->duration : DEFAULT_DURATION, fps = a->fps > 0 ? a->fps : DEFAULT_FPS;
    double frames = floor(duration * fps + 0.5) + 1;
    if (frames > HANDS_TIMELINE_MAX_FRAMES)
        return cli_usage(a->cmd, "--duration x --fps gives %.0f frames, over %d", frames, HANDS_TIMELINE_MAX_FRAMES);
    hands_error err;
    hands_arm_state rest = hands_arm_state_rest(arm);
    hands_arm_pose pose;
    if (hands_timeline_create((int)frames, fps, out, &err) != HANDS_OK ||
        hands_arm_fk(arm, rest.q, &pose, &err) != HANDS_OK)
        return cli_fail(&err);
    hands_timeline *t = *out;
    for (int i = 0; i < t->frame_count; i++) {
        hands_timeline_frame *f = &t->frames[i];
        memcpy(f->arm, rest.q, sizeof f->arm);
        f->palm = pose.palm;
        fill_hand(c->model, from, to, t->frame_count > 1 ? ease((double)i / (t->frame_count - 1)) : 1, f);
    }
    hands_timeline_add_phase(t, "preshape", 0, hands_timeline_duration(t), NULL);
    return 0;
}

static hands_arm_model *make_arm(const hands_hand_model *hand, int *rc)
{
    const hands_hand_spec *s = hands_hand_model_spec(hand);
    hands_arm_params p = hands_arm_params_defaults();
    p.side = s->side == HANDS_LEFT ? HANDS_ARM_LEFT : HANDS_ARM_RIGHT;
    p.shoulder = hands_arm_default_shoulder(p.side);
    p.hand_length = s->hand_length;
    hands_arm_model *arm = NULL;
    hands_error err;
    if (hands_arm_model_create(&p, &arm, &err) != HANDS_OK)
        *rc = cli_fail(&err);
    return arm;
}

static void report(const posture_ctx *c, const char *name, const char *from, const hands_timeline *t,
                   const hands_gltf_info *info)
{
    const char *out = c->a->output;
    if (c->a->hand.json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "output", out);
        cJSON_AddStringToObject(o, "format", info ? "glb" : "bvh");
        cJSON_AddStringToObject(o, "posture", name);
        cJSON_AddStringToObject(o, "from", from);
        cJSON_AddNumberToObject(o, "frames", t->frame_count);
        cJSON_AddNumberToObject(o, "fps", t->fps);
        cJSON_AddNumberToObject(o, "duration", hands_timeline_duration(t));
        if (info) {
            cJSON_AddBoolToObject(o, "skinned", info->skinned);
            cJSON_AddNumberToObject(o, "rig_residual", info->rig_residual);
        }
        cli_print_json(o);
        return;
    }
    printf("wrote %s: %s -> %s, %d frames at %g fps (%.3f s)", out, from, name, t->frame_count, t->fps,
           hands_timeline_duration(t));
    if (info && info->skinned)
        printf(", the WebXR hand's skin driven by the model (rig fit %.2f mm)\n", 1000 * info->rig_residual);
    else if (info)
        printf(", the model's own skeleton (not the rig's hand: fit %.1f mm; use --from-rig for the skin)\n",
               1000 * info->rig_residual);
    else
        printf("\n");
}

/* Writes the file for the timeline; 0 or the exit code after printing the error. */
static int write_file(const posture_ctx *c, const hands_arm_model *arm, const hands_timeline *t,
                      hands_gltf_info *info, int glb)
{
    hands_scene scene;
    hands_scene_defaults(&scene);
    hands_export_input in = {t, c->model, arm, NULL, &scene.support};
    hands_error err;
    hands_status st = glb ? hands_gltf_write(&in, c->a->output, info, &err) : hands_bvh_write(&in, c->a->output, &err);
    return st == HANDS_OK ? 0 : cli_fail(&err);
}

/* A posture's angles. The rest posture is the model's own (hands_hand_state_rest), so it needs
 * none of the other system postures computed: a hand whose pinches cannot be computed can still
 * move from rest to a library posture. */
static int resolve(const posture_ctx *c, const char *name, posture_view *v)
{
    char desc[HANDS_POSTURE_TEXT_MAX];
    if (strcmp(name, "rest") != 0)
        return posture_resolve(c, name, v, desc, sizeof desc);
    hands_hand_state s;
    hands_hand_state_rest(c->model, &s);
    memset(v, 0, sizeof *v);
    memcpy(v->angles, s.q, sizeof v->angles);
    return 0;
}

int posture_cmd_export(const posture_ctx *c, const char *name)
{
    const posture_args *a = c->a;
    if (!a->output)
        return cli_usage(a->cmd, "export needs -o FILE (.glb or .bvh)");
    int glb = cli_ends_with(a->output, ".glb"), bvh = cli_ends_with(a->output, ".bvh");
    if (!glb && !bvh)
        return cli_usage(a->cmd, "-o %s: the file name must end in .glb or .bvh", a->output);
    const char *from = a->from ? a->from : "rest";
    posture_view to_v, from_v;
    int rc = resolve(c, name, &to_v);
    if (rc == 0)
        rc = resolve(c, from, &from_v);
    if (rc)
        return rc;
    hands_arm_model *arm = make_arm(c->model, &rc);
    hands_timeline *t = NULL;
    if (arm)
        rc = make_timeline(c, arm, from_v.angles, to_v.angles, &t);
    hands_gltf_info info;
    if (arm && rc == 0)
        rc = write_file(c, arm, t, &info, glb);
    if (arm && rc == 0)
        report(c, name, from, t, glb ? &info : NULL);
    hands_timeline_destroy(t);
    hands_arm_model_destroy(arm);
    return rc;
}
