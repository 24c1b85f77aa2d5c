/* Grasp candidates and the contact tests (plan.h): each part's families (families.c), then
 * tests 1-4 in the paper's order. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "grasp/plan_internal.h"

static const char *const test_names[HANDS_TEST_COUNT] = {"none", "reach", "spread", "free", "goal", "wrist", "clear"};
static const char *const status_names[] = {"feasible", "rejected", "untested"};
static const char *const family_names[HANDS_FAMILY_COUNT] = {"faces", "side", "top", "end", "axis", "hook", "ring"};

const char *hands_plan_test_name(hands_plan_test t)
{
    return (unsigned)t < HANDS_TEST_COUNT ? test_names[t] : NULL;
}

const char *hands_candidate_status_name(hands_candidate_status s)
{
    return (unsigned)s <= HANDS_CANDIDATE_UNTESTED ? status_names[s] : NULL;
}

const char *hands_candidate_family_name(hands_candidate_family f)
{
    return (unsigned)f < HANDS_FAMILY_COUNT ? family_names[f] : NULL;
}

hands_status hands_plan_part_make(const char *name, const hands_primitive *primitive, double arc, hands_vec3 center,
                                  bool main, const hands_scene_support *support, const hands_environment_body *obstacles,
                                  int n, hands_vec3 shoulder, const hands_goal *goal, hands_plan_part *out,
                                  hands_error *err)
{
    if (!name || !primitive || !out || !v3_isfinite(center) || !isfinite(arc))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plan part: NULL or non-finite argument");
    memset(out, 0, sizeof *out);
    snprintf(out->name, sizeof out->name, "%s", name);
    out->primitive = *primitive;
    out->arc = arc;
    out->center = center;
    out->main = main;
    hands_status st = hands_environment_gather(primitive, support, obstacles, n, shoulder, NULL, &out->env, err);
    if (st == HANDS_OK && goal)
        hands_environment_apply_goal(&out->env, goal);
    return st;
}

hands_status hands_plan_parts_from_classification(const hands_classification *cls, const hands_scene_support *support,
                                                  const hands_environment_body *obstacles, int n, hands_vec3 shoulder,
                                                  const hands_goal *goal, hands_plan_part *out, int capacity,
                                                  int *count, hands_error *err)
{
    if (!cls || !out || !count || capacity < 1)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plan parts: NULL argument or no room");
    *count = 0;
    if (cls->part_count < 2 || cls->forced) {
        *count = 1;
        return hands_plan_part_make("whole", &cls->primitive, cls->arc, cls->centroid, true, support, obstacles, n,
                                    shoulder, goal, out, err);
    }
    for (int i = 0; i < cls->part_count && i < capacity; i++) {
        const hands_classify_part *cp = &cls->parts[i];
        char name[HANDS_PART_NAME_MAX];
        if (i == 0)
            snprintf(name, sizeof name, "body");
        else if (cp->primitive.type == HANDS_PRIMITIVE_TORUS)
            snprintf(name, sizeof name, "handle");
        else
            snprintf(name, sizeof name, "part %d", i);
        v3 center = i == 0 ? cls->centroid : cp->primitive.pose.pos;
        hands_status st = hands_plan_part_make(name, &cp->primitive, cp->arc, center, i == 0, support, obstacles, n,
                                               shoulder, goal, &out[i], err);
        if (st != HANDS_OK)
            return st;
        ++*count;
    }
    return HANDS_OK;
}

static void reject(hands_candidate *c, hands_plan_test t, double a, double b, double d)
{
    c->status = HANDS_CANDIDATE_REJECTED;
    c->rejected_by = t;
    c->numbers[0] = a, c->numbers[1] = b, c->numbers[2] = d;
}

/* Surface tags of a contact judged by its world normal (as environment.h's), with the "ends"
 * of the surface it lies on. */
static unsigned contact_tags(v3 n, const hands_surface *s)
{
    const double c45 = 0.70710678118654752;
    unsigned t = n.z >= c45 ? HANDS_SURFACE_TOP : n.z <= -c45 ? HANDS_SURFACE_BOTTOM : HANDS_SURFACE_SIDE;
    return t | (s->tags & HANDS_SURFACE_ENDS);
}

