/* Relaxed pinches (paper 3.3, 4.4.4): the thumb's pad placed against a finger's pad, the two
 * pads facing, the distal link capsules touching to within 0.1 mm, no two links of different
 * digits overlapping.
 *
 * 1. Pads facing. The thumb's five angles and the finger's q1..q3 (q4 coupled) are solved
 *    together by damped Gauss-Newton inside their limits (analytic Jacobian): the thumb tip on
 *    the finger's pad point pushed out along its pad normal n by s0, the sum of the two distal
 *    radii (where the pads just touch when both distal links are perpendicular to n), and the
 *    thumb's pad normal on -n. The pad rows are weighted by pad_weight (m per unit of normal),
 *    so the position is met first and the pads come as close to facing as the limits allow. The
 *    pads can face along a one-parameter family of postures; a weak pull (naturalness) toward a
 *    natural pulp pinch, which is also where the search starts, picks the member nearest it.
 *    The thumb IK's pad direction alone cannot do this: with the finger held, a thumb inside its
 *    limits rarely faces the finger's pad (docs/hand-model.md).
 * 2. The links are not quite perpendicular to n, so a 1-D search on s moves the thumb target
 *    along n: the gap g(s) grows about one for one with s. Secant steps (slope 1 to begin with),
 *    kept inside the bracket once one is known and bisected when a step would leave it, aim at
 *    the middle of [gap_min, gap_max] and stop as soon as g is in it. Each step re-solves the
 *    thumb IK for position only, warm-started with the null-space goal off, so the pad keeps the
 *    direction step 1 gave it.
 * 3. The pinch is accepted when no link of the thumb or the finger overlaps a link of another
 *    digit (finger metacarpals included; only the two distal links, which touch on purpose, are
 *    exempt). Otherwise the second start is tried; when neither works the pads' weight is
 *    lowered (the tips must meet; the pads face as well as they then can) from where the two
 *    stopped and from the natural starts, and the pinch whose pads face best is kept. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "pose/pose_internal.h"

hands_pinch_options hands_pinch_options_defaults(void)
{
    hands_pinch_options o;
    o.pad_weight = 0.002;
    o.naturalness = 1.5e-6;
    o.max_iterations = 60;
    o.gap_min = 1e-5;
    o.gap_max = 1e-4;
    o.max_steps = 40;
    return o;
}

/* The thumb's distal capsule (the last one hands__digit_capsules writes). */
static pose_capsule thumb_distal(const hands_hand_model *m, const double *q)
{
    pose_capsule c[HANDS_MAX_DOF];
    int n = hands__digit_capsules(m, HANDS_THUMB, q, c);
    return c[n - 1];
}

/* Thumb on point + s normal from the warm start q (updated); 0 and the gap when reached. */
static int gap_at(const hands_hand_model *m, const hands__touch *t, double s, double *q, double *gap)
{
    hands_thumb_ik_options o = hands_thumb_ik_options_defaults();
    o.null_gain = 0;
    double qn[HANDS_THUMB_DOF];
    hands_ik_result r;
    if (hands_thumb_ik(m, v3_madd(t->point, t->normal, s), q, &o, qn, &r, NULL) != HANDS_OK ||
        r.status != HANDS_IK_REACHED)
        return -1;
    memcpy(q, qn, sizeof qn);
    pose_capsule c = thumb_distal(m, q);
    *gap = hands__capsule_gap(&c, &t->other);
    return 0;
}

