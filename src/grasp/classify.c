/* Classification of an object mesh as a primitive (see hands/classify.h for the method).
 * This file runs the pipeline: voxelize, fit every type, score, override, parts. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "grasp/classify_internal.h"

#define OPEN_MESH_FRACTION 0.02 /* more odd columns than this: the mesh is open, use its hull */
#define BODY_FRACTION 0.5       /* a part holding this share of the volume is the object's body */

hands_classify_options hands_classify_options_defaults(void)
{
    hands_classify_options o;
    memset(&o, 0, sizeof o);
    o.grid_cells = 64;
    o.segment = true;
    o.segment_below_iou = 0.9;
    o.part_min_fraction = 0.04;
    o.override.pose = hands_transform_identity();
    return o;
}

static hands_status check_options(const hands_classify_options *o, hands_error *err)
{
    if (o->grid_cells < 8 || o->grid_cells > 512)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "classify: grid_cells must be in [8, 512], got %d",
                           o->grid_cells);
    if (!(o->segment_below_iou >= 0 && o->segment_below_iou <= 1))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "classify: segment_below_iou must be in [0, 1], got %g",
                           o->segment_below_iou);
    if (!(o->part_min_fraction > 0 && o->part_min_fraction < 1))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "classify: part_min_fraction must be in (0, 1), got %g",
                           o->part_min_fraction);
    if (o->pose_position_only && o->pose_orientation_only)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "classify: pose_position_only and pose_orientation_only "
                                                            "exclude each other");
    const hands_scene_classify *k = &o->override;
    if (k->force_type && hands_primitive_type_name(k->type) == NULL)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "classify: override: unknown primitive type %d", (int)k->type);
    if (k->force_dims && !k->force_type)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "classify: override: attributes need a primitive type");
    if (k->force_dims) {
        hands_primitive p = {k->type, {k->dims[0], k->dims[1], k->dims[2]}, hands_transform_identity()};
        hands_status st = hands_primitive_validate(&p, err);
        if (st != HANDS_OK)
            return st;
    }
    if (k->force_pose) {
        quat q = k->pose.rot;
        double n = sqrt(quat_dot(q, q));
        if (!v3_isfinite(k->pose.pos) || !isfinite(n) || fabs(n - 1) > 1e-6)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                               "classify: override: the pose needs a finite position and a unit quaternion");
    }
    return HANDS_OK;
}

/* ---- fitting every type to one solid, scoring, the override ---- */

/* IoU from the cells inside (as volume), the set's volume and the primitive's. The cells of
 * a tight fit can count a little more volume than the primitive holds (an exact box: 1 %
 * more on the default grid), which would give more than 1: such a fit is exact, IoU 1. */
static double iou_of(double inter, double vo, double vp)
{
    double uni = vo + vp - inter, iou = uni > 0 ? inter / uni : 0;
    return iou < 1 ? iou : 1;
}

double cls__iou(const hands_primitive *p, const double *cells, int n, double dv)
{
    return iou_of(fit__count_inside(p, cells, n, 3) * dv, n * dv, hands_primitive_volume(p));
}

double cls__iou_cells(const hands_primitive *p, double arc, const fit_cells *s)
{
    double dv = s->cell * s->cell * s->cell, vp = hands_primitive_volume(p);
    if (p->type == HANDS_PRIMITIVE_TORUS && arc > 0 && arc < 2 * HANDS_PI)
        vp = HANDS_PI * p->dims[0] * p->dims[1] * p->dims[1] * arc;
    return iou_of(fit__count_inside_cells(p, arc, s) * dv, s->count * dv, vp);
}

/* A uniform subset of at most max of the points (every k-th). */
static int subsample(const v3 *p, int n, v3 *out, int max)
{
    int step = (n + max - 1) / max, m = 0;
    for (int i = 0; i < n && m < max; i += step)
        out[m++] = p[i];
    return m;
}