/* Test 3 for one contact: 1 when blocked; *fraction what the numbers keep. */
static int blocked(const hands_plan_part *part, const hands_candidate_options *o, const hands_candidate *c, int thumb,
                   double *fraction)
{
    const hands_surface *s = &part->env.surfaces[thumb ? c->thumb_surface : c->finger_surface];
    if (c->family == HANDS_FAMILY_FACES) { /* the paper's surfaces: blocked over most of the face */
        *fraction = s->blocked_fraction;
        return s->blocked;
    }
    double tol = o->contact_tolerance > 0 ? o->contact_tolerance : 0.005;
    int h = hands_environment_point_holder(thumb ? c->thumb_point : c->finger_point, o->support, o->obstacles,
                                           o->obstacle_count, tol);
    *fraction = h >= 0;
    return h >= 0;
}

/* Test 4 for one contact. */
static int allowed(const hands_plan_part *part, const hands_candidate_options *o, const hands_candidate *c, int thumb)
{
    const hands_surface *s = &part->env.surfaces[thumb ? c->thumb_surface : c->finger_surface];
    if (!s->touch_allowed && (c->family == HANDS_FAMILY_FACES || !o->goal))
        return 0;
    if (!o->goal || !part->main)
        return 1;
    return hands_goal_allows_surface(o->goal, contact_tags(thumb ? c->thumb_normal : c->finger_normal, s));
}

/* Tests 1-4 on candidate c, stopping at the first that fails. */
static void run_tests(const hands_plan_part *part, const hands_candidate_options *o, hands_candidate *c)
{
    v3 sh = part->env.shoulder;
    double dt = v3_dist(c->thumb_point, sh), df = v3_dist(c->finger_point, sh), bt, bf;
    int free_t = !blocked(part, o, c, 1, &bt), free_f = !blocked(part, o, c, 0, &bf);
    int at = allowed(part, o, c, 1), af = allowed(part, o, c, 0);
    /* the palm over a surface the goal keeps free (a cup's opening) */
    int ap = !o->goal || !part->main || !(o->goal->keep_free & contact_tags(c->palm, &part->env.surfaces[0]) &
                                          ~HANDS_SURFACE_ENDS);
    if (dt > o->reach || df > o->reach)
        reject(c, HANDS_TEST_REACH, dt, df, o->reach);
    else if (c->gap > o->max_spread)
        reject(c, HANDS_TEST_SPREAD, c->gap, o->max_spread, 0);
    else if (!free_t || !free_f)
        reject(c, HANDS_TEST_FREE, bt, bf, 0);
    else if (!at || !af || !ap)
        reject(c, HANDS_TEST_GOAL, at, af, ap);
    else
        c->numbers[0] = at, c->numbers[1] = af, c->numbers[2] = ap;
}

hands_status hands_plan_candidates(const hands_plan_part *part, int part_index, const hands_candidate_options *opts,
                                   hands_candidate *out, int capacity, int *count, hands_error *err)
{
    if (!part || !opts || !out || !count || *count < 0 || (opts->obstacle_count > 0 && !opts->obstacles))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "candidates: NULL argument");
    if (!(opts->reach > 0) || !isfinite(opts->reach) || !(opts->max_spread > 0) || !isfinite(opts->max_spread))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "candidates: reach %g m and max_spread %g m must be positive numbers", opts->reach,
                           opts->max_spread);
    hands_status st = hands_primitive_validate(&part->primitive, err);
    if (st != HANDS_OK)
        return st;
    if (part->env.surface_count <= 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "candidates: part %s has no gathered environment", part->name);
    int first = *count;
    hands_axis_region region = opts->goal && part->main ? opts->goal->along_axis : HANDS_AXIS_ANY;
    bool room = hands__plan_families(part, part_index, region, out, capacity, count);
    for (int i = first; i < *count; i++)
        run_tests(part, opts, &out[i]);
    if (!room)
        return hands__fail(err, HANDS_ERR_LIMIT, "candidates: more than %d candidates (part %s)", capacity, part->name);
    return HANDS_OK;
}
