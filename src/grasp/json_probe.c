/* The fuzzing probe for the JSON readers (see json_probe.h). */
#include "grasp/json_probe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hands/hands.h"
#include "pose/library_internal.h"

#define PROBE_NAME "probe"

#define PROBE_CHECK(cond)                                                                          \
    do {                                                                                           \
        if (!(cond))                                                                               \
            abort();                                                                               \
    } while (0)

static void check_failure(hands_status st, const hands_error *err)
{
    PROBE_CHECK(err->code == st && memchr(err->message, '\0', sizeof err->message) && err->message[0]);
}

static hands_status scene(const char *text, size_t len, hands_error *err)
{
    hands_scene s;
    hands_status st = hands_scene_parse(text, len, PROBE_NAME, NULL, &s, err);
    if (st != HANDS_OK)
        return st;
    char *again = hands_scene_to_json(&s);
    PROBE_CHECK(again != NULL);
    hands_scene t;
    PROBE_CHECK(hands_scene_parse(again, strlen(again), PROBE_NAME, NULL, &t, err) == HANDS_OK);
    free(again);
    return HANDS_OK;
}

static hands_status hand(const char *text, size_t len, hands_error *err)
{
    hands_hand_model *m = NULL;
    hands_status st = hands_hand_model_parse(text, len, &m, err);
    if (st != HANDS_OK) {
        PROBE_CHECK(m == NULL);
        return st;
    }
    char *again = NULL;
    PROBE_CHECK(hands_hand_model_to_json(m, &again, err) == HANDS_OK);
    hands_hand_model *n = NULL;
    PROBE_CHECK(hands_hand_model_parse(again, strlen(again), &n, err) == HANDS_OK);
    free(again);
    hands_hand_model_destroy(n);
    hands_hand_model_destroy(m);
    return HANDS_OK;
}

static hands_status arm(const char *text, hands_error *err)
{
    hands_arm_params p;
    hands_status st = hands_arm_params_from_json(text, PROBE_NAME, &p, err);
    if (st != HANDS_OK)
        return st;
    char *again = NULL;
    PROBE_CHECK(hands_arm_params_to_json(&p, &again, err) == HANDS_OK);
    hands_arm_params q;
    PROBE_CHECK(hands_arm_params_from_json(again, PROBE_NAME, &q, err) == HANDS_OK);
    free(again);
    hands_arm_model *m = NULL;
    st = hands_arm_model_create(&p, &m, err);
    PROBE_CHECK((st == HANDS_OK) == (m != NULL));
    hands_arm_model_destroy(m);
    return st;
}

static hands_status goals(const char *text, size_t len, hands_error *err)
{
    static hands_goal_base base; /* large: off the stack */
    PROBE_CHECK(hands_goal_base_builtin(&base, err) == HANDS_OK);
    int before = base.count;
    hands_status st = hands_goal_base_parse(&base, text, len, PROBE_NAME, err);
    PROBE_CHECK(st == HANDS_OK ? base.count >= before : base.count == before);
    return st;
}

static hands_status library(const char *text, size_t len, hands_error *err)
{
    hands_posture_library *lib = calloc(1, sizeof *lib), *again = calloc(1, sizeof *again);
    PROBE_CHECK(lib && again);
    lib->lock_fd = again->lock_fd = -1;
    hands_status st = library__parse(lib, text, len, PROBE_NAME, err);
    if (st == HANDS_OK) {
        char *json = library__to_json(lib);
        PROBE_CHECK(json != NULL);
        PROBE_CHECK(library__parse(again, json, strlen(json), PROBE_NAME, err) == HANDS_OK);
        PROBE_CHECK(again->count == lib->count);
        free(json);
    }
    hands_posture_library_close(again);
    hands_posture_library_close(lib);
    return st;
}

static hands_status rig(const char *data, size_t len, hands_error *err)
{
    hands_rig_joints j;
    hands_status st = hands_rig_parse(data, len, PROBE_NAME, &j, err);
    if (st != HANDS_OK)
        return st;
    PROBE_CHECK(j.side_hint == HANDS_RIG_SIDE_UNKNOWN || j.side_hint == HANDS_RIGHT || j.side_hint == HANDS_LEFT);
    for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
        PROBE_CHECK(j.present[k] == 1 || (k == HANDS_JOINT_COUNT - 1 && j.present[k] == 0));
        PROBE_CHECK(isfinite(j.position[k].x) && isfinite(j.position[k].y) && isfinite(j.position[k].z));
    }
    for (int side = 0; side < 2; side++) {
        hands_rig_joints p;
        hands_error e;
        hands_status ps = hands_rig_palm_frame(&j, (hands_side)side, &p, NULL, &e);
        if (ps != HANDS_OK) {
            check_failure(ps, &e);
            continue;
        }
        PROBE_CHECK(p.position[0].x == 0 && p.position[0].y == 0 && p.position[0].z == 0);
    }
    return HANDS_OK;
}

hands__json_reader hands__json_probe_reader(unsigned char first)
{
    int v = first >= '0' && first <= '9' ? first - '0' : first;
    return (hands__json_reader)(v % HANDS__JSON_READERS);
}

hands_status hands__json_probe(const unsigned char *data, size_t size)
{
    if (size == 0)
        return HANDS_ERR_PARSE;
    /* a NUL-terminated copy: hands_arm_params_from_json reads C strings */
    char *text = malloc(size);
    PROBE_CHECK(text != NULL);
    memcpy(text, data + 1, size - 1);
    text[size - 1] = '\0';
    size_t len = size - 1;
    hands_error err;
    memset(&err, 0, sizeof err);
    hands_status st = HANDS_ERR_PARSE;
    switch (hands__json_probe_reader(data[0])) {
    case HANDS__JSON_SCENE: st = scene(text, len, &err); break;
    case HANDS__JSON_HAND: st = hand(text, len, &err); break;
    case HANDS__JSON_ARM: st = arm(text, &err); break;
    case HANDS__JSON_GOALS: st = goals(text, len, &err); break;
    case HANDS__JSON_LIBRARY: st = library(text, len, &err); break;
    case HANDS__JSON_RIG: st = rig(text, len, &err); break;
    case HANDS__JSON_READERS: break;
    }
    if (st != HANDS_OK)
        check_failure(st, &err);
    free(text);
    return st;
}
