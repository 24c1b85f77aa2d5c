#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "core/vecmath.h"
#include "grasp/fit.h"

#define MAXP 4096

typedef struct cloud_buf {
    v3 hull[MAXP], surface[MAXP];
    double scratch[6 * MAXP];
    fit_cloud c;
} cloud_buf;

/* A cloud of the vertices of p's fine triangulation (all on its surface). */
static void make_cloud(cloud_buf *b, const hands_primitive *p)
{
    hands_mesh *m = NULL;
    assert_int_equal(hands_primitive_mesh(p, 40, &m, NULL), HANDS_OK);
    assert_true(m->vertex_count <= MAXP);
    double *pts = m->vertices;
    v3 all[MAXP];
    for (int i = 0; i < m->vertex_count; i++)
        all[i] = v3_make(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]);
    int nh = fit__hull(all, m->vertex_count, b->hull, NULL, NULL, NULL);
    assert_true(nh > 0);
    fit__shuffle(b->hull, nh, sizeof(v3), 1);
    memcpy(b->surface, all, sizeof(v3) * (size_t)m->vertex_count);
    fit__shuffle(b->surface, m->vertex_count, sizeof(v3), 2);
    memset(&b->c, 0, sizeof b->c);
    b->c.hull = b->hull, b->c.n = nh, b->c.surface = b->surface, b->c.ns = m->vertex_count;
    b->c.scratch = b->scratch;
    assert_true(fit__principal_axes(pts, m->vertex_count, &b->c.centroid, b->c.ev, &b->c.axes));
    hands_mesh_destroy(m);
}

static cloud_buf buf; /* large: not on the stack */

static const hands_primitive shapes[] = {
    {HANDS_PRIMITIVE_BLOCK, {0.12, 0.05, 0.03}, {{0.8, 0.3, -0.4, 0.2}, {0.1, 0.2, 0.3}}},
    {HANDS_PRIMITIVE_SPHERE, {0.05, 0, 0}, {{1, 0, 0, 0}, {0, 0, 0.05}}},
    {HANDS_PRIMITIVE_CYLINDER, {0.03, 0.12, 0}, {{0.6, 0.0, 0.8, 0.0}, {0.1, 0, 0}}},
    {HANDS_PRIMITIVE_CONE, {0.05, 0.08, 0}, {{0.5, 0.5, 0.5, 0.5}, {0, 0.1, 0}}},
    {HANDS_PRIMITIVE_TORUS, {0.06, 0.02, 0}, {{0.9, 0.1, 0.3, 0.2}, {0, 0, 0.1}}},
};

static hands_primitive posed(int k)
{
    hands_primitive p = shapes[k];
    p.pose.rot = quat_normalize(p.pose.rot);
    return p;
}

/* The vertices of each primitive's own triangulation give that primitive back. */
static void test_circumscribe_recovers_each_type(void **state)
{
    (void)state;
    for (int k = 0; k < HANDS_PRIMITIVE_COUNT; k++) {
        hands_primitive truth = posed(k), fit;
        make_cloud(&buf, &truth);
        double v = fit__circumscribe(&buf.c, truth.type, &fit);
        assert_int_equal(fit.type, truth.type);
        assert_near(v, hands_primitive_volume(&fit), 1e-15);
        double a[3], b[3];
        memcpy(a, truth.dims, sizeof a);
        memcpy(b, fit.dims, sizeof b);
        if (k == 0) { /* block edges in any order */
            for (int i = 0; i < 3; i++)
                for (int j = i + 1; j < 3; j++) {
                    if (a[j] < a[i]) { double t = a[i]; a[i] = a[j]; a[j] = t; }
                    if (b[j] < b[i]) { double t = b[i]; b[i] = b[j]; b[j] = t; }
                }
        }
        for (int i = 0; i < hands_primitive_attribute_count(truth.type); i++)
            assert_near(b[i], a[i], 2e-3 * a[i]);
        assert_near(v3_dist(fit.pose.pos, truth.pose.pos), 0, 1e-3 * 0.1);
        /* circumscribing: every point inside (up to rounding) */
        hands_primitive loose = fit;
        for (int i = 0; i < 3; i++)
            loose.dims[i] *= 1 + 1e-9;
        const v3 *pts = k == 4 ? buf.c.surface : buf.c.hull;
        int n = k == 4 ? buf.c.ns : buf.c.n;
        for (int i = 0; i < n; i++)
            assert_true(hands_primitive_contains(&loose, pts[i]));
    }
}

