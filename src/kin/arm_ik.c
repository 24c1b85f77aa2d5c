/* Arm inverse kinematics: analytic seed (arm_seed.c), damped least-squares polish with limits
 * and a null-space pull (arm_dls.c), a second start if the first does not reach. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "kin/arm_ik.h"

#define N HANDS_ARM_JOINTS

const char *hands_arm_ik_status_name(hands_arm_ik_status s)
{
    return s == HANDS_ARM_IK_REACHED ? "reached" : "clamped";
}

hands_arm_ik_options hands_arm_ik_options_defaults(void)
{
    hands_arm_ik_options o;
    o.analytic_seed = 1;
    o.start = NULL;
    o.swivel_samples = 24;
    o.max_iterations = 100;
    o.orientation_weight = 0.1;
    o.damping = 1e-3;
    o.nullspace_gain = 0.05;
    o.extra_starts = 2;
    return o;
}

hands_status hands_arm_ik_workspace_create(hands_arm_ik_workspace **out, hands_error *err)
{
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_ik_workspace_create: NULL argument");
    *out = calloc(1, sizeof **out);
    if (!*out)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "hands_arm_ik_workspace_create: out of memory");
    return HANDS_OK;
}

void hands_arm_ik_workspace_destroy(hands_arm_ik_workspace *ws) { free(ws); }

static hands_status check_options(const hands_arm_ik_options *o, hands_error *err)
{
    if (o->swivel_samples < 8 || o->swivel_samples > 256)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: swivel_samples %d is outside 8..256",
                           o->swivel_samples);
    if (o->max_iterations < 0 || o->max_iterations > 100000)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: max_iterations %d is outside 0..100000",
                           o->max_iterations);
    if (!isfinite(o->orientation_weight) || o->orientation_weight <= 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: orientation_weight %g is not positive",
                           o->orientation_weight);
    if (!isfinite(o->damping) || o->damping <= 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: damping %g is not positive", o->damping);
    if (o->extra_starts < 0 || o->extra_starts > 2)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: extra_starts %d is outside 0..2", o->extra_starts);
    if (!(o->nullspace_gain >= 0 && o->nullspace_gain <= 1))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: nullspace_gain %g is outside 0..1",
                           o->nullspace_gain);
    if (o->start)
        for (int j = 0; j < N; j++)
            if (!isfinite(o->start[j]))
                return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: start angle of %s is not finite",
                                   hands_arm_joint_name(j));
    return HANDS_OK;
}

static hands_status check_target(const hands_transform *t, hands_error *err)
{
    quat r = t->rot;
    if (!v3_isfinite(t->pos))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: target position (%g, %g, %g) is not finite",
                           t->pos.x, t->pos.y, t->pos.z);
    if (!isfinite(r.w) || !isfinite(r.x) || !isfinite(r.y) || !isfinite(r.z))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm IK: target orientation is not finite");
    double n = sqrt(quat_dot(r, r));
    if (fabs(n - 1) > 1e-3)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "arm IK: target orientation (%g, %g, %g, %g) has norm %g, not a unit quaternion",
                           r.w, r.x, r.y, r.z, n);
    return HANDS_OK;
}

static int reached(const hands__arm_dls_out *d)
{
    return d->position_error <= HANDS_ARM_IK_POSITION_TOLERANCE && d->angle_error <= HANDS_ARM_IK_ANGLE_TOLERANCE;
}

static double weighted(const hands__arm_dls_out *d, double wr)
{
    return d->position_error * d->position_error + wr * wr * d->angle_error * d->angle_error;
}

hands_status hands_arm_ik_solve(const hands_arm_model *m, hands_arm_ik_workspace *ws, const hands_transform *target,
                                const hands_arm_ik_options *opt, hands_arm_ik_result *out, hands_error *err)
{
    if (!m || !ws || !target || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_ik_solve: NULL argument");
    hands_arm_ik_options o = opt ? *opt : hands_arm_ik_options_defaults();
    hands_status st = check_options(&o, err);
    if (st == HANDS_OK)
        st = check_target(target, err);
    if (st != HANDS_OK)
        return st;
    rframe tw = rframe_from_xform(xform_make(quat_normalize(target->rot), target->pos));
    rframe t = hands__arm_from_world(m, &tw);
    const double *start = o.start ? o.start : m->p.rest;

    double q[N], seed[N], q2[N];
    hands__arm_dls_out d, d2;
    if (o.analytic_seed)
        hands__arm_seed(m, &t, o.swivel_samples, seed);
    else
        memcpy(seed, start, sizeof seed);
    memcpy(q, seed, sizeof q);
    hands__arm_dls(m, &ws->s, &t, &o, q, &d);
    int iterations = d.iterations;
    /* further starts while not reached: the gimbal seed, then the given start or the rest posture */
    for (int attempt = 0; attempt < o.extra_starts && o.analytic_seed && !reached(&d); attempt++) {
        if (attempt == 0 && !hands__arm_seed_gimbal(m, &t, q2))
            continue;
        if (attempt == 1)
            memcpy(q2, start, sizeof q2);
        hands__arm_dls(m, &ws->s, &t, &o, q2, &d2);
        iterations += d2.iterations;
        if (weighted(&d2, o.orientation_weight) < weighted(&d, o.orientation_weight)) {
            memcpy(q, q2, sizeof q);
            d = d2;
        }
    }
    memcpy(out->q, q, sizeof q);
    out->status = reached(&d) ? HANDS_ARM_IK_REACHED : HANDS_ARM_IK_CLAMPED;
    out->position_error = d.position_error;
    out->angle_error = d.angle_error;
    rframe pw = hands__arm_to_world(m, &d.tool);
    out->palm = rframe_to_xform(&pw);
    out->iterations = iterations;
    return HANDS_OK;
}

