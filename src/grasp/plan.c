/* The target approach (plan.h): tests 1-4 on the candidates, then each survivor's structure,
 * preshape and palm pose, tests 5 and 6, its cost, and the choice. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/body.h"
#include "grasp/plan_internal.h"

double hands_structure_strength(hands_structure s, hands_grasp_mode mode, double hand_length)
{
    unsigned bits = hands_structure_fingers(s) & ~HANDS_FINGER_BIT_THUMB;
    if (!bits || !(hand_length > 0))
        return 0;
    static const double share[HANDS_FINGER_COUNT] = {0, 1, 0.8, 0.6, 0.45};
    double area = (hand_length / 0.19) * (hand_length / 0.19), f;
    if (mode == HANDS_GRASP_MODE_POWER)
        f = 400;
    else if (mode == HANDS_GRASP_MODE_LATERAL)
        f = 90;
    else if (bits & (bits - 1)) /* two fingers or more with the thumb */
        f = 90;
    else {
        int k = HANDS_INDEX;
        while (!(bits & (1u << k)))
            k++;
        f = 60 * share[k];
    }
    return f * area;
}

hands_plan_options hands_plan_options_defaults(void)
{
    hands_plan_options o;
    o.reach = 0;
    o.clearance = 0.015;
    o.weight_translation = 1;
    o.weight_rotation = 0.1;
    o.mode = HANDS_GRASP_MODE_AUTO;
    o.preferred = HANDS_GRASP_MODE_PALMAR;
    o.mass = 0;
    o.friction = 0.5;
    o.structure = HANDS_STRUCTURE_AUTO;
    o.pick = -1;
    o.evaluate_all = false;
    o.oppose_pinch_finger = false;
    return o;
}

/* Least distances of a body to the support, the obstacles and the target. */
static hands_status clearances(const hands_plan_input *in, const hands_body *b, double *out, hands_error *err)
{
    hands_status st = HANDS_OK;
    out[0] = out[1] = INFINITY;
    if (in->support && in->support->kind == HANDS_SUPPORT_PLANE)
        st = hands_body_plane_distance(b, v3_make(0, 0, 1), in->support->height, &out[0], NULL, err);
    else if (in->support && in->support->kind == HANDS_SUPPORT_BOX)
        st = hands_body_primitive_distance(b, &in->support->box, &out[0], NULL, err);
    for (int i = 0; st == HANDS_OK && i < in->obstacle_count; i++)
        st = hands__body_primitive_least(b, &in->obstacles[i].primitive, &out[1], err);
    out[2] = INFINITY;
    for (int i = 0; st == HANDS_OK && i < in->part_count; i++)
        st = hands__body_primitive_least(b, &in->parts[i].primitive, &out[2], err);
    return st;
}

static void reject(hands_candidate *c, hands_plan_test t, double a, double b, double d)
{
    c->status = HANDS_CANDIDATE_REJECTED;
    c->rejected_by = t;
    c->numbers[0] = a, c->numbers[1] = b, c->numbers[2] = d;
    c->cost = INFINITY;
}

/* Rolls of the palm about the pinch line tried for each preshape, nearest the side first; and
 * shifts of the pinch line toward the palm, as fractions of how far the thumb's face reaches
 * that way. */
#define ROLLS 7
static const int IK_ITERATIONS = 15, IK_SWIVELS = 12; /* the screen's swivel samples, a wrap's short solve */
/* rad: a wrap's pose whose closed-form solution leaves the limits by more gets no solve (a miss
 * within 0.1 rad of the wrist's angle needs the joints about that close to their limits) */
static const double SLACK_EXCESS = 0.1;
#define SHIFTS 4
/* rad: how far a box's hooked preshape extends the MCP and flexes the PIP (hands_plan_preshape_hook;
 * of 0.3, 0.5 and 0.7 rad tried on the generated blocks, 0.3 held most and 0.7 took no top grasp) */
static const double HOOK = 0.3;
static const double rolls[ROLLS] = {0, 0.2618, -0.2618, 0.5236, -0.5236, 0.7854, -0.7854};
static const double shifts[SHIFTS] = {0, 0.3, 0.6, 0.9};

/* Least distance of digit f's links (hand at palm) to the object's parts and the support. */
static double finger_clearance(const hands_plan_input *in, const hands_hand_state *s, const hands_transform *palm,
                               hands_finger f)
{
    hands_body b;
    if (hands__body_of_digit(in->hand, f, s->q + hands_finger_offset(f), palm, &b) != HANDS_OK)
        return -INFINITY;
    double least = INFINITY, d;
    for (int k = 0; k < in->part_count; k++)
        hands__body_primitive_least(&b, &in->parts[k].primitive, &least, NULL);
    if (in->support && in->support->kind == HANDS_SUPPORT_PLANE &&
        hands_body_plane_distance(&b, v3_make(0, 0, 1), in->support->height, &d, NULL, NULL) == HANDS_OK)
        least = fmin(least, d);
    return least;
}

/* Finger f at t on its path: rest -> its relaxed pinch for t in [0, 1], rest -> flat for t in
 * [-1, 0). */
static void finger_at(const hands_system_postures *sys, hands_finger f, double t, hands_hand_state *s)
{
    int o = hands_finger_offset(f);
    const double *rest = sys->posture[HANDS_POSTURE_REST].q + o;
    const double *to = sys->posture[t >= 0 ? hands_pinch_posture(f) : HANDS_POSTURE_FLAT].q + o;
    for (int j = 0; j < HANDS_FINGER_DOF; j++)
        s->q[o + j] = rest[j] + fabs(t) * (to[j] - rest[j]);
}

