/* HANDS target approach (paper 4.4-4.4.4): the grasp candidates of an object's parts, thumb and
 * fingers on opposite contact surfaces, the six feasibility tests that rule candidates out (each
 * naming itself and keeping the numbers it compared), the ranking, the hand structure, the
 * grasp mode and the preshape.
 *
 * Candidate families, by the part's primitive (world frame, metres; "palm" is the side of the
 * object the palm is on, the pinch line runs from the thumb's contact to the fingers'):
 *   block     FACES  3 pairs of opposite faces x 2 thumb sides x 4 palm sides = 24 (fig. 12)
 *   cylinder  SIDE   the pinch line across the axis, palm beside it: 8 palm directions around
 *                    the axis x 3 heights (-h/4, 0, +h/4 from the centre of mass's height,
 *                    clamped to +-h/4) x 2 thumb sides = 48; when the axis is the longest
 *                    (h > 2r) the goal's along_axis places them: the middle, 3 heights at 0 and
 *                    +-h/8 from the centre; an end, 2 heights at +-3h/8 (32)
 *             TOP    the pinch line across the axis at h/4 toward the palm's end, the palm over
 *                    that end: 8 pinch directions x 2 ends = 16
 *             END    thumb on one disc, fingers on the other: 2 thumb ends x 4 palm sides = 8
 *   cone      SIDE and TOP as the cylinder's, the contacts on the slanted side (64; no END: the
 *             apex is no surface)
 *   sphere    AXIS   26 pinch-axis directions (a cube's faces, edges and corners) x 4 palm
 *                    rolls = 104
 *   torus     HOOK   the fingers through the ring, the thumb on the tube's outside, the palm
 *                    beside the ring's plane: 5 places along the ring (8 for a whole ring)
 *                    x 2 palm sides
 *             RING   the pinch across the tube's thickness, palm outside the ring or along
 *                    it: 5 (8) places x 2 thumb sides x 3 palm sides
 * A part's candidates are named by the part (hands_plan_part.name).
 *
 * The tests, in the paper's order (4.4.1), each applied only to candidates still feasible:
 *   1 reach   the shoulder's distance to both contacts <= the arm's reach to the fingertips
 *             (arm length to the wrist plus the hand length);
 *   2 spread  the distance between the contacts <= the hand's maximum spread
 *             (hands_hand_spreads);
 *   3 free    neither contact blocked by the support or an obstacle (a block's faces: the
 *             surface's blocked flag, hands_environment_gather; other contacts: the point
 *             within the contact tolerance of a body);
 *   4 goal    both contacts allowed by the goal's surface tags (judged from their world
 *             normals) and the palm not over a surface the goal keeps free; on the main part
 *             only (the object's body: a handle is for holding);
 *   5 wrist   the shoulder-wrist distance <= the arm length and the arm IK reaching the palm
 *             pose inside its limits (hands_plan_make);
 *   6 clear   the preshaped hand and the arm clear of the support, the obstacles and every
 *             part of the object (hands_plan_make). */
#ifndef HANDS_PLAN_H
#define HANDS_PLAN_H

#include "hands/arm.h"
#include "hands/classify.h"
#include "hands/environment.h"
#include "hands/goal.h"
#include "hands/hand.h"
#include "hands/pose.h"
#include "hands/structure.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hands_plan_test {
    HANDS_TEST_NONE = 0, /* not rejected */
    HANDS_TEST_REACH,    /* 1: contact surfaces reachable */
    HANDS_TEST_SPREAD,   /* 2: hand spread */
    HANDS_TEST_FREE,     /* 3: surfaces free */
    HANDS_TEST_GOAL,     /* 4: goal */
    HANDS_TEST_WRIST,    /* 5: wrist reachable (hands_plan_make) */
    HANDS_TEST_CLEAR,    /* 6: hand clear of the support and the obstacles (hands_plan_make) */
    HANDS_TEST_COUNT
} hands_plan_test;

/* "none", "reach", "spread", "free", "goal", "wrist", "clear" (NULL for a bad value). */
const char *hands_plan_test_name(hands_plan_test t);

