/* Internal: what the posture sources share: the link capsules of a digit, the closed-form
 * capsule distance, and the pinch search used by the system postures. */
#ifndef HANDS_SRC_POSE_POSE_INTERNAL_H
#define HANDS_SRC_POSE_POSE_INTERNAL_H

#include "core/vecmath.h"
#include "hands/pose.h"

/* A capsule: the points within radius of the segment a-b (palm frame, m). */
typedef struct pose_capsule {
    v3 a, b;
    double radius;
} pose_capsule;

/* The link capsules of digit f at angles q[dof(f)] (palm frame of the model's side), skipping
 * links of zero radius (the fingers' abduction link, the thumb's first two CMC links).
 * caps[HANDS_MAX_DOF]; returns how many were written, the distal link last; 0 on bad input. */
int hands__digit_capsules(const hands_hand_model *m, hands_finger f, const double *q,
                          pose_capsule *caps);

/* The same plus, for a finger, its metacarpal (CMC -> MCP, fixed in the palm) last.
 * caps[HANDS_MAX_DOF + 1]; returns how many were written (the distal link is at
 * hands__digit_capsules' count - 1). */
int hands__digit_capsules_all(const hands_hand_model *m, hands_finger f, const double *q, pose_capsule *caps);

/* Distance between the segments p0-p1 and q0-q1 (either may be a point), m. Closed form: the
 * interior stationary point of the squared distance when it lies in the unit square, else the
 * least of the four endpoint-to-segment distances (the minimum of a convex quadratic over a
 * square is on its boundary when not inside). */
double hands__segment_distance(v3 p0, v3 p1, v3 q0, v3 q1);

/* Signed surface gap of two capsules: segment distance minus both radii (m; < 0 overlaps). */
double hands__capsule_gap(const pose_capsule *a, const pose_capsule *b);

/* The least capsule gap between any link of digit f at qf and any link of digit g at qg. */
double hands__digits_min_gap(const hands_hand_model *m, hands_finger f, const double *qf,
                             hands_finger g, const double *qg);

/* The same, leaving out the pair of distal links when skip_distal is nonzero (two digits whose
 * tips touch on purpose). Fingers count their metacarpal capsules (CMC -> MCP, fixed in the
 * palm) as links too. */
double hands__digits_min_gap_except(const hands_hand_model *m, hands_finger f, const double *qf,
                                    hands_finger g, const double *qg, int skip_distal);

/* A thumb-touch search (pinch.c): the thumb target runs along point + s normal until the gap
 * between the thumb's distal capsule and `other` lies in [gap_min, gap_max], aiming at their
 * middle. */
typedef struct hands__touch {
    v3 point, normal;   /* palm frame; normal unit */
    pose_capsule other;
    double s0;          /* first s */
    double gap_min, gap_max;
    int max_steps;
} hands__touch;

/* Runs the search from thumb angles q[5] (updated in place: the thumb IK is warm-started from
 * them at every step, position only, null-space goal off). Returns 0 with *gap in range, -1 when
 * the thumb cannot reach the line or the steps run out. *steps: IK calls after the first. */
int hands__thumb_touch(const hands_hand_model *m, const hands__touch *t, double *q, double *gap,
                       int *steps);

#endif
