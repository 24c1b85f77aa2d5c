/* Arm parameter files: schema "hands.arm-model", version 1 (layout in hands/arm.h). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "hands/arm.h"

#define SCHEMA "hands.arm-model"
#define VERSION 1
#define MAX_FILE (1u << 20)

static hands_status bad(hands_error *err, const char *what, const char *field, const char *problem)
{
    return hands__fail(err, HANDS_ERR_SCHEMA, "%s: field \"%s\" %s", what, field, problem);
}

/* Fails on keys of obj not in the NULL-terminated list `known`. */
static hands_status only_known(const cJSON *obj, const char *const *known, const char *what, const char *prefix,
                               hands_error *err)
{
    for (const cJSON *it = obj->child; it; it = it->next) {
        int ok = 0;
        for (const char *const *k = known; *k && !ok; k++)
            ok = it->string && !strcmp(it->string, *k);
        if (!ok) {
            char f[160];
            snprintf(f, sizeof f, "%s%s", prefix, it->string ? it->string : "?");
            return bad(err, what, f, "is not part of " SCHEMA " version 1");
        }
    }
    return HANDS_OK;
}

/* Reads an optional number field into *out (untouched when absent). */
static hands_status number(const cJSON *obj, const char *key, const char *field, const char *what, double *out,
                           hands_error *err)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!v)
        return HANDS_OK;
    if (!cJSON_IsNumber(v))
        return bad(err, what, field, "must be a number");
    if (!isfinite(v->valuedouble)) /* 1e999 parses to infinity */
        return bad(err, what, field, "must be a finite number");
    *out = v->valuedouble;
    return HANDS_OK;
}

static hands_status numbers(const cJSON *arr, int n, const char *field, const char *what, double *out,
                            hands_error *err)
{
    if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) != n) {
        char problem[64];
        snprintf(problem, sizeof problem, "must be an array of %d numbers", n);
        return bad(err, what, field, problem);
    }
    int i = 0;
    for (const cJSON *v = arr->child; v; v = v->next, i++) {
        if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble)) {
            char problem[64];
            snprintf(problem, sizeof problem, "entry %d must be a finite number", i);
            return bad(err, what, field, problem);
        }
        out[i] = v->valuedouble;
    }
    return HANDS_OK;
}

static hands_status read_shoulder(const cJSON *s, const char *what, hands_transform *t, hands_error *err)
{
    static const char *const known[] = {"position", "orientation", NULL};
    if (!cJSON_IsObject(s))
        return bad(err, what, "shoulder", "must be an object with position and orientation");
    hands_status st = only_known(s, known, what, "shoulder.", err);
    double p[3] = {t->pos.x, t->pos.y, t->pos.z}, q[4] = {t->rot.w, t->rot.x, t->rot.y, t->rot.z};
    const cJSON *pos = cJSON_GetObjectItemCaseSensitive(s, "position");
    const cJSON *ori = cJSON_GetObjectItemCaseSensitive(s, "orientation");
    if (st == HANDS_OK && pos)
        st = numbers(pos, 3, "shoulder.position", what, p, err);
    if (st == HANDS_OK && ori)
        st = numbers(ori, 4, "shoulder.orientation", what, q, err);
    if (st == HANDS_OK) {
        t->pos = (hands_vec3){p[0], p[1], p[2]};
        t->rot = (hands_quat){q[0], q[1], q[2], q[3]};
    }
    return st;
}

