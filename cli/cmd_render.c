/* hands render: a picture (and on request a PNG sequence or a video) of a .glb file or of a
 * scene, with the requested views side by side. Each output is tried even when another one
 * fails (no ffmpeg still leaves the PNG), and the exit code reports any failure. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan_cli.h"
#include "render_cli.h"

static const char *const NOTES =
    "--scene draws the scene's hand and arm at their start (--at start, the default) or at the\n"
    "planner's chosen preshape (--at preshape; --contacts marks the chosen contacts).";

typedef struct args {
    const char *file, *scene, *output, *frames, *video;
    int at;          /* 0 start, 1 preshape */
    double time;
    int frame;
    hands_render_options o;
    bool json, at_given, no_shadows;
} args;

static int parse_size(const char *v, void *dest, char *why, size_t cap)
{
    hands_render_options *o = dest;
    int w = 0, h = 0;
    char tail = 0;
    if (sscanf(v, "%dx%d%c", &w, &h, &tail) == 2 && w >= 1 && h >= 1 && w <= HANDS_RENDER_MAX_SIZE &&
        h <= HANDS_RENDER_MAX_SIZE)
        return o->width = w, o->height = h, 0;
    snprintf(why, cap, "not WxH with W and H in 1 .. %d", HANDS_RENDER_MAX_SIZE);
    return -1;
}

static int parse_views(const char *v, void *dest, char *why, size_t cap)
{
    hands_render_options *o = dest;
    hands_error err;
    if (hands_render_views_parse(v, o->views, &o->view_count, &err) == HANDS_OK)
        return 0;
    snprintf(why, cap, "%s", err.message);
    return -1;
}

static const char *const at_names[] = {"start", "preshape", NULL};
static const char *const last_names[] = {"last", NULL};
static const int last_values[] = {INT_MAX}; /* --frame last: the clip's last keyframe, once the file is read */

/* ---- the scene of a scene file ---- */

/* One frame: the arm at q, the hand in hs, the palm where the arm puts it. */
static int scene_timeline(const hands_scene_world *w, const double *q, const hands_hand_state *hs,
                          hands_timeline **out)
{
    hands_error err;
    hands_arm_pose pose;
    if (hands_timeline_create(1, 30, out, &err) != HANDS_OK || hands_arm_fk(w->arm, q, &pose, &err) != HANDS_OK)
        return cli_fail(&err);
    hands_timeline_frame *f = &(*out)->frames[0];
    memcpy(f->arm, q, sizeof f->arm);
    f->hand = *hs;
    f->palm = pose.palm;
    f->object = hands_transform_identity(); /* the world's target mesh is placed already */
    return 0;
}

/* The render scene of one frame of the world w (contacts: the chosen candidate's, or none). */
static int world_scene(const hands_scene_world *w, const double *q, const hands_hand_state *hs,
                       const hands_candidate *chosen, hands_render_scene **out)
{
    hands_timeline *t = NULL;
    int rc = scene_timeline(w, q, hs, &t);
    hands_error err;
    if (rc == 0) {
        hands_export_input in = {t, w->hand, w->arm, w->target, &w->support};
        if (hands_render_scene_from_export(&in, out, &err) != HANDS_OK)
            rc = cli_fail(&err);
    }
    if (rc == 0 && chosen) {
        hands_vec3 pts[2] = {chosen->thumb_point, chosen->finger_point};
        hands_render_scene_set_contacts(*out, pts, 2, NULL);
    }
    hands_timeline_destroy(t);
    return rc;
}

/* --at preshape: planned as `hands plan` plans (every candidate tested). */
static int preshape_scene(const args *a, hands_render_scene **out)
{
    cli_task t;
    cli_task_defaults(&t);
    t.scene = a->scene;
    static cli_planned p;
    hands_error err;
    hands_error_clear(&err);
    int rc = cli_plan_make(&t, true, &p, &err);
    if (rc < 0 && p.status != HANDS_OK) {
        fprintf(stderr, "hands: %s: no feasible grasp to show (--at preshape): %s\n", a->scene, err.message);
        rc = CLI_EXIT_FAIL;
    }
    if (rc < 0)
        rc = world_scene(p.world, p.plan.arm, &p.plan.preshape, &p.plan.candidates[p.plan.chosen], out);
    cli_planned_free(&p);
    return rc;
}

