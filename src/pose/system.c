/* System postures (paper 3.3, "precalculated postures"): rest, fist, flat and the four relaxed
 * pinches, computed for the hand model in use; their names, which the posture library may not
 * take; the palm's region a fist's fingertips lie in; the maximum spreads of 4.4.1. */
#include <ctype.h>
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "pose/pose_internal.h"

static const char *const names[HANDS_SYSTEM_POSTURE_COUNT] = {
    "rest", "fist", "flat", "pinch-TI", "pinch-TM", "pinch-TR", "pinch-TL"};

const char *hands_system_posture_name(hands_system_posture p)
{
    return (unsigned)p < HANDS_SYSTEM_POSTURE_COUNT ? names[p] : NULL;
}

bool hands_system_posture_from_name(const char *name, hands_system_posture *out)
{
    for (int i = 0; name && i < HANDS_SYSTEM_POSTURE_COUNT; i++)
        if (!strcmp(name, names[i])) {
            if (out)
                *out = (hands_system_posture)i;
            return true;
        }
    return false;
}

static bool equal_nocase(const char *a, const char *b, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (tolower((unsigned char)a[i]) != tolower((unsigned char)b[i]) || !a[i])
            return false;
    return true;
}

bool hands_posture_name_reserved(const char *name)
{
    if (!name)
        return false;
    if (equal_nocase(name, "pinch-", 6))
        return true;
    for (int i = 0; i < HANDS_SYSTEM_POSTURE_COUNT; i++)
        if (strlen(name) == strlen(names[i]) && equal_nocase(name, names[i], strlen(name)))
            return true;
    return false;
}

hands_system_posture hands_pinch_posture(hands_finger f)
{
    return f >= HANDS_INDEX && f < HANDS_FINGER_COUNT ? (hands_system_posture)(HANDS_POSTURE_PINCH_TI + f - HANDS_INDEX)
                                                      : HANDS_SYSTEM_POSTURE_COUNT;
}

hands_finger hands_pinch_finger(hands_system_posture p)
{
    return p >= HANDS_POSTURE_PINCH_TI && p <= HANDS_POSTURE_PINCH_TL ? (hands_finger)(HANDS_INDEX + p - HANDS_POSTURE_PINCH_TI)
                                                                      : HANDS_THUMB;
}

/* ---- the palm's region ------------------------------------------------------------------- */

hands_palm_region hands_palm_region_of(const hands_hand_model *model)
{
    const hands_hand_spec *s = hands_hand_model_spec(model);
    hands_palm_region r = {0, INFINITY, -INFINITY, -0.25 * s->hand_length};
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &s->digit[f];
        r.x_max = fmax(r.x_max, d->base.pos.x);
        r.y_min = fmin(r.y_min, d->base.pos.y - d->radius[1]);
        r.y_max = fmax(r.y_max, d->base.pos.y + d->radius[1]);
    }
    if (s->side == HANDS_LEFT) { /* mirror y */
        double lo = -r.y_max;
        r.y_max = -r.y_min;
        r.y_min = lo;
    }
    return r;
}

bool hands_palm_region_contains(const hands_palm_region *r, hands_vec3 p)
{
    return p.x >= 0 && p.x <= r->x_max && p.y >= r->y_min && p.y <= r->y_max && p.z >= r->z_min && p.z <= 0;
}

/* ---- the postures ------------------------------------------------------------------------ */

static double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

static void flat_posture(const hands_hand_model *m, hands_hand_state *s)
{
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    const hands_digit_spec *t = &sp->digit[HANDS_THUMB];
    /* the thumb straight and pointing outward: CMC extended (radial) and adducted toward the
     * palm plane as far as they go, no axial rotation */
    double thumb[HANDS_THUMB_DOF] = {0, t->lower[1], t->lower[2], 0, 0};
    for (int j = 0; j < HANDS_THUMB_DOF; j++)
        s->q[j] = clampd(thumb[j], t->lower[j], t->upper[j]);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        double *q = s->q + hands_finger_offset((hands_finger)f);
        for (int j = 0; j < 3; j++)
            q[j] = clampd(0, sp->digit[f].lower[j], sp->digit[f].upper[j]);
        hands_finger_apply_coupling(m, (hands_finger)f, q);
    }
}

/* The fingers' link capsules and metacarpals, fixed while the fist's thumb moves. */
typedef struct finger_caps {
    pose_capsule c[HANDS_FINGER_COUNT * HANDS_MAX_DOF];
    int n;
} finger_caps;

static void collect_fingers(const hands_hand_model *m, const hands_hand_state *s, finger_caps *fc)
{
    fc->n = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        fc->n += hands__digit_capsules_all(m, (hands_finger)f, s->q + hands_finger_offset((hands_finger)f), fc->c + fc->n);
}