/* The structure's other fingers (4.4.4: they move from rest toward their relaxed pinch until
 * they touch the primitive): each closes from rest by tenths, then bisected to 1e-3 of its path,
 * to the last posture `keep` from the object's parts and the support (its relaxed pinch when it
 * touches nothing); one that cuts in at rest opens toward flat to the first posture that keeps
 * it; one clear nowhere keeps the preshape's posture (test 6 then judges the pose). */
static void settle_fingers(const hands_plan_input *in, const hands_system_postures *sys, hands_structure st,
                           const hands_transform *palm, double keep, hands_preshape *pre)
{
    unsigned bits = hands_structure_fingers(st) & ~HANDS_FINGER_BIT_THUMB;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        if (!(bits & (1u << f)) || f == (int)pre->pinch_finger)
            continue;
        hands_finger g = (hands_finger)f;
        int o = hands_finger_offset(g);
        double from[HANDS_FINGER_DOF];
        memcpy(from, pre->state.q + o, sizeof from);
#define CLEAR_AT(t) (finger_at(sys, g, (t), &pre->state), finger_clearance(in, &pre->state, palm, g) >= keep)
        double lo = 0, hi = NAN; /* the most closed clear step, and the next, not clear */
        if (CLEAR_AT(0)) {
            for (int k = 1; k <= 10 && isnan(hi); k++) {
                if (CLEAR_AT(0.1 * k))
                    lo = 0.1 * k;
                else
                    hi = 0.1 * k;
            }
        } else {
            hi = 0, lo = NAN;
            for (int k = 1; k <= 10 && isnan(lo); k++) {
                if (CLEAR_AT(-0.1 * k))
                    lo = -0.1 * k;
                else
                    hi = -0.1 * k;
            }
        }
        if (isnan(lo)) {
            memcpy(pre->state.q + o, from, sizeof from);
            continue;
        }
        for (int i = 0; i < 7 && !isnan(hi); i++) {
            double mid = 0.5 * (lo + hi);
            if (CLEAR_AT(mid))
                lo = mid;
            else
                hi = mid;
        }
#undef CLEAR_AT
        finger_at(sys, g, lo, &pre->state);
    }
}

/* How far angles q lie outside the arm's limits: the largest excess, rad. */
static double limit_excess(const hands_arm_model *arm, const double *q)
{
    const hands_arm_params *p = hands_arm_model_params(arm);
    double e = 0;
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        e = fmax(e, fmax(p->lower[j] - q[j], q[j] - p->upper[j]));
    return e;
}

/* Test 5 on one palm pose: the arm's angles in q when it reaches. The wrist's bend bound
 * (hands_arm_ik_bend_excess) refuses first what no forearm direction allows; then the
 * closed-form screen (hands_arm_ik_screen) decides, *excess the least limit excess (or bend
 * excess) of the poses so far; only
 * with `slack` (a power wrap, which has its clearance to spare) does a pose it misses by at
 * most SLACK_EXCESS get a short least-squares solve from the screen's angles, a miss within 3 mm and 0.1 rad counting as reached with the pose
 * reached replacing *palm. */
static int reach_pose(const hands_plan_input *in, hands_arm_ik_workspace *ws, int slack, hands_transform *palm,
                      double *q, double *excess, hands_status *st, hands_error *err)
{
    double bend = hands_arm_ik_bend_excess(in->arm, palm);
    if (bend > 0) { /* beyond the wrist's bend from any forearm direction: no solve at all */
        *excess = fmin(*excess, bend);
        return 0;
    }
    if (hands_arm_ik_screen(in->arm, palm, IK_SWIVELS, q)) {
        *excess = 0;
        return 1;
    }
    double e = limit_excess(in->arm, q);
    *excess = fmin(*excess, e);
    if (!slack || !(e <= SLACK_EXCESS))
        return 0;
    /* polished from the screen's solution: the closest it came */
    double start[HANDS_ARM_JOINTS];
    memcpy(start, q, sizeof start);
    hands_arm_ik_result ik;
    hands_arm_ik_options io = hands_arm_ik_options_defaults();
    io.analytic_seed = 0;
    io.start = start;
    io.max_iterations = IK_ITERATIONS;
    io.extra_starts = 0;
    if ((*st = hands_arm_ik_solve(in->arm, ws, palm, &io, &ik, err)) != HANDS_OK)
        return 0;
    if (ik.status != HANDS_ARM_IK_REACHED && !(ik.position_error <= 0.003 && ik.angle_error <= 0.1))
        return 0;
    memcpy(q, ik.q, sizeof ik.q);
    *palm = ik.palm;
    return 1;
}

/* Test 6 on a reached pose: the hand at palm with the arm at q clear of everything (clear[3]),
 * leaving out the links of the digits in `movable` (HANDS_FINGER_BIT_*): before they move, the
 * rest of the hand and the arm must be clear already, whatever they do. */
static int clear_pose(const hands_plan_input *in, const hands_hand_state *s, const hands_transform *palm,
                      const double *q, unsigned movable, double *clear, hands_status *st, hands_error *err)
{
    hands_arm_pose ap;
    hands_body b;
    if ((*st = hands_arm_fk(in->arm, q, &ap, err)) != HANDS_OK ||
        (*st = hands_body_of_hand(in->hand, s, palm, &b, err)) != HANDS_OK)
        return 0;
    int n = 0;
    for (int i = 0; i < b.count; i++)
        if (!(b.part[i].kind == HANDS_BODY_LINK && (movable & (1u << b.part[i].digit))))
            b.part[n++] = b.part[i];
    b.count = n;
    if ((*st = hands_body_add_arm(&b, &ap, NULL, err)) != HANDS_OK || (*st = clearances(in, &b, clear, err)) != HANDS_OK)
        return 0;
    return clear[0] >= 0 && clear[1] >= 0 && clear[2] >= 0;
}

