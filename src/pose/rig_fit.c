/* Fitting a hand model's joint angles (and the default model's size) to a pose given as joint
 * positions (hands_posture_fit, hands_posture_fit_size in include/hands/rig.h).
 *
 * Each digit is fitted on its own: its metacarpal and knuckle are fixed in the palm, so only
 * its three distal joints move with its angles. The fit minimises the sum of their squared
 * distances to the pose's by Levenberg-Marquardt with box constraints handled by an active set
 * (a parameter at a limit whose gradient pushes it outward is held there for the step) and the
 * step clamped into the limits; Jacobians are analytic: joint j turns about the z axis of the
 * frame before its link, so a point p after it moves by z_j x (p - o_j) per radian. Everything is
 * computed on the right-hand chains (a left hand's pose is mirrored first); nothing allocates. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "kin/chain.h"
#include "kin/small_solve.h"
#include "pose/rig_internal.h"

#define NPTS 3          /* moving joints per digit */
#define NRES (3 * NPTS) /* residual components */
#define EXACT_COST 1e-22 /* m^2: a start that gets here has found the pose (1e-11 m) */

typedef struct fit_digit {
    chain c;                     /* the right-hand chain, frame 0 in the palm */
    int finger;                  /* 0 thumb, 1 a finger */
    int np;                      /* parameters: thumb 5, finger 3 (coupled) or 4 (free DIP) */
    const hands_coupling *coupling; /* finger with the coupling: q4 = f(q3); else NULL */
    double lo[HANDS_MAX_DOF], hi[HANDS_MAX_DOF];
    int frame_of[NPTS];          /* chain frame of each moving joint */
    v3 target[NPTS];
    double w[NPTS];              /* 1 present, 0 absent */
    int *evals;
} fit_digit;

typedef struct hand_fit {
    fit_digit d[HANDS_FINGER_COUNT];
    v3 fixed[HANDS_JOINT_COUNT]; /* model positions of the joints fixed in the palm */
    int is_fixed[HANDS_JOINT_COUNT];
    int evals;
} hand_fit;

hands_posture_fit_options hands_posture_fit_options_defaults(void)
{
    hands_posture_fit_options o = {100, 1e-12, 0, 0.25};
    return o;
}

static double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* ---- one digit ----------------------------------------------------------------------------- */

static void setup_digit(fit_digit *d, const hands_digit_spec *s, int f, int free_dip, const v3 *target,
                        const unsigned char *present, int *evals)
{
    memset(d, 0, sizeof *d);
    d->c.n = s->dof;
    d->c.base = rframe_from_xform(xform_make(quat_normalize(s->base.rot), s->base.pos));
    d->c.tool = rframe_identity();
    for (int j = 0; j < s->dof; j++)
        d->c.link[j] = s->link[j];
    d->finger = f != HANDS_THUMB;
    d->evals = evals;
    for (int j = 0; j < s->dof; j++)
        d->lo[j] = s->lower[j], d->hi[j] = s->upper[j];
    if (d->finger) {
        double a = hands_coupling_eval(&s->coupling, s->lower[2], NULL);
        double b = hands_coupling_eval(&s->coupling, s->upper[2], NULL);
        d->lo[3] = fmin(a, b), d->hi[3] = fmax(a, b);
        d->np = free_dip ? 4 : 3;
        d->coupling = free_dip ? NULL : &s->coupling;
    } else {
        d->np = 5;
    }
    int first = hands__rig_first_joint(f) + (d->finger ? 2 : 1);
    for (int i = 0; i < NPTS; i++) {
        d->frame_of[i] = d->finger ? 1 + i : 2 + i;
        d->target[i] = target[first + i];
        d->w[i] = present[first + i] ? 1.0 : 0.0;
    }
}

/* The chain's angles for parameters p; *slope = dq4/dq3 of a coupled finger. */
static void digit_q(const fit_digit *d, const double *p, double *q, double *slope)
{
    *slope = 0;
    for (int j = 0; j < d->np; j++)
        q[j] = p[j];
    if (d->coupling)
        q[3] = hands_coupling_eval(d->coupling, p[2], slope);
}

