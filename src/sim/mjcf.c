/* The MJCF text of a grasp (mjcf.h): validation of the input and the options, the hand's
 * kinematic tree from the model's joint frames, the squeeze targets, the object's pieces. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/body.h"
#include "hands/query.h"
#include "hands/structure.h"
#include "sim/balance.h"
#include "sim/decompose.h"
#include "sim/mjcf.h"

/* ---- text ------------------------------------------------------------------------------ */

typedef struct sbuf {
    char *s;
    size_t n, cap;
    int failed;
} sbuf;

static void HANDS_PRINTF(2, 3) put(sbuf *b, const char *fmt, ...)
{
    if (b->failed)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->failed = 1;
            return;
        }
        if (b->s && b->n + (size_t)k < b->cap) {
            b->n += (size_t)k;
            return;
        }
        size_t cap = b->cap ? 2 * b->cap : 65536;
        while (cap < b->n + (size_t)k + 1)
            cap *= 2;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->failed = 1;
            return;
        }
        b->s = s, b->cap = cap;
    }
}

static void put_v3(sbuf *b, const char *name, v3 p)
{
    put(b, " %s='%.9g %.9g %.9g'", name, p.x, p.y, p.z);
}

/* ---- checks ----------------------------------------------------------------------------- */

static int positive(double x)
{
    return isfinite(x) && x > 0;
}

static hands_status check_options(const hands_sim_options *o, hands_error *err)
{
    const struct {
        const char *name;
        double v;
        int may_be_zero;
    } f[] = {{"stiffness", o->stiffness, 0},
             {"load_scale", o->load_scale, 1},   {"damping", o->damping, 1},
             {"armature", o->armature, 1},       {"torsional_friction", o->torsional_friction, 1},
             {"settle_time", o->settle_time, 1}, {"pull_time", o->pull_time, 0},
             {"gravity", o->gravity, 0},         {"pull_factor", o->pull_factor, 1},
             {"max_move", o->max_move, 0},       {"max_turn", o->max_turn, 0},
             {"timestep", o->timestep, 0},       {"impratio", o->impratio, 0},
             {"concavity", o->concavity, 1},     {"grip", o->grip, 1},
             {"grip_min", o->grip_min, 1},       {"grip_friction", o->grip_friction, 0},
             {"grip_safety", o->grip_safety, 1}, {"grip_max", o->grip_max, 0}};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        if (!(isfinite(f[i].v) && (f[i].v > 0 || (f[i].may_be_zero && f[i].v == 0))))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation options: %s = %g must be %s", f[i].name,
                               f[i].v, f[i].may_be_zero ? "finite and >= 0" : "finite and > 0");
    if (o->timestep > 0.01 || o->pull_time / o->timestep > 1e6 || o->settle_time / o->timestep > 1e6)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "simulation options: timestep %g s must be <= 0.01 s and take <= 1e6 steps per phase",
                           o->timestep);
    if (o->iterations < 1 || o->iterations > 1000 || o->noslip_iterations < 0 || o->noslip_iterations > 1000)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "simulation options: iterations %d must be in 1..1000, noslip_iterations %d in 0..1000",
                           o->iterations, o->noslip_iterations);
    if (o->max_hulls < 1 || o->max_hulls > 256)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation options: max_hulls %d must be in 1..256",
                           o->max_hulls);
    return HANDS_OK;
}

