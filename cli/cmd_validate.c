/* hands validate: does a grasp hold? From a `hands grasp --json` report, the grasp it describes
 * rebuilt (the scene or mesh file its "source" names, the hand, its "final" grasp frame) and
 * validated (hands_grasp_validate); from a scene or a mesh file, the grasp planned and made
 * first, as hands grasp does. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/json_read.h"
#include "grasp_run.h"

static const char *const NOTES =
    "REPORT.json (hands grasp --json): its grasp rebuilt from the scene or mesh file it names and\n"
    "validated; FILE or --scene: planned and grasped first (as hands grasp), then validated. The\n"
    "MuJoCo six-direction hold test, force closure, Q1, the grasp wrench space's volume, the max\n"
    "penetration and the contacts; --json: them as one JSON object (the report's 'validation').";

typedef struct args {
    cli_task task;
    const char *report;
    cJSON *doc;           /* the report, parsed (NULL: it did not read, `why` says so) */
    char why[512];
    int attempts; /* a scene or mesh file: grasps made and tested until one holds */
    bool json;
} args;

/* The JSON of path into *root; 0, or -1 with the reason in why (empty, unreadable, not JSON:
 * where it stops). */
static int load_json(const char *path, cJSON **root, char *why, size_t cap)
{
    char *text = NULL;
    size_t size = 0;
    hands_error err;
    *root = NULL;
    if (hands_file_read(path, (size_t)1 << 30, &text, &size, &err) != HANDS_OK) {
        snprintf(why, cap, "%s", err.message);
        return -1;
    }
    if (size == 0)
        snprintf(why, cap, "%s: the report is empty", path);
    else if (!(*root = cJSON_ParseWithLength(text, size))) {
        const char *at = cJSON_GetErrorPtr();
        long off = at && at >= text && at <= text + size ? (long)(at - text) : -1;
        int k = snprintf(why, cap, "%s: not valid JSON (truncated or corrupt?)", path);
        if (off >= 0 && k >= 0 && (size_t)k < cap)
            snprintf(why + k, cap - (size_t)k, " at byte %ld of %zu", off, size);
    }
    free(text);
    return *root ? 0 : -1;
}

static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    cli_task_defaults(&a->task);
    a->task.webxr = 1; /* as hands grasp */
    a->attempts = CLI_GRASP_ATTEMPTS;
    cli_group task = cli_task_options(&a->task), object = cli_object_options(&a->task.object);
    bool task_given = false; /* any option of the task's or the object's */
    cli_group_seen(&task, NULL, &task_given);
    cli_group_seen(&object, NULL, &task_given);
    const cli_option options[] = {
        CLI_JSON_OPTION(a->json),
        {"--attempts N", CLI_INT, CLI_DEST(a->attempts),
         "a scene or mesh: grasps made and tested until one holds (default 8; 1: the chosen one only)", .min = 1,
         .max = CLI_GRASP_MAX_ATTEMPTS},
        {.kind = CLI_GROUP, .group = object.options},
        {.kind = CLI_GROUP, .group = task.options},
        {NULL}};
    const cli_command cmd = {"validate", "REPORT.json|FILE|--scene SCENE", cli_about("validate"), NOTES, options,
                             .words = &a->task.file, .max_words = 1};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    cli_task *t = &a->task;
    if (t->file && !t->scene && cli_ends_with(t->file, ".json")) {
        /* a report, unless the file is a scene (read once: a report is kept for validate_report) */
        load_json(t->file, &a->doc, a->why, sizeof a->why);
        const cJSON *s = cJSON_GetObjectItemCaseSensitive(a->doc, "schema");
        bool scene = cJSON_IsString(s) && !strcmp(s->valuestring, "hands.scene");
        if (scene) {
            cJSON_Delete(a->doc);
            a->doc = NULL;
        } else {
            if (task_given)
                return cli_usage(&cmd, "a report (%s) is validated as it was grasped: the task options are for "
                                        "FILE or --scene", t->file);
            a->report = t->file;
            return -1;
        }
    }
    return cli_file_or_scene(&t->file, &t->scene, &cmd);
}

