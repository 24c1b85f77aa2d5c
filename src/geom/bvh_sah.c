/* The binary tree under the BVH: binned surface-area heuristic, top down, O(n log n), with an
 * oriented box per node (see hands__bvh_node). bvh.c collapses it to the 4-wide tree. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "geom/bigmem.h"
#include "geom/bvh_sah.h"

/* fmin / fmax are library calls under strict C11 (NaN rules); inputs here are never NaN. */
static inline double min2(double a, double b) { return a < b ? a : b; }
static inline double max2(double a, double b) { return a > b ? a : b; }

#define MAX_BINS 64
/* SAH costs relative to one node box test. Tuned on the capsule benchmark once the walks pushed
 * lanes without branches: 1.5 beat 4 by a few percent on the mug and by about a fifth on the
 * 1.57 M-triangle mesh, with bigger leaves and a smaller index (166 against 185 bytes per
 * triangle). */
#define COST_TRAVERSE 1.0
#define COST_TRIANGLE 1.5

typedef struct box {
    double lo[3], hi[3];
} box;

/* One triangle during the build: its box, centroid and source index. The refs array itself is
 * partitioned (not an index into it), so deeper levels read memory in order. */
typedef struct ref {
    box b;
    double c[3];
    int id;
} ref;

typedef struct builder {
    const hands_bvh_options *opt;
    const hands_mesh *mesh;
    ref *refs;
    hands__bvh_node *nodes;
    double (*tri)[9]; /* filled leaf by leaf, in leaf order */
    int *tri_id;
    int node_count, leaf_count, depth;
    double pad; /* node boxes grow by this much (m) on every side */
} builder;

/* Floats at or beyond x (conservative bounds). Moving x by 1.2e-7 of itself, more than a float
 * ulp, before rounding to nearest avoids nextafterf calls in the build's inner loop. */
static float round_down(double x) { return (float)(x - fabs(x) * 1.2e-7 - 1e-30); }
static float round_up(double x) { return (float)(x + fabs(x) * 1.2e-7 + 1e-30); }

