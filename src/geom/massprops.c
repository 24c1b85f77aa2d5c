/* Mass properties of a solid bounded by a triangle mesh, by the divergence theorem
 * (as in Mirtich 1996 and Eberly, "Polyhedral mass properties"): every volume integral of
 * 1, x, x^2, xy ... becomes a sum over the triangles of polynomial integrals over each
 * triangle, done exactly with barycentric moments. Open meshes use their convex hull (qhull). */
#define _POSIX_C_SOURCE 200809L
#include <libqhull_r/qhull_ra.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "geom/validate.h"
#include "hands/mesh.h"

/* Below this fraction of its bounding box, a solid counts as having no volume (flat). */
#define FLAT_VOLUME_FRACTION 1e-9

hands_mass_options hands_mass_options_defaults(void)
{
    hands_mass_options o = {1000.0, 0.0, false};
    return o;
}

const char *hands_mass_source_name(hands_mass_source source)
{
    return source == HANDS_MASS_SOURCE_CONVEX_HULL ? "convex-hull" : "mesh";
}

/* Volume integrals of 1, x, y, z, x^2, y^2, z^2, xy, yz, zx over the solid. */
typedef struct integrals {
    double v, x, y, z, xx, yy, zz, xy, yz, zx;
} integrals;

/* For one coordinate w at the three corners: the sums of the degree 1, 2 and 3 monomials and
 * g_i = f2 + w_i (f1 + w_i), the weights of the mixed integrals. */
typedef struct moments {
    double f1, f2, f3, g[3];
} moments;

static moments moments_of(double w0, double w1, double w2)
{
    moments m;
    m.f1 = w0 + w1 + w2;
    m.f2 = w0 * w0 + w1 * w1 + w2 * w2 + w0 * w1 + w0 * w2 + w1 * w2;
    m.f3 = w0 * w0 * w0 + w1 * w1 * w1 + w2 * w2 * w2 +
           w0 * w0 * (w1 + w2) + w1 * w1 * (w0 + w2) + w2 * w2 * (w0 + w1) + w0 * w1 * w2;
    double w[3] = {w0, w1, w2};
    for (int i = 0; i < 3; i++)
        m.g[i] = m.f2 + w[i] * (m.f1 + w[i]);
    return m;
}

/* Adds one triangle (a, b, c), counter-clockwise seen from outside. With d = (b - a) x (c - a)
 * and the barycentric moments over the unit simplex:
 *   V = sum d_x f1(x) / 6,  int x = sum d_x f2(x) / 24,  int x^2 = sum d_x f3(x) / 60,
 *   int xy = sum d_x (y . g(x)) / 120   (and the same with the axes renamed). */
static void add_triangle(integrals *s, v3 a, v3 b, v3 c)
{
    v3 d = v3_cross(v3_sub(b, a), v3_sub(c, a));
    moments mx = moments_of(a.x, b.x, c.x), my = moments_of(a.y, b.y, c.y), mz = moments_of(a.z, b.z, c.z);
    s->v += d.x * mx.f1;
    s->x += d.x * mx.f2;
    s->y += d.y * my.f2;
    s->z += d.z * mz.f2;
    s->xx += d.x * mx.f3;
    s->yy += d.y * my.f3;
    s->zz += d.z * mz.f3;
    s->xy += d.x * (a.y * mx.g[0] + b.y * mx.g[1] + c.y * mx.g[2]);
    s->yz += d.y * (a.z * my.g[0] + b.z * my.g[1] + c.z * my.g[2]);
    s->zx += d.z * (a.x * mz.g[0] + b.x * mz.g[1] + c.x * mz.g[2]);
}

/* Integrals of the solid bounded by tris [nt][3] over pts [][3], in coordinates relative to ref
 * (subtracting a nearby point keeps the cubic terms from cancelling catastrophically). */
static integrals integrate(const double *pts, const int *tris, int nt, v3 ref)
{
    integrals s = {0};
    for (int t = 0; t < nt; t++) {
        v3 p[3];
        for (int k = 0; k < 3; k++) {
            const double *q = pts + 3 * (size_t)tris[3 * (size_t)t + k];
            p[k] = v3_sub(v3_make(q[0], q[1], q[2]), ref);
        }
        add_triangle(&s, p[0], p[1], p[2]);
    }
    s.v /= 6;
    s.x /= 24;
    s.y /= 24;
    s.z /= 24;
    s.xx /= 60;
    s.yy /= 60;
    s.zz /= 60;
    s.xy /= 120;
    s.yz /= 120;
    s.zx /= 120;
    return s;
}

static integrals negate(integrals s)
{
    integrals r = {-s.v, -s.x, -s.y, -s.z, -s.xx, -s.yy, -s.zz, -s.xy, -s.yz, -s.zx};
    return r;
}

