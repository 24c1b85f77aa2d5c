/* Shared by `hands render` and `hands plan --sheet`: a scene's world, and the contact sheet. */
#ifndef HANDS_CLI_RENDER_CLI_H
#define HANDS_CLI_RENDER_CLI_H

#include <stdbool.h>

#include "cli.h"
#include "hands/render.h"

/* Loads the scene file and builds its world into *w (0, or the exit code after printing the
 * error). Free with hands_scene_world_destroy. */
int render_world_load(const char *scene_path, hands_scene_world **w);

/* Draws the plan's contact sheet (the tiles naming parts[part_count]'s surfaces) and writes it
 * as a PNG; prints what it wrote unless quiet, or the error. 0, or CLI_EXIT_FAIL after printing
 * the error. hands plan calls this. */
int render_sheet_write(const char *path, const hands_plan *plan, const hands_plan_part *parts, int part_count,
                       const hands_scene_world *w, bool quiet);

#endif
