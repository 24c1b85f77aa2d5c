/* System postures: names and reserved names, the palm region (hand-computed box), rest, flat
 * and fist (fingertips in the region; the thumb touching but not inside a finger, over the
 * index or middle finger), the thumb where the anatomy puts it (radial and palmar at rest and
 * flat), no two links of different digits overlapping in any system posture (every pair, by
 * brute force), pinches as a set, the same for the models built from the WebXR generic hand's
 * two rigs, the maximum spreads. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "hands/pose.h"
#include "hands/rig.h"
#include "ref_geometry.h"

static hands_hand_model *make(double length, double breadth, hands_side side)
{
    hands_hand_params p = hands_hand_params_defaults();
    p.hand_length = length;
    p.hand_breadth = breadth;
    p.side = side;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create(&p, &m, NULL), HANDS_OK);
    return m;
}

static void test_names(void **state)
{
    (void)state;
    const char *expect[] = {"rest", "fist", "flat", "pinch-TI", "pinch-TM", "pinch-TR", "pinch-TL"};
    for (int i = 0; i < HANDS_SYSTEM_POSTURE_COUNT; i++) {
        assert_string_equal(hands_system_posture_name((hands_system_posture)i), expect[i]);
        hands_system_posture p;
        assert_true(hands_system_posture_from_name(expect[i], &p));
        assert_int_equal(p, i);
        assert_true(hands_posture_name_reserved(expect[i]));
    }
    assert_null(hands_system_posture_name(HANDS_SYSTEM_POSTURE_COUNT));
    assert_false(hands_system_posture_from_name("Fist", NULL));
    assert_false(hands_system_posture_from_name(NULL, NULL));
    const char *reserved[] = {"REST", "Fist", "fLaT", "pinch-", "pinch-TIM", "Pinch-xy"};
    for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
        assert_true(hands_posture_name_reserved(reserved[i]));
    const char *free_[] = {"rested", "my fist", "fist2", "pinch", "pinchTI", "flat hand", ""};
    for (size_t i = 0; i < sizeof free_ / sizeof free_[0]; i++)
        assert_false(hands_posture_name_reserved(free_[i]));
    assert_false(hands_posture_name_reserved(NULL));
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        hands_system_posture p = hands_pinch_posture((hands_finger)f);
        assert_int_equal(p, HANDS_POSTURE_PINCH_TI + f - 1);
        assert_int_equal(hands_pinch_finger(p), f);
    }
    assert_int_equal(hands_pinch_posture(HANDS_THUMB), HANDS_SYSTEM_POSTURE_COUNT);
    assert_int_equal(hands_pinch_finger(HANDS_POSTURE_FIST), HANDS_THUMB);
}

/* The default hand's region, from the numbers documented in src/kin/hand_model.c: the middle
 * MCP at x = L (1 - 0.277 - 0.170 - 0.108 + 0.03) = 0.475 L (the most distal knuckle, the
 * wrist joint 0.03 L behind the crease the lengths start from); the index MCP
 * at y = 0.25 B with a proximal radius 0.105 B, the little MCP at y = -0.44 B with 0.09 B. */
static void test_palm_region(void **state)
{
    (void)state;
    const double L = 0.19, B = 0.085;
    hands_hand_model *m = make(L, B, HANDS_RIGHT);
    hands_palm_region r = hands_palm_region_of(m);
    assert_near(r.x_max, 0.475 * L, 1e-12);
    assert_near(r.y_max, 0.355 * B, 1e-12);
    assert_near(r.y_min, -0.53 * B, 1e-12);
    assert_near(r.z_min, -0.25 * L, 1e-12);
    hands_vec3 in = {0.05, 0, -0.02}, above = {0.05, 0, 0.001}, beyond = {0.095, 0, -0.02}, deep = {0.05, 0, -0.05};
    assert_true(hands_palm_region_contains(&r, in));
    assert_false(hands_palm_region_contains(&r, above));
    assert_false(hands_palm_region_contains(&r, beyond));
    assert_false(hands_palm_region_contains(&r, deep));
    hands_hand_model_destroy(m);
    m = make(L, B, HANDS_LEFT); /* mirrored across the palm's XZ plane */
    r = hands_palm_region_of(m);
    assert_near(r.y_max, 0.53 * B, 1e-12);
    assert_near(r.y_min, -0.355 * B, 1e-12);
    hands_hand_model_destroy(m);
}

