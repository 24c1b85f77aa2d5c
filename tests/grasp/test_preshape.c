/* Hand structure, preshape and placement (paper 4.4.3, 4.4.4). Expected values worked out here
 * from the model's own numbers: the finger breadths (twice the intermediate phalanx radii) and
 * the maximum spreads give the structures of 2, 5 and 8 cm finger-side faces and of a tripod's
 * two breadths; the preshape's
 * aperture is met; the placed pinch line runs through the centre along the face normal, the
 * palm on its side; a preshaped hand does not penetrate the block it is placed on. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "core/vecmath.h"
#include "hands/body.h"
#include "hands/plan.h"

static double finger_breadth(const hands_hand_model *m)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    double w = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        w += 0.5 * sp->digit[f].radius[2];
    return w;
}

/* A third of the index-little knuckle distance. */
static double knuckle_pitch(const hands_hand_model *m)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    return fabs(sp->digit[HANDS_INDEX].base.pos.y - sp->digit[HANDS_LITTLE].base.pos.y) / 3;
}

/* 2, 5 and 8 cm faces, a 4 cm gap (every finger's spread covers it): side by side the fingers
 * lie a knuckle pitch (~2 cm on the default hand) apart and are ~1.5 cm broad, so 1, 2 and 4
 * fit: pinch-TI, three-TIM, five-TIMRL (the names count the thumb). */
static void test_structure_by_face_length(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double w = finger_breadth(m), pitch = knuckle_pitch(m);
    assert_true(w > 0.0125 && w < 0.0167);       /* so that the counts below follow */
    assert_true(pitch > 0.0175 && pitch < 0.022);
    const double lengths[3] = {0.02, 0.05, 0.08};
    const hands_structure want[3] = {HANDS_STRUCTURE_PINCH_TI, HANDS_STRUCTURE_THREE_TIM, HANDS_STRUCTURE_FIVE_TIMRL};
    for (int k = 0; k < 3; k++) {
        hands_structure_choice c;
        assert_int_equal(hands_plan_structure(m, lengths[k], 0.04, HANDS_STRUCTURE_AUTO, &c, NULL), HANDS_OK);
        int fit = 1;
        while (fit < 4 && fit * pitch + w <= lengths[k]) /* one more finger: another pitch */
            fit++;
        assert_int_equal(c.max_fingers, fit);
        assert_int_equal(c.structure, want[k]);
        assert_int_equal(c.spread_ok, 0x1eu);
    }
    hands_hand_model_destroy(m);
}

/* The tripod: a face two finger breadths long, shorter than a breadth and a pitch, takes the
 * index and middle finger (three-TIM); a little shorter, the index alone; three breadths, still
 * two. */
static void test_structure_tripod(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double w = finger_breadth(m), pitch = knuckle_pitch(m);
    assert_true(2 * w + 0.0005 < w + pitch); /* fanned out a pitch apart, two would not fit */
    hands_structure_choice c;
    assert_int_equal(hands_plan_structure(m, 2 * w + 0.0005, 0.04, HANDS_STRUCTURE_AUTO, &c, NULL), HANDS_OK);
    assert_int_equal(c.max_fingers, 2);
    assert_int_equal(c.structure, HANDS_STRUCTURE_THREE_TIM);
    assert_int_equal(hands_plan_structure(m, 2 * w - 0.0005, 0.04, HANDS_STRUCTURE_AUTO, &c, NULL), HANDS_OK);
    assert_int_equal(c.max_fingers, 1);
    assert_int_equal(c.structure, HANDS_STRUCTURE_PINCH_TI);
    /* three breadths still take two: a third finger needs two pitches and a breadth */
    assert_true(3 * w + 0.0005 < 2 * pitch + w);
    assert_int_equal(hands_plan_structure(m, 3 * w + 0.0005, 0.04, HANDS_STRUCTURE_AUTO, &c, NULL), HANDS_OK);
    assert_int_equal(c.max_fingers, 2);
    hands_hand_model_destroy(m);
}

/* The small tripod: an object narrower than two breadths both ways (a 2 cm ball: its free
 * length a quarter round, pi r / 2) may be taken by three-TIM, forced, while the choice stays
 * the pinch; a 4 cm gap is no small object. */
