/* The default hand model: names, sizing, proportions against a real rigged hand, limits. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "hands/hand.h"

/* Joint-to-joint distances (m) of the WebXR generic hand rig, right.glb (MIT licence, Amazon
 * 2019; shared data/generic-hand), read once by composing the node transforms of the skin's
 * joints: wrist to middle-finger-tip 0.177774 m.
 * Per digit: proximal, intermediate, distal phalanx (tip joint); the thumb has no intermediate. */
#define RIG_HAND_LENGTH 0.177774
static const double rig_phalanx[5][3] = {
    {0.03379, 0.0, 0.01486},     /* thumb: phalanx-proximal -> -distal -> -tip */
    {0.04535, 0.02430, 0.01158}, /* index */
    {0.04689, 0.02755, 0.01220}, /* middle */
    {0.04287, 0.02657, 0.01194}, /* ring */
    {0.03458, 0.02031, 0.01191}, /* pinky (our "little") */
};

static void test_names_and_offsets(void **state)
{
    (void)state;
    const char *names[] = {"thumb", "index", "middle", "ring", "little"};
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        assert_string_equal(hands_finger_name((hands_finger)f), names[f]);
        hands_finger g;
        assert_int_equal(hands_finger_from_name(names[f], &g, NULL), HANDS_OK);
        assert_int_equal(g, f);
    }
    hands_error err;
    hands_finger g;
    assert_int_equal(hands_finger_from_name("pinky", &g, &err), HANDS_ERR_NOT_FOUND);
    assert_non_null(strstr(err.message, "pinky"));
    assert_null(hands_finger_name(HANDS_FINGER_COUNT));
    int offs[] = {0, 5, 9, 13, 17};
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        assert_int_equal(hands_finger_offset((hands_finger)f), offs[f]);
    assert_int_equal(hands_finger_dof(HANDS_THUMB), 5);
    assert_int_equal(hands_finger_dof(HANDS_RING), 4);
    assert_int_equal(hands_finger_offset(HANDS_LITTLE) + 4, HANDS_HAND_DOF);
}

static void test_proportions_match_webxr_rig(void **state)
{
    (void)state;
    hands_hand_params p = hands_hand_params_defaults();
    p.hand_length = RIG_HAND_LENGTH;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create(&p, &m, NULL), HANDS_OK);
    const hands_hand_spec *s = hands_hand_model_spec(m);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &s->digit[f];
        /* the thumb's phalanges are links 4, 5; a finger's are links 2, 3, 4 */
        double model[3] = {f ? d->link[1].a : d->link[3].a, f ? d->link[2].a : 0, f ? d->link[3].a : d->link[4].a};
        for (int k = 0; k < 3; k++) {
            if (rig_phalanx[f][k] == 0)
                continue;
            double rel = fabs(model[k] - rig_phalanx[f][k]) / rig_phalanx[f][k];
            if (rel > 0.15)
                print_error("%s phalanx %d: model %.5f m, rig %.5f m (%.0f%%)\n",
                            hands_finger_name((hands_finger)f), k, model[k], rig_phalanx[f][k], 100 * rel);
            assert_true(rel <= 0.15);
        }
    }
    hands_hand_model_destroy(m);
}

