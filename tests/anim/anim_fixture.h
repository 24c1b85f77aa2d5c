/* A motion for the exporter tests: the default arm reaching a little forward and up while the
 * hand closes from rest toward a grip and the object (a 4 cm cube) is lifted; either the default
 * hand or the one built from the WebXR rig (as `hands model --from-rig` builds it). Header-only:
 * each test program compiles its own copy. */
#ifndef HANDS_TESTS_ANIM_FIXTURE_H
#define HANDS_TESTS_ANIM_FIXTURE_H

#include <math.h>
#include <string.h>

#include "testutil.h"

#include "hands/export.h"
#include "hands/pose.h"
#include "hands/rig.h"

typedef struct anim_fixture {
    hands_hand_model *hand;
    hands_arm_model *arm;
    hands_timeline *timeline;
    hands_mesh *object;
    hands_scene_support support;
    hands_export_input in;
} anim_fixture;

/* The model built from data/generic-hand/{right,left}.glb. */
static inline hands_hand_model *fixture_rig_model(hands_side side)
{
    hands_rig_joints joints, palm;
    hands_hand_spec spec;
    hands_hand_model *m = NULL;
    const char *file = side == HANDS_LEFT ? "data/generic-hand/left.glb" : "data/generic-hand/right.glb";
    assert_int_equal(hands_rig_load(test_source_path(file), &joints, NULL), HANDS_OK);
    assert_int_equal(hands_rig_palm_frame(&joints, side, &palm, NULL, NULL), HANDS_OK);
    assert_int_equal(hands_hand_spec_from_rig(&palm, side, &spec, NULL), HANDS_OK);
    assert_int_equal(hands_hand_model_create_from_spec(&spec, &m, NULL), HANDS_OK);
    return m;
}

static inline hands_mesh *fixture_cube(double half)
{
    double v[24];
    for (int i = 0; i < 8; i++)
        v[3 * i] = i & 1 ? half : -half, v[3 * i + 1] = i & 2 ? half : -half, v[3 * i + 2] = i & 4 ? half : -half;
    static const int t[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                              2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    hands_mesh *m = NULL;
    assert_int_equal(hands_mesh_create(8, v, 12, t, &m, NULL), HANDS_OK);
    return m;
}

/* frames frames at fps; rig: the hand from the rig; lift: the object rises 5 cm. */
static inline void fixture_make(anim_fixture *f, int frames, double fps, int rig, hands_side side, int lift)
{
    memset(f, 0, sizeof *f);
    f->hand = rig ? fixture_rig_model(side) : test_hand_model(side);
    hands_arm_params ap = hands_arm_params_defaults();
    ap.side = side == HANDS_LEFT ? HANDS_ARM_LEFT : HANDS_ARM_RIGHT;
    ap.shoulder = hands_arm_default_shoulder(ap.side);
    assert_int_equal(hands_arm_model_create(&ap, &f->arm, NULL), HANDS_OK);
    assert_int_equal(hands_timeline_create(frames, fps, &f->timeline, NULL), HANDS_OK);
    double rest[HANDS_ARM_JOINTS], grip[HANDS_HAND_DOF];
    hands_arm_default_rest(rest);
    hands_hand_state r, g;
    hands_hand_state_rest(f->hand, &r);
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        grip[j] = r.q[j] + 0.9;
    g = r;
    assert_int_equal(hands_pose_paste(f->hand, grip, HANDS_GROUP_ALL, &g, NULL), HANDS_OK); /* clamped, coupled */
    for (int i = 0; i < frames; i++) {
        hands_timeline_frame *fr = &f->timeline->frames[i];
        double s = frames > 1 ? (double)i / (frames - 1) : 0;
        for (int j = 0; j < HANDS_ARM_JOINTS; j++)
            fr->arm[j] = rest[j] + 0.3 * s * sin(1.0 + j);
        hands_arm_pose pose;
        assert_int_equal(hands_arm_fk(f->arm, fr->arm, &pose, NULL), HANDS_OK);
        fr->palm = pose.palm;
        for (int j = 0; j < HANDS_HAND_DOF; j++)
            fr->hand.q[j] = r.q[j] + s * (g.q[j] - r.q[j]);
        fr->object.pos = (hands_vec3){0.05, -0.1, 0.02 + (lift ? 0.05 * s : 0)};
        double a = lift ? 0.4 * s : 0;
        fr->object.rot = (hands_quat){cos(a / 2), 0, 0, sin(a / 2)};
    }
    f->object = fixture_cube(0.02);
    f->support.kind = HANDS_SUPPORT_PLANE;
    f->support.height = 0;
    f->in = (hands_export_input){f->timeline, f->hand, f->arm, f->object, &f->support};
}

static inline void fixture_free(anim_fixture *f)
{
    hands_timeline_destroy(f->timeline);
    hands_arm_model_destroy(f->arm);
    hands_hand_model_destroy(f->hand);
    hands_mesh_destroy(f->object);
}

/* The files' axes: (x, y, z) -> (x, z, -y). */
static inline hands_vec3 fixture_y_up(hands_vec3 p) { return (hands_vec3){p.x, p.z, -p.y}; }

/* The model's joints (world, Z up) at frame i. */
static inline void fixture_joints(const anim_fixture *f, int i, hands_vec3 *out)
{
    const hands_timeline_frame *fr = &f->timeline->frames[i];
    hands_joint_pose jp[HANDS_JOINT_COUNT];
    assert_int_equal(hands_hand_joint_poses(f->hand, &fr->hand, &fr->palm, jp, NULL), HANDS_OK);
    for (int j = 0; j < HANDS_JOINT_COUNT; j++)
        out[j] = jp[j].pose.pos;
}

#endif
