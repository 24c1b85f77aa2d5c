/* Point-set geometry for the classifier: 2-D hull, enclosing circle and sphere, principal axes. */
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "grasp/fit.h"

/* ---- 2-D convex hull (Andrew's monotone chain) ---- */

static inline bool before_xy(const double *p, const double *q)
{
    return p[0] < q[0] || (p[0] == q[0] && p[1] < q[1]);
}

/* Sorts the points xy[n] by x, then y: bottom-up merge sort through tmp[2 n]. qsort's
 * comparison calls were a fifth of the classifier's time. */
static void sort_xy(double *xy, int n, double *tmp)
{
    double *src = xy, *dst = tmp;
    for (int w = 1; w < n; w *= 2) {
        for (int lo = 0; lo < n; lo += 2 * w) {
            int mid = lo + w < n ? lo + w : n, hi = lo + 2 * w < n ? lo + 2 * w : n, i = lo, j = mid, k = lo;
            while (i < mid && j < hi) {
                const double *p = before_xy(src + 2 * j, src + 2 * i) ? src + 2 * j++ : src + 2 * i++;
                dst[2 * k] = p[0], dst[2 * k + 1] = p[1], k++;
            }
            memcpy(dst + 2 * k, src + 2 * i, sizeof(double) * 2 * (size_t)(mid - i));
            k += mid - i;
            memcpy(dst + 2 * k, src + 2 * j, sizeof(double) * 2 * (size_t)(hi - j));
        }
        double *t = src;
        src = dst, dst = t;
    }
    if (src != xy)
        memcpy(xy, src, sizeof(double) * 2 * (size_t)n);
}

static double turn(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Akl-Toussaint: the points extreme along x, y, x + y and x - y span an octagon inside the
 * hull; points strictly inside it are no hull vertices. Keeps the rest at the front of xy. */
static int drop_inner(double *xy, int n)
{
    int ext[8] = {0, 0, 0, 0, 0, 0, 0, 0}; /* argmin / argmax of x, y, x + y, x - y */
    for (int i = 1; i < n; i++) {
        const double *p = xy + 2 * i;
        double f[4] = {p[0], p[1], p[0] + p[1], p[0] - p[1]};
        for (int k = 0; k < 4; k++) {
            const double *lo = xy + 2 * ext[2 * k], *hi = xy + 2 * ext[2 * k + 1];
            double flo = k == 0 ? lo[0] : k == 1 ? lo[1] : k == 2 ? lo[0] + lo[1] : lo[0] - lo[1];
            double fhi = k == 0 ? hi[0] : k == 1 ? hi[1] : k == 2 ? hi[0] + hi[1] : hi[0] - hi[1];
            if (f[k] < flo)
                ext[2 * k] = i;
            if (f[k] > fhi)
                ext[2 * k + 1] = i;
        }
    }
    /* the octagon in counter-clockwise order: min y, max x-y, max x, max x+y, max y, min x-y, min x, min x+y */
    static const int order[8] = {2, 7, 1, 5, 3, 6, 0, 4};
    double poly[16];
    for (int k = 0; k < 8; k++)
        memcpy(poly + 2 * k, xy + 2 * ext[order[k]], 2 * sizeof(double));
    int m = 0;
    for (int i = 0; i < n; i++) {
        const double *p = xy + 2 * i;
        bool inside = true;
        for (int k = 0; k < 8 && inside; k++) {
            const double *a = poly + 2 * k, *b = poly + 2 * ((k + 1) % 8);
            if (a[0] == b[0] && a[1] == b[1])
                continue; /* a repeated corner */
            inside = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0;
        }
        if (!inside) {
            xy[2 * m] = p[0], xy[2 * m + 1] = p[1];
            m++;
        }
    }
    return m;
}

int fit__hull2d(double *xy, int n, double *out)
{
    if (n < 3) {
        memcpy(out, xy, sizeof(double) * 2 * (size_t)(n > 0 ? n : 0));
        return n > 0 ? n : 0;
    }
    n = drop_inner(xy, n);
    sort_xy(xy, n, out); /* out is free until the chains are built */
    int k = 0;
    for (int i = 0; i < n; i++) { /* lower chain */
        while (k >= 2 && turn(out + 2 * (k - 2), out + 2 * (k - 1), xy + 2 * i) <= 0)
            k--;
        memcpy(out + 2 * k++, xy + 2 * i, 2 * sizeof(double));
    }
    for (int i = n - 2, lo = k + 1; i >= 0; i--) { /* upper chain */
        while (k >= lo && turn(out + 2 * (k - 2), out + 2 * (k - 1), xy + 2 * i) <= 0)
            k--;
        memcpy(out + 2 * k++, xy + 2 * i, 2 * sizeof(double));
    }
    return k - 1; /* the last point repeats the first */
}

/* ---- minimal enclosing circle (2-D) ---- */

typedef struct circ {
    double x, y, r2;
} circ;

static bool in_circ(const circ *c, double x, double y)
{
    double dx = x - c->x, dy = y - c->y;
    return dx * dx + dy * dy <= c->r2 * (1 + 1e-12) + 1e-30;
}

static circ circ2(const double *a, const double *b)
{
    circ c = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0};
    c.r2 = 0.25 * ((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]));
    return c;
}

