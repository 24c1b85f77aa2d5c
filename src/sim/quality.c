/* Grasp quality (quality.h): the primitive wrenches of linearised friction cones, their rank, and
 * the 6-D convex hull by qhull, from which force closure, Q1 and the volume are read. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libqhull_r/qhull_ra.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/quality.h"

hands_quality_options hands_quality_options_defaults(void)
{
    hands_quality_options o;
    memset(&o, 0, sizeof o);
    o.friction = 0.5;
    o.cone_edges = 8;
    o.torque_scale = 0;
    o.tolerance = 1e-9;
    o.volume = true;
    return o;
}

/* ---- input checks ---------------------------------------------------------------------- */

static hands_status check_options(const hands_quality_options *o, hands_error *err)
{
    if (!(o->friction >= 0) || !isfinite(o->friction))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: friction %g must be finite and >= 0", o->friction);
    if (o->cone_edges < 3 || o->cone_edges > HANDS_QUALITY_MAX_EDGES)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: cone_edges %d is not in 3 .. %d", o->cone_edges,
                           HANDS_QUALITY_MAX_EDGES);
    if (!(o->torque_scale >= 0) || !isfinite(o->torque_scale))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: torque_scale %g m must be finite and >= 0",
                           o->torque_scale);
    if (!(o->tolerance >= 0) || !isfinite(o->tolerance))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: tolerance %g must be finite and >= 0", o->tolerance);
    return HANDS_OK;
}

static hands_status check_input(const hands_quality_input *in, hands_error *err)
{
    if (in->contact_count < 0 || in->object_point_count < 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: %d contacts, %d object points", in->contact_count,
                           in->object_point_count);
    if (in->contact_count > HANDS_QUALITY_MAX_CONTACTS)
        return hands__fail(err, HANDS_ERR_LIMIT, "quality: %d contacts, more than %d", in->contact_count,
                           HANDS_QUALITY_MAX_CONTACTS);
    if (in->contact_count > 0 && (!in->points || !in->normals))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: NULL contact points or normals");
    if (in->object_point_count > 0 && !in->object_points)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: NULL object points");
    if (!v3_isfinite(in->centre_of_mass))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: the centre of mass (%g, %g, %g) is not finite",
                           in->centre_of_mass.x, in->centre_of_mass.y, in->centre_of_mass.z);
    for (int i = 0; i < in->contact_count; i++) {
        v3 p = in->points[i], n = in->normals[i];
        if (!v3_isfinite(p))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: contact %d's point (%g, %g, %g) is not finite", i,
                               p.x, p.y, p.z);
        if (!v3_isfinite(n))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: contact %d's normal (%g, %g, %g) is not finite",
                               i, n.x, n.y, n.z);
        /* a normal that is not unit would scale its contact's force budget silently */
        if (fabs(v3_norm(n) - 1) > 1e-6)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: contact %d's normal (%g, %g, %g) has length %g, not 1",
                               i, n.x, n.y, n.z, v3_norm(n));
    }
    for (int i = 0; i < in->object_point_count; i++)
        if (!v3_isfinite(in->object_points[i]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: object point %d (%g, %g, %g) is not finite", i,
                               in->object_points[i].x, in->object_points[i].y, in->object_points[i].z);
    return HANDS_OK;
}

/* GraspIt!'s max radius: the largest distance from the centre of mass to a point of the object
 * (here the contacts stand in when no object points are given). */
static double largest_radius(const hands_quality_input *in)
{
    const v3 *pts = in->object_point_count > 0 ? in->object_points : in->points;
    int n = in->object_point_count > 0 ? in->object_point_count : in->contact_count;
    double r2 = 0;
    for (int i = 0; i < n; i++)
        r2 = fmax(r2, v3_norm2(v3_sub(pts[i], in->centre_of_mass)));
    return sqrt(r2);
}

/* ---- primitive wrenches ----------------------------------------------------------------- */

/* The contact frame GraspIt! uses, so that the cone's edges fall where its edges fall: the
 * 8-edge cone is not round, and turning it changes Q1 by a few percent. */
static void tangent_frame(v3 n, v3 *t1, v3 *t2)
{
    v3 ref = fabs(n.x) > 1 - 1e-9 ? v3_make(0, 0, 1) : v3_make(1, 0, 0); /* GraspIt!'s MACHINE_ZERO */
    *t1 = v3_normalize_or(v3_cross(n, ref), v3_make(0, 1, 0));
    *t2 = v3_cross(n, *t1);
}

