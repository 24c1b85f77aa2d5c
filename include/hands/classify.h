/* HANDS classification: which primitive an object is, with what attributes and pose (paper 4.3).
 *
 * The solid: the mesh is voxelized (a cell is solid when its centre is inside; even-odd rays
 * per sub-mesh, the sub-meshes joined); an open mesh (many rays with an odd crossing count)
 * is replaced by its convex hull, and the result says so.
 *
 * Fitting: each of the five types is fitted so that it circumscribes the object with the least
 * volume. Orientation starts from the principal axes of the outer envelope (below: the
 * eigenvectors of the covariance of its cells) and is refined by a local search over small
 * rotations with a shrinking step; the axial types start from each principal axis (the cone both ways, and the
 * diagonals between the axes when two moments are nearly equal). For a given orientation the
 * convex types need only the hull vertices (qhull): block = extents; sphere = smallest
 * enclosing sphere; cylinder = smallest enclosing circle of the projection (Welzl) and the
 * axial extent; cone = base at the axial extreme, a 1-D search over the height. The torus,
 * which is not convex, covers a uniform subset of up to 1024 mesh vertices: a 1-D search of
 * 2 pi^2 R r^2 over R with the tube radius r reaching every point. Where those points leave a
 * gap round the ring (a handle's C), a torus arc is fitted too, and the torus is the better of
 * the two (hands_classify_part.arc gives an arc's extent).
 *
 * The outer envelope: what a hand closes around is not the solid but its outside, so the
 * fits are scored against the solid with the cavities that open to the outside filled: a
 * cup's or a bowl's inside, a box without its lid, a closed shell's hollow. Across each grid
 * axis, every slice of cells is split into connected pieces of empty cells; a piece enclosed
 * by the solid in its slice (a hole of the slice) fills when it is closed on one side along
 * that axis (at most 5 % of its cells see out below it, or at most 5 % above it). So a cup
 * standing on its base fills (its slices across z are rings over a floor), while the hole of a
 * handle loop or a torus stays empty (its cells see out both ways: a finger goes through).
 * Details and the cases in docs/classify.md.
 *
 * Scoring: the intersection over union (IoU) of the envelope and the primitive on the voxel
 * grid (|A and B| = the envelope's cells whose centre lies in the primitive; |A or B| =
 * V_envelope + V_primitive - |A and B|); for a circumscribing primitive that is V_envelope /
 * V_primitive, so the best type is the one of least circumscribing volume relative to its fit.
 * The type with the highest IoU is chosen; every type's fit and IoU are reported.
 *
 * Parts (a mug's body and handle): the file's sub-meshes when it has several and each is a
 * closed surface of its own (a cube split by material is one piece); otherwise, when
 * the whole fits poorly (IoU below segment_below_iou), a segmentation: on the solid with its
 * cavities filled (cells between two solid cells on a grid line), the primitive of greatest
 * IoU (a pattern search from the three best circumscribing fits; not circumscribing, so it can
 * leave a handle out); the filled cells outside it split into 6-connected pieces; a piece
 * whose real solid holds more than part_min_fraction of the volume is a part, the rest of the
 * solid is the body (the best match is grown by a cell first, so that the body's outermost
 * layer of cells stays with it). Each part is classified like the whole, from its cells and on
 * its own envelope (the body's: the whole's without the other parts' pieces), so a handle comes
 * out as a torus arc (open where it meets the body). When a part holds
 * at least half the volume and fits better than the whole, it is the object's body and the
 * chosen primitive is that part's (a mug is its body's cylinder), unless something is forced;
 * the scores stay the whole's.
 *
 * All lengths metres, world frame of the mesh (Z up), volumes m^3. The classifier reads the
 * mesh only, allocates its buffers once per call and keeps no state between calls, so calls
 * may run in parallel. */
#ifndef HANDS_CLASSIFY_H
#define HANDS_CLASSIFY_H

#include <stdbool.h>

#include "hands/core.h"
#include "hands/mesh.h"
#include "hands/primitive.h"
#include "hands/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HANDS_CLASSIFY_MAX_PARTS 8