static circ circ3(const double *a, const double *b, const double *c)
{
    double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    double d = 2 * (bx * cy - by * cx);
    if (fabs(d) < 1e-300) { /* collinear: the widest pair */
        circ ab = circ2(a, b), ac = circ2(a, c), bc = circ2(b, c);
        return ab.r2 >= ac.r2 && ab.r2 >= bc.r2 ? ab : (ac.r2 >= bc.r2 ? ac : bc);
    }
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
    circ r = {a[0] + ux, a[1] + uy, ux * ux + uy * uy};
    return r;
}

double fit__min_circle(const double *xy, int n, double *cx, double *cy)
{
    if (n <= 0) {
        *cx = *cy = 0;
        return 0;
    }
    circ c = {xy[0], xy[1], 0};
    for (int i = 1; i < n; i++) {
        const double *p = xy + 2 * i;
        if (in_circ(&c, p[0], p[1]))
            continue;
        c = (circ){p[0], p[1], 0};
        for (int j = 0; j < i; j++) {
            const double *q = xy + 2 * j;
            if (in_circ(&c, q[0], q[1]))
                continue;
            c = circ2(p, q);
            for (int k = 0; k < j; k++) {
                const double *s = xy + 2 * k;
                if (!in_circ(&c, s[0], s[1]))
                    c = circ3(p, q, s);
            }
        }
    }
    *cx = c.x;
    *cy = c.y;
    return sqrt(c.r2);
}

/* ---- minimal enclosing sphere ---- */

typedef struct ball {
    v3 c;
    double r2;
} ball;

static bool in_ball(const ball *b, v3 p) { return v3_norm2(v3_sub(p, b->c)) <= b->r2 * (1 + 1e-12) + 1e-30; }

static ball ball2(v3 a, v3 b)
{
    ball r = {v3_lerp(a, b, 0.5), 0.25 * v3_norm2(v3_sub(a, b))};
    return r;
}

static ball widest_pair(v3 a, v3 b, v3 c)
{
    ball ab = ball2(a, b), ac = ball2(a, c), bc = ball2(b, c);
    return ab.r2 >= ac.r2 && ab.r2 >= bc.r2 ? ab : (ac.r2 >= bc.r2 ? ac : bc);
}

/* Smallest ball with a, b, c on its boundary: their circumcircle. */
static ball ball3(v3 a, v3 b, v3 c)
{
    v3 u = v3_sub(b, a), v = v3_sub(c, a), w = v3_cross(u, v);
    double w2 = v3_norm2(w);
    if (w2 < 1e-300)
        return widest_pair(a, b, c);
    v3 off = v3_scale(v3_add(v3_scale(v3_cross(v, w), v3_norm2(u)), v3_scale(v3_cross(w, u), v3_norm2(v))),
                      0.5 / w2);
    ball r = {v3_add(a, off), v3_norm2(off)};
    return r;
}

/* Ball with a, b, c, d on its boundary (circumsphere), by Cramer's rule. */
static ball ball4(v3 a, v3 b, v3 c, v3 d)
{
    v3 u = v3_sub(b, a), v = v3_sub(c, a), w = v3_sub(d, a);
    double det = v3_dot(u, v3_cross(v, w));
    if (fabs(det) < 1e-300) { /* coplanar: the best of the four triangles */
        ball best = ball3(a, b, c), t[3] = {ball3(a, b, d), ball3(a, c, d), ball3(b, c, d)};
        for (int i = 0; i < 3; i++)
            if (t[i].r2 > best.r2)
                best = t[i];
        return best;
    }
    double su = 0.5 * v3_norm2(u), sv = 0.5 * v3_norm2(v), sw = 0.5 * v3_norm2(w);
    v3 x = v3_scale(v3_add(v3_add(v3_scale(v3_cross(v, w), su), v3_scale(v3_cross(w, u), sv)),
                           v3_scale(v3_cross(u, v), sw)),
                    1.0 / det);
    ball r = {v3_add(a, x), v3_norm2(x)};
    return r;
}

double fit__min_sphere(const v3 *p, int n, v3 *centre)
{
    if (n <= 0) {
        *centre = v3_make(0, 0, 0);
        return 0;
    }
    ball b = {p[0], 0};
    for (int i = 1; i < n; i++) {
        if (in_ball(&b, p[i]))
            continue;
        b = (ball){p[i], 0};
        for (int j = 0; j < i; j++) {
            if (in_ball(&b, p[j]))
                continue;
            b = ball2(p[i], p[j]);
            for (int k = 0; k < j; k++) {
                if (in_ball(&b, p[k]))
                    continue;
                b = ball3(p[i], p[j], p[k]);
                for (int l = 0; l < k; l++)
                    if (!in_ball(&b, p[l]))
                        b = ball4(p[i], p[j], p[k], p[l]);
            }
        }
    }
    *centre = b.c;
    return sqrt(b.r2);
}

