/* The motion of a planned grasp (motion.h): transport with the preshape, closing on the mesh,
 * hold and lift, sampled into a timeline. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "anim/motion_internal.h"
#include "grasp/plan_internal.h"
#include "core/error.h"
#include "core/vecmath.h"

const char *hands_motion_phase_name(hands_motion_phase p)
{
    static const char *const names[HANDS_MOTION_PHASES] = {"approach", "close", "lift", "timeline"};
    return (unsigned)p < HANDS_MOTION_PHASES ? names[p] : NULL;
}

hands_motion_options hands_motion_options_defaults(void)
{
    hands_motion_options o;
    o.fps = 30;
    o.duration = 0;
    o.approach_distance = 0.06;
    o.close_duration = 0.35;
    o.hold = 0.4;
    o.lift = 0;
    o.lift_duration = 0.8;
    o.start_closure = 0.5;
    o.joint_speed = 8;
    o.place = false;
    o.place_at = v3_make(0, 0, 0);
    o.close = hands_close_options_defaults();
    return o;
}

static double now_ms(void)
{
    struct timespec t;
    timespec_get(&t, TIME_UTC);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static const char ARM_LIMITS[] = "the arm's limits (it cannot follow the path)";

typedef struct build {
    const hands_motion_input *in;
    hands_motion_options o;
    hands_arm_ik_workspace *ws;
    const hands_candidate *c;
    hands_finger pinch;
    hands_arm_pose start;
    hands_transform grasp; /* the palm at the grasp position */
    hands__schedule sched;
    hands__path path;
    int n_transport, n_close, n_hold, n_lift, n_place;
    hands_timeline *t;
    hands_motion_report rep;
    double start_clearance; /* m: of the start pose from the support and the obstacles */
    double start_core;      /* m: the start arm's lowest joint centre over a table top */
    hands_hand_state wide;  /* the widest the hand opens on the way */
    hands_hand_state given; /* the hand's start posture as given (rest by default) */
    hands_arm_model *reaching; /* the arm with the plan's posture as its natural one: the IK's
                                  null space pulls the elbow toward where it ends, not back to
                                  rest (where it lies on the table) */
} build;

static int frames_of(double seconds, double fps)
{
    return seconds > 0 ? (int)lround(seconds * fps) : 0;
}

/* The arm's IK for a palm pose, seeded at `seed` (on the way to the grasp: the joint-space
 * blend of the start and the plan's arm, so that the arm ends in the plan's posture), else from
 * the previous frame's angles: continuous; a jump beyond the joint speed is refused. Fills the
 * frame's arm angles and palm (the pose reached). */
/* One IK solve from start (closed-form seeds when `analytic`; `still`: no pull toward the
 * plan's posture in the null space); 1 when reached. */
static int solve(build *b, const hands_transform *target, const double *start, int analytic, int still,
                 hands_arm_ik_result *r, hands_error *err, hands_status *st)
{
    hands_arm_ik_options io = hands_arm_ik_options_defaults();
    io.analytic_seed = analytic;
    io.start = start;
    if (still)
        io.nullspace_gain = 0;
    if (!analytic)
        io.extra_starts = 0;
    *st = hands_arm_ik_solve(b->reaching, b->ws, target, &io, r, err);
    return *st == HANDS_OK && r->status == HANDS_ARM_IK_REACHED;
}

/* The largest change of a joint between two arm postures (rad). */
static double joint_step(const double *q, const double *prev)
{
    double step = 0;
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        step = fmax(step, fabs(q[j] - prev[j]));
    return step;
}

/* The elbow's height over a table top (m; +infinity without one). */
static double elbow_height(const build *b, const double *q)
{
    const hands_scene_support *sp = b->in->support;
    hands_arm_pose ap;
    if (!sp || sp->kind != HANDS_SUPPORT_PLANE || hands_arm_fk(b->in->arm, q, &ap, NULL) != HANDS_OK)
        return INFINITY;
    return ap.elbow.z - sp->height;
}

/* The arm's IK for a palm pose, seeded at `seed` (on the way to the grasp: the joint-space
 * blend of the start and the plan's arm, so that the arm ends in the plan's posture), else from
 * the previous frame's angles, else the closed-form seeds: continuous; a jump beyond the joint
 * speed is refused. An elbow that would sink into the table is raised: the shoulder abducted in
 * the seed, which turns the elbow up on its circle about the shoulder-wrist line. Fills the
 * frame's arm angles and palm (the pose reached). */
