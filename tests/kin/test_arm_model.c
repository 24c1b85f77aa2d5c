#include "testutil.h"

#include <math.h>
#include <string.h>

#include "kin/arm_model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180)

static hands_arm_model *make(const hands_arm_params *p)
{
    hands_arm_model *m = NULL;
    hands_error e;
    assert_int_equal(hands_arm_model_create(p, &m, &e), HANDS_OK);
    return m;
}

static hands_arm_model *make_default(void)
{
    hands_arm_params p = hands_arm_params_defaults();
    return make(&p);
}

/* ---- an independent forward kinematics: product of exponentials, no DH ----
 * Zero posture in S: humerus down -Z, elbow at (0,0,-Lu), wrist at (0,0,-Lu-Lf); joint axes at
 * zero (from the anatomy stated in arm.h): flexion -Y, abduction -X, internal rotation +Z,
 * elbow -Y, pronation +Z, wrist flexion +X, radial deviation -Y (= palm +Z at zero).
 * Palm axes at zero: X = -Z, Y = +X, Z = -Y. R = prod exp(w_i q_i) R0. */
typedef struct mat {
    double m[3][3];
} mat;

static mat rot(const double *w, double a)
{
    double c = cos(a), s = sin(a), t = 1 - c, x = w[0], y = w[1], z = w[2];
    mat r = {{{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
              {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
              {t * x * z - s * y, t * y * z + s * x, t * z * z + c}}};
    return r;
}

static mat mul(mat a, mat b)
{
    mat r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    return r;
}

static void apply(mat a, const double *v, double *out)
{
    for (int i = 0; i < 3; i++)
        out[i] = a.m[i][0] * v[0] + a.m[i][1] * v[1] + a.m[i][2] * v[2];
}

/* Right arm, shoulder frame = world at the origin: wrist (3), elbow (3), palm axes (columns). */
static void poe_fk(double Lu, double Lf, const double *q, double *elbow, double *wrist, mat *palm)
{
    static const double ax[7][3] = {{0, -1, 0}, {-1, 0, 0}, {0, 0, 1}, {0, -1, 0},
                                    {0, 0, 1},  {1, 0, 0},  {0, -1, 0}};
    mat r[7], acc = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    for (int j = 0; j < 7; j++)
        r[j] = rot(ax[j], q[j]);
    mat sh = mul(mul(r[0], r[1]), r[2]);
    double e0[3] = {0, 0, -Lu}, fa[3] = {0, 0, -Lf}, tmp[3], d[3];
    apply(sh, e0, elbow);
    apply(r[3], fa, tmp);
    apply(sh, tmp, d);
    for (int i = 0; i < 3; i++)
        wrist[i] = elbow[i] + d[i];
    for (int j = 0; j < 7; j++)
        acc = mul(acc, r[j]);
    mat R0 = {{{0, 1, 0}, {0, 0, -1}, {-1, 0, 0}}};
    *palm = mul(acc, R0);
}

/* Palm axis k (0 = X, 1 = Y, 2 = Z) of a hands_transform. */
static void axis_of(hands_quat q, int k, double *out)
{
    double v[3] = {k == 0, k == 1, k == 2};
    double w = q.w, x = q.x, y = q.y, z = q.z;
    mat r = {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
              {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
              {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
    apply(r, v, out);
}

static void assert_vec(hands_vec3 v, double x, double y, double z, double tol)
{
    assert_near(v.x, x, tol);
    assert_near(v.y, y, tol);
    assert_near(v.z, z, tol);
}

static void assert_axis(hands_quat q, int k, double x, double y, double z)
{
    double a[3];
    axis_of(q, k, a);
    assert_near(a[0], x, 1e-12);
    assert_near(a[1], y, 1e-12);
    assert_near(a[2], z, 1e-12);
}

static void test_defaults_and_lengths(void **state)
{
    (void)state;
    hands_arm_model *m = make_default();
    const hands_arm_params *p = hands_arm_model_params(m);
    assert_near(p->upper_arm_length, 0.186 * 1.75, 1e-15); /* 0.3255 */
    assert_near(p->forearm_length, 0.146 * 1.75, 1e-15);   /* 0.2555 */
    /* Drillis & Contini: upper arm 0.186 H, forearm 0.146 H; H = 1.75 m, the hand 0.19 m */
    assert_near(hands_arm_length(m), 0.186 * 1.75 + 0.146 * 1.75, 1e-15); /* 0.581: shoulder to wrist */
    assert_near(hands_arm_hand_length(m), 0.19, 1e-15);
    /* and that is the default hand model's own length, not a number of the arm's */
    hands_hand_model *hand = test_hand_model(HANDS_RIGHT);
    assert_near(hands_arm_hand_length(m), hands_hand_model_spec(hand)->hand_length, 0);
    hands_hand_model_destroy(hand);
    /* paper 4.4.1: the arm length with the hand, to the fingertips */
    assert_near(hands_arm_fingertip_reach(m), 0.186 * 1.75 + 0.146 * 1.75 + 0.19, 1e-15); /* 0.771 */
    /* paper 4.4.2: (arm with hand) - hand = shoulder to wrist, the hand subtracted once */
    assert_near(hands_arm_wrist_reach(m), 0.186 * 1.75 + 0.146 * 1.75, 1e-15);
    assert_int_equal(p->side, HANDS_ARM_RIGHT);
    assert_vec(p->shoulder.pos, -0.30, -0.15, 0.30, 0);
    assert_near(p->lower[HANDS_ARM_ELBOW_FLEXION], 0, 0);
    assert_near(p->upper[HANDS_ARM_ELBOW_FLEXION], 150 * DEG, 1e-15);
    assert_near(p->upper[HANDS_ARM_WRIST_DEVIATION], 20 * DEG, 1e-15);
    assert_string_equal(hands_arm_joint_name(0), "shoulder-flexion");
    assert_string_equal(hands_arm_joint_name(6), "wrist-deviation");
    assert_null(hands_arm_joint_name(7));
    assert_null(hands_arm_joint_name(-1));
    hands_arm_model_destroy(m);
    hands_arm_model_destroy(NULL);

    /* explicit lengths win; a zero hand length follows stature */
    hands_arm_params q = hands_arm_params_defaults();
    q.stature = 1.60, q.upper_arm_length = 0.30, q.hand_length = 0;
    m = make(&q);
    assert_near(hands_arm_length(m), 0.30 + 0.146 * 1.60, 1e-15);
    assert_near(hands_arm_hand_length(m), 0.108 * 1.60, 1e-15);
    assert_near(hands_arm_fingertip_reach(m), 0.30 + 0.146 * 1.60 + 0.108 * 1.60, 1e-15);
    assert_near(hands_arm_wrist_reach(m), 0.30 + 0.146 * 1.60, 1e-15);
    hands_arm_model_destroy(m);
}

/* The reach figures are distances the stretched arm really spans: with every joint at 0 the
 * arm hangs straight, the wrist hands_arm_wrist_reach below the shoulder, and a fingertip one
 * hand length further along the palm's distal axis (+X) hands_arm_fingertip_reach from it. */
static void test_reach_is_the_stretched_arm(void **state)
{
    (void)state;
    hands_arm_params p = hands_arm_params_defaults();
    p.stature = 1.62, p.hand_length = 0.17;
    hands_arm_model *m = make(&p);
    double q[HANDS_ARM_JOINTS] = {0};
    hands_arm_pose ps;
    assert_int_equal(hands_arm_fk(m, q, &ps, NULL), HANDS_OK);
    assert_near(test_dist(ps.wrist, ps.shoulder), (0.186 + 0.146) * 1.62, 1e-12);
    assert_near(test_dist(ps.wrist, ps.shoulder), hands_arm_wrist_reach(m), 1e-12);
    hands_vec3 x = quat_rotate(ps.palm.rot, v3_make(1, 0, 0));
    hands_vec3 tip = v3_madd(ps.wrist, x, 0.17);
    assert_near(test_dist(tip, ps.shoulder), (0.186 + 0.146) * 1.62 + 0.17, 1e-12);
    assert_near(test_dist(tip, ps.shoulder), hands_arm_fingertip_reach(m), 1e-12);
    hands_arm_model_destroy(m);
}

/* The default start (the rest posture at the default shoulder, the default hand at rest) holds
 * the whole hand and the elbow clear of the table: all 26 joints and the elbow at least
 * HANDS_ARM_REST_CLEARANCE (3 cm) above z = 0, for either side. The elbow's height also by hand:
 * the upper arm hangs along -Z_S, flexion turns it about -Y_S, abduction (applied first to the
 * hanging arm) about -X_S, so it points along (cos a sin f, -sin a, -cos a cos f). */
static void test_default_rest_clears_the_table(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        hands_arm_params p = hands_arm_params_defaults();
        p.side = side ? HANDS_ARM_LEFT : HANDS_ARM_RIGHT;
        p.shoulder = hands_arm_default_shoulder(p.side);
        hands_arm_model *m = make(&p);
        hands_hand_model *hand = test_hand_model(side ? HANDS_LEFT : HANDS_RIGHT);
        hands_hand_state hs;
        hands_hand_state_rest(hand, &hs);
        hands_arm_pose ps;
        assert_int_equal(hands_arm_fk(m, p.rest, &ps, NULL), HANDS_OK);
        double f = p.rest[HANDS_ARM_SHOULDER_FLEXION], a = p.rest[HANDS_ARM_SHOULDER_ABDUCTION];
        double lu = 0.186 * 1.75;
        assert_near(ps.elbow.z, 0.30 - lu * cos(a) * cos(f), 1e-12);
        assert_near(ps.elbow.x, -0.30 + lu * cos(a) * sin(f), 1e-12);
        assert_near(ps.elbow.y, (side ? 0.15 : -0.15) + (side ? 1 : -1) * lu * sin(a), 1e-12);
        assert_true(ps.elbow.z >= HANDS_ARM_REST_CLEARANCE);
        hands_vec3 joints[HANDS_JOINT_COUNT];
        assert_int_equal(hands_hand_joint_positions(hand, &hs, &ps.palm, joints, NULL), HANDS_OK);
        double lowest = INFINITY;
        int at = -1;
        for (int j = 0; j < HANDS_JOINT_COUNT; j++)
            if (joints[j].z < lowest)
                lowest = joints[j].z, at = j;
        print_message("%s: elbow %.4f m, lowest joint %s %.4f m over the table\n", side ? "left" : "right", ps.elbow.z,
                      hands_joint_name(at), lowest);
        if (lowest < HANDS_ARM_REST_CLEARANCE)
            fail_msg("%s at z = %.4f m, under the %.3f m clearance", hands_joint_name(at), lowest, HANDS_ARM_REST_CLEARANCE);
        /* the hand is beside the object at the origin, not on it: the wrist right of it (left for
         * a left arm) by more than a hand breadth */
        assert_true((side ? 1 : -1) * ps.wrist.y > 0.085);
        hands_hand_model_destroy(hand);
        hands_arm_model_destroy(m);
    }
}

static void expect_bad(const hands_arm_params *p, const char *needle)
{
    hands_arm_model *m = (hands_arm_model *)1;
    hands_error e;
    assert_int_equal(hands_arm_model_create(p, &m, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_null(m);
    if (!strstr(e.message, needle))
        fail_msg("message '%s' does not name '%s'", e.message, needle);
}

static void test_bad_params_are_named(void **state)
{
    (void)state;
    hands_arm_params p = hands_arm_params_defaults();
    p.stature = 175; /* centimetres by mistake */
    expect_bad(&p, "stature");
    p = hands_arm_params_defaults();
    p.forearm_length = NAN;
    expect_bad(&p, "forearm_length");
    p = hands_arm_params_defaults();
    p.shoulder.rot.w = 2;
    expect_bad(&p, "shoulder orientation");
    p = hands_arm_params_defaults();
    p.lower[HANDS_ARM_WRIST_FLEXION] = p.upper[HANDS_ARM_WRIST_FLEXION];
    expect_bad(&p, "wrist-flexion");
    p = hands_arm_params_defaults();
    p.rest[HANDS_ARM_ELBOW_FLEXION] = -0.1;
    expect_bad(&p, "elbow-flexion");
    p = hands_arm_params_defaults();
    p.side = 5;
    expect_bad(&p, "side");
    hands_arm_model *m;
    assert_int_equal(hands_arm_model_create(NULL, &m, NULL), HANDS_ERR_INVALID_ARGUMENT);
}

/* Hand-worked postures, right arm, shoulder S = world axes at (-0.30, -0.15, 0.30). */
static void test_fk_known_postures(void **state)
{
    (void)state;
    hands_arm_model *m = make_default();
    const double Lu = 0.3255, Lf = 0.2555, L = Lu + Lf, sx = -0.30, sy = -0.15, sz = 0.30;
    hands_arm_pose ps;
    double q[7] = {0};

    /* all zero: the arm hangs straight down, palm to the thigh, thumb forward */
    assert_int_equal(hands_arm_fk(m, q, &ps, NULL), HANDS_OK);
    assert_vec(ps.shoulder, sx, sy, sz, 0);
    assert_vec(ps.elbow, sx, sy, sz - Lu, 1e-12);
    assert_vec(ps.wrist, sx, sy, sz - L, 1e-12);
    assert_vec(ps.palm.pos, sx, sy, sz - L, 1e-12);
    assert_axis(ps.palm.rot, 0, 0, 0, -1); /* distal: down */
    assert_axis(ps.palm.rot, 1, 1, 0, 0);  /* thumb: forward */
    assert_axis(ps.palm.rot, 2, 0, -1, 0); /* back of the hand: lateral (right) */

    /* elbow at 90 deg: the forearm points forward, thumb up */
    q[HANDS_ARM_ELBOW_FLEXION] = PI / 2;
    hands_arm_fk(m, q, &ps, NULL);
    assert_vec(ps.elbow, sx, sy, sz - Lu, 1e-12);
    assert_vec(ps.wrist, sx + Lf, sy, sz - Lu, 1e-12);
    assert_axis(ps.palm.rot, 0, 1, 0, 0);
    assert_axis(ps.palm.rot, 1, 0, 0, 1);
    assert_axis(ps.palm.rot, 2, 0, -1, 0);

    /* ... then pronation 90: palm faces down (back of the hand up), thumb medial (+Y) */
    q[HANDS_ARM_FOREARM_PRONATION] = PI / 2;
    hands_arm_fk(m, q, &ps, NULL);
    assert_axis(ps.palm.rot, 1, 0, 1, 0);
    assert_axis(ps.palm.rot, 2, 0, 0, 1);
    q[HANDS_ARM_FOREARM_PRONATION] = 0;

    /* ... or internal rotation 90: the forearm swings across the body (+Y) */
    q[HANDS_ARM_SHOULDER_ROTATION] = PI / 2;
    hands_arm_fk(m, q, &ps, NULL);
    assert_vec(ps.wrist, sx, sy + Lf, sz - Lu, 1e-12);
    q[HANDS_ARM_SHOULDER_ROTATION] = 0;

    /* ... or wrist flexion 90 (beyond the limit; FK does not care): the hand bends toward the
     * palm, which faces medially: palm X = +Y; radial deviation 20: the hand tilts up */
    q[HANDS_ARM_WRIST_FLEXION] = PI / 2;
    hands_arm_fk(m, q, &ps, NULL);
    assert_axis(ps.palm.rot, 0, 0, 1, 0);
    assert_vec(ps.wrist, sx + Lf, sy, sz - Lu, 1e-12); /* the wrist centre stays */
    q[HANDS_ARM_WRIST_FLEXION] = 0;
    q[HANDS_ARM_WRIST_DEVIATION] = 20 * DEG;
    hands_arm_fk(m, q, &ps, NULL);
    assert_axis(ps.palm.rot, 0, cos(20 * DEG), 0, sin(20 * DEG));

    /* straight arm flexed 90: horizontal, forward; abducted 90: horizontal, to the right */
    double f[7] = {PI / 2, 0, 0, 0, 0, 0, 0}, a[7] = {0, PI / 2, 0, 0, 0, 0, 0};
    hands_arm_fk(m, f, &ps, NULL);
    assert_vec(ps.wrist, sx + L, sy, sz, 1e-12);
    hands_arm_fk(m, a, &ps, NULL);
    assert_vec(ps.wrist, sx, sy - L, sz, 1e-12);

    /* flexion 90 + elbow 90: the forearm points up */
    double fe[7] = {PI / 2, 0, 0, PI / 2, 0, 0, 0};
    hands_arm_fk(m, fe, &ps, NULL);
    assert_vec(ps.elbow, sx + Lu, sy, sz, 1e-12);
    assert_vec(ps.wrist, sx + Lu, sy, sz + Lf, 1e-12);
    hands_arm_model_destroy(m);
}

static void test_fk_matches_product_of_exponentials(void **state)
{
    (void)state;
    hands_arm_params p = hands_arm_params_defaults();
    p.shoulder = hands_transform_identity();
    hands_arm_model *m = make(&p);
    test_rng rng;
    test_rng_seed(&rng, 7);
    for (int k = 0; k < 2000; k++) {
        double q[7], el[3], wr[3];
        for (int j = 0; j < 7; j++)
            q[j] = test_rng_uniform(&rng, -PI, PI);
        mat palm;
        poe_fk(0.3255, 0.2555, q, el, wr, &palm);
        hands_arm_pose ps;
        assert_int_equal(hands_arm_fk(m, q, &ps, NULL), HANDS_OK);
        assert_vec(ps.elbow, el[0], el[1], el[2], 1e-12);
        assert_vec(ps.wrist, wr[0], wr[1], wr[2], 1e-12);
        for (int a = 0; a < 3; a++) {
            double got[3];
            axis_of(ps.palm.rot, a, got);
            for (int i = 0; i < 3; i++)
                assert_near(got[i], palm.m[i][a], 1e-12);
        }
        /* joint frames: frame[2] and frame[3] sit at the elbow, frame[4..6] at the wrist */
        assert_vec(ps.frame[3].pos, el[0], el[1], el[2], 1e-12);
        assert_vec(ps.frame[5].pos, wr[0], wr[1], wr[2], 1e-12);
    }
    hands_arm_model_destroy(m);
}

/* The shoulder's world pose moves and turns the whole arm rigidly. */
static void test_fk_shoulder_pose(void **state)
{
    (void)state;
    hands_arm_params p = hands_arm_params_defaults();
    /* facing +Y: rotation of 90 deg about Z, q = (cos 45, 0, 0, sin 45) */
    p.shoulder.rot = (hands_quat){cos(PI / 4), 0, 0, sin(PI / 4)};
    p.shoulder.pos = (hands_vec3){1, 2, 3};
    hands_arm_model *m = make(&p);
    double f[7] = {PI / 2, 0, 0, 0, 0, 0, 0}, a[7] = {0, PI / 2, 0, 0, 0, 0, 0};
    hands_arm_pose ps;
    hands_arm_fk(m, f, &ps, NULL);
    assert_vec(ps.wrist, 1, 2 + 0.581, 3, 1e-12); /* forward is now +Y */
    hands_arm_fk(m, a, &ps, NULL);
    assert_vec(ps.wrist, 1 + 0.581, 2, 3, 1e-12); /* the right side is now +X */
    hands_arm_model_destroy(m);
}

/* Left arm = the right arm mirrored in the shoulder's XZ plane, same angles. */
static void test_left_arm_is_the_mirror(void **state)
{
    (void)state;
    hands_arm_params pr = hands_arm_params_defaults(), pl = pr;
    pl.side = HANDS_ARM_LEFT;
    pl.shoulder = hands_arm_default_shoulder(HANDS_ARM_LEFT);
    assert_vec(pl.shoulder.pos, -0.30, 0.15, 0.30, 0);
    hands_arm_model *r = make(&pr), *l = make(&pl);
    /* abduction moves the left arm to the left (+Y) */
    double a[7] = {0, PI / 2, 0, 0, 0, 0, 0};
    hands_arm_pose ps;
    hands_arm_fk(l, a, &ps, NULL);
    assert_vec(ps.wrist, -0.30, 0.15 + 0.581, 0.30, 1e-12);
    test_rng rng;
    test_rng_seed(&rng, 8);
    for (int k = 0; k < 500; k++) {
        double q[7];
        for (int j = 0; j < 7; j++)
            q[j] = test_rng_uniform(&rng, -PI, PI);
        hands_arm_pose R, L;
        hands_arm_fk(r, q, &R, NULL);
        hands_arm_fk(l, q, &L, NULL);
        assert_vec(L.wrist, R.wrist.x, 0.15 - (R.wrist.y + 0.15), R.wrist.z, 1e-12);
        assert_vec(L.elbow, R.elbow.x, 0.15 - (R.elbow.y + 0.15), R.elbow.z, 1e-12);
        /* palm X and Z mirror as vectors; Y (= Z x X) mirrors with a sign flip: ulnar */
        double rx[3], lx[3], rz[3], lz[3], ry[3], ly[3];
        axis_of(R.palm.rot, 0, rx), axis_of(L.palm.rot, 0, lx);
        axis_of(R.palm.rot, 1, ry), axis_of(L.palm.rot, 1, ly);
        axis_of(R.palm.rot, 2, rz), axis_of(L.palm.rot, 2, lz);
        assert_near(lx[0], rx[0], 1e-12), assert_near(lx[1], -rx[1], 1e-12), assert_near(lx[2], rx[2], 1e-12);
        assert_near(lz[0], rz[0], 1e-12), assert_near(lz[1], -rz[1], 1e-12), assert_near(lz[2], rz[2], 1e-12);
        assert_near(ly[0], -ry[0], 1e-12), assert_near(ly[1], ry[1], 1e-12), assert_near(ly[2], -ry[2], 1e-12);
    }
    hands_arm_model_destroy(r);
    hands_arm_model_destroy(l);
}

static void test_limits_rest_and_bad_fk(void **state)
{
    (void)state;
    hands_arm_model *m = make_default();
    hands_arm_state s = hands_arm_state_rest(m);
    /* the documented rest (hands/arm.h), degrees */
    const double rest[HANDS_ARM_JOINTS] = {30, 20, 15, 70, 25, -10, 0};
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        assert_near(s.q[j], rest[j] * DEG, 1e-15);
    assert_true(hands_arm_within_limits(m, s.q));
    s.q[HANDS_ARM_WRIST_DEVIATION] = 21 * DEG;
    assert_false(hands_arm_within_limits(m, s.q));
    s.q[HANDS_ARM_WRIST_DEVIATION] = NAN;
    assert_false(hands_arm_within_limits(m, s.q));
    hands_arm_pose ps;
    hands_error e;
    assert_int_equal(hands_arm_fk(m, s.q, &ps, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "wrist-deviation"));
    assert_int_equal(hands_arm_fk(NULL, s.q, &ps, NULL), HANDS_ERR_INVALID_ARGUMENT);
    hands_dh dh[7];
    hands_transform base;
    hands_arm_model_dh(m, dh, &base);
    assert_near(dh[2].d, -0.3255, 1e-15); /* the upper arm, along z2 pointing proximal */
    assert_near(dh[4].d, -0.2555, 1e-15);
    hands_arm_model_destroy(m);
}

/* Internal helpers: wrapping angles into a limit window, the limit violation. */
static void test_wrap_and_violation(void **state)
{
    (void)state;
    assert_near(hands__arm_wrap(3 * PI / 2, -PI / 3, PI), -PI / 2, 1e-15); /* nearer below */
    assert_near(hands__arm_wrap(-3 * PI / 2, -PI, PI), PI / 2, 1e-15);
    assert_near(hands__arm_wrap(7, 0, 1), 7 - 2 * PI, 1e-15);
    assert_near(hands__arm_wrap(2.0, -0.5, 0.5), 2.0, 1e-15); /* 1.5 above beats 3.78 below */
    assert_near(hands__arm_wrap(0.25, 0, 0.5), 0.25, 0);
    hands_arm_model *m = make_default();
    const hands_arm_params *p = hands_arm_model_params(m);
    double q[7];
    for (int j = 0; j < 7; j++)
        q[j] = p->upper[j];
    assert_near(hands__arm_violation(m, q), 0, 0);
    q[3] += 0.1, q[6] -= 0.5; /* 0.1 over one limit; the other stays inside */
    assert_near(hands__arm_violation(m, q), 0.01, 1e-15);
    assert_near(hands__arm_joint_cost(m, 3, p->rest[3]), 0, 0);
    hands_arm_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_lengths),
        cmocka_unit_test(test_reach_is_the_stretched_arm),
        cmocka_unit_test(test_default_rest_clears_the_table),
        cmocka_unit_test(test_bad_params_are_named),
        cmocka_unit_test(test_fk_known_postures),
        cmocka_unit_test(test_fk_matches_product_of_exponentials),
        cmocka_unit_test(test_fk_shoulder_pose),
        cmocka_unit_test(test_left_arm_is_the_mirror),
        cmocka_unit_test(test_limits_rest_and_bad_fk),
        cmocka_unit_test(test_wrap_and_violation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
