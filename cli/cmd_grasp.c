/* hands grasp: the main job. Plan the grasp of an object (hands plan), move the arm and hand to
 * it with the preshape, close on the real mesh, hold (and lift), and write the motion as glTF,
 * BVH and a JSON report. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hands/export.h"
#include "hands/motion.h"
#include "hands/render.h"
#include "grasp_run.h"

static const char *const NOTES =
    "Plans the grasp (hands plan), then approaches, preshapes, closes on the real mesh and holds.\n"
    "Progress goes to stderr; --quiet silences it.";

typedef struct args {
    cli_task task;
    const char *glb, *bvh, *json, *png, *video, *frames;
    double place[3];
    hands_motion_options motion;
    int attempts;
    bool quiet, validate, attempts_given;
} args;

static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    cli_task_defaults(&a->task);
    a->task.webxr = 1; /* the hand the glTF's skin is: the contacts it shows are the closing's */
    a->motion = hands_motion_options_defaults();
    a->attempts = CLI_GRASP_ATTEMPTS;
    cli_group task = cli_task_options(&a->task), object = cli_object_options(&a->task.object);
    const cli_option options[] = {
        {"--output OUT.glb", CLI_STRING, CLI_DEST(a->glb), "the motion as glTF 2.0", .alias = "-o"},
        {"--bvh OUT.bvh", CLI_STRING, CLI_DEST(a->bvh), "the skeleton's motion as BVH"},
        {"--json REPORT.json", CLI_STRING, CLI_DEST(a->json), "the report"},
        {.kind = CLI_GROUP, .group = object.options},
        {.kind = CLI_GROUP, .group = task.options},
        {"--fps N", CLI_DOUBLE, CLI_DEST(a->motion.fps), "frames per second (default 30)", .min = 1, .max = 240},
        {"--duration S", CLI_DOUBLE, CLI_DEST(a->motion.duration), "the transport time (default: from the distance)",
         CLI_AT_LEAST(0)},
        {"--lift H", CLI_DOUBLE, CLI_DEST(a->motion.lift), "raise the object H metres after the hold", CLI_AT_LEAST(0)},
        {"--place X Y Z", CLI_DOUBLES, CLI_DEST(a->place), "then carry its centre there (m)", .seen = &a->motion.place},
        {"--png OUT.png", CLI_STRING, CLI_DEST(a->png), "the final grasp from three views"},
        {"--video OUT.mp4", CLI_STRING, CLI_DEST(a->video), "the motion as MP4 (ffmpeg)"},
        {"--frames DIR", CLI_STRING, CLI_DEST(a->frames), "a PNG per frame"},
        {"--validate", CLI_FLAG, CLI_DEST(a->validate),
         "the MuJoCo hold test and the Ferrari-Canny Q1 into the report"},
        {"--attempts N", CLI_INT, CLI_DEST(a->attempts),
         "with --validate: grasps made and tested until one holds (default 8; 1: the chosen one only)", .min = 1,
         .max = CLI_GRASP_MAX_ATTEMPTS, .seen = &a->attempts_given},
        {"--quiet", CLI_FLAG, CLI_DEST(a->quiet), "no progress on stderr"},
        {NULL}};
    const cli_command cmd = {"grasp", "FILE|--scene SCENE", cli_about("grasp"), NOTES, options,
                             .words = &a->task.file, .max_words = 1};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    a->motion.place_at = (hands_vec3){a->place[0], a->place[1], a->place[2]};
    if (a->attempts_given && !a->validate)
        return cli_usage(&cmd, "--attempts tests the grasps: it needs --validate");
    return cli_file_or_scene(&a->task.file, &a->task.scene, &cmd);
}

/* The command's progress line, unless --quiet. */
static void progress(const args *a, const char *what, double ms)
{
    cli_progress(a->quiet ? NULL : "hands grasp", what, ms);
}

/* ---- the report ---- */

