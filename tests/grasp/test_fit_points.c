#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "core/vecmath.h"
#include "grasp/fit.h"

/* Brute force: the smallest circle through 2 or 3 of the points that holds all of them. */
static double brute_circle(const double *xy, int n)
{
    double best = INFINITY;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            for (int k = j; k < n; k++) {
                double cx, cy, r2;
                const double *a = xy + 2 * i, *b = xy + 2 * j, *c = xy + 2 * k;
                if (k == j) { /* the pair's diameter circle */
                    cx = 0.5 * (a[0] + b[0]), cy = 0.5 * (a[1] + b[1]);
                } else {
                    double bx = b[0] - a[0], by = b[1] - a[1], qx = c[0] - a[0], qy = c[1] - a[1];
                    double d = 2 * (bx * qy - by * qx);
                    if (fabs(d) < 1e-15)
                        continue;
                    cx = a[0] + (qy * (bx * bx + by * by) - by * (qx * qx + qy * qy)) / d;
                    cy = a[1] + (bx * (qx * qx + qy * qy) - qx * (bx * bx + by * by)) / d;
                }
                r2 = (a[0] - cx) * (a[0] - cx) + (a[1] - cy) * (a[1] - cy);
                bool all = true;
                for (int m = 0; m < n && all; m++)
                    all = (xy[2 * m] - cx) * (xy[2 * m] - cx) + (xy[2 * m + 1] - cy) * (xy[2 * m + 1] - cy) <= r2 * (1 + 1e-9);
                if (all && r2 < best)
                    best = r2;
            }
    return sqrt(best);
}

static void test_min_circle_matches_brute_force(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 3);
    for (int trial = 0; trial < 20; trial++) {
        double xy[2 * 30];
        int n = 3 + trial;
        for (int i = 0; i < 2 * n; i++)
            xy[i] = test_rng_uniform(&r, -1, 1) * (i % 2 ? 0.3 : 1);
        double cx, cy, rad = fit__min_circle(xy, n, &cx, &cy);
        assert_near(rad, brute_circle(xy, n), 1e-9);
        for (int i = 0; i < n; i++)
            assert_true(hypot(xy[2 * i] - cx, xy[2 * i + 1] - cy) <= rad * (1 + 1e-9));
    }
    double line[8] = {0, 0, 1, 1, 3, 3, 2, 2}, cx, cy; /* collinear: the end points' circle */
    assert_near(fit__min_circle(line, 4, &cx, &cy), 1.5 * sqrt(2), 1e-12);
    assert_near(cx, 1.5, 1e-12);
}

static void test_min_sphere_contains_and_is_tight(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 4);
    for (int trial = 0; trial < 20; trial++) {
        v3 p[60];
        int n = 4 + 2 * trial;
        for (int i = 0; i < n; i++)
            p[i] = v3_make(test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -0.5, 0.5), test_rng_uniform(&r, -0.2, 0.2));
        v3 c;
        double rad = fit__min_sphere(p, n, &c);
        int on = 0;
        for (int i = 0; i < n; i++) {
            double d = v3_dist(p[i], c);
            assert_true(d <= rad * (1 + 1e-9));
            on += d >= rad * (1 - 1e-9);
        }
        assert_true(on >= 2); /* a smallest sphere touches at least two points */
        /* moving the centre anywhere a little never helps: no smaller sphere holds them */
        for (int k = 0; k < 26; k++) {
            v3 dir = v3_normalize_or(v3_make(k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1), v3_make(1, 0, 0));
            v3 q = v3_madd(c, dir, 1e-4);
            double m = 0;
            for (int i = 0; i < n; i++)
                m = fmax(m, v3_dist(p[i], q));
            assert_true(m >= rad - 1e-12);
        }
    }
    v3 sq[4] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, c; /* coplanar */
    assert_near(fit__min_sphere(sq, 4, &c), 1, 1e-12);
}

static void test_hull2d(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 5);
    double xy[2 * 200], copy[2 * 200], out[2 * 201];
    for (int i = 0; i < 200; i++) {
        double a = test_rng_uniform(&r, 0, 2 * HANDS_PI), rad = sqrt(test_rng_uniform(&r, 0, 1));
        xy[2 * i] = rad * cos(a), xy[2 * i + 1] = rad * sin(a);
    }
    memcpy(copy, xy, sizeof xy);
    int h = fit__hull2d(xy, 200, out);
    assert_true(h >= 3);
    /* counter-clockwise, convex, and every input point inside */
    for (int k = 0; k < h; k++) {
        const double *a = out + 2 * k, *b = out + 2 * ((k + 1) % h);
        for (int i = 0; i < 200; i++) {
            const double *p = copy + 2 * i;
            assert_true((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= -1e-12);
        }
    }
    double square[10] = {0, 0, 1, 0, 0.5, 0.5, 1, 1, 0, 1};
    assert_int_equal(fit__hull2d(square, 5, out), 4);
}