static void put_wrench(double *w, v3 f, v3 r, double scale)
{
    v3 t = v3_scale(v3_cross(r, f), 1 / scale);
    w[0] = f.x, w[1] = f.y, w[2] = f.z, w[3] = t.x, w[4] = t.y, w[5] = t.z;
}

hands_status hands_quality_wrenches(const hands_quality_input *in, const hands_quality_options *opts, double *wrenches,
                                    int capacity, int *count, double *torque_scale, hands_error *err)
{
    hands_quality_options o = opts ? *opts : hands_quality_options_defaults();
    if (!in || !count || (capacity > 0 && !wrenches))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: NULL argument");
    hands_status st = check_options(&o, err);
    if (st == HANDS_OK)
        st = check_input(in, err);
    if (st != HANDS_OK)
        return st;
    double scale = o.torque_scale > 0 ? o.torque_scale : largest_radius(in);
    if (in->contact_count > 0 && !(scale > 0))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "quality: the torque scale is 0 m: every point is at the centre of mass");
    /* frictionless: the edges all coincide with the normal, one wrench says it all */
    int per = o.friction > 0 ? o.cone_edges : 1;
    int total = in->contact_count * per;
    if (total > capacity)
        return hands__fail(err, HANDS_ERR_LIMIT, "quality: %d wrenches do not fit in %d", total, capacity);
    for (int i = 0; i < in->contact_count; i++) {
        v3 n = v3_normalize_or(in->normals[i], in->normals[i]), t1, t2;
        v3 r = v3_sub(in->points[i], in->centre_of_mass);
        tangent_frame(n, &t1, &t2);
        for (int j = 0; j < per; j++) {
            double a = 2 * HANDS_PI * j / per;
            v3 d = v3_add(v3_scale(t1, cos(a)), v3_scale(t2, sin(a)));
            put_wrench(wrenches + 6 * (size_t)(i * per + j), v3_madd(n, d, o.friction), r, scale);
        }
    }
    *count = total;
    if (torque_scale)
        *torque_scale = scale;
    return HANDS_OK;
}

/* The dimension of the space the wrenches span: Gram-Schmidt (each direction orthogonalised
 * twice, for round-off) keeping the residuals over tol. */
static int wrench_rank(const double *w, int n, double tol)
{
    double basis[6][6];
    int rank = 0;
    for (int i = 0; i < n && rank < 6; i++) {
        double v[6];
        memcpy(v, w + 6 * (size_t)i, sizeof v);
        for (int pass = 0; pass < 2; pass++)
            for (int b = 0; b < rank; b++) {
                double d = 0;
                for (int k = 0; k < 6; k++)
                    d += v[k] * basis[b][k];
                for (int k = 0; k < 6; k++)
                    v[k] -= d * basis[b][k];
            }
        double len = 0;
        for (int k = 0; k < 6; k++)
            len += v[k] * v[k];
        len = sqrt(len);
        if (len > tol) {
            for (int k = 0; k < 6; k++)
                basis[rank][k] = v[k] / len;
            rank++;
        }
    }
    return rank;
}

/* ---- the hull --------------------------------------------------------------------------- */

/* qhull's state and the sink its messages go to (never stdout or stderr). */
typedef struct hull_run {
    qhT *qh;
    FILE *sink;
    char msg[512];
} hull_run;

static bool run_open(hull_run *r)
{
    memset(r->msg, 0, sizeof r->msg);
    r->qh = malloc(sizeof *r->qh);
    r->sink = fmemopen(r->msg, sizeof r->msg - 1, "w");
    return r->qh && r->sink;
}

static void run_close(hull_run *r)
{
    if (r->sink)
        fclose(r->sink);
    free(r->qh);
}

/* One qhull hull of n wrenches with the given options; its code (qh_ERRnone = 0 on success).
 * The hull stays in r->qh for reading; hull_end frees it either way. */
static int hull_begin(hull_run *r, double *w, int n, const char *options)
{
    char cmd[32];
    snprintf(cmd, sizeof cmd, "qhull %s", options);
    qh_zero(r->qh, r->sink);
    /* no output file: qhull then prints nothing; its errors and warnings go to the sink */
    return qh_new_qhull(r->qh, 6, n, w, False, cmd, NULL, r->sink);
}