typedef struct hands_classify_options {
    int grid_cells;            /* voxel cells along the longest side of the object's box (8..512);
                                  default 64 */
    bool segment;              /* find parts of a one-piece mesh; default true */
    double segment_below_iou;  /* segment only when the best IoU of the whole is below this, in
                                  [0, 1]; default 0.9 (a well-fitting object is one part) */
    double part_min_fraction;  /* a piece is a part when it holds more than this share of the
                                  object's volume, in (0, 1); default 0.04 (the sample mug's
                                  handle holds 5 to 6 %) */
    hands_scene_classify override; /* forced type, attributes and/or pose (scene.h); default
                                      nothing forced. Attributes need a forced type. With a
                                      forced pose the attributes are fitted in that pose;
                                      without a forced type every type is fitted in it and the
                                      best is chosen. */
    bool pose_position_only;       /* with override.force_pose: only its position is forced, each
                                      type keeps its fitted orientation; default false */
    bool pose_orientation_only;    /* with override.force_pose: only its orientation is forced
                                      (local z is the axial types' axis), the position is fitted;
                                      default false */
} hands_classify_options;

/* The defaults above. */
hands_classify_options hands_classify_options_defaults(void);

/* One part of an object. */
typedef struct hands_classify_part {
    hands_primitive primitive; /* best circumscribing primitive of the part, world frame (a
                                  torus: the ring of the arc below) */
    double iou;                /* IoU of the part's outer envelope and that primitive, in [0, 1] */
    double volume;             /* m^3 of the part's solid (voxel count times cell volume) */
    double volume_fraction;    /* volume / the whole object's volume, in (0, 1] */
    int triangle_first;        /* for a sub-mesh part: its triangle range; else -1, 0 */
    int triangle_count;
    double arc;                /* a torus part: the angular extent of its ring in radians, in
                                  (0, 2 pi]: the part of the torus within arc / 2 of its local
                                  +x axis, turning about local z (2 pi = the whole torus; the
                                  IoU and the fit are those of the arc); 0 for other types */
} hands_classify_part;

typedef struct hands_classification {
    hands_primitive primitive;                   /* the chosen (or forced) primitive */
    double iou;                                  /* its IoU with the object's outer envelope */
    double arc;                                  /* a torus: its angular extent (as in
                                                    hands_classify_part); 0 for other types */
    hands_primitive fits[HANDS_PRIMITIVE_COUNT]; /* each type's circumscribing fit, by type */
    double scores[HANDS_PRIMITIVE_COUNT];        /* IoU of each fit, by type */
    double torus_arc;                            /* angular extent of fits[torus] (as in
                                                    hands_classify_part): the torus fit is the
                                                    better of a whole ring and a torus arc */
    bool forced;                                 /* some of the primitive came from the override */
    double volume;                               /* m^3 of the object's solid on the grid (cell
                                                    count times cell volume) */
    double envelope_volume;                      /* m^3 of its outer envelope on the grid (the
                                                    solid with its open cavities filled) */
    hands_vec3 centroid;                         /* centre of the solid's volume (not of the
                                                    envelope), metres */
    double cell;                                 /* voxel edge used, metres */
    bool used_hull;                              /* the mesh was open, so its convex hull was used
                                                    as the solid */
    int part_count;                              /* >= 1: the whole is its one part when it is not
                                                    segmented or no piece is large enough */
    hands_classify_part parts[HANDS_CLASSIFY_MAX_PARTS]; /* largest first */
} hands_classification;

/* Classifies the object mesh (metres, world frame). opts NULL means the defaults. Fails with
 * HANDS_ERR_INVALID_ARGUMENT on bad options or override (message names the field), with
 * HANDS_ERR_BAD_MESH when the mesh has no triangles or encloses no volume (flat, a point). */
hands_status hands_classify(const hands_mesh *mesh, const hands_classify_options *opts,
                            hands_classification *out, hands_error *err);

/* IoU of a primitive with the outer envelope of a closed mesh, measured on a voxel grid of
 * grid_cells along the longest side (as the classifier does): |A and B| is the envelope's cells
 * whose centre lies in the primitive, |A or B| = V_envelope + V_primitive - |A and B|. For a
 * mesh without open cavities (any convex one, a torus) the envelope is the solid. */
hands_status hands_classify_iou(const hands_mesh *mesh, const hands_primitive *primitive,
                                int grid_cells, double *iou, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
