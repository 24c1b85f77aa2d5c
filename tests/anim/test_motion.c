/* The motion of a planned grasp (motion.h) of a 4 x 4 x 6 cm block on the table 20 cm before the
 * default right arm, checked frame by frame: every frame's palm is its arm's (forward
 * kinematics), the arm and hand inside their limits, no arm joint faster than the joint speed,
 * nothing below the table; the wrist's speed along the transport rises to one peak and falls;
 * the transport lasts 0.4 s + 1 s/m of path; the aperture peaks within 55-80% of it, 1-4 cm
 * wider than the contact distance (pad surfaces); the phases in order; the closed hand touches
 * the block's mesh with at least two links, none deeper than 0.5 mm; lifted and placed, the block
 * rises with the hand and its centre ends at the place position. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "core/vecmath.h"
#include "hands/body.h"
#include "hands/motion.h"
#include "hands/query.h"

typedef struct world {
    hands_hand_model *hand;
    hands_arm_model *arm;
    hands_arm_ik_workspace *ws;
    hands_primitive block;
    hands_scene_support table;
    hands_plan_part part;
    hands_system_postures sys;
    hands_plan plan;
    hands_mesh *mesh;
    hands_bvh *bvh;
} world;

static world w;

static int setup(void **state)
{
    (void)state;
    w.hand = test_hand_model(HANDS_RIGHT);
    hands_arm_params ap = hands_arm_params_defaults();
    assert_int_equal(hands_arm_model_create(&ap, &w.arm, NULL), HANDS_OK);
    assert_int_equal(hands_arm_ik_workspace_create(&w.ws, NULL), HANDS_OK);
    assert_int_equal(hands_system_postures_compute(w.hand, &w.sys, NULL), HANDS_OK);
    w.block = (hands_primitive){HANDS_PRIMITIVE_BLOCK, {0.04, 0.04, 0.06}, xform_make(quat_identity(), v3_make(0.2, -0.05, 0.03))};
    w.table = (hands_scene_support){HANDS_SUPPORT_PLANE, 0.0, {HANDS_PRIMITIVE_BLOCK, {1, 1, 1}, {{1, 0, 0, 0}, {0, 0, 0}}}};
    hands_arm_pose start;
    double q[HANDS_ARM_JOINTS];
    hands_arm_default_rest(q);
    hands_arm_fk(w.arm, q, &start, NULL);
    assert_int_equal(hands_plan_part_make("whole", &w.block, 0, w.block.pose.pos, true, &w.table, NULL, 0, start.shoulder,
                                          NULL, &w.part, NULL),
                     HANDS_OK);
    hands_plan_input in = {w.hand, w.arm, &w.part, 1, &w.table, NULL, 0, NULL, &w.sys, NULL};
    assert_int_equal(hands_plan_make(&in, NULL, w.ws, &w.plan, NULL), HANDS_OK);
    assert_int_equal(hands_primitive_mesh(&w.block, 16, &w.mesh, NULL), HANDS_OK);
    assert_int_equal(hands_bvh_build(w.mesh, NULL, &w.bvh, NULL), HANDS_OK);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    hands_bvh_destroy(w.bvh);
    hands_mesh_destroy(w.mesh);
    hands_arm_ik_workspace_destroy(w.ws);
    hands_arm_model_destroy(w.arm);
    hands_hand_model_destroy(w.hand);
    return 0;
}

static hands_motion_input input(void)
{
    hands_motion_input in = {w.hand, w.arm, &w.sys, &w.plan, &w.part, 1, w.bvh, &w.table, NULL, 0, NULL, NULL};
    return in;
}

static void test_frames(void **state)
{
    (void)state;
    hands_motion_input in = input();
    hands_motion_options o = hands_motion_options_defaults();
    o.fps = 240; /* frames close enough that a frame's chord is its stretch of the path */
    hands_timeline *t = NULL;
    hands_motion_report r;
    hands_error e;
    hands_status st = hands_motion_make(&in, &o, w.ws, &t, &r, &e);
    if (st != HANDS_OK)
        print_error("%s\n", e.message);
    assert_int_equal(st, HANDS_OK);
    assert_int_equal(hands_timeline_validate(t, NULL), HANDS_OK);
    double lo[HANDS_ARM_JOINTS], hi[HANDS_ARM_JOINTS], start_clear = 0;
    hands_arm_default_limits(lo, hi);
    for (int i = 0; i < t->frame_count; i++) {
        const hands_timeline_frame *f = &t->frames[i];
        hands_arm_pose ap;
        assert_int_equal(hands_arm_fk(w.arm, f->arm, &ap, NULL), HANDS_OK);
        assert_true(test_dist(ap.palm.pos, f->palm.pos) < 1e-6);
        for (int j = 0; j < HANDS_ARM_JOINTS; j++) {
            assert_true(f->arm[j] >= lo[j] - 1e-9 && f->arm[j] <= hi[j] + 1e-9);
            if (i > 0)
                assert_true(fabs(f->arm[j] - t->frames[i - 1].arm[j]) <= o.joint_speed / o.fps + 1e-9);
        }
        for (int d = 0; d < HANDS_FINGER_COUNT; d++)
            assert_int_equal(hands_finger_check_limits(w.hand, (hands_finger)d, f->hand.q + hands_finger_offset((hands_finger)d), 0), -1);
        hands_body b;
        double z;
        assert_int_equal(hands_body_of_hand(w.hand, &f->hand, &f->palm, &b, NULL), HANDS_OK);
        assert_int_equal(hands_body_add_arm(&b, &ap, NULL, NULL), HANDS_OK);
        assert_int_equal(hands_body_plane_distance(&b, v3_make(0, 0, 1), 0, &z, NULL, NULL), HANDS_OK);
        if (i == 0)
            start_clear = z; /* the default arm rests its elbow on the table */
        assert_true(z >= fmin(0, start_clear) - 0.003);
    }
    /* the transport: one speed peak; its length from the path */
    int n = (int)lround(r.transport * o.fps), rises = 0, falls = 0;
    assert_true(fabs(n - (0.4 + r.wrist_travel) * o.fps) <= 1);
    double prev = -1;
    for (int i = 1; i <= n; i++) {
        double v = test_dist(t->frames[i].palm.pos, t->frames[i - 1].palm.pos);
        if (prev >= 0 && v > prev + 1e-9 && falls == 0)
            rises++;
        if (prev >= 0 && v < prev - 1e-9)
            falls++;
        if (prev >= 0 && falls > 0)
            assert_true(v <= prev + 1e-7); /* once falling, it does not rise again */
        prev = v;
    }
    assert_true(rises > 0 && falls > 0);
    /* the aperture */
    double share = r.aperture_peak_time / r.transport;
    assert_true(share >= 0.55 && share <= 0.80);
    const hands_hand_spec *sp = hands_hand_model_spec(w.hand);
    double pads = sp->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1] + sp->digit[w.plan.pinch_finger].radius[HANDS_FINGER_DOF - 1];
    double wider = r.aperture_peak - pads - r.contact_distance;
    assert_true(wider >= 0.01 - 1e-6 && wider <= 0.04 + 1e-6);
    /* phases and the closing */
    assert_non_null(hands_timeline_find_phase(t, "approach"));
    assert_non_null(hands_timeline_find_phase(t, "preshape"));
    const hands_timeline_phase *c = hands_timeline_find_phase(t, "close");
    assert_non_null(c);
    assert_near(c->start, r.transport, 1e-9);
    assert_true(t->contact_count >= 2 && r.contact_count == t->contact_count);
    assert_true(r.max_penetration <= 5e-4);
    hands_timeline_destroy(t);
}

