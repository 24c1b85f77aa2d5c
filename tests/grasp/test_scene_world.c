#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/vecmath.h"
#include "hands/environment.h"
#include "hands/pose.h"
#include "hands/scene.h"

#define HEAD "{\"schema\": \"hands.scene\", \"version\": 1, "

static void parse(const char *text, hands_scene *s)
{
    hands_error e;
    if (hands_scene_parse(text, strlen(text), "scene.json", NULL, s, &e) != HANDS_OK)
        fail_msg("%s", e.message);
}

static const hands_surface *find(const hands_environment *e, const char *name)
{
    for (int i = 0; i < e->surface_count; i++)
        if (!strcmp(e->surfaces[i].name, name))
            return &e->surfaces[i];
    fail_msg("no surface %s", name);
    return NULL;
}

/* ---- item: objects without a pose rest on the support ---- */

/* A 6 x 6 x 10 cm block without a pose stands on the table: centre 5 cm up, so its four sides
 * and top are free and only its bottom touches the support. */
static void test_pose_less_block_rests_on_the_table(void **state)
{
    (void)state;
    hands_scene s;
    parse(HEAD "\"target\": {\"primitive\": {\"type\": \"block\", \"attributes\": {\"dx\": 0.06, \"dy\": 0.06, \"dz\": 0.1}}}}", &s);
    assert_false(s.target.has_pose);
    hands_primitive p;
    assert_int_equal(hands_scene_object_primitive(&s.support, &s.target, &p, NULL), HANDS_OK);
    assert_near(p.pose.pos.x, 0, 0);
    assert_near(p.pose.pos.y, 0, 0);
    assert_near(p.pose.pos.z, 0.05, 1e-15); /* half of dz above z = 0 */
    assert_near(p.pose.rot.w, 1, 0);
    hands_environment env;
    hands_vec3 shoulder = {-0.30, -0.15, 0.30};
    assert_int_equal(hands_environment_gather(&p, &s.support, NULL, 0, shoulder, NULL, &env, NULL), HANDS_OK);
    assert_int_equal(env.surface_count, 6);
    const char *sides[] = {"+x", "-x", "+y", "-y", "+z"};
    for (int i = 0; i < 5; i++)
        if (find(&env, sides[i])->blocked)
            fail_msg("%s is blocked by %s", sides[i], find(&env, sides[i])->blocked_by);
    assert_true(find(&env, "-z")->blocked);
    assert_string_equal(find(&env, "-z")->blocked_by, "support");
    /* the +x face's centre (0.03, 0, 0.05) from the shoulder, by hand */
    assert_near(find(&env, "+x")->distance_from_shoulder, sqrt(0.33 * 0.33 + 0.15 * 0.15 + 0.25 * 0.25), 1e-12);
}