int hands__thumb_touch(const hands_hand_model *m, const hands__touch *t, double *q, double *gap, int *steps)
{
    double aim = 0.5 * (t->gap_min + t->gap_max), s = t->s0, g;
    double lo = -INFINITY, hi = INFINITY; /* s known to give g below / above the aim */
    double s_prev = NAN, h_prev = NAN;
    *steps = 0;
    if (gap_at(m, t, s, q, &g) != 0)
        return -1;
    while (!(g >= t->gap_min && g <= t->gap_max)) {
        if (++*steps > t->max_steps)
            return -1;
        double h = g - aim;
        if (h < 0)
            lo = fmax(lo, s);
        else
            hi = fmin(hi, s);
        double slope = isfinite(s_prev) && s != s_prev ? (h - h_prev) / (s - s_prev) : 1.0;
        if (!(slope > 0.1 && slope < 10))
            slope = 1.0; /* g grows about one for one with s; distrust wild estimates */
        double next = s - h / slope;
        if (isfinite(lo) && isfinite(hi) && !(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        s_prev = s, h_prev = h, s = next;
        if (gap_at(m, t, s, q, &g) != 0)
            return -1;
    }
    *gap = g;
    return 0;
}

/* ---- pads facing: the thumb and the pinch finger solved together ------------------------- */

/* Unknowns: the thumb's five angles and the finger's q1, q2, q3 (q4 coupled). */
#define NV 8
#define NR 6

typedef struct pinch_eval {
    double r[NR];
    double J[NR][NV];
} pinch_eval;

static void unpack(const hands_hand_model *m, hands_finger f, const double *x, double *qt, double *qf)
{
    memcpy(qt, x, HANDS_THUMB_DOF * sizeof *x);
    qf[0] = x[5], qf[1] = x[6], qf[2] = x[7];
    hands_finger_apply_coupling(m, f, qf);
}

/* A digit's joint axes and origins, tip and pad, in right-hand palm coordinates (a left hand's
 * FK is mirrored back: its frames' z columns and points flip y; the rotations then keep their
 * right-hand sense). */
typedef struct digit_kin {
    v3 axis[HANDS_MAX_DOF], origin[HANDS_MAX_DOF], tip, pad;
} digit_kin;

static v3 unmirror(const hands_hand_model *m, v3 v)
{
    return hands_hand_model_spec(m)->side == HANDS_LEFT ? v3_make(v.x, -v.y, v.z) : v;
}

static void digit_kinematics(const hands_hand_model *m, hands_finger f, const double *q, digit_kin *k)
{
    hands_digit_pose p;
    hands_digit_fk(m, f, q, NULL, &p, NULL);
    for (int j = 0; j < p.dof; j++) {
        const hands_transform *t = j == 0 ? &p.base : &p.frame[j - 1];
        k->axis[j] = unmirror(m, quat_rotate(t->rot, v3_make(0, 0, 1)));
        k->origin[j] = unmirror(m, t->pos);
    }
    k->tip = unmirror(m, p.tip);
    k->pad = unmirror(m, p.pad_normal);
}

/* Residuals and their Jacobian (analytic: revolute joints, the finger's q4 following q3 with the
 * coupling's slope): the thumb tip at the finger's pad point pushed out by s0 along its pad
 * normal (m), and the thumb's pad normal plus the finger's (zero when the pads face), weighted
 * by w. */
static void evaluate(const hands_hand_model *m, hands_finger f, const double *x, double *qf, double s0,
                     double w, pinch_eval *e)
{
    double qt[HANDS_THUMB_DOF], slope;
    unpack(m, f, x, qt, qf);
    hands_coupling_eval(&hands_hand_model_spec(m)->digit[f].coupling, qf[2], &slope);
    digit_kin t, g;
    digit_kinematics(m, HANDS_THUMB, qt, &t);
    digit_kinematics(m, f, qf, &g);
    v3 d = v3_sub(t.tip, v3_madd(g.tip, g.pad, s0)), n = v3_add(t.pad, g.pad);
    double r[NR] = {d.x, d.y, d.z, w * n.x, w * n.y, w * n.z};
    memcpy(e->r, r, sizeof r);
    v3 cols[NV][2];
    for (int j = 0; j < HANDS_THUMB_DOF; j++) {
        cols[j][0] = v3_cross(t.axis[j], v3_sub(t.tip, t.origin[j]));
        cols[j][1] = v3_cross(t.axis[j], t.pad);
    }
    v3 fcol[HANDS_FINGER_DOF][2];
    for (int j = 0; j < HANDS_FINGER_DOF; j++) {
        v3 dpad = v3_cross(g.axis[j], g.pad);
        fcol[j][0] = v3_neg(v3_madd(v3_cross(g.axis[j], v3_sub(g.tip, g.origin[j])), dpad, s0));
        fcol[j][1] = dpad;
    }
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 2; k++)
            cols[5 + j][k] = j == 2 ? v3_madd(fcol[2][k], fcol[3][k], slope) : fcol[j][k];
    for (int j = 0; j < NV; j++) {
        v3 a = cols[j][0], b = v3_scale(cols[j][1], w);
        double c[NR] = {a.x, a.y, a.z, b.x, b.y, b.z};
        for (int i = 0; i < NR; i++)
            e->J[i][j] = c[i];
    }
}

/* Solves the symmetric positive definite NV x NV system A x = b in place (A column-major, its
 * lower triangle overwritten by the Cholesky factor, b by x); 0 if A is not positive definite.
 * Written out because LAPACK's dposv (OpenBLAS) may allocate, and pinches allocate nothing. */
static int cholesky_solve(double *A, double *b)
{
    for (int j = 0; j < NV; j++) {
        double d = A[j + NV * j];
        for (int k = 0; k < j; k++)
            d -= A[j + NV * k] * A[j + NV * k];
        if (!(d > 0))
            return 0;
        d = sqrt(d);
        A[j + NV * j] = d;
        for (int i = j + 1; i < NV; i++) {
            double v = A[i + NV * j];
            for (int k = 0; k < j; k++)
                v -= A[i + NV * k] * A[j + NV * k];
            A[i + NV * j] = v / d;
        }
    }
    for (int i = 0; i < NV; i++) { /* L y = b */
        for (int k = 0; k < i; k++)
            b[i] -= A[i + NV * k] * b[k];
        b[i] /= A[i + NV * i];
    }
    for (int i = NV - 1; i >= 0; i--) { /* L^T x = y */
        for (int k = i + 1; k < NV; k++)
            b[i] -= A[k + NV * i] * b[k];
        b[i] /= A[i + NV * i];
    }
    return 1;
}

/* Damped Gauss-Newton on the unknowns x (updated) inside their limits, from and pulled toward
 * the natural posture x0. Returns the final position error (m). No allocation. */
static double face_pads(const hands_hand_model *m, hands_finger f, const double *x0, double *x, double *qf,
                        double s0, const hands_pinch_options *o)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    double lo[NV], hi[NV];
    for (int j = 0; j < HANDS_THUMB_DOF; j++)
        lo[j] = sp->digit[HANDS_THUMB].lower[j], hi[j] = sp->digit[HANDS_THUMB].upper[j];
    for (int j = 0; j < 3; j++)
        lo[5 + j] = sp->digit[f].lower[j], hi[5 + j] = sp->digit[f].upper[j];
    const double w = o->pad_weight, mu = o->naturalness, lambda = 1e-4;
    pinch_eval e;
    for (int it = 0; it < o->max_iterations; it++) {
        evaluate(m, f, x, qf, s0, w, &e);
        double (*J)[NV] = e.J;
        double A[NV * NV], b[NV];
        for (int j = 0; j < NV; j++) {
            b[j] = -mu * (x[j] - x0[j]);
            for (int i = 0; i < NR; i++)
                b[j] -= J[i][j] * e.r[i];
            for (int k = 0; k < NV; k++) {
                double a = j == k ? lambda + mu : 0;
                for (int i = 0; i < NR; i++)
                    a += J[i][j] * J[i][k];
                A[j + NV * k] = a;
            }
        }
        if (!cholesky_solve(A, b))
            break;
        double big = 0;
        for (int j = 0; j < NV; j++)
            big = fmax(big, fabs(b[j]));
        double scale = big > 0.3 ? 0.3 / big : 1.0, moved = 0;
        for (int j = 0; j < NV; j++) {
            double nx = fmin(fmax(x[j] + scale * b[j], lo[j]), hi[j]);
            moved = fmax(moved, fabs(nx - x[j]));
            x[j] = nx;
        }
        if (moved < 1e-5)
            break;
    }
    evaluate(m, f, x, qf, s0, w, &e);
    return sqrt(e.r[0] * e.r[0] + e.r[1] * e.r[1] + e.r[2] * e.r[2]);
}