/* Residuals r[NRES] (model - target, weighted), Jacobian J[NRES][np] if J; returns the cost. */
static double digit_eval(const fit_digit *d, const double *p, double *r, double J[NRES][HANDS_MAX_DOF],
                         rframe *frames)
{
    double q[HANDS_MAX_DOF], slope;
    digit_q(d, p, q, &slope);
    chain_fk(&d->c, q, frames);
    (*d->evals)++;
    double cost = 0;
    for (int i = 0; i < NPTS; i++) {
        v3 pt = frames[d->frame_of[i]].p;
        v3 e = v3_scale(v3_sub(pt, d->target[i]), d->w[i]);
        r[3 * i] = e.x, r[3 * i + 1] = e.y, r[3 * i + 2] = e.z;
        cost += v3_norm2(e);
        if (!J)
            continue;
        v3 col[HANDS_MAX_DOF];
        for (int j = 0; j < d->c.n; j++) {
            if (j > d->frame_of[i]) {
                col[j] = v3_make(0, 0, 0);
                continue;
            }
            const rframe *before = j == 0 ? &d->c.base : &frames[j - 1];
            v3 axis = v3_make(before->R.m[0][2], before->R.m[1][2], before->R.m[2][2]);
            col[j] = v3_scale(v3_cross(axis, v3_sub(pt, before->p)), d->w[i]);
        }
        if (d->coupling)
            col[2] = v3_madd(col[2], col[3], slope);
        for (int j = 0; j < d->np; j++) {
            J[3 * i][j] = col[j].x;
            J[3 * i + 1][j] = col[j].y;
            J[3 * i + 2][j] = col[j].z;
        }
    }
    return cost;
}

/* Bounded Levenberg-Marquardt from p (inside the limits; updated). Returns the cost reached. */
static double digit_lm(const fit_digit *d, double *p, int max_iterations, double tolerance)
{
    double r[NRES], J[NRES][HANDS_MAX_DOF], rt[NRES], Jt[NRES][HANDS_MAX_DOF];
    rframe fr[HANDS_CHAIN_MAX];
    int n = d->np;
    for (int j = 0; j < n; j++)
        p[j] = clampd(p[j], d->lo[j], d->hi[j]);
    double cost = digit_eval(d, p, r, J, fr), lambda = 1e-3;
    for (int it = 0; it < max_iterations && cost > EXACT_COST; it++) {
        double A[HANDS_MAX_DOF][HANDS_MAX_DOF], g[HANDS_MAX_DOF];
        for (int a = 0; a < n; a++) {
            g[a] = 0;
            for (int k = 0; k < NRES; k++)
                g[a] += J[k][a] * r[k];
            for (int b = 0; b <= a; b++) {
                double s = 0;
                for (int k = 0; k < NRES; k++)
                    s += J[k][a] * J[k][b];
                A[a][b] = A[b][a] = s;
            }
        }
        int fi[HANDS_MAX_DOF], nf = 0;
        for (int j = 0; j < n; j++) {
            int held = (p[j] <= d->lo[j] && g[j] > 0) || (p[j] >= d->hi[j] && g[j] < 0);
            if (!held)
                fi[nf++] = j;
        }
        if (nf == 0)
            break;
        double step = 0;
        int accepted = 0;
        while (!accepted && lambda < 1e12) {
            double M[HANDS_SMALL_MAX][HANDS_SMALL_MAX], x[HANDS_SMALL_MAX];
            for (int a = 0; a < nf; a++) {
                for (int b = 0; b < nf; b++)
                    M[a][b] = A[fi[a]][fi[b]];
                M[a][a] += lambda * (A[fi[a]][fi[a]] + 1e-9);
                x[a] = -g[fi[a]];
            }
            if (!hands__cholesky_solve(M, nf, x)) {
                lambda *= 10;
                continue;
            }
            double pt[HANDS_MAX_DOF];
            memcpy(pt, p, sizeof pt);
            step = 0;
            for (int a = 0; a < nf; a++) {
                int j = fi[a];
                pt[j] = clampd(p[j] + x[a], d->lo[j], d->hi[j]);
                step = fmax(step, fabs(pt[j] - p[j]));
            }
            double ct = digit_eval(d, pt, rt, Jt, fr);
            if (ct < cost) {
                memcpy(p, pt, sizeof pt);
                memcpy(r, rt, sizeof r);
                memcpy(J, Jt, sizeof J);
                cost = ct;
                lambda = fmax(lambda * 0.3, 1e-12);
                accepted = 1;
            } else {
                lambda *= 4;
                if (step < tolerance)
                    break;
            }
        }
        if (!accepted || step < tolerance)
            break;
    }
    return cost;
}

