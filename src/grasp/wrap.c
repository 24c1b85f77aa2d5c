/* The power grasp's wrap (plan.h): the palm brought against the object, then every digit
 * closed onto it. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/body.h"
#include "grasp/plan_internal.h"

/* Least distance of the links of digit f (f < 0: the palm) to the target and, when given, the
 * support plane (NULL: none). */
static double digit_distance(const hands_hand_model *model, const hands_hand_state *s, const hands_transform *palm,
                             const hands_primitive *target, const hands_scene_support *support, int f)
{
    hands_body b;
    if (f >= 0) {
        if (hands__body_of_digit(model, (hands_finger)f, s->q + hands_finger_offset((hands_finger)f), palm, &b) !=
            HANDS_OK)
            return -INFINITY;
    } else {
        if (hands_body_of_hand(model, s, palm, &b, NULL) != HANDS_OK)
            return -INFINITY;
        int n = 0;
        for (int i = 0; i < b.count; i++)
            if (b.part[i].kind == HANDS_BODY_PALM)
                b.part[n++] = b.part[i];
        b.count = n;
    }
    double least = -INFINITY, d;
    if (hands_body_primitive_distance(&b, target, &least, NULL, NULL) != HANDS_OK)
        return -INFINITY;
    if (support && support->kind == HANDS_SUPPORT_PLANE &&
        hands_body_plane_distance(&b, v3_make(0, 0, 1), support->height, &d, NULL, NULL) == HANDS_OK)
        least = fmin(least, d);
    return least;
}

/* Digit f at s on its path: s in [-1, 0] from its open end (a finger: flat; the thumb: its
 * widest opposition, hands_hand_max_spread_posture) to `from`, s in [0, 1] from `from` to the
 * fist. */
static void along(const hands_hand_model *model, const hands_system_postures *sys, int f, const double *from, double s,
                  hands_hand_state *st)
{
    int o = hands_finger_offset((hands_finger)f), n = hands_finger_dof((hands_finger)f);
    double open[HANDS_THUMB_DOF], finger[HANDS_FINGER_DOF];
    const double *to = sys->posture[HANDS_POSTURE_FIST].q + o;
    if (s < 0 && f == HANDS_THUMB) {
        hands_hand_max_spread_posture(model, HANDS_INDEX, open, finger);
        to = open;
    } else if (s < 0) {
        to = sys->posture[HANDS_POSTURE_FLAT].q + o;
    }
    double a = fabs(s);
    for (int j = 0; j < n; j++)
        st->q[o + j] = from[j] + a * (to[j] - from[j]);
}

/* Closes digit f from its posture in *st toward the fist (or opens it toward flat when it cuts
 * into the target already) to the last posture at least `keep` from the target. */
static void close_digit(const hands_hand_model *model, const hands_system_postures *sys, const hands_primitive *target,
                        const hands_scene_support *support, const hands_transform *palm, int f, double keep,
                        hands_hand_state *st)
{
    double from[HANDS_THUMB_DOF];
    int o = hands_finger_offset((hands_finger)f), n = hands_finger_dof((hands_finger)f);
    memcpy(from, st->q + o, n * sizeof(double));
#define CLEAR_AT(s) (along(model, sys, f, from, (s), st), digit_distance(model, st, palm, target, support, f) >= keep)
    /* lo: the most closed clear step, hi: the next, not clear (NAN: the fist is clear) */
    double lo = 0, hi = NAN;
    if (CLEAR_AT(0)) { /* clear at rest: close by tenths to the first contact */
        for (int k = 1; k <= 10 && isnan(hi); k++) {
            if (CLEAR_AT(0.1 * k))
                lo = 0.1 * k;
            else
                hi = 0.1 * k;
        }
    } else { /* cutting in at rest: open by tenths to the first clear posture */
        hi = 0, lo = NAN;
        for (int k = 1; k <= 10 && isnan(lo); k++) {
            if (CLEAR_AT(-0.1 * k))
                lo = -0.1 * k;
            else
                hi = -0.1 * k;
        }
        if (isnan(lo)) { /* nowhere clear: leave it as it was */
            along(model, sys, f, from, 0, st);
            return;
        }
    }
    for (int i = 0; i < 7 && !isnan(hi); i++) { /* to 1e-3 of the path */
        double mid = 0.5 * (lo + hi);
        if (CLEAR_AT(mid))
            lo = mid;
        else
            hi = mid;
    }
#undef CLEAR_AT
    along(model, sys, f, from, lo, st);
}