typedef enum hands_candidate_status {
    HANDS_CANDIDATE_FEASIBLE = 0, /* passed every test run on it */
    HANDS_CANDIDATE_REJECTED,     /* rejected_by names the test */
    HANDS_CANDIDATE_UNTESTED      /* passed tests 1-4, ranked after the chosen one, and tests 5-6
                                     were not run (hands_plan_options.evaluate_all false) */
} hands_candidate_status;

/* "feasible", "rejected", "untested" (NULL for a bad value). */
const char *hands_candidate_status_name(hands_candidate_status s);

typedef enum hands_candidate_family {
    HANDS_FAMILY_FACES = 0, /* a block's pair of opposite faces */
    HANDS_FAMILY_SIDE,      /* cylinder, cone: across the axis, the palm beside it */
    HANDS_FAMILY_TOP,       /* cylinder, cone: across the axis, the palm over an end */
    HANDS_FAMILY_END,       /* cylinder: thumb on one disc, fingers on the other */
    HANDS_FAMILY_AXIS,      /* sphere: a pinch axis through the centre */
    HANDS_FAMILY_HOOK,      /* torus: the fingers through the ring, the thumb outside */
    HANDS_FAMILY_RING,      /* torus: across the tube's thickness */
    HANDS_FAMILY_COUNT
} hands_candidate_family;

/* "faces", "side", "top", "end", "axis", "hook", "ring" (NULL for a bad value). */
const char *hands_candidate_family_name(hands_candidate_family f);

#define HANDS_CANDIDATE_NUMBERS 3

typedef struct hands_candidate {
    int index;            /* 0 .. count-1, in generation order */
    int part;             /* index into the plan's parts */
    hands_candidate_family family;
    int thumb_surface;    /* the part's environment surface the thumb's contact lies on */
    int finger_surface;   /* ... the fingers' */
    hands_vec3 thumb_point;   /* world: the thumb's contact on the primitive's surface */
    hands_vec3 finger_point;  /* world: the pinch finger's */
    hands_vec3 thumb_normal;  /* world, unit: the surface's outward normal there */
    hands_vec3 finger_normal;
    hands_vec3 center;    /* world: where the pinch line's midpoint goes (a block: the centre of
                             mass; otherwise the contacts' midpoint) */
    hands_vec3 pinch;     /* unit, world: the pinch line's direction, thumb toward fingers */
    hands_vec3 palm;      /* unit, world: the side the palm is on, across the pinch line (the
                             direction from the object toward the palm) */
    int palm_side;        /* which of the family's palm sides (FACES: 0 .. 3 for +t, +b, -t,
                             -b of the thumb face's tangent t and b = normal x t) */
    double gap;           /* m: the contacts' distance along the pinch line */
    double free_length;   /* m: the finger-side surface's length across the fingers (4.4.3) */
    hands_candidate_status status;
    hands_plan_test rejected_by;                /* HANDS_TEST_NONE unless rejected */
    double numbers[HANDS_CANDIDATE_NUMBERS];    /* what the rejecting test compared, or the
                                                   last test's when feasible:
                                                   reach  {thumb distance, finger distance, reach}
                                                   spread {contact distance, max spread, 0}
                                                   free   {thumb blocked (a face: its blocked
                                                           fraction), finger's, 0}
                                                   goal   {thumb allowed, finger allowed, palm
                                                           side allowed}
                                                   wrist  {shoulder-wrist distance, arm length,
                                                           the least limit excess (rad) of the
                                                           closed-form arm solutions of the
                                                           poses tried (or of the wrist's bend,
                                                           where that bound refused the pose),
                                                           0: within; null when no pose was
                                                           within the length}
                                                   clear  {least distance to the support, to
                                                           an obstacle, to the object} */
    /* filled by hands_plan_make for the candidates that pass tests 1-4 */
    hands_structure structure;  /* the hand structure (4.4.3); a chosen power wrap's is
                                   five-TIMRL unless forced (every digit wraps) */
    double cost;                /* weighted wrist translation + rotation from the start (4.4.2):
                                   the nominal pose's until tests 5-6 ran, then the pose's that
                                   passed; +infinity when rejected */
    int rank;                   /* 0 = the cheapest feasible, 1 the next ...; -1 when rejected
                                   or untested */
    hands_transform wrist;      /* the palm frame in the world at the preshape (wrist = pos) */
    double roll;                /* rad: the turn about the pinch line (right-handed) that took
                                   `palm` to the palm side of the pose that passed (0 until
                                   tests 5-6 ran) */
    bool tripod;                /* the small tripod's preshape (hands_plan_preshape_tripod): a
                                   round object narrower than two breadths, which a pinch
                                   would hold by two point contacts */
    double thumb_turn;          /* rad: a power wrap's thumb on a cylinder's or cone's side, its
                                   place turned about the axis from the side facing the wrist
                                   toward the palm (< 0: away), as the wrap put it; 0 on a
                                   sphere; NAN when the thumb closed from rest instead, and
                                   for every grasp that is no wrap or did not pass */
} hands_candidate;