/* Centre of mass and the inertia tensor about it, from the integrals (relative to ref). */
static void finish(const integrals *s, v3 ref, double density, hands_mass_properties *out)
{
    v3 c = v3_make(s->x / s->v, s->y / s->v, s->z / s->v);
    double V = s->v, r = density;
    double ixx = r * (s->yy + s->zz - V * (c.y * c.y + c.z * c.z));
    double iyy = r * (s->zz + s->xx - V * (c.z * c.z + c.x * c.x));
    double izz = r * (s->xx + s->yy - V * (c.x * c.x + c.y * c.y));
    double ixy = -r * (s->xy - V * c.x * c.y);
    double iyz = -r * (s->yz - V * c.y * c.z);
    double izx = -r * (s->zx - V * c.z * c.x);
    double in[3][3] = {{ixx, ixy, izx}, {ixy, iyy, iyz}, {izx, iyz, izz}};
    memcpy(out->inertia, in, sizeof in);
    out->volume = V;
    out->density = density;
    out->mass = density * V;
    out->center_of_mass = v3_add(c, ref);
}

/* The convex hull of the mesh's vertices as outward triangles over pts (a copy relative to
 * ref). qhull's messages go to a memory stream, never to stderr. */
static hands_status convex_hull(const hands_mesh *m, v3 ref, double **pts, int **tris, int *nt, hands_error *err)
{
    *pts = NULL;
    *tris = NULL;
    *nt = 0;
    if (m->vertex_count < 4)
        return hands__fail(err, HANDS_ERR_BAD_MESH, "%d vertices enclose no volume", m->vertex_count);
    double *p = malloc(sizeof(double) * 3 * (size_t)m->vertex_count);
    qhT *qh = malloc(sizeof *qh);
    char *msg = NULL;
    size_t msg_len = 0;
    FILE *errfile = open_memstream(&msg, &msg_len);
    if (!p || !qh || !errfile) {
        free(p);
        free(qh);
        if (errfile)
            fclose(errfile);
        free(msg);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "mesh: out of memory for the convex hull");
    }
    for (int i = 0; i < m->vertex_count; i++) {
        p[3 * i] = m->vertices[3 * (size_t)i] - ref.x;
        p[3 * i + 1] = m->vertices[3 * (size_t)i + 1] - ref.y;
        p[3 * i + 2] = m->vertices[3 * (size_t)i + 2] - ref.z;
    }
    qh_zero(qh, errfile);
    char cmd[] = "qhull Qt";
    int code = qh_new_qhull(qh, 3, m->vertex_count, p, False, cmd, NULL, errfile);
    hands_status st = HANDS_OK;
    if (code == 0) {
        int cap = qh->num_facets, n = 0;
        int *t = malloc(sizeof(int) * 3 * (size_t)(cap > 0 ? cap : 1));
        facetT *facet;
        FORALLfacets {
            if (!t || n >= cap)
                break;
            vertexT *vertex, **vertexp;
            int k = 0, idx[3] = {0, 0, 0};
            FOREACHvertex_(facet->vertices) {
                if (k < 3)
                    idx[k] = qh_pointid(qh, vertex->point);
                k++;
            }
            if (k != 3)
                continue;
            /* order the corners so that their normal agrees with qhull's outward normal */
            const double *a = p + 3 * idx[0], *b = p + 3 * idx[1], *c = p + 3 * idx[2];
            v3 nrm = v3_cross(v3_make(b[0] - a[0], b[1] - a[1], b[2] - a[2]),
                              v3_make(c[0] - a[0], c[1] - a[1], c[2] - a[2]));
            if (v3_dot(nrm, v3_make(facet->normal[0], facet->normal[1], facet->normal[2])) < 0) {
                int tmp = idx[1];
                idx[1] = idx[2];
                idx[2] = tmp;
            }
            memcpy(t + 3 * n++, idx, sizeof idx);
        }
        if (!t)
            st = hands__fail(err, HANDS_ERR_NO_MEMORY, "mesh: out of memory for the convex hull");
        *tris = t;
        *nt = n;
    } else {
        fflush(errfile);
        /* qhull's first word is its message code (QH6154: the points span no volume) */
        const char *why = msg && msg[0] ? msg : "qhull failed";
        int len = (int)strcspn(why, " \n");
        st = hands__fail(err, HANDS_ERR_BAD_MESH,
                         "mesh is flat: its vertices are coplanar or collinear and enclose no volume (qhull %.*s)",
                         len > 16 ? 16 : len, why);
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong, totlong;
    qh_memfreeshort(qh, &curlong, &totlong);
    free(qh);
    fclose(errfile);
    free(msg);
    if (st != HANDS_OK) {
        free(p);
        free(*tris);
        *tris = NULL;
        *nt = 0;
        return st;
    }
    *pts = p;
    return HANDS_OK;
}

static hands_status check_options(const hands_mass_options *o, hands_error *err)
{
    if (!(o->density > 0) || !isfinite(o->density))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "mass properties: density %g is not positive", o->density);
    if (!(o->mass >= 0) || !isfinite(o->mass))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "mass properties: mass %g is not positive", o->mass);
    return HANDS_OK;
}

