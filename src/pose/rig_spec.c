/* A hand model built from a rig's bind pose (hands_hand_spec_from_rig in include/hands/rig.h),
 * and the size estimate the size fit starts from. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "geom/tri_dist.h"
#include "kin/chain.h"
#include "kin/small_solve.h"
#include "pose/rig_internal.h"

#define MIN_BONE 1e-4 /* m */
/* x B: the least clearance between the sphere of the thumb's metacarpal capsule around the CMC
 * and a finger's metacarpal capsule (0.85 mm at B 0.085 m; the default hand has 2.3 mm, the
 * left generic hand 1.3 mm with the default radii) */
#define CMC_CLEARANCE 0.01

hands_status hands__rig_check_joints(const hands_rig_joints *j, const char *what, hands_error *err)
{
    if (!j)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: NULL joints", what);
    for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
        if (k != HANDS__J_PALM && !j->present[k])
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: joint '%s' missing", what, hands_joint_name(k));
        if (j->present[k] && !v3_isfinite(j->position[k]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: joint '%s': position is not finite", what,
                               hands_joint_name(k));
    }
    return HANDS_OK;
}

void hands__rig_right_coords(const hands_rig_joints *j, hands_side side, v3 *out)
{
    for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
        v3 p = j->position[k];
        out[k] = side == HANDS_LEFT ? v3_make(p.x, -p.y, p.z) : p;
    }
}

/* Polyline length wrist -> middle knuckle -> ... -> middle tip of right-hand joints. */
static double middle_chain(const v3 *p)
{
    int b = hands__rig_first_joint(HANDS_MIDDLE);
    double s = v3_norm(p[b + 1]);
    for (int k = b + 1; k < b + 4; k++)
        s += v3_dist(p[k], p[k + 1]);
    return s;
}

hands_status hands__rig_size_estimate(const v3 *right, double *length, double *breadth, hands_error *err)
{
    hands_hand_params ref = hands_hand_params_defaults();
    hands_hand_spec s;
    if (hands_hand_spec_default(&ref, &s, err) != HANDS_OK)
        return HANDS_ERR_INTERNAL;
    /* the default's middle finger chain, straight (all angles 0): its knuckle, then the links */
    const hands_digit_spec *m = &s.digit[HANDS_MIDDLE];
    double chain_ref = v3_norm(m->base.pos);
    for (int j = 1; j < m->dof; j++)
        chain_ref += sqrt(m->link[j].a * m->link[j].a + m->link[j].d * m->link[j].d);
    double span_ref = s.digit[HANDS_INDEX].base.pos.y - s.digit[HANDS_LITTLE].base.pos.y;
    if (!(chain_ref > 0) || !(span_ref > 0))
        return hands__fail(err, HANDS_ERR_INTERNAL, "the default hand has no middle finger or knuckle span");
    int bi = hands__rig_first_joint(HANDS_INDEX) + 1, bl = hands__rig_first_joint(HANDS_LITTLE) + 1;
    *length = middle_chain(right) / (chain_ref / ref.hand_length);
    *breadth = (right[bi].y - right[bl].y) / (span_ref / ref.hand_breadth);
    return HANDS_OK;
}

