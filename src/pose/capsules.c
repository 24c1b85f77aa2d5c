/* Link capsules of the hand's digits and their closed-form distances. The pinch search calls
 * these a few dozen times per posture, so they use the geometry layer's exact segment-segment
 * distance rather than a GJK on capsules, which gives the same numbers at many times the cost. */
#include <math.h>

#include "geom/tri_dist.h"
#include "pose/pose_internal.h"

double hands__segment_distance(v3 p0, v3 p1, v3 q0, v3 q1)
{
    double s, t;
    return sqrt(hands__segment_segment(p0, p1, q0, q1, &s, &t));
}

double hands__capsule_gap(const pose_capsule *a, const pose_capsule *b)
{
    return hands__segment_distance(a->a, a->b, b->a, b->b) - a->radius - b->radius;
}

int hands__digit_capsules(const hands_hand_model *m, hands_finger f, const double *q, pose_capsule *caps)
{
    hands_digit_pose pose;
    if (!m || !q || hands_digit_fk(m, f, q, NULL, &pose, NULL) != HANDS_OK)
        return 0;
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    int n = 0;
    /* link i runs from frame i-1 (the base for i = 0) to frame i = pose.frame[i] */
    for (int i = 0; i < pose.dof; i++) {
        if (!(d->radius[i] > 0))
            continue;
        caps[n].a = i == 0 ? pose.base.pos : pose.frame[i - 1].pos;
        caps[n].b = pose.frame[i].pos;
        caps[n].radius = d->radius[i];
        n++;
    }
    return n;
}

static int all_capsules(const hands_hand_model *m, hands_finger f, const double *q, pose_capsule *caps, int *distal)
{
    int n = hands__digit_capsules(m, f, q, caps);
    *distal = n - 1;
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    if (f != HANDS_THUMB && d->metacarpal_radius > 0 && n > 0) {
        hands_vec3 a = d->metacarpal, b = d->base.pos;
        if (hands_hand_model_spec(m)->side == HANDS_LEFT)
            a.y = -a.y, b.y = -b.y;
        caps[n].a = a, caps[n].b = b, caps[n].radius = d->metacarpal_radius;
        n++;
    }
    return n;
}

int hands__digit_capsules_all(const hands_hand_model *m, hands_finger f, const double *q, pose_capsule *caps)
{
    int distal;
    return all_capsules(m, f, q, caps, &distal);
}

double hands__digits_min_gap_except(const hands_hand_model *m, hands_finger f, const double *qf, hands_finger g,
                                    const double *qg, int skip_distal)
{
    pose_capsule cf[HANDS_MAX_DOF + 1], cg[HANDS_MAX_DOF + 1];
    int df, dg, nf = all_capsules(m, f, qf, cf, &df), ng = all_capsules(m, g, qg, cg, &dg);
    double best = INFINITY;
    /* two metacarpals are bones of the one palm: they may touch, so they are not a pair */
    for (int i = 0; i < nf; i++)
        for (int j = 0; j < ng; j++)
            if (!(skip_distal && i == df && j == dg) && !(i > df && j > dg))
                best = fmin(best, hands__capsule_gap(&cf[i], &cg[j]));
    return best;
}

double hands__digits_min_gap(const hands_hand_model *m, hands_finger f, const double *qf, hands_finger g,
                             const double *qg)
{
    return hands__digits_min_gap_except(m, f, qf, g, qg, 0);
}
