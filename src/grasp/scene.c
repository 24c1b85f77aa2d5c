/* Reading scene files. Every key is checked; the first fault is reported with its JSON path. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/json_read.h"
#include "core/vecmath.h"
#include "grasp/scene_internal.h"
#include "hands/hand.h"
#include "hands/scene.h"

/* In the order of hands_length_unit. */
static const char *const units_names[] = {"m", "cm", "mm", "in", NULL};

void hands_scene_object_defaults(hands_scene_object *o)
{
    memset(o, 0, sizeof *o);
    o->units = HANDS_UNIT_M;
    o->scale = 1.0;
    o->pose = hands_transform_identity();
    o->primitive.pose = hands_transform_identity();
    o->density = 1000.0;
    o->friction = 0.5;
}

void hands_scene_defaults(hands_scene *s)
{
    memset(s, 0, sizeof *s);
    hands_scene_object_defaults(&s->target);
    strcpy(s->target.name, "target");
    s->classify.pose = hands_transform_identity();
    /* a table top with its near edge 18 cm before the default shoulder: a forearm rests on it
     * and the elbow drops past its edge, as at a real table (an endless plane would hold the
     * elbow up where people's hang) */
    s->support.kind = HANDS_SUPPORT_BOX;
    s->support.box = (hands_primitive){HANDS_PRIMITIVE_BLOCK, {HANDS_SCENE_TABLE_DEPTH, HANDS_SCENE_TABLE_WIDTH,
                                                               HANDS_SCENE_TABLE_THICKNESS},
                                       {{1, 0, 0, 0}, {HANDS_SCENE_TABLE_EDGE + 0.5 * HANDS_SCENE_TABLE_DEPTH, 0,
                                                       -0.5 * HANDS_SCENE_TABLE_THICKNESS}}};
    s->arm.stature = HANDS_ARM_DEFAULT_STATURE;
    s->arm.shoulder = hands_transform_identity();
    hands_hand_params hand = hands_hand_params_defaults(); /* the hand model's default size */
    s->hand.length = hand.hand_length;
    s->hand.breadth = hand.hand_breadth;
    strcpy(s->hand.start_posture, "rest");
    strcpy(s->task.goal, "pick");
    s->task.mode = HANDS_GRASP_MODE_AUTO;
    s->task.structure = HANDS_STRUCTURE_AUTO;
    s->task.candidate = -1;
}

/* ---- pieces shared by several sections ---- */

int scene__read_pose(jr_ctx *c, const cJSON *obj, const char *path, const char *key, hands_transform *out)
{
    const cJSON *p;
    int r = jr_object(c, obj, path, key, false, &p);
    if (r <= 0)
        return r;
    static const char *const keys[] = {"position", "orientation", NULL};
    char here[256];
    jr_path_key(here, sizeof here, path, key);
    double pos[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0};
    jr_known_keys(c, p, here, keys);
    jr_numbers(c, p, here, "position", false, 3, pos);
    if (jr_numbers(c, p, here, "orientation", false, 4, q) > 0) {
        double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (n < 1e-9)
            return jr_fail(c, HANDS_ERR_SCHEMA, here, "orientation", "a zero quaternion is no rotation");
        for (int i = 0; i < 4; i++)
            q[i] /= n;
    }
    if (!jr_ok(c))
        return -1;
    *out = xform_make(quat_make(q[0], q[1], q[2], q[3]), v3_make(pos[0], pos[1], pos[2]));
    return 1;
}

/* "attributes": {"r": 0.04, "h": 0.1}: exactly the type's attribute names. */
int scene__read_attributes(jr_ctx *c, const cJSON *obj, const char *path, hands_primitive_type type,
                           bool required, double *dims)
{
    const cJSON *a;
    int r = jr_object(c, obj, path, "attributes", required, &a);
    if (r <= 0)
        return r;
    char here[256];
    jr_path_key(here, sizeof here, path, "attributes");
    const char *keys[4] = {NULL, NULL, NULL, NULL};
    int n = hands_primitive_attribute_count(type);
    for (int i = 0; i < n; i++)
        keys[i] = hands_primitive_attribute_name(type, i);
    jr_known_keys(c, a, here, keys);
    for (int i = 0; i < n; i++)
        jr_number_in(c, a, here, keys[i], true, 1e-6, 100.0, &dims[i]);
    if (jr_ok(c) && type == HANDS_PRIMITIVE_TORUS && dims[0] <= dims[1])
        return jr_fail(c, HANDS_ERR_SCHEMA, here, "R", "must exceed r");
    return jr_ok(c) ? 1 : -1;
}

