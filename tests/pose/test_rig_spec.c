/* A hand model from a rig (src/pose/rig_spec.c): the knuckles and bone lengths are the rig's
 * (distances computed here from the rig's joints), the size follows the default model's
 * proportions, the capsule radii are the default's but for the thumb's metacarpal where the
 * rig's index metacarpal passes close to the CMC, the built model reaches the rig's bind pose to
 * 2 mm, and bad rigs are refused. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hands/rig.h"

static void rig_palm(const char *side, hands_rig_joints *p)
{
    char path[64];
    snprintf(path, sizeof path, "data/generic-hand/%s.glb", side);
    hands_rig_joints w;
    hands_error e;
    assert_int_equal(hands_rig_load(test_source_path(path), &w, &e), HANDS_OK);
    assert_int_equal(hands_rig_palm_frame(&w, !strcmp(side, "left") ? HANDS_LEFT : HANDS_RIGHT, p, NULL, &e), HANDS_OK);
}

/* Right-hand coordinates of joint k. */
static hands_vec3 R(const hands_rig_joints *p, int k, hands_side side)
{
    hands_vec3 v = p->position[k];
    if (side == HANDS_LEFT)
        v.y = -v.y;
    return v;
}

/* The gap between the thumb's metacarpal capsule at the CMC and the index metacarpal's capsule;
 * *dist the CMC's distance to that metacarpal (ternary search along it). */
static double cmc_clearance(const hands_hand_spec *s, double *dist)
{
    const hands_digit_spec *d = &s->digit[HANDS_INDEX];
    hands_vec3 a = d->metacarpal, b = d->base.pos, cmc = s->digit[HANDS_THUMB].base.pos;
    double lo = 0, hi = 1;
    for (int i = 0; i < 200; i++) {
        double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
        hands_vec3 p1 = {a.x + m1 * (b.x - a.x), a.y + m1 * (b.y - a.y), a.z + m1 * (b.z - a.z)};
        hands_vec3 p2 = {a.x + m2 * (b.x - a.x), a.y + m2 * (b.y - a.y), a.z + m2 * (b.z - a.z)};
        if (test_dist(p1, cmc) < test_dist(p2, cmc))
            hi = m2;
        else
            lo = m1;
    }
    hands_vec3 p = {a.x + lo * (b.x - a.x), a.y + lo * (b.y - a.y), a.z + lo * (b.z - a.z)};
    *dist = test_dist(p, cmc);
    return *dist - d->metacarpal_radius - s->digit[HANDS_THUMB].radius[2];
}