/* Least gap between the thumb's links at q, from link `first` on (0: the metacarpal, 1: the
 * phalanges), and the fingers. */
static double thumb_gap(const hands_hand_model *m, const double *q, const finger_caps *fc, int first)
{
    pose_capsule t[HANDS_MAX_DOF];
    int n = hands__digit_capsules(m, HANDS_THUMB, q, t);
    double g = INFINITY;
    for (int i = first; i < n; i++)
        for (int j = 0; j < fc->n; j++)
            g = fmin(g, hands__capsule_gap(&t[i], &fc->c[j]));
    return g;
}

static void thumb_lerp(const double *a, const double *b, double t, double *q)
{
    for (int j = 0; j < HANDS_THUMB_DOF; j++)
        q[j] = a[j] + t * (b[j] - a[j]);
}

/* Least gap between finger f's links at q and the thumb's at qt. */
static double finger_thumb_gap(const hands_hand_model *m, hands_finger f, const double *q, const double *qt)
{
    return hands__digits_min_gap(m, f, q, HANDS_THUMB, qt);
}

/* A fist's finger: q1 0, MCP and PIP fully flexed; where the curled finger would reach into
 * the thumb at qt, the PIP flexes only until it touches it (gap in [1e-5, 1e-4] m, bisection). */
static void fist_finger(const hands_hand_model *m, hands_finger f, const double *qt, double *q)
{
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    q[0] = clampd(0, d->lower[0], d->upper[0]);
    q[1] = d->upper[1];
    q[2] = d->upper[2];
    hands_finger_apply_coupling(m, f, q);
    if (finger_thumb_gap(m, f, q, qt) >= 1e-5)
        return;
    double lo = d->lower[2], hi = d->upper[2];
    for (int i = 0; i < 60; i++) {
        q[2] = 0.5 * (lo + hi);
        hands_finger_apply_coupling(m, f, q);
        double g = finger_thumb_gap(m, f, q, qt);
        if (g >= 1e-5 && g <= 1e-4)
            return;
        if (g > 1e-4)
            lo = q[2];
        else
            hi = q[2];
    }
    q[2] = lo;
    hands_finger_apply_coupling(m, f, q);
}

/* Starts of the fist's thumb: a little flexed and pronated, then the CMC more extended and
 * abducted, which keeps the metacarpal clear of the curled fingertips. */
static const double fist_starts[4][HANDS_THUMB_DOF] = {
    {0.1, 0.1, 0.1, 0.15, 0.21}, {0.3, -0.3, 0.6, 0.5, 0.7}, {0.6, -0.35, 0.9, 0.6, 0.8}, {0.0, -0.35, 0.3, 0.8, 1.0}};

/* The fist's thumb over the fingers, as a fist closes: its pad on the outer face of finger f's
 * intermediate phalanx (which lies across the bottom of the fist) at fraction `at` from the PIP,
 * or for at < 0 of its proximal phalanx (across the front) at fraction -at back from the PIP,
 * touching within [1e-5, 1e-4] m by the pinch's touch search, from each start in turn; 0 with q
 * filled when no link of the thumb from `first` on then overlaps a finger. */
static int fist_thumb_on(const hands_hand_model *m, hands_finger f, double at, const finger_caps *fc, int first, const double *qf, double *q, double *gap)
{
    pose_capsule c[HANDS_MAX_DOF];
    int n = hands__digit_capsules(m, f, qf, c);
    if (n < 3)
        return -1;
    /* at >= 0: on the intermediate phalanx, from the PIP; < 0: on the proximal one, back from it */
    const pose_capsule *on = at >= 0 ? &c[n - 2] : &c[n - 3];
    v3 point = at >= 0 ? v3_lerp(on->a, on->b, at) : v3_lerp(on->b, on->a, -at);
    v3 axis = v3_normalize_or(v3_sub(on->b, on->a), v3_make(1, 0, 0));
    v3 out = v3_normalize_or(v3_make(1, 0, -1), v3_make(0, 0, -1)); /* the fist's front and bottom */
    v3 normal = v3_normalize_or(v3_sub(out, v3_scale(axis, v3_dot(out, axis))), out);
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    hands__touch t = {point, normal, *on, on->radius + sp->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1], 1e-5,
                      1e-4, 40};
    for (int k = 0; k < 4; k++) {
        int steps;
        memcpy(q, fist_starts[k], HANDS_THUMB_DOF * sizeof *q);
        if (hands__thumb_touch(m, &t, q, gap, &steps) == 0 && thumb_gap(m, q, fc, first) >= 1e-5 - 1e-12)
            return 0;
    }
    return -1;
}

/* The thumb placed over the index or middle finger (fist_thumb_on, the first target that
 * works), its links from `first` on clear of the fingers in *s; 0 with q filled. */
