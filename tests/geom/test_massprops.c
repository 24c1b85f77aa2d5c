/* Mass properties against closed forms: boxes (exact), regular prisms (exact) converging to the
 * cylinder, UV spheres converging to the sphere, rigid motions, hulls of open meshes. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hands/mesh.h"

#define PI 3.14159265358979323846

/* A growable vertex / triangle list for the generators (capacities double). */
typedef struct builder {
    double *v;
    int *t;
    int nv, nt, cap_v, cap_t;
} builder;

static int add_v(builder *b, double x, double y, double z)
{
    if (b->nv == b->cap_v) {
        b->cap_v = b->cap_v ? 2 * b->cap_v : 64;
        b->v = realloc(b->v, sizeof(double) * 3 * (size_t)b->cap_v);
    }
    b->v[3 * b->nv] = x;
    b->v[3 * b->nv + 1] = y;
    b->v[3 * b->nv + 2] = z;
    return b->nv++;
}

static void add_t(builder *b, int i, int j, int k)
{
    if (b->nt == b->cap_t) {
        b->cap_t = b->cap_t ? 2 * b->cap_t : 64;
        b->t = realloc(b->t, sizeof(int) * 3 * (size_t)b->cap_t);
    }
    b->t[3 * b->nt] = i;
    b->t[3 * b->nt + 1] = j;
    b->t[3 * b->nt + 2] = k;
    b->nt++;
}

static hands_mesh *build(builder *b)
{
    hands_mesh *m;
    assert_int_equal(hands_mesh_create(b->nv, b->v, b->nt, b->t, &m, NULL), HANDS_OK);
    free(b->v);
    free(b->t);
    memset(b, 0, sizeof *b);
    return m;
}

/* Box [0,a] x [0,b] x [0,c], counter-clockwise from outside; skip_top leaves z = c open. */
static void box(builder *bl, double a, double b, double c, int skip_top)
{
    int base = bl->nv;
    for (int i = 0; i < 8; i++)
        add_v(bl, (i >> 2 & 1) * a, (i >> 1 & 1) * b, (i & 1) * c);
    static const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (int q = 0; q < (skip_top ? 5 : 6); q++) {
        const int *f = quads[q];
        add_t(bl, base + f[0], base + f[1], base + f[2]);
        add_t(bl, base + f[0], base + f[2], base + f[3]);
    }
}

/* Regular n-gon prism of circumradius r from z = 0 to z = h. */
static hands_mesh *prism(int n, double r, double h)
{
    builder b = {0};
    int cb = add_v(&b, 0, 0, 0), ct = add_v(&b, 0, 0, h);
    for (int j = 0; j < n; j++) {
        double a = 2 * PI * j / n;
        add_v(&b, r * cos(a), r * sin(a), 0);
        add_v(&b, r * cos(a), r * sin(a), h);
    }
    for (int j = 0; j < n; j++) {
        int b0 = 2 + 2 * j, t0 = b0 + 1, b1 = 2 + 2 * ((j + 1) % n), t1 = b1 + 1;
        add_t(&b, b0, b1, t1);
        add_t(&b, b0, t1, t0);
        add_t(&b, cb, b1, b0);
        add_t(&b, ct, t0, t1);
    }
    return build(&b);
}

/* UV sphere of radius r at the origin with nlat bands and 2 nlat segments. */
static hands_mesh *uv_sphere(int nlat, double r)
{
    builder b = {0};
    int nlon = 2 * nlat;
    int north = add_v(&b, 0, 0, r);
    for (int i = 1; i < nlat; i++)
        for (int j = 0; j < nlon; j++) {
            double th = PI * i / nlat, ph = 2 * PI * j / nlon;
            add_v(&b, r * sin(th) * cos(ph), r * sin(th) * sin(ph), r * cos(th));
        }
    int south = add_v(&b, 0, 0, -r);
#define RING(i, j) (1 + ((i) - 1) * nlon + ((j) % nlon))
    for (int j = 0; j < nlon; j++) {
        add_t(&b, north, RING(1, j), RING(1, j + 1));
        add_t(&b, RING(nlat - 1, j), south, RING(nlat - 1, j + 1));
        for (int i = 1; i + 1 < nlat; i++) {
            add_t(&b, RING(i, j), RING(i + 1, j), RING(i + 1, j + 1));
            add_t(&b, RING(i, j), RING(i + 1, j + 1), RING(i, j + 1));
        }
    }
#undef RING
    return build(&b);
}

static hands_mass_properties props(const hands_mesh *m, const hands_mass_options *o)
{
    hands_mass_properties p;
    hands_error e;
    if (hands_mesh_mass_properties(m, o, &p, &e) != HANDS_OK)
        fail_msg("mass properties failed: %s", e.message);
    return p;
}