static cJSON *json_frames(const hands_timeline *t, int what)
{
    cJSON *arr = cJSON_CreateArray();
    for (int i = 0; i < t->frame_count; i++) {
        const hands_timeline_frame *f = &t->frames[i];
        if (what == 0)
            cJSON_AddItemToArray(arr, cli_json_doubles(f->arm, HANDS_ARM_JOINTS));
        else if (what == 1)
            cJSON_AddItemToArray(arr, cli_json_doubles(f->hand.q, HANDS_HAND_DOF));
        else if (what == 2)
            cJSON_AddItemToArray(arr, cli_json_pose(f->palm));
        else if (what == 3)
            cJSON_AddItemToArray(arr, cJSON_CreateNumber(f->aperture));
        else
            cJSON_AddItemToArray(arr, cli_json_pose(f->object));
    }
    return arr;
}

static cJSON *json_contacts(const hands_timeline *t)
{
    cJSON *arr = cJSON_CreateArray();
    for (int i = 0; i < t->contact_count; i++) {
        const hands_timeline_contact *c = &t->contacts[i];
        cJSON *o = cJSON_CreateObject();
        if (c->digit < 0)
            cJSON_AddStringToObject(o, "digit", "palm");
        else
            cJSON_AddStringToObject(o, "digit", hands_finger_name((hands_finger)c->digit));
        cJSON_AddNumberToObject(o, "link", c->link);
        cJSON_AddItemToObject(o, "point", cli_json_vec3(c->point));
        cJSON_AddItemToObject(o, "normal", cli_json_vec3(c->normal));
        cJSON_AddNumberToObject(o, "depth", c->depth);
        cJSON_AddItemToArray(arr, o);
    }
    return arr;
}

static cJSON *json_report(const cli_planned *p, const hands_timeline *t, const hands_motion_report *r,
                          const double *ms, int phases)
{
    static const char *const phase_names[] = {"plan", "approach", "close", "lift", "timeline", "export"};
    cJSON *o = cJSON_CreateObject(), *ph = cJSON_CreateArray(), *tracks = cJSON_CreateObject(), *tm = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "plan", cli_plan_json(p));
    cJSON_AddNumberToObject(o, "fps", t->fps);
    cJSON_AddNumberToObject(o, "duration", hands_timeline_duration(t));
    for (int i = 0; i < t->phase_count; i++) {
        cJSON *q = cJSON_CreateObject();
        cJSON_AddStringToObject(q, "name", t->phases[i].name);
        cJSON_AddNumberToObject(q, "start", t->phases[i].start);
        cJSON_AddNumberToObject(q, "end", t->phases[i].end);
        cJSON_AddItemToArray(ph, q);
    }
    cJSON_AddItemToObject(o, "phases", ph);
    cJSON *names = cJSON_CreateArray();
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        for (int k = 0; k < hands_finger_dof((hands_finger)f); k++) { /* "thumb.q1" .. "little.q4" */
            char name[32];
            snprintf(name, sizeof name, "%s.q%d", hands_finger_name((hands_finger)f), k + 1);
            cJSON_AddItemToArray(names, cJSON_CreateString(name));
        }
    cJSON_AddItemToObject(tracks, "hand_joints", names);
    cJSON_AddItemToObject(tracks, "arm", json_frames(t, 0));
    cJSON_AddItemToObject(tracks, "hand", json_frames(t, 1));
    cJSON_AddItemToObject(o, "tracks", tracks);
    cJSON_AddItemToObject(o, "wrist", json_frames(t, 2));
    cJSON_AddItemToObject(o, "object", json_frames(t, 4));
    cJSON_AddItemToObject(o, "aperture", json_frames(t, 3));
    cJSON_AddItemToObject(o, "contacts", json_contacts(t));
    cJSON_AddNumberToObject(o, "max_penetration", r->max_penetration);
    cJSON_AddNumberToObject(o, "transport", r->transport);
    cJSON_AddNumberToObject(o, "aperture_peak", r->aperture_peak);
    cJSON_AddNumberToObject(o, "aperture_peak_time", r->aperture_peak_time);
    cJSON_AddNumberToObject(o, "contact_distance", r->contact_distance);
    cJSON_AddNumberToObject(o, "max_joint_step", r->max_joint_step);
    for (int i = 0; i < phases; i++)
        cJSON_AddNumberToObject(tm, phase_names[i], ms[i]);
    cJSON_AddItemToObject(o, "timings_ms", tm);
    return o;
}

