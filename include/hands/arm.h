/* HANDS arm model: shoulder (3 DOF), elbow (1), forearm rotation (1), wrist (2) as a 7-joint
 * revolute chain in standard Denavit-Hartenberg form; forward kinematics of every joint frame
 * and inverse kinematics of the palm pose (analytic seed + damped least squares).
 *
 * Frames (all right-handed, metres, radians):
 * - world: Z up, the table top is z = 0.
 * - shoulder frame S: origin at the glenohumeral joint centre; +X forward (the way the body
 *   faces), +Y to the body's left, +Z up. Its pose in the world is hands_arm_params.shoulder.
 * - palm frame (the chain's tool frame, DESIGN.md): origin at the wrist joint centre, +X toward
 *   the middle finger's MCP joint (distal), +Z out of the back of the hand, +Y = Z x X.
 *   For the right hand +Y points to the thumb (radial) and the palm faces -Z.
 *
 * Joint zero (all angles 0): the arm hangs straight down along -Z_S, the palm faces the thigh,
 * the thumb points forward (+X_S): palm X = -Z_S, palm Y = +X_S, palm Z = -Y_S (right arm).
 * Positive directions: shoulder flexion (arm forward), abduction (arm away from the body),
 * internal rotation, elbow flexion, pronation, wrist flexion (toward the palm), radial deviation.
 * The shoulder is a flexion - abduction - axial rotation Cardan sequence; the wrist axes and the
 * forearm axis meet at the wrist centre, so the wrist centre depends on joints 0..3 only.
 *
 * Left arm: the mirror image of the right arm in the shoulder frame's XZ plane (Y_S -> -Y_S).
 * The same angles mean the same anatomical motion. A left palm frame is the mirrored right palm
 * frame made right-handed again: X distal and Z dorsal as before, so +Y points away from the
 * thumb (ulnar); the hand model serves both sides by negating Y (DESIGN.md).
 *
 * Model vs state: a hands_arm_model is read-only after creation and may be shared by threads;
 * joint angles are plain arrays (hands_arm_state); IK scratch lives in a hands_arm_ik_workspace,
 * one per thread. */
#ifndef HANDS_ARM_H
#define HANDS_ARM_H

#include "hands/kin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Number of arm joints. */
#define HANDS_ARM_JOINTS 7

/* Joint indices, in chain order (the order of every q[7] array). */
typedef enum hands_arm_joint {
    HANDS_ARM_SHOULDER_FLEXION = 0,  /* + forward / - extension (backward) */
    HANDS_ARM_SHOULDER_ABDUCTION,    /* + away from the body / - adduction across it */
    HANDS_ARM_SHOULDER_ROTATION,     /* + internal (medial) / - external rotation of the humerus */
    HANDS_ARM_ELBOW_FLEXION,         /* 0 = straight, + bends */
    HANDS_ARM_FOREARM_PRONATION,     /* + pronation / - supination; 0 = mid-position (handshake) */
    HANDS_ARM_WRIST_FLEXION,         /* + palmar flexion / - extension (dorsiflexion) */
    HANDS_ARM_WRIST_DEVIATION        /* + radial / - ulnar deviation */
} hands_arm_joint;

typedef enum hands_arm_side {
    HANDS_ARM_RIGHT = 0,
    HANDS_ARM_LEFT = 1
} hands_arm_side;

/* Anthropometric segment ratios (fraction of stature H), Drillis & Contini (1966) as tabulated
 * in Winter, "Biomechanics and Motor Control of Human Movement", fig. 4.1:
 * shoulder-elbow 0.186 H, elbow-wrist 0.146 H, wrist-fingertip (hand) 0.108 H. */
#define HANDS_ARM_UPPER_ARM_RATIO 0.186
#define HANDS_ARM_FOREARM_RATIO 0.146
#define HANDS_ARM_HAND_RATIO 0.108

/* Default stature (m). (The default hand length is the default hand model's,
 * hands_hand_params_defaults().hand_length, not a number of the arm's own.) */
#define HANDS_ARM_DEFAULT_STATURE 1.75

/* Parameters of an arm model. Get them from hands_arm_params_defaults(), change what you need,
 * pass them to hands_arm_model_create (which copies them). */
