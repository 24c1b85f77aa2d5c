/* Hand structure (paper 4.4.3), preshape and placement (4.4.4): which fingers, how far open,
 * and where the palm goes so that the pinch line runs through the object's centre. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/plan.h"

/* Sum of the finger numbers (index 1 .. little 4) of a structure; its finger count. */
static int finger_sum(unsigned bits, int *count)
{
    int s = 0;
    *count = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        if (bits & (1u << f))
            s += f, ++*count;
    return s;
}

hands_status hands_plan_structure(const hands_hand_model *model, double free_length, double gap, hands_structure forced,
                                  hands_structure_choice *out, hands_error *err)
{
    if (!model || !out || !isfinite(free_length) || free_length < 0 || !isfinite(gap) || gap < 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "structure: NULL model or a bad length (%g, %g m)",
                           free_length, gap);
    const hands_hand_spec *sp = hands_hand_model_spec(model);
    double w = 0;
    hands_structure_choice c = {HANDS_STRUCTURE_AUTO, 0, 0, 0, false};
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        w += 0.5 * sp->digit[f].radius[2]; /* mean of 2 r over four fingers */
        if (hands_hand_max_spread(model, (hands_finger)f) >= gap)
            c.spread_ok |= 1u << f;
    }
    /* fingers side by side lie a knuckle pitch apart: n of them span (n - 1) pitches and a
     * finger's breadth; or two where two breadths fit, the tripod of thumb, index and middle
     * finger. The preshape does not bring those two together (their tips lie 2.1-2.5 cm apart
     * across the fingers), so on a flat face two breadths long their pads overhang its edges a
     * little; on the round sides of 3-4 cm cylinders and spheres both touch (the generated 4 cm
     * cylinder and sphere: held, Q1 0.053 and 0.101, against 0.043 and 0.035 with the index
     * alone) */
    double pitch = fabs(sp->digit[HANDS_INDEX].base.pos.y - sp->digit[HANDS_LITTLE].base.pos.y) / 3;
    double fanned = floor((free_length - w) / pitch + 1e-9) + 1, tripod = fmin(2, floor(free_length / w + 1e-9));
    c.max_fingers = (int)fmin(4, fmax(1, fmax(fanned, tripod)));
    c.small_tripod = free_length < 2 * w && gap < 2 * w;
    int best_count = 0, best_sum = 0;
    for (int s = 0; s < HANDS_STRUCTURE_COUNT; s++) {
        unsigned bits = hands_structure_fingers((hands_structure)s) & ~HANDS_FINGER_BIT_THUMB;
        int n, sum = finger_sum(bits, &n);
        if (bits & ~c.spread_ok)
            continue;
        if (n > c.max_fingers) { /* the small tripod is valid, but a forced choice */
            if (c.small_tripod && s == HANDS_STRUCTURE_THREE_TIM)
                c.valid |= 1u << s;
            continue;
        }
        c.valid |= 1u << s;
        if (n > best_count || (n == best_count && sum < best_sum))
            best_count = n, best_sum = sum, c.structure = (hands_structure)s;
    }
    if (!c.valid)
        return hands__fail(err, HANDS_ERR_UNREACHABLE,
                           "structure: no finger's maximum spread covers the %.3f m between the contact surfaces", gap);
    if (forced != HANDS_STRUCTURE_AUTO) {
        if (!((unsigned)forced < HANDS_STRUCTURE_COUNT && (c.valid & (1u << forced)))) {
            char list[HANDS_ERROR_MESSAGE_MAX / 2] = "";
            for (int s = 0; s < HANDS_STRUCTURE_COUNT; s++)
                if (c.valid & (1u << s)) {
                    size_t k = strlen(list);
                    snprintf(list + k, sizeof list - k, "%s%s", k ? ", " : "", hands_structure_name((hands_structure)s));
                }
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "structure %s is not valid for this grasp (valid: %s)",
                               hands_structure_name(forced) ? hands_structure_name(forced) : "?", list);
        }
        c.structure = forced;
    }
    *out = c;
    return HANDS_OK;
}

/* The thumb and finger f along the widest posture (t = -2: their maximum spread's,
 * hands_hand_max_spread_posture, the pads facing) -> flat (-1) -> rest (0) -> relaxed pinch (1). */
