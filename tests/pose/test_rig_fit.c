/* Fitting joint angles and the hand's size to joint positions (src/pose/rig_fit.c). Expected
 * values come from the model's own forward kinematics: a known state's joints must be fitted
 * back to that state, wherever the hand stands, on either side, without allocating; sizes are
 * recovered the same way; impossible poses are refused. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hands/rig.h"

/* A random state well inside the limits, fingers flexed enough that q1 is defined. */
static void random_state(const hands_hand_model *m, test_rng *g, hands_hand_state *s)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &sp->digit[f];
        double *q = s->q + hands_finger_offset((hands_finger)f);
        for (int j = 0; j < d->dof; j++) {
            double lo = d->lower[j], hi = d->upper[j], r = hi - lo;
            q[j] = test_rng_uniform(g, lo + 0.1 * r, hi - 0.1 * r);
        }
        if (f != HANDS_THUMB)
            hands_finger_apply_coupling(m, (hands_finger)f, q);
    }
}

static void joints_of(const hands_hand_model *m, const hands_hand_state *s, hands_rig_joints *j)
{
    memset(j, 0, sizeof *j);
    j->side_hint = HANDS_RIG_SIDE_UNKNOWN;
    assert_int_equal(hands_hand_joint_positions(m, s, NULL, j->position, NULL), HANDS_OK);
    memset(j->present, 1, sizeof j->present);
}

static double max_joint_error(const hands_hand_model *m, const hands_hand_state *s, const hands_rig_joints *j)
{
    hands_vec3 p[HANDS_JOINT_COUNT];
    assert_int_equal(hands_hand_joint_positions(m, s, NULL, p, NULL), HANDS_OK);
    double worst = 0;
    for (int k = 0; k < HANDS_JOINT_COUNT; k++)
        if (j->present[k])
            worst = fmax(worst, test_dist(p[k], j->position[k]));
    return worst;
}

/* Known states of the default model, both sides: the fit gives the positions back to 1e-6 m
 * and the fingers' angles to 1e-4 rad (unique: three joints fix q1..q3); the thumb's angles
 * too where its five joints are unique, which the positions check. */
static void test_known_states_are_recovered(void **state)
{
    (void)state;
    test_rng g;
    test_rng_seed(&g, 42);
    for (int side = 0; side < 2; side++) {
        hands_hand_model *m = test_hand_model(side ? HANDS_LEFT : HANDS_RIGHT);
        double worst_pos = 0, worst_finger = 0, worst_thumb = 0;
        for (int trial = 0; trial < 30; trial++) {
            hands_hand_state s, fit;
            random_state(m, &g, &s);
            hands_rig_joints j;
            joints_of(m, &s, &j);
            if (trial % 2)
                j.present[25] = 0; /* the palm joint is optional */
            hands_posture_fit_result r;
            hands_error e;
            assert_int_equal(hands_posture_fit(m, &j, NULL, &fit, &r, &e), HANDS_OK);
            double pe = max_joint_error(m, &fit, &j);
            worst_pos = fmax(worst_pos, pe);
            assert_near(r.max_residual, pe, 1e-12); /* the reported residuals are the model's FK */
            for (int k = 0; k < HANDS_FINGER_COUNT; k++)
                for (int q = 0; q < hands_finger_dof((hands_finger)k); q++) {
                    int i = hands_finger_offset((hands_finger)k) + q;
                    double d = fabs(fit.q[i] - s.q[i]);
                    if (k == HANDS_THUMB)
                        worst_thumb = fmax(worst_thumb, d);
                    else
                        worst_finger = fmax(worst_finger, d);
                }
            assert_int_equal(hands_finger_check_limits(m, HANDS_INDEX, fit.q + 5, 1), -1);
            assert_int_equal(hands_finger_check_limits(m, HANDS_THUMB, fit.q, 0), -1);
        }
        print_message("%s: worst joint %.2e m, finger angle %.2e rad, thumb angle %.2e rad\n",
                      side ? "left" : "right", worst_pos, worst_finger, worst_thumb);
        assert_true(worst_pos < 1e-6);
        assert_true(worst_finger < 1e-4);
        hands_hand_model_destroy(m);
    }
}