typedef struct hands_arm_params {
    hands_arm_side side;        /* default HANDS_ARM_RIGHT */
    double stature;             /* body height H (m), default 1.75; scales zero lengths below */
    double upper_arm_length;    /* shoulder to elbow centre (m); <= 0: 0.186 H (default 0) */
    double forearm_length;      /* elbow to wrist centre (m); <= 0: 0.146 H (default 0) */
    double hand_length;         /* wrist centre to middle fingertip (m), used for the reach
                                 * figures only; <= 0: 0.108 H. Default: the default hand
                                 * model's length (hands_hand_params_defaults, 0.19 m). It must be
                                 * the length of the hand the arm carries: a scene's arm takes it
                                 * from the scene's hand (hands_scene_arm_params, hands/scene.h) */
    hands_transform shoulder;   /* shoulder frame S in the world (see top of file); default
                                 * hands_arm_default_shoulder(side) */
    double lower[HANDS_ARM_JOINTS]; /* joint limits (rad), lower[j] < upper[j]; default */
    double upper[HANDS_ARM_JOINTS]; /*   hands_arm_default_limits() */
    double rest[HANDS_ARM_JOINTS];  /* natural posture (rad), within the limits: IK start and
                                     * null-space goal; default hands_arm_default_rest() */
} hands_arm_params;

/* Defaults: a right arm of a 1.75 m adult seated at a table, shoulder at
 * hands_arm_default_shoulder(HANDS_ARM_RIGHT), lengths from stature, physiological limits. */
hands_arm_params hands_arm_params_defaults(void);

/* The default shoulder frame in the world: a seated adult (H = 1.75 m) at a table whose top is
 * z = 0, the object to grasp at the world origin. Facing +X (identity rotation); the right
 * shoulder centre at (-0.30, -0.15, +0.30) m: 0.30 m behind the object, 0.15 m to its right and
 * 0.30 m above the table top (seated shoulder height ~0.59 m over a 0.45 m seat, less a 0.73 m
 * table and the acromion-to-joint drop). The object is 0.45 m from the shoulder, within the
 * paper's reach tests (4.4.1: contact surfaces within the fingertip reach, 0.771 m; 4.4.2: the
 * wrist within the arm length, 0.581 m). The left shoulder mirrors it:
 * (-0.30, +0.15, +0.30). */
hands_transform hands_arm_default_shoulder(hands_arm_side side);

/* Default limits, radians (degrees here), from the AAOS clinical ranges of motion (American
 * Academy of Orthopaedic Surgeons, "Joint Motion: Method of Measuring and Recording", 1965, as
 * tabulated in Norkin & White, "Measurement of Joint Motion", table A.1):
 *   shoulder flexion  -60 .. 180   (extension 60, flexion 180)
 *   abduction         -40 .. 150   (horizontal adduction across the body ~40; abduction is 180
 *                                   clinically, capped at 150 since our Cardan angle reaches the
 *                                   overhead posture through flexion too)
 *   rotation          -90 .. 70    (external 90, internal 70)
 *   elbow flexion       0 .. 150
 *   pronation         -80 .. 80    (supination 80, pronation 80)
 *   wrist flexion     -70 .. 80    (extension 70, flexion 80)
 *   wrist deviation   -30 .. 20    (ulnar 30, radial 20)
 * Clinical ranges are measured one plane at a time; box limits on these Cardan angles only
 * approximate the coupled shoulder range. lower, upper: arrays of HANDS_ARM_JOINTS. */
void hands_arm_default_limits(double *lower, double *upper);

/* Clearance (m) of the default start over the table top z = 0: with the default shoulder, the
 * arm at hands_arm_default_rest and the default hand (hands_hand_model_create(NULL)) at rest
 * (hands_hand_state_rest) in its palm frame, every one of the hand's 26 joint centres
 * (hands_hand_joint_positions) and the elbow centre lie at least this high. */
#define HANDS_ARM_REST_CLEARANCE 0.03

/* Default natural posture (rad): the relaxed arm forward and out, elbow bent, the forearm
 * partly pronated, the wrist slightly extended (the "functional position"): flexion 30,
 * abduction 20, internal rotation 15, elbow 70, pronation 25, wrist -10 (extension),
 * deviation 0 degrees. It is the IK's natural posture and a scene's default start (hands/scene.h).
 * With the default shoulder and hand it holds the hand just over the table, right of the object
 * (wrist at about (0.11, -0.23, 0.06) m, the fingers pointing forward, back of the hand up and
 * out, the little fingertip lowest at about 3.5 cm) and the elbow about 3.5 cm over the table,
 * both at least HANDS_ARM_REST_CLEARANCE above it. q: HANDS_ARM_JOINTS entries. */