/* Per finger, thumb q1..q5 and finger q1..q3: [1] a natural pulp pinch (the thumb opposed, its
 * MCP and IP a little flexed; the finger flexed mostly at the MCP), which the search is pulled
 * toward; [0] where the search ends on the default hand, the first start (so it takes a few
 * steps); [1] is the second start. */
static const double natural[HANDS_FINGER_COUNT][2][NV] = {
    {{0}},
    {{0.97, 0.05, 0.52, 0.03, -0.14, -0.16, 1.08, 0.06},  {0.80, 0.20, 0.50, 0.40, 0.50, 0.00, 0.80, 0.60}},
    {{0.93, -0.15, 0.82, 0.05, -0.15, -0.14, 1.39, 0.01},  {0.60, 0.10, 0.80, 0.40, 0.50, 0.00, 1.00, 0.60}},
    {{1.01, -0.25, 1.04, 0.08, -0.13, -0.08, 1.38, 0.01},  {0.70, 0.20, 1.00, 0.40, 0.50, 0.00, 1.00, 0.60}},
    {{1.19, -0.04, 1.11, 0.27, -0.08, 0.25, 0.89, 0.00},  {0.80, 0.30, 1.10, 0.50, 0.50, 0.00, 0.80, 0.60}},
};

/* The least capsule gap between the pinching digits and every other digit, and between the two
 * pinching digits but for their distal links. */