/* The pose in any frame: moved rigidly, then brought back by the palm frame, it fits the same. */
static void test_rigid_motion_does_not_matter(void **state)
{
    (void)state;
    test_rng g;
    test_rng_seed(&g, 5);
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    for (int trial = 0; trial < 10; trial++) {
        hands_hand_state s, a, b;
        random_state(m, &g, &s);
        hands_rig_joints j, moved, back;
        joints_of(m, &s, &j);
        double ax[3] = {test_rng_uniform(&g, -1, 1), test_rng_uniform(&g, -1, 1), test_rng_uniform(&g, -1, 1)};
        double n = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]), ang = test_rng_uniform(&g, -3, 3);
        hands_transform t = {{cos(ang / 2), sin(ang / 2) * ax[0] / n, sin(ang / 2) * ax[1] / n, sin(ang / 2) * ax[2] / n},
                             {test_rng_uniform(&g, -5, 5), test_rng_uniform(&g, -5, 5), test_rng_uniform(&g, -5, 5)}};
        /* world = the joints placed by the model's FK at palm pose t */
        moved = j;
        assert_int_equal(hands_hand_joint_positions(m, &s, &t, moved.position, NULL), HANDS_OK);
        hands_transform found;
        hands_error e;
        assert_int_equal(hands_rig_palm_frame(&moved, HANDS_RIGHT, &back, &found, &e), HANDS_OK);
        assert_near(fabs(found.rot.w * t.rot.w + found.rot.x * t.rot.x + found.rot.y * t.rot.y + found.rot.z * t.rot.z),
                    1, 1e-9);
        assert_int_equal(hands_posture_fit(m, &j, NULL, &a, NULL, &e), HANDS_OK);
        assert_int_equal(hands_posture_fit(m, &back, NULL, &b, NULL, &e), HANDS_OK);
        for (int i = 0; i < HANDS_HAND_DOF; i++)
            assert_near(a.q[i], b.q[i], 1e-6);
        assert_true(max_joint_error(m, &b, &j) < 1e-6);
    }
    hands_hand_model_destroy(m);
}

static void test_fits_allocate_nothing(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state s, fit;
    hands_hand_state_rest(m, &s);
    hands_rig_joints j;
    joints_of(m, &s, &j);
    hands_posture_fit_result r;
    hands_hand_params size;
    assert_no_allocation(assert_int_equal(hands_posture_fit(m, &j, NULL, &fit, &r, NULL), HANDS_OK));
    assert_no_allocation(assert_int_equal(hands_posture_fit_size(HANDS_RIGHT, &j, NULL, &size, &fit, &r, NULL), HANDS_OK));
    hands_hand_model_destroy(m);
}

/* Joints of a hand of another size: the size fit finds that size. */
static void test_size_is_recovered(void **state)
{
    (void)state;
    test_rng g;
    test_rng_seed(&g, 9);
    const double sizes[3][2] = {{0.21, 0.09}, {0.16, 0.07}, {0.19, 0.085}};
    for (int k = 0; k < 3; k++) {
        hands_hand_params p = hands_hand_params_defaults();
        p.hand_length = sizes[k][0], p.hand_breadth = sizes[k][1], p.side = k == 1 ? HANDS_LEFT : HANDS_RIGHT;
        hands_hand_model *m = NULL;
        assert_int_equal(hands_hand_model_create(&p, &m, NULL), HANDS_OK);
        hands_hand_state s, fit;
        random_state(m, &g, &s);
        hands_rig_joints j;
        joints_of(m, &s, &j);
        hands_hand_params found;
        hands_posture_fit_result r;
        hands_error e;
        assert_int_equal(hands_posture_fit_size(p.side, &j, NULL, &found, &fit, &r, &e), HANDS_OK);
        print_message("size %.3f x %.3f: found %.6f x %.6f, max residual %.2e m, %d evaluations\n", p.hand_length,
                      p.hand_breadth, found.hand_length, found.hand_breadth, r.max_residual, r.evaluations);
        assert_int_equal(found.side, p.side);
        assert_near(found.hand_length, p.hand_length, 1e-4);
        assert_near(found.hand_breadth, p.hand_breadth, 1e-4);
        assert_near(r.hand_length, found.hand_length, 0);
        assert_true(r.max_residual < 1e-4);
        /* the residuals are those of the default model of the size found */
        hands_hand_model *fm = NULL;
        assert_int_equal(hands_hand_model_create(&found, &fm, NULL), HANDS_OK);
        assert_near(max_joint_error(fm, &fit, &j), r.max_residual, 1e-12);
        hands_hand_model_destroy(fm);
        hands_hand_model_destroy(m);
    }
}

