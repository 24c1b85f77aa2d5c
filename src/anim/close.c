/* The closing on the real mesh (motion.h, paper 4.6): digits move toward the completed pinch,
 * link i touching locks joints 0 .. i, contacts found by bisection on the step. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/motion.h"

hands_close_options hands_close_options_defaults(void)
{
    hands_close_options o = {0.025, 0.0005, false};
    return o;
}

/* The state of one closing: per joint the progress u along its path. */
typedef struct closing {
    const hands_hand_model *model;
    const hands_bvh *bvh;
    const hands_transform *palm;
    const hands_hand_state *from, *to, *fist;
    double u[HANDS_HAND_DOF];
    int locked[HANDS_FINGER_COUNT];  /* joints 0 .. locked[f] - 1 of digit f stop */
    int done[HANDS_FINGER_COUNT];
    double far[HANDS_BODY_MAX_PARTS]; /* distance a part was last found at, and ... */
    double moved[HANDS_BODY_MAX_PARTS]; /* ... how far it may have moved since */
    hands_body body;
    hands_close_options o;
    int digit_of[HANDS_HAND_DOF], joint_of[HANDS_HAND_DOF]; /* joint j is joint joint_of[j] of digit digit_of[j] */
} closing;

/* A digit that starts inside the object opens (progress below 0, at most to -1) until it is out
 * of it, so that the closing starts from a touch at worst. */
static hands_status open_out(closing *c, int f, hands_error *err);

/* Joint j at progress u: from -> to for u <= 1, then to -> fist; u < 0 opens past `from`, the
 * other way, inside the joint's limits. */
static double angle_at(const closing *c, int j, double u)
{
    if (u > 1)
        return c->to->q[j] + (u - 1) * (c->fist->q[j] - c->to->q[j]);
    double a = c->from->q[j] + u * (c->to->q[j] - c->from->q[j]);
    if (u >= 0)
        return a;
    const hands_digit_spec *d = &hands_hand_model_spec(c->model)->digit[c->digit_of[j]];
    int k = c->joint_of[j];
    return fmax(d->lower[k], fmin(d->upper[k], a));
}

static void state_of(const closing *c, hands_hand_state *s)
{
    *s = *c->from;
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        s->q[j] = angle_at(c, j, c->u[j]);
}

static double segment_motion(const hands_capsule *a, const hands_capsule *b)
{
    return fmax(v3_dist(a->p0, b->p0), v3_dist(a->p1, b->p1));
}

/* Distance of body part k to the mesh, or a lower bound of it when the part was far and cannot
 * have come near: the queries of far links cost nothing. */
static hands_status part_distance(closing *c, int k, hands_capsule_result *r, int *exact, hands_error *err)
{
    const hands_body_part *p = &c->body.part[k];
    if (c->far[k] - c->moved[k] > 4 * c->o.tolerance) {
        r->distance = c->far[k] - c->moved[k];
        *exact = 0;
        return HANDS_OK;
    }
    hands_status st = hands_mesh_capsule_query(c->bvh, &p->capsule, r, err);
    if (st == HANDS_OK)
        c->far[k] = r->distance, c->moved[k] = 0;
    *exact = 1;
    return st;
}

/* The body at the current progress; the motion of each part since the last one added to its
 * bound. */
static hands_status rebuild(closing *c, hands_error *err)
{
    hands_body before = c->body;
    hands_hand_state s;
    state_of(c, &s);
    hands_status st = hands_body_of_hand(c->model, &s, c->palm, &c->body, err);
    for (int k = 0; st == HANDS_OK && k < c->body.count; k++)
        c->moved[k] += segment_motion(&before.part[k].capsule, &c->body.part[k].capsule);
    return st;
}

