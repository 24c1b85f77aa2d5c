/* Posture control: groups by letters; single digits set (clamped, coupled) and placed by IK;
 * close/open for every one of the 31 groups (0 = rest, 1 = fist, -1 = flat, only the group
 * moves); spread by the documented rule against hand-computed angles; paste onto a group;
 * lookup by name in the system postures and a library. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#include "hands/pose.h"

static int in_group(unsigned g, int f) { return (g >> f) & 1u; }

static void test_groups(void **state)
{
    (void)state;
    unsigned g;
    hands_error e;
    assert_int_equal(hands_group_parse("TIM", &g, &e), HANDS_OK);
    assert_int_equal(g, HANDS_FINGER_BIT_THUMB | HANDS_FINGER_BIT_INDEX | HANDS_FINGER_BIT_MIDDLE);
    assert_int_equal(hands_group_parse("lrmi", &g, &e), HANDS_OK); /* any case, any order */
    assert_int_equal(g, 0x1eu);
    assert_int_equal(hands_group_parse("TIMRL", &g, &e), HANDS_OK);
    assert_int_equal(g, HANDS_GROUP_ALL);
    assert_int_equal(hands_group_parse("TIX", &g, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "'X'"));
    assert_int_equal(hands_group_parse("TT", &g, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "twice"));
    assert_int_equal(hands_group_parse("", &g, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_group_parse(NULL, &g, &e), HANDS_ERR_INVALID_ARGUMENT);
    char out[6];
    assert_string_equal(hands_group_format(0x1a, out), "IRL");
    for (unsigned k = 1; k <= HANDS_GROUP_ALL; k++) { /* format and parse are inverse */
        assert_int_equal(hands_group_parse(hands_group_format(k, out), &g, &e), HANDS_OK);
        assert_int_equal(g, k);
    }
}