static double pinch_clearance(const hands_hand_model *m, hands_finger f, const hands_hand_state *s)
{
    double g = INFINITY;
    for (int a = 0; a < HANDS_FINGER_COUNT; a++)
        for (int b = a + 1; b < HANDS_FINGER_COUNT; b++)
            if (a == HANDS_THUMB || a == (int)f || b == (int)f)
                g = fmin(g, hands__digits_min_gap_except(m, (hands_finger)a, s->q + hands_finger_offset((hands_finger)a),
                                                         (hands_finger)b, s->q + hands_finger_offset((hands_finger)b),
                                                         a == HANDS_THUMB && b == (int)f));
    return g;
}

/* One attempt (steps 1-3) from the unknowns x (left where the pads' search ends), pulled
 * toward natural posture 1; 0 on success with the hand in *s. */
static int attempt(const hands_hand_model *m, hands_finger f, double *x, const hands_pinch_options *o,
                   hands_hand_state *s, hands_pinch_info *info)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    double qt[HANDS_THUMB_DOF], *qf = s->q + hands_finger_offset(f);
    double s0 = sp->digit[f].radius[3] + sp->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1];
    if (face_pads(m, f, natural[f][1], x, qf, s0, o) > 1e-3)
        return -1;
    unpack(m, f, x, qt, qf);
    hands_digit_pose fp, tp;
    pose_capsule fc[HANDS_MAX_DOF];
    hands_digit_fk(m, f, qf, NULL, &fp, NULL);
    int nf = hands__digit_capsules(m, f, qf, fc);
    hands__touch t = {fp.tip, fp.pad_normal, fc[nf - 1], s0, o->gap_min, o->gap_max, o->max_steps};
    double gap;
    int steps;
    if (hands__thumb_touch(m, &t, qt, &gap, &steps) != 0)
        return -1;
    memcpy(s->q, qt, sizeof qt);
    double least = pinch_clearance(m, f, s);
    if (least < 0)
        return -1;
    hands_digit_fk(m, HANDS_THUMB, qt, NULL, &tp, NULL);
    info->tip_gap = gap;
    info->min_gap = least;
    info->flexion = 0.5 * (qf[1] / sp->digit[f].upper[1] + qf[2] / sp->digit[f].upper[2]);
    info->direction_error = acos(fmax(-1.0, fmin(1.0, -v3_dot(tp.pad_normal, fp.pad_normal))));
    info->steps = steps;
    return 0;
}