/* ---- the job ---- */

typedef struct job {
    const args *a;
    cli_grasp g;
} job;

static int fail(const job *j, const hands_error *err)
{
    fprintf(stderr, "hands: %s: %s\n", j->g.p.name, err->message);
    return CLI_EXIT_FAIL;
}

static int write_outputs(job *j, hands_error *err)
{
    const args *a = j->a;
    hands_scene_world *w = j->g.p.world;
    hands_export_input ex = {j->g.t, w->hand, w->arm, w->target, &w->support};
    double t0 = cli_now_ms();
    if (a->glb && hands_gltf_write(&ex, a->glb, NULL, err) != HANDS_OK)
        return fail(j, err);
    if (a->bvh && hands_bvh_write(&ex, a->bvh, err) != HANDS_OK)
        return fail(j, err);
    j->g.ms[5] = cli_now_ms() - t0;
    if (a->json) {
        cJSON *o = json_report(&j->g.p, j->g.t, &j->g.rep, j->g.ms, 6);
        cJSON_AddItemToObject(o, "source", cli_grasp_source_json(&j->g));
        cJSON_AddItemToObject(o, "final", cli_grasp_final_json(&j->g));
        if (j->g.validated) {
            cJSON_AddItemToObject(o, "validation", cli_validation_json(&j->g.v));
            cJSON_AddItemToObject(o, "attempts", cli_attempts_json(&j->g));
        }
        char *text = cJSON_PrintUnformatted(o);
        cJSON_Delete(o);
        hands_status st = text ? hands_file_write_atomic(a->json, text, strlen(text), err) : HANDS_ERR_NO_MEMORY;
        free(text);
        if (st != HANDS_OK)
            return fail(j, err);
    }
    progress(a, "export", j->g.ms[5]);
    return CLI_EXIT_OK;
}

/* The pictures: the final grasp from three views, the video, the frames. A missing display,
 * GL driver or ffmpeg is reported and fails the command, after the other outputs. */
static int pictures(job *j, hands_error *err)
{
    const args *a = j->a;
    if (!a->png && !a->video && !a->frames)
        return CLI_EXIT_OK;
    hands_scene_world *w = j->g.p.world;
    hands_export_input ex = {j->g.t, w->hand, w->arm, w->target, &w->support};
    hands_renderer *r = NULL;
    hands_render_scene *sc = NULL;
    int rc = CLI_EXIT_OK;
    if (hands_renderer_create(&r, err) != HANDS_OK || hands_render_scene_from_export(&ex, &sc, err) != HANDS_OK) {
        fprintf(stderr, "hands: %s: pictures: %s\n", j->g.p.name, err->message);
        hands_renderer_destroy(r);
        return CLI_EXIT_FAIL;
    }
    hands_render_options o = hands_render_options_defaults();
    if (a->png) {
        o.width = 1536, o.height = 512, o.contacts = true;
        int n = 3;
        hands_render_views_parse("front,side,persp", o.views, &n, NULL);
        o.view_count = n;
        static unsigned char rgb[1536 * 512 * 3];
        if (hands_render_frame(r, sc, &o, j->g.t->frame_count - 1, rgb, err) != HANDS_OK ||
            hands_png_write(a->png, rgb, o.width, o.height, err) != HANDS_OK) {
            fprintf(stderr, "hands: %s: --png: %s\n", j->g.p.name, err->message);
            rc = CLI_EXIT_FAIL;
        } else if (!a->quiet) {
            fprintf(stderr, "  wrote %s\n", a->png);
        }
    }
    hands_render_options m = hands_render_options_defaults();
    m.width = 960, m.height = 540;
    if (a->frames && hands_render_png_sequence(r, sc, &m, a->frames, NULL, err) != HANDS_OK) {
        fprintf(stderr, "hands: %s: --frames: %s\n", j->g.p.name, err->message);
        rc = CLI_EXIT_FAIL;
    }
    if (a->video && hands_render_video(r, sc, &m, a->video, NULL, err) != HANDS_OK) {
        fprintf(stderr, "hands: %s: --video: %s\n", j->g.p.name, err->message);
        rc = CLI_EXIT_FAIL;
    }
    hands_render_scene_destroy(sc);
    hands_renderer_destroy(r);
    return rc;
}

