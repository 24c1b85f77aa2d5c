/* The analytic IK seed of the arm.
 *
 * The wrist centre depends on the shoulder's three joints and the elbow only, so the elbow angle
 * follows from the shoulder-wrist distance (law of cosines) and the elbow lies on a circle about
 * the shoulder-wrist axis. For each swivel angle psi on that circle the humerus and forearm
 * directions fix frame 3, from which the shoulder's Cardan angles follow (two branches); the
 * target orientation seen from frame 4 then fixes pronation and the two wrist angles (two
 * branches). We keep the swivel angle and branches nearest the rest posture within the limits.
 *
 * All vectors here are in chain frame 0 coordinates. With c_j = cos q_j, s_j = sin q_j, the
 * DH table of arm_model.c gives (worked by hand from Rz Rx products):
 *   humerus direction (distal)    h  = (c0 c1, s0 c1, s1)
 *   frame 2 x axis                x2 = (-s1 c0, -s1 s0, c1),  z2 = -h
 *   frame 3 x axis                x3 = -s2 x2 + c2 y2,        y3 = -h
 *   frame 4                       x4 = c3 x3 + s3 y3, z4 = -forearm direction
 *   in frame 4 coordinates: palm Z = (c5 s4, -c5 c4, -s5), frame 6 x = (-s5 s4, s5 c4, -c5),
 *   frame 6 y = (c4, s4, 0), and palm X = c6 x6 + s6 y6. */
#include <string.h>

#include "kin/arm_model.h"

typedef struct seed_ctx {
    const hands_arm_model *m;
    v3 n, u, v;          /* shoulder-wrist axis and two unit vectors normal to it */
    v3 w;                /* wrist centre used (distance clamped to the elbow's range) */
    double c, r;         /* elbow circle: centre at c n, radius r */
    double c3, s3, q3;   /* elbow */
    v3 X, Z;             /* target palm X and Z axes */
} seed_ctx;

static double wrap_cost(const hands_arm_model *m, int j, double *q)
{
    *q = hands__arm_wrap(*q, m->p.lower[j], m->p.upper[j]);
    return hands__arm_joint_cost(m, j, *q);
}

/* Picks the cheaper of branch a and its twin b (joint i0..i0+2); returns its cost. */
static double pick_branch(const hands_arm_model *m, int i0, double *a, double *b, double *q)
{
    double ca = 0, cb = 0;
    for (int k = 0; k < 3; k++) {
        ca += wrap_cost(m, i0 + k, &a[k]);
        cb += wrap_cost(m, i0 + k, &b[k]);
    }
    const double *best = ca <= cb ? a : b;
    for (int k = 0; k < 3; k++)
        q[i0 + k] = best[k];
    return ca <= cb ? ca : cb;
}

