#include "testutil.h"

#include <stdio.h>
#include <string.h>

#include "hands/goal.h"

static void test_builtin_has_the_named_goals(void **state)
{
    (void)state;
    hands_goal_base kb;
    hands_error e;
    assert_int_equal(hands_goal_base_builtin(&kb, &e), HANDS_OK);
    const char *names[] = {"pick", "place", "drink", "pour", "hand-over", "pound", "pull"};
    for (int i = 0; i < 7; i++)
        assert_non_null(hands_goal_find(&kb, names[i]));
    /* the paper's glass: laterally to place it on a shelf, palmarly to drink */
    const hands_goal *place = hands_goal_find(&kb, "place"), *drink = hands_goal_find(&kb, "drink");
    assert_true(hands_goal_allows_mode(place, HANDS_GRASP_MODE_LATERAL));
    assert_false(hands_goal_allows_mode(place, HANDS_GRASP_MODE_PALMAR));
    assert_true(hands_goal_allows_mode(drink, HANDS_GRASP_MODE_PALMAR));
    assert_false(hands_goal_allows_mode(drink, HANDS_GRASP_MODE_LATERAL));
    assert_true(drink->keep_free & HANDS_SURFACE_TOP);
    /* the hammer: pounding holds the end, pulling chokes up */
    assert_int_equal(hands_goal_find(&kb, "pound")->along_axis, HANDS_AXIS_END);
    assert_int_equal(hands_goal_find(&kb, "pull")->along_axis, HANDS_AXIS_MIDDLE);
    /* the hammer wants a power grasp (paper 4.4.3), palmar if need be; the glass does not */
    const hands_goal *pound = hands_goal_find(&kb, "pound");
    assert_int_equal(pound->mode_count, 2);
    assert_int_equal(pound->modes[0], HANDS_GRASP_MODE_POWER);
    assert_int_equal(pound->modes[1], HANDS_GRASP_MODE_PALMAR);
    assert_true(pound->power);
    assert_true(hands_goal_find(&kb, "pull")->power);
    assert_false(drink->power);
    assert_false(hands_goal_allows_mode(drink, HANDS_GRASP_MODE_POWER));
    assert_null(hands_goal_find(&kb, "juggle"));
}

static hands_status parse(hands_goal_base *kb, const char *text, hands_error *e)
{
    return hands_goal_base_parse(kb, text, strlen(text), "my-goals.json", e);
}

