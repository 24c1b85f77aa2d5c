/* HANDS simulation: does a final grasp hold? The field's six-direction test, run in MuJoCo
 * (libmujoco 2.2, its C API). docs/simulation.md describes the model, the protocol and every
 * solver setting.
 *
 * The hand of the grasp becomes a MuJoCo model built in memory: every digit link a capsule on
 * hinge joints that follow the hand model's joint axes, position-controlled to hold the grasp's
 * angles plus a squeeze: the joint torques that press the contacts with balanced forces (grip,
 * below); the metacarpals, the palm (a box) and, when
 * given, the forearm fixed to the world with the wrist. The object is a free body: the convex
 * hull of its mesh, or for a concave mesh a convex decomposition (hulls of pieces), with the
 * given mass and friction. There is no table and no gravity: for each of +x, -x, +y, -y, +z, -z
 * in turn the simulation starts again from the settled grasp and pulls the object with a force
 * of its weight (m 9.81 N) along that direction for one second; the weight acting in each
 * direction is the load, so gravity would count twice. A direction holds when the object's
 * centre of mass has moved less than 2 cm and it has turned less than 15 degrees from where
 * the grasp put it.
 *
 * World frame, metres, seconds, radians, kilograms. The functions are thread safe: each call
 * builds and frees its own MuJoCo model (MuJoCo's XML compiler swaps global handlers, so the
 * compile step is serialised across threads; the simulation runs in parallel). The library
 * installs its own mju_user_error / mju_user_warning handlers the first time it is called;
 * outside a HANDS call they forward to the handlers that were there before. */
#ifndef HANDS_SIMULATE_H
#define HANDS_SIMULATE_H

#include <stdbool.h>

#include "hands/arm.h"
#include "hands/hand.h"
#include "hands/mesh.h"
#include "hands/query.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What to simulate. */
typedef struct hands_sim_input {
    const hands_hand_model *hand;  /* the hand model (its side included) */
    const hands_hand_state *state; /* the final grasp's 21 angles, rad */
    hands_transform palm_pose;     /* the palm frame in the world (hand.h: origin at the wrist) */
    const hands_arm_pose *arm;     /* the arm at the grasp (hands_arm_fk), or NULL: its forearm
                                      becomes a capsule fixed with the hand; the upper arm is
                                      left out (it cannot reach the object) */
    const hands_mesh *object;      /* the object's triangles in the world, m (closed or not) */
    double mass;                   /* kg, > 0 */
    double friction;               /* Coulomb coefficient skin-object, > 0 (scenes default 0.5) */
    const hands_bvh *object_tree;  /* the object's query tree (hands_bvh_build), or NULL: built for
                                      the call (it finds the digits that touch and tells a
                                      concave object's inside while cutting it into pieces) */
} hands_sim_input;

