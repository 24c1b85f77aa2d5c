/* The candidate families of each primitive (plan.h): where the thumb and the pinch finger
 * touch, which way the palm is, and how long the finger-side surface is across the fingers. */
#include <math.h>
#include <string.h>

#include "core/vecmath.h"
#include "grasp/plan_internal.h"

#define PI 3.14159265358979323846

static v3 unit(v3 v) { return v3_normalize_or(v, v3_make(1, 0, 0)); }

typedef struct sink {
    const hands_plan_part *part;
    int part_index;
    hands_axis_region region; /* the goal's place along the axis (the main part only) */
    hands_candidate *out;
    int capacity, *count;
} sink;

static int surface_named(const hands_environment *env, const char *name)
{
    for (int i = 0; i < env->surface_count; i++)
        if (!strcmp(env->surfaces[i].name, name))
            return i;
    return 0;
}

/* The environment surface a contact lies on: the torus's by the normal's role at that place of
 * the ring, the others' by the nearest normal (their surfaces are faces, caps or quarters). */
static int surface_of(const hands_plan_part *part, v3 point, v3 normal)
{
    const hands_environment *env = &part->env;
    const hands_primitive *p = &part->primitive;
    if (p->type == HANDS_PRIMITIVE_TORUS) {
        v3 n = quat_rotate(p->pose.rot, v3_make(0, 0, 1)), r = v3_sub(point, p->pose.pos);
        v3 e = v3_normalize_or(v3_madd(r, n, -v3_dot(r, n)), v3_make(1, 0, 0));
        double along = v3_dot(normal, n), out = v3_dot(normal, e);
        if (fabs(along) > fabs(out))
            return surface_named(env, along > 0 ? "+z" : "-z");
        return surface_named(env, out > 0 ? "outer" : "inner");
    }
    int best = 0;
    for (int i = 1; i < env->surface_count; i++)
        if (v3_dot(normal, env->surfaces[i].normal) > v3_dot(normal, env->surfaces[best].normal))
            best = i;
    return best;
}

/* One candidate: thumb at tp (outward normal tn), pinch finger at fp (fn), palm on side `palm`. */
static bool emit(const sink *s, hands_candidate_family fam, v3 tp, v3 tn, v3 fp, v3 fn, v3 palm, int side,
                 double free_length, v3 center)
{
    if (*s->count >= s->capacity)
        return false;
    hands_candidate *c = &s->out[*s->count];
    memset(c, 0, sizeof *c);
    c->index = (*s->count)++;
    c->part = s->part_index;
    c->family = fam;
    c->thumb_point = tp, c->thumb_normal = tn, c->finger_point = fp, c->finger_normal = fn;
    c->pinch = v3_normalize_or(v3_sub(fp, tp), v3_neg(tn));
    c->gap = v3_dot(v3_sub(fp, tp), c->pinch);
    c->palm = palm;
    c->palm_side = side;
    c->free_length = free_length;
    c->center = center;
    c->thumb_surface = surface_of(s->part, tp, tn);
    c->finger_surface = surface_of(s->part, fp, fn);
    c->status = HANDS_CANDIDATE_FEASIBLE;
    c->structure = HANDS_STRUCTURE_AUTO;
    c->cost = INFINITY;
    c->rank = -1;
    c->wrist = xform_make(quat_identity(), v3_make(0, 0, 0));
    c->thumb_turn = NAN;
    return true;
}

/* The finger-side face's length across the fingers (along pinch x palm). */
static double face_length(const hands_surface *f, v3 pinch, v3 palm)
{
    v3 row = v3_normalize_or(v3_cross(pinch, palm), v3_make(0, 0, 0)), bin = v3_cross(f->normal, f->tangent);
    return 2 * (fabs(v3_dot(row, f->tangent)) >= fabs(v3_dot(row, bin)) ? f->half_length : f->half_width);
}

/* A block: each face with its opposite, four palm sides (paper fig. 12). The contacts lie on
 * the faces' centre line across the palm side, at most FACE_REACH in from the edge the palm is
 * at: a hand over a tall box grips it near its top, where the thumb reaches (at the centre of
 * the generated 8 cm block's side, 4.8 cm down, the thumb landed on the top edge). */
#define FACE_REACH 0.025 /* m; 2 and 2.5 cm held the most of the generated blocks, 3 cm fewer */