#define HANDS_CANDIDATE_MAX 192

#define HANDS_PART_NAME_MAX 16

/* One part of the object to grasp: its primitive and its gathered environment. */
typedef struct hands_plan_part {
    char name[HANDS_PART_NAME_MAX]; /* "whole" (a one-part object), "body" (the main part of
                                       several), "handle" (a torus part), "part N" */
    hands_primitive primitive;      /* world */
    double arc;                     /* a torus: the ring's angular extent about local +x
                                       (classify.h); 0 or 2 pi: the whole ring */
    hands_vec3 center;              /* world: the pinch lines of a block go through it (the
                                       object's centre of mass for the main part); the
                                       cylinder's and cone's heights are measured from its
                                       projection on the axis */
    bool main;                      /* the goal's surface tags apply (the object's body) */
    hands_environment env;          /* hands_environment_gather of the primitive, goal applied */
} hands_plan_part;

/* Fills a part: gathers the primitive's environment (hands_environment_gather with the support,
 * obstacles[n] and shoulder) and applies the goal (NULL: none). Errors as those. */
hands_status hands_plan_part_make(const char *name, const hands_primitive *primitive, double arc, hands_vec3 center,
                                  bool main, const hands_scene_support *support, const hands_environment_body *obstacles,
                                  int n, hands_vec3 shoulder, const hands_goal *goal, hands_plan_part *out,
                                  hands_error *err);

/* The parts to plan on from an object's classification (classify.h): its parts when it has
 * several and nothing was forced ("body" the largest, the main one, its centre the object's
 * centre of mass; a torus part "handle", others "part N", centred on their primitives), else the
 * whole as "whole". Each gathered as hands_plan_part_make does. out[capacity]; *count receives
 * how many. Errors as hands_plan_part_make's; HANDS_ERR_INVALID_ARGUMENT for NULL arguments. */
hands_status hands_plan_parts_from_classification(const hands_classification *cls, const hands_scene_support *support,
                                                  const hands_environment_body *obstacles, int n, hands_vec3 shoulder,
                                                  const hands_goal *goal, hands_plan_part *out, int capacity,
                                                  int *count, hands_error *err);

typedef struct hands_candidate_options {
    double reach;      /* m: the arm's reach to the fingertips, > 0 (no default: from the arm) */
    double max_spread; /* m: the hand's maximum spread, > 0 (hands_hand_spreads) */
    const hands_goal *goal;                  /* NULL: the environment's touch_allowed flags only */
    const hands_scene_support *support;      /* NULL: none */
    const hands_environment_body *obstacles; /* [obstacle_count] */
    int obstacle_count;
    double contact_tolerance; /* m: a contact this close to a body is blocked; <= 0: 0.005 */
} hands_candidate_options;

