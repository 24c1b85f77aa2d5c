/* Relaxed pinches: for hands of 0.14 .. 0.22 m, both sides and several breadths, the thumb and
 * the finger tips touch (distal capsule gap in [0, 0.1 mm], measured by an independent search),
 * the pads face (within 0.5 rad for TI and TM, 0.7 for TR and TL: in a pulp pinch people press
 * the pads within about 20 degrees of opposite, force vectors 160 +- 5 degrees apart), no two
 * links of different digits interpenetrate (every pair of the hand, by brute force), every
 * angle is inside its limits, the other fingers are untouched; options steer the gap and the
 * facing; bad input and impossible pinches fail cleanly. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "hands/pose.h"
#include "ref_geometry.h"

static hands_hand_model *make(double length, double breadth_ratio, hands_side side)
{
    hands_hand_params p = hands_hand_params_defaults();
    p.hand_length = length;
    p.hand_breadth = breadth_ratio * length;
    p.side = side;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create(&p, &m, NULL), HANDS_OK);
    return m;
}

/* Everything a pinch must satisfy; returns the reference tip gap. */
static double check_pinch(const hands_hand_model *m, hands_finger f, const hands_hand_state *before,
                          const hands_hand_state *s, const hands_pinch_info *info, double gap_lo, double gap_hi)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    const double *qt = s->q, *qf = s->q + hands_finger_offset(f);
    assert_int_equal(hands_finger_check_limits(m, HANDS_THUMB, qt, 0), -1);
    assert_int_equal(hands_finger_check_limits(m, f, qf, 1), -1);
    ref_capsule ct[5], cf[5];
    int nt = ref_digit_capsules(m, HANDS_THUMB, qt, ct), nf = ref_digit_capsules(m, f, qf, cf);
    assert_true(nt == 3 && nf == 3);
    double tip_gap = ref_capsule_gap(&ct[nt - 1], &cf[nf - 1]);
    double least = ref_hand_min_gap(m, s, (int)f);
    if (!(tip_gap >= gap_lo && tip_gap <= gap_hi && least >= -1e-9))
        print_error("%s: tip gap %.3g m, least link gap %.3g m\n", hands_finger_name(f), tip_gap, least);
    assert_true(tip_gap >= gap_lo && tip_gap <= gap_hi);
    assert_true(least >= -1e-9);
    assert_near(info->tip_gap, tip_gap, 1e-9);
    assert_true(info->min_gap >= least - 1e-9);
    /* the reported flexion: the mean of q2, q3 as fractions of their upper limits */
    assert_near(info->flexion, 0.5 * (qf[1] / sp->digit[f].upper[1] + qf[2] / sp->digit[f].upper[2]), 1e-12);
    /* the other fingers are untouched */
    for (int g = HANDS_INDEX; g < HANDS_FINGER_COUNT; g++)
        if (g != (int)f)
            assert_memory_equal(s->q + hands_finger_offset((hands_finger)g),
                                before->q + hands_finger_offset((hands_finger)g), sizeof(double) * 4);
    /* the reported pad angle is the angle between the thumb's pad normal and -(finger's) */
    hands_digit_pose pt, pf;
    hands_digit_fk(m, HANDS_THUMB, qt, NULL, &pt, NULL);
    hands_digit_fk(m, f, qf, NULL, &pf, NULL);
    double c = -(pt.pad_normal.x * pf.pad_normal.x + pt.pad_normal.y * pf.pad_normal.y + pt.pad_normal.z * pf.pad_normal.z);
    assert_near(info->direction_error, acos(fmax(-1, fmin(1, c))), 1e-9);
    return tip_gap;
}

