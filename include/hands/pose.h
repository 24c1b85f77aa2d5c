/* HANDS posture control (Rijpkema & Girard 1991, section 3): single-finger, group and whole-hand
 * control of a hand state, and the system postures (rest, fist, flat and the four relaxed
 * pinches) computed for the hand model in use.
 *
 * Angles. A posture is the 21 joint angles of hands_hand_state, radians: thumb q1..q5 at offset
 * 0, then index, middle, ring, little q1..q4 at offsets 5, 9, 13, 17 (hand.h gives the meaning of
 * each joint). The same order is used by the posture library (library.h), so a saved posture
 * applies to any hand size; system postures depend on the model and are recomputed for it.
 * Every function below writes postures inside the model's joint limits with each finger's
 * coupling q4 = f(q3) applied.
 *
 * Positions are in the palm frame (hand.h) of the model's side, metres.
 *
 * Groups. A group is any set of digits, thumb included, as HANDS_FINGER_BIT_* bits
 * (structure.h), written with the paper's letters T I M R L ("TIM", "IMRL").
 *
 * Nothing here allocates; a hands_system_postures is a plain value the caller owns. */
#ifndef HANDS_POSE_H
#define HANDS_POSE_H

#include <stdbool.h>

#include "hands/hand.h"
#include "hands/library.h"
#include "hands/structure.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- groups -------------------------------------------------------------------------------- */

#define HANDS_GROUP_ALL 0x1fu /* T I M R L */

/* Parses letters from "TIMRL" (either case, any order, each at most once, at least one) into
 * HANDS_FINGER_BIT_* bits. HANDS_ERR_INVALID_ARGUMENT names the bad letter. */
hands_status hands_group_parse(const char *letters, unsigned *group, hands_error *err);

/* Writes the group's letters in T I M R L order into out[6] (NUL-terminated); returns out. */
const char *hands_group_format(unsigned group, char *out);

/* ---- system postures ----------------------------------------------------------------------- */

typedef enum hands_system_posture {
    HANDS_POSTURE_REST = 0, /* hands_hand_state_rest */
    HANDS_POSTURE_FIST,     /* fingers fully flexed, the thumb closed against them (below) */
    HANDS_POSTURE_FLAT,     /* fingers straight, thumb straight in the palm plane, outward */
    HANDS_POSTURE_PINCH_TI, /* the relaxed pinches: thumb tip against a finger tip */
    HANDS_POSTURE_PINCH_TM,
    HANDS_POSTURE_PINCH_TR,
    HANDS_POSTURE_PINCH_TL,
    HANDS_SYSTEM_POSTURE_COUNT
} hands_system_posture;

/* "rest", "fist", "flat", "pinch-TI", "pinch-TM", "pinch-TR", "pinch-TL"; NULL for a bad value. */
const char *hands_system_posture_name(hands_system_posture p);
/* Parses a system posture name (exact); false when it is none. */
bool hands_system_posture_from_name(const char *name, hands_system_posture *out);
/* True for names the posture library may not take: the system names above, in any letter case,
 * and every name starting with "pinch-" (room for more pinches). */
bool hands_posture_name_reserved(const char *name);

/* The pinch of finger f (index .. little) and back; HANDS_SYSTEM_POSTURE_COUNT / HANDS_THUMB
 * for anything else. */
hands_system_posture hands_pinch_posture(hands_finger f);
hands_finger hands_pinch_finger(hands_system_posture p);

/* The palm's region, where a fist's fingertips lie (palm frame of the model's side, m): the box
 *   x in [0, x_max]   from the wrist to the most distal MCP knuckle,
 *   y in [y_min, y_max]  across the MCP knuckles, widened by the proximal links' capsule radii,
 *   z in [z_min, 0]   below the palm plane (the palm faces -Z), down to 0.25 x hand length
 *                     (4.75 cm for the default 0.19 m hand: the depth a fist's fingers curl to).
 * For a left hand y is mirrored (y_min, y_max swap signs). */
typedef struct hands_palm_region {
    double x_max, y_min, y_max, z_min;
} hands_palm_region;

hands_palm_region hands_palm_region_of(const hands_hand_model *model);
/* True when point p (palm frame, m) lies in the region (boundary included). */
bool hands_palm_region_contains(const hands_palm_region *r, hands_vec3 p);