/* Preshapes already made in this plan, by structure, aperture: the candidates of a part share
 * a few gaps. */
#define CACHE 48
typedef struct preshape_cache {
    int count;
    struct {
        hands_structure s;
        int tripod;                     /* hands_plan_preshape_tripod's, not hands_plan_preshape's */
        double aperture;
        hands_status st;
        hands_preshape pre;
        int aimed;                      /* the thumb re-aimed (reaim_thumb) into thumb[] for mode m
                                           and the preshape hooked (h, 0 or 1) or not: 1 + m +
                                           HANDS_GRASP_MODE_COUNT h (the palm frames of modes and
                                           the fingers' middles differ); 0 none */
        double thumb[HANDS_THUMB_DOF];
    } e[CACHE];
} preshape_cache;

/* The cache entry of a preshape, -1 if none. */
static int cache_find(const preshape_cache *pc, hands_structure s, int tripod, double aperture)
{
    for (int i = 0; i < pc->count; i++)
        if (pc->e[i].s == s && pc->e[i].tripod == tripod && pc->e[i].aperture == aperture)
            return i;
    return -1;
}

/* The preshape of structure s at aperture, or the small tripod's (tripod: s is three-TIM). */
static hands_status preshape(preshape_cache *pc, const hands_plan_input *in, const hands_system_postures *sys,
                             hands_structure s, int tripod, double aperture, hands_preshape *out)
{
    int i = cache_find(pc, s, tripod, aperture);
    if (i >= 0) {
        *out = pc->e[i].pre;
        return pc->e[i].st;
    }
    hands_status st = tripod ? hands_plan_preshape_tripod(in->hand, sys, aperture, out, NULL)
                             : hands_plan_preshape(in->hand, sys, s, aperture, out, NULL);
    if (pc->count < CACHE) {
        int k = pc->count++;
        pc->e[k].s = s, pc->e[k].tripod = tripod, pc->e[k].aperture = aperture, pc->e[k].st = st, pc->e[k].pre = *out;
        pc->e[k].aimed = 0;
    }
    return st;
}

typedef struct context {
    const hands_plan_input *in;
    const hands_plan_options *o;
    hands_grasp_mode mode;
    hands_arm_ik_workspace *ws;
    const hands_system_postures *sys;
    hands_arm_pose start;
    hands_body rest; /* the hand at rest in its palm frame */
    int rest_palm;   /* its palm's part */
    preshape_cache cache;
} context;

static double pose_cost(const context *x, const hands_transform *palm)
{
    return x->o->weight_translation * v3_dist(palm->pos, x->start.palm.pos) +
           x->o->weight_rotation * quat_angle_between(palm->rot, x->start.palm.rot);
}

/* The structure of a candidate that passed tests 1-4, its preshape at one clearance and the
 * nominal palm pose, whose cost ranks it; a structure or preshape that cannot be had rejects it
 * by the spread test. */
static hands_status prepare(context *x, hands_candidate *c, hands_error *err)
{
    hands_structure_choice sc;
    if (hands_plan_structure(x->in->hand, c->free_length, c->gap, HANDS_STRUCTURE_AUTO, &sc, NULL) != HANDS_OK) {
        reject(c, HANDS_TEST_SPREAD, c->gap, 0, 0);
        return HANDS_OK;
    }
    hands_structure forced = x->o->structure;
    c->structure = forced != HANDS_STRUCTURE_AUTO && (sc.valid & (1u << forced)) ? forced : sc.structure;
    /* a round object narrower than two breadths: the small tripod, where a one-finger pinch would
     * hold it by two point contacts, never force closure (a cone's sides wedge it out of three:
     * the generated 2 and 4 cm cones held by a pinch, not by the tripod) */
    hands_primitive_type type = x->in->parts[c->part].primitive.type;
    c->tripod = sc.small_tripod && x->mode != HANDS_GRASP_MODE_POWER &&
                (type == HANDS_PRIMITIVE_SPHERE || type == HANDS_PRIMITIVE_CYLINDER) &&
                (forced == HANDS_STRUCTURE_AUTO ? sc.structure == HANDS_STRUCTURE_PINCH_TI
                                                : c->structure == HANDS_STRUCTURE_THREE_TIM);
    if (c->tripod)
        c->structure = HANDS_STRUCTURE_THREE_TIM;
    hands_preshape pre;
    if (preshape(&x->cache, x->in, x->sys, c->structure, c->tripod, c->gap + x->o->clearance, &pre) != HANDS_OK) {
        unsigned bits = hands_structure_fingers(c->structure) & ~HANDS_FINGER_BIT_THUMB;
        hands_finger pf = HANDS_INDEX;
        while (pf < HANDS_LITTLE && !(bits & (1u << pf)))
            pf = (hands_finger)(pf + 1);
        reject(c, HANDS_TEST_SPREAD, c->gap + x->o->clearance, hands_hand_max_spread(x->in->hand, pf), 0);
        return HANDS_OK;
    }
    hands_status st = hands_plan_place(x->in->hand, &pre, c->center, c->pinch, c->palm, x->mode, &c->wrist, err);
    if (st == HANDS_OK)
        c->cost = pose_cost(x, &c->wrist);
    return st;
}

/* How far the thumb's face reaches from its centre along unit direction d (in its plane); 0
 * for the contacts of the other families, whose pinch line stays on the centre. */