/* Angles for the swivel angle whose cosine and sine are cp, sp into q (7); returns their cost. */
static double solve_cs(const seed_ctx *s, double cp, double sp, double *q)
{
    const hands_arm_model *m = s->m;
    v3 sw = v3_add(v3_scale(s->u, cp), v3_scale(s->v, sp));
    v3 e = v3_add(v3_scale(s->n, s->c), v3_scale(sw, s->r));
    v3 h = v3_scale(e, 1.0 / m->upper_arm);
    v3 f = v3_scale(v3_sub(s->w, e), 1.0 / m->forearm);
    /* x3: normal to the humerus in the arm's plane, toward the forearm */
    v3 x3;
    if (s->s3 > 1e-3)
        x3 = v3_normalize_or(v3_madd(f, h, -v3_dot(f, h)), sw);
    else /* nearly straight: the swivel direction alone orients the elbow axis */
        x3 = v3_normalize_or(v3_madd(v3_neg(sw), h, v3_dot(sw, h)), v3_neg(sw));
    v3 y3 = v3_neg(h);

    /* shoulder: branch a has cos q1 >= 0, branch b is (q0 + pi, pi - q1, q2 + pi) */
    double rho = sqrt(h.x * h.x + h.y * h.y), c0, s0;
    double a[3], b[3];
    if (rho > 1e-12) {
        c0 = h.x / rho, s0 = h.y / rho;
        a[0] = atan2(h.y, h.x);
    } else { /* humerus along the flexion axis: q0 is free, keep it at rest */
        a[0] = m->p.rest[0], c0 = cos(a[0]), s0 = sin(a[0]);
    }
    a[1] = atan2(h.z, rho);
    v3 x2 = v3_make(-h.z * c0, -h.z * s0, rho);
    v3 y2 = v3_cross(v3_neg(h), x2);
    a[2] = atan2(-v3_dot(x3, x2), v3_dot(x3, y2));
    b[0] = a[0] + HANDS_PI, b[1] = HANDS_PI - a[1], b[2] = a[2] + HANDS_PI;
    double cost = pick_branch(m, 0, a, b, q);

    q[3] = s->q3;
    cost += hands__arm_joint_cost(m, 3, s->q3);

    /* frame 4, then the wrist: branch a has cos q5 >= 0, branch b (q4 + pi, pi - q5, q6 + pi) */
    v3 x4 = v3_add(v3_scale(x3, s->c3), v3_scale(y3, s->s3));
    v3 z4 = v3_add(v3_scale(x3, -s->s3), v3_scale(y3, s->c3));
    v3 y4 = v3_cross(z4, x4);
    v3 Z4 = v3_make(v3_dot(s->Z, x4), v3_dot(s->Z, y4), v3_dot(s->Z, z4));
    v3 X4 = v3_make(v3_dot(s->X, x4), v3_dot(s->X, y4), v3_dot(s->X, z4));
    double c5 = sqrt(Z4.x * Z4.x + Z4.y * Z4.y), s5 = -Z4.z, c4, s4;
    if (c5 > 1e-12) {
        s4 = Z4.x / c5, c4 = -Z4.y / c5;
        a[0] = atan2(Z4.x, -Z4.y);
    } else { /* palm Z along the forearm: pronation is free, keep it at rest */
        a[0] = m->p.rest[4], c4 = cos(a[0]), s4 = sin(a[0]);
    }
    a[1] = atan2(s5, c5);
    v3 x6 = v3_make(-s5 * s4, s5 * c4, -c5), y6 = v3_make(c4, s4, 0);
    a[2] = atan2(v3_dot(X4, y6), v3_dot(X4, x6));
    b[0] = a[0] + HANDS_PI, b[1] = HANDS_PI - a[1], b[2] = a[2] + HANDS_PI;
    return cost + pick_branch(m, 4, a, b, q);
}

static void setup(seed_ctx *s, const hands_arm_model *m, const rframe *target)
{
    s->m = m;
    const m3 *R0 = &m->right.base.R;
    m3 R0t = m3_transpose(R0);
    m3 Rt = m3_mul(&R0t, &target->R);
    s->X = v3_make(Rt.m[0][0], Rt.m[1][0], Rt.m[2][0]);
    s->Z = v3_make(Rt.m[0][2], Rt.m[1][2], Rt.m[2][2]);
    v3 w0 = m3_apply(&R0t, v3_sub(target->p, m->right.base.p));
    double d = v3_norm(w0);
    s->n = d > 1e-9 ? v3_scale(w0, 1.0 / d) : v3_make(0, 1, 0); /* at the shoulder: forward */
    d = fmin(fmax(d, m->dmin), m->dmax);
    s->w = v3_scale(s->n, d);
    double a = m->upper_arm, b = m->forearm;
    /* law of cosines, d^2 = a^2 + b^2 + 2ab cos q, in its half-angle form (exact near 0 and
     * pi, where acos loses half the digits): (a+b)^2 - d^2 = 4ab sin^2(q/2),
     * d^2 - (a-b)^2 = 4ab cos^2(q/2) */
    s->q3 = 2 * atan2(sqrt(fmax((a + b) * (a + b) - d * d, 0)), sqrt(fmax(d * d - (a - b) * (a - b), 0)));
    s->c3 = cos(s->q3), s->s3 = sin(s->q3);
    s->c = (a * a - b * b + d * d) / (2 * d);
    s->r = sqrt(fmax(a * a - s->c * s->c, 0));
    /* swivel reference: the elbow's direction when it hangs down (x0), or lateral (z0) when the
     * arm points straight down or up */
    v3 g = fabs(s->n.x) < 0.9 ? v3_make(1, 0, 0) : v3_make(0, 0, 1);
    s->u = v3_normalize_or(v3_madd(g, s->n, -v3_dot(g, s->n)), v3_make(0, 1, 0));
    s->v = v3_cross(s->n, s->u);
}

static double solve_at(const seed_ctx *s, double psi, double *q)
{
    return solve_cs(s, cos(psi), sin(psi), q);
}

#define GOLDEN_STEPS 8

/* Golden-section search for the cheapest swivel angle in [lo, hi] around a sample; returns the
 * best angle found, its cost in *fbest. Where a joint limit bounds the optimum the final bracket
 * straddles the bound, so its ends are candidates too: one of them lies inside the limits,
 * which spares the polish a clamped start. */
