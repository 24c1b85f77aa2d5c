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

/* Around a ball the palm comes to half the clearance (its box's distance measured here by GJK
 * against the ball as a sphere shape), the fingers a fifth of the clearance from it. */
static void test_sphere_wrap(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    static hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
    hands_vec3 c = v3_make(0.2, 0, 0.05);
    hands_primitive ball = {HANDS_PRIMITIVE_SPHERE, {0.05, 0, 0}, xform_make(quat_identity(), c)};
    hands_hand_state s;
    hands_transform palm;
    const double clearance = 0.015;
    assert_int_equal(hands_plan_wrap(m, &sys, &ball, c, v3_make(0, 1, 0), v3_make(-1, 0, 0), clearance, &s, &palm, NULL),
                     HANDS_OK);
    hands_body b;
    assert_int_equal(hands_body_of_hand(m, &s, &palm, &b, NULL), HANDS_OK);
    hands_shape sphere = hands_shape_sphere(0.05, xform_make(quat_identity(), c));
    hands_convex_result r;
    assert_int_equal(hands_convex_query(&b.part[hands_body_find(&b, HANDS_BODY_PALM, -1, -1)].shape, &sphere, NULL, &r,
                                        NULL),
                     HANDS_OK);
    print_message("palm %.2f mm from the ball\n", 1e3 * r.distance);
    assert_near(r.distance, 0.5 * clearance, 1e-4);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) /* the fingers; the thumb as for the cylinder */
        assert_true(digit_distance(m, &s, &palm, &ball, f) >= 0.2 * clearance - 1e-9);
    hands_hand_model_destroy(m);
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
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_cylinder_wrap), cmocka_unit_test(test_sphere_wrap),
                                       cmocka_unit_test(test_bad_input)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
