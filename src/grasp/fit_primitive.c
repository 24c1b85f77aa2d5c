/* Least-volume circumscribing primitives. For a fixed orientation each type's circumscribing
 * attributes follow directly (block: extents; cylinder: smallest circle of the projected
 * points and the axial extent; cone: base at the axial extreme, a 1-D search over its height;
 * torus: a 1-D search over the ring radius with the tube covering every point; sphere: the
 * smallest enclosing sphere). The orientation is then refined by a local search over small
 * rotations with a shrinking step, from the best of several starts built on the principal
 * axes. Everything works on the caller's buffers: no allocation here. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "grasp/fit.h"

#define REFINE_STEP0 0.15    /* radians: first rotation step of the local search */
#define REFINE_STEP_MIN 1e-3 /* radians: the search stops below this step */
#define REFINE_MAX_EVALS 300
#define REFINE_STARTS 2 /* the best starts refined further */
#define SEARCH_POINTS 256 /* the orientation search sees a random subset of this many points
                             (the cloud is shuffled); the final fit sees all */

/* min / max without the NaN rules of fmin / fmax, so the loops stay inline (no NaN reaches here) */
#define MIN(a, b) ((a) < (b) ? (a) : (b))
#define MAX(a, b) ((a) > (b) ? (a) : (b))

/* hypot without its overflow care (a library call): coordinates here are object-sized */
static inline double radius(double x, double y) { return sqrt(x * x + y * y); }

/* ---- 1-D minimization: a coarse scan, then golden sections around the best sample ---- */

typedef double (*fn1d)(void *ctx, double x);

static double minimize_1d(fn1d f, void *ctx, double lo, double hi, double *xbest)
{
    enum { SCAN = 16, GOLDEN = 30 };
    double best = INFINITY, bx = lo;
    int bi = 0;
    for (int i = 0; i <= SCAN; i++) {
        double x = lo + (hi - lo) * i / SCAN, v = f(ctx, x);
        if (v < best)
            best = v, bx = x, bi = i;
    }
    double a = lo + (hi - lo) * (bi > 0 ? bi - 1 : 0) / SCAN, b = lo + (hi - lo) * (bi < SCAN ? bi + 1 : SCAN) / SCAN;
    const double g = 0.6180339887498949;
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(ctx, x1), f2 = f(ctx, x2);
    for (int i = 0; i < GOLDEN; i++) {
        if (f1 < f2)
            b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(ctx, x1);
        else
            a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(ctx, x2);
    }
    if (f1 < best)
        best = f1, bx = x1;
    if (f2 < best)
        best = f2, bx = x2;
    *xbest = bx;
    return best;
}

/* ---- local coordinates ---- */

static v3 col(const m3 *r, int k) { return v3_make(r->m[0][k], r->m[1][k], r->m[2][k]); }

/* Local coordinates of every point about `origin` in frame r, into s[3 n]. */
static void to_local(const v3 *p, int n, const m3 *r, v3 origin, double *s)
{
    v3 x = col(r, 0), y = col(r, 1), z = col(r, 2);
    for (int i = 0; i < n; i++) {
        v3 d = v3_sub(p[i], origin);
        s[3 * i] = v3_dot(d, x), s[3 * i + 1] = v3_dot(d, y), s[3 * i + 2] = v3_dot(d, z);
    }
}

/* ---- cone: r(h) for base at t = 0 and apex at t = h; rt[2i] = rho, rt[2i+1] = t ---- */

typedef struct cone_ctx {
    const double *rt;
    int n;
    double zref; /* free fit: h = zref / x (base at t = 0); in pose: h = zref e^x, base at -h/2 */
    bool in_pose;
} cone_ctx;

static double cone_radius(const cone_ctx *c, double h)
{
    double r = 0;
    for (int i = 0; i < c->n; i++) {
        double t = c->in_pose ? c->rt[2 * i + 1] + 0.5 * h : c->rt[2 * i + 1];
        double q = c->rt[2 * i] / (1 - t / h);
        if (q > r)
            r = q;
    }
    return r;
}

static double cone_height(const cone_ctx *c, double x) { return c->in_pose ? c->zref * exp(x) : c->zref / x; }