/* Unit eigenvector of the smallest eigenvalue of the symmetric 3x3 A. */
static v3 min_eigenvector(double A[3][3])
{
    double S[HANDS_SMALL_MAX][HANDS_SMALL_MAX] = {{0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            S[i][j] = A[i][j];
    double lam = hands__min_eig3(S);
    v3 r[3];
    for (int i = 0; i < 3; i++)
        r[i] = v3_make(A[i][0] - (i == 0) * lam, A[i][1] - (i == 1) * lam, A[i][2] - (i == 2) * lam);
    /* the null vector of A - lam I: the largest cross product of two of its rows */
    v3 best = v3_cross(r[0], r[1]);
    v3 c = v3_cross(r[0], r[2]), d = v3_cross(r[1], r[2]);
    if (v3_norm2(c) > v3_norm2(best))
        best = c;
    if (v3_norm2(d) > v3_norm2(best))
        best = d;
    return v3_normalize_or(best, v3_make(0, 1, 0));
}

/* Frame 0 of a rig finger: the flexion plane through the knuckle fitted to the finger's joints
 * (regularised toward the vertical plane, so that a straight finger gets the plane containing
 * the palm normal), z0 the palm normal seen in that plane, x0 distal in it. */
static quat finger_base_rotation(const v3 *p, int b, quat fallback)
{
    v3 mcp = p[b + 1];
    const double reg = 1.0; /* m^2: (0.5 mm)^2 of out-of-plane spread outweighs the vertical */
    double A[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, reg}};
    for (int k = b + 2; k <= b + 4; k++) {
        v3 d = v3_sub(p[k], mcp);
        double v[3] = {d.x, d.y, d.z};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                A[i][j] += v[i] * v[j];
    }
    v3 n = min_eigenvector(A);
    v3 Z = v3_make(0, 0, 1);
    v3 z0 = v3_sub(Z, v3_scale(n, v3_dot(Z, n)));
    if (v3_norm(z0) < 0.1) /* the finger's plane lies flat in the palm: keep the default */
        return fallback;
    z0 = v3_normalize_or(z0, Z);
    v3 bone = v3_sub(p[b + 2], mcp);
    v3 x0 = v3_normalize_or(v3_cross(n, z0), v3_make(1, 0, 0));
    if (v3_dot(x0, bone) < 0)
        x0 = v3_neg(x0);
    v3 y0 = v3_cross(z0, x0);
    m3 R = {{{x0.x, y0.x, z0.x}, {x0.y, y0.y, z0.y}, {x0.z, y0.z, z0.z}}};
    return quat_normalize(quat_from_m3(&R));
}

/* Scales links [from, to] of d (a and d) so that the frame `from - 1` -> frame `to` distance at
 * zero angles becomes len. */
static hands_status scale_links(hands_digit_spec *d, int from, int to, double len, const char *what, hands_error *err)
{
    chain c;
    memset(&c, 0, sizeof c);
    c.n = d->dof;
    c.base = rframe_identity();
    c.tool = rframe_identity();
    for (int j = 0; j < d->dof; j++)
        c.link[j] = d->link[j];
    double q[HANDS_MAX_DOF] = {0};
    rframe fr[HANDS_MAX_DOF];
    chain_fk(&c, q, fr);
    v3 start = from == 0 ? v3_make(0, 0, 0) : fr[from - 1].p;
    double ref = v3_dist(fr[to].p, start);
    if (!(ref > 0))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "rig: the default %s has zero length", what);
    double s = len / ref;
    for (int j = from; j <= to; j++)
        d->link[j].a *= s, d->link[j].d *= s;
    return HANDS_OK;
}

static hands_status bone(const v3 *p, int a, int b, double *len, hands_error *err)
{
    *len = v3_dist(p[a], p[b]);
    if (!(*len > MIN_BONE))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "rig: the bone %s -> %s is %.3g m long (at least %g m)",
                           hands_joint_name(a), hands_joint_name(b), *len, MIN_BONE);
    return HANDS_OK;
}

/* The thumb's first capsule (the metacarpal) and whether it starts at the CMC in every posture:
 * the links before it have no length, so their joints turn about the CMC itself. -1 if not. */
static int thumb_cmc_capsule(const hands_digit_spec *t)
{
    for (int i = 0; i < t->dof; i++) {
        if (t->radius[i] > 0)
            return i;
        if (t->link[i].a != 0 || t->link[i].d != 0)
            return -1;
    }
    return -1;
}

/* Thins the thumb's metacarpal capsule where a rig puts a finger's metacarpal closer to the
 * thumb's CMC than the default radii allow. The capsule's end at the CMC is a sphere that no
 * thumb angle moves, as fixed in the palm as the finger metacarpals: an overlap there is in
 * every posture, and every pinch and fist would fail the overlap test for the rig's bone
 * layout rather than for anything the posture does. The right generic hand's index metacarpal
 * passes 20.0 mm from the CMC, against radii of 11.9 + 9.4 mm (the left one's 22.6 mm, the
 * default hand's 23.6 mm). The finger metacarpals keep their radii: their gaps to the fingers
 * and the palm's width stay the default's. */
