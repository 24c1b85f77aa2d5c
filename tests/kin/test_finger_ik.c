/* Finger IK: round trips, clamping to the nearest reachable point (against brute force), bad
 * input, other couplings and the left hand. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "hands/hand.h"

static void check_solution(const hands_hand_model *m, hands_finger f, const double *s, const hands_ik_result *r,
                           hands_vec3 target)
{
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    for (int j = 0; j < 4; j++) {
        assert_true(isfinite(s[j]));
        assert_true(s[j] >= d->lower[j] && s[j] <= d->upper[j]);
    }
    assert_near(s[3], hands_coupling_eval(&d->coupling, s[2], NULL), 1e-12);
    hands_digit_pose p;
    hands_digit_fk(m, f, s, NULL, &p, NULL);
    assert_near(test_dist(p.tip, r->tip), 0, 1e-12);          /* the reported tip is the FK tip */
    assert_near(r->error, test_dist(r->tip, target), 1e-12);   /* and the error its distance */
}

static void round_trips(hands_side side, int n)
{
    hands_hand_model *m = test_hand_model(side);
    test_rng rng;
    test_rng_seed(&rng, 42 + side);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
        double worst = 0;
        for (int k = 0; k < n; k++) {
            double q[4];
            for (int j = 0; j < 3; j++)
                q[j] = test_rng_uniform(&rng, d->lower[j], d->upper[j]);
            hands_finger_apply_coupling(m, (hands_finger)f, q);
            hands_digit_pose p;
            hands_digit_fk(m, (hands_finger)f, q, NULL, &p, NULL);
            double s[4];
            hands_ik_result r;
            assert_int_equal(hands_finger_ik(m, (hands_finger)f, p.tip, s, &r, NULL), HANDS_OK);
            assert_int_equal(r.status, HANDS_IK_REACHED);
            check_solution(m, (hands_finger)f, s, &r, p.tip);
            worst = fmax(worst, r.error);
        }
        assert_true(worst <= 1e-6);
        assert_true(worst <= 1e-12); /* what the method actually achieves */
    }
    hands_hand_model_destroy(m);
}

static void test_round_trips_right(void **state)
{
    (void)state;
    round_trips(HANDS_RIGHT, 10000);
}

static void test_round_trips_left(void **state)
{
    (void)state;
    round_trips(HANDS_LEFT, 2000);
}

/* The smallest distance from target to FK over a dense grid of the joint box. */
static double brute_force(const hands_hand_model *m, hands_finger f, hands_vec3 target)
{
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    enum { G1 = 15, G2 = 61, G3 = 61 };
    double best = INFINITY;
    for (int a = 0; a < G1; a++)
        for (int b = 0; b < G2; b++)
            for (int c = 0; c < G3; c++) {
                double q[4] = {d->lower[0] + (d->upper[0] - d->lower[0]) * a / (G1 - 1),
                               d->lower[1] + (d->upper[1] - d->lower[1]) * b / (G2 - 1),
                               d->lower[2] + (d->upper[2] - d->lower[2]) * c / (G3 - 1), 0};
                hands_finger_apply_coupling(m, f, q);
                hands_digit_pose p;
                hands_digit_fk(m, f, q, NULL, &p, NULL);
                best = fmin(best, test_dist(p.tip, target));
            }
    return best;
}

/* Unreachable targets: too far, too near (inside the curled finger), behind the abduction
 * limits, above the back of the hand. The result is the nearest reachable point: never worse
 * than the best point of a dense grid over the joint box. */
static void test_clamped_is_nearest(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    test_rng rng;
    test_rng_seed(&rng, 7);
    int clamped = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        hands_vec3 mcp = hands_hand_model_spec(m)->digit[f].base.pos;
        hands_vec3 fixed[4] = {
            {mcp.x + 0.15, mcp.y, mcp.z},            /* too far, straight ahead */
            {mcp.x + 0.005, mcp.y, mcp.z - 0.005},   /* too near the MCP */
            {mcp.x + 0.03, mcp.y + 0.06, mcp.z - 0.02}, /* far beyond the abduction limit */
            {mcp.x + 0.03, mcp.y, mcp.z + 0.05},     /* above the back of the hand */
        };
        for (int k = 0; k < 10; k++) {
            hands_vec3 t = k < 4 ? fixed[k]
                                 : (hands_vec3){mcp.x + test_rng_uniform(&rng, -0.1, 0.15),
                                                mcp.y + test_rng_uniform(&rng, -0.1, 0.1),
                                                mcp.z + test_rng_uniform(&rng, -0.12, 0.08)};
            double s[4];
            hands_ik_result r;
            assert_int_equal(hands_finger_ik(m, (hands_finger)f, t, s, &r, NULL), HANDS_OK);
            check_solution(m, (hands_finger)f, s, &r, t);
            double bf = brute_force(m, (hands_finger)f, t);
            if (r.error > bf + 1e-9)
                print_error("%s target %d: ik %.9f m, grid %.9f m\n", hands_finger_name((hands_finger)f), k, r.error, bf);
            assert_true(r.error <= bf + 1e-9);
            if (k < 4)
                assert_int_equal(r.status, HANDS_IK_CLAMPED);
            clamped += r.status == HANDS_IK_CLAMPED;
            assert_true(r.status == HANDS_IK_CLAMPED ? r.error > 1e-9 : r.error <= 1e-9);
        }
    }
    assert_true(clamped >= 16);
    hands_hand_model_destroy(m);
}