static bool faces(const sink *s)
{
    const hands_environment *env = &s->part->env;
    for (int i = 0; i < env->surface_count; i++) {
        const hands_surface *t = &env->surfaces[i], *f = &env->surfaces[t->opposite];
        if (t->opposite < 0 || t->opposite >= env->surface_count)
            continue;
        v3 tan = t->tangent, bin = v3_cross(t->normal, t->tangent);
        v3 sides[4] = {tan, bin, v3_neg(tan), v3_neg(bin)};
        double half[4] = {t->half_length, t->half_width, t->half_length, t->half_width};
        for (int k = 0; k < 4; k++) {
            v3 pinch = v3_neg(t->normal);
            v3 shift = v3_scale(sides[k], fmax(0, half[k] - FACE_REACH));
            if (!emit(s, HANDS_FAMILY_FACES, v3_add(t->center, shift), t->normal, v3_add(f->center, shift), f->normal, sides[k], k,
                      face_length(f, pinch, sides[k]), s->part->center))
                return false;
            s->out[*s->count - 1].pinch = pinch;
        }
    }
    return true;
}

/* The axis frame of a cylinder or cone: axis a, u from the environment's first side quarter
 * (toward the shoulder or up, environment.h), v = a x u. */
static void axis_frame(const hands_plan_part *part, v3 *a, v3 *u, v3 *v)
{
    *a = quat_rotate(part->primitive.pose.rot, v3_make(0, 0, 1));
    v3 n = part->env.surfaces[surface_named(&part->env, "side+u")].normal; /* a cone's is slanted */
    *u = unit(v3_madd(n, *a, -v3_dot(n, *a)));
    *v = v3_cross(*a, *u);
}

/* Contact on the side at height z (from the centre, along a) in direction d across the axis. */
static void side_contact(const hands_primitive *p, v3 a, double z, v3 d, v3 *point, v3 *normal)
{
    double r = p->dims[0], h = p->dims[1];
    bool cone = p->type == HANDS_PRIMITIVE_CONE;
    double rho = cone ? r * (0.5 * h - z) / h : r;
    *point = v3_madd(v3_madd(p->pose.pos, a, z), d, rho);
    *normal = cone ? unit(v3_add(v3_scale(d, h), v3_scale(a, r))) : d;
}

/* The side grasps' heights along the axis, from the centre: where the goal wants the hand when
 * the axis is the primitive's longest (hand-over: an end, 3h/8 toward either; pull: the
 * middle, 0 and +-h/8), else 3 about the centre of mass's height zc (clamped to +-h/4, so that
 * the three stay inside): zc - h/4, zc, zc + h/4. Returns how many. */
static int side_heights(const sink *s, double h, double r, double zc, double *z)
{
    hands_axis_region region = h > 2 * r ? s->region : HANDS_AXIS_ANY;
    if (region == HANDS_AXIS_END) {
        z[0] = -3 * h / 8, z[1] = 3 * h / 8;
        return 2;
    }
    double c = region == HANDS_AXIS_MIDDLE ? 0 : fmax(-h / 4, fmin(h / 4, zc));
    double step = region == HANDS_AXIS_MIDDLE ? h / 8 : h / 4;
    z[0] = c - step, z[1] = c, z[2] = c + step;
    return 3;
}

static bool cylinder(const sink *s)
{
    const hands_primitive *p = &s->part->primitive;
    double r = p->dims[0], h = p->dims[1];
    bool cone = p->type == HANDS_PRIMITIVE_CONE;
    v3 a, u, v;
    axis_frame(s->part, &a, &u, &v);
    double heights[3];
    int nh = side_heights(s, h, r, v3_dot(v3_sub(s->part->center, p->pose.pos), a), heights);
    double side_len = cone ? sqrt(h * h + r * r) : h;
    for (int k = 0; k < 8; k++) { /* SIDE: palm directions around the axis */
        v3 palm = v3_add(v3_scale(u, cos(k * PI / 4)), v3_scale(v, sin(k * PI / 4)));
        for (int j = 0; j < nh; j++)
            for (int t = 1; t >= -1; t -= 2) {
                v3 d = v3_scale(v3_cross(a, palm), t), tp, tn, fp, fn; /* the thumb's side */
                double z = heights[j];
                side_contact(p, a, z, d, &tp, &tn);
                side_contact(p, a, z, v3_neg(d), &fp, &fn);
                /* the fingers beyond the pinch finger lie along pinch x palm (toward the little
                 * finger): the side's length that way from the pinch line is theirs */
                double toward = v3_dot(v3_cross(v3_neg(d), palm), a) > 0 ? 1 : -1;
                double room = (0.5 * h - toward * z) * side_len / h;
                if (!emit(s, HANDS_FAMILY_SIDE, tp, tn, fp, fn, palm, k, room, v3_madd(p->pose.pos, a, z)))
                    return false;
            }
    }
    for (int k = 0; k < 8; k++) /* TOP: pinch directions, the palm over either end */
        for (int e = 1; e >= -1; e -= 2) {
            v3 d = v3_add(v3_scale(u, cos(k * PI / 4)), v3_scale(v, sin(k * PI / 4))), tp, tn, fp, fn;
            /* a cone's pinch a quarter up from the end the palm is away from (near its
             * other end it is a point to pinch with one finger); a cylinder's a quarter from
             * the palm's end */
            double z = (cone ? -e : e) * h / 4, rho = cone ? r * (0.5 * h - z) / h : r;
            side_contact(p, a, z, d, &tp, &tn);
            side_contact(p, a, z, v3_neg(d), &fp, &fn);
            if (!emit(s, HANDS_FAMILY_TOP, tp, tn, fp, fn, v3_scale(a, e), k, PI * rho / 2, v3_madd(p->pose.pos, a, z)))
                return false;
        }
    if (cone)
        return true;
    v3 sides[4] = {u, v, v3_neg(u), v3_neg(v)};
    for (int e = 1; e >= -1; e -= 2) /* END: thumb on one disc, fingers on the other */
        for (int k = 0; k < 4; k++) {
            v3 tn = v3_scale(a, e), tp = v3_madd(p->pose.pos, a, e * h / 2), fp = v3_madd(p->pose.pos, a, -e * h / 2);
            if (!emit(s, HANDS_FAMILY_END, tp, tn, fp, v3_neg(tn), sides[k], k, 2 * r, p->pose.pos))
                return false;
        }
    return true;
}

