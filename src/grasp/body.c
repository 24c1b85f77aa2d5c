/* The hand and arm as collision shapes (body.h): capsules from the joint positions, the palm
 * box, and the plane and torus distances the support and the handles need. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/body.h"
#include "geom/tri_dist.h"

/* The rotation taking +Z to unit d (the half-way quaternion; d = -Z: a half turn about X). */
static quat z_to(v3 d)
{
    double w = 1 + d.z;
    if (w < 1e-12)
        return quat_make(0, 1, 0, 0);
    return quat_normalize(quat_make(w, -d.y, d.x, 0));
}

/* A capsule part from p0 to p1 (world), its shape centred between them along local z. */
static hands_body_part capsule_part(hands_body_kind kind, int digit, int link, v3 p0, v3 p1, double radius)
{
    hands_body_part b;
    memset(&b, 0, sizeof b);
    b.kind = kind, b.digit = digit, b.link = link;
    b.capsule.p0 = p0, b.capsule.p1 = p1, b.capsule.radius = radius;
    v3 d = v3_sub(p1, p0);
    double len = v3_norm(d);
    quat r = z_to(len > 0 ? v3_scale(d, 1 / len) : v3_make(0, 0, 1));
    b.shape = hands_shape_capsule(radius, 0.5 * len, xform_make(r, v3_lerp(p0, p1, 0.5)));
    return b;
}

/* The links of digit f that have a capsule (links[]), and in hands_hand_joint_positions' order
 * the joint its first bone starts at: the thumb's CMC (joint 1, link 2), a finger's MCP (joint
 * 5 f + 1, link 1); returns how many. */
static int digit_bones(const hands_digit_spec *d, hands_finger f, int *first, int *links)
{
    int n = 0;
    *first = f == HANDS_THUMB ? 1 : 5 * (int)f + 1;
    if (f == HANDS_THUMB) { /* CMC -> MCP (link 2), MCP -> IP (3), IP -> tip (4) */
        for (int i = 2; i < 5; i++)
            if (d->radius[i] > 0)
                links[n++] = i;
    } else { /* MCP -> PIP (link 1), PIP -> DIP (2), DIP -> tip (3) */
        for (int i = 1; i < 4; i++)
            if (d->radius[i] > 0)
                links[n++] = i;
    }
    return n;
}

hands_status hands_body_of_hand(const hands_hand_model *model, const hands_hand_state *state,
                                const hands_transform *palm_pose, hands_body *out, hands_error *err)
{
    if (!model || !state || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hand body: NULL argument");
    hands_vec3 j[HANDS_JOINT_COUNT];
    hands_status st = hands_hand_joint_positions(model, state, palm_pose, j, err);
    if (st != HANDS_OK)
        return st;
    const hands_hand_spec *sp = hands_hand_model_spec(model);
    hands_body *b = out; /* built in place: a body is 5 KB, copied on every pose otherwise */
    b->count = 0;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &sp->digit[f];
        int first, links[HANDS_MAX_DOF];
        int n = digit_bones(d, (hands_finger)f, &first, links);
        for (int i = 0; i < n; i++) {
            int bone = first + links[i] - (f == HANDS_THUMB ? 2 : 1);
            b->part[b->count++] = capsule_part(HANDS_BODY_LINK, f, links[i], j[bone], j[bone + 1], d->radius[links[i]]);
        }
    }
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &sp->digit[f];
        if (d->metacarpal_radius > 0)
            b->part[b->count++] = capsule_part(HANDS_BODY_METACARPAL, f, -1, j[5 * f], j[5 * f + 1], d->metacarpal_radius);
    }
    /* the palm: a box in the palm frame from the wrist to the nearest knuckle, across them */
    double x1 = INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &sp->digit[f];
        x1 = fmin(x1, d->base.pos.x);
        y0 = fmin(y0, d->base.pos.y - d->radius[1]);
        y1 = fmax(y1, d->base.pos.y + d->radius[1]);
    }
    if (sp->side == HANDS_LEFT) {
        double t = y0;
        y0 = -y1, y1 = -t;
    }
    hands_transform local = xform_make(quat_identity(), v3_make(0.5 * x1, 0.5 * (y0 + y1), 0));
    hands_transform pose = palm_pose ? xform_mul(*palm_pose, local) : local;
    hands_body_part palm;
    memset(&palm, 0, sizeof palm);
    palm.kind = HANDS_BODY_PALM, palm.digit = -1, palm.link = -1;
    palm.shape = hands_shape_box(v3_make(0.5 * x1, 0.5 * (y1 - y0), 0.5 * sp->palm_thickness), pose);
    b->part[b->count++] = palm;
    return HANDS_OK;
}