/* Each type's lowest point lands on the support's top, whatever the support. */
static void test_every_primitive_rests_on_every_support(void **state)
{
    (void)state;
    struct {
        hands_primitive_type type;
        double dims[3], half_height; /* by hand from the shape's definition (hands/primitive.h) */
    } shapes[] = {
        {HANDS_PRIMITIVE_BLOCK, {0.06, 0.06, 0.1}, 0.05},
        {HANDS_PRIMITIVE_SPHERE, {0.04, 0, 0}, 0.04},
        {HANDS_PRIMITIVE_CYLINDER, {0.03, 0.12, 0}, 0.06},
        {HANDS_PRIMITIVE_CONE, {0.05, 0.08, 0}, 0.04}, /* base disc at -h/2 */
        {HANDS_PRIMITIVE_TORUS, {0.05, 0.01, 0}, 0.01}, /* lying flat: the tube radius */
    };
    hands_scene_support supports[4];
    double tops[4] = {0, 0.2, 0.75, 0};
    memset(supports, 0, sizeof supports);
    supports[0].kind = HANDS_SUPPORT_PLANE;
    supports[1].kind = HANDS_SUPPORT_PLANE, supports[1].height = 0.2;
    supports[2].kind = HANDS_SUPPORT_BOX; /* a 4 cm table top whose top face is at 0.75 m */
    supports[2].box = (hands_primitive){HANDS_PRIMITIVE_BLOCK, {1.2, 0.8, 0.04}, xform_make(quat_identity(), v3_make(0.1, 0, 0.73))};
    supports[3].kind = HANDS_SUPPORT_NONE;
    for (int k = 0; k < 4; k++) {
        assert_near(hands_scene_support_top(&supports[k]), tops[k], 1e-15);
        for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; i++) {
            hands_scene_object o;
            hands_scene_object_defaults(&o);
            o.primitive.type = shapes[i].type;
            memcpy(o.primitive.dims, shapes[i].dims, sizeof o.primitive.dims);
            hands_primitive p;
            assert_int_equal(hands_scene_object_primitive(&supports[k], &o, &p, NULL), HANDS_OK);
            assert_near(p.pose.pos.z, tops[k] + shapes[i].half_height, 1e-15);
            assert_near(p.pose.pos.x, 0, 0);
            assert_near(p.pose.pos.y, 0, 0);
            /* the lowest vertex of the triangulated shape is on the top (the torus's tube bottom
             * circle carries vertices since its tube has an even segment count) */
            hands_mesh *m = NULL;
            assert_int_equal(hands_primitive_mesh(&p, 32, &m, NULL), HANDS_OK);
            hands_vec3 lo, hi;
            hands_mesh_bounds(m, &lo, &hi);
            assert_near(lo.z, tops[k], 1e-12);
            assert_near(lo.x + hi.x, 0, 1e-12);
            hands_mesh_destroy(m);
        }
    }
    /* no support at all: z = 0, the default table top */
    assert_near(hands_scene_support_top(NULL), 0, 0);
    /* a tilted box: its highest corner; a 0.2 m cube turned 45 degrees about x reaches
     * 0.1 sqrt(2) above its centre */
    hands_scene_support tilted = {HANDS_SUPPORT_BOX, 0,
                                  {HANDS_PRIMITIVE_BLOCK, {0.2, 0.2, 0.2},
                                   xform_make(quat_from_axis_angle(v3_make(1, 0, 0), HANDS_PI / 4), v3_make(0, 0, 0.5))}};
    assert_near(hands_scene_support_top(&tilted), 0.5 + 0.1 * sqrt(2), 1e-15);
}

/* A pose given is kept as it is; obstacles rest like the target; a mesh is not a primitive. */
static void test_given_pose_obstacles_and_meshes(void **state)
{
    (void)state;
    hands_scene s;
    parse(HEAD "\"target\": {\"primitive\": {\"type\": \"sphere\", \"attributes\": {\"r\": 0.04}},"
               " \"pose\": {\"position\": [0.1, 0.2, 0.3]}},"
               "\"obstacles\": [{\"name\": \"wall\", \"primitive\": {\"type\": \"block\", \"attributes\": {\"dx\": 0.02, \"dy\": 0.3, \"dz\": 0.2}}},"
               "                {\"name\": \"jar\", \"mesh\": \"jar.obj\"}],"
               "\"support\": {\"type\": \"plane\", \"height\": 0.1}}", &s);
    hands_primitive p;
    assert_int_equal(hands_scene_object_primitive(&s.support, &s.target, &p, NULL), HANDS_OK);
    assert_near(p.pose.pos.x, 0.1, 0);
    assert_near(p.pose.pos.z, 0.3, 0);
    assert_int_equal(hands_scene_object_primitive(&s.support, &s.obstacles[0], &p, NULL), HANDS_OK);
    assert_near(p.pose.pos.z, 0.1 + 0.1, 1e-15);
    hands_error e;
    assert_int_equal(hands_scene_object_primitive(&s.support, &s.obstacles[1], &p, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "jar"));
    hands_scene_object bad;
    hands_scene_object_defaults(&bad);
    strcpy(bad.name, "ghost");
    bad.primitive.type = HANDS_PRIMITIVE_BLOCK; /* dims 0 */
    assert_int_equal(hands_scene_object_primitive(NULL, &bad, &p, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "ghost"));
    assert_non_null(strstr(e.message, "dx"));
}