/* The first link of digit f that touches (distance <= 0), -1 if none; its index in the body. */
static hands_status touching_link(closing *c, int f, int *link, int *part, hands_error *err)
{
    *link = -1, *part = -1;
    for (int k = 0; k < c->body.count; k++) {
        const hands_body_part *p = &c->body.part[k];
        if (p->kind != HANDS_BODY_LINK || p->digit != f)
            continue;
        hands_capsule_result r;
        int exact;
        hands_status st = part_distance(c, k, &r, &exact, err);
        if (st != HANDS_OK)
            return st;
        if (r.distance <= 0 && *link < 0)
            *link = p->link, *part = k;
    }
    return HANDS_OK;
}

/* Digit f's deepest link penetration at the current progress (0 when clear). */
static hands_status digit_depth(closing *c, int f, double *depth, hands_error *err)
{
    *depth = 0;
    for (int k = 0; k < c->body.count; k++) {
        const hands_body_part *p = &c->body.part[k];
        if (p->kind != HANDS_BODY_LINK || p->digit != f)
            continue;
        hands_capsule_result r;
        int exact;
        hands_status st = part_distance(c, k, &r, &exact, err);
        if (st != HANDS_OK)
            return st;
        *depth = fmax(*depth, -r.distance);
    }
    return HANDS_OK;
}

/* Moves the free joints of digit f from progress a to b (b > a) by the same amount each. */
static void set_progress(closing *c, int f, const double *base, double t)
{
    int o = hands_finger_offset((hands_finger)f), n = hands_finger_dof((hands_finger)f);
    for (int j = c->locked[f]; j < n; j++)
        c->u[o + j] = fmin(2, base[j] + t);
}

/* One step of digit f: advance, and on a touch bisect back to the first contact within the
 * tolerance and lock the joints up to the touching link. */
static hands_status step_digit(closing *c, int f, hands_error *err)
{
    int o = hands_finger_offset((hands_finger)f), n = hands_finger_dof((hands_finger)f);
    double base[HANDS_THUMB_DOF];
    for (int j = 0; j < n; j++)
        base[j] = c->u[o + j];
    set_progress(c, f, base, c->o.step);
    hands_status st = rebuild(c, err);
    int link, part;
    if (st == HANDS_OK)
        st = touching_link(c, f, &link, &part, err);
    if (st != HANDS_OK)
        return st;
    if (link < 0) {
        c->done[f] = c->u[o + n - 1] >= 2;
        return HANDS_OK;
    }
    double lo = 0, hi = c->o.step, depth = 0;
    for (int i = 0; i < 40; i++) { /* lo: clear, hi: touching; stop once hi is shallow enough */
        set_progress(c, f, base, hi);
        if ((st = rebuild(c, err)) != HANDS_OK || (st = digit_depth(c, f, &depth, err)) != HANDS_OK)
            return st;
        if (depth <= 0.8 * c->o.tolerance) /* a margin for the rounding of the depth */
            break;
        double mid = 0.5 * (lo + hi);
        set_progress(c, f, base, mid);
        if ((st = rebuild(c, err)) != HANDS_OK || (st = touching_link(c, f, &link, &part, err)) != HANDS_OK)
            return st;
        if (link < 0)
            lo = mid;
        else
            hi = mid;
    }
    set_progress(c, f, base, hi);
    if ((st = rebuild(c, err)) != HANDS_OK || (st = touching_link(c, f, &link, &part, err)) != HANDS_OK)
        return st;
    int first = f == HANDS_THUMB ? 2 : 1; /* the first link with a capsule */
    c->locked[f] = link >= 0 ? link + 1 : c->locked[f];
    c->done[f] = c->locked[f] >= n || link < first - 1;
    return HANDS_OK;
}

static hands_status open_out(closing *c, int f, hands_error *err)
{
    int o = hands_finger_offset((hands_finger)f), n = hands_finger_dof((hands_finger)f);
    double depth;
    hands_status st = digit_depth(c, f, &depth, err);
    for (double u = -c->o.step; st == HANDS_OK && depth > 0.8 * c->o.tolerance && u >= -1 - 1e-9; u -= c->o.step) {
        for (int j = 0; j < n; j++)
            c->u[o + j] = u;
        if ((st = rebuild(c, err)) == HANDS_OK)
            st = digit_depth(c, f, &depth, err);
    }
    return st;
}

