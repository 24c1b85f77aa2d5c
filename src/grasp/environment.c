/* The surfaces of a fitted primitive and what blocks them (see hands/environment.h). Each
 * surface is described by a small local parametrization (face), from which both its centre
 * and its sample points come, so the two always agree. */
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/environment.h"
#include "hands/mesh.h"

#define COS45 0.70710678118654752

typedef enum face_kind { FACE_PLANE, FACE_CAP, FACE_DISC, FACE_SIDE, FACE_CONE_SIDE, FACE_TUBE } face_kind;

/* How to walk a surface in the local frame. */
typedef struct face {
    face_kind kind;
    int axis, sign; /* PLANE, CAP: the local axis and side; DISC: sign of z */
    double phi0;    /* SIDE, CONE_SIDE, TUBE: direction around the axis (radians, local) */
    double psi0;    /* TUBE: angle around the tube (0 outer, pi inner, +-pi/2 the z sides) */
} face;

static v3 axis_vec(int a, double s) { return v3_make(a == 0 ? s : 0, a == 1 ? s : 0, a == 2 ? s : 0); }
static v3 around(double phi) { return v3_make(cos(phi), sin(phi), 0); }

/* Local point of a face at parameters (a, b) in [-1, 1]^2; (0, 0) is the centre. */
static v3 face_point(const hands_primitive *p, const face *f, double a, double b)
{
    const double *d = p->dims;
    switch (f->kind) {
    case FACE_PLANE: {
        int i = (f->axis + 1) % 3, j = (f->axis + 2) % 3;
        v3 q = axis_vec(f->axis, f->sign * 0.5 * d[f->axis]);
        return v3_add(q, v3_add(axis_vec(i, a * 0.4 * d[i]), axis_vec(j, b * 0.4 * d[j])));
    }
    case FACE_CAP: { /* polar angle up to 40 degrees at the rim of the grid */
        int i = (f->axis + 1) % 3, j = (f->axis + 2) % 3;
        double th = 0.7 * sqrt(a * a + b * b) / sqrt(2), az = atan2(b, a);
        v3 dir = v3_add(axis_vec(f->axis, f->sign * cos(th)),
                        v3_add(axis_vec(i, sin(th) * cos(az)), axis_vec(j, sin(th) * sin(az))));
        return v3_scale(dir, d[0]);
    }
    case FACE_DISC: { /* the base of a cone is the disc at -h/2 as well */
        double rr = 0.8 * d[0] * fmin(1, sqrt(a * a + b * b)), az = atan2(b, a);
        return v3_make(rr * cos(az), rr * sin(az), f->sign * 0.5 * d[1]);
    }
    case FACE_SIDE: return v3_add(v3_scale(around(f->phi0 + a * HANDS_PI / 6), d[0]), v3_make(0, 0, b * 0.4 * d[1]));
    case FACE_CONE_SIDE: {
        double z = b * 0.4 * d[1], rho = d[0] * (0.5 - z / d[1]);
        return v3_add(v3_scale(around(f->phi0 + a * HANDS_PI / 6), rho), v3_make(0, 0, z));
    }
    default: { /* TUBE */
        double phi = f->phi0 + a * HANDS_PI / 9, psi = f->psi0 + b * HANDS_PI / 6;
        return v3_add(v3_scale(around(phi), d[0] + d[1] * cos(psi)), v3_make(0, 0, d[1] * sin(psi)));
    }
    }
}