static double cone_volume_at(void *ctx, double x)
{
    cone_ctx *c = ctx;
    double h = cone_height(c, x), r = cone_radius(c, h);
    return HANDS_PI / 3 * r * r * h;
}

/* ---- torus: tube radius r(R) covering every (rho, z) ---- */

typedef struct torus_ctx {
    const double *rz;
    int n;
} torus_ctx;

static double torus_tube(const torus_ctx *c, double R)
{
    double m = 0;
    for (int i = 0; i < c->n; i++) {
        double d = c->rz[2 * i] - R, q = d * d + c->rz[2 * i + 1] * c->rz[2 * i + 1];
        if (q > m)
            m = q;
    }
    return sqrt(m);
}

/* Volume, with a penalty where the tube would cross the axis (R <= r is no torus). */
static double torus_volume_at(void *ctx, double R)
{
    double r = torus_tube(ctx, R);
    double v = 2 * HANDS_PI * HANDS_PI * R * r * r;
    return R > r ? v : v * (1 + 1e3 * (r - R + 1e-12) / r) + 1e6;
}

/* Ring radius and tube of the least-volume torus about the frame, from (rho, z) rows rz[2n]
 * (sorted in place; rz must hold 4 n + 2 doubles). */
static void torus_fit(double *rz, int n, double *R, double *r)
{
    double rho_max = 0;
    for (int i = 0; i < n; i++)
        rho_max = MAX(rho_max, rz[2 * i]);
    int nh = fit__hull2d(rz, n, rz + 2 * n); /* the farthest point from (R, 0) is a hull vertex */
    torus_ctx c = {rz + 2 * n, nh};
    minimize_1d(torus_volume_at, &c, 1e-3 * rho_max, rho_max, R);
    *r = torus_tube(&c, *R);
    if (*R <= *r) /* nothing ring-like here: the thinnest valid torus around the best guess */
        *R = *r * 1.0001;
}

/* ---- evaluation of one orientation ---- */

static double eval_block(const fit_cloud *c, const m3 *r, hands_primitive *out)
{
    double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    v3 ax[3] = {col(r, 0), col(r, 1), col(r, 2)};
    for (int i = 0; i < c->n; i++)
        for (int a = 0; a < 3; a++) {
            double d = v3_dot(c->hull[i], ax[a]);
            lo[a] = MIN(lo[a], d), hi[a] = MAX(hi[a], d);
        }
    v3 mid = v3_make(0, 0, 0);
    for (int a = 0; a < 3; a++) {
        out->dims[a] = hi[a] - lo[a];
        mid = v3_madd(mid, ax[a], 0.5 * (lo[a] + hi[a]));
    }
    out->pose.pos = mid;
    return out->dims[0] * out->dims[1] * out->dims[2];
}

static double eval_cylinder(const fit_cloud *c, const m3 *r, hands_primitive *out)
{
    double *s = c->scratch, zlo = DBL_MAX, zhi = -DBL_MAX;
    v3 x = col(r, 0), y = col(r, 1), z = col(r, 2);
    for (int i = 0; i < c->n; i++) {
        s[2 * i] = v3_dot(c->hull[i], x), s[2 * i + 1] = v3_dot(c->hull[i], y);
        double d = v3_dot(c->hull[i], z);
        zlo = MIN(zlo, d), zhi = MAX(zhi, d);
    }
    double cx, cy, rad = fit__min_circle(s, c->n, &cx, &cy);
    out->dims[0] = rad, out->dims[1] = zhi - zlo, out->dims[2] = 0;
    out->pose.pos = v3_madd(v3_madd(v3_scale(x, cx), y, cy), z, 0.5 * (zlo + zhi));
    return HANDS_PI * rad * rad * (zhi - zlo);
}

