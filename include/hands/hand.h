/* HANDS hand model: four fingers and a thumb as Denavit-Hartenberg chains, their forward
 * kinematics and the inverse kinematics of Rijpkema & Girard 1991, section 2.2.
 *
 * Frames. Everything is given in the PALM FRAME unless a palm pose is passed: origin at the
 * wrist joint centre, +X toward the middle finger's MCP joint (distal), +Y toward the thumb
 * (radial), +Z = X x Y out of the back of the hand; the palm faces -Z. Metres and radians.
 *
 * Left hands. A model always stores a RIGHT hand (its hands_hand_spec); a left hand is its mirror
 * image in the palm's XZ plane (y -> -y). For a left model every position the functions below
 * return (frames, tips, joint positions) is mirrored (x, -y, z), every frame's axes become
 * (Mx, -My, Mz) with M = diag(1, -1, 1) so they stay right-handed, and IK targets and pad
 * directions are mirrored before solving. Joint angles mean the same on both sides: positive
 * flexion curls toward the palm, positive finger abduction q1 turns toward the thumb.
 *
 * Fingers (index, middle, ring, little), 4 joints each, q1..q4 = q[0..3]:
 *   q1 MCP abduction (about z0, the palm normal at the MCP; + toward the thumb),
 *   q2 MCP flexion, q3 PIP flexion, q4 DIP flexion; + flexion curls toward the palm.
 *   Frame 0 is at the MCP; link 1 has a = 0, alpha = -pi/2 so joints 2-4 move the finger in a
 *   plane containing z0. q4 is not free: q4 = f(q3), the model's coupling (2/3 q3 by default).
 * Thumb, 5 joints, q1..q5 = q[0..4], all 0 = the relaxed thumb of the WebXR generic hand rig
 * (straight along its metacarpal, which points distally, radially and palmar, its pad facing
 * ulnar; docs/hand-model.md):
 *   q1 rotation about that relaxed metacarpal axis (+ pronation: the pad turns from ulnar toward
 *      the fingers, as in opposition),
 *   q2 CMC flexion (+ moves the thumb toward its pad: ulnar, across the palm; - radial),
 *   q3 CMC palmar abduction (+ lifts the thumb away from the palm; - toward the palm plane),
 *   q4 MCP flexion, q5 IP flexion (+ curls the tip toward the pad side).
 *   Frame 0 is at the CMC with z0 along the relaxed metacarpal (pointing back toward the CMC)
 *   and x0 along its pad direction; joints 1-3 intersect there (a spherical CMC), links 3-5 are
 *   the metacarpal and the two phalanges, and the MCP and IP flexion axes start parallel to the
 *   CMC flexion axis.
 *   The thumb IK's joint-space goal is q1 = q3 and q5 = 7/5 q4: pronation grows with palmar
 *   abduction (the conjunct rotation of opposition) and the IP flexes 1.4 times as much as the
 *   MCP (the paper's tendon synergy). The paper's other relation, q3 = 2 (q2 - pi/6), was stated
 *   for its own axes, which it does not give; on these it would ask for 60 degrees of adduction
 *   at the relaxed flexion, outside the range.
 * Pads. A digit's pad normal is the y axis of its tip frame: the side its distal link flexes
 *   toward, turned about the distal bone by the last link's alpha (the pad's axial rotation; a
 *   finger's other links must have alpha = 0). The default fingers' pads turn toward the thumb
 *   by their rest supination (index 12, middle 8, ring 4, little 9 degrees); alpha = 0 is the
 *   paper's model.
 * Tips are the centres of the finger pads: the tip point sits inside the pad, one pad radius
 * or so short of the skin's end, as the WebXR "tip" joints do.
 *
 * A hands_hand_model is read-only after creation and may be shared by threads; the angles live
 * in a hands_hand_state (or plain arrays) owned by the caller. No function below allocates
 * except create/load/save/to_json. */
#ifndef HANDS_HAND_H
#define HANDS_HAND_H

#include "hands/kin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hands_finger {
    HANDS_THUMB = 0,
    HANDS_INDEX,
    HANDS_MIDDLE,
    HANDS_RING,
    HANDS_LITTLE,
    HANDS_FINGER_COUNT
} hands_finger;

typedef enum hands_side { HANDS_RIGHT = 0, HANDS_LEFT } hands_side;

