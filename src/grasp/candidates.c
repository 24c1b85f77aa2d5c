/* Grasp candidates and the contact-surface tests (plan.h): every pair of opposite surfaces,
 * the thumb on either, the palm on each of four sides; tests 1-4 in the paper's order. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/plan.h"

static const char *const test_names[HANDS_TEST_COUNT] = {"none", "reach", "spread", "free", "goal", "wrist", "clear"};

const char *hands_plan_test_name(hands_plan_test t)
{
    return (unsigned)t < HANDS_TEST_COUNT ? test_names[t] : NULL;
}

static void reject(hands_candidate *c, hands_plan_test t, double a, double b, double d)
{
    c->status = HANDS_CANDIDATE_REJECTED;
    c->rejected_by = t;
    c->numbers[0] = a, c->numbers[1] = b, c->numbers[2] = d;
}

/* Tests 1-4 on candidate c, stopping at the first that fails. */
static void run_tests(const hands_environment *env, const hands_candidate_options *o, hands_candidate *c)
{
    const hands_surface *t = &env->surfaces[c->thumb_surface], *f = &env->surfaces[c->finger_surface];
    double dt = t->distance_from_shoulder, df = f->distance_from_shoulder;
    double gap = fabs(v3_dot(v3_sub(f->center, t->center), c->pinch)); /* along the pinch line */
    if (dt > o->reach || df > o->reach)
        reject(c, HANDS_TEST_REACH, dt, df, o->reach);
    else if (gap > o->max_spread)
        reject(c, HANDS_TEST_SPREAD, gap, o->max_spread, 0);
    else if (t->blocked || f->blocked)
        reject(c, HANDS_TEST_FREE, t->blocked_fraction, f->blocked_fraction, 0);
    else if (!t->touch_allowed || !f->touch_allowed)
        reject(c, HANDS_TEST_GOAL, t->touch_allowed, f->touch_allowed, 0);
    else
        c->numbers[0] = t->touch_allowed, c->numbers[1] = f->touch_allowed, c->numbers[2] = 0;
}

hands_status hands_plan_candidates(const hands_environment *env, const hands_candidate_options *opts,
                                   hands_candidate *out, int *count, hands_error *err)
{
    if (!env || !opts || !out || !count)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "candidates: NULL argument");
    if (!(opts->reach > 0) || !isfinite(opts->reach) || !(opts->max_spread > 0) || !isfinite(opts->max_spread))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "candidates: reach %g m and max_spread %g m must be positive numbers", opts->reach,
                           opts->max_spread);
    int n = 0;
    for (int s = 0; s < env->surface_count; s++) {
        const hands_surface *t = &env->surfaces[s];
        if (t->opposite < 0 || t->opposite >= env->surface_count)
            continue;
        v3 tan = t->tangent, bin = v3_cross(t->normal, t->tangent);
        v3 sides[4] = {tan, bin, v3_neg(tan), v3_neg(bin)};
        for (int k = 0; k < 4 && n < HANDS_CANDIDATE_MAX; k++) {
            hands_candidate *c = &out[n];
            memset(c, 0, sizeof *c);
            c->index = n++;
            c->thumb_surface = s;
            c->finger_surface = t->opposite;
            c->pinch = v3_neg(t->normal);
            c->palm = sides[k];
            c->palm_side = k;
            c->structure = HANDS_STRUCTURE_AUTO;
            c->cost = INFINITY;
            c->wrist = xform_make(quat_identity(), v3_make(0, 0, 0));
            run_tests(env, opts, c);
        }
    }
    *count = n;
    return HANDS_OK;
}
