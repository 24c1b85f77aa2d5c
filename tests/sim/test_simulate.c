/* The six-direction hold test: a 5 cm block held by a five-finger palmar grasp (built here with
 * the digit IK: four finger pads on one face, the thumb on the opposite one) holds in every
 * direction; the same block touched by the fingers alone does not; the model text; the convex
 * pieces of a convex and of a concave object; bad input. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "block_grasp.h"

#include "core/vecmath.h"

#include "hands/body.h"
#include "hands/pose.h"
#include "hands/primitive.h"
#include "hands/scene.h"
#include "hands/simulate.h"
#include "sim/decompose.h"
#include "sim/mjcf.h"

#define HALF TEST_BLOCK_HALF

typedef test_block_grasp fixture;

/* The deepest penetration of any part of the hand into the block (world), m. */
static double max_penetration(const fixture *fx, const hands_hand_state *st)
{
    hands_body b;
    assert_int_equal(hands_body_of_hand(fx->hand, st, &fx->palm, &b, NULL), HANDS_OK);
    double depth = 0;
    for (int i = 0; i < b.count; i++) {
        hands_convex_result r;
        assert_int_equal(hands_convex_query(&b.part[i].shape, &fx->box, NULL, &r, NULL), HANDS_OK);
        depth = fmax(depth, -r.distance);
    }
    return depth;
}

/* 100 g, with the scene's default friction between skin and object. */
static hands_sim_input input(const fixture *fx, const hands_hand_state *st)
{
    hands_scene_object obj;
    hands_scene_object_defaults(&obj);
    hands_sim_input in = {fx->hand, st, fx->palm, NULL, fx->block, 0.1, obj.friction, NULL};
    return in;
}

