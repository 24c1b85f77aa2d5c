#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hands/hand.h"
#include "hands/scene.h"

static hands_status parse(const char *text, hands_scene *s, hands_error *e)
{
    return hands_scene_parse(text, strlen(text), "scene.json", "/data/scenes", s, e);
}

#define HEAD "{\"schema\": \"hands.scene\", \"version\": 1, "

static void test_minimal_scene_gets_defaults(void **state)
{
    (void)state;
    hands_scene s;
    hands_error e;
    assert_int_equal(parse(HEAD "\"target\": {\"mesh\": \"mug.obj\", \"units\": \"cm\", \"up\": \"y\"}}", &s, &e), HANDS_OK);
    assert_true(s.target.is_mesh);
    assert_string_equal(s.target.mesh_path, "/data/scenes/mug.obj");
    assert_int_equal(s.target.units, HANDS_UNIT_CM);
    assert_near(hands_length_unit_metres(s.target.units), 0.01, 0);
    assert_true(s.target.y_up);
    assert_false(s.target.has_pose);
    assert_true(s.target.fit_size == 0);
    /* the default table: its top at z = 0, its near edge 18 cm before the default shoulder */
    assert_int_equal(s.support.kind, HANDS_SUPPORT_BOX);
    assert_near(hands_scene_support_top(&s.support), 0, 1e-15);
    assert_near(s.support.box.pose.pos.x - 0.5 * s.support.box.dims[0], -0.12, 1e-15);
    assert_near(hands_arm_default_shoulder(HANDS_ARM_RIGHT).pos.x + 0.18, -0.12, 1e-12);
    assert_string_equal(s.task.goal, "pick");
    assert_int_equal(s.task.mode, HANDS_GRASP_MODE_AUTO);
    assert_int_equal(s.task.structure, HANDS_STRUCTURE_AUTO);
    assert_int_equal(s.task.candidate, -1);
    assert_near(s.hand.length, 0.19, 0);
    assert_false(s.hand.left);
}

static void test_full_scene(void **state)
{
    (void)state;
    const char *text = HEAD
        "\"target\": {\"name\": \"glass\", \"primitive\": {\"type\": \"cylinder\", \"attributes\": {\"r\": 0.035, \"h\": 0.12}},"
        "  \"pose\": {\"position\": [0.1, 0, 0.06], \"orientation\": [2, 0, 0, 0]}, \"mass\": 0.25, \"friction\": 0.8,"
        "  \"classify\": {\"type\": \"cone\"}},"
        "\"obstacles\": [{\"mesh\": \"/abs/box.stl\", \"units\": \"mm\", \"pose\": {\"position\": [0.3, 0, 0]}}],"
        "\"support\": {\"type\": \"box\", \"attributes\": {\"dx\": 1.2, \"dy\": 0.8, \"dz\": 0.04}, \"pose\": {\"position\": [0, 0, -0.02]}},"
        "\"arm\": {\"stature\": 1.6, \"start\": [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]},"
        "\"hand\": {\"length\": 0.17, \"side\": \"left\", \"start\": \"flat\"},"
        "\"task\": {\"goal\": \"drink\", \"grasp_mode\": \"palmar\", \"hand_structure\": \"three-TIM\", \"candidate\": 3}}";
    hands_scene s;
    hands_error e;
    assert_int_equal(parse(text, &s, &e), HANDS_OK);
    assert_false(s.target.is_mesh);
    assert_int_equal(s.target.primitive.type, HANDS_PRIMITIVE_CYLINDER);
    assert_near(s.target.primitive.dims[0], 0.035, 0);
    assert_near(s.target.primitive.pose.pos.z, 0.06, 0);
    assert_near(s.target.primitive.pose.rot.w, 1, 1e-15); /* normalized */
    assert_true(s.classify.force_type);
    assert_int_equal(s.classify.type, HANDS_PRIMITIVE_CONE);
    assert_false(s.classify.force_pose);
    assert_int_equal(s.obstacle_count, 1);
    assert_string_equal(s.obstacles[0].mesh_path, "/abs/box.stl");
    assert_int_equal(s.support.kind, HANDS_SUPPORT_BOX);
    assert_near(s.support.box.dims[2], 0.04, 0);
    assert_true(s.arm.has_start);
    assert_near(s.arm.start[6], 0.6, 0);
    assert_true(s.hand.left);
    assert_string_equal(s.hand.start_posture, "flat");
    assert_int_equal(s.task.mode, HANDS_GRASP_MODE_PALMAR);
    assert_int_equal(s.task.structure, HANDS_STRUCTURE_THREE_TIM);
    assert_int_equal(s.task.candidate, 3);
}