static void test_user_goals_extend_and_replace(void **state)
{
    (void)state;
    hands_goal_base kb;
    hands_goal_base_builtin(&kb, NULL);
    int before = kb.count;
    const char *text = "{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": ["
                       "{\"name\": \"stir\", \"modes\": [\"lateral\"], \"touch\": [\"side\"]},"
                       "{\"name\": \"pick\", \"modes\": [\"lateral\"]}]}";
    hands_error e;
    assert_int_equal(parse(&kb, text, &e), HANDS_OK);
    assert_int_equal(kb.count, before + 1);
    assert_int_equal(hands_goal_find(&kb, "stir")->touch, HANDS_SURFACE_SIDE);
    assert_int_equal(hands_goal_find(&kb, "pick")->mode_count, 1);
}

/* A user goal may list all three modes, power among them; "power": true then agrees. */
static void test_power_mode_in_user_goals(void **state)
{
    (void)state;
    hands_goal_base kb;
    hands_goal_base_builtin(&kb, NULL);
    const char *text = "{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": ["
                       "{\"name\": \"lift-anvil\", \"modes\": [\"power\"], \"power\": true},"
                       "{\"name\": \"any\", \"modes\": [\"lateral\", \"power\", \"palmar\"]}]}";
    hands_error e;
    if (parse(&kb, text, &e) != HANDS_OK)
        fail_msg("%s", e.message);
    const hands_goal *anvil = hands_goal_find(&kb, "lift-anvil"), *any = hands_goal_find(&kb, "any");
    assert_int_equal(anvil->mode_count, 1);
    assert_int_equal(anvil->modes[0], HANDS_GRASP_MODE_POWER);
    assert_true(anvil->power);
    assert_int_equal(any->mode_count, 3);
    assert_int_equal(any->modes[1], HANDS_GRASP_MODE_POWER);
    assert_true(any->power); /* derived from the modes without the key */
    assert_true(hands_goal_allows_mode(any, HANDS_GRASP_MODE_LATERAL));
    assert_false(hands_goal_allows_mode(any, HANDS_GRASP_MODE_AUTO));
}

static void test_bad_goal_files_name_the_path(void **state)
{
    (void)state;
    struct {
        const char *text, *expect;
        hands_status code;
    } cases[] = {
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": [\"sideways\"]}]}",
         "goals[0].modes[0]: expected lateral, palmar or power", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": [\"auto\"]}]}",
         "goals[0].modes[0]: expected lateral, palmar or power", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": [\"power\", \"power\"]}]}",
         "goals[0].modes[1]: 'power' is listed twice", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": "
         "[\"power\", \"palmar\", \"lateral\", \"palmar\"]}]}",
         "goals[0].modes: expected one to 3 of: lateral, palmar, power", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": [\"palmar\"], \"power\": true}]}",
         "goals[0].power: true, but \"power\" is not among the modes", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": [\"power\"], \"power\": false}]}",
         "goals[0].power: false, but \"power\" is among the modes", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"modes\": [\"palmar\"]}]}",
         "goals[0].name: missing", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": [\"palmar\"], \"keep_free\": [\"lid\"]}]}",
         "goals[0].keep_free[0]: expected one of", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": [\"palmar\"], \"colour\": 1}]}",
         "goals[0].colour: unknown key", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [{\"name\": \"x\", \"modes\": [\"palmar\"], \"keep_free\": [\"top\"], \"touch\": [\"top\"]}]}",
         "goals[0].touch: names a surface that keep_free forbids", HANDS_ERR_SCHEMA},
        {"{\"schema\": \"hands.goals\", \"version\": 2, \"goals\": []}", "version", HANDS_ERR_VERSION},
        {"{\"schema\": \"hands.goals\", \"version\": 1, \"goals\": [", "not valid JSON", HANDS_ERR_PARSE},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hands_goal_base kb;
        hands_goal_base_builtin(&kb, NULL);
        hands_goal_base copy = kb;
        hands_error e;
        assert_int_equal(parse(&kb, cases[i].text, &e), cases[i].code);
        if (!strstr(e.message, cases[i].expect))
            fail_msg("case %zu: message '%s' lacks '%s'", i, e.message, cases[i].expect);
        assert_non_null(strstr(e.message, "my-goals.json"));
        assert_memory_equal(&kb, &copy, sizeof kb);
    }
}

static void test_load_missing_file(void **state)
{
    (void)state;
    hands_goal_base kb;
    hands_goal_base_builtin(&kb, NULL);
    hands_error e;
    assert_int_equal(hands_goal_base_load(&kb, "/nonexistent/goals.json", &e), HANDS_ERR_IO);
    assert_non_null(strstr(e.message, "/nonexistent/goals.json"));
}

static void test_mode_names(void **state)
{
    (void)state;
    hands_grasp_mode m;
    assert_true(hands_grasp_mode_parse("palmar", &m));
    assert_int_equal(m, HANDS_GRASP_MODE_PALMAR);
    assert_true(hands_grasp_mode_parse("power", &m));
    assert_int_equal(m, HANDS_GRASP_MODE_POWER);
    assert_string_equal(hands_grasp_mode_name(HANDS_GRASP_MODE_LATERAL), "lateral");
    assert_string_equal(hands_grasp_mode_name(HANDS_GRASP_MODE_POWER), "power");
    assert_string_equal(hands_grasp_mode_name(HANDS_GRASP_MODE_AUTO), "auto");
    /* the four names, each back to its own value */
    const char *names[] = {"auto", "lateral", "palmar", "power"};
    assert_int_equal(HANDS_GRASP_MODE_COUNT, 4);
    for (int i = 0; i < 4; i++) {
        assert_true(hands_grasp_mode_parse(names[i], &m));
        assert_int_equal(m, i);
        assert_string_equal(hands_grasp_mode_name((hands_grasp_mode)i), names[i]);
    }
    m = HANDS_GRASP_MODE_LATERAL;
    assert_false(hands_grasp_mode_parse("Power", &m));
    assert_false(hands_grasp_mode_parse("", &m));
    assert_false(hands_grasp_mode_parse(NULL, &m));
    assert_int_equal(m, HANDS_GRASP_MODE_LATERAL); /* untouched on failure */
    assert_string_equal(hands_grasp_mode_name(HANDS_GRASP_MODE_COUNT), "unknown");
    assert_string_equal(hands_grasp_mode_name((hands_grasp_mode)-1), "unknown");
    assert_string_equal(hands_surface_tag_name(HANDS_SURFACE_ENDS), "ends");
    assert_null(hands_surface_tag_name((hands_surface_tag)3));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtin_has_the_named_goals),
        cmocka_unit_test(test_user_goals_extend_and_replace),
        cmocka_unit_test(test_power_mode_in_user_goals),
        cmocka_unit_test(test_bad_goal_files_name_the_path),
        cmocka_unit_test(test_load_missing_file),
        cmocka_unit_test(test_mode_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