static void test_box_is_exact(void **state)
{
    (void)state;
    builder b = {0};
    double a = 0.3, bb = 0.2, c = 0.1, rho = 750;
    box(&b, a, bb, c, 0);
    hands_mesh *m = build(&b);
    hands_mass_options o = hands_mass_options_defaults();
    o.density = rho;
    hands_mass_properties p = props(m, &o);
    double V = a * bb * c, M = rho * V;
    assert_int_equal(p.source, HANDS_MASS_SOURCE_MESH);
    assert_near(p.volume, V, 1e-12 * V);
    assert_near(p.mass, M, 1e-12 * M);
    assert_near(p.center_of_mass.x, a / 2, 1e-12);
    assert_near(p.center_of_mass.y, bb / 2, 1e-12);
    assert_near(p.center_of_mass.z, c / 2, 1e-12);
    double I[3] = {M * (bb * bb + c * c) / 12, M * (a * a + c * c) / 12, M * (a * a + bb * bb) / 12};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            assert_near(p.inertia[i][j], i == j ? I[i] : 0.0, 1e-12 * I[0]);
    hands_mesh_destroy(m);
}

/* The solid check works on moments normalised by their trace: at 1e30 m the raw minors
 * (products of size^5 moments, off-diagonal ones included) overflow to inf - inf and called a
 * plain tetrahedron self-intersecting. */
static void test_huge_tetrahedron_is_still_a_solid(void **state)
{
    (void)state;
    for (double s = 1e-6; s <= 1e36; s *= 1e6) {
        builder b = {0};
        add_v(&b, 0, 0, 0), add_v(&b, s, 0, 0), add_v(&b, 0, s, 0), add_v(&b, 0, 0, s);
        add_t(&b, 0, 2, 1), add_t(&b, 0, 1, 3), add_t(&b, 0, 3, 2), add_t(&b, 1, 2, 3);
        hands_mesh *m = build(&b);
        hands_mass_properties p = props(m, NULL);
        double V = s * s * s / 6;
        assert_int_equal(p.source, HANDS_MASS_SOURCE_MESH);
        assert_near(p.volume, V, 1e-12 * V);
        assert_near(p.center_of_mass.x, s / 4, 1e-12 * s);
        hands_mesh_destroy(m);
    }
}

static void test_prism_exact_and_cylinder_limit(void **state)
{
    (void)state;
    double r = 0.04, h = 0.1, rho = 1000;
    double cyl_V = PI * r * r * h, prev_err = INFINITY;
    for (int n = 8; n <= 512; n *= 4) {
        hands_mesh *m = prism(n, r, h);
        hands_mass_properties p = props(m, NULL);
        /* the n-gon prism in closed form: area n/2 r^2 sin(2 pi / n), polar moment of area
         * per unit area r^2 (2 + cos(2 pi / n)) / 6 (sum of the n isosceles triangles) */
        double al = 2 * PI / n, V = 0.5 * n * r * r * sin(al) * h, M = rho * V;
        double izz = M * r * r * (2 + cos(al)) / 6, ixx = M * (r * r * (2 + cos(al)) / 12 + h * h / 12);
        assert_near(p.volume, V, 1e-12 * V);
        assert_near(p.inertia[2][2], izz, 1e-12 * izz);
        assert_near(p.inertia[0][0], ixx, 1e-12 * ixx);
        assert_near(p.inertia[1][1], ixx, 1e-12 * ixx);
        assert_near(p.inertia[0][1], 0, 1e-12 * ixx);
        assert_near(p.center_of_mass.z, h / 2, 1e-12);
        /* and the cylinder as n grows: the error shrinks like 1/n^2 */
        double cyl_M = rho * cyl_V, err = fabs(p.inertia[2][2] - cyl_M * r * r / 2) / (cyl_M * r * r / 2);
        assert_true(err < prev_err / 10);
        assert_true(fabs(p.volume - cyl_V) / cyl_V < 2 * PI * PI / (3.0 * n * n) * 1.01);
        prev_err = err;
        hands_mesh_destroy(m);
    }
    assert_true(prev_err < 1e-4);
}

static void test_sphere_converges(void **state)
{
    (void)state;
    double r = 0.05, rho = 1000, V = 4.0 / 3.0 * PI * r * r * r, I = 0.4 * rho * V * r * r;
    double prev_v = INFINITY, prev_i = INFINITY;
    for (int nlat = 8; nlat <= 128; nlat *= 2) {
        hands_mesh *m = uv_sphere(nlat, r);
        hands_mass_properties p = props(m, NULL);
        double ev = fabs(p.volume - V) / V, ei = fabs(p.inertia[0][0] - I) / I;
        assert_true(p.volume < V); /* inscribed */
        assert_true(ev < prev_v && ei < prev_i);
        assert_near(p.inertia[0][0], p.inertia[1][1], 1e-3 * I);
        assert_near(p.center_of_mass.z, 0, 1e-12);
        prev_v = ev;
        prev_i = ei;
        hands_mesh_destroy(m);
    }
    assert_true(prev_v < 1e-3 && prev_i < 2e-3);
}