/* The candidates of part (index part_index in the plan), tested in order 1-4, appended to
 * out[*count .. capacity - 1]; *count grows by how many (24 for a block, 72 for a cylinder (56
 * when the goal wants an end of a long one), 64 for a cone (48), 104 for a sphere, 40 for a torus arc, 64 for a whole ring) or stops at capacity.
 * No allocation. HANDS_ERR_INVALID_ARGUMENT for NULL arguments, an invalid primitive, or a reach
 * or spread that is not a positive number; HANDS_ERR_LIMIT when capacity ran out (the candidates
 * that fit are kept). */
hands_status hands_plan_candidates(const hands_plan_part *part, int part_index, const hands_candidate_options *opts,
                                   hands_candidate *out, int capacity, int *count, hands_error *err);

/* ---- the plan ---------------------------------------------------------------------------------- */

/* What a plan is made from. */
typedef struct hands_plan_input {
    const hands_hand_model *hand;
    const hands_arm_model *arm;             /* carries the hand: its palm frame is the hand's */
    const hands_plan_part *parts;           /* [part_count] >= 1: the object's parts, the main
                                               one first (hands_plan_part_make) */
    int part_count;
    const hands_scene_support *support;     /* NULL: none */
    const hands_environment_body *obstacles; /* [obstacle_count] */
    int obstacle_count;
    const double *arm_start;                /* 7 angles: where the arm starts (NULL: its rest) */
    const hands_system_postures *postures;  /* the hand's (hands_system_postures_compute), to
                                               reuse across plans; NULL: computed here */
    const hands_goal *goal;                 /* NULL: none (the parts' touch_allowed flags) */
} hands_plan_input;

typedef struct hands_plan_options {
    double reach;              /* m: test 1's limit; <= 0: hands_arm_fingertip_reach */
    double clearance;          /* m: the preshape opens this much wider than the surfaces are
                                  apart (default 0.015), then 2 and 3 times it when the hand
                                  would touch the object */
    double weight_translation; /* per m of wrist travel (default 1) */
    double weight_rotation;    /* m per rad of wrist rotation (default 0.1: 0.1 rad counts as
                                  1 cm) */
    hands_grasp_mode mode;     /* AUTO (default): power when the object is too heavy to pinch
                                  (below), else `preferred` */
    hands_grasp_mode preferred; /* the goal's first mode (hands_goal.modes[0]); default palmar */
    double mass;               /* kg: the object's, for the power rule; <= 0 (default): unknown,
                                  never power by weight */
    double friction;           /* Coulomb coefficient between skin and object (default 0.5) */
    hands_structure structure; /* AUTO (default) or forced */
    int pick;                  /* -1 (default): the cheapest; else that candidate's index, which
                                  must be feasible */
    bool evaluate_all;         /* false (default): tests 5-6 run on the candidates in the order of
                                  their nominal costs until one passes (the others stay
                                  UNTESTED); true: on every candidate, for a full account */
    bool oppose_pinch_finger;  /* false (default): with more than one grasp finger the hand moves
                                  across the fingers until their middle lies on the line through
                                  the centre of mass, and the thumb is aimed back onto that line
                                  (thumb IK, its pad turned as before; left where the hand took it
                                  when the IK misses by more than 1 mm): the thumb opposes their
                                  middle (the fingers as one "virtual finger", Iberall 1987) and
                                  their pressure balances about it; true: the paper's placement,
                                  the line from the thumb to the pinch finger through the centre
                                  of mass. One grasp finger: the same either way */
} hands_plan_options;

hands_plan_options hands_plan_options_defaults(void);

typedef struct hands_plan {
    int count;
    hands_candidate candidates[HANDS_CANDIDATE_MAX];
    int chosen;                  /* index into candidates */
    hands_grasp_mode mode;
    double grip_force;           /* N: what the chosen structure must press to hold the object
                                    (safety 2, two opposing contacts), 0 when the mass is unknown */
    double grip_strength;        /* N: what it can press for long (0.3 of its maximum) */
    hands_structure structure;
    hands_finger pinch_finger;
    hands_hand_state preshape;   /* the chosen candidate's preshaped hand */
    double arm[7];               /* the arm at the chosen preshape (hands_arm_ik_solve) */
    int rejected[HANDS_TEST_COUNT]; /* how many candidates each test rejected */
} hands_plan;

