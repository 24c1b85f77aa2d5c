#include "testutil.h"

#include <math.h>
#include <pthread.h>
#include <string.h>

#include "hands/arm.h"

#define PI 3.14159265358979323846

typedef struct fixture {
    hands_arm_model *m;
    hands_arm_ik_workspace *ws;
} fixture;

static fixture setup_params(const hands_arm_params *p)
{
    fixture f;
    assert_int_equal(hands_arm_model_create(p, &f.m, NULL), HANDS_OK);
    assert_int_equal(hands_arm_ik_workspace_create(&f.ws, NULL), HANDS_OK);
    return f;
}

static fixture setup_default(void)
{
    hands_arm_params p = hands_arm_params_defaults();
    return setup_params(&p);
}

static void teardown(fixture *f)
{
    hands_arm_ik_workspace_destroy(f->ws);
    hands_arm_model_destroy(f->m);
}

static double v3_dist_(hands_vec3 a, hands_vec3 b)
{
    return sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

static double angle_between(hands_quat a, hands_quat b)
{
    double d = fabs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z);
    return 2 * acos(d > 1 ? 1 : d);
}

static void random_q(const hands_arm_model *m, test_rng *rng, double *q)
{
    const hands_arm_params *p = hands_arm_model_params(m);
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        q[j] = test_rng_uniform(rng, p->lower[j], p->upper[j]);
}

/* FK of random in-limit angles -> IK -> FK again: the palm must come back. */
static void round_trips(fixture *f, int n, uint64_t seed)
{
    test_rng rng;
    test_rng_seed(&rng, seed);
    double worst_p = 0, worst_a = 0;
    for (int k = 0; k < n; k++) {
        double q[7];
        random_q(f->m, &rng, q);
        hands_arm_pose want, got;
        hands_arm_fk(f->m, q, &want, NULL);
        hands_arm_ik_result r;
        assert_int_equal(hands_arm_ik_solve(f->m, f->ws, &want.palm, NULL, &r, NULL), HANDS_OK);
        if (r.status != HANDS_ARM_IK_REACHED)
            fail_msg("target %d not reached: %g m, %g rad", k, r.position_error, r.angle_error);
        assert_true(hands_arm_within_limits(f->m, r.q));
        /* the reported errors are the true ones */
        hands_arm_fk(f->m, r.q, &got, NULL);
        double pe = sqrt(pow(got.palm.pos.x - want.palm.pos.x, 2) + pow(got.palm.pos.y - want.palm.pos.y, 2) +
                         pow(got.palm.pos.z - want.palm.pos.z, 2));
        double ae = angle_between(got.palm.rot, want.palm.rot);
        assert_true(pe <= 1e-5);
        assert_true(ae <= 1e-4);
        assert_near(r.position_error, pe, 1e-9);
        assert_near(r.angle_error, ae, 1e-6);
        assert_near(r.palm.pos.x, got.palm.pos.x, 1e-12);
        worst_p = fmax(worst_p, pe), worst_a = fmax(worst_a, ae);
    }
    print_message("%d round trips: worst %.3g m, %.3g rad\n", n, worst_p, worst_a);
}

static void test_round_trips_right(void **state)
{
    (void)state;
    fixture f = setup_default();
    round_trips(&f, 10000, 21);
    teardown(&f);
}

static void test_round_trips_left_and_turned_shoulder(void **state)
{
    (void)state;
    hands_arm_params p = hands_arm_params_defaults();
    p.side = HANDS_ARM_LEFT;
    p.shoulder = hands_arm_default_shoulder(HANDS_ARM_LEFT);
    fixture f = setup_params(&p);
    round_trips(&f, 2000, 22);
    teardown(&f);
    p = hands_arm_params_defaults();
    p.stature = 1.55;
    double h = 0.5 * 0.7; /* 0.7 rad about the axis (1, 2, 2) / 3 */
    p.shoulder.rot = (hands_quat){cos(h), sin(h) / 3, 2 * sin(h) / 3, 2 * sin(h) / 3};
    p.shoulder.pos = (hands_vec3){0.5, -1, 2};
    f = setup_params(&p);
    round_trips(&f, 2000, 23);
    teardown(&f);
}