static int read_type(jr_ctx *c, const cJSON *obj, const char *path, bool required, hands_primitive_type *type)
{
    static const char *const names[] = {"block", "sphere", "cylinder", "cone", "torus", NULL};
    int t;
    int r = jr_enum(c, obj, path, "type", required, names, &t);
    if (r > 0)
        *type = (hands_primitive_type)t;
    return r;
}

static int read_primitive(jr_ctx *c, const cJSON *obj, const char *path, hands_primitive *p)
{
    static const char *const keys[] = {"type", "attributes", NULL};
    jr_known_keys(c, obj, path, keys);
    if (read_type(c, obj, path, true, &p->type) < 0)
        return -1;
    return scene__read_attributes(c, obj, path, p->type, true, p->dims);
}

/* ---- sections ---- */

static int read_object(jr_ctx *c, const cJSON *o, const char *path, const char *base_dir,
                       bool is_target, hands_scene_object *obj)
{
    static const char *const keys[] = {"name", "mesh", "primitive", "units", "up", "scale", "fit_size", "pose",
                                       "mass", "density", "friction", NULL};
    static const char *const target_keys[] = {"name", "mesh", "primitive", "units", "up", "scale", "fit_size",
                                              "pose", "mass", "density", "friction", "classify", NULL};
    static const char *const ups[] = {"z", "y", NULL};
    if (!cJSON_IsObject(o))
        return jr_fail(c, HANDS_ERR_SCHEMA, path, NULL, "expected an object");
    jr_known_keys(c, o, path, is_target ? target_keys : keys);
    jr_string(c, o, path, "name", false, obj->name, sizeof obj->name);
    char mesh[HANDS_SCENE_PATH_MAX];
    int has_mesh = jr_string(c, o, path, "mesh", false, mesh, sizeof mesh);
    const cJSON *prim = NULL;
    int has_prim = jr_object(c, o, path, "primitive", false, &prim);
    if (!jr_ok(c))
        return -1;
    if (has_mesh == has_prim)
        return jr_fail(c, HANDS_ERR_SCHEMA, path, NULL, "give exactly one of \"mesh\" and \"primitive\"");
    obj->is_mesh = has_mesh > 0;
    if (obj->is_mesh && scene__resolve_path(c, path, "mesh", base_dir, mesh, obj->mesh_path) < 0)
        return -1;
    if (has_prim > 0) {
        char here[256];
        jr_path_key(here, sizeof here, path, "primitive");
        read_primitive(c, prim, here, &obj->primitive);
    }
    int units = obj->units, up = obj->y_up;
    jr_enum(c, o, path, "units", false, units_names, &units);
    jr_enum(c, o, path, "up", false, ups, &up);
    obj->units = (hands_length_unit)units;
    obj->y_up = up == 1;
    jr_number_in(c, o, path, "scale", false, 1e-9, 1e9, &obj->scale);
    if (jr_number_in(c, o, path, "fit_size", false, 0, 1e3, &obj->fit_size) > 0 && obj->fit_size > 0 && !obj->is_mesh)
        return jr_fail(c, HANDS_ERR_SCHEMA, path, "fit_size", "fits a mesh file; a primitive has its size");
    int has_pose = scene__read_pose(c, o, path, "pose", &obj->pose);
    obj->has_pose = has_pose > 0;
    if (has_pose > 0 && !obj->is_mesh)
        obj->primitive.pose = obj->pose;
    jr_number_in(c, o, path, "mass", false, 0, 1e6, &obj->mass);
    jr_number_in(c, o, path, "density", false, 1e-3, 1e6, &obj->density);
    jr_number_in(c, o, path, "friction", false, 0, 10, &obj->friction);
    return jr_ok(c) ? 1 : -1;
}