/* Every length scales with the hand; the shape of the hand does not change. */
static void test_sizes_scale(void **state)
{
    (void)state;
    double lengths[] = {0.12, 0.19, 0.25};
    double ref = 0;
    for (int i = 0; i < 3; i++) {
        hands_hand_params p = hands_hand_params_defaults();
        p.hand_length = lengths[i], p.hand_breadth = 0.085 * lengths[i] / 0.19;
        hands_hand_model *m = NULL;
        assert_int_equal(hands_hand_model_create(&p, &m, NULL), HANDS_OK);
        double r = hands_digit_reach(m, HANDS_MIDDLE) / lengths[i];
        if (i == 0)
            ref = r;
        assert_near(r, ref, 1e-12);
        /* the middle fingertip ends one hand length from the wrist crease (tip point + the pad
         * rest), the wrist joint 0.03 L behind the crease (src/kin/hand_model.c) */
        const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[HANDS_MIDDLE];
        double to_end = d->base.pos.x + d->link[1].a + d->link[2].a + d->link[3].a / 0.65;
        assert_near(to_end, 1.03 * lengths[i], 1e-12);
        hands_hand_model_destroy(m);
    }
    hands_hand_params bad = hands_hand_params_defaults();
    hands_error err;
    hands_hand_model *m = NULL;
    bad.hand_length = 0.11;
    assert_int_equal(hands_hand_model_create(&bad, &m, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "hand_length"));
    bad.hand_length = 0.19;
    bad.hand_breadth = 0.2;
    assert_int_equal(hands_hand_model_create(&bad, &m, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "hand_breadth"));
    bad.hand_breadth = NAN;
    assert_int_equal(hands_hand_model_create(&bad, &m, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_null(m);
    hands_hand_model_destroy(NULL);
}

/* The limits contain the ranges the contract's round trips use, and are physiological. */
static void test_limits(void **state)
{
    (void)state;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create(NULL, &m, NULL), HANDS_OK);
    const hands_hand_spec *s = hands_hand_model_spec(m);
    double tlo[5] = {-0.2, 0.1, 0, 0, 0}, thi[5] = {0.6, 0.6, 0.5, 0.5, 0.6};
    for (int j = 0; j < 5; j++) {
        assert_true(s->digit[HANDS_THUMB].lower[j] <= tlo[j]);
        assert_true(s->digit[HANDS_THUMB].upper[j] >= thi[j]);
    }
    double flo[3] = {-0.1, 0, 0.1}, fhi[3] = {0.1, 1.2, 1.3};
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &s->digit[f];
        for (int j = 0; j < 3; j++) {
            assert_true(d->lower[j] <= flo[j]);
            assert_true(d->upper[j] >= fhi[j]);
        }
        assert_true(d->upper[1] <= 1.6 && d->upper[2] <= 1.9); /* MCP <= ~90, PIP <= ~110 deg */
        assert_near(d->upper[3], 2.0 / 3.0 * d->upper[2], 1e-15);
        double q[4] = {0.05, 0.5, 0.9, 0};
        hands_finger_apply_coupling(m, (hands_finger)f, q);
        assert_near(q[3], 0.6, 1e-15);
        assert_int_equal(hands_finger_check_limits(m, (hands_finger)f, q, 1), -1);
        q[3] = 0.5;
        assert_int_equal(hands_finger_check_limits(m, (hands_finger)f, q, 1), 3);
        assert_int_equal(hands_finger_check_limits(m, (hands_finger)f, q, 0), -1);
        q[1] = 2.0;
        assert_int_equal(hands_finger_check_limits(m, (hands_finger)f, q, 0), 1);
    }
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        assert_int_equal(hands_finger_check_limits(m, (hands_finger)f, st.q + hands_finger_offset((hands_finger)f), 1), -1);
    /* the rest thumb sits on the thumb IK's joint-space goal q1 = q3, q5 = 7/5 q4 (hand.h) */
    assert_near(st.q[0], st.q[2], 1e-12);
    assert_near(st.q[4], 1.4 * st.q[3], 1e-12);
    hands_hand_model_destroy(m);
}

/* Tip motion of the thumb for a small step of joint j from the rest posture (unit vector), and
 * the rate of its pad normal (per radian). */
static hands_vec3 thumb_step(const hands_hand_model *m, int j, hands_vec3 *pad, hands_vec3 *dpad)
{
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    hands_digit_pose a, b;
    hands_digit_fk(m, HANDS_THUMB, st.q, NULL, &a, NULL);
    st.q[j] += 1e-5;
    hands_digit_fk(m, HANDS_THUMB, st.q, NULL, &b, NULL);
    if (pad)
        *pad = a.pad_normal;
    if (dpad)
        *dpad = (hands_vec3){(b.pad_normal.x - a.pad_normal.x) / 1e-5, (b.pad_normal.y - a.pad_normal.y) / 1e-5,
                             (b.pad_normal.z - a.pad_normal.z) / 1e-5};
    hands_vec3 d = {b.tip.x - a.tip.x, b.tip.y - a.tip.y, b.tip.z - a.tip.z};
    double n = sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return (hands_vec3){d.x / n, d.y / n, d.z / n};
}

/* Anatomical directions of the default thumb at rest, in the palm frame (+Y radial, the palm
 * facing -Z). The relaxed thumb's pad faces ulnar, toward the index finger's radial side (the
 * WebXR generic hand's relaxed thumb: pad (0.47, -0.88, -0.09)); MCP and IP flexion curl the tip
 * toward it, ulnar; CMC flexion carries the thumb ulnar across the palm; palmar abduction lifts
 * it away from the palm (-Z); pronation (q1) turns the pad from ulnar toward the fingers' pads
 * above it (+Z). The thumb before this one flexed toward the back of the hand. */
static void test_thumb_directions(void **state)
{
    (void)state;
    const double sizes[3][2] = {{0.14, 0.05}, {0.19, 0.085}, {0.22, 0.127}};
    for (int k = 0; k < 3; k++) {
        hands_hand_params p = hands_hand_params_defaults();
        p.hand_length = sizes[k][0], p.hand_breadth = sizes[k][1];
        hands_hand_model *m = NULL;
        assert_int_equal(hands_hand_model_create(&p, &m, NULL), HANDS_OK);
        hands_vec3 pad, dpad1;
        hands_vec3 d4 = thumb_step(m, 3, &pad, NULL), d5 = thumb_step(m, 4, NULL, NULL);
        hands_vec3 d2 = thumb_step(m, 1, NULL, NULL), d3 = thumb_step(m, 2, NULL, NULL);
        thumb_step(m, 0, NULL, &dpad1);
        assert_true(pad.y < -0.7);
        assert_true(d4.y < -0.7 && d5.y < -0.7);
        assert_true(d2.y < -0.7);
        assert_true(d3.z < -0.6);
        assert_true(dpad1.z > 0.5);
        /* the rest metacarpal (CMC -> MCP) points distally */
        hands_hand_state st;
        hands_hand_state_rest(m, &st);
        hands_vec3 j[HANDS_JOINT_COUNT];
        assert_int_equal(hands_hand_joint_positions(m, &st, NULL, j, NULL), HANDS_OK);
        assert_true(j[2].x - j[1].x > 0.8 * hypot(j[2].y - j[1].y, j[2].z - j[1].z));
        hands_hand_model_destroy(m);
    }
}