/* m: how far beyond the knuckles a wrapped cylinder's or cone's axis lies. The thumb's
 * metacarpal (the thenar) stands out in front of the palm's proximal half: with the axis over
 * the knuckles, every side wrap of the generated 8 cm cylinder had it 1.7-2.4 cm inside the
 * cylinder and was rejected, so only wraps rolled onto the top edge were left, and none held.
 * Swept on the generated set and the mug: 1.5 cm and 2.5 cm held as many, 2 cm the most. */
static const double WRAP_DISTAL = 0.02;
enum { WRAP_STEPS = 3 };

/* The palm frame with its back toward palm_side and the fingers along pinch (across palm_side),
 * so that a cylinder's axis lies across the palm, at `center` `distal` beyond the palm's
 * distal edge and `away` beyond the palm's surface. */
static hands_transform wrap_frame(const hands_hand_model *model, const hands_hand_state *state,
                                  const hands_body_part *palm_local, hands_vec3 center, hands_vec3 pinch,
                                  hands_vec3 palm_side, double away, double distal, hands_body_part *palm_part)
{
    v3 z = palm_side, x = v3_normalize_or(v3_madd(pinch, z, -v3_dot(pinch, z)), v3_make(0, 0, 0)), y = v3_cross(z, x);
    m3 r = {{{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}}};
    hands_transform id = xform_make(quat_identity(), v3_make(0, 0, 0)), pose = xform_make(quat_from_m3(&r), center);
    hands_body b;
    v3 at = v3_make(0.06, 0, 0);
    memset(palm_part, 0, sizeof *palm_part);
    palm_part->kind = HANDS_BODY_PALM;
    palm_part->shape = hands_shape_box(v3_make(0.04, 0.04, 0.01), id);
    int have = palm_local != NULL;
    if (have)
        *palm_part = *palm_local;
    else if (hands_body_of_hand(model, state, &id, &b, NULL) == HANDS_OK)
        *palm_part = b.part[hands_body_find(&b, HANDS_BODY_PALM, -1, -1)], have = 1;
    if (have) {
        const hands_shape *palm = &palm_part->shape;
        at = v3_make(palm->pose.pos.x + palm->half_extents.x + distal, palm->pose.pos.y,
                     palm->pose.pos.z - palm->half_extents.z - away);
    }
    pose.pos = v3_sub(center, quat_rotate(pose.rot, at));
    return pose;
}

hands_status hands__plan_wrap_place(const hands_hand_model *model, const hands_system_postures *sys,
                                    const hands_body_part *palm_local, const hands_primitive *target, hands_vec3 center, hands_vec3 pinch,
                                    hands_vec3 palm_side, double clearance, hands_hand_state *state,
                                    hands_transform *palm_pose, hands_error *err)
{
    if (!model || !sys || !target || !state || !palm_pose || !(clearance > 0) || !isfinite(clearance) ||
        !(fabs(v3_norm(palm_side) - 1) < 1e-6) || !v3_isfinite(center) || !(v3_norm(v3_cross(pinch, palm_side)) > 0.1))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "wrap: NULL argument, bad clearance, palm side or pinch");
    hands_status st = hands_primitive_validate(target, err);
    if (st != HANDS_OK)
        return st;
    *state = sys->posture[HANDS_POSTURE_REST];
    hands_body_part local, placed;
    v3 axis = quat_rotate(target->pose.rot, v3_make(0, 0, 1));
    int side = (target->type == HANDS_PRIMITIVE_CYLINDER || target->type == HANDS_PRIMITIVE_CONE) &&
               fabs(v3_dot(axis, palm_side)) < 0.9; /* the axis across the palm (rolled up to 45 degrees), not toward it */
    double distal = side ? WRAP_DISTAL : 0;
    *palm_pose = wrap_frame(model, state, palm_local, center, pinch, palm_side, 0.1, distal, &local);
    placed = local;
    /* the palm holds the object: a sphere curves away from it on every side, so the palm comes
     * to half the clearance before the thumb's base (the thenar) meets it; a cylinder's or a
     * box's side stays near the palm across it, and the thenar would cut in */
    double away = target->type == HANDS_PRIMITIVE_SPHERE ? 0.5 * clearance : clearance;
    /* the palm to `away` from the object along the palm side: secant steps on the distance
       (the first a whole step), as near as four whole steps came in three */
    double moved = 0, last_moved = 0, last_d = NAN;
    for (int i = 0; i < WRAP_STEPS; i++) {
        double d = -INFINITY; /* the palm's box moves with the palm frame: no body to rebuild */
        placed.shape.pose = xform_mul(*palm_pose, local.shape.pose);
        if (v3_isfinite(placed.shape.pose.pos))
            hands_body_part_primitive_distance(&placed, target, &d, NULL);
        if (!isfinite(d))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "wrap: the hand's pose is not finite");
        /* the distance grows at most as fast as the palm moves: a slope under a half (a face
           or edge swapped for another, or the palm sliding past) gets a whole step */
        double slope = i > 0 ? (d - last_d) / (moved - last_moved) : 1;
        if (!(slope >= 0.5 && slope <= 1.05))
            slope = 1;
        double step = (away - d) / slope;
        last_d = d, last_moved = moved, moved += step;
        palm_pose->pos = v3_madd(palm_pose->pos, palm_side, step);
    }
    return HANDS_OK;
}

