/* The simulation tests' block grasp (block_grasp.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "block_grasp.h"

#include "core/vecmath.h"
#include "hands/pose.h"
#include "hands/primitive.h"

#define HALF TEST_BLOCK_HALF

/* Where each digit presses on the block: the fingers on its distal face (+x), spread across it,
 * the short ring and little fingers higher up; the thumb on its proximal face (-x). Found by a
 * search over centres for which every digit's closest link touches the middle of its face. */
const hands_vec3 test_block_centre = {0.085, -0.010, -0.060};
static const double spread_y[HANDS_FINGER_COUNT] = {0, 0.018, 0.006, -0.006, -0.018};
static const double raise_z[HANDS_FINGER_COUNT] = {0, 0, 0, 0.006, 0.014};

/* The least distance from digit f's links (palm frame) to the box there, and its witness point
 * on the box. */
static double digit_gap(const hands_body *b, hands_finger f, const hands_shape *box, hands_vec3 *on_box)
{
    double best = INFINITY;
    for (int i = 0; i < b->count; i++) {
        if (b->part[i].kind != HANDS_BODY_LINK || b->part[i].digit != (int)f)
            continue;
        hands_convex_result r;
        assert_int_equal(hands_convex_query(&b->part[i].shape, box, NULL, &r, NULL), HANDS_OK);
        if (r.distance < best)
            best = r.distance, *on_box = r.point_b;
    }
    return best;
}

/* Puts digit f's pad on its face: IK toward the face point, then the target moved along the
 * face normal until the digit's nearest link is 0.1 mm into the block. */
static void place_on_face(const hands_hand_model *h, hands_finger f, const hands_shape *box, hands_hand_state *st)
{
    const hands_vec3 c = test_block_centre;
    const hands_hand_spec *sp = hands_hand_model_spec(h);
    double n = f == HANDS_THUMB ? -1 : 1, r = sp->digit[f].radius[f == HANDS_THUMB ? 4 : 3];
    hands_vec3 t = {c.x + n * (HALF + r), c.y + spread_y[f], c.z + raise_z[f]}, at = {0, 0, 0};
    double gap = INFINITY;
    for (int it = 0; it < 30 && !(gap > -3e-4 && gap < 1e-4); it++) {
        assert_int_equal(hands_pose_place_digit(h, f, t, st, NULL, NULL), HANDS_OK);
        hands_body b;
        assert_int_equal(hands_body_of_hand(h, st, NULL, &b, NULL), HANDS_OK);
        gap = digit_gap(&b, f, box, &at);
        t.x += n * (-1e-4 - gap);
    }
    /* touching the middle of the intended face, not an edge or another face */
    assert_true(gap > -4e-4 && gap < 2e-4);
    assert_near(at.x, c.x + n * HALF, 2e-4);
    assert_true(fabs(at.y - c.y) < HALF - 0.002 && fabs(at.z - c.z) < HALF - 0.002);
}

hands_mesh *test_block_at(hands_transform palm, hands_vec3 c)
{
    hands_primitive p = {HANDS_PRIMITIVE_BLOCK, {2 * HALF, 2 * HALF, 2 * HALF},
                         xform_mul(palm, (hands_transform){{1, 0, 0, 0}, c})};
    hands_mesh *m = NULL;
    assert_int_equal(hands_primitive_mesh(&p, 8, &m, NULL), HANDS_OK);
    return m;
}

static void block_grasp_make(test_block_grasp *g)
{
    memset(g, 0, sizeof *g);
    g->hand = test_hand_model(HANDS_RIGHT);
    double a = 30 * 3.14159265358979323846 / 180;
    g->palm = (hands_transform){{cos(a / 2), 0, 0, sin(a / 2)}, {0.1, 0.2, 0.3}};
    hands_shape local =
        hands_shape_box((hands_vec3){HALF, HALF, HALF}, (hands_transform){{1, 0, 0, 0}, test_block_centre});
    hands_hand_state_rest(g->hand, &g->grasp);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        place_on_face(g->hand, (hands_finger)f, &local, &g->grasp);
    hands_hand_state_rest(g->hand, &g->one_side);
    memcpy(&g->one_side.q[HANDS_THUMB_DOF], &g->grasp.q[HANDS_THUMB_DOF],
           sizeof(double) * (HANDS_HAND_DOF - HANDS_THUMB_DOF));
    g->box = hands_shape_box((hands_vec3){HALF, HALF, HALF}, xform_mul(g->palm, local.pose)); /* turns with the palm */
    g->block = test_block_at(g->palm, test_block_centre);
    assert_int_equal(hands_bvh_build(g->block, NULL, &g->tree, NULL), HANDS_OK);
}

static void block_grasp_free(test_block_grasp *g)
{
    hands_bvh_destroy(g->tree);
    hands_mesh_destroy(g->block);
    hands_hand_model_destroy(g->hand);
}

int test_block_grasp_setup(void **state)
{
    test_block_grasp *g = calloc(1, sizeof *g);
    assert_non_null(g);
    block_grasp_make(g);
    *state = g;
    return 0;
}

int test_block_grasp_teardown(void **state)
{
    block_grasp_free(*state);
    free(*state);
    return 0;
}
