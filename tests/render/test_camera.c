/* Cameras (camera.c): views side by side split the width; each view frames the hand and the
 * object (their boxes project inside the view, filling a good part of it) whatever the table
 * and arm do; front looks along +Y with Z up, side along -X, top down with +Y up; a fixed box
 * frames every scene alike; bad options name their field. */
#include "render_fixture.h"

#include "render/render_internal.h"

static render_fixture F;

static int setup(void **state)
{
    (void)state;
    render_fixture_make(&F, 3, 1, 1);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    render_fixture_free(&F);
    return 0;
}

static hands_render_options views4(void)
{
    hands_render_options o = hands_render_options_defaults();
    o.width = 1000, o.height = 300, o.view_count = 4;
    for (int v = 0; v < 4; v++)
        o.views[v] = (hands_render_view)v;
    return o;
}

static void test_framed_in_each_view(void **state)
{
    (void)state;
    hands_render_options o = views4();
    double lo[3], hi[3], olo[3], ohi[3];
    assert_int_equal(hands_render_scene_part_bounds(F.scene, HANDS_RENDER_HAND, 0, lo, hi, NULL), HANDS_OK);
    assert_int_equal(hands_render_scene_part_bounds(F.scene, HANDS_RENDER_OBJECT, 0, olo, ohi, NULL), HANDS_OK);
    for (int k = 0; k < 3; k++)
        lo[k] = fmin(lo[k], olo[k]), hi[k] = fmax(hi[k], ohi[k]);
    for (int v = 0; v < 4; v++) {
        px_rect r = render_fixture_project_box(F.scene, &o, 0, v, lo, hi, 0);
        int x0 = v * 250;
        assert_true(r.x0 >= x0 - 1 && r.x1 <= x0 + 251 && r.y0 >= -1 && r.y1 <= 301);
        /* fills at least half the view across or down (the persp box's corners reach further) */
        assert_true(r.x1 - r.x0 > 125 || r.y1 - r.y0 > 150);
    }
}

static void test_axes(void **state)
{
    (void)state;
    hands_render_options o = views4();
    double lo[3], hi[3], c[3], px0[2], px1[2];
    assert_int_equal(hands_render_scene_part_bounds(F.scene, HANDS_RENDER_OBJECT, 0, lo, hi, NULL), HANDS_OK);
    for (int k = 0; k < 3; k++)
        c[k] = 0.5 * (lo[k] + hi[k]);
    const double step[3][3] = {{0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}};
    /* where +x, +y, +z go: (view, axis, expected sign of dx, of dy) */
    const int want[6][4] = {{0, 0, 1, 0}, {0, 2, 0, -1}, {1, 1, 1, 0}, {1, 2, 0, -1}, {2, 0, 1, 0}, {2, 1, 0, -1}};
    for (int i = 0; i < 6; i++) {
        double p[3] = {c[0] + step[want[i][1]][0], c[1] + step[want[i][1]][1], c[2] + step[want[i][1]][2]};
        assert_int_equal(hands_render_project(F.scene, &o, 0, want[i][0], c, px0, NULL), HANDS_OK);
        assert_int_equal(hands_render_project(F.scene, &o, 0, want[i][0], p, px1, NULL), HANDS_OK);
        double dx = px1[0] - px0[0], dy = px1[1] - px0[1];
        assert_true(want[i][2] ? dx * want[i][2] > 1 && fabs(dy) < 1e-3 : fabs(dx) < 1e-3);
        assert_true(want[i][3] ? dy * want[i][3] > 1 : 1);
    }
}

static void test_fixed_box(void **state)
{
    (void)state;
    hands_render_options o = hands_render_options_defaults();
    o.width = 200, o.height = 200, o.views[0] = HANDS_VIEW_FRONT;
    o.use_box = true;
    const double lo[3] = {-0.1, -0.1, 0}, hi[3] = {0.1, 0.1, 0.2};
    memcpy(o.box_lo, lo, sizeof lo), memcpy(o.box_hi, hi, sizeof hi);
    double px[2];
    /* the box's centre in the view's centre, its 0.2 m across 1 / 1.18 of the width */
    assert_int_equal(hands_render_project(F.scene, &o, 0, 0, (const double[3]){0, 0, 0.1}, px, NULL), HANDS_OK);
    assert_near(px[0], 100, 0.01);
    assert_near(px[1], 100, 0.01);
    assert_int_equal(hands_render_project(F.scene, &o, 0, 0, (const double[3]){0.1, 0, 0.1}, px, NULL), HANDS_OK);
    assert_near(px[0], 100 + 100 / 1.18, 0.05);
    o.box_lo[2] = 1;
    assert_int_equal(hands_render_project(F.scene, &o, 0, 0, lo, px, NULL), HANDS_ERR_INVALID_ARGUMENT);
}

static void test_bad_options(void **state)
{
    (void)state;
    hands_error err;
    hands_render_options o = hands_render_options_defaults();
    assert_int_equal(rs_check_options(&o, NULL), HANDS_OK);
    o.height = HANDS_RENDER_MAX_SIZE + 1;
    assert_int_equal(rs_check_options(&o, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "size"));
    o = hands_render_options_defaults();
    o.views[0] = (hands_render_view)7;
    assert_int_equal(rs_check_options(&o, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "views[0]"));
    o = hands_render_options_defaults();
    o.samples = 17;
    assert_int_equal(rs_check_options(&o, &err), HANDS_ERR_INVALID_ARGUMENT);
    double px[2];
    o = views4();
    assert_int_equal(hands_render_project(F.scene, &o, 0, 4, (const double[3]){0, 0, 0}, px, &err),
                     HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(rs_check_options(NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_framed_in_each_view), cmocka_unit_test(test_axes),
                                       cmocka_unit_test(test_fixed_box), cmocka_unit_test(test_bad_options)};
    return cmocka_run_group_tests(tests, setup, teardown);
}