/* ---- item: one source for the hand's size and side ---- */

/* A scene with a 17 cm hand gives a hand model and an arm that both use 17 cm: the arm's hand
 * length and its reach to the fingertips (upper arm 0.186 H + forearm 0.146 H + hand). */
static void test_arm_and_hand_take_the_scenes_hand(void **state)
{
    (void)state;
    hands_scene s;
    parse(HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"length\": 0.17, \"breadth\": 0.078}}", &s);
    hands_arm_params p = hands_scene_arm_params(&s);
    assert_near(p.hand_length, 0.17, 0);
    hands_arm_model *arm = NULL;
    assert_int_equal(hands_arm_model_create(&p, &arm, NULL), HANDS_OK);
    assert_near(hands_arm_hand_length(arm), 0.17, 0);
    assert_near(hands_arm_length(arm), (0.186 + 0.146) * 1.75, 1e-15);
    assert_near(hands_arm_fingertip_reach(arm), (0.186 + 0.146) * 1.75 + 0.17, 1e-15);
    assert_near(hands_arm_wrist_reach(arm), (0.186 + 0.146) * 1.75, 1e-15);
    hands_hand_model *hand = NULL;
    assert_int_equal(hands_scene_hand_model_create(&s, &hand, NULL), HANDS_OK);
    assert_near(hands_hand_model_spec(hand)->hand_length, 0.17, 0);
    assert_near(hands_hand_model_spec(hand)->hand_breadth, 0.078, 0);
    assert_int_equal(hands_hand_model_spec(hand)->side, HANDS_RIGHT);
    assert_int_equal(p.side, HANDS_ARM_RIGHT);
    hands_hand_model_destroy(hand);
    hands_arm_model_destroy(arm);

    /* a left hand: a left arm at the mirrored default shoulder; the stature scales the arm only */
    parse(HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"arm\": {\"stature\": 1.6}, \"hand\": {\"side\": \"left\"}}", &s);
    p = hands_scene_arm_params(&s);
    assert_int_equal(p.side, HANDS_ARM_LEFT);
    assert_near(p.shoulder.pos.x, -0.30, 0);
    assert_near(p.shoulder.pos.y, 0.15, 0);
    assert_near(p.shoulder.pos.z, 0.30, 0);
    assert_int_equal(hands_arm_model_create(&p, &arm, NULL), HANDS_OK);
    assert_near(hands_arm_length(arm), (0.186 + 0.146) * 1.6, 1e-15);
    assert_near(hands_arm_hand_length(arm), 0.19, 0); /* the default hand, whatever the stature */
    assert_int_equal(hands_scene_hand_model_create(&s, &hand, NULL), HANDS_OK);
    assert_int_equal(hands_hand_model_spec(hand)->side, HANDS_LEFT);
    hands_hand_model_destroy(hand);
    hands_arm_model_destroy(arm);
    /* a shoulder given in the scene is the arm's */
    parse(HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"arm\": {\"shoulder\": {\"position\": [0.1, 0.2, 0.5]}}}", &s);
    p = hands_scene_arm_params(&s);
    assert_near(p.shoulder.pos.y, 0.2, 0);
    assert_near(p.shoulder.pos.z, 0.5, 0);
}

/* With a model file the file gives the size: the scene's hand, the model and the arm all use
 * it; a scene edited afterwards to disagree with its file is refused, not silently mixed. */
