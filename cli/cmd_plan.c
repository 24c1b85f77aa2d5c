/* hands plan: the target approach (paper 4.4-4.4.4) for an object on the table: every grasp
 * candidate with the test that rejected it or its cost, the chosen one, its grasp mode, hand
 * structure, pinch finger, preshape and arm. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hands/classify.h"
#include "hands/environment.h"
#include "hands/plan.h"
#include "render_cli.h"

static const char *const USAGE =
    "hands plan FILE|--scene SCENE [--units m|cm|mm|in] [--scale S] [--up y|z] [--goal G]\n"
    "           [--mode lateral|palmar|power] [--structure NAME] [--pick N]\n"
    "           [--weight-translation W] [--weight-rotation W] [--first] [--json]\n"
    "           [--sheet OUT.png]\n"
    "  FILE: a mesh placed on the default scene's table (the default right arm and shoulder);\n"
    "  --pick N chooses candidate N (it must be feasible) instead of the cheapest;\n"
    "  cost = W_t x wrist travel (m) + W_r x wrist rotation (rad), defaults 1 and 0.1;\n"
    "  --first stops testing at the first candidate that passes (the others: untested);\n"
    "  --sheet writes a contact sheet: a picture of every candidate (hands render)";

typedef struct args {
    const char *file, *scene, *goal, *sheet;
    hands_scene_object object;
    hands_grasp_mode mode;
    hands_structure structure;
    int pick;
    double weight_translation, weight_rotation;
    bool json, first;
} args;

static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    hands_scene_object_defaults(&a->object);
    a->mode = HANDS_GRASP_MODE_AUTO;
    a->structure = HANDS_STRUCTURE_AUTO;
    a->pick = -1;
    a->weight_translation = a->weight_rotation = NAN;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v = NULL;
        int k;
        double d;
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            printf("usage: %s\n", USAGE);
            return CLI_EXIT_OK;
        } else if (!strcmp(o, "--json")) {
            a->json = true;
        } else if (!strcmp(o, "--scene")) {
            if (!(a->scene = cli_take_string(argc, argv, &i)))
                return cli_usage(USAGE, "--scene needs a file");
        } else if (!strcmp(o, "--sheet")) {
            if (!(a->sheet = cli_take_string(argc, argv, &i)))
                return cli_usage(USAGE, "--sheet needs a file (.png)");
        } else if (!strcmp(o, "--goal")) {
            if (!(a->goal = cli_take_string(argc, argv, &i)))
                return cli_usage(USAGE, "--goal needs a goal's name");
        } else if ((k = cli_object_option(argc, argv, &i, &a->object, USAGE)) != 0) {
            if (k != 1)
                return k;
        } else if (!strcmp(o, "--mode")) {
            if (!hands_grasp_mode_parse(v = cli_take_string(argc, argv, &i), &a->mode) || a->mode == HANDS_GRASP_MODE_AUTO)
                return cli_usage(USAGE, "--mode takes lateral, palmar or power, not '%s'", v ? v : "");
        } else if (!strcmp(o, "--structure")) {
            if (!hands_structure_parse(v = cli_take_string(argc, argv, &i), &a->structure))
                return cli_usage(USAGE, "--structure takes pinch-TI .. five-TIMRL or auto, not '%s'", v ? v : "");
        } else if (!strcmp(o, "--first")) {
            a->first = true;
        } else if (!strcmp(o, "--weight-translation") || !strcmp(o, "--weight-rotation")) {
            if (cli_parse_double(v = cli_take_string(argc, argv, &i), &d) || !(d >= 0) || !isfinite(d))
                return cli_usage(USAGE, "%s takes a weight >= 0, not '%s'", o, v ? v : "");
            *(!strcmp(o, "--weight-translation") ? &a->weight_translation : &a->weight_rotation) = d;
        } else if (!strcmp(o, "--pick")) {
            if (cli_parse_double(v = cli_take_string(argc, argv, &i), &d) || d != (int)d || d < 0)
                return cli_usage(USAGE, "--pick takes a candidate's index, not '%s'", v ? v : "");
            a->pick = (int)d;
        } else if (o[0] == '-' && o[1]) {
            return cli_usage(USAGE, "unknown option '%s'", o);
        } else if (a->file) {
            return cli_usage(USAGE, "one FILE only ('%s' and '%s')", a->file, o);
        } else {
            a->file = o;
        }
    }
    size_t n = a->file ? strlen(a->file) : 0;
    if (a->file && !a->scene && n > 5 && !strcmp(a->file + n - 5, ".json"))
        a->scene = a->file, a->file = NULL;
    if (!a->file == !a->scene)
        return cli_usage(USAGE, a->file ? "give FILE or --scene, not both" : "no FILE given");
    return -1;
}

/* The scene: the file's, or the default one with FILE as its target; the flags override its
 * task. */
static int load_scene(const args *a, hands_scene *s, hands_error *err)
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
        if (strlen(a->goal) >= sizeof s->task.goal)
            return cli_usage(USAGE, "--goal: the name '%s' is too long", a->goal);
        strcpy(s->task.goal, a->goal);
    }
    if (a->mode != HANDS_GRASP_MODE_AUTO)
        s->task.mode = a->mode;
    if (a->structure != HANDS_STRUCTURE_AUTO)
        s->task.structure = a->structure;
    if (a->pick >= 0)
        s->task.candidate = a->pick;
    return -1;
}