/* over: the thumb tip must lie over the index or middle finger (the default hands; the
 * rig-built hands' thumb, 14 % shorter at the metacarpal, does not reach round the curled
 * fingers: it ends with its proximal phalanx against the index finger's intermediate one, the
 * tip in front of the fist) */
static void check_fist(const hands_hand_model *m, const hands_system_postures *sys, bool over)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    const hands_hand_state *fist = &sys->posture[HANDS_POSTURE_FIST];
    hands_palm_region r = hands_palm_region_of(m);
    hands_vec3 j[HANDS_JOINT_COUNT];
    assert_int_equal(hands_hand_joint_positions(m, fist, NULL, j, NULL), HANDS_OK);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const double *q = fist->q + hands_finger_offset((hands_finger)f);
        assert_near(q[0], 0, 0);
        assert_near(q[1], sp->digit[f].upper[1], 0);
        assert_true(q[2] <= sp->digit[f].upper[2]);
        assert_near(q[3], 2.0 / 3.0 * q[2], 1e-12);
        /* a PIP may stop short of its limit where the curled finger met the thumb's thenar side
         * (a short or broad hand's index); the no-overlap check below covers it */
        assert_true(q[2] >= sp->digit[f].lower[2]);
        hands_vec3 tip = j[4 + 5 * f];
        if (q[2] < sp->digit[f].upper[2])
            continue; /* stopped by the thumb: not curled into the palm's region */
        if (!hands_palm_region_contains(&r, tip))
            print_error("%s tip (%.4f, %.4f, %.4f) outside the palm region\n", hands_finger_name((hands_finger)f), tip.x,
                        tip.y, tip.z);
        assert_true(hands_palm_region_contains(&r, tip));
    }
    /* the thumb: inside its limits, touching the fingers within 0.1 mm */
    assert_int_equal(hands_finger_check_limits(m, HANDS_THUMB, fist->q, 0), -1);
    ref_capsule t[5], c[5];
    int nt = ref_digit_capsules(m, HANDS_THUMB, fist->q, t);
    double least = INFINITY;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        int n = ref_digit_capsules(m, (hands_finger)f, fist->q + hands_finger_offset((hands_finger)f), c);
        for (int a = 0; a < nt; a++)
            for (int b = 0; b < n; b++)
                least = fmin(least, ref_capsule_gap(&t[a], &c[b]));
    }
    assert_true(least >= 0 && least <= 1e-4);
    assert_near(sys->fist_thumb_gap, least, 1e-9);
    if (!over)
        return;
    /* the thumb tip on the palm side, over the index or middle finger: within 25 mm (scaled
     * with the hand) of one of their intermediate phalanges */
    hands_vec3 tip = j[4];
    double near = INFINITY;
    for (int f = HANDS_INDEX; f <= HANDS_MIDDLE; f++)
        near = fmin(near, ref_point_segment(tip, j[5 * f + 2], j[5 * f + 3]));
    if (!(tip.z < 0 && near <= 0.025 * sp->hand_length / 0.19))
        print_error("fist thumb tip (%.4f, %.4f, %.4f), %.1f mm from the index/middle intermediate\n", tip.x, tip.y,
                    tip.z, 1000 * near);
    assert_true(tip.z < 0 && near <= 0.025 * sp->hand_length / 0.19);
}