/* The rest posture's own palm pose is solved by the rest posture itself (the natural choice). */
static void test_rest_pose_comes_back(void **state)
{
    (void)state;
    fixture f = setup_default();
    const hands_arm_params *p = hands_arm_model_params(f.m);
    hands_arm_pose ps;
    hands_arm_fk(f.m, p->rest, &ps, NULL);
    hands_arm_ik_result r;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &ps.palm, NULL, &r, NULL), HANDS_OK);
    assert_int_equal(r.status, HANDS_ARM_IK_REACHED);
    for (int j = 0; j < 7; j++)
        assert_near(r.q[j], p->rest[j], 5e-3);
    teardown(&f);
}

/* Among the arm's self-motions the IK picks one at least as near the rest posture as the
 * angles that made the target (they are one candidate of the swivel search). */
static void test_prefers_the_natural_swivel(void **state)
{
    (void)state;
    fixture f = setup_default();
    const hands_arm_params *p = hands_arm_model_params(f.m);
    test_rng rng;
    test_rng_seed(&rng, 24);
    int nearer = 0, n = 2000;
    for (int k = 0; k < n; k++) {
        double q[7], d0 = 0, d1 = 0;
        random_q(f.m, &rng, q);
        hands_arm_pose ps;
        hands_arm_fk(f.m, q, &ps, NULL);
        hands_arm_ik_result r;
        hands_arm_ik_solve(f.m, f.ws, &ps.palm, NULL, &r, NULL);
        for (int j = 0; j < 7; j++)
            d0 += pow(q[j] - p->rest[j], 2), d1 += pow(r.q[j] - p->rest[j], 2);
        nearer += d1 <= d0 + 1e-3; /* the swivel search stops at a bracket of ~0.01 rad */
    }
    print_message("nearer to rest than the generating angles: %d of %d\n", nearer, n);
    assert_true(nearer >= n * 98 / 100);
    teardown(&f);
}

/* Beyond reach: the nearest pose is the straight arm pointing at the target. */
static void test_too_far_is_clamped(void **state)
{
    (void)state;
    fixture f = setup_default();
    /* 1 m straight ahead of the shoulder (-0.30, -0.15, 0.30), palm X forward, thumb up */
    hands_transform t = {{cos(PI / 4), sin(PI / 4), 0, 0}, {0.70, -0.15, 0.30}};
    hands_arm_ik_result r;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, NULL, &r, NULL), HANDS_OK);
    assert_int_equal(r.status, HANDS_ARM_IK_CLAMPED);
    assert_string_equal(hands_arm_ik_status_name(r.status), "clamped");
    assert_near(r.position_error, 1.0 - 0.581, 1e-4);
    assert_true(r.angle_error < 1e-3);
    assert_true(r.q[HANDS_ARM_ELBOW_FLEXION] < 0.02);
    assert_true(hands_arm_within_limits(f.m, r.q));
    assert_near(r.palm.pos.x, -0.30 + 0.581, 1e-4);
    /* far away in any direction, even at the shoulder itself: finite, within limits */
    hands_transform far[3] = {{{1, 0, 0, 0}, {50, -30, 20}}, {{1, 0, 0, 0}, {-0.30, -0.15, 0.30}},
                              {{0, 1, 0, 0}, {-0.30, -0.15, -5}}};
    for (int i = 0; i < 3; i++) {
        assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &far[i], NULL, &r, NULL), HANDS_OK);
        assert_int_equal(r.status, HANDS_ARM_IK_CLAMPED);
        assert_true(isfinite(r.position_error) && isfinite(r.angle_error));
        for (int j = 0; j < 7; j++)
            assert_true(isfinite(r.q[j]));
        assert_true(hands_arm_within_limits(f.m, r.q));
    }
    teardown(&f);
}

/* Reachable position, impossible orientation: at full reach the forearm points at the target
 * and the palm cannot point back along it (the wrist bends at most 80 deg). */
