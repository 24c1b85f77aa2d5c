/* Thumb IK, after Rijpkema & Girard 1991, 2.2.2: resolved-motion-rate control.
 *
 * Each iteration solves dq = J+ e + (I - J+ J) z with the damped least-squares inverse
 * J+ = J^T (J J^T + lambda^2 I)^-1. lambda follows Maciejewski & Klein ("Numerical filtering for
 * the operation of robotic manipulators through kinematically singular configurations", 1988;
 * Maciejewski 1990): zero while the smallest singular value sigma of J stays above a band
 * epsilon, lambda^2 = (1 - (sigma/epsilon)^2) lambda_max^2 inside it. We further scale lambda^2
 * by min(1, |e| / 1 mm) so the damping fades as the tip arrives: near a stretched thumb sigma
 * stays small at the solution, and undamped Gauss-Newton steps then converge quadratically
 * where constant damping would creep. z pulls toward the joint-space goal q1 = q3, q5 = 7/5 q4
 * (gradient of half the squared deviation; hand.h says why it replaces the paper's
 * q3 = 2 (q2 - pi/6)), as the paper's RMRC
 * does along the motion: it acts while the tip travels and fades within the last millimetre so
 * it does not fight the final convergence, and it is left out of damped steps, where
 * J+ J is no projector and it would leak into the task.
 *
 * Joint limits: an active set. A joint at a limit whose step would push it further out is
 * frozen (its Jacobian column and goal term removed) and the step recomputed; every step is
 * clamped into the limits. When an attempt stalls short of the target, the solver restarts from
 * the middle of the limits, from the start posture moved halfway toward it, and from the middle
 * with the axial rotation q1 at a quarter and three quarters of its range, and keeps the best. With a pad direction it always tries five starts (three axial rotations) and keeps the
 * best-facing pad among those on target: the null-space search is local.
 *
 * The linear solves are 3x3 (position) or 5x5 (with the pad direction), by an inline Cholesky
 * factorisation (src/kin/small_solve.c). LAPACKE_dposv does the same job; bench/bench_hand_ik.cpp
 * times both on these systems (thumb_ik_solve_inline_ns vs thumb_ik_solve_lapacke_ns): on this
 * machine (shared, under load) the inline 3x3 solve took 20-40 ns against 520-620 ns through
 * LAPACKE (argument checks, the row-major transposition and the library call cost far more than
 * the 3x3 arithmetic). At ~6 iterations per IK, LAPACKE alone would take ~3.5 us, a third of the
 * 10 us a solve may take at 100,000 solves/s. So the solve stays inline; LAPACKE remains the
 * project's solver for larger systems. No allocation: everything
 * lives on the stack. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "kin/hand_internal.h"
#include "kin/small_solve.h"

#define N 5
#define MAXROWS HANDS_SMALL_MAX

hands_thumb_ik_options hands_thumb_ik_options_defaults(void)
{
    hands_thumb_ik_options o;
    memset(&o, 0, sizeof o);
    o.max_iterations = 100;
    o.tolerance = 1e-7;
    o.max_damping = 0.02;
    o.singular_band = 0.01;
    o.null_gain = 0.5;
    o.max_step = 0.3;
    o.use_direction = 0;
    o.direction = v3_make(0, 0, 1);
    o.direction_tolerance = 1e-3;
    return o;
}

/* Tip, pad normal and the Jacobian columns: position rows and the rate of the pad normal. */
typedef struct thumb_kin {
    v3 tip, pad;
    v3 jp[N]; /* d tip / dq_j */
    v3 jn[N]; /* d pad / dq_j */
} thumb_kin;

static void thumb_kinematics(const hands_hand_model *m, const double *q, thumb_kin *k)
{
    v3 axis[N], origin[N];
    rframe f = m->chain[HANDS_THUMB].base;
    for (int j = 0; j < N; j++) {
        const fast_link *l = &m->fast[HANDS_THUMB][j];
        axis[j] = v3_make(f.R.m[0][2], f.R.m[1][2], f.R.m[2][2]);
        origin[j] = f.p;
        double ct = cos(q[j] + l->theta), st = sin(q[j] + l->theta);
        rframe li = {{{{ct, -st * l->ca, st * l->sa}, {st, ct * l->ca, -ct * l->sa}, {0, l->sa, l->ca}}},
                     {l->a * ct, l->a * st, l->d}};
        f = rframe_mul(&f, &li);
    }
    k->tip = f.p;
    k->pad = v3_make(f.R.m[0][1], f.R.m[1][1], f.R.m[2][1]);
    for (int j = 0; j < N; j++) {
        k->jp[j] = v3_cross(axis[j], v3_sub(k->tip, origin[j]));
        k->jn[j] = v3_cross(axis[j], k->pad);
    }
}