/* Options of the relaxed pinch (from hands_pinch_options_defaults()). */
typedef struct hands_pinch_options {
    double pad_weight;   /* m: weight of the pads' facing against the tips' meeting in the joint
                            search (default 0.002: 1 mm of tip error counts as much as the pads
                            0.5 rad from facing) */
    double naturalness;  /* pull toward a natural pulp pinch (default 1.5e-6; 0: none, the pads
                            as close to facing as the search from its start finds) */
    int max_iterations;  /* cap on the joint search's steps (default 60) */
    double gap_min;      /* m: accepted tip gaps are [gap_min, gap_max], the search aims at */
    double gap_max;      /*    their middle (defaults 1e-5, 1e-4: touching within 0.1 mm, and
                            never so close that rounding the angles could make them overlap) */
    int max_steps;       /* cap on the gap search's steps (default 40) */
} hands_pinch_options;

hands_pinch_options hands_pinch_options_defaults(void);

/* What a relaxed pinch came to. */
typedef struct hands_pinch_info {
    double tip_gap;         /* m: surface gap between the thumb's and the finger's distal link
                               capsules, in [gap_min, gap_max] */
    double min_gap;         /* m: least gap between a link of the thumb or the pinch finger and a
                               link of another digit (the touching distal pair left out; >= 0:
                               no digits interpenetrate) */
    double flexion;         /* the pinch finger's flexion: the mean of q2 and q3 as fractions of
                               their upper limits (0 straight, 1 the fist) */
    double direction_error; /* rad: angle between the thumb's pad normal and the reverse of the
                               finger's pad normal */
    int steps;              /* thumb IK calls of the gap search */
} hands_pinch_info;

/* The relaxed pinch of the thumb and finger f (index .. little), after the paper's 3.3 and
 * 4.4.4 (algorithm in src/pose/pinch.c): the thumb and finger f are solved together (thumb
 * q1..q5, finger q1..q3, q4 coupled) so that the thumb's pad lies on the finger's pad and the
 * pads face as nearly as the joint limits allow, starting from and pulled toward a natural pulp
 * pinch; a secant search then moves the thumb along the finger's pad normal until the distal
 * capsules' gap is in [gap_min, gap_max]. No link of the thumb or of f may overlap a link of
 * another digit (in the state given: its other fingers stay as they are). On success the
 * thumb's and f's angles are written to state, the other digits kept; on failure state is
 * untouched. opts NULL: defaults; info may be NULL.
 * HANDS_ERR_UNREACHABLE when no start gives such a pinch; HANDS_ERR_INVALID_ARGUMENT for a bad
 * finger or options. No allocation. */
hands_status hands_pinch_compute(const hands_hand_model *model, hands_finger f,
                                 const hands_pinch_options *opts, hands_hand_state *state,
                                 hands_pinch_info *info, hands_error *err);

/* All system postures of one model, and the pinches' reports. */
typedef struct hands_system_postures {
    hands_hand_state posture[HANDS_SYSTEM_POSTURE_COUNT]; /* by hands_system_posture */
    hands_pinch_info pinch[4];                            /* [f - HANDS_INDEX] */
    double fist_thumb_gap; /* m: the fist thumb's phalanges' least capsule gap to the fingers */
} hands_system_postures;

/* Computes every system posture for model (well under a millisecond; bench/bench_postures.c).
 * rest:  hands_hand_state_rest.
 * flat:  fingers all zero (clamped to the limits); the thumb straight (q4 = q5 = 0), q1 = 0,
 *        q2 at its lower limit (stretched out radially), q3 = -0.6 clamped (the metacarpal in
 *        the palm plane): the hand flat with the thumb pointing outward.
 * fist:  fingers q1 = 0, q2 and q3 at their upper limits (q4 coupled), so that every fingertip
 *        lies in hands_palm_region_of. The thumb swings in joint space from its flat posture
 *        toward its closed one (q2..q5 at their upper limits, q1 as at rest) and stops where its
 *        phalanges first touch a finger: capsule gap in [1e-5, 1e-4] m (fist_thumb_gap; the
 *        metacarpal is the palm's thenar side, which a broad fist's fingertips press into, so
 *        it is not tested). On the default hand the thumb comes to lie against the side of the
 *        index finger, outside the region.
 * pinch-T*: hands_pinch_compute with the default options, from rest.
 * HANDS_ERR_UNREACHABLE (naming the pinch) if a pinch cannot be formed for this model. */
hands_status hands_system_postures_compute(const hands_hand_model *model, hands_system_postures *out,
                                           hands_error *err);

/* The paper's maximum spreads (4.4.1), from hands_hand_max_spread: spread[f] for f = index ..
 * little is the widest thumb-finger aperture a grasp can use (between the pads' surfaces, the
 * finger flat, the thumb straight on the palm side with the pads facing), spread[HANDS_THUMB]
 * = 0; returns the hand's maximum spread, the largest of them (m). */