void hands_arm_default_rest(double *q);

/* Stable joint name ("shoulder-flexion", "shoulder-abduction", "shoulder-rotation",
 * "elbow-flexion", "forearm-pronation", "wrist-flexion", "wrist-deviation"); NULL if j is out
 * of range. */
const char *hands_arm_joint_name(int j);

/* Opaque, read-only after creation. */
typedef struct hands_arm_model hands_arm_model;

/* Validates p (finite values, positive lengths after derivation, a unit shoulder quaternion
 * (normalised if within 1e-6), lower < upper, rest within limits) and creates a model. Errors
 * name the bad field: HANDS_ERR_INVALID_ARGUMENT. *out receives the model (free with
 * hands_arm_model_destroy). */
hands_status hands_arm_model_create(const hands_arm_params *p, hands_arm_model **out,
                                    hands_error *err);

/* Frees m. NULL is a no-op. */
void hands_arm_model_destroy(hands_arm_model *m);

/* The model's parameters, with derived lengths filled in (never <= 0). Owned by m. */
const hands_arm_params *hands_arm_model_params(const hands_arm_model *m);

/* The arm's lengths (m). Two of them: the arm itself ends at the wrist; its reach to the
 * fingertips adds the hand. With the defaults (H = 1.75 m, hand 0.19 m): upper arm 0.186 H =
 * 0.3255, forearm 0.146 H = 0.2555, arm length 0.581, fingertip reach 0.771.
 *
 * Arm length: shoulder centre to wrist centre at full extension, upper arm + forearm (without
 * the hand). */
double hands_arm_length(const hands_arm_model *m);

/* Hand length: wrist centre to middle fingertip, as given or derived (hands_arm_params). */
double hands_arm_hand_length(const hands_arm_model *m);

/* Reach to the fingertips: shoulder centre to middle fingertip with the arm and hand stretched
 * out, arm length + hand length. This is the paper's "length of the arm" of test 1 (4.4.1: a
 * contact surface farther from the shoulder than this is out of reach). */
double hands_arm_fingertip_reach(const hands_arm_model *m);

/* The paper's wrist reach (4.4.2, test 5: the wrist at a grasp position must lie within the
 * "length of the arm minus the length of the hand" of the shoulder). The paper's arm length
 * includes the hand (test 1), so this is the fingertip reach less the hand: the arm length
 * shoulder to wrist, hands_arm_length. */
double hands_arm_wrist_reach(const hands_arm_model *m);

/* The chain of the RIGHT arm in the shoulder frame: dh[HANDS_ARM_JOINTS] receives the DH table
 * (hands_dh: a, d in m; alpha, theta in rad) and *base (if not NULL) frame 0 in the shoulder
 * frame. The tool (palm) frame equals frame 7. A left arm is this chain mirrored (see top).
 * The table: a = 0 throughout; alpha = 90, -90, 90, -90, 90, 90, 0 deg; d = 0, 0, -Lu, 0, -Lf,
 * 0, 0 (Lu, Lf upper arm and forearm lengths: z2 and z4 point up the bones, so that internal
 * rotation and pronation are positive); theta = 0, 90, 90, 0, 90, -90, 0 deg. Frame 0 has
 * x0 = -Z_S, y0 = +X_S, z0 = -Y_S (the flexion axis). World pose of frame i (right arm):
 * shoulder * base * DH_1(q_1) ... DH_i(q_i). */
void hands_arm_model_dh(const hands_arm_model *m, hands_dh *dh, hands_transform *base);

/* Mutable state: joint angles (rad) in hands_arm_joint order. A plain value: copy freely. */
typedef struct hands_arm_state {
    double q[HANDS_ARM_JOINTS];
} hands_arm_state;

/* The model's rest posture as a state. */
hands_arm_state hands_arm_state_rest(const hands_arm_model *m);

/* 1 if every q[j] lies within [lower[j], upper[j]] (inclusive), else 0. q: 7 entries. */
int hands_arm_within_limits(const hands_arm_model *m, const double *q);