static void test_structure_small_tripod(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double w = finger_breadth(m);
    hands_structure_choice c;
    assert_int_equal(hands_plan_structure(m, HANDS_PI * 0.01 / 2, 0.02, HANDS_STRUCTURE_AUTO, &c, NULL), HANDS_OK);
    assert_true(HANDS_PI * 0.01 / 2 < 2 * w && 0.02 < 2 * w);
    assert_true(c.small_tripod);
    assert_int_equal(c.structure, HANDS_STRUCTURE_PINCH_TI);
    assert_true(c.valid & (1u << HANDS_STRUCTURE_THREE_TIM));
    assert_false(c.valid & (1u << HANDS_STRUCTURE_FOUR_TIMR));
    assert_int_equal(hands_plan_structure(m, HANDS_PI * 0.01 / 2, 0.02, HANDS_STRUCTURE_THREE_TIM, &c, NULL), HANDS_OK);
    assert_int_equal(c.structure, HANDS_STRUCTURE_THREE_TIM);
    assert_int_equal(hands_plan_structure(m, HANDS_PI * 0.01 / 2, 2 * w + 0.001, HANDS_STRUCTURE_AUTO, &c, NULL), HANDS_OK);
    assert_false(c.small_tripod);
    assert_false(c.valid & (1u << HANDS_STRUCTURE_THREE_TIM));
    hands_hand_model_destroy(m);
}

/* The tips of thumb, index and middle finger of a hand state (palm frame). */
static void three_tips(const hands_hand_model *m, const hands_hand_state *s, v3 *thumb, v3 *index, v3 *middle)
{
    hands_digit_pose a, b, c;
    assert_int_equal(hands_digit_fk(m, HANDS_THUMB, s->q, NULL, &a, NULL), HANDS_OK);
    assert_int_equal(hands_digit_fk(m, HANDS_INDEX, s->q + hands_finger_offset(HANDS_INDEX), NULL, &b, NULL), HANDS_OK);
    assert_int_equal(hands_digit_fk(m, HANDS_MIDDLE, s->q + hands_finger_offset(HANDS_MIDDLE), NULL, &c, NULL), HANDS_OK);
    *thumb = a.tip, *index = b.tip, *middle = c.tip;
}

/* |cos| of the angle between the line from the thumb's tip to the fingers' middle and the row
 * from the index's tip to the middle's: 1 along the row, 0 across it. */
static double row_cosine(v3 thumb, v3 index, v3 middle)
{
    v3 row = v3_normalize_or(v3_sub(middle, index), v3_make(0, 0, 0));
    return fabs(v3_dot(v3_normalize_or(v3_sub(v3_lerp(index, middle, 0.5), thumb), row), row));
}

/* The small tripod's preshape, measured here by the digits' forward kinematics: the aperture
 * from the thumb's pad to the middle of the two fingers' pads is the one asked for; index and
 * middle keep their pinch postures' abduction; the thumb opposes the pair: the line from its
 * tip to their middle runs across the row from the index's tip to the middle's, not along it
 * (the one-finger preshape at the same aperture, for contrast, has it nearer the row); too wide
 * is unreachable. */