static hands_status fit_thumb_metacarpal(hands_hand_spec *s, hands_error *err)
{
    hands_digit_spec *t = &s->digit[HANDS_THUMB];
    int c = thumb_cmc_capsule(t);
    if (c < 0)
        return HANDS_OK;
    double r = t->radius[c];
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &s->digit[f];
        double at, dist = sqrt(hands__point_segment(t->base.pos, d->metacarpal, d->base.pos, &at));
        r = fmin(r, dist - d->metacarpal_radius - CMC_CLEARANCE * s->hand_breadth);
        /* no thickness left: a capsule of radius 0 would not be tested at all */
        if (!(r > 0))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                               "rig: the %s finger's metacarpal passes %.3g m from the thumb's CMC, inside its"
                               " own radius %.3g m", hands_finger_name((hands_finger)f), dist, d->metacarpal_radius);
    }
    t->radius[c] = r;
    return HANDS_OK;
}

hands_status hands_hand_spec_from_rig(const hands_rig_joints *joints, hands_side side, hands_hand_spec *spec,
                                      hands_error *err)
{
    if (!spec || (side != HANDS_RIGHT && side != HANDS_LEFT))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hand spec from rig: NULL output or bad side");
    hands_status st = hands__rig_check_joints(joints, "rig", err);
    if (st != HANDS_OK)
        return st;
    v3 p[HANDS_JOINT_COUNT];
    hands__rig_right_coords(joints, side, p);
    double L, B;
    if ((st = hands__rig_size_estimate(p, &L, &B, err)) != HANDS_OK)
        return st;
    if (!(L >= 0.12 && L <= 0.25))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "rig: hand length %.4g m (from the middle finger, %.4g m from the wrist to its tip along"
                           " the bones) is outside 0.12 .. 0.25 m; is the rig in metres?", L, middle_chain(p));
    if (!(B >= 0.05 && B <= 0.13) || B / L < 0.3 || B / L > 0.65)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "rig: hand breadth %.4g m (from the index-to-pinky knuckle span) is outside 0.05 .. 0.13 m"
                           " or 0.3 .. 0.65 x the hand length %.4g m", B, L);
    hands_hand_params hp = {L, B, side, HANDS_PRESET_ANATOMICAL};
    hands_hand_spec s;
    if ((st = hands_hand_spec_default(&hp, &s, err)) != HANDS_OK)
        return st;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        hands_digit_spec *d = &s.digit[f];
        int b = hands__rig_first_joint(f);
        double len[3];
        for (int k = 0; k < 3; k++)
            if ((st = bone(p, b + 1 + k, b + 2 + k, &len[k], err)) != HANDS_OK)
                return st;
        d->metacarpal = p[b];
        d->base.pos = p[b + 1];
        d->base.rot = finger_base_rotation(p, b, d->base.rot);
        for (int k = 0; k < 3; k++) /* links 2..4 (link 1 is the abduction, a = 0) */
            if ((st = scale_links(d, 1 + k, 1 + k, len[k], "finger segment", err)) != HANDS_OK)
                return st;
    }
    hands_digit_spec *t = &s.digit[HANDS_THUMB];
    int b = hands__rig_first_joint(HANDS_THUMB);
    double len[3];
    for (int k = 0; k < 3; k++)
        if ((st = bone(p, b + k, b + 1 + k, &len[k], err)) != HANDS_OK)
            return st;
    t->base.pos = p[b];
    t->metacarpal = p[b];
    /* CMC -> MCP: the links up to the metacarpal's (the MCP is frame 3's origin, as in
     * hands_hand_joint_positions); then the proximal and distal phalanges */
    if ((st = scale_links(t, 0, 2, len[0], "thumb metacarpal", err)) != HANDS_OK ||
        (st = scale_links(t, 3, 3, len[1], "thumb proximal phalanx", err)) != HANDS_OK ||
        (st = scale_links(t, 4, 4, len[2], "thumb distal phalanx", err)) != HANDS_OK)
        return st;
    if ((st = fit_thumb_metacarpal(&s, err)) != HANDS_OK)
        return st;
    /* validate as a model would */
    hands_hand_model *m = NULL;
    hands_error e;
    if (hands_hand_model_create_from_spec(&s, &m, &e) != HANDS_OK)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "rig: the hand built from it is not valid: %s", e.message);
    hands_hand_model_destroy(m);
    *spec = s;
    return HANDS_OK;
}
