/* The target approach (plan.h): tests 1-4 on the candidates, then each survivor's structure,
 * preshape and palm pose, tests 5 and 6, its cost, and the choice. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/body.h"
#include "hands/plan.h"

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
    return o;
}

/* The finger-side surface's length across the fingers (along pinch x palm). */
static double free_length(const hands_surface *f, hands_vec3 pinch, hands_vec3 palm)
{
    v3 row = v3_normalize_or(v3_cross(pinch, palm), v3_make(0, 0, 0)), bin = v3_cross(f->normal, f->tangent);
    return 2 * (fabs(v3_dot(row, f->tangent)) >= fabs(v3_dot(row, bin)) ? f->half_length : f->half_width);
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
    for (int i = 0; st == HANDS_OK && i < in->obstacle_count; i++) {
        double d;
        st = hands_body_primitive_distance(b, &in->obstacles[i].primitive, &d, NULL, err);
        out[1] = fmin(out[1], d);
    }
    if (st == HANDS_OK)
        st = hands_body_primitive_distance(b, in->target, &out[2], NULL, err);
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
static const int IK_ITERATIONS = 15, IK_SWIVELS = 12; /* a screening solve; a near miss is solved again fully */
#define SHIFTS 4
static const double rolls[ROLLS] = {0, 0.2618, -0.2618, 0.5236, -0.5236, 0.7854, -0.7854};
static const double shifts[SHIFTS] = {0, 0.3, 0.6, 0.9};

/* Least distance of digit f's parts (hand at palm) to the target and the support. */
static double finger_clearance(const hands_plan_input *in, const hands_hand_state *s, const hands_transform *palm,
                               hands_finger f)
{
    hands_body b;
    if (hands_body_of_hand(in->hand, s, palm, &b, NULL) != HANDS_OK)
        return -INFINITY;
    double least = INFINITY;
    for (int i = 0; i < b.count; i++) {
        const hands_body_part *part = &b.part[i];
        if (part->kind != HANDS_BODY_LINK || part->digit != (int)f)
            continue;
        double d;
        if (hands_body_part_primitive_distance(part, in->target, &d, NULL) == HANDS_OK)
            least = fmin(least, d);
        if (in->support && in->support->kind == HANDS_SUPPORT_PLANE &&
            hands_shape_plane_distance(&part->shape, v3_make(0, 0, 1), in->support->height, &d, NULL, NULL) == HANDS_OK)
            least = fmin(least, d);
    }
    return least;
}

/* The structure's other fingers (4.4.4: they move toward their relaxed pinch until they touch
 * the primitive): each one that would cut into the target or the support at the placed
 * preshape closes toward its relaxed pinch, in fifths, to the first posture clear of both. */
static void settle_fingers(const hands_plan_input *in, const hands_system_postures *sys, hands_structure st,
                           const hands_transform *palm, hands_preshape *pre)
{
    unsigned bits = hands_structure_fingers(st) & ~HANDS_FINGER_BIT_THUMB;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        if (!(bits & (1u << f)) || f == (int)pre->pinch_finger)
            continue;
        int o = hands_finger_offset((hands_finger)f);
        double from[HANDS_FINGER_DOF];
        const double *to = sys->posture[hands_pinch_posture((hands_finger)f)].q + o;
        memcpy(from, pre->state.q + o, sizeof from);
        for (int k = 0; k <= 5; k++) {
            for (int j = 0; j < HANDS_FINGER_DOF; j++)
                pre->state.q[o + j] = from[j] + 0.2 * k * (to[j] - from[j]);
            if (finger_clearance(in, &pre->state, palm, (hands_finger)f) >= 0)
                break;
        }
    }
}

/* One palm pose: test 5 (*reached set when the arm IK reached it) and test 6 (clear[3]); 1 when
 * both pass, with the arm in q. */
static int try_pose(const hands_plan_input *in, hands_arm_ik_workspace *ws, const hands_preshape *pre,
                    const hands_transform *palm, double *q, double *clear, int *reached, double *ik_error,
                    hands_status *st, hands_error *err)
{
    hands_arm_ik_result ik;
    hands_arm_ik_options io = hands_arm_ik_options_defaults();
    io.max_iterations = IK_ITERATIONS;
    io.swivel_samples = IK_SWIVELS;
    io.extra_starts = 0;
    if ((*st = hands_arm_ik_solve(in->arm, ws, palm, &io, &ik, err)) != HANDS_OK)
        return 0;
    if (ik.status != HANDS_ARM_IK_REACHED && ik.position_error < 0.01 && /* a near miss: solve it fully */
        (*st = hands_arm_ik_solve(in->arm, ws, palm, NULL, &ik, err)) != HANDS_OK)
        return 0;
    *ik_error = fmin(*ik_error, ik.position_error);
    if (ik.status != HANDS_ARM_IK_REACHED)
        return 0;
    *reached = 1;
    hands_arm_pose ap;
    hands_body b;
    if ((*st = hands_arm_fk(in->arm, ik.q, &ap, err)) != HANDS_OK ||
        (*st = hands_body_of_hand(in->hand, &pre->state, palm, &b, err)) != HANDS_OK ||
        (*st = hands_body_add_arm(&b, &ap, NULL, err)) != HANDS_OK || (*st = clearances(in, &b, clear, err)) != HANDS_OK)
        return 0;
    if (!(clear[0] >= 0 && clear[1] >= 0 && clear[2] >= 0))
        return 0;
    memcpy(q, ik.q, sizeof ik.q);
    return 1;
}