static void test_bad_input(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double s[5];
    hands_ik_result r;
    hands_error err;
    hands_vec3 bad[3] = {{NAN, 0, 0}, {0, INFINITY, 0}, {0.1, 0, -INFINITY}};
    for (int k = 0; k < 3; k++) {
        assert_int_equal(hands_finger_ik(m, HANDS_INDEX, bad[k], s, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
        assert_non_null(strstr(err.message, "not finite"));
    }
    hands_vec3 ok = {0.12, 0.02, -0.03};
    assert_int_equal(hands_finger_ik(m, HANDS_THUMB, ok, s, &r, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_finger_ik(m, (hands_finger)9, ok, s, &r, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_finger_ik(m, HANDS_INDEX, ok, s, NULL, NULL), HANDS_OK); /* result optional */
    /* the origin of frame 0 itself, and far away points: finite answers */
    hands_vec3 odd[3] = {hands_hand_model_spec(m)->digit[HANDS_RING].base.pos, {1e6, -1e6, 1e6}, {0, 0, 0}};
    for (int k = 0; k < 3; k++) {
        assert_int_equal(hands_finger_ik(m, HANDS_RING, odd[k], s, &r, NULL), HANDS_OK);
        for (int j = 0; j < 4; j++)
            assert_true(isfinite(s[j]));
        assert_true(isfinite(r.error));
        assert_int_equal(r.status, HANDS_IK_CLAMPED);
    }
    hands_hand_model_destroy(m);
}

/* The measured, non-linear DIP-PIP relation plugs in as a table; the IK needs no change. */
static void test_table_coupling(void **state)
{
    (void)state;
    hands_hand_spec spec;
    hands_hand_spec_default(NULL, &spec, NULL);
    hands_coupling c;
    memset(&c, 0, sizeof c);
    c.kind = HANDS_COUPLING_TABLE;
    double x[5] = {0, 0.4, 0.9, 1.4, 1.75}, y[5] = {0, 0.1, 0.45, 0.95, 1.1};
    c.count = 5;
    memcpy(c.q3, x, sizeof x);
    memcpy(c.q4, y, sizeof y);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        spec.digit[f].coupling = c;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create_from_spec(&spec, &m, NULL), HANDS_OK);
    test_rng rng;
    test_rng_seed(&rng, 5);
    for (int k = 0; k < 2000; k++) {
        hands_finger f = (hands_finger)(HANDS_INDEX + k % 4);
        double q[4] = {test_rng_uniform(&rng, -0.3, 0.3), test_rng_uniform(&rng, -0.3, 1.5),
                       test_rng_uniform(&rng, 0, 1.75), 0};
        hands_finger_apply_coupling(m, f, q);
        hands_digit_pose p;
        hands_digit_fk(m, f, q, NULL, &p, NULL);
        double s[4];
        hands_ik_result r;
        hands_finger_ik(m, f, p.tip, s, &r, NULL);
        assert_int_equal(r.status, HANDS_IK_REACHED);
        assert_true(r.error <= 1e-9);
        assert_near(s[2], q[2], 1e-7);
        check_solution(m, f, s, &r, p.tip);
    }
    hands_hand_model_destroy(m);
}

/* The finger IK allocates nothing. */
static void test_no_allocation(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double q[4];
    hands_ik_result r;
    assert_no_allocation({
        for (int i = 0; i < 200; i++) {
            hands_vec3 t = {0.12 + 0.0001 * i, 0.02, -0.04};
            assert_int_equal(hands_finger_ik(m, HANDS_INDEX, t, q, &r, NULL), HANDS_OK);
        }
    });
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trips_right), cmocka_unit_test(test_round_trips_left),
        cmocka_unit_test(test_clamped_is_nearest), cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_table_coupling),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
