/* The power wrap (plan.h) around a standing cylinder: the palm ends `clearance` from it, no
 * link comes nearer than a fifth of the clearance, the fingers closed until they nearly touch
 * (within 2 mm more) or reached the fist, nothing allocated; bad input refused. Distances measured
 * here with the body queries; around a ball the palm comes to half the clearance. The thumb is
 * not held to it: across a cylinder longer than the palm
 * is broad it has no clear place on its path. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "core/vecmath.h"
#include "grasp/plan_internal.h"
#include "hands/body.h"
#include "hands/plan.h"

static double digit_distance(const hands_hand_model *m, const hands_hand_state *s, const hands_transform *palm,
                             const hands_primitive *p, int digit)
{
    hands_body b;
    assert_int_equal(hands_body_of_hand(m, s, palm, &b, NULL), HANDS_OK);
    double least = INFINITY, d;
    for (int i = 0; i < b.count; i++) {
        int mine = digit < 0 ? b.part[i].kind == HANDS_BODY_PALM : b.part[i].kind == HANDS_BODY_LINK && b.part[i].digit == digit;
        if (mine) {
            assert_int_equal(hands_body_part_primitive_distance(&b.part[i], p, &d, NULL), HANDS_OK);
            least = fmin(least, d);
        }
    }
    return least;
}

static void test_cylinder_wrap(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    static hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
    hands_primitive cyl = {HANDS_PRIMITIVE_CYLINDER, {0.03, 0.12, 0}, xform_make(quat_identity(), v3_make(0.2, 0, 0.06))};
    hands_hand_state s;
    hands_transform palm;
    const double clearance = 0.015;
    assert_no_allocation(assert_int_equal(hands_plan_wrap(m, &sys, &cyl, v3_make(0.2, 0, 0.06), v3_make(0, 1, 0),
                                                          v3_make(-1, 0, 0), clearance, &s, &palm, NULL),
                                          HANDS_OK));
    assert_near(digit_distance(m, &s, &palm, &cyl, -1), clearance, 1e-3);
    /* the back of the hand toward -x, the fingers along +y */
    assert_near(quat_rotate(palm.rot, v3_make(0, 0, 1)).x, -1, 1e-9);
    assert_near(quat_rotate(palm.rot, v3_make(1, 0, 0)).y, 1, 1e-9);
    int wrapping = 0;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        double d = digit_distance(m, &s, &palm, &cyl, f);
        /* the thumb crosses a cylinder as long as the palm is broad: it may find no clear place
         * on its path (then it stays where it was); the fingers must */
        assert_true(f == HANDS_THUMB || d >= 0.2 * clearance - 1e-9);
        int o = hands_finger_offset((hands_finger)f), fist = 1;
        for (int j = 0; j < hands_finger_dof((hands_finger)f); j++)
            fist &= fabs(s.q[o + j] - sys.posture[HANDS_POSTURE_FIST].q[o + j]) < 1e-9;
        wrapping += f > 0 && (d <= 0.2 * clearance + 0.002 || fist);
    }
    assert_int_equal(wrapping, 4);
    hands_hand_model_destroy(m);
}

/* The wrap the tests below take: the object at its centre, the fingers along +y, the back of
 * the hand toward -x, the default clearance; the model is the caller's to destroy. */
static const double CLEARANCE = 0.015;
typedef struct wrapped {
    hands_hand_model *m;
    hands_system_postures sys;
    hands_hand_state s;
    hands_transform palm;
} wrapped;

static wrapped *wrap_of(const hands_primitive *p)
{
    static wrapped w;
    w.m = test_hand_model(HANDS_RIGHT);
    assert_int_equal(hands_system_postures_compute(w.m, &w.sys, NULL), HANDS_OK);
    assert_int_equal(hands_plan_wrap(w.m, &w.sys, p, p->pose.pos, v3_make(0, 1, 0), v3_make(-1, 0, 0), CLEARANCE, &w.s,
                                     &w.palm, NULL),
                     HANDS_OK);
    return &w;
}

