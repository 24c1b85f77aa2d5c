/* hands plan: the target approach (paper 4.4-4.4.4) for an object on the table: every grasp
 * candidate with the test that rejected it or its cost, the chosen one, its grasp mode, hand
 * structure, pinch finger, preshape and arm. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plan_cli.h"
#include "render_cli.h"

static const char *const NOTES =
    "FILE: a mesh placed on the default scene's table (the default right arm and shoulder).\n"
    "cost = W_t x wrist travel (m) + W_r x wrist rotation (rad).";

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

int cli_cmd_plan(int argc, char **argv)
{
    cli_task t;
    cli_task_defaults(&t);
    bool json = false;
    const char *sheet = NULL;
    cli_group task = cli_task_options(&t), object = cli_object_options(&t.object);
    const cli_option options[] = {
        {.kind = CLI_GROUP, .group = object.options},
        {.kind = CLI_GROUP, .group = task.options},
        CLI_JSON_OPTION(json),
        {"--sheet OUT.png", CLI_STRING, CLI_DEST(sheet), "a contact sheet: every candidate drawn"},
        {NULL}};
    const cli_command cmd = {"plan", "FILE|--scene SCENE", cli_about("plan"), NOTES, options, .words = &t.file,
                             .max_words = 1};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc < 0)
        rc = cli_file_or_scene(&t.file, &t.scene, &cmd);
    if (rc >= 0)
        return rc;
    hands_error err;
    hands_error_clear(&err);
    static cli_planned p;
    rc = cli_plan_make(&t, true, &p, &err);
    if (rc < 0) {
        if (json)
            cli_print_json(cli_plan_json(&p));
        else if (p.status == HANDS_OK)
            print_text(p.name, &p.cls, p.parts, &p.plan);
        rc = sheet ? render_sheet_write(sheet, &p.plan, p.parts, p.part_count, p.world, json) : CLI_EXIT_OK;
        if (p.status != HANDS_OK) {
            fprintf(stderr, "hands: %s: %s\n", p.name, err.message);
            rc = CLI_EXIT_FAIL;
        }
    }
    cli_planned_free(&p);
    return rc;
}