/* Local +z of r points from the base to the apex. */
static double eval_cone(const fit_cloud *c, const m3 *r, hands_primitive *out)
{
    double *s = c->scratch, zlo = DBL_MAX, zhi = -DBL_MAX;
    v3 x = col(r, 0), y = col(r, 1), z = col(r, 2);
    for (int i = 0; i < c->n; i++) {
        s[2 * i] = v3_dot(c->hull[i], x), s[2 * i + 1] = v3_dot(c->hull[i], y);
        double d = v3_dot(c->hull[i], z);
        s[2 * c->n + i] = d;
        zlo = MIN(zlo, d), zhi = MAX(zhi, d);
    }
    double cx, cy;
    fit__min_circle(s, c->n, &cx, &cy);
    for (int i = 0; i < c->n; i++) { /* rho, t over the xy scratch, reading z from behind */
        double t = s[2 * c->n + i] - zlo;
        s[2 * i] = radius(s[2 * i] - cx, s[2 * i + 1] - cy);
        s[2 * i + 1] = t;
    }
    double H = zhi - zlo, sbest;
    int nh = fit__hull2d(s, c->n, s + 2 * c->n);
    cone_ctx k = {s + 2 * c->n, nh, H, false};
    double v = minimize_1d(cone_volume_at, &k, 0.02, 0.999, &sbest);
    double h = H / sbest;
    out->dims[0] = cone_radius(&k, h), out->dims[1] = h, out->dims[2] = 0;
    out->pose.pos = v3_madd(v3_madd(v3_scale(x, cx), y, cy), z, zlo + 0.5 * h);
    return v;
}

/* The centre: the smallest circle of the hull's projection on the ring plane (the outer rim
 * of a torus) and the middle of its axial extent, both exact for a torus where the solid's
 * centroid is only as good as the voxels. */
static double eval_torus(const fit_cloud *c, const m3 *r, hands_primitive *out)
{
    double *s = c->scratch, zlo = DBL_MAX, zhi = -DBL_MAX;
    v3 x = col(r, 0), y = col(r, 1), z = col(r, 2);
    for (int i = 0; i < c->n; i++) {
        s[2 * i] = v3_dot(c->hull[i], x), s[2 * i + 1] = v3_dot(c->hull[i], y);
        double d = v3_dot(c->hull[i], z);
        zlo = MIN(zlo, d), zhi = MAX(zhi, d);
    }
    double cx, cy;
    fit__min_circle(s, c->n, &cx, &cy);
    v3 centre = v3_madd(v3_madd(v3_scale(x, cx), y, cy), z, 0.5 * (zlo + zhi));
    to_local(c->surface, c->ns, r, centre, s);
    for (int i = 0; i < c->ns; i++) {
        double rho = radius(s[3 * i], s[3 * i + 1]), zz = s[3 * i + 2];
        s[2 * i] = rho, s[2 * i + 1] = zz; /* in place: row i is read before rows < i are rewritten */
    }
    torus_fit(s, c->ns, &out->dims[0], &out->dims[1]);
    out->dims[2] = 0;
    out->pose.pos = centre;
    return hands_primitive_volume(out);
}

static double eval(const fit_cloud *c, hands_primitive_type t, quat q, hands_primitive *out)
{
    m3 r = m3_from_quat(q);
    out->type = t;
    out->pose.rot = q;
    switch (t) {
    case HANDS_PRIMITIVE_BLOCK: return eval_block(c, &r, out);
    case HANDS_PRIMITIVE_CYLINDER: return eval_cylinder(c, &r, out);
    case HANDS_PRIMITIVE_CONE: return eval_cone(c, &r, out);
    default: return eval_torus(c, &r, out);
    }
}

/* ---- orientation search ---- */

/* Local search over rotations about the allowed local axes (3 for the block, 2 tilts for the
 * axial types), first improvement, halving the step when no move helps. */
static double refine(const fit_cloud *c, hands_primitive_type t, hands_primitive *best)
{
    int axes = t == HANDS_PRIMITIVE_BLOCK ? 3 : 2, evals = 0;
    static const v3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double v = eval(c, t, best->pose.rot, best), step = REFINE_STEP0;
    hands_primitive trial;
    while (step > REFINE_STEP_MIN && evals < REFINE_MAX_EVALS) {
        bool improved = false;
        for (int k = 0; k < axes; k++)
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                quat q = quat_normalize(quat_mul(best->pose.rot, quat_from_axis_angle(e[k], sgn * step)));
                double w = eval(c, t, q, &trial);
                evals++;
                if (w < v * (1 - 1e-9)) {
                    v = w, *best = trial, improved = true;
                }
            }
        if (!improved)
            step *= 0.5;
    }
    return v;
}

