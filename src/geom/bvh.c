/* The public BVH: input checks, the 4-wide tree collapsed from the binary SAH tree
 * (bvh_sah.c), the solid check (bvh_solid.c), sizes and info. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "geom/bigmem.h"
#include "geom/bvh.h"
#include "geom/bvh_sah.h"
#include "geom/bvh_solid.h"

#define MAX_BINS 64

hands_bvh_options hands_bvh_defaults(void)
{
    hands_bvh_options o = {4, 16, true};
    return o;
}

static hands_status check_input(const hands_mesh *mesh, const hands_bvh_options *o, hands_error *err)
{
    if (o->max_leaf_triangles < 1 || o->max_leaf_triangles > 16)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "bvh: max_leaf_triangles %d is outside 1..16",
                           o->max_leaf_triangles);
    if (o->bins < 4 || o->bins > MAX_BINS)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "bvh: bins %d is outside 4..%d", o->bins, MAX_BINS);
    if (mesh->triangle_count < 1 || !mesh->triangles || !mesh->vertices)
        return hands__fail(err, HANDS_ERR_BAD_MESH, "bvh: the mesh has no triangles");
    for (long i = 0; i < 3L * mesh->vertex_count; i++)
        if (!(fabs(mesh->vertices[i]) < HANDS__BVH_MAX_COORD))
            return hands__fail(err, HANDS_ERR_BAD_MESH,
                               "bvh: vertex %ld has coordinate %g: not finite, or %g m or more from the origin", i / 3,
                               mesh->vertices[i], HANDS__BVH_MAX_COORD);
    for (long i = 0; i < 3L * mesh->triangle_count; i++)
        if (mesh->triangles[i] < 0 || mesh->triangles[i] >= mesh->vertex_count)
            return hands__fail(err, HANDS_ERR_BAD_MESH, "bvh: triangle %ld has vertex index %d outside [0, %d)",
                               i / 3, mesh->triangles[i], mesh->vertex_count);
    return HANDS_OK;
}

/* ---- collapsing the binary tree into blocks of four ---- */

/* The binary nodes a block for inner node x holds: its children, each replaced by its own two
 * children unless it is a leaf (x itself when x is a leaf: the root of a one-leaf tree). */
static int block_sources(const hands__sah_tree *t, int x, int src[HANDS__BVH_WIDTH])
{
    const hands__bvh_node *n = &t->nodes[x];
    int k = 0;
    if (n->count) {
        src[k++] = x;
        return k;
    }
    for (int c = n->first; c <= n->first + 1; c++) {
        if (t->nodes[c].count) {
            src[k++] = c;
        } else {
            src[k++] = t->nodes[c].first;
            src[k++] = t->nodes[c].first + 1;
        }
    }
    return k;
}

static int count_blocks(const hands__sah_tree *t, int x)
{
    int src[HANDS__BVH_WIDTH], k = block_sources(t, x, src), blocks = 1;
    for (int j = 0; j < k; j++)
        if (!t->nodes[src[j]].count)
            blocks += count_blocks(t, src[j]);
    return blocks;
}

typedef struct collapser {
    const hands__sah_tree *t;
    hands__bvh_block *out;
    int blocks, slots, depth;
} collapser;

/* A float at or above x (see bvh_sah.c). */
static float round_up_f(double x) { return (float)(x + fabs(x) * 1.2e-7 + 1e-30); }

/* Lane j of block b from binary node n (first/count set by the caller). */
static void put_lane(hands__bvh_block *b, int j, const hands__bvh_node *n)
{
    for (int k = 0; k < 3; k++)
        b->lo[k][j] = n->lo[k], b->hi[k][j] = n->hi[k];
    if (n->e[0] < INFINITY) {
        for (int k = 0; k < 3; k++) {
            v3 a = hands__bvh_axis(n, k);
            b->ax[3 * k][j] = (float)a.x, b->ax[3 * k + 1][j] = (float)a.y, b->ax[3 * k + 2][j] = (float)a.z;
            b->e[k][j] = n->e[k];
        }
        return;
    }
    /* No oriented box: the axis-aligned one stands in (the bounds take the nearer of the two). */
    for (int k = 0; k < 3; k++) {
        for (int c = 0; c < 3; c++)
            b->ax[3 * k + c][j] = k == c ? 1.0f : 0.0f;
        b->e[k][j] = round_up_f(0.5 * ((double)n->hi[k] - (double)n->lo[k]));
    }
}

static void empty_lane(hands__bvh_block *b, int j)
{
    for (int k = 0; k < 3; k++)
        b->lo[k][j] = b->hi[k][j] = HANDS__BVH_EMPTY_AT, b->e[k][j] = 0;
    for (int k = 0; k < 9; k++)
        b->ax[k][j] = 0;
    b->first[j] = 0, b->count[j] = -1;
}

