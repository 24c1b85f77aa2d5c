/* Capsules: the closed-form segment distance against hand-worked cases and a nested ternary
 * search, capsule gaps, and the digits' link capsules against their FK frames. */
#include <math.h>

#include "testutil.h"

#include "pose/pose_internal.h"
#include "ref_geometry.h"

static hands_vec3 V(double x, double y, double z)
{
    hands_vec3 v = {x, y, z};
    return v;
}

/* Cases worked by hand. */
static void test_known_distances(void **state)
{
    (void)state;
    /* parallel, overlapping in x, 1 apart in y */
    assert_near(hands__segment_distance(V(0, 0, 0), V(2, 0, 0), V(1, 1, 0), V(3, 1, 0)), 1.0, 1e-15);
    /* parallel, not overlapping: end to end, (2,0,0) to (3,1,0) */
    assert_near(hands__segment_distance(V(0, 0, 0), V(2, 0, 0), V(3, 1, 0), V(5, 1, 0)), sqrt(2.0), 1e-15);
    /* crossing at right angles, 0.5 apart in z */
    assert_near(hands__segment_distance(V(-1, 0, 0), V(1, 0, 0), V(0, -1, 0.5), V(0, 1, 0.5)), 0.5, 1e-15);
    /* skew, closest points outside one segment: (1,0,0) to the line x = 2 at y 0 .. 1, z = 1 */
    assert_near(hands__segment_distance(V(-1, 0, 0), V(1, 0, 0), V(2, 0, 1), V(2, 1, 1)), sqrt(2.0), 1e-15);
    /* a point (degenerate segment) against a segment, and two points */
    assert_near(hands__segment_distance(V(0, 3, 4), V(0, 3, 4), V(-1, 0, 0), V(1, 0, 0)), 5.0, 1e-15);
    assert_near(hands__segment_distance(V(1, 2, 3), V(1, 2, 3), V(4, 6, 3), V(4, 6, 3)), 5.0, 1e-15);
    /* collinear, overlapping: distance 0 */
    assert_near(hands__segment_distance(V(0, 0, 0), V(2, 0, 0), V(1, 0, 0), V(3, 0, 0)), 0.0, 1e-15);
    /* order of the arguments does not matter */
    assert_near(hands__segment_distance(V(2, 0, 1), V(2, 1, 1), V(-1, 0, 0), V(1, 0, 0)), sqrt(2.0), 1e-15);
    pose_capsule a = {V(0, 0, 0), V(1, 0, 0), 0.2}, b = {V(0, 1, 0), V(1, 1, 0), 0.3};
    assert_near(hands__capsule_gap(&a, &b), 0.5, 1e-15);
    b.radius = 0.9; /* overlapping: negative */
    assert_near(hands__capsule_gap(&a, &b), -0.1, 1e-15);
}

/* Random segments, including nearly parallel ones and short ones, against the ternary search. */
static void test_random_against_search(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 5);
    double worst = 0;
    for (int k = 0; k < 400; k++) {
        hands_vec3 p0 = V(test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1));
        hands_vec3 p1 = V(test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1));
        hands_vec3 q0 = V(test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1));
        hands_vec3 q1;
        if (k % 4 == 0) { /* nearly parallel to p0-p1 */
            double e = 1e-7 * test_rng_uniform(&r, -1, 1);
            q1 = V(q0.x + p1.x - p0.x + e, q0.y + p1.y - p0.y, q0.z + p1.z - p0.z - e);
        } else if (k % 4 == 1) { /* very short */
            q1 = V(q0.x + 1e-9, q0.y, q0.z);
        } else {
            q1 = V(test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1));
        }
        double d = hands__segment_distance(p0, p1, q0, q1), ref = ref_segment_distance(p0, p1, q0, q1);
        assert_true(d >= 0);
        worst = fmax(worst, fabs(d - ref));
    }
    print_message("worst difference from the ternary search %.2e\n", worst);
    assert_true(worst < 1e-9);
}

/* The digits' capsules: from frame j to frame j + 1 of the FK, the radii of the spec, the links
 * of zero radius (finger abduction, thumb CMC axes) left out, the distal link last. */
