/* Reading .glb files (scene_read.c): the exporter's file gives every part by name, the skin's
 * 25 joints and the timeline's keyframes; the WebXR rig itself reads (skinned, no animation);
 * a box's shared smooth normals are split at its creases (each face flat; the skin nearly untouched);
 * normals are made when a file has none; files that are no glTF binary, or whose accessors
 * point outside the binary chunk or whose indices name no vertex, are refused by name. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render_fixture.h"

#include "render/render_internal.h"

static void test_exported_scene(void **state)
{
    (void)state;
    render_fixture f;
    render_fixture_make(&f, 7, 1, 1);
    const hands_render_scene *s = f.scene;
    int prims[HANDS_RENDER_PART_COUNT] = {0}, skinned = 0;
    for (int i = 0; i < s->node_count; i++) {
        prims[s->nodes[i].part] += s->nodes[i].prim_count;
        skinned += s->nodes[i].skinned;
    }
    for (int p = 0; p < HANDS_RENDER_PART_COUNT; p++)
        assert_true(prims[p] >= 1);
    assert_int_equal(skinned, 1);
    assert_int_equal(s->skin_joint_count, 25);
    assert_int_equal(s->frame_count, 7);
    assert_near(s->duration, 6.0 / 30, 1e-6);
    render_fixture_free(&f);
}

static void test_creases_split(void **state)
{
    (void)state;
    render_fixture f;
    render_fixture_make(&f, 1, 1, 0);
    const hands_render_scene *s = f.scene;
    int cubes = 0;
    for (int i = 0; i < s->node_count; i++) {
        const rs_node *n = &s->nodes[i];
        if (strcmp(n->name, "object") != 0)
            continue;
        const rs_prim *p = &s->prims[n->first_prim];
        assert_int_equal(p->vertex_count, 8 + 36); /* the 8 shared corners, and one per face corner */
        for (int k = 0; k < p->index_count; k++) {
            const float *nv = s->nrm + 3 * (size_t)(p->first_vertex + s->indices[p->first_index + k]);
            assert_near(fabs(nv[0]) + fabs(nv[1]) + fabs(nv[2]), 1.0, 1e-5); /* along an axis */
        }
        cubes++;
    }
    assert_int_equal(cubes, 1);
    for (int i = 0; i < s->prim_count; i++)
        if (s->prims[i].skinned)
            assert_true(s->prims[i].vertex_count < 1360 * 105 / 100); /* the skin is smooth: few splits */
    render_fixture_free(&f);
}

static void test_rig_file(void **state)
{
    (void)state;
    hands_render_scene *s = NULL;
    assert_int_equal(hands_render_scene_load(test_source_path("data/generic-hand/right.glb"), &s, NULL), HANDS_OK);
    assert_int_equal(s->frame_count, 1);
    assert_int_equal(s->skin_joint_count, 25);
    assert_true(s->index_count > 3000);
    hands_render_scene_destroy(s);
}

/* A .glb of one JSON text and a binary chunk. */
static unsigned char *make_glb(const char *json, const void *bin, uint32_t bin_len, size_t *size)
{
    uint32_t jl = (uint32_t)(strlen(json) + 3) & ~3u, bl = (bin_len + 3) & ~3u;
    *size = 12 + 8 + jl + (bin ? 8 + bl : 0);
    unsigned char *g = calloc(1, *size);
    uint32_t head[5] = {0x46546C67, 2, (uint32_t)*size, jl, 0x4E4F534A};
    memcpy(g, head, 20);
    memset(g + 20, ' ', jl);
    memcpy(g + 20, json, strlen(json));
    if (bin) {
        uint32_t bh[2] = {bl, 0x004E4942};
        memcpy(g + 20 + jl, bh, 8);
        memcpy(g + 28 + jl, bin, bin_len);
    }
    return g;
}

static const float TRI[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};

static const char *const ONE_TRIANGLE =
    "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
    "\"nodes\":[{\"name\":\"thing\",\"mesh\":0}],"
    "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}%s}]}],"
    "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":%d,\"type\":\"VEC3\"}%s],"
    "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":36}%s],"
    "\"buffers\":[{\"byteLength\":48}]}";

static hands_status read_one(int count, const char *indices, hands_render_scene **s, hands_error *err)
{
    char json[2048];
    const char *idx_acc = indices ? ",{\"bufferView\":1,\"componentType\":5125,\"count\":3,\"type\":\"SCALAR\"}" : "";
    const char *idx_view = indices ? ",{\"buffer\":0,\"byteOffset\":36,\"byteLength\":12}" : "";
    snprintf(json, sizeof json, ONE_TRIANGLE, indices ? ",\"indices\":1" : "", count, idx_acc, idx_view);
    unsigned char bin[48];
    memcpy(bin, TRI, 36);
    memcpy(bin + 36, indices ? indices : "\0\0\0\0\0\0\0\0\0\0\0\0", 12);
    size_t size;
    unsigned char *g = make_glb(json, bin, 48, &size);
    hands_status st = hands_render_scene_from_glb(g, size, "test.glb", s, err);
    free(g);
    return st;
}

static void test_normals_made(void **state)
{
    (void)state;
    hands_render_scene *s = NULL;
    assert_int_equal(read_one(3, NULL, &s, NULL), HANDS_OK);
    assert_int_equal(s->vertex_count, 3);
    for (int i = 0; i < 3; i++)
        assert_near(s->nrm[3 * i + 2], 1.0, 1e-6); /* counter-clockwise in x, y: +z */
    assert_int_equal(s->nodes[0].part, HANDS_RENDER_OBJECT);
    hands_render_scene_destroy(s);
}

static void test_refused(void **state)
{
    (void)state;
    hands_render_scene *s = NULL;
    hands_error err;
    assert_int_equal(read_one(4, NULL, &s, &err), HANDS_ERR_SCHEMA); /* 48 bytes read from a 36-byte view */
    assert_non_null(strstr(err.message, "test.glb"));
    const uint32_t bad[3] = {0, 1, 7};
    assert_int_equal(read_one(3, (const char *)bad, &s, &err), HANDS_ERR_SCHEMA);
    assert_non_null(strstr(err.message, "index"));
    const unsigned char junk[32] = "glTF not really";
    assert_int_equal(hands_render_scene_from_glb(junk, sizeof junk, "junk", &s, &err), HANDS_ERR_PARSE);
    size_t size;
    unsigned char *g = make_glb("{\"asset\": [", NULL, 0, &size);
    assert_int_equal(hands_render_scene_from_glb(g, size, "cut", &s, &err), HANDS_ERR_PARSE);
    free(g);
    g = make_glb("{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"name\":\"empty\"}]}", NULL, 0, &size);
    assert_int_equal(hands_render_scene_from_glb(g, size, "empty", &s, &err), HANDS_ERR_BAD_MESH);
    free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_exported_scene), cmocka_unit_test(test_creases_split),
                                       cmocka_unit_test(test_rig_file),
                                       cmocka_unit_test(test_normals_made), cmocka_unit_test(test_refused)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