hands_status cls__fit_all(cls_work *w, const fit_cells *s, const v3 *hp, int nhp, const v3 *sp, int nsp, double grow,
                          bool best_only, cls_result *r, hands_error *err)
{
    fit_cloud *c = &r->cloud;
    memset(r, 0, sizeof *r);
    if (!fit__principal_axes_cells(s, &c->centroid, c->ev, &c->axes))
        return hands__fail(err, HANDS_ERR_BAD_MESH, "classify: the solid is empty");
    int nh = fit__extreme_points(hp, nhp, w->hull, CLS_HULL_MAX, err);
    if (nh < 0)
        return HANDS_ERR_BAD_MESH;
    c->hull = w->hull;
    c->n = nh;
    c->surface = w->surface;
    c->ns = subsample(sp, nsp, w->surface, CLS_SURFACE_MAX);
    fit__shuffle(w->surface, c->ns, (int)sizeof(v3), 0x5eed); /* any prefix is a uniform subset */
    c->grow = grow;
    c->scratch = w->scratch;
    double vo = s->count * pow(s->cell, 3), bound[HANDS_PRIMITIVE_COUNT];
    for (int t = 0; t < HANDS_PRIMITIVE_COUNT; t++) {
        double vp = fit__circumscribe(c, (hands_primitive_type)t, &r->fits[t]);
        bound[t] = vp > vo ? vo / vp : vp / vo; /* IoU <= min(V_o, V_p) / max(V_o, V_p) */
    }
    r->best = -1;
    for (int k = 0; k < HANDS_PRIMITIVE_COUNT; k++) { /* the highest bound first */
        int t = -1;
        for (int u = 0; u < HANDS_PRIMITIVE_COUNT; u++)
            if (bound[u] >= 0 && (t < 0 || bound[u] > bound[t]))
                t = u;
        double b = bound[t];
        bound[t] = -1;
        if (best_only && r->best >= 0 && b <= r->scores[r->best]) {
            r->scores[t] = -1; /* cannot win: not counted */
            continue;
        }
        r->scores[t] = cls__iou_cells(&r->fits[t], 2 * HANDS_PI, s);
        if (r->best < 0 || r->scores[t] > r->scores[r->best] || (r->scores[t] == r->scores[r->best] && t < r->best))
            r->best = t;
    }
    /* the torus may be an arc (a handle's C, open where it meets a body) */
    const int T = HANDS_PRIMITIVE_TORUS;
    r->torus_arc = 2 * HANDS_PI;
    hands_primitive ta;
    double arc, va = fit__circumscribe_torus_arc(c, &r->fits[T], &ta, &arc), b = va > vo ? vo / va : va / vo;
    double beat = best_only ? r->scores[r->best] : r->scores[T]; /* scores[T] is -1 when not counted */
    if (arc < 2 * HANDS_PI && b > beat) {
        double sa = cls__iou_cells(&ta, arc, s);
        if (sa > beat && sa > r->scores[T]) {
            r->fits[T] = ta, r->scores[T] = sa, r->torus_arc = arc;
            if (sa > r->scores[r->best])
                r->best = T;
        }
    }
    return HANDS_OK;
}

