/* The hand and arm as collision shapes: every link's capsule on the joints hands_hand_joint_
 * positions gives, indexed by digit and link; the metacarpals; the palm box (checked with the
 * convex query); placement in the world; the arm's capsules; shape-plane distances worked out
 * by hand; capsule-torus distances by hand and against a dense brute-force search. */
#include <math.h>
#include <string.h>

#include "grasp/plan_internal.h"
#include "testutil.h"

#include "hands/body.h"
#include "hands/pose.h"

#define PI 3.14159265358979323846

static hands_transform random_pose(test_rng *r)
{
    double a = test_rng_uniform(r, -3, 3);
    hands_vec3 axis = {test_rng_uniform(r, -1, 1), test_rng_uniform(r, -1, 1), test_rng_uniform(r, -1, 1)};
    double n = sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z), s = sin(a / 2) / n;
    hands_transform t = {{cos(a / 2), axis.x * s, axis.y * s, axis.z * s},
                         {test_rng_uniform(r, -1, 1), test_rng_uniform(r, -1, 1), test_rng_uniform(r, -1, 1)}};
    return t;
}

/* Angles uniform within every joint's limits. */
static hands_hand_state random_state(test_rng *r, const hands_hand_spec *spec)
{
    hands_hand_state st;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        for (int j = 0; j < spec->digit[f].dof; j++)
            st.q[hands_finger_offset((hands_finger)f) + j] = test_rng_uniform(r, spec->digit[f].lower[j], spec->digit[f].upper[j]);
    return st;
}

static hands_vec3 apply(const hands_transform *t, hands_vec3 p)
{
    /* v' = v + 2w (u x v) + 2 u x (u x v), u the quaternion's vector part */
    double w = t->rot.w, ux = t->rot.x, uy = t->rot.y, uz = t->rot.z;
    double cx = uy * p.z - uz * p.y, cy = uz * p.x - ux * p.z, cz = ux * p.y - uy * p.x;
    double dx = uy * cz - uz * cy, dy = uz * cx - ux * cz, dz = ux * cy - uy * cx;
    return (hands_vec3){p.x + 2 * (w * cx + dx) + t->pos.x, p.y + 2 * (w * cy + dy) + t->pos.y,
                        p.z + 2 * (w * cz + dz) + t->pos.z};
}

/* Links on the joints, by digit and link; the metacarpals; 20 parts in all. */
static void test_hand_parts(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        hands_hand_model *m = test_hand_model(side ? HANDS_LEFT : HANDS_RIGHT);
        const hands_hand_spec *sp = hands_hand_model_spec(m);
        hands_hand_state st;
        hands_hand_state_rest(m, &st);
        hands_vec3 j[HANDS_JOINT_COUNT];
        hands_hand_joint_positions(m, &st, NULL, j, NULL);
        hands_body b;
        assert_int_equal(hands_body_of_hand(m, &st, NULL, &b, NULL), HANDS_OK);
        assert_int_equal(b.count, 3 + 4 * 3 + 4 + 1);
        /* thumb: links 2, 3, 4 = joints 1-2, 2-3, 3-4; finger f: links 1, 2, 3 = joints
         * 5f+1 .. 5f+4; metacarpal 5f - 5f+1 */
        for (int f = 0; f < HANDS_FINGER_COUNT; f++)
            for (int k = 0; k < 3; k++) {
                int link = f == 0 ? 2 + k : 1 + k, a = f == 0 ? 1 + k : 5 * f + 1 + k;
                int i = hands_body_find(&b, HANDS_BODY_LINK, f, link);
                assert_true(i >= 0);
                assert_near(test_dist(b.part[i].capsule.p0, j[a]), 0, 1e-15);
                assert_near(test_dist(b.part[i].capsule.p1, j[a + 1]), 0, 1e-15);
                assert_near(b.part[i].capsule.radius, sp->digit[f].radius[link], 0);
                assert_int_equal(b.part[i].shape.type, HANDS_SHAPE_CAPSULE);
                assert_near(2 * b.part[i].shape.half_height, test_dist(j[a], j[a + 1]), 1e-15);
            }
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
            int i = hands_body_find(&b, HANDS_BODY_METACARPAL, f, -1);
            assert_true(i >= 0);
            assert_near(test_dist(b.part[i].capsule.p0, j[5 * f]), 0, 1e-15);
            assert_near(test_dist(b.part[i].capsule.p1, j[5 * f + 1]), 0, 1e-15);
            assert_near(b.part[i].capsule.radius, sp->digit[f].metacarpal_radius, 0);
        }
        assert_int_equal(hands_body_find(&b, HANDS_BODY_LINK, HANDS_INDEX, 0), -1); /* abduction link */
        assert_int_equal(hands_body_find(&b, HANDS_BODY_ARM, -1, 0), -1);
        hands_hand_model_destroy(m);
    }
}

