/* HANDS rig import: hand poses read from a rig whose nodes carry the WebXR / OpenXR hand joint
 * names, fitted to the joint angles of a hand model; and a hand model built from a rig's own
 * bone lengths.
 *
 * Sources. A glTF 2.0 file, binary (.glb) or JSON (.gltf), whose nodes are named after the 25
 * WebXR hand joints (hands_joint_name in hand.h; OpenXR's extra "palm" joint is optional), such
 * as the WebXR generic hand rig in data/generic-hand/; the joints are taken in the node pose
 * (each node's translation / rotation / scale or matrix composed down the node hierarchy, which
 * for a skinned rig exported in its rest pose is the bind pose). Or a JSON list of joints in the
 * form `hands posture show NAME --json` writes under "joints":
 *     [{"name": "wrist", "position": [x, y, z], "orientation": [w, x, y, z], "radius": r}, ...]
 * (the bare array, or an object holding it under "joints"); only "name" and "position" are read.
 * Positions are metres in the source's frame, whatever it is: the palm frame is recovered from
 * the joints themselves (hands_rig_palm_frame).
 *
 * Frames. hands_rig_palm_frame expresses the joints in the palm frame of a hand side, the same
 * frame hands_hand_joint_positions uses for a model of that side (hand.h): origin at the wrist,
 * +X toward middle-finger-phalanx-proximal (the middle MCP), Z out of the back of the hand; for a
 * right hand +Y points to the thumb side (the index-minus-pinky knuckle vector made
 * perpendicular to X) and Z = X x Y; a left hand's frame is the mirror image, so its joints come
 * out as the mirror (x, -y, z) of the same pose of a right hand, the thumb at y < 0.
 *
 * The fit and the model builder allocate nothing except hands_hand_spec_from_rig (which builds a
 * model once to validate the spec). Reading allocates; the joints are plain values the caller
 * owns. */
#ifndef HANDS_RIG_H
#define HANDS_RIG_H

#include "hands/hand.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HANDS_RIG_SIDE_UNKNOWN (-1)

/* The 26 WebXR / OpenXR joints of one hand pose, indexed as hands_joint_name (0 wrist ... 24
 * pinky-finger-tip, 25 palm). */
typedef struct hands_rig_joints {
    hands_vec3 position[HANDS_JOINT_COUNT];   /* m; the source's frame, or a palm frame (above) */
    unsigned char present[HANDS_JOINT_COUNT]; /* 1 for the joints the source gave, else 0 (and
                                                 position zero) */
    int side_hint; /* HANDS_RIGHT or HANDS_LEFT when the source names its side (a node, mesh,
                      skin or scene name such as "r_handMeshNode", "LeftHand", "hand.L"), else
                      HANDS_RIG_SIDE_UNKNOWN. Geometry is not consulted. */
} hands_rig_joints;

/* Reads the joints of a rig file (glTF binary or JSON, or a joint list; told apart by content,
 * not by the file name). Of a .glb only the header and the JSON chunk are read; external buffers
 * of a .gltf are never opened. Every one of the 25 WebXR joints is required ("palm" optional).
 * Errors name the file and what is wrong, with nothing written to *out:
 *   HANDS_ERR_IO       missing or unreadable file, HANDS_ERR_LIMIT over 64 MB of JSON;
 *   HANDS_ERR_PARSE    neither glTF nor JSON, a truncated .glb, bad JSON (line and column; a
 *                      NaN or Infinity token is named as such, with the joint it is in);
 *   HANDS_ERR_VERSION  glTF other than 2.x;
 *   HANDS_ERR_SCHEMA   the joints missing (named), an unknown or repeated joint name in a joint
 *                      list, a repeated joint node name, a non-finite or malformed number, a
 *                      node hierarchy that is not a forest. */
hands_status hands_rig_load(const char *path, hands_rig_joints *out, hands_error *err);

/* The same from memory: data[size] holds a whole .glb, or JSON text (no NUL needed). `name`
 * names the source in messages (NULL: "rig"). */
hands_status hands_rig_parse(const void *data, size_t size, const char *name, hands_rig_joints *out,
                             hands_error *err);