static int scene_render_scene(const args *a, hands_render_scene **out)
{
    if (a->at == 1)
        return preshape_scene(a, out);
    hands_scene_world *w = NULL;
    int rc = render_world_load(a->scene, &w);
    if (rc == 0)
        rc = world_scene(w, w->arm_start.q, &w->hand_start, NULL, out);
    hands_scene_world_destroy(w);
    return rc;
}

/* ---- outputs ---- */

static int write_png(hands_renderer *r, const hands_render_scene *s, const args *a, double t)
{
    hands_error err;
    unsigned char *rgb = malloc(3 * (size_t)a->o.width * (size_t)a->o.height);
    hands_status st = rgb ? hands_render_image(r, s, &a->o, t, rgb, &err) : HANDS_ERR_NO_MEMORY;
    if (st == HANDS_OK)
        st = hands_png_write(a->output, rgb, a->o.width, a->o.height, &err);
    free(rgb);
    if (st == HANDS_ERR_NO_MEMORY && !rgb)
        snprintf(err.message, sizeof err.message, "no memory for a %d x %d picture", a->o.width, a->o.height);
    if (st != HANDS_OK)
        fprintf(stderr, "hands: %s not written: %s\n", a->output, err.message);
    return st == HANDS_OK ? 0 : CLI_EXIT_FAIL;
}

static int write_motion(hands_renderer *r, const hands_render_scene *s, const args *a, int video, int *written)
{
    hands_error err;
    hands_status st = video ? hands_render_video(r, s, &a->o, a->video, written, &err)
                            : hands_render_png_sequence(r, s, &a->o, a->frames, written, &err);
    if (st != HANDS_OK)
        fprintf(stderr, "hands: %s not written: %s\n", video ? a->video : a->frames, err.message);
    return st == HANDS_OK ? 0 : CLI_EXIT_FAIL;
}

static void report(const args *a, const hands_renderer *r, const hands_render_scene *s, double t, int ok_png,
                   int frames, int ok_frames, int videos, int ok_video)
{
    const char *name = hands_renderer_name(r);
    if (a->json) {
        cJSON *o = cJSON_CreateObject(), *v = cJSON_CreateArray();
        for (int i = 0; i < a->o.view_count; i++)
            cJSON_AddItemToArray(v, cJSON_CreateString(hands_render_view_name(a->o.views[i])));
        cJSON_AddItemToObject(o, "views", v);
        cJSON_AddNumberToObject(o, "width", a->o.width);
        cJSON_AddNumberToObject(o, "height", a->o.height);
        cJSON_AddNumberToObject(o, "time", t);
        cJSON_AddNumberToObject(o, "keyframes", hands_render_scene_frame_count(s));
        cJSON_AddStringToObject(o, "renderer", name);
        if (a->output)
            cJSON_AddItemToObject(o, "png", ok_png ? cJSON_CreateString(a->output) : cJSON_CreateNull());
        if (a->frames)
            cJSON_AddNumberToObject(o, "frames_written", ok_frames ? frames : 0);
        if (a->video)
            cJSON_AddItemToObject(o, "video", ok_video ? cJSON_CreateString(a->video) : cJSON_CreateNull());
        if (a->video)
            cJSON_AddNumberToObject(o, "video_frames", ok_video ? videos : 0);
        cli_print_json(o);
        return;
    }
    if (a->output && ok_png)
        printf("wrote %s: %d x %d, %d view%s at %.3f s (%s)\n", a->output, a->o.width, a->o.height, a->o.view_count,
               a->o.view_count > 1 ? "s" : "", t, name);
    if (a->frames && ok_frames)
        printf("wrote %d frames to %s\n", frames, a->frames);
    if (a->video && ok_video)
        printf("wrote %s: %d frames\n", a->video, videos);
}