/* A finger whose DIP does not follow the coupling: only the free-DIP fit reproduces it. */
static void test_free_dip(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state s, fit;
    hands_hand_state_rest(m, &s);
    s.q[hands_finger_offset(HANDS_MIDDLE) + 2] = 0.9;
    s.q[hands_finger_offset(HANDS_MIDDLE) + 3] = 0.1; /* coupled it would be 0.6 */
    hands_rig_joints j;
    joints_of(m, &s, &j);
    hands_posture_fit_result r;
    assert_int_equal(hands_posture_fit(m, &j, NULL, &fit, &r, NULL), HANDS_OK);
    assert_true(r.digit_max_residual[HANDS_MIDDLE] > 1e-3);
    assert_near(fit.q[12], hands_coupling_eval(&hands_hand_model_spec(m)->digit[HANDS_MIDDLE].coupling, fit.q[11], NULL),
                1e-12);
    hands_posture_fit_options o = hands_posture_fit_options_defaults();
    o.free_dip = 1;
    assert_int_equal(hands_posture_fit(m, &j, &o, &fit, &r, NULL), HANDS_OK);
    assert_true(r.max_residual < 1e-6);
    assert_near(fit.q[11], 0.9, 1e-5);
    assert_near(fit.q[12], 0.1, 1e-5);
    hands_hand_model_destroy(m);
}

