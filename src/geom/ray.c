/* Ray traversals of the 4-wide BVH: first hit, all crossings of a segment, crossing parity for
 * inside tests. Fixed-size stacks on the C stack, no allocation, no shared state. */
#include "core/error.h"
#include "geom/bvh.h"
#include "geom/tri_dist.h"

/* fmin / fmax are library calls under strict C11 (NaN rules); inputs here are never NaN. */
static inline double min2(double a, double b) { return a < b ? a : b; }
static inline double max2(double a, double b) { return a > b ? a : b; }

typedef struct rayq {
    v3 o, d, inv;
} rayq;

static rayq make_ray(v3 o, v3 d)
{
    /* A zero component becomes a tiny one of the same sign: the slab test then sees
     * huge but finite products (never 0 * inf). */
    double tiny = 1e-300;
    v3 s = v3_make(fabs(d.x) < tiny ? copysign(tiny, d.x) : d.x, fabs(d.y) < tiny ? copysign(tiny, d.y) : d.y,
                   fabs(d.z) < tiny ? copysign(tiny, d.z) : d.z);
    rayq r = {o, d, v3_make(1.0 / s.x, 1.0 / s.y, 1.0 / s.z)};
    return r;
}

/* Whether the ray meets the node's box for some t in [0, tmax]. */
/* Whether the ray meets lane j's box for some t in [0, tmax]. */
static inline int ray_box(const rayq *r, const hands__bvh_block *b, int j, double tmax)
{
    double t0 = ((double)b->lo[0][j] - r->o.x) * r->inv.x, t1 = ((double)b->hi[0][j] - r->o.x) * r->inv.x;
    double tn = min2(t0, t1), tf = max2(t0, t1);
    t0 = ((double)b->lo[1][j] - r->o.y) * r->inv.y, t1 = ((double)b->hi[1][j] - r->o.y) * r->inv.y;
    tn = max2(tn, min2(t0, t1)), tf = min2(tf, max2(t0, t1));
    t0 = ((double)b->lo[2][j] - r->o.z) * r->inv.z, t1 = ((double)b->hi[2][j] - r->o.z) * r->inv.z;
    tn = max2(tn, min2(t0, t1)), tf = min2(tf, max2(t0, t1));
    return tn <= tf && tf >= 0 && tn <= tmax;
}

/* Calls visit(ctx, first, count) for every leaf (triangles [first, first + count)) whose box
 * the ray meets within [0, *tmax]; visit may shrink *tmax (first-hit search). */
typedef void (*leaf_fn)(void *ctx, const hands_bvh *bvh, int first, int count, double *tmax);

static void ray_traverse(const hands_bvh *bvh, const rayq *r, double *tmax, leaf_fn visit, void *ctx)
{
    int stack[HANDS__BVH_STACK];
    int sp = 0, blk = 0;
    for (;;) {
        const hands__bvh_block *b = &bvh->blocks[blk];
        for (int j = 0; j < HANDS__BVH_WIDTH; j++)
            if (b->count[j] >= 0 && ray_box(r, b, j, *tmax))
                stack[sp++] = HANDS__BVH_WIDTH * blk + j;
        for (blk = -1; blk < 0;) {
            if (sp == 0)
                return;
            int slot = stack[--sp], j = hands__slot_lane(slot);
            b = &bvh->blocks[hands__slot_block(slot)];
            if (b->count[j] == 0)
                blk = b->first[j];
            else if (ray_box(r, b, j, *tmax)) /* *tmax may have shrunk since the push */
                visit(ctx, bvh, b->first[j], b->count[j], tmax);
        }
    }
}

typedef struct first_hit {
    const rayq *r;
    double t;
    int tri;
} first_hit;

static void leaf_first_hit(void *ctx, const hands_bvh *bvh, int first, int count, double *tmax)
{
    first_hit *h = ctx;
    for (int i = first; i < first + count; i++) {
        double t;
        if (hands__line_triangle(h->r->o, h->r->d, hands__bvh_vertex(bvh, i, 0), hands__bvh_vertex(bvh, i, 1),
                                 hands__bvh_vertex(bvh, i, 2), &t, NULL) &&
            t >= 0 && t <= *tmax) {
            *tmax = t;
            h->t = t, h->tri = i;
        }
    }
}

typedef struct crossings {
    const rayq *r;
    double *t;
    int *tri;
    int count, max;
} crossings;

/* Keeps the max smallest parameters, sorted, by insertion. */
static void leaf_crossings(void *ctx, const hands_bvh *bvh, int first, int count, double *tmax)
{
    crossings *c = ctx;
    (void)tmax;
    for (int i = first; i < first + count; i++) {
        double t;
        if (!hands__line_triangle(c->r->o, c->r->d, hands__bvh_vertex(bvh, i, 0), hands__bvh_vertex(bvh, i, 1),
                                  hands__bvh_vertex(bvh, i, 2), &t, NULL) ||
            !(t >= 0 && t <= 1))
            continue;
        if (c->count == c->max && t >= c->t[c->max - 1])
            continue;
        int k = c->count < c->max ? c->count++ : c->max - 1;
        for (; k > 0 && c->t[k - 1] > t; k--)
            c->t[k] = c->t[k - 1], c->tri[k] = c->tri[k - 1];
        c->t[k] = t, c->tri[k] = i;
    }
}

int hands__bvh_crossings(const hands_bvh *bvh, v3 p0, v3 p1, double *t, int *tri, int max)
{
    rayq r = make_ray(p0, v3_sub(p1, p0));
    crossings c = {&r, t, tri, 0, max};
    double tmax = 1.0;
    if (max > 0)
        ray_traverse(bvh, &r, &tmax, leaf_crossings, &c);
    return c.count;
}