static void summary(const job *j)
{
    if (j->a->quiet)
        return;
    const hands_plan *pl = &j->g.p.plan;
    int feasible = 0;
    for (int i = 0; i < pl->count; i++)
        feasible += pl->candidates[i].status == HANDS_CANDIDATE_FEASIBLE;
    const hands_candidate *c = &pl->candidates[pl->chosen];
    fprintf(stderr,
            "hands grasp: %s: %s (%s), %d feasible of %d tested candidates, chose %d (%s %s): %s, %s grasp;\n"
            "  %d contacts, max penetration %.2f mm, transport %.2f s, aperture peak %.1f cm at %.0f%%, %.2f s in all\n",
            j->g.p.name, hands_primitive_type_name(j->g.p.cls.primitive.type), j->g.p.parts[c->part].name, feasible,
            pl->count, pl->chosen, j->g.p.parts[c->part].name, hands_candidate_family_name(c->family),
            hands_structure_name(pl->structure), hands_grasp_mode_name(pl->mode), j->g.rep.contact_count,
            1e3 * j->g.rep.max_penetration, j->g.rep.transport, 1e2 * j->g.rep.aperture_peak,
            1e2 * j->g.rep.aperture_peak_time / j->g.rep.transport, hands_timeline_duration(j->g.t));
    if (j->a->glb)
        fprintf(stderr, "  wrote %s (open in Blender: File > Import > glTF 2.0)\n", j->a->glb);
    if (j->a->bvh)
        fprintf(stderr, "  wrote %s\n", j->a->bvh);
    if (j->a->json)
        fprintf(stderr, "  wrote %s\n", j->a->json);
}

static int run(job *j, hands_error *err)
{
    const args *a = j->a;
    int rc = cli_grasp_make(&a->task, &a->motion, a->quiet ? NULL : "hands grasp", a->validate ? a->attempts : 0,
                            &j->g, err);
    if (rc >= 0)
        return rc;
    if (a->validate) {
        progress(a, "validate", j->g.validate_ms);
        if (!a->quiet)
            fprintf(stderr, "hands grasp: %s in all six directions (%d of 6), Q1 %.3f, %s%s\n",
                    j->g.v.sim.stable ? "stable" : "not stable", j->g.v.sim.directions_ok, j->g.v.quality.q1,
                    j->g.v.quality.force_closure ? "force closure" : "not force closure",
                    j->g.attempts < 2                                ? ""
                    : j->g.attempt[j->g.attempts - 1].ok             ? " (the grasps tested before it were not)"
                                                                     : " (none of those tested is: the best kept)");
    }
    rc = write_outputs(j, err);
    if (rc == CLI_EXIT_OK)
        summary(j);
    int pics = rc == CLI_EXIT_OK ? pictures(j, err) : CLI_EXIT_OK;
    return rc != CLI_EXIT_OK ? rc : pics;
}

int cli_cmd_grasp(int argc, char **argv)
{
    static args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    hands_error err;
    hands_error_clear(&err);
    static job j;
    memset(&j, 0, sizeof j);
    j.a = &a;
    rc = run(&j, &err);
    cli_grasp_free(&j.g);
    return rc;
}