static double room_along(const context *x, const hands_candidate *c)
{
    if (c->family != HANDS_FAMILY_FACES)
        return 0;
    const hands_surface *s = &x->in->parts[c->part].env.surfaces[c->thumb_surface];
    v3 bin = v3_cross(s->normal, s->tangent);
    double e = fabs(v3_dot(c->palm, s->tangent)) >= fabs(v3_dot(c->palm, bin)) ? s->half_length : s->half_width;
    return e - hands_hand_model_spec(x->in->hand)->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1];
}

/* A wrap whose open hand would come nearer the support plane than the fifth of the clearance
 * its digits keep (a standing object's lower side) goes up until it does not: the hand does not
 * slide its little finger under a mug (closing, a digit stops at the table as at the object). */
static hands_status lift_off_support(const context *x, double clearance, hands_transform *palm, hands_error *err)
{
    const hands_plan_input *in = x->in;
    if (!in->support || in->support->kind != HANDS_SUPPORT_PLANE)
        return HANDS_OK;
    hands_body b = x->rest; /* the hand at rest moved, not rebuilt */
    for (int i = 0; i < b.count; i++) {
        b.part[i].shape.pose = xform_mul(*palm, b.part[i].shape.pose);
        b.part[i].capsule.p0 = xform_apply(*palm, b.part[i].capsule.p0);
        b.part[i].capsule.p1 = xform_apply(*palm, b.part[i].capsule.p1);
    }
    double d;
    hands_status st = hands_body_plane_distance(&b, v3_make(0, 0, 1), in->support->height, &d, NULL, err);
    if (st == HANDS_OK && d < 0.2 * clearance)
        palm->pos.z += 0.2 * clearance - d;
    return st;
}

/* A pinch with more fingers than one (unless oppose_pinch_finger) moves the hand across the
 * fingers (along pinch x palm side) by the offset of the grasp fingers' tips' middle from the
 * pinch finger's tip in the preshape (`pre`, before the other fingers settle), so that the
 * thumb opposes their middle, not the pinch finger alone. Their forces then balance about the
 * opposition line, and the outer ones stay on a face the pinch finger's place at its centre
 * would leave them half off (a block's three-TIM grasp held in 5 of the six directions, not
 * force closure, the middle finger on the side face; centred, in all six, Q1 0.032 when this
 * came in). The offset in the palm frame, once per preshape (0: no move). */
static v3 finger_middle(const context *x, const hands_candidate *c, const hands_preshape *pre)
{
    unsigned bits = hands_structure_fingers(c->structure) & ~HANDS_FINGER_BIT_THUMB;
    v3 sum = v3_make(0, 0, 0), pinch = sum;
    if (x->mode == HANDS_GRASP_MODE_POWER || x->o->oppose_pinch_finger || c->tripod) /* a tripod's thumb opposes the pair */
        return sum;
    int n = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        hands_digit_pose dp;
        if (!(bits & (1u << f)) || hands_digit_fk(x->in->hand, (hands_finger)f, pre->state.q + hands_finger_offset((hands_finger)f),
                                                  NULL, &dp, NULL) != HANDS_OK)
            continue;
        sum = v3_add(sum, dp.tip), n++;
        if (f == (int)pre->pinch_finger)
            pinch = dp.tip;
    }
    return n >= 2 ? v3_sub(v3_scale(sum, 1.0 / n), pinch) : v3_make(0, 0, 0);
}

static void center_fingers(const hands_candidate *c, v3 middle, v3 side, hands_transform *palm)
{
    v3 row = v3_normalize_or(v3_cross(c->pinch, side), v3_make(0, 0, 0));
    palm->pos = v3_madd(palm->pos, row, -v3_dot(quat_rotate(palm->rot, middle), row));
}

/* The fingers' middle moved the hand across the fingers, and the thumb with it: its tip goes
 * back where the placement put it (`before`: the palm placed, `after`: moved), on the pinch
 * line opposite the fingers' middle, its pad facing as it did (thumb IK; left as it was when
 * the IK misses by more than a millimetre). The move is the same for every candidate, roll and
 * shift of a preshape in a mode, so it is done once per preshape and mode: hands_plan_place
 * turns the preshape's pinch line and palm normal onto the pose's, so the row the fingers' middle
 * moves the hand along (center_fingers) is fixed in the palm frame; and the palm is not moved
 * after (reach_pose moves it only for a power wrap, which re-aims nothing). */
static void reaim_thumb(context *x, const hands_candidate *c, double aperture, int hooked, const hands_transform *before,
                        const hands_transform *after, hands_preshape *pre)
{
    int slot = cache_find(&x->cache, c->structure, c->tripod, aperture), key = 1 + (int)x->mode + HANDS_GRASP_MODE_COUNT * hooked;
    if (slot >= 0 && x->cache.e[slot].aimed == key) {
        memcpy(pre->state.q, x->cache.e[slot].thumb, sizeof x->cache.e[slot].thumb);
        return;
    }
    hands_digit_pose dp;
    if (hands_digit_fk(x->in->hand, HANDS_THUMB, pre->state.q, NULL, &dp, NULL) != HANDS_OK)
        return;
    v3 target = xform_apply(xform_inv(*after), xform_apply(*before, dp.tip));
    hands_thumb_ik_options o = hands_thumb_ik_options_defaults();
    o.tolerance = 1e-4, o.max_iterations = 10; /* per start, five starts: a reachable target takes a few */
    o.use_direction = 1, o.direction = dp.pad_normal;
    double q[HANDS_THUMB_DOF];
    hands_ik_result r;
    if (hands_thumb_ik(x->in->hand, target, pre->state.q, &o, q, &r, NULL) == HANDS_OK && r.error <= 0.001)
        memcpy(pre->state.q, q, sizeof q);
    if (slot >= 0) {
        x->cache.e[slot].aimed = key;
        memcpy(x->cache.e[slot].thumb, pre->state.q, sizeof x->cache.e[slot].thumb);
    }
}

