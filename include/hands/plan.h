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

#include "hands/environment.h"
#include "hands/hand.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hands_plan_test {
    HANDS_TEST_NONE = 0, /* not rejected */
    HANDS_TEST_REACH,    /* 1: contact surfaces reachable */
    HANDS_TEST_SPREAD,   /* 2: hand spread */
    HANDS_TEST_FREE,     /* 3: surfaces free */
    HANDS_TEST_GOAL,     /* 4: goal */
    HANDS_TEST_COUNT
} hands_plan_test;

/* "none", "reach", "spread", "free", "goal" (NULL for a bad value). */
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
                                                   goal   {thumb allowed, finger allowed, 0} */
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

#ifdef __cplusplus
}
#endif

#endif