static void test_impossible_orientation_is_clamped(void **state)
{
    (void)state;
    fixture f = setup_default();
    /* 0.58 m ahead (just inside reach); palm X backward: 180 deg about Z from "X forward" */
    hands_transform t = {{0, 0, 0, 1}, {-0.30 + 0.58, -0.15, 0.30}};
    hands_arm_ik_result r;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, NULL, &r, NULL), HANDS_OK);
    assert_int_equal(r.status, HANDS_ARM_IK_CLAMPED);
    print_message("impossible orientation: %g m, %g rad\n", r.position_error, r.angle_error);
    assert_true(r.angle_error > 0.5);
    assert_true(isfinite(r.position_error) && r.position_error < 0.2);
    assert_true(hands_arm_within_limits(f.m, r.q));
    hands_arm_pose ps;
    hands_arm_fk(f.m, r.q, &ps, NULL);
    assert_near(angle_between(ps.palm.rot, r.palm.rot), 0, 1e-9);
    /* without the extra starts an unreachable pose costs one solve: the first start's
     * iterations alone, at most max_iterations, where the default tries three */
    hands_arm_ik_options o = hands_arm_ik_options_defaults();
    o.extra_starts = 0;
    hands_arm_ik_result one;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, &o, &one, NULL), HANDS_OK);
    assert_int_equal(one.status, HANDS_ARM_IK_CLAMPED);
    assert_true(one.iterations <= o.max_iterations);
    assert_true(one.iterations < r.iterations);
    teardown(&f);
}

static void test_bad_input_is_an_error(void **state)
{
    (void)state;
    fixture f = setup_default();
    hands_arm_ik_result r;
    hands_error e;
    hands_transform t = {{1, 0, 0, 0}, {0, 0, NAN}};
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, NULL, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "position"));
    t.pos.z = INFINITY;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, NULL, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    t.pos.z = 0;
    t.rot.x = NAN;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, NULL, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "orientation"));
    t.rot = (hands_quat){0, 0, 0, 0};
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, NULL, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "unit"));
    t.rot = (hands_quat){1.0004, 0, 0, 0}; /* rounding slack is normalised away */
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, NULL, &r, &e), HANDS_OK);
    assert_int_equal(hands_arm_ik_solve(NULL, f.ws, &t, NULL, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_arm_ik_solve(f.m, NULL, &t, NULL, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    hands_arm_ik_options o = hands_arm_ik_options_defaults();
    o.swivel_samples = 2;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, &o, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "swivel_samples"));
    o = hands_arm_ik_options_defaults();
    o.damping = -1;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, &o, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_arm_ik_options_defaults();
    o.extra_starts = 3;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, &o, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "extra_starts"));
    double start[7] = {0, 0, 0, NAN, 0, 0, 0};
    o = hands_arm_ik_options_defaults();
    o.start = start;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &t, &o, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "elbow-flexion"));
    hands_arm_ik_workspace_destroy(NULL);
    teardown(&f);
}

/* Damped least squares alone, from the rest posture, on targets near it. */
static void test_dls_alone_from_rest(void **state)
{
    (void)state;
    fixture f = setup_default();
    const hands_arm_params *p = hands_arm_model_params(f.m);
    hands_arm_ik_options o = hands_arm_ik_options_defaults();
    o.analytic_seed = 0;
    test_rng rng;
    test_rng_seed(&rng, 25);
    for (int k = 0; k < 200; k++) {
        double q[7];
        for (int j = 0; j < 7; j++)
            q[j] = fmin(fmax(p->rest[j] + test_rng_uniform(&rng, -0.3, 0.3), p->lower[j]), p->upper[j]);
        hands_arm_pose ps;
        hands_arm_fk(f.m, q, &ps, NULL);
        hands_arm_ik_result r;
        assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &ps.palm, &o, &r, NULL), HANDS_OK);
        assert_int_equal(r.status, HANDS_ARM_IK_REACHED);
        assert_true(r.iterations > 0);
        assert_true(hands_arm_within_limits(f.m, r.q));
    }
    /* with no iterations allowed, the start is returned as it is */
    o.max_iterations = 0;
    hands_transform t = {{1, 0, 0, 0}, {0, 0, 0}};
    hands_arm_ik_result r;
    hands_arm_ik_solve(f.m, f.ws, &t, &o, &r, NULL);
    for (int j = 0; j < 7; j++)
        assert_near(r.q[j], p->rest[j], 0);
    teardown(&f);
}

/* A joint pinned at its limit: tighten wrist deviation to [0, 0.001] and ask for a pose that
 * needs ulnar deviation; the others must make up what they can, deviation stays in range. */