/* How far the surface reaches from its centre along unit direction d (in its plane). */
static double extent_along(const hands_surface *s, hands_vec3 d)
{
    v3 bin = v3_cross(s->normal, s->tangent);
    return fabs(v3_dot(d, s->tangent)) >= fabs(v3_dot(d, bin)) ? s->half_length : s->half_width;
}

/* Tests 5 and 6 and the cost of a candidate that passed 1-4; the preshape and arm of the pose
 * taken in *pre and q. */
static hands_status evaluate(const hands_plan_input *in, const hands_plan_options *o, hands_grasp_mode mode,
                             hands_arm_ik_workspace *ws, const hands_system_postures *sys, const hands_arm_pose *start,
                             hands_candidate *c, hands_preshape *pre, double *q, hands_error *err)
{
    const hands_surface *t = &in->env->surfaces[c->thumb_surface], *f = &in->env->surfaces[c->finger_surface];
    double gap = fabs(v3_dot(v3_sub(f->center, t->center), c->pinch));
    hands_structure_choice sc;
    if (hands_plan_structure(in->hand, free_length(f, c->pinch, c->palm), gap, HANDS_STRUCTURE_AUTO, &sc, NULL) != HANDS_OK) {
        reject(c, HANDS_TEST_SPREAD, gap, 0, 0);
        return HANDS_OK;
    }
    c->structure = o->structure != HANDS_STRUCTURE_AUTO && (sc.valid & (1u << o->structure)) ? o->structure : sc.structure;
    double limit = hands_arm_length(in->arm), clear[3] = {0}, reach = 0, ik_error = INFINITY;
    double room = extent_along(t, c->palm) - hands_hand_model_spec(in->hand)->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1];
    int reached = 0;
    hands_status st = HANDS_OK;
    for (int k = 1; k <= 3; k++) {
        if (hands_plan_preshape(in->hand, sys, c->structure, gap + k * o->clearance, pre, NULL) != HANDS_OK) {
            if (k == 1) { /* the hand cannot open that wide with the pads facing */
                unsigned bits = hands_structure_fingers(c->structure) & ~HANDS_FINGER_BIT_THUMB;
                hands_finger pf = HANDS_INDEX;
                while (pf < HANDS_LITTLE && !(bits & (1u << pf)))
                    pf = (hands_finger)(pf + 1);
                reject(c, HANDS_TEST_SPREAD, gap + o->clearance, hands_hand_max_spread(in->hand, pf), 0);
                return HANDS_OK;
            }
            break;
        }
        for (int r = 0; r < ROLLS; r++) {
            /* the palm side turned about the pinch line: the four sides are where the palm is,
             * give or take the roll the arm needs */
            v3 side = quat_rotate(quat_from_axis_angle(c->pinch, rolls[r]), c->palm);
            for (int h = 0; h < SHIFTS && (h == 0 || room > 0); h++) {
                /* the pinch line through the centre, or moved toward the palm across the face when
                 * the preshaped fingers would cut through the object's far edge */
                hands_transform palm;
                v3 at = v3_madd(in->center, c->palm, shifts[h] * fmax(room, 0));
                if ((st = hands_plan_place(in->hand, pre, at, c->pinch, side, mode, &palm, err)) != HANDS_OK)
                    return st;
                reach = v3_dist(palm.pos, in->env->shoulder);
                if (reach > limit)
                    continue;
                int here = 0;
                hands_preshape placed = *pre;
                settle_fingers(in, sys, c->structure, &palm, &placed);
                if (try_pose(in, ws, &placed, &palm, q, clear, &here, &ik_error, &st, err)) {
                    *pre = placed;
                    c->wrist = palm;
                    c->numbers[0] = clear[0], c->numbers[1] = clear[1], c->numbers[2] = clear[2];
                    c->cost = o->weight_translation * v3_dist(palm.pos, start->palm.pos) +
                              o->weight_rotation * quat_angle_between(palm.rot, start->palm.rot);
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
        reject(c, HANDS_TEST_WRIST, reach, limit, ik_error);
    else
        reject(c, HANDS_TEST_CLEAR, clear[0], clear[1], clear[2]);
    return HANDS_OK;
}

hands_status hands_plan_make(const hands_plan_input *in, const hands_plan_options *opts, hands_arm_ik_workspace *ws,
                             hands_plan *out, hands_error *err)
{
    hands_plan_options o = opts ? *opts : hands_plan_options_defaults();
    if (!in || !in->hand || !in->arm || !in->target || !in->env || !ws || !out ||
        (in->obstacle_count > 0 && !in->obstacles) || !v3_isfinite(in->center))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plan: NULL or bad input");
    if (!(o.clearance > 0) || !(o.weight_translation >= 0) || !(o.weight_rotation >= 0) || !isfinite(o.clearance) ||
        !isfinite(o.mass) || !(o.friction > 0) || !isfinite(o.friction))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "plan: clearance %g m and friction %g must be > 0, weights >= 0, the mass finite", o.clearance,
                           o.friction);
    hands_grasp_mode mode = o.mode != HANDS_GRASP_MODE_AUTO ? o.mode
                            : o.preferred != HANDS_GRASP_MODE_AUTO ? o.preferred : HANDS_GRASP_MODE_PALMAR;
    double spreads[HANDS_FINGER_COUNT];
    hands_candidate_options co = {o.reach > 0 ? o.reach : hands_arm_fingertip_reach(in->arm),
                                  hands_hand_spreads(in->hand, spreads)};
    memset(out, 0, sizeof *out);
    hands_status st = hands_plan_candidates(in->env, &co, out->candidates, &out->count, err);
    if (st != HANDS_OK)
        return st;
    hands_system_postures own;
    const hands_system_postures *sys = in->postures;
    if (!sys && (st = hands_system_postures_compute(in->hand, &own, err)) != HANDS_OK)
        return st;
    if (!sys)
        sys = &own;
    double q0[HANDS_ARM_JOINTS];
    if (in->arm_start)
        memcpy(q0, in->arm_start, sizeof q0);
    else
        hands_arm_default_rest(q0);
    hands_arm_pose start;
    if ((st = hands_arm_fk(in->arm, q0, &start, err)) != HANDS_OK)
        return st;
    int best = -1;
    for (int i = 0; i < out->count; i++) {
        hands_candidate *c = &out->candidates[i];
        hands_preshape pre;
        double q[HANDS_ARM_JOINTS];
        if (c->status == HANDS_CANDIDATE_FEASIBLE &&
            (st = evaluate(in, &o, mode, ws, sys, &start, c, &pre, q, err)) != HANDS_OK)
            return st;
        out->rejected[c->rejected_by]++;
        int wanted = o.pick >= 0 ? i == o.pick : best < 0 || c->cost < out->candidates[best].cost;
        if (c->status == HANDS_CANDIDATE_FEASIBLE && wanted) {
            best = i;
            out->preshape = pre.state;
            out->pinch_finger = pre.pinch_finger;
            memcpy(out->arm, q, sizeof q);
        }
    }
    out->rejected[HANDS_TEST_NONE] = 0;
    if (o.pick >= out->count)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "plan: --pick %d, but there are %d candidates", o.pick,
                           out->count);
    if (o.pick >= 0 && best < 0)
        return hands__fail(err, HANDS_ERR_UNREACHABLE, "plan: candidate %d was rejected by the %s test", o.pick,
                           hands_plan_test_name(out->candidates[o.pick].rejected_by));
    if (best < 0)
        return hands__fail(err, HANDS_ERR_UNREACHABLE,
                           "plan: no candidate is feasible: %d of %d rejected by reach, %d by spread, %d by free, %d by goal,"
                           " %d by wrist, %d by clear",
                           out->rejected[HANDS_TEST_REACH], out->count, out->rejected[HANDS_TEST_SPREAD],
                           out->rejected[HANDS_TEST_FREE], out->rejected[HANDS_TEST_GOAL], out->rejected[HANDS_TEST_WRIST],
                           out->rejected[HANDS_TEST_CLEAR]);
    out->chosen = best;
    out->mode = mode;
    out->structure = out->candidates[best].structure;
    double L = hands_hand_model_spec(in->hand)->hand_length;
    out->grip_strength = 0.3 * hands_structure_strength(out->structure, mode, L);
    out->grip_force = o.mass > 0 ? 2 * o.mass * 9.81 / (2 * o.friction) : 0;
    if (o.mode == HANDS_GRASP_MODE_AUTO && out->grip_force > out->grip_strength) {
        out->mode = HANDS_GRASP_MODE_POWER; /* too heavy to pinch: held against the palm */
        out->grip_strength = 0.3 * hands_structure_strength(out->structure, out->mode, L);
    }
    if (o.structure != HANDS_STRUCTURE_AUTO && out->structure != o.structure) {
        const hands_candidate *c = &out->candidates[best];
        const hands_surface *f = &in->env->surfaces[c->finger_surface];
        double gap = fabs(v3_dot(v3_sub(f->center, in->env->surfaces[c->thumb_surface].center), c->pinch));
        hands_structure_choice sc;
        return hands_plan_structure(in->hand, free_length(f, c->pinch, c->palm), gap, o.structure, &sc, err);
    }
    return HANDS_OK;
}