/* The primary task: the tip position (3 rows). */
typedef struct task {
    double J[3][N];
    double e[3];
    double pos_err;
} task;

static void build_task(const thumb_kin *k, v3 target, task *t)
{
    v3 e = v3_sub(target, k->tip);
    t->pos_err = v3_norm(e);
    for (int j = 0; j < N; j++)
        t->J[0][j] = k->jp[j].x, t->J[1][j] = k->jp[j].y, t->J[2][j] = k->jp[j].z;
    t->e[0] = e.x, t->e[1] = e.y, t->e[2] = e.z;
}

/* The secondary task: turn the pad normal n toward dir. Rows: the rate of n along u1 (in the
 * tangent plane, toward dir) and u2 = n x u1; error: the angle along u1. */
typedef struct dir_task {
    double J[2][N];
    double e[2];
    double angle;
} dir_task;

static void build_dir_task(const thumb_kin *k, v3 dir, dir_task *t)
{
    v3 n = k->pad;
    double c = v3_dot(n, dir);
    t->angle = atan2(v3_norm(v3_cross(n, dir)), c);
    v3 fallback = fabs(n.x) < 0.9 ? v3_make(1, 0, 0) : v3_make(0, 1, 0);
    v3 u1 = v3_normalize_or(v3_sub(dir, v3_scale(n, c)), v3_normalize_or(v3_cross(n, fallback), fallback));
    v3 u2 = v3_cross(n, u1);
    for (int j = 0; j < N; j++) {
        t->J[0][j] = v3_dot(u1, k->jn[j]);
        t->J[1][j] = v3_dot(u2, k->jn[j]);
    }
    t->e[0] = t->angle, t->e[1] = 0;
}

/* Maciejewski's damping for smallest squared singular value s2, faded by the task error. */
static double damping2(double s2, double err, double err_ref, const hands_thumb_ik_options *o)
{
    double eps2 = o->singular_band * o->singular_band;
    if (s2 >= eps2)
        return 0;
    double fade = fmin(1.0, err / err_ref);
    return (1 - fmax(s2, 0) / eps2) * o->max_damping * o->max_damping * fade * fade;
}

/* The damped pseudo-inverse of J (m x N, m = 2 or 3, frozen columns dropped), factored once
 * and applied to several right-hand sides: x = J^T (J J^T + lambda^2 I)^-1 r. */
typedef struct dls {
    const double (*J)[N];
    const int *free_;
    int m, ok;
    double lam2;
    double L[MAXROWS][MAXROWS];
} dls;

static void dls_prepare(dls *d, const double (*J)[N], int m, const int *free_, double err, double err_ref,
                        const hands_thumb_ik_options *o)
{
    double A[MAXROWS][MAXROWS] = {{0}};
    d->J = J, d->m = m, d->free_ = free_;
    for (int i = 0; i < m; i++)
        for (int k = 0; k <= i; k++) {
            double a = 0;
            for (int j = 0; j < N; j++)
                a += free_[j] ? J[i][j] * J[k][j] : 0;
            A[i][k] = A[k][i] = a;
        }
    double s2, eps2 = o->singular_band * o->singular_band;
    if (m == 3) {
        /* lambda_min >= det / trace^2 for a symmetric positive semi-definite 3x3 (the other two
         * eigenvalues are at most the trace each): when that bound already clears the band, the
         * eigenvalue itself is not needed */
        double tr = A[0][0] + A[1][1] + A[2][2];
        double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                     A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                     A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
        s2 = det >= eps2 * tr * tr ? eps2 : hands__min_eig3(A);
    } else { /* 2 x 2 */
        double tr = A[0][0] + A[1][1], det = A[0][0] * A[1][1] - A[0][1] * A[0][1];
        s2 = 0.5 * tr - sqrt(fmax(0.25 * tr * tr - det, 0));
    }
    d->lam2 = damping2(s2, err, err_ref, o);
    memcpy(d->L, A, sizeof A);
    for (int i = 0; i < m; i++)
        d->L[i][i] += d->lam2;
    d->ok = hands__cholesky_factor(d->L, m);
    if (!d->ok) { /* exactly singular and undamped: damp fully */
        memcpy(d->L, A, sizeof A);
        for (int i = 0; i < m; i++)
            d->L[i][i] += o->max_damping * o->max_damping + 1e-12;
        d->ok = hands__cholesky_factor(d->L, m);
    }
}