/* Local outward normal and length direction at a face's centre. */
static void face_frame(const hands_primitive *p, const face *f, v3 *n, v3 *t)
{
    const double *d = p->dims;
    switch (f->kind) {
    case FACE_PLANE: {
        int i = (f->axis + 1) % 3, j = (f->axis + 2) % 3;
        *n = axis_vec(f->axis, f->sign);
        *t = axis_vec(d[i] >= d[j] ? i : j, 1);
        return;
    }
    case FACE_CAP: *n = axis_vec(f->axis, f->sign), *t = axis_vec((f->axis + 1) % 3, 1); return;
    case FACE_DISC: *n = v3_make(0, 0, f->sign), *t = around(f->phi0); return;
    case FACE_SIDE: *n = around(f->phi0), *t = v3_make(0, 0, 1); return;
    case FACE_CONE_SIDE: {
        v3 u = around(f->phi0);
        *n = v3_normalize_or(v3_add(u, v3_make(0, 0, d[0] / d[1])), u);
        *t = v3_normalize_or(v3_add(v3_scale(u, -d[0]), v3_make(0, 0, d[1])), v3_make(0, 0, 1));
        return;
    }
    default:
        *n = v3_add(v3_scale(around(f->phi0), cos(f->psi0)), v3_make(0, 0, sin(f->psi0)));
        *t = around(f->phi0 + 0.5 * HANDS_PI);
        return;
    }
}

/* Direction u around the local z axis (see the header), as an angle in the local xy plane. */
static double u_angle(const hands_primitive *p, hands_vec3 reference)
{
    v3 z = quat_rotate(p->pose.rot, v3_make(0, 0, 1)), up = v3_make(0, 0, 1);
    v3 toward = v3_sub(reference, p->pose.pos);
    v3 first = p->type == HANDS_PRIMITIVE_TORUS ? toward : up, second = p->type == HANDS_PRIMITIVE_TORUS ? up : toward;
    v3 cand[2] = {first, second};
    for (int k = 0; k < 2; k++) {
        v3 across = v3_sub(cand[k], v3_scale(z, v3_dot(cand[k], z)));
        if (v3_norm(across) > 0.1 * v3_norm(cand[k]) && v3_norm(across) > 1e-12) {
            v3 l = quat_rotate(quat_conj(p->pose.rot), across);
            return atan2(l.y, l.x);
        }
    }
    return 0;
}

typedef struct spec {
    const char *name;
    face f;
    int opposite;
    bool end;
} spec;

/* The faces of p with names, opposites and which are the ends of the longest axis. */
static int specs(const hands_primitive *p, double u, spec *s)
{
    const double *d = p->dims;
    static const char *const axis_names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    static const char *const side_names[4] = {"side+u", "side-u", "side+v", "side-v"};
    const double quarter[4] = {0, HANDS_PI, 0.5 * HANDS_PI, -0.5 * HANDS_PI};
    int n = 0;
    switch (p->type) {
    case HANDS_PRIMITIVE_BLOCK:
    case HANDS_PRIMITIVE_SPHERE: {
        int longest = d[0] >= d[1] && d[0] >= d[2] ? 0 : (d[1] >= d[2] ? 1 : 2);
        for (int k = 0; k < 6; k++)
            s[n++] = (spec){axis_names[k], {p->type == HANDS_PRIMITIVE_BLOCK ? FACE_PLANE : FACE_CAP, k / 2, k % 2 ? -1 : 1, 0, 0},
                            k ^ 1, p->type == HANDS_PRIMITIVE_BLOCK && k / 2 == longest};
        return n;
    }
    case HANDS_PRIMITIVE_CYLINDER:
    case HANDS_PRIMITIVE_CONE: {
        bool cone = p->type == HANDS_PRIMITIVE_CONE, ends = d[1] > 2 * d[0];
        for (int k = 0; k < 4; k++)
            s[n++] = (spec){side_names[k], {cone ? FACE_CONE_SIDE : FACE_SIDE, 2, 0, u + quarter[k], 0}, k ^ 1, false};
        if (!cone)
            s[n++] = (spec){"end+z", {FACE_DISC, 2, 1, u, 0}, 5, ends};
        s[n] = (spec){cone ? "base" : "end-z", {FACE_DISC, 2, -1, u, 0}, cone ? -1 : 4, ends};
        return n + 1;
    }
    case HANDS_PRIMITIVE_TORUS: {
        static const char *const names[4] = {"outer", "inner", "+z", "-z"};
        for (int k = 0; k < 4; k++)
            s[n++] = (spec){names[k], {FACE_TUBE, 2, 0, u, quarter[k]}, k ^ 1, false};
        return n;
    }
    default: return 0;
    }
}