static void test_preshape_tripod(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    static hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    for (double aperture = 0.035; aperture <= 0.0651; aperture += 0.015) {
        hands_preshape p, plain;
        assert_no_allocation(assert_int_equal(hands_plan_preshape_tripod(m, &sys, aperture, &p, NULL), HANDS_OK));
        v3 t, i, mid;
        three_tips(m, &p.state, &t, &i, &mid);
        v3 between = v3_lerp(i, mid, 0.5);
        double got = v3_dist(t, between) - sp->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1] -
                     sp->digit[HANDS_INDEX].radius[HANDS_FINGER_DOF - 1];
        assert_near(got, aperture, 1e-6);
        assert_true(test_dist(p.finger_tip, between) < 1e-12 && test_dist(p.thumb_tip, t) < 1e-12);
        assert_true(p.t == 2 && p.pinch_finger == HANDS_INDEX);
        for (int f = HANDS_INDEX; f <= HANDS_MIDDLE; f++)
            assert_near(p.state.q[hands_finger_offset((hands_finger)f)],
                        sys.posture[hands_pinch_posture((hands_finger)f)].q[hands_finger_offset((hands_finger)f)], 1e-12);
        assert_int_equal(hands_plan_preshape(m, &sys, HANDS_STRUCTURE_THREE_TIM, aperture, &plain, NULL), HANDS_OK);
        v3 pt, pi, pm;
        three_tips(m, &plain.state, &pt, &pi, &pm);
        double along = row_cosine(t, i, mid), plain_along = row_cosine(pt, pi, pm);
        print_message("aperture %.3f: the pinch line along the row %.2f (tripod) %.2f (plain)\n", aperture, along, plain_along);
        assert_true(along < 0.5 && along < plain_along);
    }
    hands_preshape p;
    hands_error e;
    assert_int_equal(hands_plan_preshape_tripod(m, &sys, 0.5, &p, &e), HANDS_ERR_UNREACHABLE);
    assert_int_equal(hands_plan_preshape_tripod(NULL, &sys, 0.04, &p, &e), HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_model_destroy(m);
}

/* A gap only the widest spreads cover: the fingers whose spread falls short drop out. */
static void test_structure_by_spread(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double sp[HANDS_FINGER_COUNT], lo = INFINITY, hi = 0;
    hands_hand_spreads(m, sp);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        lo = fmin(lo, sp[f]), hi = fmax(hi, sp[f]);
    double gap = 0.5 * (lo + hi);
    unsigned ok = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        if (sp[f] >= gap)
            ok |= 1u << f;
    hands_structure_choice c;
    assert_int_equal(hands_plan_structure(m, 0.08, gap, HANDS_STRUCTURE_AUTO, &c, NULL), HANDS_OK);
    assert_int_equal(c.spread_ok, ok);
    assert_int_equal(hands_structure_fingers(c.structure) & ~HANDS_FINGER_BIT_THUMB & ~ok, 0u);
    /* wider than every spread: none */
    hands_error e;
    assert_int_equal(hands_plan_structure(m, 0.08, hi + 0.01, HANDS_STRUCTURE_AUTO, &c, &e), HANDS_ERR_UNREACHABLE);
    /* a forced structure that does not fit names the valid ones */
    assert_int_equal(hands_plan_structure(m, 0.02, 0.04, HANDS_STRUCTURE_FIVE_TIMRL, &c, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "five-TIMRL"));
    assert_non_null(strstr(e.message, "pinch-TI"));
    assert_int_equal(hands_plan_structure(m, 0.02, 0.04, HANDS_STRUCTURE_PINCH_TM, &c, NULL), HANDS_OK);
    assert_int_equal(c.structure, HANDS_STRUCTURE_PINCH_TM);
    hands_hand_model_destroy(m);
}

/* The preshape meets the aperture (between the pads' surfaces), keeps the fingers outside the
 * structure curled, and is out of reach beyond the flat hand. */
static void test_preshape_aperture(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    for (int k = 0; k < 5; k++) {
        double a = 0.01 + 0.015 * k;
        hands_preshape p;
        assert_int_equal(hands_plan_preshape(m, &sys, HANDS_STRUCTURE_THREE_TIM, a, &p, NULL), HANDS_OK);
        assert_int_equal(p.pinch_finger, HANDS_INDEX);
        double got = test_dist(p.thumb_tip, p.finger_tip) - sp->digit[0].radius[4] - sp->digit[1].radius[3];
        assert_near(got, a, 2e-6);
        assert_near(p.aperture, got, 1e-12);
        for (int j = 0; j < HANDS_FINGER_DOF; j++) /* the ring and little fingers: fist */
            assert_near(p.state.q[13 + j], sys.posture[HANDS_POSTURE_FIST].q[13 + j], 0);
        /* the middle finger as far along its widest -> flat -> rest -> pinch-TM path */
        double wt[HANDS_THUMB_DOF], wf[HANDS_FINGER_DOF];
        hands_hand_max_spread_posture(m, HANDS_MIDDLE, wt, wf);
        const double *from = p.t < -1 ? sys.posture[HANDS_POSTURE_FLAT].q + 9 : sys.posture[HANDS_POSTURE_REST].q + 9;
        const double *to = p.t < -1 ? wf : p.t < 0 ? sys.posture[HANDS_POSTURE_FLAT].q + 9 : sys.posture[HANDS_POSTURE_PINCH_TM].q + 9;
        double k = p.t < -1 ? -1 - p.t : fabs(p.t);
        for (int j = 0; j < HANDS_FINGER_DOF; j++)
            assert_near(p.state.q[9 + j], from[j] + k * (to[j] - from[j]), 1e-12);
    }
    hands_preshape p;
    assert_int_equal(hands_plan_preshape(m, &sys, HANDS_STRUCTURE_PINCH_TI, 0.5, &p, NULL), HANDS_ERR_UNREACHABLE);
    hands_hand_model_destroy(m);
}

