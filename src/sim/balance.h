/* Internal: contact forces of a grasp that balance on the object (balance.c), from which the hold
 * test's squeeze targets are made (mjcf.c). */
#ifndef HANDS_SRC_SIM_BALANCE_H
#define HANDS_SRC_SIM_BALANCE_H

#include "core/vecmath.h"

#define SIM_BALANCE_MAX_CONTACTS 40
#define SIM_BALANCE_EDGES 8 /* the friction cone's edges */

/* A hand part touching the object. */
typedef struct sim_contact {
    v3 point;  /* world, m: on the object's surface */
    v3 normal; /* unit, world: the object's outward normal there (toward the hand) */
    int driven; /* 1: on a digit's link, which can push; 0: a part fixed to the wrist (palm,
                   metacarpal, forearm), which only pushes back */
} sim_contact;

/* Forces on the object, one per contact (world, N per newton of the driven contacts' normal
 * forces together), inside friction cones of coefficient `friction` (> 0, a margin is the
 * caller's), whose net wrench about com is least: |sum f| and |sum (p - com) x f| / torque_scale
 * (m, > 0) squared and added, then a hundredth of the driven forces' own squares (edge weights), so
 * that the load spreads over the digits. The driven contacts' normal forces sum to 1, the fixed
 * ones' to at most 1 (they push back, no harder than the digits push). Writes force[n] and
 * returns the net wrench's norm (N, torques divided by torque_scale); 0 contacts or none driven:
 * forces 0, returns 0. Contacts beyond SIM_BALANCE_MAX_CONTACTS are left out. No allocation:
 * about 25 KB of stack. */
double sim__balance(const sim_contact *c, int n, v3 com, double friction, double torque_scale, v3 *force);

/* The largest force along each unit direction (N per newton of the driven contacts' normal
 * forces, in [0, 1), to 1/1024) that the contacts can resist at the centre of mass, within the
 * same cones and bounds: the pull the grip holds, relative to the grip, into capacity[count]. A
 * resisting set counts when its net wrench with the pull exceeds the contacts' own least one
 * (without a pull, and without the spreading term) by at most `tolerance`. None driven: all 0.
 * No allocation: about 30 KB of stack. */
void sim__capacity(const sim_contact *c, int n, v3 com, double friction, double torque_scale, const v3 *directions,
                   int count, double tolerance, double *capacity);

#endif