static void test_lengths_and_knuckles_are_the_rigs(void **state)
{
    (void)state;
    for (int sd = 0; sd < 2; sd++) {
        hands_side side = sd ? HANDS_LEFT : HANDS_RIGHT;
        hands_rig_joints p;
        rig_palm(sd ? "left" : "right", &p);
        hands_hand_spec s;
        hands_error e;
        assert_int_equal(hands_hand_spec_from_rig(&p, side, &s, &e), HANDS_OK);
        assert_int_equal(s.side, side);
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
            int b = 5 + 5 * (f - 1);
            const hands_digit_spec *d = &s.digit[f];
            assert_near(test_dist(d->metacarpal, R(&p, b, side)), 0, 1e-15);
            assert_near(test_dist(d->base.pos, R(&p, b + 1, side)), 0, 1e-15);
            for (int k = 0; k < 3; k++)
                assert_near(d->link[k + 1].a, test_dist(R(&p, b + 1 + k, side), R(&p, b + 2 + k, side)), 1e-12);
        }
        /* the thumb: its CMC, and the CMC -> MCP -> IP -> tip distances of the built model */
        hands_hand_model *m = NULL;
        assert_int_equal(hands_hand_model_create_from_spec(&s, &m, &e), HANDS_OK);
        assert_near(test_dist(s.digit[HANDS_THUMB].base.pos, R(&p, 1, side)), 0, 1e-15);
        double q[5] = {0.3, 0.2, 0.1, 0.4, 0.5};
        hands_digit_pose dp;
        assert_int_equal(hands_digit_fk(m, HANDS_THUMB, q, NULL, &dp, NULL), HANDS_OK);
        assert_near(test_dist(dp.frame[2].pos, dp.base.pos), test_dist(p.position[1], p.position[2]), 1e-12);
        assert_near(test_dist(dp.frame[3].pos, dp.frame[2].pos), test_dist(p.position[2], p.position[3]), 1e-12);
        assert_near(test_dist(dp.frame[4].pos, dp.frame[3].pos), test_dist(p.position[3], p.position[4]), 1e-12);
        /* the thumb keeps the default's orientation and DH angles at this size */
        hands_hand_params hp = {s.hand_length, s.hand_breadth, side, HANDS_PRESET_ANATOMICAL};
        hands_hand_spec def;
        assert_int_equal(hands_hand_spec_default(&hp, &def, NULL), HANDS_OK);
        assert_memory_equal(&s.digit[HANDS_THUMB].base.rot, &def.digit[HANDS_THUMB].base.rot, sizeof(hands_quat));
        for (int j = 0; j < 5; j++) {
            assert_near(s.digit[HANDS_THUMB].link[j].alpha, def.digit[HANDS_THUMB].link[j].alpha, 0);
            assert_near(s.digit[HANDS_THUMB].link[j].theta, def.digit[HANDS_THUMB].link[j].theta, 0);
            assert_near(s.digit[HANDS_THUMB].lower[j], def.digit[HANDS_THUMB].lower[j], 0);
            assert_near(s.digit[HANDS_THUMB].upper[j], def.digit[HANDS_THUMB].upper[j], 0);
        }
        /* the radii are the default's, but the thumb's metacarpal: thinned on the right rig, whose
         * index metacarpal passes 20 mm from the CMC, to leave 0.01 B between them there */
        for (int f = 0; f < HANDS_FINGER_COUNT; f++)
            for (int j = 0; j < s.digit[f].dof; j++)
                if (f != HANDS_THUMB || j != 2)
                    assert_near(s.digit[f].radius[j], def.digit[f].radius[j], 0);
        double dist, clear = cmc_clearance(&s, &dist);
        print_message("%s rig: CMC %.2f mm from the index metacarpal, thumb metacarpal radius %.2f mm, clearance"
                      " %.2f mm\n", sd ? "left" : "right", 1e3 * dist, 1e3 * s.digit[HANDS_THUMB].radius[2], 1e3 * clear);
        if (sd == 0) {
            assert_true(s.digit[HANDS_THUMB].radius[2] < def.digit[HANDS_THUMB].radius[2]);
            assert_near(clear, 0.01 * s.hand_breadth, 1e-9);
        } else {
            assert_near(s.digit[HANDS_THUMB].radius[2], def.digit[HANDS_THUMB].radius[2], 0);
            assert_true(clear > 0.01 * s.hand_breadth);
        }
        /* the size: the middle finger's chain over the default's chain fraction */
        const hands_digit_spec *dm = &def.digit[HANDS_MIDDLE];
        double frac = (test_dist(dm->base.pos, (hands_vec3){0, 0, 0}) + dm->link[1].a + dm->link[2].a + dm->link[3].a) /
                      def.hand_length;
        double chain = test_dist(p.position[11], p.position[0]) + test_dist(p.position[11], p.position[12]) +
                       test_dist(p.position[12], p.position[13]) + test_dist(p.position[13], p.position[14]);
        assert_near(s.hand_length, chain / frac, 1e-12);
        assert_true(frac > 0.9 && frac < 1.0); /* the tip joint is the pad centre, short of the end */
        print_message("%s rig: hand length %.4f m, breadth %.4f m (middle chain %.4f m, %.3f of L on the default)\n",
                      sd ? "left" : "right", s.hand_length, s.hand_breadth, chain, frac);
        hands_hand_model_destroy(m);
    }
}

/* The rig-built model takes the rig's bind pose: every joint within 2 mm, each finger with
 * about zero abduction (frame 0 turned to the finger), and the JSON save keeps it. */