static int follow(build *b, const hands_transform *target, const double *seed, const double *prev,
                  hands_timeline_frame *f, hands_error *err, hands_status *st)
{
    hands_arm_ik_result r;
    int ok = solve(b, target, seed, 0, 0, &r, err, st);
    if (!ok && *st == HANDS_OK && seed != prev)
        ok = solve(b, target, prev, 0, 0, &r, err, st);
    if (!ok && *st == HANDS_OK)
        ok = solve(b, target, prev, 1, 0, &r, err, st);
    double floor = fmin(0.02, b->start_core - 0.005);
    for (int k = 1; ok && k <= 4 && elbow_height(b, r.q) < floor; k++) {
        double up[HANDS_ARM_JOINTS];
        hands_arm_ik_result raised;
        memcpy(up, seed, sizeof up);
        up[HANDS_ARM_SHOULDER_ABDUCTION] += 0.12 * k;
        if (solve(b, target, up, 0, 0, &raised, err, st) && elbow_height(b, raised.q) > elbow_height(b, r.q))
            r = raised;
    }
    if (!ok)
        return 0;
    double step = joint_step(r.q, prev), limit = b->o.joint_speed / b->o.fps;
    hands_arm_ik_result near;
    /* the null space's pull toward the plan's posture can swing the elbow in a few iterations:
       from the last frame without it the arm moves least */
    if (step > limit && solve(b, target, prev, 0, 1, &near, err, st) && joint_step(near.q, prev) < step &&
        elbow_height(b, near.q) >= fmin(floor, elbow_height(b, r.q))) /* not into the table the raise kept it from */
        r = near, step = joint_step(near.q, prev);
    if (*st != HANDS_OK || step > limit)
        return 0;
    b->rep.max_joint_step = fmax(b->rep.max_joint_step, step);
    memcpy(f->arm, r.q, sizeof r.q);
    f->palm = r.palm;
    return 1;
}

/* The arm against the support and the obstacles. People rest an elbow or a forearm on the
 * table, and the arm's capsules are generous (28 cm round at the elbow): against a table top
 * the arm's core must only stay 2 cm above it (as it starts, if lower), the obstacles it must
 * clear. */
static int arm_clear(const build *b, const hands_arm_pose *ap, const char **who, hands_status *st, hands_error *err)
{
    const hands_scene_support *sp = b->in->support;
    hands_body arm;
    arm.count = 0;
    double d;
    if ((*st = hands_body_add_arm(&arm, ap, NULL, err)) != HANDS_OK)
        return 0;
    if (sp && sp->kind == HANDS_SUPPORT_PLANE) {
        double core = fmin(fmin(ap->shoulder.z, ap->elbow.z), ap->wrist.z) - sp->height;
        if (core < fmin(0.02, b->start_core - 0.005)) {
            *who = "the support";
            return 0;
        }
    } else if (sp && sp->kind == HANDS_SUPPORT_BOX) {
        if ((*st = hands_body_primitive_distance(&arm, &sp->box, &d, NULL, err)) != HANDS_OK)
            return 0;
        if (d < fmin(0, b->start_clearance) - 0.01) {
            *who = "the support";
            return 0;
        }
    }
    for (int i = 0; i < b->in->obstacle_count; i++) {
        if ((*st = hands_body_primitive_distance(&arm, &b->in->obstacles[i].primitive, &d, NULL, err)) != HANDS_OK)
            return 0;
        if (d < 0) {
            *who = b->in->obstacles[i].name;
            return 0;
        }
    }
    for (int i = 0; i < b->in->part_count; i++) {
        if ((*st = hands_body_primitive_distance(&arm, &b->in->parts[i].primitive, &d, NULL, err)) != HANDS_OK)
            return 0;
        if (d < 0) {
            *who = "the object itself (with the arm)";
            return 0;
        }
    }
    return 1;
}

/* Least distance of a hand's parts (links, metacarpals, the palm's core) to the object's mesh. */
static hands_status mesh_clearance(const build *b, const hands_body *body, double *out, hands_error *err)
{
    *out = INFINITY;
    for (int k = 0; k < body->count; k++) {
        const hands_body_part *p = &body->part[k];
        if (p->kind == HANDS_BODY_ARM)
            continue;
        hands_capsule cap = hands_body_part_query_capsule(p);
        hands_capsule_result r;
        hands_status st = hands_mesh_capsule_query(b->in->object, &cap, &r, err);
        if (st != HANDS_OK)
            return st;
        *out = fmin(*out, r.distance);
    }
    return HANDS_OK;
}

/* The transport through approach position `approach`: 1 when every frame is reachable and
 * clear; *who names what it ran into. */
