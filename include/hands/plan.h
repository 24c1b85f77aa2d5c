/* HANDS target approach, first part (paper 4.4-4.4.1): the grasp candidates of a primitive, thumb
 * and fingers on opposite contact surfaces, and the contact-surface tests that rule candidates
 * out, each naming itself and keeping the numbers it compared.
 *
 * A candidate takes a pair of opposite surfaces of the primitive (environment.h), puts the
 * thumb on one of them and the fingers on the other, and the palm on one of the four sides
 * across the pinch line. A block has 3 pairs x 2 thumb sides x 4 palm sides = 24 candidates
 * (paper fig. 12); a sphere's six caps and a cylinder's four side quarters and two discs pair up
 * the same way.
 *
 * The tests, in the paper's order (4.4.1), each applied only to candidates still feasible:
 *   1 reach   the shoulder's distance to both contact surfaces (to their centres,
 *             hands_surface.distance_from_shoulder) <= the arm's reach to the fingertips (arm
 *             length to the wrist plus the hand length);
 *   2 spread  the distance between the contact surfaces <= the hand's maximum spread
 *             (hands_hand_spreads);
 *   3 free    neither surface blocked by the support or an obstacle;
 *   4 goal    both surfaces allowed by the goal (hands_environment_apply_goal).
 * World frame, metres. */
#ifndef HANDS_PLAN_H
#define HANDS_PLAN_H

#include "hands/arm.h"
#include "hands/environment.h"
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

typedef enum hands_candidate_status { HANDS_CANDIDATE_FEASIBLE = 0, HANDS_CANDIDATE_REJECTED } hands_candidate_status;

#define HANDS_CANDIDATE_NUMBERS 3

typedef struct hands_candidate {
    int index;            /* 0 .. count-1, in generation order */
    int thumb_surface;    /* environment surface index under the thumb */
    int finger_surface;   /* ... under the fingers (its opposite) */
    hands_vec3 pinch;     /* unit, world: the pinch line's direction, thumb surface to finger
                             surface (the thumb surface's inward normal) */
    hands_vec3 palm;      /* unit, world: the side the palm is on, across the pinch line (the
                             direction from the primitive toward the palm) */
    int palm_side;        /* 0 .. 3: which of the four sides (+t, +b, -t, -b of the thumb
                             surface's tangent t and b = normal x t) */
    hands_candidate_status status;
    hands_plan_test rejected_by;                /* HANDS_TEST_NONE while feasible */
    double numbers[HANDS_CANDIDATE_NUMBERS];    /* what the rejecting test compared, or the
                                                   last test's when feasible:
                                                   reach  {thumb distance, finger distance, reach}
                                                   spread {surface distance, max spread, 0}
                                                   free   {thumb blocked fraction, finger's, 0}
                                                   goal   {thumb allowed, finger allowed, 0}
                                                   wrist  {shoulder-wrist distance, arm length,
                                                           arm IK position error}
                                                   clear  {least distance to the support, to
                                                           an obstacle, to the target} */
    /* filled by hands_plan_make for the candidates that pass tests 1-4 */
    hands_structure structure;  /* the hand structure (4.4.3) */
    double cost;                /* weighted wrist translation + rotation from the start (4.4.2);
                                   +infinity when rejected */
    hands_transform wrist;      /* the palm frame in the world at the preshape (wrist = pos) */
} hands_candidate;

#define HANDS_CANDIDATE_MAX 64

typedef struct hands_candidate_options {
    double reach;      /* m: the arm's reach to the fingertips, > 0 (no default: from the arm) */
    double max_spread; /* m: the hand's maximum spread, > 0 (hands_hand_spreads) */
} hands_candidate_options;

/* The candidates of the gathered environment env (surfaces with their blocked and
 * touch_allowed flags and shoulder distances), tested in order 1-4. out[HANDS_CANDIDATE_MAX];
 * *count receives how many (24 for a block, a sphere or a cylinder; fewer for a cone or a
 * torus, whose surfaces have fewer opposites). No allocation. HANDS_ERR_INVALID_ARGUMENT for
 * NULL arguments or a reach or spread that is not a positive number. */
hands_status hands_plan_candidates(const hands_environment *env, const hands_candidate_options *opts,
                                   hands_candidate *out, int *count, hands_error *err);

/* ---- the plan ---------------------------------------------------------------------------------- */

/* What a plan is made from. The environment is gathered for the target (hands_environment_gather
 * with the same support and obstacles, hands_environment_apply_goal with the goal). */