/* One case per kind of error: the message names the JSON path, and the scene is left at defaults. */
static void test_bad_scenes(void **state)
{
    (void)state;
    struct {
        const char *text, *expect;
        hands_status code;
    } cases[] = {
        {HEAD "\"target\": {\"mesh\": \"m.obj\", \"pose\": {\"position\": [0, 0, \"x\"]}}}",
         "scene.json: target.pose.position[2]: expected a number", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\", \"pose\": {\"position\": [0, 0]}}}",
         "target.pose.position: expected an array of 3 numbers", HANDS_ERR_SCHEMA},
        {HEAD "\"hand\": {}}", "target: missing", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\", \"colour\": \"red\"}}", "target.colour: unknown key", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"lighting\": 1}", "lighting: unknown key", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\", \"primitive\": {\"type\": \"sphere\", \"attributes\": {\"r\": 1}}}}",
         "target: give exactly one of", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {}}", "target: give exactly one of", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\", \"units\": \"furlong\"}}", "target.units: 'furlong' is not one of: m, cm, mm, in",
         HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\", \"fit_size\": -1}}", "target.fit_size", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"primitive\": {\"type\": \"sphere\", \"attributes\": {\"r\": 0.1}}, \"fit_size\": 0.1}}",
         "target.fit_size: fits a mesh file", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"length\": 2}}", "scene.json: hand.length: 2 m is outside",
         HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"length\": \"long\"}}", "hand.length: expected a number",
         HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"task\": {\"grasp_mode\": \"sideways\"}}",
         "task.grasp_mode: 'sideways' is not one of: auto, lateral, palmar, power", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"task\": {\"grasp_mode\": 1}}", "task.grasp_mode: expected a string",
         HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"task\": {\"goal\": \"juggle\"}}",
         "task.goal: 'juggle' is not a goal", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"task\": {\"hand_structure\": \"pinch-IM\"}}",
         "task.hand_structure: 'pinch-IM' is not auto", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"task\": {\"candidate\": -2}}", "task.candidate: expected an integer",
         HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"primitive\": {\"type\": \"torus\", \"attributes\": {\"R\": 0.01, \"r\": 0.02}}}}",
         "target.primitive.attributes.R: must exceed r", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"primitive\": {\"type\": \"block\", \"attributes\": {\"dx\": 0.1, \"dy\": 0.1}}}}",
         "target.primitive.attributes.dz: missing", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\", \"pose\": {\"orientation\": [0, 0, 0, 0]}}}",
         "target.pose.orientation: a zero quaternion", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"arm\": {\"start\": [0, 1]}}", "arm.start: expected an array of 7", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\", \"classify\": {\"attributes\": {\"r\": 1}}}}",
         "target.classify.attributes: needs \"type\"", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"support\": {\"type\": \"hammock\"}}", "support.type: 'hammock'", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"obstacles\": [{\"primitive\": {\"type\": \"sphere\"}}]}",
         "obstacles[0].primitive.attributes: missing", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.scene\", \"version\": 9, \"target\": {\"mesh\": \"m.obj\"}}", "version 9 was written by a newer",
         HANDS_ERR_VERSION},
        {"{\"schema\": \"hands.posture-library\", \"version\": 1}", "schema: expected \"hands.scene\"", HANDS_ERR_SCHEMA},
        {HEAD "\"target\": {\"mesh\": \"m.obj\"", "not valid JSON", HANDS_ERR_PARSE},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hands_scene s, defaults;
        hands_error e;
        hands_status got = parse(cases[i].text, &s, &e);
        if (got != cases[i].code || !strstr(e.message, cases[i].expect))
            fail_msg("case %zu: got %s '%s', want '%s'", i, hands_status_name(got), e.message, cases[i].expect);
        hands_scene_defaults(&defaults);
        assert_memory_equal(&s, &defaults, sizeof s);
    }
}