#define SCREEN_REFUSE 0.05 /* rad^2 of hands__arm_violation */

int hands_arm_ik_screen(const hands_arm_model *m, const hands_transform *target, int samples, double *q)
{
    if (!m || !target || !q || samples < 8 || samples > 256 || check_target(target, NULL) != HANDS_OK)
        return 0;
    rframe tw = rframe_from_xform(xform_make(quat_normalize(target->rot), target->pos));
    rframe t = hands__arm_from_world(m, &tw);
    double d = v3_dist(t.p, m->right.base.p);
    if (d < m->dmin || d > m->dmax) { /* the elbow cannot make the distance */
        hands__arm_seed_coarse(m, &t, 8, q);
        return 0;
    }
    /* a quick refusal: no sample within 0.05 rad^2 of the limits (a joint 0.22 rad beyond)
     * leaves the search's refinements nothing to find but a window too narrow to matter */
    if (!hands__arm_seed_screen(m, &t, samples, SCREEN_REFUSE, q))
        return 0;
    if (hands__arm_violation(m, q) > 0)
        return 0;
    /* the seed is exact when the distance is within the elbow's range: check it, as the
     * polish would */
    rframe f = chain_fk(&m->right, q, NULL);
    m3 Ft = m3_transpose(&f.R), Re = m3_mul(&t.R, &Ft);
    quat e = quat_from_m3(&Re);
    double pe = v3_dist(f.p, t.p), ae = 2 * atan2(sqrt(e.x * e.x + e.y * e.y + e.z * e.z), fabs(e.w));
    return pe <= HANDS_ARM_IK_POSITION_TOLERANCE && ae <= HANDS_ARM_IK_ANGLE_TOLERANCE;
}

double hands_arm_ik_bend_excess(const hands_arm_model *m, const hands_transform *target)
{
    if (!m || !target || check_target(target, NULL) != HANDS_OK)
        return NAN;
    rframe tw = rframe_from_xform(xform_make(quat_normalize(target->rot), target->pos));
    rframe t = hands__arm_from_world(m, &tw);
    return hands__arm_bend_excess(m, &t);
}
