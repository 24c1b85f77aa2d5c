#include "testutil.h"

#include <math.h>
#include <string.h>

#include "core/vecmath.h"
#include "hands/environment.h"

static const hands_surface *find(const hands_environment *e, const char *name)
{
    for (int i = 0; i < e->surface_count; i++)
        if (!strcmp(e->surfaces[i].name, name))
            return &e->surfaces[i];
    fail_msg("no surface %s", name);
    return NULL;
}

static hands_scene_support table(void)
{
    hands_scene_support s = {HANDS_SUPPORT_PLANE, 0.0, {HANDS_PRIMITIVE_BLOCK, {1, 1, 1}, {{1, 0, 0, 0}, {0, 0, 0}}}};
    return s;
}

/* A 10 x 6 x 4 cm block on the table at x = 0.5 m; a 5 cm cube touching its +y face. */
static void test_block_on_table_with_wall(void **state)
{
    (void)state;
    hands_primitive b = {HANDS_PRIMITIVE_BLOCK, {0.10, 0.06, 0.04}, xform_make(quat_identity(), v3_make(0.5, 0, 0.02))};
    hands_environment_body wall = {"wall", {HANDS_PRIMITIVE_BLOCK, {0.05, 0.05, 0.05}, xform_make(quat_identity(), v3_make(0.5, 0.055, 0.025))}};
    hands_scene_support sup = table();
    hands_vec3 shoulder = v3_make(0, 0.2, 0.4);
    hands_environment e;
    assert_int_equal(hands_environment_gather(&b, &sup, &wall, 1, shoulder, NULL, &e, NULL), HANDS_OK);
    assert_int_equal(e.surface_count, 6);
    const hands_surface *bottom = find(&e, "-z"), *top = find(&e, "+z"), *py = find(&e, "+y"), *my = find(&e, "-y");
    assert_true(bottom->blocked);
    assert_string_equal(bottom->blocked_by, "support");
    assert_true(py->blocked);
    assert_string_equal(py->blocked_by, "wall");
    assert_false(top->blocked);
    assert_false(my->blocked);
    assert_false(find(&e, "+x")->blocked);
    assert_false(find(&e, "-x")->blocked);
    assert_string_equal(top->blocked_by, "");
    /* tags: +z top, -z bottom, the rest sides; the ends are across the 10 cm edge (x) */
    assert_int_equal(top->tags, HANDS_SURFACE_TOP);
    assert_int_equal(bottom->tags, HANDS_SURFACE_BOTTOM);
    assert_int_equal(py->tags, HANDS_SURFACE_SIDE);
    assert_int_equal(find(&e, "+x")->tags, HANDS_SURFACE_SIDE | HANDS_SURFACE_ENDS);
    assert_int_equal(py->opposite, (int)(my - e.surfaces));
    /* distances by hand: +x face centre (0.55, 0, 0.02), +z face centre (0.5, 0, 0.04) */
    assert_near(find(&e, "+x")->distance_from_shoulder, sqrt(0.55 * 0.55 + 0.2 * 0.2 + 0.38 * 0.38), 1e-12);
    assert_near(top->distance_from_shoulder, sqrt(0.5 * 0.5 + 0.2 * 0.2 + 0.36 * 0.36), 1e-12);
    assert_near(py->half_length, 0.05, 1e-12);
    assert_near(py->half_width, 0.02, 1e-12);
    /* the wall moved 2 cm away no longer blocks (the 5 mm tolerance does not reach) */
    wall.primitive.pose.pos.y += 0.02;
    assert_int_equal(hands_environment_gather(&b, &sup, &wall, 1, shoulder, NULL, &e, NULL), HANDS_OK);
    assert_false(find(&e, "+y")->blocked);
    /* lifted 1 cm above the table, the bottom is free as well */
    b.pose.pos.z += 0.01;
    assert_int_equal(hands_environment_gather(&b, &sup, NULL, 0, shoulder, NULL, &e, NULL), HANDS_OK);
    assert_false(find(&e, "-z")->blocked);
}

/* A cylinder lying along x on a table box: its down quarter is blocked, its up quarter is top,
 * the discs are ends (h > 2 r). */
