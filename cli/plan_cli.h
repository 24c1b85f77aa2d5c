/* What `hands plan` and `hands grasp` share: their task options, the scene they build, the plan
 * they make and its JSON. */
#ifndef HANDS_CLI_PLAN_CLI_H
#define HANDS_CLI_PLAN_CLI_H

#include <stdbool.h>

#include "cli.h"
#include "hands/classify.h"
#include "hands/plan.h"
#include "hands/scene.h"

/* The object and the task, from the command line. */
typedef struct cli_task {
    const char *file, *scene, *goal;
    hands_scene_object object;
    hands_grasp_mode mode;
    hands_structure structure;
    int pick;
    double weight_translation, weight_rotation; /* NAN: the defaults */
    bool first;                                 /* stop testing at the first that passes */
    bool oppose_pinch_finger;                   /* --oppose pinch-finger: the paper's placement */
    int side;                                   /* -1: the scene's; else hands_side */
    int webxr;                                  /* -1: the scene's hand; 0 the sized default
                                                   model; 1 the WebXR generic hand (--hand) */
} cli_task;

void cli_task_defaults(cli_task *t);

/* The task options into t: --scene, --goal, --mode, --structure, --pick, --weight-translation,
 * --weight-rotation, --first, --side, --hand. A command takes FILE into t->file, and the object's
 * options (cli_object_options(&t->object)) besides, and checks them with cli_file_or_scene. */
cli_group cli_task_options(cli_task *t);

/* The task's scene: the scene file's, or the default one with FILE as its target; the options
 * override its task, hand side and hand. -1 when loaded, else an exit status (reported). */
int cli_task_scene(const cli_task *t, hands_scene *s, hands_error *err);

/* Everything a plan was made from, and the plan. */
typedef struct cli_planned {
    hands_scene scene;
    hands_scene_world *world;
    hands_classification cls;
    hands_plan_part parts[HANDS_CLASSIFY_MAX_PARTS];
    int part_count;
    hands_system_postures postures;
    hands_arm_ik_workspace *ws;
    hands_plan plan;
    hands_status status; /* of hands_plan_make: HANDS_OK or HANDS_ERR_UNREACHABLE */
    const char *name;    /* the scene's or the file's */
} cli_planned;

/* Loads the scene (the file's, or the default one with FILE as its target), classifies the
 * target, gathers its parts and plans. Returns -1 when a plan was made (p->status says whether
 * a candidate was chosen), else an exit status (the error reported). evaluate_all: test every
 * candidate (else as --first asks). */
int cli_plan_make(const cli_task *t, bool evaluate_all, cli_planned *p, hands_error *err);

/* Plans again in the same world with candidate `pick` forced (p->plan and p->status replaced). */
void cli_plan_pick(const cli_task *t, int pick, cli_planned *p, hands_error *err);

void cli_planned_free(cli_planned *p);

/* The `hands plan --json` object. */
cJSON *cli_plan_json(const cli_planned *p);

#endif