static void test_tight_limits_hold(void **state)
{
    (void)state;
    hands_arm_params p = hands_arm_params_defaults();
    double q[7] = {0.3, 0.2, 0.1, 1.2, 0.4, -0.2, -0.4};
    hands_arm_model *orig;
    hands_arm_model_create(&p, &orig, NULL);
    hands_arm_pose ps;
    hands_arm_fk(orig, q, &ps, NULL);
    hands_arm_model_destroy(orig);
    p.lower[HANDS_ARM_WRIST_DEVIATION] = 0, p.upper[HANDS_ARM_WRIST_DEVIATION] = 0.001;
    p.rest[HANDS_ARM_WRIST_DEVIATION] = 0;
    fixture f = setup_params(&p);
    hands_arm_ik_result r;
    assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &ps.palm, NULL, &r, NULL), HANDS_OK);
    assert_true(r.q[HANDS_ARM_WRIST_DEVIATION] >= 0 && r.q[HANDS_ARM_WRIST_DEVIATION] <= 0.001);
    assert_true(hands_arm_within_limits(f.m, r.q));
    /* the arm is redundant by one: with six joints left this pose is still reached exactly */
    assert_int_equal(r.status, HANDS_ARM_IK_REACHED);
    teardown(&f);
}

/* One model, two threads, a workspace each: the same answers as one thread alone. */
typedef struct job {
    const hands_arm_model *m;
    const hands_transform *targets;
    int n;
    double (*q)[7];
} job;

static void *solve_all(void *arg)
{
    job *j = arg;
    hands_arm_ik_workspace *ws;
    if (hands_arm_ik_workspace_create(&ws, NULL) != HANDS_OK)
        return NULL;
    for (int k = 0; k < j->n; k++) {
        hands_arm_ik_result r;
        hands_arm_ik_solve(j->m, ws, &j->targets[k], NULL, &r, NULL);
        memcpy(j->q[k], r.q, sizeof r.q);
    }
    hands_arm_ik_workspace_destroy(ws);
    return NULL;
}

static void test_threads_share_a_model(void **state)
{
    (void)state;
    enum { n = 400 };
    fixture f = setup_default();
    static hands_transform targets[n];
    static double serial[n][7], a[n][7], b[n][7];
    test_rng rng;
    test_rng_seed(&rng, 26);
    for (int k = 0; k < n; k++) {
        double q[7];
        random_q(f.m, &rng, q);
        hands_arm_pose ps;
        hands_arm_fk(f.m, q, &ps, NULL);
        targets[k] = ps.palm;
    }
    job js = {f.m, targets, n, serial}, ja = {f.m, targets, n, a}, jb = {f.m, targets, n, b};
    solve_all(&js);
    pthread_t ta, tb;
    assert_int_equal(pthread_create(&ta, NULL, solve_all, &ja), 0);
    assert_int_equal(pthread_create(&tb, NULL, solve_all, &jb), 0);
    pthread_join(ta, NULL);
    pthread_join(tb, NULL);
    assert_memory_equal(serial, a, sizeof serial);
    assert_memory_equal(serial, b, sizeof serial);
    teardown(&f);
}

/* The screen: on FK of random in-limit angles it agrees with the solve where it reaches (the
 * same angles: the solve's polish has nothing to do), and what it reaches the solve reaches;
 * the too-far and impossible-orientation poses above it refuses; bad input is a refusal. */
