/* Shared by the motion's files (approach.c, motion.c). */
#ifndef HANDS_MOTION_INTERNAL_H
#define HANDS_MOTION_INTERNAL_H

#include "hands/motion.h"

#define HANDS__PATH_SAMPLES 512
#define HANDS__PEAK_AT 0.7       /* share of the transport at which the aperture peaks */
#define HANDS__PRESHAPED_AT 0.88 /* ... by which the hand has its preshape */

/* The minimum-jerk position profile 10 t^3 - 15 t^4 + 6 t^5 on [0, 1] (clamped). */
double hands__minjerk(double t);

/* The wrist path: a cubic Bezier to the approach position p[3], then straight to the grasp
 * position, with the curve's arc length table. */
typedef struct hands__path {
    hands_vec3 p[4], grasp;
    double len[HANDS__PATH_SAMPLES + 1];
    double curve;  /* m: the curve's length */
    double length; /* m: the whole path's */
} hands__path;

void hands__path_make(hands__path *w, hands_vec3 start, hands_vec3 approach, hands_vec3 grasp);

/* The point at arc-length fraction f in [0, 1]. */
hands_vec3 hands__path_at(const hands__path *w, double f);

/* The hand during the transport: start -> peak (at HANDS__PEAK_AT) -> preshape (at
 * HANDS__PRESHAPED_AT, then kept). */
typedef struct hands__schedule {
    hands_hand_state start, peak, preshape;
} hands__schedule;

void hands__hand_blend(const hands_hand_state *a, const hands_hand_state *b, double t, hands_hand_state *out);
void hands__hand_schedule(const hands__schedule *s, double tau, hands_hand_state *out);

/* Thumb tip to finger f's tip (m). */
double hands__aperture(const hands_hand_model *m, const hands_hand_state *s, hands_finger f);

hands_status hands__body_clearance(const hands_motion_input *in, const hands_body *b, double *to_world, double *to_object,
                                   const char **who, hands_error *err);

#endif