/* ---- output ---- */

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

static void print_json(const hands_classification *cls, const hands_plan_part *parts, int part_count,
                       const hands_plan *p, bool chosen)
{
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
    cli_print_json(o);
}

static void print_text(const char *name, const hands_classification *cls, const hands_plan_part *parts,
                       const hands_plan *p)
{
    printf("%s: %s, %d candidates\n", name, hands_primitive_type_name(cls->primitive.type), p->count);
    printf("  idx  part    family thumb   fingers  palm side             status     rank  cost\n");
    for (int i = 0; i < p->count; i++) {
        const hands_candidate *c = &p->candidates[i];
        const hands_environment *env = &parts[c->part].env;
        printf("  %3d  %-7s %-6s %-7s %-8s (%5.2f %5.2f %5.2f)  ", c->index, parts[c->part].name,
               hands_candidate_family_name(c->family), env->surfaces[c->thumb_surface].name,
               env->surfaces[c->finger_surface].name, c->palm.x, c->palm.y, c->palm.z);
        if (c->status == HANDS_CANDIDATE_FEASIBLE)
            printf("feasible   %4d  %.3f  %s%s\n", c->rank, c->cost, hands_structure_name(c->structure),
                   i == p->chosen ? "  <- chosen" : "");
        else if (c->status == HANDS_CANDIDATE_UNTESTED)
            printf("untested         %.3f\n", c->cost);
        else
            printf("%-10s\n", hands_plan_test_name(c->rejected_by));
    }
    printf("chosen %d (%s): %s grasp, %s, pinch finger %s\n", p->chosen, parts[p->candidates[p->chosen].part].name,
           hands_grasp_mode_name(p->mode), hands_structure_name(p->structure), hands_finger_name(p->pinch_finger));
}

static int run(const args *a, hands_error *err)
{
    static hands_scene s;
    int rc = load_scene(a, &s, err);
    if (rc >= 0)
        return rc;
    const char *name = a->scene ? a->scene : a->file;
    hands_scene_world *w = NULL;
    if (hands_scene_world_create(&s, NULL, &w, err) != HANDS_OK)
        return cli_fail(err);
    hands_classify_options co = hands_classify_options_defaults();
    co.override = w->classify;
    static hands_classification cls;
    static hands_plan_part parts[HANDS_CLASSIFY_MAX_PARTS];
    int part_count = 0;
    hands_arm_ik_workspace *ws = NULL;
    static hands_plan plan;
    hands_status st = hands_classify(w->target, &co, &cls, err);
    if (st == HANDS_OK)
        st = hands_plan_parts_from_classification(&cls, &w->support, w->obstacles, w->obstacle_count, w->shoulder,
                                                  &w->goal, parts, HANDS_CLASSIFY_MAX_PARTS, &part_count, err);
    if (st == HANDS_OK)
        st = hands_arm_ik_workspace_create(&ws, err);
    if (st != HANDS_OK) {
        hands_scene_world_destroy(w);
        return cli_fail(err);
    }
    hands_plan_options po = hands_plan_options_defaults();
    po.reach = hands_arm_fingertip_reach(w->arm);
    po.mode = s.task.mode;
    po.preferred = w->goal.modes[0];
    po.structure = s.task.structure;
    po.pick = s.task.candidate;
    po.evaluate_all = !a->first;
    if (isfinite(a->weight_translation))
        po.weight_translation = a->weight_translation;
    if (isfinite(a->weight_rotation))
        po.weight_rotation = a->weight_rotation;
    po.friction = s.target.friction;
    hands_mass_options mo = hands_mass_options_defaults();
    mo.density = s.target.density, mo.mass = s.target.mass;
    hands_mass_properties mp;
    if (hands_mesh_mass_properties(w->target, &mo, &mp, NULL) == HANDS_OK)
        po.mass = mp.mass;
    hands_plan_input in = {w->hand, w->arm, parts, part_count, &w->support, w->obstacles,
                           w->obstacle_count, w->arm_start.q, NULL, &w->goal};
    st = hands_plan_make(&in, &po, ws, &plan, err);
    if (st == HANDS_OK || st == HANDS_ERR_UNREACHABLE) {
        if (a->json)
            print_json(&cls, parts, part_count, &plan, st == HANDS_OK);
        else if (st == HANDS_OK)
            print_text(name, &cls, parts, &plan);
    }
    int sheet_rc = a->sheet && (st == HANDS_OK || st == HANDS_ERR_UNREACHABLE)
                       ? render_sheet_write(a->sheet, &plan, parts, part_count, w, a->json) : CLI_EXIT_OK;
    hands_arm_ik_workspace_destroy(ws);
    hands_scene_world_destroy(w);
    if (st != HANDS_OK) {
        fprintf(stderr, "hands: %s: %s\n", name, err->message);
        return st == HANDS_ERR_INVALID_ARGUMENT ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
    }
    return sheet_rc;
}

int cli_cmd_plan(int argc, char **argv)
{
    args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    hands_error err;
    hands_error_clear(&err);
    return run(&a, &err);
}