/* In its own pose each type's attributes follow; a grown cloud grows the fit. */
static void test_circumscribe_in_pose(void **state)
{
    (void)state;
    for (int k = 0; k < HANDS_PRIMITIVE_COUNT; k++) {
        hands_primitive truth = posed(k), fit;
        make_cloud(&buf, &truth);
        fit__circumscribe_in_pose(&buf.c, truth.type, truth.pose, &fit);
        for (int i = 0; i < hands_primitive_attribute_count(truth.type); i++)
            assert_near(fit.dims[i], truth.dims[i], 2e-3 * truth.dims[i]);
        assert_memory_equal(&fit.pose, &truth.pose, sizeof fit.pose);
        buf.c.grow = 0.001;
        fit__circumscribe_in_pose(&buf.c, truth.type, truth.pose, &fit);
        assert_true(fit.dims[truth.type == HANDS_PRIMITIVE_TORUS ? 1 : 0] > truth.dims[truth.type == HANDS_PRIMITIVE_TORUS ? 1 : 0] + 0.0009);
    }
}

/* A random cloud: every type's fit holds every point, and no small turn of the fit's frame
 * gives a smaller circumscribing block. */
static void test_random_cloud(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 11);
    v3 pts[300];
    for (int i = 0; i < 300; i++)
        pts[i] = v3_make(test_rng_uniform(&r, -0.1, 0.1), test_rng_uniform(&r, -0.04, 0.04), test_rng_uniform(&r, -0.02, 0.02));
    memset(&buf.c, 0, sizeof buf.c);
    int nh = fit__hull(pts, 300, buf.hull, NULL, NULL, NULL);
    fit__shuffle(buf.hull, nh, sizeof(v3), 3);
    memcpy(buf.surface, pts, sizeof pts);
    buf.c.hull = buf.hull, buf.c.n = nh, buf.c.surface = buf.surface, buf.c.ns = 300, buf.c.scratch = buf.scratch;
    fit__principal_axes((const double *)pts, 300, &buf.c.centroid, buf.c.ev, &buf.c.axes);
    for (int t = 0; t < HANDS_PRIMITIVE_COUNT; t++) {
        hands_primitive fit;
        fit__circumscribe(&buf.c, (hands_primitive_type)t, &fit);
        for (int i = 0; i < 3; i++)
            fit.dims[i] *= 1 + 1e-9;
        for (int i = 0; i < 300; i++)
            assert_true(hands_primitive_contains(&fit, pts[i]));
    }
    hands_primitive blk;
    double v = fit__circumscribe(&buf.c, HANDS_PRIMITIVE_BLOCK, &blk);
    static const v3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int k = 0; k < 3; k++)
        for (int s = -1; s <= 1; s += 2) {
            hands_transform pose = blk.pose;
            pose.rot = quat_normalize(quat_mul(pose.rot, quat_from_axis_angle(e[k], s * 0.02)));
            pose.pos = v3_make(0, 0, 0);
            hands_primitive turned;
            /* the tight box in the turned frame, centred on the origin (an upper bound) */
            fit__circumscribe_in_pose(&buf.c, HANDS_PRIMITIVE_BLOCK, pose, &turned);
            double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
            for (int i = 0; i < nh; i++)
                for (int a = 0; a < 3; a++) {
                    double d = v3_dot(buf.hull[i], quat_rotate(pose.rot, e[a]));
                    lo[a] = fmin(lo[a], d), hi[a] = fmax(hi[a], d);
                }
            assert_true((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]) >= v * (1 - 1e-6));
        }
}

static void test_count_inside_agrees_with_contains(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 12);
    static double pts[3 * 20000];
    for (int k = 0; k < HANDS_PRIMITIVE_COUNT; k++) {
        hands_primitive p = posed(k);
        for (int i = 0; i < 3 * 20000; i++) /* a 20 cm box around the primitive */
            pts[i] = v3_get(p.pose.pos, i % 3) + test_rng_uniform(&r, -0.1, 0.1);
        int expect = 0;
        for (int i = 0; i < 20000; i++)
            expect += hands_primitive_contains(&p, v3_make(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]));
        assert_true(expect > 10);
        assert_int_equal(fit__count_inside(&p, pts, 20000, 3), expect);
    }
}

