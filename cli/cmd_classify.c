/* hands classify: which primitive an object is (type, attributes, pose, every type's IoU, the
 * parts), and with a scene also its surfaces: blocked or free, distance from the shoulder,
 * whether the task's goal lets the hand touch them. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hands/classify.h"
#include "hands/environment.h"

static const char *const NOTES = "--position or --orientation alone forces that half of the pose; the other half is fitted.";

static const char *const primitive_names[] = {"block", "sphere", "cylinder", "cone", "torus", NULL}; /* the enum's order */

typedef struct args {
    const char *file, *scene;
    hands_scene_object object; /* units, scale, up of a plain mesh FILE */
    hands_scene_classify force;
    bool have_position, have_orientation, have_shoulder, json;
    double position[3], orientation[4], shoulder[3];
    hands_classify_options opts;
} args;

/* Returns -1 to go on, otherwise the exit code. */
static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    hands_scene_object_defaults(&a->object);
    a->opts = hands_classify_options_defaults();
    a->force.pose = hands_transform_identity();
    int nattr = 0;
    bool no_parts = false;
    cli_group object = cli_object_options(&a->object);
    const cli_option options[] = {
        {"--scene SCENE", CLI_STRING, CLI_DEST(a->scene), "a scene file: its target, and its surfaces"},
        {.kind = CLI_GROUP, .group = object.options},
        {"--primitive", CLI_ENUM, CLI_DEST(a->force.type), "force the primitive's type", .names = primitive_names,
         .seen = &a->force.force_type},
        {"--attributes A [B [C]]", CLI_SOME_DOUBLES, CLI_DEST(a->force.dims),
         "force its attributes (m; with --primitive)", .counter = &nattr, .seen = &a->force.force_dims},
        {"--position X Y Z", CLI_DOUBLES, CLI_DEST(a->position), "force its position (m)", .seen = &a->have_position},
        {"--orientation W X Y Z", CLI_DOUBLES, CLI_DEST(a->orientation), "force its orientation (quaternion)",
         .seen = &a->have_orientation},
        {"--grid N", CLI_INT, CLI_DEST(a->opts.grid_cells), "voxel cells along the longest side", .min = 8, .max = 512},
        {"--shoulder X Y Z", CLI_DOUBLES, CLI_DEST(a->shoulder), "with --scene: move the scene's shoulder (m)",
         .seen = &a->have_shoulder},
        {"--no-parts", CLI_FLAG, CLI_DEST(no_parts), "one primitive for the whole object, no parts"},
        CLI_JSON_OPTION(a->json),
        {NULL}};
    const cli_command cmd = {"classify", "FILE|--scene SCENE", cli_about("classify"), NOTES, options,
                             .words = &a->file, .max_words = 1};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    a->opts.segment = !no_parts;
    if ((rc = cli_file_or_scene(&a->file, &a->scene, &cmd)) >= 0)
        return rc;
    if (a->force.force_dims && !a->force.force_type)
        return cli_usage(&cmd, "--attributes needs --primitive");
    if (a->force.force_dims && nattr != hands_primitive_attribute_count(a->force.type))
        return cli_usage(&cmd, "a %s takes %d attributes, got %d", hands_primitive_type_name(a->force.type),
                         hands_primitive_attribute_count(a->force.type), nattr);
    if (a->force.force_dims) {
        hands_primitive p = {a->force.type, {a->force.dims[0], a->force.dims[1], a->force.dims[2]}, hands_transform_identity()};
        hands_error err;
        if (hands_primitive_validate(&p, &err) != HANDS_OK)
            return cli_usage(&cmd, "--attributes: %s", err.message);
    }
    if (a->have_orientation) {
        double *q = a->orientation, n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (n < 1e-9)
            return cli_usage(&cmd, "--orientation: a zero quaternion is no rotation");
        for (int k = 0; k < 4; k++)
            q[k] /= n;
    }
    return -1;
}

