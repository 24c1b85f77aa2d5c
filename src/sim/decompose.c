/* The object as convex pieces (decompose.h): one hull when the mesh is convex, else greedy
 * axis-aligned halving of the piece that covers the most empty space. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "geom/voxel.h"
#include "grasp/fit.h"
#include "hands/query.h"
#include "sim/decompose.h"

enum { VOXEL_CELLS = 48, POLY_MAX = 16 };

typedef struct box {
    v3 lo, hi;
} box;

/* A piece while the decomposition runs. */
typedef struct piece {
    box b;
    sim_hull hull;
    double solid; /* m^3 of the solid inside b (voxel count) */
} piece;

/* A growing point list. */
typedef struct points {
    v3 *p;
    int n, cap;
} points;

static int points_push(points *s, v3 p)
{
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 256;
        v3 *q = realloc(s->p, sizeof(v3) * (size_t)cap);
        if (!q)
            return -1;
        s->p = q, s->cap = cap;
    }
    s->p[s->n++] = p;
    return 0;
}

void sim__hulls_free(sim_hulls *h)
{
    if (!h)
        return;
    for (int i = 0; i < h->count; i++) {
        free(h->hull[i].vertices);
        free(h->hull[i].triangles);
    }
    free(h->hull);
    memset(h, 0, sizeof *h);
}

static void hull_free(sim_hull *h)
{
    free(h->vertices);
    free(h->triangles);
    memset(h, 0, sizeof *h);
}

/* The hull of pts[n] as a sim_hull: 1 made, 0 the points span no volume, -1 no memory. */
static int hull_of(const v3 *pts, int n, sim_hull *out)
{
    memset(out, 0, sizeof *out);
    if (n < 4)
        return 0;
    v3 *hv = malloc(sizeof(v3) * (size_t)n);
    if (!hv)
        return -1;
    int *tri = NULL, nt = 0;
    int nv = fit__hull(pts, n, hv, &tri, &nt, NULL);
    if (nv < 4) {
        free(hv);
        free(tri);
        return 0;
    }
    out->vertices = malloc(sizeof(double) * 3 * (size_t)nv);
    if (!out->vertices) {
        free(hv);
        free(tri);
        return -1;
    }
    double vol = 0;
    for (int i = 0; i < nv; i++)
        out->vertices[3 * i] = hv[i].x, out->vertices[3 * i + 1] = hv[i].y, out->vertices[3 * i + 2] = hv[i].z;
    for (int t = 0; t < nt; t++) { /* signed tetrahedra from vertex 0: the hull is outward */
        v3 a = v3_sub(hv[tri[3 * t]], hv[0]), b = v3_sub(hv[tri[3 * t + 1]], hv[0]), c = v3_sub(hv[tri[3 * t + 2]], hv[0]);
        vol += v3_dot(a, v3_cross(b, c)) / 6;
    }
    free(hv);
    out->vertex_count = nv, out->triangle_count = nt, out->triangles = tri, out->volume = vol;
    return vol > 0 ? 1 : (hull_free(out), 0);
}

/* Clips the convex polygon in[n] to the side coordinate(axis) * sign <= c * sign. */
static int clip(const v3 *in, int n, int axis, double c, double sign, v3 *out)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        v3 a = in[i], b = in[(i + 1) % n];
        double da = sign * (v3_get(a, axis) - c), db = sign * (v3_get(b, axis) - c);
        if (da <= 0)
            out[m++] = a;
        if ((da < 0 && db > 0) || (da > 0 && db < 0))
            out[m++] = v3_lerp(a, b, da / (da - db));
    }
    return m;
}

static v3 vertex(const hands_mesh *m, int i)
{
    return v3_make(m->vertices[3 * i], m->vertices[3 * i + 1], m->vertices[3 * i + 2]);
}

static int in_box(v3 p, box b)
{
    return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z && p.z <= b.hi.z;
}

/* Adds the parts of the triangles inside b to s: each mesh vertex inside once (seen[] marks
 * them with stamp), and the points where the box's planes cut the triangles. Without the
 * marks every vertex would enter once per triangle around it, which made qhull the cost. */