/* ---- reading the report ---- */

/* What the report says the grasp was. */
typedef struct report {
    cli_task task;
    char scene[4096], file[4096], goal[64];
    hands_vec3 lo, hi;
    double mass, density, friction; /* the target's, as the report's source gives them */
    hands_hand_state hand;
    double arm[HANDS_ARM_JOINTS];
    hands_transform palm;
    int contact_count;
    hands_vec3 points[HANDS_TIMELINE_MAX_CONTACTS], normals[HANDS_TIMELINE_MAX_CONTACTS];
    double max_penetration;
} report;

/* The grasp the report (parsed: root) describes into *rp. */
static int read_report(const char *path, const cJSON *root, report *rp)
{
    hands_error err;
    jr_ctx c;
    jr_init(&c, path, &err);
    if (!cJSON_IsObject(root) || !cJSON_GetObjectItemCaseSensitive(root, "plan")) {
        fprintf(stderr, "hands: %s: not a hands grasp report (no 'plan')\n", path);
        return CLI_EXIT_FAIL;
    }
    const cJSON *src = NULL, *fin = NULL, *bounds = NULL, *palm = NULL, *cs = NULL;
    jr_object(&c, root, "", "source", true, &src);
    jr_object(&c, root, "", "final", true, &fin);
    if (!jr_ok(&c)) {
        fprintf(stderr, "hands: %s (a report of an older hands grasp? grasp again with --json)\n", err.message);
        return CLI_EXIT_FAIL;
    }
    /* the source: what to rebuild the world from */
    cli_task *t = &rp->task;
    cli_task_defaults(t);
    static const char *const ups[] = {"z", "y", NULL}, *const sides[] = {"right", "left", NULL},
                             *const hands[] = {"webxr", "default", "model", NULL};
    char units[8] = "";
    int up = 0, side = 0, hand = 0;
    double scale = 0;
    int has_scene = jr_string(&c, src, "source", "scene", false, rp->scene, sizeof rp->scene);
    int has_file = jr_string(&c, src, "source", "file", false, rp->file, sizeof rp->file);
    jr_string(&c, src, "source", "units", true, units, sizeof units);
    jr_enum(&c, src, "source", "up", true, ups, &up);
    jr_enum(&c, src, "source", "side", true, sides, &side);
    jr_enum(&c, src, "source", "hand", true, hands, &hand);
    jr_string(&c, src, "source", "goal", true, rp->goal, sizeof rp->goal);
    jr_number(&c, src, "source", "scale", true, &scale);
    jr_number(&c, src, "source", "mass", true, &rp->mass);
    jr_number(&c, src, "source", "density", true, &rp->density);
    jr_number(&c, src, "source", "friction", true, &rp->friction);
    jr_object(&c, src, "source", "bounds", true, &bounds);
    double lo[3], hi[3];
    jr_numbers(&c, bounds, "source.bounds", "min", true, 3, lo);
    jr_numbers(&c, bounds, "source.bounds", "max", true, 3, hi);
    if (jr_ok(&c) && (has_scene > 0) == (has_file > 0))
        jr_fail(&c, HANDS_ERR_SCHEMA, "source", "scene", "give the scene or the file, one of them");
    if (jr_ok(&c) && hands_length_unit_parse(units, &t->object.units, NULL) != HANDS_OK)
        jr_fail(&c, HANDS_ERR_SCHEMA, "source", "units", "not m, cm, mm or in");
    if (jr_ok(&c) && !(scale > 0))
        jr_fail(&c, HANDS_ERR_SCHEMA, "source", "scale", "not a positive number");
    /* the grasp frame */
    double q[4] = {NAN, NAN, NAN, NAN}, pos[3] = {NAN, NAN, NAN};
    jr_numbers(&c, fin, "final", "hand", true, HANDS_HAND_DOF, rp->hand.q);
    jr_numbers(&c, fin, "final", "arm", true, HANDS_ARM_JOINTS, rp->arm);
    jr_object(&c, fin, "final", "palm", true, &palm);
    jr_numbers(&c, palm, "final.palm", "position", true, 3, pos);
    jr_numbers(&c, palm, "final.palm", "orientation", true, 4, q);
    jr_number(&c, fin, "final", "max_penetration", true, &rp->max_penetration);
    if (jr_ok(&c) && !(rp->max_penetration >= 0))
        jr_fail(&c, HANDS_ERR_SCHEMA, "final", "max_penetration", "not a number >= 0");
    jr_array(&c, fin, "final", "contacts", true, &cs);
    if (jr_ok(&c) && cJSON_GetArraySize(cs) > HANDS_TIMELINE_MAX_CONTACTS)
        jr_fail(&c, HANDS_ERR_SCHEMA, "final", "contacts", "more than %d contacts", HANDS_TIMELINE_MAX_CONTACTS);
    rp->contact_count = 0;
    for (const cJSON *e = jr_ok(&c) ? cs->child : NULL; e; e = e->next, rp->contact_count++) {
        char where[48];
        double pt[3], n[3];
        jr_path_index(where, sizeof where, "final.contacts", rp->contact_count);
        if (!cJSON_IsObject(e))
            jr_fail(&c, HANDS_ERR_SCHEMA, where, NULL, "expected an object");
        jr_numbers(&c, e, where, "point", true, 3, pt);
        jr_numbers(&c, e, where, "normal", true, 3, n);
        if (!jr_ok(&c))
            break;
        rp->points[rp->contact_count] = (hands_vec3){pt[0], pt[1], pt[2]};
        rp->normals[rp->contact_count] = (hands_vec3){n[0], n[1], n[2]};
    }
    if (!jr_ok(&c))
        return cli_fail(&err);
    rp->lo = (hands_vec3){lo[0], lo[1], lo[2]}, rp->hi = (hands_vec3){hi[0], hi[1], hi[2]};
    rp->palm = (hands_transform){{q[0], q[1], q[2], q[3]}, {pos[0], pos[1], pos[2]}};
    if (has_scene > 0)
        t->scene = rp->scene;
    else
        t->file = rp->file;
    t->goal = rp->goal;
    t->object.y_up = up == 1;
    t->object.scale = scale;
    t->side = side == 1 ? HANDS_LEFT : HANDS_RIGHT;
    t->webxr = hand == 0 ? 1 : hand == 1 ? 0 : -1;
    return -1;
}

