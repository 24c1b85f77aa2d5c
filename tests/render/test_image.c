/* Pictures (image.c): the skinned hand over a cube, seen in every view: the picture has the
 * requested size and layout; the hand's and the arm's warm colour appear inside the projections
 * of their bounding boxes, the cube's blue inside its box's, and the backdrop everywhere else;
 * the picture is neither blank nor uniform; the same of the demo (the sample mug grasped on the
 * default table). Views parse by name; bad options are refused. */
#include <math.h>
#include <stdio.h>

#include "render_fixture.h"

#include "hands/motion.h"

#define W 1200
#define H 400

static hands_renderer *R;
static render_fixture F;

static int setup(void **state)
{
    (void)state;
    R = render_fixture_renderer();
    render_fixture_make(&F, 5, 1, 0);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    render_fixture_free(&F);
    hands_renderer_destroy(R);
    return 0;
}

static hands_render_options four_views(void)
{
    hands_render_options o = hands_render_options_defaults();
    o.width = W, o.height = H, o.view_count = 4, o.labels = false;
    for (int v = 0; v < 4; v++)
        o.views[v] = (hands_render_view)v;
    return o;
}

static void check_view_of(const hands_render_scene *scene, const unsigned char *rgb, const hands_render_options *o, int v,
                          double t)
{
    double lo[3][3], hi[3][3];
    const hands_render_part parts[3] = {HANDS_RENDER_HAND, HANDS_RENDER_ARM, HANDS_RENDER_OBJECT};
    px_rect box[3];
    for (int p = 0; p < 3; p++) {
        assert_int_equal(hands_render_scene_part_bounds(scene, parts[p], t, lo[p], hi[p], NULL), HANDS_OK);
        box[p] = render_fixture_project_box(scene, o, t, v, lo[p], hi[p], 3);
    }
    int n = o->view_count, x0 = v * (W / n), x1 = v == n - 1 ? W : x0 + W / n, warm_in = 0, blue_in = 0, stray = 0,
        outside = 0;
    for (int y = 0; y < H; y++)
        for (int x = x0 + 1; x < x1; x++) { /* column x0 is the rule between views */
            const unsigned char *p = rgb + 3 * ((size_t)y * W + x);
            int in_hand = px_in(box[0], x, y) || px_in(box[1], x, y), in_obj = px_in(box[2], x, y);
            warm_in += in_hand && px_warm(p);
            blue_in += in_obj && px_blue(p);
            stray += !in_hand && !in_obj && !px_backdrop(p);
            outside += !in_hand && !in_obj;
        }
    print_message("view %s: %d warm px in the hand's and arm's boxes, %d blue in the cube's, %d of %d outside "
                  "them not backdrop\n",
                  hands_render_view_name(o->views[v]), warm_in, blue_in, stray, outside);
    assert_true(outside > (x1 - x0) * H / 10); /* the backdrop test has room to fail */
    assert_true(warm_in > 200);
    assert_true(blue_in > 50);
    assert_int_equal(stray, 0);
}

static void check_view(const unsigned char *rgb, const hands_render_options *o, int v, double t)
{
    check_view_of(F.scene, rgb, o, v, t);
}

/* The demo (make demo): the sample mug on the default table grasped by `hands grasp`'s pipeline
 * (scene, classification, plan, motion), drawn at its last frame from the front, the side and in
 * perspective with the table hidden: each part's colour inside its box, backdrop elsewhere. */
static void test_the_demo(void **state)
{
    (void)state;
    static hands_scene sc;
    hands_scene_defaults(&sc);
    sc.target.is_mesh = true;
    snprintf(sc.target.mesh_path, sizeof sc.target.mesh_path, "/usr/share/mujoco/model/mug/mug.obj");
    sc.target.units = HANDS_UNIT_CM;
    sc.target.y_up = true;
    sc.hand.webxr = true;
    hands_scene_world *w = NULL;
    assert_int_equal(hands_scene_world_create(&sc, NULL, &w, NULL), HANDS_OK);
    hands_classify_options co = hands_classify_options_defaults();
    co.override = w->classify;
    static hands_classification cls;
    static hands_plan_part parts[HANDS_CLASSIFY_MAX_PARTS];
    static hands_system_postures sys;
    static hands_plan plan;
    int n = 0;
    hands_arm_ik_workspace *ws = NULL;
    assert_int_equal(hands_classify(w->target, &co, &cls, NULL), HANDS_OK);
    assert_int_equal(hands_plan_parts_from_classification(&cls, &w->support, w->obstacles, w->obstacle_count, w->shoulder,
                                                          &w->goal, parts, HANDS_CLASSIFY_MAX_PARTS, &n, NULL),
                     HANDS_OK);
    assert_int_equal(hands_system_postures_compute(w->hand, &sys, NULL), HANDS_OK);
    assert_int_equal(hands_arm_ik_workspace_create(&ws, NULL), HANDS_OK);
    hands_plan_input in = {w->hand, w->arm, parts, n, &w->support, w->obstacles, w->obstacle_count, w->arm_start.q, &sys,
                           &w->goal};
    assert_int_equal(hands_plan_make(&in, NULL, ws, &plan, NULL), HANDS_OK);
    hands_bvh *bvh = NULL;
    assert_int_equal(hands_bvh_build(w->target, NULL, &bvh, NULL), HANDS_OK);
    hands_motion_input mi = {w->hand, w->arm, &sys, &plan, parts, n, bvh, &w->support, w->obstacles, w->obstacle_count,
                             w->arm_start.q, &w->hand_start};
    hands_timeline *t = NULL;
    assert_int_equal(hands_motion_make(&mi, NULL, ws, &t, NULL, NULL), HANDS_OK);
    hands_export_input ex = {t, w->hand, w->arm, w->target, &w->support};
    hands_render_scene *scene = NULL;
    assert_int_equal(hands_render_scene_from_export(&ex, &scene, NULL), HANDS_OK);
    hands_render_scene_hide(scene, HANDS_RENDER_TABLE, true);
    hands_render_options o = hands_render_options_defaults();
    o.width = W, o.height = H, o.view_count = 3, o.labels = false;
    o.views[0] = HANDS_VIEW_FRONT, o.views[1] = HANDS_VIEW_SIDE, o.views[2] = HANDS_VIEW_PERSP;
    unsigned char *rgb = malloc(3 * W * H);
    int last = hands_render_scene_frame_count(scene) - 1;
    assert_int_equal(hands_render_frame(R, scene, &o, last, rgb, NULL), HANDS_OK);
    for (int v = 0; v < 3; v++)
        check_view_of(scene, rgb, &o, v, hands_render_scene_frame_time(scene, last));
    free(rgb);
    hands_render_scene_destroy(scene);
    hands_timeline_destroy(t);
    hands_bvh_destroy(bvh);
    hands_arm_ik_workspace_destroy(ws);
    hands_scene_world_destroy(w);
}

