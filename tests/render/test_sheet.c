/* The contact sheet (sheet.c) of a 5 x 5 x 6 cm block within reach (data/scenes/block-on-table):
 * 24 tiles in 6 columns and 4 rows of the asked tile size, the chosen candidate's tile in colour
 * (the blue block, a green frame) and the rejected ones washed out; bad input is refused. */
#include "render_fixture.h"

#include "hands/classify.h"
#include "hands/environment.h"

static hands_scene_world *W;
static hands_plan P;
static hands_plan_part PARTS[HANDS_CLASSIFY_MAX_PARTS];
static int NPARTS;

/* Plans the scene as `hands plan` does, every candidate tested. */
static int setup(void **state)
{
    (void)state;
    static hands_scene s;
    static hands_classification cls;
    hands_plan_part *parts = PARTS;
    int n = 0;
    hands_arm_ik_workspace *ws = NULL;
    assert_int_equal(hands_scene_load(test_source_path("data/scenes/block-on-table.json"), &s, NULL), HANDS_OK);
    assert_int_equal(hands_scene_world_create(&s, NULL, &W, NULL), HANDS_OK);
    hands_classify_options co = hands_classify_options_defaults();
    co.override = W->classify;
    assert_int_equal(hands_classify(W->target, &co, &cls, NULL), HANDS_OK);
    assert_int_equal(hands_plan_parts_from_classification(&cls, &W->support, W->obstacles, W->obstacle_count,
                                                          W->shoulder, &W->goal, parts, HANDS_CLASSIFY_MAX_PARTS, &n,
                                                          NULL),
                     HANDS_OK);
    assert_int_equal(hands_arm_ik_workspace_create(&ws, NULL), HANDS_OK);
    hands_plan_options po = hands_plan_options_defaults();
    po.reach = hands_arm_fingertip_reach(W->arm);
    po.preferred = W->goal.modes[0];
    po.evaluate_all = true;
    hands_plan_input in = {W->hand, W->arm, parts, n, &W->support, W->obstacles, W->obstacle_count,
                           W->arm_start.q, NULL, &W->goal};
    assert_int_equal(hands_plan_make(&in, &po, ws, &P, NULL), HANDS_OK);
    hands_arm_ik_workspace_destroy(ws);
    NPARTS = n;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    hands_scene_world_destroy(W);
    return 0;
}

/* Blue pixels in tile i. */
static int blue_in_tile(const unsigned char *rgb, int w, const hands_render_sheet_options *o, int i)
{
    int x0 = 4 + (i % 6) * (o->tile_width + 4), y0 = 4 + (i / 6) * (o->tile_height + 4), n = 0;
    for (int y = y0; y < y0 + o->tile_height; y++)
        for (int x = x0; x < x0 + o->tile_width; x++)
            n += px_blue(rgb + 3 * ((size_t)y * w + x));
    return n;
}

static void test_block_sheet(void **state)
{
    (void)state;
    hands_renderer *r = render_fixture_renderer();
    hands_render_sheet_input in = {&P, W->hand, W->arm, NULL, W->target, &W->support, P.mode, PARTS, NPARTS};
    hands_render_sheet_options o = hands_render_sheet_options_defaults();
    o.tile_width = 128, o.tile_height = 96;
    unsigned char *rgb = NULL;
    int w = 0, h = 0, tiles = 0;
    assert_int_equal(hands_render_plan_sheet(r, &in, &o, &rgb, &w, &h, &tiles, NULL), HANDS_OK);
    assert_int_equal(P.count, 24);
    assert_int_equal(tiles, 24);
    assert_int_equal(w, 6 * 128 + 7 * 4);
    assert_int_equal(h, 4 * 96 + 5 * 4);
    int chosen = blue_in_tile(rgb, w, &o, P.chosen);
    assert_true(chosen > 100);
    for (int i = 0; i < P.count; i++)
        if (P.candidates[i].status == HANDS_CANDIDATE_REJECTED)
            assert_true(blue_in_tile(rgb, w, &o, i) < chosen / 10);
    free(rgb);
    hands_error err;
    o.columns = 0;
    assert_int_equal(hands_render_plan_sheet(r, &in, &o, &rgb, &w, &h, &tiles, &err), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_render_sheet_options_defaults();
    in.object = NULL;
    assert_int_equal(hands_render_plan_sheet(r, &in, &o, &rgb, &w, &h, &tiles, &err), HANDS_ERR_INVALID_ARGUMENT);
    hands_renderer_destroy(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_block_sheet)};
    return cmocka_run_group_tests(tests, setup, teardown);
}
