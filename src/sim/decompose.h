/* Internal: the object as convex pieces for MuJoCo, whose mesh geoms collide as convex hulls.
 *
 * A convex mesh (its hull no more than `concavity` larger than the solid) is one hull. A
 * concave one is cut by axis-aligned planes, greedily: the piece whose hull covers the most
 * empty space is halved across the longest side of its bounds, until every piece is within
 * `concavity` of its solid or max_hulls pieces exist. A piece is the hull of the mesh's
 * triangles clipped to its box plus the box corners inside the solid, which is the smallest
 * point set whose hull contains all of the solid within the box (the solid's cut faces are
 * bounded by those points), so the union of the hulls covers the whole solid. The solid volume
 * of a box is counted on a voxel grid of the mesh (48 cells across). Limits: the cuts are
 * axis-aligned and halve the box, so a concavity at an angle takes more pieces, and the hulls
 * still bridge any concavity smaller than the final pieces (the sample mug in 16 pieces keeps
 * its cup open and most of its handle's hole; the hulls fill the corners where wall meets
 * floor and the inside of the handle's bends). */
#ifndef HANDS_SRC_SIM_DECOMPOSE_H
#define HANDS_SRC_SIM_DECOMPOSE_H

#include "hands/mesh.h"
#include "hands/query.h"

/* One convex piece: its hull, outward triangles. */
typedef struct sim_hull {
    int vertex_count;
    double *vertices; /* [vertex_count][3], world, m */
    int triangle_count;
    int *triangles;   /* [triangle_count][3] */
    double volume;    /* m^3 */
} sim_hull;

typedef struct sim_hulls {
    int count;
    sim_hull *hull; /* [count] */
} sim_hulls;

/* The pieces of mesh (above); tree: the mesh's query tree (hands_bvh_build), or NULL: built for
 * a concave mesh's inside tests. HANDS_ERR_BAD_MESH when the mesh spans no volume,
 * HANDS_ERR_NO_MEMORY. *out is zeroed first and freed on failure. */
hands_status sim__decompose(const hands_mesh *mesh, const hands_bvh *tree, int max_hulls, double concavity,
                            sim_hulls *out, hands_error *err);

/* Frees the pieces and zeroes *h; NULL is a no-op. */
void sim__hulls_free(sim_hulls *h);

#endif