static void test_rest_flat_fist(void **state)
{
    (void)state;
    const double sizes[][2] = {{0.14, 0.063}, {0.19, 0.085}, {0.22, 0.098}, {0.16, 0.094}, {0.22, 0.07}};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        hands_hand_model *m = make(sizes[k][0], sizes[k][1], k == 1 ? HANDS_LEFT : HANDS_RIGHT);
        hands_system_postures sys;
        hands_error e;
        assert_int_equal(hands_system_postures_compute(m, &sys, &e), HANDS_OK);
        hands_hand_state rest;
        hands_hand_state_rest(m, &rest);
        assert_memory_equal(&sys.posture[HANDS_POSTURE_REST], &rest, sizeof rest);
        /* flat: fingers straight, the thumb straight and pointing outward, its CMC extended and
         * adducted to their limits */
        const hands_digit_spec *td = &hands_hand_model_spec(m)->digit[HANDS_THUMB];
        const double *q = sys.posture[HANDS_POSTURE_FLAT].q;
        const double thumb[5] = {0, td->lower[1], td->lower[2], 0, 0};
        for (int j = 0; j < 5; j++)
            assert_near(q[j], thumb[j], 1e-15);
        for (int j = 5; j < HANDS_HAND_DOF; j++)
            assert_near(q[j], 0, 0);
        /* flat: the fingertips lie in the palm plane, ahead of the knuckles */
        hands_vec3 jp[HANDS_JOINT_COUNT];
        hands_hand_joint_positions(m, &sys.posture[HANDS_POSTURE_FLAT], NULL, jp, NULL);
        double side = k == 1 ? -1 : 1, L = sizes[k][0], B = sizes[k][1];
        /* the thumb tip radial of the index knuckle by a quarter of the breadth and not behind the
         * back of the hand (the default hand: y >= 0.05 m, z <= 0.01 m; WebXR generic hand's flat
         * thumb tip: 0.072 m radial, 0.056 m palmar) */
        assert_true(side * jp[4].y >= side * jp[6].y + 0.25 * B);
        assert_true(jp[4].z <= 0.01 * L / 0.19);
        if (k == 1)
            assert_true(-jp[4].y >= 0.05 && jp[4].z <= 0.01);
        /* rest: the thumb tip radial of the index knuckle and on the palm side */
        hands_hand_joint_positions(m, &rest, NULL, jp, NULL);
        assert_true(side * jp[4].y > side * jp[6].y && jp[4].z < 0);
        /* every system posture: no two links of different digits overlap (a pinch's own two
         * distal links touch on purpose) */
        for (int p = 0; p < HANDS_SYSTEM_POSTURE_COUNT; p++) {
            hands_finger pf = hands_pinch_finger((hands_system_posture)p);
            double g = ref_hand_min_gap(m, &sys.posture[p], (int)pf);
            if (!(g >= -1e-9))
                print_error("L %.2f B %.3f %s: links %.4f m deep\n", L, B, hands_system_posture_name((hands_system_posture)p), -g);
            assert_true(g >= -1e-9);
        }
        hands_hand_joint_positions(m, &sys.posture[HANDS_POSTURE_FLAT], NULL, jp, NULL);
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) /* at the knuckle's height */
            assert_near(jp[4 + 5 * f].z, hands_hand_model_spec(m)->digit[f].base.pos.z, 1e-12);
        check_fist(m, &sys, true);
        for (int f = 0; f < 4; f++) {
            assert_true(sys.pinch[f].tip_gap >= 0 && sys.pinch[f].tip_gap <= 1e-4);
            assert_true(sys.pinch[f].min_gap >= 0);
        }
        hands_hand_model_destroy(m);
    }
    assert_int_equal(hands_system_postures_compute(NULL, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
}

/* The model built from data/generic-hand/<side>.glb, as `hands model --from-rig` builds it. */
static hands_hand_model *rig_model(hands_side side)
{
    hands_rig_joints raw, palm;
    hands_hand_spec spec;
    hands_hand_model *m = NULL;
    hands_error e;
    const char *path = side == HANDS_LEFT ? "data/generic-hand/left.glb" : "data/generic-hand/right.glb";
    assert_int_equal(hands_rig_load(test_source_path(path), &raw, &e), HANDS_OK);
    assert_int_equal(hands_rig_palm_frame(&raw, side, &palm, NULL, &e), HANDS_OK);
    assert_int_equal(hands_hand_spec_from_rig(&palm, side, &spec, &e), HANDS_OK);
    assert_int_equal(hands_hand_model_create_from_spec(&spec, &m, &e), HANDS_OK);
    return m;
}

/* The rig-built hands, both sides (the right rig's index metacarpal passes 20 mm from the
 * thumb's CMC, where the default radii would overlap in every posture): every system posture
 * computes; no two links of different digits overlap in any of them (brute force); the pinches'
 * tips touch within 0.1 mm (an independent distance), the pads of TI .. TR face as on the
 * default hand (B/L 0.47), TL's meet tip first (the rig's little finger lies beyond the facing
 * thumb's reach: 1.13 rad from facing, within 1.2); the fist's fingers curled and its thumb
 * touching them within 0.1 mm. */
static void test_rig_models(void **state)
{
    (void)state;
    for (int sd = 0; sd < 2; sd++) {
        hands_side side = sd ? HANDS_LEFT : HANDS_RIGHT;
        hands_hand_model *m = rig_model(side);
        hands_system_postures sys;
        hands_error e;
        hands_status st = hands_system_postures_compute(m, &sys, &e);
        if (st != HANDS_OK)
            print_error("%s rig: %s\n", sd ? "left" : "right", e.message);
        assert_int_equal(st, HANDS_OK);
        for (int p = 0; p < HANDS_SYSTEM_POSTURE_COUNT; p++) {
            hands_finger pf = hands_pinch_finger((hands_system_posture)p);
            double g = ref_hand_min_gap(m, &sys.posture[p], (int)pf);
            if (!(g >= -1e-9))
                print_error("%s rig, %s: links %.4f m deep\n", sd ? "left" : "right",
                            hands_system_posture_name((hands_system_posture)p), -g);
            assert_true(g >= -1e-9);
        }
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
            const hands_hand_state *s = &sys.posture[hands_pinch_posture((hands_finger)f)];
            ref_capsule ct[5], cf[5];
            int nt = ref_digit_capsules(m, HANDS_THUMB, s->q, ct);
            int nf = ref_digit_capsules(m, (hands_finger)f, s->q + hands_finger_offset((hands_finger)f), cf);
            double tip_gap = ref_capsule_gap(&ct[nt - 1], &cf[nf - 1]);
            const hands_pinch_info *info = &sys.pinch[f - HANDS_INDEX];
            print_message("%s rig pinch-T%c: tip gap %.3g m, least link gap %.3g m, pads %.2f rad from facing\n",
                          sd ? "left" : "right", "TIMRL"[f], tip_gap, info->min_gap, info->direction_error);
            assert_true(tip_gap >= 0 && tip_gap <= 1e-4);
            assert_near(info->tip_gap, tip_gap, 1e-9);
            assert_true(info->direction_error <= (f <= HANDS_MIDDLE ? 0.5 : f == HANDS_RING ? 0.7 : 1.2));
        }
        check_fist(m, &sys, false);
        hands_hand_model_destroy(m);
    }
}

/* Spreads: hands_hand_max_spread per pair, the hand's the largest; the default hand scales
 * uniformly with its length at a fixed breadth ratio, so spreads scale with it. */
static void test_spreads(void **state)
{
    (void)state;
    hands_hand_model *a = make(0.19, 0.085, HANDS_RIGHT), *b = make(0.228, 0.102, HANDS_RIGHT);
    double sa[5], sb[5];
    double ha = hands_hand_spreads(a, sa), hb = hands_hand_spreads(b, sb);
    assert_near(sa[HANDS_THUMB], 0, 0);
    double best = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        assert_near(sa[f], hands_hand_max_spread(a, (hands_finger)f), 0);
        assert_true(sa[f] > 0.08 && sa[f] < 0.18); /* an adult's widest usable grip: 0.1 - 0.17 m */
        assert_near(sb[f], 1.2 * sa[f], 1e-9);
        best = fmax(best, sa[f]);
    }
    assert_near(ha, best, 0);
    assert_near(hb, 1.2 * ha, 1e-9);
    hands_hand_model_destroy(a);
    hands_hand_model_destroy(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_palm_region),
        cmocka_unit_test(test_rest_flat_fist),
        cmocka_unit_test(test_rig_models),
        cmocka_unit_test(test_spreads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