static void test_rigid_motion_rotates_inertia(void **state)
{
    (void)state;
    builder b = {0};
    double a = 0.3, bb = 0.2, c = 0.1;
    box(&b, a, bb, c, 0);
    /* rotation by 0.7 rad about the unit axis (1, 2, 2) / 3, then a translation */
    double ux = 1 / 3.0, uy = 2 / 3.0, uz = 2 / 3.0, th = 0.7, C = cos(th), S = sin(th);
    double R[3][3] = {{C + ux * ux * (1 - C), ux * uy * (1 - C) - uz * S, ux * uz * (1 - C) + uy * S},
                      {uy * ux * (1 - C) + uz * S, C + uy * uy * (1 - C), uy * uz * (1 - C) - ux * S},
                      {uz * ux * (1 - C) - uy * S, uz * uy * (1 - C) + ux * S, C + uz * uz * (1 - C)}};
    double t[3] = {1.5, -2.0, 0.25};
    for (int i = 0; i < b.nv; i++) {
        double *p = b.v + 3 * i, q[3];
        for (int k = 0; k < 3; k++)
            q[k] = R[k][0] * p[0] + R[k][1] * p[1] + R[k][2] * p[2] + t[k];
        memcpy(p, q, sizeof q);
    }
    hands_mesh *m = build(&b);
    hands_mass_properties p = props(m, NULL);
    double M = 1000 * a * bb * c, D[3] = {M * (bb * bb + c * c) / 12, M * (a * a + c * c) / 12, M * (a * a + bb * bb) / 12};
    double com[3] = {a / 2, bb / 2, c / 2};
    for (int i = 0; i < 3; i++) {
        double want = R[i][0] * com[0] + R[i][1] * com[1] + R[i][2] * com[2] + t[i];
        double got = i == 0 ? p.center_of_mass.x : i == 1 ? p.center_of_mass.y : p.center_of_mass.z;
        assert_near(got, want, 1e-12);
        for (int j = 0; j < 3; j++) {
            double rir = 0; /* (R D R^T)_ij */
            for (int k = 0; k < 3; k++)
                rir += R[i][k] * D[k] * R[j][k];
            assert_near(p.inertia[i][j], rir, 1e-11 * D[0]);
        }
    }
    hands_mesh_destroy(m);
}

static void test_inward_winding_and_given_mass(void **state)
{
    (void)state;
    builder b = {0};
    box(&b, 1, 2, 3, 0);
    for (int i = 0; i < b.nt; i++) { /* every triangle reversed: the same solid */
        int tmp = b.t[3 * i + 1];
        b.t[3 * i + 1] = b.t[3 * i + 2];
        b.t[3 * i + 2] = tmp;
    }
    hands_mesh *m = build(&b);
    hands_mass_options o = hands_mass_options_defaults();
    o.mass = 2.0;
    hands_mass_properties p = props(m, &o);
    assert_near(p.volume, 6, 1e-12);
    assert_near(p.mass, 2, 1e-12);
    assert_near(p.density, 2.0 / 6.0, 1e-12);
    assert_near(p.inertia[2][2], 2.0 * (1 + 4) / 12, 1e-12);
    hands_mesh_destroy(m);
}

static void test_cavity_subtracts(void **state)
{
    (void)state;
    /* a 2 m cube with a 1 m cubic cavity in its middle (the inner shell wound inward) */
    builder b = {0};
    box(&b, 2, 2, 2, 0);
    int first = b.nv, tri0 = b.nt;
    box(&b, 1, 1, 1, 0);
    for (int i = first; i < b.nv; i++)
        for (int k = 0; k < 3; k++)
            b.v[3 * i + k] += 0.5;
    for (int i = tri0; i < b.nt; i++) {
        int tmp = b.t[3 * i + 1];
        b.t[3 * i + 1] = b.t[3 * i + 2];
        b.t[3 * i + 2] = tmp;
    }
    hands_mesh *m = build(&b);
    hands_mass_properties p = props(m, NULL);
    assert_near(p.volume, 7, 1e-12);
    double I = 1000 * (8 * (4 + 4) / 12.0 - 1 * (1 + 1) / 12.0);
    assert_near(p.inertia[0][0], I, 1e-9);
    assert_near(p.center_of_mass.x, 1, 1e-12);
    hands_mesh_destroy(m);
}