static void test_impossible_poses_are_refused(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state s, fit;
    hands_hand_state_rest(m, &s);
    hands_rig_joints j, big;
    joints_of(m, &s, &j);
    hands_hand_state sentinel;
    memset(&sentinel, 0x33, sizeof sentinel);
    /* a hand three times as large (a rig in the wrong units would be 100 times) */
    big = j;
    for (int k = 0; k < HANDS_JOINT_COUNT; k++)
        big.position[k] = (hands_vec3){3 * j.position[k].x, 3 * j.position[k].y, 3 * j.position[k].z};
    hands_posture_fit_result r;
    hands_error e;
    fit = sentinel;
    assert_int_equal(hands_posture_fit(m, &big, NULL, &fit, &r, &e), HANDS_ERR_UNREACHABLE);
    assert_non_null(strstr(e.message, hands_joint_name(r.worst_joint)));
    assert_non_null(strstr(e.message, "not a hand pose"));
    assert_true(r.max_residual > 0.25 * 0.19);
    assert_memory_equal(&fit, &sentinel, sizeof fit); /* state untouched */
    hands_hand_params sz;
    assert_int_equal(hands_posture_fit_size(HANDS_RIGHT, &big, NULL, &sz, &fit, &r, &e), HANDS_ERR_UNREACHABLE);
    assert_true(r.hand_length <= 0.25);
    /* the thumb tip 20 cm behind the hand */
    hands_rig_joints bad = j;
    bad.position[4].z += 0.2;
    assert_int_equal(hands_posture_fit(m, &bad, NULL, &fit, &r, &e), HANDS_ERR_UNREACHABLE);
    assert_non_null(strstr(e.message, "thumb"));
    /* missing and non-finite joints */
    bad = j;
    bad.present[9] = 0;
    assert_int_equal(hands_posture_fit(m, &bad, NULL, &fit, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "index-finger-tip"));
    bad = j;
    bad.position[17].x = INFINITY;
    assert_int_equal(hands_posture_fit_size(HANDS_RIGHT, &bad, NULL, &sz, &fit, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "ring-finger-phalanx-intermediate"));
    /* bad arguments */
    hands_posture_fit_options o = hands_posture_fit_options_defaults();
    o.max_iterations = 0;
    assert_int_equal(hands_posture_fit(m, &j, &o, &fit, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_posture_fit(NULL, &j, NULL, &fit, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_posture_fit(m, NULL, NULL, &fit, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_posture_fit_size((hands_side)3, &j, NULL, &sz, &fit, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_memory_equal(&fit, &sentinel, sizeof fit);
    hands_hand_model_destroy(m);
}

/* The WebXR generic hand on the default model: the figures the README and the CLI report. The
 * default hand's palm and thumb are not the rig's, so these are not near zero; the test checks
 * the report is consistent (residuals = the model's FK at the fitted state) and prints them. */
static void test_generic_hand_on_the_default_model(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        hands_rig_joints w, p;
        hands_error e;
        assert_int_equal(hands_rig_load(test_source_path(side ? "data/generic-hand/left.glb" : "data/generic-hand/right.glb"),
                                        &w, &e), HANDS_OK);
        hands_side sd = side ? HANDS_LEFT : HANDS_RIGHT;
        assert_int_equal(hands_rig_palm_frame(&w, sd, &p, NULL, &e), HANDS_OK);
        hands_hand_params size;
        hands_hand_state s;
        hands_posture_fit_result r;
        assert_int_equal(hands_posture_fit_size(sd, &p, NULL, &size, &s, &r, &e), HANDS_OK);
        print_message("%s.glb --fit-size: L %.4f B %.4f, max %.2f mm (%s), rms %.2f mm; digits thumb %.2f index %.2f"
                      " middle %.2f ring %.2f little %.2f mm\n", side ? "left" : "right", size.hand_length,
                      size.hand_breadth, 1e3 * r.max_residual, hands_joint_name(r.worst_joint), 1e3 * r.rms_residual,
                      1e3 * r.digit_max_residual[0], 1e3 * r.digit_max_residual[1], 1e3 * r.digit_max_residual[2],
                      1e3 * r.digit_max_residual[3], 1e3 * r.digit_max_residual[4]);
        hands_hand_model *m = NULL;
        assert_int_equal(hands_hand_model_create(&size, &m, NULL), HANDS_OK);
        hands_vec3 fk[HANDS_JOINT_COUNT];
        assert_int_equal(hands_hand_joint_positions(m, &s, NULL, fk, NULL), HANDS_OK);
        for (int k = 0; k < HANDS_JOINT_COUNT; k++)
            assert_near(r.residual[k], p.present[k] ? test_dist(fk[k], p.position[k]) : -1, 1e-12);
        assert_true(r.residual[25] == -1 && r.max_residual < 0.03);
        /* the size fit is at least as good as the plain fit on the default size */
        hands_posture_fit_result plain;
        hands_hand_state s2;
        hands_hand_model *d = test_hand_model(sd);
        assert_int_equal(hands_posture_fit(d, &p, NULL, &s2, &plain, &e), HANDS_OK);
        assert_true(r.rms_residual <= plain.rms_residual + 1e-9);
        hands_hand_model_destroy(d);
        hands_hand_model_destroy(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_states_are_recovered),
        cmocka_unit_test(test_rigid_motion_does_not_matter),
        cmocka_unit_test(test_fits_allocate_nothing),
        cmocka_unit_test(test_size_is_recovered),
        cmocka_unit_test(test_free_dip),
        cmocka_unit_test(test_impossible_poses_are_refused),
        cmocka_unit_test(test_generic_hand_on_the_default_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