static int read_classify(jr_ctx *c, const cJSON *target, hands_scene_classify *k)
{
    const cJSON *o;
    int r = jr_object(c, target, "target", "classify", false, &o);
    if (r <= 0)
        return r;
    static const char *const keys[] = {"type", "attributes", "pose", NULL};
    const char *path = "target.classify";
    jr_known_keys(c, o, path, keys);
    k->force_type = read_type(c, o, path, false, &k->type) > 0;
    if (cJSON_GetObjectItemCaseSensitive(o, "attributes") && !k->force_type)
        return jr_fail(c, HANDS_ERR_SCHEMA, path, "attributes", "needs \"type\" beside it");
    if (k->force_type)
        k->force_dims = scene__read_attributes(c, o, path, k->type, false, k->dims) > 0;
    k->force_pose = scene__read_pose(c, o, path, "pose", &k->pose) > 0;
    return jr_ok(c) ? 1 : -1;
}

static int read_support(jr_ctx *c, const cJSON *root, hands_scene_support *s)
{
    const cJSON *o;
    int r = jr_object(c, root, "", "support", false, &o);
    if (r <= 0)
        return r;
    static const char *const keys[] = {"type", "height", "attributes", "pose", NULL};
    static const char *const kinds[] = {"plane", "box", "none", NULL};
    jr_known_keys(c, o, "support", keys);
    int kind = 0;
    jr_enum(c, o, "support", "type", true, kinds, &kind);
    s->kind = (hands_support_kind)kind;
    if (s->kind == HANDS_SUPPORT_PLANE)
        jr_number_in(c, o, "support", "height", false, -10, 10, &s->height);
    if (s->kind == HANDS_SUPPORT_BOX) {
        s->box.type = HANDS_PRIMITIVE_BLOCK;
        scene__read_attributes(c, o, "support", HANDS_PRIMITIVE_BLOCK, true, s->box.dims);
        scene__read_pose(c, o, "support", "pose", &s->box.pose);
    }
    return jr_ok(c) ? 1 : -1;
}

static int read_arm(jr_ctx *c, const cJSON *root, hands_scene_arm *a)
{
    const cJSON *o;
    int r = jr_object(c, root, "", "arm", false, &o);
    if (r <= 0)
        return r;
    static const char *const keys[] = {"stature", "shoulder", "start", NULL};
    jr_known_keys(c, o, "arm", keys);
    jr_number_in(c, o, "arm", "stature", false, 0.5, 2.5, &a->stature);
    a->has_shoulder = scene__read_pose(c, o, "arm", "shoulder", &a->shoulder) > 0;
    a->has_start = jr_numbers(c, o, "arm", "start", false, HANDS_SCENE_ARM_DOF, a->start) > 0;
    return jr_ok(c) ? 1 : -1;
}

/* The sized default hand: the hand model's own rule (hands_hand_spec_default) decides which
 * sizes are valid; its message gets the JSON path of the value at fault. The length is tried
 * first with the default hand's breadth-to-length ratio, so that a bad length is not blamed on
 * the breadth. */
static int check_hand_size(jr_ctx *c, const hands_scene_hand *h)
{
    hands_hand_params p = hands_hand_params_defaults();
    double ratio = p.hand_breadth / p.hand_length;
    p.side = h->left ? HANDS_LEFT : HANDS_RIGHT;
    p.hand_length = h->length;
    p.hand_breadth = ratio * h->length;
    hands_hand_spec spec;
    hands_error e;
    const char *key = "length", *model_field = "hand_length: ";
    if (hands_hand_spec_default(&p, &spec, &e) == HANDS_OK) {
        p.hand_breadth = h->breadth;
        key = "breadth", model_field = "hand_breadth: ";
        if (hands_hand_spec_default(&p, &spec, &e) == HANDS_OK)
            return 1;
    }
    const char *why = e.message; /* "hand_length: 0.28 m is outside ..." -> "0.28 m is outside ..." */
    if (!strncmp(why, model_field, strlen(model_field)))
        why += strlen(model_field);
    return jr_fail(c, HANDS_ERR_SCHEMA, "hand", key, "%s", why);
}

/* A hand model file: the file is the source of the hand's size and side; the scene's own
 * length, breadth and side, when given, must agree with it, and are then set from it. */