hands_status hands__body_of_digit(const hands_hand_model *model, hands_finger f, const double *q,
                                  const hands_transform *palm_pose, hands_body *out)
{
    hands_digit_pose dp;
    hands_status st = hands_digit_fk(model, f, q, palm_pose, &dp, NULL);
    if (st != HANDS_OK)
        return st;
    const hands_digit_spec *d = &hands_hand_model_spec(model)->digit[f];
    /* the joints hands_hand_joint_positions gives the digit's bones: a finger's MCP, PIP, DIP
     * and tip (links 1-3), the thumb's CMC, MCP, IP and tip (links 2-4) */
    int thumb = f == HANDS_THUMB;
    v3 pts[4] = {dp.base.pos, dp.frame[thumb ? 2 : 1].pos, dp.frame[thumb ? 3 : 2].pos, dp.tip};
    int first, links[HANDS_MAX_DOF], n = digit_bones(d, f, &first, links);
    out->count = 0;
    for (int i = 0; i < n; i++) {
        int bone = links[i] - (thumb ? 2 : 1);
        out->part[out->count++] = capsule_part(HANDS_BODY_LINK, (int)f, links[i], pts[bone], pts[bone + 1],
                                               d->radius[links[i]]);
    }
    return HANDS_OK;
}

hands_capsule hands_body_part_query_capsule(const hands_body_part *part)
{
    hands_capsule cap = part->capsule;
    if (part->kind == HANDS_BODY_PALM) {
        const hands_shape *b = &part->shape;
        v3 x = quat_rotate(b->pose.rot, v3_make(b->half_extents.x, 0, 0));
        cap.p0 = v3_sub(b->pose.pos, x), cap.p1 = v3_add(b->pose.pos, x);
        cap.radius = b->half_extents.z;
    }
    return cap;
}

hands_body_arm_options hands_body_arm_defaults(void)
{
    hands_body_arm_options o = {0.045, 0.035};
    return o;
}

hands_status hands_body_add_arm(hands_body *body, const hands_arm_pose *arm, const hands_body_arm_options *opts,
                                hands_error *err)
{
    hands_body_arm_options o = opts ? *opts : hands_body_arm_defaults();
    if (!body || !arm)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm body: NULL argument");
    if (!(o.upper_arm_radius >= 0 && o.forearm_radius >= 0 && isfinite(o.upper_arm_radius) && isfinite(o.forearm_radius)))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm body: radii %g, %g m must be finite and >= 0",
                           o.upper_arm_radius, o.forearm_radius);
    if (!v3_isfinite(arm->shoulder) || !v3_isfinite(arm->elbow) || !v3_isfinite(arm->wrist))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm body: the arm pose is not finite");
    if (body->count + 2 > HANDS_BODY_MAX_PARTS)
        return hands__fail(err, HANDS_ERR_LIMIT, "arm body: the body holds %d parts already", body->count);
    body->part[body->count++] = capsule_part(HANDS_BODY_ARM, -1, 0, arm->shoulder, arm->elbow, o.upper_arm_radius);
    body->part[body->count++] = capsule_part(HANDS_BODY_ARM, -1, 1, arm->elbow, arm->wrist, o.forearm_radius);
    return HANDS_OK;
}

int hands_body_find(const hands_body *body, hands_body_kind kind, int digit, int link)
{
    for (int i = 0; body && i < body->count; i++)
        if (body->part[i].kind == kind && body->part[i].digit == digit && body->part[i].link == link)
            return i;
    return -1;
}

/* ---- plane ------------------------------------------------------------------------------ */