/* The grasp strength of a structure, N, for a hand of length L: the adult mean maximum of its
 * pinch (after Mathiowetz et al. 1985, "Grip and pinch strength: normative data for adults",
 * Arch Phys Med Rehabil 66:69-74; men and women averaged and rounded, approximately: tip pinch
 * 60 N for a two-finger structure, three-jaw (palmar) pinch 90 N for three digits or more,
 * lateral (key) pinch 90 N in a lateral grasp, power grip 400 N in a power grasp), a pinch with
 * another finger than the index by its share of the index's force (middle 0.8, ring 0.6,
 * little 0.45), scaled with the hand's area, (L / 0.19 m)^2. */
double hands_structure_strength(hands_structure s, hands_grasp_mode mode, double hand_length);

/* The target approach (4.4-4.4.4): the candidates of every part with tests 1-4
 * (hands_plan_candidates), then for each candidate still feasible its structure, preshape and
 * nominal palm pose (the pinch line through the candidate's centre, the palm square to its
 * side), whose cost ranks it; then, in that order, test 5 (the shoulder-wrist distance within
 * the arm length, hands_arm_length, and the arm reaching the palm pose inside its limits) and
 * test 6 (the preshaped hand and the arm clear of the support, the obstacles and the object's
 * parts).
 * Poses: the palm's side is taken give or take a roll about the pinch line of up to 45 degrees
 * (0, +-15, +-30, +-45 in turn, a roll further one way skipped when the arm's limit excess did
 * not shrink that way), with the preshape opened by 1, 2 and 3 clearances and the pinch line
 * moved toward the palm when the fingers would cut a face's far edge; the first pose that
 * passes both tests is the candidate's, with its cost.
 * Test 5: the wrist's bend bound (hands_arm_ik_bend_excess), then the closed-form screen
 * (hands_arm_ik_screen, 12 swivel samples), whose angles are the arm's; a power wrap's pose it
 * misses, its angles outside the limits by at most 0.1 rad, gets a short least-squares solve
 * from them (15 iterations), whose miss within 3 mm and 0.1 rad is taken (the palm moved to the
 * pose reached).
 * Test 6, on a pose that passed test 5: first the parts that will not move (the palm, the
 * thumb, the pinch finger, the metacarpals, the arm); then the structure's other fingers move
 * from rest toward their relaxed pinch until they come within clearance / 5 of the object or
 * the support (4.4.4; opened toward flat when they cut in at rest; a small tripod's middle finger
 * stays beside the index, as its preshape has it) and the whole hand is tested.
 * Power: the wrap (hands_plan_wrap) at one clearance (it does not use the preshape); a side
 * wrap of a cylinder is centred on its height, every wrap lifted until the open hand keeps
 * clearance / 5 from a support plane, and its digits stop at that plane as at the object; the
 * chosen wrap's structure is five-TIMRL unless forced.
 * The first candidate to pass (evaluate_all: the cheapest of all that pass, ties to the lower
 * index) or the picked one is chosen. The grasp mode (AUTO): the goal's modes in turn, then
 * power; power also when holding the object by its weight needs more than 0.3 of the chosen
 * structure's strength (sustained holding; the force with a safety factor of 2 over two
 * opposing contacts: 2 m g / (2 friction)). ws: the arm IK's scratch (the wrap's short solves).
 * HANDS_ERR_UNREACHABLE when no candidate is feasible (the message counts the rejections by
 * test) or the picked one is rejected (the message names its test);
 * HANDS_ERR_INVALID_ARGUMENT for bad input. No allocation. */
hands_status hands_plan_make(const hands_plan_input *in, const hands_plan_options *opts, hands_arm_ik_workspace *ws,
                             hands_plan *out, hands_error *err);

/* ---- hand structure (4.4.3) ---------------------------------------------------------------- */