/* Flags override the scene's classify section piece by piece. A position or orientation
 * alone forces only that much of the pose (the other half is fitted), unless the scene forces
 * a whole pose, which the flag then edits. */
static void merge_force(const args *a, hands_classify_options *o)
{
    hands_scene_classify *k = &o->override;
    if (a->force.force_type) {
        k->force_type = true, k->type = a->force.type;
        k->force_dims = a->force.force_dims;
        memcpy(k->dims, a->force.dims, sizeof k->dims);
    }
    if (!a->have_position && !a->have_orientation)
        return;
    if (!k->force_pose) {
        k->pose = hands_transform_identity();
        o->pose_position_only = !a->have_orientation;
        o->pose_orientation_only = !a->have_position;
    }
    k->force_pose = true;
    if (a->have_position)
        k->pose.pos = (hands_vec3){a->position[0], a->position[1], a->position[2]};
    if (a->have_orientation)
        k->pose.rot = (hands_quat){a->orientation[0], a->orientation[1], a->orientation[2], a->orientation[3]};
}

/* ---- output ---- */

static cJSON *json_attributes(const hands_primitive *p)
{
    cJSON *o = cJSON_CreateObject();
    for (int i = 0; i < hands_primitive_attribute_count(p->type); i++)
        cJSON_AddNumberToObject(o, hands_primitive_attribute_name(p->type, i), p->dims[i]);
    return o;
}

static void add_primitive(cJSON *o, const hands_primitive *p)
{
    cJSON_AddStringToObject(o, "primitive", hands_primitive_type_name(p->type));
    cJSON_AddItemToObject(o, "attributes", json_attributes(p));
    cJSON_AddItemToObject(o, "pose", cli_json_pose(p->pose));
}

static const char *primary_tag(unsigned tags)
{
    return tags & HANDS_SURFACE_TOP ? "top" : (tags & HANDS_SURFACE_BOTTOM ? "bottom" : "side");
}

static cJSON *json_surfaces(const hands_environment *e)
{
    cJSON *arr = cJSON_CreateArray();
    for (int i = 0; i < e->surface_count; i++) {
        const hands_surface *s = &e->surfaces[i];
        cJSON *o = cJSON_CreateObject(), *tags = cJSON_CreateArray();
        cJSON_AddStringToObject(o, "name", s->name);
        cJSON_AddStringToObject(o, "tag", primary_tag(s->tags));
        for (unsigned b = 1; b <= HANDS_SURFACE_ENDS; b <<= 1)
            if (s->tags & b)
                cJSON_AddItemToArray(tags, cJSON_CreateString(hands_surface_tag_name((hands_surface_tag)b)));
        cJSON_AddItemToObject(o, "tags", tags);
        cJSON_AddItemToObject(o, "center", cli_json_vec3(s->center));
        cJSON_AddItemToObject(o, "normal", cli_json_vec3(s->normal));
        cJSON_AddBoolToObject(o, "blocked", s->blocked);
        if (s->blocked)
            cJSON_AddStringToObject(o, "blocked_by", s->blocked_by);
        else
            cJSON_AddNullToObject(o, "blocked_by");
        cJSON_AddNumberToObject(o, "distance_from_shoulder", s->distance_from_shoulder);
        cJSON_AddBoolToObject(o, "touch_allowed", s->touch_allowed);
        cJSON_AddItemToArray(arr, o);
    }
    return arr;
}

