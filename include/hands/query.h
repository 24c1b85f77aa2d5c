/* HANDS spatial index and distance / contact queries on meshes and convex shapes.
 *
 * Units: metres. Frame: whatever frame the mesh vertices are in (the world frame, Z up, for
 * an imported object); every point, direction and normal below is in that same frame.
 * Range: vertices and query points closer than 1e15 m to the origin in every coordinate (the
 * bounds are computed in float); farther ones are refused, never answered wrongly.
 *
 * Threads: a hands_bvh is read-only once built. Every query takes the index by const pointer,
 * keeps its working state on its own stack (fixed-size, no allocation) and writes only its
 * result, so any number of threads may query one index at once. */
#ifndef HANDS_QUERY_H
#define HANDS_QUERY_H

#include <stdbool.h>
#include <stddef.h>

#include "hands/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- the index ---------- */

/* A bounding-volume hierarchy over a mesh's triangles: a binary tree built top down with the
 * binned surface-area heuristic in O(n log n), then collapsed to a 4-wide tree whose blocks of
 * four children (320 bytes, five cache lines) hold for each child an axis-aligned box (float,
 * rounded outward) and an oriented box (axes along the surface's mean normal) for subtrees of
 * up to 64 triangles. It holds its own copy of the triangles (in leaf order, double precision), so the
 * source mesh may be destroyed after the build. Arrays of 8 MiB and more are placed on
 * transparent huge pages where the system allows (Linux madvise). Opaque. */
typedef struct hands_bvh hands_bvh;

typedef struct hands_bvh_options {
    int max_leaf_triangles; /* a leaf holds at most this many triangles, 1..16; default 4 */
    int bins;               /* SAH bins along the longest axis of a node, 4..64; default 16 (small
                               nodes use fewer: about one per two triangles) */
    bool detect_solid;      /* default true: check whether the mesh bounds a solid (see
                               hands_bvh_info.solid); false treats every mesh as an open
                               surface, so capsule queries never report "inside" */
} hands_bvh_options;

/* The default options. */
hands_bvh_options hands_bvh_defaults(void);

/* Builds the index of mesh (not kept). opt may be NULL for the defaults. Fails with
 * HANDS_ERR_INVALID_ARGUMENT (NULL mesh or out, bad option), HANDS_ERR_BAD_MESH (no
 * triangles, a vertex not finite or out of range (see above), an index out of range) or
 * HANDS_ERR_NO_MEMORY. Degenerate (zero-area) triangles are kept; they behave as segments or
 * points. */
hands_status hands_bvh_build(const hands_mesh *mesh, const hands_bvh_options *opt, hands_bvh **out,
                             hands_error *err);

/* Frees the index; NULL is a no-op. */
void hands_bvh_destroy(hands_bvh *bvh);

/* Total heap bytes held by the index: the tree (320 bytes per block of four children, empty
 * slots included), the triangle copies (72 bytes each), the index map (4 bytes each), the struct,
 * each array rounded up to its alignment (2 MiB for huge-page arrays). */
size_t hands_bvh_bytes(const hands_bvh *bvh);

typedef struct hands_bvh_info {
    int triangle_count;
    int node_count;    /* child records (boxes) of the 4-wide tree, leaves included */
    int leaf_count;
    int depth;         /* longest root-to-leaf path of the 4-wide tree, in edges */
    size_t bytes;      /* as hands_bvh_bytes */
    bool solid;        /* true when the mesh is closed and consistently oriented, with vertices
                          matched by exact position (so duplicated seam vertices are fine):
                          every directed edge appears once and its reverse once. Only then do
                          queries speak of "inside". */
    double volume;     /* enclosed volume (m^3), signed: > 0 when triangles wind counter-
                          clockwise seen from outside. Meaningful only when solid. */
    hands_vec3 lo, hi; /* axis-aligned bounds of the triangles (m) */
} hands_bvh_info;

/* Fills *info. */
void hands_bvh_get_info(const hands_bvh *bvh, hands_bvh_info *info);

/* ---------------------------------------------------------------- mesh queries ------- */

/* Closest point of the mesh surface to a point. */
typedef struct hands_point_result {
    double distance;    /* unsigned distance to the surface (m) */
    hands_vec3 point;   /* closest surface point (m) */
    int triangle;       /* source-mesh index of the triangle holding point */
    int inside;         /* 1 inside, 0 outside the solid; -1 when the mesh is not solid */
    double signed_distance; /* -distance when inside, else distance (m) */
} hands_point_result;

/* Exact closest point of the surface to p (m). For a solid mesh also says whether p is
 * inside. Fails with HANDS_ERR_INVALID_ARGUMENT on NULL pointers or a p not finite or out of
 * range. */
hands_status hands_mesh_closest_point(const hands_bvh *bvh, hands_vec3 p, hands_point_result *out,
                                      hands_error *err);