static void hull_end(hull_run *r)
{
    qhT *qh = r->qh;
    qh->NOerrexit = True;
    qh_freeqhull(qh, !qh_ALL);
    int curlong, totlong;
    qh_memfreeshort(qh, &curlong, &totlong);
}

/* The facet nearest the origin: each facet has a unit outward normal and an offset, the signed
 * distance of the origin from its hyperplane (< 0 inside), so the least -offset. */
static facetT *nearest_facet(qhT *qh)
{
    facetT *facet, *best = NULL;
    FORALLfacets {
        if (!best || facet->offset > best->offset)
            best = facet;
    }
    return best;
}

static void set_result(const facetT *f, int facets, const hands_quality_options *o, hands_quality *out)
{
    double d = f ? -f->offset : 0;
    out->facet_count = facets;
    out->force_closure = f && d > o->tolerance;
    out->q1 = out->force_closure ? d : 0;
    for (int k = 0; k < 6; k++)
        out->weakest[k] = out->force_closure ? f->normal[k] : 0;
}

/* The whole hull of n wrenches that span 6 dimensions, into out, with its volume. qhull's
 * options in turn: "Q0" (no merging of facets: the fastest, and exact when it works), "Qt"
 * (merging, triangulated output) when Q0 meets a precision problem, as symmetric grasps make it
 * do, then "QJ" (joggled input), as qhull's manual advises. */
static hands_status whole_hull(double *w, int n, const hands_quality_options *o, hands_quality *out, hands_error *err)
{
    hull_run r;
    if (!run_open(&r)) {
        run_close(&r);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "quality: out of memory for qhull");
    }
    static const char *const tries[] = {"Q0", "Qt", "QJ"};
    int code = qh_ERRnone;
    for (int t = 0; t < 3; t++) {
        code = hull_begin(&r, w, n, tries[t]);
        if (code == qh_ERRnone) {
            qhT *qh = r.qh;
            set_result(nearest_facet(qh), qh->num_facets, o, out);
            if (o->volume) {
                qh_getarea(qh, qh->facet_list);
                out->gws_volume = qh->totvol;
            }
        }
        hull_end(&r);
        if (code == qh_ERRnone || code == qh_ERRsingular || code == qh_ERRmem)
            break;
    }
    fflush(r.sink);
    int len = (int)strcspn(r.msg, " \n");
    hands_status st = HANDS_OK;
    if (code == qh_ERRmem)
        st = hands__fail(err, HANDS_ERR_NO_MEMORY, "quality: qhull ran out of memory");
    else if (code != qh_ERRnone && code != qh_ERRsingular) /* singular: flat after all, no volume */
        st = hands__fail(err, HANDS_ERR_INTERNAL, "quality: qhull failed with code %d (%.*s) on %d wrenches", code,
                         len > 16 ? 16 : len, r.msg, n);
    run_close(&r);
    return st;
}

/* ---- Q1 alone: a hull grown toward the origin's nearest facet ----------------------------- */

#define SEED_DIRECTIONS 12

/* The hull of a subset S of the wrenches has Q1(S) <= Q1(all), its facets being inside the
 * whole hull; and if the whole set's support along the nearest facet's normal is no higher
 * than that facet, the whole hull has a facet there too and Q1(all) = Q1(S). So: start from
 * the wrenches extreme along the 12 axis directions, and while some wrench lies beyond the
 * nearest facet, add the one furthest beyond it (qh_addpoint), as an expanding-polytope search
 * does. A five-finger grasp's grown hull has a fifth of the whole hull's facets or fewer. */
typedef struct growth {
    double *w;      /* [6 n] all wrenches; qhull keeps pointers into it */
    int n;
    bool *used;     /* [n] in the hull */
    double seed[6 * SEED_DIRECTIONS];
    int seeds;
    facetT *nearest;
} growth;

static void pick_seeds(growth *g)
{
    g->seeds = 0;
    for (int k = 0; k < SEED_DIRECTIONS; k++) {
        int best = 0;
        double sign = k % 2 ? -1 : 1;
        for (int i = 1; i < g->n; i++)
            if (sign * g->w[6 * i + k / 2] > sign * g->w[6 * best + k / 2])
                best = i;
        if (!g->used[best]) {
            g->used[best] = true;
            memcpy(g->seed + 6 * g->seeds++, g->w + 6 * best, 6 * sizeof(double));
        }
    }
}

