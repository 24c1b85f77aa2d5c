/* The closing on a real mesh (motion.h, paper 4.6): a flat hand above a 4 cm box that lies under
 * its fingers; the fingers close toward the fist. Each finger stops where a link touches the
 * box's top (found to 0.5 mm: the link within 0.5 mm of the surface, and 0.1 rad further on
 * that link's joint it would be deeper than that), joints 0..i lock and the distal ones go on;
 * the thumb, not asked to close, keeps its angles; nothing deeper than 0.5 mm; no allocation.
 * Distances measured here with the mesh queries. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "core/vecmath.h"
#include "hands/motion.h"

typedef struct fixture {
    hands_hand_model *hand;
    hands_system_postures sys;
    hands_mesh *mesh;
    hands_bvh *bvh;
    hands_transform palm;
} fixture;

static fixture fx;

static int setup(void **state)
{
    (void)state;
    fx.hand = test_hand_model(HANDS_RIGHT);
    assert_int_equal(hands_system_postures_compute(fx.hand, &fx.sys, NULL), HANDS_OK);
    /* palm frame = world; the box under the proximal and middle phalanges, 6 mm below them */
    hands_primitive box = {HANDS_PRIMITIVE_BLOCK, {0.04, 0.08, 0.04}, xform_make(quat_identity(), v3_make(0.12, -0.01, -0.035))};
    assert_int_equal(hands_primitive_mesh(&box, 16, &fx.mesh, NULL), HANDS_OK);
    assert_int_equal(hands_bvh_build(fx.mesh, NULL, &fx.bvh, NULL), HANDS_OK);
    fx.palm = xform_make(quat_identity(), v3_make(0, 0, 0));
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    hands_bvh_destroy(fx.bvh);
    hands_mesh_destroy(fx.mesh);
    hands_hand_model_destroy(fx.hand);
    return 0;
}

static double link_distance(const hands_hand_state *s, int digit, int link)
{
    hands_body b;
    assert_int_equal(hands_body_of_hand(fx.hand, s, &fx.palm, &b, NULL), HANDS_OK);
    int k = hands_body_find(&b, HANDS_BODY_LINK, digit, link);
    assert_true(k >= 0);
    hands_capsule_result r;
    assert_int_equal(hands_mesh_capsule_query(fx.bvh, &b.part[k].capsule, &r, NULL), HANDS_OK);
    return r.distance;
}

static void test_fingers_close_on_the_box(void **state)
{
    (void)state;
    const hands_hand_state *flat = &fx.sys.posture[HANDS_POSTURE_FLAT], *fist = &fx.sys.posture[HANDS_POSTURE_FIST];
    static hands_close_result r;
    unsigned fingers = HANDS_FINGER_BIT_INDEX | HANDS_FINGER_BIT_MIDDLE | HANDS_FINGER_BIT_RING | HANDS_FINGER_BIT_LITTLE;
    assert_no_allocation(
        assert_int_equal(hands_close(fx.hand, &fx.sys, fx.bvh, &fx.palm, flat, fist, fingers, NULL, &r, NULL), HANDS_OK));
    assert_true(r.max_penetration <= 5e-4);
    assert_true(r.path_count >= 2 && r.steps >= 1);
    assert_memory_equal(r.state.q, flat->q, HANDS_THUMB_DOF * sizeof(double)); /* the thumb stays */
    int touched = 0;
    for (int f = HANDS_INDEX; f <= HANDS_LITTLE; f++) {
        /* the first link along the finger that touches: its joints no further than contact */
        int first = -1;
        for (int l = 1; l < HANDS_FINGER_DOF && first < 0; l++)
            if (link_distance(&r.state, f, l) <= 5e-4)
                first = l;
        if (first < 0) /* beside the box: closed to the fist */
            continue;
        touched++;
        assert_true(r.touching & (1u << f));
        assert_true(link_distance(&r.state, f, first) >= -5e-4);
        hands_hand_state more = r.state;
        more.q[hands_finger_offset((hands_finger)f) + first] += 0.1;
        assert_true(link_distance(&more, f, first) < -5e-4);
    }
    assert_true(touched >= 3);
    for (int i = 0; i < r.contact_count; i++) { /* each contact on the surface, normals outward */
        assert_true(r.contacts[i].depth <= 5e-4);
        assert_true(r.contacts[i].normal.z > 0.5); /* the box's top */
    }
}

static void test_bad_input(void **state)
{
    (void)state;
    static hands_close_result r;
    const hands_hand_state *flat = &fx.sys.posture[HANDS_POSTURE_FLAT];
    hands_close_options o = hands_close_options_defaults();
    o.step = 0;
    assert_int_equal(hands_close(fx.hand, &fx.sys, fx.bvh, &fx.palm, flat, flat, 0x1f, &o, &r, NULL),
                     HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_close(fx.hand, &fx.sys, NULL, &fx.palm, flat, flat, 0x1f, NULL, &r, NULL),
                     HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_state bad = *flat;
    bad.q[7] = NAN;
    assert_int_equal(hands_close(fx.hand, &fx.sys, fx.bvh, &fx.palm, &bad, flat, 0x1f, NULL, &r, NULL),
                     HANDS_ERR_INVALID_ARGUMENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_fingers_close_on_the_box), cmocka_unit_test(test_bad_input)};
    return cmocka_run_group_tests(tests, setup, teardown);
}
