/* Forward kinematics of the hand against independent computations: the planar closed form of
 * a flexing finger, a DH product worked out by hand, rigid placement in the world, mirroring,
 * and the WebXR joint set. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "hands/hand.h"

#define PI 3.14159265358979323846

/* First column of a quaternion's rotation matrix, by the textbook formula. */
static hands_vec3 quat_x_axis(hands_quat q)
{
    hands_vec3 v = {1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y + q.w * q.z), 2 * (q.x * q.z - q.w * q.y)};
    return v;
}

/* Finger tip in closed form: the finger plane contains the palm normal and the finger's rest
 * direction u turned by q1 about the normal; in that plane the tip is the MCP plus
 * sum L_k (cos s_k, -sin s_k) with cumulative flexion s_k (flexion curls toward -Z). */
static void test_finger_tip_closed_form(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_hand_spec *s = hands_hand_model_spec(m);
    test_rng rng;
    test_rng_seed(&rng, 3);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &s->digit[f];
        hands_vec3 u0 = quat_x_axis(d->base.rot);
        double yaw = atan2(u0.y, u0.x);
        for (int k = 0; k < 200; k++) {
            double q[4] = {k < 100 ? 0 : test_rng_uniform(&rng, -0.3, 0.3), test_rng_uniform(&rng, 0, 1.5),
                           test_rng_uniform(&rng, 0, 1.7), 0};
            q[3] = 2.0 / 3.0 * q[2];
            double s1 = q[1], s2 = s1 + q[2], s3 = s2 + q[3];
            double L1 = d->link[1].a, L2 = d->link[2].a, L3 = d->link[3].a;
            double h = L1 * cos(s1) + L2 * cos(s2) + L3 * cos(s3);
            double v = L1 * sin(s1) + L2 * sin(s2) + L3 * sin(s3);
            hands_digit_pose p;
            assert_int_equal(hands_digit_fk(m, (hands_finger)f, q, NULL, &p, NULL), HANDS_OK);
            assert_near(p.tip.x, d->base.pos.x + h * cos(yaw + q[0]), 1e-14);
            assert_near(p.tip.y, d->base.pos.y + h * sin(yaw + q[0]), 1e-14);
            assert_near(p.tip.z, d->base.pos.z - v, 1e-14);
        }
    }
    hands_hand_model_destroy(m);
}

/* The middle finger (frame 0 at (xm, 0, 0), axes = palm axes) at q = (pi/2, pi/2, pi/2, 0),
 * multiplied out by hand:
 *   link 1: Rz(90) Rx(-90) -> x1 = (0,1,0), y1 = (0,0,-1), z1 = (-1,0,0)
 *   link 2: Rz(90) then a = L1 along the new x, i.e. along y1: + (0, 0, -L1); x2 = y1, y2 = -x1
 *   link 3: Rz(90), + L2 along y2 = (0,-1,0); x3 = y2 = (0,-1,0), y3 = -x2 = (0,0,1)
 *   link 4: Rz(0),  + L3 along x3, then Rx(alpha4) turns the pad about the bone.
 * tip = (xm, -L2 - L3, -L1); last frame x = (0,-1,0), y = (0,0,1), z = x X y = (-1,0,0), so the
 * pad (y after Rx(alpha4)) = cos(alpha4) y + sin(alpha4) z = (-sin alpha4, 0, cos alpha4). */
static void test_middle_finger_dh_by_hand(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[HANDS_MIDDLE];
    double q[4] = {PI / 2, PI / 2, PI / 2, 0};
    hands_digit_pose p;
    assert_int_equal(hands_digit_fk(m, HANDS_MIDDLE, q, NULL, &p, NULL), HANDS_OK);
    double xm = d->base.pos.x, L1 = d->link[1].a, L2 = d->link[2].a, L3 = d->link[3].a;
    assert_near(d->base.pos.y, 0, 1e-15);
    assert_near(p.tip.x, xm, 1e-15);
    assert_near(p.tip.y, -L2 - L3, 1e-15);
    assert_near(p.tip.z, -L1, 1e-15);
    assert_near(p.frame[1].pos.z, -L1, 1e-15); /* the PIP */
    double a4 = d->link[3].alpha;
    assert_near(p.pad_normal.x, -sin(a4), 1e-15);
    assert_near(p.pad_normal.y, 0, 1e-15);
    assert_near(p.pad_normal.z, cos(a4), 1e-15);
    hands_hand_model_destroy(m);
}

/* World placement: palm rotated 90 deg about z and moved by (1, 2, 3): (x, y, z) -> (1 - y, 2 + x, 3 + z). */
static void test_world_pose(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double c = cos(PI / 4), q[5] = {0.1, 0.4, 0.3, 0.2, 0.5};
    hands_transform palm = {{c, 0, 0, c}, {1, 2, 3}};
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        hands_digit_pose a, b;
        assert_int_equal(hands_digit_fk(m, (hands_finger)f, q, NULL, &a, NULL), HANDS_OK);
        assert_int_equal(hands_digit_fk(m, (hands_finger)f, q, &palm, &b, NULL), HANDS_OK);
        assert_near(b.tip.x, 1 - a.tip.y, 1e-14);
        assert_near(b.tip.y, 2 + a.tip.x, 1e-14);
        assert_near(b.tip.z, 3 + a.tip.z, 1e-14);
        assert_near(b.pad_normal.x, -a.pad_normal.y, 1e-14);
        assert_near(b.pad_normal.y, a.pad_normal.x, 1e-14);
        for (int j = 0; j < a.dof; j++)
            assert_near(b.frame[j].pos.x, 1 - a.frame[j].pos.y, 1e-14);
    }
    hands_hand_model_destroy(m);
}

