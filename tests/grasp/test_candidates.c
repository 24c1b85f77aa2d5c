/* Grasp candidates and the contact-surface tests (paper 4.4.1): a block within reach has exactly
 * 24 candidates (fig. 12: 3 face pairs x 2 thumb sides x 4 palm sides), each pair of opposite
 * faces in both thumb orders with four palm sides across the pinch line; beyond the arm's reach
 * all are rejected by the reach test; a block wider than the spread in one direction loses
 * exactly the 8 across that direction to the spread test; resting on the table it loses the 8
 * that use its bottom face to the free-surface test; a goal keeping the top free loses the same
 * pair to the goal test. Expected counts and numbers worked out from the block here. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "core/vecmath.h"
#include "hands/plan.h"

static hands_plan_part part;

static hands_environment gather(hands_vec3 dims, hands_vec3 at, const hands_scene_support *sup, hands_vec3 shoulder)
{
    hands_primitive b = {HANDS_PRIMITIVE_BLOCK, {dims.x, dims.y, dims.z}, xform_make(quat_identity(), at)};
    assert_int_equal(hands_plan_part_make("whole", &b, 0, at, true, sup, NULL, 0, shoulder, NULL, &part, NULL), HANDS_OK);
    return part.env;
}

static hands_status candidates(const hands_candidate_options *o, hands_candidate *c, int *n, hands_error *err)
{
    *n = 0;
    return hands_plan_candidates(&part, 0, o, c, HANDS_CANDIDATE_MAX, n, err);
}

static int count_rejected(const hands_candidate *c, int n, hands_plan_test t)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        k += c[i].status == HANDS_CANDIDATE_REJECTED && c[i].rejected_by == t;
    return k;
}

/* The surfaces' axis (0 x, 1 y, 2 z) of a block face named "+x" .. "-z". */
static int axis_of(const hands_environment *e, int s)
{
    return e->surfaces[s].name[1] - 'x';
}

static void test_block_within_reach(void **state)
{
    (void)state;
    hands_environment e = gather(v3_make(0.06, 0.05, 0.04), v3_make(0.4, 0, 0.3), NULL, v3_make(0, 0, 0.3));
    hands_candidate c[HANDS_CANDIDATE_MAX];
    int n = -1;
    hands_candidate_options o = {0.7, 0.09, NULL, NULL, NULL, 0, 0};
    assert_int_equal(candidates(&o, c, &n, NULL), HANDS_OK);
    assert_int_equal(n, 24);
    int seen[6][6][4];
    memset(seen, 0, sizeof seen);
    for (int i = 0; i < n; i++) {
        assert_int_equal(c[i].index, i);
        assert_int_equal(c[i].status, HANDS_CANDIDATE_FEASIBLE);
        assert_int_equal(c[i].rejected_by, HANDS_TEST_NONE);
        const hands_surface *t = &e.surfaces[c[i].thumb_surface], *f = &e.surfaces[c[i].finger_surface];
        /* opposite faces; the pinch line from the thumb's face into the block; the palm across it */
        assert_int_equal(axis_of(&e, c[i].thumb_surface), axis_of(&e, c[i].finger_surface));
        assert_true(t->name[0] != f->name[0]);
        assert_near(v3_dot(c[i].pinch, t->normal), -1, 1e-12);
        assert_near(v3_dot(c[i].palm, c[i].pinch), 0, 1e-12);
        assert_near(v3_norm(c[i].palm), 1, 1e-12);
        seen[c[i].thumb_surface][c[i].finger_surface][c[i].palm_side]++;
    }
    for (int s = 0; s < 6; s++)
        for (int k = 0; k < 4; k++)
            assert_int_equal(seen[s][e.surfaces[s].opposite][k], 1);
}

/* Beyond the arm's reach: every candidate rejected by test 1, with the distances it compared. */
static void test_beyond_reach(void **state)
{
    (void)state;
    gather(v3_make(0.06, 0.05, 0.04), v3_make(1.2, 0, 0.3), NULL, v3_make(0, 0, 0.3));
    hands_candidate c[HANDS_CANDIDATE_MAX];
    int n;
    hands_candidate_options o = {0.7, 0.09, NULL, NULL, NULL, 0, 0};
    assert_int_equal(candidates(&o, c, &n, NULL), HANDS_OK);
    assert_int_equal(count_rejected(c, n, HANDS_TEST_REACH), 24);
    for (int i = 0; i < n; i++) {
        /* the nearest face centre is 1.2 - 0.03 = 1.17 m away */
        assert_true(fmax(c[i].numbers[0], c[i].numbers[1]) >= 1.17 - 1e-12);
        assert_near(c[i].numbers[2], 0.7, 0);
    }
}