/* ---- torus arcs ---- */

/* Points on the tube of a torus (R 5 cm, r 1.2 cm, tilted) over the angles [a0, a0 + A] about
 * its axis (61 x 16 of them), and the cloud of them in buf. */
static int arc_cloud(hands_primitive *truth, double a0, double A, v3 *pts)
{
    *truth = (hands_primitive){HANDS_PRIMITIVE_TORUS, {0.05, 0.012, 0},
                               xform_make(quat_normalize(quat_make(0.9, 0.1, 0.3, 0.2)), v3_make(0, 0, 0.1))};
    bool whole = A >= 2 * HANDS_PI;
    int n = 0;
    for (int i = 0; i <= 60; i++)
        for (int j = 0; j < 16; j++) {
            double phi = a0 + A * i / (whole ? 61 : 60), psi = 2 * HANDS_PI * j / 16, rho = 0.05 + 0.012 * cos(psi);
            pts[n++] = xform_apply(truth->pose, v3_make(rho * cos(phi), rho * sin(phi), 0.012 * sin(psi)));
        }
    memset(&buf.c, 0, sizeof buf.c);
    int nh = fit__hull(pts, n, buf.hull, NULL, NULL, NULL);
    assert_true(nh > 0);
    fit__shuffle(buf.hull, nh, sizeof(v3), 1);
    memcpy(buf.surface, pts, sizeof(v3) * (size_t)n);
    fit__shuffle(buf.surface, n, sizeof(v3), 2);
    buf.c.hull = buf.hull, buf.c.n = nh, buf.c.surface = buf.surface, buf.c.ns = n, buf.c.scratch = buf.scratch;
    assert_true(fit__principal_axes((const double *)pts, n, &buf.c.centroid, buf.c.ev, &buf.c.axes));
    return n;
}

/* Arcs of 180 and 200 degrees and a whole ring come back: ring and tube radii, the axis, the
 * centre, the extent (2 pi less the gap between the end points) and its middle direction; every
 * point lies in the arc, whose volume is pi R r^2 arc. */
static void test_torus_arc_recovers_an_arc(void **state)
{
    (void)state;
    static v3 pts[61 * 16];
    const double extents[3] = {HANDS_PI, 200 * HANDS_PI / 180, 2 * HANDS_PI}, a0 = 0.7;
    for (int t = 0; t < 3; t++) {
        hands_primitive truth, start, fit;
        double A = extents[t], arc;
        int n = arc_cloud(&truth, a0, A, pts);
        fit__circumscribe(&buf.c, HANDS_PRIMITIVE_TORUS, &start);
        double v = fit__circumscribe_torus_arc(&buf.c, &start, &fit, &arc);
        print_message("arc %.1f deg: R %.5f r %.5f arc %.4f (start R %.5f r %.5f)\n", A * 180 / HANDS_PI, fit.dims[0],
                      fit.dims[1], arc, start.dims[0], start.dims[1]);
        assert_int_equal(fit.type, HANDS_PRIMITIVE_TORUS);
        assert_near(fit.dims[0], 0.05, 0.05 * 0.01);
        assert_near(fit.dims[1], 0.012, 0.012 * 0.01);
        assert_near(arc, A, A * 0.01);
        assert_near(v, HANDS_PI * fit.dims[0] * fit.dims[1] * fit.dims[1] * arc, 1e-15);
        v3 za = quat_rotate(truth.pose.rot, v3_make(0, 0, 1)), zb = quat_rotate(fit.pose.rot, v3_make(0, 0, 1));
        assert_true(fabs(v3_dot(za, zb)) > cos(0.5 * HANDS_PI / 180));
        assert_near(v3_dist(fit.pose.pos, truth.pose.pos), 0, 0.0005);
        if (A < 2 * HANDS_PI) { /* local +x points to the middle of the arc */
            double m = a0 + 0.5 * A;
            v3 want = quat_rotate(truth.pose.rot, v3_make(cos(m), sin(m), 0));
            assert_true(v3_dot(want, quat_rotate(fit.pose.rot, v3_make(1, 0, 0))) > cos(HANDS_PI / 180));
        }
        hands_primitive loose = fit;
        loose.dims[1] *= 1 + 1e-9;
        assert_int_equal(fit__count_inside_arc(&loose, arc * (1 + 1e-9), (const double *)pts, n, 3), n);
        /* grown: the tube by the growth, each end by growth / R */
        buf.c.grow = 0.001;
        hands_primitive grown;
        double garc;
        fit__circumscribe(&buf.c, HANDS_PRIMITIVE_TORUS, &start); /* the start grown alike */
        fit__circumscribe_torus_arc(&buf.c, &start, &grown, &garc);
        assert_near(grown.dims[1], fit.dims[1] + 0.001, 1e-6);
        assert_near(garc, A < 2 * HANDS_PI ? arc + 2 * 0.001 / fit.dims[0] : 2 * HANDS_PI, 1e-6);
    }
}