/* A unit vector across d. */
static v3 across(v3 d)
{
    v3 e = v3_cross(d, v3_make(0, 0, 1));
    return v3_norm(e) > 0.3 ? unit(e) : unit(v3_cross(d, v3_make(1, 0, 0)));
}

static bool sphere(const sink *s)
{
    const hands_primitive *p = &s->part->primitive;
    double r = p->dims[0];
    for (int i = -1; i <= 1; i++)
        for (int j = -1; j <= 1; j++)
            for (int k = -1; k <= 1; k++) {
                if (!i && !j && !k)
                    continue;
                v3 d = quat_rotate(p->pose.rot, unit(v3_make(i, j, k))); /* the thumb's side */
                v3 e1 = across(d), e2 = v3_cross(d, e1);
                v3 palms[4] = {e1, e2, v3_neg(e1), v3_neg(e2)};
                for (int m = 0; m < 4; m++)
                    if (!emit(s, HANDS_FAMILY_AXIS, v3_madd(p->pose.pos, d, r), d, v3_madd(p->pose.pos, d, -r),
                              v3_neg(d), palms[m], m, PI * r / 2, p->pose.pos))
                        return false;
            }
    return true;
}

static bool torus(const sink *s)
{
    const hands_primitive *p = &s->part->primitive;
    double R = p->dims[0], r = p->dims[1], arc = s->part->arc;
    bool whole = !(arc > 0) || arc >= 2 * PI - 1e-9;
    int places = whole ? 8 : 5;
    v3 n = quat_rotate(p->pose.rot, v3_make(0, 0, 1)), x = quat_rotate(p->pose.rot, v3_make(1, 0, 0));
    v3 y = v3_cross(n, x);
    double span = R * (whole ? 2 * PI : arc);
    for (int i = 0; i < places; i++) {
        double th = whole ? i * PI / 4 : (-0.4 + 0.2 * i) * arc;
        v3 e = v3_add(v3_scale(x, cos(th)), v3_scale(y, sin(th))), t = v3_cross(n, e);
        v3 c = v3_madd(p->pose.pos, e, R);
        for (int m = 0; m < 2; m++) { /* HOOK: thumb outside, fingers inside the ring */
            v3 palm = m ? v3_neg(n) : n;
            if (!emit(s, HANDS_FAMILY_HOOK, v3_madd(c, e, r), e, v3_madd(c, e, -r), v3_neg(e), palm, m,
                      2 * (R - r), c))
                return false;
        }
        for (int k = 1; k >= -1; k -= 2) { /* RING: across the tube's thickness */
            v3 d = v3_scale(n, k), palms[3] = {e, t, v3_neg(t)};
            for (int m = 0; m < 3; m++) {
                v3 row = v3_cross(v3_neg(d), palms[m]);
                double len = fmin(fabs(v3_dot(row, t)) * span + fabs(v3_dot(row, e)) * 2 * r, 0.15);
                if (!emit(s, HANDS_FAMILY_RING, v3_madd(c, d, r), d, v3_madd(c, d, -r), v3_neg(d), palms[m], m, len, c))
                    return false;
            }
        }
    }
    return true;
}

bool hands__plan_families(const hands_plan_part *part, int part_index, hands_axis_region region, hands_candidate *out,
                          int capacity, int *count)
{
    sink s = {part, part_index, region, out, capacity, count};
    switch (part->primitive.type) {
    case HANDS_PRIMITIVE_BLOCK:
        return faces(&s);
    case HANDS_PRIMITIVE_CYLINDER:
    case HANDS_PRIMITIVE_CONE:
        return cylinder(&s);
    case HANDS_PRIMITIVE_SPHERE:
        return sphere(&s);
    case HANDS_PRIMITIVE_TORUS:
        return torus(&s);
    default:
        return true;
    }
}