/* The presets: the paper's hand has every finger pad square to its flexion plane (tip alpha 0)
 * and the knuckles and metacarpals in the palm plane; the anatomical one turns the pads toward
 * the thumb by the fingers' rest supination (index 12, middle 8, ring 4, little 9 degrees) and
 * puts the index and little knuckles 0.02 L palmar; everything else is the same. */
static void test_presets(void **state)
{
    (void)state;
    const double deg = 3.14159265358979323846 / 180, supination[5] = {0, 12, 8, 4, 9};
    hands_hand_params p = hands_hand_params_defaults();
    assert_int_equal(p.preset, HANDS_PRESET_ANATOMICAL);
    hands_hand_spec a, b;
    assert_int_equal(hands_hand_spec_default(&p, &a, NULL), HANDS_OK);
    p.preset = HANDS_PRESET_PAPER;
    assert_int_equal(hands_hand_spec_default(&p, &b, NULL), HANDS_OK);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        assert_near(a.digit[f].link[3].alpha, supination[f] * deg, 0.005);
        assert_near(b.digit[f].link[3].alpha, 0, 0);
        assert_near(b.digit[f].base.pos.z, 0, 0);
        assert_near(b.digit[f].metacarpal.z, 0, 0);
        assert_near(a.digit[f].base.pos.x, b.digit[f].base.pos.x, 0);
        assert_near(a.digit[f].link[1].a, b.digit[f].link[1].a, 0);
    }
    assert_near(a.digit[HANDS_INDEX].base.pos.z, -0.02 * p.hand_length, 1e-15);
    assert_memory_equal(&a.digit[HANDS_THUMB], &b.digit[HANDS_THUMB], sizeof a.digit[HANDS_THUMB]);
    hands_hand_preset q;
    assert_int_equal(hands_hand_preset_from_name("paper", &q, NULL), HANDS_OK);
    assert_int_equal(q, HANDS_PRESET_PAPER);
    assert_string_equal(hands_hand_preset_name(HANDS_PRESET_ANATOMICAL), "anatomical");
    hands_error e;
    assert_int_equal(hands_hand_preset_from_name("flat", &q, &e), HANDS_ERR_NOT_FOUND);
    assert_non_null(strstr(e.message, "flat"));
    p.preset = (hands_hand_preset)7;
    assert_int_equal(hands_hand_spec_default(&p, &a, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "preset"));
}

/* A user coupling plugs in without touching the IK: the model takes it, FK and IK follow it. */
static double quadratic(double q3, double *slope, void *user)
{
    double k = *(const double *)user;
    if (slope)
        *slope = 2 * k * q3;
    return k * q3 * q3;
}

static void test_callback_coupling(void **state)
{
    (void)state;
    hands_hand_spec spec;
    assert_int_equal(hands_hand_spec_default(NULL, &spec, NULL), HANDS_OK);
    static double k = 0.4;
    spec.digit[HANDS_RING].coupling.kind = HANDS_COUPLING_CALLBACK;
    spec.digit[HANDS_RING].coupling.fn = quadratic;
    spec.digit[HANDS_RING].coupling.user = &k;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create_from_spec(&spec, &m, NULL), HANDS_OK);
    double q[4] = {0, 0.4, 1.0, 0};
    hands_finger_apply_coupling(m, HANDS_RING, q);
    assert_near(q[3], 0.4, 1e-15);
    assert_near(hands_hand_model_spec(m)->digit[HANDS_RING].upper[3], 0.4 * 1.75 * 1.75, 1e-12);
    hands_digit_pose p;
    hands_digit_fk(m, HANDS_RING, q, NULL, &p, NULL);
    double s[4];
    hands_ik_result r;
    assert_int_equal(hands_finger_ik(m, HANDS_RING, p.tip, s, &r, NULL), HANDS_OK);
    assert_int_equal(r.status, HANDS_IK_REACHED);
    assert_near(s[2], 1.0, 1e-9);
    assert_near(s[3], 0.4, 1e-9);
    char *json = NULL;
    hands_error err;
    assert_int_equal(hands_hand_model_to_json(m, &json, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "fingers.ring.coupling"));
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names_and_offsets), cmocka_unit_test(test_proportions_match_webxr_rig),
        cmocka_unit_test(test_sizes_scale),       cmocka_unit_test(test_limits),
        cmocka_unit_test(test_presets),
        cmocka_unit_test(test_callback_coupling), cmocka_unit_test(test_thumb_directions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