static void test_hand_model_file_gives_the_arm_its_length(void **state)
{
    (void)state;
    const char *dir = test_temp_dir();
    char model[600], scene[600];
    snprintf(model, sizeof model, "%s/hand.json", dir);
    snprintf(scene, sizeof scene, "%s/scene.json", dir);
    hands_hand_params hp = hands_hand_params_defaults();
    hp.hand_length = 0.21, hp.hand_breadth = 0.095;
    hands_hand_model *m = NULL;
    assert_int_equal(hands_hand_model_create(&hp, &m, NULL), HANDS_OK);
    assert_int_equal(hands_hand_model_save(m, model, NULL), HANDS_OK);
    hands_hand_model_destroy(m);
    const char *text = HEAD "\"target\": {\"mesh\": \"m.obj\"}, \"hand\": {\"model\": \"hand.json\"}}";
    assert_int_equal(hands_file_write_atomic(scene, text, strlen(text), NULL), HANDS_OK);
    hands_scene s;
    hands_error e;
    if (hands_scene_load(scene, &s, &e) != HANDS_OK)
        fail_msg("%s", e.message);
    hands_arm_model *arm = NULL;
    hands_arm_params p = hands_scene_arm_params(&s);
    assert_int_equal(hands_arm_model_create(&p, &arm, NULL), HANDS_OK);
    assert_near(hands_arm_hand_length(arm), 0.21, 0);
    assert_near(hands_arm_fingertip_reach(arm), (0.186 + 0.146) * 1.75 + 0.21, 1e-15);
    hands_arm_model_destroy(arm);
    assert_int_equal(hands_scene_hand_model_create(&s, &m, &e), HANDS_OK);
    assert_near(hands_hand_model_spec(m)->hand_length, 0.21, 0);
    hands_hand_model_destroy(m);
    s.hand.length = 0.18;
    assert_int_equal(hands_scene_hand_model_create(&s, &m, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_null(m);
    assert_non_null(strstr(e.message, "hand.length: 0.18 m, but the hand model"));
    s.hand.length = 0.21, s.hand.left = true;
    assert_int_equal(hands_scene_hand_model_create(&s, &m, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "hand.side"));
    /* an invalid size set by hand in a scene is named too */
    hands_scene_defaults(&s);
    s.hand.length = 0.3;
    assert_int_equal(hands_scene_hand_model_create(&s, &m, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "hand: hand_length: 0.3"));
    remove(model);
    remove(scene);
}

/* ---- item: the world of a scene ---- */

/* Writes an axis-aligned box (metres) centred on c as an OBJ file; returns its path. */
static const char *box_obj(const char *dir, const char *name, double dx, double dy, double dz, hands_vec3 c)
{
    static char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    for (int i = 0; i < 8; i++)
        fprintf(f, "v %.9f %.9f %.9f\n", c.x + (i & 1 ? 0.5 : -0.5) * dx, c.y + (i & 2 ? 0.5 : -0.5) * dy,
                c.z + (i & 4 ? 0.5 : -0.5) * dz);
    static const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int q = 0; q < 6; q++)
        fprintf(f, "f %d %d %d %d\n", quads[q][0] + 1, quads[q][1] + 1, quads[q][2] + 1, quads[q][3] + 1);
    fclose(f);
    return path;
}

/* A block target without a pose, a placed primitive wall, a mesh crate without a pose (its file
 * far off the origin), on a 0.1 m plane: everything where docs/scene.md puts it. */
static void test_world_of_a_scene(void **state)
{
    (void)state;
    const char *dir = test_temp_dir();
    char crate[600], text[2048];
    snprintf(crate, sizeof crate, "%s", box_obj(dir, "crate.obj", 0.08, 0.04, 0.12, v3_make(1.0, -2.0, 3.0)));
    snprintf(text, sizeof text, HEAD
             "\"target\": {\"name\": \"brick\", \"primitive\": {\"type\": \"block\", \"attributes\": {\"dx\": 0.06, \"dy\": 0.06, \"dz\": 0.1}}},"
             "\"obstacles\": [{\"name\": \"wall\", \"primitive\": {\"type\": \"block\", \"attributes\": {\"dx\": 0.02, \"dy\": 0.3, \"dz\": 0.2}},"
             "                 \"pose\": {\"position\": [0.2, 0, 0.2]}},"
             "                {\"name\": \"crate\", \"mesh\": \"%s\"}],"
             "\"support\": {\"type\": \"plane\", \"height\": 0.1},"
             "\"hand\": {\"length\": 0.17, \"breadth\": 0.08}, \"task\": {\"goal\": \"drink\"}}", crate);
    hands_scene s;
    parse(text, &s);
    hands_scene_world *w = NULL;
    hands_error e;
    if (hands_scene_world_create(&s, NULL, &w, &e) != HANDS_OK)
        fail_msg("%s", e.message);
    /* the target: the block standing on the plane, and its triangulation there */
    assert_true(w->target_is_primitive);
    assert_near(w->support_top, 0.1, 0);
    assert_near(w->target_primitive.pose.pos.z, 0.1 + 0.05, 1e-15);
    hands_vec3 lo, hi;
    hands_mesh_bounds(w->target, &lo, &hi);
    assert_near(lo.z, 0.1, 1e-12);
    assert_near(hi.z, 0.2, 1e-12);
    assert_near(hi.x - lo.x, 0.06, 1e-12);
    assert_true(w->classify.force_type && w->classify.force_dims && w->classify.force_pose);
    assert_int_equal(w->classify.type, HANDS_PRIMITIVE_BLOCK);
    assert_near(w->classify.pose.pos.z, 0.15, 1e-15);
    /* the obstacles: the wall where its pose says, the crate resting on the plane at the origin
     * as the block of its box (8 x 4 x 12 cm, centre 6 cm over the plane) */
    assert_int_equal(w->obstacle_count, 2);
    assert_string_equal(w->obstacles[0].name, "wall");
    assert_near(w->obstacles[0].primitive.pose.pos.x, 0.2, 0);
    assert_near(w->obstacles[0].primitive.pose.pos.z, 0.2, 0);
    assert_string_equal(w->obstacles[1].name, "crate");
    const hands_primitive *c = &w->obstacles[1].primitive;
    assert_int_equal(c->type, HANDS_PRIMITIVE_BLOCK);
    assert_near(c->pose.pos.x, 0, 1e-6);
    assert_near(c->pose.pos.y, 0, 1e-6);
    assert_near(c->pose.pos.z, 0.1 + 0.06, 1e-6);
    double d[3] = {c->dims[0], c->dims[1], c->dims[2]}, want[3] = {0.04, 0.08, 0.12};
    for (int i = 0; i < 3; i++) /* sort */
        for (int j = i + 1; j < 3; j++)
            if (d[j] < d[i]) {
                double t = d[i];
                d[i] = d[j], d[j] = t;
            }
    for (int i = 0; i < 3; i++)
        assert_near(d[i], want[i], 1e-6);
    /* the hand and the arm share the scene's hand; the arm stands at the default shoulder */
    assert_near(hands_hand_model_spec(w->hand)->hand_length, 0.17, 0);
    assert_near(hands_arm_hand_length(w->arm), 0.17, 0);
    assert_near(hands_arm_fingertip_reach(w->arm), (0.186 + 0.146) * 1.75 + 0.17, 1e-15);
    assert_near(w->shoulder.x, -0.30, 0);
    assert_near(w->shoulder.y, -0.15, 0);
    assert_near(w->shoulder.z, 0.30, 0);
    /* the start: the arm's rest, the hand at rest; the goal */
    hands_arm_state rest = hands_arm_state_rest(w->arm);
    assert_memory_equal(w->arm_start.q, rest.q, sizeof rest.q);
    assert_near(test_dist(w->arm_start_pose.shoulder, w->shoulder), 0, 0);
    hands_hand_state hs;
    hands_hand_state_rest(w->hand, &hs);
    assert_memory_equal(w->hand_start.q, hs.q, sizeof hs.q);
    assert_string_equal(w->goal.name, "drink");
    assert_true(w->goal.keep_free & HANDS_SURFACE_TOP);
    hands_scene_world_destroy(w);
    hands_scene_world_destroy(NULL);
    remove(crate);
}

/* The default start in the world: all 26 hand joints at the arm's palm pose and the elbow at
 * least the documented clearance (HANDS_ARM_REST_CLEARANCE, 3 cm) over the table top z = 0,
 * for a right and a left hand. */
static void test_world_default_start_clears_the_table(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        hands_scene s;
        parse(side ? HEAD "\"target\": {\"primitive\": {\"type\": \"sphere\", \"attributes\": {\"r\": 0.04}}}, \"hand\": {\"side\": \"left\"}}"
                   : HEAD "\"target\": {\"primitive\": {\"type\": \"sphere\", \"attributes\": {\"r\": 0.04}}}}",
              &s);
        hands_scene_world *w = NULL;
        assert_int_equal(hands_scene_world_create(&s, NULL, &w, NULL), HANDS_OK);
        hands_vec3 joints[HANDS_JOINT_COUNT];
        assert_int_equal(hands_hand_joint_positions(w->hand, &w->hand_start, &w->arm_start_pose.palm, joints, NULL),
                         HANDS_OK);
        for (int j = 0; j < HANDS_JOINT_COUNT; j++)
            if (joints[j].z < HANDS_ARM_REST_CLEARANCE)
                fail_msg("%s hand: %s at z = %.4f m", side ? "left" : "right", hands_joint_name(j), joints[j].z);
        assert_true(w->arm_start_pose.elbow.z >= HANDS_ARM_REST_CLEARANCE);
        /* and clear of the sphere at the origin: every joint farther than its radius (4 cm) */
        for (int j = 0; j < HANDS_JOINT_COUNT; j++)
            assert_true(v3_norm(v3_sub(joints[j], w->target_primitive.pose.pos)) > 0.04 + 0.02);
        hands_scene_world_destroy(w);
    }
}

