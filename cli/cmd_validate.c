/* hands validate: does a grasp hold? From a `hands grasp --json` report, the grasp it describes
 * rebuilt (the scene or mesh file its "source" names, the hand, its "final" grasp frame) and
 * validated (hands_grasp_validate); from a scene or a mesh file, the grasp planned and made
 * first, as hands grasp does. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "grasp_run.h"

static const char *const NOTES =
    "REPORT.json (hands grasp --json): its grasp rebuilt from the scene or mesh file it names and\n"
    "validated; FILE or --scene: planned and grasped first (as hands grasp), then validated. The\n"
    "MuJoCo six-direction hold test, force closure, Q1, the grasp wrench space's volume, the max\n"
    "penetration and the contacts; --json: them as one JSON object (the report's 'validation').";

typedef struct args {
    cli_task task;
    const char *report;
    bool json;
} args;

static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    cli_task_defaults(&a->task);
    a->task.webxr = 1; /* as hands grasp */
    cli_group task = cli_task_options(&a->task), object = cli_object_options(&a->task.object);
    bool task_given = false; /* any option of the task's or the object's */
    cli_group_seen(&task, NULL, &task_given);
    cli_group_seen(&object, NULL, &task_given);
    const cli_option options[] = {
        CLI_JSON_OPTION(a->json),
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
        /* a report, unless the file is a scene */
        char *text = NULL;
        size_t size = 0;
        bool scene = false;
        if (hands_file_read(t->file, (size_t)1 << 20, &text, &size, NULL) == HANDS_OK) {
            cJSON *j = cJSON_ParseWithLength(text, size);
            const cJSON *s = cJSON_GetObjectItemCaseSensitive(j, "schema");
            scene = cJSON_IsString(s) && !strcmp(s->valuestring, "hands.scene");
            cJSON_Delete(j);
        }
        free(text);
        if (!scene) {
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

typedef struct reader {
    const char *path;
    char field[96]; /* the first field at fault */
    char what[160];
} reader;

static const cJSON *need(reader *r, const cJSON *o, const char *parent, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!v && !r->field[0]) {
        snprintf(r->field, sizeof r->field, "%s%s%s", parent, parent[0] ? "." : "", key);
        snprintf(r->what, sizeof r->what, "missing");
    }
    return v;
}

static void wrong(reader *r, const char *parent, const char *key, const char *what)
{
    if (r->field[0])
        return;
    snprintf(r->field, sizeof r->field, "%s%s%s", parent, parent[0] ? "." : "", key);
    snprintf(r->what, sizeof r->what, "%s", what);
}

static double number(reader *r, const cJSON *o, const char *parent, const char *key)
{
    const cJSON *v = need(r, o, parent, key);
    if (v && !cJSON_IsNumber(v)) {
        wrong(r, parent, key, "not a number");
        return NAN;
    }
    return v ? v->valuedouble : NAN;
}

/* A string, or NULL for null (allowed when nullable). */
static const char *string(reader *r, const cJSON *o, const char *parent, const char *key, bool nullable)
{
    const cJSON *v = need(r, o, parent, key);
    if (!v)
        return NULL;
    if (cJSON_IsNull(v) && nullable)
        return NULL;
    if (!cJSON_IsString(v)) {
        wrong(r, parent, key, nullable ? "not a string or null" : "not a string");
        return NULL;
    }
    return v->valuestring;
}

static void numbers(reader *r, const cJSON *o, const char *parent, const char *key, int n, double *out)
{
    const cJSON *v = need(r, o, parent, key);
    for (int i = 0; i < n; i++)
        out[i] = NAN;
    if (!v)
        return;
    char what[64];
    snprintf(what, sizeof what, "not an array of %d numbers", n);
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != n) {
        wrong(r, parent, key, what);
        return;
    }
    for (int i = 0; i < n; i++) {
        const cJSON *x = cJSON_GetArrayItem(v, i);
        if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble)) {
            wrong(r, parent, key, what);
            return;
        }
        out[i] = x->valuedouble;
    }
}