/* Whether integrals can come from a solid of non-negative density: the second moments about
 * the centre of mass form a positive semi-definite matrix (all principal minors >= 0) and the
 * centre lies within the bounds. A closed surface that passes through itself fails this
 * (the divergence theorem then counts some regions with negative weight). */
static int physical(const integrals *s, v3 ref, v3 lo, v3 hi)
{
    v3 c = v3_make(s->x / s->v, s->y / s->v, s->z / s->v);
    double xx = s->xx - s->v * c.x * c.x, yy = s->yy - s->v * c.y * c.y, zz = s->zz - s->v * c.z * c.z;
    double xy = s->xy - s->v * c.x * c.y, yz = s->yz - s->v * c.y * c.z, zx = s->zx - s->v * c.z * c.x;
    /* the minors of the moments divided by their trace: products of raw moments (size^5 each)
     * overflow for objects beyond about 1e25 m */
    double tr = xx + yy + zz;
    if (!(tr > 0))
        return 0;
    xx /= tr, yy /= tr, zz /= tr, xy /= tr, yz /= tr, zx /= tr;
    const double tol = 1e-9;
    int psd = xx >= -tol && yy >= -tol && zz >= -tol && xx * yy - xy * xy >= -tol && yy * zz - yz * yz >= -tol &&
              zz * xx - zx * zx >= -tol &&
              xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * zx) + zx * (xy * yz - yy * zx) >= -tol;
    v3 com = v3_add(c, ref), slack = v3_scale(v3_sub(hi, lo), 1e-9);
    return psd && com.x >= lo.x - slack.x && com.x <= hi.x + slack.x && com.y >= lo.y - slack.y &&
           com.y <= hi.y + slack.y && com.z >= lo.z - slack.z && com.z <= hi.z + slack.z;
}

/* Why the mesh itself cannot be integrated (NULL: it can). */
static const char *hull_reason(const hands_mesh_topology *t, const hands_mass_options *o)
{
    if (o->force_hull)
        return "the convex hull was asked for";
    if (t->open_edges)
        return "the mesh is open";
    if (t->nonmanifold_edges)
        return "the mesh has non-manifold edges";
    if (t->misoriented_edges)
        return "the mesh's triangles are not consistently wound";
    return NULL;
}

hands_status hands_mesh_mass_properties(const hands_mesh *mesh, const hands_mass_options *opts,
                                        hands_mass_properties *out, hands_error *err)
{
    hands_mass_options defaults = hands_mass_options_defaults();
    opts = opts ? opts : &defaults;
    if (!mesh || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "mass properties: NULL mesh or output");
    memset(out, 0, sizeof *out);
    hands_status st = check_options(opts, err);
    if (st != HANDS_OK)
        return st;
    hands_vec3 lo, hi;
    hands_mesh_bounds(mesh, &lo, &hi);
    v3 ref = v3_scale(v3_add(lo, hi), 0.5), ext = v3_sub(hi, lo);
    double size = fmax(ext.x, fmax(ext.y, ext.z)), flat = FLAT_VOLUME_FRACTION * size * size * size;
    hands__edges edges; /* the edge counts are all the decision needs: no flood fill */
    if (hands__edges_build(mesh->triangles, mesh->triangle_count, &edges) != HANDS_OK)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "mass properties: out of memory building the edge table");
    hands_mesh_topology topo = {edges.edges, edges.open, edges.nonmanifold, edges.misoriented, 0,
                                edges.open == 0 && edges.nonmanifold == 0};
    hands__edges_free(&edges);
    integrals s = {0};
    const char *reason = hull_reason(&topo, opts);
    if (!reason) {
        s = integrate(mesh->vertices, mesh->triangles, mesh->triangle_count, ref);
        if (s.v < 0) /* wound inward throughout: the same solid with every sign reversed */
            s = negate(s);
        if (!(s.v > flat))
            reason = "the closed mesh encloses no volume";
        else if (!physical(&s, ref, lo, hi))
            reason = "the closed mesh passes through itself (its integrals are not a solid's)";
    }
    out->source = HANDS_MASS_SOURCE_MESH;
    if (reason) {
        double *pts;
        int *tris, nt;
        st = convex_hull(mesh, ref, &pts, &tris, &nt, err);
        if (st != HANDS_OK)
            return st;
        s = integrate(pts, tris, nt, v3_make(0, 0, 0));
        free(pts);
        free(tris);
        out->source = HANDS_MASS_SOURCE_CONVEX_HULL;
        snprintf(out->reason, sizeof out->reason, "%s", reason);
    }
    if (!(s.v > flat) || !isfinite(s.v))
        return hands__fail(err, HANDS_ERR_BAD_MESH, "mesh encloses no volume (%.3g m^3): it is flat", s.v);
    double density = opts->mass > 0 ? opts->mass / s.v : opts->density;
    finish(&s, ref, density, out);
    return HANDS_OK;
}
