/* HANDS motion timeline: the sampled motion of an arm and hand grasping an object, as the
 * planner produces it and the exporters (hands/export.h) write it.
 *
 * World frame: right-handed, Z up, the table top z = 0; metres, seconds, radians. A timeline is
 * a plain container owned by the caller: the planner fills its frames, phases and contacts, the
 * exporters only read it. Frames are sampled at `fps`, frame i at time i / fps (the create
 * function sets those times; a filler may change them but they must stay increasing).
 *
 * Consistency the exporters rely on: a frame's palm pose is the palm frame of its arm angles
 * (hands_arm_fk(arm, frame.arm).palm); the exporters draw the hand at the palm pose and the arm
 * from its angles, so a palm pose that disagrees detaches the hand from the forearm. */
#ifndef HANDS_TIMELINE_H
#define HANDS_TIMELINE_H

#include "hands/arm.h"
#include "hands/hand.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One sample of the motion. */
typedef struct hands_timeline_frame {
    double time;                  /* s from the start of the motion */
    double arm[HANDS_ARM_JOINTS]; /* arm angles, rad, hands_arm_joint order (hands/arm.h) */
    hands_hand_state hand;        /* the 21 hand angles, rad (hands/hand.h); the hand hangs from
                                     `palm` */
    hands_transform palm;         /* palm frame -> world */
    hands_transform object;       /* object frame -> world (the object's mesh coordinates are in
                                     its own frame; it moves when lifted) */
    double aperture;              /* m: thumb tip to pinch-finger tip distance */
} hands_timeline_frame;

#define HANDS_PHASE_NAME_MAX 16

/* A named interval of the motion: "approach", "preshape", "close", "hold", "lift", "place".
 * Phases may overlap (the hand preshapes during the approach). */
typedef struct hands_timeline_phase {
    char name[HANDS_PHASE_NAME_MAX];
    double start, end; /* s, 0 <= start <= end */
} hands_timeline_phase;

/* A contact between the hand and the object at the end of the closing. */
typedef struct hands_timeline_contact {
    int digit;         /* hands_finger, or -1 for the palm */
    int link;          /* the digit's link (hands_body_part.link), -1 for the palm */
    hands_vec3 point;  /* world, m: the contact point on the object's surface */
    hands_vec3 normal; /* world, unit: the object's outward surface normal there */
    double depth;      /* m: penetration (> 0 inside the object, <= 0 a gap) */
} hands_timeline_contact;

#define HANDS_TIMELINE_MAX_PHASES 8
#define HANDS_TIMELINE_MAX_CONTACTS 32
#define HANDS_TIMELINE_MAX_FRAMES 1000000

typedef struct hands_timeline {
    double fps;                   /* frames per second, > 0 */
    int frame_count;              /* >= 1 */
    hands_timeline_frame *frames; /* [frame_count], owned by the timeline */
    int phase_count;
    hands_timeline_phase phases[HANDS_TIMELINE_MAX_PHASES];
    int contact_count;
    hands_timeline_contact contacts[HANDS_TIMELINE_MAX_CONTACTS];
} hands_timeline;

/* A new timeline of frame_count frames (1 .. HANDS_TIMELINE_MAX_FRAMES) at fps (> 0, finite):
 * frame i has time i / fps, zero angles, identity palm and object poses and zero aperture; no
 * phases, no contacts. *out is set only on success (free with hands_timeline_destroy).
 * HANDS_ERR_INVALID_ARGUMENT naming the value; HANDS_ERR_NO_MEMORY. */
hands_status hands_timeline_create(int frame_count, double fps, hands_timeline **out, hands_error *err);

/* Frees the timeline and its frames; NULL is a no-op. */
void hands_timeline_destroy(hands_timeline *timeline);

/* The time of the last frame, s (0 for a single frame): the length of the animation clip. */
double hands_timeline_duration(const hands_timeline *timeline);

/* Appends a phase [start, end] (s). HANDS_ERR_INVALID_ARGUMENT for a name that is not one of
 * the six above, start < 0, end < start or non-finite times; HANDS_ERR_LIMIT when full. */
hands_status hands_timeline_add_phase(hands_timeline *timeline, const char *name, double start, double end,
                                      hands_error *err);

/* The phase of that name, NULL if absent. */
const hands_timeline_phase *hands_timeline_find_phase(const hands_timeline *timeline, const char *name);

/* Appends a contact (copied). HANDS_ERR_INVALID_ARGUMENT for a digit outside -1 .. 4 or
 * non-finite values; HANDS_ERR_LIMIT when full. */
hands_status hands_timeline_add_contact(hands_timeline *timeline, const hands_timeline_contact *contact,
                                        hands_error *err);

/* Checks what the exporters need: fps > 0, frame_count >= 1, times finite and strictly
 * increasing from >= 0, every angle, pose and aperture finite, quaternions of unit length
 * (to 1e-6). HANDS_ERR_INVALID_ARGUMENT naming the frame and field ("frame 12: palm.rot"). */
hands_status hands_timeline_validate(const hands_timeline *timeline, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif /* HANDS_TIMELINE_H */