/* The contacts and the deepest penetration at the end. */
static hands_status finish(closing *c, hands_close_result *out, hands_error *err)
{
    out->contact_count = 0;
    out->max_penetration = 0;
    out->touching = 0;
    for (int k = 0; k < c->body.count; k++) {
        const hands_body_part *p = &c->body.part[k];
        int palm = p->kind == HANDS_BODY_PALM;
        if (p->kind != HANDS_BODY_LINK && !(palm && c->o.palm))
            continue;
        hands_capsule_result r;
        hands_capsule cap = hands_body_part_query_capsule(p);
        hands_status st = hands_mesh_capsule_query(c->bvh, &cap, &r, err);
        if (st != HANDS_OK)
            return st;
        out->max_penetration = fmax(out->max_penetration, r.depth);
        if (r.distance > c->o.tolerance || out->contact_count >= HANDS_TIMELINE_MAX_CONTACTS)
            continue;
        hands_timeline_contact *t = &out->contacts[out->contact_count++];
        t->digit = palm ? -1 : p->digit, t->link = palm ? -1 : p->link;
        t->point = r.mesh_point, t->normal = r.normal, t->depth = r.depth;
        if (!palm)
            out->touching |= 1u << p->digit;
    }
    return HANDS_OK;
}

hands_status hands_close(const hands_hand_model *model, const hands_system_postures *sys, const hands_bvh *object,
                         const hands_transform *palm_pose, const hands_hand_state *from, const hands_hand_state *to,
                         unsigned digits, const hands_close_options *opts, hands_close_result *out, hands_error *err)
{
    hands_close_options o = opts ? *opts : hands_close_options_defaults();
    if (!model || !sys || !object || !palm_pose || !from || !to || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "close: NULL argument");
    if (!(o.step > 0 && o.step <= 0.5) || !(o.tolerance > 0 && o.tolerance < 0.01))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "close: step %g must lie in (0, 0.5], tolerance %g m in (0, 0.01)",
                           o.step, o.tolerance);
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        if (!isfinite(from->q[j]) || !isfinite(to->q[j]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "close: angle %d is not finite", j);
    static _Thread_local closing c;
    memset(&c, 0, sizeof c);
    c.model = model, c.bvh = object, c.palm = palm_pose, c.from = from, c.to = to, c.o = o;
    c.fist = &sys->posture[HANDS_POSTURE_FIST];
    for (int k = 0; k < HANDS_BODY_MAX_PARTS; k++)
        c.far[k] = -INFINITY;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        c.done[f] = !(digits & (1u << f));
    for (int f = 0, j = 0; f < HANDS_FINGER_COUNT; f++)
        for (int k = 0; k < hands_finger_dof((hands_finger)f); k++, j++)
            c.digit_of[j] = f, c.joint_of[j] = k;
    hands_status st = rebuild(&c, err);
    for (int f = 0; st == HANDS_OK && f < HANDS_FINGER_COUNT; f++)
        if (!c.done[f])
            st = open_out(&c, f, err);
    memset(out, 0, sizeof *out);
    state_of(&c, &out->path[out->path_count++]);
    for (int s = 0; st == HANDS_OK && s < (int)(2 / o.step) + 2; s++) {
        int active = 0;
        for (int f = 0; st == HANDS_OK && f < HANDS_FINGER_COUNT; f++)
            if (!c.done[f])
                active = 1, st = step_digit(&c, f, err);
        if (!active)
            break;
        out->steps++;
        if (out->path_count < HANDS_CLOSE_MAX_PATH)
            state_of(&c, &out->path[out->path_count++]);
    }
    if (st != HANDS_OK)
        return st;
    state_of(&c, &out->state);
    return finish(&c, out, err);
}