/* A rotation whose local z is the unit direction d (x, y completed arbitrarily but fixed). */
static quat frame_with_z(v3 d)
{
    v3 h = fabs(d.x) < 0.6 ? v3_make(1, 0, 0) : v3_make(0, 1, 0);
    v3 x = v3_normalize_or(v3_cross(h, d), v3_make(1, 0, 0)), y = v3_cross(d, x);
    m3 r = {{{x.x, y.x, d.x}, {x.y, y.y, d.y}, {x.z, y.z, d.z}}};
    return quat_from_m3(&r);
}

/* Whether two principal moments are so close that their axes are poorly defined. */
static bool degenerate(const double ev[3])
{
    return ev[1] < 1.25 * ev[0] || ev[2] < 1.25 * ev[1];
}

/* Start orientations: the principal frame and turns of it (block); each principal axis as the
 * symmetry axis, both ways for the cone, and the diagonals between the axes as well when the
 * principal moments are nearly equal (axial types). */
static int starts(const fit_cloud *c, hands_primitive_type t, quat *q)
{
    quat q0 = quat_from_m3(&c->axes);
    int n = 0;
    if (t == HANDS_PRIMITIVE_BLOCK) {
        static const v3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        q[n++] = q0;
        for (int k = 0; k < 3; k++)
            q[n++] = quat_normalize(quat_mul(q0, quat_from_axis_angle(e[k], 0.25 * HANDS_PI)));
        return n;
    }
    v3 a[3] = {col(&c->axes, 0), col(&c->axes, 1), col(&c->axes, 2)};
    v3 dirs[7] = {a[0], a[1], a[2]};
    int nd = 3;
    if (t != HANDS_PRIMITIVE_TORUS && degenerate(c->ev))
        for (int sx = -1; sx <= 1; sx += 2)
            for (int sy = -1; sy <= 1; sy += 2)
                dirs[nd++] = v3_normalize_or(v3_add(v3_add(v3_scale(a[0], sx), v3_scale(a[1], sy)), a[2]), a[2]);
    for (int i = 0; i < nd; i++) {
        q[n++] = frame_with_z(dirs[i]);
        if (t == HANDS_PRIMITIVE_CONE)
            q[n++] = frame_with_z(v3_neg(dirs[i]));
    }
    return n;
}

static void grow(hands_primitive *p, double g)
{
    switch (p->type) {
    case HANDS_PRIMITIVE_BLOCK:
        for (int a = 0; a < 3; a++)
            p->dims[a] += 2 * g;
        break;
    case HANDS_PRIMITIVE_CYLINDER:
    case HANDS_PRIMITIVE_CONE: p->dims[0] += g, p->dims[1] += 2 * g; break;
    default: p->dims[p->type == HANDS_PRIMITIVE_TORUS ? 1 : 0] += g; break;
    }
}

double fit__circumscribe(const fit_cloud *c, hands_primitive_type type, hands_primitive *out)
{
    if (type == HANDS_PRIMITIVE_SPHERE) {
        v3 centre;
        double r = fit__min_sphere(c->hull, c->n, &centre);
        *out = (hands_primitive){type, {r, 0, 0}, xform_make(quat_from_m3(&c->axes), centre)};
    } else {
        quat q[14];
        hands_primitive cand[14], best[REFINE_STARTS];
        double vol[14];
        int n = starts(c, type, q), order[REFINE_STARTS] = {0, 0};
        int refined = type == HANDS_PRIMITIVE_TORUS ? 1 : REFINE_STARTS; /* the torus is the costly one */
        fit_cloud sub = *c;
        sub.n = c->n < SEARCH_POINTS ? c->n : SEARCH_POINTS;
        sub.ns = c->ns < SEARCH_POINTS ? c->ns : SEARCH_POINTS;
        for (int i = 0; i < n; i++)
            vol[i] = eval(&sub, type, q[i], &cand[i]);
        for (int k = 0; k < REFINE_STARTS && k < n; k++) { /* the k-th smallest volume */
            int m = -1;
            for (int i = 0; i < n; i++)
                if ((k == 0 || i != order[0]) && (m < 0 || vol[i] < vol[m]))
                    m = i;
            order[k] = m;
        }
        if (n > 1 && vol[order[1]] > 1.15 * vol[order[0]])
            refined = 1; /* the runner-up start is clearly worse: one search is enough */
        double bv = INFINITY;
        for (int k = 0; k < refined && k < n; k++) {
            best[k] = cand[order[k]];
            double v = refine(&sub, type, &best[k]);
            if (v < bv)
                bv = v, *out = best[k];
        }
        eval(c, type, out->pose.rot, out);
    }
    grow(out, c->grow);
    return hands_primitive_volume(out);
}

