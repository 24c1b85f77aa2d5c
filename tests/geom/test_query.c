#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "bruteforce.h"
#include "meshgen.h"

#if defined(__SANITIZE_ADDRESS__)
#define POINTS 500 /* sanitizers make the brute force ~10x slower */
#else
#define POINTS 3000
#endif

static hands_bvh *build(hands_mesh *m)
{
    hands_bvh *bvh = NULL;
    assert_int_equal(hands_bvh_build(m, NULL, &bvh, NULL), HANDS_OK);
    return bvh;
}

/* Closest point and inside flag against the brute-force loop, on a lumpy blob and a torus. */
static void compare_points(hands_mesh *m, int count, uint64_t seed)
{
    hands_bvh *bvh = build(m);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    assert_true(info.solid);
    bf_mesh b = bf_make(m, true);
    test_rng r;
    test_rng_seed(&r, seed);
    v3 dir = v3_normalize_or(v3_make(-0.42, 0.61, 0.27), v3_make(0, 0, 1));
    int inside = 0;
    for (int i = 0; i < count; i++) {
        v3 p = test_rng_point(&r, info.lo, info.hi, 0.03), q;
        int tri;
        double d = bf_point(&b, p, &q, &tri);
        hands_point_result res;
        assert_int_equal(hands_mesh_closest_point(bvh, p, &res, NULL), HANDS_OK);
        assert_near(res.distance, d, 1e-12);
        assert_near(v3_dist(res.point, q), 0, 1e-12);
        bool in = bf_inside(&b, p, dir);
        assert_int_equal(res.inside, in);
        assert_near(res.signed_distance, in ? -d : d, 1e-12);
        bool c;
        assert_int_equal(hands_mesh_contains(bvh, p, &c, NULL), HANDS_OK);
        assert_int_equal(c, in);
        inside += in;
    }
    assert_true(inside > count / 20 && inside < count - count / 20);
    bf_free(&b);
    hands_bvh_destroy(bvh);
}

static void test_points_blob_torus(void **state)
{
    (void)state;
    hands_mesh *m = meshgen_blob(30, 0.075, 0.12, 0.01);
    compare_points(m, POINTS, 51);
    hands_mesh_destroy(m);
    m = meshgen_torus(0.05, 0.02, 64, 24);
    compare_points(m, POINTS, 53);
    hands_mesh_destroy(m);
}

/* On a box the answers are known in closed form. */
static void test_points_box(void **state)
{
    (void)state;
    double h[3] = {0.1, 0.2, 0.3}, c[3] = {0, 0, 0};
    hands_mesh *m = meshgen_box(h, c, 5);
    hands_bvh *bvh = build(m);
    hands_point_result r;
    assert_int_equal(hands_mesh_closest_point(bvh, v3_make(0.5, 0.05, -0.1), &r, NULL), HANDS_OK);
    assert_near(r.distance, 0.4, 1e-15);
    assert_int_equal(r.inside, 0);
    assert_near(r.point.x, 0.1, 1e-15);
    assert_int_equal(hands_mesh_closest_point(bvh, v3_make(0.05, 0.1, 0.2), &r, NULL), HANDS_OK);
    assert_near(r.distance, 0.05, 1e-15); /* nearest face x = 0.1 */
    assert_int_equal(r.inside, 1);
    assert_near(r.signed_distance, -0.05, 1e-15);
    /* a point level with the grid lines and the box's corners: near-axis rays must not be
     * fooled by edges they graze */
    bool in;
    for (int i = -10; i <= 10; i++) {
        v3 p = v3_make(0.02 * i, 0.04 * i, 0.06 * i);
        if (abs(i) == 5)
            continue; /* the corners themselves */
        assert_int_equal(hands_mesh_contains(bvh, p, &in, NULL), HANDS_OK);
        assert_int_equal(in, abs(i) < 5);
        assert_int_equal(hands_mesh_closest_point(bvh, p, &r, NULL), HANDS_OK);
        assert_int_equal(r.inside, abs(i) < 5);
    }
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

static void test_open_mesh_and_errors(void **state)
{
    (void)state;
    hands_mesh *m = meshgen_square(0.5);
    hands_bvh *bvh = build(m);
    hands_point_result r;
    assert_int_equal(hands_mesh_closest_point(bvh, v3_make(0.1, 0.2, 0.3), &r, NULL), HANDS_OK);
    assert_near(r.distance, 0.3, 1e-15);
    assert_int_equal(r.inside, -1); /* not a solid */
    assert_near(r.signed_distance, 0.3, 1e-15);
    hands_error e;
    assert_int_equal(hands_mesh_closest_point(bvh, v3_make(INFINITY, 0, 0), &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "not finite"));
    assert_int_equal(hands_mesh_closest_point(bvh, v3_make(0, 2e15, 0), &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "1e15 m"));
    /* far but in range: still the exact answer (the float bounds' squares stay finite) */
    assert_int_equal(hands_mesh_closest_point(bvh, v3_make(0, 0.99e15, 0), &r, &e), HANDS_OK);
    assert_true(r.distance > 0.98e15 && r.distance < 1e15);
    assert_int_equal(hands_mesh_closest_point(NULL, v3_make(0, 0, 0), &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    bool in;
    assert_int_equal(hands_mesh_contains(bvh, v3_make(0, 0, NAN), &in, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_mesh_contains(bvh, v3_make(-3e15, 0, 0), &in, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_mesh_contains(bvh, v3_make(0, 0, 0), NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

/* Point, inside and ray queries allocate nothing. */
static void test_no_allocation(void **state)
{
    (void)state;
    hands_mesh *m = meshgen_blob(30, 0.075, 0.12, 0.01);
    hands_bvh *bvh = build(m);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    test_rng r;
    test_rng_seed(&r, 7);
    int inside = 0;
    assert_no_allocation({
        for (int i = 0; i < 1000; i++) {
            v3 p = test_rng_point(&r, info.lo, info.hi, 0.02);
            hands_point_result pr;
            hands_ray_hit hit;
            bool in;
            assert_int_equal(hands_mesh_closest_point(bvh, p, &pr, NULL), HANDS_OK);
            assert_int_equal(hands_mesh_contains(bvh, p, &in, NULL), HANDS_OK);
            assert_int_equal(hands_mesh_ray_cast(bvh, p, v3_make(0.3, -0.2, 1), INFINITY, &hit, NULL), HANDS_OK);
            inside += in;
        }
    });
    assert_true(inside > 0 && inside < 1000);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_points_blob_torus),
        cmocka_unit_test(test_points_box),
        cmocka_unit_test(test_open_mesh_and_errors),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