typedef struct hands_plan_input {
    const hands_hand_model *hand;
    const hands_arm_model *arm;             /* carries the hand: its palm frame is the hand's */
    const hands_primitive *target;          /* the object's primitive (world) */
    hands_vec3 center;                      /* world: the object's centre of mass */
    const hands_environment *env;
    const hands_scene_support *support;     /* NULL: none */
    const hands_environment_body *obstacles; /* [obstacle_count] */
    int obstacle_count;
    const double *arm_start;                /* 7 angles: where the arm starts (NULL: its rest) */
    const hands_system_postures *postures;  /* the hand's (hands_system_postures_compute), to
                                               reuse across plans; NULL: computed here */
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

/* The target approach (4.4-4.4.4): candidates, tests 1-4 (hands_plan_candidates), then for each
 * candidate still feasible its structure, preshape and palm pose, test 5 (the shoulder-wrist
 * distance within the arm length, hands_arm_length, and the arm IK reaching the palm pose
 * inside its limits) and test 6 (the preshaped hand and the arm clear of the support, the
 * obstacles and the target itself), and its cost. The palm's side is taken give or take a roll
 * about the pinch line of up to 45 degrees (0, +-15, +-30, +-45 tried in turn, with the
 * preshape opened by 1, 2 and 3 clearances): the first pose that passes both tests is the
 * candidate's. Test 5's IK is a screening solve (15 iterations, 12 swivel samples, no extra
 * starts); a pose it misses by less than 1 cm is solved again with the IK's defaults, and one
 * that still misses counts as out of reach; the cheapest (ties: the lower index) or the
 * picked one is chosen. The grasp mode (AUTO): power when holding the object by its weight
 * needs more than 0.3 of the chosen structure's strength (sustained holding; the force with a
 * safety factor of 2 over two opposing contacts: 2 m g / (2 friction)), else palmar.
 * ws: the arm IK's scratch. HANDS_ERR_UNREACHABLE when no candidate is
 * feasible (the message counts the rejections by test) or the picked one is rejected (the
 * message names its test); HANDS_ERR_INVALID_ARGUMENT for bad input. No allocation. */
hands_status hands_plan_make(const hands_plan_input *in, const hands_plan_options *opts, hands_arm_ik_workspace *ws,
                             hands_plan *out, hands_error *err);

/* ---- hand structure (4.4.3) ---------------------------------------------------------------- */

typedef struct hands_structure_choice {
    hands_structure structure; /* the choice (or the forced one) */
    unsigned valid;            /* bit 1u << s for each structure s valid for this grasp */
    int max_fingers;           /* fingers (besides the thumb) the surface's free length allows */
    unsigned spread_ok;        /* HANDS_FINGER_BIT_* of the fingers whose maximum spread covers
                                  the distance between the contact surfaces */
} hands_structure_choice;

/* The hand structure for a grasp whose finger-side surface has `free_length` (m) across the
 * fingers and whose contact surfaces are `gap` (m) apart, by the paper's rules: at most
 * floor(free_length / w) fingers, w the mean breadth of the four fingers (twice the capsule
 * radius of their intermediate phalanges), at least one; only fingers whose maximum spread
 * (hands_hand_max_spread) covers gap; the most fingers, then the fingers closest to the thumb
 * (the least sum of finger numbers: TIM before TMR). forced (not HANDS_STRUCTURE_AUTO) is taken
 * when valid. HANDS_ERR_UNREACHABLE when no structure is valid; HANDS_ERR_INVALID_ARGUMENT for a
 * forced structure that is not valid here (the message lists the valid ones) or bad input. */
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
                                    posture), -1 flat, 0 rest, 1 the relaxed pinch */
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

/* The palm pose (palm frame -> world) that puts the preshape's pinch line through `center` with
 * its midpoint there, along `pinch` (unit, world: thumb toward finger), and the palm on the side
 * `palm_side` (unit, world, across the pinch line: from the object toward the palm): in a
 * palmar or power grasp the palm faces the object (its -Z toward -palm_side), in a lateral grasp
 * it is turned a quarter about the pinch line, the thumb side leading. No allocation. */
hands_status hands_plan_place(const hands_hand_model *model, const hands_preshape *pre, hands_vec3 center, hands_vec3 pinch,
                              hands_vec3 palm_side, hands_grasp_mode mode, hands_transform *palm_pose, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
