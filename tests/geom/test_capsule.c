#include "testutil.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "bruteforce.h"
#include "meshgen.h"

#if defined(__SANITIZE_ADDRESS__)
#define RANDOM_CAPSULES 1000 /* sanitizers make the brute force ~10x slower */
#else
#define RANDOM_CAPSULES 10000
#endif

static const double H = 0.05; /* the test cube [-H, H]^3 */

static hands_bvh *build(hands_mesh *m)
{
    hands_bvh *bvh = NULL;
    assert_int_equal(hands_bvh_build(m, NULL, &bvh, NULL), HANDS_OK);
    return bvh;
}

static hands_bvh *cube_bvh(void)
{
    double h[3] = {H, H, H}, c[3] = {0, 0, 0};
    hands_mesh *m = meshgen_box(h, c, 4);
    hands_bvh *bvh = build(m);
    hands_mesh_destroy(m);
    return bvh;
}

/* Properties every result has, whatever the case. */
static void check_invariants(const hands_capsule_result *r)
{
    assert_near(v3_norm(r->normal), 1, 1e-12);
    v3 gap = v3_sub(r->capsule_point, r->mesh_point);
    assert_near(v3_dist(gap, v3_scale(r->normal, r->distance)), 0, 1e-12);
    assert_near(r->depth, r->distance < 0 ? -r->distance : 0, 0);
}

static hands_capsule_result query(const hands_bvh *bvh, v3 p0, v3 p1, double r)
{
    hands_capsule c = {p0, p1, r};
    hands_capsule_result res;
    assert_int_equal(hands_mesh_capsule_query(bvh, &c, &res, NULL), HANDS_OK);
    check_invariants(&res);
    return res;
}

static void assert_v3(v3 a, v3 b, double tol) { assert_near(v3_dist(a, b), 0, tol); }

/* Worked by hand on the cube [-0.05, 0.05]^3: one case of each kind of the measure. */
static void test_cube_cases(void **state)
{
    (void)state;
    hands_bvh *bvh = cube_bvh();
    /* apart: segment parallel to face x = H, 3 cm out */
    hands_capsule_result r = query(bvh, v3_make(0.08, -0.01, 0), v3_make(0.08, 0.01, 0.005), 0.01);
    assert_int_equal(r.kind, HANDS_CAPSULE_OUTSIDE);
    assert_near(r.distance, 0.02, 1e-15);
    assert_near(r.segment_distance, 0.03, 1e-15);
    assert_v3(r.normal, v3_make(1, 0, 0), 1e-12);
    assert_near(r.mesh_point.x, H, 1e-15);
    /* penetrating with the segment outside: depth = r - gap */
    r = query(bvh, v3_make(0.055, -0.01, 0.01), v3_make(0.055, 0.01, 0.01), 0.008);
    assert_int_equal(r.kind, HANDS_CAPSULE_OUTSIDE);
    assert_near(r.depth, 0.003, 1e-15);
    assert_v3(r.normal, v3_make(1, 0, 0), 1e-12);
    assert_near(r.capsule_point.x, 0.047, 1e-15);
    /* crossing face x = H, inner end 2 cm deep (the nearest face is x = H) */
    r = query(bvh, v3_make(0.07, 0, 0.01), v3_make(0.03, 0, 0.01), 0.005);
    assert_int_equal(r.kind, HANDS_CAPSULE_CROSSING);
    assert_near(r.distance, -0.025, 1e-15);
    assert_v3(r.normal, v3_make(1, 0, 0), 1e-12);
    assert_v3(r.mesh_point, v3_make(H, 0, 0.01), 1e-15);
    /* through the cube: the stretch middle (0, 0.01, 0.02) is 3 cm below face z = H */
    r = query(bvh, v3_make(-0.07, 0.01, 0.02), v3_make(0.07, 0.01, 0.02), 0.004);
    assert_int_equal(r.kind, HANDS_CAPSULE_CROSSING);
    assert_near(r.distance, -0.034, 1e-15);
    assert_v3(r.normal, v3_make(0, 0, 1), 1e-12);
    assert_v3(r.capsule_point, v3_make(0, 0.01, 0.016), 1e-15);
    /* wholly inside: p0 is 4 cm below x = H, p1 2 cm */
    r = query(bvh, v3_make(0.01, 0, 0), v3_make(0.03, 0.01, 0), 0.002);
    assert_int_equal(r.kind, HANDS_CAPSULE_INSIDE);
    assert_near(r.distance, -0.042, 1e-15);
    assert_v3(r.normal, v3_make(1, 0, 0), 1e-12);
    /* a sphere off a corner */
    r = query(bvh, v3_make(0.06, 0.06, 0.06), v3_make(0.06, 0.06, 0.06), 0.01);
    assert_int_equal(r.kind, HANDS_CAPSULE_OUTSIDE);
    assert_near(r.distance, sqrt(3.0) * 0.01 - 0.01, 1e-15);
    assert_v3(r.normal, v3_normalize_or(v3_make(1, 1, 1), v3_make(0, 0, 0)), 1e-12);
    assert_v3(r.mesh_point, v3_make(H, H, H), 1e-15);
    /* touching at an end point: depth = radius, outward normal */
    r = query(bvh, v3_make(H, 0.001, 0.002), v3_make(0.08, 0.001, 0.002), 0.003);
    assert_near(r.distance, -0.003, 1e-15);
    assert_v3(r.normal, v3_make(1, 0, 0), 1e-12);
    hands_bvh_destroy(bvh);
}