/* Writes the block for binary node x (depth: its depth in blocks) and returns its index. */
static int collapse(collapser *c, int x, int depth)
{
    int blk = c->blocks++, src[HANDS__BVH_WIDTH], k = block_sources(c->t, x, src);
    hands__bvh_block *b = &c->out[blk];
    if (depth > c->depth)
        c->depth = depth;
    for (int j = 0; j < HANDS__BVH_WIDTH; j++) {
        if (j >= k) {
            empty_lane(b, j);
            continue;
        }
        const hands__bvh_node *n = &c->t->nodes[src[j]];
        put_lane(b, j, n);
        b->first[j] = n->first, b->count[j] = n->count;
        c->slots++;
    }
    for (int j = 0; j < k; j++)
        if (b->count[j] == 0)
            b->first[j] = collapse(c, src[j], depth + 1);
    return blk;
}

static hands_status build_wide(const hands_mesh *m, const hands_bvh_options *o, hands_bvh *bvh, hands_error *err)
{
    size_t n = (size_t)m->triangle_count;
    size_t held_tri, held_id;
    bvh->tri = hands__big_alloc(n * sizeof *bvh->tri, 64, &held_tri);
    bvh->tri_id = hands__big_alloc(n * sizeof(int), 64, &held_id);
    if (!bvh->tri || !bvh->tri_id)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "bvh: out of memory for %zu triangles", n);
    hands__sah_tree t;
    hands_status st = hands__sah_build(m, o, bvh->tri, bvh->tri_id, &t, err);
    if (st)
        return st;
    int blocks = count_blocks(&t, 0);
    size_t held_nodes;
    bvh->blocks = hands__big_alloc((size_t)blocks * sizeof(hands__bvh_block), 64, &held_nodes);
    if (!bvh->blocks) {
        free(t.nodes);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "bvh: out of memory for %d blocks", blocks);
    }
    collapser c = {&t, bvh->blocks, 0, 0, 0};
    collapse(&c, 0, 0);
    bvh->triangle_count = (int)n;
    bvh->block_count = c.blocks;
    bvh->slot_count = c.slots;
    bvh->leaf_count = t.leaf_count;
    bvh->depth = c.depth;
    bvh->lo = t.lo, bvh->hi = t.hi;
    bvh->scale = fmax(fmax(fmax(fabs(t.lo.x), fabs(t.lo.y)), fmax(fabs(t.lo.z), fabs(t.hi.x))),
                      fmax(fabs(t.hi.y), fabs(t.hi.z)));
    bvh->bytes = sizeof *bvh + held_nodes + held_tri + held_id;
    free(t.nodes);
    return HANDS_OK;
}

hands_status hands_bvh_build(const hands_mesh *mesh, const hands_bvh_options *opt, hands_bvh **out,
                             hands_error *err)
{
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "bvh: out is NULL");
    *out = NULL;
    if (!mesh)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "bvh: mesh is NULL");
    hands_bvh_options o = opt ? *opt : hands_bvh_defaults();
    hands_status st = check_input(mesh, &o, err);
    if (st)
        return st;
    hands_bvh *bvh = calloc(1, sizeof *bvh);
    if (!bvh)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "bvh: out of memory");
    st = build_wide(mesh, &o, bvh, err);
    if (!st && o.detect_solid)
        st = hands__mesh_solid(mesh, &bvh->solid, &bvh->volume, err);
    if (st) {
        hands_bvh_destroy(bvh);
        return st;
    }
    bvh->outward = bvh->volume < 0 ? -1.0 : 1.0;
    *out = bvh;
    return HANDS_OK;
}

void hands_bvh_destroy(hands_bvh *bvh)
{
    if (!bvh)
        return;
    free(bvh->blocks);
    free(bvh->tri);
    free(bvh->tri_id);
    free(bvh);
}

size_t hands_bvh_bytes(const hands_bvh *bvh) { return bvh ? bvh->bytes : 0; }

void hands_bvh_get_info(const hands_bvh *bvh, hands_bvh_info *info)
{
    memset(info, 0, sizeof *info);
    if (!bvh)
        return;
    info->triangle_count = bvh->triangle_count;
    info->node_count = bvh->slot_count;
    info->leaf_count = bvh->leaf_count;
    info->depth = bvh->depth;
    info->bytes = bvh->bytes;
    info->solid = bvh->solid;
    info->volume = bvh->volume;
    info->lo = bvh->lo;
    info->hi = bvh->hi;
}