static void test_parts_inside_their_boxes(void **state)
{
    (void)state;
    hands_render_options o = four_views();
    unsigned char *rgb = malloc(3 * W * H);
    for (int frame = 0; frame < 5; frame += 4) {
        double t = hands_render_scene_frame_time(F.scene, frame);
        assert_int_equal(hands_render_frame(R, F.scene, &o, frame, rgb, NULL), HANDS_OK);
        for (int v = 0; v < 4; v++)
            check_view(rgb, &o, v, t);
    }
    free(rgb);
}

static void test_not_blank_nor_uniform(void **state)
{
    (void)state;
    hands_render_options o = hands_render_options_defaults();
    o.width = 320, o.height = 240;
    unsigned char *rgb = malloc(3 * 320 * 240);
    assert_int_equal(hands_render_image(R, F.scene, &o, 0, rgb, NULL), HANDS_OK);
    /* distinct colours, coarsely: shading gives many */
    static unsigned char seen[1 << 15];
    memset(seen, 0, sizeof seen);
    int distinct = 0;
    for (int i = 0; i < 320 * 240; i++) {
        const unsigned char *p = rgb + 3 * i;
        int key = (p[0] >> 3) << 10 | (p[1] >> 3) << 5 | p[2] >> 3;
        distinct += !seen[key]++;
    }
    print_message("%d distinct colours\n", distinct);
    assert_true(distinct > 100);
    free(rgb);
}

static void test_label_drawn(void **state)
{
    (void)state;
    hands_render_options o = hands_render_options_defaults();
    o.width = 320, o.height = 240;
    unsigned char *a = malloc(3 * 320 * 240), *b = malloc(3 * 320 * 240);
    assert_int_equal(hands_render_image(R, F.scene, &o, 0, a, NULL), HANDS_OK);
    o.labels = false;
    assert_int_equal(hands_render_image(R, F.scene, &o, 0, b, NULL), HANDS_OK);
    int differ_in_corner = 0, differ_elsewhere = 0;
    for (int y = 0; y < 240; y++)
        for (int x = 0; x < 320; x++) {
            int d = memcmp(a + 3 * (y * 320 + x), b + 3 * (y * 320 + x), 3) != 0;
            *(x < 60 && y < 20 ? &differ_in_corner : &differ_elsewhere) += d;
        }
    assert_true(differ_in_corner > 20);  /* "persp" in the corner */
    assert_int_equal(differ_elsewhere, 0);
    free(a), free(b);
}

static void test_views_parse(void **state)
{
    (void)state;
    hands_render_view v[HANDS_VIEW_COUNT];
    int n = 0;
    hands_error err;
    assert_int_equal(hands_render_views_parse("front,side,top,persp", v, &n, NULL), HANDS_OK);
    assert_int_equal(n, 4);
    assert_int_equal(v[2], HANDS_VIEW_TOP);
    assert_int_equal(hands_render_views_parse("side", v, &n, NULL), HANDS_OK);
    assert_int_equal(n, 1);
    assert_int_equal(hands_render_views_parse("front,back", v, &n, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "'back'"));
    assert_int_equal(hands_render_views_parse("top,top", v, &n, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_render_views_parse("", v, &n, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_string_equal(hands_render_view_name(HANDS_VIEW_PERSP), "persp");
    assert_null(hands_render_view_name(HANDS_VIEW_COUNT));
}

static void test_bad_options(void **state)
{
    (void)state;
    unsigned char px[3 * 16];
    hands_render_options o = hands_render_options_defaults();
    hands_error err;
    o.width = 0;
    assert_int_equal(hands_render_image(R, F.scene, &o, 0, px, &err), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_render_options_defaults();
    o.view_count = 5;
    assert_int_equal(hands_render_image(R, F.scene, &o, 0, px, &err), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_render_options_defaults();
    o.grey = 2;
    assert_int_equal(hands_render_image(R, F.scene, &o, 0, px, &err), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_render_options_defaults();
    assert_int_equal(hands_render_frame(R, F.scene, &o, 5, px, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_render_image(NULL, F.scene, &o, 0, px, &err), HANDS_ERR_INVALID_ARGUMENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parts_inside_their_boxes), cmocka_unit_test(test_not_blank_nor_uniform),
        cmocka_unit_test(test_label_drawn),             cmocka_unit_test(test_views_parse),
        cmocka_unit_test(test_bad_options),              cmocka_unit_test(test_the_demo),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