static void test_screen_agrees_with_the_solve(void **state)
{
    (void)state;
    fixture f = setup_default();
    test_rng rng;
    test_rng_seed(&rng, 77);
    hands_arm_ik_options o = hands_arm_ik_options_defaults();
    o.swivel_samples = 12;
    int screened = 0;
    for (int k = 0; k < 2000; k++) {
        double q[7], s[7];
        random_q(f.m, &rng, q);
        hands_arm_pose want, got;
        hands_arm_fk(f.m, q, &want, NULL);
        if (!hands_arm_ik_screen(f.m, &want.palm, 12, s))
            continue;
        screened++;
        assert_true(hands_arm_within_limits(f.m, s));
        hands_arm_fk(f.m, s, &got, NULL);
        assert_true(v3_dist_(got.palm.pos, want.palm.pos) <= HANDS_ARM_IK_POSITION_TOLERANCE);
        assert_true(angle_between(got.palm.rot, want.palm.rot) <= HANDS_ARM_IK_ANGLE_TOLERANCE);
        hands_arm_ik_result r;
        assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &want.palm, &o, &r, NULL), HANDS_OK);
        assert_int_equal(r.status, HANDS_ARM_IK_REACHED);
        for (int j = 0; j < 7; j++)
            assert_near(r.q[j], s[j], 1e-6);
    }
    print_message("screen: %d of 2000 random reachable poses\n", screened);
    assert_true(screened > 1950); /* few poses are edge cases (1981 when written) */
    double q[7];
    hands_transform far = {{cos(PI / 4), sin(PI / 4), 0, 0}, {0.70, -0.15, 0.30}};
    hands_transform back = {{0, 0, 0, 1}, {-0.30 + 0.58, -0.15, 0.30}};
    assert_false(hands_arm_ik_screen(f.m, &far, 12, q));
    assert_false(hands_arm_ik_screen(f.m, &back, 12, q));
    assert_false(hands_arm_ik_screen(NULL, &far, 12, q));
    assert_false(hands_arm_ik_screen(f.m, &far, 4, q));
    hands_transform nan_pose = {{1, 0, 0, 0}, {NAN, 0, 0}};
    assert_false(hands_arm_ik_screen(f.m, &nan_pose, 12, q));
    teardown(&f);
}

/* The wrist's bend bound is a necessary condition: every pose an in-limit posture reaches has
 * a bound <= 0 (1e-9 for rounding), and it refuses the palm pointing back along an outstretched
 * arm (180 deg from the forearm, beyond any wrist) without a solve. */
static void test_bend_bound(void **state)
{
    (void)state;
    fixture f = setup_default();
    test_rng rng;
    test_rng_seed(&rng, 78);
    double worst = -INFINITY;
    for (int k = 0; k < 5000; k++) {
        double q[7];
        random_q(f.m, &rng, q);
        hands_arm_pose p;
        hands_arm_fk(f.m, q, &p, NULL);
        double e = hands_arm_ik_bend_excess(f.m, &p.palm);
        assert_true(e <= 1e-9);
        worst = fmax(worst, e);
    }
    print_message("bend bound: at most %g rad on reachable poses\n", worst);
    hands_transform back = {{0, 0, 0, 1}, {-0.30 + 0.58, -0.15, 0.30}};
    assert_true(hands_arm_ik_bend_excess(f.m, &back) > 1);
    assert_true(isnan(hands_arm_ik_bend_excess(NULL, &back)));
    teardown(&f);
}

/* With its workspace made, the arm IK (and FK) allocate nothing. */
static void test_no_allocation(void **state)
{
    (void)state;
    fixture f = setup_default();
    const hands_arm_params *p = hands_arm_model_params(f.m);
    hands_arm_pose ps;
    hands_arm_ik_result r;
    assert_no_allocation({
        for (int i = 0; i < 100; i++) {
            double q[7];
            for (int j = 0; j < 7; j++)
                q[j] = p->rest[j] + 0.002 * i;
            assert_int_equal(hands_arm_fk(f.m, q, &ps, NULL), HANDS_OK);
            assert_int_equal(hands_arm_ik_solve(f.m, f.ws, &ps.palm, NULL, &r, NULL), HANDS_OK);
            assert_true(hands_arm_ik_screen(f.m, &ps.palm, 12, q));
        }
    });
    teardown(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trips_right),
        cmocka_unit_test(test_round_trips_left_and_turned_shoulder),
        cmocka_unit_test(test_rest_pose_comes_back),
        cmocka_unit_test(test_prefers_the_natural_swivel),
        cmocka_unit_test(test_too_far_is_clamped),
        cmocka_unit_test(test_impossible_orientation_is_clamped),
        cmocka_unit_test(test_bad_input_is_an_error),
        cmocka_unit_test(test_dls_alone_from_rest),
        cmocka_unit_test(test_tight_limits_hold),
        cmocka_unit_test(test_threads_share_a_model),
        cmocka_unit_test(test_screen_agrees_with_the_solve),
        cmocka_unit_test(test_bend_bound),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