static void test_lying_cylinder_on_box(void **state)
{
    (void)state;
    hands_primitive c = {HANDS_PRIMITIVE_CYLINDER, {0.03, 0.2, 0},
                         xform_make(quat_from_axis_angle(v3_make(0, 1, 0), 0.5 * HANDS_PI), v3_make(0.4, 0, 0.73))};
    hands_scene_support sup = {HANDS_SUPPORT_BOX, 0, {HANDS_PRIMITIVE_BLOCK, {1, 1, 0.7}, xform_make(quat_identity(), v3_make(0.4, 0, 0.35))}};
    hands_environment e;
    assert_int_equal(hands_environment_gather(&c, &sup, NULL, 0, v3_make(0, 0, 1), NULL, &e, NULL), HANDS_OK);
    assert_int_equal(e.surface_count, 6);
    const hands_surface *up = find(&e, "side+u"), *down = find(&e, "side-u");
    assert_near(up->normal.z, 1, 1e-12);
    assert_int_equal(up->tags, HANDS_SURFACE_TOP);
    assert_int_equal(down->tags, HANDS_SURFACE_BOTTOM);
    assert_true(down->blocked);
    assert_string_equal(down->blocked_by, "support");
    assert_false(up->blocked);
    assert_false(find(&e, "side+v")->blocked);
    assert_int_equal(find(&e, "end+z")->tags, HANDS_SURFACE_SIDE | HANDS_SURFACE_ENDS);
    assert_false(find(&e, "end+z")->blocked);
    /* the up quarter's centre is the top of the cylinder: (0.4, 0, 0.76) */
    assert_near(up->center.z, 0.76, 1e-12);
    assert_near(up->distance_from_shoulder, sqrt(0.4 * 0.4 + 0.24 * 0.24), 1e-12);
}

/* Every surface centre lies on its primitive: just outside along the normal, just inside
 * against it; opposites are mutual. */
static void test_centres_on_surfaces(void **state)
{
    (void)state;
    xform pose = xform_make(quat_normalize(quat_make(0.8, 0.3, -0.4, 0.2)), v3_make(0.1, 0.2, 0.3));
    hands_primitive ps[] = {{HANDS_PRIMITIVE_BLOCK, {0.1, 0.05, 0.03}, pose}, {HANDS_PRIMITIVE_SPHERE, {0.04, 0, 0}, pose},
                            {HANDS_PRIMITIVE_CYLINDER, {0.03, 0.1, 0}, pose}, {HANDS_PRIMITIVE_CONE, {0.04, 0.09, 0}, pose},
                            {HANDS_PRIMITIVE_TORUS, {0.06, 0.015, 0}, pose}};
    const int counts[] = {6, 6, 6, 5, 4};
    for (int k = 0; k < 5; k++) {
        hands_surface s[HANDS_SURFACE_MAX];
        int n = hands_primitive_surfaces(&ps[k], v3_make(-1, 0, 1), s);
        assert_int_equal(n, counts[k]);
        for (int i = 0; i < n; i++) {
            assert_near(v3_norm(s[i].normal), 1, 1e-12);
            assert_true(hands_primitive_contains(&ps[k], v3_madd(s[i].center, s[i].normal, -1e-6)));
            assert_false(hands_primitive_contains(&ps[k], v3_madd(s[i].center, s[i].normal, 1e-6)));
            assert_true(s[i].touch_allowed);
            if (s[i].opposite >= 0)
                assert_int_equal(s[s[i].opposite].opposite, i);
        }
    }
    hands_primitive bad = ps[0];
    bad.dims[0] = -1;
    hands_surface s[HANDS_SURFACE_MAX];
    assert_int_equal(hands_primitive_surfaces(&bad, v3_make(0, 0, 0), s), 0);
}

/* The torus's sections face the shoulder: "outer" points toward it. */
static void test_torus_faces_the_shoulder(void **state)
{
    (void)state;
    hands_primitive t = {HANDS_PRIMITIVE_TORUS, {0.03, 0.008, 0}, xform_make(quat_identity(), v3_make(0.5, 0.1, 0.1))};
    hands_environment e;
    assert_int_equal(hands_environment_gather(&t, NULL, NULL, 0, v3_make(0.5, 1.1, 0.1), NULL, &e, NULL), HANDS_OK);
    const hands_surface *outer = find(&e, "outer");
    assert_near(outer->normal.y, 1, 1e-12);
    assert_near(outer->center.y, 0.1 + 0.038, 1e-12);
    assert_near(outer->distance_from_shoulder, 1 - 0.038, 1e-12);
    assert_int_equal(find(&e, "+z")->tags, HANDS_SURFACE_TOP);
    assert_int_equal(find(&e, "inner")->opposite, 0);
}