static int fist_thumb(const hands_hand_model *m, const hands_hand_state *s, int first,
                      double *q, double *g)
{
    static const double at[4] = {-0.1, -0.25, 0.25, 0.5};
    finger_caps fc;
    collect_fingers(m, s, &fc);
    for (int f = HANDS_INDEX; f <= HANDS_MIDDLE; f++)
        for (int k = 0; k < 4; k++)
            if (fist_thumb_on(m, (hands_finger)f, at[k], &fc, first, s->q + hands_finger_offset((hands_finger)f), q,
                              g) == 0)
                return 0;
    return -1;
}

/* The fist: fingers fully flexed, but where a curled finger would reach into the thumb at its
 * first start (a short or broad hand's index into the thenar side) its PIP stops where it
 * touches it; the thumb over the index or middle finger, every link clear. Where that fails the
 * thumb swings in joint space from its flat posture toward its closed one (q2..q5 at their
 * upper limits, q1 as at rest) until it first touches a finger (capsule gap in [1e-5, 1e-4] m):
 * march in 1/16 steps to the first sample in or below that band, then bisect. A thumb that
 * meets nothing ends closed. Returns the final gap of the thumb's links to the fingers. */
static double fist_posture(const hands_hand_model *m, const hands_hand_state *rest, hands_hand_state *s)
{
    enum { MARCH = 16, BISECT = 40 };
    const double gmin = 1e-5, gmax = 1e-4;
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    const hands_digit_spec *t = &sp->digit[HANDS_THUMB];
    double q[HANDS_THUMB_DOF], g;
    finger_caps fc;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        fist_finger(m, (hands_finger)f, fist_starts[0], s->q + hands_finger_offset((hands_finger)f));
    if (fist_thumb(m, s, 0, q, &g) == 0) {
        memcpy(s->q, q, sizeof q);
        collect_fingers(m, s, &fc);
        return thumb_gap(m, q, &fc, 0);
    }
    collect_fingers(m, s, &fc);
    hands_hand_state flat;
    flat_posture(m, &flat);
    double closed[HANDS_THUMB_DOF] = {rest->q[0], t->upper[1], t->upper[2], t->upper[3], t->upper[4]};
    double lo = 0, glo;
    g = glo = thumb_gap(m, flat.q, &fc, 0);
    memcpy(q, flat.q, sizeof q);
    if (g <= gmax) { /* already touching when flat: keep it there */
        memcpy(s->q, q, sizeof q);
        return g;
    }
    int k = 1;
    for (; k <= MARCH; k++) {
        thumb_lerp(flat.q, closed, (double)k / MARCH, q);
        g = thumb_gap(m, q, &fc, 0);
        if (g <= gmax)
            break;
        lo = (double)k / MARCH, glo = g;
    }
    if (k <= MARCH && g < gmin) { /* overshot into a finger: bisect [lo, hi] */
        double hi = (double)k / MARCH;
        for (int i = 0; i < BISECT && !(g >= gmin && g <= gmax); i++) {
            double mid = 0.5 * (lo + hi);
            thumb_lerp(flat.q, closed, mid, q);
            g = thumb_gap(m, q, &fc, 0);
            if (g > gmax)
                lo = mid, glo = g;
            else if (g < gmin)
                hi = mid;
        }
        if (!(g >= gmin)) { /* band not hit (a very steep contact): stay on the free side */
            thumb_lerp(flat.q, closed, lo, q);
            g = glo;
        }
    }
    memcpy(s->q, q, sizeof q);
    return g;
}

hands_status hands_system_postures_compute(const hands_hand_model *model, hands_system_postures *out,
                                           hands_error *err)
{
    if (!model || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "system postures: NULL model or output");
    hands_hand_state rest;
    hands_hand_state_rest(model, &rest);
    out->posture[HANDS_POSTURE_REST] = rest;
    flat_posture(model, &out->posture[HANDS_POSTURE_FLAT]);
    out->posture[HANDS_POSTURE_FIST] = rest;
    out->fist_thumb_gap = fist_posture(model, &rest, &out->posture[HANDS_POSTURE_FIST]);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        hands_system_posture p = hands_pinch_posture((hands_finger)f);
        out->posture[p] = rest;
        hands_status st = hands_pinch_compute(model, (hands_finger)f, NULL, &out->posture[p],
                                              &out->pinch[f - HANDS_INDEX], err);
        if (st != HANDS_OK)
            return st;
    }
    return HANDS_OK;
}

double hands_hand_spreads(const hands_hand_model *model, double spread[HANDS_FINGER_COUNT])
{
    double best = 0;
    spread[HANDS_THUMB] = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        spread[f] = hands_hand_max_spread(model, (hands_finger)f);
        best = fmax(best, spread[f]);
    }
    return best;
}
