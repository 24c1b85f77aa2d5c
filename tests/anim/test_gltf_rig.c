/* The embedded WebXR rig: its 25 skin joints by WebXR name, bind poses equal to its nodes'
 * (the file's own node transforms, read here independently with the rig reader), the fit that
 * tells the rig's model (1.3 mm) from the default hand (15 mm), and the mesh copied whole. */
#include <string.h>

#include "anim_fixture.h"

#include "anim/gltf_rig.h"

static void test_rig_model(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        hands_hand_model *m = fixture_rig_model(side ? HANDS_LEFT : HANDS_RIGHT);
        gltf_rig rig;
        assert_int_equal(hands__rig_open(m, &rig, NULL), HANDS_OK);
        assert_int_equal(rig.skin_count, 25);
        assert_true(rig.fits);
        assert_true(rig.residual > 0 && rig.residual < 0.0015);
        /* the bind positions are the rig's joints as the rig reader reads them */
        hands_rig_joints joints;
        assert_int_equal(hands_rig_load(test_source_path(side ? "data/generic-hand/left.glb" : "data/generic-hand/right.glb"),
                                        &joints, NULL),
                         HANDS_OK);
        int seen[HANDS_JOINT_COUNT] = {0};
        for (int i = 0; i < rig.skin_count; i++) {
            int j = rig.skin_joint[i];
            assert_int_equal(seen[j]++, 0);
            assert_true(test_dist(rig.bind[j].pos, joints.position[j]) < 1e-6);
        }
        assert_int_equal(seen[25], 0); /* the rig has no palm joint */
        glb g;
        glb_init(&g);
        int ibm = -1;
        assert_int_equal(hands__rig_copy_mesh(&rig, &g, 0, &ibm), 0);
        assert_true(ibm >= 0);
        const cJSON *attrs = cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(cJSON_GetArrayItem(g.meshes, 0), "primitives"), 0), "attributes");
        assert_non_null(cJSON_GetObjectItem(attrs, "JOINTS_0"));
        assert_non_null(cJSON_GetObjectItem(attrs, "WEIGHTS_0"));
        assert_null(cJSON_GetObjectItem(attrs, "TEXCOORD_0")); /* plain colours: no texture */
        assert_int_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(g.accessors, ibm), "count")->valueint, 25);
        glb_free(&g);
        hands__rig_close(&rig);
        hands_hand_model_destroy(m);
    }
}

static void test_default_model(void **state)
{
    (void)state;
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    gltf_rig rig;
    assert_int_equal(hands__rig_open(m, &rig, NULL), HANDS_OK);
    assert_false(rig.fits);
    assert_true(rig.residual > 0.01);
    hands__rig_close(&rig);
    hands_hand_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_rig_model), cmocka_unit_test(test_default_model)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