/* ---- principal axes ---- */

/* Eigenvalues (ascending) and eigenvectors (the columns of a proper rotation) of the
 * symmetric covariance c[9] (overwritten). */
static void axes_of(double c[9], double ev[3], m3 *axes)
{
    double w[3];
    if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 3, c, 3, w) != 0) {
        *axes = m3_identity();
        ev[0] = ev[1] = ev[2] = 0;
        return;
    }
    for (int a = 0; a < 3; a++) {
        ev[a] = w[a];
        for (int r = 0; r < 3; r++)
            axes->m[r][a] = c[3 * r + a]; /* eigenvector a is column a */
    }
    /* a proper rotation: make the third axis the cross product of the first two */
    v3 x = v3_make(axes->m[0][0], axes->m[1][0], axes->m[2][0]), y = v3_make(axes->m[0][1], axes->m[1][1], axes->m[2][1]);
    v3 z = v3_cross(x, y);
    axes->m[0][2] = z.x, axes->m[1][2] = z.y, axes->m[2][2] = z.z;
}

bool fit__principal_axes(const double *pts, int n, v3 *mean, double ev[3], m3 *axes)
{
    if (n < 1)
        return false;
    /* one pass of sums about the first point (no cancellation for object-sized spreads) */
    double o[3] = {pts[0], pts[1], pts[2]}, m[3] = {0, 0, 0}, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
    for (int i = 0; i < n; i++) {
        double x = pts[3 * i] - o[0], y = pts[3 * i + 1] - o[1], z = pts[3 * i + 2] - o[2];
        m[0] += x, m[1] += y, m[2] += z;
        sxx += x * x, sxy += x * y, sxz += x * z, syy += y * y, syz += y * z, szz += z * z;
    }
    for (int a = 0; a < 3; a++)
        m[a] /= n;
    double c[9] = {sxx / n - m[0] * m[0], sxy / n - m[0] * m[1], sxz / n - m[0] * m[2], 0, syy / n - m[1] * m[1],
                   syz / n - m[1] * m[2], 0, 0, szz / n - m[2] * m[2]};
    c[3] = c[1], c[6] = c[2], c[7] = c[5];
    for (int a = 0; a < 3; a++)
        m[a] += o[a];
    *mean = v3_make(m[0], m[1], m[2]);
    axes_of(c, ev, axes);
    return true;
}

bool fit__principal_axes_cells(const fit_cells *s, v3 *mean, double ev[3], m3 *axes)
{
    /* sums of the cell indices (whole numbers: exact in doubles) */
    double n = 0, m[3] = {0, 0, 0}, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
    int nx = s->n[0];
    for (int k = 0; k < s->n[2]; k++)
        for (int j = 0; j < s->n[1]; j++) {
            const unsigned char *row = s->mask + ((size_t)k * s->n[1] + j) * nx;
            if (!memchr(row, 1, (size_t)nx))
                continue;
            double rn = 0, ri = 0, rii = 0; /* the row's count, sum of i, sum of i^2 */
            for (int i = 0; i < nx; i++)
                if (row[i])
                    rn += 1, ri += i, rii += (double)i * i;
            n += rn, m[0] += ri, m[1] += rn * j, m[2] += rn * k;
            sxx += rii, sxy += ri * j, sxz += ri * k, syy += rn * j * j, syz += rn * j * k, szz += rn * k * k;
        }
    if (n < 1)
        return false;
    for (int a = 0; a < 3; a++)
        m[a] /= n;
    double h2 = s->cell * s->cell;
    double c[9] = {h2 * (sxx / n - m[0] * m[0]), h2 * (sxy / n - m[0] * m[1]), h2 * (sxz / n - m[0] * m[2]), 0,
                   h2 * (syy / n - m[1] * m[1]), h2 * (syz / n - m[1] * m[2]), 0, 0, h2 * (szz / n - m[2] * m[2])};
    c[3] = c[1], c[6] = c[2], c[7] = c[5];
    *mean = v3_make(s->origin.x + (m[0] + 0.5) * s->cell, s->origin.y + (m[1] + 0.5) * s->cell,
                    s->origin.z + (m[2] + 0.5) * s->cell);
    axes_of(c, ev, axes);
    return true;
}

void fit__shuffle(void *items, int n, int size, unsigned long long seed)
{
    unsigned char *b = items, tmp[64];
    if (size > (int)sizeof tmp)
        return;
    unsigned long long s = seed ? seed : 0x9E3779B97F4A7C15ull;
    for (int i = n - 1; i > 0; i--) {
        s ^= s >> 12, s ^= s << 25, s ^= s >> 27;
        int j = (int)((s * 2685821657736338717ull >> 33) % (unsigned long long)(i + 1));
        memcpy(tmp, b + (size_t)i * size, (size_t)size);
        memcpy(b + (size_t)i * size, b + (size_t)j * size, (size_t)size);
        memcpy(b + (size_t)j * size, tmp, (size_t)size);
    }
}