hands_status hands_shape_plane_distance(const hands_shape *s, hands_vec3 n, double offset, double *distance,
                                        hands_vec3 *deepest, hands_error *err)
{
    if (!s || !distance || !v3_isfinite(n) || !isfinite(offset) || fabs(v3_norm(n) - 1) > 1e-9)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plane distance: NULL shape or a normal that is not unit");
    v3 c = s->pose.pos, low = c;
    v3 nl = quat_rotate(quat_conj(s->pose.rot), n); /* the normal in the shape's frame */
    switch (s->type) {
    case HANDS_SHAPE_SPHERE:
        low = v3_madd(c, n, -s->radius);
        break;
    case HANDS_SHAPE_CAPSULE: {
        v3 axis = quat_rotate(s->pose.rot, v3_make(0, 0, 1));
        double k = v3_dot(axis, n) > 0 ? -s->half_height : s->half_height;
        low = v3_madd(v3_madd(c, axis, k), n, -s->radius);
        break;
    }
    case HANDS_SHAPE_BOX: {
        v3 h = s->half_extents, corner = v3_make(nl.x > 0 ? -h.x : h.x, nl.y > 0 ? -h.y : h.y, nl.z > 0 ? -h.z : h.z);
        low = xform_apply(s->pose, corner);
        break;
    }
    case HANDS_SHAPE_HULL: {
        if (s->point_count < 1 || !s->points)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plane distance: a hull without points");
        double best = INFINITY;
        for (int i = 0; i < s->point_count; i++) {
            v3 p = v3_make(s->points[3 * i], s->points[3 * i + 1], s->points[3 * i + 2]);
            if (v3_dot(p, nl) < best)
                best = v3_dot(p, nl), low = xform_apply(s->pose, p);
        }
        break;
    }
    default:
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plane distance: shape type %d is not supported",
                           (int)s->type);
    }
    if (!v3_isfinite(low))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plane distance: the shape is not finite");
    *distance = v3_dot(low, n) - offset;
    if (deepest)
        *deepest = low;
    return HANDS_OK;
}

/* The least of a per-part distance over a body, and where. */
typedef hands_status (*part_distance)(const hands_body_part *part, const void *what, double *d, hands_error *err);

static hands_status least_over(const hands_body *body, part_distance fn, const void *what, double *distance, int *part,
                               hands_error *err)
{
    double best = INFINITY;
    int at = -1;
    for (int i = 0; i < body->count; i++) {
        double d;
        hands_status st = fn(&body->part[i], what, &d, err);
        if (st != HANDS_OK)
            return st;
        if (d < best)
            best = d, at = i;
    }
    *distance = best;
    if (part)
        *part = at;
    return HANDS_OK;
}

typedef struct plane {
    v3 normal;
    double offset;
} plane;

static hands_status part_plane(const hands_body_part *part, const void *what, double *d, hands_error *err)
{
    const plane *p = what;
    return hands_shape_plane_distance(&part->shape, p->normal, p->offset, d, NULL, err);
}

hands_status hands_body_plane_distance(const hands_body *body, hands_vec3 normal, double offset, double *distance,
                                       int *part, hands_error *err)
{
    if (!body || !distance)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plane distance: NULL body");
    plane p = {normal, offset};
    return least_over(body, part_plane, &p, distance, part, err);
}

/* ---- torus ------------------------------------------------------------------------------- */

/* Distance from local point p to the core circle (radius R in the z = 0 plane), and the nearest
 * circle point. */
static double circle_distance(v3 p, double R, v3 *on)
{
    /* sqrt, not hypot: coordinates are hand-sized, and hypot's overflow care costs 3 times
     * as much in the planner's innermost loop */
    double rho = sqrt(p.x * p.x + p.y * p.y);
    v3 u = rho > 1e-300 ? v3_make(p.x / rho, p.y / rho, 0) : v3_make(1, 0, 0);
    *on = v3_scale(u, R);
    return sqrt((rho - R) * (rho - R) + p.z * p.z);
}

static double along(v3 a, v3 b, double t, double R)
{
    v3 on;
    return circle_distance(v3_lerp(a, b, t), R, &on);
}