static void along_path(const hands_hand_model *m, const hands_system_postures *sys, hands_finger f, double t,
                       hands_hand_state *s)
{
    const hands_hand_state *rest = &sys->posture[HANDS_POSTURE_REST], *flat = &sys->posture[HANDS_POSTURE_FLAT];
    double wide_t[HANDS_THUMB_DOF], wide_f[HANDS_FINGER_DOF];
    int o = hands_finger_offset(f);
    const double *at = rest->q, *af = rest->q + o, *bt, *bf;
    double k;
    if (t >= 0) {
        bt = sys->posture[hands_pinch_posture(f)].q, bf = bt + o, k = t;
    } else if (t >= -1) {
        bt = flat->q, bf = flat->q + o, k = -t;
    } else {
        hands_hand_max_spread_posture(m, f, wide_t, wide_f);
        at = flat->q, af = flat->q + o, bt = wide_t, bf = wide_f, k = -1 - t;
    }
    for (int j = 0; j < HANDS_THUMB_DOF; j++)
        s->q[j] = at[j] + k * (bt[j] - at[j]);
    for (int j = 0; j < HANDS_FINGER_DOF; j++)
        s->q[o + j] = af[j] + k * (bf[j] - af[j]);
}

static double aperture_of(const hands_hand_model *m, hands_finger f, const hands_hand_state *s, v3 *tt, v3 *ft)
{
    hands_digit_pose a, b;
    hands_digit_fk(m, HANDS_THUMB, s->q, NULL, &a, NULL);
    hands_digit_fk(m, f, s->q + hands_finger_offset(f), NULL, &b, NULL);
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    *tt = a.tip, *ft = b.tip;
    return v3_dist(a.tip, b.tip) - sp->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1] -
           sp->digit[f].radius[HANDS_FINGER_DOF - 1];
}

hands_status hands_plan_preshape(const hands_hand_model *model, const hands_system_postures *sys, hands_structure s,
                                 double aperture, hands_preshape *out, hands_error *err)
{
    unsigned bits = hands_structure_fingers(s) & ~HANDS_FINGER_BIT_THUMB;
    if (!model || !sys || !out || !bits || !isfinite(aperture) || aperture < 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "preshape: NULL argument, bad structure or aperture %g m",
                           aperture);
    hands_finger pf = HANDS_INDEX;
    while (!(bits & (1u << pf)))
        pf = (hands_finger)(pf + 1);
    hands_preshape p;
    memset(&p, 0, sizeof p);
    p.pinch_finger = pf;
    p.state = sys->posture[HANDS_POSTURE_REST];
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        if (!(bits & (1u << f))) /* out of the way */
            memcpy(p.state.q + hands_finger_offset((hands_finger)f),
                   sys->posture[HANDS_POSTURE_FIST].q + hands_finger_offset((hands_finger)f), HANDS_FINGER_DOF * sizeof(double));
    double lo = -2, hi = 1; /* the aperture shrinks from lo to hi */
    along_path(model, sys, pf, lo, &p.state);
    double widest = aperture_of(model, pf, &p.state, &p.thumb_tip, &p.finger_tip);
    if (widest < aperture)
        return hands__fail(err, HANDS_ERR_UNREACHABLE,
                           "preshape: %s opens %.3f m at most, not %.3f m", hands_structure_name(s), widest, aperture);
    /* the aperture falls from lo to hi: regula falsi with the Illinois rule (the stale end's
       excess halved), a few steps to 1e-6 m where bisection took twenty */
    along_path(model, sys, pf, hi, &p.state);
    double f_lo = widest - aperture, f_hi = aperture_of(model, pf, &p.state, &p.thumb_tip, &p.finger_tip) - aperture;
    int side = 0;
    if (f_hi >= 0) /* the relaxed pinch is still as wide: the most closed posture */
        lo = hi;
    for (int i = 0; i < 60 && hi - lo > 1e-9; i++) {
        double mid = lo + (hi - lo) * f_lo / (f_lo - f_hi);
        if (!(mid > lo && mid < hi))
            mid = 0.5 * (lo + hi);
        along_path(model, sys, pf, mid, &p.state);
        double f = aperture_of(model, pf, &p.state, &p.thumb_tip, &p.finger_tip) - aperture;
        if (fabs(f) <= 1e-6) {
            lo = hi = mid;
            break;
        }
        if (f > 0) {
            lo = mid, f_lo = f;
            if (side == 1)
                f_hi *= 0.5;
            side = 1;
        } else {
            hi = mid, f_hi = f;
            if (side == -1)
                f_lo *= 0.5;
            side = -1;
        }
    }
    p.t = 0.5 * (lo + hi);
    /* the other grasp fingers open as far along their own paths (their thumbs' angles are
     * the pinch finger's: set last) */
    for (int f = HANDS_FINGER_COUNT - 1; f >= HANDS_INDEX; f--)
        if ((bits & (1u << f)) && f != (int)pf)
            along_path(model, sys, (hands_finger)f, p.t, &p.state);
    along_path(model, sys, pf, p.t, &p.state);
    p.aperture = aperture_of(model, pf, &p.state, &p.thumb_tip, &p.finger_tip);
    *out = p;
    return HANDS_OK;
}