/* Five digits on opposite faces: stable in all six directions, nothing deep in the block. */
static void test_block_grasp_holds(void **state)
{
    fixture *fx = *state;
    assert_true(max_penetration(fx, &fx->grasp) <= 0.0005);
    hands_sim_input in = input(fx, &fx->grasp);
    hands_sim_result r;
    hands_error err;
    assert_int_equal(hands_sim_hold_test(&in, NULL, &r, &err), HANDS_OK);
    for (int k = 0; k < HANDS_SIM_DIRECTIONS; k++)
        print_message("%s moved %.2f mm turned %.2f deg %s\n", r.direction[k].axis, 1e3 * r.direction[k].moved,
                      r.direction[k].turned * 180 / 3.14159265358979323846, r.direction[k].ok ? "ok" : "FAILED");
    print_message("hulls %d touching %d contacts %d grip %.2f N settle %.2f mm warnings %d, %.0f ms\n", r.hulls,
                  r.touching, r.contacts, r.grip_force, 1e3 * r.settle_moved, r.warnings, 1e3 * r.seconds);
    assert_int_equal(r.hulls, 1);
    assert_int_equal(r.touching, HANDS_FINGER_COUNT);
    assert_true(r.grip_force > 0.98); /* the block's weight: friction 0.5 needs at least that */
    assert_true(r.contacts >= 5);
    assert_int_equal(r.warnings, 0);
    assert_true(r.stable);
    assert_int_equal(r.directions_ok, HANDS_SIM_DIRECTIONS);
    const char *names[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    for (int k = 0; k < HANDS_SIM_DIRECTIONS; k++) {
        assert_string_equal(r.direction[k].axis, names[k]);
        assert_true(r.direction[k].ok && r.direction[k].moved < 0.02 && r.direction[k].turned < 15 * 3.14159 / 180);
        /* the squeeze's forces balance on the block: settling leaves it where the grasp put it
           (a squeeze of each tip toward the centre turned it 3.5 deg and moved it 0.9 mm) */
        assert_true(r.direction[k].turned < 1 * 3.14159 / 180);
    }
    assert_true(r.settle_moved < 0.0005);
}

/* The fingers alone push the block away: it fails at least one direction. */
static void test_one_side_fails(void **state)
{
    fixture *fx = *state;
    hands_body b;
    assert_int_equal(hands_body_of_hand(fx->hand, &fx->one_side, &fx->palm, &b, NULL), HANDS_OK);
    for (int i = 0; i < b.count; i++)
        if (b.part[i].digit == HANDS_THUMB) { /* the thumb is well away */
            hands_convex_result r;
            assert_int_equal(hands_convex_query(&b.part[i].shape, &fx->box, NULL, &r, NULL), HANDS_OK);
            assert_true(r.distance > 0.01);
        }
    hands_sim_input in = input(fx, &fx->one_side);
    hands_sim_result r;
    assert_int_equal(hands_sim_hold_test(&in, NULL, &r, NULL), HANDS_OK);
    assert_int_equal(r.touching, 4);
    int failed = 0;
    for (int k = 0; k < HANDS_SIM_DIRECTIONS; k++) {
        print_message("%s moved %.2f mm turned %.2f deg %s\n", r.direction[k].axis, 1e3 * r.direction[k].moved,
                      r.direction[k].turned * 180 / 3.14159265358979323846, r.direction[k].ok ? "ok" : "FAILED");
        failed += !r.direction[k].ok;
        if (!r.direction[k].ok)
            assert_true(r.direction[k].moved >= 0.02 || r.direction[k].turned >= 15 * 3.14159 / 180);
    }
    assert_false(r.stable);
    assert_true(failed >= 1);
    assert_int_equal(r.directions_ok, HANDS_SIM_DIRECTIONS - failed);
}

/* The model text: elliptic cones, no gravity, a free object, one actuator per hand joint. */
static void test_mjcf_text(void **state)
{
    fixture *fx = *state;
    hands_sim_input in = input(fx, &fx->grasp);
    char *xml = NULL;
    assert_int_equal(hands_sim_mjcf(&in, NULL, &xml, NULL), HANDS_OK);
    assert_non_null(strstr(xml, "cone='elliptic'"));
    assert_non_null(strstr(xml, "gravity='0 0 0'"));
    assert_non_null(strstr(xml, "<freejoint name='object'/>"));
    int actuators = 0;
    for (const char *p = xml; (p = strstr(p, "<position joint=")); p++)
        actuators++;
    assert_int_equal(actuators, HANDS_HAND_DOF);
    /* all five digits touch the block: the thumb's five joints take the four fingers' gain
       together (the default's times four), the fingers the default */
    double kp = 0;
    const char *d = strstr(xml, "<position kp='");
    assert_non_null(d);
    kp = strtod(d + strlen("<position kp='"), NULL);
    assert_true(kp > 0);
    int thumb = 0;
    for (const char *p = xml; (p = strstr(p, "<position joint='thumb")); p++) {
        const char *k = strstr(p, "kp='");
        assert_true(k && k < strchr(p, '>'));
        assert_true(fabs(strtod(k + 4, NULL) - 4 * kp) <= 1e-6 * kp);
        thumb++;
    }
    assert_int_equal(thumb, HANDS_THUMB_DOF);
    for (const char *p = xml; (p = strstr(p, "<position joint='index")); p++)
        assert_true(!strstr(p, "kp='") || strstr(p, "kp='") > strchr(p, '>'));
    free(xml);
}

/* Hull volume of a piece, and whether p is inside it (within tol). */
static int hull_contains(const sim_hull *h, const double *p, double tol)
{
    for (int t = 0; t < h->triangle_count; t++) {
        const double *a = &h->vertices[3 * h->triangles[3 * t]], *b = &h->vertices[3 * h->triangles[3 * t + 1]],
                     *c = &h->vertices[3 * h->triangles[3 * t + 2]];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 0 && (n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2])) / len > tol)
            return 0;
    }
    return 1;
}

/* A block is one hull of its own volume; the mug (concave: its cup and handle) becomes several
 * pieces that together cover every vertex of it and less space than its one hull. */
static void test_pieces(void **state)
{
    fixture *fx = *state;
    sim_hulls h;
    assert_int_equal(sim__decompose(fx->block, NULL, 16, 0.15, &h, NULL), HANDS_OK);
    assert_int_equal(h.count, 1);
    assert_near(h.hull[0].volume, 8 * HALF * HALF * HALF, 1e-9);
    sim__hulls_free(&h);

    hands_import_options io = hands_import_options_defaults();
    io.units = HANDS_UNIT_CM, io.up = HANDS_UP_Y;
    hands_mesh *mug = NULL;
    assert_int_equal(hands_mesh_import("/usr/share/mujoco/model/mug/mug.obj", &io, &mug, NULL, NULL), HANDS_OK);
    sim_hulls one;
    assert_int_equal(sim__decompose(mug, NULL, 1, 0.15, &one, NULL), HANDS_OK);
    assert_int_equal(one.count, 1);
    assert_int_equal(sim__decompose(mug, NULL, 16, 0.15, &h, NULL), HANDS_OK);
    print_message("mug: %d pieces\n", h.count);
    assert_true(h.count > 1 && h.count <= 16);
    double total = 0;
    for (int i = 0; i < h.count; i++)
        total += h.hull[i].volume;
    assert_true(total < one.hull[0].volume);
    for (int v = 0; v < mug->vertex_count; v++) {
        int in = 0;
        for (int i = 0; i < h.count && !in; i++)
            in = hull_contains(&h.hull[i], &mug->vertices[3 * v], 1e-7);
        assert_true(in);
    }
    sim__hulls_free(&h);
    sim__hulls_free(&one);
    sim__hulls_free(NULL);

    /* MuJoCo takes the pieces; the mug, far from the hand, flies off with every pull (a free
       0.3 kg body pulled by its weight moves 2 cm in 64 ms) */
    for (int v = 0; v < mug->vertex_count; v++)
        mug->vertices[3 * v] += 0.5;
    hands_sim_input in = {fx->hand, &fx->grasp, fx->palm, NULL, mug, 0.3, 0.5, NULL};
    hands_sim_options o = hands_sim_options_defaults();
    o.settle_time = 0.01, o.pull_time = 0.1;
    hands_sim_result r;
    hands_error err;
    assert_int_equal(hands_sim_hold_test(&in, &o, &r, &err), HANDS_OK);
    assert_true(r.hulls > 1);
    assert_int_equal(r.touching, 0);
    assert_int_equal(r.contacts, 0);
    assert_false(r.stable);
    assert_int_equal(r.directions_ok, 0);
    for (int k = 0; k < HANDS_SIM_DIRECTIONS; k++)
        assert_true(r.direction[k].moved >= 0.02 && r.direction[k].moved < 0.03);
    hands_mesh_destroy(mug);
}

