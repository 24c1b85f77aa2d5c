/* The task options, the scene and the plan shared by `hands plan` and `hands grasp`. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plan_cli.h"

void cli_task_defaults(cli_task *t)
{
    memset(t, 0, sizeof *t);
    hands_scene_object_defaults(&t->object);
    t->mode = HANDS_GRASP_MODE_AUTO;
    t->structure = HANDS_STRUCTURE_AUTO;
    t->pick = -1;
    t->weight_translation = t->weight_rotation = NAN;
    t->side = -1;
    t->webxr = -1;
}

static int parse_structure(const char *value, void *dest, char *why, size_t cap)
{
    (void)why, (void)cap;
    return hands_structure_parse(value, dest) ? 0 : -1;
}

static const char *const mode_names[] = {"lateral", "palmar", "power", NULL};
static const char *const oppose_names[] = {"fingers", "pinch-finger", NULL};
static const int mode_values[] = {HANDS_GRASP_MODE_LATERAL, HANDS_GRASP_MODE_PALMAR, HANDS_GRASP_MODE_POWER};

cli_group cli_task_options(cli_task *t)
{
    const cli_option o[] = {
        {"--scene SCENE", CLI_STRING, CLI_DEST(t->scene), "a scene file (docs/scene.md) instead of FILE"},
        {"--goal G", CLI_STRING, CLI_DEST(t->goal), "what the grasp is for (data/goals.json)"},
        {"--mode", CLI_ENUM, CLI_DEST(t->mode), "the grasp mode (default: the goal's)", .names = mode_names,
         .values = mode_values},
        {"--structure NAME", CLI_CALL, CLI_DEST(t->structure), "the hand structure, pinch-TI .. five-TIMRL or auto",
         .parse = parse_structure, .takes = "pinch-TI .. five-TIMRL or auto"},
        {"--pick N", CLI_INT, CLI_DEST(t->pick), "the feasible candidate N instead of the cheapest", CLI_AT_LEAST(0)},
        {"--weight-translation W", CLI_DOUBLE, CLI_DEST(t->weight_translation),
         "cost per metre of wrist travel (default 1)", CLI_AT_LEAST(0)},
        {"--weight-rotation W", CLI_DOUBLE, CLI_DEST(t->weight_rotation),
         "cost per radian of wrist rotation (default 0.1)", CLI_AT_LEAST(0)},
        {"--first", CLI_FLAG, CLI_DEST(t->first), "stop testing at the first candidate that passes"},
        {"--oppose", CLI_ENUM, CLI_DEST(t->oppose_pinch_finger),
         "what the thumb opposes: the grasp fingers' middle (default) or the pinch finger (the paper's)",
         .names = oppose_names},
        {"--side", CLI_ENUM, CLI_DEST(t->side), "the hand and arm (default: the scene's)", .names = cli_side_names,
         .values = cli_side_values},
        {"--hand", CLI_ENUM, CLI_DEST(t->webxr), "the WebXR generic hand, or the scene's sized model",
         .names = cli_hand_names, .values = cli_hand_values},
    };
    return cli_group_of(o, sizeof o / sizeof o[0]);
}

int cli_task_scene(const cli_task *a, hands_scene *s, hands_error *err)
{
    if (a->scene) {
        if (hands_scene_load(a->scene, s, err) != HANDS_OK)
            return cli_fail(err);
    } else {
        hands_scene_defaults(s);
        s->target = a->object;
        s->target.is_mesh = true;
        if (strlen(a->file) >= sizeof s->target.mesh_path) {
            fprintf(stderr, "hands: %s: path too long\n", a->file);
            return CLI_EXIT_FAIL;
        }
        strcpy(s->target.mesh_path, a->file);
        snprintf(s->target.name, sizeof s->target.name, "object");
    }
    if (a->goal) {
        if (strlen(a->goal) >= sizeof s->task.goal) {
            fprintf(stderr, "hands: --goal: the name '%s' is too long\n", a->goal);
            return CLI_EXIT_USAGE;
        }
        strcpy(s->task.goal, a->goal);
    }
    if (a->mode != HANDS_GRASP_MODE_AUTO)
        s->task.mode = a->mode;
    if (a->structure != HANDS_STRUCTURE_AUTO)
        s->task.structure = a->structure;
    if (a->pick >= 0)
        s->task.candidate = a->pick;
    if (a->side >= 0)
        s->hand.left = a->side == HANDS_LEFT;
    if (a->webxr >= 0 && !s->hand.model_path[0])
        s->hand.webxr = a->webxr == 1;
    return -1;
}

static hands_plan_options plan_options(const cli_task *a, const cli_planned *p, bool evaluate_all)
{
    const hands_scene *s = &p->scene;
    hands_plan_options po = hands_plan_options_defaults();
    po.reach = hands_arm_fingertip_reach(p->world->arm);
    po.mode = s->task.mode;
    po.preferred = p->world->goal.modes[0];
    po.structure = s->task.structure;
    po.pick = s->task.candidate;
    po.friction = s->target.friction;
    po.evaluate_all = evaluate_all;
    po.oppose_pinch_finger = a->oppose_pinch_finger;
    if (isfinite(a->weight_translation))
        po.weight_translation = a->weight_translation;
    if (isfinite(a->weight_rotation))
        po.weight_rotation = a->weight_rotation;
    hands_mass_options mo = hands_mass_options_defaults();
    mo.density = s->target.density, mo.mass = s->target.mass;
    hands_mass_properties mp;
    if (hands_mesh_mass_properties(p->world->target, &mo, &mp, NULL) == HANDS_OK)
        po.mass = mp.mass;
    return po;
}

int cli_plan_make(const cli_task *t, bool evaluate_all, cli_planned *p, hands_error *err)
{
    memset(p, 0, sizeof *p);
    int rc = cli_task_scene(t, &p->scene, err);
    if (rc >= 0)
        return rc;
    p->name = t->scene ? t->scene : t->file;
    if (hands_scene_world_create(&p->scene, NULL, &p->world, err) != HANDS_OK)
        return cli_fail(err);
    hands_scene_world *w = p->world;
    hands_classify_options co = hands_classify_options_defaults();
    co.override = w->classify;
    hands_status st = hands_classify(w->target, &co, &p->cls, err);
    if (st == HANDS_OK)
        st = hands_plan_parts_from_classification(&p->cls, &w->support, w->obstacles, w->obstacle_count, w->shoulder,
                                                  &w->goal, p->parts, HANDS_CLASSIFY_MAX_PARTS, &p->part_count, err);
    if (st == HANDS_OK)
        st = hands_system_postures_compute(w->hand, &p->postures, err);
    if (st == HANDS_OK)
        st = hands_arm_ik_workspace_create(&p->ws, err);
    if (st != HANDS_OK) {
        fprintf(stderr, "hands: %s: %s\n", p->name, err->message);
        return CLI_EXIT_FAIL;
    }
    hands_plan_options po = plan_options(t, p, evaluate_all && !t->first);
    hands_plan_input in = {w->hand, w->arm, p->parts, p->part_count, &w->support, w->obstacles, w->obstacle_count,
                           w->arm_start.q, &p->postures, &w->goal};
    p->status = hands_plan_make(&in, &po, p->ws, &p->plan, err);
    if (p->status != HANDS_OK && p->status != HANDS_ERR_UNREACHABLE) {
        fprintf(stderr, "hands: %s: %s\n", p->name, err->message);
        return p->status == HANDS_ERR_INVALID_ARGUMENT ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
    }
    return -1;
}

void cli_plan_pick(const cli_task *t, int pick, cli_planned *p, hands_error *err)
{
    hands_scene_world *w = p->world;
    hands_plan_options po = plan_options(t, p, false);
    po.pick = pick;
    hands_plan_input in = {w->hand, w->arm, p->parts, p->part_count, &w->support, w->obstacles, w->obstacle_count,
                           w->arm_start.q, &p->postures, &w->goal};
    p->status = hands_plan_make(&in, &po, p->ws, &p->plan, err);
}

void cli_planned_free(cli_planned *p)
{
    if (!p)
        return;
    hands_arm_ik_workspace_destroy(p->ws);
    hands_scene_world_destroy(p->world);
    p->ws = NULL, p->world = NULL;
}

/* ---- JSON ---- */