double fit__circumscribe_oriented(const fit_cloud *c, hands_primitive_type type, hands_quat rot,
                                  hands_primitive *out)
{
    if (type == HANDS_PRIMITIVE_SPHERE) {
        fit__circumscribe(c, type, out);
        out->pose.rot = rot;
        return hands_primitive_volume(out);
    }
    eval(c, type, quat_normalize(rot), out);
    grow(out, c->grow);
    return hands_primitive_volume(out);
}

double fit__circumscribe_in_pose(const fit_cloud *c, hands_primitive_type type, hands_transform pose,
                                 hands_primitive *out)
{
    m3 r = m3_from_quat(pose.rot);
    const v3 *pts = type == HANDS_PRIMITIVE_TORUS ? c->surface : c->hull;
    int n = type == HANDS_PRIMITIVE_TORUS ? c->ns : c->n;
    double *s = c->scratch, m[4] = {0, 0, 0, 0}; /* max |x|, |y|, |z|, |p| */
    to_local(pts, n, &r, pose.pos, s);
    for (int i = 0; i < n; i++) {
        for (int a = 0; a < 3; a++)
            m[a] = MAX(m[a], fabs(s[3 * i + a]));
        m[3] = MAX(m[3], sqrt(s[3 * i] * s[3 * i] + s[3 * i + 1] * s[3 * i + 1] + s[3 * i + 2] * s[3 * i + 2]));
    }
    *out = (hands_primitive){type, {0, 0, 0}, pose};
    if (type == HANDS_PRIMITIVE_BLOCK || type == HANDS_PRIMITIVE_SPHERE) {
        for (int a = 0; a < 3; a++)
            out->dims[a] = type == HANDS_PRIMITIVE_BLOCK ? 2 * m[a] : (a ? 0 : m[3]);
    } else {
        double rho_max = 0;
        for (int i = 0; i < n; i++) {
            double rho = radius(s[3 * i], s[3 * i + 1]), z = s[3 * i + 2];
            s[2 * i] = rho, s[2 * i + 1] = z;
            rho_max = MAX(rho_max, rho);
        }
        if (type == HANDS_PRIMITIVE_CYLINDER) {
            out->dims[0] = rho_max, out->dims[1] = 2 * m[2];
        } else if (type == HANDS_PRIMITIVE_CONE) {
            double hmin = 2 * m[2] * (1 + 1e-6) + 1e-12, x;
            int nh = fit__hull2d(s, n, s + 2 * n); /* the limiting points are hull vertices */
            cone_ctx k = {s + 2 * n, nh, hmin, true};
            minimize_1d(cone_volume_at, &k, 0, log(100.0), &x);
            out->dims[1] = cone_height(&k, x), out->dims[0] = cone_radius(&k, out->dims[1]);
        } else {
            torus_fit(s, n, &out->dims[0], &out->dims[1]);
        }
    }
    grow(out, c->grow);
    return hands_primitive_volume(out);
}

/* ---- torus arcs ---- */

#define ARC_STEP0 0.1      /* radians: first tilt of the arc's orientation search */
#define ARC_STEP_MIN 4e-3  /* radians: the search stops below this */
#define ARC_MAX_EVALS 60
#define CIRCLE_STEPS 8     /* Gauss-Newton steps of the geometric circle */

/* Centre of the circle that fits the points (s[3 i], s[3 i + 1]) best in the algebraic sense
 * (Kasa: least squares of u^2 + v^2 + D u + E v + F, about the points' mean); false when the
 * points are (nearly) collinear. */