static hands_status transport(build *b, hands_vec3 approach, int *ok, const char **who, hands_error *err)
{
    hands__path_make(&b->path, b->start.palm.pos, approach, b->grasp.pos);
    hands_status st = HANDS_OK;
    *ok = 0;
    double q[HANDS_ARM_JOINTS];
    memcpy(q, b->t->frames[0].arm, sizeof q);
    for (int i = 1; i <= b->n_transport; i++) {
        double tau = (double)i / b->n_transport;
        hands_timeline_frame *f = &b->t->frames[i];
        hands_transform target = xform_make(quat_slerp(b->start.palm.rot, b->grasp.rot, hands__minjerk(tau / 0.85)),
                                            hands__path_at(&b->path, hands__minjerk(tau)));
        double seed[HANDS_ARM_JOINTS];
        for (int j = 0; j < HANDS_ARM_JOINTS; j++)
            seed[j] = b->t->frames[0].arm[j] + hands__minjerk(tau) * (b->in->plan->arm[j] - b->t->frames[0].arm[j]);
        if (i == b->n_transport)
            target = b->grasp;
        if (!follow(b, &target, seed, q, f, err, &st)) {
            *who = ARM_LIMITS;
            return st;
        }
        memcpy(q, f->arm, sizeof q);
        hands__hand_schedule(&b->sched, tau, &f->hand);
        hands_arm_pose ap;
        hands_body body;
        double hand, object;
        if ((st = hands_arm_fk(b->in->arm, f->arm, &ap, err)) != HANDS_OK ||
            (st = hands_body_of_hand(b->in->hand, &f->hand, &f->palm, &body, err)) != HANDS_OK ||
            (st = hands__body_clearance(b->in, &body, &hand, &object, who, err)) != HANDS_OK)
            return st;
        if (hand < -1e-4) /* the hand stays clear of the table and the obstacles */
            return HANDS_OK;
        if (!arm_clear(b, &ap, who, &st, err))
            return st;
        /* the object: its primitives circumscribe it (a cup's opening is inside its cylinder),
         * so a hand near them is checked against the mesh itself */
        double mesh = INFINITY;
        if (i < b->n_transport && object < 0.005 && (st = mesh_clearance(b, &body, &mesh, err)) != HANDS_OK)
            return st;
        if (mesh < -5e-4) {
            *who = "the object itself";
            return HANDS_OK;
        }
    }
    *ok = 1;
    return HANDS_OK;
}

/* The hand's start, a little closed (start_closure), its widest posture and the preshape. */
static hands_status schedule(build *b, hands_error *err)
{
    const hands_motion_input *in = b->in;
    hands_hand_state start;
    if (in->hand_start)
        start = *in->hand_start;
    else
        hands_hand_state_rest(in->hand, &start);
    /* closed as far as the table lets the hand at its start */
    b->given = start;
    const hands_hand_state *pinch = &in->postures->posture[hands_pinch_posture(b->pinch)];
    for (double k = b->o.start_closure;; k *= 0.5) {
        hands__hand_blend(&start, pinch, k, &b->sched.start);
        hands_body body;
        double world = INFINITY, object;
        const char *who;
        if (k < 0.01 || (hands_body_of_hand(in->hand, &b->sched.start, &b->start.palm, &body, NULL) == HANDS_OK &&
                         hands__body_clearance(in, &body, &world, &object, &who, NULL) == HANDS_OK && world >= 0)) {
            if (k < 0.01)
                b->sched.start = start;
            break;
        }
    }
    b->sched.preshape = in->plan->preshape;
    /* the widest: the reach-to-grasp rule, and always wider than the preshape it closes to */
    const hands_hand_spec *sp = hands_hand_model_spec(in->hand);
    double pads = sp->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1] + sp->digit[b->pinch].radius[HANDS_FINGER_DOF - 1];
    double gap = b->c->gap, want = fmin(gap + 0.04, fmax(gap + 0.01, 0.8 * gap + 0.035));
    want = fmax(want, hands__aperture(in->hand, &in->plan->preshape, b->pinch) - pads + 0.008);
    hands_preshape wide;
    if (hands_plan_preshape(in->hand, in->postures, b->c->structure, want, &wide, NULL) != HANDS_OK &&
        hands_plan_preshape(in->hand, in->postures, b->c->structure, gap + 0.01, &wide, NULL) != HANDS_OK) {
        b->sched.peak = b->sched.preshape;
        return HANDS_OK;
    }
    /* a wrap's thumb arrives where the wrap put it, clear of the object: a pinch's widest thumb
       lies in front of the palm, inside a thick cylinder (the generated 10 cm one: 1.7 cm deep
       two thirds of the way), and coming along the palm's normal the wrap's does not cut in */
    if (in->plan->mode == HANDS_GRASP_MODE_POWER)
        memcpy(wide.state.q, in->plan->preshape.q, HANDS_THUMB_DOF * sizeof(double));
    b->sched.peak = b->wide = wide.state;
    /* a wrap is the closed hand: the hand arrives open, a little closed from its widest, and
     * the closing wraps it */
    if (in->plan->mode == HANDS_GRASP_MODE_POWER) { /* the most open blend clear of the object */
        static const double blends[] = {0.25, 0.1, 0, 0.5, 0.75};
        for (int k = 0; k < 5; k++) {
            hands__hand_blend(&b->sched.peak, &in->plan->preshape, blends[k], &b->sched.preshape);
            hands_body body;
            double world, object;
            const char *who;
            if (hands_body_of_hand(in->hand, &b->sched.preshape, &b->grasp, &body, NULL) == HANDS_OK &&
                hands__body_clearance(in, &body, &world, &object, &who, NULL) == HANDS_OK && object >= 0 && world >= 0)
                return HANDS_OK;
        }
        b->sched.preshape = in->plan->preshape;
    }
    (void)err;
    return HANDS_OK;
}

