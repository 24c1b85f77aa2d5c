/* Distance traversals of the 4-wide BVH: closest surface point to a point, closest pair to a
 * segment. Each keeps a fixed-size stack of (slot, lower bound) on the C stack: no allocation,
 * no shared state, so threads may traverse one index at once. A visit bounds the four children
 * of a block at once, pushes those that may beat the best distance so far, nearest on top, and
 * starts loading what they will need; subtrees whose bound reaches the best are dropped.
 *
 * The bounds are computed in float (four lanes) and then lowered by a margin far above float
 * rounding, so they stay strictly below the true distance: no subtree that could win (or tie)
 * is ever dropped, and the answers are the exact double-precision ones. */
#include <stdint.h>
#include <string.h>

#include "core/error.h"
#include "geom/bvh.h"
#include "geom/simd4.h"
#include "geom/tri_dist.h"

/* A stack entry: the lower bound's float bits above the slot, so that entries order by bound
 * as plain integers (bounds are never negative). */
typedef uint64_t entry;

static inline entry make_entry(float lb2, int slot)
{
    uint32_t bits;
    memcpy(&bits, &lb2, sizeof bits);
    return (uint64_t)bits << 32 | (uint32_t)slot;
}
static inline double entry_lb2(entry e)
{
    uint32_t bits = (uint32_t)(e >> 32);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}
static inline int entry_slot(entry e) { return (int)(uint32_t)e; }

/* A point (d = 0) or segment query, in float for the bounds. */
/* Lanes of query4.f: each value repeated four times, ready to load. */
enum { Q_P0 = 0, Q_D = 3, Q_LO = 6, Q_HI = 9, Q_INV_LEN2 = 12, Q_MARGIN = 13, Q_COUNT = 14 };

typedef struct query4 {
    v3 p0, p1, d;
    double inv_len2; /* 1 / |d|^2, 0 for a point */
    _Alignas(16) float f[Q_COUNT][4]; /* p0, d, segment box lo / hi, 1/|d|^2, the margin (m) */
} query4;

static void splat(query4 *q, int k, float x)
{
    for (int j = 0; j < 4; j++)
        q->f[k][j] = x;
}

static query4 make_query(const hands_bvh *bvh, v3 p0, v3 p1)
{
    query4 q;
    q.p0 = p0, q.p1 = p1, q.d = v3_sub(p1, p0);
    double len2 = v3_norm2(q.d);
    q.inv_len2 = len2 > 0 ? 1.0 / len2 : 0.0;
    const double a[3] = {p0.x, p0.y, p0.z}, b[3] = {p1.x, p1.y, p1.z};
    double size = bvh->scale;
    for (int k = 0; k < 3; k++) {
        splat(&q, Q_P0 + k, (float)a[k]), splat(&q, Q_D + k, (float)(b[k] - a[k]));
        splat(&q, Q_LO + k, (float)(a[k] < b[k] ? a[k] : b[k])), splat(&q, Q_HI + k, (float)(a[k] < b[k] ? b[k] : a[k]));
        size = fmax(size, fmax(fabs(a[k]), fabs(b[k])));
    }
    splat(&q, Q_INV_LEN2, (float)q.inv_len2);
    /* Each float operation is off by at most 6e-8 of the sizes involved, which are at most
     * `size`; the bound takes about twenty of them. 4e-6 of the size covers that many times
     * over and costs nothing measurable in pruning (0.4 micrometres on a 0.1 m object). */
    splat(&q, Q_MARGIN, (float)(4e-6 * size) + 1e-30f);
    return q;
}

/* Lower bounds of the squared distance from the query to the triangles below each lane:
 * the larger of the gap between the query's box and the lane's box, and a separating-axis gap
 * along u, the unit vector from the query point nearest the box centre c to c. Along u the
 * segment reaches no further than that point (u is normal to the segment there, or the point
 * is the end the segment leaves from); the lane reaches within
 * min(sum_k h_k |u_k|, sum_k e_k |a_k . u|) of c (axis-aligned box, oriented box). With w the
 * offset from that point to c: gap = (|w|^2 - reach(w)) / |w|. */