/* Starts of a digit (parameters, inside the limits); returns how many. rest may be NULL. */
static int digit_starts(const fit_digit *d, const double *rest, double starts[12][HANDS_MAX_DOF])
{
    int n = 0, np = d->np;
    double mid[HANDS_MAX_DOF], zero[HANDS_MAX_DOF];
    for (int j = 0; j < np; j++) {
        mid[j] = 0.5 * (d->lo[j] + d->hi[j]);
        zero[j] = clampd(0, d->lo[j], d->hi[j]);
    }
    if (rest)
        memcpy(starts[n++], rest, sizeof starts[0]);
    memcpy(starts[n++], zero, sizeof starts[0]);
    memcpy(starts[n++], mid, sizeof starts[0]);
    if (d->finger) {
        /* aimed: q1 toward the tip target's direction in frame 0, flexions at rest values */
        v3 t = v3_sub(d->target[NPTS - 1], d->c.base.p);
        v3 local = v3_make(0, 0, 0);
        for (int i = 0; i < 3; i++) { /* R^T t */
            local.x += d->c.base.R.m[i][0] * v3_get(t, i);
            local.y += d->c.base.R.m[i][1] * v3_get(t, i);
        }
        double *s = starts[n++];
        s[0] = clampd(atan2(local.y, local.x) - d->c.link[0].theta, d->lo[0], d->hi[0]);
        s[1] = clampd(0.3, d->lo[1], d->hi[1]);
        s[2] = clampd(0.4, d->lo[2], d->hi[2]);
        if (np == 4)
            s[3] = clampd(0.27, d->lo[3], d->hi[3]);
        if (!rest) {
            double *u = starts[n++];
            memcpy(u, s, sizeof starts[0]);
            u[0] = 0;
        }
        return n;
    }
    for (int c = 0; c < 8; c++) { /* the CMC's corners at a quarter range in, the phalanges mid */
        double *s = starts[n++];
        for (int j = 0; j < np; j++) {
            double r = d->hi[j] - d->lo[j];
            s[j] = j < 3 ? ((c >> j) & 1 ? d->hi[j] - 0.25 * r : d->lo[j] + 0.25 * r) : mid[j];
        }
    }
    return n;
}

/* The best of several starts (and `warm`, if not NULL, first); p receives it. */
static double digit_fit(const fit_digit *d, const double *rest, const double *warm, const hands_posture_fit_options *o,
                        double *p)
{
    double starts[12][HANDS_MAX_DOF];
    int ns = digit_starts(d, rest, starts);
    double best = INFINITY;
    for (int s = -1; s < ns && best > EXACT_COST; s++) {
        double q[HANDS_MAX_DOF] = {0};
        if (s < 0 && !warm)
            continue;
        memcpy(q, s < 0 ? warm : starts[s], sizeof q);
        double c = digit_lm(d, q, o->max_iterations, o->tolerance);
        if (c < best) {
            best = c;
            memcpy(p, q, sizeof q);
        }
    }
    return best;
}

/* ---- the whole hand ------------------------------------------------------------------------- */

static void setup_hand(hand_fit *h, const hands_hand_spec *s, const v3 *target, const unsigned char *present,
                       int free_dip)
{
    int evals = h->evals;
    memset(h, 0, sizeof *h);
    h->evals = evals;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        setup_digit(&h->d[f], &s->digit[f], f, free_dip, target, present, &h->evals);
    h->is_fixed[HANDS__J_WRIST] = 1;
    h->fixed[HANDS__J_THUMB] = s->digit[HANDS_THUMB].base.pos, h->is_fixed[HANDS__J_THUMB] = 1;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        int b = hands__rig_first_joint(f);
        h->fixed[b] = s->digit[f].metacarpal, h->fixed[b + 1] = s->digit[f].base.pos;
        h->is_fixed[b] = h->is_fixed[b + 1] = 1;
    }
    const hands_digit_spec *mid = &s->digit[HANDS_MIDDLE];
    h->fixed[HANDS__J_PALM] = v3_lerp(mid->metacarpal, mid->base.pos, 0.5), h->is_fixed[HANDS__J_PALM] = 1;
}

static double fixed_cost(const hand_fit *h, const v3 *target, const unsigned char *present)
{
    double c = 0;
    for (int k = 0; k < HANDS_JOINT_COUNT; k++)
        if (h->is_fixed[k] && present[k])
            c += v3_norm2(v3_sub(h->fixed[k], target[k]));
    return c;
}