static int adopt_hand_model(jr_ctx *c, hands_scene_hand *h, unsigned given)
{
    hands_hand_model *m = NULL;
    hands_error e;
    if (hands_hand_model_load(h->model_path, &m, &e) != HANDS_OK)
        return jr_fail(c, e.code, "hand", "model", "%s", e.message);
    char why[HANDS_ERROR_MESSAGE_MAX];
    const char *key = scene__hand_mismatch(h, hands_hand_model_spec(m), given, why, sizeof why);
    if (!key) {
        const hands_hand_spec *spec = hands_hand_model_spec(m);
        h->length = spec->hand_length;
        h->breadth = spec->hand_breadth;
        h->left = spec->side == HANDS_LEFT;
    }
    hands_hand_model_destroy(m);
    return key ? jr_fail(c, HANDS_ERR_SCHEMA, "hand", key, "%s", why) : 1;
}

static int read_hand(jr_ctx *c, const cJSON *root, const char *base_dir, hands_scene_hand *h)
{
    const cJSON *o;
    int r = jr_object(c, root, "", "hand", false, &o);
    if (r <= 0)
        return r;
    static const char *const keys[] = {"length", "breadth", "side", "model", "start", "rig", NULL};
    static const char *const sides[] = {"right", "left", NULL};
    static const char *const rigs[] = {"none", "webxr", NULL};
    jr_known_keys(c, o, "hand", keys);
    unsigned given = 0;
    if (jr_number(c, o, "hand", "length", false, &h->length) > 0)
        given |= SCENE_HAND_LENGTH;
    if (jr_number(c, o, "hand", "breadth", false, &h->breadth) > 0)
        given |= SCENE_HAND_BREADTH;
    int side = h->left;
    if (jr_enum(c, o, "hand", "side", false, sides, &side) > 0)
        given |= SCENE_HAND_SIDE;
    h->left = side == 1;
    char model[HANDS_SCENE_PATH_MAX];
    if (jr_string(c, o, "hand", "model", false, model, sizeof model) > 0)
        scene__resolve_path(c, "hand", "model", base_dir, model, h->model_path);
    jr_string(c, o, "hand", "start", false, h->start_posture, sizeof h->start_posture);
    int rig = h->webxr;
    if (jr_enum(c, o, "hand", "rig", false, rigs, &rig) > 0 && rig == 1 && h->model_path[0])
        return jr_fail(c, HANDS_ERR_SCHEMA, "hand", "rig", "give a model or the webxr rig, not both");
    h->webxr = rig == 1;
    if (!jr_ok(c))
        return -1;
    return h->model_path[0] ? adopt_hand_model(c, h, given) : check_hand_size(c, h);
}

static int read_task(jr_ctx *c, const cJSON *root, const char *base_dir, hands_scene_task *t)
{
    const cJSON *o;
    int r = jr_object(c, root, "", "task", false, &o);
    if (r <= 0)
        return r;
    static const char *const keys[] = {"goal", "goals", "grasp_mode", "hand_structure", "candidate", NULL};
    jr_known_keys(c, o, "task", keys);
    jr_string(c, o, "task", "goal", false, t->goal, sizeof t->goal);
    char goals[HANDS_SCENE_PATH_MAX];
    if (jr_string(c, o, "task", "goals", false, goals, sizeof goals) > 0)
        scene__resolve_path(c, "task", "goals", base_dir, goals, t->goals_path);
    char mode[64];
    if (jr_string(c, o, "task", "grasp_mode", false, mode, sizeof mode) > 0 && !hands_grasp_mode_parse(mode, &t->mode)) {
        char names[96] = "";
        for (int m = 0; m < HANDS_GRASP_MODE_COUNT; m++)
            snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", m ? ", " : "",
                     hands_grasp_mode_name((hands_grasp_mode)m));
        jr_fail(c, HANDS_ERR_SCHEMA, "task", "grasp_mode", "'%s' is not one of: %s", mode, names);
    }
    char sname[32];
    if (jr_string(c, o, "task", "hand_structure", false, sname, sizeof sname) > 0 &&
        !hands_structure_parse(sname, &t->structure))
        jr_fail(c, HANDS_ERR_SCHEMA, "task", "hand_structure",
                "'%s' is not auto or one of pinch-TI, pinch-TM, pinch-TR, pinch-TL, three-TIM, "
                "three-TMR, three-TRL, four-TIMR, four-TMRL, five-TIMRL", sname);
    const cJSON *cand = cJSON_GetObjectItemCaseSensitive(o, "candidate");
    if (cand && !(cJSON_IsString(cand) && !strcmp(cand->valuestring, "auto")))
        jr_int_in(c, o, "task", "candidate", true, 0, 1000000, &t->candidate);
    return jr_ok(c) ? 1 : -1;
}

