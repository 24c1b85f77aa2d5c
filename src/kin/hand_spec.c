/* Validation of a hand description: every number finite, lengths non-negative, limits ordered,
 * the fingers built the way the paper's closed-form IK needs. Messages name the field with the
 * same path the JSON file uses. */
#include <math.h>
#include <stdio.h>

#include "core/error.h"
#include "kin/hand_internal.h"

#define ANGLE_EPS 1e-9

static hands_status check_finite(double v, const char *path, const char *field, hands_status code,
                                 hands_error *err)
{
    if (!isfinite(v))
        return hands__fail(err, code, "%s.%s: expected a finite number", path, field);
    return HANDS_OK;
}

static hands_status check_base(hands_digit_spec *d, const char *path, hands_status code, hands_error *err)
{
    v3 p = d->base.pos;
    quat q = d->base.rot;
    if (!v3_isfinite(p))
        return hands__fail(err, code, "%s.base.position: expected 3 finite numbers", path);
    if (!v3_isfinite(d->metacarpal))
        return hands__fail(err, code, "%s.metacarpal.position: expected 3 finite numbers", path);
    double n = sqrt(quat_dot(q, q));
    if (!isfinite(n) || fabs(n - 1.0) > 1e-3)
        return hands__fail(err, code, "%s.base.rotation: expected a unit quaternion [w, x, y, z], norm %g", path, n);
    d->base.rot = quat_normalize(q);
    if (!isfinite(d->metacarpal_radius) || d->metacarpal_radius < 0)
        return hands__fail(err, code, "%s.metacarpal.radius: expected a non-negative length", path);
    return HANDS_OK;
}

static hands_status check_link(const hands_digit_spec *d, int j, int finger, const char *path,
                               hands_status code, hands_error *err)
{
    char lp[96];
    snprintf(lp, sizeof lp, "%s.links[%d]", path, j);
    const hands_dh *l = &d->link[j];
    hands_status st;
    if ((st = check_finite(l->a, lp, "a", code, err)) || (st = check_finite(l->alpha, lp, "alpha", code, err)) ||
        (st = check_finite(l->d, lp, "d", code, err)) || (st = check_finite(l->theta, lp, "theta", code, err)) ||
        (st = check_finite(d->radius[j], lp, "radius", code, err)))
        return st;
    int phalanx = finger && j >= 1;
    if (phalanx ? !(l->a > 0) : l->a < 0)
        return hands__fail(err, code, "%s.a: expected a %s length, got %g", lp,
                           phalanx ? "positive" : "non-negative", l->a);
    if (d->radius[j] < 0)
        return hands__fail(err, code, "%s.radius: expected a non-negative length, got %g", lp, d->radius[j]);
    if (finger && j == 0 && (l->a != 0 || l->d != 0 || fabs(fabs(sin(l->alpha)) - 1) > ANGLE_EPS))
        return hands__fail(err, code,
                           "%s: the finger IK needs a = 0, d = 0, alpha = +-pi/2 (abduction axis meeting"
                           " the flexion axes)", lp);
    if (finger && j >= 1 && j < 3 && (l->d != 0 || fabs(sin(l->alpha)) > ANGLE_EPS || cos(l->alpha) < 0))
        return hands__fail(err, code, "%s: the finger IK needs d = 0 and alpha = 0 (planar flexion)", lp);
    /* the tip link's alpha only turns the pad about the distal bone (its axial rotation) */
    if (finger && j == 3 && (l->d != 0 || !(fabs(l->alpha) < HANDS_PI / 2)))
        return hands__fail(err, code, "%s: the finger IK needs d = 0, and the pad's axial rotation alpha"
                           " must lie inside (-pi/2, pi/2)", lp);
    if (finger && j == 3)
        return HANDS_OK; /* the coupled joint's limits follow from the coupling */
    if ((st = check_finite(d->lower[j], lp, "lower", code, err)) || (st = check_finite(d->upper[j], lp, "upper", code, err)))
        return st;
    if (d->lower[j] > d->upper[j])
        return hands__fail(err, code, "%s.lower: %g is above the upper limit %g", lp, d->lower[j], d->upper[j]);
    if (d->upper[j] - d->lower[j] >= 2 * HANDS_PI)
        return hands__fail(err, code, "%s: a joint range must be under 2 pi", lp);
    if (finger && j == 2 && !(d->upper[j] > d->lower[j]))
        return hands__fail(err, code, "%s: the finger IK needs a q3 range (lower < upper)", lp);
    return HANDS_OK;
}

static hands_status check_digit(hands_digit_spec *d, int f, hands_status code, hands_error *err)
{
    char path[48];
    snprintf(path, sizeof path, "fingers.%s", hands_finger_name((hands_finger)f));
    int finger = f != HANDS_THUMB;
    if (d->dof != hands_finger_dof((hands_finger)f))
        return hands__fail(err, code, "%s.links: expected %d links, got %d", path,
                           hands_finger_dof((hands_finger)f), d->dof);
    hands_status st = check_base(d, path, code, err);
    for (int j = 0; st == HANDS_OK && j < d->dof; j++)
        st = check_link(d, j, finger, path, code, err);
    if (st != HANDS_OK || !finger)
        return st;
    char cp[96];
    snprintf(cp, sizeof cp, "%s.coupling", path);
    hands_error cerr;
    if (hands_coupling_validate(&d->coupling, d->lower[2], d->upper[2], cp, &cerr) != HANDS_OK)
        return hands__fail(err, code, "%s", cerr.message);
    d->lower[3] = hands_coupling_eval(&d->coupling, d->lower[2], NULL);
    d->upper[3] = hands_coupling_eval(&d->coupling, d->upper[2], NULL);
    if (!isfinite(d->lower[3]) || !isfinite(d->upper[3]))
        return hands__fail(err, code, "%s: the coupling is not finite at the q3 limits", cp);
    return HANDS_OK;
}

hands_status hands__hand_spec_check(hands_hand_spec *spec, hands_status code, hands_error *err)
{
    if (spec->side != HANDS_RIGHT && spec->side != HANDS_LEFT)
        return hands__fail(err, code, "side: expected \"right\" or \"left\"");
    if (!isfinite(spec->hand_length) || !(spec->hand_length > 0))
        return hands__fail(err, code, "hand_length: expected a positive length");
    if (!isfinite(spec->hand_breadth) || !(spec->hand_breadth > 0))
        return hands__fail(err, code, "hand_breadth: expected a positive length");
    if (!isfinite(spec->palm_thickness) || spec->palm_thickness < 0)
        return hands__fail(err, code, "palm_thickness: expected a non-negative length");
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        hands_status st = check_digit(&spec->digit[f], f, code, err);
        if (st != HANDS_OK)
            return st;
    }
    return HANDS_OK;
}