/* The 26 joints of the model at parameters p[5][5] (right-hand palm frame). */
static void hand_positions(const hand_fit *h, double p[HANDS_FINGER_COUNT][HANDS_MAX_DOF], v3 *out)
{
    for (int k = 0; k < HANDS_JOINT_COUNT; k++)
        out[k] = h->fixed[k];
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const fit_digit *d = &h->d[f];
        double q[HANDS_MAX_DOF], slope;
        rframe fr[HANDS_CHAIN_MAX];
        digit_q(d, p[f], q, &slope);
        chain_fk(&d->c, q, fr);
        int first = hands__rig_first_joint(f) + (d->finger ? 2 : 1);
        for (int i = 0; i < NPTS; i++)
            out[first + i] = fr[d->frame_of[i]].p;
    }
}

static void to_state(const hand_fit *h, double p[HANDS_FINGER_COUNT][HANDS_MAX_DOF], hands_hand_state *s)
{
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        double q[HANDS_MAX_DOF], slope;
        digit_q(&h->d[f], p[f], q, &slope);
        if (h->d[f].finger) /* within the limits the coupling's q4 already is; clamp rounding */
            q[3] = clampd(q[3], h->d[f].lo[3], h->d[f].hi[3]);
        memcpy(s->q + hands_finger_offset((hands_finger)f), q, sizeof(double) * (size_t)hands_finger_dof((hands_finger)f));
    }
}

static void fill_result(const hand_fit *h, double p[HANDS_FINGER_COUNT][HANDS_MAX_DOF], const v3 *target,
                        const unsigned char *present, double L, double B, hands_posture_fit_result *res)
{
    v3 pos[HANDS_JOINT_COUNT];
    hand_positions(h, p, pos);
    memset(res, 0, sizeof *res);
    double sum = 0;
    int n = 0;
    res->worst_joint = HANDS__J_WRIST;
    for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
        if (!present[k]) {
            res->residual[k] = -1;
            continue;
        }
        double e = v3_dist(pos[k], target[k]);
        res->residual[k] = e;
        if (k == HANDS__J_WRIST)
            continue;
        sum += e * e, n++;
        if (e > res->max_residual)
            res->max_residual = e, res->worst_joint = k;
    }
    res->rms_residual = n ? sqrt(sum / n) : 0;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        int b = hands__rig_first_joint(f), count = f == HANDS_THUMB ? 4 : 5;
        for (int k = b; k < b + count; k++)
            if (present[k])
                res->digit_max_residual[f] = fmax(res->digit_max_residual[f], res->residual[k]);
    }
    if (present[HANDS__J_PALM]) /* the palm belongs to the middle finger's metacarpal */
        res->digit_max_residual[HANDS_MIDDLE] = fmax(res->digit_max_residual[HANDS_MIDDLE], res->residual[HANDS__J_PALM]);
    res->hand_length = L, res->hand_breadth = B;
    res->evaluations = h->evals;
}

static hands_status check_residual(const hands_posture_fit_result *res, const hands_posture_fit_options *o,
                                   hands_error *err)
{
    if (res->max_residual > o->max_residual_ratio * res->hand_length)
        return hands__fail(err, HANDS_ERR_UNREACHABLE,
                           "joint '%s' stays %.3g m from the nearest pose of the model (more than %g x its hand"
                           " length %.3g m): not a hand pose this hand can take (units, side, or not a hand?)",
                           hands_joint_name(res->worst_joint), res->max_residual, o->max_residual_ratio,
                           res->hand_length);
    return HANDS_OK;
}

static hands_status check_options(const hands_posture_fit_options *o, hands_error *err)
{
    if (o->max_iterations < 1 || !(o->tolerance >= 0) || !(o->max_residual_ratio > 0))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "posture fit options: max_iterations >= 1, tolerance >= 0 and max_residual_ratio > 0");
    return HANDS_OK;
}