/* Whether a pose's thumb is re-aimed (reaim_thumb): its preshape's aperture and the palm as
 * placed before the fingers' middle moved it. */
typedef struct aim_request {
    int thumb, hooked;
    double aperture;
    hands_transform placed;
    double palm_away; /* a wrap's palm this many clearances from the object */
} aim_request;

/* One pose of a candidate, placed: the hand's posture for it (a power wrap closes onto the
 * part; a pinch's other fingers settle), then tests 5 and 6. The wrist's pose is tested before
 * the fingers move, which costs the most. Returns 1 when both pass; *reached when test 5 did;
 * *thumb_turn: a wrap's (hands__plan_wrap_close), else NAN. */
static int try_pose(context *x, const hands_candidate *c, v3 at, v3 side, const aim_request *aim,
                    hands_preshape *placed, hands_transform *palm, double *q, double *clear, int *reached,
                    double *excess, double *thumb_turn, hands_status *st, hands_error *err)
{
    const hands_plan_input *in = x->in;
    const hands_primitive *target = &in->parts[c->part].primitive;
    int power = x->mode == HANDS_GRASP_MODE_POWER;
    *reached = 0, *thumb_turn = NAN;
    if (power && c->family == HANDS_FAMILY_SIDE && target->type == HANDS_PRIMITIVE_CYLINDER) {
        /* a wrap spans the hand's breadth along the axis: centred on the cylinder's height (a
         * short one's, a mug's, is all the hand gets; the three heights come to one) */
        v3 a = quat_rotate(target->pose.rot, v3_make(0, 0, 1));
        at = v3_madd(at, a, -v3_dot(v3_sub(at, target->pose.pos), a));
    }
    if (power && (*st = hands__plan_wrap_place(in->hand, x->sys, &x->rest.part[x->rest_palm], target, at, c->pinch,
                                               side, x->o->clearance * aim->palm_away, &placed->state, palm, err)) != HANDS_OK)
        return 0;
    if (power && (*st = lift_off_support(x, x->o->clearance, palm, err)) != HANDS_OK)
        return 0;
    if (!reach_pose(in, x->ws, power, palm, q, excess, st, err))
        return 0;
    *reached = 1;
    /* a thumb to re-aim is judged after it moves, as the settling fingers are */
    unsigned movable = power ? (1u << HANDS_FINGER_COUNT) - 1
                             : (hands_structure_fingers(c->structure) & ~HANDS_FINGER_BIT_THUMB &
                                ~(1u << placed->pinch_finger)) |
                                   (aim->thumb ? HANDS_FINGER_BIT_THUMB : 0u);
    if (!clear_pose(in, &placed->state, palm, q, movable, clear, st, err))
        return 0;
    if (aim->thumb) /* only now: most poses fail the tests before */
        reaim_thumb(x, c, aim->aperture, aim->hooked, &aim->placed, palm, placed);
    if (!power) {
        if (!c->tripod) /* a small tripod's middle finger stays beside the index */
            settle_fingers(in, x->sys, c->structure, palm, 0.2 * x->o->clearance, placed);
        return clear_pose(in, &placed->state, palm, q, 0, clear, st, err);
    }
    /* a wrap's thumb, whose place costs the most, only for a hand clear without it */
    hands__plan_wrap_fingers(in->hand, x->sys, target, in->support, palm, x->o->clearance, &placed->state);
    if (!clear_pose(in, &placed->state, palm, q, HANDS_FINGER_BIT_THUMB, clear, st, err))
        return 0;
    *thumb_turn = hands__plan_wrap_thumb(in->hand, x->sys, target, in->support, palm, x->o->clearance, &placed->state);
    return clear_pose(in, &placed->state, palm, q, 0, clear, st, err);
}

/* A wrap of a cylinder's or cone's side that passed, tried again with the palm PALM_NEAR
 * clearances from the side, and kept so when that passes too: the paper's palm in contact.
 * The thenar lets it on a few (it is tried after, not before, as most wraps fail for other
 * reasons); on the sample mug it brings the index's and the middle's inner phalanges onto the
 * side, Q1 0.036 -> 0.128 (0.2 and 0.4 clearances gave 0.095 and 0.037). */
#define PALM_NEAR 0.3

static hands_status palm_nearer(context *x, const hands_candidate *c, v3 at, v3 side, const aim_request *ar,
                                hands_preshape *placed, hands_transform *palm, double *q, double *clear, double *turn,
                                hands_error *err)
{
    aim_request near_ar = *ar;
    near_ar.palm_away = PALM_NEAR;
    /* a wrap places the hand and its posture anew: the pose that passed is only overwritten */
    hands_preshape p = *placed;
    hands_transform near;
    double nq[HANDS_ARM_JOINTS], nclear[3], excess, nturn;
    int reached;
    hands_status st = HANDS_OK;
    if (try_pose(x, c, at, side, &near_ar, &p, &near, nq, nclear, &reached, &excess, &nturn, &st, err)) {
        *placed = p, *palm = near, *turn = nturn;
        memcpy(q, nq, sizeof nq);
        memcpy(clear, nclear, sizeof nclear);
    }
    return st;
}

/* Tests 5 and 6 on a prepared candidate; the preshape and arm of the pose that passed in *pre
 * and q, with its wrist and cost. A power wrap does not use the preshape: one clearance. */
