/* Grasp validation (validate.h): a 5 cm block held by a five-finger palmar grasp (the digit IK
 * puts four finger pads on one face and the thumb on the opposite one, as in test_simulate.c).
 * With the contacts given, the result is exactly the hold test's and the quality's of the same
 * input; measured, the contacts are one per touching link and the penetration is the deepest
 * link's; either way every link's contact and penetration; the fingers alone are not force closure; the mass from the density; bad input. */
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "block_grasp.h"

#include "core/vecmath.h"
#include "sim/mjcf.h" /* sim__now, the library's monotonic clock */

#include "hands/body.h"
#include "hands/pose.h"
#include "hands/primitive.h"
#include "hands/validate.h"

#define HALF TEST_BLOCK_HALF

typedef test_block_grasp fixture;

/* 100 g, friction 0.5, contacts and penetration measured by the call. */
static hands_validate_input input(const fixture *fx, const hands_hand_state *st)
{
    hands_validate_input in = {fx->hand, st,   fx->palm, NULL, fx->block, NULL, 0.1, 1000, 0.5, HANDS_VALIDATE_MEASURE,
                               NULL,     NULL, HANDS_VALIDATE_MEASURE};
    return in;
}

/* Every digit link and the palm in body order (into b's parts, their indexes into k): each
 * one's distance to the block as a box (convex query, independent of the mesh queries) into
 * d; the count. */
static int link_distances(const fixture *fx, const hands_hand_state *st, hands_body *b, int *k, double *d)
{
    assert_int_equal(hands_body_of_hand(fx->hand, st, &fx->palm, b, NULL), HANDS_OK);
    int n = 0;
    for (int i = 0; i < b->count; i++) {
        if (b->part[i].kind != HANDS_BODY_LINK && b->part[i].kind != HANDS_BODY_PALM)
            continue;
        hands_convex_result r;
        assert_int_equal(hands_convex_query(&b->part[i].shape, &fx->box, NULL, &r, NULL), HANDS_OK);
        k[n] = i, d[n++] = r.distance;
    }
    return n;
}

/* The deepest any link of the hand lies in the block, and the links within 0.5 mm of it; the
 * palm clear of it. */
static double links_depth(const fixture *fx, const hands_hand_state *st, int *touching)
{
    hands_body b;
    int k[HANDS_BODY_MAX_PARTS];
    double d[HANDS_BODY_MAX_PARTS], depth = 0;
    int n = link_distances(fx, st, &b, k, d);
    *touching = 0;
    for (int i = 0; i < n; i++) {
        if (b.part[k[i]].kind == HANDS_BODY_PALM) {
            assert_true(d[i] > 0.001); /* the palm is clear of the block */
            continue;
        }
        depth = fmax(depth, -d[i]);
        *touching += d[i] <= 0.0005;
    }
    return depth;
}

/* Every link and the palm in body order, each link's contact (within 0.5 mm) and penetration
 * as the convex queries against the block as a box find them. */
static void check_links(const fixture *fx, const hands_hand_state *st, const hands_validation *v)
{
    hands_body b;
    int k[HANDS_BODY_MAX_PARTS], touching = 0;
    double d[HANDS_BODY_MAX_PARTS];
    int n = link_distances(fx, st, &b, k, d);
    assert_int_equal(n, v->link_count);
    assert_int_equal(n, 3 + 4 * 3 + 1); /* the thumb's three links, the fingers' three, the palm */
    for (int i = 0; i < n; i++) {
        const hands_body_part *p = &b.part[k[i]];
        const hands_validation_link *l = &v->links[i];
        int palm = p->kind == HANDS_BODY_PALM;
        assert_int_equal(l->digit, palm ? -1 : p->digit);
        assert_int_equal(l->link, palm ? -1 : p->link);
        if (palm) { /* clear of the block as a box by more than the tolerance: no contact, no depth */
            assert_true(d[i] > 0.0005);
            assert_int_equal(l->contacts, 0);
            assert_true(l->penetration == 0);
            continue;
        }
        assert_int_equal(l->contacts, d[i] <= 0.0005);
        assert_near(l->penetration, fmax(0, -d[i]), 1e-9);
        touching += l->contacts;
    }
    assert_true(touching >= HANDS_FINGER_COUNT);
}

/* Measured: one contact per touching link, the deepest link's penetration; five digits on
 * opposite faces are force closure, and the block holds in all six directions. */