/* The wrench furthest along normal and its height; -1 when none is beyond level + eps. */
static int furthest_beyond(const growth *g, const double *normal, double level)
{
    int best = -1;
    double top = level + 1e-12;
    for (int i = 0; i < g->n; i++) {
        const double *w = g->w + 6 * i;
        double h = normal[0] * w[0] + normal[1] * w[1] + normal[2] * w[2] + normal[3] * w[3] + normal[4] * w[4] +
                   normal[5] * w[5];
        if (h > top && !g->used[i])
            top = h, best = i;
    }
    return best;
}

/* The growing loop, under qhull's error exit: qhull long-jumps here when it fails, so the
 * state lives in g (the caller's frame), not in locals of this function. */
static int grow(qhT *qh, growth *g)
{
    switch (setjmp(qh->errexit)) { /* the C standard allows setjmp as a switch's whole controller */
    case 0:
        break;
    case qh_ERRmem:
        return qh_ERRmem;
    default:
        return qh_ERRprec;
    }
    qh->NOerrexit = False;
    for (;;) {
        g->nearest = nearest_facet(qh);
        int i = g->nearest ? furthest_beyond(g, g->nearest->normal, -g->nearest->offset) : -1;
        if (i < 0)
            break;
        g->used[i] = true;
        qh_addpoint(qh, g->w + 6 * i, g->nearest, False);
    }
    qh->NOerrexit = True;
    return qh_ERRnone;
}

/* Q1 and force closure of n wrenches that span 6 dimensions, without the volume. *done false
 * (and no error): qhull could not do it this way (a flat seed, precision), use whole_hull. */
static hands_status grown_hull(double *w, int n, const hands_quality_options *o, hands_quality *out, bool *done,
                               hands_error *err)
{
    *done = false;
    growth g;
    memset(&g, 0, sizeof g);
    g.w = w, g.n = n;
    g.used = calloc((size_t)n, sizeof(bool));
    hull_run r;
    if (!run_open(&r) || !g.used) {
        run_close(&r);
        free(g.used);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "quality: out of memory for qhull");
    }
    pick_seeds(&g);
    int code = g.seeds >= 7 ? hull_begin(&r, g.seed, g.seeds, "Q0") : qh_ERRsingular;
    if (code == qh_ERRnone)
        code = grow(r.qh, &g);
    if (code == qh_ERRnone) {
        set_result(g.nearest, r.qh->num_facets, o, out);
        *done = true;
    }
    if (g.seeds >= 7)
        hull_end(&r);
    run_close(&r);
    free(g.used);
    if (code == qh_ERRmem)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "quality: qhull ran out of memory");
    return HANDS_OK;
}

hands_status hands_quality_evaluate(const hands_quality_input *in, const hands_quality_options *opts,
                                    hands_quality *out, hands_error *err)
{
    hands_quality_options o = opts ? *opts : hands_quality_options_defaults();
    if (!in || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "quality: NULL argument");
    hands_status st = check_options(&o, err);
    if (st == HANDS_OK)
        st = check_input(in, err);
    if (st != HANDS_OK)
        return st;
    hands_quality q;
    memset(&q, 0, sizeof q);
    int cap = in->contact_count * (o.friction > 0 ? o.cone_edges : 1);
    double *w = malloc(sizeof(double) * 6 * (size_t)(cap > 0 ? cap : 1));
    if (!w)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "quality: out of memory for %d wrenches", cap);
    st = hands_quality_wrenches(in, &o, w, cap, &q.wrench_count, &q.torque_scale, err);
    if (st == HANDS_OK) {
        /* the wrenches are of order 1 (unit normal force, |r| <= the scale in the default) */
        q.rank = wrench_rank(w, q.wrench_count, 1e-9);
        /* 7 points at least make a 6-D polytope with the origin inside; fewer, or a lower
         * rank, cannot be force closure and make qhull fail on a flat simplex */
        bool done = false;
        if (q.rank == 6 && q.wrench_count >= 7 && !o.volume)
            st = grown_hull(w, q.wrench_count, &o, &q, &done, err);
        if (q.rank == 6 && q.wrench_count >= 7 && !done && st == HANDS_OK)
            st = whole_hull(w, q.wrench_count, &o, &q, err);
    }
    free(w);
    if (st == HANDS_OK)
        *out = q;
    return st;
}