/* A start and shoulder of the scene's own, a mesh target placed by its pose and one resting on
 * a box support. */
static void test_world_start_shoulder_and_mesh_target(void **state)
{
    (void)state;
    const char *dir = test_temp_dir();
    char box[600], text[2048];
    snprintf(box, sizeof box, "%s", box_obj(dir, "box.obj", 0.1, 0.05, 0.03, v3_make(0.5, 0.5, 0.5)));
    snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"%s\"},"
             "\"support\": {\"type\": \"box\", \"attributes\": {\"dx\": 1, \"dy\": 1, \"dz\": 0.04}, \"pose\": {\"position\": [0, 0, 0.7]}},"
             "\"arm\": {\"shoulder\": {\"position\": [-0.3, 0.2, 1.0]}, \"start\": [0.1, 0.2, 0.3, 1.0, 0.4, 0.1, -0.1]},"
             "\"hand\": {\"side\": \"left\", \"start\": \"flat\"}}", box);
    hands_scene s;
    parse(text, &s);
    hands_scene_world *w = NULL;
    hands_error e;
    if (hands_scene_world_create(&s, NULL, &w, &e) != HANDS_OK)
        fail_msg("%s", e.message);
    assert_false(w->target_is_primitive);
    assert_false(w->classify.force_type || w->classify.force_pose);
    hands_vec3 lo, hi;
    hands_mesh_bounds(w->target, &lo, &hi);
    assert_near(lo.z, 0.72, 1e-12); /* the box support's top: 0.7 + 0.04 / 2 */
    assert_near(lo.x + hi.x, 0, 1e-12);
    assert_near(hi.y - lo.y, 0.05, 1e-7); /* the importer reads single precision */
    assert_near(w->shoulder.y, 0.2, 0);
    assert_near(w->shoulder.z, 1.0, 0);
    assert_int_equal(hands_arm_model_params(w->arm)->side, HANDS_ARM_LEFT);
    assert_near(w->arm_start.q[3], 1.0, 0);
    assert_near(w->arm_start.q[6], -0.1, 0);
    /* the flat hand, from the system postures of an independently built left hand */
    hands_hand_model *left = test_hand_model(HANDS_LEFT);
    hands_system_postures *all = malloc(sizeof *all);
    assert_int_equal(hands_system_postures_compute(left, all, NULL), HANDS_OK);
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        assert_near(w->hand_start.q[j], all->posture[HANDS_POSTURE_FLAT].q[j], 0);
    free(all);
    hands_hand_model_destroy(left);
    hands_scene_world_destroy(w);
    /* the same file placed by a pose: as the file has it, then moved */
    snprintf(text, sizeof text, HEAD "\"target\": {\"mesh\": \"%s\", \"pose\": {\"position\": [0, 0, 0.1]}}}", box);
    parse(text, &s);
    assert_int_equal(hands_scene_world_create(&s, NULL, &w, NULL), HANDS_OK);
    hands_mesh_bounds(w->target, &lo, &hi);
    assert_near(lo.z, 0.5 - 0.015 + 0.1, 1e-7);
    assert_near(lo.x, 0.5 - 0.05, 1e-7);
    hands_scene_world_destroy(w);
    remove(box);
}

