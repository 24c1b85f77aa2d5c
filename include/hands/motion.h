/* HANDS execution (paper 4.4.5 and 4.6): the closing of the hand on the object's real mesh, and
 * the whole motion of a grasp (approach with the preshape, closing, hold, lift) as a timeline.
 *
 * World frame, Z up, metres, seconds, radians. The object's mesh is given in the world (placed
 * where it stands) with its query tree (hands_bvh_build). */
#ifndef HANDS_MOTION_H
#define HANDS_MOTION_H

#include "hands/body.h"
#include "hands/plan.h"
#include "hands/query.h"
#include "hands/timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- closing (4.6) ----------------------------------------------------------------------- */

typedef struct hands_close_options {
    double step;       /* share of a digit's path per step, (0, 0.5]; default 0.025 */
    double tolerance;  /* m: a contact is found to within this depth by bisection on the step
                          (default 0.0005) */
    bool palm;         /* count the palm's contact too (a power grasp); default false */
} hands_close_options;

hands_close_options hands_close_options_defaults(void);

#define HANDS_CLOSE_MAX_PATH 256

typedef struct hands_close_result {
    hands_hand_state state;      /* the closed hand */
    int contact_count;
    hands_timeline_contact contacts[HANDS_TIMELINE_MAX_CONTACTS]; /* every link (and in power the
                                    palm) within the tolerance of the surface at the end */
    double max_penetration;      /* m: the deepest any link (or the palm) lies inside the mesh */
    unsigned touching;           /* HANDS_FINGER_BIT_* of the digits that touch */
    int steps;                   /* steps taken */
    int path_count;              /* states after each step, path[0] the start */
    hands_hand_state path[HANDS_CLOSE_MAX_PATH];
} hands_close_result;

/* Closes the digits in `digits` (HANDS_FINGER_BIT_*) of the hand at palm_pose (palm frame ->
 * world) from `from` toward `to` (the completed pinch: each joint moves linearly from its angle
 * in `from` to its angle in `to`, and past it on toward the fist, up to twice as far), all
 * digits stepping together (a digit that starts inside the mesh first opens the other way,
 * up to the length of its path, until it is out). The paper's rule: when link i of a digit touches the mesh, joints
 * 0 .. i of that digit lock and its distal joints go on; the digit is done when its distal link
 * touches or its path ends. A touch is found to within the tolerance by bisection on the step,
 * so no link ends deeper than it. Digits not in `digits` keep their angles; the finger coupling
 * is not applied (a locked PIP leaves the DIP free). Links far from the mesh are not queried
 * again until they could have moved that far. No allocation. HANDS_ERR_INVALID_ARGUMENT for NULL
 * or non-finite input, the errors of the mesh queries. */
hands_status hands_close(const hands_hand_model *model, const hands_system_postures *sys, const hands_bvh *object,
                         const hands_transform *palm_pose, const hands_hand_state *from, const hands_hand_state *to,
                         unsigned digits, const hands_close_options *opts, hands_close_result *out, hands_error *err);

/* ---- the whole motion (4.4.5, 4.6) -------------------------------------------------------- */

/* What a grasp's motion is made from: the plan (hands_plan_make) and the world it was made in. */
typedef struct hands_motion_input {
    const hands_hand_model *hand;
    const hands_arm_model *arm;
    const hands_system_postures *postures;   /* the hand's (hands_system_postures_compute) */
    const hands_plan *plan;                  /* its chosen candidate, preshape and arm */
    const hands_plan_part *parts;            /* [part_count]: what the plan was made from */
    int part_count;
    const hands_bvh *object;                 /* the object's mesh in the world, for the closing */
    const hands_scene_support *support;      /* NULL: none */
    const hands_environment_body *obstacles; /* [obstacle_count] */
    int obstacle_count;
    const double *arm_start;                 /* 7 angles, rad (NULL: the arm's rest) */
    const hands_hand_state *hand_start;      /* NULL: rest */
} hands_motion_input;