/* The minimum of along() in [lo, hi], to 1e-9 of the segment (1e-10 m on a hand's link), by
 * Brent's method (golden sections, parabolic steps where they fit) on its square: smooth even
 * where the capsule's core crosses the circle, so the parabolas converge in ~10 steps where
 * golden sections alone took 40. */
static double golden(v3 a, v3 b, double R, double lo, double hi)
{
    const double C = 0.3819660112501051, tol = 5e-10;
    double x = lo + C * (hi - lo), w = x, v = x, d = 0, e = 0;
    double fx = along(a, b, x, R), fw, fv;
    fx *= fx, fw = fv = fx;
    for (int it = 0; it < 100; it++) {
        double m = 0.5 * (lo + hi);
        if (fabs(x - m) <= 2 * tol - 0.5 * (hi - lo))
            break;
        int golden_step = 1;
        if (fabs(e) > tol) { /* a parabola through x, w, v */
            double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
            q = 2 * (q - r);
            if (q > 0)
                p = -p;
            q = fabs(q);
            double last = e;
            e = d;
            if (fabs(p) < fabs(0.5 * q * last) && p > q * (lo - x) && p < q * (hi - x)) {
                d = p / q, golden_step = 0;
                if (x + d - lo < 2 * tol || hi - (x + d) < 2 * tol)
                    d = m > x ? tol : -tol;
            }
        }
        if (golden_step)
            e = x >= m ? lo - x : hi - x, d = C * e;
        double u = fabs(d) >= tol ? x + d : x + (d > 0 ? tol : -tol), fu = along(a, b, u, R);
        fu *= fu;
        if (fu <= fx) {
            if (u >= x)
                lo = x;
            else
                hi = x;
            v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
        } else {
            if (u < x)
                lo = u;
            else
                hi = u;
            if (fu <= fw || w == x)
                v = w, fv = fw, w = u, fw = fu;
            else if (fu <= fv || v == x || v == w)
                v = u, fv = fu;
        }
    }
    return x;
}

hands_status hands_capsule_torus_distance(const hands_capsule *capsule, const hands_primitive *torus,
                                          double *distance, hands_vec3 *capsule_point, hands_vec3 *torus_point,
                                          hands_error *err)
{
    if (!capsule || !torus || !distance)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "capsule-torus distance: NULL argument");
    if (torus->type != HANDS_PRIMITIVE_TORUS)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "capsule-torus distance: the primitive is a %s",
                           hands_primitive_type_name(torus->type) ? hands_primitive_type_name(torus->type) : "?");
    hands_status st = hands_primitive_validate(torus, err);
    if (st != HANDS_OK)
        return st;
    if (!v3_isfinite(capsule->p0) || !v3_isfinite(capsule->p1) || !(capsule->radius >= 0) || !isfinite(capsule->radius))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "capsule-torus distance: bad capsule");
    double R = torus->dims[0], r = torus->dims[1];
    hands_transform inv = xform_inv(torus->pose);
    v3 a = xform_apply(inv, capsule->p0), b = xform_apply(inv, capsule->p1);
    /* the distance to the core circle along the segment has its minima at least about R apart:
     * samples R / 8 apart (8 .. 64 of them) separate them, the refinement does the rest */
    enum { SMAX = 64, KEEP = 3 };
    int S = (int)ceil(v3_dist(a, b) / (R / 8));
    S = S < 8 ? 8 : S > SMAX ? SMAX : S;
    double f[SMAX + 1];
    for (int i = 0; i <= S; i++)
        f[i] = along(a, b, (double)i / S, R);
    double best_t = 0, best = INFINITY;
    for (int k = 0; k < KEEP; k++) { /* the KEEP lowest local minima of the samples */
        int at = -1;
        for (int i = 0; i <= S; i++)
            if ((i == 0 || f[i] <= f[i - 1]) && (i == S || f[i] <= f[i + 1]) && (at < 0 || f[i] < f[at]))
                at = i;
        if (at < 0)
            break;
        double t = golden(a, b, R, fmax(0, (at - 1.0) / S), fmin(1, (at + 1.0) / S));
        double d = along(a, b, t, R);
        if (d < best)
            best = d, best_t = t;
        f[at] = INFINITY;
    }
    v3 p = v3_lerp(a, b, best_t), on;
    double core = circle_distance(p, R, &on);
    *distance = core - r - capsule->radius;
    v3 dir = core > 1e-300 ? v3_scale(v3_sub(p, on), 1 / core) : v3_make(0, 0, 1);
    v3 cp = core > r + capsule->radius ? v3_madd(p, dir, -capsule->radius) : p;
    v3 tp = core > r + capsule->radius ? v3_madd(on, dir, r) : on;
    if (capsule_point)
        *capsule_point = xform_apply(torus->pose, cp);
    if (torus_point)
        *torus_point = xform_apply(torus->pose, tp);
    return HANDS_OK;
}