/* An 8 cm cylinder: its axis lies 2 cm beyond the palm's distal edge (the knuckles), in the
 * palm frame; there the whole hand is clear of it, the thumb too (with the axis over the
 * knuckles its metacarpal was 1.7 cm inside), with the thumb's tip within the closing's 6 mm of
 * its place, a pad and the clearance off the side. */
static void test_thick_cylinder_wrap(void **state)
{
    (void)state;
    v3 c = v3_make(0.2, 0, 0.06);
    hands_primitive cyl = {HANDS_PRIMITIVE_CYLINDER, {0.04, 0.12, 0}, xform_make(quat_identity(), c)};
    wrapped *w = wrap_of(&cyl);
    hands_body rest;
    hands_hand_state open;
    hands_hand_state_rest(w->m, &open);
    assert_int_equal(hands_body_of_hand(w->m, &open, NULL, &rest, NULL), HANDS_OK);
    const hands_shape *box = &rest.part[hands_body_find(&rest, HANDS_BODY_PALM, -1, -1)].shape;
    v3 axis_local = xform_apply(xform_inv(w->palm), c);
    assert_near(axis_local.x, box->pose.pos.x + box->half_extents.x + 0.02, 1e-9);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        assert_true(digit_distance(w->m, &w->s, &w->palm, &cyl, f) >= 0);
    hands_digit_pose thumb;
    assert_int_equal(hands_digit_fk(w->m, HANDS_THUMB, w->s.q, &w->palm, &thumb, NULL), HANDS_OK);
    double pad = hands_hand_model_spec(w->m)->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1];
    double off = hypot(thumb.tip.x - c.x, thumb.tip.y - c.y) - 0.04;
    print_message("thumb tip %.1f mm off the side\n", 1e3 * off);
    assert_true(fabs(off - (pad + CLEARANCE)) <= 0.006);
    hands_hand_model_destroy(w->m);
}

/* The thumb's place turned about the axis: on the side's circle (the radius and the offset),
 * a positive turn toward the palm (along the palm frame's z, which points from the object to
 * the palm); the wrap's own turn is one of the tried ones with the thumb's tip within the IK's
 * 6 mm of that place. With the palm facing along the axis (over an end) no turn but 0 is
 * defined. */
static void test_thumb_turn(void **state)
{
    (void)state;
    v3 c = v3_make(0.2, 0, 0.06);
    hands_primitive cyl = {HANDS_PRIMITIVE_CYLINDER, {0.04, 0.12, 0}, xform_make(quat_identity(), c)};
    wrapped *w = wrap_of(&cyl);
    v3 z = quat_rotate(w->palm.rot, v3_make(0, 0, 1)), at0, at;
    assert_int_equal(hands__wrap_thumb_point(w->m, &cyl, &w->palm, &w->s, 0.02, 0, &at0), 1);
    for (double turn = -1; turn <= 1.01; turn += 0.25) {
        assert_int_equal(hands__wrap_thumb_point(w->m, &cyl, &w->palm, &w->s, 0.02, turn, &at), 1);
        assert_near(hypot(at.x - c.x, at.y - c.y), 0.06, 1e-9);
        assert_near(at.z, at0.z, 1e-12); /* level with the knuckle whatever the turn */
        if (fabs(turn) > 1e-9)
            assert_true(turn * v3_dot(v3_sub(at, at0), z) > 0);
    }
    double turn = hands__plan_wrap_thumb(w->m, &w->sys, &cyl, NULL, &w->palm, CLEARANCE, &w->s);
    print_message("the wrap's thumb turned %.2f rad\n", turn);
    assert_true(fabs(turn) <= 1.05 + 1e-12 && fabs(turn * 20 / 7 - round(turn * 20 / 7)) < 1e-9); /* 0.35 rad steps */
    double pad = hands_hand_model_spec(w->m)->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1];
    hands_digit_pose thumb;
    assert_int_equal(hands__wrap_thumb_point(w->m, &cyl, &w->palm, &w->s, pad + CLEARANCE, turn, &at), 1);
    assert_int_equal(hands_digit_fk(w->m, HANDS_THUMB, w->s.q, &w->palm, &thumb, NULL), HANDS_OK);
    assert_true(test_dist(thumb.tip, at) <= 0.006);
    /* a box has no side to turn about: its thumb closes from rest (NAN), no place is given */
    hands_primitive box = {HANDS_PRIMITIVE_BLOCK, {0.06, 0.06, 0.12}, xform_make(quat_identity(), c)};
    hands_hand_state s = w->s;
    assert_true(isnan(hands__plan_wrap_thumb(w->m, &w->sys, &box, NULL, &w->palm, CLEARANCE, &s)));
    assert_int_equal(hands__wrap_thumb_point(w->m, &box, &w->palm, &w->s, 0.02, 0, &at), 0);
    /* over an end: the palm's back up the axis */
    hands_transform over = xform_make(quat_identity(), v3_make(0.15, 0, 0.2));
    assert_int_equal(hands__wrap_thumb_point(w->m, &cyl, &over, &w->s, 0.02, 0.35, &at), 0);
    assert_int_equal(hands__wrap_thumb_point(w->m, &cyl, &over, &w->s, 0.02, 0, &at), 1);
    hands_hand_model_destroy(w->m);
}

