/* Internal: the skeleton both exporters write (export.h): the upper arm, the forearm and the
 * hand's 26 joints, and their world poses (Z up, metres) at a timeline frame. */
#ifndef HANDS_SRC_ANIM_SKELETON_H
#define HANDS_SRC_ANIM_SKELETON_H

#include "core/vecmath.h"
#include "hands/export.h"

#define SKEL_UPPER_ARM 0
#define SKEL_FOREARM 1
#define SKEL_HAND 2 /* bone SKEL_HAND + j is hand joint j (hands_joint_name) */
#define SKEL_BONES (SKEL_HAND + HANDS_JOINT_COUNT)

/* The bone's name ("upper-arm", "forearm", then the WebXR names). */
const char *hands__skel_name(int bone);
/* The parent bone, -1 for the upper arm (the root). */
int hands__skel_parent(int bone);
/* 1 for a digit's tip (a leaf), else 0. */
int hands__skel_is_tip(int bone);

/* Checks an export's input: the pointers, the timeline (hands_timeline_validate). */
hands_status hands__export_check(const hands_export_input *in, hands_error *err);

/* World poses out[SKEL_BONES] at frame f: the upper arm at the shoulder centre turned as the
 * humerus (the arm's DH frame after the shoulder's three joints), the forearm at the elbow
 * centre turned as the radius (after pronation), the hand's joints as hands_hand_joint_poses at
 * the frame's palm pose. hand_rot (may be NULL) holds per hand joint a rotation applied after
 * the joint's own (a rig bone's orientation relative to the model's joint). radius (may be
 * NULL) receives the hand joints' radii [HANDS_JOINT_COUNT]. No allocation. */
hands_status hands__skel_pose(const hands_export_input *in, const hands_timeline_frame *f, const quat *hand_rot,
                              xform *out, double *radius, hands_error *err);

/* Our Z-up world to the files' Y up: (x, y, z) -> (x, z, -y). */
static inline v3 hands__y_up(v3 p) { return v3_make(p.x, p.z, -p.y); }
/* The rotation that does it, -90 degrees about X. */
static inline quat hands__y_up_rot(void) { return quat_make(sqrt(0.5), -sqrt(0.5), 0, 0); }

#endif