/* Every grasp mode name reads, power included, and saves back. */
static void test_grasp_modes(void **state)
{
    (void)state;
    const char *names[] = {"auto", "lateral", "palmar", "power"};
    const hands_grasp_mode want[] = {HANDS_GRASP_MODE_AUTO, HANDS_GRASP_MODE_LATERAL, HANDS_GRASP_MODE_PALMAR,
                                     HANDS_GRASP_MODE_POWER};
    for (int i = 0; i < 4; i++) {
        char text[256];
        snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"task\": {\"goal\": \"pound\", \"grasp_mode\": \"%s\"}}",
                 names[i]);
        hands_scene s, back;
        hands_error e;
        if (parse(text, &s, &e) != HANDS_OK)
            fail_msg("%s: %s", names[i], e.message);
        assert_int_equal(s.task.mode, want[i]);
        char *json = hands_scene_to_json(&s);
        assert_non_null(strstr(json, names[i]));
        assert_int_equal(hands_scene_parse(json, strlen(json), "saved.json", NULL, &back, &e), HANDS_OK);
        assert_int_equal(back.task.mode, want[i]);
        free(json);
    }
}

/* Writes text as dir/name and loads it as a scene. */
static hands_status load_text(const char *dir, const char *name, const char *text, hands_scene *s, hands_error *e)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    assert_int_equal(hands_file_write_atomic(path, text, strlen(text), NULL), HANDS_OK);
    hands_status st = hands_scene_load(path, s, e);
    remove(path);
    return st;
}

/* The scene accepts exactly the hand sizes the hand model accepts (hand.h: length 0.12 .. 0.25
 * m, breadth 0.05 .. 0.13 m and 0.3 .. 0.65 x the length), and the error names the JSON path. */
static void test_hand_size_follows_the_hand_model(void **state)
{
    (void)state;
    hands_scene s;
    hands_error e;
    /* a scene file with a 28 cm hand: the scene used to take it (0.10 .. 0.30), the model not */
    assert_int_equal(load_text(test_temp_dir(), "big-hand.json", HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"length\": 0.28}}", &s, &e),
                     HANDS_ERR_SCHEMA);
    assert_non_null(strstr(e.message, "big-hand.json: hand.length: 0.28 m"));
    assert_non_null(strstr(e.message, "0.25"));
    assert_null(strstr(e.message, "hand_length")); /* the model's field name is replaced by the path */
    hands_scene defaults;
    hands_scene_defaults(&defaults);
    assert_memory_equal(&s, &defaults, sizeof s);
    struct {
        double length, breadth;
        const char *expect; /* NULL: valid */
    } cases[] = {
        {0.11, 0.05, "hand.length: 0.11 m"},    /* under 0.12 */
        {0.255, 0.11, "hand.length: 0.255 m"},  /* over 0.25 */
        {0.12, 0.05, NULL},                     /* both at their lower ends, ratio 0.42 */
        {0.25, 0.13, NULL},                     /* both at their upper ends, ratio 0.52 */
        {0.20, 0.135, "hand.breadth: 0.135 m"}, /* over 0.13 */
        {0.20, 0.055, "hand.breadth: 0.055 m"}, /* ratio 0.275 < 0.3 */
        {0.13, 0.086, "hand.breadth: 0.086 m"}, /* ratio 0.66 > 0.65 */
        {0.30, 0.20, "hand.length: 0.3 m"},     /* both wrong: the length is named */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[256];
        snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"length\": %g, \"breadth\": %g}}",
                 cases[i].length, cases[i].breadth);
        hands_status st = parse(text, &s, &e);
        if (!cases[i].expect) {
            if (st != HANDS_OK)
                fail_msg("case %zu: %s", i, e.message);
            assert_near(s.hand.length, cases[i].length, 0);
            assert_near(s.hand.breadth, cases[i].breadth, 0);
            /* and the model builds at that size */
            hands_hand_model *m = NULL;
            assert_int_equal(hands_scene_hand_model_create(&s, &m, NULL), HANDS_OK);
            hands_hand_model_destroy(m);
        } else if (st != HANDS_ERR_SCHEMA || !strstr(e.message, cases[i].expect)) {
            fail_msg("case %zu: got %s '%s', want '%s'", i, hands_status_name(st), e.message, cases[i].expect);
        }
    }
}