static void print_json(const char *name, const hands_classification *c, const hands_environment *env,
                       const char *goal, double ms)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "file", name);
    add_primitive(o, &c->primitive);
    cJSON_AddNumberToObject(o, "iou", c->iou);
    if (c->primitive.type == HANDS_PRIMITIVE_TORUS)
        cJSON_AddNumberToObject(o, "arc", c->arc);
    cJSON_AddBoolToObject(o, "forced", c->forced);
    cJSON *scores = cJSON_CreateObject();
    for (int t = 0; t < HANDS_PRIMITIVE_COUNT; t++)
        cJSON_AddNumberToObject(scores, hands_primitive_type_name((hands_primitive_type)t), c->scores[t]);
    cJSON_AddItemToObject(o, "scores", scores);
    cJSON *parts = cJSON_CreateArray();
    for (int i = 0; i < c->part_count; i++) {
        cJSON *p = cJSON_CreateObject();
        add_primitive(p, &c->parts[i].primitive);
        cJSON_AddNumberToObject(p, "iou", c->parts[i].iou);
        if (c->parts[i].primitive.type == HANDS_PRIMITIVE_TORUS)
            cJSON_AddNumberToObject(p, "arc", c->parts[i].arc);
        cJSON_AddNumberToObject(p, "volume_fraction", c->parts[i].volume_fraction);
        cJSON_AddNumberToObject(p, "volume", c->parts[i].volume);
        cJSON_AddItemToArray(parts, p);
    }
    cJSON_AddItemToObject(o, "parts", parts);
    cJSON_AddNumberToObject(o, "volume", c->volume);
    cJSON_AddNumberToObject(o, "envelope_volume", c->envelope_volume);
    cJSON_AddItemToObject(o, "centroid", cli_json_vec3(c->centroid));
    cJSON_AddNumberToObject(o, "cell", c->cell);
    cJSON_AddBoolToObject(o, "used_hull", c->used_hull);
    cJSON_AddNumberToObject(o, "timing_ms", ms);
    if (env) {
        cJSON_AddStringToObject(o, "goal", goal);
        cJSON_AddItemToObject(o, "shoulder", cli_json_vec3(env->shoulder));
        cJSON_AddItemToObject(o, "surfaces", json_surfaces(env));
    }
    cli_print_json(o);
}

static void print_primitive_text(const char *indent, const hands_primitive *p)
{
    printf("%s%s", indent, hands_primitive_type_name(p->type));
    for (int i = 0; i < hands_primitive_attribute_count(p->type); i++)
        printf(" %s %.4f m", hands_primitive_attribute_name(p->type, i), p->dims[i]);
    printf("  at (%.4f, %.4f, %.4f)  orientation (%.4f, %.4f, %.4f, %.4f)\n", p->pose.pos.x, p->pose.pos.y,
           p->pose.pos.z, p->pose.rot.w, p->pose.rot.x, p->pose.rot.y, p->pose.rot.z);
}

static void print_text(const char *name, const hands_classification *c, const hands_environment *env,
                       const char *goal, double ms)
{
    printf("%s: %s (IoU %.3f%s), volume %.4g m^3, %.1f ms\n", name, hands_primitive_type_name(c->primitive.type),
           c->iou, c->forced ? ", forced" : "", c->volume, ms);
    print_primitive_text("  ", &c->primitive);
    printf("  scores:");
    for (int t = 0; t < HANDS_PRIMITIVE_COUNT; t++)
        printf(" %s %.3f", hands_primitive_type_name((hands_primitive_type)t), c->scores[t]);
    printf("\n  parts: %d\n", c->part_count);
    for (int i = 0; i < c->part_count; i++) {
        printf("    %d: %.0f %% of the volume, IoU %.3f: ", i, 100 * c->parts[i].volume_fraction, c->parts[i].iou);
        if (c->parts[i].primitive.type == HANDS_PRIMITIVE_TORUS && c->parts[i].arc < 6.2831853)
            printf("%.0f deg arc of a ", c->parts[i].arc * 57.29578);
        print_primitive_text("", &c->parts[i].primitive);
    }
    if (!env)
        return;
    printf("  surfaces (goal %s, shoulder at (%.3f, %.3f, %.3f)):\n", goal, env->shoulder.x, env->shoulder.y,
           env->shoulder.z);
    for (int i = 0; i < env->surface_count; i++) {
        const hands_surface *s = &env->surfaces[i];
        printf("    %-7s %-6s%s %s%s, %.3f m from the shoulder, %s\n", s->name, primary_tag(s->tags),
               s->tags & HANDS_SURFACE_ENDS ? " (end)" : "", s->blocked ? "blocked by " : "free", s->blocked_by,
               s->distance_from_shoulder, s->touch_allowed ? "may be touched" : "keep free");
    }
}