static bool kasa_centre(const double *s, int n, double *cu, double *cv)
{
    double mu = 0, mv = 0;
    for (int i = 0; i < n; i++)
        mu += s[3 * i], mv += s[3 * i + 1];
    mu /= n, mv /= n;
    double suu = 0, suv = 0, svv = 0, szu = 0, szv = 0;
    for (int i = 0; i < n; i++) {
        double u = s[3 * i] - mu, v = s[3 * i + 1] - mv, z = u * u + v * v;
        suu += u * u, suv += u * v, svv += v * v, szu += z * u, szv += z * v;
    }
    double det = suu * svv - suv * suv;
    if (!(det > 1e-12 * suu * svv) || suu <= 0 || svv <= 0)
        return false;
    /* [suu suv; suv svv] [D E] = -[szu szv]; the centre is -(D, E) / 2 */
    double D = -(szu * svv - szv * suv) / det, E = -(suu * szv - suv * szu) / det;
    *cu = mu - 0.5 * D, *cv = mv - 0.5 * E;
    return true;
}

/* Refines the centre (cu, cv) to the geometric circle of the points (s[3 i], s[3 i + 1]): the
 * least squares of |p - c| - mean |p - c|, by Gauss-Newton steps. Unlike the algebraic circle
 * it is unbiased for a band of points spread evenly across a ring (a torus arc's tube). */
static void geometric_centre(const double *s, int n, double *cu, double *cv)
{
    for (int it = 0; it < CIRCLE_STEPS; it++) {
        double mu = 0, mv = 0, md = 0;
        for (int i = 0; i < n; i++) {
            double x = s[3 * i] - *cu, y = s[3 * i + 1] - *cv, d = radius(x, y);
            if (d > 0)
                mu += x / d, mv += y / d;
            md += d;
        }
        mu /= n, mv /= n, md /= n;
        /* J_i = -(u_i - mean u); (J^T J) delta = -J^T res, res_i = d_i - mean d */
        double a = 0, b = 0, c = 0, gu = 0, gv = 0;
        for (int i = 0; i < n; i++) {
            double x = s[3 * i] - *cu, y = s[3 * i + 1] - *cv, d = radius(x, y);
            double eu = (d > 0 ? x / d : 0) - mu, ev = (d > 0 ? y / d : 0) - mv, res = d - md;
            a += eu * eu, b += eu * ev, c += ev * ev, gu += eu * res, gv += ev * res;
        }
        double det = a * c - b * b;
        if (!(det > 1e-12 * (a * c)))
            return;
        double du = (c * gu - b * gv) / det, dv = (a * gv - b * gu) / det;
        *cu += du, *cv += dv;
        if (du * du + dv * dv < 1e-12 * md * md) /* a millionth of the radius */
            return;
    }
}

/* The largest gap between the angles a[n] (radians, in [-pi, pi]) round the circle, and in
 * *end the angle where it ends (where the covered arc begins). Linear time: with n buckets
 * between the smallest and largest angle, the largest gap lies between buckets (pigeonhole).
 * tmp holds 2 n doubles. */
static double largest_gap(const double *a, int n, double *tmp, double *end)
{
    double lo = a[0], hi = a[0];
    for (int i = 1; i < n; i++)
        lo = MIN(lo, a[i]), hi = MAX(hi, a[i]);
    double gap = 2 * HANDS_PI - (hi - lo); /* round the back, from hi to lo */
    *end = lo;
    if (n < 2 || hi <= lo)
        return gap;
    double *bmin = tmp, *bmax = tmp + n, width = (hi - lo) / n;
    for (int b = 0; b < n; b++)
        bmin[b] = INFINITY, bmax[b] = -INFINITY;
    for (int i = 0; i < n; i++) {
        int b = (int)((a[i] - lo) / width);
        b = b < 0 ? 0 : (b > n - 1 ? n - 1 : b);
        bmin[b] = MIN(bmin[b], a[i]), bmax[b] = MAX(bmax[b], a[i]);
    }
    double prev = bmax[0];
    for (int b = 1; b < n; b++) {
        if (bmin[b] == INFINITY)
            continue;
        if (bmin[b] - prev > gap)
            gap = bmin[b] - prev, *end = bmin[b];
        prev = bmax[b];
    }
    return gap;
}

