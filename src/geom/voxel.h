/* Internal: solid occupancy of a closed triangle mesh on a regular grid, and the outer
 * envelope of a set of cells (hands__envelope, below).
 *
 * A cell is solid when its centre lies inside the mesh. Each column of cells (fixed x, y) is
 * decided by one ray along +z: the ray's crossings with the triangles above that column are
 * sorted and paired (even-odd rule). Triangles are bucketed by their xy footprint, so a column
 * only tests the triangles over it. The rays are jittered by a thousandth of a cell and edge
 * ties are broken by a canonical edge orientation, so a ray never counts a shared edge twice
 * or not at all, also on meshes whose seam vertices are duplicated rather than shared. The
 * parity is taken per sub-mesh (hands_mesh.parts) and the results are joined, so parts that
 * run into each other give their union. */
#ifndef HANDS_SRC_GEOM_VOXEL_H
#define HANDS_SRC_GEOM_VOXEL_H

#include <stddef.h>

#include "hands/mesh.h"

typedef struct hands__voxels {
    int n[3];              /* cells along world x, y, z (each >= 3: one empty cell pads every side) */
    hands_vec3 origin;     /* world position of the minimum corner of cell (0, 0, 0), metres */
    double cell;           /* edge length of the cubic cells, metres */
    unsigned char *solid;  /* [n[2]][n[1]][n[0]]: cell (i, j, k) at (k * n[1] + j) * n[0] + i; 1 = solid */
    int solid_count;       /* number of solid cells */
    double *centres;       /* [solid_count][3]: world centres of the solid cells, in index order */
    int *index;            /* [solid_count]: linear cell index of each solid cell */
    int odd_columns;       /* columns with an odd number of crossings (the mesh is open there);
                              their last crossing was ignored */
    int hit_columns;       /* columns with at least one crossing */
} hands__voxels;

/* Voxelizes triangles [first, first + count) of mesh on a grid whose cell is the longest side
 * of those triangles' bounding box divided by max_cells (4..1024). *out is filled (free with
 * hands__voxels_free, also after a failure). Fails on bad arguments, an empty triangle range or
 * no memory; a flat mesh gives solid_count 0 without failing. */
hands_status hands__voxelize(const hands_mesh *mesh, int first, int count, int max_cells,
                             hands__voxels *out, hands_error *err);

/* The outer envelope of a set of cells: the set with the cavities that open to the outside
 * filled, the shape a hand closes around (a cup's inside fills, the hole of a handle loop does
 * not).
 *
 * The rule, along each of the three axes a: every slice of the grid across a (cells of equal
 * index along a) is split into 4-connected pieces of empty cells; a piece that reaches the
 * border of the set's bounding box lies outside the set in that slice, any other piece is a
 * hole of the slice. A hole fills when it is closed on one side along a: at most open_max of
 * its cells see out along -a (no set cell below them on their grid line along a), or at most
 * open_max of them see out along +a. The envelope is the set and every hole filled across
 * any of the three axes, all judged on the set itself (one pass, independent of the axis
 * order). So: a cup or a box without its lid (open along +z) fills, slice by slice across z;
 * a closed shell fills (its holes are closed on both sides); the hole of a ring, a torus or a
 * handle stays empty (its cells see out both ways) and so do a torus's concave grooves beside
 * the hole (their slices' holes include the see-through cells over the hole); a set without
 * holes in any slice (a solid, a trough open at its ends) is unchanged. The set's 8-connected
 * walls close a hole (empty cells only join through faces), so a wall one cell thick and
 * stepping diagonally does not leak.
 *
 * occ and env are n[0] x n[1] x n[2] bytes indexed as hands__voxel_index (1 = in the set); env
 * must not alias occ. scratch holds hands__envelope_scratch(n) ints. Returns the number of
 * cells in env. Allocates nothing; the cost is a few passes over the set's bounding box per
 * axis. */
int hands__envelope(const int n[3], const unsigned char *occ, double open_max, unsigned char *env, int *scratch);

/* Ints of scratch hands__envelope needs on a grid of n cells (four times its largest slice). */
size_t hands__envelope_scratch(const int n[3]);

/* Frees the arrays of v and zeroes it; NULL is a no-op. */
void hands__voxels_free(hands__voxels *v);

/* Linear index of cell (i, j, k); no bounds check. */
static inline int hands__voxel_index(const hands__voxels *v, int i, int j, int k)
{
    return (k * v->n[1] + j) * v->n[0] + i;
}

#endif
