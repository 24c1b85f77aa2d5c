#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdint.h>
#include <string.h>
#include <time.h>

#include "geom/bigmem.h"
#include "geom/bvh.h"
#include "meshgen.h"

/* Walks the 4-wide tree: every lane's box holds everything below it (and so does its oriented
 * box, in the support form the bounds use), every triangle sits in exactly one leaf, blocks are
 * referenced once. Returns the triangles below slot si and fills their bounds. */
static void check_obb(const hands__bvh_block *b, int j, const hands_bvh *bvh, int first, int count)
{
    v3 c = v3_make(0.5 * ((double)b->lo[0][j] + b->hi[0][j]), 0.5 * ((double)b->lo[1][j] + b->hi[1][j]),
                   0.5 * ((double)b->lo[2][j] + b->hi[2][j]));
    v3 ax[3];
    for (int k = 0; k < 3; k++)
        ax[k] = v3_make(b->ax[3 * k][j], b->ax[3 * k + 1][j], b->ax[3 * k + 2][j]);
    test_rng r;
    test_rng_seed(&r, (uint64_t)first + 1);
    for (int d = 0; d < 6; d++) {
        v3 u = d < 3 ? ax[d] : v3_make(test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1), test_rng_uniform(&r, -1, 1));
        double reach = 0;
        for (int k = 0; k < 3; k++)
            reach += b->e[k][j] * fabs(v3_dot(ax[k], u));
        /* the queries allow 4e-6 of the coordinate size for float rounding */
        double slack = 4e-6 * bvh->scale * v3_norm(u);
        for (int i = first; i < first + count; i++)
            for (int k = 0; k < 3; k++)
                assert_true(v3_dot(u, v3_sub(hands__bvh_vertex(bvh, i, k), c)) <= reach + slack);
    }
}

static int check_slot(const hands_bvh *bvh, int si, int depth, int *seen, int *blocks_seen, int *max_depth,
                      int *slots, int *leaves, int *range_first)
{
    const hands__bvh_block *blk = &bvh->blocks[hands__slot_block(si)];
    int j = hands__slot_lane(si), count = 0, first = bvh->triangle_count;
    (*slots)++;
    if (blk->count[j] > 0) {
        (*leaves)++;
        first = blk->first[j], count = blk->count[j];
        assert_true(first >= 0 && first + count <= bvh->triangle_count);
        for (int i = first; i < first + count; i++)
            seen[bvh->tri_id[i]]++;
    } else {
        assert_int_equal(blk->count[j], 0);
        int b = blk->first[j];
        assert_true(b > 0 && b < bvh->block_count);
        assert_int_equal(blocks_seen[b]++, 0);
        if (depth + 1 > *max_depth)
            *max_depth = depth + 1;
        int used = 0;
        for (int k = 0; k < HANDS__BVH_WIDTH; k++) {
            if (bvh->blocks[b].count[k] < 0) /* empty lanes come last */
                continue;
            assert_int_equal(used, k);
            used++;
            int f;
            count += check_slot(bvh, HANDS__BVH_WIDTH * b + k, depth + 1, seen, blocks_seen, max_depth, slots, leaves, &f);
            first = f < first ? f : first;
        }
        assert_true(used >= 2);
    }
    /* leaves are in order, so a subtree's triangles are one run */
    for (int i = first; i < first + count; i++)
        for (int k = 0; k < 3; k++) {
            v3 v = hands__bvh_vertex(bvh, i, k);
            assert_true(v.x >= blk->lo[0][j] && v.x <= blk->hi[0][j] && v.y >= blk->lo[1][j] && v.y <= blk->hi[1][j] &&
                        v.z >= blk->lo[2][j] && v.z <= blk->hi[2][j]);
        }
    check_obb(blk, j, bvh, first, count);
    *range_first = first;
    return count;
}

static void check_tree(hands_mesh *m, const hands_bvh_options *opt)
{
    hands_bvh *bvh = NULL;
    assert_int_equal(hands_bvh_build(m, opt, &bvh, NULL), HANDS_OK);
    int *seen = calloc((size_t)m->triangle_count, sizeof(int));
    int *blocks_seen = calloc((size_t)bvh->block_count, sizeof(int));
    int depth = 0, slots = 0, leaves = 0, count = 0;
    for (int j = 0; j < HANDS__BVH_WIDTH; j++) {
        int f;
        if (bvh->blocks[0].count[j] >= 0)
            count += check_slot(bvh, j, 0, seen, blocks_seen, &depth, &slots, &leaves, &f);
    }
    assert_int_equal(count, m->triangle_count);
    for (int t = 0; t < m->triangle_count; t++)
        assert_int_equal(seen[t], 1);
    for (int b = 1; b < bvh->block_count; b++)
        assert_int_equal(blocks_seen[b], 1);
    hands_bvh_info info;
    hands_bvh_get_info(bvh, &info);
    assert_int_equal(info.triangle_count, m->triangle_count);
    assert_int_equal(info.depth, depth);
    assert_int_equal(info.leaf_count, leaves);
    assert_int_equal(info.node_count, slots);
    assert_int_equal(hands_bvh_bytes(bvh), info.bytes);
    assert_int_equal(sizeof(hands__bvh_block), 320);
    /* the arrays' sizes, each rounded up at most to its alignment (2 MiB for big ones) */
    size_t want = sizeof(hands_bvh) + (size_t)bvh->block_count * sizeof(hands__bvh_block) +
                  (size_t)m->triangle_count * (9 * sizeof(double) + sizeof(int));
    assert_true(info.bytes >= want && info.bytes < want + 3 * 64 + (want >= HANDS__BIG_BYTES ? 6u << 20 : 0u));
    assert_true((uintptr_t)bvh->blocks % 64 == 0);
    free(seen);
    free(blocks_seen);
    hands_bvh_destroy(bvh);
}

