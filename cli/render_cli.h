/* Shared by `hands render` and `hands plan --sheet`: a scene's world planned the way `hands
 * plan` plans it, and the pictures of it. */
#ifndef HANDS_CLI_RENDER_CLI_H
#define HANDS_CLI_RENDER_CLI_H

#include "cli.h"
#include "hands/render.h"

/* A scene's world and, when asked, its plan (the parts, the plan, the status of
 * hands_plan_make: HANDS_ERR_UNREACHABLE still fills the candidates). */
typedef struct render_world {
    hands_scene_world *w;
    hands_plan_part parts[HANDS_CLASSIFY_MAX_PARTS];
    int part_count;
    hands_plan plan;
    hands_status plan_status;
    hands_scene_task task;
    double friction, mass; /* the target's, for the planner */
} render_world;

/* Loads the scene file into rw->w (0, or the exit code after printing the error). */
int render_world_load(const char *scene_path, render_world *rw);
/* Plans it as `hands plan` does (every candidate tested); 0 or the exit code. */
int render_world_plan(render_world *rw);
void render_world_free(render_world *rw);

/* Draws the plan's contact sheet and writes it as a PNG; prints what it wrote (or the error)
 * unless quiet. 0, or CLI_EXIT_FAIL after printing the error. hands plan calls this. */
int render_sheet_write(const char *path, const hands_plan *plan, const hands_plan_part *parts, int part_count,
                       const hands_scene_world *w, bool quiet);

#endif
