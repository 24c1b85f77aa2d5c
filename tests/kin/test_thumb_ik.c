/* Thumb IK: round trips, limits, clamping, bad input, the pad direction, the secondary goal,
 * and opposition (the thumb reaching the fingertips). */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "hands/hand.h"

#define PI 3.14159265358979323846

static void check_solution(const hands_hand_model *m, const double *s, const hands_ik_result *r, hands_vec3 t)
{
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[HANDS_THUMB];
    for (int j = 0; j < 5; j++) {
        assert_true(isfinite(s[j]));
        assert_true(s[j] >= d->lower[j] && s[j] <= d->upper[j]);
    }
    hands_digit_pose p;
    hands_digit_fk(m, HANDS_THUMB, s, NULL, &p, NULL);
    assert_near(test_dist(p.tip, r->tip), 0, 1e-12);
    assert_near(r->error, test_dist(r->tip, t), 1e-12);
}

/* Random angles in `lo..hi`, FK, IK from the rest posture. */
static void round_trips(hands_side side, const double *lo, const double *hi, int n, uint64_t seed)
{
    hands_hand_model *m = test_hand_model(side);
    test_rng rng;
    test_rng_seed(&rng, seed);
    double worst = 0;
    for (int k = 0; k < n; k++) {
        double q[5];
        for (int j = 0; j < 5; j++)
            q[j] = test_rng_uniform(&rng, lo[j], hi[j]);
        hands_digit_pose p;
        hands_digit_fk(m, HANDS_THUMB, q, NULL, &p, NULL);
        double s[5];
        hands_ik_result r;
        assert_int_equal(hands_thumb_ik(m, p.tip, NULL, NULL, s, &r, NULL), HANDS_OK);
        if (r.status != HANDS_IK_REACHED)
            print_error("missed q = %g %g %g %g %g by %g m\n", q[0], q[1], q[2], q[3], q[4], r.error);
        assert_int_equal(r.status, HANDS_IK_REACHED);
        check_solution(m, s, &r, p.tip);
        worst = fmax(worst, r.error);
    }
    assert_true(worst <= 1e-5);
    hands_hand_model_destroy(m);
}

static void test_round_trips_contract_ranges(void **state)
{
    (void)state;
    double lo[5] = {-0.2, 0.1, 0, 0, 0}, hi[5] = {0.6, 0.6, 0.5, 0.5, 0.6};
    round_trips(HANDS_RIGHT, lo, hi, 10000, 1);
    round_trips(HANDS_LEFT, lo, hi, 1000, 2);
}

static void test_round_trips_full_limits(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[HANDS_THUMB];
    round_trips(HANDS_RIGHT, d->lower, d->upper, 3000, 3);
    hands_hand_model_destroy(m);
}

/* Out of reach: clamped, inside the limits, never nearer than the reach allows, and about as
 * near as the best of a dense random sample of the joint box. */
static void test_clamped(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[HANDS_THUMB];
    double reach = hands_digit_reach(m, HANDS_THUMB);
    hands_vec3 cmc = d->base.pos;
    hands_vec3 targets[4] = {{cmc.x + 0.2, cmc.y + 0.1, cmc.z}, {cmc.x, cmc.y + 0.25, cmc.z},
                             {cmc.x + 0.05, cmc.y - 0.2, cmc.z - 0.1}, {cmc.x - 0.2, cmc.y, cmc.z + 0.1}};
    test_rng rng;
    test_rng_seed(&rng, 11);
    for (int k = 0; k < 4; k++) {
        double s[5];
        hands_ik_result r;
        assert_int_equal(hands_thumb_ik(m, targets[k], NULL, NULL, s, &r, NULL), HANDS_OK);
        assert_int_equal(r.status, HANDS_IK_CLAMPED);
        check_solution(m, s, &r, targets[k]);
        assert_true(r.error >= test_dist(targets[k], cmc) - reach - 1e-9);
        double best = INFINITY;
        for (int i = 0; i < 100000; i++) {
            double q[5];
            for (int j = 0; j < 5; j++)
                q[j] = test_rng_uniform(&rng, d->lower[j], d->upper[j]);
            hands_digit_pose p;
            hands_digit_fk(m, HANDS_THUMB, q, NULL, &p, NULL);
            best = fmin(best, test_dist(p.tip, targets[k]));
        }
        if (r.error > best + 1e-3)
            print_error("target %d: ik %.5f m, sampled %.5f m\n", k, r.error, best);
        assert_true(r.error <= best + 1e-3);
    }
    hands_hand_model_destroy(m);
}