static inline void block_lb2(const hands__bvh_block *b, const query4 *q, float out[HANDS__BVH_WIDTH])
{
    const f4 zero = f4_set(0.0f), half = f4_set(0.5f);
    f4 lo[3], hi[3], w[3];
    f4 g2 = zero, reach_a = zero, reach_o = zero, along = zero;
    for (int k = 0; k < 3; k++) {
        lo[k] = f4_load(b->lo[k]), hi[k] = f4_load(b->hi[k]);
        f4 g = f4_max(f4_max(f4_sub(lo[k], f4_load(q->f[Q_HI + k])), f4_sub(f4_load(q->f[Q_LO + k]), hi[k])), zero);
        g2 = f4_add(g2, f4_mul(g, g));
        w[k] = f4_sub(f4_mul(f4_add(lo[k], hi[k]), half), f4_load(q->f[Q_P0 + k])); /* centre - p0 */
        along = f4_add(along, f4_mul(w[k], f4_load(q->f[Q_D + k])));
    }
    f4 t = f4_min(f4_max(f4_mul(along, f4_load(q->f[Q_INV_LEN2])), zero), f4_set(1.0f));
    f4 w2 = zero;
    for (int k = 0; k < 3; k++) {
        w[k] = f4_sub(w[k], f4_mul(t, f4_load(q->f[Q_D + k])));
        w2 = f4_add(w2, f4_mul(w[k], w[k]));
        reach_a = f4_add(reach_a, f4_mul(f4_mul(f4_sub(hi[k], lo[k]), half), f4_abs(w[k])));
    }
    for (int k = 0; k < 3; k++) {
        f4 dot = f4_add(f4_add(f4_mul(f4_load(b->ax[3 * k]), w[0]), f4_mul(f4_load(b->ax[3 * k + 1]), w[1])),
                        f4_mul(f4_load(b->ax[3 * k + 2]), w[2]));
        reach_o = f4_add(reach_o, f4_mul(f4_load(b->e[k]), f4_abs(dot)));
    }
    f4 reach = f4_min(reach_a, reach_o);
    f4 gap = f4_div(f4_sub(w2, reach), f4_sqrt(f4_max(w2, f4_set(1e-30f))));
    f4 lb = f4_max(f4_sub(f4_max(f4_sqrt(g2), gap), f4_load(q->f[Q_MARGIN])), zero);
    f4_store(out, f4_mul(lb, lb));
}

/* Starts loading what a visit of the slot will read: its block, or its first triangle. */
static inline void prefetch_slot(const hands_bvh *bvh, int slot)
{
    const hands__bvh_block *b = &bvh->blocks[hands__slot_block(slot)];
    int j = hands__slot_lane(slot);
    if (b->count[j] > 0) {
        const char *p = (const char *)bvh->tri[b->first[j]];
        for (size_t k = 0; k < (size_t)b->count[j] * sizeof *bvh->tri + 63; k += 64)
            __builtin_prefetch(p + k);
    } else {
        const char *p = (const char *)&bvh->blocks[b->first[j]];
        for (size_t k = 0; k < sizeof(hands__bvh_block); k += 64)
            __builtin_prefetch(p + k);
    }
}

#define ORDER(a, b)                                                                                                \
    do {                                                                                                           \
        entry lo_ = (a) < (b) ? (a) : (b), hi_ = (a) < (b) ? (b) : (a);                                            \
        (a) = lo_, (b) = hi_;                                                                                      \
    } while (0)

/* Bounds block blk's lanes and pushes those below best2, farthest first (so the nearest is on
 * top), starting to load what each will need. Branch-free up to the pushes: which lanes pass,
 * and their order, differ from visit to visit and would defeat branch prediction. */
static inline void push_block(const hands_bvh *bvh, const query4 *q, int blk, double best2, entry *stack, int *sp)
{
    const hands__bvh_block *b = &bvh->blocks[blk];
    float lb[HANDS__BVH_WIDTH];
    block_lb2(b, q, lb);
    /* at or above best2 (float rounding is below 6e-8 of it); the pop compares exactly */
    float limit = (float)(best2 * (1 + 2e-7));
    entry c[HANDS__BVH_WIDTH];
    int n = 0;
    for (int j = 0; j < HANDS__BVH_WIDTH; j++) {
        int keep = (lb[j] < limit) & (b->count[j] >= 0);
        c[j] = keep ? make_entry(lb[j], HANDS__BVH_WIDTH * blk + j) : UINT64_MAX;
        n += keep;
    }
    ORDER(c[0], c[1]);
    ORDER(c[2], c[3]);
    ORDER(c[0], c[2]);
    ORDER(c[1], c[3]);
    ORDER(c[1], c[2]);
    for (int i = n - 1; i >= 0; i--) {
        stack[(*sp)++] = c[i];
        prefetch_slot(bvh, entry_slot(c[i]));
    }
}

/* Exact ties (parallel walls are common in modelled objects) go to the lower source index, so
 * the answer does not depend on the walk order. Every bound here is strictly conservative
 * (padded boxes, the float margin, margins on the triangle tests), so no tied triangle is ever
 * pruned. */
static inline int nearer_tie(const hands_bvh *bvh, int i, int current)
{
    return current < 0 || bvh->tri_id[i] < bvh->tri_id[current];
}

/* ------------------------------------------------------------ closest point ---------- */

static void leaf_point(const hands_bvh *bvh, v3 p, int first, int count, hands__closest *out)
{
    for (int i = first; i < first + count; i++) {
        v3 q;
        int f;
        double d2 = hands__point_triangle(p, hands__bvh_vertex(bvh, i, 0), hands__bvh_vertex(bvh, i, 1),
                                          hands__bvh_vertex(bvh, i, 2), &q, &f);
        if (d2 < out->d2 || (d2 == out->d2 && nearer_tie(bvh, i, out->tri)))
            out->d2 = d2, out->q = q, out->tri = i, out->feature = f;
    }
}