/* Around a ball the palm comes to half the clearance (its box's distance measured here by GJK
 * against the ball as a sphere shape), the fingers a fifth of the clearance from it. */
static void test_sphere_wrap(void **state)
{
    (void)state;
    hands_vec3 c = v3_make(0.2, 0, 0.05);
    hands_primitive ball = {HANDS_PRIMITIVE_SPHERE, {0.05, 0, 0}, xform_make(quat_identity(), c)};
    wrapped *w = wrap_of(&ball);
    hands_body b;
    assert_int_equal(hands_body_of_hand(w->m, &w->s, &w->palm, &b, NULL), HANDS_OK);
    hands_shape sphere = hands_shape_sphere(0.05, xform_make(quat_identity(), c));
    hands_convex_result r;
    assert_int_equal(hands_convex_query(&b.part[hands_body_find(&b, HANDS_BODY_PALM, -1, -1)].shape, &sphere, NULL, &r,
                                        NULL),
                     HANDS_OK);
    print_message("palm %.2f mm from the ball\n", 1e3 * r.distance);
    assert_near(r.distance, 0.5 * CLEARANCE, 1e-4);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) /* the fingers; the thumb as for the cylinder */
        assert_true(digit_distance(w->m, &w->s, &w->palm, &ball, f) >= 0.2 * CLEARANCE - 1e-9);
    hands_hand_model_destroy(w->m);
}

static void test_bad_input(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    static hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
    hands_primitive cyl = {HANDS_PRIMITIVE_CYLINDER, {0.03, 0.12, 0}, xform_make(quat_identity(), v3_make(0.2, 0, 0.06))};
    hands_hand_state s;
    hands_transform palm;
    v3 c = v3_make(0.2, 0, 0.06);
    /* the pinch along the palm side, a zero clearance, a bad primitive */
    assert_int_equal(hands_plan_wrap(m, &sys, &cyl, c, v3_make(-1, 0, 0), v3_make(-1, 0, 0), 0.01, &s, &palm, NULL),
                     HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_plan_wrap(m, &sys, &cyl, c, v3_make(0, 1, 0), v3_make(-1, 0, 0), 0, &s, &palm, NULL),
                     HANDS_ERR_INVALID_ARGUMENT);
    cyl.dims[0] = -1;
    assert_int_equal(hands_plan_wrap(m, &sys, &cyl, c, v3_make(0, 1, 0), v3_make(-1, 0, 0), 0.01, &s, &palm, NULL),
                     HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_plan_wrap(NULL, &sys, &cyl, c, v3_make(0, 1, 0), v3_make(-1, 0, 0), 0.01, &s, &palm, NULL),
                     HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_cylinder_wrap), cmocka_unit_test(test_thick_cylinder_wrap),
                                       cmocka_unit_test(test_thumb_turn), cmocka_unit_test(test_sphere_wrap),
                                       cmocka_unit_test(test_bad_input)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