/* The point of a primitive nearest to world point x (x outside; a cone and a torus as their
 * boxes: near enough to aim a finger at). */
static v3 nearest_on(const hands_primitive *p, v3 x)
{
    v3 l = xform_apply(xform_inv(p->pose), x), h = hands_primitive_local_half_extents(p), q = l;
    if (p->type == HANDS_PRIMITIVE_SPHERE) {
        q = v3_scale(v3_normalize_or(l, v3_make(0, 0, 1)), p->dims[0]);
    } else if (p->type == HANDS_PRIMITIVE_CYLINDER) {
        double rho = hypot(l.x, l.y), r = p->dims[0];
        double k = rho > r ? r / rho : 1;
        q = v3_make(l.x * k, l.y * k, fmax(-h.z, fmin(h.z, l.z)));
    } else {
        q = v3_make(fmax(-h.x, fmin(h.x, l.x)), fmax(-h.y, fmin(h.y, l.y)), fmax(-h.z, fmin(h.z, l.z)));
    }
    return xform_apply(p->pose, q);
}

/* The point of a block's face nearest to x: x dropped onto the face's plane, inside its edges
 * by `inset` (a finger's breadth, so that the pad lies on it and not over the edge). */
static v3 face_point(const hands_surface *f, v3 x, double inset)
{
    v3 d = v3_sub(x, f->center), bin = v3_cross(f->normal, f->tangent);
    double u = v3_dot(d, f->tangent), w = v3_dot(d, bin);
    double hu = fmax(0, f->half_length - inset), hw = fmax(0, f->half_width - inset);
    return v3_madd(v3_madd(f->center, f->tangent, fmax(-hu, fmin(hu, u))), bin, fmax(-hw, fmin(hw, w)));
}

/* The point of a primitive's core (a cylinder's or cone's axis, else its centre) level with x:
 * what a thumb opposing the wrapped fingers presses toward. */
static v3 core_point(const hands_primitive *p, v3 x)
{
    if (p->type != HANDS_PRIMITIVE_CYLINDER && p->type != HANDS_PRIMITIVE_CONE)
        return p->pose.pos;
    v3 a = quat_rotate(p->pose.rot, v3_make(0, 0, 1));
    double h = 0.5 * p->dims[1], z = v3_dot(v3_sub(x, p->pose.pos), a);
    return v3_madd(p->pose.pos, a, fmax(-h, fmin(h, z)));
}

/* Digit f's angles that put its tip at world point `at` (IK from its angles in *to). */
static void aim(const build *b, int f, hands_vec3 at, hands_hand_state *to)
{
    v3 local = xform_apply(xform_inv(b->grasp), at);
    double *q = to->q + hands_finger_offset((hands_finger)f), out[HANDS_THUMB_DOF];
    hands_ik_result r;
    hands_status st = f == HANDS_THUMB ? hands_thumb_ik(b->in->hand, local, q, NULL, out, &r, NULL)
                                       : hands_finger_ik(b->in->hand, (hands_finger)f, local, out, &r, NULL);
    if (st == HANDS_OK)
        memcpy(q, out, hands_finger_dof((hands_finger)f) * sizeof(double));
}

/* What the closing aims at (the completed pinch, 4.6): the thumb's tip at the fingers' contact
 * and the pinch finger's at the thumb's, so that each closes along the pinch line through the
 * object and meets its own surface on the way; the structure's other fingers as far through
 * the object toward the thumb. A power grasp closes to the fist. */