/* A hand model file is the source of the hand's size and side: the scene takes them from it,
 * and a length, breadth or side of its own that disagrees is an error naming that key. */
static void test_hand_model_file_is_the_source(void **state)
{
    (void)state;
    const char *dir = test_temp_dir();
    char model[600], text[1600];
    snprintf(model, sizeof model, "%s/hand-21.json", dir);
    hands_hand_params hp = hands_hand_params_defaults();
    hp.hand_length = 0.21, hp.hand_breadth = 0.09, hp.side = HANDS_LEFT;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create(&hp, &m, NULL), HANDS_OK);
    assert_int_equal(hands_hand_model_save(m, model, NULL), HANDS_OK);
    hands_hand_model_destroy(m);
    hands_scene s;
    hands_error e;
    snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"model\": \"hand-21.json\"}}");
    if (load_text(dir, "s.json", text, &s, &e) != HANDS_OK)
        fail_msg("%s", e.message);
    assert_near(s.hand.length, 0.21, 0);
    assert_near(s.hand.breadth, 0.09, 0);
    assert_true(s.hand.left);
    /* agreeing values are fine */
    snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"model\": \"hand-21.json\", \"length\": 0.21, \"side\": \"left\"}}");
    assert_int_equal(load_text(dir, "s.json", text, &s, &e), HANDS_OK);
    struct {
        const char *extra, *expect;
    } bad[] = {
        {"\"length\": 0.19", "s.json: hand.length: 0.19 m, but the hand model"},
        {"\"breadth\": 0.085", "s.json: hand.breadth: 0.085 m, but the hand model"},
        {"\"side\": \"right\"", "s.json: hand.side: right, but the hand model"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"model\": \"hand-21.json\", %s}}", bad[i].extra);
        if (load_text(dir, "s.json", text, &s, &e) != HANDS_ERR_SCHEMA || !strstr(e.message, bad[i].expect))
            fail_msg("case %zu: '%s', want '%s'", i, e.message, bad[i].expect);
        assert_non_null(strstr(e.message, "hand-21.json"));
    }
    /* a missing model file: named, with the path of the key */
    snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"model\": \"nowhere.json\"}}");
    assert_int_equal(load_text(dir, "s.json", text, &s, &e), HANDS_ERR_IO);
    assert_non_null(strstr(e.message, "s.json: hand.model: "));
    assert_non_null(strstr(e.message, "nowhere.json"));
    remove(model);
}

static void test_too_many_obstacles(void **state)
{
    (void)state;
    char text[8192];
    int n = snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"obstacles\": [");
    for (int i = 0; i <= HANDS_SCENE_MAX_OBSTACLES; i++)
        n += snprintf(text + n, sizeof text - (size_t)n, "%s{\"mesh\": \"o.obj\"}", i ? "," : "");
    snprintf(text + n, sizeof text - (size_t)n, "]}");
    hands_scene s;
    hands_error e;
    assert_int_equal(parse(text, &s, &e), HANDS_ERR_LIMIT);
    assert_non_null(strstr(e.message, "obstacles: more than"));
}