/* The palm box: from the wrist to the nearest knuckle, across the knuckles, palm_thickness
 * thick; a small sphere just above its back is 1 mm away. */
static void test_palm(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    hands_body b;
    assert_int_equal(hands_body_of_hand(m, &st, NULL, &b, NULL), HANDS_OK);
    int i = hands_body_find(&b, HANDS_BODY_PALM, -1, -1);
    assert_int_equal(i, b.count - 1);
    const hands_shape *palm = &b.part[i].shape;
    double x1 = fmin(fmin(sp->digit[1].base.pos.x, sp->digit[2].base.pos.x), fmin(sp->digit[3].base.pos.x, sp->digit[4].base.pos.x));
    double y1 = sp->digit[1].base.pos.y + sp->digit[1].radius[1], y0 = sp->digit[4].base.pos.y - sp->digit[4].radius[1];
    assert_near(palm->half_extents.x, 0.5 * x1, 1e-15);
    assert_near(palm->half_extents.y, 0.5 * (y1 - y0), 1e-15);
    assert_near(palm->half_extents.z, 0.5 * sp->palm_thickness, 1e-15);
    hands_shape probe = hands_shape_sphere(0.002, (hands_transform){{1, 0, 0, 0}, {0.5 * x1, 0, 0.5 * sp->palm_thickness + 0.003}});
    hands_convex_result r;
    assert_int_equal(hands_convex_query(palm, &probe, NULL, &r, NULL), HANDS_OK);
    assert_near(r.distance, 0.001, 1e-9);
    hands_hand_model_destroy(m);
}

/* Placed in the world, every capsule is the palm-frame one moved by the palm pose. */
static void test_world_pose(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    test_rng rng;
    test_rng_seed(&rng, 5);
    hands_body local, world;
    assert_int_equal(hands_body_of_hand(m, &st, NULL, &local, NULL), HANDS_OK);
    for (int k = 0; k < 20; k++) {
        hands_transform pose = random_pose(&rng);
        assert_int_equal(hands_body_of_hand(m, &st, &pose, &world, NULL), HANDS_OK);
        for (int i = 0; i < local.count; i++) {
            assert_near(test_dist(world.part[i].shape.pose.pos, apply(&pose, local.part[i].shape.pose.pos)), 0, 1e-12);
            if (local.part[i].kind != HANDS_BODY_PALM)
                assert_near(test_dist(world.part[i].capsule.p1, apply(&pose, local.part[i].capsule.p1)), 0, 1e-12);
        }
    }
    hands_hand_model_destroy(m);
}