static int read_obstacles(jr_ctx *c, const cJSON *root, const char *base_dir, hands_scene *s)
{
    const cJSON *arr;
    int r = jr_array(c, root, "", "obstacles", false, &arr);
    if (r <= 0)
        return r;
    int n = cJSON_GetArraySize(arr);
    if (n > HANDS_SCENE_MAX_OBSTACLES)
        return jr_fail(c, HANDS_ERR_LIMIT, "", "obstacles", "more than %d obstacles", HANDS_SCENE_MAX_OBSTACLES);
    for (int i = 0; i < n && jr_ok(c); i++) {
        char at[64];
        jr_path_index(at, sizeof at, "obstacles", i);
        hands_scene_object_defaults(&s->obstacles[i]);
        snprintf(s->obstacles[i].name, sizeof s->obstacles[i].name, "obstacle-%d", i);
        read_object(c, cJSON_GetArrayItem(arr, i), at, base_dir, false, &s->obstacles[i]);
    }
    s->obstacle_count = n;
    return jr_ok(c) ? 1 : -1;
}

static void check_goal(jr_ctx *c, const hands_scene_task *t)
{
    hands_goal_base *kb = malloc(sizeof *kb);
    if (!kb) {
        jr_fail(c, HANDS_ERR_NO_MEMORY, "task", "goal", "out of memory");
        return;
    }
    hands_goal_base_builtin(kb, NULL);
    hands_error e;
    if (t->goals_path[0] && hands_goal_base_load(kb, t->goals_path, &e) != HANDS_OK)
        jr_fail(c, e.code, "task", "goals", "%s", e.message);
    else if (!hands_goal_find(kb, t->goal))
        jr_fail(c, HANDS_ERR_SCHEMA, "task", "goal", "'%s' is not a goal of the knowledge base", t->goal);
    free(kb);
}

static void read_scene(jr_ctx *c, const cJSON *root, const char *base_dir, hands_scene *s)
{
    static const char *const keys[] = {"schema", "version", "target", "obstacles", "support",
                                       "arm", "hand", "task", NULL};
    jr_known_keys(c, root, "", keys);
    jr_schema(c, root, "hands.scene", 1, NULL);
    const cJSON *target;
    if (jr_object(c, root, "", "target", true, &target) > 0) {
        read_object(c, target, "target", base_dir, true, &s->target);
        read_classify(c, target, &s->classify);
    }
    read_obstacles(c, root, base_dir, s);
    read_support(c, root, &s->support);
    read_arm(c, root, &s->arm);
    read_hand(c, root, base_dir, &s->hand);
    read_task(c, root, base_dir, &s->task);
    if (jr_ok(c))
        check_goal(c, &s->task);
}

hands_status hands_scene_parse(const char *text, size_t len, const char *name, const char *base_dir,
                               hands_scene *scene, hands_error *err)
{
    hands_scene_defaults(scene);
    jr_ctx c;
    jr_init(&c, name, err);
    cJSON *root = jr_parse(&c, text, len);
    if (!root)
        return c.status;
    read_scene(&c, root, base_dir, scene);
    cJSON_Delete(root);
    if (!jr_ok(&c))
        hands_scene_defaults(scene);
    return c.status;
}

hands_status hands_scene_load(const char *path, hands_scene *scene, hands_error *err)
{
    hands_scene_defaults(scene);
    char *text;
    size_t len;
    hands_status s = hands_file_read(path, 16u << 20, &text, &len, err);
    if (s != HANDS_OK)
        return s;
    char dir[HANDS_SCENE_PATH_MAX];
    scene__dirname(path, dir, sizeof dir);
    s = hands_scene_parse(text, len, path, dir, scene, err);
    free(text);
    return s;
}