double hands_hand_spreads(const hands_hand_model *model, double spread[HANDS_FINGER_COUNT]);

/* ---- single-finger control ------------------------------------------------------------------ */

/* Sets digit f's angles q[dof(f)] in state, each clamped into its limits; for a finger q4 is
 * replaced by the coupling f(q3). *clamped (may be NULL) receives how many angles were clamped.
 * HANDS_ERR_INVALID_ARGUMENT for a bad finger or a non-finite angle (state untouched). */
hands_status hands_pose_set_digit(const hands_hand_model *model, hands_finger f, const double *q,
                                  hands_hand_state *state, int *clamped, hands_error *err);

/* Places digit f's tip on target (palm frame, m) by inverse kinematics: the finger IK, or the
 * thumb IK started from the thumb's current angles. The angles found (inside the limits, the
 * nearest reachable point when out of reach: result->status CLAMPED) are written to state.
 * result may be NULL. */
hands_status hands_pose_place_digit(const hands_hand_model *model, hands_finger f, hands_vec3 target,
                                    hands_hand_state *state, hands_ik_result *result, hands_error *err);

/* ---- group control -------------------------------------------------------------------------- */

/* Closes (amount > 0) or opens (amount < 0) the group's digits, as one would a single finger:
 * each digit of the group takes the joint-space interpolation
 *     q = rest + amount (fist - rest)     for amount in [0, 1]  (0 = rest, 1 = fist),
 *     q = rest - amount (flat - rest)     for amount in [-1, 0) (-1 = flat),
 * of sys's postures, couplings re-applied. The other digits are kept. amount outside [-1, 1] or
 * not finite, or an empty group: HANDS_ERR_INVALID_ARGUMENT. */
hands_status hands_pose_close(const hands_hand_model *model, const hands_system_postures *sys,
                              unsigned group, double amount, hands_hand_state *state, hands_error *err);

/* Spreads the group outward (amount > 0) or inward (amount < 0), amount in [-1, 1], by setting
 * the first joint of each of its fingers (MCP abduction q1, + toward the thumb) and nothing else.
 * The rule, with a = amount and lower1/upper1 each finger's q1 limits:
 *  - the group's two outermost fingers, by knuckle position y across the hand (the radial one
 *    nearest the thumb, the ulnar one farthest), get a of their abduction range on the side the
 *    motion goes:  outward (a > 0)  radial q1 = a upper1,    ulnar q1 = a lower1,
 *                  inward  (a < 0)  radial q1 = |a| lower1,  ulnar q1 = |a| upper1
 *    (lower1 < 0 < upper1: outward the radial finger turns toward the thumb and the ulnar one
 *    away from it, inward both turn toward each other);
 *    so a = 0 puts every finger at q1 = 0, its rest abduction;
 *  - a finger between them takes the linear interpolation of those two angles by its knuckle's
 *    y, so the group fans evenly;
 *  - a group with one finger spreads as that finger would with the whole hand (I M R L);
 *  - the thumb, when in the group, spreads at its CMC joint through its in-palm-plane angle q2
 *    only: q2 = rest2 + a (lower2 - rest2) outward (toward stretched out radially),
 *    q2 = rest2 + |a| (upper2 - rest2) inward (across the palm).
 * Results are clamped to the limits. HANDS_ERR_INVALID_ARGUMENT as for hands_pose_close. */
hands_status hands_pose_spread(const hands_hand_model *model, unsigned group, double amount,
                               hands_hand_state *state, hands_error *err);

/* ---- whole-hand control --------------------------------------------------------------------- */

/* Pastes a posture's angles[21] onto the group's digits of state (HANDS_GROUP_ALL: the whole
 * hand): each digit as hands_pose_set_digit (clamped, coupled); the other digits are kept. */
hands_status hands_pose_paste(const hands_hand_model *model, const double *angles, unsigned group,
                              hands_hand_state *state, hands_error *err);

typedef enum hands_posture_kind { HANDS_POSTURE_KIND_SYSTEM = 0, HANDS_POSTURE_KIND_USER } hands_posture_kind;

/* "system" / "user" (NULL for a bad value). */
const char *hands_posture_kind_name(hands_posture_kind k);

/* Looks a posture up by name: a system posture of sys first, then the library (lib may be NULL).
 * angles[21] receives it; kind (may be NULL) says where it came from. HANDS_ERR_NOT_FOUND with
 * the message "no posture named 'NAME'". */
hands_status hands_posture_resolve(const hands_system_postures *sys, const hands_posture_library *lib,
                                   const char *name, double *angles, hands_posture_kind *kind,
                                   hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