static void check_capsules(hands_side side)
{
    hands_hand_params hp = hands_hand_params_defaults();
    hp.side = side;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create(&hp, &m, NULL), HANDS_OK);
    const hands_hand_spec *s = hands_hand_model_spec(m);
    double q[5][5] = {{0.2, 0.5, 0.3, 0.4, 0.6}, {0.1, 0.5, 0.7, 0}, {0, 0.2, 0.3, 0}, {-0.1, 1.0, 0.5, 0}, {0.2, 0.1, 1.2, 0}};
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        hands_finger_apply_coupling(m, (hands_finger)f, q[f]);
        pose_capsule c[HANDS_MAX_DOF];
        int n = hands__digit_capsules(m, (hands_finger)f, q[f], c);
        assert_int_equal(n, 3); /* fingers: proximal, middle, distal; thumb: metacarpal, proximal, distal */
        hands_digit_pose p;
        assert_int_equal(hands_digit_fk(m, (hands_finger)f, q[f], NULL, &p, NULL), HANDS_OK);
        int first = p.dof - 3;
        for (int i = 0; i < 3; i++) {
            hands_vec3 a = p.frame[first + i - 1].pos, b = p.frame[first + i].pos;
            assert_near(ref_dist(c[i].a, a), 0, 1e-15);
            assert_near(ref_dist(c[i].b, b), 0, 1e-15);
            assert_near(c[i].radius, s->digit[f].radius[first + i], 0);
        }
        assert_near(ref_dist(c[2].b, p.tip), 0, 1e-15);
        /* a left hand's capsules sit on the left side: mirrored y of the right hand's tip */
        if (side == HANDS_LEFT && f == HANDS_INDEX)
            assert_true(c[2].b.y < 0);
    }
    /* two digits' least gap = the least of the pairwise gaps, the index's metacarpal included,
     * by the reference search; without the distal pair when asked */
    ref_capsule rt[6], ri[6];
    int nt = ref_digit_capsules(m, HANDS_THUMB, q[0], rt), ni = ref_digit_capsules(m, HANDS_INDEX, q[1], ri);
    int nm = ni + ref_metacarpal_capsule(m, HANDS_INDEX, &ri[ni]);
    assert_int_equal(nm, ni + 1);
    double best = INFINITY, but_distal = INFINITY;
    for (int i = 0; i < nt; i++)
        for (int j = 0; j < nm; j++) {
            double g = ref_capsule_gap(&rt[i], &ri[j]);
            best = fmin(best, g);
            if (!(i == nt - 1 && j == ni - 1))
                but_distal = fmin(but_distal, g);
        }
    assert_near(hands__digits_min_gap(m, HANDS_THUMB, q[0], HANDS_INDEX, q[1]), best, 1e-9);
    assert_near(hands__digits_min_gap_except(m, HANDS_THUMB, q[0], HANDS_INDEX, q[1], 1), but_distal, 1e-9);
    /* two fingers' metacarpals are one palm's bones: not a pair */
    double qm[4] = {0, 0, 0, 0};
    ref_capsule a[6], b[6];
    int na = ref_digit_capsules(m, HANDS_INDEX, qm, a), nb = ref_digit_capsules(m, HANDS_MIDDLE, qm, b);
    na += ref_metacarpal_capsule(m, HANDS_INDEX, &a[na]);
    nb += ref_metacarpal_capsule(m, HANDS_MIDDLE, &b[nb]);
    double fingers = INFINITY;
    for (int i = 0; i < na; i++)
        for (int j = 0; j < nb; j++)
            if (!(i == na - 1 && j == nb - 1))
                fingers = fmin(fingers, ref_capsule_gap(&a[i], &b[j]));
    assert_near(hands__digits_min_gap(m, HANDS_INDEX, qm, HANDS_MIDDLE, qm), fingers, 1e-9);
    /* bad input: no capsules */
    pose_capsule c[HANDS_MAX_DOF];
    assert_int_equal(hands__digit_capsules(m, HANDS_FINGER_COUNT, q[1], c), 0);
    double nanq[5] = {NAN, 0, 0, 0, 0};
    assert_int_equal(hands__digit_capsules(m, HANDS_THUMB, nanq, c), 0);
    hands_hand_model_destroy(m);
}

static void test_digit_capsules(void **state)
{
    (void)state;
    check_capsules(HANDS_RIGHT);
    check_capsules(HANDS_LEFT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_distances),
        cmocka_unit_test(test_random_against_search),
        cmocka_unit_test(test_digit_capsules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