static void test_goal_constraints(void **state)
{
    (void)state;
    hands_goal_base base;
    assert_int_equal(hands_goal_base_builtin(&base, NULL), HANDS_OK);
    const hands_goal *drink = hands_goal_find(&base, "drink"), *pick = hands_goal_find(&base, "pick");
    const hands_goal *pound = hands_goal_find(&base, "pound");
    assert_non_null(drink);
    /* drink: keep the top free, touch only the sides */
    assert_false(hands_goal_allows_surface(drink, HANDS_SURFACE_TOP));
    assert_false(hands_goal_allows_surface(drink, HANDS_SURFACE_BOTTOM));
    assert_true(hands_goal_allows_surface(drink, HANDS_SURFACE_SIDE));
    assert_true(hands_goal_allows_surface(pick, HANDS_SURFACE_BOTTOM));
    /* pound: the ends stay free even when they face sideways */
    assert_false(hands_goal_allows_surface(pound, HANDS_SURFACE_SIDE | HANDS_SURFACE_ENDS));
    assert_true(hands_goal_allows_surface(pound, HANDS_SURFACE_SIDE));
    hands_primitive b = {HANDS_PRIMITIVE_BLOCK, {0.10, 0.06, 0.04}, xform_make(quat_identity(), v3_make(0.5, 0, 0.02))};
    hands_environment e;
    assert_int_equal(hands_environment_gather(&b, NULL, NULL, 0, v3_make(0, 0, 0.4), NULL, &e, NULL), HANDS_OK);
    hands_environment_apply_goal(&e, drink);
    assert_false(find(&e, "+z")->touch_allowed);
    assert_false(find(&e, "-z")->touch_allowed);
    assert_true(find(&e, "+y")->touch_allowed);
    assert_true(find(&e, "+x")->touch_allowed);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    hands_primitive b = {HANDS_PRIMITIVE_BLOCK, {0.1, 0.1, 0.1}, hands_transform_identity()};
    hands_environment e;
    hands_error err;
    hands_environment_options o = hands_environment_options_defaults();
    o.contact_tolerance = -1;
    assert_int_equal(hands_environment_gather(&b, NULL, NULL, 0, v3_make(0, 0, 0), &o, &e, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "contact_tolerance"));
    hands_environment_body bad = {"crate", {HANDS_PRIMITIVE_SPHERE, {-1, 0, 0}, hands_transform_identity()}};
    assert_int_equal(hands_environment_gather(&b, NULL, &bad, 1, v3_make(0, 0, 0), NULL, &e, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "crate"));
    hands_scene_object prim;
    hands_scene_object_defaults(&prim);
    hands_mesh *m = NULL;
    assert_int_equal(hands_scene_object_load_mesh(&prim, true, 0, &m, NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_null(m);
}

/* The mug placed by default rests on the table, centred on the origin in x and y. */
static void test_load_mug_default_placement(void **state)
{
    (void)state;
    hands_scene_object o;
    hands_scene_object_defaults(&o);
    o.is_mesh = true;
    strcpy(o.mesh_path, "/usr/share/mujoco/model/mug/mug.obj");
    o.units = HANDS_UNIT_CM;
    o.y_up = true;
    hands_mesh *m = NULL;
    hands_error err;
    double fit = 0;
    if (hands_scene_object_load_mesh(&o, true, 0.0, &m, &fit, &err) != HANDS_OK) {
        print_message("skipped: %s\n", err.message);
        skip();
    }
    assert_true(fit == 1);
    hands_vec3 lo, hi;
    hands_mesh_bounds(m, &lo, &hi);
    assert_near(lo.z, 0, 1e-12);
    assert_near(hi.z, 0.07192, 1e-4); /* the mug is 7.19 cm tall */
    assert_near(lo.x + hi.x, 0, 1e-12);
    assert_near(lo.y + hi.y, 0, 1e-12);
    double extent = fmax(hi.x - lo.x, fmax(hi.y - lo.y, hi.z - lo.z));
    hands_mesh_destroy(m);
    /* fit to 20 cm: every extent times 0.2 / the largest, still resting on the table */
    o.fit_size = 0.2;
    assert_int_equal(hands_scene_object_load_mesh(&o, true, 0.0, &m, &fit, &err), HANDS_OK);
    assert_near(fit, 0.2 / extent, 1e-12);
    hands_vec3 lo2, hi2;
    hands_mesh_bounds(m, &lo2, &hi2);
    assert_near(fmax(hi2.x - lo2.x, fmax(hi2.y - lo2.y, hi2.z - lo2.z)), 0.2, 1e-12);
    assert_near(hi2.z - lo2.z, (hi.z - lo.z) * 0.2 / extent, 1e-12);
    assert_near(lo2.z, 0, 1e-12);
    hands_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_block_on_table_with_wall),
        cmocka_unit_test(test_lying_cylinder_on_box),
        cmocka_unit_test(test_centres_on_surfaces),
        cmocka_unit_test(test_torus_faces_the_shoulder),
        cmocka_unit_test(test_goal_constraints),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_load_mug_default_placement),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
