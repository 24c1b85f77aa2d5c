/* The exported skeleton (skeleton.h): names, parents and poses per frame. */
#include <string.h>

#include "anim/skeleton.h"
#include "core/error.h"

const char *hands__skel_name(int bone)
{
    if (bone == SKEL_UPPER_ARM)
        return "upper-arm";
    if (bone == SKEL_FOREARM)
        return "forearm";
    return hands_joint_name(bone - SKEL_HAND);
}

/* Hand joints: 0 wrist, 1..4 thumb, 5 + 5k .. 9 + 5k finger k, 25 palm. */
int hands__skel_parent(int bone)
{
    if (bone <= SKEL_UPPER_ARM || bone >= SKEL_BONES)
        return -1;
    if (bone == SKEL_FOREARM || bone == SKEL_HAND)
        return bone - 1;
    int j = bone - SKEL_HAND;
    int first = j == 1 || j == 25 || (j >= 5 && (j - 5) % 5 == 0);
    return first ? SKEL_HAND : bone - 1;
}

int hands__skel_is_tip(int bone)
{
    int j = bone - SKEL_HAND;
    return j == 4 || (j >= 5 && j < 25 && (j - 5) % 5 == 4);
}

hands_status hands__export_check(const hands_export_input *in, hands_error *err)
{
    if (!in || !in->timeline || !in->hand || !in->arm)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "export: the timeline, hand and arm are required");
    return hands_timeline_validate(in->timeline, err);
}

hands_status hands__skel_pose(const hands_export_input *in, const hands_timeline_frame *f, const quat *hand_rot,
                              xform *out, double *radius, hands_error *err)
{
    hands_arm_pose arm;
    hands_status st = hands_arm_fk(in->arm, f->arm, &arm, err);
    if (st != HANDS_OK)
        return st;
    hands_joint_pose jp[HANDS_JOINT_COUNT];
    if ((st = hands_hand_joint_poses(in->hand, &f->hand, &f->palm, jp, err)) != HANDS_OK)
        return st;
    out[SKEL_UPPER_ARM] = xform_make(quat_normalize(arm.frame[2].rot), arm.shoulder);
    out[SKEL_FOREARM] = xform_make(quat_normalize(arm.frame[4].rot), arm.elbow);
    for (int j = 0; j < HANDS_JOINT_COUNT; j++) {
        xform t = jp[j].pose;
        if (hand_rot)
            t.rot = quat_normalize(quat_mul(t.rot, hand_rot[j]));
        out[SKEL_HAND + j] = t;
        if (radius)
            radius[j] = jp[j].radius;
    }
    return HANDS_OK;
}