static hands_status evaluate(context *x, hands_candidate *c, hands_preshape *pre, double *q, hands_error *err)
{
    const hands_plan_input *in = x->in;
    double limit = hands_arm_length(in->arm), clear[3] = {0}, reach = 0, excess = INFINITY, room = room_along(x, c);
    int reached = 0, widths = x->mode == HANDS_GRASP_MODE_POWER ? 1 : 3;
    /* a box's faces are tried hooked too, after the plain preshapes: over its top edge from above,
     * where a plain preshape's fingers reach into the top */
    int hooks = x->mode != HANDS_GRASP_MODE_POWER && c->family == HANDS_FAMILY_FACES ? widths : 0;
    hands_status st = HANDS_OK;
    for (int k = 1; k <= widths + hooks; k++) {
        int hooked = k > widths, width = hooked ? k - widths : k;
        double aperture = c->gap + width * x->o->clearance;
        if (preshape(&x->cache, in, x->sys, c->structure, c->tripod, aperture, pre) != HANDS_OK ||
            (hooked && hands_plan_preshape_hook(in->hand, pre, c->structure, HOOK, pre, NULL) != HANDS_OK))
            break;
        v3 middle = finger_middle(x, c, pre);
        int aim = v3_norm(middle) > 0;
        double ex[ROLLS]; /* the limit excess of each roll's unshifted pose the arm missed, else NAN */
        for (int r = 0; r < ROLLS; r++) {
            ex[r] = NAN;
            /* a roll further the way the arm's limit excess did not shrink will not reach */
            if (r >= 3 && ex[r - 2] >= ex[r >= 5 ? r - 4 : 0])
                continue;
            /* the palm side turned about the pinch line: the sides are where the palm is, give
             * or take the roll the arm needs */
            v3 side = quat_rotate(quat_from_axis_angle(c->pinch, rolls[r]), c->palm);
            for (int h = 0; h < SHIFTS && (h == 0 || room > 0); h++) {
                /* the pinch line through the centre, or moved toward the palm across the face when
                 * the preshaped fingers would cut through the object's far edge */
                hands_transform palm;
                v3 at = v3_madd(c->center, c->palm, shifts[h] * fmax(room, 0));
                if ((st = hands_plan_place(in->hand, pre, at, c->pinch, side, x->mode, &palm, err)) != HANDS_OK)
                    return st;
                hands_transform placed_at = palm;
                center_fingers(c, middle, side, &palm);
                reach = v3_dist(palm.pos, in->parts[c->part].env.shoulder);
                if (reach > limit)
                    continue;
                int here = 0;
                hands_preshape placed = *pre;
                double e = INFINITY;
                double turn;
                const aim_request ar = {aim, hooked, aperture, placed_at, 1};
                int ok = try_pose(x, c, at, side, &ar, &placed, &palm, q, clear, &here, &e, &turn, &st, err);
                if (ok && x->mode == HANDS_GRASP_MODE_POWER && c->family == HANDS_FAMILY_SIDE &&
                    (st = palm_nearer(x, c, at, side, &ar, &placed, &palm, q, clear, &turn, err)) != HANDS_OK)
                    return st;
                excess = fmin(excess, e);
                if (!here && h == 0)
                    ex[r] = e;
                if (ok) {
                    *pre = placed;
                    c->wrist = palm;
                    c->numbers[0] = clear[0], c->numbers[1] = clear[1], c->numbers[2] = clear[2];
                    c->cost = pose_cost(x, &palm);
                    c->roll = rolls[r];
                    c->thumb_turn = turn;
                    return HANDS_OK;
                }
                if (st != HANDS_OK)
                    return st;
                reached |= here;
                if (!here && h == 0)
                    break; /* the arm cannot take this roll: shifting will not help */
            }
        }
        if (!reached) /* no roll of this preshape reaches: a wider one will not either */
            break;
    }
    if (!reached)
        reject(c, HANDS_TEST_WRIST, reach, limit, excess);
    else
        reject(c, HANDS_TEST_CLEAR, clear[0], clear[1], clear[2]);
    c->cost = INFINITY;
    return HANDS_OK;
}

static int cheaper(const hands_candidate *a, const hands_candidate *b)
{
    return a->cost < b->cost || (a->cost == b->cost && a->index < b->index);
}

/* order[0 .. n-1]: the candidates of status `status` by cost, ties to the lower index. */
static int sorted(const hands_plan *p, hands_candidate_status status, int *order)
{
    int n = 0;
    for (int i = 0; i < p->count; i++) {
        if (p->candidates[i].status != status)
            continue;
        int j = n++;
        while (j > 0 && cheaper(&p->candidates[i], &p->candidates[order[j - 1]]))
            order[j] = order[j - 1], j--;
        order[j] = i;
    }
    return n;
}

static hands_status check_input(const hands_plan_input *in, const hands_plan_options *o, hands_arm_ik_workspace *ws,
                                hands_plan *out, hands_error *err)
{
    if (!in || !in->hand || !in->arm || !in->parts || in->part_count < 1 || !ws || !out ||
        (in->obstacle_count > 0 && !in->obstacles))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plan: NULL or bad input");
    for (int i = 0; i < in->part_count; i++)
        if (!v3_isfinite(in->parts[i].center))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plan: part %d's centre is not finite", i);
    if (!(o->clearance > 0) || !(o->weight_translation >= 0) || !(o->weight_rotation >= 0) || !isfinite(o->clearance) ||
        !isfinite(o->weight_translation) || !isfinite(o->weight_rotation) || !isfinite(o->mass) ||
        !(o->friction > 0) || !isfinite(o->friction))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "plan: clearance %g m and friction %g must be > 0, weights (%g, %g) >= 0, the mass finite",
                           o->clearance, o->friction, o->weight_translation, o->weight_rotation);
    return HANDS_OK;
}