static unsigned closing_target(const build *b, hands_hand_state *to)
{
    const hands_plan *p = b->in->plan;
    unsigned digits = hands_structure_fingers(p->structure) | HANDS_FINGER_BIT_THUMB;
    *to = b->sched.preshape;
    if (p->mode == HANDS_GRASP_MODE_POWER) { /* the fingers wrap to the fist, the thumb onto the object */
        *to = b->in->postures->posture[HANDS_POSTURE_FIST];
        hands_digit_pose dp;
        v3 at;
        memcpy(to->q, b->sched.preshape.q, HANDS_THUMB_DOF * sizeof(double));
        const hands_primitive *prim = &b->in->parts[b->c->part].primitive;
        /* 1 cm into the side where the plan's wrap put the thumb (about a cylinder's axis); the
           wrist side when it closed from rest */
        double turn = isnan(b->c->thumb_turn) ? 0 : b->c->thumb_turn;
        if (hands__wrap_thumb_point(b->in->hand, prim, &b->grasp, &b->sched.preshape, -0.01, turn, &at))
            aim(b, HANDS_THUMB, at, to);
        else if (hands_digit_fk(b->in->hand, HANDS_THUMB, b->sched.preshape.q, &b->grasp, &dp, NULL) == HANDS_OK)
            aim(b, HANDS_THUMB, core_point(&b->in->parts[b->c->part].primitive, dp.tip), to);
        return 0x1f;
    }
    bool tripod = b->c->tripod;
    aim(b, HANDS_THUMB, b->c->finger_point, to);
    if (!tripod)
        aim(b, p->pinch_finger, b->c->thumb_point, to);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        if (!(digits & (1u << f)) || (f == (int)p->pinch_finger && !tripod))
            continue;
        hands_digit_pose dp;
        int o = hands_finger_offset((hands_finger)f);
        if (hands_digit_fk(b->in->hand, (hands_finger)f, b->sched.preshape.q + o, &b->grasp, &dp, NULL) != HANDS_OK)
            continue;
        /* toward the part's nearest point and 2 cm on into it: a finger beside a face closes
         * onto its edge, not past it; a block's fingers onto the pinch finger's face, their pads
         * inside its edges */
        const hands_plan_part *part = &b->in->parts[b->c->part];
        v3 near = nearest_on(&part->primitive, dp.tip), in;
        if (b->c->family == HANDS_FAMILY_FACES && b->c->finger_surface >= 0 &&
            b->c->finger_surface < part->env.surface_count) {
            const hands_surface *face = &part->env.surfaces[b->c->finger_surface];
            double pad = hands_hand_model_spec(b->in->hand)->digit[f].radius[hands_finger_dof((hands_finger)f) - 1];
            near = face_point(face, dp.tip, pad);
            in = v3_neg(face->normal);
        } else {
            in = v3_normalize_or(v3_sub(near, dp.tip), v3_neg(b->c->pinch));
        }
        if (tripod) { /* the small tripod's pair: each along the pinch line, through to the thumb's side */
            v3 u = v3_normalize_or(v3_sub(b->c->thumb_point, b->c->finger_point), v3_neg(b->c->pinch));
            aim(b, f, v3_madd(dp.tip, u, v3_dot(v3_sub(b->c->thumb_point, dp.tip), u)), to);
        } else {
            aim(b, f, v3_madd(near, in, 0.02), to);
        }
    }
    return digits;
}

static hands_status close_on_mesh(build *b, hands_error *err)
{
    hands_hand_state to;
    unsigned digits = closing_target(b, &to);
    hands_close_options co = b->o.close;
    co.palm = b->in->plan->mode == HANDS_GRASP_MODE_POWER;
    static _Thread_local hands_close_result r;
    hands_status st = hands_close(b->in->hand, b->in->postures, b->in->object, &b->grasp, &b->sched.preshape, &to,
                                  digits, &co, &r, err);
    if (st != HANDS_OK)
        return st;
    int first = b->n_transport;
    for (int i = 1; i <= b->n_close; i++) { /* the closing's steps spread over its duration */
        double x = (double)i / b->n_close * (r.path_count - 1);
        int k = (int)x < r.path_count - 1 ? (int)x : r.path_count - 2;
        hands_timeline_frame *f = &b->t->frames[first + i];
        *f = b->t->frames[first];
        f->time = (first + i) / b->o.fps;
        if (r.path_count < 2)
            f->hand = r.state;
        else
            hands__hand_blend(&r.path[k], &r.path[k + 1], x - k, &f->hand);
    }
    b->t->frames[first + b->n_close].hand = r.state;
    for (int i = 0; i < r.contact_count && st == HANDS_OK; i++)
        st = hands_timeline_add_contact(b->t, &r.contacts[i], err);
    b->rep.max_penetration = r.max_penetration;
    b->rep.contact_count = r.contact_count;
    b->rep.touching = r.touching;
    return st;
}