static void test_lift_and_bad_input(void **state)
{
    (void)state;
    hands_motion_input in = input();
    hands_motion_options o = hands_motion_options_defaults();
    o.lift = 0.1;
    hands_timeline *t = NULL;
    assert_int_equal(hands_motion_make(&in, &o, w.ws, &t, NULL, NULL), HANDS_OK);
    const hands_timeline_frame *last = &t->frames[t->frame_count - 1];
    assert_near(last->object.pos.z, 0.1, 1e-6); /* the object rises with the hand */
    assert_non_null(hands_timeline_find_phase(t, "lift"));
    hands_timeline_destroy(t);
    /* carried on: the block's centre ends where it is placed, the hand holding it as it was */
    o.lift = 0.05;
    o.place = true;
    o.place_at = v3_make(0.15, -0.1, 0.12);
    assert_int_equal(hands_motion_make(&in, &o, w.ws, &t, NULL, NULL), HANDS_OK);
    last = &t->frames[t->frame_count - 1];
    assert_true(test_dist(v3_add(w.block.pose.pos, last->object.pos), o.place_at) < 1e-4);
    assert_non_null(hands_timeline_find_phase(t, "place"));
    hands_timeline_destroy(t);
    o.place = false;
    o.fps = 0;
    hands_error e;
    assert_int_equal(hands_motion_make(&in, &o, w.ws, &t, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_motion_make(NULL, NULL, w.ws, &t, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
}

/* A power wrap of a 10 cm standing cylinder: the hand arrives with the wrap's thumb (a pinch's
 * widest thumb lies in front of the palm, inside so thick a cylinder), so a motion exists, and
 * no transport frame's hand cuts the cylinder deeper than the motion allows its mesh (0.5 mm),
 * measured against the exact cylinder, which the 48-sided mesh lies within 0.11 mm of. */
static void test_thick_cylinder_wrap(void **state)
{
    (void)state;
    hands_primitive cyl = {HANDS_PRIMITIVE_CYLINDER, {0.05, 0.12, 0}, xform_make(quat_identity(), v3_make(0.2, -0.05, 0.06))};
    hands_arm_pose start;
    double q[HANDS_ARM_JOINTS];
    hands_arm_default_rest(q);
    hands_arm_fk(w.arm, q, &start, NULL);
    static hands_plan_part part;
    assert_int_equal(hands_plan_part_make("whole", &cyl, 0, cyl.pose.pos, true, &w.table, NULL, 0, start.shoulder, NULL,
                                          &part, NULL),
                     HANDS_OK);
    hands_plan_input pin = {w.hand, w.arm, &part, 1, &w.table, NULL, 0, NULL, &w.sys, NULL};
    hands_plan_options po = hands_plan_options_defaults();
    po.mode = HANDS_GRASP_MODE_POWER;
    static hands_plan plan;
    assert_int_equal(hands_plan_make(&pin, &po, w.ws, &plan, NULL), HANDS_OK);
    hands_mesh *mesh = NULL;
    hands_bvh *bvh = NULL;
    assert_int_equal(hands_primitive_mesh(&cyl, 48, &mesh, NULL), HANDS_OK);
    assert_int_equal(hands_bvh_build(mesh, NULL, &bvh, NULL), HANDS_OK);
    hands_motion_input in = {w.hand, w.arm, &w.sys, &plan, &part, 1, bvh, &w.table, NULL, 0, NULL, NULL};
    hands_timeline *t = NULL;
    hands_error e = {0};
    hands_status st = hands_motion_make(&in, NULL, w.ws, &t, NULL, &e);
    print_message("%s\n", st == HANDS_OK ? "a motion" : e.message);
    assert_int_equal(st, HANDS_OK);
    const hands_timeline_phase *close = hands_timeline_find_phase(t, "close");
    assert_non_null(close);
    double least = INFINITY;
    for (int i = 0; i < t->frame_count && i / t->fps < close->start - 1e-9; i++) {
        hands_body b;
        assert_int_equal(hands_body_of_hand(w.hand, &t->frames[i].hand, &t->frames[i].palm, &b, NULL), HANDS_OK);
        for (int k = 0; k < b.count; k++) {
            double d;
            if (b.part[k].kind == HANDS_BODY_ARM)
                continue;
            assert_int_equal(hands_body_part_primitive_distance(&b.part[k], &cyl, &d, NULL), HANDS_OK);
            least = fmin(least, d);
        }
    }
    print_message("the transport's hand at least %.1f mm from the cylinder\n", 1e3 * least);
    assert_true(least >= -5e-4 - 0.05 * (1 - cos(HANDS_PI / 48)));
    hands_timeline_destroy(t);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(mesh);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_frames), cmocka_unit_test(test_lift_and_bad_input),
                                       cmocka_unit_test(test_thick_cylinder_wrap)};
    return cmocka_run_group_tests(tests, setup, teardown);
}