/* The torus arc of least volume about the orientation q (local z the axis), or INFINITY when
 * the points project onto a line. The ring's centre is the geometric circle's when `exact`,
 * else the algebraic circle's (enough to rank orientations). */
static double eval_torus_arc(const fit_cloud *c, quat q, bool exact, hands_primitive *out, double *arc)
{
    m3 r = m3_from_quat(q);
    int n = c->ns;
    double *s = c->scratch, cu, cv, wlo = DBL_MAX, whi = -DBL_MAX, start;
    if (n < 3)
        return INFINITY;
    to_local(c->surface, n, &r, c->centroid, s);
    if (!kasa_centre(s, n, &cu, &cv))
        return INFINITY;
    if (exact)
        geometric_centre(s, n, &cu, &cv);
    for (int i = 0; i < n; i++) {
        s[3 * n + i] = atan2(s[3 * i + 1] - cv, s[3 * i] - cu);
        wlo = MIN(wlo, s[3 * i + 2]), whi = MAX(whi, s[3 * i + 2]);
    }
    double gap = largest_gap(s + 3 * n, n, s + 4 * n, &start), wc = 0.5 * (wlo + whi), R, rr;
    for (int i = 0; i < n; i++) { /* (rho, z) in place: row i is read before rows < i are rewritten */
        double rho = radius(s[3 * i] - cu, s[3 * i + 1] - cv), z = s[3 * i + 2] - wc;
        s[2 * i] = rho, s[2 * i + 1] = z;
    }
    torus_fit(s, n, &R, &rr);
    double a = gap < 2 * rr / R ? 2 * HANDS_PI : 2 * HANDS_PI - gap;
    double mid = a < 2 * HANDS_PI ? start + 0.5 * a : 0;
    out->type = HANDS_PRIMITIVE_TORUS;
    out->dims[0] = R, out->dims[1] = rr, out->dims[2] = 0;
    out->pose.rot = quat_normalize(quat_mul(q, quat_from_axis_angle(v3_make(0, 0, 1), mid)));
    out->pose.pos = v3_add(c->centroid, m3_apply(&r, v3_make(cu, cv, wc)));
    *arc = a;
    return HANDS_PI * R * rr * rr * a;
}

double fit__circumscribe_torus_arc(const fit_cloud *c, const hands_primitive *start, hands_primitive *out, double *arc)
{
    static const v3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    fit_cloud sub = *c;
    sub.ns = c->ns < SEARCH_POINTS ? c->ns : SEARCH_POINTS; /* the surface is shuffled: a uniform subset */
    /* points all round the whole torus's axis (no gap wider than its tube) are no arc: a ring,
     * and every solid the ring was fitted around (the usual case), skip the search */
    if (sub.ns >= 3) {
        m3 r0 = m3_from_quat(quat_normalize(start->pose.rot));
        double *s = c->scratch, end;
        to_local(c->surface, sub.ns, &r0, start->pose.pos, s);
        for (int i = 0; i < sub.ns; i++)
            s[3 * sub.ns + i] = atan2(s[3 * i + 1], s[3 * i]);
        if (largest_gap(s + 3 * sub.ns, sub.ns, s + 4 * sub.ns, &end) < 2 * start->dims[1] / start->dims[0]) {
            *out = *start;
            *arc = 2 * HANDS_PI;
            return hands_primitive_volume(out);
        }
    }
    quat q[4] = {quat_normalize(start->pose.rot), frame_with_z(col(&c->axes, 0)), frame_with_z(col(&c->axes, 1)),
                 frame_with_z(col(&c->axes, 2))};
    hands_primitive trial;
    double best = INFINITY, a;
    quat qb = q[0];
    for (int i = 0; i < 4; i++) {
        double v = eval_torus_arc(&sub, q[i], false, &trial, &a);
        if (v < best)
            best = v, qb = q[i];
    }
    double step = ARC_STEP0;
    for (int evals = 0; step > ARC_STEP_MIN && evals < ARC_MAX_EVALS && best < INFINITY;) {
        bool improved = false;
        for (int k = 0; k < 2; k++) /* tilts of the axis; a turn about it changes nothing */
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                quat t = quat_normalize(quat_mul(qb, quat_from_axis_angle(e[k], sgn * step)));
                double v = eval_torus_arc(&sub, t, false, &trial, &a);
                evals++;
                if (v < best * (1 - 1e-9))
                    best = v, qb = t, improved = true;
            }
        if (!improved)
            step *= 0.5;
    }
    /* the search saw a subset: the final choice, against the start's orientation, sees all */
    double v = eval_torus_arc(c, qb, true, out, arc), a0, v0 = eval_torus_arc(c, q[0], true, &trial, &a0);
    if (v0 < v)
        v = v0, *out = trial, *arc = a0;
    if (v < INFINITY) {
        out->dims[1] += c->grow;
        if (*arc < 2 * HANDS_PI)
            *arc = MIN(2 * HANDS_PI, *arc + 2 * c->grow / out->dims[0]);
        v = HANDS_PI * out->dims[0] * out->dims[1] * out->dims[1] * *arc;
    }
    if (v >= hands_primitive_volume(start)) { /* no smaller than the whole torus it started from */
        *out = *start;
        *arc = 2 * HANDS_PI;
        v = hands_primitive_volume(out);
    }
    return v;
}