#define HANDS_FINGER_DOF 4   /* joints of index .. little (the 4th coupled to the 3rd) */
#define HANDS_THUMB_DOF 5    /* joints of the thumb */
#define HANDS_MAX_DOF 5      /* the longest chain */
#define HANDS_HAND_DOF 21    /* 5 + 4 x 4 */
#define HANDS_JOINT_COUNT 26 /* the 25 WebXR hand joints + OpenXR's palm */

/* Stable names: "thumb", "index", "middle", "ring", "little"; NULL for a bad value. */
const char *hands_finger_name(hands_finger f);
/* Parses a finger name (as above, exact, lower case). HANDS_ERR_NOT_FOUND names the string. */
hands_status hands_finger_from_name(const char *name, hands_finger *out, hands_error *err);
/* Joints of finger f: 5 for the thumb, 4 for the others (0 for a bad value). */
int hands_finger_dof(hands_finger f);
/* Offset of finger f's first angle in hands_hand_state.q: thumb 0, index 5, middle 9, ring 13,
 * little 17. */
int hands_finger_offset(hands_finger f);

/* Joint name of joint j in [0, 26): the 25 WebXR hand joints in WebXR order, 0 "wrist",
 * 1..4 "thumb-metacarpal", "thumb-phalanx-proximal", "thumb-phalanx-distal", "thumb-tip", then for
 * index-finger, middle-finger, ring-finger, pinky-finger in turn (5..24): "-metacarpal",
 * "-phalanx-proximal", "-phalanx-intermediate", "-phalanx-distal", "-tip"; then 25 "palm"
 * (OpenXR's extra joint, the middle of the middle metacarpal). NULL out of range. */
const char *hands_joint_name(int j);

/* ---- coupling of a finger's DIP to its PIP: q4 = f(q3) ----------------------------------- */

typedef enum hands_coupling_kind {
    HANDS_COUPLING_LINEAR = 0, /* q4 = ratio * q3 (the paper: ratio 2/3) */
    HANDS_COUPLING_TABLE,      /* piecewise linear through (q3[i], q4[i]), held flat outside */
    HANDS_COUPLING_CALLBACK    /* fn(q3) supplied by the caller (not saved to JSON) */
} hands_coupling_kind;

/* User coupling: returns q4 (rad) for q3 (rad); writes dq4/dq3 to *slope when slope != NULL.
 * Must be monotone non-decreasing, finite, and safe to call from several threads. */
typedef double (*hands_coupling_fn)(double q3, double *slope, void *user);

#define HANDS_COUPLING_TABLE_MAX 32

typedef struct hands_coupling {
    hands_coupling_kind kind;
    double ratio;                          /* LINEAR: dq4/dq3, >= 0 */
    int count;                             /* TABLE: points, 2 .. HANDS_COUPLING_TABLE_MAX */
    double q3[HANDS_COUPLING_TABLE_MAX];   /* TABLE: strictly increasing, rad */
    double q4[HANDS_COUPLING_TABLE_MAX];   /* TABLE: non-decreasing, rad */
    hands_coupling_fn fn;                  /* CALLBACK */
    void *user;                            /* CALLBACK: passed to fn */
} hands_coupling;

/* The linear coupling q4 = ratio * q3. */
hands_coupling hands_coupling_linear(double ratio);
/* q4 = f(q3); *slope (if not NULL) receives dq4/dq3 (a one-sided slope at table knots). */
double hands_coupling_eval(const hands_coupling *c, double q3, double *slope);
/* Checks c is well formed and finite, monotone non-decreasing over [q3_min, q3_max]
 * (a callback is sampled densely). `what` prefixes the message (e.g. "fingers.index.coupling"). */
hands_status hands_coupling_validate(const hands_coupling *c, double q3_min, double q3_max,
                                     const char *what, hands_error *err);

/* ---- the model's description ------------------------------------------------------------- */

/* One finger or the thumb, always as a RIGHT hand in the palm frame. */
typedef struct hands_digit_spec {
    int dof;                       /* 4 (finger) or 5 (thumb) */
    hands_transform base;          /* frame 0 in the palm frame (MCP for fingers, CMC for thumb) */
    hands_dh link[HANDS_MAX_DOF];  /* link i: frame i-1 -> frame i; the tip is frame dof's origin */
    double lower[HANDS_MAX_DOF];   /* joint limits, rad; a finger's q4 limits are f(q3 limits) */
    double upper[HANDS_MAX_DOF];
    double radius[HANDS_MAX_DOF];  /* capsule radius of link i (frame i-1 -> frame i), m */
    hands_vec3 metacarpal;         /* WebXR "-metacarpal" joint (CMC), palm frame, m. For the
                                      thumb it equals base.pos. */
    double metacarpal_radius;      /* fingers: capsule CMC -> MCP (fixed in the palm), m */
    hands_coupling coupling;       /* fingers only: q4 = f(q3) */
} hands_digit_spec;