static void test_principal_axes(void **state)
{
    (void)state;
    v3 d = v3_normalize_or(v3_make(1, 2, -0.5), v3_make(1, 0, 0));
    double pts[3 * 101];
    for (int i = 0; i <= 100; i++) { /* a thin rod along d, a little wide along z */
        v3 q = v3_add(v3_scale(d, (i - 50) * 0.01), v3_make(0, 0, i % 2 ? 0.001 : -0.001));
        pts[3 * i] = q.x + 1, pts[3 * i + 1] = q.y, pts[3 * i + 2] = q.z;
    }
    v3 mean;
    double ev[3];
    m3 ax;
    assert_true(fit__principal_axes(pts, 101, &mean, ev, &ax));
    assert_near(mean.x, 1, 1e-12);
    assert_true(ev[0] <= ev[1] && ev[1] <= ev[2]);
    v3 big = v3_make(ax.m[0][2], ax.m[1][2], ax.m[2][2]);
    assert_near(fabs(v3_dot(big, d)), 1, 1e-6);
    m3 t = m3_transpose(&ax), i3 = m3_mul(&t, &ax);
    for (int a = 0; a < 3; a++)
        assert_near(i3.m[a][a], 1, 1e-12);
    v3 c0 = v3_make(ax.m[0][0], ax.m[1][0], ax.m[2][0]), c1 = v3_make(ax.m[0][1], ax.m[1][1], ax.m[2][1]);
    assert_near(v3_dot(v3_cross(c0, c1), big), 1, 1e-12); /* a proper rotation */
    assert_false(fit__principal_axes(pts, 0, &mean, ev, &ax));
}

/* The principal axes of a block of 9 x 5 x 3 cells: its centre, and the variances of a uniform
 * run of m cells, (m^2 - 1) / 12 cells^2, along z, y, x; the same as from the cells' centres. */
static void test_principal_axes_of_cells(void **state)
{
    (void)state;
    static unsigned char mask[14 * 10 * 8];
    memset(mask, 0, sizeof mask);
    const double h = 0.004;
    fit_cells s = {mask, 9 * 5 * 3, {14, 10, 8}, v3_make(0.1, -0.2, 0.3), h};
    double pts[3 * 135];
    int n = 0;
    for (int k = 2; k < 5; k++)
        for (int j = 3; j < 8; j++)
            for (int i = 1; i < 10; i++) {
                mask[(k * 10 + j) * 14 + i] = 1;
                pts[3 * n] = 0.1 + (i + 0.5) * h, pts[3 * n + 1] = -0.2 + (j + 0.5) * h, pts[3 * n + 2] = 0.3 + (k + 0.5) * h;
                n++;
            }
    v3 mean, mp;
    double ev[3], evp[3];
    m3 ax, axp;
    assert_true(fit__principal_axes_cells(&s, &mean, ev, &ax));
    assert_near(mean.x, 0.1 + 5.5 * h, 1e-12); /* cells 1..9: the centre of cell 5, 5.5 cells in */
    assert_near(mean.y, -0.2 + 5.5 * h, 1e-12);
    assert_near(mean.z, 0.3 + 3.5 * h, 1e-12);
    assert_near(ev[0], h * h * (9 - 1) / 12.0, 1e-15);
    assert_near(ev[1], h * h * (25 - 1) / 12.0, 1e-15);
    assert_near(ev[2], h * h * (81 - 1) / 12.0, 1e-15);
    assert_near(fabs(ax.m[2][0]), 1, 1e-9); /* smallest along z, largest along x */
    assert_near(fabs(ax.m[0][2]), 1, 1e-9);
    assert_true(fit__principal_axes(pts, n, &mp, evp, &axp));
    assert_near(v3_dist(mp, mean), 0, 1e-12);
    for (int a = 0; a < 3; a++)
        assert_near(evp[a], ev[a], 1e-15);
    memset(mask, 0, sizeof mask);
    s.count = 0;
    assert_false(fit__principal_axes_cells(&s, &mean, ev, &ax));
}

static void test_shuffle_permutes(void **state)
{
    (void)state;
    int a[50], seen[50] = {0}, moved = 0;
    for (int i = 0; i < 50; i++)
        a[i] = i;
    fit__shuffle(a, 50, sizeof(int), 7);
    for (int i = 0; i < 50; i++)
        seen[a[i]]++, moved += a[i] != i;
    for (int i = 0; i < 50; i++)
        assert_int_equal(seen[i], 1);
    assert_true(moved > 40);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_min_circle_matches_brute_force),
        cmocka_unit_test(test_min_sphere_contains_and_is_tight),
        cmocka_unit_test(test_hull2d),
        cmocka_unit_test(test_principal_axes),
        cmocka_unit_test(test_principal_axes_of_cells),
        cmocka_unit_test(test_shuffle_permutes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