/* ---- inside tests ---- */

fit_prep fit__prep(const hands_primitive *p)
{
    m3 r = m3_from_quat(quat_normalize(p->pose.rot));
    fit_prep f = {p->type, {p->dims[0], p->dims[1], p->dims[2]}, m3_transpose(&r), p->pose.pos};
    return f;
}

int fit__count_inside(const hands_primitive *p, const double *pts, int n, int stride)
{
    fit_prep f = fit__prep(p);
    int count = 0;
    for (int i = 0; i < n; i++)
        count += fit__inside(&f, pts + (size_t)i * stride);
    return count;
}

int fit__count_inside_arc(const hands_primitive *p, double arc, const double *pts, int n, int stride)
{
    if (arc >= 2 * HANDS_PI)
        return fit__count_inside(p, pts, n, stride);
    fit_prep f = fit__prep(p);
    double R = p->dims[0], r2 = p->dims[1] * p->dims[1], ch = cos(0.5 * arc);
    int count = 0;
    for (int i = 0; i < n; i++) {
        const double *w = pts + (size_t)i * stride;
        v3 q = m3_apply(&f.rt, v3_make(w[0] - f.pos.x, w[1] - f.pos.y, w[2] - f.pos.z));
        double rho = radius(q.x, q.y), ring = rho - R;
        /* within arc / 2 of +x: cos of the angle from +x at least cos(arc / 2) */
        count += ring * ring + q.z * q.z <= r2 && q.x >= rho * ch;
    }
    return count;
}

int fit__count_inside_cells(const hands_primitive *p, double arc, const fit_cells *s)
{
    fit_prep f = fit__prep(p);
    bool cut = p->type == HANDS_PRIMITIVE_TORUS && arc > 0 && arc < 2 * HANDS_PI;
    double R = p->dims[0], r2 = p->dims[1] * p->dims[1], ch = cos(0.5 * arc), h = s->cell;
    v3 step = m3_apply(&f.rt, v3_make(h, 0, 0)); /* one cell along x, in the local frame */
    int count = 0, nx = s->n[0];
    for (int k = 0; k < s->n[2]; k++)
        for (int j = 0; j < s->n[1]; j++) {
            const unsigned char *row = s->mask + ((size_t)k * s->n[1] + j) * nx;
            if (!memchr(row, 1, (size_t)nx))
                continue;
            v3 w0 = v3_make(s->origin.x + 0.5 * h, s->origin.y + (j + 0.5) * h, s->origin.z + (k + 0.5) * h);
            v3 q0 = m3_apply(&f.rt, v3_sub(w0, f.pos));
            for (int i = 0; i < nx; i++) {
                if (!row[i])
                    continue;
                v3 q = v3_madd(q0, step, i);
                if (!cut) {
                    count += fit__inside_local(&f, q);
                } else {
                    double rho = radius(q.x, q.y), ring = rho - R;
                    count += ring * ring + q.z * q.z <= r2 && q.x >= rho * ch;
                }
            }
        }
    return count;
}
