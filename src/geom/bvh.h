/* Internal: layout of the triangle BVH, shared by the builder and the queries. */
#ifndef HANDS_SRC_GEOM_BVH_H
#define HANDS_SRC_GEOM_BVH_H

#include <stdint.h>

#include "core/vecmath.h"
#include "hands/query.h"

/* A node of the binary SAH tree the BVH is built from (bvh_sah.c), 64 bytes. Bounds are floats
 * rounded outward, so they always contain the exact triangles. count > 0: a leaf over triangles
 * [first, first + count) of hands_bvh.tri; count == 0: an inner node whose children are nodes
 * first and first + 1.
 * The oriented box: the parallelepiped { c + sum_k y_k a_k : |y_k| <= e[k] } holding all the
 * node's triangles, with c the centre of the axis-aligned box (hands__bvh_node_centre) and
 * a_k = ax[k] / 32767 (hands__bvh_axis): a_2 is the triangles' area-weighted mean normal, a_0
 * and a_1 run across it. Quantised axes are only nearly orthonormal, so the builder solves the
 * extents exactly for them. Thin where the surface is nearly flat, which the axis-aligned box
 * is not when the surface is tilted. e[0] = +inf: none (nodes over many triangles). */
typedef struct hands__bvh_node {
    float lo[3];
    int32_t first;
    float hi[3];
    int32_t count;
    int16_t ax[3][3];
    int16_t pad;
    float e[3];
} hands__bvh_node;

#define HANDS__BVH_AXIS_SCALE (1.0 / 32767.0)

/* Nodes over more triangles than this get no oriented box (and the build stays O(n log n)
 * with a small constant). */
#define HANDS__BVH_OBB_MAX 64

static inline v3 hands__bvh_axis(const hands__bvh_node *n, int k)
{
    return v3_make(n->ax[k][0] * HANDS__BVH_AXIS_SCALE, n->ax[k][1] * HANDS__BVH_AXIS_SCALE,
                   n->ax[k][2] * HANDS__BVH_AXIS_SCALE);
}

#define HANDS__BVH_WIDTH 4

/* The tree the queries walk is 4-wide: blocks of four children, block 0 the root's. A block
 * holds a binary node's grandchildren (or a child when that is a leaf), so one visit covers two
 * binary levels. It stores its four children lane by lane (structure of arrays, 320 bytes,
 * 64-byte aligned) so that the four bounds are computed at once in SIMD float arithmetic.
 * Lane j: axis-aligned box lo/hi; oriented box with axes ax[3k + 0..2][j] (axis k) and half
 * extents e[k][j] about the box centre (for big nodes the axes are x, y, z and e the half
 * sizes: the box itself); count[j] > 0: a leaf over triangles [first, first + count) of
 * hands_bvh.tri, count[j] == 0: an inner child whose block is first[j], count[j] < 0: empty,
 * with a point box far away (1e18 m) and zero extents, so that its bounds come out huge and
 * finite (no NaN, no special case). */
typedef struct hands__bvh_block {
    float lo[3][HANDS__BVH_WIDTH];
    float hi[3][HANDS__BVH_WIDTH];
    float ax[9][HANDS__BVH_WIDTH];
    float e[3][HANDS__BVH_WIDTH];
    int32_t first[HANDS__BVH_WIDTH];
    int32_t count[HANDS__BVH_WIDTH];
} hands__bvh_block;

#define HANDS__BVH_EMPTY_AT 1e18f

/* A child is addressed as slot = 4 * block + lane. */
static inline int hands__slot_block(int slot) { return slot / HANDS__BVH_WIDTH; }
static inline int hands__slot_lane(int slot) { return slot % HANDS__BVH_WIDTH; }

/* The deepest binary tree the builder makes (the 4-wide one is half as deep); traversal stacks
 * are sized from it. */
#define HANDS__BVH_MAX_DEPTH 96

/* Traversal stack entries: a block visit pushes at most HANDS__BVH_WIDTH and pops one, along
 * at most HANDS__BVH_MAX_DEPTH / 2 + 1 blocks. */
#define HANDS__BVH_STACK ((HANDS__BVH_WIDTH - 1) * (HANDS__BVH_MAX_DEPTH / 2 + 2) + 1)

