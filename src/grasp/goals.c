#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/json_read.h"
#include "hands/goal.h"

extern const unsigned char hands__goals_json[];
extern const size_t hands__goals_json_size;

/* In the order of hands_grasp_mode. */
static const char *const mode_names[HANDS_GRASP_MODE_COUNT + 1] = {"auto", "lateral", "palmar", "power", NULL};
static const char *const tag_names[] = {"top", "bottom", "side", "ends", NULL};
static const char *const region_names[] = {"any", "middle", "end", NULL};

const char *hands_grasp_mode_name(hands_grasp_mode mode)
{
    return (int)mode >= 0 && mode < HANDS_GRASP_MODE_COUNT ? mode_names[mode] : "unknown";
}

bool hands_grasp_mode_parse(const char *name, hands_grasp_mode *mode)
{
    for (int i = 0; name && mode_names[i]; i++)
        if (!strcmp(name, mode_names[i])) {
            *mode = (hands_grasp_mode)i;
            return true;
        }
    return false;
}

const char *hands_surface_tag_name(hands_surface_tag tag)
{
    for (int i = 0; tag_names[i]; i++)
        if ((unsigned)tag == 1u << i)
            return tag_names[i];
    return NULL;
}

/* An array of tag names -> bit set. */
static int read_tags(jr_ctx *c, const cJSON *obj, const char *path, const char *key, unsigned *out)
{
    const cJSON *arr;
    int r = jr_array(c, obj, path, key, false, &arr);
    if (r <= 0)
        return r;
    char here[128];
    jr_path_key(here, sizeof here, path, key);
    unsigned bits = 0;
    for (int i = 0; i < cJSON_GetArraySize(arr); i++) {
        const cJSON *it = cJSON_GetArrayItem(arr, i);
        char at[160];
        jr_path_index(at, sizeof at, here, i);
        int k = -1;
        for (int t = 0; cJSON_IsString(it) && tag_names[t]; t++)
            if (!strcmp(it->valuestring, tag_names[t]))
                k = t;
        if (k < 0)
            return jr_fail(c, HANDS_ERR_SCHEMA, at, NULL, "expected one of: top, bottom, side, ends");
        bits |= 1u << k;
    }
    *out = bits;
    return 1;
}

static int read_modes(jr_ctx *c, const cJSON *g, const char *path, hands_goal *goal)
{
    const cJSON *arr;
    if (jr_array(c, g, path, "modes", true, &arr) < 0)
        return -1;
    int n = cJSON_GetArraySize(arr);
    if (n < 1 || n > HANDS_GOAL_MAX_MODES)
        return jr_fail(c, HANDS_ERR_SCHEMA, path, "modes", "expected one to %d of: lateral, palmar, power",
                       HANDS_GOAL_MAX_MODES);
    char here[128];
    jr_path_key(here, sizeof here, path, "modes");
    for (int i = 0; i < n; i++) {
        const cJSON *it = cJSON_GetArrayItem(arr, i);
        hands_grasp_mode m;
        char at[160];
        jr_path_index(at, sizeof at, here, i);
        if (!cJSON_IsString(it) || !hands_grasp_mode_parse(it->valuestring, &m) || m == HANDS_GRASP_MODE_AUTO)
            return jr_fail(c, HANDS_ERR_SCHEMA, at, NULL, "expected lateral, palmar or power");
        for (int k = 0; k < i; k++)
            if (goal->modes[k] == m)
                return jr_fail(c, HANDS_ERR_SCHEMA, at, NULL, "'%s' is listed twice", it->valuestring);
        goal->modes[i] = m;
    }
    goal->mode_count = n;
    return 1;
}