/* First hit of a ray. */
typedef struct hands_ray_hit {
    bool hit;
    double t;          /* hit point = origin + t * dir; in units of |dir| (metres if |dir| = 1) */
    hands_vec3 point;  /* hit point (m) */
    hands_vec3 normal; /* unit face normal of the hit triangle, by its winding (counter-
                          clockwise seen from the side it points to); outward for a solid mesh
                          with positive volume, whichever side the ray came from */
    int triangle;      /* source-mesh index of the hit triangle; -1 when no hit */
} hands_ray_hit;

/* Casts origin + t * dir, 0 <= t <= t_max (t_max may be INFINITY), and reports the nearest
 * triangle it meets (either side). origin must be finite and in range, dir non-zero and finite
 * (it need not be unit). */
hands_status hands_mesh_ray_cast(const hands_bvh *bvh, hands_vec3 origin, hands_vec3 dir, double t_max,
                                 hands_ray_hit *hit, hands_error *err);

/* Whether p (m) is inside the surface: the majority vote of ray-crossing parities along three
 * of six fixed directions (the axes, slightly tilted so as not to run along grid lines; the
 * shortest ways out of the bounds first), each with watertight edge tests (a ray through a
 * shared edge counts once); a ray that grazes an edge or vertex exactly is replaced by another.
 * Exact for closed meshes, also unwelded triangle soups, whatever their winding; for meshes
 * with holes the vote is a best guess. A point on the surface may go either way. */
hands_status hands_mesh_contains(const hands_bvh *bvh, hands_vec3 p, bool *inside, hands_error *err);

/* A capsule: all points within radius of the core segment p0-p1 (p0 == p1 is a sphere). */
typedef struct hands_capsule {
    hands_vec3 p0, p1; /* core segment end points (m) */
    double radius;     /* >= 0 (m) */
} hands_capsule;

/* How the core segment lies relative to the surface, which decides the depth measure. */
typedef enum hands_capsule_case {
    HANDS_CAPSULE_OUTSIDE = 0, /* segment apart from the surface and outside the solid (or the
                                  mesh is an open surface and the segment does not cross it) */
    HANDS_CAPSULE_SURFACE,     /* segment touches the surface (distance < 1e-12 m) without
                                  crossing it, or crosses an open surface */
    HANDS_CAPSULE_CROSSING,    /* segment crosses the surface of a solid mesh */
    HANDS_CAPSULE_INSIDE       /* segment wholly inside a solid mesh, not touching the surface */
} hands_capsule_case;

/* Result of a capsule-mesh query. In every case
 *     capsule_point - mesh_point = distance * normal,   depth = max(0, -distance),
 * and moving the capsule by depth along normal resolves the contact at the deepest point.
 *
 * Penetration measure (see hands_mesh_capsule_query for the cases):
 *   OUTSIDE:  distance = d - radius, with d = distance from the segment to the surface;
 *             normal = unit(segment point - mesh point), i.e. from the mesh toward the capsule.
 *   SURFACE:  distance = d - radius (d ~ 0); normal = the face normal at mesh_point (outward
 *             for a solid; for an open surface turned toward the segment's midpoint). A
 *             segment crossing an open surface touches it at its first crossing from p0.
 *   CROSSING, INSIDE: the surface crossings cut the segment into stretches; every stretch
 *             inside the solid is sampled at its middle and at its ends that are segment ends
 *             (INSIDE: one stretch, so p0, the midpoint and p1); q = the sample deepest below
 *             the surface, e = its distance to the surface; distance = -(radius + e);
 *             normal = unit(mesh point - q), the way out of the solid (the outward face normal
 *             when e ~ 0). When no sample lies inside (a grazing crossing), distance = -radius
 *             at the first crossing point.
 * For the deep cases the measure is a lower bound of the true depth of the capsule's deepest
 * point, exact when that point is a sample, e.g. the mid-plane of a wall the segment crosses
 * straight, or an end inside a thick solid. It is continuous as the segment moves between the
 * cases (a stretch middle turns into the middle of the stretch that replaces it). Where several
 * surface points are equally near (both faces of a wall from its mid-plane), the one on the
 * lowest-index triangle is taken, so the answer does not depend on the tree. */
typedef struct hands_capsule_result {
    double distance;          /* signed surface distance (m): > 0 apart, <= 0 touching */
    double depth;             /* penetration depth (m), max(0, -distance) */
    double segment_distance;  /* unsigned distance from the core segment to the surface (m) */
    hands_vec3 capsule_point; /* deepest (or closest) point of the capsule (m) */
    hands_vec3 mesh_point;    /* matching surface point (m) */
    hands_vec3 normal;        /* unit contact normal, from the mesh toward the capsule */
    int triangle;             /* source-mesh index of the triangle holding mesh_point */
    hands_capsule_case kind;
} hands_capsule_result;