static hands_vec3 vec3(reader *r, const cJSON *o, const char *parent, const char *key)
{
    double a[3];
    numbers(r, o, parent, key, 3, a);
    return (hands_vec3){a[0], a[1], a[2]};
}

static const cJSON *object(reader *r, const cJSON *o, const char *parent, const char *key)
{
    const cJSON *v = need(r, o, parent, key);
    if (v && !cJSON_IsObject(v)) {
        wrong(r, parent, key, "not an object");
        return NULL;
    }
    return v;
}

/* What the report says the grasp was. */
typedef struct report {
    cli_task task;
    char scene[4096], file[4096], goal[64];
    hands_vec3 lo, hi;
    hands_hand_state hand;
    double arm[HANDS_ARM_JOINTS];
    hands_transform palm;
    int contact_count;
    hands_vec3 points[HANDS_TIMELINE_MAX_CONTACTS], normals[HANDS_TIMELINE_MAX_CONTACTS];
    double max_penetration;
} report;

static int bad(const reader *r, const char *hint)
{
    fprintf(stderr, "hands: %s: %s: %s%s\n", r->path, r->field, r->what, hint ? hint : "");
    return CLI_EXIT_FAIL;
}

static int read_report(const char *path, report *rp)
{
    char *text = NULL;
    size_t size = 0;
    hands_error err;
    if (hands_file_read(path, (size_t)1 << 30, &text, &size, &err) != HANDS_OK)
        return cli_fail(&err);
    if (size == 0) {
        free(text);
        fprintf(stderr, "hands: %s: the report is empty\n", path);
        return CLI_EXIT_FAIL;
    }
    cJSON *root = cJSON_ParseWithLength(text, size);
    if (!root) {
        const char *at = cJSON_GetErrorPtr();
        long off = at && at >= text && at <= text + size ? (long)(at - text) : -1;
        fprintf(stderr, "hands: %s: not valid JSON (truncated or corrupt?)", path);
        if (off >= 0)
            fprintf(stderr, " at byte %ld of %zu", off, size);
        fputc('\n', stderr);
        free(text);
        return CLI_EXIT_FAIL;
    }
    free(text);
    reader r = {path, "", ""};
    int rc = -1;
    if (!cJSON_IsObject(root) || !cJSON_GetObjectItemCaseSensitive(root, "plan")) {
        fprintf(stderr, "hands: %s: not a hands grasp report (no 'plan')\n", path);
        rc = CLI_EXIT_FAIL;
        goto done;
    }
    const cJSON *src = object(&r, root, "", "source"), *fin = object(&r, root, "", "final");
    if (r.field[0]) {
        rc = bad(&r, " (a report of an older hands grasp? grasp again with --json)");
        goto done;
    }
    /* the source: what to rebuild the world from */
    cli_task *t = &rp->task;
    cli_task_defaults(t);
    const char *scene = string(&r, src, "source", "scene", true), *file = string(&r, src, "source", "file", true);
    const char *units = string(&r, src, "source", "units", false), *up = string(&r, src, "source", "up", false);
    const char *side = string(&r, src, "source", "side", false), *hand = string(&r, src, "source", "hand", false);
    const char *goal = string(&r, src, "source", "goal", false);
    double scale = number(&r, src, "source", "scale");
    const cJSON *bounds = object(&r, src, "source", "bounds");
    if (bounds)
        rp->lo = vec3(&r, bounds, "source.bounds", "min"), rp->hi = vec3(&r, bounds, "source.bounds", "max");
    if (!r.field[0] && !scene == !file)
        wrong(&r, "source", "scene", "give the scene or the file, one of them");
    if (!r.field[0] && hands_length_unit_parse(units, &t->object.units, NULL) != HANDS_OK)
        wrong(&r, "source", "units", "not m, cm, mm or in");
    if (!r.field[0] && strcmp(up, "y") && strcmp(up, "z"))
        wrong(&r, "source", "up", "not y or z");
    if (!r.field[0] && !(scale > 0 && isfinite(scale)))
        wrong(&r, "source", "scale", "not a positive number");
    if (!r.field[0] && strcmp(side, "left") && strcmp(side, "right"))
        wrong(&r, "source", "side", "not left or right");
    if (!r.field[0] && strcmp(hand, "webxr") && strcmp(hand, "default") && strcmp(hand, "model"))
        wrong(&r, "source", "hand", "not webxr, default or model");
    if (!r.field[0] && (strlen(scene ? scene : file) >= sizeof rp->scene || strlen(goal) >= sizeof rp->goal))
        wrong(&r, "source", scene ? "scene" : "file", "too long");
    /* the grasp frame */
    numbers(&r, fin, "final", "hand", HANDS_HAND_DOF, rp->hand.q);
    numbers(&r, fin, "final", "arm", HANDS_ARM_JOINTS, rp->arm);
    const cJSON *palm = object(&r, fin, "final", "palm");
    double q[4] = {NAN, NAN, NAN, NAN};
    if (palm) {
        rp->palm.pos = vec3(&r, palm, "final.palm", "position");
        numbers(&r, palm, "final.palm", "orientation", 4, q);
    }
    rp->palm.rot = (hands_quat){q[0], q[1], q[2], q[3]};
    rp->max_penetration = number(&r, fin, "final", "max_penetration");
    if (!r.field[0] && !(rp->max_penetration >= 0))
        wrong(&r, "final", "max_penetration", "not a number >= 0");
    const cJSON *cs = need(&r, fin, "final", "contacts");
    if (cs && (!cJSON_IsArray(cs) || cJSON_GetArraySize(cs) > HANDS_TIMELINE_MAX_CONTACTS))
        wrong(&r, "final", "contacts", "not an array of contacts");
    rp->contact_count = 0;
    if (!r.field[0]) {
        const cJSON *c;
        cJSON_ArrayForEach(c, cs)
        {
            char where[48];
            snprintf(where, sizeof where, "final.contacts[%d]", rp->contact_count);
            if (!cJSON_IsObject(c)) {
                wrong(&r, "final", "contacts", "not an array of contacts");
                break;
            }
            rp->points[rp->contact_count] = vec3(&r, c, where, "point");
            rp->normals[rp->contact_count] = vec3(&r, c, where, "normal");
            rp->contact_count++;
        }
    }
    if (r.field[0]) {
        rc = bad(&r, NULL);
        goto done;
    }
    if (scene) {
        strcpy(rp->scene, scene);
        t->scene = rp->scene;
    } else {
        strcpy(rp->file, file);
        t->file = rp->file;
    }
    strcpy(rp->goal, goal);
    t->goal = rp->goal;
    t->object.y_up = !strcmp(up, "y");
    t->object.scale = scale;
    t->side = !strcmp(side, "left") ? HANDS_LEFT : HANDS_RIGHT;
    t->webxr = !strcmp(hand, "webxr") ? 1 : !strcmp(hand, "default") ? 0 : -1;
done:
    cJSON_Delete(root);
    return rc;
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
    int rc = read_report(a->report, &rp);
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
    hands_validation v;
    double t0 = cli_now_ms();
    hands_status st = cli_validate_state(w, &scene.target, &rp.hand, rp.palm, rp.arm, rp.contact_count, rp.points,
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
    int rc = cli_grasp_make(&a->task, &mo, NULL, &g, &err);
    if (rc < 0) {
        double t0 = cli_now_ms();
        if (cli_grasp_validate(&g, &err) != HANDS_OK) {
            fprintf(stderr, "hands: %s: %s\n", g.p.name, err.message);
            rc = CLI_EXIT_FAIL;
        } else {
            rc = output(a, g.p.name, &g.v, cli_now_ms() - t0);
        }
    }
    cli_grasp_free(&g);
    return rc;
}

int cli_cmd_validate(int argc, char **argv)
{
    static args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    return a.report ? validate_report(&a) : validate_task(&a);
}
