/* The candidate families (plan.h), checked against the primitives' geometry worked out here:
 * every contact on the surface, the pinch line through the axis or centre, the palm across it,
 * the counts of each family, and the gaps (a cylinder's diameter across, its height end to
 * end; a torus's tube across). */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "core/vecmath.h"
#include "hands/plan.h"

static hands_plan_part part;
static hands_candidate c[HANDS_CANDIDATE_MAX];

static int make_for(hands_primitive p, double arc, const hands_goal *goal)
{
    assert_int_equal(hands_plan_part_make("whole", &p, arc, p.pose.pos, true, NULL, NULL, 0, v3_make(-0.3, -0.15, 0.3),
                                          goal, &part, NULL),
                     HANDS_OK);
    hands_candidate_options o = {0.7, 0.2, goal, NULL, NULL, 0, 0};
    int n = 0;
    assert_int_equal(hands_plan_candidates(&part, 0, &o, c, HANDS_CANDIDATE_MAX, &n, NULL), HANDS_OK);
    return n;
}

static int make(hands_primitive p, double arc)
{
    assert_int_equal(hands_plan_part_make("whole", &p, arc, p.pose.pos, true, NULL, NULL, 0, v3_make(-0.3, -0.15, 0.3),
                                          NULL, &part, NULL),
                     HANDS_OK);
    hands_candidate_options o = {0.7, 0.2, NULL, NULL, NULL, 0, 0};
    int n = 0;
    assert_int_equal(hands_plan_candidates(&part, 0, &o, c, HANDS_CANDIDATE_MAX, &n, NULL), HANDS_OK);
    return n;
}

static int count(int n, hands_candidate_family f)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        k += c[i].family == f;
    return k;
}

/* radial distance from the z axis through (0.2, 0, 0.05) */
static double radial(v3 p) { return hypot(p.x - 0.2, p.y); }

static void test_cylinder(void **state)
{
    (void)state;
    double r = 0.03, h = 0.1;
    int n = make((hands_primitive){HANDS_PRIMITIVE_CYLINDER, {r, h, 0}, xform_make(quat_identity(), v3_make(0.2, 0, 0.05))}, 0);
    assert_int_equal(n, 72);
    assert_int_equal(count(n, HANDS_FAMILY_SIDE), 48);
    assert_int_equal(count(n, HANDS_FAMILY_TOP), 16);
    assert_int_equal(count(n, HANDS_FAMILY_END), 8);
    double heights[3] = {0.05 - h / 4, 0.05, 0.05 + h / 4};
    int seen[3] = {0};
    for (int i = 0; i < n; i++) {
        const hands_candidate *k = &c[i];
        assert_int_equal(k->index, i);
        assert_near(v3_dot(k->palm, k->pinch), 0, 1e-12);
        if (k->family == HANDS_FAMILY_END) {
            assert_near(k->gap, h, 1e-12);
            assert_near(fabs(k->pinch.z), 1, 1e-12);
            continue;
        }
        /* across the axis at one height, contacts on the side, through the axis */
        assert_near(k->gap, 2 * r, 1e-12);
        assert_near(k->pinch.z, 0, 1e-12);
        assert_near(radial(k->thumb_point), r, 1e-12);
        assert_near(radial(k->finger_point), r, 1e-12);
        assert_near(radial(k->center), 0, 1e-12);
        assert_near(k->thumb_point.z, k->finger_point.z, 1e-12);
        if (k->family == HANDS_FAMILY_SIDE) {
            assert_near(k->palm.z, 0, 1e-12);
            for (int j = 0; j < 3; j++)
                seen[j] += fabs(k->center.z - heights[j]) < 1e-12;
        } else {
            assert_near(fabs(k->palm.z), 1, 1e-12); /* over an end, the pinch line toward it */
            assert_near(k->center.z, 0.05 + k->palm.z * h / 4, 1e-12);
        }
    }
    for (int j = 0; j < 3; j++)
        assert_int_equal(seen[j], 16);
    /* 8 palm directions around the axis, 45 degrees apart */
    for (int i = 0; i < 8; i++) {
        const hands_candidate *a = &c[6 * i], *b = &c[6 * ((i + 1) % 8)];
        assert_int_equal(a->family, HANDS_FAMILY_SIDE);
        assert_near(v3_dot(a->palm, b->palm), cos(3.14159265358979 / 4), 1e-12);
    }
}