static hands_status read_joints(const cJSON *arr, const char *what, hands_arm_params *p, hands_error *err)
{
    static const char *const known[] = {"name", "lower", "upper", "rest", NULL};
    if (!cJSON_IsArray(arr))
        return bad(err, what, "joints", "must be an array of joint objects");
    int seen[HANDS_ARM_JOINTS] = {0}, i = 0;
    for (const cJSON *o = arr->child; o; o = o->next, i++) {
        char field[64];
        snprintf(field, sizeof field, "joints[%d]", i);
        if (!cJSON_IsObject(o))
            return bad(err, what, field, "must be an object");
        char prefix[72];
        snprintf(prefix, sizeof prefix, "%s.", field);
        hands_status st = only_known(o, known, what, prefix, err);
        if (st != HANDS_OK)
            return st;
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(o, "name");
        int j = -1;
        for (int k = 0; k < HANDS_ARM_JOINTS && cJSON_IsString(name); k++)
            if (!strcmp(name->valuestring, hands_arm_joint_name(k)))
                j = k;
        snprintf(field, sizeof field, "joints[%d].name", i);
        if (j < 0)
            return bad(err, what, field, "must name an arm joint (shoulder-flexion ... wrist-deviation)");
        if (seen[j]++)
            return bad(err, what, field, "repeats a joint named before");
        const char *keys[3] = {"lower", "upper", "rest"};
        double *dst[3] = {&p->lower[j], &p->upper[j], &p->rest[j]};
        for (int k = 0; k < 3; k++) {
            snprintf(field, sizeof field, "joints[%d].%s", i, keys[k]);
            if ((st = number(o, keys[k], field, what, dst[k], err)) != HANDS_OK)
                return st;
        }
    }
    return HANDS_OK;
}

static hands_status read_header(const cJSON *root, const char *what, hands_error *err)
{
    const cJSON *schema = cJSON_GetObjectItemCaseSensitive(root, "schema");
    const cJSON *version = cJSON_GetObjectItemCaseSensitive(root, "version");
    if (!cJSON_IsString(schema) || strcmp(schema->valuestring, SCHEMA))
        return bad(err, what, "schema", "must be \"" SCHEMA "\"");
    if (!cJSON_IsNumber(version) || version->valuedouble != (double)(int)version->valuedouble ||
        version->valuedouble < 1)
        return bad(err, what, "version", "must be a whole number >= 1");
    if (version->valuedouble > VERSION)
        return hands__fail(err, HANDS_ERR_VERSION, "%s: version %d is newer than the supported %d", what,
                           (int)version->valuedouble, VERSION);
    return HANDS_OK;
}

static hands_status read_root(const cJSON *root, const char *what, hands_arm_params *p, hands_error *err)
{
    static const char *const known[] = {"schema", "version", "side", "stature", "upper_arm_length",
                                        "forearm_length", "hand_length", "shoulder", "joints", NULL};
    hands_status st = read_header(root, what, err);
    if (st == HANDS_OK)
        st = only_known(root, known, what, "", err);
    if (st != HANDS_OK)
        return st;
    const cJSON *side = cJSON_GetObjectItemCaseSensitive(root, "side");
    if (side) {
        if (cJSON_IsString(side) && !strcmp(side->valuestring, "right"))
            p->side = HANDS_ARM_RIGHT;
        else if (cJSON_IsString(side) && !strcmp(side->valuestring, "left"))
            p->side = HANDS_ARM_LEFT;
        else
            return bad(err, what, "side", "must be \"right\" or \"left\"");
    }
    p->shoulder = hands_arm_default_shoulder(p->side);
    const char *keys[4] = {"stature", "upper_arm_length", "forearm_length", "hand_length"};
    double *dst[4] = {&p->stature, &p->upper_arm_length, &p->forearm_length, &p->hand_length};
    for (int k = 0; k < 4 && st == HANDS_OK; k++)
        st = number(root, keys[k], keys[k], what, dst[k], err);
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(root, "shoulder");
    if (st == HANDS_OK && s)
        st = read_shoulder(s, what, &p->shoulder, err);
    const cJSON *j = cJSON_GetObjectItemCaseSensitive(root, "joints");
    if (st == HANDS_OK && j)
        st = read_joints(j, what, p, err);
    return st;
}

