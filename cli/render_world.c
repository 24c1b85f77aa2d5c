/* A scene planned for pictures (render_cli.h), and the contact sheet that `hands plan --sheet`
 * writes. The plan is made as `hands plan` makes it (every candidate tested), so the sheet and
 * the table that command prints agree. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_cli.h"

int render_world_load(const char *scene_path, render_world *rw)
{
    static hands_scene s;
    hands_error err;
    memset(rw, 0, sizeof *rw);
    if (hands_scene_load(scene_path, &s, &err) != HANDS_OK || hands_scene_world_create(&s, NULL, &rw->w, &err) != HANDS_OK)
        return cli_fail(&err);
    rw->task = s.task;
    rw->friction = s.target.friction;
    hands_mass_options mo = hands_mass_options_defaults();
    mo.density = s.target.density, mo.mass = s.target.mass;
    hands_mass_properties mp;
    if (hands_mesh_mass_properties(rw->w->target, &mo, &mp, NULL) == HANDS_OK)
        rw->mass = mp.mass;
    return 0;
}

int render_world_plan(render_world *rw)
{
    hands_scene_world *w = rw->w;
    hands_error err;
    hands_classify_options co = hands_classify_options_defaults();
    co.override = w->classify;
    static hands_classification cls;
    hands_arm_ik_workspace *ws = NULL;
    hands_status st = hands_classify(w->target, &co, &cls, &err);
    if (st == HANDS_OK)
        st = hands_plan_parts_from_classification(&cls, &w->support, w->obstacles, w->obstacle_count, w->shoulder,
                                                  &w->goal, rw->parts, HANDS_CLASSIFY_MAX_PARTS, &rw->part_count, &err);
    if (st == HANDS_OK)
        st = hands_arm_ik_workspace_create(&ws, &err);
    if (st != HANDS_OK)
        return cli_fail(&err);
    hands_plan_options po = hands_plan_options_defaults();
    po.reach = hands_arm_fingertip_reach(w->arm);
    po.mode = rw->task.mode;
    po.preferred = w->goal.modes[0];
    po.structure = rw->task.structure;
    po.pick = rw->task.candidate;
    po.evaluate_all = true;
    po.friction = rw->friction;
    po.mass = rw->mass;
    hands_plan_input in = {w->hand, w->arm, rw->parts, rw->part_count, &w->support, w->obstacles,
                           w->obstacle_count, w->arm_start.q, NULL, &w->goal};
    rw->plan_status = hands_plan_make(&in, &po, ws, &rw->plan, &err);
    hands_arm_ik_workspace_destroy(ws);
    if (rw->plan_status != HANDS_OK && rw->plan_status != HANDS_ERR_UNREACHABLE)
        return cli_fail(&err);
    return 0;
}

void render_world_free(render_world *rw)
{
    hands_scene_world_destroy(rw->w);
    rw->w = NULL;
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
