/* The 26 joint poses: positions as hands_hand_joint_positions, right-handed orthonormal axes,
 * -Z along each bone (measured from the positions), -Y out of the palm side (by hand at the
 * flat posture: the palm faces -Z), radii as the spec's capsules, both sides and world
 * placement. */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "hands/hand.h"

static hands_vec3 axis(const hands_joint_pose *j, int k)
{
    const hands_quat q = j->pose.rot;
    /* columns of the rotation matrix of q */
    double w = q.w, x = q.x, y = q.y, z = q.z;
    if (k == 0)
        return (hands_vec3){1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
    if (k == 1)
        return (hands_vec3){2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
    return (hands_vec3){2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
}

static double dot(hands_vec3 a, hands_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static hands_vec3 unit_from(hands_vec3 a, hands_vec3 b)
{
    hands_vec3 d = {b.x - a.x, b.y - a.y, b.z - a.z};
    double n = sqrt(dot(d, d));
    return (hands_vec3){d.x / n, d.y / n, d.z / n};
}

static void random_state(const hands_hand_model *m, test_rng *r, hands_hand_state *st)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        double *q = st->q + hands_finger_offset((hands_finger)f);
        for (int j = 0; j < hands_finger_dof((hands_finger)f); j++)
            q[j] = test_rng_uniform(r, sp->digit[f].lower[j], sp->digit[f].upper[j]);
        if (f != HANDS_THUMB)
            hands_finger_apply_coupling(m, (hands_finger)f, q);
    }
}

/* The first joint of each digit in the WebXR order, and its joint count. */
static const int first_joint[HANDS_FINGER_COUNT] = {1, 5, 10, 15, 20}, joints_of[HANDS_FINGER_COUNT] = {4, 5, 5, 5, 5};

static void check_state(const hands_hand_model *m, const hands_hand_state *st, const hands_transform *palm)
{
    hands_joint_pose jp[HANDS_JOINT_COUNT];
    hands_vec3 pos[HANDS_JOINT_COUNT];
    assert_int_equal(hands_hand_joint_poses(m, st, palm, jp, NULL), HANDS_OK);
    assert_int_equal(hands_hand_joint_positions(m, st, palm, pos, NULL), HANDS_OK);
    for (int j = 0; j < HANDS_JOINT_COUNT; j++) {
        assert_near(test_dist(jp[j].pose.pos, pos[j]), 0, 1e-15);
        hands_vec3 x = axis(&jp[j], 0), y = axis(&jp[j], 1), z = axis(&jp[j], 2);
        assert_near(dot(x, x), 1, 1e-12), assert_near(dot(y, y), 1, 1e-12), assert_near(dot(z, z), 1, 1e-12);
        assert_near(dot(x, y), 0, 1e-12), assert_near(dot(y, z), 0, 1e-12), assert_near(dot(z, x), 0, 1e-12);
        hands_vec3 c = {y.y * z.z - y.z * z.y, y.z * z.x - y.x * z.z, y.x * z.y - y.y * z.x}; /* Y x Z */
        assert_near(test_dist(c, x), 0, 1e-12);
        assert_true(jp[j].radius > 0);
    }
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        for (int i = 0; i < joints_of[f]; i++) {
            int j = first_joint[f] + i, bone = i + 1 < joints_of[f] ? j : j - 1; /* a tip: its distal bone */
            hands_vec3 want = unit_from(pos[bone], pos[bone + 1]), z = axis(&jp[j], 2);
            assert_near(dot(z, want), -1, 1e-12);
        }
    /* a tip's -Y is its digit's pad normal */
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        hands_digit_pose dp;
        assert_int_equal(hands_digit_fk(m, (hands_finger)f, st->q + hands_finger_offset((hands_finger)f), palm, &dp, NULL),
                         HANDS_OK);
        assert_near(dot(axis(&jp[first_joint[f] + joints_of[f] - 1], 1), dp.pad_normal), -1, 1e-12);
    }
}

static void test_random_states_both_sides(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 17);
    const double h = 0.4;
    hands_transform palm = {{cos(h), sin(h) * 0.6, 0, sin(h) * 0.8}, {0.2, -0.1, 0.9}};
    for (int side = 0; side < 2; side++) {
        hands_hand_model *m = test_hand_model(side ? HANDS_LEFT : HANDS_RIGHT);
        for (int k = 0; k < 200; k++) {
            hands_hand_state st;
            random_state(m, &r, &st);
            check_state(m, &st, NULL);
            check_state(m, &st, &palm);
        }
        hands_hand_model_destroy(m);
    }
}