struct hands_bvh {
    int triangle_count;
    int block_count;
    int slot_count; /* non-empty slots */
    int leaf_count;
    int depth;      /* of the 4-wide tree: blocks on the longest root-to-leaf path, minus one */
    hands__bvh_block *blocks; /* [block_count] */
    double scale;   /* largest coordinate magnitude of the triangles (m), for bound margins */
    double (*tri)[9]; /* [triangle_count] vertices a, b, c (m), in leaf order */
    int *tri_id;      /* [triangle_count] source-mesh triangle index, in leaf order */
    bool solid;
    double volume;   /* signed, m^3 */
    double outward;  /* +1 when the winding's normals point out of the solid, -1 when in */
    v3 lo, hi;
    size_t bytes;
};

/* Vertices and query points lie closer than this to the origin (m): the bounds are computed in
 * float, and the squares of their distances must stay finite there. */
#define HANDS__BVH_MAX_COORD 1e15

/* Whether every coordinate of p is below HANDS__BVH_MAX_COORD in magnitude (false for NaN). */
static inline bool hands__bvh_in_range(v3 p)
{
    return fabs(p.x) < HANDS__BVH_MAX_COORD && fabs(p.y) < HANDS__BVH_MAX_COORD && fabs(p.z) < HANDS__BVH_MAX_COORD;
}

/* Centre and half extents of a node's box, in double, the same way for builder and queries. */
static inline void hands__bvh_node_centre(const hands__bvh_node *n, v3 *c, v3 *h)
{
    *h = v3_make(0.5 * ((double)n->hi[0] - (double)n->lo[0]), 0.5 * ((double)n->hi[1] - (double)n->lo[1]),
                 0.5 * ((double)n->hi[2] - (double)n->lo[2]));
    *c = v3_make((double)n->lo[0] + h->x, (double)n->lo[1] + h->y, (double)n->lo[2] + h->z);
}

static inline v3 hands__bvh_vertex(const hands_bvh *bvh, int i, int k)
{
    const double *t = bvh->tri[i] + 3 * k;
    return v3_make(t[0], t[1], t[2]);
}

/* Unit normal of leaf-order triangle i by its winding (z axis for zero area). */
static inline v3 hands__bvh_face_normal(const hands_bvh *bvh, int i)
{
    v3 a = hands__bvh_vertex(bvh, i, 0), b = hands__bvh_vertex(bvh, i, 1), c = hands__bvh_vertex(bvh, i, 2);
    return v3_normalize_or(v3_cross(v3_sub(b, a), v3_sub(c, a)), v3_make(0, 0, 1));
}

/* ---- traversals (query.c, ray.c), used by the public queries and by capsule.c ---- */

/* A closest pair between a query (point or segment) and the surface. */
typedef struct hands__closest {
    double d2;  /* squared distance */
    double s;   /* segment parameter of the query point (0 for a point query) */
    v3 q;       /* surface point */
    int tri;    /* leaf-order triangle index, -1 when none */
    int feature; /* HANDS__TRI_* */
} hands__closest;

/* Exact closest surface point to p among those nearer than sqrt(bound2) (INFINITY: all);
 * out->tri = -1 when there is none. */
void hands__bvh_closest_point(const hands_bvh *bvh, v3 p, double bound2, hands__closest *out);

/* Exact closest pair between segment p0-p1 and the surface. */
void hands__bvh_closest_segment(const hands_bvh *bvh, v3 p0, v3 p1, hands__closest *out);

/* Parameters t in [0, 1] (sorted ascending) where segment p0-p1 crosses the surface, at most
 * max of them (the smallest), with their leaf-order triangles; returns how many were kept. */
int hands__bvh_crossings(const hands_bvh *bvh, v3 p0, v3 p1, double *t, int *tri, int max);

/* Whether p is inside, by ray parity (see hands_mesh_contains). */
bool hands__bvh_contains(const hands_bvh *bvh, v3 p);

/* Whether the query point at the closest pair c (distance > 0) is inside a solid mesh: the
 * side of the face when the closest point is inside a face, else ray parity from p. */
bool hands__bvh_inside_at(const hands_bvh *bvh, v3 p, const hands__closest *c);

#endif