typedef struct hands_motion_options {
    double fps;               /* frames per second (default 30) */
    double duration;          /* s of transport, start to the grasp position; <= 0 (default):
                                 0.4 s + 1 s per metre of wrist travel, which gives the 0.6 - 0.9
                                 s of Jeannerod's reaches of 20 - 50 cm */
    double approach_distance; /* m: the approach key position lies this far from the grasp
                                 position, back along the palm side (default 0.06) */
    double close_duration;    /* s (default 0.35) */
    double hold;              /* s (default 0.4) */
    double lift;              /* m: the wrist, and the object with it, rise this much after the
                                 hold (default 0: no lift) */
    double lift_duration;     /* s (default 0.8) */
    bool place;               /* after the lift, carry the object so that its centre (the main
                                 part's hands_plan_part.center) comes to place_at; default false */
    hands_vec3 place_at;      /* world, m; timed as a reach: 0.4 s + 1 s per metre */
    double start_closure;     /* the hand starts this far from its start posture toward the
                                 relaxed pinch (default 0.5: thumb and fingers loosely together,
                                 as a hand at rest on the table and as in prehension studies) */
    double joint_speed;       /* rad/s: no arm joint moves faster (default 8: a brisk reach; the
                                 forearm's and the wrist's turns are the quickest) */
    hands_close_options close;
} hands_motion_options;

hands_motion_options hands_motion_options_defaults(void);

/* Where the time of hands_motion_make goes (hands_motion_report.timings_ms). */
typedef enum hands_motion_phase {
    HANDS_MOTION_APPROACH = 0, /* the wrist path, the arm's IK along it, the clearance checks */
    HANDS_MOTION_CLOSE,        /* the closing on the mesh */
    HANDS_MOTION_LIFT,         /* hold and lift */
    HANDS_MOTION_TIMELINE,     /* phases, apertures, the check of the frames */
    HANDS_MOTION_PHASES
} hands_motion_phase;

/* "approach", "close", "lift", "timeline" (NULL for a bad value). */
const char *hands_motion_phase_name(hands_motion_phase p);

typedef struct hands_motion_report {
    double transport;         /* s: start to the grasp position (the closing's start) */
    double aperture_peak;     /* m: the widest thumb-to-pinch-finger tip distance on the way */
    double aperture_peak_time; /* s */
    double contact_distance;  /* m: the contact surfaces' distance (the candidate's gap) */
    double wrist_travel;      /* m: along the path */
    double max_penetration;   /* m: of the closed hand (hands_close_result) */
    int contact_count;
    unsigned touching;        /* HANDS_FINGER_BIT_* */
    int approach_tries;       /* approach positions tried until one was clear */
    double max_joint_step;    /* rad: the largest arm-joint change between frames */
    double timings_ms[HANDS_MOTION_PHASES];
} hands_motion_report;

/* The motion of a planned grasp as a timeline (*out, the caller's: hands_timeline_destroy):
 * - approach: the wrist from the arm's start along a cubic Bezier curve to the approach key
 *   position, arriving along the approach direction, then straight on to the grasp position;
 *   the control points lie in one plane (the path is straight seen edge-on, curved seen from
 *   the side, paper fig. 17); timed by the minimum-jerk profile on its arc length (one bell-shaped speed
 *   peak); the orientation turned by slerp, complete at 85% of the way; the arm following by
 *   its IK from the previous frame (continuous, inside the limits, the swivel of the previous
 *   frame pulled toward rest);
 * - preshape, during the transport: the hand from its start to its widest at 70% of the time
 *   (the thumb-finger aperture 0.8 x the contact distance + 3.5 cm, kept within 1 - 4 cm over
 *   it: the maximum grip aperture of reach-to-grasp studies grows with size so), then to the
 *   plan's preshape at the grasp position;
 * - close: hands_close from the preshape toward the completed pinch (power: the fist), the
 *   structure's digits;
 * - hold, then lift: the wrist and the object rise by `lift`; then place: the object carried to
 *   place_at.
 * When a frame of the approach brings the hand or the arm into the support, an obstacle or the
 * object, the approach position is raised and moved back (up to 4 tries); then
 * HANDS_ERR_UNREACHABLE names the body. HANDS_ERR_UNREACHABLE too when the arm cannot follow the
 * path. Frames carry the arm and hand angles, the palm pose, the object's pose (identity until
 * lifted: the mesh is in the world) and the aperture; phases approach, preshape, close, hold,
 * lift, place; the contacts at the end. report may be NULL. */
hands_status hands_motion_make(const hands_motion_input *in, const hands_motion_options *opts, hands_arm_ik_workspace *ws,
                               hands_timeline **out, hands_motion_report *report, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