static void test_the_bind_pose_is_reached(void **state)
{
    (void)state;
    for (int sd = 0; sd < 2; sd++) {
        hands_side side = sd ? HANDS_LEFT : HANDS_RIGHT;
        hands_rig_joints p;
        rig_palm(sd ? "left" : "right", &p);
        hands_hand_spec s;
        hands_hand_model *m = NULL;
        hands_error e;
        assert_int_equal(hands_hand_spec_from_rig(&p, side, &s, &e), HANDS_OK);
        assert_int_equal(hands_hand_model_create_from_spec(&s, &m, &e), HANDS_OK);
        hands_hand_state st;
        hands_posture_fit_result r;
        assert_int_equal(hands_posture_fit(m, &p, NULL, &st, &r, &e), HANDS_OK);
        print_message("%s rig on its own model: max %.2f mm (%s), rms %.2f mm; thumb %.2f index %.2f middle %.2f"
                      " ring %.2f little %.2f mm\n", sd ? "left" : "right", 1e3 * r.max_residual,
                      hands_joint_name(r.worst_joint), 1e3 * r.rms_residual, 1e3 * r.digit_max_residual[0],
                      1e3 * r.digit_max_residual[1], 1e3 * r.digit_max_residual[2], 1e3 * r.digit_max_residual[3],
                      1e3 * r.digit_max_residual[4]);
        assert_true(r.max_residual <= 0.002);
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
            assert_true(fabs(st.q[hands_finger_offset((hands_finger)f)]) < 0.05);
            /* the straight finger (q = 0) points along the palm plane */
            hands_quat qb = s.digit[f].base.rot;
            double x0z = 2 * (qb.x * qb.z - qb.w * qb.y); /* z of the rotated x axis */
            assert_true(fabs(x0z) < 0.05);
        }
        /* through the model file */
        char *json = NULL;
        hands_hand_model *back = NULL;
        assert_int_equal(hands_hand_model_to_json(m, &json, &e), HANDS_OK);
        assert_int_equal(hands_hand_model_parse(json, strlen(json), &back, &e), HANDS_OK);
        hands_posture_fit_result r2;
        assert_int_equal(hands_posture_fit(back, &p, NULL, &st, &r2, &e), HANDS_OK);
        assert_near(r2.max_residual, r.max_residual, 1e-6);
        free(json);
        hands_hand_model_destroy(back);
        hands_hand_model_destroy(m);
    }
}

static void test_bad_rigs_are_refused(void **state)
{
    (void)state;
    hands_rig_joints p, b;
    rig_palm("right", &p);
    hands_hand_spec s;
    hands_error e;
    b = p; /* a rig in centimetres */
    for (int k = 0; k < HANDS_JOINT_COUNT; k++)
        b.position[k] = (hands_vec3){100 * p.position[k].x, 100 * p.position[k].y, 100 * p.position[k].z};
    assert_int_equal(hands_hand_spec_from_rig(&b, HANDS_RIGHT, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "metres"));
    b = p; /* a distal phalanx of zero length */
    b.position[14] = b.position[13];
    assert_int_equal(hands_hand_spec_from_rig(&b, HANDS_RIGHT, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "middle-finger-phalanx-distal -> middle-finger-tip"));
    b = p; /* a knuckle span of 2 cm */
    b.position[21].y = b.position[6].y - 0.02;
    assert_int_equal(hands_hand_spec_from_rig(&b, HANDS_RIGHT, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "breadth"));
    b = p;
    b.present[3] = 0;
    assert_int_equal(hands_hand_spec_from_rig(&b, HANDS_RIGHT, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "thumb-phalanx-distal"));
    b = p;
    b.position[7].z = NAN;
    assert_int_equal(hands_hand_spec_from_rig(&b, HANDS_RIGHT, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "index-finger-phalanx-intermediate"));
    b = p; /* the index metacarpal's base on the thumb's CMC: no thumb metacarpal capsule fits */
    b.position[5] = b.position[1];
    assert_int_equal(hands_hand_spec_from_rig(&b, HANDS_RIGHT, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "index finger's metacarpal"));
    assert_int_equal(hands_hand_spec_from_rig(&p, (hands_side)4, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_hand_spec_from_rig(NULL, HANDS_RIGHT, &s, &e), HANDS_ERR_INVALID_ARGUMENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lengths_and_knuckles_are_the_rigs),
        cmocka_unit_test(test_the_bind_pose_is_reached),
        cmocka_unit_test(test_bad_rigs_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