typedef struct hands_hand_spec {
    hands_side side;
    double hand_length;            /* m: the anthropometric hand length, distal wrist crease to the
                                      end of the middle finger (the default hand puts the wrist
                                      joint centre, the palm frame's origin, 0.04 of it behind
                                      the crease) */
    double hand_breadth;           /* m: across the MCP knuckles */
    double palm_thickness;         /* m: of the palm slab, centred on the XY plane */
    hands_digit_spec digit[HANDS_FINGER_COUNT];
} hands_hand_spec;

/* Sizing of the default model. */
/* Which default hand. Both have the paper's structure (4-DOF planar fingers with the DIP
 * coupled, a 5-DOF thumb); they differ in the anatomy the paper leaves out. */
typedef enum hands_hand_preset {
    HANDS_PRESET_ANATOMICAL = 0, /* the default: finger pads turned toward the thumb by their rest
                                    supination, the knuckles on half the rig's transverse arch */
    HANDS_PRESET_PAPER           /* the paper's hand: pads square to the flexion plane (every
                                    tip link's alpha 0), knuckles and metacarpals in the palm plane */
} hands_hand_preset;

/* "anatomical" / "paper" (NULL for a bad value), and back (HANDS_ERR_NOT_FOUND names it). */
const char *hands_hand_preset_name(hands_hand_preset p);
hands_status hands_hand_preset_from_name(const char *name, hands_hand_preset *out, hands_error *err);

typedef struct hands_hand_params {
    double hand_length;  /* m, 0.12 .. 0.25 (child .. large adult); default 0.19 */
    double hand_breadth; /* m, 0.05 .. 0.13 and 0.3 .. 0.65 x hand_length; default 0.085 */
    hands_side side;     /* default HANDS_RIGHT */
    hands_hand_preset preset; /* default HANDS_PRESET_ANATOMICAL */
} hands_hand_params;

hands_hand_params hands_hand_params_defaults(void);

/* Fills spec with the default anthropometric hand for params (segment lengths after Buchholz,
 * Armstrong & Goldstein 1992; see src/kin/hand_model.c for every number and its source).
 * HANDS_ERR_INVALID_ARGUMENT names a parameter out of range. */
hands_status hands_hand_spec_default(const hands_hand_params *params, hands_hand_spec *spec,
                                     hands_error *err);

/* ---- the model -------------------------------------------------------------------------- */

typedef struct hands_hand_model hands_hand_model;

/* Creates the default model for params (NULL: defaults). *out is set only on success. */
hands_status hands_hand_model_create(const hands_hand_params *params, hands_hand_model **out,
                                     hands_error *err);
/* Creates a model from a full description, validated (limits, lengths, IK structure,
 * coupling monotone); errors name the field, e.g. "fingers.index.links[2].a: ...". The spec is
 * copied. */
hands_status hands_hand_model_create_from_spec(const hands_hand_spec *spec, hands_hand_model **out,
                                               hands_error *err);
/* Frees the model; NULL is a no-op. */
void hands_hand_model_destroy(hands_hand_model *model);

/* The model's description (owned by the model, valid until destroy). */
const hands_hand_spec *hands_hand_model_spec(const hands_hand_model *model);

/* JSON (schema "hands.hand-model", version 1; documented in docs/hand-model.md).
 * parse/load: HANDS_ERR_PARSE (not JSON), HANDS_ERR_SCHEMA (missing/wrong field, message names
 * it), HANDS_ERR_VERSION (newer version), HANDS_ERR_IO; nothing is created on failure.
 * A CALLBACK coupling cannot be saved (HANDS_ERR_INVALID_ARGUMENT). to_json returns a
 * malloc'd NUL-terminated string the caller frees with free(). save writes atomically. */
hands_status hands_hand_model_parse(const char *json, size_t length, hands_hand_model **out,
                                    hands_error *err);
hands_status hands_hand_model_load(const char *path, hands_hand_model **out, hands_error *err);
hands_status hands_hand_model_to_json(const hands_hand_model *model, char **json, hands_error *err);
hands_status hands_hand_model_save(const hands_hand_model *model, const char *path,
                                   hands_error *err);