typedef struct hands_structure_choice {
    hands_structure structure; /* the choice (or the forced one) */
    unsigned valid;            /* bit 1u << s for each structure s valid for this grasp */
    int max_fingers;           /* fingers (besides the thumb) the surface's free length allows */
    unsigned spread_ok;        /* HANDS_FINGER_BIT_* of the fingers whose maximum spread covers
                                  the distance between the contact surfaces */
    bool small_tripod;         /* the object is narrower than two breadths both across the fingers
                                  and between the surfaces: three-TIM is valid (forced), as the
                                  small tripod (hands_plan_preshape_tripod), not chosen here */
} hands_structure_choice;

/* The hand structure for a grasp whose finger-side surface has `free_length` (m) across the
 * fingers and whose contact surfaces are `gap` (m) apart, by the paper's rules: at most
 * n fingers where n - 1 knuckle pitches p and a finger's breadth w fit in it, (n - 1) p + w <=
 * free_length (p a third of the index-little knuckle distance, w the mean breadth of the four
 * fingers: twice the capsule radius of their intermediate phalanges), or two where two
 * breadths fit, 2 w <= free_length (the tripod; the preshape does not close the two together,
 * so on a flat face that short their pads overhang its edges a little), at least one and at
 * most four; only fingers whose maximum spread
 * (hands_hand_max_spread) covers gap; the most fingers, then the fingers closest to the thumb
 * (the least sum of finger numbers: TIM before TMR). An object narrower than two breadths both
 * across the fingers and between the surfaces (free_length < 2 w and gap < 2 w) is a small one:
 * three-TIM is valid too, as the small tripod (small_tripod; the planner takes it for balls and
 * cylinders, hands_plan_preshape_tripod), but not the choice. forced (not HANDS_STRUCTURE_AUTO)
 * is taken when valid. HANDS_ERR_UNREACHABLE when no structure is valid;
 * HANDS_ERR_INVALID_ARGUMENT for a forced structure that is not valid here (the message lists the
 * valid ones) or bad input. */
hands_status hands_plan_structure(const hands_hand_model *model, double free_length, double gap, hands_structure forced,
                                  hands_structure_choice *out, hands_error *err);

/* ---- preshape (4.4.4) ------------------------------------------------------------------------- */

typedef struct hands_preshape {
    hands_hand_state state;      /* the preshaped hand (palm frame angles) */
    hands_finger pinch_finger;   /* the structure's finger closest to the thumb */
    hands_vec3 thumb_tip;        /* palm frame of the model's side, m */
    hands_vec3 finger_tip;       /* the pinch finger's tip, same frame */
    double aperture;             /* m between the two pads' surfaces (tip distance less both
                                    distal radii) */
    double t;                    /* where on the path: -2 the widest (the maximum spread's
                                    posture), -1 flat, 0 rest, 1 the relaxed pinch; 2 for the
                                    small tripod's (hands_plan_preshape_tripod) */
} hands_preshape;

/* The preshape of a structure opened to `aperture` (m: the contact surfaces' distance plus a
 * clearance): the thumb and the pinch finger move together along widest -> flat -> rest ->
 * relaxed pinch (sys: hands_system_postures_compute; widest: the posture of their maximum
 * spread, hands_hand_max_spread_posture; the paper interpolates rest -> pinch, the rest of the
 * path opens wider than rest), found by bisection to 1e-6 m of aperture; the other fingers of the
 * structure go as far along their own widest -> flat -> rest -> relaxed pinch paths, the fingers
 * outside it curl to the fist. HANDS_ERR_UNREACHABLE when the aperture is wider than the
 * widest posture opens; HANDS_ERR_INVALID_ARGUMENT for bad input. No allocation. */
hands_status hands_plan_preshape(const hands_hand_model *model, const hands_system_postures *sys, hands_structure s,
                                 double aperture, hands_preshape *out, hands_error *err);

