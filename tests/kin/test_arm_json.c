#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hands/arm.h"

static void assert_same(const hands_arm_params *a, const hands_arm_params *b)
{
    assert_int_equal(a->side, b->side);
    assert_true(a->stature == b->stature && a->upper_arm_length == b->upper_arm_length &&
                a->forearm_length == b->forearm_length && a->hand_length == b->hand_length);
    assert_true(a->shoulder.pos.x == b->shoulder.pos.x && a->shoulder.pos.y == b->shoulder.pos.y &&
                a->shoulder.pos.z == b->shoulder.pos.z);
    assert_true(a->shoulder.rot.w == b->shoulder.rot.w && a->shoulder.rot.x == b->shoulder.rot.x &&
                a->shoulder.rot.y == b->shoulder.rot.y && a->shoulder.rot.z == b->shoulder.rot.z);
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        assert_true(a->lower[j] == b->lower[j] && a->upper[j] == b->upper[j] && a->rest[j] == b->rest[j]);
}

static void test_round_trip_text_and_file(void **state)
{
    (void)state;
    hands_arm_params p = hands_arm_params_defaults(), q;
    p.side = HANDS_ARM_LEFT;
    p.stature = 1.6180339887498949;
    p.forearm_length = 0.2;
    p.shoulder.pos = (hands_vec3){-0.1, 0.123456789012345678, 1.0 / 3.0};
    p.shoulder.rot = (hands_quat){0.6, 0.8, 0, 0};
    p.rest[2] = 0.1 + 0.2; /* not a short decimal */
    char *text;
    assert_int_equal(hands_arm_params_to_json(&p, &text, NULL), HANDS_OK);
    assert_non_null(strstr(text, "\"schema\":\t\"hands.arm-model\""));
    assert_non_null(strstr(text, "\"forearm-pronation\""));
    assert_int_equal(hands_arm_params_from_json(text, NULL, &q, NULL), HANDS_OK);
    free(text);
    assert_same(&p, &q);

    const char *dir = test_temp_dir();
    char path[512];
    snprintf(path, sizeof path, "%s/arm.json", dir);
    assert_int_equal(hands_arm_params_save(path, &p, NULL), HANDS_OK);
    memset(&q, 0, sizeof q);
    assert_int_equal(hands_arm_params_load(path, &q, NULL), HANDS_OK);
    assert_same(&p, &q);
    remove(path);
    remove(dir);
}

/* Only schema and version are required; a left arm gets the left default shoulder. */
static void test_minimal_files(void **state)
{
    (void)state;
    hands_arm_params d = hands_arm_params_defaults(), q;
    assert_int_equal(hands_arm_params_from_json("{\"schema\": \"hands.arm-model\", \"version\": 1}", NULL, &q, NULL),
                     HANDS_OK);
    assert_same(&d, &q);
    const char *left = "{\"schema\": \"hands.arm-model\", \"version\": 1, \"side\": \"left\","
                       " \"joints\": [{\"name\": \"elbow-flexion\", \"upper\": 2.0}]}";
    assert_int_equal(hands_arm_params_from_json(left, NULL, &q, NULL), HANDS_OK);
    assert_int_equal(q.side, HANDS_ARM_LEFT);
    assert_near(q.shoulder.pos.y, 0.15, 0);
    assert_near(q.upper[HANDS_ARM_ELBOW_FLEXION], 2.0, 0);
    assert_near(q.lower[HANDS_ARM_ELBOW_FLEXION], d.lower[HANDS_ARM_ELBOW_FLEXION], 0);
}

static void expect(const char *text, hands_status code, const char *needle)
{
    hands_arm_params p = hands_arm_params_defaults(), before = p;
    hands_error e;
    assert_int_equal(hands_arm_params_from_json(text, "arm.json", &p, &e), code);
    if (!strstr(e.message, needle))
        fail_msg("message '%s' does not name '%s'", e.message, needle);
    assert_same(&p, &before); /* untouched on failure */
}

#define HEAD "{\"schema\": \"hands.arm-model\", \"version\": 1, "

static void test_bad_fields_are_named(void **state)
{
    (void)state;
    expect("not json", HANDS_ERR_PARSE, "arm.json");
    expect("[1, 2]", HANDS_ERR_PARSE, "not a JSON object");
    expect("{\"schema\": \"hands.hand-model\", \"version\": 1}", HANDS_ERR_SCHEMA, "\"schema\"");
    expect("{\"schema\": \"hands.arm-model\"}", HANDS_ERR_SCHEMA, "\"version\"");
    expect("{\"schema\": \"hands.arm-model\", \"version\": 1.5}", HANDS_ERR_SCHEMA, "\"version\"");
    expect("{\"schema\": \"hands.arm-model\", \"version\": 2}", HANDS_ERR_VERSION, "version 2");
    expect(HEAD "\"stature\": \"tall\"}", HANDS_ERR_SCHEMA, "\"stature\" must be a number");
    /* 1e999 parses to infinity (found by fuzz_json: written back it became null) */
    expect(HEAD "\"stature\": 1e999}", HANDS_ERR_SCHEMA, "\"stature\" must be a finite number");
    expect(HEAD "\"shoulder\": {\"position\": [1, -1e999, 3]}}", HANDS_ERR_SCHEMA, "entry 1 must be a finite number");
    expect(HEAD "\"side\": \"middle\"}", HANDS_ERR_SCHEMA, "\"side\"");
    expect(HEAD "\"elbow\": 1}", HANDS_ERR_SCHEMA, "\"elbow\" is not part");
    expect(HEAD "\"shoulder\": {\"position\": [1, 2]}}", HANDS_ERR_SCHEMA, "shoulder.position");
    expect(HEAD "\"shoulder\": {\"orientation\": [1, 0, 0, \"x\"]}}", HANDS_ERR_SCHEMA, "shoulder.orientation");
    expect(HEAD "\"shoulder\": {\"pos\": [1, 2, 3]}}", HANDS_ERR_SCHEMA, "shoulder.pos");
    expect(HEAD "\"joints\": {}}", HANDS_ERR_SCHEMA, "\"joints\"");
    expect(HEAD "\"joints\": [{\"name\": \"knee\"}]}", HANDS_ERR_SCHEMA, "joints[0].name");
    expect(HEAD "\"joints\": [{\"name\": \"wrist-flexion\"}, {\"name\": \"wrist-flexion\"}]}", HANDS_ERR_SCHEMA,
           "joints[1].name");
    expect(HEAD "\"joints\": [{\"name\": \"wrist-flexion\", \"lower\": \"a\"}]}", HANDS_ERR_SCHEMA,
           "joints[0].lower");
    expect(HEAD "\"joints\": [{\"name\": \"wrist-flexion\", \"min\": 0}]}", HANDS_ERR_SCHEMA, "joints[0].min");
    hands_arm_params p;
    hands_error e;
    assert_int_equal(hands_arm_params_load("/nonexistent/arm.json", &p, &e), HANDS_ERR_IO);
}

/* A well-formed file can still hold a bad model: creation names the field. */
static void test_file_values_still_validated(void **state)
{
    (void)state;
    hands_arm_params p;
    assert_int_equal(hands_arm_params_from_json(HEAD "\"stature\": 175}", NULL, &p, NULL), HANDS_OK);
    hands_arm_model *m;
    hands_error e;
    assert_int_equal(hands_arm_model_create(&p, &m, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "stature"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_text_and_file),
        cmocka_unit_test(test_minimal_files),
        cmocka_unit_test(test_bad_fields_are_named),
        cmocka_unit_test(test_file_values_still_validated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
