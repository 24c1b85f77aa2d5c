/* The approach (motion.h, paper 4.4.5): the wrist path through the approach key position, its
 * minimum-jerk timing, the preshape schedule, and the clearance of every frame. */
#include <math.h>
#include <string.h>

#include "anim/motion_internal.h"
#include "core/vecmath.h"

double hands__minjerk(double t)
{
    t = fmax(0, fmin(1, t));
    return t * t * t * (10 + t * (-15 + 6 * t));
}

static v3 bezier(const hands__path *w, double s)
{
    double a = 1 - s;
    v3 p = v3_scale(w->p[0], a * a * a);
    p = v3_madd(p, w->p[1], 3 * a * a * s);
    p = v3_madd(p, w->p[2], 3 * a * s * s);
    return v3_madd(p, w->p[3], s * s * s);
}

void hands__path_make(hands__path *w, hands_vec3 start, hands_vec3 approach, hands_vec3 grasp)
{
    /* a cubic from the start to the approach position, arriving along the approach direction,
     * then straight on to the grasp: every control point lies in the plane of start, approach
     * and grasp, so the path is flat (straight seen edge-on) and curved seen from the side */
    v3 d = v3_normalize_or(v3_sub(grasp, approach), v3_make(0, 0, 0));
    double third = v3_dist(start, approach) / 3;
    /* lifting off first: toward the approach, raised across it within the plane (an arch, not
     * a hook into the approach position, and not back into the table) */
    v3 u = v3_normalize_or(v3_sub(approach, start), v3_make(0, 0, 0));
    v3 up = v3_normalize_or(v3_cross(v3_cross(u, v3_sub(grasp, approach)), u), v3_make(0, 0, 0));
    if (up.z < 0)
        up = v3_neg(up);
    w->p[0] = start, w->p[1] = v3_madd(v3_lerp(start, approach, 1.0 / 3), up, third);
    w->p[2] = v3_madd(approach, d, -third);
    w->p[3] = approach, w->grasp = grasp;
    w->len[0] = 0;
    v3 prev = start;
    for (int i = 1; i <= HANDS__PATH_SAMPLES; i++) {
        v3 p = bezier(w, (double)i / HANDS__PATH_SAMPLES);
        w->len[i] = w->len[i - 1] + v3_dist(prev, p);
        prev = p;
    }
    w->curve = w->len[HANDS__PATH_SAMPLES];
    w->length = w->curve + v3_dist(approach, grasp);
}

hands_vec3 hands__path_at(const hands__path *w, double f)
{
    double want = fmax(0, fmin(1, f)) * w->length;
    if (want >= w->curve) { /* the straight approach */
        double line = w->length - w->curve;
        return line > 0 ? v3_lerp(w->p[3], w->grasp, (want - w->curve) / line) : w->grasp;
    }
    int i = 1;
    while (i < HANDS__PATH_SAMPLES && w->len[i] < want)
        i++;
    double seg = w->len[i] - w->len[i - 1], t = seg > 0 ? (want - w->len[i - 1]) / seg : 0;
    return bezier(w, (i - 1 + t) / HANDS__PATH_SAMPLES);
}

void hands__hand_blend(const hands_hand_state *a, const hands_hand_state *b, double t, hands_hand_state *out)
{
    *out = *a;
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        out->q[j] = a->q[j] + t * (b->q[j] - a->q[j]);
}

void hands__hand_schedule(const hands__schedule *s, double tau, hands_hand_state *out)
{
    if (tau <= HANDS__PEAK_AT)
        hands__hand_blend(&s->start, &s->peak, hands__minjerk(tau / HANDS__PEAK_AT), out);
    else /* preshaped before the end, so that the last stretch moves it whole */
        hands__hand_blend(&s->peak, &s->preshape,
                          hands__minjerk((tau - HANDS__PEAK_AT) / (HANDS__PRESHAPED_AT - HANDS__PEAK_AT)), out);
}

double hands__aperture(const hands_hand_model *m, const hands_hand_state *s, hands_finger f)
{
    hands_digit_pose t, p;
    if (hands_digit_fk(m, HANDS_THUMB, s->q, NULL, &t, NULL) != HANDS_OK ||
        hands_digit_fk(m, f, s->q + hands_finger_offset(f), NULL, &p, NULL) != HANDS_OK)
        return 0;
    return v3_dist(t.tip, p.tip);
}

/* Least distance of a body to the support and obstacles (*who: the body's name) and to the
 * object's parts. */
hands_status hands__body_clearance(const hands_motion_input *in, const hands_body *b, double *to_world, double *to_object,
                                   const char **who, hands_error *err)
{
    hands_status st = HANDS_OK;
    *to_world = *to_object = INFINITY;
    *who = "";
    const hands_scene_support *sp = in->support;
    if (sp && sp->kind == HANDS_SUPPORT_PLANE)
        st = hands_body_plane_distance(b, v3_make(0, 0, 1), sp->height, to_world, NULL, err);
    else if (sp && sp->kind == HANDS_SUPPORT_BOX)
        st = hands_body_primitive_distance(b, &sp->box, to_world, NULL, err);
    if (sp)
        *who = "the support";
    for (int i = 0; st == HANDS_OK && i < in->obstacle_count; i++) {
        double d;
        st = hands_body_primitive_distance(b, &in->obstacles[i].primitive, &d, NULL, err);
        if (st == HANDS_OK && d < *to_world)
            *to_world = d, *who = in->obstacles[i].name;
    }
    for (int i = 0; st == HANDS_OK && i < in->part_count; i++) {
        double d;
        st = hands_body_primitive_distance(b, &in->parts[i].primitive, &d, NULL, err);
        *to_object = fmin(*to_object, d);
    }
    return st;
}