/* Failures name the part of the scene at fault, and leave nothing behind. */
static void test_world_errors(void **state)
{
    (void)state;
    struct {
        const char *text, *expect;
    } cases[] = {
        {HEAD "\"target\": {\"mesh\": \"/nonexistent/cup.obj\"}}", "/nonexistent/cup.obj"},
        {HEAD "\"target\": {\"primitive\": {\"type\": \"sphere\", \"attributes\": {\"r\": 0.04}}},"
              "\"obstacles\": [{\"name\": \"jar\", \"mesh\": \"/nonexistent/jar.obj\"}]}",
         "obstacles[0] (jar): "},
        {HEAD "\"target\": {\"primitive\": {\"type\": \"sphere\", \"attributes\": {\"r\": 0.04}}},"
              "\"arm\": {\"start\": [0, 0, 0, 0, 0, 0, 0.6]}}",
         "arm.start[6]: wrist-deviation 0.6 rad is outside its limits"},
        {HEAD "\"target\": {\"primitive\": {\"type\": \"sphere\", \"attributes\": {\"r\": 0.04}}},"
              "\"hand\": {\"start\": \"wave\"}}",
         "hand.start: 'wave' is not a system posture"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hands_scene s;
        parse(cases[i].text, &s);
        hands_scene_world *w = (hands_scene_world *)1;
        hands_error e;
        assert_int_not_equal(hands_scene_world_create(&s, NULL, &w, &e), HANDS_OK);
        assert_null(w);
        if (!strstr(e.message, cases[i].expect))
            fail_msg("case %zu: '%s' lacks '%s'", i, e.message, cases[i].expect);
    }
    /* made in code, past the reader's checks */
    hands_scene s;
    hands_scene_defaults(&s);
    s.target.primitive = (hands_primitive){HANDS_PRIMITIVE_SPHERE, {0.04, 0, 0}, hands_transform_identity()};
    strcpy(s.task.goal, "juggle");
    hands_scene_world *w = NULL;
    hands_error e;
    assert_int_equal(hands_scene_world_create(&s, NULL, &w, &e), HANDS_ERR_NOT_FOUND);
    assert_non_null(strstr(e.message, "task.goal: 'juggle'"));
    strcpy(s.task.goal, "pick");
    s.target.primitive.dims[0] = -1;
    assert_int_equal(hands_scene_world_create(&s, NULL, &w, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "target: "));
    s.target.primitive.dims[0] = 0.04;
    hands_scene_world_options o = hands_scene_world_options_defaults();
    o.primitive_segments = 2;
    assert_int_equal(hands_scene_world_create(&s, &o, &w, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "primitive_segments"));
    assert_int_equal(hands_scene_world_create(NULL, NULL, &w, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_scene_world_create(&s, NULL, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_scene_world_create(&s, NULL, &w, NULL), HANDS_OK);
    hands_scene_world_destroy(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pose_less_block_rests_on_the_table),
        cmocka_unit_test(test_every_primitive_rests_on_every_support),
        cmocka_unit_test(test_given_pose_obstacles_and_meshes),
        cmocka_unit_test(test_arm_and_hand_take_the_scenes_hand),
        cmocka_unit_test(test_hand_model_file_gives_the_arm_its_length),
        cmocka_unit_test(test_world_of_a_scene),
        cmocka_unit_test(test_world_default_start_clears_the_table),
        cmocka_unit_test(test_world_start_shoulder_and_mesh_target),
        cmocka_unit_test(test_world_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
