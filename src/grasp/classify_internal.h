/* Internal: the classifier's work space and stages, shared by classify.c and fit_parts.c. */
#ifndef HANDS_SRC_GRASP_CLASSIFY_INTERNAL_H
#define HANDS_SRC_GRASP_CLASSIFY_INTERNAL_H

#include "grasp/fit.h"
#include "hands/classify.h"

#define CLS_SURFACE_MAX 1024 /* points the torus fit covers (a uniform subset of the surface) */
#define CLS_HULL_MAX 1500    /* more hull candidates than this are fitted as they are, no qhull */
#define CLS_SAMPLE_MAX 1024  /* cells the maximum-IoU search counts (a uniform subset of the solid) */

/* Every buffer of one classification, allocated once per call (cap points / cells). */
typedef struct cls_work {
    hands__voxels vox;   /* the object's solid */
    bool used_hull;      /* the mesh was open: vox is its convex hull's solid */
    int cap;             /* capacity of pts, hull, scratch / 6 */
    v3 *pts;             /* input points of a cloud */
    v3 *hull;            /* their hull vertices */
    v3 *surface;         /* [CLS_SURFACE_MAX] points for the torus */
    double *scratch;     /* [6 cap] */
    double *sample;      /* [CLS_SAMPLE_MAX][3] subset of the solid's cells */
    unsigned char *member; /* [grid cells] */
    unsigned char *fill;   /* [grid cells]: the solid with its cavities filled (cls__fill_lines) */
    int *label, *queue;    /* [grid cells] */
    int *lines;            /* [2 (nx ny + nx nz + ny nz)]: per grid line the first and last member */
    unsigned char *env;    /* [grid cells]: the outer envelope of the set last passed to cls__envelope */
    int ecount;            /* its cells */
    int *env_scratch;      /* [hands__envelope_scratch] */
} cls_work;

/* Fits of every type to one solid. */
typedef struct cls_result {
    hands_primitive fits[HANDS_PRIMITIVE_COUNT];
    double scores[HANDS_PRIMITIVE_COUNT];
    double torus_arc; /* angular extent of fits[torus]: an arc when it scores better than the ring */
    int best;
    fit_cloud cloud; /* kept for fits in a forced pose */
} cls_result;

/* Share of a hole's cells (in a slice of the grid) that may see out on its closed side (see
 * hands__envelope): small openings, such as a flower pot's drain hole, do not keep a cavity
 * open; the see-through share of a torus's hole is ((R - r) / R)^2 or more. */
#define CLS_ENVELOPE_OPEN_MAX 0.05

/* The outer envelope of the cells with occ[] != 0 (hands__envelope) into w->env, w->ecount. */
void cls__envelope(cls_work *w, const unsigned char *occ);

/* w->env as a set of cells. */
fit_cells cls__envelope_cells(const cls_work *w);

/* IoU of p with a solid given as cell centres [n][3] of cell volume dv. */
double cls__iou(const hands_primitive *p, const double *cells, int n, double dv);

/* IoU of p (the torus arc (p, arc) when p is a torus and 0 < arc < 2 pi) with the cells of s. */
double cls__iou_cells(const hands_primitive *p, double arc, const fit_cells *s);

/* Fits every type around the points hp[nhp] (the convex types: only their hull matters) and
 * sp[nsp] (the torus), grown by `grow`, and scores them on the cells of s, the set's outer
 * envelope. The principal axes come from the cells. The torus is the better
 * of the whole ring and the torus arc around sp (r->torus_arc its extent, 2 pi for the ring). With best_only, a type
 * whose volume alone bounds its IoU below the best found (IoU <= min(V, V') / max(V, V')) is
 * not counted (its score is -1); r->best is right either way. Uses w->hull, surface,
 * scratch. */
hands_status cls__fit_all(cls_work *w, const fit_cells *s, const v3 *hp, int nhp, const v3 *sp, int nsp, double grow,
                          bool best_only, cls_result *r, hands_error *err);

/* Fills out's primitive, iou, fits, scores, forced and centroid from r and o's override. */
hands_status cls__apply_override(cls_work *w, const hands_classify_options *o, cls_result *r, hands_classification *out,
                                 hands_error *err);

/* Segments a one-piece solid into parts (or reports the whole as its one part). */
hands_status cls__parts(cls_work *w, const hands_classify_options *o, hands_classification *out, hands_error *err);

/* Marks in fill[] the solid cells of v and the cells between two solid cells on a grid line
 * along z, then y, then x: all of them lie in the convex hull of the solid (a cup's cavity and
 * the hole of its handle fill). */
void cls__fill_lines(const hands__voxels *v, unsigned char *fill);

/* Inserts a part keeping out->parts sorted by volume, largest first (the smallest drops out
 * when full). */
void cls__insert_part(hands_classification *out, const hands_classify_part *part);

#endif