static double refine(const seed_ctx *s, double lo, double hi, double psi0, double f0, double *fbest)
{
    double tmp[HANDS_ARM_JOINTS];
    const double g = 0.5 * (sqrt(5.0) - 1);
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = solve_at(s, x1, tmp), f2 = solve_at(s, x2, tmp);
    for (int it = 0; it < GOLDEN_STEPS; it++) {
        if (f1 < f2) {
            hi = x2, x2 = x1, f2 = f1;
            x1 = hi - g * (hi - lo), f1 = solve_at(s, x1, tmp);
        } else {
            lo = x1, x1 = x2, f1 = f2;
            x2 = lo + g * (hi - lo), f2 = solve_at(s, x2, tmp);
        }
    }
    double cand[5] = {psi0, x1, x2, lo, hi}, fc[5] = {f0, f1, f2, 0, 0};
    fc[3] = solve_at(s, lo, tmp);
    fc[4] = solve_at(s, hi, tmp);
    int b = 0;
    for (int i = 1; i < 5; i++)
        if (fc[i] < fc[b])
            b = i;
    *fbest = fc[b];
    return cand[b];
}

/* Vertex abscissa of the parabola through (a, fa), (b, fb), (c, fc); b if it is degenerate. */
static double vertex(double a, double fa, double b, double fb, double c, double fc)
{
    double p = (b - a) * (fb - fc), q = (b - c) * (fb - fa);
    double den = 2 * (p - q);
    return fabs(den) > 1e-300 ? b - ((b - a) * p - (b - c) * q) / den : b;
}

/* Two steps of successive parabolic interpolation from the best sample (offset 0, cost f0) and
 * its neighbours at -step, +step, all three within the limits: the cost is smooth there, and
 * two steps land within ~1e-3 rad of the minimum. Returns the best angle, its cost in *fbest. */
static double parabolic(const seed_ctx *s, double psi, double step, double fm, double f0, double fp, double *fbest)
{
    double tmp[HANDS_ARM_JOINTS];
    double xa = -step, xb = 0, xc = step, fa = fm, fb = f0, fc = fp; /* fb is the least */
    for (int it = 0; it < 2; it++) {
        double x = vertex(xa, fa, xb, fb, xc, fc);
        if (!(x > xa && x < xc) || x == xb)
            break;
        double f = solve_at(s, psi + x, tmp);
        if (hands__arm_violation(s->m, tmp) > 0 || f >= fb) { /* narrow the bracket only */
            if (x < xb)
                xa = x, fa = f;
            else
                xc = x, fc = f;
            continue;
        }
        if (x < xb)
            xc = xb, fc = fb;
        else
            xa = xb, fa = fb;
        xb = x, fb = f;
    }
    *fbest = fb;
    return psi + xb;
}

/* One sample of a scan: its cost and whether its angles are within the limits. */
typedef struct sample {
    double f;
    int ok;
} sample;

/* What a screen keeps of a scan's samples: the least joint-limit violation and its angles; a
 * scan whose least exceeds `refuse` skips its refinement (refused set). */
typedef struct screen_track {
    double refuse, least;
    double q[HANDS_ARM_JOINTS];
    int refused;
} screen_track;

/* Samples n swivel angles psi0, psi0 + step, ... (`circular`: the n samples close the circle)
 * and refines the best: by parabolic steps where it and its neighbours are within the limits,
 * else by golden section (a limit may bound the optimum). Returns the angle found and its cost
 * in *fbest. track (NULL: none) keeps the least violation and refuses as above. */
static double scan(const seed_ctx *s, double psi0, double step, int n, int circular, double *fbest,
                   screen_track *track)
{
    double tmp[HANDS_ARM_JOINTS];
    const double cs = cos(step), ss = sin(step);
    double c = cos(psi0), sn = sin(psi0);
    sample first = {INFINITY, 0}, prev = first, best = first, before = first, after = first;
    int kb = -1, want_after = 0;
    for (int k = 0; k < n; k++) {
        double t = c * cs - sn * ss;
        sample cur = {solve_cs(s, c, sn, tmp), 0};
        double v = hands__arm_violation(s->m, tmp);
        cur.ok = v == 0;
        if (track && v < track->least)
            track->least = v, memcpy(track->q, tmp, sizeof tmp);
        if (want_after)
            after = cur, want_after = 0;
        if (cur.f < best.f)
            best = cur, kb = k, before = prev, want_after = 1, after.ok = 0;
        if (k == 0)
            first = cur;
        prev = cur;
        sn = sn * cs + c * ss, c = t; /* rotate (c, sn) by one step */
    }
    if (kb < 0) /* every cost infinite: cannot happen with finite targets */
        kb = 0;
    if (track && track->least > track->refuse) {
        track->refused = 1;
        *fbest = best.f;
        return psi0 + kb * step;
    }
    if (circular && kb == 0)
        before = prev;
    if (circular && kb == n - 1)
        after = first;
    int has_neighbours = (kb > 0 || circular) && (kb < n - 1 || circular);
    double psi = psi0 + kb * step;
    if (has_neighbours && before.ok && best.ok && after.ok)
        return parabolic(s, psi, step, before.f, best.f, after.f, fbest);
    return refine(s, psi - step, psi + step, psi, best.f, fbest);
}