/* Where a wrapping thumb goes on a cylinder's or cone's side: the axis point level with the
 * index finger's knuckle (a pad's breadth inside the ends), the direction from it to the side
 * facing the wrist, the way round toward the palm (zero when the palm faces along the axis:
 * over an end no turn is defined), the radius there. 0: no wrist side; 1: the wrist side only;
 * 2: turns too. */
typedef struct side_frame {
    v3 axis_point, wrist, toward;
    double radius;
} side_frame;

static int side_frame_of(const hands_hand_model *model, const hands_primitive *p, const hands_transform *palm_pose,
                         const hands_hand_state *state, side_frame *f)
{
    hands_digit_pose index;
    if (hands_digit_fk(model, HANDS_INDEX, state->q + hands_finger_offset(HANDS_INDEX), palm_pose, &index, NULL) !=
        HANDS_OK)
        return 0;
    const hands_hand_spec *sp = hands_hand_model_spec(model);
    double h = 0.5 * p->dims[1], pad = sp->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1] + 0.003;
    v3 a = quat_rotate(p->pose.rot, v3_make(0, 0, 1));
    double z = v3_dot(v3_sub(index.base.pos, p->pose.pos), a);
    z = h > pad ? fmax(-h + pad, fmin(h - pad, z)) : 0;
    v3 back = v3_neg(quat_rotate(palm_pose->rot, v3_make(1, 0, 0)));
    v3 dir = v3_madd(back, a, -v3_dot(back, a));
    if (!(v3_norm(dir) > 1e-6))
        return 0;
    f->wrist = v3_normalize_or(dir, dir);
    v3 palm = quat_rotate(palm_pose->rot, v3_make(0, 0, 1)); /* from the object toward the palm */
    v3 toward = v3_madd(palm, a, -v3_dot(palm, a));
    toward = v3_madd(toward, f->wrist, -v3_dot(toward, f->wrist));
    double n = v3_norm(toward);
    f->toward = n > 1e-6 ? v3_scale(toward, 1 / n) : v3_make(0, 0, 0);
    f->axis_point = v3_madd(p->pose.pos, a, z);
    f->radius = p->type == HANDS_PRIMITIVE_CONE ? p->dims[0] * (h - z) / (2 * h) : p->dims[0];
    return n > 1e-6 ? 2 : 1;
}

/* The point of a side frame turned `turn` about the axis, `off` out from the surface. */
static v3 side_point(const side_frame *f, double turn, double off)
{
    v3 dir = v3_add(v3_scale(f->wrist, cos(turn)), v3_scale(f->toward, sin(turn)));
    return v3_madd(f->axis_point, dir, f->radius + off);
}

int hands__wrap_thumb_point(const hands_hand_model *model, const hands_primitive *p, const hands_transform *palm_pose,
                            const hands_hand_state *state, double off, double turn, hands_vec3 *out)
{
    if (p->type == HANDS_PRIMITIVE_SPHERE) { /* on its equator seen from the palm, wrist side */
        v3 back = v3_neg(quat_rotate(palm_pose->rot, v3_make(1, 0, 0)));
        v3 n = quat_rotate(palm_pose->rot, v3_make(0, 0, 1));
        v3 dir = v3_madd(back, n, -v3_dot(back, n));
        if (!(v3_norm(dir) > 1e-6))
            return 0;
        *out = v3_madd(p->pose.pos, v3_normalize_or(dir, dir), p->dims[0] + off);
        return 1;
    }
    side_frame f;
    int got = p->type == HANDS_PRIMITIVE_CYLINDER || p->type == HANDS_PRIMITIVE_CONE
                  ? side_frame_of(model, p, palm_pose, state, &f)
                  : 0;
    if (got == 0 || (got == 1 && turn != 0))
        return 0;
    *out = side_point(&f, turn, off);
    return 1;
}

/* Thumb angles with the tip at world point `at` (IK from *state's; within 6 mm: the closing
 * brings it the rest of the way, so a coarse solve will do). */