static int add_clipped(const hands_mesh *m, box b, int *seen, int stamp, points *s)
{
    for (int t = 0; t < m->triangle_count; t++) {
        const int *tri = &m->triangles[3 * t];
        v3 poly[POLY_MAX], tmp[POLY_MAX], c[3];
        for (int k = 0; k < 3; k++)
            c[k] = poly[k] = vertex(m, tri[k]);
        v3 tlo = v3_min(v3_min(c[0], c[1]), c[2]), thi = v3_max(v3_max(c[0], c[1]), c[2]);
        if (tlo.x > b.hi.x || tlo.y > b.hi.y || tlo.z > b.hi.z || thi.x < b.lo.x || thi.y < b.lo.y || thi.z < b.lo.z)
            continue;
        for (int k = 0; k < 3; k++)
            if (seen[tri[k]] != stamp && in_box(c[k], b)) {
                seen[tri[k]] = stamp;
                if (points_push(s, c[k]))
                    return -1;
            }
        if (in_box(tlo, b) && in_box(thi, b))
            continue; /* wholly inside: no cut points */
        int n = 3;
        for (int a = 0; a < 3 && n > 0; a++) {
            n = clip(poly, n, a, v3_get(b.lo, a), -1, tmp);
            n = clip(tmp, n, a, v3_get(b.hi, a), 1, poly);
        }
        for (int k = 0; k < n; k++) {
            int corner = 0; /* the clip copies kept corners exactly */
            for (int j = 0; j < 3; j++)
                corner |= poly[k].x == c[j].x && poly[k].y == c[j].y && poly[k].z == c[j].z;
            if (!corner && points_push(s, poly[k]))
                return -1;
        }
    }
    return 0;
}

/* What every piece is made from. */
typedef struct source {
    const hands_mesh *m;
    const hands_bvh *bvh;
    hands__voxels vox;
    int *seen; /* [vertex_count]: the stamp of the last piece that took the vertex */
    int stamp;
} source;

/* Makes the piece of box b: 1 made, 0 empty, -1 no memory. */
static int piece_make(source *src, box b, piece *out)
{
    const hands_mesh *m = src->m;
    const hands__voxels *vox = &src->vox;
    points s = {NULL, 0, 0};
    int r = add_clipped(m, b, src->seen, ++src->stamp, &s);
    for (int c = 0; c < 8 && r == 0; c++) {
        v3 p = v3_make(c & 1 ? b.hi.x : b.lo.x, c & 2 ? b.hi.y : b.lo.y, c & 4 ? b.hi.z : b.lo.z);
        bool inside = false;
        if (hands_mesh_contains(src->bvh, p, &inside, NULL) == HANDS_OK && inside)
            r = points_push(&s, p);
    }
    if (r == 0)
        r = hull_of(s.p, s.n, &out->hull);
    free(s.p);
    if (r != 1)
        return r;
    int count = 0;
    for (int i = 0; i < vox->solid_count; i++) {
        const double *c = &vox->centres[3 * i];
        count += c[0] >= b.lo.x && c[0] < b.hi.x && c[1] >= b.lo.y && c[1] < b.hi.y && c[2] >= b.lo.z && c[2] < b.hi.z;
    }
    out->b = b;
    out->solid = count * vox->cell * vox->cell * vox->cell;
    return 1;
}

/* The piece most worth splitting (-1 if none): the most hull volume over its solid, among those
 * above the concavity threshold and wider than four voxel cells. */
static int worst_piece(const piece *p, int n, double concavity, double cell)
{
    int at = -1;
    double best = 0;
    for (int i = 0; i < n; i++) {
        v3 size = v3_sub(p[i].b.hi, p[i].b.lo);
        double excess = p[i].hull.volume - p[i].solid;
        if (excess > concavity * p[i].solid && fmax(size.x, fmax(size.y, size.z)) > 4 * cell && excess > best)
            best = excess, at = i;
    }
    return at;
}

/* Halves piece *p across its longest side: the halves replace it (*p and p[*n], *n grows); an
 * empty half is dropped. Returns -1 on no memory. */
static int split(source *src, piece *all, int at, int *n)
{
    box b = all[at].b;
    v3 size = v3_sub(b.hi, b.lo);
    int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
    double mid = 0.5 * (v3_get(b.lo, axis) + v3_get(b.hi, axis));
    box lo = b, hi = b;
    double *cut_lo = axis == 0 ? &lo.hi.x : axis == 1 ? &lo.hi.y : &lo.hi.z;
    double *cut_hi = axis == 0 ? &hi.lo.x : axis == 1 ? &hi.lo.y : &hi.lo.z;
    *cut_lo = mid, *cut_hi = mid;
    piece a, c;
    int ra = piece_make(src, lo, &a);
    int rc = ra < 0 ? -1 : piece_make(src, hi, &c);
    if (ra < 0 || rc < 0) {
        if (ra == 1)
            hull_free(&a.hull);
        return -1;
    }
    if (ra == 0 && rc == 0) { /* nothing of volume on either side: keep the piece, stop here */
        all[at].solid = all[at].hull.volume;
        return 0;
    }
    hull_free(&all[at].hull);
    if (ra == 1 && rc == 1)
        all[at] = a, all[(*n)++] = c;
    else
        all[at] = ra == 1 ? a : c;
    return 0;
}