/* Result of forward kinematics, everything in world coordinates. */
typedef struct hands_arm_pose {
    hands_transform frame[HANDS_ARM_JOINTS]; /* frame[j]: DH frame j+1 (after joint j), mirrored
                                              * for a left arm; frame[6] is the palm frame */
    hands_vec3 shoulder;  /* shoulder centre (m) */
    hands_vec3 elbow;     /* elbow centre (m) */
    hands_vec3 wrist;     /* wrist centre (m) = palm.pos */
    hands_transform palm; /* palm frame (the hand model's root) */
} hands_arm_pose;

/* Forward kinematics at q[7] (rad; limits are not enforced). Fails with
 * HANDS_ERR_INVALID_ARGUMENT on NULL or non-finite input. No allocation. */
hands_status hands_arm_fk(const hands_arm_model *m, const double *q, hands_arm_pose *out,
                          hands_error *err);

/* ---- inverse kinematics ---- */

/* A solve is "reached" when the final palm pose is within these of the target. */
#define HANDS_ARM_IK_POSITION_TOLERANCE 1e-5 /* m */
#define HANDS_ARM_IK_ANGLE_TOLERANCE 1e-4    /* rad */

typedef enum hands_arm_ik_status {
    HANDS_ARM_IK_REACHED = 0, /* position error <= 1e-5 m and angle error <= 1e-4 rad */
    HANDS_ARM_IK_CLAMPED = 1  /* not reachable within the limits: the nearest pose found */
} hands_arm_ik_status;

/* "reached" or "clamped". */
const char *hands_arm_ik_status_name(hands_arm_ik_status s);

typedef struct hands_arm_ik_options {
    int analytic_seed;          /* 1 (default): seed from the closed-form elbow/swivel solution;
                                 * 0: damped least squares only, from `start` */
    const double *start;        /* 7 angles (rad): the start when analytic_seed is 0, else a
                                 * second start tried when the seeded solve does not reach;
                                 * NULL (default): the rest posture */
    int swivel_samples;         /* swivel angles tried by the seed, 8..256; default 24 */
    int max_iterations;         /* damped least-squares iterations, default 100 */
    double orientation_weight;  /* m per rad: weighs angle against position error in the
                                 * least-squares objective, default 0.1 */
    double damping;             /* initial damping lambda (m), adapted per step, default 1e-3 */
    double nullspace_gain;      /* 0..1: pull toward the rest posture in the null space per
                                 * iteration while the error exceeds 0.1 mm or 1 mrad (then the
                                 * last steps converge undisturbed), default 0.05 */
    int extra_starts;           /* 0..2: when the seeded solve does not reach, how many more
                                 * starts to try (the shoulder-gimbal seed, then `start`);
                                 * default 2. 0 makes an unreachable pose cost one solve, for
                                 * screening many poses */
} hands_arm_ik_options;

hands_arm_ik_options hands_arm_ik_options_defaults(void);

typedef struct hands_arm_ik_result {
    hands_arm_ik_status status;
    double q[HANDS_ARM_JOINTS];  /* solution (rad), always within the limits, never NaN */
    double position_error;       /* |palm position - target position| (m) */
    double angle_error;          /* rotation angle between palm and target orientation (rad) */
    hands_transform palm;        /* palm pose reached (world) */
    int iterations;              /* damped least-squares iterations used */
} hands_arm_ik_result;

/* Per-thread IK scratch memory (opaque). Create one per thread; a model may be shared. */
typedef struct hands_arm_ik_workspace hands_arm_ik_workspace;

hands_status hands_arm_ik_workspace_create(hands_arm_ik_workspace **out, hands_error *err);
void hands_arm_ik_workspace_destroy(hands_arm_ik_workspace *ws); /* NULL: no-op */

