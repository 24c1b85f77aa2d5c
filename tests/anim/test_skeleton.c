/* The exported skeleton: the WebXR joint tree under the arm (each digit a chain from the
 * wrist), leaves at the tips, and poses at a frame: the arm's shoulder and elbow, the hand's
 * joints from hands_hand_joint_poses, a per-joint rotation applied after the joint's own. */
#include <math.h>
#include <string.h>

#include "anim_fixture.h"

#include "anim/skeleton.h"

static void test_tree(void **state)
{
    (void)state;
    assert_string_equal(hands__skel_name(SKEL_UPPER_ARM), "upper-arm");
    assert_string_equal(hands__skel_name(SKEL_FOREARM), "forearm");
    assert_int_equal(hands__skel_parent(SKEL_UPPER_ARM), -1);
    assert_int_equal(hands__skel_parent(SKEL_FOREARM), SKEL_UPPER_ARM);
    assert_int_equal(hands__skel_parent(SKEL_HAND), SKEL_FOREARM);
    int tips = 0;
    for (int j = 1; j < HANDS_JOINT_COUNT; j++) {
        const char *name = hands_joint_name(j);
        assert_string_equal(hands__skel_name(SKEL_HAND + j), name);
        int p = hands__skel_parent(SKEL_HAND + j) - SKEL_HAND;
        /* a digit's first joint (a metacarpal) and the palm hang from the wrist, the others from
         * the joint before them, of the same digit */
        if (strstr(name, "metacarpal") || !strcmp(name, "palm"))
            assert_int_equal(p, 0);
        else
            assert_int_equal(strncmp(hands_joint_name(p), name, 5), 0), assert_int_equal(p, j - 1);
        tips += hands__skel_is_tip(SKEL_HAND + j);
        assert_int_equal(hands__skel_is_tip(SKEL_HAND + j), strstr(name, "-tip") != NULL);
    }
    assert_int_equal(tips, 5);
}

static void test_pose(void **state)
{
    (void)state;
    anim_fixture f;
    fixture_make(&f, 3, 30, 0, HANDS_RIGHT, 0);
    xform w[SKEL_BONES], turned[SKEL_BONES];
    double radius[HANDS_JOINT_COUNT];
    const hands_timeline_frame *fr = &f.timeline->frames[2];
    assert_int_equal(hands__skel_pose(&f.in, fr, NULL, w, radius, NULL), HANDS_OK);
    hands_arm_pose arm;
    hands_arm_fk(f.arm, fr->arm, &arm, NULL);
    assert_true(test_dist(w[SKEL_UPPER_ARM].pos, arm.shoulder) < 1e-12);
    assert_true(test_dist(w[SKEL_FOREARM].pos, arm.elbow) < 1e-12);
    hands_joint_pose jp[HANDS_JOINT_COUNT];
    hands_hand_joint_poses(f.hand, &fr->hand, &fr->palm, jp, NULL);
    for (int j = 0; j < HANDS_JOINT_COUNT; j++) {
        assert_true(test_dist(w[SKEL_HAND + j].pos, jp[j].pose.pos) < 1e-12);
        assert_near(radius[j], jp[j].radius, 0);
    }
    /* the humerus frame keeps the elbow fixed in it, the radius's the wrist, across frames */
    xform w0[SKEL_BONES];
    hands__skel_pose(&f.in, &f.timeline->frames[0], NULL, w0, NULL, NULL);
    v3 e0 = quat_rotate(quat_conj(w0[0].rot), v3_sub(w0[1].pos, w0[0].pos));
    v3 e2 = quat_rotate(quat_conj(w[0].rot), v3_sub(w[1].pos, w[0].pos));
    v3 r0 = quat_rotate(quat_conj(w0[1].rot), v3_sub(w0[2].pos, w0[1].pos));
    v3 r2 = quat_rotate(quat_conj(w[1].rot), v3_sub(w[2].pos, w[1].pos));
    assert_true(test_dist(e0, e2) < 1e-9 && test_dist(r0, r2) < 1e-9);
    /* an extra rotation per joint turns it and leaves its position */
    quat extra[HANDS_JOINT_COUNT];
    for (int j = 0; j < HANDS_JOINT_COUNT; j++)
        extra[j] = quat_from_axis_angle(v3_make(0, 0, 1), 0.5);
    hands__skel_pose(&f.in, fr, extra, turned, NULL, NULL);
    for (int j = 0; j < HANDS_JOINT_COUNT; j++) {
        assert_true(test_dist(turned[SKEL_HAND + j].pos, w[SKEL_HAND + j].pos) < 1e-15);
        assert_near(quat_angle_between(turned[SKEL_HAND + j].rot, w[SKEL_HAND + j].rot), 0.5, 1e-9);
    }
    assert_no_allocation(hands__skel_pose(&f.in, fr, extra, turned, NULL, NULL));
    fixture_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_tree), cmocka_unit_test(test_pose)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