static int run(const args *a, const cli_command *cmd)
{
    hands_render_scene *s = NULL;
    hands_error err;
    int rc = a->scene ? scene_render_scene(a, &s)
                      : hands_render_scene_load(a->file, &s, &err) == HANDS_OK ? 0 : cli_fail(&err);
    if (rc)
        return rc;
    int last = hands_render_scene_frame_count(s) - 1, frame = a->frame == INT_MAX ? last : a->frame;
    if (frame > last) {
        rc = cli_usage(cmd, "--frame %d: the file has %d keyframes", a->frame, hands_render_scene_frame_count(s));
        hands_render_scene_destroy(s);
        return rc;
    }
    double t = frame >= 0 ? hands_render_scene_frame_time(s, frame) : a->time >= 0 ? a->time : 0;
    if (a->o.contacts && a->file) /* glTF has no place for them: say so rather than draw none silently */
        fprintf(stderr, "hands: --contacts: %s carries no contact points (pictures made from a timeline,"
                        " as hands grasp makes them, have them)\n", a->file);
    hands_renderer *r = NULL;
    if (hands_renderer_create(&r, &err) != HANDS_OK) {
        fprintf(stderr, "hands: no pictures: %s\n", err.message);
        hands_render_scene_destroy(s);
        return CLI_EXIT_FAIL;
    }
    int png = a->output ? write_png(r, s, a, t) : 0, frames = 0, videos = 0;
    int fr = a->frames ? write_motion(r, s, a, 0, &frames) : 0;
    int vi = a->video ? write_motion(r, s, a, 1, &videos) : 0;
    report(a, r, s, t, png == 0, frames, fr == 0, videos, vi == 0);
    hands_renderer_destroy(r);
    hands_render_scene_destroy(s);
    return png ? png : fr ? fr : vi;
}

/* Parses, checks, and runs with the table still there for run's usage errors. */
int cli_cmd_render(int argc, char **argv)
{
    args a;
    memset(&a, 0, sizeof a);
    a.o = hands_render_options_defaults();
    a.o.view_count = 3;
    a.o.views[0] = HANDS_VIEW_FRONT, a.o.views[1] = HANDS_VIEW_SIDE, a.o.views[2] = HANDS_VIEW_PERSP;
    a.o.width = 1536, a.o.height = 640;
    a.frame = -1;
    a.time = -1;
    bool frame_given = false, time_given = false;
    const cli_option options[] = {
        {"--output OUT.png", CLI_STRING, CLI_DEST(a.output), "the picture", .alias = "-o"},
        {"--scene SCENE", CLI_STRING, CLI_DEST(a.scene), "a scene file instead of FILE.glb"},
        {"--time T", CLI_DOUBLE, CLI_DEST(a.time), "the time (s; default 0)", CLI_AT_LEAST(0), .seen = &time_given},
        {"--frame N|last", CLI_INT, CLI_DEST(a.frame), "a keyframe of the clip instead of --time", CLI_AT_LEAST(0),
         .names = last_names, .values = last_values, .seen = &frame_given},
        {"--views LIST", CLI_CALL, CLI_DEST(a.o),
         "front, side, top, persp, comma-separated, side by side (default front,side,persp)", .parse = parse_views},
        {"--size WxH", CLI_CALL, CLI_DEST(a.o), "the whole picture (px; default 1536x640)", .parse = parse_size},
        {"--contacts", CLI_FLAG, CLI_DEST(a.o.contacts), "mark the contact points"},
        {"--at", CLI_ENUM, CLI_DEST(a.at), "with --scene: the hand at its start or at the planned preshape",
         .names = at_names, .seen = &a.at_given},
        {"--frames DIR", CLI_STRING, CLI_DEST(a.frames), "every keyframe as DIR/frame-00000.png ..."},
        {"--video OUT.mp4", CLI_STRING, CLI_DEST(a.video), "the clip as MP4, through ffmpeg"},
        {"--samples N", CLI_INT, CLI_DEST(a.o.samples), "anti-aliasing samples (0: none)", CLI_AT_LEAST(0)},
        {"--no-shadows", CLI_FLAG, CLI_DEST(a.no_shadows), "no soft shadow"},
        CLI_JSON_OPTION(a.json),
        {NULL}};
    const cli_command cmd = {"render", "FILE.glb|--scene SCENE", cli_about("render"), NOTES, options,
                             .words = &a.file, .max_words = 1};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    a.o.shadows = a.o.shadows && !a.no_shadows;
    if (!a.file == !a.scene)
        return cli_usage(&cmd, a.file ? "give FILE.glb or --scene, not both" : "no FILE.glb or --scene given");
    if (!a.output && !a.frames && !a.video)
        return cli_usage(&cmd, "nothing to write: give -o OUT.png, --frames DIR or --video OUT.mp4");
    if (frame_given && time_given)
        return cli_usage(&cmd, "give --time or --frame, not both");
    if (a.at_given && !a.scene)
        return cli_usage(&cmd, "--at needs --scene");
    return run(&a, &cmd);
}