static const box empty_box = {{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};

static double half_area(const box *b)
{
    double dx = b->hi[0] - b->lo[0], dy = b->hi[1] - b->lo[1], dz = b->hi[2] - b->lo[2];
    return dx * dy + dy * dz + dz * dx;
}

static inline void grow(box *b, const double lo[3], const double hi[3])
{
    for (int k = 0; k < 3; k++) {
        b->lo[k] = min2(b->lo[k], lo[k]);
        b->hi[k] = max2(b->hi[k], hi[k]);
    }
}

static void bounds_of(const ref *r, int begin, int end, box *b, box *cb)
{
    *b = *cb = empty_box;
    for (int i = begin; i < end; i++) {
        grow(b, r[i].b.lo, r[i].b.hi);
        grow(cb, r[i].c, r[i].c);
    }
}

static inline int bin_of(double c, double clo, double scale, int nb)
{
    int k = (int)((c - clo) * scale);
    return k < 0 ? 0 : (k >= nb ? nb - 1 : k);
}

/* A split plan: SAH cost, axis and last left bin, and the children's boxes. */
typedef struct split {
    double cost;
    int axis, bin;
    box left, right;
} split;

typedef struct bins {
    box b[3][MAX_BINS];
    int n[3][MAX_BINS];
    double scale[3];
} bins;

/* Sweeps one axis's bins from both ends and keeps the cheapest boundary in *best. */
static void sweep_axis(const bins *bs, int axis, int nb, split *best)
{
    box right[MAX_BINS], acc = empty_box;
    int rcount[MAX_BINS], n = 0;
    for (int k = nb - 1; k > 0; k--) { /* right[k]: bins k .. nb-1 */
        n += bs->n[axis][k];
        if (bs->n[axis][k])
            grow(&acc, bs->b[axis][k].lo, bs->b[axis][k].hi);
        right[k] = acc, rcount[k] = n;
    }
    acc = empty_box, n = 0;
    for (int k = 0; k < nb - 1; k++) { /* boundary between bins k and k + 1 */
        n += bs->n[axis][k];
        if (bs->n[axis][k])
            grow(&acc, bs->b[axis][k].lo, bs->b[axis][k].hi);
        if (!n || !rcount[k + 1])
            continue;
        double cost = half_area(&acc) * n + half_area(&right[k + 1]) * rcount[k + 1];
        if (cost < best->cost)
            best->cost = cost, best->axis = axis, best->bin = k, best->left = acc, best->right = right[k + 1];
    }
}

/* Bins the centroids of refs [begin, end) along the axis where they spread most (binning all
 * three axes tripled the build time for queries within noise of these). */
static void best_split(const builder *b, int begin, int end, const box *cb, int nb, bins *bs, split *best)
{
    int a = 0;
    for (int k = 1; k < 3; k++)
        if (cb->hi[k] - cb->lo[k] > cb->hi[a] - cb->lo[a])
            a = k;
    double ext = cb->hi[a] - cb->lo[a];
    best->cost = INFINITY, best->axis = -1;
    if (!(ext > 0))
        return;
    bs->scale[a] = nb / ext;
    for (int k = 0; k < nb; k++)
        bs->b[a][k] = empty_box, bs->n[a][k] = 0;
    for (int i = begin; i < end; i++) {
        const ref *r = &b->refs[i];
        int k = bin_of(r->c[a], cb->lo[a], bs->scale[a], nb);
        bs->n[a][k]++;
        grow(&bs->b[a][k], r->b.lo, r->b.hi);
    }
    sweep_axis(bs, a, nb, best);
}

/* Splits refs [begin, end) in place and fills the children's boxes and centroid boxes;
 * returns the first right index, or -1 for a leaf. */
static int split_node(builder *b, int begin, int end, const box *bounds, const box *cb, int depth, box child[2],
                      box cchild[2])
{
    int n = end - begin, maxleaf = b->opt->max_leaf_triangles;
    /* Small nodes need few bins: about one per two triangles (the sweeps cost as much as the
     * binning there). */
    int nb = n / 2 < b->opt->bins ? (n / 2 < 4 ? 4 : n / 2) : b->opt->bins;
    split best;
    bins bs;
    best.axis = -1;
    /* Far too deep (adversarial input) or all centroids equal: halve the set, which bounds
     * the depth by log2(n). */
    if (depth < HANDS__BVH_MAX_DEPTH - 34)
        best_split(b, begin, end, cb, nb, &bs, &best);
    if (best.axis < 0) {
        if (n <= maxleaf)
            return -1;
        int mid = begin + n / 2;
        bounds_of(b->refs, begin, mid, &child[0], &cchild[0]);
        bounds_of(b->refs, mid, end, &child[1], &cchild[1]);
        return mid;
    }
    double area = half_area(bounds);
    double split_cost = COST_TRAVERSE + COST_TRIANGLE * (area > 0 ? best.cost / area : n);
    if (n <= maxleaf && COST_TRIANGLE * n <= split_cost)
        return -1;
    int a = best.axis, i = begin, j = end - 1;
    cchild[0] = cchild[1] = empty_box;
    while (i <= j) {
        ref *r = &b->refs[i];
        if (bin_of(r->c[a], cb->lo[a], bs.scale[a], nb) <= best.bin) {
            grow(&cchild[0], r->c, r->c);
            i++;
        } else {
            ref t = *r;
            *r = b->refs[j], b->refs[j] = t;
            grow(&cchild[1], b->refs[j].c, b->refs[j].c);
            j--;
        }
    }
    child[0] = best.left, child[1] = best.right;
    return i;
}

/* Vertex k of leaf-order triangle i (written when its leaf was made). */
static const double *vertex_of(const builder *b, int i, int k) { return b->tri[i] + 3 * k; }

/* Twice the area times the unit normal of leaf-order triangle i. */
static v3 area_normal(const builder *b, int i)
{
    const double *a = vertex_of(b, i, 0), *p = vertex_of(b, i, 1), *c = vertex_of(b, i, 2);
    v3 e1 = v3_make(p[0] - a[0], p[1] - a[1], p[2] - a[2]), e2 = v3_make(c[0] - a[0], c[1] - a[1], c[2] - a[2]);
    return v3_cross(e1, e2);
}

/* Inverse by the adjugate; 0 when singular. */
static int invert3(const m3 *a, m3 *inv)
{
    const double(*m)[3] = a->m;
    double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1], c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    if (!(fabs(det) > 1e-6))
        return 0;
    double r = 1.0 / det;
    inv->m[0][0] = c00 * r, inv->m[1][0] = c01 * r, inv->m[2][0] = c02 * r;
    inv->m[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * r;
    inv->m[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * r;
    inv->m[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * r;
    inv->m[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * r;
    inv->m[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * r;
    inv->m[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * r;
    return 1;
}

/* Axes for an oriented box from the sum of its triangles' area normals: that normal and two
 * directions across it. Returns 0 when the normals cancel. */
static int obb_axes(v3 sum, v3 ax[3])
{
    double len = v3_norm(sum);
    if (!(len > 0))
        return 0;
    v3 n = v3_scale(sum, 1.0 / len);
    v3 pick = fabs(n.x) <= fabs(n.y) && fabs(n.x) <= fabs(n.z) ? v3_make(1, 0, 0)
              : (fabs(n.y) <= fabs(n.z) ? v3_make(0, 1, 0) : v3_make(0, 0, 1));
    v3 u = v3_normalize_or(v3_cross(n, pick), v3_make(1, 0, 0));
    ax[0] = u, ax[1] = v3_cross(n, u), ax[2] = n;
    return 1;
}

/* The oriented box (see hands__bvh_node) of triangles [begin, end). With the quantised axes as
 * columns of A, each vertex is solved as v = c + A y in double and the extents |y_k| are
 * rounded outward and padded, so the box holds the triangles for exactly the axes stored. */
static void make_obb(const builder *b, int begin, int end, v3 normal_sum, bool wanted, hands__bvh_node *node)
{
    memset(node->ax, 0, sizeof node->ax);
    node->pad = 0;
    node->e[0] = node->e[1] = node->e[2] = INFINITY;
    v3 ax[3];
    if (!wanted || end - begin > HANDS__BVH_OBB_MAX || !obb_axes(normal_sum, ax))
        return;
    m3 a; /* columns: the quantised axes */
    for (int k = 0; k < 3; k++) {
        const double q[3] = {ax[k].x, ax[k].y, ax[k].z};
        for (int j = 0; j < 3; j++)
            node->ax[k][j] = (int16_t)lrint(q[j] * 32767.0);
        v3 d = hands__bvh_axis(node, k);
        a.m[0][k] = d.x, a.m[1][k] = d.y, a.m[2][k] = d.z;
    }
    v3 c, h;
    hands__bvh_node_centre(node, &c, &h);
    m3 inv;
    if (!invert3(&a, &inv))
        return;
    double e[3] = {0, 0, 0};
    for (int i = begin; i < end; i++)
        for (int j = 0; j < 3; j++) {
            const double *v = vertex_of(b, i, j);
            v3 y = m3_apply(&inv, v3_make(v[0] - c.x, v[1] - c.y, v[2] - c.z));
            e[0] = max2(e[0], fabs(y.x)), e[1] = max2(e[1], fabs(y.y)), e[2] = max2(e[2], fabs(y.z));
        }
    for (int k = 0; k < 3; k++)
        node->e[k] = round_up(e[k] * (1 + 1e-9) + b->pad);
}

/* Builds node ni over refs [begin, end), post-order: a leaf writes its triangles in leaf
 * order, then every node gets its oriented box from them. Returns the sum of the triangles'
 * area normals. */
static v3 build_node(builder *b, int ni, int begin, int end, const box *bounds, const box *cb, int depth)
{
    hands__bvh_node *node = &b->nodes[ni];
    for (int k = 0; k < 3; k++)
        node->lo[k] = round_down(bounds->lo[k] - b->pad), node->hi[k] = round_up(bounds->hi[k] + b->pad);
    if (depth > b->depth)
        b->depth = depth;
    box child[2], cchild[2];
    int mid = end - begin > 1 ? split_node(b, begin, end, bounds, cb, depth, child, cchild) : -1;
    v3 sum = v3_make(0, 0, 0);
    if (mid < 0) {
        node->first = begin, node->count = end - begin;
        b->leaf_count++;
        for (int i = begin; i < end; i++) {
            const int *t = b->mesh->triangles + 3 * b->refs[i].id;
            for (int j = 0; j < 3; j++)
                memcpy(b->tri[i] + 3 * j, b->mesh->vertices + 3 * t[j], 3 * sizeof(double));
            b->tri_id[i] = b->refs[i].id;
            sum = v3_add(sum, area_normal(b, i));
        }
    } else {
        int left = b->node_count;
        b->node_count += 2;
        node->first = left, node->count = 0;
        sum = v3_add(build_node(b, left, begin, mid, &child[0], &cchild[0], depth + 1),
                     build_node(b, left + 1, mid, end, &child[1], &cchild[1], depth + 1));
    }
    /* The 4-wide collapse keeps the nodes at even depths and the leaves (see bvh.c); inner
     * nodes at odd depths are skipped, so their oriented boxes would go unused. */
    make_obb(b, begin, end, sum, mid < 0 || depth % 2 == 0, node);
    return sum;
}

/* Per-triangle boxes and centroids of the source mesh. */
static void make_refs(const hands_mesh *m, ref *refs)
{
    for (int t = 0; t < m->triangle_count; t++) {
        ref *r = &refs[t];
        r->b = empty_box;
        for (int j = 0; j < 3; j++) {
            const double *v = m->vertices + 3 * m->triangles[3 * t + j];
            grow(&r->b, v, v);
        }
        for (int k = 0; k < 3; k++)
            r->c[k] = 0.5 * (r->b.lo[k] + r->b.hi[k]);
        r->id = t;
    }
}

/* Traversals test boxes in double against float bounds; a pad far above any rounding error
 * of those tests (1e-16 of the coordinates) keeps every box conservative. */
static double box_pad(const hands_mesh *m)
{
    double big = 0;
    for (long i = 0; i < 3L * m->vertex_count; i++)
        big = max2(big, fabs(m->vertices[i]));
    return 1e-12 * big;
}

hands_status hands__sah_build(const hands_mesh *m, const hands_bvh_options *o, double (*tri)[9], int *tri_id,
                              hands__sah_tree *out, hands_error *err)
{
    size_t n = (size_t)m->triangle_count;
    builder b = {o, m, hands__big_alloc(n * sizeof(ref), 64, NULL), NULL, tri, tri_id, 2, 0, 0, 0.0};
    b.nodes = hands__big_alloc((2 * n + 2) * sizeof(hands__bvh_node), 64, NULL);
    if (!b.refs || !b.nodes) {
        free(b.refs), free(b.nodes);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "bvh: out of memory for %zu triangles", n);
    }
    make_refs(m, b.refs);
    b.pad = box_pad(m);
    memset(&b.nodes[1], 0, sizeof b.nodes[1]);
    box bounds, cb;
    bounds_of(b.refs, 0, (int)n, &bounds, &cb);
    build_node(&b, 0, 0, (int)n, &bounds, &cb, 0);
    out->lo = v3_make(bounds.lo[0], bounds.lo[1], bounds.lo[2]);
    out->hi = v3_make(bounds.hi[0], bounds.hi[1], bounds.hi[2]);
    out->nodes = b.nodes;
    out->node_count = b.node_count;
    out->leaf_count = b.leaf_count;
    out->depth = b.depth;
    free(b.refs);
    return HANDS_OK;
}