/* The measure is continuous: sliding a capsule by small steps changes its distance by at most
 * the step (distances to the surface are 1-Lipschitz and the samples move no faster), across
 * all the cases, into and through a thin wall and out again, straight and slanted. */
static void slide(const hands_bvh *bvh, v3 start, v3 axis, v3 dir, double len, double travel, int kinds_seen[4])
{
    const double step = 1e-4;
    double prev = NAN;
    for (double u = 0; u <= travel; u += step) {
        v3 p0 = v3_madd(start, dir, u);
        hands_capsule_result r = query(bvh, p0, v3_madd(p0, axis, len), 0.003);
        if (!isnan(prev))
            assert_true(fabs(r.distance - prev) <= 1.01 * step + 1e-12);
        prev = r.distance;
        kinds_seen[r.kind]++;
    }
}

static void test_continuity(void **state)
{
    (void)state;
    double h[3] = {0.004, 0.05, 0.05}, c[3] = {0, 0, 0}; /* a wall 8 mm thick */
    hands_mesh *m = meshgen_box(h, c, 3);
    hands_bvh *bvh = build(m);
    int kinds[4] = {0, 0, 0, 0};
    v3 x = v3_make(1, 0, 0);
    slide(bvh, v3_make(-0.06, 0.001, 0.002), x, x, 0.03, 0.1, kinds); /* end-on, straight through */
    v3 slant = v3_normalize_or(v3_make(1, 0.3, -0.2), x);
    slide(bvh, v3_make(-0.05, -0.01, 0.012), slant, x, 0.02, 0.09, kinds);
    slide(bvh, v3_make(-0.02, -0.01, 0.0), v3_make(0, 1, 0), x, 0.02, 0.04, kinds); /* side-on */
    assert_true(kinds[HANDS_CAPSULE_OUTSIDE] > 0 && kinds[HANDS_CAPSULE_CROSSING] > 0 && kinds[HANDS_CAPSULE_INSIDE] > 0);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

/* An open square: no inside; a crossing capsule has depth = radius, normal to its middle. */
static void test_open_surface(void **state)
{
    (void)state;
    hands_mesh *m = meshgen_square(0.05);
    hands_bvh *bvh = build(m);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    assert_false(info.solid);
    hands_capsule_result r = query(bvh, v3_make(0.01, 0, -0.01), v3_make(0.01, 0, 0.03), 0.002);
    assert_int_equal(r.kind, HANDS_CAPSULE_SURFACE);
    assert_near(r.distance, -0.002, 1e-15);
    assert_v3(r.normal, v3_make(0, 0, 1), 1e-12);
    r = query(bvh, v3_make(0.01, 0, 0.01), v3_make(0.01, 0, -0.03), 0.002);
    assert_v3(r.normal, v3_make(0, 0, -1), 1e-12);
    r = query(bvh, v3_make(0.01, 0, -0.02), v3_make(0.02, 0, -0.01), 0.002);
    assert_int_equal(r.kind, HANDS_CAPSULE_OUTSIDE);
    assert_near(r.distance, 0.008, 1e-15);
    assert_v3(r.normal, v3_make(0, 0, -1), 1e-12);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

static void test_bad_input(void **state)
{
    (void)state;
    hands_bvh *bvh = cube_bvh();
    hands_capsule c = {{0, 0, 0}, {0, 0, 1}, -1};
    hands_capsule_result r;
    hands_error e;
    assert_int_equal(hands_mesh_capsule_query(bvh, &c, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "negative"));
    c.radius = 0.1, c.p1.y = NAN;
    assert_int_equal(hands_mesh_capsule_query(bvh, &c, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    c.p1.y = 5e15;
    assert_int_equal(hands_mesh_capsule_query(bvh, &c, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "1e15 m"));
    assert_int_equal(hands_mesh_capsule_query(NULL, &c, &r, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_mesh_capsule_query(bvh, NULL, &r, NULL), HANDS_ERR_INVALID_ARGUMENT);
    hands_bvh_destroy(bvh);
}

/* Random capsules around and inside the mesh: centres in the bounds grown by 2 cm, lengths
 * 0-4 cm (a twentieth of them spheres), radii 1-12 mm, uniform directions. */
static hands_capsule random_capsule(test_rng *r, const hands_bvh_info *info)
{
    v3 c = v3_make(test_rng_uniform(r, info->lo.x - 0.02, info->hi.x + 0.02),
                   test_rng_uniform(r, info->lo.y - 0.02, info->hi.y + 0.02),
                   test_rng_uniform(r, info->lo.z - 0.02, info->hi.z + 0.02));
    double z = test_rng_uniform(r, -1, 1), phi = test_rng_uniform(r, 0, 2 * HANDS_PI), rho = sqrt(1 - z * z);
    double half = test_rng_uniform(r, 0, 1) < 0.05 ? 0 : test_rng_uniform(r, 0, 0.02);
    v3 d = v3_make(rho * cos(phi) * half, rho * sin(phi) * half, z * half);
    hands_capsule cap = {v3_sub(c, d), v3_add(c, d), test_rng_uniform(r, 0.001, 0.012)};
    return cap;
}

/* The BVH query equals the brute-force loop: distance, case, closest or deepest points (and
 * so the normal) to 1e-9 m. Returns per-case counts in kinds[4]. */
static void compare_random(hands_mesh *m, int count, uint64_t seed, int kinds[4])
{
    hands_bvh *bvh = build(m);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    bf_mesh b = bf_make(m, info.solid);
    test_rng r;
    test_rng_seed(&r, seed);
    v3 dir = v3_normalize_or(v3_make(0.31, -0.77, 0.55), v3_make(0, 0, 1));
    memset(kinds, 0, 4 * sizeof(int));
    for (int i = 0; i < count; i++) {
        hands_capsule c = random_capsule(&r, &info);
        hands_capsule_result res;
        assert_int_equal(hands_mesh_capsule_query(bvh, &c, &res, NULL), HANDS_OK);
        check_invariants(&res);
        bf_capsule want = bf_capsule_query(&b, &c, dir);
        if (res.kind != want.kind || fabs(res.distance - want.distance) > 1e-9)
            print_error("capsule %d: kind %d vs %d, distance %.15g vs %.15g\n", i, res.kind, want.kind, res.distance,
                        want.distance);
        if (v3_dist(res.mesh_point, want.mesh) > 1e-9 || v3_dist(v3_madd(res.capsule_point, res.normal, c.radius), want.core) > 1e-9)
            print_error("capsule %d kind %d d %.15g sd %.15g: mesh %g %g %g vs %g %g %g; core %g %g %g vs %g %g %g; p0 %g %g %g p1 %g %g %g r %g\n", i, res.kind, res.distance, res.segment_distance,
                        res.mesh_point.x, res.mesh_point.y, res.mesh_point.z, want.mesh.x, want.mesh.y, want.mesh.z,
                        v3_madd(res.capsule_point, res.normal, c.radius).x, v3_madd(res.capsule_point, res.normal, c.radius).y, v3_madd(res.capsule_point, res.normal, c.radius).z,
                        want.core.x, want.core.y, want.core.z, c.p0.x, c.p0.y, c.p0.z, c.p1.x, c.p1.y, c.p1.z, c.radius);
        assert_int_equal(res.kind, want.kind);
        assert_near(res.distance, want.distance, 1e-9);
        assert_v3(res.mesh_point, want.mesh, 1e-9);
        assert_v3(v3_madd(res.capsule_point, res.normal, c.radius), want.core, 1e-9);
        /* the reported triangle holds the mesh point */
        v3 q;
        int f, t = res.triangle;
        const double *v = m->vertices;
        const int *tt = m->triangles + 3 * t;
        double d2 = hands__point_triangle(res.mesh_point, v3_make(v[3 * tt[0]], v[3 * tt[0] + 1], v[3 * tt[0] + 2]),
                                          v3_make(v[3 * tt[1]], v[3 * tt[1] + 1], v[3 * tt[1] + 2]),
                                          v3_make(v[3 * tt[2]], v[3 * tt[2] + 1], v[3 * tt[2] + 2]), &q, &f);
        assert_true(d2 < 1e-18);
        kinds[res.kind]++;
    }
    bf_free(&b);
    hands_bvh_destroy(bvh);
}

/* A bunny-sized lumpy blob: 0.15 m across, 24,300 triangles, dents and noise. */
static void test_random_blob(void **state)
{
    (void)state;
    hands_mesh *m = meshgen_blob(45, 0.075, 0.12, 0.01);
    assert_int_equal(m->triangle_count, 24300);
    int kinds[4];
    compare_random(m, RANDOM_CAPSULES, 21, kinds);
    printf("blob: outside %d surface %d crossing %d inside %d\n", kinds[0], kinds[1], kinds[2], kinds[3]);
    assert_true(kinds[HANDS_CAPSULE_OUTSIDE] > RANDOM_CAPSULES / 10);
    assert_true(kinds[HANDS_CAPSULE_CROSSING] > RANDOM_CAPSULES / 50);
    assert_true(kinds[HANDS_CAPSULE_INSIDE] > RANDOM_CAPSULES / 10);
    hands_mesh_destroy(m);
}

/* The MuJoCo sample mug (centimetres, Y up, 24,544 triangles) through hands_mesh_import. */
static void test_random_mug(void **state)
{
    (void)state;
    hands_import_options o = hands_import_options_defaults();
    o.units = HANDS_UNIT_CM, o.up = HANDS_UP_Y;
    hands_mesh *m = NULL;
    hands_error e;
    if (hands_mesh_import("/usr/share/mujoco/model/mug/mug.obj", &o, &m, NULL, &e) != HANDS_OK)
        fail_msg("%s (is libmujoco-samples installed?)", e.message);
    assert_int_equal(m->triangle_count, 24544);
    int kinds[4];
    compare_random(m, RANDOM_CAPSULES, 22, kinds);
    printf("mug: outside %d surface %d crossing %d inside %d\n", kinds[0], kinds[1], kinds[2], kinds[3]);
    assert_true(kinds[HANDS_CAPSULE_OUTSIDE] > RANDOM_CAPSULES / 10);
    assert_true(kinds[HANDS_CAPSULE_CROSSING] > RANDOM_CAPSULES / 50);
    hands_mesh_destroy(m);
}

/* A torus (genus one, saddle vertices) and a box with one face missing (not solid). */
static void test_random_torus_and_open_box(void **state)
{
    (void)state;
    int kinds[4];
    hands_mesh *m = meshgen_torus(0.05, 0.015, 96, 32);
    compare_random(m, RANDOM_CAPSULES / 5, 23, kinds);
    assert_true(kinds[HANDS_CAPSULE_CROSSING] > 0 && kinds[HANDS_CAPSULE_INSIDE] > 0);
    hands_mesh_destroy(m);
    double h[3] = {0.04, 0.03, 0.02}, c[3] = {0.01, 0, 0};
    m = meshgen_box(h, c, 6);
    m->triangle_count -= 6 * 6 * 2; /* drop the last face */
    compare_random(m, RANDOM_CAPSULES / 5, 25, kinds);
    assert_int_equal(kinds[HANDS_CAPSULE_INSIDE] + kinds[HANDS_CAPSULE_CROSSING], 0);
    assert_true(kinds[HANDS_CAPSULE_SURFACE] > 0);
    hands_mesh_destroy(m);
}

/* Two threads query one index at once and get the answers a single thread gets. */
typedef struct job {
    const hands_bvh *bvh;
    const hands_capsule *caps;
    hands_capsule_result *out;
    int n;
} job;

static void *run_job(void *arg)
{
    job *j = arg;
    for (int i = 0; i < j->n; i++)
        hands_mesh_capsule_query(j->bvh, &j->caps[i], &j->out[i], NULL);
    return NULL;
}

static void test_two_threads(void **state)
{
    (void)state;
    enum { N = 3000 };
    hands_mesh *m = meshgen_blob(30, 0.075, 0.12, 0.01);
    hands_bvh *bvh = build(m);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    static hands_capsule caps[N];
    static hands_capsule_result ref[N], out[2][N];
    test_rng r;
    test_rng_seed(&r, 31);
    for (int i = 0; i < N; i++)
        caps[i] = random_capsule(&r, &info);
    job single = {bvh, caps, ref, N};
    run_job(&single);
    job jobs[2] = {{bvh, caps, out[0], N}, {bvh, caps, out[1], N}};
    pthread_t th[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&th[k], NULL, run_job, &jobs[k]), 0);
    for (int k = 0; k < 2; k++)
        pthread_join(th[k], NULL);
    for (int k = 0; k < 2; k++)
        assert_memory_equal(out[k], ref, sizeof ref);
    hands_bvh_destroy(bvh);
    hands_mesh_destroy(m);
}

/* Queries allocate nothing (the index's build does: the counter is live). */
static void test_no_allocation(void **state)
{
    (void)state;
    long before = test_allocations();
    hands_bvh *bvh = cube_bvh();
    if (before >= 0)
        assert_true(test_allocations() > before);
    test_rng r;
    test_rng_seed(&r, 99);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    double sum = 0;
    assert_no_allocation({
        for (int i = 0; i < 2000; i++) {
            hands_capsule c = {test_rng_point(&r, info.lo, info.hi, 0.02), test_rng_point(&r, info.lo, info.hi, 0.02),
                               0.005};
            hands_capsule_result out;
            assert_int_equal(hands_mesh_capsule_query(bvh, &c, &out, NULL), HANDS_OK);
            sum += out.distance;
        }
    });
    assert_true(isfinite(sum));
    hands_bvh_destroy(bvh);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cube_cases),
        cmocka_unit_test(test_continuity),
        cmocka_unit_test(test_open_surface),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_random_blob),
        cmocka_unit_test(test_random_mug),
        cmocka_unit_test(test_random_torus_and_open_box),
        cmocka_unit_test(test_two_threads),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
