/* A scene's world for pictures, and the contact sheet that `hands plan --sheet` writes from the
 * plan it has just made (render_cli.h). */
#include <stdio.h>
#include <stdlib.h>

#include "render_cli.h"

int render_world_load(const char *scene_path, hands_scene_world **w)
{
    static hands_scene s;
    hands_error err;
    *w = NULL;
    if (hands_scene_load(scene_path, &s, &err) != HANDS_OK || hands_scene_world_create(&s, NULL, w, &err) != HANDS_OK)
        return cli_fail(&err);
    return 0;
}

int render_sheet_write(const char *path, const hands_plan *plan, const hands_plan_part *parts, int part_count,
                       const hands_scene_world *w, bool quiet)
{
    hands_error err;
    hands_renderer *r = NULL;
    if (hands_renderer_create(&r, &err) != HANDS_OK) {
        fprintf(stderr, "hands: --sheet %s not written: %s\n", path, err.message);
        return CLI_EXIT_FAIL;
    }
    hands_render_sheet_input in = {plan, w->hand, w->arm, NULL, w->target, &w->support, plan->mode, parts, part_count};
    hands_render_sheet_options o = hands_render_sheet_options_defaults();
    unsigned char *rgb = NULL;
    int width = 0, height = 0, tiles = 0;
    hands_status st = hands_render_plan_sheet(r, &in, &o, &rgb, &width, &height, &tiles, &err);
    if (st == HANDS_OK)
        st = hands_png_write(path, rgb, width, height, &err);
    free(rgb);
    hands_renderer_destroy(r);
    if (st != HANDS_OK) {
        fprintf(stderr, "hands: --sheet %s not written: %s\n", path, err.message);
        return CLI_EXIT_FAIL;
    }
    if (!quiet)
        printf("wrote %s: %d tiles, %d x %d px\n", path, tiles, width, height);
    return 0;
}