/* The object carried to the place position: its centre (the main part's) moves there, the
 * hand keeping its hold and orientation. */
static hands_status place(build *b, hands_error *err)
{
    int k = b->n_transport + b->n_close + b->n_hold + b->n_lift;
    const hands_timeline_frame *from = &b->t->frames[k];
    v3 center = v3_add(b->in->parts[0].center, from->object.pos);
    v3 move = v3_sub(b->o.place_at, center);
    hands_status st = HANDS_OK;
    for (int i = 1; i <= b->n_place; i++) {
        hands_timeline_frame *f = &b->t->frames[k + i];
        *f = *from;
        f->time = (k + i) / b->o.fps;
        hands_transform target = from->palm;
        target.pos = v3_madd(target.pos, move, hands__minjerk((double)i / b->n_place));
        const double *prev = b->t->frames[k + i - 1].arm;
        if (!follow(b, &target, prev, prev, f, err, &st))
            return st != HANDS_OK ? st : hands__fail(err, HANDS_ERR_UNREACHABLE,
                                                     "motion: the arm cannot carry the object to (%g, %g, %g)",
                                                     b->o.place_at.x, b->o.place_at.y, b->o.place_at.z);
        f->object.pos = v3_add(from->object.pos, v3_sub(f->palm.pos, from->palm.pos));
    }
    return st;
}

/* Hold, then the lift: the wrist rises with the object. */
static hands_status hold_and_lift(build *b, hands_error *err)
{
    int k = b->n_transport + b->n_close;
    const hands_timeline_frame *closed = &b->t->frames[k];
    for (int i = 1; i <= b->n_hold + b->n_lift; i++) {
        hands_timeline_frame *f = &b->t->frames[k + i];
        double time = (k + i) / b->o.fps;
        *f = *closed;
        f->time = time;
    }
    hands_status st = HANDS_OK;
    for (int i = 1; i <= b->n_lift; i++) {
        hands_timeline_frame *f = &b->t->frames[k + b->n_hold + i];
        hands_transform target = closed->palm;
        target.pos.z += b->o.lift * hands__minjerk((double)i / b->n_lift);
        const double *prev = b->t->frames[k + b->n_hold + i - 1].arm;
        if (!follow(b, &target, prev, prev, f, err, &st))
            return st != HANDS_OK ? st : hands__fail(err, HANDS_ERR_UNREACHABLE, "motion: the arm cannot lift %g m", b->o.lift);
        f->object.pos = v3_sub(f->palm.pos, closed->palm.pos);
    }
    return st == HANDS_OK ? place(b, err) : st;
}

static hands_status phases(build *b, hands_error *err)
{
    double fps = b->o.fps, t0 = b->n_transport / fps, t1 = (b->n_transport + b->n_close) / fps;
    double t2 = t1 + b->n_hold / fps, t3 = t2 + b->n_lift / fps, t4 = t3 + b->n_place / fps;
    hands_status st = hands_timeline_add_phase(b->t, "approach", 0, t0, err);
    if (st == HANDS_OK)
        st = hands_timeline_add_phase(b->t, "preshape", 0, t0, err);
    if (st == HANDS_OK)
        st = hands_timeline_add_phase(b->t, "close", t0, t1, err);
    if (st == HANDS_OK && b->n_hold > 0)
        st = hands_timeline_add_phase(b->t, "hold", t1, t2, err);
    if (st == HANDS_OK && b->n_lift > 0)
        st = hands_timeline_add_phase(b->t, "lift", t2, t3, err);
    if (st == HANDS_OK && b->n_place > 0)
        st = hands_timeline_add_phase(b->t, "place", t3, t4, err);
    return st;
}

static hands_status check(const hands_motion_input *in, const hands_motion_options *o, hands_arm_ik_workspace *ws,
                          hands_timeline **out, hands_error *err)
{
    if (!in || !in->hand || !in->arm || !in->postures || !in->plan || !in->parts || in->part_count < 1 || !in->object ||
        !ws || !out || (in->obstacle_count > 0 && !in->obstacles))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "motion: NULL or bad input");
    if (in->plan->chosen < 0 || in->plan->chosen >= in->plan->count)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "motion: the plan has no chosen candidate");
    if (!(o->fps > 0 && o->fps <= 1000) || !isfinite(o->duration) || !(o->approach_distance >= 0) ||
        !(o->close_duration > 0) || !(o->hold >= 0) || !(o->lift >= 0) || !(o->lift_duration > 0) ||
        !(o->start_closure >= 0 && o->start_closure <= 1) || !(o->joint_speed > 0) || o->duration > 60 ||
        (o->place && !v3_isfinite(o->place_at)) ||
        o->hold > 60 || o->lift > 1 || o->close_duration > 10 || o->lift_duration > 60)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "motion: options out of range (fps %g, duration %g s, hold %g s, lift %g m)", o->fps,
                           o->duration, o->hold, o->lift);
    return HANDS_OK;
}