/* Counting points in an arc agrees with the angle of each point's local coordinates. */
static void test_count_inside_arc_agrees_with_angles(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 13);
    static double pts[3 * 20000];
    hands_primitive p = posed(4);
    for (int i = 0; i < 3 * 20000; i++)
        pts[i] = v3_get(p.pose.pos, i % 3) + test_rng_uniform(&r, -0.1, 0.1);
    const double arcs[4] = {0.5, HANDS_PI, 5.0, 2 * HANDS_PI};
    for (int a = 0; a < 4; a++) {
        int expect = 0;
        for (int i = 0; i < 20000; i++) {
            v3 x = v3_make(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]), q = xform_apply(xform_inv(p.pose), x);
            expect += hands_primitive_contains(&p, x) && fabs(atan2(q.y, q.x)) <= 0.5 * arcs[a];
        }
        assert_true(expect > 10);
        assert_int_equal(fit__count_inside_arc(&p, arcs[a], pts, 20000, 3), expect);
    }
}

/* Counting a grid's cells inside a primitive (or a torus arc) agrees with testing each cell's
 * centre, the angle taken from its local coordinates. */
static void test_count_inside_cells_agrees_with_centres(void **state)
{
    (void)state;
    enum { NX = 30, NY = 28, NZ = 26 };
    static unsigned char mask[NX * NY * NZ];
    test_rng r;
    test_rng_seed(&r, 14);
    const double h = 0.008;
    for (int k = 0; k < HANDS_PRIMITIVE_COUNT; k++) {
        hands_primitive p = posed(k);
        /* the grid about it, off the exact ties a rational rotation would put centres on */
        v3 origin = v3_sub(p.pose.pos, v3_make(0.5 * NX * h + 1.23e-4, 0.5 * NY * h + 0.71e-4, 0.5 * NZ * h + 0.37e-4));
        int count = 0;
        for (int c = 0; c < NX * NY * NZ; c++)
            count += mask[c] = test_rng_uniform(&r, 0, 1) < 0.6;
        fit_cells s = {mask, count, {NX, NY, NZ}, origin, h};
        const double arcs[3] = {2 * HANDS_PI, 2.0, 4.5};
        for (int a = 0; a < (k == 4 ? 3 : 1); a++) {
            int expect = 0;
            for (int z = 0; z < NZ; z++)
                for (int y = 0; y < NY; y++)
                    for (int x = 0; x < NX; x++) {
                        if (!mask[(z * NY + y) * NX + x])
                            continue;
                        v3 w = v3_add(origin, v3_make((x + 0.5) * h, (y + 0.5) * h, (z + 0.5) * h));
                        v3 q = xform_apply(xform_inv(p.pose), w);
                        expect += hands_primitive_contains(&p, w) && (a == 0 || fabs(atan2(q.y, q.x)) <= 0.5 * arcs[a]);
                    }
            assert_true(expect > 10);
            assert_int_equal(fit__count_inside_cells(&p, arcs[a], &s), expect);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_circumscribe_recovers_each_type),
        cmocka_unit_test(test_circumscribe_in_pose),
        cmocka_unit_test(test_random_cloud),
        cmocka_unit_test(test_count_inside_agrees_with_contains),
        cmocka_unit_test(test_torus_arc_recovers_an_arc),
        cmocka_unit_test(test_count_inside_arc_agrees_with_angles),
        cmocka_unit_test(test_count_inside_cells_agrees_with_centres),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