/* The small tripod's two paths (hands_plan_preshape_tripod): for index (0) and middle finger (1)
 * their pinch posture and the posture of their widest spread, each with its thumb. */
typedef struct tripod_path {
    const double *pinch[2];
    double wide_t[2][HANDS_THUMB_DOF], wide_f[2][HANDS_FINGER_DOF];
} tripod_path;

static void tripod_path_make(const hands_hand_model *m, const hands_system_postures *sys, tripod_path *tp)
{
    for (int k = 0; k < 2; k++) {
        hands_finger f = k ? HANDS_MIDDLE : HANDS_INDEX;
        tp->pinch[k] = sys->posture[hands_pinch_posture(f)].q;
        hands_hand_max_spread_posture(m, f, tp->wide_t[k], tp->wide_f[k]);
    }
}

/* The small tripod at s in [0, 1]. */
static void tripod_at(const tripod_path *tp, double s, hands_hand_state *st)
{
    double thumb[2][HANDS_THUMB_DOF];
    for (int k = 0; k < 2; k++) {
        int o = hands_finger_offset(k ? HANDS_MIDDLE : HANDS_INDEX);
        const double *pinch = tp->pinch[k], *pf = pinch + o;
        for (int j = 0; j < HANDS_THUMB_DOF; j++)
            thumb[k][j] = pinch[j] + s * (tp->wide_t[k][j] - pinch[j]);
        for (int j = 0; j < HANDS_FINGER_DOF; j++) /* the abduction stays: side by side */
            st->q[o + j] = j == 0 ? pf[j] : pf[j] + s * (tp->wide_f[k][j] - pf[j]);
    }
    for (int j = 0; j < HANDS_THUMB_DOF; j++)
        st->q[j] = 0.5 * (thumb[0][j] + thumb[1][j]);
}

/* The thumb's pad to the middle of the index's and the middle finger's pads. */
static double tripod_aperture(const hands_hand_model *m, const hands_hand_state *st, v3 *thumb, v3 *middle)
{
    hands_digit_pose a, b, c;
    hands_digit_fk(m, HANDS_THUMB, st->q, NULL, &a, NULL);
    hands_digit_fk(m, HANDS_INDEX, st->q + hands_finger_offset(HANDS_INDEX), NULL, &b, NULL);
    hands_digit_fk(m, HANDS_MIDDLE, st->q + hands_finger_offset(HANDS_MIDDLE), NULL, &c, NULL);
    const hands_hand_spec *sp = hands_hand_model_spec(m);
    *thumb = a.tip, *middle = v3_lerp(b.tip, c.tip, 0.5);
    return v3_dist(*thumb, *middle) - sp->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1] -
           sp->digit[HANDS_INDEX].radius[HANDS_FINGER_DOF - 1];
}

hands_status hands_plan_preshape_tripod(const hands_hand_model *model, const hands_system_postures *sys,
                                        double aperture, hands_preshape *out, hands_error *err)
{
    if (!model || !sys || !out || !isfinite(aperture) || aperture < 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "tripod: NULL argument or aperture %g m", aperture);
    hands_preshape p;
    memset(&p, 0, sizeof p);
    p.pinch_finger = HANDS_INDEX;
    p.state = sys->posture[HANDS_POSTURE_REST];
    for (int f = HANDS_RING; f < HANDS_FINGER_COUNT; f++) /* out of the way */
        memcpy(p.state.q + hands_finger_offset((hands_finger)f),
               sys->posture[HANDS_POSTURE_FIST].q + hands_finger_offset((hands_finger)f), HANDS_FINGER_DOF * sizeof(double));
    tripod_path tp;
    tripod_path_make(model, sys, &tp);
    tripod_at(&tp, 1, &p.state);
    double widest = tripod_aperture(model, &p.state, &p.thumb_tip, &p.finger_tip);
    if (widest < aperture)
        return hands__fail(err, HANDS_ERR_UNREACHABLE, "tripod: it opens %.3f m at most, not %.3f m", widest, aperture);
    double lo = 0, hi = 1; /* the aperture grows from lo to hi */
    for (int i = 0; i < 40 && hi - lo > 1e-9; i++) {
        double mid = 0.5 * (lo + hi);
        tripod_at(&tp, mid, &p.state);
        if (tripod_aperture(model, &p.state, &p.thumb_tip, &p.finger_tip) > aperture)
            hi = mid;
        else
            lo = mid;
    }
    tripod_at(&tp, hi, &p.state);
    p.aperture = tripod_aperture(model, &p.state, &p.thumb_tip, &p.finger_tip);
    p.t = 2;
    *out = p;
    return HANDS_OK;
}

