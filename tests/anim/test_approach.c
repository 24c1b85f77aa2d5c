/* The approach's pieces (motion_internal.h): the minimum-jerk profile (its values and its
 * symmetry worked out from the polynomial), the wrist path (its ends, its arc-length
 * parameter, flat in the plane of start, approach and grasp, through the approach position and
 * straight from there), the hand's schedule and the aperture. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "anim/motion_internal.h"
#include "core/vecmath.h"

static void test_minjerk(void **state)
{
    (void)state;
    assert_near(hands__minjerk(0), 0, 0);
    assert_near(hands__minjerk(1), 1, 1e-15);
    assert_near(hands__minjerk(0.5), 0.5, 1e-15);
    assert_near(hands__minjerk(0.25), 10 / 64.0 - 15 / 256.0 + 6 / 1024.0, 1e-15);
    for (int i = 0; i <= 20; i++) { /* symmetric about the middle, rising, flat at both ends */
        double t = i / 20.0;
        assert_near(hands__minjerk(t) + hands__minjerk(1 - t), 1, 1e-12);
        if (i > 0)
            assert_true(hands__minjerk(t) > hands__minjerk(t - 0.05));
    }
    assert_true(hands__minjerk(1e-3) < 1e-8);
    assert_near(hands__minjerk(-1), 0, 0);
    assert_near(hands__minjerk(2), 1, 0);
}

static void test_path(void **state)
{
    (void)state;
    v3 s = v3_make(-0.1, -0.2, 0.1), a = v3_make(0.05, -0.05, 0.12), g = v3_make(0.1, -0.02, 0.06);
    hands__path w;
    hands__path_make(&w, s, a, g);
    assert_near(test_dist(hands__path_at(&w, 0), s), 0, 1e-15);
    assert_near(test_dist(hands__path_at(&w, 1), g), 0, 1e-15);
    assert_near(w.length - w.curve, test_dist(a, g), 1e-15);
    assert_near(test_dist(hands__path_at(&w, w.curve / w.length), a), 0, 1e-9);
    v3 n = v3_normalize_or(v3_cross(v3_sub(a, s), v3_sub(g, s)), v3_make(0, 0, 0));
    double chord = 0, step = w.length / 200;
    v3 prev = s;
    for (int i = 1; i <= 200; i++) {
        v3 p = hands__path_at(&w, i / 200.0);
        assert_near(v3_dot(v3_sub(p, s), n), 0, 1e-12);           /* flat: straight seen edge-on */
        assert_near(test_dist(p, prev), step, 0.03 * step);        /* the parameter is arc length */
        chord = fmax(chord, v3_norm(v3_cross(v3_sub(p, s), v3_normalize_or(v3_sub(g, s), n))));
        if (i / 200.0 > w.curve / w.length + 1e-9) {              /* straight from the approach on */
            v3 d = v3_normalize_or(v3_sub(g, a), n);
            assert_near(v3_norm(v3_cross(v3_sub(p, a), d)), 0, 1e-9);
        }
        prev = p;
    }
    assert_true(chord > 0.01); /* curved seen from the side */
}

static void test_schedule(void **state)
{
    (void)state;
    hands__schedule s;
    memset(&s, 0, sizeof s);
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        s.start.q[j] = 0.1, s.peak.q[j] = -0.2, s.preshape.q[j] = 0.05;
    hands_hand_state h;
    hands__hand_schedule(&s, 0, &h);
    assert_near(h.q[3], 0.1, 1e-15);
    hands__hand_schedule(&s, HANDS__PEAK_AT, &h);
    assert_near(h.q[3], -0.2, 1e-15);
    hands__hand_schedule(&s, 1, &h);
    assert_near(h.q[3], 0.05, 1e-15);
    hands__hand_schedule(&s, HANDS__PRESHAPED_AT, &h); /* preshaped before the end */
    assert_near(h.q[3], 0.05, 1e-15);
    hands__hand_schedule(&s, 0.35, &h); /* half way to the peak in time: half way in angle */
    assert_near(h.q[3], 0.1 - 0.3 * 0.5, 1e-12);
}

static void test_aperture(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state s;
    hands_hand_state_rest(m, &s);
    hands_digit_pose t, f;
    hands_digit_fk(m, HANDS_THUMB, s.q, NULL, &t, NULL);
    hands_digit_fk(m, HANDS_INDEX, s.q + hands_finger_offset(HANDS_INDEX), NULL, &f, NULL);
    assert_near(hands__aperture(m, &s, HANDS_INDEX), test_dist(t.tip, f.tip), 1e-15);
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_minjerk), cmocka_unit_test(test_path),
                                       cmocka_unit_test(test_schedule), cmocka_unit_test(test_aperture)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