/* Hooked: the three-TIM preshape of a 7.5 cm aperture with its index and middle MCP 0.3 rad
 * straighter and PIP 0.3 rad more bent: the thumb and the ring and little fingers untouched;
 * the index's proximal phalanx nearer the palm's plane (its PIP higher, palm frame +Z) and the
 * rest of it bent down from there; the tip and the aperture recomputed from the angles. */
static void test_preshape_hook(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    hands_preshape p, h;
    assert_int_equal(hands_plan_preshape(m, &sys, HANDS_STRUCTURE_THREE_TIM, 0.075, &p, NULL), HANDS_OK);
    assert_int_equal(hands_plan_preshape_hook(m, &p, HANDS_STRUCTURE_THREE_TIM, 0.3, &h, NULL), HANDS_OK);
    for (int j = 0; j < HANDS_THUMB_DOF; j++)
        assert_true(h.state.q[j] == p.state.q[j]);
    for (int j = 13; j < HANDS_HAND_DOF; j++) /* ring and little */
        assert_true(h.state.q[j] == p.state.q[j]);
    for (int f = HANDS_INDEX; f <= HANDS_MIDDLE; f++) {
        int o = hands_finger_offset((hands_finger)f);
        const hands_digit_spec *d = &sp->digit[f];
        assert_near(h.state.q[o + 1], fmax(d->lower[1], p.state.q[o + 1] - 0.3), 1e-12);
        assert_near(h.state.q[o + 2], fmin(d->upper[2], p.state.q[o + 2] + 0.3), 1e-12);
        assert_true(h.state.q[o + 3] > p.state.q[o + 3]); /* the DIP follows the PIP */
        assert_int_equal(hands_finger_check_limits(m, (hands_finger)f, h.state.q + o, 1), -1); /* q4 = f(q3) */
    }
    hands_digit_pose tip;
    assert_int_equal(hands_digit_fk(m, HANDS_INDEX, h.state.q + hands_finger_offset(HANDS_INDEX), NULL, &tip, NULL),
                     HANDS_OK);
    assert_true(test_dist(tip.tip, h.finger_tip) < 1e-12);
    assert_true(test_dist(h.thumb_tip, p.thumb_tip) < 1e-12);
    hands_digit_pose plain;
    assert_int_equal(hands_digit_fk(m, HANDS_INDEX, p.state.q + hands_finger_offset(HANDS_INDEX), NULL, &plain, NULL),
                     HANDS_OK);
    print_message("index PIP %.1f -> %.1f mm, tip %.1f -> %.1f mm below the palm; aperture %.1f -> %.1f mm\n",
                  -1e3 * plain.frame[1].pos.z, -1e3 * tip.frame[1].pos.z, -1e3 * p.finger_tip.z, -1e3 * h.finger_tip.z,
                  1e3 * p.aperture, 1e3 * h.aperture);
    /* the proximal phalanx nearer the palm's plane, the rest bent down from it: a hook */
    assert_true(tip.frame[1].pos.z > plain.frame[1].pos.z + 0.005);
    assert_true(tip.tip.z < tip.frame[1].pos.z - 0.01);
    double got = test_dist(h.thumb_tip, h.finger_tip) - sp->digit[0].radius[4] - sp->digit[1].radius[3];
    assert_near(h.aperture, got, 1e-12);
    assert_true(fabs(h.aperture - p.aperture) < 0.02);
    /* in place, and bad input */
    hands_preshape q = p;
    assert_int_equal(hands_plan_preshape_hook(m, &q, HANDS_STRUCTURE_THREE_TIM, 0.3, &q, NULL), HANDS_OK);
    assert_memory_equal(&q, &h, sizeof q);
    hands_error e;
    assert_int_equal(hands_plan_preshape_hook(m, &p, HANDS_STRUCTURE_THREE_TIM, -0.1, &h, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_plan_preshape_hook(m, &p, HANDS_STRUCTURE_THREE_TIM, 1.5, &h, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_plan_preshape_hook(NULL, &p, HANDS_STRUCTURE_THREE_TIM, 0.3, &h, NULL), HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_model_destroy(m);
}

/* Placed on a 4 cm block's x faces, the palm on its +y side: the pinch line passes within 1 mm of
 * the centre and within 2 degrees of the face normal, the palm faces the block, and opened
 * 1.5 cm wider than the block no part of the preshaped hand is inside it. */
static void test_place_on_block(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        hands_hand_model *m = test_hand_model(side ? HANDS_LEFT : HANDS_RIGHT);
        hands_system_postures sys;
        assert_int_equal(hands_system_postures_compute(m, &sys, NULL), HANDS_OK);
        hands_primitive block = {HANDS_PRIMITIVE_BLOCK, {0.04, 0.05, 0.06}, xform_make(quat_identity(), v3_make(0.4, 0.1, 0.2))};
        hands_preshape p;
        assert_int_equal(hands_plan_preshape(m, &sys, HANDS_STRUCTURE_PINCH_TI, 0.04 + 0.015, &p, NULL), HANDS_OK);
        v3 pinch = v3_make(1, 0, 0), up = v3_make(0, 1, 0);
        hands_transform palm;
        assert_int_equal(hands_plan_place(m, &p, block.pose.pos, pinch, up, HANDS_GRASP_MODE_PALMAR, &palm, NULL), HANDS_OK);
        v3 t = xform_apply(palm, p.thumb_tip), f = xform_apply(palm, p.finger_tip);
        v3 d = v3_normalize_or(v3_sub(f, t), v3_make(0, 0, 0));
        /* distance from the centre to the line t-f */
        v3 c = v3_sub(block.pose.pos, t);
        double off = v3_norm(v3_sub(c, v3_scale(d, v3_dot(c, d))));
        assert_true(off < 1e-3);
        assert_true(acos(fmin(1, v3_dot(d, pinch))) < 2 * 3.14159265358979 / 180);
        assert_near(test_dist(v3_lerp(t, f, 0.5), block.pose.pos), 0, 1e-9);
        v3 facing = quat_rotate(palm.rot, v3_make(0, 0, -1));
        assert_true(facing.y < -0.7); /* the palm faces the block, from +y */
        hands_body b;
        assert_int_equal(hands_body_of_hand(m, &p.state, &palm, &b, NULL), HANDS_OK);
        double dist;
        int at;
        assert_int_equal(hands_body_primitive_distance(&b, &block, &dist, &at, NULL), HANDS_OK);
        if (!(dist > 0))
            print_error("part %d (kind %d digit %d link %d) %.4f m inside\n", at, b.part[at].kind, b.part[at].digit,
                        b.part[at].link, -dist);
        assert_true(dist > 0);
        /* lateral: the palm turned a quarter about the pinch line */
        assert_int_equal(hands_plan_place(m, &p, block.pose.pos, pinch, up, HANDS_GRASP_MODE_LATERAL, &palm, NULL), HANDS_OK);
        facing = quat_rotate(palm.rot, v3_make(0, 0, -1));
        assert_near(facing.y, 0, 1e-9);
        hands_hand_model_destroy(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_structure_by_face_length),
        cmocka_unit_test(test_structure_tripod),
        cmocka_unit_test(test_structure_small_tripod),
        cmocka_unit_test(test_preshape_tripod),
        cmocka_unit_test(test_structure_by_spread),
        cmocka_unit_test(test_preshape_aperture),
        cmocka_unit_test(test_preshape_hook),
        cmocka_unit_test(test_place_on_block),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