hands_status hands_plan_preshape_hook(const hands_hand_model *model, const hands_preshape *pre, hands_structure s,
                                      double hook, hands_preshape *out, hands_error *err)
{
    unsigned bits = hands_structure_fingers(s) & ~HANDS_FINGER_BIT_THUMB;
    if (!model || !pre || !out || !bits || !(hook >= 0 && hook <= 1))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hook: NULL argument, bad structure or hook %g rad", hook);
    hands_preshape p = *pre;
    const hands_hand_spec *sp = hands_hand_model_spec(model);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        if (!(bits & (1u << f)))
            continue;
        double *q = p.state.q + hands_finger_offset((hands_finger)f);
        const hands_digit_spec *d = &sp->digit[f];
        q[1] = fmax(d->lower[1], q[1] - hook);
        q[2] = fmin(d->upper[2], q[2] + hook);
        hands_finger_apply_coupling(model, (hands_finger)f, q);
    }
    p.aperture = aperture_of(model, p.pinch_finger, &p.state, &p.thumb_tip, &p.finger_tip);
    *out = p;
    return HANDS_OK;
}

/* The rotation taking the orthonormal pair (a1, a2) onto (b1, b2). */
static quat pair_rotation(v3 a1, v3 a2, v3 b1, v3 b2)
{
    v3 a3 = v3_cross(a1, a2), b3 = v3_cross(b1, b2);
    m3 A = {{{a1.x, a2.x, a3.x}, {a1.y, a2.y, a3.y}, {a1.z, a2.z, a3.z}}};
    m3 B = {{{b1.x, b2.x, b3.x}, {b1.y, b2.y, b3.y}, {b1.z, b2.z, b3.z}}};
    m3 R; /* B A^T */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R.m[i][j] = B.m[i][0] * A.m[j][0] + B.m[i][1] * A.m[j][1] + B.m[i][2] * A.m[j][2];
    return quat_from_m3(&R);
}

static v3 across(v3 v, v3 axis) /* v made perpendicular to unit axis, unit */
{
    return v3_normalize_or(v3_sub(v, v3_scale(axis, v3_dot(v, axis))), v3_make(0, 0, 0));
}

hands_status hands_plan_place(const hands_hand_model *model, const hands_preshape *pre, hands_vec3 center, hands_vec3 pinch,
                              hands_vec3 palm_side, hands_grasp_mode mode, hands_transform *palm_pose, hands_error *err)
{
    if (!model || !pre || !palm_pose || !v3_isfinite(center) || !(fabs(v3_norm(pinch) - 1) < 1e-6) ||
        !(fabs(v3_norm(palm_side) - 1) < 1e-6))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "place: NULL argument or a direction that is not unit");
    v3 u = v3_normalize_or(v3_sub(pre->finger_tip, pre->thumb_tip), v3_make(0, 0, 0));
    v3 n = across(v3_make(0, 0, -1), u); /* the palm's facing, across the pinch line */
    v3 want = across(v3_neg(palm_side), pinch);
    if (v3_norm(u) == 0 || v3_norm(n) == 0 || v3_norm(want) == 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "place: the pinch line is degenerate or along the palm side");
    if (mode == HANDS_GRASP_MODE_LATERAL) /* a quarter turn about the pinch line */
        want = v3_cross(pinch, want);
    quat r = pair_rotation(u, n, pinch, want);
    v3 mid = v3_lerp(pre->thumb_tip, pre->finger_tip, 0.5);
    *palm_pose = xform_make(r, v3_sub(center, quat_rotate(r, mid)));
    return HANDS_OK;
}