hands_status cls__apply_override(cls_work *w, const hands_classify_options *o, cls_result *r, hands_classification *out,
                                 hands_error *err)
{
    const hands_scene_classify *k = &o->override;
    (void)err;
    fit_cells cells = cls__envelope_cells(w); /* scored on the outer envelope */
    memcpy(out->fits, r->fits, sizeof r->fits);
    memcpy(out->scores, r->scores, sizeof r->scores);
    out->centroid = r->cloud.centroid;
    out->forced = k->force_type || k->force_dims || k->force_pose;
    out->torus_arc = r->torus_arc;
    hands_primitive chosen = r->fits[r->best];
    double arc = r->best == HANDS_PRIMITIVE_TORUS ? r->torus_arc : 0;
    if (k->force_pose) {
        double best = -1;
        for (int t = 0; t < HANDS_PRIMITIVE_COUNT; t++) {
            if (k->force_type && t != (int)k->type)
                continue;
            hands_primitive p;
            hands_transform pose = k->pose;
            if (o->pose_position_only) /* the type's own fitted orientation about the given centre */
                pose.rot = r->fits[t].pose.rot;
            if (o->pose_orientation_only)
                fit__circumscribe_oriented(&r->cloud, (hands_primitive_type)t, pose.rot, &p);
            else
                fit__circumscribe_in_pose(&r->cloud, (hands_primitive_type)t, pose, &p);
            double s = cls__iou_cells(&p, 2 * HANDS_PI, &cells);
            if (s > best)
                best = s, chosen = p;
        }
        arc = chosen.type == HANDS_PRIMITIVE_TORUS ? 2 * HANDS_PI : 0; /* a whole ring in a given pose */
    } else if (k->force_type) {
        chosen = r->fits[k->type];
        arc = k->type == HANDS_PRIMITIVE_TORUS ? r->torus_arc : 0;
    }
    if (k->force_dims) {
        arc = k->type == HANDS_PRIMITIVE_TORUS ? 2 * HANDS_PI : 0; /* the attributes given: a whole ring */
        chosen.type = k->type;
        memcpy(chosen.dims, k->dims, sizeof chosen.dims);
        if (hands_primitive_attribute_count(k->type) < 3)
            chosen.dims[2] = 0;
        if (k->type == HANDS_PRIMITIVE_SPHERE)
            chosen.dims[1] = 0;
    }
    out->primitive = chosen;
    out->arc = arc;
    out->iou = out->forced ? cls__iou_cells(&chosen, arc, &cells) : r->scores[r->best];
    return HANDS_OK;
}

/* ---- the work space: every buffer of one call, allocated once ---- */

void cls__work_free(cls_work *w)
{
    hands__voxels_free(&w->vox);
    free(w->pts);
    free(w->hull);
    free(w->surface);
    free(w->scratch);
    free(w->sample);
    free(w->member);
    free(w->label);
    free(w->queue);
    free(w->lines);
    free(w->fill);
    free(w->env);
    free(w->env_scratch);
    memset(w, 0, sizeof *w);
}

static hands_status work_alloc(cls_work *w, int vertex_count, hands_error *err)
{
    int cells = w->vox.n[0] * w->vox.n[1] * w->vox.n[2];
    /* pts holds up to two copies of the vertices (hull candidates, then all) */
    int cap = (2 * vertex_count > w->vox.solid_count ? 2 * vertex_count : w->vox.solid_count) + 8;
    w->cap = cap;
    w->pts = malloc(sizeof(v3) * (size_t)cap);
    w->hull = malloc(sizeof(v3) * (size_t)cap);
    w->surface = malloc(sizeof(v3) * CLS_SURFACE_MAX);
    w->scratch = malloc(sizeof(double) * 6 * (size_t)cap);
    w->sample = malloc(sizeof(double) * 3 * CLS_SAMPLE_MAX);
    w->member = malloc((size_t)cells);
    w->fill = malloc((size_t)cells);
    w->env = malloc((size_t)cells);
    w->env_scratch = malloc(sizeof(int) * hands__envelope_scratch(w->vox.n));
    w->label = malloc(sizeof(int) * (size_t)cells);
    w->queue = malloc(sizeof(int) * (size_t)cells);
    const int *n = w->vox.n;
    w->lines = malloc(sizeof(int) * 2 * (size_t)(n[0] * n[1] + n[0] * n[2] + n[1] * n[2]));
    if (!w->env || !w->env_scratch || !w->lines || !w->fill || !w->pts || !w->hull || !w->surface || !w->scratch ||
        !w->sample || !w->member || !w->label || !w->queue)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "classify: out of memory");
    return HANDS_OK;
}