hands_status hands_posture_fit(const hands_hand_model *model, const hands_rig_joints *joints,
                               const hands_posture_fit_options *opts, hands_hand_state *state,
                               hands_posture_fit_result *res, hands_error *err)
{
    hands_posture_fit_options o = opts ? *opts : hands_posture_fit_options_defaults();
    if (!model || !state)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "posture fit: NULL model or state");
    hands_status st = check_options(&o, err);
    if (st == HANDS_OK)
        st = hands__rig_check_joints(joints, "posture fit", err);
    if (st != HANDS_OK)
        return st;
    const hands_hand_spec *s = hands_hand_model_spec(model);
    v3 target[HANDS_JOINT_COUNT];
    hands__rig_right_coords(joints, s->side, target);
    hand_fit h;
    h.evals = 0;
    setup_hand(&h, s, target, joints->present, o.free_dip);
    hands_hand_state rest;
    hands_hand_state_rest(model, &rest);
    double p[HANDS_FINGER_COUNT][HANDS_MAX_DOF];
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        double r[HANDS_MAX_DOF] = {0};
        memcpy(r, rest.q + hands_finger_offset((hands_finger)f), sizeof(double) * (size_t)h.d[f].np);
        digit_fit(&h.d[f], r, NULL, &o, p[f]);
    }
    hands_posture_fit_result local;
    hands_posture_fit_result *out = res ? res : &local;
    fill_result(&h, p, target, joints->present, s->hand_length, s->hand_breadth, out);
    st = check_residual(out, &o, err);
    if (st == HANDS_OK)
        to_state(&h, p, state);
    return st;
}

/* ---- the size ------------------------------------------------------------------------------- */

typedef struct size_problem {
    const v3 *target;
    const unsigned char *present;
    const hands_posture_fit_options *o;
    hand_fit h;
    double warm[HANDS_FINGER_COUNT][HANDS_MAX_DOF];  /* the angles at the best size so far */
    double best_cost;
} size_problem;

/* (L, B) pulled into the default model's allowed region; returns the squared distance moved. */
static double project_size(double *L, double *B)
{
    double l = clampd(*L, 0.12, 0.25);
    double b = clampd(*B, fmax(0.05, 0.3 * l), fmin(0.13, 0.65 * l));
    double d = (l - *L) * (l - *L) + (b - *B) * (b - *B);
    *L = l, *B = b;
    return d;
}

static double size_cost(size_problem *sp, double L, double B)
{
    double pen = project_size(&L, &B);
    hands_hand_params hp = {L, B, HANDS_RIGHT, HANDS_PRESET_ANATOMICAL};
    hands_hand_spec s;
    if (hands_hand_spec_default(&hp, &s, NULL) != HANDS_OK)
        return INFINITY;
    setup_hand(&sp->h, &s, sp->target, sp->present, sp->o->free_dip);
    double cost = fixed_cost(&sp->h, sp->target, sp->present), p[HANDS_FINGER_COUNT][HANDS_MAX_DOF];
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        memcpy(p[f], sp->warm[f], sizeof p[f]);
        cost += digit_lm(&sp->h.d[f], p[f], sp->o->max_iterations, 1e-9);
    }
    if (cost < sp->best_cost) {
        sp->best_cost = cost;
        memcpy(sp->warm, p, sizeof p);
    }
    return cost + 10.0 * pen;
}