/* Capsule-mesh distance, closest points, penetration depth and contact normal, exact (up to
 * rounding) for the measure documented at hands_capsule_result. "Inside" is used only for a
 * solid mesh (hands_bvh_info.solid); an open surface is treated as infinitely thin. At most
 * HANDS_CAPSULE_MAX_CROSSINGS crossings (the ones nearest p0) shape the stretches. Fails with
 * HANDS_ERR_INVALID_ARGUMENT on NULL pointers, coordinates not finite or out of range, or a
 * negative radius. */
hands_status hands_mesh_capsule_query(const hands_bvh *bvh, const hands_capsule *capsule,
                                      hands_capsule_result *out, hands_error *err);

#define HANDS_CAPSULE_MAX_CROSSINGS 64

/* ---------------------------------------------------------------- convex shapes ------ */

typedef enum hands_shape_type {
    HANDS_SHAPE_SPHERE = 0, /* radius, centred at the local origin */
    HANDS_SHAPE_CAPSULE,    /* radius around the core segment from (0,0,-half_height) to (0,0,+half_height) */
    HANDS_SHAPE_BOX,        /* half_extents along local x, y, z, centred */
    HANDS_SHAPE_CYLINDER,   /* radius, axis local z from -half_height to +half_height */
    HANDS_SHAPE_CONE,       /* base circle of radius at z = -half_height, apex at z = +half_height */
    HANDS_SHAPE_HULL        /* convex hull of points [point_count][3] (local frame) */
} hands_shape_type;

/* A convex shape placed in the world. Build it with the helpers below or fill it by hand. */
typedef struct hands_shape {
    hands_shape_type type;
    hands_transform pose;     /* local frame -> world: p_world = rot * p_local + pos (m) */
    double radius;            /* sphere, capsule, cylinder, cone (m), >= 0 */
    double half_height;       /* capsule, cylinder, cone (m), >= 0 */
    hands_vec3 half_extents;  /* box (m), each >= 0 */
    int point_count;          /* hull: >= 1 */
    const double *points;     /* hull: [point_count][3] in the local frame (m); borrowed, must
                                 outlive the queries; support is a linear scan, so keep it small */
} hands_shape;

hands_shape hands_shape_sphere(double radius, hands_transform pose);
hands_shape hands_shape_capsule(double radius, double half_height, hands_transform pose);
hands_shape hands_shape_box(hands_vec3 half_extents, hands_transform pose);
hands_shape hands_shape_cylinder(double radius, double half_height, hands_transform pose);
hands_shape hands_shape_cone(double radius, double half_height, hands_transform pose);
hands_shape hands_shape_hull(int point_count, const double *points, hands_transform pose);

typedef struct hands_convex_options {
    double tolerance;   /* distance accuracy (m) of the GJK distance loop; default 1e-10 */
    int max_iterations; /* of GJK and of libccd's MPR / EPA; default 200 */
    bool use_epa;       /* penetration by libccd's GJK+EPA (allocates, more exact on polytopes)
                           instead of MPR (no allocation, the default) */
} hands_convex_options;

hands_convex_options hands_convex_defaults(void);

/* Distance or penetration of two convex shapes. In both cases
 *     point_a - point_b = distance * normal
 * and moving a by -distance along normal just separates (penetrating) or joins them. */
typedef struct hands_convex_result {
    double distance;     /* > 0: gap between the surfaces; <= 0: minus the penetration depth (m) */
    hands_vec3 point_a;  /* on a: closest point, or a's deepest point inside b (m) */
    hands_vec3 point_b;  /* on b: likewise */
    hands_vec3 normal;   /* unit, from b toward a */
    bool intersecting;   /* distance <= 0 */
    int iterations;      /* GJK iterations used */
} hands_convex_result;

/* One routine for every pair of shapes, through support functions:
 * - separation distance: our GJK distance loop (Gilbert, Johnson & Keerthi 1988) - the Debian
 *   libccd 2.1 has GJK intersection and GJK/EPA and MPR penetration, but no distance routine.
 *   Spheres and capsules enter it as their core point / segment and the radii are subtracted
 *   after, so their distances are exact and overlaps of the rounded parts are exact too;
 * - penetration (cores overlapping): libccd, ccdMPRPenetration (default) or ccdGJKPenetration.
 * opt may be NULL for the defaults. Fails with HANDS_ERR_INVALID_ARGUMENT on NULL pointers,
 * unknown types, negative or non-finite sizes, a hull without points; HANDS_ERR_NO_MEMORY when
 * EPA cannot allocate. */
hands_status hands_convex_query(const hands_shape *a, const hands_shape *b, const hands_convex_options *opt,
                                hands_convex_result *out, hands_error *err);

/* Whether two convex shapes overlap (touching counts), by libccd's GJK. */
hands_status hands_convex_intersect(const hands_shape *a, const hands_shape *b, bool *intersecting,
                                    hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