/* "hands: NAME: message", unless the message names a file already (import, scene errors). */
static int fail_named(const char *name, const hands_error *err)
{
    if (!strncmp(err->message, name, strlen(name)))
        return cli_fail(err);
    fprintf(stderr, "hands: %s: %s\n", name, err->message[0] ? err->message : hands_status_name(err->code));
    return CLI_EXIT_FAIL;
}

/* The scene's world (target, support, obstacles, arm at the shoulder, goal) is built by the
 * library (hands_scene_world_create); --shoulder moves the scene's shoulder first. */
static int run_scene(const args *a, hands_error *err)
{
    static hands_scene s; /* large: not on the stack */
    hands_status st = hands_scene_load(a->scene, &s, err);
    if (st != HANDS_OK)
        return cli_fail(err);
    if (a->have_shoulder) {
        s.arm.shoulder.pos = (hands_vec3){a->shoulder[0], a->shoulder[1], a->shoulder[2]};
        if (!s.arm.has_shoulder) /* the default shoulder's orientation, at the given place */
            s.arm.shoulder.rot = hands_arm_default_shoulder(s.hand.left ? HANDS_ARM_LEFT : HANDS_ARM_RIGHT).rot;
        s.arm.has_shoulder = true;
    }
    hands_scene_world *w = NULL;
    if ((st = hands_scene_world_create(&s, NULL, &w, err)) != HANDS_OK)
        return fail_named(a->scene, err);
    hands_classify_options o = a->opts;
    o.override = w->classify;
    merge_force(a, &o);
    hands_classification c;
    double t0 = cli_now_ms();
    st = hands_classify(w->target, &o, &c, err);
    double ms = cli_now_ms() - t0;
    hands_environment env;
    if (st == HANDS_OK)
        st = hands_environment_gather(&c.primitive, &w->support, w->obstacles, w->obstacle_count, w->shoulder, NULL,
                                      &env, err);
    if (st != HANDS_OK) {
        hands_scene_world_destroy(w);
        return fail_named(a->scene, err);
    }
    hands_environment_apply_goal(&env, &w->goal);
    if (a->json)
        print_json(a->scene, &c, &env, w->goal.name, ms);
    else
        print_text(a->scene, &c, &env, w->goal.name, ms);
    hands_scene_world_destroy(w);
    return CLI_EXIT_OK;
}

static int run_file(const args *a, hands_error *err)
{
    hands_scene_object obj = a->object;
    obj.is_mesh = true;
    if (strlen(a->file) >= sizeof obj.mesh_path) {
        fprintf(stderr, "hands: %s: path too long\n", a->file);
        return CLI_EXIT_FAIL;
    }
    strcpy(obj.mesh_path, a->file);
    hands_mesh *m = NULL;
    if (hands_scene_object_load_mesh(&obj, false, 0, &m, NULL, err) != HANDS_OK)
        return fail_named(a->file, err);
    hands_classify_options o = a->opts;
    merge_force(a, &o);
    hands_classification c;
    double t0 = cli_now_ms();
    hands_status st = hands_classify(m, &o, &c, err);
    double ms = cli_now_ms() - t0;
    hands_mesh_destroy(m);
    if (st != HANDS_OK)
        return fail_named(a->file, err);
    if (a->json)
        print_json(a->file, &c, NULL, NULL, ms);
    else
        print_text(a->file, &c, NULL, NULL, ms);
    return CLI_EXIT_OK;
}

int cli_cmd_classify(int argc, char **argv)
{
    args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    hands_error err;
    hands_error_clear(&err);
    return a.scene ? run_scene(&a, &err) : run_file(&a, &err);
}