/* The swivel angle bringing the humerus nearest to the shoulder's flexion axis z0 (either
 * way), and how near: cos of the angle left between them. The humerus direction is
 * h = (c n + r (cos psi u + sin psi v)) / Lu. */
static double gimbal_swivel(const seed_ctx *s, double *cos_left)
{
    double psi = atan2(s->v.z, s->u.z), amp = hypot(s->u.z, s->v.z);
    double up = (s->c * s->n.z + s->r * amp) / s->m->upper_arm;
    double down = (s->c * s->n.z - s->r * amp) / s->m->upper_arm;
    if (-down > up)
        psi += HANDS_PI, up = -down;
    *cos_left = up;
    return psi;
}

/* Near the shoulder's gimbal the angles q0, q2 swing fast with the swivel angle, and the only
 * feasible swivel interval can be narrower than the sampling step. When the elbow circle brings
 * the humerus within 20 deg of the gimbal, the window where the swing happens (about
 * +-3 beta Lu / r for a closest approach beta) gets 8 samples of its own. Returns the best
 * swivel angle there and its cost in *f, or NAN if the circle stays away. */
static double gimbal_window(const seed_ctx *s, double *f)
{
    double near, gpsi = gimbal_swivel(s, &near);
    if (near < cos(20 * HANDS_PI / 180) || s->r < 1e-6)
        return NAN;
    double beta = acos(fmin(near, 1));
    double half = fmin(HANDS_PI, 3 * fmax(beta, 0.01) * s->m->upper_arm / s->r);
    return scan(s, gpsi - half, half / 3.5, 8, 0, f, NULL);
}

/* Keeps the cheaper of (*psi, *f) and (p, fp). */
static void keep_best(double *psi, double *f, double p, double fp)
{
    if (fp < *f)
        *psi = p, *f = fp;
}

/* The sampled search and, near the gimbal, its window: the best swivel angle and its cost. */
static double coarse(const seed_ctx *s, int samples, double *q, double *f, screen_track *track)
{
    double psi = scan(s, 0, 2 * HANDS_PI / samples, samples, 1, f, track);
    if (track && track->refused)
        return psi;
    solve_at(s, psi, q);
    /* the best is outside the limits, or its humerus near the gimbal (where the cost is rugged
     * and may hide a narrow cheaper basin): look in the gimbal window */
    if (hands__arm_violation(s->m, q) > 0 || fabs(sin(q[1])) > cos(20 * HANDS_PI / 180)) {
        double fg, pg = gimbal_window(s, &fg);
        if (!isnan(pg))
            keep_best(&psi, f, pg, fg);
    }
    return psi;
}

double hands__arm_seed(const hands_arm_model *m, const rframe *target, int samples, double *q)
{
    seed_ctx s;
    setup(&s, m, target);
    double f, psi = coarse(&s, samples, q, &f, NULL);
    solve_at(&s, psi, q);
    /* still outside the limits: on a grid 8 times finer (the feasible interval may fall
     * between coarse samples) */
    if (hands__arm_violation(m, q) > 0) {
        double ff, pf = scan(&s, 0, 2 * HANDS_PI / (8 * samples), 8 * samples, 1, &ff, NULL);
        keep_best(&psi, &f, pf, ff);
    }
    return solve_at(&s, psi, q);
}

double hands__arm_seed_coarse(const hands_arm_model *m, const rframe *target, int samples, double *q)
{
    seed_ctx s;
    setup(&s, m, target);
    double f, psi = coarse(&s, samples, q, &f, NULL);
    return solve_at(&s, psi, q);
}