static void test_structure(void **state)
{
    (void)state;
    hands_mesh *m = meshgen_blob(20, 0.075, 0.12, 0.01);
    check_tree(m, NULL);
    hands_bvh_options o = hands_bvh_defaults();
    o.max_leaf_triangles = 1, o.bins = 4;
    check_tree(m, &o);
    o.max_leaf_triangles = 16, o.bins = 64;
    check_tree(m, &o);
    hands_mesh_destroy(m);
    double h[3] = {0.1, 0.1, 0.1}, c[3] = {0, 0, 0};
    m = meshgen_box(h, c, 1); /* 12 triangles */
    check_tree(m, NULL);
    hands_mesh_destroy(m);
    m = meshgen_square(1);
    check_tree(m, NULL);
    hands_mesh_destroy(m);
}

/* Many triangles with one centroid (a fan of slivers) must not recurse forever. */
static void test_degenerate_input(void **state)
{
    (void)state;
    enum { N = 500 };
    double *v = malloc(sizeof(double) * 3 * (N + 1));
    int *t = malloc(sizeof(int) * 3 * N);
    v[0] = v[1] = v[2] = 0;
    for (int i = 0; i < N; i++) {
        v[3 * (i + 1)] = 1, v[3 * (i + 1) + 1] = 0, v[3 * (i + 1) + 2] = 0; /* all the same point */
        t[3 * i] = 0, t[3 * i + 1] = i + 1, t[3 * i + 2] = i + 1;
    }
    hands_mesh *m = NULL;
    assert_int_equal(hands_mesh_create(N + 1, v, N, t, &m, NULL), HANDS_OK);
    check_tree(m, NULL);
    hands_mesh_destroy(m);
    free(v);
    free(t);
}

static void test_bad_input(void **state)
{
    (void)state;
    hands_bvh *bvh = (hands_bvh *)1;
    hands_error e;
    assert_int_equal(hands_bvh_build(NULL, NULL, &bvh, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_null(bvh);
    assert_int_equal(hands_bvh_build(NULL, NULL, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    hands_mesh *m = meshgen_square(1);
    hands_bvh_options o = hands_bvh_defaults();
    o.max_leaf_triangles = 0;
    assert_int_equal(hands_bvh_build(m, &o, &bvh, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "max_leaf_triangles"));
    o = hands_bvh_defaults(), o.bins = 100;
    assert_int_equal(hands_bvh_build(m, &o, &bvh, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "bins 100"));
    m->vertices[4] = NAN; /* a hand-filled mesh can hold what hands_mesh_create refuses */
    assert_int_equal(hands_bvh_build(m, NULL, &bvh, &e), HANDS_ERR_BAD_MESH);
    assert_non_null(strstr(e.message, "vertex 1"));
    /* float bounds square distances: 1e15 m is the documented limit, a hair above fails */
    m->vertices[4] = -1.0000001e15;
    assert_int_equal(hands_bvh_build(m, NULL, &bvh, &e), HANDS_ERR_BAD_MESH);
    assert_non_null(strstr(e.message, "1e+15 m or more"));
    m->vertices[4] = 0.9999999e15;
    assert_int_equal(hands_bvh_build(m, NULL, &bvh, &e), HANDS_OK);
    hands_bvh_destroy(bvh);
    m->vertices[4] = 0, m->triangles[5] = 7;
    assert_int_equal(hands_bvh_build(m, NULL, &bvh, &e), HANDS_ERR_BAD_MESH);
    assert_non_null(strstr(e.message, "triangle 1"));
    m->triangles[5] = 3, m->triangle_count = 0;
    assert_int_equal(hands_bvh_build(m, NULL, &bvh, &e), HANDS_ERR_BAD_MESH);
    hands_mesh_destroy(m);
    hands_bvh_destroy(NULL);
    assert_int_equal(hands_bvh_bytes(NULL), 0);
}

/* O(n log n): 4 times the triangles (both sizes well beyond the caches) may cost at most 10
 * times the CPU time (log factor, timer noise); a quadratic builder would take 16 times. CPU
 * time of this thread, so that other processes on a busy machine do not count. */
static double build_seconds(hands_mesh *m)
{
    double best = INFINITY;
    for (int k = 0; k < 3; k++) {
        struct timespec a, b;
        hands_bvh *bvh;
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
        assert_int_equal(hands_bvh_build(m, NULL, &bvh, NULL), HANDS_OK);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
        hands_bvh_destroy(bvh);
        best = fmin(best, (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec));
    }
    return best;
}

static void test_build_scales(void **state)
{
    (void)state;
#if defined(__SANITIZE_ADDRESS__)
    skip(); /* the sanitizer's allocator dominates the timings */
#endif
    hands_mesh *small = meshgen_blob(48, 0.075, 0.12, 0.01), *big = meshgen_blob(96, 0.075, 0.12, 0.01);
    double ts = build_seconds(small), tb = build_seconds(big);
    print_message("build: %d triangles %.2f ms, %d triangles %.2f ms\n", small->triangle_count, 1e3 * ts,
                  big->triangle_count, 1e3 * tb);
    assert_true(tb < 10 * ts);
    hands_mesh_destroy(small);
    hands_mesh_destroy(big);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_structure),
        cmocka_unit_test(test_degenerate_input),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_build_scales),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
