/* The glb builder: views 4-byte aligned, accessors with the exact float bounds of what is
 * stored, empty top-level arrays left out (glTF forbids them), the container's header and
 * chunk lengths. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "anim/glb.h"

static uint32_t u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void test_accessors(void **state)
{
    (void)state;
    glb g;
    assert_int_equal(glb_init(&g), 0);
    unsigned char three[3] = {1, 2, 3};
    assert_int_equal(glb_view(&g, three, 3, 0), 0);
    float v[6] = {0.1f, -2, 3, 4, 5.5f, -6};
    assert_int_equal(glb_floats(&g, v, 2, 3, "VEC3", GLB_ARRAY_BUFFER, 1), 0);
    const cJSON *view = cJSON_GetArrayItem(g.views, 1), *acc = cJSON_GetArrayItem(g.accessors, 0);
    assert_int_equal(cJSON_GetObjectItem(view, "byteOffset")->valueint, 4); /* aligned after 3 bytes */
    assert_int_equal(cJSON_GetObjectItem(view, "byteLength")->valueint, 24);
    assert_int_equal(cJSON_GetObjectItem(view, "target")->valueint, GLB_ARRAY_BUFFER);
    const cJSON *mn = cJSON_GetObjectItem(acc, "min"), *mx = cJSON_GetObjectItem(acc, "max");
    /* the bounds are the stored floats exactly, as the validator compares them */
    assert_true((float)cJSON_GetArrayItem(mn, 0)->valuedouble == 0.1f);
    assert_true((float)cJSON_GetArrayItem(mn, 1)->valuedouble == -2.0f);
    assert_true((float)cJSON_GetArrayItem(mx, 1)->valuedouble == 5.5f);
    assert_true((float)cJSON_GetArrayItem(mx, 2)->valuedouble == 3.0f);
    assert_memory_equal(g.bin + 4, v, sizeof v);
    uint32_t idx[3] = {7, 2, 9};
    assert_int_equal(glb_indices(&g, idx, 3), 1);
    acc = cJSON_GetArrayItem(g.accessors, 1);
    assert_int_equal(cJSON_GetArrayItem(cJSON_GetObjectItem(acc, "min"), 0)->valueint, 2);
    assert_int_equal(cJSON_GetArrayItem(cJSON_GetObjectItem(acc, "max"), 0)->valueint, 9);
    assert_int_equal(cJSON_GetObjectItem(acc, "componentType")->valueint, GLB_UINT);
    glb_free(&g);
}

static void test_container(void **state)
{
    (void)state;
    glb g;
    assert_int_equal(glb_init(&g), 0);
    float v[3] = {1, 2, 3};
    int a = glb_floats(&g, v, 1, 3, "VEC3", GLB_ARRAY_BUFFER, 1);
    uint32_t idx[3] = {0, 0, 0};
    int m = glb_mesh(&g, "m", a, -1, glb_indices(&g, idx, 3), glb_material(&g, "c", (const float[]){1, 0, 0, 1}, 0.5f));
    assert_int_equal(m, 0);
    assert_int_equal(glb_node(&g, cJSON_CreateObject()), 0);
    unsigned char *d;
    size_t n;
    assert_int_equal(glb_finish(&g, &d, &n, NULL), HANDS_OK);
    assert_memory_equal(d, "glTF", 4);
    assert_int_equal(u32(d + 4), 2);
    assert_int_equal(u32(d + 8), n);
    uint32_t jl = u32(d + 12);
    assert_int_equal(jl % 4, 0);
    assert_memory_equal(d + 16, "JSON", 4);
    cJSON *doc = cJSON_ParseWithLength((const char *)d + 20, jl);
    assert_non_null(doc);
    assert_null(cJSON_GetObjectItem(doc, "skins")); /* empty: left out */
    assert_null(cJSON_GetObjectItem(doc, "animations"));
    assert_int_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(doc, "buffers"), 0), "byteLength")->valueint,
                     u32(d + 20 + jl));
    assert_memory_equal(d + 24 + jl, "BIN\0", 4);
    assert_int_equal(20 + jl + 8 + u32(d + 20 + jl), n);
    cJSON_Delete(doc);
    free(d);
    glb_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_accessors), cmocka_unit_test(test_container)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