void hands__bvh_closest_point(const hands_bvh *bvh, v3 p, double bound2, hands__closest *out)
{
    query4 q = make_query(bvh, p, p);
    entry stack[HANDS__BVH_STACK];
    int sp = 0;
    out->d2 = bound2, out->s = 0, out->tri = -1, out->feature = 0, out->q = p;
    push_block(bvh, &q, 0, out->d2, stack, &sp);
    while (sp > 0) {
        entry e = stack[--sp];
        if (entry_lb2(e) >= out->d2)
            continue;
        const hands__bvh_block *b = &bvh->blocks[hands__slot_block(entry_slot(e))];
        int j = hands__slot_lane(entry_slot(e));
        if (b->count[j] > 0)
            leaf_point(bvh, p, b->first[j], b->count[j], out);
        else
            push_block(bvh, &q, b->first[j], out->d2, stack, &sp);
    }
}

/* ------------------------------------------------------------ closest segment pair --- */

/* Whether the separating-axis gap along the unit vector u from the segment point nearest the
 * centroid c to c proves the triangle no nearer than sqrt(best2): the triangle reaches within
 * max_k (c - v_k).u of c along -u. Much tighter than the triangle's box when it is tilted. */
static inline int segment_triangle_beyond(const hands_bvh *bvh, const query4 *s, int i, double best2)
{
    v3 a = hands__bvh_vertex(bvh, i, 0), b = hands__bvh_vertex(bvh, i, 1), c = hands__bvh_vertex(bvh, i, 2);
    v3 cen = v3_scale(v3_add(v3_add(a, b), c), 1.0 / 3.0), pc = v3_sub(cen, s->p0);
    double u = v3_dot(pc, s->d) * s->inv_len2;
    u = u < 0 ? 0 : (u > 1 ? 1 : u);
    v3 w = v3_sub(pc, v3_scale(s->d, u));
    double w2 = v3_norm2(w);
    double ra = v3_dot(v3_sub(cen, a), w), rb = v3_dot(v3_sub(cen, b), w), rc = v3_dot(v3_sub(cen, c), w);
    double reach = ra > rb ? (ra > rc ? ra : rc) : (rb > rc ? rb : rc);
    return w2 > reach && (w2 - reach) * (w2 - reach) > best2 * w2 * (1 + 1e-9); /* margin: see nearer_tie */
}

static void leaf_segment(const hands_bvh *bvh, const query4 *s, int first, int count, hands__closest *out)
{
    for (int i = first; i < first + count; i++) {
        if (segment_triangle_beyond(bvh, s, i, out->d2))
            continue;
        double u;
        v3 q;
        int f;
        double d2 = hands__segment_triangle(s->p0, s->p1, hands__bvh_vertex(bvh, i, 0), hands__bvh_vertex(bvh, i, 1),
                                            hands__bvh_vertex(bvh, i, 2), out->d2, &u, &q, &f);
        if (d2 < out->d2 || (d2 == out->d2 && nearer_tie(bvh, i, out->tri))) {
            out->d2 = d2, out->s = u, out->q = q, out->tri = i, out->feature = f;
            if (d2 == 0)
                return;
        }
    }
}

/* The walk of hands__bvh_closest_point written out again, stopping at a crossing: one walk
 * shared through an inlined function with a leaf callback measured 8% slower on the capsule
 * benchmark. */
void hands__bvh_closest_segment(const hands_bvh *bvh, v3 p0, v3 p1, hands__closest *out)
{
    query4 q = make_query(bvh, p0, p1);
    entry stack[HANDS__BVH_STACK];
    int sp = 0;
    out->d2 = INFINITY, out->s = 0, out->tri = -1, out->feature = 0, out->q = p0;
    push_block(bvh, &q, 0, out->d2, stack, &sp);
    while (sp > 0) {
        entry e = stack[--sp];
        if (entry_lb2(e) >= out->d2)
            continue;
        const hands__bvh_block *b = &bvh->blocks[hands__slot_block(entry_slot(e))];
        int j = hands__slot_lane(entry_slot(e));
        if (b->count[j] > 0) {
            leaf_segment(bvh, &q, b->first[j], b->count[j], out);
            if (out->d2 == 0)
                return; /* crossing: nothing is nearer */
        } else {
            push_block(bvh, &q, b->first[j], out->d2, stack, &sp);
        }
    }
}

/* ------------------------------------------------------------ public query ----------- */

static hands_status bad(hands_error *err, const char *what) { return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s", what); }

hands_status hands_mesh_closest_point(const hands_bvh *bvh, hands_vec3 p, hands_point_result *out, hands_error *err)
{
    if (!bvh || !out)
        return bad(err, "closest point: bvh or out is NULL");
    if (!hands__bvh_in_range(p))
        return bad(err, "closest point: the query point is not finite or lies 1e15 m or more from the origin");
    hands__closest c;
    hands__bvh_closest_point(bvh, p, INFINITY, &c);
    out->distance = sqrt(c.d2);
    out->point = c.q;
    out->triangle = bvh->tri_id[c.tri];
    out->inside = bvh->solid ? (c.d2 > 0 && hands__bvh_inside_at(bvh, p, &c)) : -1;
    out->signed_distance = out->inside == 1 ? -out->distance : out->distance;
    return HANDS_OK;
}