typedef struct parity {
    const rayq *r;
    int count;
    int grazed; /* some hit lay exactly on an edge or vertex, or at the origin */
} parity;

static void leaf_parity(void *ctx, const hands_bvh *bvh, int first, int count, double *tmax)
{
    parity *p = ctx;
    (void)tmax;
    for (int i = first; i < first + count; i++) {
        double t;
        int edge;
        if (hands__line_triangle(p->r->o, p->r->d, hands__bvh_vertex(bvh, i, 0), hands__bvh_vertex(bvh, i, 1),
                                 hands__bvh_vertex(bvh, i, 2), &t, &edge) &&
            t >= 0) {
            p->count += t > 0;
            p->grazed |= edge || t == 0;
        }
    }
}

/* Six near-axis directions, tilted by irrational-looking amounts so that they do not run
 * along the grid lines of axis-aligned meshes. */
static const double ray_dirs[6][3] = {
    {1, 0.0213, 0.0397},  {-1, -0.0347, 0.0181}, {0.0289, 1, -0.0163},
    {-0.0137, -1, 0.0311}, {0.0371, -0.0229, 1}, {-0.0193, 0.0263, -1},
};

/* Direction indices ordered by the distance from p to the bounds along them (shortest rays
 * cross the fewest boxes). */
static void order_dirs(const hands_bvh *bvh, v3 p, int order[6])
{
    double len[6] = {bvh->hi.x - p.x, p.x - bvh->lo.x, bvh->hi.y - p.y, p.y - bvh->lo.y, bvh->hi.z - p.z,
                     p.z - bvh->lo.z};
    for (int i = 0; i < 6; i++)
        order[i] = i;
    for (int i = 1; i < 6; i++)
        for (int j = i; j > 0 && len[order[j]] < len[order[j - 1]]; j--) {
            int t = order[j];
            order[j] = order[j - 1], order[j - 1] = t;
        }
}

/* Parity of the crossings along direction k; *grazed when the count cannot be trusted. */
static int ray_parity(const hands_bvh *bvh, v3 p, int k, int *grazed)
{
    rayq r = make_ray(p, v3_make(ray_dirs[k][0], ray_dirs[k][1], ray_dirs[k][2]));
    parity c = {&r, 0, 0};
    double tmax = INFINITY;
    ray_traverse(bvh, &r, &tmax, leaf_parity, &c);
    *grazed = c.grazed;
    return c.count & 1;
}

/* Majority of `votes` trusted parities (grazing rays replaced while directions remain). */
static bool parity_vote(const hands_bvh *bvh, v3 p, int votes)
{
    int order[6], in = 0, cast = 0, spare = 6 - votes;
    order_dirs(bvh, p, order);
    for (int i = 0; i < 6 && cast < votes; i++) {
        int grazed, odd = ray_parity(bvh, p, order[i], &grazed);
        if (grazed && spare > 0) {
            spare--;
            continue;
        }
        in += odd, cast++;
    }
    return 2 * in > cast;
}

bool hands__bvh_contains(const hands_bvh *bvh, v3 p) { return parity_vote(bvh, p, 3); }

bool hands__bvh_inside_at(const hands_bvh *bvh, v3 p, const hands__closest *c)
{
    if (c->feature == HANDS__TRI_FACE && c->tri >= 0) {
        double side = v3_dot(v3_sub(p, c->q), hands__bvh_face_normal(bvh, c->tri)) * bvh->outward;
        if (side != 0)
            return side < 0;
    }
    /* On a watertight mesh one trusted ray is exact. */
    return parity_vote(bvh, p, 1);
}

/* ------------------------------------------------------------ public queries --------- */

static hands_status bad(hands_error *err, const char *what) { return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s", what); }

hands_status hands_mesh_ray_cast(const hands_bvh *bvh, hands_vec3 origin, hands_vec3 dir, double t_max,
                                 hands_ray_hit *hit, hands_error *err)
{
    if (!bvh || !hit)
        return bad(err, "ray cast: bvh or hit is NULL");
    if (!hands__bvh_in_range(origin) || !v3_isfinite(dir) || v3_norm2(dir) == 0 || isnan(t_max) || t_max < 0)
        return bad(err, "ray cast: origin must be finite and within 1e15 m of the origin, dir finite and non-zero, "
                        "t_max >= 0");
    rayq r = make_ray(origin, dir);
    first_hit h = {&r, INFINITY, -1};
    double tmax = t_max;
    ray_traverse(bvh, &r, &tmax, leaf_first_hit, &h);
    hit->hit = h.tri >= 0;
    hit->t = h.tri >= 0 ? h.t : INFINITY;
    hit->triangle = h.tri >= 0 ? bvh->tri_id[h.tri] : -1;
    hit->point = h.tri >= 0 ? v3_madd(origin, dir, h.t) : origin;
    hit->normal = h.tri >= 0 ? hands__bvh_face_normal(bvh, h.tri) : v3_make(0, 0, 0);
    return HANDS_OK;
}

hands_status hands_mesh_contains(const hands_bvh *bvh, hands_vec3 p, bool *inside, hands_error *err)
{
    if (!bvh || !inside)
        return bad(err, "contains: bvh or inside is NULL");
    if (!hands__bvh_in_range(p))
        return bad(err, "contains: the query point is not finite or lies 1e15 m or more from the origin");
    *inside = hands__bvh_contains(bvh, p);
    return HANDS_OK;
}