static void test_save_load_round_trip(void **state)
{
    (void)state;
    hands_scene s;
    hands_scene_defaults(&s);
    s.target.is_mesh = true;
    strcpy(s.target.mesh_path, "/objects/mug.obj");
    s.target.units = HANDS_UNIT_CM;
    s.target.y_up = true;
    s.target.fit_size = 0.12;
    s.target.has_pose = true;
    s.target.pose.pos.x = 0.25;
    s.classify.force_type = true;
    s.classify.type = HANDS_PRIMITIVE_TORUS;
    s.classify.force_dims = true;
    s.classify.dims[0] = 0.03;
    s.classify.dims[1] = 0.01;
    s.obstacle_count = 1;
    hands_scene_object_defaults(&s.obstacles[0]);
    strcpy(s.obstacles[0].name, "box");
    s.obstacles[0].primitive.type = HANDS_PRIMITIVE_BLOCK;
    s.obstacles[0].primitive.dims[0] = s.obstacles[0].primitive.dims[1] = s.obstacles[0].primitive.dims[2] = 0.1;
    s.task.mode = HANDS_GRASP_MODE_LATERAL;
    strcpy(s.task.goal, "place");
    s.task.candidate = 5;
    const char *dir = test_temp_dir();
    char path[512];
    snprintf(path, sizeof path, "%s/scene.json", dir);
    assert_int_equal(hands_scene_save(&s, path, NULL), HANDS_OK);
    hands_scene back;
    hands_error e;
    if (hands_scene_load(path, &back, &e) != HANDS_OK)
        fail_msg("%s", e.message);
    assert_string_equal(back.target.mesh_path, "/objects/mug.obj");
    assert_int_equal(back.target.units, HANDS_UNIT_CM);
    assert_true(back.target.y_up);
    assert_near(back.target.fit_size, 0.12, 0);
    assert_near(back.target.pose.pos.x, 0.25, 0);
    assert_int_equal(back.classify.type, HANDS_PRIMITIVE_TORUS);
    assert_near(back.classify.dims[1], 0.01, 0);
    assert_int_equal(back.obstacle_count, 1);
    assert_near(back.obstacles[0].primitive.dims[2], 0.1, 0);
    assert_int_equal(back.task.mode, HANDS_GRASP_MODE_LATERAL);
    assert_string_equal(back.task.goal, "place");
    assert_int_equal(back.task.candidate, 5);
    remove(path);
}

static void test_load_resolves_relative_paths_and_missing_file(void **state)
{
    (void)state;
    const char *dir = test_temp_dir();
    char path[512];
    snprintf(path, sizeof path, "%s/s.json", dir);
    const char *text = HEAD "\"target\": {\"mesh\": \"objects/cup.stl\"}}";
    assert_int_equal(hands_file_write_atomic(path, text, strlen(text), NULL), HANDS_OK);
    hands_scene s;
    hands_error e;
    assert_int_equal(hands_scene_load(path, &s, &e), HANDS_OK);
    char want[600];
    snprintf(want, sizeof want, "%s/objects/cup.stl", dir);
    assert_string_equal(s.target.mesh_path, want);
    remove(path);
    assert_int_equal(hands_scene_load(path, &s, &e), HANDS_ERR_IO);
    assert_non_null(strstr(e.message, "s.json"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_minimal_scene_gets_defaults),
        cmocka_unit_test(test_full_scene),
        cmocka_unit_test(test_bad_scenes),
        cmocka_unit_test(test_grasp_modes),
        cmocka_unit_test(test_hand_size_follows_the_hand_model),
        cmocka_unit_test(test_hand_model_file_is_the_source),
        cmocka_unit_test(test_too_many_obstacles),
        cmocka_unit_test(test_save_load_round_trip),
        cmocka_unit_test(test_load_resolves_relative_paths_and_missing_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