static void test_cone(void **state)
{
    (void)state;
    double r = 0.04, h = 0.08;
    int n = make((hands_primitive){HANDS_PRIMITIVE_CONE, {r, h, 0}, xform_make(quat_identity(), v3_make(0.2, 0, 0.05))}, 0);
    assert_int_equal(n, 64);
    assert_int_equal(count(n, HANDS_FAMILY_END), 0);
    for (int i = 0; i < n; i++) {
        const hands_candidate *k = &c[i];
        double z = k->thumb_point.z - 0.05; /* the slanted side: radius r (h/2 - z) / h */
        assert_near(radial(k->thumb_point), r * (h / 2 - z) / h, 1e-12);
        assert_near(radial(k->finger_point), r * (h / 2 - z) / h, 1e-12);
        /* the normal is perpendicular to the generator from the base rim to the apex */
        v3 radial_dir = v3_normalize_or(v3_make(k->thumb_point.x - 0.2, k->thumb_point.y, 0), v3_make(0, 0, 0));
        v3 generator = v3_make(-r * radial_dir.x, -r * radial_dir.y, h);
        assert_near(v3_dot(k->thumb_normal, generator), 0, 1e-12);
        assert_true(k->thumb_normal.z > 0);
    }
}

static void test_sphere(void **state)
{
    (void)state;
    double r = 0.035;
    int n = make((hands_primitive){HANDS_PRIMITIVE_SPHERE, {r, 0, 0}, xform_make(quat_identity(), v3_make(0.2, 0, 0.05))}, 0);
    assert_int_equal(n, 104);
    int distinct = 0;
    for (int i = 0; i < n; i++) {
        const hands_candidate *k = &c[i];
        assert_near(test_dist(k->thumb_point, v3_make(0.2, 0, 0.05)), r, 1e-12);
        assert_near(test_dist(k->finger_point, v3_make(0.2, 0, 0.05)), r, 1e-12);
        assert_near(k->gap, 2 * r, 1e-12);
        assert_near(v3_dot(k->palm, k->pinch), 0, 1e-12);
        int first = 1;
        for (int j = 0; j < i; j++)
            first &= v3_dot(c[j].pinch, k->pinch) < 1 - 1e-9;
        distinct += first;
    }
    assert_int_equal(distinct, 26);
}

static void test_torus(void **state)
{
    (void)state;
    double R = 0.025, r = 0.008;
    hands_primitive t = {HANDS_PRIMITIVE_TORUS, {R, r, 0}, xform_make(quat_identity(), v3_make(0.2, 0, 0.05))};
    int n = make(t, 3.14159265358979);
    assert_int_equal(n, 40);
    assert_int_equal(count(n, HANDS_FAMILY_HOOK), 10);
    for (int i = 0; i < n; i++) {
        const hands_candidate *k = &c[i];
        /* both contacts on the tube: r from the core circle (radius R in the plane z = 0.05) */
        for (int j = 0; j < 2; j++) {
            v3 p = j ? k->finger_point : k->thumb_point;
            assert_near(hypot(radial(p) - R, p.z - 0.05), r, 1e-12);
            assert_true(p.x - 0.2 >= -1e-12); /* the arc: within 90 degrees of local +x */
        }
        assert_near(k->gap, 2 * r, 1e-12);
        if (k->family == HANDS_FAMILY_HOOK) { /* thumb outside, fingers inside the ring */
            assert_true(radial(k->thumb_point) > radial(k->finger_point));
            assert_near(fabs(k->palm.z), 1, 1e-12);
        }
    }
    assert_int_equal(make(t, 0), 64); /* the whole ring: 8 places */
}

