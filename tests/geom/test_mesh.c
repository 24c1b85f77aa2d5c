#include "testutil.h"

#include <math.h>
#include <string.h>

#include "hands/mesh.h"

static const double tet_v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const int tet_t[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

static void test_create_copies_arrays(void **state)
{
    (void)state;
    hands_mesh *m;
    assert_int_equal(hands_mesh_create(4, tet_v, 4, tet_t, &m, NULL), HANDS_OK);
    assert_int_equal(m->vertex_count, 4);
    assert_int_equal(m->triangle_count, 4);
    assert_memory_equal(m->vertices, tet_v, sizeof tet_v);
    assert_memory_equal(m->triangles, tet_t, sizeof tet_t);
    assert_int_equal(m->part_count, 1);
    assert_int_equal(m->parts[0].triangle_count, 4);
    hands_mesh_destroy(m);
    hands_mesh_destroy(NULL);
}

static void test_create_rejects_bad_input(void **state)
{
    (void)state;
    hands_mesh *m = (hands_mesh *)1;
    hands_error e;
    int bad_t[] = {0, 1, 4};
    assert_int_equal(hands_mesh_create(4, tet_v, 1, bad_t, &m, &e), HANDS_ERR_BAD_MESH);
    assert_null(m);
    assert_non_null(strstr(e.message, "out of range"));
    double nan_v[12];
    memcpy(nan_v, tet_v, sizeof nan_v);
    nan_v[4] = NAN;
    assert_int_equal(hands_mesh_create(4, nan_v, 4, tet_t, &m, &e), HANDS_ERR_BAD_MESH);
    assert_non_null(strstr(e.message, "vertex 1"));
    assert_int_equal(hands_mesh_create(4, NULL, 4, tet_t, &m, &e), HANDS_ERR_INVALID_ARGUMENT);
}

static void test_bounds(void **state)
{
    (void)state;
    const double v[] = {1, -2, 3, -4, 5, 0.5, 2, 0, -6};
    const int t[] = {0, 1, 2};
    hands_mesh *m;
    assert_int_equal(hands_mesh_create(3, v, 1, t, &m, NULL), HANDS_OK);
    hands_vec3 lo, hi;
    hands_mesh_bounds(m, &lo, &hi);
    assert_true(lo.x == -4 && lo.y == -2 && lo.z == -6);
    assert_true(hi.x == 2 && hi.y == 5 && hi.z == 3);
    hands_mesh_destroy(m);
    assert_int_equal(hands_mesh_create(0, NULL, 0, NULL, &m, NULL), HANDS_OK);
    hands_mesh_bounds(m, &lo, &hi);
    assert_true(lo.x == 0 && hi.z == 0);
    hands_mesh_destroy(m);
}

/* The same triangle: its bounds span 6, 7 and 9 (size 9); its vertices lie sqrt(14),
 * sqrt(41.25) and sqrt(40) from the origin. Without vertices both are 0. */
static void test_size_and_radius(void **state)
{
    (void)state;
    const double v[] = {1, -2, 3, -4, 5, 0.5, 2, 0, -6};
    const int t[] = {0, 1, 2};
    hands_mesh *m;
    assert_int_equal(hands_mesh_create(3, v, 1, t, &m, NULL), HANDS_OK);
    assert_true(hands_mesh_size(m) == 9);
    assert_near(hands_mesh_radius(m, (hands_vec3){0, 0, 0}), sqrt(41.25), 1e-15);
    /* from (1, 1, 1): (0, -3, 2) 13, (-5, 4, -0.5) 41.25, (1, -1, -7) 51 */
    assert_near(hands_mesh_radius(m, (hands_vec3){1, 1, 1}), sqrt(51), 1e-15);
    hands_mesh_destroy(m);
    assert_int_equal(hands_mesh_create(0, NULL, 0, NULL, &m, NULL), HANDS_OK);
    assert_true(hands_mesh_size(m) == 0 && hands_mesh_radius(m, (hands_vec3){1, 2, 3}) == 0);
    hands_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_create_copies_arrays),
        cmocka_unit_test(test_create_rejects_bad_input),
        cmocka_unit_test(test_bounds),
        cmocka_unit_test(test_size_and_radius),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