/* Expresses the joints `in` (any frame; at least wrist, index-, middle- and
 * pinky-finger-phalanx-proximal present) in the palm frame of a `side` hand (above). out may be
 * in itself; joints not present stay absent. palm_pose (may be NULL) receives the palm frame in
 * in's frame: p_in = palm_pose.rot * p_palm + palm_pose.pos (a proper rotation on both sides).
 * HANDS_ERR_INVALID_ARGUMENT, naming the joints, when one of those four is missing, a present
 * joint is not finite, or the palm is degenerate: the wrist within 0.1 mm of the middle
 * knuckle, the index and pinky knuckles within 0.1 mm of each other, or the knuckle line within
 * 3 degrees of the wrist-to-middle-knuckle line (no palm plane). */
hands_status hands_rig_palm_frame(const hands_rig_joints *in, hands_side side, hands_rig_joints *out,
                                  hands_transform *palm_pose, hands_error *err);

/* ---- fitting joint angles to a pose ------------------------------------------------------- */

/* Options of the fit (from hands_posture_fit_options_defaults()). */
typedef struct hands_posture_fit_options {
    int max_iterations;        /* Levenberg-Marquardt iterations per start and digit (default 100) */
    double tolerance;          /* rad: a start stops when no angle moves more than this (1e-12) */
    int free_dip;              /* nonzero: each finger's q4 (DIP) is fitted as a free joint in
                                  [f(lower3), f(upper3)] instead of following the coupling
                                  q4 = f(q3); the posture found then need not satisfy the
                                  coupling, and pasting it re-applies the coupling (default 0) */
    double max_residual_ratio; /* refuse the pose when a joint stays farther than this x the
                                  model's hand length from the model (default 0.25) */
} hands_posture_fit_options;

hands_posture_fit_options hands_posture_fit_options_defaults(void);

/* What a fit came to. Residuals are distances between the model's joints
 * (hands_hand_joint_positions at the fitted state) and the pose's, m. */
typedef struct hands_posture_fit_result {
    double residual[HANDS_JOINT_COUNT]; /* by joint index; -1 for a joint the pose lacks */
    double max_residual;                /* over the joints present, fixed ones included (the
                                           wrist is 0 by construction; metacarpals, knuckles and
                                           the thumb's CMC depend on the hand's size only) */
    double rms_residual;                /* root mean square over the same joints */
    int worst_joint;                    /* joint index of max_residual */
    double digit_max_residual[HANDS_FINGER_COUNT]; /* over each digit's joints, its metacarpal
                                                      (fingers: and knuckle) included */
    double hand_length, hand_breadth;   /* m: of the model fitted on */
    int evaluations;                    /* forward kinematics evaluations made */
} hands_posture_fit_result;

/* Fits the 21 joint angles of model to the pose `joints` (the palm frame of the model's side,
 * as hands_rig_palm_frame gives it; the 25 WebXR joints present, "palm" optional), digit by
 * digit: minimises the sum of squared distances between the model's moving joints and the
 * pose's (fingers: intermediate, distal, tip; thumb: proximal, distal, tip; the metacarpals and
 * finger knuckles are fixed in the palm) by bounded Levenberg-Marquardt (an active set for the
 * joint limits, analytic Jacobians) from several starts (fingers 4: straight, rest, mid-range
 * and one aimed at the tip; thumb 11: rest, straight, mid-range and the 8 corners of the CMC's
 * inner half-range). A finger's q4 follows the model's coupling unless opts->free_dip.
 * The result (res, may be NULL) is filled even on failure; state (the angles, inside the
 * limits) only on success. opts NULL: defaults. No allocation.
 * HANDS_ERR_INVALID_ARGUMENT for NULL or bad arguments, a required joint missing (named) or not
 * finite; HANDS_ERR_UNREACHABLE, naming the worst joint, when the max residual is above
 * opts->max_residual_ratio x the hand length: not a pose this hand can take (wrong units or side,
 * or not a hand). */
hands_status hands_posture_fit(const hands_hand_model *model, const hands_rig_joints *joints,
                               const hands_posture_fit_options *opts, hands_hand_state *state,
                               hands_posture_fit_result *res, hands_error *err);