static void test_bad_input(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double s[5], start[5] = {0, NAN, 0, 0, 0};
    hands_ik_result r;
    hands_error err;
    hands_vec3 ok = {0.1, 0.02, -0.05};
    assert_int_equal(hands_thumb_ik(m, (hands_vec3){NAN, 0, 0}, NULL, NULL, s, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "not finite"));
    assert_int_equal(hands_thumb_ik(m, (hands_vec3){0, -INFINITY, 0}, NULL, NULL, s, &r, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_thumb_ik(m, ok, start, NULL, s, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "q2"));
    hands_thumb_ik_options o = hands_thumb_ik_options_defaults();
    o.use_direction = 1;
    o.direction = (hands_vec3){0, 0, 0};
    assert_int_equal(hands_thumb_ik(m, ok, NULL, &o, s, &r, NULL), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_thumb_ik_options_defaults();
    o.max_iterations = 0;
    assert_int_equal(hands_thumb_ik(m, ok, NULL, &o, s, &r, NULL), HANDS_ERR_INVALID_ARGUMENT);
    /* a start outside the limits is clamped in, and odd targets give finite answers */
    double wild[5] = {9, -9, 9, -9, 9};
    hands_vec3 odd[2] = {hands_hand_model_spec(m)->digit[HANDS_THUMB].base.pos, {1e6, 1e6, -1e6}};
    for (int k = 0; k < 2; k++) {
        assert_int_equal(hands_thumb_ik(m, odd[k], wild, NULL, s, &r, NULL), HANDS_OK);
        check_solution(m, s, &r, odd[k]);
        assert_int_equal(r.status, HANDS_IK_CLAMPED);
    }
    hands_hand_model_destroy(m);
}

/* With a pad direction that a real posture has, the solver finds the position and that
 * direction; the position alone decides "reached". */
static void test_pad_direction(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    test_rng rng;
    test_rng_seed(&rng, 21);
    int aligned = 0, n = 300;
    double lo[5] = {-0.2, 0.1, 0, 0, 0}, hi[5] = {0.6, 0.6, 0.5, 0.5, 0.6};
    for (int k = 0; k < n; k++) {
        double q[5];
        for (int j = 0; j < 5; j++)
            q[j] = test_rng_uniform(&rng, lo[j], hi[j]);
        hands_digit_pose p;
        hands_digit_fk(m, HANDS_THUMB, q, NULL, &p, NULL);
        hands_thumb_ik_options o = hands_thumb_ik_options_defaults();
        o.use_direction = 1;
        o.direction = (hands_vec3){3 * p.pad_normal.x, 3 * p.pad_normal.y, 3 * p.pad_normal.z}; /* any length */
        double s[5];
        hands_ik_result r;
        assert_int_equal(hands_thumb_ik(m, p.tip, NULL, &o, s, &r, NULL), HANDS_OK);
        assert_int_equal(r.status, HANDS_IK_REACHED);
        check_solution(m, s, &r, p.tip);
        hands_digit_pose got;
        hands_digit_fk(m, HANDS_THUMB, s, NULL, &got, NULL);
        double c = got.pad_normal.x * p.pad_normal.x + got.pad_normal.y * p.pad_normal.y + got.pad_normal.z * p.pad_normal.z;
        assert_near(acos(fmin(1.0, c)), r.direction_error, 1e-7);
        aligned += r.direction_error < 2e-3;
    }
    assert_true(aligned >= n * 95 / 100);
    hands_hand_model_destroy(m);
}

/* The null-space goal pulls the posture toward q1 = q3, q5 = 7/5 q4 (hand.h) along the way
 * from a start far off that goal. */
static double goal_deviation(const double *q)
{
    return fabs(q[0] - q[2]) + fabs(q[4] - 1.4 * q[3]);
}

static void test_secondary_goal(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    test_rng rng;
    test_rng_seed(&rng, 31);
    double with = 0, without = 0;
    for (int k = 0; k < 300; k++) {
        double q[5] = {test_rng_uniform(&rng, -0.2, 0.8), test_rng_uniform(&rng, -0.2, 0.6), 0,
                       test_rng_uniform(&rng, 0, 0.6), 0};
        q[2] = q[0] + test_rng_uniform(&rng, -0.1, 0.1); /* near the goal */
        q[4] = 1.4 * q[3];
        hands_digit_pose p;
        hands_digit_fk(m, HANDS_THUMB, q, NULL, &p, NULL);
        hands_thumb_ik_options o = hands_thumb_ik_options_defaults();
        double s[5], start[5] = {0.2, 0.2, 0.6, 0.1, 0.6};
        hands_ik_result r;
        hands_thumb_ik(m, p.tip, start, &o, s, &r, NULL);
        assert_int_equal(r.status, HANDS_IK_REACHED);
        with += goal_deviation(s);
        o.null_gain = 0;
        hands_thumb_ik(m, p.tip, start, &o, s, &r, NULL);
        assert_int_equal(r.status, HANDS_IK_REACHED);
        without += goal_deviation(s);
    }
    print_message("goal deviation with the null-space goal %.4f, without %.4f\n", with / 300, without / 300);
    assert_true(with < 0.8 * without);
    hands_hand_model_destroy(m);
}

/* Opposition: the thumb tip touches each fingertip of a partly flexed finger: it reaches the
 * point one thumb-pad + finger-pad radius in front of the finger pad (the two pads' spheres
 * touch), as the pinches pinch-TI .. pinch-TL will need. */
static void test_opposition(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_hand_spec *s = hands_hand_model_spec(m);
    double flex[4] = {0.5, 0.75, 1.0, 1.25};
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        int touched = 0;
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++) {
                double q[4] = {0, flex[a], flex[b], 0};
                hands_finger_apply_coupling(m, (hands_finger)f, q);
                hands_digit_pose p;
                hands_digit_fk(m, (hands_finger)f, q, NULL, &p, NULL);
                double rr = s->digit[f].radius[3] + s->digit[HANDS_THUMB].radius[4];
                hands_vec3 t = {p.tip.x + rr * p.pad_normal.x, p.tip.y + rr * p.pad_normal.y,
                                p.tip.z + rr * p.pad_normal.z};
                double qt[5];
                hands_ik_result r;
                hands_thumb_ik(m, t, NULL, NULL, qt, &r, NULL);
                touched += r.status == HANDS_IK_REACHED;
                if (f == HANDS_LITTLE && a == 1 && b == 1) /* a moderately flexed little finger */
                    assert_int_equal(r.status, HANDS_IK_REACHED);
            }
        if (touched < 2)
            print_error("%s: the thumb touched only %d of 16 flexed postures\n", hands_finger_name((hands_finger)f), touched);
        assert_true(touched >= 2);
    }
    hands_hand_model_destroy(m);
}

/* The thumb IK allocates nothing, with or without a pad direction. */
static void test_no_allocation(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_thumb_ik_options o = hands_thumb_ik_options_defaults();
    o.use_direction = 1;
    o.direction = (hands_vec3){0, -1, 0};
    double q[5];
    hands_ik_result r;
    assert_no_allocation({
        for (int i = 0; i < 200; i++) {
            hands_vec3 t = {0.08 + 0.0001 * i, 0.01, -0.04};
            assert_int_equal(hands_thumb_ik(m, t, NULL, i % 2 ? &o : NULL, q, &r, NULL), HANDS_OK);
        }
    });
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trips_contract_ranges), cmocka_unit_test(test_round_trips_full_limits),
        cmocka_unit_test(test_clamped),                     cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_pad_direction),               cmocka_unit_test(test_secondary_goal),
        cmocka_unit_test(test_opposition),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