/* (Re)allocates the timeline for b's sizes, with its first frame; measures the start's
 * clearance. */
static hands_status start_timeline(build *b, const double *q0, hands_error *err)
{
    hands_timeline_destroy(b->t);
    b->t = NULL;
    hands_status st = hands_timeline_create(b->n_transport + b->n_close + b->n_hold + b->n_lift + b->n_place + 1, b->o.fps,
                                            &b->t, err);
    if (st != HANDS_OK)
        return st;
    hands_timeline_frame *f = &b->t->frames[0];
    memcpy(f->arm, q0, HANDS_ARM_JOINTS * sizeof(double));
    f->palm = b->start.palm;
    f->hand = b->sched.start;
    hands_body body;
    double object;
    const char *who;
    if ((st = hands_body_of_hand(b->in->hand, &f->hand, &f->palm, &body, err)) == HANDS_OK &&
        (st = hands_body_add_arm(&body, &b->start, NULL, err)) == HANDS_OK)
        st = hands__body_clearance(b->in, &body, &b->start_clearance, &object, &who, err);
    const hands_scene_support *sp = b->in->support;
    b->start_core = fmin(fmin(b->start.shoulder.z, b->start.elbow.z), b->start.wrist.z) -
                    (sp && sp->kind == HANDS_SUPPORT_PLANE ? sp->height : 0);
    return st;
}

/* Fills b's sizes, allocates the timeline and its first frame. */
static hands_status begin(build *b, hands_error *err)
{
    const hands_motion_input *in = b->in;
    double q0[HANDS_ARM_JOINTS];
    if (in->arm_start)
        memcpy(q0, in->arm_start, sizeof q0);
    else
        hands_arm_default_rest(q0);
    hands_status st = hands_arm_fk(in->arm, q0, &b->start, err);
    if (st != HANDS_OK || (st = schedule(b, err)) != HANDS_OK)
        return st;
    hands__path_make(&b->path, b->start.palm.pos, v3_madd(b->grasp.pos, b->c->palm, b->o.approach_distance),
                     b->grasp.pos);
    double T = b->o.duration > 0 ? b->o.duration : 0.4 + b->path.length;
    b->n_transport = frames_of(T, b->o.fps) < 2 ? 2 : frames_of(T, b->o.fps);
    b->n_close = frames_of(b->o.close_duration, b->o.fps) < 1 ? 1 : frames_of(b->o.close_duration, b->o.fps);
    b->n_hold = frames_of(b->o.hold, b->o.fps);
    b->n_lift = b->o.lift > 0 ? (frames_of(b->o.lift_duration, b->o.fps) < 1 ? 1 : frames_of(b->o.lift_duration, b->o.fps)) : 0;
    if (b->o.place) { /* timed as a reach: 0.4 s + 1 s/m from where the lift leaves it */
        v3 c = v3_add(in->parts[0].center, v3_make(0, 0, b->o.lift));
        b->n_place = frames_of(0.4 + v3_dist(c, b->o.place_at), b->o.fps);
    }
    return start_timeline(b, q0, err);
    return st;
}

/* A hand that starts wider than it will open on the way starts more closed, so that the
 * aperture still rises to its peak (as far as the table lets it). */
static void fit_start(build *b)
{
    double peak = hands__aperture(b->in->hand, &b->sched.peak, b->pinch);
    const hands_hand_state *pinch = &b->in->postures->posture[hands_pinch_posture(b->pinch)];
    for (double k = b->o.start_closure; k <= 1 + 1e-9; k += 0.1) {
        if (hands__aperture(b->in->hand, &b->sched.start, b->pinch) < peak - 0.005)
            return;
        hands_hand_state s;
        hands__hand_blend(&b->given, pinch, k, &s);
        hands_body body;
        double world, object;
        const char *who;
        if (hands_body_of_hand(b->in->hand, &s, &b->start.palm, &body, NULL) == HANDS_OK &&
            hands__body_clearance(b->in, &body, &world, &object, &who, NULL) == HANDS_OK && world >= 0)
            b->sched.start = s, b->t->frames[0].hand = s;
    }
}