static void test_measured_block_grasp(void **state)
{
    fixture *fx = *state;
    hands_validate_input in = input(fx, &fx->grasp);
    hands_validation v;
    hands_error err;
    double t0 = sim__now();
    assert_int_equal(hands_grasp_validate(&in, NULL, &v, &err), HANDS_OK);
    double wall = sim__now() - t0; /* the call's wall time, measured here */
    int touching;
    double depth = links_depth(fx, &fx->grasp, &touching);
    print_message("contacts %d (links touching %d), penetration %.3f mm (%.3f), q1 %.4f, stable %d, %.0f ms\n",
                  v.contacts, touching, 1e3 * v.max_penetration, 1e3 * depth, v.quality.q1, v.sim.stable,
                  1e3 * v.seconds);
    assert_int_equal(v.contacts, touching);
    assert_true(v.contacts >= HANDS_FINGER_COUNT);
    check_links(fx, &fx->grasp, &v);
    assert_near(v.max_penetration, depth, 1e-9);
    assert_true(v.max_penetration > 0 && v.max_penetration < 4e-4);
    assert_true(v.quality.force_closure);
    assert_true(v.quality.q1 > 0);
    assert_true(v.quality.gws_volume > 0);
    assert_near(v.quality.torque_scale, sqrt(3) * HALF, 1e-12); /* a corner from the centre */
    assert_true(v.sim.stable);
    assert_int_equal(v.sim.directions_ok, HANDS_SIM_DIRECTIONS);
    assert_near(v.mass, 0.1, 1e-12);
    hands_vec3 c = fx->box.pose.pos;
    assert_true(test_dist(v.centre_of_mass, c) < 1e-12);
    /* the call's wall time: the hold test's within it, and within the time measured around it */
    assert_true(v.sim.seconds > 0);
    assert_true(v.seconds >= v.sim.seconds);
    assert_true(v.seconds <= wall);
    /* the caller's tree gives the same */
    hands_validate_options o = hands_validate_options_defaults();
    o.simulate = false;
    hands_validation w;
    in.object_tree = fx->tree;
    assert_int_equal(hands_grasp_validate(&in, &o, &w, &err), HANDS_OK);
    assert_int_equal(w.contacts, v.contacts);
    assert_true(w.max_penetration == v.max_penetration && w.quality.q1 == v.quality.q1);
    assert_false(w.sim.stable);
    assert_int_equal(w.sim.directions_ok, 0);
    /* and is the one measured: given the tree of the block half a metre off, no link touches */
    hands_mesh *away = test_block_at(fx->palm, v3_add(test_block_centre, v3_make(0.5, 0, 0)));
    hands_bvh *tree = NULL;
    assert_int_equal(hands_bvh_build(away, NULL, &tree, NULL), HANDS_OK);
    in.object_tree = tree;
    assert_int_equal(hands_grasp_validate(&in, &o, &w, &err), HANDS_OK);
    int touched = 0;
    for (int i = 0; i < w.link_count; i++)
        touched += w.links[i].contacts;
    assert_int_equal(touched, 0);
    hands_bvh_destroy(tree);
    hands_mesh_destroy(away);
}

/* Given contacts and penetration: reported as given, the hold test's and the quality's results
 * exactly those of the calls on the same input. */
static void test_given_equals_parts(void **state)
{
    fixture *fx = *state;
    /* the contacts: each link's nearest point on the mesh, its outward normal */
    hands_body b;
    assert_int_equal(hands_body_of_hand(fx->hand, &fx->grasp, &fx->palm, &b, NULL), HANDS_OK);
    hands_vec3 points[HANDS_BODY_MAX_PARTS], outward[HANDS_BODY_MAX_PARTS], inward[HANDS_BODY_MAX_PARTS];
    int n = 0;
    for (int i = 0; i < b.count; i++) {
        hands_capsule_result r;
        if (b.part[i].kind != HANDS_BODY_LINK)
            continue;
        assert_int_equal(hands_mesh_capsule_query(fx->tree, &b.part[i].capsule, &r, NULL), HANDS_OK);
        if (r.distance > 0.0005)
            continue;
        points[n] = r.mesh_point, outward[n] = r.normal, inward[n] = v3_neg(r.normal), n++;
    }
    assert_true(n >= HANDS_FINGER_COUNT);
    hands_validate_input in = input(fx, &fx->grasp);
    in.contact_count = n, in.contact_points = points, in.contact_normals = outward, in.max_penetration = 0.000123;
    hands_validation v;
    assert_int_equal(hands_grasp_validate(&in, NULL, &v, NULL), HANDS_OK);
    assert_int_equal(v.contacts, n);
    assert_true(v.max_penetration == 0.000123);
    check_links(fx, &fx->grasp, &v); /* the links measured all the same */

    hands_sim_input si = {fx->hand, &fx->grasp, fx->palm, NULL, fx->block, 0.1, 0.5, NULL};
    hands_sim_result sr;
    assert_int_equal(hands_sim_hold_test(&si, NULL, &sr, NULL), HANDS_OK);
    assert_int_equal(v.sim.stable, sr.stable);
    assert_int_equal(v.sim.directions_ok, sr.directions_ok);
    for (int k = 0; k < HANDS_SIM_DIRECTIONS; k++) {
        assert_string_equal(v.sim.direction[k].axis, sr.direction[k].axis);
        assert_true(v.sim.direction[k].moved == sr.direction[k].moved);
        assert_true(v.sim.direction[k].turned == sr.direction[k].turned);
        assert_int_equal(v.sim.direction[k].ok, sr.direction[k].ok);
    }
    hands_quality_options qo = hands_quality_options_defaults();
    qo.friction = 0.5;
    hands_vec3 verts[8];
    for (int i = 0; i < 8 && i < fx->block->vertex_count; i++)
        verts[i] = (hands_vec3){fx->block->vertices[3 * i], fx->block->vertices[3 * i + 1],
                                fx->block->vertices[3 * i + 2]};
    assert_int_equal(fx->block->vertex_count, 8);
    hands_quality_input qi = {n, points, inward, fx->box.pose.pos, verts, 8}; /* the block's centre */
    hands_quality q;
    assert_int_equal(hands_quality_evaluate(&qi, &qo, &q, NULL), HANDS_OK);
    assert_int_equal(v.quality.force_closure, q.force_closure);
    assert_near(v.quality.q1, q.q1, 1e-12);
    assert_near(v.quality.gws_volume, q.gws_volume, 1e-12);
    assert_near(v.quality.torque_scale, q.torque_scale, 1e-15);
}