/* Tests 1-4 on every part's candidates. */
static hands_status gather_candidates(const hands_plan_input *in, const hands_plan_options *o, hands_plan *out,
                                      hands_error *err)
{
    double spreads[HANDS_FINGER_COUNT];
    hands_candidate_options co = {o->reach > 0 ? o->reach : hands_arm_fingertip_reach(in->arm),
                                  hands_hand_spreads(in->hand, spreads), in->goal, in->support, in->obstacles,
                                  in->obstacle_count, 0};
    for (int i = 0; i < in->part_count; i++) {
        hands_status st = hands_plan_candidates(&in->parts[i], i, &co, out->candidates, HANDS_CANDIDATE_MAX, &out->count, err);
        if (st != HANDS_OK)
            return st;
    }
    return HANDS_OK;
}

/* A power wrap of a cylinder's side is centred on its height: the candidates at its three
 * heights with the same pinch and palm side make the same poses. The k-th in order takes the
 * rejection of such a twin tested before it (1); a twin that passed is not copied (its
 * preshape and arm are not kept), the candidate is tested itself (0). */
static int same_wrap_rejected(const context *x, hands_plan *out, const int *order, int k)
{
    hands_candidate *c = &out->candidates[order[k]];
    if (x->mode != HANDS_GRASP_MODE_POWER || c->family != HANDS_FAMILY_SIDE ||
        x->in->parts[c->part].primitive.type != HANDS_PRIMITIVE_CYLINDER)
        return 0;
    for (int j = 0; j < k; j++) {
        const hands_candidate *t = &out->candidates[order[j]];
        if (t->part == c->part && t->family == HANDS_FAMILY_SIDE && t->status == HANDS_CANDIDATE_REJECTED &&
            v3_dist(t->pinch, c->pinch) < 1e-12 && v3_dist(t->palm, c->palm) < 1e-12) {
            reject(c, t->rejected_by, t->numbers[0], t->numbers[1], t->numbers[2]);
            return 1;
        }
    }
    return 0;
}

/* Tests 5 and 6 in the order of the nominal costs: on all, or until one passes. */
static hands_status verify(context *x, hands_plan *out, int *best, hands_error *err)
{
    int order[HANDS_CANDIDATE_MAX];
    int n = sorted(out, HANDS_CANDIDATE_FEASIBLE, order);
    *best = -1;
    for (int k = 0; k < n; k++) {
        hands_candidate *c = &out->candidates[order[k]];
        if ((x->o->pick >= 0 && c->index != x->o->pick) || (*best >= 0 && !x->o->evaluate_all)) {
            c->status = HANDS_CANDIDATE_UNTESTED;
            continue;
        }
        if (same_wrap_rejected(x, out, order, k))
            continue;
        hands_preshape pre;
        double q[HANDS_ARM_JOINTS];
        hands_status st = evaluate(x, c, &pre, q, err);
        if (st != HANDS_OK)
            return st;
        if (c->status == HANDS_CANDIDATE_FEASIBLE && (*best < 0 || cheaper(c, &out->candidates[*best]))) {
            *best = c->index;
            out->preshape = pre.state;
            out->pinch_finger = pre.pinch_finger;
            memcpy(out->arm, q, sizeof q);
        }
    }
    return HANDS_OK;
}

static void count_and_rank(hands_plan *out)
{
    int order[HANDS_CANDIDATE_MAX];
    memset(out->rejected, 0, sizeof out->rejected);
    for (int i = 0; i < out->count; i++)
        if (out->candidates[i].status == HANDS_CANDIDATE_REJECTED)
            out->rejected[out->candidates[i].rejected_by]++;
    int n = sorted(out, HANDS_CANDIDATE_FEASIBLE, order);
    for (int k = 0; k < n; k++)
        out->candidates[order[k]].rank = k;
}

/* The grip force the object's weight needs (safety 2, two opposing contacts) and what the
 * chosen structure can press for long in its mode (0.3 of its maximum). */
static void grip(const hands_plan_input *in, const hands_plan_options *o, hands_plan *out)
{
    double L = hands_hand_model_spec(in->hand)->hand_length;
    out->grip_strength = 0.3 * hands_structure_strength(out->structure, out->mode, L);
    out->grip_force = o->mass > 0 ? 2 * o->mass * 9.81 / (2 * o->friction) : 0;
}

/* The modes to try in turn: the forced one; else the goal's in its order (or the preferred
 * one) and then power, which holds what a pinch cannot. */
static int mode_list(const hands_plan_input *in, const hands_plan_options *o, hands_grasp_mode *m)
{
    int n = 0;
    if (o->mode != HANDS_GRASP_MODE_AUTO) {
        m[n++] = o->mode;
        return n;
    }
    if (in->goal && in->goal->mode_count > 0)
        for (int i = 0; i < in->goal->mode_count && i < HANDS_GOAL_MAX_MODES; i++)
            m[n++] = in->goal->modes[i];
    else
        m[n++] = o->preferred != HANDS_GRASP_MODE_AUTO ? o->preferred : HANDS_GRASP_MODE_PALMAR;
    int has_power = 0;
    for (int i = 0; i < n; i++)
        has_power |= m[i] == HANDS_GRASP_MODE_POWER;
    if (!has_power)
        m[n++] = HANDS_GRASP_MODE_POWER;
    return n;
}