static int read_goal(jr_ctx *c, const cJSON *g, const char *path, hands_goal *goal)
{
    static const char *const keys[] = {"name", "description", "modes", "keep_free", "touch",
                                       "along_axis", "power", NULL};
    memset(goal, 0, sizeof *goal);
    if (!cJSON_IsObject(g))
        return jr_fail(c, HANDS_ERR_SCHEMA, path, NULL, "expected an object");
    jr_known_keys(c, g, path, keys);
    jr_string(c, g, path, "name", true, goal->name, sizeof goal->name);
    if (jr_ok(c) && !goal->name[0])
        return jr_fail(c, HANDS_ERR_SCHEMA, path, "name", "must not be empty");
    jr_string(c, g, path, "description", false, goal->description, sizeof goal->description);
    read_modes(c, g, path, goal);
    read_tags(c, g, path, "keep_free", &goal->keep_free);
    read_tags(c, g, path, "touch", &goal->touch);
    int region = 0;
    jr_enum(c, g, path, "along_axis", false, region_names, &region);
    goal->along_axis = (hands_axis_region)region;
    /* power: derived from the modes; an explicit "power" must say the same */
    bool power = false;
    int has_power = jr_bool(c, g, path, "power", false, &power);
    goal->power = jr_ok(c) && hands_goal_allows_mode(goal, HANDS_GRASP_MODE_POWER);
    if (has_power > 0 && power != goal->power)
        return jr_fail(c, HANDS_ERR_SCHEMA, path, "power", "%s, but \"power\" is %samong the modes", power ? "true" : "false",
                       goal->power ? "" : "not ");
    if (jr_ok(c) && (goal->keep_free & goal->touch))
        return jr_fail(c, HANDS_ERR_SCHEMA, path, "touch", "names a surface that keep_free forbids");
    return jr_ok(c) ? 1 : -1;
}

static int find_index(const hands_goal_base *base, const char *name)
{
    for (int i = 0; i < base->count; i++)
        if (!strcmp(base->goals[i].name, name))
            return i;
    return -1;
}

hands_status hands_goal_base_parse(hands_goal_base *base, const char *text, size_t len,
                                   const char *name, hands_error *err)
{
    jr_ctx c;
    jr_init(&c, name, err);
    cJSON *root = jr_parse(&c, text, len);
    if (!root)
        return c.status;
    static const char *const keys[] = {"schema", "version", "goals", NULL};
    const cJSON *goals = NULL;
    jr_known_keys(&c, root, "", keys);
    jr_schema(&c, root, "hands.goals", 1, NULL);
    jr_array(&c, root, "", "goals", true, &goals);
    /* read into a copy so that base is untouched on error */
    hands_goal_base next = *base;
    for (int i = 0; jr_ok(&c) && i < cJSON_GetArraySize(goals); i++) {
        char at[64];
        jr_path_index(at, sizeof at, "goals", i);
        hands_goal g;
        if (read_goal(&c, cJSON_GetArrayItem(goals, i), at, &g) < 0)
            break;
        int k = find_index(&next, g.name);
        if (k < 0 && next.count == HANDS_GOAL_MAX) {
            jr_fail(&c, HANDS_ERR_LIMIT, at, NULL, "more than %d goals", HANDS_GOAL_MAX);
            break;
        }
        next.goals[k < 0 ? next.count++ : k] = g;
    }
    cJSON_Delete(root);
    if (jr_ok(&c))
        *base = next;
    return c.status;
}

hands_status hands_goal_base_builtin(hands_goal_base *base, hands_error *err)
{
    base->count = 0;
    return hands_goal_base_parse(base, (const char *)hands__goals_json, hands__goals_json_size,
                                 "built-in goals", err);
}

hands_status hands_goal_base_load(hands_goal_base *base, const char *path, hands_error *err)
{
    char *text;
    size_t len;
    hands_status s = hands_file_read(path, 1 << 20, &text, &len, err);
    if (s != HANDS_OK)
        return s;
    s = hands_goal_base_parse(base, text, len, path, err);
    free(text);
    return s;
}

const hands_goal *hands_goal_find(const hands_goal_base *base, const char *name)
{
    int k = name ? find_index(base, name) : -1;
    return k < 0 ? NULL : &base->goals[k];
}

bool hands_goal_allows_mode(const hands_goal *goal, hands_grasp_mode mode)
{
    for (int i = 0; i < goal->mode_count; i++)
        if (goal->modes[i] == mode)
            return true;
    return false;
}