/* Options; get them from hands_sim_options_defaults(), then change fields. */
typedef struct hands_sim_options {
    /* the hold */
    double grip;            /* the squeeze: each touching digit's targets are offset by the
                               joint torques (J^T f over the gain) that press its links' contacts
                               with forces that balance on the object (least net force and torque,
                               docs/simulation.md), the digits' normal forces summing to
                               grip x m g / friction (or more, grip_safety); default 6 */
    double grip_min;        /* N: ... and to at least this (a light object is still gripped);
                               default 3 */
    double grip_friction;   /* the balance keeps each force within a cone of friction x this
                               (a margin for the pulls), or of 0.8 or 0.95 x friction when that
                               leaves more than 1% unbalanced (a wedge); default 0.6 */
    double grip_safety;     /* ... and the grip is at least this many times what holds the
                               weight along the weakest of the six pulls (the contacts' capacity
                               at the full friction: a wedge needs a harder grip); 0: off;
                               default 2 */
    double grip_max;        /* ... and at most this x m g (N); default 60. A grasp that cannot
                               resist one of the pulls at all (capacity 0) gets grip alone */
    double touch_distance;  /* m: a digit touches when one of its links is this close to the
                               object's mesh; the others hold their angles without squeezing;
                               default 0.002 */
    double stiffness;       /* N m/rad: position gain of every hand joint; default 2.5, scaled by
                               the load (below); a touching thumb's joints have the touching
                               fingers' gains summed (it opposes them all) */
    double load_scale;      /* the gain is stiffness x max(1, load_scale x m g / 1 N): a heavier
                               object is gripped harder, as hands do; default 1 */
    double damping;         /* N m s/rad per joint; default 0.05 */
    double armature;        /* kg m^2 added to each hand joint (rotor inertia), which keeps the
                               light phalanges stable at the timestep; default 2e-4 */
    double torsional_friction; /* m: torsional (spin) friction length of the soft finger
                                  contacts, times friction; default 0.005 (a 7 mm patch) */
    /* the protocol */
    double settle_time;     /* s: the squeeze acts alone first; default 0.2 */
    double pull_time;       /* s: each direction's pull; default 1 */
    double gravity;         /* m/s^2: the pull is mass x gravity x pull_factor; default 9.81 */
    double pull_factor;     /* default 1 */
    double max_move;        /* m: a direction fails at this centre displacement; default 0.02 */
    double max_turn;        /* rad: ... or at this rotation; default 15 degrees */
    /* the solver */
    double timestep;        /* s; default 0.002 */
    int iterations;         /* main solver iterations per step; default 50 */
    int noslip_iterations;  /* MuJoCo's noslip post-pass, which removes the creep of soft
                               friction; default 10 */
    double impratio;        /* friction-to-normal impedance ratio (elliptic cones); default 10 */
    /* the object's shape */
    int max_hulls;          /* convex decomposition: at most this many pieces (1 = the convex
                               hull of the whole mesh); default 16 */
    double concavity;       /* a piece is split while its hull exceeds the solid it covers by
                               this fraction of the solid's volume; default 0.15 */
} hands_sim_options;

hands_sim_options hands_sim_options_defaults(void);

#define HANDS_SIM_DIRECTIONS 6

/* One pull. */
typedef struct hands_sim_direction {
    char axis[4];         /* "+x", "-x", "+y", "-y", "+z", "-z" (world axes) */
    hands_vec3 direction; /* unit, world */
    double moved;         /* m: the largest displacement of the object's centre of mass during
                             the pull, from where the grasp put it (before settling) */
    double turned;        /* rad (not degrees): the largest rotation angle of the object during
                             the pull, from the grasp */
    bool ok;              /* moved < max_move and turned < max_turn; the pull stops early at
                             the first step past either */
} hands_sim_direction;

typedef struct hands_sim_result {
    bool stable;                                  /* all six directions ok */
    int directions_ok;                            /* how many */
    hands_sim_direction direction[HANDS_SIM_DIRECTIONS]; /* in the order of axis above */
    int hulls;                                    /* convex pieces the object became */
    int touching;                                 /* digits that touch the object (squeezed) */
    int contacts;                                 /* hand-object contacts after settling */
    double grip_force;                            /* N: the sum of those contacts' normal forces */
    double settle_moved;                          /* m: the centre's displacement by settling */
    int warnings;                                 /* MuJoCo warnings raised (too many contacts,
                                                     unstable simulation, ...) */
    double seconds;                               /* wall time of the call */
} hands_sim_result;

/* Runs the six-direction test of a grasp. opts NULL: defaults. HANDS_ERR_INVALID_ARGUMENT for
 * NULL or non-finite input, a palm rotation that is not unit, a mass or friction <= 0, a mesh
 * with fewer than 4 vertices or bad indices, an option out of range (the message names it);
 * HANDS_ERR_BAD_MESH for a mesh that spans no volume; HANDS_ERR_NO_MEMORY; HANDS_ERR_INTERNAL
 * when MuJoCo rejects the model or fails while running it (its message is quoted). out is
 * written only on success. MuJoCo prints nothing. */
hands_status hands_sim_hold_test(const hands_sim_input *in, const hands_sim_options *opts, hands_sim_result *out,
                                 hands_error *err);

/* The MJCF text of the model the test builds (meshes inline), for looking at it in MuJoCo's
 * viewer ("simulate"): *xml is malloc'd, NUL-terminated, the caller frees it. Same checks. */
hands_status hands_sim_mjcf(const hands_sim_input *in, const hands_sim_options *opts, char **xml, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