/* Greedy halving into pieces[max] (see decompose.h); *count receives how many. */
static hands_status decompose_concave(const hands_mesh *m, const hands_bvh *tree, int max, double concavity,
                                      piece *pieces, int *count, hands_error *err)
{
    source src;
    memset(&src, 0, sizeof src);
    src.m = m;
    hands_bvh *bvh = NULL;
    hands_status st = tree ? HANDS_OK : hands_bvh_build(m, NULL, &bvh, err);
    src.bvh = tree ? tree : bvh;
    if (st == HANDS_OK)
        st = hands__voxelize(m, 0, m->triangle_count, VOXEL_CELLS, &src.vox, err);
    if (st == HANDS_OK && !(src.seen = calloc((size_t)m->vertex_count, sizeof(int))))
        st = hands__fail(err, HANDS_ERR_NO_MEMORY, "object: out of memory");
    int n = 0;
    if (st == HANDS_OK) {
        hands_vec3 lo, hi;
        hands_mesh_bounds(m, &lo, &hi);
        double pad = 1e-6 * (1 + v3_dist(lo, hi));
        box all = {v3_sub(lo, v3_make(pad, pad, pad)), v3_add(hi, v3_make(pad, pad, pad))};
        int r = piece_make(&src, all, &pieces[0]);
        if (r == 1)
            n = 1;
        else
            st = hands__fail(err, r == 0 ? HANDS_ERR_BAD_MESH : HANDS_ERR_NO_MEMORY,
                             r == 0 ? "object: the mesh spans no volume" : "object: out of memory");
        for (int at; st == HANDS_OK && n < max && (at = worst_piece(pieces, n, concavity, src.vox.cell)) >= 0;)
            if (split(&src, pieces, at, &n) < 0)
                st = hands__fail(err, HANDS_ERR_NO_MEMORY, "object: out of memory");
        if (st != HANDS_OK) {
            for (int i = 0; i < n; i++)
                hull_free(&pieces[i].hull);
            n = 0;
        }
    }
    free(src.seen);
    hands__voxels_free(&src.vox);
    hands_bvh_destroy(bvh);
    *count = n;
    return st;
}

/* Whether the mesh is within concavity of its hull (an open mesh counts as its hull). */
static bool near_convex(const hands_mesh *m, const sim_hull *h, double concavity)
{
    hands_mass_properties mp;
    if (hands_mesh_mass_properties(m, NULL, &mp, NULL) != HANDS_OK || mp.source != HANDS_MASS_SOURCE_MESH)
        return true;
    return h->volume <= (1 + concavity) * mp.volume;
}

hands_status sim__decompose(const hands_mesh *mesh, const hands_bvh *tree, int max_hulls, double concavity, sim_hulls *out,
                            hands_error *err)
{
    memset(out, 0, sizeof *out);
    v3 *pts = malloc(sizeof(v3) * (size_t)(mesh->vertex_count > 0 ? mesh->vertex_count : 1));
    if (!pts)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "object: out of memory");
    for (int i = 0; i < mesh->vertex_count; i++)
        pts[i] = vertex(mesh, i);
    sim_hull whole;
    int r = hull_of(pts, mesh->vertex_count, &whole);
    free(pts);
    if (r <= 0)
        return hands__fail(err, r < 0 ? HANDS_ERR_NO_MEMORY : HANDS_ERR_BAD_MESH,
                           r < 0 ? "object: out of memory" : "object: the mesh spans no volume");
    if (max_hulls <= 1 || near_convex(mesh, &whole, concavity)) {
        out->hull = malloc(sizeof(sim_hull));
        if (!out->hull) {
            hull_free(&whole);
            return hands__fail(err, HANDS_ERR_NO_MEMORY, "object: out of memory");
        }
        out->hull[0] = whole, out->count = 1;
        return HANDS_OK;
    }
    hull_free(&whole);
    piece *pieces = malloc(sizeof(piece) * (size_t)max_hulls);
    out->hull = malloc(sizeof(sim_hull) * (size_t)max_hulls);
    int n = 0;
    hands_status st = pieces && out->hull ? decompose_concave(mesh, tree, max_hulls, concavity, pieces, &n, err)
                                          : hands__fail(err, HANDS_ERR_NO_MEMORY, "object: out of memory");
    for (int i = 0; i < n; i++)
        out->hull[i] = pieces[i].hull;
    free(pieces);
    if (st != HANDS_OK) {
        free(out->hull);
        out->hull = NULL;
        return st;
    }
    out->count = n;
    return HANDS_OK;
}
