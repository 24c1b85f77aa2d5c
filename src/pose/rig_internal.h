/* Internal: what the rig sources share (rig.c reads, rig_fit.c fits, rig_spec.c builds a
 * model). */
#ifndef HANDS_SRC_POSE_RIG_INTERNAL_H
#define HANDS_SRC_POSE_RIG_INTERNAL_H

#include "core/vecmath.h"
#include "hands/rig.h"

/* Joint indices (hands_joint_name order). */
enum {
    HANDS__J_WRIST = 0,
    HANDS__J_THUMB = 1,   /* thumb-metacarpal; +1 proximal, +2 distal, +3 tip */
    HANDS__J_FINGERS = 5, /* index-finger-metacarpal; finger f (1..4) starts at 5 + 5 (f - 1) */
    HANDS__J_PALM = 25
};

/* First joint (the metacarpal) of digit f. */
static inline int hands__rig_first_joint(int f) { return f == 0 ? HANDS__J_THUMB : HANDS__J_FINGERS + 5 * (f - 1); }

/* Checks the 25 WebXR joints are present and every present joint finite; the message starts
 * with `what` and names the joints. HANDS_ERR_INVALID_ARGUMENT. */
hands_status hands__rig_check_joints(const hands_rig_joints *j, const char *what, hands_error *err);

/* The joints of a `side` palm frame as right-hand palm coordinates (y mirrored for a left
 * hand), out[HANDS_JOINT_COUNT]. */
void hands__rig_right_coords(const hands_rig_joints *j, hands_side side, v3 *out);

/* The default model's size for a rig (right-hand palm coordinates of the 25 joints): length from
 * the middle finger's chain (wrist, knuckle, ..., tip), breadth from the index-to-pinky knuckle
 * span, each scaled as on the default model (derived from hands_hand_spec_default, not typed
 * in). Unclamped. HANDS_ERR_INTERNAL if the default spec cannot be made. */
hands_status hands__rig_size_estimate(const v3 *right, double *length, double *breadth, hands_error *err);

#endif