/* ---- primitives ---------------------------------------------------------------------------- */

/* A convex primitive as a shape (the torus is not convex: -1). */
static int primitive_shape(const hands_primitive *p, hands_shape *s)
{
    const double *d = p->dims;
    switch (p->type) {
    case HANDS_PRIMITIVE_BLOCK: *s = hands_shape_box(v3_make(0.5 * d[0], 0.5 * d[1], 0.5 * d[2]), p->pose); return 0;
    case HANDS_PRIMITIVE_SPHERE: *s = hands_shape_sphere(d[0], p->pose); return 0;
    case HANDS_PRIMITIVE_CYLINDER: *s = hands_shape_cylinder(d[0], 0.5 * d[1], p->pose); return 0;
    case HANDS_PRIMITIVE_CONE: *s = hands_shape_cone(d[0], 0.5 * d[1], p->pose); return 0;
    default: return -1;
    }
}

hands_status hands_body_part_primitive_distance(const hands_body_part *part, const hands_primitive *p, double *distance,
                                                hands_error *err)
{
    if (!part || !p || !distance)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "body-primitive distance: NULL argument");
    hands_status st = hands_primitive_validate(p, err);
    if (st != HANDS_OK)
        return st;
    hands_shape s;
    if (primitive_shape(p, &s) == 0) {
        hands_convex_result r;
        st = hands_convex_query(&part->shape, &s, NULL, &r, err);
        if (st == HANDS_OK)
            *distance = r.distance;
        return st;
    }
    hands_capsule c = part->capsule;
    if (part->kind == HANDS_BODY_PALM) { /* the box's inscribed capsule along its longest axis */
        const hands_shape *b = &part->shape;
        v3 h = b->half_extents;
        double r = fmin(h.z, fmin(h.x, h.y));
        v3 ax = h.x >= h.y ? v3_make(h.x - r, 0, 0) : v3_make(0, h.y - r, 0);
        c.p0 = xform_apply(b->pose, v3_neg(ax)), c.p1 = xform_apply(b->pose, ax), c.radius = r;
    }
    return hands_capsule_torus_distance(&c, p, distance, NULL, NULL, err);
}

/* A part as a segment and a radius that hold it: a link's capsule; the palm's box in the capsule
 * along its longest axis whose radius reaches the box's far edges. */
static void part_capsule(const hands_body_part *part, v3 *p0, v3 *p1, double *radius)
{
    if (part->kind != HANDS_BODY_PALM) {
        *p0 = part->capsule.p0, *p1 = part->capsule.p1, *radius = part->capsule.radius;
        return;
    }
    v3 h = part->shape.half_extents, ax;
    if (h.x >= h.y && h.x >= h.z)
        ax = v3_make(h.x, 0, 0), *radius = sqrt(h.y * h.y + h.z * h.z);
    else if (h.y >= h.z)
        ax = v3_make(0, h.y, 0), *radius = sqrt(h.x * h.x + h.z * h.z);
    else
        ax = v3_make(0, 0, h.z), *radius = sqrt(h.x * h.x + h.y * h.y);
    *p0 = xform_apply(part->shape.pose, v3_neg(ax)), *p1 = xform_apply(part->shape.pose, ax);
}

/* How far the interval [a, b] lies outside [-h, h] (0 when they overlap). */
static double outside(double a, double b, double h)
{
    return fmax(0, fmax(fmin(a, b) - h, -h - fmax(a, b)));
}