static void half_sizes(const hands_primitive *p, const face *f, double *hl, double *hw)
{
    const double *d = p->dims;
    switch (f->kind) {
    case FACE_PLANE: {
        double a = d[(f->axis + 1) % 3], b = d[(f->axis + 2) % 3];
        *hl = 0.5 * fmax(a, b), *hw = 0.5 * fmin(a, b);
        return;
    }
    case FACE_CAP: *hl = *hw = d[0] * COS45; return;
    case FACE_DISC: *hl = *hw = d[0]; return;
    case FACE_SIDE: *hl = 0.5 * d[1], *hw = d[0] * COS45; return;
    case FACE_CONE_SIDE: *hl = 0.5 * hypot(d[0], d[1]), *hw = 0.5 * d[0] * COS45; return;
    default: *hl = (d[0] + d[1] * cos(f->psi0)) * 0.5, *hw = d[1] * COS45; return;
    }
}

static unsigned world_tag(v3 n)
{
    return n.z >= COS45 ? HANDS_SURFACE_TOP : (n.z <= -COS45 ? HANDS_SURFACE_BOTTOM : HANDS_SURFACE_SIDE);
}

static int build(const hands_primitive *p, hands_vec3 reference, hands_surface *out, face *faces)
{
    if (hands_primitive_validate(p, NULL) != HANDS_OK)
        return 0;
    spec s[HANDS_SURFACE_MAX];
    int n = specs(p, u_angle(p, reference), s);
    for (int i = 0; i < n; i++) {
        hands_surface *o = &out[i];
        memset(o, 0, sizeof *o);
        snprintf(o->name, sizeof o->name, "%s", s[i].name);
        v3 nl, tl;
        face_frame(p, &s[i].f, &nl, &tl);
        o->center = xform_apply(p->pose, face_point(p, &s[i].f, 0, 0));
        o->normal = v3_normalize_or(quat_rotate(p->pose.rot, nl), v3_make(0, 0, 1));
        o->tangent = v3_normalize_or(quat_rotate(p->pose.rot, tl), v3_make(1, 0, 0));
        half_sizes(p, &s[i].f, &o->half_length, &o->half_width);
        o->opposite = s[i].opposite;
        o->tags = world_tag(o->normal) | (s[i].end ? HANDS_SURFACE_ENDS : 0u);
        o->touch_allowed = true;
        if (faces)
            faces[i] = s[i].f;
    }
    return n;
}

int hands_primitive_surfaces(const hands_primitive *p, hands_vec3 reference, hands_surface *out)
{
    return p && out ? build(p, reference, out, NULL) : 0;
}

/* ---- blocking ---- */

hands_environment_options hands_environment_options_defaults(void)
{
    hands_environment_options o = {0.005};
    return o;
}

/* p grown by t on every side (for the cone approximately: its slanted side moves out by at
 * least t). */
static hands_primitive grown(const hands_primitive *p, double t)
{
    hands_primitive g = *p;
    double *d = g.dims;
    switch (p->type) {
    case HANDS_PRIMITIVE_BLOCK: d[0] += 2 * t, d[1] += 2 * t, d[2] += 2 * t; break;
    case HANDS_PRIMITIVE_SPHERE: d[0] += t; break;
    case HANDS_PRIMITIVE_CYLINDER: d[0] += t, d[1] += 2 * t; break;
    case HANDS_PRIMITIVE_CONE: { /* base down by t, apex up by t * slant / r, side out by >= t */
        double up = t * hypot(d[0], d[1]) / d[0], h = d[1] + t + up;
        d[0] = (d[0] + t) * h / d[1], d[1] = h;
        g.pose.pos = xform_apply(p->pose, v3_make(0, 0, 0.5 * (up - t)));
        break;
    }
    default: d[1] += t; break;
    }
    return g;
}