static cJSON *json_primitive(const hands_primitive *p)
{
    cJSON *o = cJSON_CreateObject(), *at = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", hands_primitive_type_name(p->type));
    for (int i = 0; i < hands_primitive_attribute_count(p->type); i++)
        cJSON_AddNumberToObject(at, hands_primitive_attribute_name(p->type, i), p->dims[i]);
    cJSON_AddItemToObject(o, "attributes", at);
    cJSON_AddItemToObject(o, "pose", cli_json_pose(p->pose));
    return o;
}

static cJSON *json_candidate(const hands_plan_part *parts, const hands_candidate *c)
{
    const hands_environment *env = &parts[c->part].env;
    cJSON *o = cJSON_CreateObject(), *s = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "index", c->index);
    cJSON_AddStringToObject(o, "part", parts[c->part].name);
    cJSON_AddStringToObject(o, "family", hands_candidate_family_name(c->family));
    cJSON_AddStringToObject(s, "thumb", env->surfaces[c->thumb_surface].name);
    cJSON_AddStringToObject(s, "fingers", env->surfaces[c->finger_surface].name);
    cJSON_AddItemToObject(s, "palm_side", cli_json_vec3(c->palm));
    cJSON_AddItemToObject(s, "thumb_point", cli_json_vec3(c->thumb_point));
    cJSON_AddItemToObject(s, "finger_point", cli_json_vec3(c->finger_point));
    cJSON_AddItemToObject(o, "surfaces", s);
    bool ok = c->status == HANDS_CANDIDATE_FEASIBLE, tried = c->status != HANDS_CANDIDATE_REJECTED;
    cJSON_AddStringToObject(o, "status", hands_candidate_status_name(c->status));
    if (tried)
        cJSON_AddNullToObject(o, "rejected_by");
    else
        cJSON_AddStringToObject(o, "rejected_by", hands_plan_test_name(c->rejected_by));
    cJSON *nums = cJSON_CreateArray();
    for (int i = 0; i < HANDS_CANDIDATE_NUMBERS; i++)
        cJSON_AddItemToArray(nums, isfinite(c->numbers[i]) ? cJSON_CreateNumber(c->numbers[i]) : cJSON_CreateNull());
    cJSON_AddItemToObject(o, "numbers", nums);
    cJSON_AddNumberToObject(o, "gap", c->gap);
    if (tried && isfinite(c->cost)) {
        cJSON_AddNumberToObject(o, "cost", c->cost);
        cJSON_AddItemToObject(o, "wrist", cli_json_pose(c->wrist));
        cJSON_AddStringToObject(o, "structure", hands_structure_name(c->structure));
        cJSON_AddNumberToObject(o, "roll", c->roll);
        cJSON_AddItemToObject(o, "thumb_turn", isfinite(c->thumb_turn) ? cJSON_CreateNumber(c->thumb_turn) : cJSON_CreateNull());
        cJSON_AddBoolToObject(o, "tripod", c->tripod);
    } else {
        cJSON_AddNullToObject(o, "cost");
        cJSON_AddNullToObject(o, "wrist");
    }
    if (ok)
        cJSON_AddNumberToObject(o, "rank", c->rank);
    else
        cJSON_AddNullToObject(o, "rank");
    return o;
}

