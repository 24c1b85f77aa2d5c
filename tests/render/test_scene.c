/* Render scenes (scene.c): a timeline's scene has its keyframes at its frames' times and its
 * contacts; contacts are checked and replaced; hidden parts have no bounds until shown again;
 * bad arguments and missing files are refused. */
#include "render_fixture.h"

#include "render/render_internal.h"

static void test_keyframes_and_contacts(void **state)
{
    (void)state;
    render_fixture f;
    fixture_make(&f.a, 4, 20, 0, HANDS_RIGHT, 0);
    hands_timeline_contact c = {HANDS_INDEX, 2, {0.05, -0.1, 0.04}, {0, 0, 1}, 0};
    assert_int_equal(hands_timeline_add_contact(f.a.timeline, &c, NULL), HANDS_OK);
    assert_int_equal(hands_render_scene_from_export(&f.a.in, &f.scene, NULL), HANDS_OK);
    assert_int_equal(hands_render_scene_frame_count(f.scene), 4);
    for (int k = 0; k < 4; k++)
        assert_near(hands_render_scene_frame_time(f.scene, k), k / 20.0, 1e-6);
    assert_near(hands_render_scene_frame_time(f.scene, 9), 0, 0);
    assert_near(hands_render_scene_duration(f.scene), 3 / 20.0, 1e-6);
    assert_int_equal(f.scene->contact_count, 1);
    assert_near(f.scene->contacts[0][2], 0.04, 1e-7);
    render_fixture_free(&f);
}

static void test_set_contacts(void **state)
{
    (void)state;
    render_fixture f;
    render_fixture_make(&f, 1, 0, 0);
    hands_vec3 p[2] = {{0, 0, 0.1}, {0.01, 0, 0.1}};
    hands_error err;
    assert_int_equal(hands_render_scene_set_contacts(f.scene, p, 2, NULL), HANDS_OK);
    assert_int_equal(f.scene->contact_count, 2);
    p[1].y = NAN;
    assert_int_equal(hands_render_scene_set_contacts(f.scene, p, 2, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(f.scene->contact_count, 2); /* kept */
    assert_int_equal(hands_render_scene_set_contacts(f.scene, NULL, 1, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_render_scene_set_contacts(f.scene, NULL, 0, NULL), HANDS_OK);
    assert_int_equal(f.scene->contact_count, 0);
    render_fixture_free(&f);
}

static void test_hide(void **state)
{
    (void)state;
    render_fixture f;
    render_fixture_make(&f, 1, 1, 1);
    double lo[3], hi[3];
    int all = f.scene->draw_indices;
    hands_render_scene_hide(f.scene, HANDS_RENDER_ARM, true);
    assert_int_equal(hands_render_scene_part_bounds(f.scene, HANDS_RENDER_ARM, 0, lo, hi, NULL), HANDS_ERR_NOT_FOUND);
    assert_int_equal(hands_render_scene_part_bounds(f.scene, HANDS_RENDER_HAND, 0, lo, hi, NULL), HANDS_OK);
    assert_true(f.scene->draw_indices < all);
    hands_render_scene_hide(f.scene, HANDS_RENDER_ARM, false);
    assert_int_equal(f.scene->draw_indices, all);
    assert_int_equal(hands_render_scene_part_bounds(f.scene, HANDS_RENDER_ARM, 0, lo, hi, NULL), HANDS_OK);
    hands_render_scene_hide(f.scene, HANDS_RENDER_PART_COUNT, true); /* ignored */
    hands_render_scene_hide(NULL, HANDS_RENDER_ARM, true);
    render_fixture_free(&f);
}

static void test_refused(void **state)
{
    (void)state;
    hands_render_scene *s = NULL;
    hands_error err;
    assert_int_equal(hands_render_scene_load("/nonexistent.glb", &s, &err), HANDS_ERR_IO);
    assert_non_null(strstr(err.message, "/nonexistent.glb"));
    assert_int_equal(hands_render_scene_from_glb(NULL, 0, "x", &s, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_render_scene_from_export(NULL, &s, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_null(s);
    hands_render_scene_destroy(NULL);
    assert_int_equal(hands_render_scene_frame_count(NULL), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_keyframes_and_contacts), cmocka_unit_test(test_set_contacts),
                                       cmocka_unit_test(test_hide), cmocka_unit_test(test_refused)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