static void dls_apply(const dls *d, const double *r_in, double *x)
{
    double r[MAXROWS] = {0};
    if (d->ok) {
        memcpy(r, r_in, (size_t)d->m * sizeof *r);
        hands__cholesky_apply((const double (*)[MAXROWS])d->L, d->m, r);
    }
    for (int j = 0; j < N; j++) {
        double s = 0;
        for (int i = 0; i < d->m; i++)
            s += d->J[i][j] * r[i];
        x[j] = d->free_[j] ? s : 0;
    }
}

/* One step with the position as primary task and, below it, either the pad direction (task
 * priority: its correction is taken in the primary's null space, dq2 = (J2 N1)+ (e2 - J2 dq1))
 * or the paper's joint-space goal z (dq = J1+ (e1 - J1 z) + z). */
static void step(const task *t, const dir_task *dt, const double *z, const int *free_,
                 const hands_thumb_ik_options *o, double *dq)
{
    dls d1;
    dls_prepare(&d1, (const double (*)[N])t->J, 3, free_, t->pos_err, 1e-3, o);
    /* damped, J+ J is no projector and z would leak into the task: leave it out then */
    double zf[N], r[3];
    for (int j = 0; j < N; j++)
        zf[j] = free_[j] && !dt && d1.lam2 == 0 ? z[j] : 0;
    for (int i = 0; i < 3; i++) {
        double s = t->e[i];
        for (int j = 0; j < N; j++)
            s -= t->J[i][j] * zf[j];
        r[i] = s;
    }
    dls_apply(&d1, r, dq);
    for (int j = 0; j < N; j++)
        dq[j] += zf[j];
    if (!dt)
        return;
    /* N1 = I - J1+ J1, column by column, then J2 N1 */
    double Nm[N][N], J2N[2][N], r2[2], x[N];
    for (int c = 0; c < N; c++) {
        double col[3] = {t->J[0][c], t->J[1][c], t->J[2][c]}, y[N];
        dls_apply(&d1, col, y);
        for (int j = 0; j < N; j++)
            Nm[j][c] = (j == c && free_[j] ? 1.0 : 0.0) - (free_[c] ? y[j] : 0);
    }
    for (int i = 0; i < 2; i++) {
        double s = dt->e[i];
        for (int j = 0; j < N; j++) {
            double a = 0;
            for (int k = 0; k < N; k++)
                a += dt->J[i][k] * Nm[k][j];
            J2N[i][j] = a;
            s -= dt->J[i][j] * dq[j];
        }
        r2[i] = s;
    }
    dls d2;
    dls_prepare(&d2, (const double (*)[N])J2N, 2, free_, dt->angle, 0.05, o);
    dls_apply(&d2, r2, x);
    /* small null-space steps: large ones would leave the target at second order */
    double big = 0;
    for (int j = 0; j < N; j++)
        big = fmax(big, fabs(x[j]));
    double scale = big > 0.05 ? 0.05 / big : 1.0;
    for (int j = 0; j < N; j++)
        dq[j] += scale * x[j];
}

/* Gradient step of the joint-space goal q1 = q3, q5 = 7/5 q4 (hand.h), scaled down near the
 * target. */
static void secondary(const double *q, double gain, double *z)
{
    double r1 = q[0] - q[2], r2 = q[4] - 1.4 * q[3];
    z[0] = -gain * r1;
    z[1] = 0;
    z[2] = gain * r1;
    z[3] = gain * 1.4 * r2;
    z[4] = -gain * r2;
}

typedef struct attempt {
    double q[N];
    double pos_err, dir_err;
    int iterations, reached;
} attempt;