static void test_set_digit(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state s;
    hands_hand_state_rest(m, &s);
    hands_hand_state keep = s;
    /* index: q2 beyond its 1.57 upper limit is clamped, q4 follows q3 (2/3 q3) whatever is given */
    double q[4] = {0.1, 2.0, 0.9, 5.0};
    int clamped = -1;
    assert_int_equal(hands_pose_set_digit(m, HANDS_INDEX, q, &s, &clamped, NULL), HANDS_OK);
    assert_int_equal(clamped, 1);
    const double *qi = s.q + 5;
    assert_near(qi[0], 0.1, 0);
    assert_near(qi[1], 1.57, 0);
    assert_near(qi[2], 0.9, 0);
    assert_near(qi[3], 0.6, 1e-15);
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        if (j < 5 || j >= 9)
            assert_near(s.q[j], keep.q[j], 0);
    /* thumb: all five free, q1 clamped to its lower limit (-0.60) */
    double t[5] = {-1, 0.2, 0.3, 0.4, 0.5};
    assert_int_equal(hands_pose_set_digit(m, HANDS_THUMB, t, &s, &clamped, NULL), HANDS_OK);
    assert_int_equal(clamped, 1);
    assert_near(s.q[0], -0.60, 0);
    assert_near(s.q[4], 0.5, 0);
    /* bad input leaves the state alone */
    hands_hand_state before = s;
    double bad[4] = {0, NAN, 0, 0};
    hands_error e;
    assert_int_equal(hands_pose_set_digit(m, HANDS_RING, bad, &s, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "ring q2"));
    assert_int_equal(hands_pose_set_digit(m, HANDS_FINGER_COUNT, q, &s, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_memory_equal(&s, &before, sizeof s);
    hands_hand_model_destroy(m);
}

/* Place a tip by IK: the FK of the angles written lands on the target. */
static void test_place_digit(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_LEFT);
    hands_hand_state s;
    hands_hand_state_rest(m, &s);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        /* a target made by FK from known angles, so it is reachable */
        double q[5] = {0.1, 0.6, 0.5, 0.3, 0.4};
        if (f != HANDS_THUMB)
            q[0] = 0.05, hands_finger_apply_coupling(m, (hands_finger)f, q);
        hands_digit_pose p;
        hands_digit_fk(m, (hands_finger)f, q, NULL, &p, NULL);
        hands_ik_result r;
        assert_int_equal(hands_pose_place_digit(m, (hands_finger)f, p.tip, &s, &r, NULL), HANDS_OK);
        assert_int_equal(r.status, HANDS_IK_REACHED);
        hands_digit_pose got;
        hands_digit_fk(m, (hands_finger)f, s.q + hands_finger_offset((hands_finger)f), NULL, &got, NULL);
        double d = sqrt(pow(got.tip.x - p.tip.x, 2) + pow(got.tip.y - p.tip.y, 2) + pow(got.tip.z - p.tip.z, 2));
        assert_true(d < 1e-6);
    }
    hands_vec3 nan_target = {NAN, 0, 0};
    assert_int_equal(hands_pose_place_digit(m, HANDS_INDEX, nan_target, &s, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_model_destroy(m);
}

/* A state unlike any system posture, inside the limits. */
static void scrambled(const hands_hand_model *m, hands_hand_state *s)
{
    double q[HANDS_HAND_DOF] = {0.5, 0.8, 0.7, 0.6, 0.9, 0.2, 0.1, 1.1, 0, -0.1, 0.4, 0.2, 0,
                                0.15, 1.0, 0.1, 0, -0.3, 0.7, 1.3, 0};
    hands_hand_state_rest(m, s);
    assert_int_equal(hands_pose_paste(m, q, HANDS_GROUP_ALL, s, NULL), HANDS_OK);
}

static void test_close_every_group(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
    const double *rest = sys.posture[HANDS_POSTURE_REST].q, *fist = sys.posture[HANDS_POSTURE_FIST].q,
                 *flat = sys.posture[HANDS_POSTURE_FLAT].q;
    hands_hand_state start;
    scrambled(m, &start);
    for (unsigned g = 1; g <= HANDS_GROUP_ALL; g++) {
        const double amounts[] = {0, 1, -1, 0.5, -0.25};
        for (int k = 0; k < 5; k++) {
            hands_hand_state s = start;
            assert_int_equal(hands_pose_close(m, &sys, g, amounts[k], &s, NULL), HANDS_OK);
            for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
                int o = hands_finger_offset((hands_finger)f), n = hands_finger_dof((hands_finger)f);
                for (int j = 0; j < n; j++) {
                    double want;
                    if (!in_group(g, f))
                        want = start.q[o + j];
                    else if (k == 0)
                        want = rest[o + j];
                    else if (k == 1)
                        want = fist[o + j];
                    else if (k == 2)
                        want = flat[o + j];
                    else if (k == 3)
                        want = 0.5 * (rest[o + j] + fist[o + j]); /* q4 too: the coupling is linear */
                    else
                        want = 0.75 * rest[o + j] + 0.25 * flat[o + j];
                    assert_near(s.q[o + j], want, 1e-12);
                }
                assert_true(hands_finger_check_limits(m, (hands_finger)f, s.q + o, 1) < 0);
            }
        }
    }
    hands_hand_state s = start;
    hands_error e;
    assert_int_equal(hands_pose_close(m, &sys, 0, 0.5, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_pose_close(m, &sys, 0x20, 0.5, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_pose_close(m, &sys, 1, 1.5, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "1.5"));
    assert_int_equal(hands_pose_close(m, &sys, 1, NAN, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_memory_equal(&s, &start, sizeof s);
    hands_hand_model_destroy(m);
}

/* The spread rule by hand, with the default hand's numbers (src/kin/hand_model.c): knuckles at
 * y = 0.25 B (index), 0 (middle), -0.23 B (ring), -0.44 B (little); q1 limits index +-0.35,
 * middle and ring +-0.30, little -0.45 .. 0.30; the thumb's q2 (CMC flexion) limits
 * -0.35 .. 1.00 and rest q2 = -0.1. */
static void test_spread_rule(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        hands_hand_model *m = test_hand_model(side ? HANDS_LEFT : HANDS_RIGHT);
        hands_hand_state start;
        scrambled(m, &start);
        struct {
            const char *group;
            double amount;
            double q1[4]; /* index, middle, ring, little; NAN: not in the group */
        } cases[] = {
            /* outward, whole hand: index 0.5 * 0.35, little 0.5 * -0.45; middle and ring by
             * (y - yL) / (yI - yL): 0.44 / 0.69 and 0.21 / 0.69 of the way from -0.225 to 0.175 */
            {"IMRL", 0.5, {0.175, -0.225 + 0.4 * 0.44 / 0.69, -0.225 + 0.4 * 0.21 / 0.69, -0.225}},
            /* inward: index 0.5 * -0.35, little 0.5 * 0.30 */
            {"IMRL", -0.5, {-0.175, 0.15 - 0.325 * 0.44 / 0.69, 0.15 - 0.325 * 0.21 / 0.69, 0.15}},
            /* two fingers, full: the ring is the ulnar one here */
            {"IR", 1, {0.35, NAN, -0.30, NAN}},
            {"MR", -1, {NAN, -0.30, 0.30, NAN}},
            /* three: the middle between index and ring by 0.23 / 0.48 */
            {"TIMR", 1, {0.35, -0.30 + 0.65 * 0.23 / 0.48, -0.30, NAN}},
            /* one finger spreads as in the whole hand */
            {"M", 1, {NAN, -0.45 + 0.8 * 0.44 / 0.69, NAN, NAN}},
            {"L", 0.5, {NAN, NAN, NAN, -0.225}},
            {"IMRL", 0, {0, 0, 0, 0}},
        };
        for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            unsigned g;
            assert_int_equal(hands_group_parse(cases[c].group, &g, NULL), HANDS_OK);
            hands_hand_state s = start;
            assert_int_equal(hands_pose_spread(m, g, cases[c].amount, &s, NULL), HANDS_OK);
            for (int f = 1; f < 5; f++) {
                int o = hands_finger_offset((hands_finger)f);
                double want = isnan(cases[c].q1[f - 1]) ? start.q[o] : cases[c].q1[f - 1];
                assert_near(s.q[o], want, 1e-12);
                for (int j = 1; j < 4; j++) /* only the first joint moves */
                    assert_near(s.q[o + j], start.q[o + j], 0);
            }
            double rest2 = -0.1;
            double want2 = !(g & 1u) ? start.q[1] : rest2 + cases[c].amount * (-0.35 - rest2);
            assert_near(s.q[1], want2, 1e-12);
            for (int j = 0; j < 5; j++)
                if (j != 1)
                    assert_near(s.q[j], start.q[j], 0);
        }
        /* the thumb inward goes across the palm toward q2's upper limit */
        hands_hand_state s = start;
        assert_int_equal(hands_pose_spread(m, HANDS_FINGER_BIT_THUMB, -0.5, &s, NULL), HANDS_OK);
        assert_near(s.q[1], -0.1 + 0.5 * (1.00 + 0.1), 1e-12);
        assert_int_equal(hands_pose_spread(m, 0, 0.5, &s, NULL), HANDS_ERR_INVALID_ARGUMENT);
        assert_int_equal(hands_pose_spread(m, 3, -1.01, &s, NULL), HANDS_ERR_INVALID_ARGUMENT);
        hands_hand_model_destroy(m);
    }
}

/* Outward spreading fans the fingertips apart: neighbouring tips move away from each other. */
static void test_spread_fans_out(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state a, b;
    hands_hand_state_rest(m, &a);
    b = a;
    assert_int_equal(hands_pose_spread(m, 0x1e, 1, &b, NULL), HANDS_OK);
    hands_vec3 ja[HANDS_JOINT_COUNT], jb[HANDS_JOINT_COUNT];
    hands_hand_joint_positions(m, &a, NULL, ja, NULL);
    hands_hand_joint_positions(m, &b, NULL, jb, NULL);
    for (int f = 1; f < 4; f++) {
        double da = ja[4 + 5 * f].y - ja[4 + 5 * (f + 1)].y, db = jb[4 + 5 * f].y - jb[4 + 5 * (f + 1)].y;
        assert_true(db > da + 0.005);
    }
    hands_hand_model_destroy(m);
}

static void test_paste_and_resolve(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
    hands_hand_state start;
    scrambled(m, &start);
    const double *pinch = sys.posture[HANDS_POSTURE_PINCH_TM].q;
    for (unsigned g = 1; g <= HANDS_GROUP_ALL; g++) {
        hands_hand_state s = start;
        assert_int_equal(hands_pose_paste(m, pinch, g, &s, NULL), HANDS_OK);
        for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
            int o = hands_finger_offset((hands_finger)f);
            const double *want = in_group(g, f) ? pinch : start.q;
            for (int j = 0; j < hands_finger_dof((hands_finger)f); j++)
                assert_near(s.q[o + j], want[o + j], 0);
        }
    }
    /* a bad angle anywhere in the group: nothing changes */
    double bad[HANDS_HAND_DOF];
    memcpy(bad, pinch, sizeof bad);
    bad[14] = INFINITY; /* ring q2 */
    hands_hand_state s = start;
    assert_int_equal(hands_pose_paste(m, bad, HANDS_GROUP_ALL, &s, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_memory_equal(&s, &start, sizeof s);
    assert_int_equal(hands_pose_paste(m, bad, 0x03, &s, NULL), HANDS_OK); /* ring not in T I */

    /* lookup: system first, then the library; unknown names say so */
    char path[512];
    snprintf(path, sizeof path, "%s/postures.json", test_temp_dir());
    hands_posture_library *lib;
    assert_int_equal(hands_posture_library_open(path, true, &lib, NULL), HANDS_OK);
    hands_posture p;
    memset(&p, 0, sizeof p);
    snprintf(p.name, sizeof p.name, "wave");
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        p.angles[j] = 0.01 * j;
    assert_int_equal(hands_posture_library_put(lib, &p, false, NULL), HANDS_OK);
    double angles[HANDS_HAND_DOF];
    hands_posture_kind kind;
    assert_int_equal(hands_posture_resolve(&sys, lib, "fist", angles, &kind, NULL), HANDS_OK);
    assert_int_equal(kind, HANDS_POSTURE_KIND_SYSTEM);
    assert_memory_equal(angles, sys.posture[HANDS_POSTURE_FIST].q, sizeof angles);
    assert_int_equal(hands_posture_resolve(&sys, lib, "wave", angles, &kind, NULL), HANDS_OK);
    assert_int_equal(kind, HANDS_POSTURE_KIND_USER);
    assert_near(angles[20], 0.2, 0);
    hands_error e;
    assert_int_equal(hands_posture_resolve(&sys, lib, "nope", angles, &kind, &e), HANDS_ERR_NOT_FOUND);
    assert_string_equal(e.message, "no posture named 'nope'");
    assert_int_equal(hands_posture_resolve(&sys, NULL, "wave", angles, &kind, &e), HANDS_ERR_NOT_FOUND);
    assert_string_equal(hands_posture_kind_name(HANDS_POSTURE_KIND_USER), "user");
    assert_string_equal(hands_posture_kind_name(HANDS_POSTURE_KIND_SYSTEM), "system");
    hands_posture_library_close(lib);
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_groups),          cmocka_unit_test(test_set_digit),
        cmocka_unit_test(test_place_digit),     cmocka_unit_test(test_close_every_group),
        cmocka_unit_test(test_spread_rule),     cmocka_unit_test(test_spread_fans_out),
        cmocka_unit_test(test_paste_and_resolve),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