/* The arm: upper arm shoulder -> elbow, forearm elbow -> wrist, with the default radii. */
static void test_arm(void **state)
{
    (void)state;
    hands_arm_params p = hands_arm_params_defaults();
    hands_arm_model *arm = NULL;
    assert_int_equal(hands_arm_model_create(&p, &arm, NULL), HANDS_OK);
    double q[HANDS_ARM_JOINTS];
    hands_arm_default_rest(q);
    hands_arm_pose pose;
    assert_int_equal(hands_arm_fk(arm, q, &pose, NULL), HANDS_OK);
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    hands_body b;
    assert_int_equal(hands_body_of_hand(m, &st, &pose.palm, &b, NULL), HANDS_OK);
    int n = b.count;
    assert_int_equal(hands_body_add_arm(&b, &pose, NULL, NULL), HANDS_OK);
    assert_int_equal(b.count, n + 2);
    int u = hands_body_find(&b, HANDS_BODY_ARM, -1, 0), f = hands_body_find(&b, HANDS_BODY_ARM, -1, 1);
    assert_near(test_dist(b.part[u].capsule.p0, pose.shoulder), 0, 0);
    assert_near(test_dist(b.part[u].capsule.p1, pose.elbow), 0, 0);
    assert_near(test_dist(b.part[f].capsule.p1, pose.wrist), 0, 0);
    assert_near(b.part[u].capsule.radius, 0.045, 0);
    assert_near(b.part[f].capsule.radius, 0.035, 0);
    hands_body_arm_options bad = {-1, 0.03};
    assert_int_equal(hands_body_add_arm(&b, &pose, &bad, NULL), HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_model_destroy(m);
    hands_arm_model_destroy(arm);
}

/* Shape-plane distances by hand. */
static void test_plane(void **state)
{
    (void)state;
    const hands_vec3 up = {0, 0, 1};
    hands_transform id = {{1, 0, 0, 0}, {0, 0, 0}};
    double d;
    hands_vec3 low;
    /* a capsule from (0,0,0.1) to (0,0.1,0.05), radius 0.01: lowest point (0, 0.1, 0.04) */
    hands_capsule c = {{0, 0, 0.1}, {0, 0.1, 0.05}, 0.01};
    double len = sqrt(0.1 * 0.1 + 0.05 * 0.05), ang = atan2(0.1, -0.05); /* +Z to (0, 0.1, -0.05) about -X */
    hands_transform cp = {{cos(-ang / 2), sin(-ang / 2), 0, 0}, {0, 0.05, 0.075}};
    hands_shape cs = hands_shape_capsule(0.01, 0.5 * len, cp);
    assert_int_equal(hands_shape_plane_distance(&cs, up, 0, &d, &low, NULL), HANDS_OK);
    assert_near(d, 0.04, 1e-12);
    assert_near(low.y, c.p1.y, 1e-12);
    /* a cube of half edge 0.1 turned 45 degrees about X, centred at z = 0.5: its lowest edge
     * at 0.5 - 0.1 sqrt(2); against z = 0.2 */
    hands_transform turned = {{cos(PI / 8), sin(PI / 8), 0, 0}, {0, 0, 0.5}};
    hands_shape box = hands_shape_box((hands_vec3){0.1, 0.1, 0.1}, turned);
    assert_int_equal(hands_shape_plane_distance(&box, up, 0.2, &d, NULL, NULL), HANDS_OK);
    assert_near(d, 0.3 - 0.1 * sqrt(2.0), 1e-12);
    /* a sphere under the plane: negative, its depth */
    hands_shape ball = hands_shape_sphere(0.05, (hands_transform){{1, 0, 0, 0}, {1, 2, 0.02}});
    assert_int_equal(hands_shape_plane_distance(&ball, up, 0, &d, NULL, NULL), HANDS_OK);
    assert_near(d, -0.03, 1e-15);
    /* a hull: its lowest point along a tilted normal */
    double pts[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    hands_shape hull = hands_shape_hull(4, pts, id);
    hands_vec3 n = {1 / sqrt(3.0), 1 / sqrt(3.0), 1 / sqrt(3.0)};
    assert_int_equal(hands_shape_plane_distance(&hull, n, -1, &d, NULL, NULL), HANDS_OK);
    assert_near(d, 1, 1e-15);
    hands_shape cyl = hands_shape_cylinder(0.1, 0.1, id);
    assert_int_equal(hands_shape_plane_distance(&cyl, up, 0, &d, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_shape_plane_distance(&ball, (hands_vec3){0, 0, 2}, 0, &d, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
    (void)c;
}

/* The body's least plane distance is the least over its parts' lowest points (brute force over
 * the capsules' end spheres; the palm box's corners). */
static void test_body_plane(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_system_postures sys;
    hands_system_postures_compute(m, &sys, NULL);
    hands_transform pose = {{cos(0.3), sin(0.3), 0, 0}, {0, 0, 0.1}};
    hands_body b;
    assert_int_equal(hands_body_of_hand(m, &sys.posture[HANDS_POSTURE_FIST], &pose, &b, NULL), HANDS_OK);
    double best = INFINITY;
    for (int i = 0; i < b.count; i++) {
        const hands_body_part *p = &b.part[i];
        if (p->kind == HANDS_BODY_PALM) {
            for (int k = 0; k < 8; k++) {
                hands_vec3 h = p->shape.half_extents, c = {k & 1 ? h.x : -h.x, k & 2 ? h.y : -h.y, k & 4 ? h.z : -h.z};
                best = fmin(best, apply(&p->shape.pose, c).z);
            }
        } else
            best = fmin(best, fmin(p->capsule.p0.z, p->capsule.p1.z) - p->capsule.radius);
    }
    double d;
    int at;
    assert_int_equal(hands_body_plane_distance(&b, (hands_vec3){0, 0, 1}, 0, &d, &at, NULL), HANDS_OK);
    assert_near(d, best, 1e-12);
    assert_true(at >= 0 && at < b.count);
    hands_hand_model_destroy(m);
}

/* Brute force: the capsule core's least distance to the torus' core circle, 20001 samples on
 * the segment, each against the exact nearest circle point. */
static double torus_brute(hands_vec3 a, hands_vec3 b, double R)
{
    double best = INFINITY;
    for (int i = 0; i <= 20000; i++) {
        double t = i / 20000.0;
        hands_vec3 p = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
        best = fmin(best, hypot(hypot(p.x, p.y) - R, p.z));
    }
    return best;
}

static void test_torus(void **state)
{
    (void)state;
    hands_primitive torus = {HANDS_PRIMITIVE_TORUS, {0.04, 0.01, 0}, {{1, 0, 0, 0}, {0, 0, 0}}};
    double d;
    hands_vec3 cp, tp;
    /* along the axis through the hole: R - r - radius */
    hands_capsule axis = {{0, 0, -0.1}, {0, 0, 0.1}, 0.005};
    assert_int_equal(hands_capsule_torus_distance(&axis, &torus, &d, &cp, &tp, NULL), HANDS_OK);
    assert_near(d, 0.04 - 0.01 - 0.005, 1e-12);
    assert_near(test_dist(cp, tp), d, 1e-12);
    /* over the ring at height z0: z0 - r - radius */
    hands_capsule over = {{-0.1, 0, 0.03}, {0.1, 0, 0.03}, 0.002};
    assert_int_equal(hands_capsule_torus_distance(&over, &torus, &d, NULL, NULL, NULL), HANDS_OK);
    assert_near(d, 0.03 - 0.01 - 0.002, 1e-12);
    /* a finger poked through the ring, pressing the tube's inside: overlapping by 1 mm */
    hands_capsule hook = {{0.025, 0, -0.05}, {0.025, 0, 0.05}, 0.006};
    assert_int_equal(hands_capsule_torus_distance(&hook, &torus, &d, NULL, NULL, NULL), HANDS_OK);
    assert_near(d, (0.04 - 0.025) - 0.01 - 0.006, 1e-12);
    /* random capsules around a placed torus against brute force */
    test_rng rng;
    test_rng_seed(&rng, 11);
    for (int k = 0; k < 200; k++) {
        hands_primitive t = torus;
        t.pose = random_pose(&rng);
        hands_vec3 lo = {-0.1, -0.1, -0.1}, hi = {0.1, 0.1, 0.1};
        hands_vec3 a = test_rng_point(&rng, lo, hi, 0), b = test_rng_point(&rng, lo, hi, 0);
        hands_capsule c = {apply(&t.pose, a), apply(&t.pose, b), 0.004};
        assert_int_equal(hands_capsule_torus_distance(&c, &t, &d, NULL, NULL, NULL), HANDS_OK);
        double want = torus_brute(a, b, 0.04) - 0.01 - 0.004;
        assert_true(d <= want + 1e-9);
        assert_true(d >= want - 2e-6); /* the brute force's sampling error */
    }
    hands_primitive block = {HANDS_PRIMITIVE_BLOCK, {0.1, 0.1, 0.1}, {{1, 0, 0, 0}, {0, 0, 0}}};
    hands_error e;
    assert_int_equal(hands_capsule_torus_distance(&axis, &block, &d, NULL, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "block"));
    hands_primitive thin = {HANDS_PRIMITIVE_TORUS, {0.01, 0.02, 0}, {{1, 0, 0, 0}, {0, 0, 0}}};
    assert_int_equal(hands_capsule_torus_distance(&axis, &thin, &d, NULL, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
}

/* A part against primitives: a capsule 1 cm over a block's top, 2 cm from a sphere, poked
 * through a torus; a body's least distance is its nearest part's. */
static void test_primitive_distance(void **state)
{
    (void)state;
    hands_body_part part;
    memset(&part, 0, sizeof part);
    part.kind = HANDS_BODY_LINK;
    part.capsule = (hands_capsule){{-0.05, 0, 0.065}, {0.05, 0, 0.065}, 0.005};
    part.shape = hands_shape_capsule(0.005, 0.05, (hands_transform){{cos(PI / 4), 0, sin(PI / 4), 0}, {0, 0, 0.065}});
    hands_primitive block = {HANDS_PRIMITIVE_BLOCK, {0.1, 0.1, 0.1}, {{1, 0, 0, 0}, {0, 0, 0}}};
    double d;
    assert_int_equal(hands_body_part_primitive_distance(&part, &block, &d, NULL), HANDS_OK);
    assert_near(d, 0.065 - 0.05 - 0.005, 1e-9);
    hands_primitive ball = {HANDS_PRIMITIVE_SPHERE, {0.03, 0, 0}, {{1, 0, 0, 0}, {0, 0.055, 0.065}}};
    assert_int_equal(hands_body_part_primitive_distance(&part, &ball, &d, NULL), HANDS_OK);
    assert_near(d, 0.055 - 0.03 - 0.005, 1e-9);
    hands_primitive torus = {HANDS_PRIMITIVE_TORUS, {0.04, 0.01, 0}, {{cos(PI / 4), sin(PI / 4), 0, 0}, {0.025, 0, 0.065}}};
    /* the torus turned a quarter about x, its hole's axis along -y: the same as the direct query */
    assert_int_equal(hands_body_part_primitive_distance(&part, &torus, &d, NULL), HANDS_OK);
    double want;
    assert_int_equal(hands_capsule_torus_distance(&part.capsule, &torus, &want, NULL, NULL, NULL), HANDS_OK);
    assert_near(d, want, 0);
    hands_body b;
    b.count = 2;
    b.part[0] = part;
    b.part[1] = part;
    b.part[1].capsule.p0.z = b.part[1].capsule.p1.z = 0.08;
    b.part[1].shape.pose.pos.z = 0.08;
    int at;
    assert_int_equal(hands_body_primitive_distance(&b, &block, &d, &at, NULL), HANDS_OK);
    assert_int_equal(at, 0);
    assert_near(d, 0.01, 1e-9);
}

/* The body's least distance to each kind of primitive, with its bounds pruning parts, is the
 * least of every part's own exact distance (brute force over the parts): hands in random
 * postures and poses about each primitive, from clear of it to cutting in. */
static void test_bounds_prune_nothing(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    static const hands_primitive prims[] = {
        {HANDS_PRIMITIVE_BLOCK, {0.05, 0.08, 0.03}, {{1, 0, 0, 0}, {0, 0, 0}}},
        {HANDS_PRIMITIVE_SPHERE, {0.03, 0, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
        {HANDS_PRIMITIVE_CYLINDER, {0.045, 0.07, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
        {HANDS_PRIMITIVE_CONE, {0.04, 0.09, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
        {HANDS_PRIMITIVE_TORUS, {0.03, 0.008, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    };
    test_rng rng;
    test_rng_seed(&rng, 5);
    const hands_hand_spec *spec = hands_hand_model_spec(m);
    for (int k = 0; k < 400; k++) {
        hands_primitive p = prims[k % 5];
        p.pose = random_pose(&rng);
        hands_hand_state st = random_state(&rng, spec);
        hands_transform palm = random_pose(&rng);
        palm.pos = test_rng_point(&rng, (hands_vec3){-0.12, -0.12, -0.12}, (hands_vec3){0.12, 0.12, 0.12}, 0);
        hands_body b;
        assert_int_equal(hands_body_of_hand(m, &st, &palm, &b, NULL), HANDS_OK);
        double got, want = INFINITY, d;
        int at;
        assert_int_equal(hands_body_primitive_distance(&b, &p, &got, &at, NULL), HANDS_OK);
        for (int i = 0; i < b.count; i++) {
            assert_int_equal(hands_body_part_primitive_distance(&b.part[i], &p, &d, NULL), HANDS_OK);
            want = fmin(want, d);
        }
        assert_near(got, want, 1e-12);
        /* pruned by a distance found before: the least of the two */
        double least = want + 0.01;
        assert_int_equal(hands__body_primitive_least(&b, &p, &least, NULL), HANDS_OK);
        assert_near(least, want, 1e-12);
        least = want - 0.01;
        assert_int_equal(hands__body_primitive_least(&b, &p, &least, NULL), HANDS_OK);
        assert_near(least, want - 0.01, 0);
    }
    hands_hand_model_destroy(m);
}

/* One digit's links alone are the full body's links of that digit, part for part (both sides,
 * random angles and poses). */
static void test_body_of_digit(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 9);
    for (int side = 0; side < 2; side++) {
        hands_hand_model *m = test_hand_model(side ? HANDS_LEFT : HANDS_RIGHT);
        const hands_hand_spec *spec = hands_hand_model_spec(m);
        for (int k = 0; k < 20; k++) {
            hands_hand_state st = random_state(&rng, spec);
            hands_transform palm = random_pose(&rng);
            hands_body all, one;
            assert_int_equal(hands_body_of_hand(m, &st, &palm, &all, NULL), HANDS_OK);
            for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
                assert_int_equal(
                    hands__body_of_digit(m, (hands_finger)f, st.q + hands_finger_offset((hands_finger)f), &palm, &one),
                    HANDS_OK);
                int n = 0;
                for (int i = 0; i < all.count; i++) {
                    const hands_body_part *a = &all.part[i];
                    if (a->kind != HANDS_BODY_LINK || a->digit != f)
                        continue;
                    assert_true(n < one.count);
                    const hands_body_part *b = &one.part[n++];
                    assert_int_equal(b->kind, HANDS_BODY_LINK);
                    assert_int_equal(b->link, a->link);
                    assert_true(test_dist(a->capsule.p0, b->capsule.p0) < 1e-12);
                    assert_true(test_dist(a->capsule.p1, b->capsule.p1) < 1e-12);
                    assert_near(a->capsule.radius, b->capsule.radius, 0);
                }
                assert_int_equal(n, one.count);
            }
        }
        hands_hand_model_destroy(m);
    }
}

/* The query capsule: a link's own; the palm's runs along its box's length (x) through its
 * centre, as thick as the box, so it lies inside the box (by hand from the box's axes). */
static void test_query_capsule(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    hands_transform palm = {{cos(0.3), 0, sin(0.3), 0}, {0.1, -0.2, 0.3}};
    hands_body b;
    assert_int_equal(hands_body_of_hand(m, &st, &palm, &b, NULL), HANDS_OK);
    const hands_body_part *link = &b.part[hands_body_find(&b, HANDS_BODY_LINK, HANDS_INDEX, 2)];
    hands_capsule c = hands_body_part_query_capsule(link);
    assert_true(test_dist(c.p0, link->capsule.p0) == 0 && test_dist(c.p1, link->capsule.p1) == 0);
    const hands_body_part *p = &b.part[hands_body_find(&b, HANDS_BODY_PALM, -1, -1)];
    c = hands_body_part_query_capsule(p);
    hands_vec3 h = p->shape.half_extents, x = apply(&p->shape.pose, (hands_vec3){h.x, 0, 0});
    assert_true(test_dist(c.p1, x) < 1e-12);
    assert_near(test_dist(c.p0, c.p1), 2 * h.x, 1e-12);
    assert_near(c.radius, h.z, 0);
    hands_hand_model_destroy(m);
}

/* Building a body and the plane and torus queries allocate nothing. */
static void test_no_allocation(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state st;
    hands_hand_state_rest(m, &st);
    hands_body b;
    hands_primitive torus = {HANDS_PRIMITIVE_TORUS, {0.04, 0.01, 0}, {{1, 0, 0, 0}, {0, 0, 0}}};
    hands_capsule c = {{0, 0, -0.1}, {0, 0, 0.1}, 0.005};
    double d;
    assert_no_allocation({
        assert_int_equal(hands_body_of_hand(m, &st, NULL, &b, NULL), HANDS_OK);
        assert_int_equal(hands_body_plane_distance(&b, (hands_vec3){0, 0, 1}, -0.1, &d, NULL, NULL), HANDS_OK);
        assert_int_equal(hands_capsule_torus_distance(&c, &torus, &d, NULL, NULL, NULL), HANDS_OK);
    });
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_parts), cmocka_unit_test(test_palm),  cmocka_unit_test(test_world_pose),
        cmocka_unit_test(test_arm),        cmocka_unit_test(test_plane), cmocka_unit_test(test_body_plane),
        cmocka_unit_test(test_torus),      cmocka_unit_test(test_primitive_distance), cmocka_unit_test(test_bounds_prune_nothing), cmocka_unit_test(test_body_of_digit), cmocka_unit_test(test_query_capsule),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