/* The small tripod's preshape (three-TIM on an object narrower than two finger breadths): index
 * and middle finger each from its relaxed pinch with the thumb toward the posture of their
 * maximum spread (hands_hand_max_spread_posture) by one fraction s in [0, 1], their abduction
 * kept at the pinch's so that they stay side by side; the thumb the mean of the two paths'
 * thumbs, so that it opposes the two together. `aperture` (m) is from the thumb's pad to the
 * middle of the two fingers' pads (tips' distance less the thumb's and the index's distal
 * radii), found by bisection on s to 1e-9; out->finger_tip is that middle, out->t is 2 (the
 * tripod's own path). The one-finger preshape's thumb meets the index from its radial side at
 * these apertures, so thumb, index and middle lie along one line and the middle never touches a
 * small object; here they form a triangle about it. HANDS_ERR_UNREACHABLE when even the widest
 * opens less than aperture; HANDS_ERR_INVALID_ARGUMENT for bad input. No allocation. */
hands_status hands_plan_preshape_tripod(const hands_hand_model *model, const hands_system_postures *sys,
                                        double aperture, hands_preshape *out, hands_error *err);

/* A preshape hooked: each finger of structure s with its MCP flexion extended by `hook` (rad, in
 * [0, 1]) and its PIP flexed as much (the DIP following by the hand's coupling), within the
 * limits; the thumb and the other fingers as they were; the pinch finger's tip and the aperture
 * recomputed. The proximal phalanges lie nearer the palm's plane and the rest bends down from
 * them: the fingers hook over an edge instead of reaching into it (a box taken from its top,
 * over its top edge, down its sides). out may be pre. HANDS_ERR_INVALID_ARGUMENT for NULL arguments, a bad structure or hook. */
hands_status hands_plan_preshape_hook(const hands_hand_model *model, const hands_preshape *pre, hands_structure s,
                                      double hook, hands_preshape *out, hands_error *err);

/* The palm pose (palm frame -> world) that puts the preshape's pinch line through `center` with
 * its midpoint there, along `pinch` (unit, world: thumb toward finger), and the palm on the side
 * `palm_side` (unit, world, across the pinch line: from the object toward the palm): in a
 * palmar or power grasp the palm faces the object (its -Z toward -palm_side), in a lateral grasp
 * it is turned a quarter about the pinch line, the thumb side leading. No allocation. */
hands_status hands_plan_place(const hands_hand_model *model, const hands_preshape *pre, hands_vec3 center, hands_vec3 pinch,
                              hands_vec3 palm_side, hands_grasp_mode mode, hands_transform *palm_pose, hands_error *err);

/* The power grasp's wrap (4.4.3: "the palm in contact and all fingers wrapping"): the hand at
 * rest with its back toward palm_side (unit, world: from the object toward the palm) and its
 * fingers along pinch (made perpendicular to palm_side), `center` (world) in front of the
 * palm's distal edge (the knuckles), so that a cylinder whose axis is across pinch lies across
 * the palm; a cylinder's or a cone's axis across the palm 2 cm beyond the knuckles, in front
 * of the proximal phalanges, where the thumb's metacarpal clears it; the hand moved along
 * palm_side until the palm is `clearance` (m) from target (a sphere: half of it, the palm
 * nearer; a sphere curves away from the thumb's base, a cylinder's side does not). Then each
 * finger closed from rest toward the fist, by tenths of the path to the first contact, then
 * bisected to 1e-3 of it, to the last posture that keeps clearance / 5 from the target (3 mm
 * at the planner's default: the fingers end at the surface, not over it); a finger that cuts
 * into the target at rest opens toward flat to the first posture that keeps it, and one clear
 * nowhere on its path stays at rest. Last the thumb: on a sphere's, cylinder's or cone's side
 * its tip is put by IK (within 6 mm) a pad and the clearance off the side facing the wrist,
 * on a cylinder or cone turned about the axis (up to 1.05 rad either way) to the first place
 * where the whole thumb is clear; where it reaches none, or on another primitive, it closes
 * as the fingers do (opening toward its widest opposition). state and palm_pose receive the
 * result. No allocation. HANDS_ERR_INVALID_ARGUMENT for bad input (pinch along palm_side among
 * it). */
hands_status hands_plan_wrap(const hands_hand_model *model, const hands_system_postures *sys, const hands_primitive *target,
                             hands_vec3 center, hands_vec3 pinch, hands_vec3 palm_side, double clearance,
                             hands_hand_state *state, hands_transform *palm_pose, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