/* Fits the size of the default model (hands_hand_spec_default) as well: hand_length and
 * hand_breadth inside their allowed ranges (0.12 .. 0.25 m, 0.05 .. 0.13 m, breadth 0.3 .. 0.65 x
 * length), minimising the squared distances of all the joints present after the angle fit
 * (fixed ones included). Nelder-Mead on (length, breadth) started from the rig's middle-finger
 * chain length and knuckle span scaled as the default model's (the estimate
 * hands_hand_spec_from_rig uses), each step an angle fit warm started from the best size's
 * angles so far; then a full fit at the size found, from those angles and the starts of
 * hands_posture_fit but the rest posture. joints: the palm frame of `side`. size (may be NULL) receives the size and side found; the rest as
 * hands_posture_fit. No allocation. */
hands_status hands_posture_fit_size(hands_side side, const hands_rig_joints *joints,
                                    const hands_posture_fit_options *opts, hands_hand_params *size,
                                    hands_hand_state *state, hands_posture_fit_result *res,
                                    hands_error *err);

/* ---- a hand model from a rig -------------------------------------------------------------- */

/* Fills spec with a hand whose knuckles and segment lengths are the rig's, with the joint axes
 * and limits of the default model. joints: the rig's pose (its bind pose) in the palm frame of
 * `side` (all 25 WebXR joints present); spec describes a right hand as always, with
 * spec->side = side. Built as:
 *  - the default spec (hands_hand_spec_default) sized with hand_length = the rig's middle
 *    finger chain (wrist -> knuckle -> ... -> tip, polyline length) divided by the same chain's
 *    length on the default model as a fraction of its hand length (0.962 for the default: the
 *    tip joint is the pad centre, short of the finger's end), hand_breadth = the rig's
 *    index-to-pinky knuckle span (across the hand, y) divided by the default's as a fraction of
 *    its breadth;
 *  - each finger: frame 0 at the rig's -phalanx-proximal joint, metacarpal the rig's
 *    -metacarpal, link a's 2..4 the rig's bone lengths proximal -> intermediate -> distal -> tip;
 *    frame 0 turned so that its flexion plane (q1 = 0) is the plane through the knuckle that
 *    best fits the rig's finger joints (least squares, a vertical plane for a straight finger),
 *    z0 the palm normal as seen in that plane and x0 the finger's direction in the palm plane
 *    (the bind pose is then reached with q1 near 0, the rig's flexions as q2 .. q4);
 *  - the thumb: frame 0 at the rig's thumb-metacarpal (the CMC), the base orientation and DH
 *    angles of the default thumb, its three segments scaled to the rig's CMC -> MCP, MCP -> IP
 *    and IP -> tip distances (thumb-metacarpal -> -phalanx-proximal -> -phalanx-distal -> -tip);
 *  - capsule radii, palm thickness and couplings of the default hand of that breadth, except
 *    that the thumb's metacarpal capsule is thinned where a finger's metacarpal passes closer
 *    to the thumb's CMC than the two radii (its end there never moves, so an overlap would be
 *    in every posture): to leave 0.01 x the breadth between them (the right generic hand's
 *    index metacarpal: 11.9 -> 9.8 mm; the left one needs none).
 * HANDS_ERR_INVALID_ARGUMENT naming what is wrong: a joint missing or not finite, a bone of
 * zero length, a hand length or breadth outside the default model's ranges (the message gives
 * the rig's value: a rig in centimetres says so), a finger metacarpal so close to the thumb's
 * CMC that no thumb metacarpal capsule fits, or a spec the model validation refuses. */
hands_status hands_hand_spec_from_rig(const hands_rig_joints *joints, hands_side side,
                                      hands_hand_spec *spec, hands_error *err);

/* The hand model of the WebXR generic hand that the library carries (data/generic-hand, MIT;
 * the rig the glTF exporter skins): hands_hand_spec_from_rig of its joints in its palm frame,
 * for side. Its skinned joints follow this model to within 2 mm (export.h). *out is the
 * caller's (hands_hand_model_destroy). Errors as hands_hand_spec_from_rig. */
hands_status hands_hand_model_create_webxr(hands_side side, hands_hand_model **out, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif /* HANDS_RIG_H */