/* The fingers alone, on one face: not force closure (q1 = 0), whatever the measured contacts. */
static void test_one_side_not_force_closure(void **state)
{
    fixture *fx = *state;
    hands_validate_input in = input(fx, &fx->one_side);
    hands_validate_options o = hands_validate_options_defaults();
    o.simulate = false;
    hands_validation v;
    assert_int_equal(hands_grasp_validate(&in, &o, &v, NULL), HANDS_OK);
    int touching;
    links_depth(fx, &fx->one_side, &touching);
    assert_int_equal(v.contacts, touching);
    assert_true(v.contacts >= 4);
    assert_false(v.quality.force_closure);
    assert_true(v.quality.q1 == 0);
    /* no contact at all: the hand opened at rest, far from the block */
    hands_hand_state rest;
    hands_hand_state_rest(fx->hand, &rest);
    in.state = &rest;
    in.palm_pose.pos.z += 0.3;
    assert_int_equal(hands_grasp_validate(&in, &o, &v, NULL), HANDS_OK);
    assert_int_equal(v.contacts, 0);
    assert_true(v.max_penetration == 0 && v.quality.q1 == 0 && !v.quality.force_closure);
}

/* The mass from the density when none is given: 1000 kg/m^3 x (5 cm)^3. */
static void test_mass_from_density(void **state)
{
    fixture *fx = *state;
    hands_validate_input in = input(fx, &fx->grasp);
    in.mass = 0;
    hands_validate_options o = hands_validate_options_defaults();
    o.simulate = false;
    hands_validation v;
    assert_int_equal(hands_grasp_validate(&in, &o, &v, NULL), HANDS_OK);
    assert_near(v.mass, 1000 * 8 * HALF * HALF * HALF, 1e-9);
}

/* Bad input: named errors, out untouched. */
static void test_bad_input(void **state)
{
    fixture *fx = *state;
    hands_validation v;
    memset(&v, 0x5a, sizeof v);
    hands_error err;
    hands_validate_input in = input(fx, &fx->grasp), bad;
    hands_validate_options o = hands_validate_options_defaults();
    o.simulate = false;
    assert_int_equal(hands_grasp_validate(NULL, &o, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_true(err.message[0] != '\0');
    assert_int_equal(hands_grasp_validate(&in, &o, NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    bad = in, bad.hand = NULL;
    assert_int_equal(hands_grasp_validate(&bad, &o, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    bad = in, bad.object = NULL;
    assert_int_equal(hands_grasp_validate(&bad, &o, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    bad = in, bad.contact_count = -2;
    assert_int_equal(hands_grasp_validate(&bad, &o, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "contact_count"));
    bad = in, bad.contact_count = 3;
    assert_int_equal(hands_grasp_validate(&bad, &o, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    bad = in, bad.max_penetration = NAN;
    assert_int_equal(hands_grasp_validate(&bad, &o, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "max_penetration"));
    bad = in, bad.friction = 0;
    assert_int_equal(hands_grasp_validate(&bad, &o, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "friction"));
    bad = in, bad.mass = 0, bad.density = 0;
    assert_int_equal(hands_grasp_validate(&bad, &o, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    hands_validate_options bo = o;
    bo.contact_tolerance = -1;
    assert_int_equal(hands_grasp_validate(&in, &bo, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "contact_tolerance"));
    bo = o, bo.quality.cone_edges = 1;
    assert_int_equal(hands_grasp_validate(&in, &bo, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    /* the hold test's own checks: a palm rotation that is not unit, a mass <= 0 */
    bo = hands_validate_options_defaults();
    bad = in, bad.palm_pose.rot.w = 2;
    assert_int_equal(hands_grasp_validate(&bad, &bo, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    bad = in, bad.mass = -1;
    assert_int_equal(hands_grasp_validate(&bad, &bo, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    unsigned char pattern[sizeof v];
    memset(pattern, 0x5a, sizeof pattern);
    assert_memory_equal(&v, pattern, sizeof v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_measured_block_grasp),     cmocka_unit_test(test_given_equals_parts),
        cmocka_unit_test(test_one_side_not_force_closure), cmocka_unit_test(test_mass_from_density),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, test_block_grasp_setup, test_block_grasp_teardown);
}