hands_status hands_arm_params_from_json(const char *text, const char *what, hands_arm_params *p, hands_error *err)
{
    if (!text || !p)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_params_from_json: NULL argument");
    if (!what)
        what = "arm model";
    cJSON *root = cJSON_Parse(text);
    if (!root || !cJSON_IsObject(root)) {
        cJSON_Delete(root);
        return hands__fail(err, HANDS_ERR_PARSE, "%s: not a JSON object", what);
    }
    hands_arm_params q = hands_arm_params_defaults();
    hands_status st = read_root(root, what, &q, err);
    cJSON_Delete(root);
    if (st == HANDS_OK)
        *p = q;
    return st;
}

/* A number written with the fewest digits that read back to the same double (cJSON's own
 * printing compares with a relative epsilon and can lose the last bit). */
static cJSON *num(double v)
{
    char buf[32];
    if (!isfinite(v))
        return cJSON_CreateNull(); /* JSON has no NaN; reading it back names the field */
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            break;
    }
    return cJSON_CreateRaw(buf);
}

static cJSON *array(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++)
        cJSON_AddItemToArray(a, num(v[i]));
    return a;
}

hands_status hands_arm_params_to_json(const hands_arm_params *p, char **text, hands_error *err)
{
    if (!p || !text)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_params_to_json: NULL argument");
    cJSON *r = cJSON_CreateObject();
    cJSON_AddStringToObject(r, "schema", SCHEMA);
    cJSON_AddNumberToObject(r, "version", VERSION);
    cJSON_AddStringToObject(r, "side", p->side == HANDS_ARM_LEFT ? "left" : "right");
    cJSON_AddItemToObject(r, "stature", num(p->stature));
    cJSON_AddItemToObject(r, "upper_arm_length", num(p->upper_arm_length));
    cJSON_AddItemToObject(r, "forearm_length", num(p->forearm_length));
    cJSON_AddItemToObject(r, "hand_length", num(p->hand_length));
    cJSON *s = cJSON_AddObjectToObject(r, "shoulder");
    double pos[3] = {p->shoulder.pos.x, p->shoulder.pos.y, p->shoulder.pos.z};
    double rot[4] = {p->shoulder.rot.w, p->shoulder.rot.x, p->shoulder.rot.y, p->shoulder.rot.z};
    cJSON_AddItemToObject(s, "position", array(pos, 3));
    cJSON_AddItemToObject(s, "orientation", array(rot, 4));
    cJSON *js = cJSON_AddArrayToObject(r, "joints");
    for (int j = 0; j < HANDS_ARM_JOINTS; j++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", hands_arm_joint_name(j));
        cJSON_AddItemToObject(o, "lower", num(p->lower[j]));
        cJSON_AddItemToObject(o, "upper", num(p->upper[j]));
        cJSON_AddItemToObject(o, "rest", num(p->rest[j]));
        cJSON_AddItemToArray(js, o);
    }
    *text = cJSON_Print(r);
    cJSON_Delete(r);
    if (!*text)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "hands_arm_params_to_json: out of memory");
    return HANDS_OK;
}

hands_status hands_arm_params_load(const char *path, hands_arm_params *p, hands_error *err)
{
    if (!path || !p)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_params_load: NULL argument");
    char *text;
    size_t n;
    hands_status st = hands_file_read(path, MAX_FILE, &text, &n, err);
    if (st != HANDS_OK)
        return st;
    st = hands_arm_params_from_json(text, path, p, err);
    free(text);
    return st;
}

hands_status hands_arm_params_save(const char *path, const hands_arm_params *p, hands_error *err)
{
    if (!path || !p)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_params_save: NULL argument");
    char *text;
    hands_status st = hands_arm_params_to_json(p, &text, err);
    if (st != HANDS_OK)
        return st;
    size_t n = strlen(text);
    text[n] = '\n'; /* overwrites the NUL: the buffer is written by length */
    st = hands_file_write_atomic(path, text, n + 1, err);
    free(text);
    return st;
}