/* Nelder-Mead on (L, B): x[0] the start; returns the best vertex in x. */
static void nelder_mead(size_problem *sp, double x[2], const double step[2], int max_evals)
{
    double v[3][2] = {{x[0], x[1]}, {x[0] + step[0], x[1]}, {x[0], x[1] + step[1]}}, fv[3];
    int evals = 0;
    for (int i = 0; i < 3; i++, evals++)
        fv[i] = size_cost(sp, v[i][0], v[i][1]);
    while (evals < max_evals) {
        /* order: 0 best, 2 worst */
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2 - i; j++)
                if (fv[j + 1] < fv[j]) {
                    double t = fv[j], a = v[j][0], b = v[j][1];
                    fv[j] = fv[j + 1], v[j][0] = v[j + 1][0], v[j][1] = v[j + 1][1];
                    fv[j + 1] = t, v[j + 1][0] = a, v[j + 1][1] = b;
                }
        double size = fmax(fmax(fabs(v[1][0] - v[0][0]), fabs(v[2][0] - v[0][0])),
                           fmax(fabs(v[1][1] - v[0][1]), fabs(v[2][1] - v[0][1])));
        if (size < 2e-6 && fv[2] - fv[0] <= 1e-12 * fmax(fv[0], 1e-30) + 1e-26)
            break;
        double c[2] = {0.5 * (v[0][0] + v[1][0]), 0.5 * (v[0][1] + v[1][1])};
        double r[2] = {2 * c[0] - v[2][0], 2 * c[1] - v[2][1]};
        double fr = size_cost(sp, r[0], r[1]);
        evals++;
        if (fr < fv[0]) {
            double e[2] = {3 * c[0] - 2 * v[2][0], 3 * c[1] - 2 * v[2][1]};
            double fe = size_cost(sp, e[0], e[1]);
            evals++;
            if (fe < fr)
                v[2][0] = e[0], v[2][1] = e[1], fv[2] = fe;
            else
                v[2][0] = r[0], v[2][1] = r[1], fv[2] = fr;
        } else if (fr < fv[1]) {
            v[2][0] = r[0], v[2][1] = r[1], fv[2] = fr;
        } else {
            int outside = fr < fv[2];
            double k[2] = {outside ? 0.5 * (c[0] + r[0]) : 0.5 * (c[0] + v[2][0]),
                           outside ? 0.5 * (c[1] + r[1]) : 0.5 * (c[1] + v[2][1])};
            double fk = size_cost(sp, k[0], k[1]);
            evals++;
            if (fk < (outside ? fr : fv[2])) {
                v[2][0] = k[0], v[2][1] = k[1], fv[2] = fk;
            } else { /* shrink toward the best */
                for (int i = 1; i < 3; i++, evals++) {
                    v[i][0] = 0.5 * (v[0][0] + v[i][0]), v[i][1] = 0.5 * (v[0][1] + v[i][1]);
                    fv[i] = size_cost(sp, v[i][0], v[i][1]);
                }
            }
        }
    }
    int b = 0;
    for (int i = 1; i < 3; i++)
        if (fv[i] < fv[b])
            b = i;
    x[0] = v[b][0], x[1] = v[b][1];
}

hands_status hands_posture_fit_size(hands_side side, const hands_rig_joints *joints,
                                    const hands_posture_fit_options *opts, hands_hand_params *size,
                                    hands_hand_state *state, hands_posture_fit_result *res, hands_error *err)
{
    hands_posture_fit_options o = opts ? *opts : hands_posture_fit_options_defaults();
    if (!state || (side != HANDS_RIGHT && side != HANDS_LEFT))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "posture size fit: NULL state or bad side");
    hands_status st = check_options(&o, err);
    if (st == HANDS_OK)
        st = hands__rig_check_joints(joints, "posture size fit", err);
    if (st != HANDS_OK)
        return st;
    size_problem sp;
    v3 target[HANDS_JOINT_COUNT];
    hands__rig_right_coords(joints, side, target);
    sp.target = target, sp.present = joints->present, sp.o = &o;
    sp.h.evals = 0;
    double x[2];
    if ((st = hands__rig_size_estimate(target, &x[0], &x[1], err)) != HANDS_OK)
        return st;
    if (!isfinite(x[0]) || !isfinite(x[1]))
        x[0] = 0.19, x[1] = 0.085;
    project_size(&x[0], &x[1]);
    /* angles at the first size from every start, then warm starts along the search */
    hands_hand_params hp = {x[0], x[1], HANDS_RIGHT, HANDS_PRESET_ANATOMICAL};
    hands_hand_spec s;
    if ((st = hands_hand_spec_default(&hp, &s, err)) != HANDS_OK)
        return st;
    setup_hand(&sp.h, &s, target, sp.present, o.free_dip);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        digit_fit(&sp.h.d[f], NULL, NULL, &o, sp.warm[f]);
    sp.best_cost = INFINITY;
    const double step[2] = {0.004, 0.003};
    nelder_mead(&sp, x, step, 120);
    project_size(&x[0], &x[1]);
    hp.hand_length = x[0], hp.hand_breadth = x[1], hp.side = side;
    if ((st = hands_hand_spec_default(&hp, &s, err)) != HANDS_OK)
        return st;
    setup_hand(&sp.h, &s, target, sp.present, o.free_dip);
    double p[HANDS_FINGER_COUNT][HANDS_MAX_DOF];
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        digit_fit(&sp.h.d[f], NULL, sp.warm[f], &o, p[f]);
    hands_posture_fit_result local;
    hands_posture_fit_result *out = res ? res : &local;
    fill_result(&sp.h, p, target, sp.present, x[0], x[1], out);
    st = check_residual(out, &o, err);
    if (st == HANDS_OK) {
        to_state(&sp.h, p, state);
        if (size)
            *size = hp;
    }
    return st;
}
