/* Writing scene files, and the path helpers the reader shares. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "grasp/scene_internal.h"

void scene__dirname(const char *path, char *out, size_t cap)
{
    const char *slash = strrchr(path, '/');
    if (!slash) {
        snprintf(out, cap, ".");
        return;
    }
    size_t n = (size_t)(slash - path);
    snprintf(out, cap, "%.*s", (int)(n ? n : 1), path);
}

int scene__resolve_path(jr_ctx *c, const char *path, const char *key, const char *base_dir,
                        const char *rel, char *out)
{
    if (!rel[0])
        return jr_fail(c, HANDS_ERR_SCHEMA, path, key, "empty path");
    int n = (rel[0] == '/' || !base_dir) ? snprintf(out, HANDS_SCENE_PATH_MAX, "%s", rel)
                                          : snprintf(out, HANDS_SCENE_PATH_MAX, "%s/%s", base_dir, rel);
    if (n < 0 || n >= HANDS_SCENE_PATH_MAX)
        return jr_fail(c, HANDS_ERR_SCHEMA, path, key, "path longer than %d characters", HANDS_SCENE_PATH_MAX - 1);
    return 1;
}

static cJSON *pose_json(hands_transform t)
{
    cJSON *o = cJSON_CreateObject();
    double p[3] = {t.pos.x, t.pos.y, t.pos.z}, q[4] = {t.rot.w, t.rot.x, t.rot.y, t.rot.z};
    cJSON_AddItemToObject(o, "position", cJSON_CreateDoubleArray(p, 3));
    cJSON_AddItemToObject(o, "orientation", cJSON_CreateDoubleArray(q, 4));
    return o;
}

static cJSON *attributes_json(hands_primitive_type type, const double *dims)
{
    cJSON *o = cJSON_CreateObject();
    for (int i = 0; i < hands_primitive_attribute_count(type); i++)
        cJSON_AddNumberToObject(o, hands_primitive_attribute_name(type, i), dims[i]);
    return o;
}

static cJSON *object_json(const hands_scene_object *obj)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", obj->name);
    if (obj->is_mesh) {
        cJSON_AddStringToObject(o, "mesh", obj->mesh_path);
        cJSON_AddStringToObject(o, "units", hands_length_unit_name(obj->units));
        cJSON_AddStringToObject(o, "up", obj->y_up ? "y" : "z");
        cJSON_AddNumberToObject(o, "scale", obj->scale);
        if (obj->fit_size > 0)
            cJSON_AddNumberToObject(o, "fit_size", obj->fit_size);
    } else {
        cJSON *p = cJSON_AddObjectToObject(o, "primitive");
        cJSON_AddStringToObject(p, "type", hands_primitive_type_name(obj->primitive.type));
        cJSON_AddItemToObject(p, "attributes", attributes_json(obj->primitive.type, obj->primitive.dims));
    }
    if (obj->has_pose)
        cJSON_AddItemToObject(o, "pose", pose_json(obj->is_mesh ? obj->pose : obj->primitive.pose));
    if (obj->mass > 0)
        cJSON_AddNumberToObject(o, "mass", obj->mass);
    cJSON_AddNumberToObject(o, "density", obj->density);
    cJSON_AddNumberToObject(o, "friction", obj->friction);
    return o;
}

static void add_classify(cJSON *target, const hands_scene_classify *k)
{
    if (!k->force_type && !k->force_pose)
        return;
    cJSON *o = cJSON_AddObjectToObject(target, "classify");
    if (k->force_type)
        cJSON_AddStringToObject(o, "type", hands_primitive_type_name(k->type));
    if (k->force_type && k->force_dims)
        cJSON_AddItemToObject(o, "attributes", attributes_json(k->type, k->dims));
    if (k->force_pose)
        cJSON_AddItemToObject(o, "pose", pose_json(k->pose));
}

static cJSON *support_json(const hands_scene_support *s)
{
    static const char *const kinds[] = {"plane", "box", "none"};
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", kinds[s->kind]);
    if (s->kind == HANDS_SUPPORT_PLANE)
        cJSON_AddNumberToObject(o, "height", s->height);
    if (s->kind == HANDS_SUPPORT_BOX) {
        cJSON_AddItemToObject(o, "attributes", attributes_json(HANDS_PRIMITIVE_BLOCK, s->box.dims));
        cJSON_AddItemToObject(o, "pose", pose_json(s->box.pose));
    }
    return o;
}

char *hands_scene_to_json(const hands_scene *s)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "schema", "hands.scene");
    cJSON_AddNumberToObject(root, "version", 1);
    cJSON *target = object_json(&s->target);
    add_classify(target, &s->classify);
    cJSON_AddItemToObject(root, "target", target);
    cJSON *obs = cJSON_AddArrayToObject(root, "obstacles");
    for (int i = 0; i < s->obstacle_count; i++)
        cJSON_AddItemToArray(obs, object_json(&s->obstacles[i]));
    cJSON_AddItemToObject(root, "support", support_json(&s->support));
    cJSON *arm = cJSON_AddObjectToObject(root, "arm");
    cJSON_AddNumberToObject(arm, "stature", s->arm.stature);
    if (s->arm.has_shoulder)
        cJSON_AddItemToObject(arm, "shoulder", pose_json(s->arm.shoulder));
    if (s->arm.has_start)
        cJSON_AddItemToObject(arm, "start", cJSON_CreateDoubleArray(s->arm.start, HANDS_SCENE_ARM_DOF));
    cJSON *hand = cJSON_AddObjectToObject(root, "hand");
    cJSON_AddNumberToObject(hand, "length", s->hand.length);
    cJSON_AddNumberToObject(hand, "breadth", s->hand.breadth);
    cJSON_AddStringToObject(hand, "side", s->hand.left ? "left" : "right");
    if (s->hand.model_path[0])
        cJSON_AddStringToObject(hand, "model", s->hand.model_path);
    cJSON_AddStringToObject(hand, "start", s->hand.start_posture);
    cJSON *task = cJSON_AddObjectToObject(root, "task");
    cJSON_AddStringToObject(task, "goal", s->task.goal);
    if (s->task.goals_path[0])
        cJSON_AddStringToObject(task, "goals", s->task.goals_path);
    cJSON_AddStringToObject(task, "grasp_mode", hands_grasp_mode_name(s->task.mode));
    cJSON_AddStringToObject(task, "hand_structure", hands_structure_name(s->task.structure));
    if (s->task.candidate >= 0)
        cJSON_AddNumberToObject(task, "candidate", s->task.candidate);
    else
        cJSON_AddStringToObject(task, "candidate", "auto");
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    return text;
}

hands_status hands_scene_save(const hands_scene *scene, const char *path, hands_error *err)
{
    char *text = hands_scene_to_json(scene);
    if (!text)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "%s: out of memory", path);
    size_t n = strlen(text);
    text[n] = '\n'; /* replaces the NUL; the length passed keeps the newline */
    hands_status s = hands_file_write_atomic(path, text, n + 1, err);
    free(text);
    return s;
}