void cls__envelope(cls_work *w, const unsigned char *occ)
{
    w->ecount = hands__envelope(w->vox.n, occ, CLS_ENVELOPE_OPEN_MAX, w->env, w->env_scratch);
}

fit_cells cls__envelope_cells(const cls_work *w)
{
    const hands__voxels *v = &w->vox;
    fit_cells s = {w->env, w->ecount, {v->n[0], v->n[1], v->n[2]}, v->origin, v->cell};
    return s;
}

/* Voxelizes the triangle range; an open mesh (many odd columns) is replaced by its hull. */
static hands_status solid_of(const hands_mesh *m, int first, int count, int grid, cls_work *w, hands_error *err)
{
    hands_status st = hands__voxelize(m, first, count, grid, &w->vox, err);
    if (st != HANDS_OK)
        return st;
    if (w->vox.solid_count > 0 && w->vox.odd_columns <= OPEN_MESH_FRACTION * w->vox.hit_columns)
        return HANDS_OK;
    /* the vertices of the range become the hull's input */
    int nv = 3 * count;
    v3 *p = malloc(sizeof(v3) * (size_t)nv), *h = malloc(sizeof(v3) * (size_t)nv);
    int *tri = NULL, ntri = 0, nh = -1;
    if (p && h) {
        for (int i = 0; i < nv; i++) {
            const double *v = m->vertices + 3 * m->triangles[3 * first + i];
            p[i] = v3_make(v[0], v[1], v[2]);
        }
        nh = fit__hull(p, nv, h, &tri, &ntri, err);
    }
    hands_mesh *hm = NULL;
    if (nh > 0)
        st = hands_mesh_create(nh, (const double *)h, ntri, tri, &hm, err);
    free(p);
    free(h);
    free(tri);
    if (nh <= 0 || st != HANDS_OK)
        return hands__fail(err, HANDS_ERR_BAD_MESH, "classify: the mesh encloses no volume (flat or open and flat)");
    hands__voxels_free(&w->vox);
    st = hands__voxelize(hm, 0, hm->triangle_count, grid, &w->vox, err);
    hands_mesh_destroy(hm);
    w->used_hull = true;
    if (st == HANDS_OK && w->vox.solid_count == 0)
        return hands__fail(err, HANDS_ERR_BAD_MESH, "classify: the mesh encloses no volume");
    return st;
}

/* Whether the 8 cell centres around p are all filled: then p lies inside the hull of filled
 * centres, strictly inside the object's hull, and cannot be one of its vertices. */
static bool interior(const hands__voxels *v, const unsigned char *fill, v3 p)
{
    int i = (int)floor((p.x - v->origin.x) / v->cell - 0.5), j = (int)floor((p.y - v->origin.y) / v->cell - 0.5);
    int k = (int)floor((p.z - v->origin.z) / v->cell - 0.5);
    if (i < 0 || j < 0 || k < 0 || i + 1 >= v->n[0] || j + 1 >= v->n[1] || k + 1 >= v->n[2])
        return false;
    for (int c = 0; c < 8; c++)
        if (!fill[hands__voxel_index(v, i + (c & 1), j + (c >> 1 & 1), k + (c >> 2))])
            return false;
    return true;
}

/* The distinct vertices of the triangle range: the hull candidates (not provably interior) in
 * w->pts[0, nh), then every vertex in w->pts[nh, nh + np). */
