/* The exporter's meshes: a limb is closed (every edge shared by two triangles, wound alike),
 * spans its length plus its rounded ends along its axis and has outward normals; a box has its
 * half extents about its centre and a normal per face; the object keeps its counts. */
#include <stdlib.h>
#include <string.h>

#include "anim_fixture.h"

#include "anim/gltf_mesh.h"

static int attr(const glb *g, int mesh, const char *name)
{
    const cJSON *p = cJSON_GetArrayItem(cJSON_GetObjectItem(cJSON_GetArrayItem(g->meshes, mesh), "primitives"), 0);
    const cJSON *a = strcmp(name, "indices") ? cJSON_GetObjectItem(cJSON_GetObjectItem(p, "attributes"), name)
                                             : cJSON_GetObjectItem(p, "indices");
    return a ? a->valueint : -1;
}

static const void *data(const glb *g, int accessor, int *count)
{
    const cJSON *a = cJSON_GetArrayItem(g->accessors, accessor);
    const cJSON *v = cJSON_GetArrayItem(g->views, cJSON_GetObjectItem(a, "bufferView")->valueint);
    *count = cJSON_GetObjectItem(a, "count")->valueint;
    return g->bin + cJSON_GetObjectItem(v, "byteOffset")->valueint;
}

/* Each directed edge once and its reverse once: closed and consistently wound. */
static void assert_closed(const uint32_t *idx, int n, int nv)
{
    int *seen = calloc((size_t)nv * (size_t)nv, sizeof(int));
    for (int t = 0; t < n / 3; t++)
        for (int k = 0; k < 3; k++) {
            uint32_t a = idx[3 * t + k], b = idx[3 * t + (k + 1) % 3];
            assert_int_equal(seen[a * nv + b]++, 0);
        }
    for (int a = 0; a < nv; a++)
        for (int b = 0; b < nv; b++)
            assert_int_equal(seen[a * nv + b], seen[b * nv + a]);
    free(seen);
}

static void test_limb(void **state)
{
    (void)state;
    glb g;
    glb_init(&g);
    v3 axis = v3_normalize_or(v3_make(1, 2, -0.5), v3_make(0, 0, 1));
    int m = hands__mesh_limb(&g, "limb", axis, v3_make(0, 0, 1), 0.3, 0.05, 0.04, 0.03, 0.02, 0);
    assert_int_equal(m, 0);
    int nv, ni, nn;
    const float *pos = data(&g, attr(&g, m, "POSITION"), &nv), *nrm = data(&g, attr(&g, m, "NORMAL"), &nn);
    const uint32_t *idx = data(&g, attr(&g, m, "indices"), &ni);
    assert_int_equal(nn, nv);
    assert_closed(idx, ni, nv);
    double lo = 1e9, hi = -1e9;
    for (int i = 0; i < nv; i++) {
        v3 p = v3_make(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]), n = v3_make(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
        double t = v3_dot(p, axis);
        lo = fmin(lo, t), hi = fmax(hi, t);
        assert_near(v3_norm(n), 1, 1e-5);
        /* outward: away from the axis point nearest to it (clamped to the shaft) */
        v3 c = v3_scale(axis, fmin(0.3, fmax(0, t)));
        assert_true(v3_dot(n, v3_sub(p, c)) > 0);
    }
    assert_near(lo, -0.04, 1e-6); /* the rounded ends: the smaller half-width */
    assert_near(hi, 0.3 + 0.02, 1e-6);
    glb_free(&g);
}

static void test_box(void **state)
{
    (void)state;
    glb g;
    glb_init(&g);
    int m = hands__mesh_box(&g, "box", v3_make(1, 2, 3), v3_make(0.5, 0.25, 0.1), 0);
    int nv, ni, nn;
    const float *pos = data(&g, attr(&g, m, "POSITION"), &nv), *nrm = data(&g, attr(&g, m, "NORMAL"), &nn);
    const uint32_t *idx = data(&g, attr(&g, m, "indices"), &ni);
    assert_int_equal(nv, 24);
    assert_int_equal(ni, 36);
    const cJSON *a = cJSON_GetArrayItem(g.accessors, attr(&g, m, "POSITION"));
    const double want_lo[3] = {0.5, 1.75, 2.9}, want_hi[3] = {1.5, 2.25, 3.1};
    for (int k = 0; k < 3; k++) {
        assert_near(cJSON_GetArrayItem(cJSON_GetObjectItem(a, "min"), k)->valuedouble, want_lo[k], 1e-6);
        assert_near(cJSON_GetArrayItem(cJSON_GetObjectItem(a, "max"), k)->valuedouble, want_hi[k], 1e-6);
    }
    for (int i = 0; i < nv; i++) { /* a face normal, pointing out of the centre */
        v3 p = v3_make(pos[3 * i] - 1, pos[3 * i + 1] - 2, pos[3 * i + 2] - 3), n = v3_make(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
        assert_near(fabs(n.x) + fabs(n.y) + fabs(n.z), 1, 1e-6);
        assert_true(v3_dot(n, p) > 0);
    }
    (void)idx;
    glb_free(&g);
}

static void test_object(void **state)
{
    (void)state;
    glb g;
    glb_init(&g);
    hands_mesh *cube = fixture_cube(0.02);
    int m = hands__mesh_object(&g, cube, 0);
    int nv, ni;
    data(&g, attr(&g, m, "POSITION"), &nv);
    const uint32_t *idx = data(&g, attr(&g, m, "indices"), &ni);
    assert_int_equal(nv, 8);
    assert_int_equal(ni, 36);
    assert_closed(idx, ni, nv);
    hands_mesh_destroy(cube);
    glb_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_limb), cmocka_unit_test(test_box),
                                       cmocka_unit_test(test_object)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