/* The transport, trying approach positions raised and moved back until one is clear; a path
 * the arm cannot follow so fast is tried again slower (up to 2.25 times the time). */
static hands_status approach(build *b, hands_error *err)
{
    const char *who = "";
    double q0[HANDS_ARM_JOINTS];
    for (int slow = 0; slow < 3; slow++) {
        if (slow > 0) {
            memcpy(q0, b->t->frames[0].arm, sizeof q0);
            b->n_transport = (int)ceil(1.5 * b->n_transport);
            hands_status st = start_timeline(b, q0, err);
            if (st != HANDS_OK)
                return st;
        }
        int arm_failed = 0;
        /* less wide on the way when the widest hand runs into something (the table beside a
         * wrap): the aperture still peaks, over the preshape */
        static const double opens[] = {1, 0.6, 0.3};
        for (int w = 0; w < 3; w++) {
            hands__hand_blend(&b->sched.preshape, &b->wide, opens[w], &b->sched.peak);
            fit_start(b);
            for (int k = 0; k < 4; k++) {
                v3 dir = v3_normalize_or(v3_madd(b->c->palm, v3_make(0, 0, 1), 0.3 + 0.4 * k), b->c->palm);
                v3 at = v3_madd(b->grasp.pos, dir, b->o.approach_distance * (1 + 0.5 * k));
                int ok;
                b->rep.approach_tries++;
                hands_status st = transport(b, at, &ok, &who, err);
                if (st != HANDS_OK || ok)
                    return st;
                arm_failed |= who == ARM_LIMITS;
            }
        }
        if (!arm_failed || b->o.duration > 0)
            break;
    }
    return hands__fail(err, HANDS_ERR_UNREACHABLE, "motion: no approach to the grasp works: the last one runs into %s", who);
}

static void finish_report(build *b)
{
    double best = -1;
    for (int i = 0; i < b->t->frame_count; i++) {
        hands_timeline_frame *f = &b->t->frames[i];
        f->aperture = hands__aperture(b->in->hand, &f->hand, b->pinch);
        if (i <= b->n_transport && f->aperture > best)
            best = f->aperture, b->rep.aperture_peak_time = f->time;
    }
    b->rep.aperture_peak = best;
    b->rep.transport = b->n_transport / b->o.fps;
    b->rep.contact_distance = b->c->gap;
    b->rep.wrist_travel = b->path.length;
}

hands_status hands_motion_make(const hands_motion_input *in, const hands_motion_options *opts, hands_arm_ik_workspace *ws,
                               hands_timeline **out, hands_motion_report *report, hands_error *err)
{
    hands_motion_options o = opts ? *opts : hands_motion_options_defaults();
    hands_status st = check(in, &o, ws, out, err);
    if (st != HANDS_OK)
        return st;
    static _Thread_local build b;
    memset(&b, 0, sizeof b);
    b.in = in, b.o = o, b.ws = ws;
    b.c = &in->plan->candidates[in->plan->chosen];
    b.pinch = in->plan->pinch_finger;
    b.grasp = b.c->wrist;
    double t0 = now_ms();
    hands_arm_params ap = *hands_arm_model_params(in->arm);
    memcpy(ap.rest, in->plan->arm, sizeof ap.rest);
    if ((st = hands_arm_model_create(&ap, &b.reaching, err)) != HANDS_OK)
        return st;
    if ((st = begin(&b, err)) == HANDS_OK)
        st = approach(&b, err);
    double t1 = now_ms();
    if (st == HANDS_OK)
        st = close_on_mesh(&b, err);
    double t2 = now_ms();
    if (st == HANDS_OK)
        st = hold_and_lift(&b, err);
    double t25 = now_ms();
    if (st == HANDS_OK)
        st = phases(&b, err);
    if (st == HANDS_OK) {
        finish_report(&b);
        st = hands_timeline_validate(b.t, err);
    }
    double t3 = now_ms();
    hands_arm_model_destroy(b.reaching);
    if (st != HANDS_OK) {
        hands_timeline_destroy(b.t);
        return st;
    }
    b.rep.timings_ms[HANDS_MOTION_APPROACH] = t1 - t0;
    b.rep.timings_ms[HANDS_MOTION_CLOSE] = t2 - t1;
    b.rep.timings_ms[HANDS_MOTION_LIFT] = t25 - t2;
    b.rep.timings_ms[HANDS_MOTION_TIMELINE] = t3 - t25;
    *out = b.t;
    if (report)
        *report = b.rep;
    return HANDS_OK;
}