/* Flat hand: every finger bone lies in the palm plane, so each finger joint's -Y is the palm's
 * normal -Z and -Z points distally (+X give or take the finger's splay); the wrist's axes are
 * X = -Y_palm, Y = +Z_palm, Z = -X_palm. Left: Y and Z mirror (unchanged here) and X = Y x Z is
 * rebuilt, so X is -Y_palm too: toward the left thumb, away from the right one. */
static void test_flat_hand_by_hand(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        hands_hand_model *m = test_hand_model(side ? HANDS_LEFT : HANDS_RIGHT);
        hands_hand_state st;
        memset(&st, 0, sizeof st);
        hands_joint_pose jp[HANDS_JOINT_COUNT];
        assert_int_equal(hands_hand_joint_poses(m, &st, NULL, jp, NULL), HANDS_OK);
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
            for (int i = 1; i < 5; i++) {
                /* the distal bone (its joint and the tip) is turned about itself by the pad's
                 * axial rotation, the tip link's alpha */
                double a = i >= 3 ? hands_hand_model_spec(m)->digit[f].link[3].alpha : 0;
                const hands_joint_pose *j = &jp[first_joint[f] + i];
                assert_near(axis(j, 1).z, cos(a), 1e-9);
                assert_true(axis(j, 2).x < -0.9);
            }
        hands_vec3 x = axis(&jp[0], 0), y = axis(&jp[0], 1), z = axis(&jp[0], 2);
        /* the wrist's bone runs to the middle metacarpal, a little below the palm plane (the
         * palm's arch): its Y, the palm normal made perpendicular to it, has z = sqrt(1 - b.z^2) */
        hands_vec3 mc = hands_hand_model_spec(m)->digit[HANDS_MIDDLE].metacarpal;
        double bz = mc.z / sqrt(mc.x * mc.x + mc.y * mc.y + mc.z * mc.z);
        assert_near(y.z, sqrt(1 - bz * bz), 1e-9);
        assert_true(z.x < -0.99 && x.y < -0.99);
        assert_near(jp[25].radius, 0.5 * hands_hand_model_spec(m)->palm_thickness, 1e-15);
        hands_hand_model_destroy(m);
    }
}

/* Radii are the capsules of the joints' bones, read off the spec. */
static void test_radii(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    hands_joint_pose jp[HANDS_JOINT_COUNT];
    assert_int_equal(hands_hand_joint_poses(m, &st, NULL, jp, NULL), HANDS_OK);
    const hands_digit_spec *t = &sp->digit[HANDS_THUMB];
    assert_near(jp[1].radius, t->radius[2], 0), assert_near(jp[2].radius, t->radius[3], 0);
    assert_near(jp[3].radius, t->radius[4], 0), assert_near(jp[4].radius, t->radius[4], 0);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &sp->digit[f];
        const int j = first_joint[f];
        assert_near(jp[j].radius, d->metacarpal_radius, 0);
        for (int i = 1; i < 4; i++)
            assert_near(jp[j + i].radius, d->radius[i], 0);
        assert_near(jp[j + 4].radius, d->radius[3], 0);
    }
    hands_hand_model_destroy(m);
}

static void test_bad_input_and_no_allocation(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    hands_joint_pose jp[HANDS_JOINT_COUNT];
    assert_no_allocation(assert_int_equal(hands_hand_joint_poses(m, &st, NULL, jp, NULL), HANDS_OK));
    hands_error e;
    assert_int_equal(hands_hand_joint_poses(NULL, &st, NULL, jp, &e), HANDS_ERR_INVALID_ARGUMENT);
    st.q[3] = NAN;
    assert_int_equal(hands_hand_joint_poses(m, &st, NULL, jp, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "angle 3"));
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_states_both_sides),
        cmocka_unit_test(test_flat_hand_by_hand),
        cmocka_unit_test(test_radii),
        cmocka_unit_test(test_bad_input_and_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
