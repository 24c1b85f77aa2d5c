/* HANDS environment: the surfaces of the fitted primitive, which of them the support or other
 * bodies block, how far each is from the shoulder, and which the goal lets the hand touch
 * (paper 4.3: "information about the environment should be gathered"; these feed the contact
 * surface filters of 4.4.1). World frame, metres, Z up.
 *
 * Surfaces of each primitive (local frame names; normals outward):
 *   block     6 faces "+x" "-x" "+y" "-y" "+z" "-z"
 *   sphere    6 caps around the local axes, "+x" ... "-z" (the points within 45 degrees of
 *             each pole), so that a sphere has opposite pairs like a block
 *   cylinder  "end+z", "end-z" (the discs) and the side in four quarters "side+u", "side-u",
 *             "side+v", "side-v" centred on the directions +-u, +-v around the axis
 *   cone      "base" (the disc at local -z) and four side quarters as the cylinder's
 *   torus     at the tube's cross-section in direction u: "outer", "inner", "+z", "-z"
 * u is the world's +Z projected across the axis (so a lying cylinder has an up and a down
 * quarter); when the axis is (nearly) vertical it is the direction toward the reference point
 * (the shoulder) across the axis, else the local x axis. For the torus u looks toward the
 * reference first (the near side of a handle). v = axis x u.
 *
 * Tags (goal.h) are judged in the world: a normal within 45 degrees of +Z is "top", of -Z
 * "bottom", any other "side"; "ends" is added to the faces at the two ends of the longest axis
 * (a block's faces across its longest edge; a cylinder's discs and a cone's base when h > 2 r). */
#ifndef HANDS_ENVIRONMENT_H
#define HANDS_ENVIRONMENT_H

#include <stdbool.h>

#include "hands/core.h"
#include "hands/goal.h"
#include "hands/primitive.h"
#include "hands/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HANDS_SURFACE_MAX 6
#define HANDS_SURFACE_NAME_MAX 16

typedef struct hands_surface {
    /* geometry (hands_primitive_surfaces) */
    char name[HANDS_SURFACE_NAME_MAX]; /* see the table above */
    hands_vec3 center;  /* world, metres: the face's centre (a side quarter's middle, on the surface) */
    hands_vec3 normal;  /* world, unit, outward at center */
    hands_vec3 tangent; /* world, unit, along the surface's length (the axis for sides) */
    double half_length; /* metres, along tangent from center to the surface's edge */
    double half_width;  /* metres, across tangent (along normal x tangent) */
    int opposite;       /* index of the opposite surface (the other face of a pair), or -1 */
    unsigned tags;      /* hands_surface_tag bits: one of top / bottom / side, maybe ends */
    /* environment (hands_environment_gather) */
    bool blocked;                         /* the support or an obstacle covers it */
    char blocked_by[HANDS_SCENE_NAME_MAX]; /* "support" or the obstacle's name; "" when free */
    double blocked_fraction;              /* share of its sample points inside a body, [0, 1] */
    double distance_from_shoulder;        /* metres, shoulder to center */
    /* goal (hands_environment_apply_goal; true until then) */
    bool touch_allowed;
} hands_surface;

/* Fills out[HANDS_SURFACE_MAX] with the surfaces of p (geometry and tags; blocked false,
 * touch_allowed true); `reference` (world, e.g. the shoulder) orients the side quarters as
 * described above. Returns the count (6 for the block, sphere and cylinder, 5 for the cone, 4
 * for the torus), or 0 for an invalid primitive. */
int hands_primitive_surfaces(const hands_primitive *p, hands_vec3 reference, hands_surface *out);

/* hands_environment_body (a body near the target: an obstacle as a primitive in the world) is
 * declared in hands/scene.h, whose world (hands_scene_world) holds the scene's obstacles so. */

typedef struct hands_environment_options {
    double contact_tolerance; /* metres: a point this close to a body counts as covered by it;
                                 default 0.005 */
} hands_environment_options;

hands_environment_options hands_environment_options_defaults(void);

/* The gathered environment of one target primitive. */
typedef struct hands_environment {
    hands_vec3 shoulder; /* world, metres */
    int surface_count;
    hands_surface surfaces[HANDS_SURFACE_MAX];
} hands_environment;

/* Surfaces of target, each tested against the support (plane z <= height or box) and the
 * obstacles[n]: a surface is blocked when its centre or more than half of its sample points
 * (a grid over the face, 15..25 points) lie inside a body grown by the contact tolerance;
 * blocked_by names the body holding the centre, else the one holding most points. Distances
 * are from `shoulder` (world) to each centre. support and obstacles may be NULL (nothing
 * there); opts NULL means the defaults. Fails on an invalid primitive or tolerance. */
hands_status hands_environment_gather(const hands_primitive *target, const hands_scene_support *support,
                                      const hands_environment_body *obstacles, int n, hands_vec3 shoulder,
                                      const hands_environment_options *opts, hands_environment *out,
                                      hands_error *err);

/* Which body holds the world point x when each is grown by `tolerance` (m): 0 the support
 * (plane: x.z <= height + tolerance; box), 1 + i obstacle i, -1 none. support and obstacles may
 * be NULL. */
int hands_environment_point_holder(hands_vec3 x, const hands_scene_support *support,
                                   const hands_environment_body *obstacles, int n, double tolerance);

/* Whether a goal lets the hand touch a surface with these tag bits: none of them in
 * goal->keep_free, and when goal->touch is not 0, at least one of them in it. */
bool hands_goal_allows_surface(const hands_goal *goal, unsigned tags);

/* Sets touch_allowed of every surface of env from the goal. */
void hands_environment_apply_goal(hands_environment *env, const hands_goal *goal);

/* Imports a scene object's mesh (units, scale, up axis of the object, then its fit_size) and
 * places it in the world: by its pose when it has one, else (when default_placement) resting on
 * the plane z = ground with its bounding box centred on x = y = 0, else as the file has it. The
 * mesh is the caller's (hands_mesh_destroy); *fit (may be NULL) the factor fit_size applied (1
 * without). Fails for an object that is a primitive, or a fit_size for a mesh of no extent. */
hands_status hands_scene_object_load_mesh(const hands_scene_object *obj, bool default_placement, double ground,
                                          hands_mesh **out, double *fit, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