static hands_status check_input(const hands_sim_input *in, hands_error *err)
{
    if (!in || !in->hand || !in->state || !in->object)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: NULL input, hand, state or object");
    for (int i = 0; i < HANDS_HAND_DOF; i++)
        if (!isfinite(in->state->q[i]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: hand angle %d is not finite", i);
    hands_quat r = in->palm_pose.rot;
    if (!v3_isfinite(in->palm_pose.pos) || !isfinite(r.w) || !isfinite(r.x) || !isfinite(r.y) || !isfinite(r.z) ||
        fabs(quat_dot(r, r) - 1) > 1e-6)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: the palm pose is not a finite unit rotation");
    if (!positive(in->mass) || !positive(in->friction))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: mass %g kg and friction %g must be > 0",
                           in->mass, in->friction);
    const hands_mesh *m = in->object;
    if (m->vertex_count < 4 || m->triangle_count < 1 || !m->vertices || !m->triangles)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: the object mesh has %d vertices, %d triangles",
                           m->vertex_count, m->triangle_count);
    for (int i = 0; i < 3 * m->vertex_count; i++)
        if (!isfinite(m->vertices[i]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: object vertex %d is not finite", i / 3);
    for (int i = 0; i < 3 * m->triangle_count; i++)
        if (m->triangles[i] < 0 || m->triangles[i] >= m->vertex_count)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: object triangle %d has a bad index", i / 3);
    return HANDS_OK;
}

/* ---- the hand ------------------------------------------------------------------------------ */

#define SQUEEZE_MAX_ANGLE 0.3 /* rad: the largest joint offset a squeeze may ask for */

/* Joint j of digit f at the grasp: a point on its axis (the origin of the frame before its
 * link) and the unit axis positive angles turn about, found from the distal frame's turn when
 * the angle grows, so that mirrored (left) hands need no sign rule. */
static hands_status joint_axes(const hands_sim_input *in, hands_finger f, v3 *point, v3 *axis, hands_error *err)
{
    int off = hands_finger_offset(f), dof = hands_finger_dof(f);
    double q[HANDS_MAX_DOF];
    memcpy(q, &in->state->q[off], sizeof(double) * (size_t)dof);
    hands_digit_pose p, p2;
    hands_status st = hands_digit_fk(in->hand, f, q, &in->palm_pose, &p, err);
    for (int j = 0; j < dof && st == HANDS_OK; j++) {
        const double h = 1e-6;
        q[j] += h;
        st = hands_digit_fk(in->hand, f, q, &in->palm_pose, &p2, err);
        q[j] -= h;
        quat d = quat_mul(p2.frame[dof - 1].rot, quat_conj(p.frame[dof - 1].rot));
        v3 a = v3_make(d.x, d.y, d.z);
        axis[j] = v3_normalize_or(d.w < 0 ? v3_neg(a) : a, v3_make(0, 0, 1));
        point[j] = j == 0 ? p.base.pos : p.frame[j - 1].pos;
    }
    return st;
}

/* The hand's parts that touch the object, and which digit link each driven one is on. */
typedef struct grip {
    int count;
    sim_contact contact[SIM_BALANCE_MAX_CONTACTS];
    int digit[SIM_BALANCE_MAX_CONTACTS], link[SIM_BALANCE_MAX_CONTACTS];
    v3 force[SIM_BALANCE_MAX_CONTACTS]; /* N on the object */
} grip;

static void find_contacts(const hands_body *body, const hands_bvh *bvh, double d, grip *g)
{
    g->count = 0;
    for (int i = 0; i < body->count && g->count < SIM_BALANCE_MAX_CONTACTS; i++) {
        const hands_body_part *p = &body->part[i];
        int driven = p->kind == HANDS_BODY_LINK;
        if (!driven && p->kind != HANDS_BODY_METACARPAL && p->kind != HANDS_BODY_PALM &&
            !(p->kind == HANDS_BODY_ARM && p->link == 1))
            continue;
        hands_capsule cap = hands_body_part_query_capsule(p);
        hands_capsule_result r;
        if (hands_mesh_capsule_query(bvh, &cap, &r, NULL) != HANDS_OK || r.distance > d)
            continue;
        int k = g->count++;
        g->contact[k] = (sim_contact){r.mesh_point, r.normal, driven};
        g->digit[k] = driven ? p->digit : -1, g->link[k] = driven ? p->link : -1;
    }
}

/* The balanced grip: forces on the object whose net wrench is least, at the least friction of
 * grip_friction, 0.8 and 0.95 that leaves at most BALANCE_LEFT of the unit unbalanced;
 * the driven ones' normal parts summing to the grip force: grip x m g / friction, or what holds
 * the weight along the weakest of the six pulls grip_safety times, within [grip_min, grip_max x
 * m g]. */
#define BALANCE_LEFT 0.01
#define CAPACITY_LEFT 1e-3

static void balance_grip(const hands_sim_input *in, const hands_sim_options *o, v3 com, grip *g)
{
    static const double margins[] = {0.8, 0.95};
    static const v3 pulls[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    double scale = hands_mesh_radius(in->object, com);
    scale = scale > 0 ? scale : 1;
    double left = sim__balance(g->contact, g->count, com, in->friction * o->grip_friction, scale, g->force);
    for (int k = 0; k < 2 && left > BALANCE_LEFT; k++)
        if (margins[k] > o->grip_friction)
            left = sim__balance(g->contact, g->count, com, in->friction * margins[k], scale, g->force);
    double weight = in->mass * o->gravity, capacity = INFINITY, each[6];
    if (o->grip_safety > 0) {
        sim__capacity(g->contact, g->count, com, in->friction, scale, pulls, 6, CAPACITY_LEFT, each);
        for (int k = 0; k < 6; k++)
            capacity = fmin(capacity, each[k]);
    }
    double total = fmax(o->grip * weight / in->friction, capacity > 0 ? o->grip_safety * weight / capacity : 0);
    total = fmax(o->grip_min, fmin(total, o->grip_max * weight));
    for (int i = 0; i < g->count; i++)
        g->force[i] = v3_scale(g->force[i], total);
}

/* Digit f's joint offsets that press its links' contacts with their balanced forces: each joint's
 * torque from the forces beyond it (tau = axis . (p - joint) x f), over its gain. */
static void grip_delta(const grip *g, hands_finger f, const v3 *point, const v3 *axis, double kp, double *delta)
{
    for (int j = 0; j < hands_finger_dof(f); j++) {
        double tau = 0;
        for (int c = 0; c < g->count; c++)
            if (g->digit[c] == (int)f && g->link[c] >= j)
                tau += v3_dot(axis[j], v3_cross(v3_sub(g->contact[c].point, point[j]), g->force[c]));
        delta[j] = tau / kp;
    }
}

/* A joint's position gain: the thumb's, when it touches, is the touching fingers' together (it
 * presses against all of them). */
static double actuator_gain(const sim_plan *plan, hands_finger f)
{
    int fingers = 0;
    for (int k = HANDS_INDEX; k < HANDS_FINGER_COUNT; k++)
        fingers += (plan->touching_bits >> k) & 1u;
    if (f == HANDS_THUMB && (plan->touching_bits & HANDS_FINGER_BIT_THUMB))
        return plan->kp * fmax(1, fingers);
    return plan->kp;
}

static void put_capsule(sbuf *b, const char *name, const hands_capsule *c, v3 origin)
{
    put(b, "<geom name='%s' type='capsule' size='%.9g'", name, c->radius);
    put(b, " fromto='%.9g %.9g %.9g %.9g %.9g %.9g'/>\n", c->p0.x - origin.x, c->p0.y - origin.y, c->p0.z - origin.z,
        c->p1.x - origin.x, c->p1.y - origin.y, c->p1.z - origin.z);
}

/* Digit f as nested bodies, one per joint, each holding the capsule of its link. */
static hands_status put_digit(sbuf *b, const hands_sim_input *in, const hands_body *body,
                              const grip *g, hands_finger f, sim_plan *plan, hands_error *err)
{
    v3 point[HANDS_MAX_DOF], axis[HANDS_MAX_DOF];
    hands_status st = joint_axes(in, f, point, axis, err);
    if (st != HANDS_OK)
        return st;
    int dof = hands_finger_dof(f), off = hands_finger_offset(f);
    double delta[HANDS_MAX_DOF];
    grip_delta(g, f, point, axis, actuator_gain(plan, f), delta);
    const char *name = hands_finger_name(f);
    v3 parent = v3_make(0, 0, 0);
    for (int j = 0; j < dof; j++) {
        put(b, "<body name='%s%d'", name, j);
        put_v3(b, "pos", v3_sub(point[j], parent));
        put(b, ">\n<joint name='%s%d'", name, j);
        put_v3(b, "axis", axis[j]);
        put(b, "/>\n");
        int k = hands_body_find(body, HANDS_BODY_LINK, f, j);
        char gname[32];
        snprintf(gname, sizeof gname, "%s%d", name, j);
        if (k >= 0)
            put_capsule(b, gname, &body->part[k].capsule, point[j]);
        else /* a joint without a link of its own (the MCP abduction, the thumb's CMC axes) */
            put(b, "<inertial pos='0 0 0' mass='0.001' diaginertia='1e-8 1e-8 1e-8'/>\n");
        plan->state_index[plan->actuators] = off + j;
        plan->ctrl[plan->actuators++] = delta[j];
        parent = point[j];
    }
    for (int j = 0; j < dof; j++)
        put(b, "</body>\n");
    return HANDS_OK;
}

/* Every offset scaled by one factor so that none exceeds SQUEEZE_MAX_ANGLE: the balance kept. */
static void limit_offsets(sim_plan *plan)
{
    double largest = 0;
    for (int i = 0; i < plan->actuators; i++)
        largest = fmax(largest, fabs(plan->ctrl[i]));
    if (largest > SQUEEZE_MAX_ANGLE)
        for (int i = 0; i < plan->actuators; i++)
            plan->ctrl[i] *= SQUEEZE_MAX_ANGLE / largest;
}

/* The parts fixed to the world: metacarpals, the palm box and the forearm. */
static void put_fixed(sbuf *b, const hands_body *body)
{
    for (int i = 0; i < body->count; i++) {
        const hands_body_part *p = &body->part[i];
        char name[32];
        if (p->kind == HANDS_BODY_METACARPAL) {
            snprintf(name, sizeof name, "%s_metacarpal", hands_finger_name((hands_finger)p->digit));
            put_capsule(b, name, &p->capsule, v3_make(0, 0, 0));
        } else if (p->kind == HANDS_BODY_ARM && p->link == 1) {
            put_capsule(b, "forearm", &p->capsule, v3_make(0, 0, 0));
        } else if (p->kind == HANDS_BODY_PALM) {
            const hands_shape *s = &p->shape;
            put(b, "<geom name='palm' type='box'");
            put_v3(b, "size", s->half_extents);
            put_v3(b, "pos", s->pose.pos);
            put(b, " quat='%.12g %.12g %.12g %.12g'/>\n", s->pose.rot.w, s->pose.rot.x, s->pose.rot.y, s->pose.rot.z);
        }
    }
}

/* ---- the object ------------------------------------------------------------------------------ */

static void put_meshes(sbuf *b, const sim_hulls *h, v3 com)
{
    for (int i = 0; i < h->count; i++) {
        const sim_hull *p = &h->hull[i];
        put(b, "<mesh name='hull%d' vertex='", i);
        for (int v = 0; v < p->vertex_count; v++)
            put(b, "%s%.9g %.9g %.9g", v ? " " : "", p->vertices[3 * v] - com.x, p->vertices[3 * v + 1] - com.y,
                p->vertices[3 * v + 2] - com.z);
        put(b, "' face='");
        for (int t = 0; t < p->triangle_count; t++)
            put(b, "%s%d %d %d", t ? " " : "", p->triangles[3 * t], p->triangles[3 * t + 1], p->triangles[3 * t + 2]);
        put(b, "'/>\n");
    }
}

/* The free body at the centre of mass, with the mesh's own inertia (mass.h) and the pieces. */
static void put_object(sbuf *b, const sim_hulls *h, const hands_mass_properties *mp)
{
    const double(*I)[3] = mp->inertia;
    put(b, "<body name='object'");
    put_v3(b, "pos", mp->center_of_mass);
    put(b, ">\n<freejoint name='object'/>\n");
    put(b, "<inertial pos='0 0 0' mass='%.9g' fullinertia='%.9g %.9g %.9g %.9g %.9g %.9g'/>\n", mp->mass, I[0][0],
        I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]);
    for (int i = 0; i < h->count; i++)
        put(b, "<geom name='object%d' type='mesh' mesh='hull%d' class='object'/>\n", i, i);
    put(b, "</body>\n");
}

/* ---- the model --------------------------------------------------------------------------------- */

static void put_header(sbuf *b, const hands_sim_input *in, const hands_sim_options *o, double kp)
{
    put(b, "<mujoco model='hands-hold'>\n<compiler angle='radian' autolimits='true'/>\n");
    /* MuJoCo 2.2 sizes its arena from njmax when nstack is not given: about 235 MB here, whose
       zeroing cost more than the simulation; a grasp uses a few thousand numbers of it. Its
       dense constraint matrices are njmax^2: 500 rows (125 elliptic contacts) is ample. */
    put(b, "<size nconmax='120' njmax='500' nstack='300000'/>\n");
    put(b, "<option timestep='%.9g' gravity='0 0 0' cone='elliptic' impratio='%.9g' solver='Newton'"
           " iterations='%d' tolerance='1e-10' noslip_iterations='%d'/>\n",
        o->timestep, o->impratio, o->iterations, o->noslip_iterations);
    /* hand geoms collide with the object only (contype 1 against its conaffinity 1), never with
       each other: neighbouring fingers may touch in a grasp */
    put(b, "<default>\n<geom contype='1' conaffinity='0' condim='4' density='1000' friction='%.9g %.9g 0.0001'/>\n",
        in->friction, in->friction * o->torsional_friction);
    put(b, "<joint type='hinge' damping='%.9g' armature='%.9g'/>\n<position kp='%.9g'/>\n", o->damping, o->armature,
        kp);
    put(b, "<default class='object'><geom contype='0' conaffinity='1'/></default>\n</default>\n");
}

/* The actuators, their gains (actuator_gain) and the squeeze. */
static void put_actuators(sbuf *b, const sim_plan *plan)
{
    put(b, "<actuator>\n");
    for (int i = 0; i < plan->actuators; i++) {
        int s = plan->state_index[i];
        hands_finger f = HANDS_THUMB;
        while (f + 1 < HANDS_FINGER_COUNT && hands_finger_offset((hands_finger)(f + 1)) <= s)
            f = (hands_finger)(f + 1);
        if (actuator_gain(plan, f) != plan->kp)
            put(b, "<position joint='%s%d' kp='%.9g'/>\n", hands_finger_name(f), s - hands_finger_offset(f),
                actuator_gain(plan, f));
        else
            put(b, "<position joint='%s%d'/>\n", hands_finger_name(f), s - hands_finger_offset(f));
    }
    /* the squeeze as a keyframe, so that the text alone shows the test in MuJoCo's viewer */
    put(b, "</actuator>\n<keyframe><key name='squeeze' ctrl='");
    for (int i = 0; i < plan->actuators; i++)
        put(b, "%s%.9g", i ? " " : "", plan->ctrl[i]);
    put(b, "'/></keyframe>\n</mujoco>\n");
}

static hands_status write_model(sbuf *b, const hands_sim_input *in, const hands_sim_options *o,
                                const hands_mass_properties *mp, const sim_hulls *h, const hands_bvh *bvh, sim_plan *plan,
                                hands_error *err)
{
    hands_body body;
    hands_status st = hands_body_of_hand(in->hand, in->state, &in->palm_pose, &body, err);
    if (st == HANDS_OK && in->arm)
        st = hands_body_add_arm(&body, in->arm, NULL, err);
    if (st != HANDS_OK)
        return st;
    put_header(b, in, o, plan->kp);
    put(b, "<asset>\n");
    put_meshes(b, h, mp->center_of_mass);
    put(b, "</asset>\n<worldbody>\n");
    put_fixed(b, &body);
    grip g;
    find_contacts(&body, bvh, o->touch_distance, &g);
    for (int c = 0; c < g.count; c++)
        plan->touching_bits |= g.digit[c] >= 0 ? 1u << g.digit[c] : 0u;
    balance_grip(in, o, plan->com, &g);
    for (int f = 0; f < HANDS_FINGER_COUNT && st == HANDS_OK; f++)
        st = put_digit(b, in, &body, &g, (hands_finger)f, plan, err);
    limit_offsets(plan);
    put_object(b, h, mp);
    put(b, "</worldbody>\n");
    put_actuators(b, plan);
    return st;
}

hands_status sim__mjcf(const hands_sim_input *in, const hands_sim_options *o, char **xml, sim_plan *plan,
                       hands_error *err)
{
    if (!o || !xml || !plan)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: NULL argument");
    hands_status st = check_input(in, err);
    if (st == HANDS_OK)
        st = check_options(o, err);
    if (st != HANDS_OK)
        return st;
    hands_mass_options mo = hands_mass_options_defaults();
    mo.mass = in->mass;
    hands_mass_properties mp;
    st = hands_mesh_mass_properties(in->object, &mo, &mp, err);
    if (st != HANDS_OK)
        return st;
    /* one query tree for the decomposition's inside tests and the touching digits: the caller's */
    hands_bvh *own = NULL;
    const hands_bvh *bvh = in->object_tree;
    if (!bvh && (st = hands_bvh_build(in->object, NULL, &own, err)) != HANDS_OK)
        return st;
    bvh = bvh ? bvh : own;
    sim_hulls h;
    st = sim__decompose(in->object, bvh, o->max_hulls, o->concavity, &h, err);
    if (st != HANDS_OK) {
        hands_bvh_destroy(own);
        return st;
    }
    memset(plan, 0, sizeof *plan);
    plan->hulls = h.count;
    plan->com = mp.center_of_mass;
    plan->kp = o->stiffness * fmax(1, o->load_scale * in->mass * o->gravity);
    sbuf b = {NULL, 0, 0, 0};
    st = write_model(&b, in, o, &mp, &h, bvh, plan, err);
    sim__hulls_free(&h);
    hands_bvh_destroy(own);
    if (st == HANDS_OK && b.failed)
        st = hands__fail(err, HANDS_ERR_NO_MEMORY, "simulation: out of memory writing the model");
    if (st != HANDS_OK) {
        free(b.s);
        return st;
    }
    *xml = b.s;
    return HANDS_OK;
}