static void solve_from(const hands_hand_model *model, v3 target, const v3 *dir, const double *start,
                       const hands_thumb_ik_options *o, attempt *out)
{
    const hands_digit_spec *d = &model->spec.digit[HANDS_THUMB];
    double q[N];
    memcpy(q, start, sizeof q);
    thumb_kin k;
    task t;
    dir_task dt = {{{0}}, {0}, 0};
    double last_angle = INFINITY;
    int it = 0;
    for (;; it++) {
        thumb_kinematics(model, q, &k);
        build_task(&k, target, &t);
        if (dir)
            build_dir_task(&k, *dir, &dt);
        int at_target = t.pos_err <= o->tolerance;
        /* the direction is refined while it still improves, but never blocks "reached" */
        int dir_done = !dir || dt.angle <= o->direction_tolerance || last_angle - dt.angle < 1e-9;
        if ((at_target && dir_done) || it >= o->max_iterations)
            break;
        last_angle = at_target ? dt.angle : INFINITY;
        double z[N], dq[N];
        /* the joint-space goal acts along the approach and fades in the last millimetre */
        secondary(q, o->null_gain * fmin(1.0, t.pos_err / 1e-3), z);
        int free_[N] = {1, 1, 1, 1, 1};
        for (int round = 0; round <= N; round++) {
            /* approach with the joint-space goal; turn the pad once the tip is close */
            step(&t, dir && t.pos_err < 1e-3 ? &dt : NULL, z, free_, o, dq);
            int changed = 0;
            for (int j = 0; j < N; j++)
                if (free_[j] && ((q[j] <= d->lower[j] + 1e-12 && dq[j] < 0) ||
                                 (q[j] >= d->upper[j] - 1e-12 && dq[j] > 0)))
                    free_[j] = 0, changed = 1;
            if (!changed)
                break;
        }
        double big = 0;
        for (int j = 0; j < N; j++)
            big = fmax(big, fabs(dq[j]));
        double scale = big > o->max_step ? o->max_step / big : 1.0;
        double moved = 0;
        for (int j = 0; j < N; j++) {
            double nq = fmin(fmax(q[j] + scale * dq[j], d->lower[j]), d->upper[j]);
            moved = fmax(moved, fabs(nq - q[j]));
            q[j] = nq;
        }
        if (moved < 1e-14)
            break; /* stalled: a limit or a local minimum of the error */
    }
    memcpy(out->q, q, sizeof q);
    out->pos_err = t.pos_err;
    out->dir_err = dir ? dt.angle : 0;
    out->iterations = it;
    out->reached = t.pos_err <= o->tolerance;
}

static int better(const attempt *a, const attempt *b)
{
    if (a->reached != b->reached)
        return a->reached;
    if (a->reached) /* both on target: the better pad direction */
        return a->dir_err < b->dir_err;
    return a->pos_err < b->pos_err;
}

hands_status hands_thumb_ik(const hands_hand_model *model, hands_vec3 target, const double *q_start,
                            const hands_thumb_ik_options *opts, double *q, hands_ik_result *result,
                            hands_error *err)
{
    hands_thumb_ik_options o = opts ? *opts : hands_thumb_ik_options_defaults();
    if (!model || !q)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "thumb ik: NULL model or output");
    if (!v3_isfinite(target))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "thumb ik: target (%g, %g, %g) is not finite",
                           target.x, target.y, target.z);
    if (o.max_iterations < 1 || !(o.tolerance > 0) || !isfinite(o.max_damping) || o.max_damping < 0 ||
        !(o.singular_band > 0) || !isfinite(o.null_gain) || !(o.max_step > 0) ||
        !(o.direction_tolerance > 0))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "thumb ik: bad options");
    v3 dir = v3_make(0, 0, 1);
    if (o.use_direction) {
        if (!v3_isfinite(o.direction) || v3_norm(o.direction) < 1e-9)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "thumb ik: the pad direction must be a"
                               " finite non-zero vector");
        dir = hand_side_point(model, v3_normalize_or(o.direction, dir));
    }
    const hands_digit_spec *d = &model->spec.digit[HANDS_THUMB];
    double seeds[5][N];
    for (int j = 0; j < N; j++) {
        double s = q_start ? q_start[j] : model->thumb_rest[j];
        if (!isfinite(s))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "thumb ik: start q%d is not finite", j + 1);
        double lo = d->lower[j], hi = d->upper[j], mid = 0.5 * (lo + hi);
        seeds[0][j] = fmin(fmax(s, lo), hi);
        seeds[1][j] = mid;
        seeds[2][j] = 0.5 * (seeds[0][j] + mid);
        seeds[3][j] = j == 0 ? lo + 0.25 * (hi - lo) : mid; /* other axial rotations, for the */
        seeds[4][j] = j == 0 ? hi - 0.25 * (hi - lo) : mid; /* pad direction's sake */
    }
    v3 goal = hand_side_point(model, target);
    const v3 *dp = o.use_direction ? &dir : NULL;
    attempt best, a;
    solve_from(model, goal, dp, seeds[0], &o, &best);
    int total = best.iterations;
    /* restarts: when stuck short of the target; with a pad direction always (the null space
     * is searched locally, so other starts find other pad orientations) */
    int nseeds = 5;
    for (int s = 1; s < nseeds && (!best.reached || o.use_direction); s++) {
        solve_from(model, goal, dp, seeds[s], &o, &a);
        total += a.iterations;
        if (better(&a, &best))
            best = a;
    }
    memcpy(q, best.q, sizeof best.q);
    if (result) {
        v3 tip;
        hands__thumb_fk_fast(model, q, &tip, NULL);
        result->tip = hand_side_point(model, tip);
        result->error = v3_dist(result->tip, target);
        result->status = best.reached ? HANDS_IK_REACHED : HANDS_IK_CLAMPED;
        result->iterations = total;
        result->direction_error = best.dir_err;
    }
    return HANDS_OK;
}