/* 12 cm along x with a 9 cm spread: the 8 candidates across x (thumb on +x or -x) are rejected
 * by test 2 with the face distance 0.12 m; the 16 others stay feasible. */
static void test_wider_than_spread(void **state)
{
    (void)state;
    hands_environment e = gather(v3_make(0.12, 0.05, 0.04), v3_make(0.4, 0, 0.3), NULL, v3_make(0, 0, 0.3));
    hands_candidate c[HANDS_CANDIDATE_MAX];
    int n;
    hands_candidate_options o = {0.7, 0.09, NULL, NULL, NULL, 0, 0};
    assert_int_equal(candidates(&o, c, &n, NULL), HANDS_OK);
    assert_int_equal(count_rejected(c, n, HANDS_TEST_SPREAD), 8);
    for (int i = 0; i < n; i++) {
        int across_x = axis_of(&e, c[i].thumb_surface) == 0;
        assert_int_equal(c[i].status == HANDS_CANDIDATE_REJECTED, across_x);
        if (across_x) {
            assert_near(c[i].numbers[0], 0.12, 1e-12);
            assert_near(c[i].numbers[1], 0.09, 0);
        }
    }
}

/* On the table: the bottom face is blocked by the support, so the 8 candidates of the z pair
 * are rejected by test 3; a goal that keeps the top free then rejects nothing more (the z pair
 * is gone already), and one that keeps the sides free rejects the 16 others by test 4. */
static void test_on_the_table_and_goal(void **state)
{
    (void)state;
    hands_scene_support table = {HANDS_SUPPORT_PLANE, 0.0, {HANDS_PRIMITIVE_BLOCK, {1, 1, 1}, {{1, 0, 0, 0}, {0, 0, 0}}}};
    hands_environment e = gather(v3_make(0.06, 0.05, 0.04), v3_make(0.4, 0, 0.02), &table, v3_make(0, 0, 0.3));
    hands_candidate c[HANDS_CANDIDATE_MAX];
    int n;
    hands_candidate_options o = {0.7, 0.09, NULL, NULL, NULL, 0, 0};
    assert_int_equal(candidates(&o, c, &n, NULL), HANDS_OK);
    assert_int_equal(count_rejected(c, n, HANDS_TEST_FREE), 8);
    for (int i = 0; i < n; i++)
        assert_int_equal(c[i].rejected_by == HANDS_TEST_FREE, axis_of(&e, c[i].thumb_surface) == 2);
    hands_goal g;
    memset(&g, 0, sizeof g);
    g.keep_free = HANDS_SURFACE_SIDE;
    hands_environment_apply_goal(&part.env, &g);
    assert_int_equal(candidates(&o, c, &n, NULL), HANDS_OK);
    assert_int_equal(count_rejected(c, n, HANDS_TEST_FREE), 8);
    assert_int_equal(count_rejected(c, n, HANDS_TEST_GOAL), 16);
}

static void test_bad_input(void **state)
{
    (void)state;
    gather(v3_make(0.06, 0.05, 0.04), v3_make(0.4, 0, 0.3), NULL, v3_make(0, 0, 0.3));
    hands_candidate c[HANDS_CANDIDATE_MAX];
    int n;
    hands_candidate_options bad = {0, 0.09, NULL, NULL, NULL, 0, 0};
    hands_error err;
    assert_int_equal(candidates(&bad, c, &n, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "reach"));
    bad.reach = 0.7, bad.max_spread = NAN;
    assert_int_equal(candidates(&bad, c, &n, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_plan_candidates(NULL, 0, &bad, c, HANDS_CANDIDATE_MAX, &n, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_string_equal(hands_plan_test_name(HANDS_TEST_SPREAD), "spread");
    assert_null(hands_plan_test_name(HANDS_TEST_COUNT));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_block_within_reach), cmocka_unit_test(test_beyond_reach),
        cmocka_unit_test(test_wider_than_spread),  cmocka_unit_test(test_on_the_table_and_goal),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
