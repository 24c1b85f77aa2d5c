#include "testutil.h"

#include <string.h>

#include "bruteforce.h"
#include "meshgen.h"

static hands_bvh *build(hands_mesh *m)
{
    hands_bvh *bvh = NULL;
    assert_int_equal(hands_bvh_build(m, NULL, &bvh, NULL), HANDS_OK);
    return bvh;
}

static void test_ray_cast(void **state)
{
    (void)state;
    double h[3] = {0.1, 0.2, 0.3}, c[3] = {0, 0, 0};
    hands_mesh *m = meshgen_box(h, c, 4);
    hands_bvh *bvh = build(m);
    hands_ray_hit hit;
    /* from outside along -x: the face x = 0.1 at t = 0.4, normal +x */
    assert_int_equal(hands_mesh_ray_cast(bvh, v3_make(0.5, 0.01, 0.02), v3_make(-1, 0, 0), INFINITY, &hit, NULL), HANDS_OK);
    assert_true(hit.hit);
    assert_near(hit.t, 0.4, 1e-15);
    assert_near(v3_dist(hit.normal, v3_make(1, 0, 0)), 0, 1e-15);
    assert_near(v3_dist(hit.point, v3_make(0.1, 0.01, 0.02)), 0, 1e-15);
    /* from inside, dir not unit: t in units of |dir| */
    assert_int_equal(hands_mesh_ray_cast(bvh, v3_make(0, 0, 0), v3_make(0, 0, 2), INFINITY, &hit, NULL), HANDS_OK);
    assert_near(hit.t, 0.15, 1e-15);
    assert_near(v3_dist(hit.normal, v3_make(0, 0, 1)), 0, 1e-15);
    /* t_max before the face: no hit; pointing away: no hit */
    assert_int_equal(hands_mesh_ray_cast(bvh, v3_make(0.5, 0, 0), v3_make(-1, 0, 0), 0.3, &hit, NULL), HANDS_OK);
    assert_false(hit.hit);
    assert_int_equal(hit.triangle, -1);
    assert_int_equal(hands_mesh_ray_cast(bvh, v3_make(0.5, 0, 0), v3_make(1, 0, 0), INFINITY, &hit, NULL), HANDS_OK);
    assert_false(hit.hit);
    hands_error e;
    assert_int_equal(hands_mesh_ray_cast(bvh, v3_make(0, 0, 0), v3_make(0, 0, 0), 1, &hit, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_mesh_ray_cast(bvh, v3_make(NAN, 0, 0), v3_make(1, 0, 0), 1, &hit, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_mesh_ray_cast(bvh, v3_make(0, 0, 1e16), v3_make(0, 0, -1), INFINITY, &hit, &e),
                     HANDS_ERR_INVALID_ARGUMENT);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

/* First hits of random rays against a brute-force loop over every triangle. */
static void test_ray_cast_random(void **state)
{
    (void)state;
    hands_mesh *m = meshgen_blob(24, 0.075, 0.12, 0.01);
    hands_bvh *bvh = build(m);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    bf_mesh b = bf_make(m, true);
    test_rng r;
    test_rng_seed(&r, 57);
    int hits = 0;
    for (int i = 0; i < 2000; i++) {
        v3 o = test_rng_point(&r, info.lo, info.hi, 0.05), d = v3_sub(test_rng_point(&r, info.lo, info.hi, 0), o);
        double best = INFINITY, t;
        for (int k = 0; k < b.n; k++)
            if (bf_ray_hits(o, d, b.tri[k][0], b.tri[k][1], b.tri[k][2], &t) && t < best)
                best = t;
        hands_ray_hit hit;
        assert_int_equal(hands_mesh_ray_cast(bvh, o, d, INFINITY, &hit, NULL), HANDS_OK);
        assert_int_equal(hit.hit, best < INFINITY);
        if (hit.hit) {
            assert_near(hit.t, best, 1e-12);
            hits++;
        }
    }
    assert_true(hits > 1000);
    bf_free(&b);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

/* Inside tests: an unwelded soup with inconsistent winding (the parity does not care), the
 * box corners and grid lines (grazing rays are replaced), and errors. */
static void test_contains(void **state)
{
    (void)state;
    double h[3] = {0.1, 0.2, 0.3}, c[3] = {0.5, 0, 0};
    hands_mesh *m = meshgen_box(h, c, 3);
    for (int t = 0; t < m->triangle_count; t += 3) { /* flip every third triangle */
        int k = m->triangles[3 * t + 1];
        m->triangles[3 * t + 1] = m->triangles[3 * t + 2], m->triangles[3 * t + 2] = k;
    }
    hands_bvh *bvh = build(m);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    assert_false(info.solid);
    test_rng r;
    test_rng_seed(&r, 61);
    for (int i = 0; i < 2000; i++) {
        v3 p = test_rng_point(&r, info.lo, info.hi, 0.05);
        bool in, want = fabs(p.x - 0.5) < 0.1 && fabs(p.y) < 0.2 && fabs(p.z) < 0.3;
        assert_int_equal(hands_mesh_contains(bvh, p, &in, NULL), HANDS_OK);
        assert_int_equal(in, want);
    }
    /* on the grid: x, y, z at multiples of the grid step (rays from there run along faces) */
    for (int i = -2; i <= 2; i++)
        for (int j = -2; j <= 2; j++) {
            v3 p = v3_make(0.5 + 0.1 * i / 3.0, 0.2 * j / 3.0, 0.3 * (i + j) / 6.0);
            bool in;
            assert_int_equal(hands_mesh_contains(bvh, p, &in, NULL), HANDS_OK);
            assert_true(in);
        }
    bool in;
    hands_error e;
    assert_int_equal(hands_mesh_contains(bvh, v3_make(0, 0, NAN), &in, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_mesh_contains(bvh, v3_make(0, 0, 0), NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ray_cast),
        cmocka_unit_test(test_ray_cast_random),
        cmocka_unit_test(test_contains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