static hands_status range_vertices(const hands_mesh *m, int first, int count, cls_work *w, int *np, int *nh,
                                   hands_error *err)
{
    unsigned char *used = calloc((size_t)m->vertex_count, 1);
    if (!used)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "classify: out of memory");
    cls__fill_lines(&w->vox, w->fill);
    int n = 0, h = 0;
    for (int i = 0; i < 3 * count; i++) {
        int vi = m->triangles[3 * first + i];
        if (used[vi])
            continue;
        used[vi] = 1;
        const double *v = m->vertices + 3 * vi;
        v3 p = v3_make(v[0], v[1], v[2]);
        w->scratch[3 * n] = p.x, w->scratch[3 * n + 1] = p.y, w->scratch[3 * n + 2] = p.z;
        n++;
        if (!interior(&w->vox, w->fill, p))
            w->pts[h++] = p;
    }
    for (int i = 0; i < n; i++)
        w->pts[h + i] = v3_make(w->scratch[3 * i], w->scratch[3 * i + 1], w->scratch[3 * i + 2]);
    free(used);
    *np = n, *nh = h;
    return HANDS_OK;
}

/* Centre of the solid's cells (not of the envelope: the mass centre of a cup is low). */
static v3 solid_centroid(const hands__voxels *v)
{
    double m[3] = {0, 0, 0};
    for (int s = 0; s < v->solid_count; s++)
        for (int a = 0; a < 3; a++)
            m[a] += v->centres[3 * s + a];
    int n = v->solid_count > 0 ? v->solid_count : 1;
    return v3_make(m[0] / n, m[1] / n, m[2] / n);
}

static hands_status classify_range(const hands_mesh *m, int first, int count, const hands_classify_options *o,
                                   bool parts, hands_classification *out, hands_error *err)
{
    cls_work w;
    memset(&w, 0, sizeof w);
    hands_status st = solid_of(m, first, count, o->grid_cells, &w, err);
    if (st == HANDS_OK)
        st = work_alloc(&w, m->vertex_count < 3 * count ? m->vertex_count : 3 * count, err);
    if (st == HANDS_OK) {
        memset(out, 0, sizeof *out);
        out->cell = w.vox.cell;
        out->used_hull = w.used_hull;
        out->volume = w.vox.solid_count * pow(w.vox.cell, 3);
        int np = 0, nh = 0;
        st = range_vertices(m, first, count, &w, &np, &nh, err);
        cls_result whole;
        if (st == HANDS_OK) { /* hull candidates first in pts, every vertex after them */
            cls__envelope(&w, w.vox.solid);
            fit_cells env = cls__envelope_cells(&w);
            st = cls__fit_all(&w, &env, w.pts, nh, w.pts + nh, np, 0, false, &whole, err);
        }
        if (st == HANDS_OK) {
            out->envelope_volume = w.ecount * pow(w.vox.cell, 3);
            st = cls__apply_override(&w, o, &whole, out, err);
            out->centroid = solid_centroid(&w.vox);
        }
        if (st == HANDS_OK && parts)
            st = cls__parts(&w, o, out, err);
        if (st == HANDS_OK && !parts) {
            out->part_count = 1;
            out->parts[0] = (hands_classify_part){out->primitive, out->iou, out->volume, 1.0, -1, 0, out->arc};
        }
    }
    cls__work_free(&w);
    return st;
}

/* Sub-meshes as parts: each classified on its own, largest first. */
static hands_status submesh_parts(const hands_mesh *m, const hands_classify_options *o, hands_classification *out,
                                  hands_error *err)
{
    double total = 0;
    out->part_count = 0;
    for (int p = 0; p < m->part_count; p++) {
        if (m->parts[p].triangle_count <= 0)
            continue;
        hands_classification sub;
        hands_status st = classify_range(m, m->parts[p].first_triangle, m->parts[p].triangle_count, o, false, &sub, err);
        if (st == HANDS_ERR_BAD_MESH)
            continue; /* a flat decoration (a label, a sheet) is no part */
        if (st != HANDS_OK)
            return st;
        hands_classify_part part = sub.parts[0];
        part.triangle_first = m->parts[p].first_triangle;
        part.triangle_count = m->parts[p].triangle_count;
        total += part.volume;
        cls__insert_part(out, &part);
    }
    for (int i = 0; i < out->part_count; i++)
        out->parts[i].volume_fraction = total > 0 ? out->parts[i].volume / total : 0;
    return HANDS_OK;
}