/* A left hand is the mirror image: y flips, angles mean the same, frames stay right-handed. */
static void test_left_hand_mirrors(void **state)
{
    (void)state;
    hands_hand_model *r = test_hand_model(HANDS_RIGHT), *l = test_hand_model(HANDS_LEFT);
    double q[5] = {0.2, 0.5, 0.4, 0.3, 0.2};
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        hands_digit_pose a, b;
        hands_digit_fk(r, (hands_finger)f, q, NULL, &a, NULL);
        hands_digit_fk(l, (hands_finger)f, q, NULL, &b, NULL);
        assert_near(b.tip.x, a.tip.x, 1e-15);
        assert_near(b.tip.y, -a.tip.y, 1e-15);
        assert_near(b.tip.z, a.tip.z, 1e-15);
        assert_near(b.pad_normal.y, -a.pad_normal.y, 1e-15);
        hands_quat qa = a.frame[a.dof - 1].rot, qb = b.frame[b.dof - 1].rot;
        hands_vec3 xa = quat_x_axis(qa), xb = quat_x_axis(qb);
        assert_near(xb.x, xa.x, 1e-12);
        assert_near(xb.y, -xa.y, 1e-12);
        assert_near(xb.z, xa.z, 1e-12);
        assert_near(qb.w * qb.w + qb.x * qb.x + qb.y * qb.y + qb.z * qb.z, 1, 1e-12);
    }
    /* positive abduction turns toward the thumb on both sides */
    double up[4] = {0.3, 0, 0, 0}, zero[4] = {0};
    hands_digit_pose a0, a1, b0, b1;
    hands_digit_fk(r, HANDS_INDEX, zero, NULL, &a0, NULL);
    hands_digit_fk(r, HANDS_INDEX, up, NULL, &a1, NULL);
    hands_digit_fk(l, HANDS_INDEX, zero, NULL, &b0, NULL);
    hands_digit_fk(l, HANDS_INDEX, up, NULL, &b1, NULL);
    hands_digit_pose tr, tl;
    hands_digit_fk(r, HANDS_THUMB, q, NULL, &tr, NULL);
    hands_digit_fk(l, HANDS_THUMB, q, NULL, &tl, NULL);
    assert_true((a1.tip.y - a0.tip.y) * tr.base.pos.y > 0);
    assert_true((b1.tip.y - b0.tip.y) * tl.base.pos.y > 0);
    hands_hand_model_destroy(r);
    hands_hand_model_destroy(l);
}

static void test_joint_positions(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_hand_spec *s = hands_hand_model_spec(m);
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    hands_vec3 j[HANDS_JOINT_COUNT];
    assert_int_equal(hands_hand_joint_positions(m, &st, NULL, j, NULL), HANDS_OK);
    assert_string_equal(hands_joint_name(0), "wrist");
    assert_string_equal(hands_joint_name(4), "thumb-tip");
    assert_string_equal(hands_joint_name(20), "pinky-finger-metacarpal");
    assert_string_equal(hands_joint_name(24), "pinky-finger-tip");
    assert_string_equal(hands_joint_name(25), "palm");
    assert_null(hands_joint_name(26));
    const hands_digit_spec *md = &s->digit[HANDS_MIDDLE];
    assert_near(j[25].x, 0.5 * (md->metacarpal.x + md->base.pos.x), 1e-15);
    assert_near(test_dist(j[0], (hands_vec3){0, 0, 0}), 0, 0);
    /* thumb: CMC, MCP, IP, tip; segment lengths are the DH a of links 3, 4, 5 */
    const hands_digit_spec *t = &s->digit[HANDS_THUMB];
    assert_near(test_dist(j[1], t->base.pos), 0, 1e-15);
    assert_near(test_dist(j[1], j[2]), t->link[2].a, 1e-14);
    assert_near(test_dist(j[2], j[3]), t->link[3].a, 1e-14);
    assert_near(test_dist(j[3], j[4]), t->link[4].a, 1e-14);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &s->digit[f];
        int k = 5 + 5 * (f - HANDS_INDEX);
        assert_near(test_dist(j[k], d->metacarpal), 0, 1e-15);
        assert_near(test_dist(j[k + 1], d->base.pos), 0, 1e-15);
        for (int i = 1; i <= 3; i++)
            assert_near(test_dist(j[k + i], j[k + i + 1]), d->link[i].a, 1e-14);
        hands_digit_pose p;
        hands_digit_fk(m, (hands_finger)f, st.q + hands_finger_offset((hands_finger)f), NULL, &p, NULL);
        assert_near(test_dist(j[k + 4], p.tip), 0, 1e-15);
    }
    hands_hand_state bad = st;
    bad.q[7] = NAN;
    assert_int_equal(hands_hand_joint_positions(m, &bad, NULL, j, NULL), HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_model_destroy(m);
}