static int thumb_to(const hands_hand_model *model, const hands_transform *palm_pose, v3 at, const hands_hand_state *state,
                    double *q)
{
    hands_ik_result res;
    hands_thumb_ik_options o = hands_thumb_ik_options_defaults();
    o.tolerance = 5e-4, o.max_iterations = 12;
    return hands_thumb_ik(model, xform_apply(xform_inv(*palm_pose), at), state->q, &o, q, &res, NULL) == HANDS_OK &&
           res.error <= 0.006;
}

/* rad: the turns about a cylinder's or cone's axis tried for the wrapping thumb (< 0: away from
 * the palm), the wrist side first. The wrist side of a thick cylinder is often beyond the thumb
 * or behind its own metacarpal (the generated 8 cm cylinder: 2.2 cm short). In the order they
 * were taken planning the generated set and the mug (of 227 thumbs placed: 103, 69, 34, 4, 9, 6, 2). */
static const double THUMB_TURNS[] = {0, -0.35, -0.7, 0.35, -1.05, 0.7, 1.05};

/* A wrapping thumb opposite the fingers (hands__wrap_thumb_point: a cylinder's, cone's or
 * sphere's side facing the wrist), its tip `keep` beyond its pad, where it reaches; on a
 * cylinder's or a cone's side the first of THUMB_TURNS about the axis where the whole thumb is
 * clear of it, else the wrist side where the tip reaches (*turn: the turn taken). 0 when none
 * (or another primitive), the state untouched. */
static int place_thumb(const hands_hand_model *model, const hands_primitive *target, const hands_transform *palm_pose,
                       double keep, hands_hand_state *state, double *turn)
{
    double r = hands_hand_model_spec(model)->digit[HANDS_THUMB].radius[HANDS_THUMB_DOF - 1];
    double q[HANDS_THUMB_DOF], first[HANDS_THUMB_DOF];
    side_frame f; /* a sphere's one point, a cylinder's or cone's side frame once for every turn */
    int round = target->type == HANDS_PRIMITIVE_CYLINDER || target->type == HANDS_PRIMITIVE_CONE;
    int frame = round ? side_frame_of(model, target, palm_pose, state, &f) : 0;
    int turns = frame == 2 ? (int)(sizeof THUMB_TURNS / sizeof THUMB_TURNS[0]) : 1;
    int reached = 0;
    v3 at;
    if (round ? frame == 0 : !hands__wrap_thumb_point(model, target, palm_pose, state, r + keep, 0, &at))
        return 0;
    for (int i = 0; i < turns; i++) {
        if (frame > 0)
            at = side_point(&f, THUMB_TURNS[i], r + keep);
        if (!thumb_to(model, palm_pose, at, state, q))
            continue;
        if (i == 0)
            memcpy(first, q, sizeof q), reached = 1;
        hands_hand_state s = *state;
        memcpy(s.q, q, sizeof q);
        if (turns == 1 || digit_distance(model, &s, palm_pose, target, NULL, HANDS_THUMB) >= 0) {
            memcpy(state->q, q, sizeof q);
            *turn = THUMB_TURNS[i];
            return 1;
        }
    }
    if (reached)
        memcpy(state->q, first, sizeof first), *turn = 0;
    return reached;
}

void hands__plan_wrap_fingers(const hands_hand_model *model, const hands_system_postures *sys,
                              const hands_primitive *target, const hands_scene_support *support,
                              const hands_transform *palm_pose, double clearance, hands_hand_state *state)
{
    for (int f = HANDS_FINGER_COUNT - 1; f > 0; f--)
        close_digit(model, sys, target, support, palm_pose, f, 0.2 * clearance, state);
}

double hands__plan_wrap_thumb(const hands_hand_model *model, const hands_system_postures *sys,
                              const hands_primitive *target, const hands_scene_support *support,
                              const hands_transform *palm_pose, double clearance, hands_hand_state *state)
{
    /* the thumb opposite the fingers on a cylinder's, cone's or sphere's side, else over them */
    double turn = NAN;
    if (!place_thumb(model, target, palm_pose, clearance, state, &turn))
        close_digit(model, sys, target, support, palm_pose, HANDS_THUMB, 0.2 * clearance, state);
    return turn;
}

hands_status hands_plan_wrap(const hands_hand_model *model, const hands_system_postures *sys, const hands_primitive *target,
                             hands_vec3 center, hands_vec3 pinch, hands_vec3 palm_side, double clearance,
                             hands_hand_state *state, hands_transform *palm_pose, hands_error *err)
{
    hands_status st =
        hands__plan_wrap_place(model, sys, NULL, target, center, pinch, palm_side, clearance, state, palm_pose, err);
    if (st == HANDS_OK) {
        hands__plan_wrap_fingers(model, sys, target, NULL, palm_pose, clearance, state);
        (void)hands__plan_wrap_thumb(model, sys, target, NULL, palm_pose, clearance, state);
    }
    return st;
}