/* A lower bound of the distance from segment a-b (in the primitive's frame) to the primitive:
 * each point of the segment is at least as far as the segment's interval lies outside the
 * solid's along an axis of its frame, and at least as far as it lies from a segment whose
 * capsule holds the solid (a cylinder's or cone's axis, a torus's ring as its thick disc). */
static double segment_bound(const hands_primitive *p, v3 a, v3 b)
{
    const double *d = p->dims;
    double s, t;
    switch (p->type) {
    case HANDS_PRIMITIVE_BLOCK:
        return fmax(outside(a.x, b.x, 0.5 * d[0]), fmax(outside(a.y, b.y, 0.5 * d[1]), outside(a.z, b.z, 0.5 * d[2])));
    case HANDS_PRIMITIVE_SPHERE:
        return sqrt(hands__segment_segment(a, b, v3_make(0, 0, 0), v3_make(0, 0, 0), &s, &t)) - d[0];
    case HANDS_PRIMITIVE_CYLINDER:
    case HANDS_PRIMITIVE_CONE: {
        double h = 0.5 * d[1];
        double radial = sqrt(hands__segment_segment(a, b, v3_make(0, 0, -h), v3_make(0, 0, h), &s, &t)) - d[0];
        return fmax(radial, outside(a.z, b.z, h));
    }
    case HANDS_PRIMITIVE_TORUS: {
        double radial = sqrt(hands__segment_segment(a, b, v3_make(0, 0, -d[1]), v3_make(0, 0, d[1]), &s, &t)) -
                        (d[0] + d[1]);
        return fmax(radial, outside(a.z, b.z, d[1]));
    }
    default: return -INFINITY;
    }
}

/* A lower bound of a part's distance to a primitive (segment_bound, less the part's radius). */
static double part_bound(const hands_body_part *part, const hands_primitive *p)
{
    v3 a, b;
    double r;
    part_capsule(part, &a, &b, &r);
    xform inv = xform_inv(p->pose);
    return segment_bound(p, xform_apply(inv, a), xform_apply(inv, b)) - r;
}

/* The least distance over the body to a primitive, branch and bound: the parts in the order
 * of their bounds (part_bound), stopping where the bound reaches the nearest found (the exact
 * queries, GJK or the torus's sampling, cost 20 to 100 times as much). *best comes in as a
 * distance already found elsewhere (INFINITY: none), which prunes as well; it goes out as the
 * least of it and the body's, *part the part that lowered it (-1: none did). */
static hands_status least_to_primitive(const hands_body *body, const hands_primitive *p, double *best, int *part,
                                       hands_error *err)
{
    hands_status st = hands_primitive_validate(p, err);
    double bound[HANDS_BODY_MAX_PARTS];
    int order[HANDS_BODY_MAX_PARTS], at = -1, n = body->count < HANDS_BODY_MAX_PARTS ? body->count : HANDS_BODY_MAX_PARTS;
    for (int i = 0; i < n; i++) { /* insertion sort by bound */
        double b = part_bound(&body->part[i], p);
        int j = i;
        while (j > 0 && bound[j - 1] > b)
            bound[j] = bound[j - 1], order[j] = order[j - 1], j--;
        bound[j] = b, order[j] = i;
    }
    for (int k = 0; st == HANDS_OK && k < n && !(bound[k] >= *best); k++) {
        double d;
        if ((st = hands_body_part_primitive_distance(&body->part[order[k]], p, &d, err)) == HANDS_OK && d < *best)
            *best = d, at = order[k];
    }
    if (part)
        *part = at;
    return st;
}

hands_status hands__body_primitive_least(const hands_body *body, const hands_primitive *p, double *least,
                                         hands_error *err)
{
    if (!body || !p || !least)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "body-primitive distance: NULL argument");
    return least_to_primitive(body, p, least, NULL, err);
}

hands_status hands_body_primitive_distance(const hands_body *body, const hands_primitive *p, double *distance,
                                           int *part, hands_error *err)
{
    if (!body || !distance)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "body-primitive distance: NULL body");
    if (!p)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "body-primitive distance: NULL primitive");
    *distance = INFINITY;
    return least_to_primitive(body, p, distance, part, err);
}