static void test_open_mesh_uses_hull(void **state)
{
    (void)state;
    builder b = {0};
    box(&b, 0.3, 0.2, 0.1, 1); /* no lid */
    hands_mesh *m = build(&b);
    hands_mass_properties p = props(m, NULL);
    assert_int_equal(p.source, HANDS_MASS_SOURCE_CONVEX_HULL);
    assert_string_equal(hands_mass_source_name(p.source), "convex-hull");
    double V = 0.3 * 0.2 * 0.1, M = 1000 * V;
    assert_near(p.volume, V, 1e-12);
    assert_near(p.center_of_mass.z, 0.05, 1e-12);
    assert_near(p.inertia[2][2], M * (0.09 + 0.04) / 12, 1e-12 * M);
    hands_mesh_destroy(m);

    /* a closed mesh may ask for its hull too: an L-shaped solid grows to its hull */
    box(&b, 1, 1, 1, 0);
    m = build(&b);
    hands_mass_options o = hands_mass_options_defaults();
    o.force_hull = true;
    p = props(m, &o);
    assert_int_equal(p.source, HANDS_MASS_SOURCE_CONVEX_HULL);
    assert_near(p.volume, 1, 1e-12);
    hands_mesh_destroy(m);
}

static void test_self_intersecting_uses_hull(void **state)
{
    (void)state;
    /* a unit cube with corner (0, 0, 0) pulled up to (0, 0, 5): still closed and consistently
     * wound, but two of its quads fold over into bow ties and the surface crosses itself,
     * which the divergence theorem would turn into a negative moment of inertia */
    builder b = {0};
    box(&b, 1, 1, 1, 0);
    b.v[2] = 5;
    hands_mesh *m = build(&b);
    hands_mesh_topology t;
    assert_int_equal(hands_mesh_topology_compute(m, &t, NULL), HANDS_OK);
    assert_true(t.watertight);
    hands_mass_properties p = props(m, NULL);
    assert_int_equal(p.source, HANDS_MASS_SOURCE_CONVEX_HULL);
    assert_non_null(strstr(p.reason, "passes through itself"));
    /* its hull, facet by facet (volume = 1/3 sum of area x signed plane offset): x = 1 and
     * y = 1 squares (1 each), the planes 4x + z = 5 and 4y + z = 5 through the apex (triangles
     * of area sqrt(17)/2 at offset 5/sqrt(17): 2.5 each), the corner cut x + y + z = 1
     * (area sqrt(3)/2 at offset -1/sqrt(3): -0.5), and the facets in z = 0, x = 0, y = 0
     * (offset 0): 6.5 / 3 */
    assert_near(p.volume, 13.0 / 6.0, 1e-12);
    for (int i = 0; i < 3; i++)
        assert_true(p.inertia[i][i] > 0);
    hands_mesh_destroy(m);
}

static void test_flat_and_bad_options_fail(void **state)
{
    (void)state;
    hands_error e;
    hands_mass_properties p;
    /* a square with both sides: closed, but no volume */
    const double v[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const int t[] = {0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2};
    hands_mesh *m;
    assert_int_equal(hands_mesh_create(4, v, 4, t, &m, NULL), HANDS_OK);
    assert_int_equal(hands_mesh_mass_properties(m, NULL, &p, &e), HANDS_ERR_BAD_MESH);
    assert_non_null(strstr(e.message, "no volume"));
    hands_mesh_destroy(m);
    assert_int_equal(hands_mesh_create(3, v, 1, t, &m, NULL), HANDS_OK);
    assert_int_equal(hands_mesh_mass_properties(m, NULL, &p, &e), HANDS_ERR_BAD_MESH);
    hands_mesh_destroy(m);

    builder b = {0};
    box(&b, 1, 1, 1, 0);
    m = build(&b);
    hands_mass_options o = hands_mass_options_defaults();
    assert_near(o.density, 1000, 0);
    o.density = 0;
    assert_int_equal(hands_mesh_mass_properties(m, &o, &p, &e), HANDS_ERR_INVALID_ARGUMENT);
    o.density = NAN;
    assert_int_equal(hands_mesh_mass_properties(m, &o, &p, &e), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_mass_options_defaults();
    o.mass = -1;
    assert_int_equal(hands_mesh_mass_properties(m, &o, &p, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_mesh_mass_properties(NULL, NULL, &p, &e), HANDS_ERR_INVALID_ARGUMENT);
    hands_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_box_is_exact),
        cmocka_unit_test(test_huge_tetrahedron_is_still_a_solid),
        cmocka_unit_test(test_prism_exact_and_cylinder_limit),
        cmocka_unit_test(test_sphere_converges),
        cmocka_unit_test(test_rigid_motion_rotates_inertia),
        cmocka_unit_test(test_inward_winding_and_given_mass),
        cmocka_unit_test(test_cavity_subtracts),
        cmocka_unit_test(test_open_mesh_uses_hull),
        cmocka_unit_test(test_self_intersecting_uses_hull),
        cmocka_unit_test(test_flat_and_bad_options_fail),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