static void test_capacity(void **state)
{
    (void)state;
    make((hands_primitive){HANDS_PRIMITIVE_SPHERE, {0.03, 0, 0}, xform_make(quat_identity(), v3_make(0.2, 0, 0.05))}, 0);
    hands_candidate_options o = {0.7, 0.2, NULL, NULL, NULL, 0, 0};
    int n = 100;
    hands_error e;
    assert_int_equal(hands_plan_candidates(&part, 1, &o, c, 150, &n, &e), HANDS_ERR_LIMIT);
    assert_int_equal(n, 150);
    assert_int_equal(c[100].part, 1);
    assert_int_equal(c[100].index, 100);
}

/* The goal's place along the axis (goal.h) sets a cylinder's side heights when the axis is its
 * longest: an end, 3h/8 from the centre toward either (2 heights); the middle, 0 and +-h/8; a
 * cylinder wider than it is tall keeps its three heights about the centre whatever the goal. */
static void test_along_axis(void **state)
{
    (void)state;
    hands_goal g;
    memset(&g, 0, sizeof g);
    double r = 0.03, h = 0.1, z0 = 0.05;
    hands_primitive tall = {HANDS_PRIMITIVE_CYLINDER, {r, h, 0}, xform_make(quat_identity(), v3_make(0.2, 0, z0))};
    const double want[3][3] = {{z0 - h / 4, z0, z0 + h / 4}, {z0 - h / 8, z0, z0 + h / 8}, {z0 - 3 * h / 8, z0 + 3 * h / 8, 0}};
    const int heights[3] = {3, 3, 2};
    for (int region = HANDS_AXIS_ANY; region <= HANDS_AXIS_END; region++) {
        g.along_axis = (hands_axis_region)region;
        int n = make_for(tall, 0, &g), sides = count(n, HANDS_FAMILY_SIDE);
        assert_int_equal(sides, 16 * heights[region]);
        assert_int_equal(n, sides + 16 + 8);
        for (int i = 0; i < n; i++) {
            if (c[i].family != HANDS_FAMILY_SIDE)
                continue;
            int hit = 0;
            for (int j = 0; j < heights[region]; j++)
                hit += fabs(c[i].center.z - want[region][j]) < 1e-12;
            assert_int_equal(hit, 1);
        }
    }
    g.along_axis = HANDS_AXIS_END; /* a disc: its axis is not its longest */
    hands_primitive disc = {HANDS_PRIMITIVE_CYLINDER, {0.045, 0.07, 0}, xform_make(quat_identity(), v3_make(0.2, 0, 0.035))};
    assert_int_equal(count(make_for(disc, 0, &g), HANDS_FAMILY_SIDE), 48);
}

/* A tall block (4 x 6 x 12 cm at (0.2, 0, 0.05)): each contact sits on its face's centre line
 * along the palm side, max(0, half the block's size that way - 2.5 cm) from the face's centre,
 * toward the palm: 3.5 cm up with the palm over the top, 0.5 cm toward it beside the 6 cm side,
 * none beside the 4 cm one. */
static void test_block_near_palm(void **state)
{
    (void)state;
    double dims[3] = {0.04, 0.06, 0.12};
    v3 at = v3_make(0.2, 0, 0.05);
    int n = make((hands_primitive){HANDS_PRIMITIVE_BLOCK, {dims[0], dims[1], dims[2]}, xform_make(quat_identity(), at)}, 0);
    assert_int_equal(n, 24);
    for (int i = 0; i < n; i++) {
        const hands_candidate *k = &c[i];
        int along = fabs(k->palm.x) > 0.5 ? 0 : fabs(k->palm.y) > 0.5 ? 1 : 2;
        double shift = fmax(0, dims[along] / 2 - 0.025);
        for (int j = 0; j < 2; j++) {
            v3 p = j ? k->finger_point : k->thumb_point, n_ = j ? k->finger_normal : k->thumb_normal;
            int face = fabs(n_.x) > 0.5 ? 0 : fabs(n_.y) > 0.5 ? 1 : 2;
            v3 centre = v3_madd(at, n_, dims[face] / 2);
            assert_near(test_dist(p, v3_madd(centre, k->palm, shift)), 0, 1e-12);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cylinder), cmocka_unit_test(test_cone),     cmocka_unit_test(test_sphere),
        cmocka_unit_test(test_torus),    cmocka_unit_test(test_capacity), cmocka_unit_test(test_along_axis),
        cmocka_unit_test(test_block_near_palm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
