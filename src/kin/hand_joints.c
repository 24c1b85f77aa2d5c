/* The 26 WebXR / OpenXR joints as poses with radii (hands_hand_joint_poses in hand.h).
 * Computed on the right-hand chains: a joint is its position, its bone's direction and the
 * bone's flexion side (the y axis of the bone's DH frame, toward which the next joint flexes:
 * palmar for every digit bone); a left hand mirrors those vectors and rebuilds X = Y x Z, so
 * its frames stay right-handed as WebXR's are. */
#include <math.h>

#include "kin/hand_internal.h"

/* One joint before placement: position, bone direction, palmar side (palm frame, right hand). */
typedef struct joint_spec {
    v3 at, along, palmar;
    double radius;
} joint_spec;

static v3 frame_y(const rframe *f) { return v3_make(f->R.m[0][1], f->R.m[1][1], f->R.m[2][1]); }

static joint_spec joint(v3 at, v3 next, v3 palmar, double radius)
{
    joint_spec j = {at, v3_sub(next, at), palmar, radius};
    return j;
}

/* The joints of digit f in WebXR order (metacarpal .. tip); returns how many. */
static int digit_joints(const hands_hand_model *m, int f, const double *q, joint_spec *out)
{
    const hands_digit_spec *d = &m->spec.digit[f];
    rframe fr[HANDS_CHAIN_MAX];
    rframe tip = chain_fk(&m->chain[f], q, fr);
    v3 palm_side = v3_make(0, 0, -1);
    if (f == HANDS_THUMB) { /* CMC, MCP, IP, tip; bones: frames 2, 3 and the tip's */
        out[0] = joint(d->base.pos, fr[2].p, frame_y(&fr[2]), d->radius[2]);
        out[1] = joint(fr[2].p, fr[3].p, frame_y(&fr[3]), d->radius[3]);
        out[2] = joint(fr[3].p, tip.p, frame_y(&tip), d->radius[4]);
        out[3] = out[2], out[3].at = tip.p;
        return 4;
    }
    /* CMC (the metacarpal, fixed in the palm), MCP, PIP, DIP, tip; bones: frames 1, 2, tip */
    out[0] = joint(d->metacarpal, d->base.pos, palm_side, d->metacarpal_radius);
    out[1] = joint(d->base.pos, fr[1].p, frame_y(&fr[1]), d->radius[1]);
    out[2] = joint(fr[1].p, fr[2].p, frame_y(&fr[2]), d->radius[2]);
    out[3] = joint(fr[2].p, tip.p, frame_y(&tip), d->radius[3]);
    out[4] = out[3], out[4].at = tip.p;
    return 5;
}

/* Mirrors for the side, builds the WebXR axes, places by the palm pose. */
static hands_joint_pose place_joint(const hands_hand_model *m, const hands_transform *palm, const joint_spec *j)
{
    v3 at = hand_side_point(m, j->at), along = hand_side_point(m, j->along), palmar = hand_side_point(m, j->palmar);
    v3 z = v3_neg(v3_normalize_or(along, v3_make(1, 0, 0)));
    v3 y = v3_neg(palmar);
    y = v3_normalize_or(v3_sub(y, v3_scale(z, v3_dot(y, z))), v3_make(0, 0, 1));
    v3 x = v3_cross(y, z);
    m3 r = {{{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}}};
    xform t = xform_make(quat_from_m3(&r), at);
    hands_joint_pose out = {palm ? xform_mul(*palm, t) : t, j->radius};
    return out;
}

hands_status hands_hand_joint_poses(const hands_hand_model *model, const hands_hand_state *state,
                                    const hands_transform *palm_pose, hands_joint_pose *out, hands_error *err)
{
    hands_status st = hands__hand_state_check(model, state, out, "joint poses", err);
    if (st != HANDS_OK)
        return st;
    const hands_digit_spec *mid = &model->spec.digit[HANDS_MIDDLE];
    double half = 0.5 * model->spec.palm_thickness;
    v3 down = v3_make(0, 0, -1);
    joint_spec js = joint(v3_make(0, 0, 0), mid->metacarpal, down, half);
    out[0] = place_joint(model, palm_pose, &js);
    int k = 1;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        joint_spec d[5];
        int n = digit_joints(model, f, state->q + hands_finger_offset((hands_finger)f), d);
        for (int i = 0; i < n; i++)
            out[k++] = place_joint(model, palm_pose, &d[i]);
    }
    js = joint(v3_lerp(mid->metacarpal, mid->base.pos, 0.5), mid->base.pos, down, half);
    out[k] = place_joint(model, palm_pose, &js);
    return HANDS_OK;
}