/* Tests 5-6 and the choice in one mode, from the candidates that passed tests 1-4 (passed[]). */
static hands_status plan_in_mode(context *x, hands_grasp_mode mode, const unsigned char *passed, hands_plan *out,
                                 int *best, hands_error *err)
{
    x->mode = mode;
    for (int i = 0; i < out->count; i++) {
        hands_candidate *c = &out->candidates[i];
        if (!passed[i])
            continue;
        c->status = HANDS_CANDIDATE_FEASIBLE, c->rejected_by = HANDS_TEST_NONE;
        c->numbers[0] = c->numbers[1] = c->numbers[2] = 1;
        c->cost = INFINITY, c->rank = -1, c->structure = HANDS_STRUCTURE_AUTO, c->roll = 0, c->thumb_turn = NAN;
        c->tripod = false;
        hands_status st = prepare(x, c, err);
        if (st != HANDS_OK)
            return st;
    }
    hands_status st = verify(x, out, best, err);
    count_and_rank(out);
    return st;
}

static hands_status no_choice(const hands_plan *out, int pick, hands_error *err)
{
    if (pick >= 0)
        return hands__fail(err, HANDS_ERR_UNREACHABLE, "plan: candidate %d was rejected by the %s test", pick,
                           hands_plan_test_name(out->candidates[pick].rejected_by));
    const int *r = out->rejected;
    return hands__fail(err, HANDS_ERR_UNREACHABLE,
                       "plan: no candidate is feasible: %d of %d rejected by reach, %d by spread, %d by free, %d by goal,"
                       " %d by wrist, %d by clear",
                       r[HANDS_TEST_REACH], out->count, r[HANDS_TEST_SPREAD], r[HANDS_TEST_FREE], r[HANDS_TEST_GOAL],
                       r[HANDS_TEST_WRIST], r[HANDS_TEST_CLEAR]);
}

hands_status hands_plan_make(const hands_plan_input *in, const hands_plan_options *opts, hands_arm_ik_workspace *ws,
                             hands_plan *out, hands_error *err)
{
    hands_plan_options o = opts ? *opts : hands_plan_options_defaults();
    hands_status st = check_input(in, &o, ws, out, err);
    if (st != HANDS_OK)
        return st;
    context x;
    memset(&x, 0, sizeof x);
    x.in = in, x.o = &o, x.ws = ws;
    x.mode = o.mode != HANDS_GRASP_MODE_AUTO ? o.mode : o.preferred != HANDS_GRASP_MODE_AUTO ? o.preferred
                                                                                         : HANDS_GRASP_MODE_PALMAR;
    memset(out, 0, sizeof *out);
    out->chosen = -1;
    if ((st = gather_candidates(in, &o, out, err)) != HANDS_OK)
        return st;
    if (o.pick >= out->count)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plan: --pick %d, but there are %d candidates", o.pick,
                           out->count);
    hands_system_postures own;
    x.sys = in->postures;
    if (!x.sys && (st = hands_system_postures_compute(in->hand, &own, err)) != HANDS_OK)
        return st;
    if (!x.sys)
        x.sys = &own;
    double q0[HANDS_ARM_JOINTS];
    if (in->arm_start)
        memcpy(q0, in->arm_start, sizeof q0);
    else
        hands_arm_default_rest(q0);
    if ((st = hands_arm_fk(in->arm, q0, &x.start, err)) != HANDS_OK)
        return st;
    if ((st = hands_body_of_hand(in->hand, &x.sys->posture[HANDS_POSTURE_REST], NULL, &x.rest, err)) != HANDS_OK)
        return st;
    x.rest_palm = hands_body_find(&x.rest, HANDS_BODY_PALM, -1, -1);

    unsigned char passed[HANDS_CANDIDATE_MAX];
    for (int i = 0; i < out->count; i++)
        passed[i] = out->candidates[i].status == HANDS_CANDIDATE_FEASIBLE;
    hands_grasp_mode modes[HANDS_GRASP_MODE_COUNT];
    int n_modes = mode_list(in, &o, modes), best = -1;
    for (int m = 0; m < n_modes && best < 0; m++) {
        if ((st = plan_in_mode(&x, modes[m], passed, out, &best, err)) != HANDS_OK)
            return st;
        if (best < 0 || o.mode != HANDS_GRASP_MODE_AUTO || modes[m] == HANDS_GRASP_MODE_POWER)
            continue;
        out->mode = modes[m], out->structure = out->candidates[best].structure;
        grip(in, &o, out);
        if (out->grip_force > out->grip_strength) { /* too heavy to pinch: held against the palm */
            static _Thread_local hands_plan precise;
            precise = *out;
            int held = -1;
            if ((st = plan_in_mode(&x, HANDS_GRASP_MODE_POWER, passed, out, &held, err)) != HANDS_OK)
                return st;
            if (held >= 0)
                best = held, modes[m] = HANDS_GRASP_MODE_POWER;
            else
                *out = precise;
        }
        x.mode = modes[m];
    }
    if (best < 0)
        return no_choice(out, o.pick, err);
    out->chosen = best;
    out->mode = x.mode;
    if (x.mode == HANDS_GRASP_MODE_POWER && o.structure == HANDS_STRUCTURE_AUTO) /* every digit wraps */
        out->candidates[best].structure = HANDS_STRUCTURE_FIVE_TIMRL;
    out->structure = out->candidates[best].structure;
    grip(in, &o, out);
    if (o.structure != HANDS_STRUCTURE_AUTO && out->structure != o.structure) {
        const hands_candidate *c = &out->candidates[best];
        hands_structure_choice sc;
        return hands_plan_structure(in->hand, c->free_length, c->gap, o.structure, &sc, err);
    }
    return HANDS_OK;
}