/* Inverse kinematics of the palm pose. target: the palm frame wanted in the world (position in
 * m; quaternion w x y z, normalised here, must have norm within 1e-3 of 1). opt: NULL for the
 * defaults. Unreachable targets (too far, too close, orientation beyond the wrist's limits) are
 * not an error: out->status is HANDS_ARM_IK_CLAMPED and out->q the nearest pose found (least
 * weighted error within the limits). Fails with HANDS_ERR_INVALID_ARGUMENT on NULL arguments,
 * non-finite or non-unit targets, bad options. No allocation; thread safe with one ws each.
 * Method: the analytic seed picks the swivel angle (elbow circle about the shoulder-wrist axis)
 * and branches nearest the rest posture within the limits, then damped least squares polishes
 * (and handles what the seed cannot: limits, unreachable targets); if that does not reach, it
 * tries again from a seed at the shoulder's gimbal and from `start`. Measured: every one of
 * 10^5 FK-of-random-in-limit-angle targets reached; about 2 in 10^6 (shoulder at its gimbal
 * with two joints at limit corners) end clamped within 0.1 mm and 2 mrad. */
hands_status hands_arm_ik_solve(const hands_arm_model *m, hands_arm_ik_workspace *ws,
                                const hands_transform *target, const hands_arm_ik_options *opt,
                                hands_arm_ik_result *out, hands_error *err);

/* A cheap screen for hands_arm_ik_solve, for planners that test many poses: the closed-form
 * solution alone (the elbow from the shoulder-wrist distance, the swivel angle and branches
 * nearest the rest posture over `samples` swivel angles, 8..256, then refined, without the
 * solve's finer grid), checked by forward kinematics. Returns 1 with the angles in q (7, rad) when it reaches target within
 * HANDS_ARM_IK_POSITION_TOLERANCE and HANDS_ARM_IK_ANGLE_TOLERANCE inside the limits: the pose
 * hands_arm_ik_solve with as many swivel samples returns (its polish has nothing left to do).
 * Returns 0 otherwise (q then holds the seed, possibly outside the limits): the wrist is out of
 * the elbow's range, or no sampled swivel angle keeps every joint within its limits (refused
 * at once, without the search's refinements, when every sample leaves them by more than 0.05
 * rad^2, summed squares: 1981 of 2000 FK-of-random-in-limit-angle poses pass at 12 samples); the full
 * solve may still reach a target whose feasible swivel interval is narrower than the samples
 * (one at the edge of the arm's range), and finds the nearest pose of one that is unreachable. No allocation; NULL or non-finite arguments return 0. */
int hands_arm_ik_screen(const hands_arm_model *m, const hands_transform *target, int samples, double *q);

/* A bound cheaper still (a few dot products): how far the palm's X axis (toward the fingers) of
 * target lies beyond what the wrist can bend from the forearm, rad: the least angle between
 * palm X and the forearm over the elbow's swivel circle for target's wrist position (palm X .
 * forearm = cos(flexion) cos(deviation)), less the largest angle the wrist's flexion and
 * deviation limits allow. > 0: no arm posture within the limits reaches target (a necessary
 * condition: <= 0 does not promise a solution). NAN for NULL or bad arguments. */
double hands_arm_ik_bend_excess(const hands_arm_model *m, const hands_transform *target);

/* ---- files (schema "hands.arm-model", version 1) ----
 * {"schema": "hands.arm-model", "version": 1, "side": "right"|"left", "stature": m,
 *  "upper_arm_length": m, "forearm_length": m, "hand_length": m,
 *  "shoulder": {"position": [x, y, z], "orientation": [w, x, y, z]},
 *  "joints": [{"name": "shoulder-flexion", "lower": rad, "upper": rad, "rest": rad}, ... 7]}
 * Every field but "schema" and "version" is optional (defaults fill in; for a left arm without
 * "shoulder" the mirrored default shoulder); "joints" entries are matched by name; unknown
 * fields are errors. */

/* Parses JSON text into *p. Errors: HANDS_ERR_PARSE (not JSON), HANDS_ERR_SCHEMA (a field is
 * wrong: the message names it), HANDS_ERR_VERSION (version newer than 1). `what` names the
 * source in messages (a path, or NULL). The result still has to pass hands_arm_model_create. */
hands_status hands_arm_params_from_json(const char *text, const char *what, hands_arm_params *p,
                                        hands_error *err);

/* Writes p as JSON text into a new NUL-terminated buffer (free with free()). */
hands_status hands_arm_params_to_json(const hands_arm_params *p, char **text, hands_error *err);

/* Reads / writes (atomically) a parameter file. */
hands_status hands_arm_params_load(const char *path, hands_arm_params *p, hands_error *err);
hands_status hands_arm_params_save(const char *path, const hands_arm_params *p, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