int hands__arm_seed_screen(const hands_arm_model *m, const rframe *target, int samples, double refuse, double *q)
{
    seed_ctx s;
    setup(&s, m, target);
    screen_track track = {refuse, INFINITY, {0}, 0};
    double f, psi = coarse(&s, samples, q, &f, &track);
    if (track.refused) {
        memcpy(q, track.q, sizeof track.q);
        return 0;
    }
    solve_at(&s, psi, q);
    return 1;
}

/* The range [lo, hi] of cos over the angle interval [a, b] (b - a < 2 pi). */
static void cos_range(double a, double b, double *lo, double *hi)
{
    double ca = cos(a), cb = cos(b);
    *lo = fmin(ca, cb), *hi = fmax(ca, cb);
    for (int k = -2; k <= 2; k++) { /* the extremes inside: multiples of pi */
        double x = k * HANDS_PI;
        if (x > a && x < b)
            *lo = k % 2 ? -1 : *lo, *hi = k % 2 ? *hi : 1;
    }
}

double hands__arm_bend_excess(const hands_arm_model *m, const rframe *target)
{
    seed_ctx s;
    setup(&s, m, target);
    /* palm X . forearm = cos q5 cos q6 (frame 4: the forearm is -z4, palm X = c6 x6 + s6 y6);
     * the forearm runs from the elbow, c n + r (cos psi u + sin psi v), to the wrist at d n */
    double d = v3_dot(s.w, s.n), xn = v3_dot(s.X, s.n), xu = v3_dot(s.X, s.u), xv = v3_dot(s.X, s.v);
    double best = ((d - s.c) * xn + s.r * sqrt(xu * xu + xv * xv)) / m->forearm;
    double l5, h5, l6, h6;
    cos_range(m->p.lower[5], m->p.upper[5], &l5, &h5);
    cos_range(m->p.lower[6], m->p.upper[6], &l6, &h6);
    double least = fmin(fmin(l5 * l6, l5 * h6), fmin(h5 * l6, h5 * h6));
    return acos(fmax(-1, fmin(1, best))) - acos(fmax(-1, fmin(1, least)));
}

static int shoulder_within(const hands_arm_model *m, const double *q)
{
    for (int j = 0; j < 3; j++)
        if (q[j] < m->p.lower[j] || q[j] > m->p.upper[j])
            return 0;
    return 1;
}

/* Near the shoulder's gimbal posture (cos q1 -> 0, humerus along the flexion axis) the frame-3
 * x axis depends on q2 - q0 only (on q0 + q2 when q1 -> -90 deg): at q1 = 90 deg,
 * x3 = (sin(q2 - q0), cos(q2 - q0), 0). The exact q0 swings fast with the swivel angle there,
 * so the feasible swivel interval can be too narrow for the sampled search. Sliding q0 and q2
 * together, keeping that combination, finds shoulder angles within the limits that are off by
 * about cos q1 times the slide; the least-squares polish makes them exact. */
static void gimbal_slide(const hands_arm_model *m, double *q)
{
    const hands_arm_params *p = &m->p;
    double sg = sin(q[1]) > 0 ? 1 : -1; /* q2 = sg * q0 + k */
    double k = q[2] - sg * q[0];
    double cand[5] = {0.5 * (p->rest[0] + sg * (p->rest[2] - k)), p->lower[0], p->upper[0],
                      sg * (p->lower[2] - k), sg * (p->upper[2] - k)};
    double best = INFINITY, b0 = q[0], b2 = q[2];
    for (int i = 0; i < 5; i++) {
        double q0 = hands__arm_wrap(cand[i], p->lower[0], p->upper[0]);
        double q2 = hands__arm_wrap(sg * q0 + k, p->lower[2], p->upper[2]);
        double c = hands__arm_joint_cost(m, 0, q0) + hands__arm_joint_cost(m, 2, q2);
        if (c < best)
            best = c, b0 = q0, b2 = q2;
    }
    q[0] = fmin(fmax(b0, p->lower[0]), p->upper[0]); /* candidates on a bound may round past it */
    q[2] = fmin(fmax(b2, p->lower[2]), p->upper[2]);
}

int hands__arm_seed_gimbal(const hands_arm_model *m, const rframe *target, double *q)
{
    seed_ctx s;
    setup(&s, m, target);
    double near, psi = gimbal_swivel(&s, &near);
    if (near < cos(6 * HANDS_PI / 180))
        return 0; /* the elbow circle keeps the humerus away from the gimbal */
    solve_at(&s, psi, q);
    if (!shoulder_within(m, q))
        gimbal_slide(m, q);
    return 1;
}
