/* HANDS grasp validation: does a final grasp hold, and how good is it? One call runs the
 * measures of docs/simulation.md and docs/quality.md on a closed hand around an object: the
 * MuJoCo six-direction hold test (simulate.h), force closure, the Ferrari-Canny Q1 and the grasp
 * wrench space's volume of its contacts (quality.h), the deepest penetration of the hand into the
 * object, and the contacts and penetration of each link. It is what `hands grasp --validate`,
 * `hands validate` and `hands eval` report.
 *
 * World frame, Z up, metres, seconds, radians, kilograms. Thread safe as the calls it makes
 * (each call builds and frees its own MuJoCo model, qhull state and, unless the caller gives
 * one, query tree). The library prints nothing. */
#ifndef HANDS_VALIDATE_H
#define HANDS_VALIDATE_H

#include <stdbool.h>

#include "hands/arm.h"
#include "hands/hand.h"
#include "hands/mesh.h"
#include "hands/quality.h"
#include "hands/query.h"
#include "hands/simulate.h"

#ifdef __cplusplus
extern "C" {
#endif

/* contact_count / max_penetration value asking hands_grasp_validate to measure them itself. */
#define HANDS_VALIDATE_MEASURE (-1)

/* The grasp to validate. Arrays are read, not kept. */
typedef struct hands_validate_input {
    const hands_hand_model *hand;   /* the hand model (its side included) */
    const hands_hand_state *state;  /* the final grasp's 21 joint angles, rad (at the end of the
                                       closing) */
    hands_transform palm_pose;      /* palm frame -> world (hand.h: origin at the wrist joint
                                       centre); the rotation unit */
    const hands_arm_pose *arm;      /* the arm at the grasp (hands_arm_fk), or NULL: its forearm
                                       then joins the hold test as a capsule fixed with the hand */
    const hands_mesh *object;       /* the object's triangles placed in the world, m */
    const hands_bvh *object_tree;   /* its query tree (hands_bvh_build), or NULL: built for the
                                       call (every link is measured on it) */
    double mass;                    /* kg; > 0: the object's mass (its density follows) */
    double density;                 /* kg/m^3, > 0, used when mass is 0 (scenes default 1000) */
    double friction;                /* Coulomb coefficient skin-object, > 0 (scenes default 0.5):
                                       the hold test's and the friction cones' */
    int contact_count;              /* >= 0: the grasp's contacts are the ones below (e.g. the
                                       closing's, hands_close_result), at most
                                       HANDS_QUALITY_MAX_CONTACTS; HANDS_VALIDATE_MEASURE: found
                                       here, one per digit link or palm within
                                       hands_validate_options.contact_tolerance of the mesh, at
                                       its nearest mesh point */
    const hands_vec3 *contact_points;  /* [contact_count] world, m: on the object's surface */
    const hands_vec3 *contact_normals; /* [contact_count] world, unit: the object's OUTWARD
                                          surface normal there (as hands_timeline_contact; the
                                          contact pushes the other way) */
    double max_penetration;         /* m, >= 0: the deepest the hand lies inside the object as the
                                       caller measured it (e.g. hands_close_result's), reported as
                                       given; HANDS_VALIDATE_MEASURE (any value < 0): measured
                                       here over the digits' links and the palm
                                       (hands_mesh_capsule_query; the palm as the capsule along
                                       the core of its box, as thick as the box) */
} hands_validate_input;

/* How the measures are taken; from hands_validate_options_defaults(), then change fields. */
typedef struct hands_validate_options {
    hands_sim_options sim;         /* the hold test (hands_sim_options_defaults()) */
    hands_quality_options quality; /* the quality measures (hands_quality_options_defaults());
                                      its friction is replaced by the input's; torque_scale 0
                                      (default): the object's largest radius, the largest
                                      distance from its centre of mass to a vertex (GraspIt!'s) */
    double contact_tolerance;      /* m: a measured contact is a link or the palm at most this far
                                      from the surface (or inside); default 0.0005, the closing's */
    bool simulate;                 /* run the hold test (default true); false: the quality
                                      measures alone, sim zeroed and not stable */
} hands_validate_options;

hands_validate_options hands_validate_options_defaults(void);

/* Room for the links hands_validation reports: the digits' links with a capsule and the palm. */
#define HANDS_VALIDATE_MAX_LINKS 24

/* One link of the hand at the grasp (hands_validation.links). */
typedef struct hands_validation_link {
    int digit;          /* hands_finger of a digit's link; -1: the palm */
    int link;           /* the digit's link as in hands_body_part.link (a finger's 1-3, the
                           thumb's 2-4); -1: the palm */
    int contacts;       /* 1 when the link lies within contact_tolerance of the surface (or
                           inside it), else 0: one contact per touching link, the measured
                           contacts (HANDS_VALIDATE_MEASURE) are these links' nearest points */
    double penetration; /* m, >= 0: how deep the link lies inside the object
                           (hands_mesh_capsule_query; the palm as in max_penetration) */
} hands_validation_link;

/* What the validation found. */
typedef struct hands_validation {
    hands_sim_result sim;       /* the six-direction hold test: stable, each direction's moved
                                   (m) and turned (rad), ok (simulate.h) */
    hands_quality quality;      /* force_closure, q1, gws_volume (dimensionless, quality.h) */
    double max_penetration;     /* m, >= 0: as given, or measured */
    int contacts;               /* the contacts the quality was computed from */
    int link_count;             /* the hand's links measured: every digit link and the palm */
    hands_validation_link links[HANDS_VALIDATE_MAX_LINKS]; /* [link_count], in hands_body order
                                   (thumb first, each digit proximal to distal, then the palm):
                                   the contacts per link and each link's penetration */
    double mass;                /* kg: the object's, as used by the hold test */
    hands_vec3 centre_of_mass;  /* world, m: the object's; the quality's torques are about it */
    double seconds;             /* wall time of the call */
} hands_validation;

/* Validates a grasp: the object's mass properties (hands_mesh_mass_properties with the input's
 * mass or density), every link measured on the object's query tree (the caller's, else one
 * built: hands_bvh_build's errors), the contacts and penetration from them when asked, the hold test
 * (hands_sim_hold_test, with the input's mass and friction), then the quality of the contacts
 * (hands_quality_evaluate, inward normals: the negated outward ones). opts NULL: defaults.
 * HANDS_ERR_INVALID_ARGUMENT for NULL in, out, hand, state or object, contacts > 0 with NULL
 * arrays, a contact count below HANDS_VALIDATE_MEASURE, a bad tolerance, and the checks of the
 * calls (a non-unit palm rotation, mass or friction <= 0, non-finite values, bad options: the
 * message names the value); HANDS_ERR_BAD_MESH for an object that spans no volume; HANDS_ERR_LIMIT
 * for more than HANDS_QUALITY_MAX_CONTACTS contacts; HANDS_ERR_NO_MEMORY; HANDS_ERR_INTERNAL when
 * MuJoCo or qhull fail (their message quoted). out is written only on success. */
hands_status hands_grasp_validate(const hands_validate_input *in, const hands_validate_options *opts,
                                  hands_validation *out, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