#define MAX_BODIES (HANDS_SCENE_MAX_OBSTACLES + 1)

/* Index of the first body holding x (0 = the support, 1 + i = obstacle i), or -1. */
static int holder(v3 x, const hands_scene_support *support, const hands_primitive *bodies, int n, double tol)
{
    if (support && support->kind == HANDS_SUPPORT_PLANE && x.z <= support->height + tol)
        return 0;
    if (support && support->kind == HANDS_SUPPORT_BOX && hands_primitive_contains(&bodies[0], x))
        return 0;
    for (int i = 0; i < n; i++)
        if (hands_primitive_contains(&bodies[1 + i], x))
            return 1 + i;
    return -1;
}

int hands_environment_point_holder(hands_vec3 x, const hands_scene_support *support,
                                   const hands_environment_body *obstacles, int n, double tolerance)
{
    if (support && support->kind == HANDS_SUPPORT_PLANE && x.z <= support->height + tolerance)
        return 0;
    if (support && support->kind == HANDS_SUPPORT_BOX) {
        hands_primitive g = grown(&support->box, tolerance);
        if (hands_primitive_contains(&g, x))
            return 0;
    }
    for (int i = 0; obstacles && i < n; i++) {
        hands_primitive g = grown(&obstacles[i].primitive, tolerance);
        if (hands_primitive_contains(&g, x))
            return 1 + i;
    }
    return -1;
}

static void mark(hands_surface *s, const hands_primitive *target, const face *f, const hands_scene_support *support,
                 const hands_primitive *bodies, const hands_environment_body *obstacles, int n, double tol)
{
    static const double g[5] = {-1, -0.5, 0, 0.5, 1};
    int count[MAX_BODIES] = {0}, samples = 0, covered = 0;
    bool tube = f->kind == FACE_TUBE;
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 5; b++) {
            if ((f->kind == FACE_SIDE || f->kind == FACE_CONE_SIDE || tube) && (a % 2 || (tube && b % 2)))
                continue; /* 3 directions around the axis (x 5 heights, or x 3 around the tube) */
            int h = holder(xform_apply(target->pose, face_point(target, f, g[a], g[b])), support, bodies, n, tol);
            samples++;
            if (h >= 0)
                count[h]++, covered++;
        }
    int best = holder(s->center, support, bodies, n, tol);
    if (best < 0) /* the centre is free: the body holding most points */
        for (int i = 0; i <= n; i++)
            if (count[i] > 0 && (best < 0 || count[i] > count[best]))
                best = i;
    bool centre_held = holder(s->center, support, bodies, n, tol) >= 0;
    s->blocked_fraction = (double)covered / samples;
    s->blocked = centre_held || 2 * covered > samples;
    if (s->blocked)
        snprintf(s->blocked_by, sizeof s->blocked_by, "%s", best == 0 ? "support" : obstacles[best - 1].name);
}

