/* Internal: the hand model's layout and the helpers its source files share. */
#ifndef HANDS_SRC_KIN_HAND_INTERNAL_H
#define HANDS_SRC_KIN_HAND_INTERNAL_H

#include <stdatomic.h>

#include "hands/hand.h"
#include "kin/chain.h"

/* Samples of the finger's tip distance table (q3 grid). 2049 keeps the bracket after the binary
 * search under 0.001 rad for a 100 degree PIP range: linear interpolation in it is good to
 * ~1e-7 rad, one Newton step to ~1e-14, so the search costs two evaluations of the chain.
 * The planar tip positions (for the clamped case's edge search) are kept every 8th sample. */
#define HANDS_FT_N 2049
#define HANDS_FT_STRIDE 8
#define HANDS_FT_NC ((HANDS_FT_N - 1) / HANDS_FT_STRIDE + 1)

/* A digit link with its constant trigonometry folded in, for the fast FK of the IK loops. */
typedef struct fast_link {
    double a, d, theta, ca, sa;
} fast_link;

/* Precomputed per finger: the planar sub-chain (links 2-4) and the table of tip distance from
 * frame 0's origin against q3, monotone (checked when the model is built). */
typedef struct finger_table {
    double s;                 /* sin(alpha1) = +-1: the finger plane's vertical in frame 0 */
    double theta1, theta2, theta3, theta4;
    double a2, a3, a4;
    double q3[HANDS_FT_N];    /* uniform grid over [lower3, upper3] */
    double dist[HANDS_FT_N];  /* |tip - origin| at q3[k] */
    double px[HANDS_FT_NC];   /* tip in the flexion plane at q2 = 0, at q3[k * STRIDE] */
    double py[HANDS_FT_NC];
    int decreasing;           /* 1 if dist falls with q3 (the normal case) */
    double h;                 /* grid step */
} finger_table;

struct hands_hand_model {
    hands_hand_spec spec;              /* right hand; spec.side says which side we serve */
    chain chain[HANDS_FINGER_COUNT];   /* right-hand chains, base = frame 0 in the palm */
    fast_link fast[HANDS_FINGER_COUNT][HANDS_MAX_DOF];
    finger_table table[HANDS_FINGER_COUNT]; /* index .. little */
    double thumb_rest[HANDS_THUMB_DOF];
    /* Figures derived from the spec, computed once on first use (hands__hand_derived): the model
     * stays read-only to its users and may be shared by threads. */
    atomic_int derived;                 /* 0 not yet, 1 being computed, 2 ready */
    double reach[HANDS_FINGER_COUNT];   /* hands_digit_reach */
    double spread[HANDS_FINGER_COUNT];  /* hands_hand_max_spread (thumb: 0) */
    double spread_thumb[HANDS_FINGER_COUNT][HANDS_THUMB_DOF];  /* ... its posture */
    double spread_finger[HANDS_FINGER_COUNT][HANDS_FINGER_DOF];
};

/* Checks a spec (message names fields as the JSON does, "fingers.index.links[2].a: ...") and
 * fills a finger's derived q4 limits. Fails with `code`. */
hands_status hands__hand_spec_check(hands_hand_spec *spec, hands_status code, hands_error *err);

/* create_from_spec, failing with `code` (HANDS_ERR_SCHEMA when the spec came from a file). */
hands_status hands__hand_model_build(const hands_hand_spec *spec, hands_status code, hands_hand_model **out,
                                     hands_error *err);

/* Mirror for left hands: M = diag(1, -1, 1). */
static inline v3 hand_mirror_v3(v3 p) { return v3_make(p.x, -p.y, p.z); }
xform hands__hand_mirror_xform(xform t);

/* The checks of the whole-hand FK functions: model, state and out non-NULL, every angle
 * finite; `what` starts the message ("joint poses"). */
hands_status hands__hand_state_check(const hands_hand_model *model, const hands_hand_state *state, const void *out,
                                     const char *what, hands_error *err);

/* Palm-frame point of the side the model serves, from a right-hand point (and back). */
static inline v3 hand_side_point(const hands_hand_model *m, v3 p)
{
    return m->spec.side == HANDS_LEFT ? hand_mirror_v3(p) : p;
}

/* Right-hand planar tip of a finger at q2 = 0 for q3 (frame 1 coordinates). */
void hands__finger_planar(const finger_table *t, const hands_coupling *c, double q3, double *x,
                          double *y);

/* Thumb tip and pad normal, right hand, palm frame (fast path used by the thumb IK). */
void hands__thumb_fk_fast(const hands_hand_model *m, const double *q, v3 *tip, v3 *pad);

#endif