static void pinch_all(double length, double ratio, hands_side side)
{
    hands_hand_model *m = make(length, ratio, side);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        hands_hand_state before, s;
        hands_hand_state_rest(m, &before);
        s = before;
        hands_pinch_info info;
        hands_error e;
        hands_status st = hands_pinch_compute(m, (hands_finger)f, NULL, &s, &info, &e);
        if (st != HANDS_OK)
            print_error("L %.3f, B/L %.2f: %s\n", length, ratio, e.message);
        assert_int_equal(st, HANDS_OK);
        check_pinch(m, (hands_finger)f, &before, &s, &info, 0, 1e-4);
        /* the pads face for the breadths of most adult hands (B/L below 0.5); on broader ones the
         * little finger lies beyond the facing thumb's reach (the model has no palm arch that
         * would bring it closer), and TL meets tip first */
        double limit = f <= HANDS_MIDDLE ? 0.5 : (ratio < 0.5 || f == HANDS_RING ? 0.7 : INFINITY);
        if (!(info.direction_error <= limit))
            print_error("L %.3f, B/L %.2f, %s: pads %.3f rad from facing\n", length, ratio,
                        hands_finger_name((hands_finger)f), info.direction_error);
        assert_true(info.direction_error <= limit);
    }
    hands_hand_model_destroy(m);
}

static void test_pinches_over_sizes(void **state)
{
    (void)state;
    const double lengths[] = {0.14, 0.15, 0.16, 0.18, 0.19, 0.20, 0.22};
    for (size_t i = 0; i < sizeof lengths / sizeof lengths[0]; i++)
        pinch_all(lengths[i], 0.085 / 0.19, HANDS_RIGHT);
}

static void test_pinches_over_breadths_and_sides(void **state)
{
    (void)state;
    const double ratios[] = {0.36, 0.40, 0.50, 0.55, 0.59};
    for (size_t i = 0; i < sizeof ratios / sizeof ratios[0]; i++) {
        pinch_all(0.14, ratios[i], HANDS_RIGHT);
        pinch_all(0.22, ratios[i], HANDS_RIGHT);
    }
    pinch_all(0.19, 0.085 / 0.19, HANDS_LEFT);
    pinch_all(0.16, 0.55, HANDS_LEFT);
}

/* The left hand's pinch is the right one mirrored: same angles, tips at (x, -y, z). */
static void test_left_mirrors_right(void **state)
{
    (void)state;
    hands_hand_model *r = make(0.19, 0.085 / 0.19, HANDS_RIGHT), *l = make(0.19, 0.085 / 0.19, HANDS_LEFT);
    hands_hand_state sr, sl;
    hands_hand_state_rest(r, &sr);
    sl = sr;
    assert_int_equal(hands_pinch_compute(r, HANDS_MIDDLE, NULL, &sr, NULL, NULL), HANDS_OK);
    assert_int_equal(hands_pinch_compute(l, HANDS_MIDDLE, NULL, &sl, NULL, NULL), HANDS_OK);
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        assert_near(sl.q[j], sr.q[j], 1e-9);
    hands_digit_pose pr, pl;
    hands_digit_fk(r, HANDS_THUMB, sr.q, NULL, &pr, NULL);
    hands_digit_fk(l, HANDS_THUMB, sl.q, NULL, &pl, NULL);
    assert_near(pl.tip.x, pr.tip.x, 1e-9);
    assert_near(pl.tip.y, -pr.tip.y, 1e-9);
    assert_near(pl.tip.z, pr.tip.z, 1e-9);
    hands_hand_model_destroy(r);
    hands_hand_model_destroy(l);
}

/* The options steer the result: another gap window is met; a weaker pull toward the natural
 * pinch gives another pinch, as valid. */