/* Bad input: named errors, nothing written. */
static void test_bad_input(void **state)
{
    fixture *fx = *state;
    hands_sim_result r;
    memset(&r, 0x5a, sizeof r);
    hands_error err;
    hands_sim_input in = input(fx, &fx->grasp);
    assert_int_equal(hands_sim_hold_test(NULL, NULL, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_true(err.message[0] != '\0');
    assert_int_equal(hands_sim_hold_test(&in, NULL, NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    hands_sim_input bad = in;
    bad.mass = 0;
    assert_int_equal(hands_sim_hold_test(&bad, NULL, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "mass"));
    bad = in, bad.friction = NAN;
    assert_int_equal(hands_sim_hold_test(&bad, NULL, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    bad = in, bad.palm_pose.rot.w = 2;
    assert_int_equal(hands_sim_hold_test(&bad, NULL, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    hands_hand_state nan_state = fx->grasp;
    nan_state.q[7] = NAN;
    bad = in, bad.state = &nan_state;
    assert_int_equal(hands_sim_hold_test(&bad, NULL, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    bad = in, bad.object = NULL;
    assert_int_equal(hands_sim_hold_test(&bad, NULL, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    /* a flat object spans no volume */
    double flat_v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    int flat_t[] = {0, 1, 2, 1, 3, 2};
    hands_mesh *flat = NULL;
    assert_int_equal(hands_mesh_create(4, flat_v, 2, flat_t, &flat, NULL), HANDS_OK);
    bad = in, bad.object = flat;
    assert_int_equal(hands_sim_hold_test(&bad, NULL, &r, &err), HANDS_ERR_BAD_MESH);
    hands_mesh_destroy(flat);
    /* options */
    hands_sim_options o = hands_sim_options_defaults();
    o.timestep = 0;
    assert_int_equal(hands_sim_hold_test(&in, &o, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "timestep"));
    o = hands_sim_options_defaults(), o.max_hulls = 0;
    assert_int_equal(hands_sim_hold_test(&in, &o, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_sim_options_defaults(), o.iterations = 0;
    assert_int_equal(hands_sim_hold_test(&in, &o, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    o = hands_sim_options_defaults(), o.max_turn = -1;
    assert_int_equal(hands_sim_hold_test(&in, &o, &r, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_sim_mjcf(&in, NULL, NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    /* nothing was written on failure */
    unsigned char pattern[sizeof r];
    memset(pattern, 0x5a, sizeof pattern);
    assert_memory_equal(&r, pattern, sizeof r);
}

/* The mirror image: a left hand with the same angles holds the mirrored block. */
static void test_left_hand_holds(void **state)
{
    fixture *fx = *state;
    hands_hand_model *left = test_hand_model(HANDS_LEFT);
    hands_transform palm = {{1, 0, 0, 0}, {-0.2, 0.1, 0.4}};
    hands_mesh *block = test_block_at(palm, (hands_vec3){test_block_centre.x, -test_block_centre.y, test_block_centre.z});
    hands_sim_input in = {left, &fx->grasp, palm, NULL, block, 0.1, 0.5, NULL};
    hands_sim_result r;
    hands_error err;
    assert_int_equal(hands_sim_hold_test(&in, NULL, &r, &err), HANDS_OK);
    assert_true(r.stable);
    hands_mesh_destroy(block);
    hands_hand_model_destroy(left);
}

/* With the arm: the forearm is a capsule fixed with the hand, clear of the block. */
static void test_with_forearm(void **state)
{
    fixture *fx = *state;
    hands_arm_params ap = hands_arm_params_defaults();
    hands_arm_model *arm = NULL;
    assert_int_equal(hands_arm_model_create(&ap, &arm, NULL), HANDS_OK);
    double q[HANDS_ARM_JOINTS];
    hands_arm_default_rest(q);
    hands_arm_pose pose;
    assert_int_equal(hands_arm_fk(arm, q, &pose, NULL), HANDS_OK);
    hands_mesh *block = test_block_at(pose.palm, test_block_centre);
    hands_sim_input in = {fx->hand, &fx->grasp, pose.palm, &pose, block, 0.1, 0.5, NULL};
    char *xml = NULL;
    assert_int_equal(hands_sim_mjcf(&in, NULL, &xml, NULL), HANDS_OK);
    assert_non_null(strstr(xml, "name='forearm'"));
    assert_null(strstr(xml, "upper")); /* the upper arm cannot reach the object */
    free(xml);
    hands_sim_result r;
    assert_int_equal(hands_sim_hold_test(&in, NULL, &r, NULL), HANDS_OK);
    assert_true(r.stable);
    hands_mesh_destroy(block);
    hands_arm_model_destroy(arm);
}

typedef struct job {
    const fixture *fx;
    hands_sim_result r;
    hands_status st;
} job;

static void *run_job(void *arg)
{
    job *j = arg;
    hands_sim_input in = input(j->fx, &j->fx->grasp);
    j->st = hands_sim_hold_test(&in, NULL, &j->r, NULL);
    return NULL;
}

/* Two threads at once give what one gives (MuJoCo is deterministic; the compile is serialised). */
static void test_threads(void **state)
{
    fixture *fx = *state;
    job a = {fx, {0}, HANDS_ERR_INTERNAL}, b = a;
    pthread_t ta, tb;
    assert_int_equal(pthread_create(&ta, NULL, run_job, &a), 0);
    assert_int_equal(pthread_create(&tb, NULL, run_job, &b), 0);
    pthread_join(ta, NULL);
    pthread_join(tb, NULL);
    assert_int_equal(a.st, HANDS_OK);
    assert_int_equal(b.st, HANDS_OK);
    assert_true(a.r.stable && b.r.stable);
    for (int k = 0; k < HANDS_SIM_DIRECTIONS; k++)
        assert_true(a.r.direction[k].moved == b.r.direction[k].moved);
}

/* MuJoCo's own complaint reaches the message; nothing is printed. */
static void test_mujoco_error(void **state)
{
    (void)state;
    hands_error err;
    assert_int_equal(sim__compile("<mujoco><worldbody><geom type='box' size='-1'/></worldbody></mujoco>", &err),
                     HANDS_ERR_INTERNAL);
    assert_non_null(strstr(err.message, "MuJoCo rejected the model"));
    assert_non_null(strstr(err.message, "size"));
    assert_int_equal(sim__compile("<mujoco><worldbody>", &err), HANDS_ERR_INTERNAL);
    assert_int_equal(sim__compile("<mujoco/>", &err), HANDS_OK);
    /* a fatal error inside the engine comes back as a status, twice: the arena is big enough to
       compile, too small once the falling boxes land on the plane */
    const char *tiny = "<mujoco><size nstack='500'/><worldbody><body><freejoint/>"
                       "<geom type='box' size='0.1 0.1 0.1' pos='0 0 0.15'/><geom type='box' size='0.1 0.1 0.1' pos='1 0 0.15'/>"
                       "<geom type='box' size='0.1 0.1 0.1' pos='2 0 0.15'/><geom type='box' size='0.1 0.1 0.1' pos='3 0 0.15'/>"
                       "</body><geom type='plane' size='10 10 1'/></worldbody></mujoco>";
    for (int k = 0; k < 2; k++) {
        assert_int_equal(sim__compile(tiny, &err), HANDS_ERR_INTERNAL);
        assert_non_null(strstr(err.message, "MuJoCo failed"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_block_grasp_holds), cmocka_unit_test(test_one_side_fails),
        cmocka_unit_test(test_mjcf_text),         cmocka_unit_test(test_pieces),
        cmocka_unit_test(test_bad_input),         cmocka_unit_test(test_left_hand_holds),
        cmocka_unit_test(test_with_forearm),      cmocka_unit_test(test_threads),
        cmocka_unit_test(test_mujoco_error),
    };
    return cmocka_run_group_tests(tests, test_block_grasp_setup, test_block_grasp_teardown);
}