/* ---- state and forward kinematics ------------------------------------------------------- */

/* The 21 joint angles of one hand, rad: q[hands_finger_offset(f) + j] is joint j+1 of f. */
typedef struct hands_hand_state {
    double q[HANDS_HAND_DOF];
} hands_hand_state;

/* A relaxed posture inside the limits (fingers slightly flexed, the thumb a little flexed and
 * pronated from its relaxed zero, on the thumb IK's joint-space goal), couplings applied. */
void hands_hand_state_rest(const hands_hand_model *model, hands_hand_state *state);
/* Sets a finger's q[3] = f(q[2]) (no-op for the thumb). q has the finger's dof entries. */
void hands_finger_apply_coupling(const hands_hand_model *model, hands_finger f, double *q);
/* Index of the first joint of q[dof(f)] outside [lower - 1e-9, upper + 1e-9], -1 if none (and
 * for a finger q4 is checked against f(q3) to 1e-9 only when check_coupling is nonzero). */
int hands_finger_check_limits(const hands_hand_model *model, hands_finger f, const double *q,
                              int check_coupling);

/* Forward kinematics of one digit. */
typedef struct hands_digit_pose {
    int dof;
    hands_transform base;                 /* frame 0 */
    hands_transform frame[HANDS_MAX_DOF]; /* frame[i] = frame i+1 (frame[dof-1] sits at the tip) */
    hands_vec3 tip;                       /* the tip point (= frame[dof-1].pos), m */
    hands_vec3 pad_normal;                /* unit vector the tip pad faces (the side the last
                                             link flexes toward) */
} hands_digit_pose;

/* Poses of digit f for angles q[dof(f)] (used as given: apply the coupling first if wanted).
 * palm_pose: the palm frame in world coordinates, or NULL for palm coordinates. Angles are not
 * checked against limits. HANDS_ERR_INVALID_ARGUMENT for a bad finger or non-finite angle. */
hands_status hands_digit_fk(const hands_hand_model *model, hands_finger f, const double *q,
                            const hands_transform *palm_pose, hands_digit_pose *out,
                            hands_error *err);

/* Positions of the 26 joints (order of hands_joint_name) for a whole hand state, in palm
 * coordinates (palm_pose NULL) or world. Metacarpal (CMC) joints and the palm are fixed in the
 * palm; the others follow the angles. out[HANDS_JOINT_COUNT]. */
hands_status hands_hand_joint_positions(const hands_hand_model *model, const hands_hand_state *state,
                                        const hands_transform *palm_pose, hands_vec3 *out,
                                        hands_error *err);

/* A joint as WebXR's XRJointPose and OpenXR's XrHandJointLocationEXT give it, for retargeting
 * onto a rig by joint name: origin at the joint centre; -Z along the joint's bone away from the
 * wrist (the bone from this joint to the next one of the digit; a tip keeps its distal bone's,
 * the wrist and palm point to the middle finger); -Y perpendicular to the bone, out of the
 * palm side of the hand (the pad side of a finger; the side each digit bone flexes toward);
 * X = Y x Z (right-handed on both sides). radius: joint centre to the skin (m), the capsule
 * radius of the joint's bone (wrist and palm: half the palm thickness). */
typedef struct hands_joint_pose {
    hands_transform pose; /* palm frame (palm_pose NULL) or world */
    double radius;        /* m */
} hands_joint_pose;

/* Poses of the 26 joints (order of hands_joint_name) for a whole hand state, in palm
 * coordinates (palm_pose NULL) or world; positions are those of hands_hand_joint_positions.
 * out[HANDS_JOINT_COUNT]. No allocation. HANDS_ERR_INVALID_ARGUMENT for NULL arguments or a
 * non-finite angle. */
hands_status hands_hand_joint_poses(const hands_hand_model *model, const hands_hand_state *state,
                                    const hands_transform *palm_pose, hands_joint_pose *out,
                                    hands_error *err);

/* Largest distance from digit f's frame-0 origin to its tip within the joint limits (m).
 * This and hands_hand_max_spread are computed once per model, on the first call to either
 * (a few milliseconds; thread-safe), and read after that. */
double hands_digit_reach(const hands_hand_model *model, hands_finger f);
/* The paper's "spread" (section 4.4.1) of thumb and finger f (index .. little), as an aperture a
 * grasp can use: the largest distance between the pads' surfaces (tip to tip less both distal
 * radii) with the finger flat (q2 = q3 = 0, q1 free in its limits) and the thumb straight
 * (q4 = q5 = 0, q1..q3 free in their limits), its tip on the palm side (z < 0) and the two
 * pads within 0.7 rad of facing each other. Grid search (11 steps per joint), m; 0 for the
 * thumb itself, a bad value, or when no such posture exists. */
