/* HANDS body: the hand and the arm as collision shapes in the world, for the planner's clearance
 * tests and the closing's contacts, and the queries the scene's support and primitives need:
 * shape-plane and capsule-torus distances.
 *
 * A body is a plain value (no allocation): every link of every digit as a capsule, indexed by
 * its digit and link so that locking can name it; the fingers' metacarpals as capsules (fixed in
 * the palm); the palm as a box; and, when added, the upper arm and the forearm as capsules.
 * Meshes are queried part by part with hands_mesh_capsule_query (capsules) and
 * hands_convex_query (the palm) from query.h. World frame, metres. */
#ifndef HANDS_BODY_H
#define HANDS_BODY_H

#include "hands/arm.h"
#include "hands/hand.h"
#include "hands/primitive.h"
#include "hands/query.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hands_body_kind {
    HANDS_BODY_LINK = 0,   /* a digit's link: shape a capsule */
    HANDS_BODY_METACARPAL, /* a finger's metacarpal, CMC to MCP: a capsule */
    HANDS_BODY_PALM,       /* the palm: a box */
    HANDS_BODY_ARM         /* the upper arm (link 0) or the forearm (link 1): a capsule */
} hands_body_kind;

typedef struct hands_body_part {
    hands_body_kind kind;
    int digit;         /* hands_finger for LINK and METACARPAL; -1 otherwise */
    int link;          /* LINK: i in 0 .. dof-1, the link from frame i-1 to frame i, moved by
                          joints 0 .. i of the digit (hands_digit_spec.link[i], radius[i] > 0
                          only: a finger's links 1-3, the thumb's 2-4); ARM: 0 upper arm,
                          1 forearm; -1 otherwise */
    hands_shape shape; /* world frame */
    hands_capsule capsule; /* the same capsule for LINK, METACARPAL and ARM (p0 proximal);
                              zero for the palm */
} hands_body_part;

#define HANDS_BODY_MAX_PARTS 32

typedef struct hands_body {
    int count;
    hands_body_part part[HANDS_BODY_MAX_PARTS]; /* [count]: the digits' links (thumb first, each
                                                   digit proximal to distal), the four
                                                   metacarpals, the palm, then the arm */
} hands_body;

/* The hand of model at state, placed by palm_pose (palm frame -> world; NULL: palm frame): the
 * capsules of hands_hand_joint_positions' bones with the spec's radii, and the palm as a box
 * from the wrist (x = 0) to the nearest knuckle's x, across the knuckles (their y +- the
 * proximal radius), palm_thickness thick about the palm plane. No allocation.
 * HANDS_ERR_INVALID_ARGUMENT for NULL arguments or a non-finite angle. */
hands_status hands_body_of_hand(const hands_hand_model *model, const hands_hand_state *state,
                                const hands_transform *palm_pose, hands_body *out, hands_error *err);

/* Radii of the arm's capsules (from hands_body_arm_defaults()). */
typedef struct hands_body_arm_options {
    double upper_arm_radius; /* m (default 0.045: a relaxed upper-arm circumference of 28 cm) */
    double forearm_radius;   /* m (default 0.035: 22 cm, between the forearm's widest part and
                                the wrist) */
} hands_body_arm_options;

hands_body_arm_options hands_body_arm_defaults(void);

/* Appends the upper arm (shoulder to elbow) and the forearm (elbow to wrist) of an arm pose
 * (hands_arm_fk) as capsules. opts NULL: defaults. HANDS_ERR_INVALID_ARGUMENT for NULL
 * arguments, bad radii or non-finite points; HANDS_ERR_LIMIT when the body is full. */
hands_status hands_body_add_arm(hands_body *body, const hands_arm_pose *arm, const hands_body_arm_options *opts,
                                hands_error *err);

/* The capsule that stands for a part in the mesh queries (hands_mesh_capsule_query): a link's,
 * metacarpal's or arm's own; the palm box's core along its length (local x), as thick as the
 * box (its half z), world frame, m. */
hands_capsule hands_body_part_query_capsule(const hands_body_part *part);

/* Index of the part of that kind, digit and link (as in hands_body_part), -1 if none. */
int hands_body_find(const hands_body *body, hands_body_kind kind, int digit, int link);

/* ---- queries -------------------------------------------------------------------------------- */

/* Signed distance from a convex shape (sphere, capsule, box or hull) to the plane
 * normal . x = offset, the solid lying on the side normal points away from (for a table:
 * normal (0, 0, 1), offset = its top's height). > 0 above the plane, < 0 the depth below it.
 * deepest (may be NULL) receives the shape's lowest point along normal. normal must be unit.
 * Cylinders and cones: HANDS_ERR_INVALID_ARGUMENT, as for NULL or non-finite input. */
hands_status hands_shape_plane_distance(const hands_shape *shape, hands_vec3 normal, double offset, double *distance,
                                        hands_vec3 *deepest, hands_error *err);

/* The least hands_shape_plane_distance over a body's parts; *part (may be NULL) receives its
 * index. An empty body: +infinity and -1. */
hands_status hands_body_plane_distance(const hands_body *body, hands_vec3 normal, double offset, double *distance,
                                       int *part, hands_error *err);

/* Distance between a capsule and a torus primitive (primitive.h: ring radius R, tube radius r,
 * axis local z): the distance from the capsule's core segment to the torus' core circle, less
 * both radii; < 0 the depth of the overlap along that line. capsule_point / torus_point (may
 * be NULL) receive the closest points on the two surfaces (the core points when the cores are
 * within the radii's sum of each other: deep overlaps). The segment is sampled every R / 8 (8 to
 * 64 points) and the three best are refined (Brent's method) to 1e-9 of its length, which finds
 * the minimum unless a segment more than 8 times the torus' size passes a narrow minimum between
 * two samples. No allocation. HANDS_ERR_INVALID_ARGUMENT for a primitive that is not a valid torus
 * or a bad capsule. */
hands_status hands_capsule_torus_distance(const hands_capsule *capsule, const hands_primitive *torus,
                                          double *distance, hands_vec3 *capsule_point, hands_vec3 *torus_point,
                                          hands_error *err);

/* Signed distance between a body part and a primitive (primitive.h): through hands_convex_query
 * for a block (box), sphere, cylinder or cone, through hands_capsule_torus_distance for a torus
 * (the palm against a torus: its box's corners and edges are not handled, the palm's inscribed
 * capsule is used). > 0 apart, < 0 the overlap depth. No allocation. Errors as those. */
hands_status hands_body_part_primitive_distance(const hands_body_part *part, const hands_primitive *p, double *distance,
                                                hands_error *err);

/* The least of those over a body (*part: the index, may be NULL); +infinity for an empty body. */
hands_status hands_body_primitive_distance(const hands_body *body, const hands_primitive *p, double *distance,
                                           int *part, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
