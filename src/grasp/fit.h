/* Internal: the pieces of the classifier (classify.c).
 *   fit_hull.c       convex hull (qhull behind a cheap exact filter)
 *   fit_points.c     2-D hull, minimal enclosing circle and sphere, principal axes
 *   fit_primitive.c  least-volume circumscribing fit of each type, rotation refinement, torus
 *                    arcs, counting the cells of a grid set inside a primitive
 *   fit_parts.c      maximum-IoU fit and the connected pieces outside it (and, through
 *                    classify_internal.h, the parts of an object)
 * Points are world coordinates in metres. Nothing here allocates except where it says so. */
#ifndef HANDS_SRC_GRASP_FIT_H
#define HANDS_SRC_GRASP_FIT_H

#include <stdbool.h>

#include "core/vecmath.h"
#include "geom/voxel.h"
#include "hands/primitive.h"

/* ---- fit_hull.c, fit_points.c ---- */

/* Vertices of the convex hull of pts[n] (qhull), written to hull[] (capacity n); returns their
 * count, or -1 when the points span no volume or qhull fails (message in err). When tri is not
 * NULL it also returns the hull's triangles, outward, as indices into hull[] in a new array
 * *tri (free()) of *ntri triangles. */
int fit__hull(const v3 *pts, int n, v3 *hull, int **tri, int *ntri, hands_error *err);

/* Convex hull of the 2-D points xy[n] (sorted in place) into out[2 n], counter-clockwise;
 * returns the vertex count. The point farthest from any query point is a hull vertex, which
 * is what lets the cone and torus fits test a few dozen points instead of all. */
int fit__hull2d(double *xy, int n, double *out);

/* Points whose circumscribing primitives are those of pts[n], into out (capacity n), for the
 * fits: the hull vertices in random order, or, when more than max_hull candidates survive the
 * cheap exact filter (the points outside the polytope of 48 directional extremes), those
 * candidates with the extremes first and the rest in random order (qhull would cost more than
 * it saves). Returns the count, or -1 when the points span no volume (message in err). */
int fit__extreme_points(const v3 *pts, int n, v3 *out, int max_hull, hands_error *err);

/* Smallest circle containing xy[n] (Welzl's algorithm in its iterative form; expected linear
 * time when the points come in random order). Returns the radius, centre in *cx, *cy. */
double fit__min_circle(const double *xy, int n, double *cx, double *cy);

/* Smallest sphere containing p[n]; returns the radius, centre in *c. */
double fit__min_sphere(const v3 *p, int n, v3 *c);

/* Principal axes of a cloud: mean in *mean, eigenvalues of the covariance ascending in ev[3],
 * the eigenvectors as the columns of *axes (a proper rotation). Fails (false) when n < 1. */
bool fit__principal_axes(const double *pts, int n, v3 *mean, double ev[3], m3 *axes);

/* In-place Fisher-Yates shuffle of n items of `size` bytes with a fixed seed (deterministic). */
void fit__shuffle(void *items, int n, int size, unsigned long long seed);

/* ---- fit_primitive.c ---- */

/* What the circumscribing fits work on: all buffers are allocated once by the caller. */
typedef struct fit_cloud {
    const v3 *hull; /* points to circumscribe (hull vertices, random order) */
    int n;
    const v3 *surface; /* points to circumscribe with the (non-convex) torus */
    int ns;
    v3 centroid;   /* centre of the solid's volume */
    m3 axes;       /* principal axes (columns), eigenvalues ascending */
    double ev[3];
    double grow;   /* metres added around every fit (half a cell for voxel-centre clouds) */
    double *scratch; /* at least 6 * max(n, ns) doubles */
} fit_cloud;

/* The least-volume circumscribing primitive of `type` for the cloud: orientation from the
 * principal axes, refined by local search. Returns its volume (m^3). */
double fit__circumscribe(const fit_cloud *c, hands_primitive_type type, hands_primitive *out);

/* The least-volume circumscribing primitive of `type` with the fixed orientation rot (the
 * axial types' symmetry axis is its local z): only position and attributes are fitted. */
double fit__circumscribe_oriented(const fit_cloud *c, hands_primitive_type type, hands_quat rot,
                                  hands_primitive *out);

/* The least-volume primitive of `type` in the fixed pose `pose` (its local frame) containing
 * the cloud: only the attributes are fitted. Returns its volume. */
double fit__circumscribe_in_pose(const fit_cloud *c, hands_primitive_type type, hands_transform pose,
                                 hands_primitive *out);

/* ---- inside tests with the pose inverted once ---- */

typedef struct fit_prep {
    hands_primitive_type type;
    double d[3];
    m3 rt;  /* world -> local rotation */
    v3 pos; /* origin of the local frame in the world */
} fit_prep;

fit_prep fit__prep(const hands_primitive *p);