hands_status hands_environment_gather(const hands_primitive *target, const hands_scene_support *support,
                                      const hands_environment_body *obstacles, int n, hands_vec3 shoulder,
                                      const hands_environment_options *opts, hands_environment *out,
                                      hands_error *err)
{
    hands_environment_options def = hands_environment_options_defaults();
    const hands_environment_options *o = opts ? opts : &def;
    if (!target || !out || (n > 0 && !obstacles) || n < 0 || n > HANDS_SCENE_MAX_OBSTACLES)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "environment: bad arguments (NULL or %d obstacles)", n);
    if (!(o->contact_tolerance >= 0 && o->contact_tolerance < 1))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "environment: contact_tolerance must be in [0, 1) m, got %g",
                           o->contact_tolerance);
    hands_status st = hands_primitive_validate(target, err);
    if (st != HANDS_OK)
        return st;
    hands_primitive bodies[MAX_BODIES];
    if (support && support->kind == HANDS_SUPPORT_BOX)
        bodies[0] = grown(&support->box, o->contact_tolerance);
    for (int i = 0; i < n; i++) {
        hands_error why; /* not err itself: its message is formatted into err */
        if ((st = hands_primitive_validate(&obstacles[i].primitive, &why)) != HANDS_OK)
            return hands__fail(err, st, "environment: obstacle %s: %s", obstacles[i].name, why.message);
        bodies[1 + i] = grown(&obstacles[i].primitive, o->contact_tolerance);
    }
    face faces[HANDS_SURFACE_MAX];
    memset(out, 0, sizeof *out);
    out->shoulder = shoulder;
    out->surface_count = build(target, shoulder, out->surfaces, faces);
    for (int i = 0; i < out->surface_count; i++) {
        hands_surface *s = &out->surfaces[i];
        mark(s, target, &faces[i], support, bodies, obstacles, n, o->contact_tolerance);
        s->distance_from_shoulder = v3_dist(s->center, shoulder);
    }
    return HANDS_OK;
}

/* ---- goal ---- */

bool hands_goal_allows_surface(const hands_goal *goal, unsigned tags)
{
    if (!goal)
        return true;
    if (tags & goal->keep_free)
        return false;
    return goal->touch == 0 || (tags & goal->touch) != 0;
}

void hands_environment_apply_goal(hands_environment *env, const hands_goal *goal)
{
    for (int i = 0; env && i < env->surface_count; i++)
        env->surfaces[i].touch_allowed = hands_goal_allows_surface(goal, env->surfaces[i].tags);
}

/* ---- scene objects ---- */

/* Scales m about the origin so that its largest extent is size: the factor, 0 for no extent. */
static double fit_mesh(hands_mesh *m, double size)
{
    double extent = hands_mesh_size(m);
    if (!(extent > 0))
        return 0;
    double k = size / extent;
    for (int i = 0; i < 3 * m->vertex_count; i++)
        m->vertices[i] *= k;
    return k;
}

hands_status hands_scene_object_load_mesh(const hands_scene_object *obj, bool default_placement, double ground,
                                          hands_mesh **out, double *fit, hands_error *err)
{
    if (fit)
        *fit = 1;
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "scene object: out is NULL");
    *out = NULL;
    if (!obj || !obj->is_mesh)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "scene object %s: not a mesh", obj ? obj->name : "(null)");
    hands_import_options io = hands_import_options_defaults();
    io.units = obj->units;
    io.scale = obj->scale > 0 ? obj->scale : 1.0;
    io.up = obj->y_up ? HANDS_UP_Y : HANDS_UP_Z;
    hands_mesh *m = NULL;
    hands_status st = hands_mesh_import(obj->mesh_path, &io, &m, NULL, err);
    if (st != HANDS_OK)
        return st;
    if (obj->fit_size > 0) {
        double k = fit_mesh(m, obj->fit_size);
        if (!(k > 0)) {
            hands_mesh_destroy(m);
            return hands__fail(err, HANDS_ERR_BAD_MESH, "%s: fit_size: the mesh has no extent to scale", obj->mesh_path);
        }
        if (fit)
            *fit = k;
    }
    xform place = obj->has_pose ? obj->pose : hands_transform_identity();
    if (!obj->has_pose && default_placement) {
        hands_vec3 lo, hi;
        hands_mesh_bounds(m, &lo, &hi);
        place.pos = v3_make(-0.5 * (lo.x + hi.x), -0.5 * (lo.y + hi.y), ground - lo.z);
    }
    for (int i = 0; i < m->vertex_count; i++) {
        double *v = m->vertices + 3 * i;
        v3 w = xform_apply(place, v3_make(v[0], v[1], v[2]));
        v[0] = w.x, v[1] = w.y, v[2] = w.z;
    }
    *out = m;
    return HANDS_OK;
}