cJSON *cli_plan_json(const cli_planned *pl)
{
    const hands_classification *cls = &pl->cls;
    const hands_plan_part *parts = pl->parts;
    int part_count = pl->part_count;
    const hands_plan *p = &pl->plan;
    bool chosen = pl->status == HANDS_OK;
    cJSON *o = cJSON_CreateObject(), *arr = cJSON_CreateArray(), *pa = cJSON_CreateArray();
    cJSON_AddItemToObject(o, "primitive", json_primitive(&cls->primitive));
    if (chosen)
        cJSON_AddStringToObject(o, "part", parts[p->candidates[p->chosen].part].name);
    else
        cJSON_AddNullToObject(o, "part");
    for (int i = 0; i < part_count; i++) {
        cJSON *q = cJSON_CreateObject();
        cJSON_AddStringToObject(q, "name", parts[i].name);
        cJSON_AddItemToObject(q, "primitive", json_primitive(&parts[i].primitive));
        cJSON_AddItemToArray(pa, q);
    }
    cJSON_AddItemToObject(o, "parts", pa);
    for (int i = 0; i < p->count; i++)
        cJSON_AddItemToArray(arr, json_candidate(parts, &p->candidates[i]));
    cJSON_AddItemToObject(o, "candidates", arr);
    cJSON *rej = cJSON_CreateObject();
    for (int t = HANDS_TEST_REACH; t < HANDS_TEST_COUNT; t++)
        cJSON_AddNumberToObject(rej, hands_plan_test_name((hands_plan_test)t), p->rejected[t]);
    cJSON_AddItemToObject(o, "rejected", rej);
    if (chosen) {
        cJSON_AddNumberToObject(o, "chosen", p->chosen);
        cJSON_AddStringToObject(o, "mode", hands_grasp_mode_name(p->mode));
        cJSON_AddNumberToObject(o, "grip_force", p->grip_force);
        cJSON_AddNumberToObject(o, "grip_strength", p->grip_strength);
        cJSON_AddStringToObject(o, "structure", hands_structure_name(p->structure));
        cJSON_AddStringToObject(o, "pinch_finger", hands_finger_name(p->pinch_finger));
        cJSON_AddItemToObject(o, "preshape", cli_json_doubles(p->preshape.q, HANDS_HAND_DOF));
        cJSON_AddItemToObject(o, "arm", cli_json_doubles(p->arm, HANDS_ARM_JOINTS));
    } else {
        cJSON_AddNullToObject(o, "chosen");
    }
    return o;
}