/* ---- output ---- */

static void print_summary(const char *name, const hands_validation *v, double ms)
{
    printf("hands validate: %s: %s in all six directions (%d of 6), Q1 %.4f, %s\n", name,
           v->sim.stable ? "stable" : "not stable", v->sim.directions_ok, v->quality.q1,
           v->quality.force_closure ? "force closure" : "not force closure");
    for (int i = 0; i < HANDS_SIM_DIRECTIONS; i++) {
        const hands_sim_direction *d = &v->sim.direction[i];
        printf("  %s  moved %6.2f mm  turned %6.2f deg  %s\n", d->axis, 1e3 * d->moved, d->turned * 180 / 3.14159265358979323846,
               d->ok ? "ok" : "FAILED");
    }
    printf("  grasp wrench space volume %.4g, %d contacts, max penetration %.2f mm; validated in %.0f ms\n",
           v->quality.gws_volume, v->contacts, 1e3 * v->max_penetration, ms);
}

static int output(const args *a, const char *name, const hands_validation *v, double ms)
{
    if (a->json)
        cli_print_json(cli_validation_json(v));
    else
        print_summary(name, v, ms);
    return CLI_EXIT_OK;
}

/* The report's grasp in the world rebuilt from its source. */
static int validate_report(const args *a)
{
    static report rp;
    memset(&rp, 0, sizeof rp);
    if (!a->doc) {
        fprintf(stderr, "hands: %s\n", a->why);
        return CLI_EXIT_FAIL;
    }
    int rc = read_report(a->report, a->doc, &rp);
    if (rc >= 0)
        return rc;
    hands_error err;
    hands_error_clear(&err);
    hands_scene scene;
    if ((rc = cli_task_scene(&rp.task, &scene, &err)) >= 0) {
        fprintf(stderr, "hands: %s: cannot rebuild its grasp (source.%s)\n", a->report, rp.task.scene ? "scene" : "file");
        return rc;
    }
    hands_scene_world *w = NULL;
    if (hands_scene_world_create(&scene, NULL, &w, &err) != HANDS_OK) {
        fprintf(stderr, "hands: %s: cannot rebuild its grasp: %s\n", a->report, err.message);
        return CLI_EXIT_FAIL;
    }
    hands_vec3 lo, hi;
    hands_mesh_bounds(w->target, &lo, &hi);
    double d = fmax(fmax(fmax(fabs(lo.x - rp.lo.x), fabs(lo.y - rp.lo.y)), fmax(fabs(lo.z - rp.lo.z), fabs(hi.x - rp.hi.x))),
                    fmax(fabs(hi.y - rp.hi.y), fabs(hi.z - rp.hi.z)));
    if (!(d <= 1e-9)) {
        fprintf(stderr,
                "hands: %s: the object rebuilt from %s is not the one grasped: its bounds differ by %.3g m from "
                "source.bounds (was the file changed?)\n",
                a->report, rp.task.scene ? rp.task.scene : rp.task.file, d);
        hands_scene_world_destroy(w);
        return CLI_EXIT_FAIL;
    }
    const hands_scene_object *o = &scene.target;
    /* the density counts only when the mass is not given */
    if (o->mass != rp.mass || (o->mass == 0 && o->density != rp.density) || o->friction != rp.friction) {
        fprintf(stderr,
                "hands: %s: the object rebuilt from %s is not the one grasped: its mass %.17g kg, density %.17g kg/m^3 "
                "and friction %.17g differ from source.mass %.17g, source.density %.17g and source.friction %.17g (was "
                "the scene changed?)\n",
                a->report, rp.task.scene ? rp.task.scene : rp.task.file, o->mass, o->density, o->friction, rp.mass,
                rp.density, rp.friction);
        hands_scene_world_destroy(w);
        return CLI_EXIT_FAIL;
    }
    hands_validation v;
    double t0 = cli_now_ms();
    hands_status st = cli_validate_state(w, &scene.target, NULL, &rp.hand, rp.palm, rp.arm, rp.contact_count, rp.points,
                                         rp.normals, rp.max_penetration, &v, &err);
    double ms = cli_now_ms() - t0;
    hands_scene_world_destroy(w);
    if (st != HANDS_OK) {
        fprintf(stderr, "hands: %s: %s\n", a->report, err.message);
        return CLI_EXIT_FAIL;
    }
    return output(a, a->report, &v, ms);
}

/* A scene or a mesh file: planned and grasped first. */
static int validate_task(const args *a)
{
    static cli_grasp g;
    hands_error err;
    hands_error_clear(&err);
    hands_motion_options mo = hands_motion_options_defaults();
    int rc = cli_grasp_make(&a->task, &mo, NULL, a->attempts, &g, &err);
    if (rc < 0)
        rc = output(a, g.p.name, &g.v, g.validate_ms);
    cli_grasp_free(&g);
    return rc;
}

int cli_cmd_validate(int argc, char **argv)
{
    static args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    rc = a.report ? validate_report(&a) : validate_task(&a);
    cJSON_Delete(a.doc);
    return rc;
}