/* Whether every sub-mesh is a closed surface of its own (a coarse voxelization without odd
 * rays): only then are the sub-meshes parts; a surface split by material is one piece. */
static bool submeshes_closed(const hands_mesh *m)
{
    for (int p = 0; p < m->part_count; p++) {
        if (m->parts[p].triangle_count <= 0)
            continue;
        hands__voxels v;
        hands_status st = hands__voxelize(m, m->parts[p].first_triangle, m->parts[p].triangle_count, 16, &v, NULL);
        bool closed = st == HANDS_OK && v.solid_count > 0 && v.odd_columns <= OPEN_MESH_FRACTION * v.hit_columns;
        hands__voxels_free(&v);
        if (!closed)
            return false;
    }
    return true;
}

hands_status hands_classify(const hands_mesh *mesh, const hands_classify_options *opts, hands_classification *out,
                            hands_error *err)
{
    hands_classify_options def = hands_classify_options_defaults();
    const hands_classify_options *o = opts ? opts : &def;
    if (!mesh || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "classify: mesh and out must not be NULL");
    if (mesh->triangle_count <= 0)
        return hands__fail(err, HANDS_ERR_BAD_MESH, "classify: the mesh has no triangles");
    hands_status st = check_options(o, err);
    if (st != HANDS_OK)
        return st;
    bool by_submesh = mesh->part_count > 1 && submeshes_closed(mesh);
    st = classify_range(mesh, 0, mesh->triangle_count, o, !by_submesh && o->segment, out, err);
    if (st == HANDS_OK && by_submesh) {
        st = submesh_parts(mesh, o, out, err);
        if (st == HANDS_OK && out->part_count == 0) {
            out->part_count = 1;
            out->parts[0] = (hands_classify_part){out->primitive, out->iou, out->volume, 1.0, -1, 0, out->arc};
        }
    }
    /* an object with a body (a part holding most of the volume: a mug's) that fits better than
     * the whole is that body, which is what a grasp of the whole goes for; the scores stay
     * those of the whole */
    if (st == HANDS_OK && !out->forced && out->part_count > 1 && out->parts[0].volume_fraction >= BODY_FRACTION &&
        out->parts[0].iou > out->iou) {
        out->primitive = out->parts[0].primitive;
        out->iou = out->parts[0].iou;
        out->arc = out->parts[0].arc;
    }
    return st;
}

hands_status hands_classify_iou(const hands_mesh *mesh, const hands_primitive *primitive, int grid_cells, double *iou,
                                hands_error *err)
{
    if (!mesh || !primitive || !iou)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "classify iou: NULL argument");
    hands_status st = hands_primitive_validate(primitive, err);
    if (st != HANDS_OK)
        return st;
    if (mesh->triangle_count <= 0)
        return hands__fail(err, HANDS_ERR_BAD_MESH, "classify iou: the mesh has no triangles");
    cls_work w;
    memset(&w, 0, sizeof w);
    st = solid_of(mesh, 0, mesh->triangle_count, grid_cells, &w, err);
    if (st == HANDS_OK) {
        w.env = malloc((size_t)w.vox.n[0] * w.vox.n[1] * w.vox.n[2]);
        w.env_scratch = malloc(sizeof(int) * hands__envelope_scratch(w.vox.n));
        if (w.env && w.env_scratch)
            cls__envelope(&w, w.vox.solid);
        else
            st = hands__fail(err, HANDS_ERR_NO_MEMORY, "classify iou: out of memory");
    }
    if (st == HANDS_OK) {
        fit_cells env = cls__envelope_cells(&w);
        *iou = cls__iou_cells(primitive, 2 * HANDS_PI, &env);
    }
    cls__work_free(&w);
    return st;
}