double hands_hand_max_spread(const hands_hand_model *model, hands_finger f);
/* The posture of that spread: the thumb's angles thumb[5] and finger f's finger[4] (coupled).
 * Returns the spread (m), 0 for a bad finger (the arrays then untouched). */
double hands_hand_max_spread_posture(const hands_hand_model *model, hands_finger f, double *thumb, double *finger);

/* ---- inverse kinematics ------------------------------------------------------------------ */

typedef enum hands_ik_status {
    HANDS_IK_REACHED = 0, /* the tip is on the target (to the solver's tolerance) */
    HANDS_IK_CLAMPED      /* out of reach or limits: the tip is at the nearest point found */
} hands_ik_status;

/* "reached" / "clamped" (NULL for a bad value). */
const char *hands_ik_status_name(hands_ik_status s);

typedef struct hands_ik_result {
    hands_ik_status status;
    double error;      /* m: distance tip - target */
    hands_vec3 tip;    /* the tip reached, same frame as the target */
    int iterations;    /* thumb: iterations used; fingers: Newton steps of the q3 search */
    double direction_error; /* thumb with a pad direction: angle pad normal - direction, rad;
                               else 0 */
} hands_ik_result;

/* Finger IK (index .. little) after the paper's 2.2.1: q1 from the target's direction in frame
 * 0's x0 y0 plane, q3 by binary search (a precomputed monotone table of tip distance vs q3, then
 * safeguarded Newton in the bracket, to 1e-12 rad), q2 in closed form. target: palm frame, m.
 * q[4] receives the angles (q4 = f(q3)), always inside the limits. When the target is out of
 * reach or the limits, the status is CLAMPED and the tip is the nearest reachable point.
 * HANDS_ERR_INVALID_ARGUMENT for the thumb, a bad finger or a non-finite target. */
hands_status hands_finger_ik(const hands_hand_model *model, hands_finger f, hands_vec3 target,
                             double *q, hands_ik_result *result, hands_error *err);

/* Options of the thumb IK (from hands_thumb_ik_options_defaults()). */
typedef struct hands_thumb_ik_options {
    int max_iterations;     /* cap on resolved-rate steps (default 100) */
    double tolerance;       /* m: reached when |tip - target| <= tolerance (default 1e-7) */
    double max_damping;     /* Maciejewski's lambda_max, m (default 0.02) */
    double singular_band;   /* epsilon: damping starts when sigma_min < epsilon, m (default 0.01) */
    double null_gain;       /* gain of the joint-space secondary goal (default 0.5, 0 = off) */
    double max_step;        /* rad: largest joint step per iteration (default 0.3) */
    int use_direction;      /* nonzero: as a secondary task (in the position task's null space)
                               turn the pad normal toward `direction`; the position still
                               decides "reached", result.direction_error says how close the
                               pad came */
    hands_vec3 direction;   /* palm frame (of the model's side), non-zero; normalised */
    double direction_tolerance; /* rad: stop refining the direction below this (1e-3) */
} hands_thumb_ik_options;

hands_thumb_ik_options hands_thumb_ik_options_defaults(void);

/* Thumb IK after the paper's 2.2.2: resolved-motion-rate control with a damped least-squares
 * pseudo-inverse (damping from the smallest singular value, Maciejewski & Klein 1988/1990),
 * the null-space goal q1 = q3, q5 = 7/5 q4 (above), joint limits by an active set, and a
 * few restarts from other postures when stuck. target: palm frame, m. q_start[5]: the start
 * posture (NULL: the rest posture); q[5] receives the solution (always inside the limits).
 * opts NULL: defaults. No allocation. HANDS_ERR_INVALID_ARGUMENT for non-finite input. */
hands_status hands_thumb_ik(const hands_hand_model *model, hands_vec3 target, const double *q_start,
                            const hands_thumb_ik_options *opts, double *q, hands_ik_result *result,
                            hands_error *err);

/* Either IK by finger: the finger IK, or the thumb IK with default options from the rest
 * posture. q has dof(f) entries. */
hands_status hands_digit_ik(const hands_hand_model *model, hands_finger f, hands_vec3 target,
                            double *q, hands_ik_result *result, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