/* Whether the point q, in the primitive's local frame, lies inside it. */
static inline bool fit__inside_local(const fit_prep *f, v3 q)
{
    const double *d = f->d;
    double rho2 = q.x * q.x + q.y * q.y;
    switch (f->type) {
    case HANDS_PRIMITIVE_BLOCK:
        return fabs(q.x) <= 0.5 * d[0] && fabs(q.y) <= 0.5 * d[1] && fabs(q.z) <= 0.5 * d[2];
    case HANDS_PRIMITIVE_SPHERE: return rho2 + q.z * q.z <= d[0] * d[0];
    case HANDS_PRIMITIVE_CYLINDER: return rho2 <= d[0] * d[0] && fabs(q.z) <= 0.5 * d[1];
    case HANDS_PRIMITIVE_CONE: {
        if (fabs(q.z) > 0.5 * d[1])
            return false;
        double rz = d[0] * (0.5 - q.z / d[1]);
        return rho2 <= rz * rz;
    }
    default: {
        double ring = sqrt(rho2) - d[0];
        return ring * ring + q.z * q.z <= d[1] * d[1];
    }
    }
}

static inline bool fit__inside(const fit_prep *f, const double *w)
{
    return fit__inside_local(f, m3_apply(&f->rt, v3_make(w[0] - f->pos.x, w[1] - f->pos.y, w[2] - f->pos.z)));
}

/* Count of pts[n] (rows of 3 doubles, `stride` doubles apart) inside p. */
int fit__count_inside(const hands_primitive *p, const double *pts, int n, int stride);

/* ---- torus arcs (fit_primitive.c) ----
 * A torus arc is the torus p (R = dims[0], r = dims[1]) cut to the points within arc / 2 of
 * its local +x axis, turning about local z: arc in (0, 2 pi], 2 pi the whole torus. */

/* The least-volume torus arc around the cloud's surface points (a handle's C): for an
 * orientation (local z the ring's axis), the ring's centre is the geometric circle of the
 * points projected on the ring plane (from the algebraic, Kasa, circle by Gauss-Newton
 * steps), R and r the least-volume torus about it (as the torus fit), the arc the smallest
 * angle covering the points (2 pi less the largest gap between their angles about the centre;
 * a gap narrower than the tube's diameter closes). Points all round the axis of `start` (no
 * such gap) are no arc: `start` is returned at once.
 * The orientation: the best of `start`'s and the three principal axes, then a local search
 * over tilts. Grown like the torus (tube by c->grow, the arc by c->grow / R at each end).
 * `start` is a whole torus around the same cloud (grown alike): when no arc is smaller, it is
 * the answer, with arc 2 pi. Returns the arc's volume, pi R r^2 arc; *arc its extent. */
double fit__circumscribe_torus_arc(const fit_cloud *c, const hands_primitive *start, hands_primitive *out, double *arc);

/* Count of pts[n] (rows of 3 doubles, `stride` doubles apart) inside the torus arc (p, arc). */
int fit__count_inside_arc(const hands_primitive *p, double arc, const double *pts, int n, int stride);

/* ---- sets of grid cells ---- */

/* The cells of a grid with mask[] = 1 (0 or 1 bytes, indexed as hands__voxel_index). */
typedef struct fit_cells {
    const unsigned char *mask;
    int count;         /* cells with mask 1 */
    int n[3];          /* the grid's cells along x, y, z */
    v3 origin;         /* world position of the minimum corner of cell (0, 0, 0), metres */
    double cell;       /* edge, metres */
} fit_cells;

/* Count of the cells of s whose centre lies inside p; for a torus with 0 < arc < 2 pi, inside
 * the torus arc (p, arc) (any other arc: the whole torus; arc is ignored for other types). Along each row of the grid the local
 * coordinates step by a constant: no rotation per cell. */
int fit__count_inside_cells(const hands_primitive *p, double arc, const fit_cells *s);

/* Principal axes of the centres of the cells of s, as fit__principal_axes; false when empty. */
bool fit__principal_axes_cells(const fit_cells *s, v3 *mean, double ev[3], m3 *axes);

/* ---- fit_parts.c ---- */

/* The primitive of `type` of greatest IoU with a solid, starting from `start` (pattern search
 * over attributes, position and rotation). The solid is sample[ns] (rows of 3 doubles, a
 * uniform subset of its cells in random order: the coarse steps use a prefix) standing for
 * volume `volume`. Returns the IoU estimate. */
double fit__max_iou(hands_primitive_type type, const hands_primitive *start, const double *sample, int ns,
                    double volume, double size, hands_primitive *out);

/* Labels the 6-connected pieces of the cells with member[cell] != 0 of grid v: label[cell] is
 * 0 outside them, else 1..count; sizes[k-1] is the cell count of piece k (capacity max_pieces,
 * bigger pieces beyond it are merged into the last). queue holds n[0]*n[1]*n[2] ints. Returns
 * the count of pieces. */
int fit__components(const hands__voxels *v, const unsigned char *member, int *label, int *queue, int *sizes,
                    int max_pieces);

#endif