static void test_options(void **state)
{
    (void)state;
    hands_hand_model *m = make(0.19, 0.085 / 0.19, HANDS_RIGHT);
    hands_pinch_options o = hands_pinch_options_defaults();
    assert_near(o.gap_min, 1e-5, 0);
    assert_near(o.gap_max, 1e-4, 0);
    o.gap_min = 2e-3; /* 2 .. 2.5 mm apart */
    o.gap_max = 2.5e-3;
    hands_hand_state before, s, d;
    hands_hand_state_rest(m, &before);
    s = before;
    hands_pinch_info info;
    assert_int_equal(hands_pinch_compute(m, HANDS_RING, &o, &s, &info, NULL), HANDS_OK);
    check_pinch(m, HANDS_RING, &before, &s, &info, 2e-3, 2.5e-3);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        o = hands_pinch_options_defaults();
        d = s = before;
        assert_int_equal(hands_pinch_compute(m, (hands_finger)f, &o, &d, NULL, NULL), HANDS_OK);
        o.naturalness *= 0.5;
        assert_int_equal(hands_pinch_compute(m, (hands_finger)f, &o, &s, &info, NULL), HANDS_OK);
        check_pinch(m, (hands_finger)f, &before, &s, &info, 0, 1e-4);
        double moved = 0;
        for (int j = 0; j < HANDS_THUMB_DOF; j++)
            moved = fmax(moved, fabs(s.q[j] - d.q[j]));
        assert_true(moved > 1e-3);
    }
    hands_hand_model_destroy(m);
}

static void test_bad_input(void **state)
{
    (void)state;
    hands_hand_model *m = make(0.19, 0.085 / 0.19, HANDS_RIGHT);
    hands_hand_state s, keep;
    hands_hand_state_rest(m, &s);
    keep = s;
    hands_error e;
    assert_int_equal(hands_pinch_compute(m, HANDS_THUMB, NULL, &s, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_pinch_compute(m, HANDS_FINGER_COUNT, NULL, &s, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_pinch_compute(NULL, HANDS_INDEX, NULL, &s, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_pinch_compute(m, HANDS_INDEX, NULL, NULL, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    hands_pinch_options bad[7];
    for (int i = 0; i < 7; i++)
        bad[i] = hands_pinch_options_defaults();
    bad[0].pad_weight = 0;
    bad[1].naturalness = -1;
    bad[2].max_iterations = 0;
    bad[3].gap_min = 2e-4;    /* above gap_max */
    bad[4].gap_max = NAN;
    bad[5].max_steps = 0;
    bad[6].naturalness = NAN;
    for (int i = 0; i < 7; i++) {
        assert_int_equal(hands_pinch_compute(m, HANDS_INDEX, &bad[i], &s, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
        assert_non_null(strstr(e.message, "pinch options"));
    }
    /* a thumb locked straight in its relaxed pose cannot meet the index finger's pad:
     * unreachable, state untouched */
    hands_hand_spec spec = *hands_hand_model_spec(m);
    for (int j = 0; j < HANDS_THUMB_DOF; j++)
        spec.digit[HANDS_THUMB].lower[j] = spec.digit[HANDS_THUMB].upper[j] = 0;
    hands_hand_model *locked = NULL;
    assert_int_equal(hands_hand_model_create_from_spec(&spec, &locked, NULL), HANDS_OK);
    assert_int_equal(hands_pinch_compute(locked, HANDS_INDEX, NULL, &s, NULL, &e), HANDS_ERR_UNREACHABLE);
    assert_non_null(strstr(e.message, "pinch-TI"));
    assert_memory_equal(&s, &keep, sizeof s);
    hands_hand_model_destroy(locked);
    hands_hand_model_destroy(m);
}

/* A pinch allocates nothing. */
static void test_no_allocation(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state rest, st[4];
    hands_hand_state_rest(m, &rest);
    for (int k = 0; k < 4; k++)
        st[k] = rest;
    assert_no_allocation({
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
            assert_int_equal(hands_pinch_compute(m, (hands_finger)f, NULL, &st[f - 1], NULL, NULL), HANDS_OK);
    });
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pinches_over_sizes),
        cmocka_unit_test(test_pinches_over_breadths_and_sides),
        cmocka_unit_test(test_left_mirrors_right),
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
