/* Internal: the MuJoCo model of a grasp as MJCF text (simulate.h, docs/simulation.md). */
#ifndef HANDS_SRC_SIM_MJCF_H
#define HANDS_SRC_SIM_MJCF_H

#include "hands/simulate.h"

/* Where each actuator acts: actuator i drives hands_hand_state.q[state_index[i]] and holds it at
 * the grasp's angle plus ctrl[i] (rad; the joints' zero is the grasp). */
typedef struct sim_plan {
    int actuators;
    int state_index[HANDS_HAND_DOF];
    double ctrl[HANDS_HAND_DOF];
    int hulls;             /* the object's convex pieces */
    unsigned touching_bits; /* the digits squeezed: HANDS_FINGER_BIT_* */
    double kp;             /* N m/rad, the position gain used */
    hands_vec3 com;        /* the object's centre of mass, world */
} sim_plan;

/* Validates in and o (messages name the field), then writes the model's MJCF to *xml (malloc'd,
 * NUL-terminated) and fills *plan. */
hands_status sim__mjcf(const hands_sim_input *in, const hands_sim_options *o, char **xml, sim_plan *plan,
                       hands_error *err);

/* Compiles an MJCF text in MuJoCo, runs 200 steps and frees it all (simulate.c):
 * HANDS_ERR_INTERNAL quoting MuJoCo's message when it rejects the model or fails (its
 * mju_error). For the tests of the error paths. */
hands_status sim__compile(const char *xml, hands_error *err);

/* A monotonic clock, seconds (simulate.c): the calls' timings. */
double sim__now(void);

#endif
