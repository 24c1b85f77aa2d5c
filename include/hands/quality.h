/* HANDS grasp quality: force closure, the Ferrari-Canny epsilon quality (Q1) and the volume of
 * the grasp wrench space of a set of frictional point contacts on an object, normalised as
 * GraspIt! does so that the figures compare with its "Epsilon" and "Volume" measures
 * (docs/quality.md gives the definitions, where each choice comes from, and worked examples).
 *
 * In short: each contact's Coulomb cone is linearised by cone_edges edges; each edge gives one
 * primitive wrench, the force n + mu d (a unit normal force plus the friction at the cone's
 * rim: d a unit tangent, mu the friction coefficient) and its torque about the centre of mass
 * divided by the torque scale (by default the object's largest radius from its centre of mass),
 * so that forces and torques are both in newtons per newton of normal force. The grasp wrench
 * space is the convex hull of all the primitive wrenches (the L1 space: the wrenches the grasp
 * can exert with normal forces summing to at most one), a polytope in R^6. Q1 is the distance
 * from the origin to its nearest facet: the magnitude of the smallest disturbing wrench, in any
 * direction, that this unit budget of normal force can no longer resist.
 *
 * World frame, metres; the measures themselves are dimensionless (the torque scale cancels the
 * length), so they do not depend on the object's units. */
#ifndef HANDS_QUALITY_H
#define HANDS_QUALITY_H

#include <stdbool.h>

#include "hands/core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HANDS_QUALITY_MAX_EDGES 64      /* edges of one linearised friction cone */
#define HANDS_QUALITY_MAX_CONTACTS 4096 /* contacts in one evaluation */

/* How the measures are computed (from hands_quality_options_defaults()). */
typedef struct hands_quality_options {
    double friction;     /* Coulomb coefficient mu between hand and object, >= 0 (default 0.5,
                            as the scene's). 0: frictionless contacts, one wrench each */
    int cone_edges;      /* edges of each linearised cone, 3 .. HANDS_QUALITY_MAX_EDGES
                            (default 8, as GraspIt!'s point contacts). With an even count the
                            results do not depend on which way the normals point (see
                            hands_quality_input) */
    double torque_scale; /* m. > 0: torques are divided by it. 0 (default): the largest
                            distance from the centre of mass to the object's points, or to the
                            contacts when no object points are given (GraspIt!'s "max radius":
                            the largest distance from the centre of gravity to a vertex) */
    double tolerance;    /* force closure when q1 > tolerance (default 1e-9). q1 is in units of
                            the unit normal force, so primitive wrenches are of order 1 and
                            round-off of order 1e-15 */
    bool volume;         /* compute gws_volume (default true). false: Q1 and force closure
                            alone, from a partial hull several times faster; gws_volume is
                            then 0 */
} hands_quality_options;

hands_quality_options hands_quality_options_defaults(void);

/* The contacts of a grasp and the object they hold. Arrays are read, not kept. */
typedef struct hands_quality_input {
    int contact_count;               /* >= 0 (0: no grasp, q1 = 0) */
    const hands_vec3 *points;        /* [contact_count] world, m: where the hand touches the
                                        object's surface */
    const hands_vec3 *normals;       /* [contact_count] world, unit (to 1e-6): the object's
                                        surface normal at each point, pointing INTO the object,
                                        the direction in which the contact pushes */
    hands_vec3 centre_of_mass;       /* world, m: torques are taken about it */
    const hands_vec3 *object_points; /* [object_point_count] world, m, or NULL: points of the
                                        object (its mesh's vertices) for the default torque
                                        scale */
    int object_point_count;          /* >= 0 */
} hands_quality_input;

/* The measures. */
typedef struct hands_quality {
    bool force_closure;  /* the origin is strictly inside the grasp wrench space (q1 >
                            tolerance): the contacts can resist any wrench */
    double q1;           /* Ferrari-Canny epsilon, >= 0: the smallest distance from the origin to
                            a facet of the hull; 0 when not force closure */
    double gws_volume;   /* the hull's 6-D volume (forces and scaled torques); 0 when the
                            wrenches span less than 6 dimensions or volume was not asked for */
    int wrench_count;    /* primitive wrenches: contact_count x cone_edges (contact_count when
                            frictionless) */
    int rank;            /* 0 .. 6: the dimension of the space the wrenches span (Gram-Schmidt,
                            tolerance 1e-9); < 6 is never
                            force closure (e.g. two contacts cannot resist the torque about the
                            line between them) */
    int facet_count;     /* facets of the hull qhull built: the whole hull when volume is on,
                            the hull grown toward the nearest facet when it is off (fewer); 0
                            when no hull was built */
    double torque_scale; /* m: the one used */
    double weakest[6];   /* unit (fx, fy, fz, tx, ty, tz), torques divided by torque_scale: the
                            outward normal of the nearest facet, the direction of disturbing
                            wrench the grasp resists least; zero when not force closure */
} hands_quality;

/* The primitive wrenches of the contacts, 6 doubles each (fx fy fz tx ty tz, the torque about
 * the centre of mass divided by the torque scale), contact by contact and edge by edge.
 * Edge j of a contact with inward normal n is the force n + mu (cos a_j t1 + sin a_j t2),
 * a_j = 2 pi j / cone_edges, with GraspIt!'s tangent frame: t1 = n x X normalised (n x Z when
 * |n.x| > 1 - 1e-9), t2 = n x t1. wrenches has room for capacity wrenches (6 capacity doubles);
 * *count receives how many there are, *torque_scale (may be NULL) the scale used (m). No
 * allocation. HANDS_ERR_INVALID_ARGUMENT for NULL arguments, a non-finite value or a normal
 * that is not unit (the message names the contact and the value), bad options, or a torque
 * scale of 0 (every point at the centre of mass); HANDS_ERR_LIMIT for more than
 * HANDS_QUALITY_MAX_CONTACTS contacts or more wrenches than capacity. */
hands_status hands_quality_wrenches(const hands_quality_input *in, const hands_quality_options *opts, double *wrenches,
                                    int capacity, int *count, double *torque_scale, hands_error *err);

/* Force closure, Q1 and the grasp wrench space's volume (hands_quality) of the contacts in in.
 * opts NULL: defaults. The hull is qhull's (reentrant libqhull_r): with opts->volume the whole
 * hull (options "Q0", then "Qt", then "QJ" when qhull meets precision problems), without it a
 * hull grown from a few wrenches toward the origin's nearest facet (qh_addpoint), which gives
 * the same Q1 and force closure much faster (docs/quality.md). Built only when the wrenches
 * span all 6 dimensions;
 * otherwise, as for fewer than 7 wrenches or no contacts, the result is not force closure with
 * q1 = 0 and no volume, and no error. Allocates (the wrench array and qhull's own memory) and
 * frees it all before returning; qhull's messages go to a memory buffer, never to stdout or
 * stderr. Thread safe: each call has its own qhull state. Errors as hands_quality_wrenches;
 * HANDS_ERR_NO_MEMORY; HANDS_ERR_INTERNAL when qhull fails on input that spans 6 dimensions
 * (the message gives qhull's code). */
hands_status hands_quality_evaluate(const hands_quality_input *in, const hands_quality_options *opts,
                                    hands_quality *out, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
