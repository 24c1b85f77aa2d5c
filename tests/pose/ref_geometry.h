/* Reference geometry for the pose tests, computed a different way from src/pose/capsules.c:
 * the distance between two segments by nested ternary search. |P(s) - Q(t)| is convex in (s, t)
 * (the norm of an affine map), so its minimum over t is convex in s and both searches converge
 * to the true minimum. Also the link capsules of a digit taken straight from its FK frames. */
#ifndef HANDS_TESTS_POSE_REF_GEOMETRY_H
#define HANDS_TESTS_POSE_REF_GEOMETRY_H

#include <math.h>

#include "hands/hand.h"

typedef struct ref_capsule {
    hands_vec3 a, b;
    double r;
} ref_capsule;

static inline hands_vec3 ref_lerp(hands_vec3 a, hands_vec3 b, double t)
{
    hands_vec3 p = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
    return p;
}

static inline double ref_dist(hands_vec3 a, hands_vec3 b)
{
    return sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

static inline double ref_point_segment(hands_vec3 p, hands_vec3 a, hands_vec3 b)
{
    double lo = 0, hi = 1;
    for (int i = 0; i < 100; i++) {
        double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
        if (ref_dist(p, ref_lerp(a, b, m1)) < ref_dist(p, ref_lerp(a, b, m2)))
            hi = m2;
        else
            lo = m1;
    }
    return ref_dist(p, ref_lerp(a, b, 0.5 * (lo + hi)));
}

static inline double ref_segment_distance(hands_vec3 p0, hands_vec3 p1, hands_vec3 q0, hands_vec3 q1)
{
    double lo = 0, hi = 1;
    for (int i = 0; i < 100; i++) {
        double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
        if (ref_point_segment(ref_lerp(p0, p1, m1), q0, q1) < ref_point_segment(ref_lerp(p0, p1, m2), q0, q1))
            hi = m2;
        else
            lo = m1;
    }
    return ref_point_segment(ref_lerp(p0, p1, 0.5 * (lo + hi)), q0, q1);
}

static inline double ref_capsule_gap(const ref_capsule *a, const ref_capsule *b)
{
    return ref_segment_distance(a->a, a->b, b->a, b->b) - a->r - b->r;
}

/* The capsules of digit f at q with a non-zero radius: link j runs from frame j (the base for
 * j = 0) to frame j + 1. Returns how many (at most 5). */
static inline int ref_digit_capsules(const hands_hand_model *m, hands_finger f, const double *q, ref_capsule *out)
{
    hands_digit_pose p;
    if (hands_digit_fk(m, f, q, NULL, &p, NULL) != HANDS_OK)
        return 0;
    const hands_digit_spec *d = &hands_hand_model_spec(m)->digit[f];
    int n = 0;
    for (int j = 0; j < p.dof; j++)
        if (d->radius[j] > 0) {
            out[n].a = j == 0 ? p.base.pos : p.frame[j - 1].pos;
            out[n].b = p.frame[j].pos;
            out[n].r = d->radius[j];
            n++;
        }
    return n;
}

/* A finger's metacarpal capsule (CMC -> MCP, fixed in the palm), in the palm frame of the
 * model's side; 0 for the thumb (its metacarpal is a link). */
static inline int ref_metacarpal_capsule(const hands_hand_model *m, hands_finger f, ref_capsule *out)
{
    const hands_hand_spec *s = hands_hand_model_spec(m);
    const hands_digit_spec *d = &s->digit[f];
    if (f == HANDS_THUMB || !(d->metacarpal_radius > 0))
        return 0;
    double k = s->side == HANDS_LEFT ? -1 : 1;
    out->a = (hands_vec3){d->metacarpal.x, k * d->metacarpal.y, d->metacarpal.z};
    out->b = (hands_vec3){d->base.pos.x, k * d->base.pos.y, d->base.pos.z};
    out->r = d->metacarpal_radius;
    return 1;
}

/* The least capsule gap between links of two different digits of a whole hand state: every
 * pair, finger metacarpals included, two metacarpals excepted (bones of one palm); with
 * touching = index .. little, the distal links of the thumb and that finger are left out too
 * (a pinch's tips touch on purpose). Brute force over all pairs. */
static inline double ref_hand_min_gap(const hands_hand_model *m, const hands_hand_state *st, int touching)
{
    ref_capsule c[HANDS_FINGER_COUNT][6];
    int n[HANDS_FINGER_COUNT], links[HANDS_FINGER_COUNT];
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        links[f] = ref_digit_capsules(m, (hands_finger)f, st->q + hands_finger_offset((hands_finger)f), c[f]);
        n[f] = links[f] + ref_metacarpal_capsule(m, (hands_finger)f, &c[f][links[f]]);
    }
    double best = INFINITY;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        for (int g = f + 1; g < HANDS_FINGER_COUNT; g++)
            for (int i = 0; i < n[f]; i++)
                for (int j = 0; j < n[g]; j++) {
                    if (i >= links[f] && j >= links[g])
                        continue;
                    if (f == HANDS_THUMB && g == touching && i == links[f] - 1 && j == links[g] - 1)
                        continue;
                    double d = ref_capsule_gap(&c[f][i], &c[g][j]);
                    best = d < best ? d : best;
                }
    return best;
}

#endif