/* The aperture between the pads' surfaces, when a grasp can use it (hand.h): the thumb tip on
 * the palm side and the pads within 0.7 rad of facing each other; -1 otherwise. */
static double usable(const hands_digit_pose *t, double rt, const hands_digit_pose *f, double rf)
{
    const hands_vec3 *a = &t->pad_normal, *b = &f->pad_normal;
    if (!(t->tip.z < 0) || -(a->x * b->x + a->y * b->y + a->z * b->z) < cos(0.7))
        return -1;
    return test_dist(t->tip, f->tip) - rt - rf;
}

/* Reach and spread against brute force over the joint limits. */
static void test_reach_and_spread(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_hand_spec *s = hands_hand_model_spec(m);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &s->digit[f];
        /* straight finger: the sum of the phalanges */
        assert_near(hands_digit_reach(m, (hands_finger)f), d->link[1].a + d->link[2].a + d->link[3].a, 1e-12);
        double sp = hands_hand_max_spread(m, (hands_finger)f);
        /* an adult's widest usable grip, index to little finger: about 0.1 - 0.17 m */
        assert_true(sp > 0.08 && sp < 0.18);
        /* no flat posture of a finer grid beats it by more than grid error */
        double best = 0, rt = s->digit[0].radius[4], rf = d->radius[3];
        enum { G = 15 };
        for (int k = 0; k < G * G * G * G; k++) {
            double qt[5], qf[4] = {0};
            for (int j = 0, r = k; j < 4; j++, r /= G) {
                double lo = j < 3 ? s->digit[0].lower[j] : d->lower[0], hi = j < 3 ? s->digit[0].upper[j] : d->upper[0];
                double v = lo + (hi - lo) * (r % G) / (G - 1);
                if (j < 3)
                    qt[j] = v;
                else
                    qf[0] = v;
            }
            qt[3] = qt[4] = 0;
            hands_digit_pose a, b;
            hands_digit_fk(m, HANDS_THUMB, qt, NULL, &a, NULL);
            hands_digit_fk(m, (hands_finger)f, qf, NULL, &b, NULL);
            best = fmax(best, usable(&a, rt, &b, rf));
        }
        /* its posture gives it: finger flat, thumb straight, the pads facing */
        double qt[5], qf[4];
        assert_near(hands_hand_max_spread_posture(m, (hands_finger)f, qt, qf), sp, 0);
        hands_digit_pose pa, pb;
        hands_digit_fk(m, HANDS_THUMB, qt, NULL, &pa, NULL);
        hands_digit_fk(m, (hands_finger)f, qf, NULL, &pb, NULL);
        assert_near(usable(&pa, s->digit[0].radius[4], &pb, d->radius[3]), sp, 1e-12);
        assert_true(qt[3] == 0 && qt[4] == 0 && qf[1] == 0 && qf[2] == 0);
        if (!(best <= sp + 5e-3 && best >= sp - 5e-3))
            print_error("%s: spread %.4f m, finer grid %.4f m\n", hands_finger_name((hands_finger)f), sp, best);
        assert_true(best <= sp + 5e-3);
        assert_true(best >= sp - 5e-3);
    }
    /* computed once per model: a second model asked in another order gives the same figures,
     * and asking again reads them */
    hands_hand_model *m2 = test_hand_model(HANDS_RIGHT);
    for (int f = HANDS_FINGER_COUNT - 1; f >= HANDS_THUMB; f--) {
        assert_true(hands_hand_max_spread(m2, (hands_finger)f) == hands_hand_max_spread(m, (hands_finger)f));
        assert_true(hands_digit_reach(m2, (hands_finger)f) == hands_digit_reach(m, (hands_finger)f));
        assert_true(hands_digit_reach(m2, (hands_finger)f) == hands_digit_reach(m2, (hands_finger)f));
    }
    hands_hand_model_destroy(m2);
    double t = hands_digit_reach(m, HANDS_THUMB);
    const hands_digit_spec *d = &s->digit[HANDS_THUMB];
    assert_near(t, d->link[2].a + d->link[3].a + d->link[4].a, 1e-12);
    assert_near(hands_hand_max_spread(m, HANDS_THUMB), 0, 0);
    hands_hand_model_destroy(m);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    double q[5] = {0, NAN, 0, 0, 0};
    hands_digit_pose p;
    hands_error err;
    assert_int_equal(hands_digit_fk(m, HANDS_THUMB, q, NULL, &p, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "q2"));
    assert_int_equal(hands_digit_fk(m, (hands_finger)7, q, NULL, &p, NULL), HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_finger_tip_closed_form), cmocka_unit_test(test_middle_finger_dh_by_hand),
        cmocka_unit_test(test_world_pose),             cmocka_unit_test(test_left_hand_mirrors),
        cmocka_unit_test(test_joint_positions),        cmocka_unit_test(test_reach_and_spread),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