/* Attempt from start x (updated) with the pads' weight scaled by w; kept in *best when it
 * works with the pads nearer facing than the best so far. */
static void keep_better(const hands_hand_model *m, hands_finger f, double *x, double w, const hands_pinch_options *o,
                        const hands_hand_state *in, hands_hand_state *best, hands_pinch_info *info, int *found)
{
    hands_pinch_options ow = *o;
    ow.pad_weight = w * o->pad_weight;
    hands_hand_state s = *in;
    hands_pinch_info i;
    if (attempt(m, f, x, &ow, &s, &i) == 0 && (!*found || i.direction_error < info->direction_error)) {
        *best = s, *info = i;
        *found = 1;
    }
}

/* For hands whose pads cannot face where the tips meet (a broad hand's or a short thumb's
 * pinch-TL): the pads' weight lowered, the tips first and the pads as close to facing as they
 * then come. From where the full-weight searches stopped (x: the pads facing, the tips apart)
 * the weight is halved, then halved again; from the natural starts it is quartered. The
 * results differ widely (the rig-built hand's pinch-TL: 1.87 rad from facing from the natural
 * starts, 1.13 when continued), so the one whose pads face best is kept. 1 if any works. */
static int fallback(const hands_hand_model *m, hands_finger f, double x[2][NV], const hands_pinch_options *o,
                    const hands_hand_state *in, hands_hand_state *best, hands_pinch_info *info)
{
    int found = 0;
    for (int k = 0; k < 2; k++) {
        keep_better(m, f, x[k], 0.5, o, in, best, info, &found);
        keep_better(m, f, x[k], 0.25, o, in, best, info, &found);
        double y[NV];
        memcpy(y, natural[f][k], sizeof y);
        keep_better(m, f, y, 0.25, o, in, best, info, &found);
    }
    return found;
}

static hands_status check_options(const hands_pinch_options *o, hands_error *err)
{
    if (!(o->pad_weight > 0 && o->pad_weight <= 1) || !(o->naturalness >= 0 && o->naturalness <= 1))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "pinch options: pad_weight %g must lie in (0, 1] m and naturalness %g in [0, 1]",
                           o->pad_weight, o->naturalness);
    if (!(o->gap_max > 0 && o->gap_max <= 0.01) || !(o->gap_min >= 0 && o->gap_min < o->gap_max))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "pinch options: gaps [%g, %g] m must satisfy 0 <= gap_min < gap_max <= 0.01",
                           o->gap_min, o->gap_max);
    if (o->max_steps < 1 || o->max_iterations < 1)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "pinch options: max_steps %d and max_iterations %d must be >= 1", o->max_steps,
                           o->max_iterations);
    return HANDS_OK;
}

hands_status hands_pinch_compute(const hands_hand_model *model, hands_finger f, const hands_pinch_options *opts,
                                 hands_hand_state *state, hands_pinch_info *info, hands_error *err)
{
    hands_pinch_options o = opts ? *opts : hands_pinch_options_defaults();
    if (!model || !state)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "pinch: NULL model or state");
    if (f < HANDS_INDEX || f >= HANDS_FINGER_COUNT)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "pinch: finger %d is not index .. little", (int)f);
    hands_status st = check_options(&o, err);
    if (st != HANDS_OK)
        return st;
    double x[2][NV];
    memcpy(x, natural[f], sizeof x);
    hands_hand_state s = *state;
    hands_pinch_info local;
    int found = 0;
    for (int k = 0; k < 2 && !found; k++) { /* both starts, the pads' full weight: the first that works */
        s = *state;
        found = attempt(model, f, x[k], &o, &s, &local) == 0;
    }
    if (!found)
        found = fallback(model, f, x, &o, state, &s, &local);
    if (found) {
        *state = s;
        if (info)
            *info = local;
        return HANDS_OK;
    }
    return hands__fail(err, HANDS_ERR_UNREACHABLE,
                       "pinch-T%c: the thumb cannot touch the %s finger's pad without a link overlapping"
                       " another digit", "TIMRL"[f], hands_finger_name(f));
}
