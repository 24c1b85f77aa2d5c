/* The target approach end to end on a block on the table with the default arm: a feasible
 * choice that is the cheapest by costs recomputed here from the wrist poses and the arm's start
 * (4.4.2: wrist travel + 0.1 m/rad x rotation); its pinch line along the face normal, through
 * the centre or, where the fingers would cut the far edge, moved toward the palm across the
 * face; the preshaped hand and the arm clear of the table and not inside the block; the
 * bottom face's pair rejected as blocked; beyond reach every candidate rejected with the count
 * in the message; a picked rejected candidate names its test; a forced structure that does not
 * fit lists the valid ones. */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "core/vecmath.h"
#include "hands/body.h"
#include "hands/plan.h"

typedef struct world {
    hands_hand_model *hand;
    hands_arm_model *arm;
    hands_arm_ik_workspace *ws;
    hands_primitive block;
    hands_scene_support table;
    hands_plan_part part;
    hands_plan_input in;
} world;

static void make_world(world *w, hands_vec3 at, hands_vec3 dims)
{
    memset(w, 0, sizeof *w);
    w->hand = test_hand_model(HANDS_RIGHT);
    hands_arm_params ap = hands_arm_params_defaults();
    assert_int_equal(hands_arm_model_create(&ap, &w->arm, NULL), HANDS_OK);
    assert_int_equal(hands_arm_ik_workspace_create(&w->ws, NULL), HANDS_OK);
    w->block = (hands_primitive){HANDS_PRIMITIVE_BLOCK, {dims.x, dims.y, dims.z}, xform_make(quat_identity(), at)};
    w->table = (hands_scene_support){HANDS_SUPPORT_PLANE, 0.0, {HANDS_PRIMITIVE_BLOCK, {1, 1, 1}, {{1, 0, 0, 0}, {0, 0, 0}}}};
    hands_arm_pose start;
    double q[HANDS_ARM_JOINTS];
    hands_arm_default_rest(q);
    assert_int_equal(hands_arm_fk(w->arm, q, &start, NULL), HANDS_OK);
    assert_int_equal(hands_plan_part_make("whole", &w->block, 0, at, true, &w->table, NULL, 0, start.shoulder, NULL,
                                          &w->part, NULL),
                     HANDS_OK);
    w->in = (hands_plan_input){w->hand, w->arm, &w->part, 1, &w->table, NULL, 0, NULL, NULL, NULL};
}

static void free_world(world *w)
{
    hands_arm_ik_workspace_destroy(w->ws);
    hands_arm_model_destroy(w->arm);
    hands_hand_model_destroy(w->hand);
}

static double quat_angle(hands_quat a, hands_quat b)
{
    double d = fabs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z);
    return 2 * acos(fmin(1, d));
}

/* The part of v across unit d. */
static hands_vec3 across(hands_vec3 v, hands_vec3 d)
{
    double k = v.x * d.x + v.y * d.y + v.z * d.z;
    return (hands_vec3){v.x - k * d.x, v.y - k * d.y, v.z - k * d.z};
}

/* The chosen preshape's thumb tip, and the unit pinch line from it to the pinch finger's tip. */
static hands_vec3 pinch_line(const world *w, const hands_plan *p, hands_vec3 *d)
{
    const hands_candidate *c = &p->candidates[p->chosen];
    hands_digit_pose tp, fp;
    hands_digit_fk(w->hand, HANDS_THUMB, p->preshape.q, &c->wrist, &tp, NULL);
    hands_digit_fk(w->hand, p->pinch_finger, p->preshape.q + hands_finger_offset(p->pinch_finger), &c->wrist, &fp, NULL);
    *d = (hands_vec3){fp.tip.x - tp.tip.x, fp.tip.y - tp.tip.y, fp.tip.z - tp.tip.z};
    double n = sqrt(d->x * d->x + d->y * d->y + d->z * d->z);
    d->x /= n, d->y /= n, d->z /= n;
    return tp.tip;
}

/* How far (m) point x lies from the centre line, the line through the block's centre along
 * unit d, leaving out any offset along the palm side as the pose's roll turned it (the shift
 * toward the palm); *along the offset along it, which must lie on the palm's side. */
static double centre_miss(const hands_candidate *c, hands_vec3 x, hands_vec3 d, double *along)
{
    /* the palm side turned by the pose's roll about the pinch line (Rodrigues) */
    hands_vec3 k = c->pinch, v = c->palm;
    double cr = cos(c->roll), sr = sin(c->roll), kv = k.x * v.x + k.y * v.y + k.z * v.z;
    hands_vec3 kxv = {k.y * v.z - k.z * v.y, k.z * v.x - k.x * v.z, k.x * v.y - k.y * v.x};
    hands_vec3 side = {v.x * cr + kxv.x * sr + k.x * kv * (1 - cr), v.y * cr + kxv.y * sr + k.y * kv * (1 - cr),
                       v.z * cr + kxv.z * sr + k.z * kv * (1 - cr)};
    hands_vec3 off = across((hands_vec3){0.1 - x.x, -0.2 - x.y, 0.03 - x.z}, d);
    *along = off.x * side.x + off.y * side.y + off.z * side.z;
    hands_vec3 rest = {off.x - *along * side.x, off.y - *along * side.y, off.z - *along * side.z};
    return sqrt(rest.x * rest.x + rest.y * rest.y + rest.z * rest.z);
}

/* With the paper's placement (`pinch`), the chosen preshape's pinch line (thumb tip - pinch
 * finger tip) within 2 degrees of the thumb face's normal and through the block's centre
 * (1 mm). Else the thumb opposes the grasp fingers' middle: the thumb's tip and the middle of
 * the fingers' tips (in the preshape before the other fingers settled: that preshape at one of
 * the three apertures tried, the gap plus 1, 2 or 3 clearances) both lie on the line through
 * the centre along the normal (1 mm), the hand moved across the fingers and the thumb aimed
 * back onto the line. */
static void check_opposition(const world *w, const hands_plan *p, int pinch)
{
    const hands_candidate *c = &p->candidates[p->chosen];
    hands_vec3 d, normal = w->part.env.surfaces[c->thumb_surface].normal, inward = {-normal.x, -normal.y, -normal.z};
    hands_vec3 thumb = pinch_line(w, p, &d);
    double along, miss;
    if (pinch) {
        assert_true(acos(fmin(1, d.x * inward.x + d.y * inward.y + d.z * inward.z)) < 2 * 3.14159265358979 / 180);
        miss = centre_miss(c, thumb, d, &along);
        assert_true(miss < 1e-3);
        assert_true(along <= 1e-3 && along >= -0.03);
        return;
    }
    miss = centre_miss(c, thumb, inward, &along);
    print_message("thumb tip %.2f mm from the centre line\n", 1e3 * miss);
    assert_true(miss < 1e-3);
    assert_true(along <= 1e-3 && along >= -0.03);
    /* re-aimed, the thumb still presses with its pad: within 1 rad of facing the face (reaching
     * across the fingers turns it: 0.66 and 0.85 rad here, 0.28 and 0.49 where the hand left it) */
    hands_digit_pose tp;
    hands_digit_fk(w->hand, HANDS_THUMB, p->preshape.q, &c->wrist, &tp, NULL);
    double facing = tp.pad_normal.x * inward.x + tp.pad_normal.y * inward.y + tp.pad_normal.z * inward.z;
    print_message("thumb pad %.2f rad from facing the face\n", acos(fmin(1, facing)));
    assert_true(acos(fmin(1, facing)) < 1);
    hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(w->hand, &sys, NULL), HANDS_OK);
    unsigned bits = hands_structure_fingers(p->structure) & ~HANDS_FINGER_BIT_THUMB;
    double best = INFINITY, best_along = 0;
    for (int width = 1; width <= 3; width++) {
        hands_preshape pre;
        if (hands_plan_preshape(w->hand, &sys, p->structure, c->gap + width * 0.015, &pre, NULL) != HANDS_OK)
            continue;
        hands_vec3 sum = {0, 0, 0};
        int count = 0;
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
            hands_digit_pose dp;
            if (!(bits & (1u << f)))
                continue;
            hands_digit_fk(w->hand, (hands_finger)f, pre.state.q + hands_finger_offset((hands_finger)f), &c->wrist,
                           &dp, NULL);
            sum.x += dp.tip.x, sum.y += dp.tip.y, sum.z += dp.tip.z, count++;
        }
        assert_true(count >= 2);
        double a, m = centre_miss(c, (hands_vec3){sum.x / count, sum.y / count, sum.z / count}, inward, &a);
        if (m < best)
            best = m, best_along = a;
    }
    print_message("fingers' middle %.2f mm from the centre line, %.1f mm along the palm side\n", 1e3 * best,
                  1e3 * best_along);
    assert_true(best < 1e-3); /* (along the palm side the fingers' tips lie as deep as they reach) */
}

static void test_block_on_table(void **state)
{
    (void)state;
    world w;
    /* a 4 x 4 x 6 cm block in front of the right shoulder */
    make_world(&w, v3_make(0.1, -0.2, 0.03), v3_make(0.04, 0.04, 0.06));
    static hands_plan p, lazy;
    hands_error e;
    hands_plan_options all = hands_plan_options_defaults();
    all.evaluate_all = true;
    hands_status st = hands_plan_make(&w.in, &all, w.ws, &p, &e);
    if (st != HANDS_OK)
        print_error("%s\n", e.message);
    assert_int_equal(st, HANDS_OK);
    assert_int_equal(p.count, 24);
    /* by default tests 5-6 stop at the first candidate that passes: one feasible, the others
     * rejected or untested, and the rejections of tests 1-4 the same */
    assert_int_equal(hands_plan_make(&w.in, NULL, w.ws, &lazy, NULL), HANDS_OK);
    int feasible = 0, untested = 0;
    for (int i = 0; i < lazy.count; i++) {
        feasible += lazy.candidates[i].status == HANDS_CANDIDATE_FEASIBLE;
        untested += lazy.candidates[i].status == HANDS_CANDIDATE_UNTESTED;
    }
    assert_int_equal(feasible, 1);
    assert_int_equal(lazy.candidates[lazy.chosen].status, HANDS_CANDIDATE_FEASIBLE);
    assert_int_equal(lazy.rejected[HANDS_TEST_FREE], p.rejected[HANDS_TEST_FREE]);
    assert_true(untested + feasible + lazy.rejected[HANDS_TEST_WRIST] + lazy.rejected[HANDS_TEST_CLEAR] ==
                24 - lazy.rejected[HANDS_TEST_FREE]);
    const hands_candidate *c = &p.candidates[p.chosen];
    assert_int_equal(c->status, HANDS_CANDIDATE_FEASIBLE);
    /* the bottom face's pair is blocked by the table: 8 candidates */
    assert_int_equal(p.rejected[HANDS_TEST_FREE], 8);
    /* the ranking: costs recomputed from the wrist poses and the start */
    double q[HANDS_ARM_JOINTS];
    hands_arm_default_rest(q);
    hands_arm_pose start;
    hands_arm_fk(w.arm, q, &start, NULL);
    int checked = 0;
    for (int i = 0; i < p.count; i++) {
        const hands_candidate *k = &p.candidates[i];
        if (k->status != HANDS_CANDIDATE_FEASIBLE)
            continue;
        double cost = test_dist(k->wrist.pos, start.palm.pos) + 0.1 * quat_angle(k->wrist.rot, start.palm.rot);
        assert_near(k->cost, cost, 1e-9);
        assert_true(c->cost <= k->cost);
        /* the rank: how many feasible ones are cheaper (ties to the lower index) */
        int below = 0;
        for (int j = 0; j < p.count; j++)
            below += p.candidates[j].status == HANDS_CANDIDATE_FEASIBLE &&
                     (p.candidates[j].cost < cost - 1e-12 || (fabs(p.candidates[j].cost - k->cost) <= 1e-12 && j < i));
        assert_int_equal(k->rank, below);
        checked++;
    }
    assert_true(checked >= 3);
    /* the chosen preshape: the thumb's opposition to the fingers' middle through the centre
     * along the thumb face's normal; with the paper's placement the pinch line (thumb - pinch
     * finger) */
    check_opposition(&w, &p, 0);
    /* another feasible candidate, picked from a plan that tested them all: its thumb may come
     * from the re-aim cached for an earlier one of the same preshape */
    for (int i = 0, done = 0; i < p.count && !done; i++)
        if (i != p.chosen && p.candidates[i].status == HANDS_CANDIDATE_FEASIBLE &&
            p.candidates[i].structure == p.structure) {
            hands_plan_options o = all;
            o.pick = i;
            static hands_plan other;
            assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &other, NULL), HANDS_OK);
            assert_int_equal(other.chosen, i);
            check_opposition(&w, &other, 0);
            done = 1;
        }
    static hands_plan paper;
    hands_plan_options po = all;
    po.oppose_pinch_finger = true;
    assert_int_equal(hands_plan_make(&w.in, &po, w.ws, &paper, NULL), HANDS_OK);
    check_opposition(&w, &paper, 1);
    /* nothing inside the block or the table */
    hands_body b;
    hands_body_of_hand(w.hand, &p.preshape, &c->wrist, &b, NULL);
    double dist;
    hands_body_primitive_distance(&b, &w.block, &dist, NULL, NULL);
    assert_true(dist >= 0);
    hands_body_plane_distance(&b, v3_make(0, 0, 1), 0, &dist, NULL, NULL);
    assert_true(dist >= 0);
    /* the arm angles reach the wrist pose */
    hands_arm_pose reached;
    hands_arm_fk(w.arm, p.arm, &reached, NULL);
    assert_near(test_dist(reached.palm.pos, c->wrist.pos), 0, 1e-5);
    /* picking another feasible candidate chooses it */
    for (int i = 0; i < p.count; i++)
        if (i != p.chosen && p.candidates[i].status == HANDS_CANDIDATE_FEASIBLE) {
            hands_plan_options o = hands_plan_options_defaults();
            o.pick = i;
            static hands_plan q2;
            assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &q2, NULL), HANDS_OK);
            assert_int_equal(q2.chosen, i);
            break;
        }
    /* picking a rejected one names the test that rejected it */
    for (int i = 0; i < p.count; i++)
        if (p.candidates[i].rejected_by == HANDS_TEST_FREE) {
            hands_plan_options o = hands_plan_options_defaults();
            o.pick = i;
            static hands_plan q2;
            assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &q2, &e), HANDS_ERR_UNREACHABLE);
            assert_non_null(strstr(e.message, "free"));
            break;
        }
    free_world(&w);
}

/* A 6 x 6 x 7.2 cm block (the generated set's): the fingers of its plain preshapes reach into
 * it past the edge of the face beside the palm, a hooked one (hands_plan_preshape_hook) takes
 * it, clear of the block and the table. */
static void test_tall_block_hooked(void **state)
{
    (void)state;
    world w;
    make_world(&w, v3_make(0, 0, 0.036), v3_make(0.06, 0.06, 0.072));
    static hands_plan p;
    hands_plan_options o = hands_plan_options_defaults();
    o.mode = HANDS_GRASP_MODE_PALMAR;
    assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK);
    const hands_candidate *c = &p.candidates[p.chosen];
    hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(w.hand, &sys, NULL), HANDS_OK);
    /* hooked: the pinch finger's MCP straighter and its PIP more bent (by more than 0.1 rad) than
     * in one of the plain preshapes the plan tries (the gap and 1, 2 or 3 clearances) */
    int f = hands_finger_offset(p.pinch_finger), hooked = 0;
    for (int width = 1; width <= 3; width++) {
        hands_preshape plain;
        if (hands_plan_preshape(w.hand, &sys, p.structure, c->gap + width * o.clearance, &plain, NULL) != HANDS_OK)
            continue;
        hooked |= p.preshape.q[f + 1] < plain.state.q[f + 1] - 0.1 && p.preshape.q[f + 2] > plain.state.q[f + 2] + 0.1;
    }
    print_message("candidate %d, palm side (%.2f %.2f %.2f), %s, hooked %d\n", p.chosen, c->palm.x, c->palm.y,
                  c->palm.z, hands_structure_name(p.structure), hooked);
    assert_true(hooked);
    hands_body b;
    double dist;
    hands_body_of_hand(w.hand, &p.preshape, &c->wrist, &b, NULL);
    hands_body_primitive_distance(&b, &w.block, &dist, NULL, NULL);
    assert_true(dist >= 0);
    hands_body_plane_distance(&b, v3_make(0, 0, 1), 0, &dist, NULL, NULL);
    assert_true(dist >= 0);
    free_world(&w);
}

/* Beyond reach: every candidate rejected by test 1, and the message counts them. */
static void test_beyond_reach(void **state)
{
    (void)state;
    world w;
    make_world(&w, v3_make(1.5, 0, 0.03), v3_make(0.05, 0.05, 0.06));
    static hands_plan p;
    hands_error e;
    assert_int_equal(hands_plan_make(&w.in, NULL, w.ws, &p, &e), HANDS_ERR_UNREACHABLE);
    assert_int_equal(p.rejected[HANDS_TEST_REACH], 24);
    assert_non_null(strstr(e.message, "24 of 24 rejected by reach"));
    free_world(&w);
}

/* A forced structure that does not fit the chosen grasp lists the valid ones. */
static void test_forced_structure(void **state)
{
    (void)state;
    world w;
    make_world(&w, v3_make(0.1, -0.2, 0.03), v3_make(0.02, 0.02, 0.06));
    hands_plan_options o = hands_plan_options_defaults();
    o.structure = HANDS_STRUCTURE_FIVE_TIMRL;
    static hands_plan p;
    hands_error e;
    hands_status st = hands_plan_make(&w.in, &o, w.ws, &p, &e);
    assert_int_equal(st, HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "valid:"));
    assert_non_null(strstr(e.message, "pinch-TI"));
    free_world(&w);
}

/* Heavy objects are held in a power grasp (4.4.3): the force holding m by two opposing contacts
 * with friction 0.5 and a safety of 2, 2 m g / (2 0.5), against 0.3 of the structure's
 * strength (plan.h's table: 60 N for a tip pinch, 90 N for three digits or more, for a 0.19 m
 * hand): 2 kg needs 39 N, above every pinch's 27 N; 0.2 kg needs 3.9 N, below them all. */
static void test_power_by_weight(void **state)
{
    (void)state;
    world w;
    make_world(&w, v3_make(0.1, -0.2, 0.03), v3_make(0.04, 0.04, 0.06));
    hands_plan_options o = hands_plan_options_defaults();
    static hands_plan p;
    o.mass = 2;
    assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK);
    assert_int_equal(p.mode, HANDS_GRASP_MODE_POWER);
    assert_near(p.grip_force, 2 * 2 * 9.81 / (2 * 0.5), 1e-12);
    assert_near(p.grip_strength, 0.3 * 400, 1e-12);
    o.mass = 0.2;
    assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK);
    assert_int_equal(p.mode, HANDS_GRASP_MODE_PALMAR);
    assert_true(p.grip_force < p.grip_strength);
    o.mass = 2, o.mode = HANDS_GRASP_MODE_LATERAL; /* a mode the user forces stays */
    assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK);
    assert_int_equal(p.mode, HANDS_GRASP_MODE_LATERAL);
    /* the table, scaled with the hand's area */
    assert_near(hands_structure_strength(HANDS_STRUCTURE_PINCH_TI, HANDS_GRASP_MODE_PALMAR, 0.19), 60, 1e-12);
    assert_near(hands_structure_strength(HANDS_STRUCTURE_PINCH_TR, HANDS_GRASP_MODE_PALMAR, 0.19), 36, 1e-12);
    assert_near(hands_structure_strength(HANDS_STRUCTURE_THREE_TIM, HANDS_GRASP_MODE_PALMAR, 0.095), 90 / 4.0, 1e-12);
    assert_near(hands_structure_strength(HANDS_STRUCTURE_PINCH_TI, HANDS_GRASP_MODE_LATERAL, 0.19), 90, 1e-12);
    free_world(&w);
}

/* A power wrap of a standing cylinder the size of the sample mug's body (r 4.5 cm, h 7 cm: the
 * hand is broader than it is tall): the hand centred on its height and lifted off the table, so
 * that no part of the hand comes nearer the table than the fifth of the clearance the digits
 * keep (plan.h: 3 mm at the default 1.5 cm), and each finger ends with one of its links that
 * near the cylinder or the table, within 2 mm more (the closing's bisection); at least three
 * fingers' tips end beside the cylinder's side, within its height (the index may close over
 * the top edge). */
static void test_power_wrap_of_a_short_cylinder(void **state)
{
    (void)state;
    world w;
    make_world(&w, v3_make(0.1, -0.2, 0.03), v3_make(0.04, 0.04, 0.06));
    hands_primitive cyl = {HANDS_PRIMITIVE_CYLINDER, {0.045, 0.07, 0}, xform_make(quat_identity(), v3_make(-0.0165, 0, 0.035))};
    hands_arm_pose start;
    double q[HANDS_ARM_JOINTS];
    hands_arm_default_rest(q);
    assert_int_equal(hands_arm_fk(w.arm, q, &start, NULL), HANDS_OK);
    assert_int_equal(hands_plan_part_make("whole", &cyl, 0, cyl.pose.pos, true, &w.table, NULL, 0, start.shoulder, NULL,
                                          &w.part, NULL),
                     HANDS_OK);
    hands_plan_options o = hands_plan_options_defaults();
    o.mode = HANDS_GRASP_MODE_POWER;
    o.evaluate_all = true;
    static hands_plan p;
    assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK);
    int side = -1; /* the cheapest wrap of the side (without a goal, the top is open too) */
    for (int i = 0; i < p.count; i++)
        if (p.candidates[i].family == HANDS_FAMILY_SIDE && p.candidates[i].status == HANDS_CANDIDATE_FEASIBLE &&
            (side < 0 || p.candidates[i].rank < p.candidates[side].rank))
            side = i;
    assert_true(side >= 0);
    o.pick = side;
    assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK);
    const hands_candidate *c = &p.candidates[p.chosen];
    assert_int_equal(c->family, HANDS_FAMILY_SIDE);
    assert_int_equal(p.structure, HANDS_STRUCTURE_FIVE_TIMRL);
    hands_body b;
    assert_int_equal(hands_body_of_hand(w.hand, &p.preshape, &c->wrist, &b, NULL), HANDS_OK);
    const double keep = 0.2 * o.clearance;
    double least[HANDS_FINGER_COUNT], tip_z[HANDS_FINGER_COUNT];
    for (int f = 0; f < HANDS_FINGER_COUNT; f++)
        least[f] = INFINITY;
    for (int i = 0; i < b.count; i++) {
        double dt, dc;
        assert_int_equal(hands_shape_plane_distance(&b.part[i].shape, v3_make(0, 0, 1), 0, &dt, NULL, NULL), HANDS_OK);
        assert_int_equal(hands_body_part_primitive_distance(&b.part[i], &cyl, &dc, NULL), HANDS_OK);
        assert_true(dt >= keep - 1e-6);
        if (b.part[i].kind != HANDS_BODY_LINK || b.part[i].digit == HANDS_THUMB)
            continue;
        assert_true(dc >= keep - 1e-6);
        least[b.part[i].digit] = fmin(least[b.part[i].digit], fmin(dc, dt));
        if (b.part[i].link == HANDS_FINGER_DOF - 1)
            tip_z[b.part[i].digit] = b.part[i].capsule.p1.z;
    }
    /* each finger closed until one of its links touches (within 2 mm more), and at least three
     * with their tips beside the cylinder (the index may lie over its top) */
    int beside = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        print_message("finger %d: %.1f mm from the cylinder or the table, tip at z %.1f mm\n", f, 1e3 * least[f],
                      1e3 * tip_z[f]);
        assert_true(least[f] <= keep + 0.002);
        beside += tip_z[f] > 0 && tip_z[f] < 0.07;
    }
    assert_true(beside >= 3);
    free_world(&w);
}

/* Small round objects on the table (2 cm across): a ball and a standing cylinder are taken by
 * the small tripod (three-TIM, the candidate's tripod flag, the preshape's path 2), a cone by the
 * plain pinch; the tripod's middle finger keeps the preshape's place beside the index (no
 * settling); a 4 cm ball is no small object. */
static void test_small_tripod(void **state)
{
    (void)state;
    const struct {
        hands_primitive p;
        bool tripod;
    } cases[] = {
        {{HANDS_PRIMITIVE_SPHERE, {0.01, 0, 0}, xform_make(quat_identity(), v3_make(0.25, -0.15, 0.01))}, true},
        {{HANDS_PRIMITIVE_CYLINDER, {0.01, 0.04, 0}, xform_make(quat_identity(), v3_make(0.25, -0.15, 0.02))}, true},
        {{HANDS_PRIMITIVE_CONE, {0.01, 0.02, 0}, xform_make(quat_identity(), v3_make(0.25, -0.15, 0.01))}, false},
        {{HANDS_PRIMITIVE_SPHERE, {0.02, 0, 0}, xform_make(quat_identity(), v3_make(0.25, -0.15, 0.02))}, false},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        world w;
        make_world(&w, cases[k].p.pose.pos, v3_make(0.02, 0.02, 0.02));
        hands_arm_pose start;
        double q[HANDS_ARM_JOINTS];
        hands_arm_default_rest(q);
        assert_int_equal(hands_arm_fk(w.arm, q, &start, NULL), HANDS_OK);
        assert_int_equal(hands_plan_part_make("whole", &cases[k].p, 0, cases[k].p.pose.pos, true, &w.table, NULL, 0,
                                              start.shoulder, NULL, &w.part, NULL),
                         HANDS_OK);
        hands_plan_options o = hands_plan_options_defaults();
        o.mode = HANDS_GRASP_MODE_PALMAR;
        static hands_plan p;
        hands_error e = {0};
        hands_status st = hands_plan_make(&w.in, &o, w.ws, &p, &e);
        print_message("case %zu: %s %s\n", k, st == HANDS_OK ? hands_structure_name(p.structure) : e.message,
                      st == HANDS_OK && p.candidates[p.chosen].tripod ? "tripod" : "");
        assert_int_equal(st, HANDS_OK);
        const hands_candidate *c = &p.candidates[p.chosen];
        assert_int_equal(c->tripod, cases[k].tripod);
        if (cases[k].tripod) {
            assert_int_equal(p.structure, HANDS_STRUCTURE_THREE_TIM);
            static hands_system_postures sys;
            assert_int_equal(hands_system_postures_compute(w.hand, &sys, NULL), HANDS_OK);
            /* the middle finger not settled: its abduction still its pinch posture's (settling
             * moves it from rest) */
            int o3 = hands_finger_offset(HANDS_MIDDLE);
            assert_near(p.preshape.q[o3], sys.posture[HANDS_POSTURE_PINCH_TM].q[o3], 1e-12);
            assert_true(fabs(sys.posture[HANDS_POSTURE_PINCH_TM].q[o3] - sys.posture[HANDS_POSTURE_REST].q[o3]) > 1e-3);
        } else if (cases[k].p.type == HANDS_PRIMITIVE_CONE) {
            assert_int_equal(p.structure, HANDS_STRUCTURE_PINCH_TI);
        }
        free_world(&w);
    }
}

/* The structure's other fingers (4.4.4) move from rest toward their relaxed pinch until they
 * touch: in the chosen pinch of a block each ends a fifth of the clearance (plan.h: the margin
 * the closing keeps) from the block or the table, within 2 mm more (the bisection), or at its
 * relaxed pinch when it touches nothing on the way. */
static void test_other_fingers_touch(void **state)
{
    (void)state;
    world w;
    make_world(&w, v3_make(0.1, -0.2, 0.03), v3_make(0.04, 0.05, 0.06));
    hands_plan_options o = hands_plan_options_defaults();
    static hands_plan p;
    assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK);
    unsigned bits = hands_structure_fingers(p.structure) & ~HANDS_FINGER_BIT_THUMB;
    assert_true(bits & (bits - 1)); /* more than the pinch finger */
    hands_system_postures sys;
    assert_int_equal(hands_system_postures_compute(w.hand, &sys, NULL), HANDS_OK);
    hands_body b;
    assert_int_equal(hands_body_of_hand(w.hand, &p.preshape, &p.candidates[p.chosen].wrist, &b, NULL), HANDS_OK);
    const double keep = 0.2 * o.clearance;
    int others = 0;
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        if (!(bits & (1u << f)) || f == (int)p.pinch_finger)
            continue;
        double least = INFINITY, d;
        for (int i = 0; i < b.count; i++) {
            if (b.part[i].kind != HANDS_BODY_LINK || b.part[i].digit != f)
                continue;
            assert_int_equal(hands_body_part_primitive_distance(&b.part[i], &w.block, &d, NULL), HANDS_OK);
            least = fmin(least, d);
            assert_int_equal(hands_shape_plane_distance(&b.part[i].shape, v3_make(0, 0, 1), 0, &d, NULL, NULL), HANDS_OK);
            least = fmin(least, d);
        }
        int o2 = hands_finger_offset((hands_finger)f), at_pinch = 1;
        for (int j = 0; j < HANDS_FINGER_DOF; j++)
            at_pinch &= fabs(p.preshape.q[o2 + j] - sys.posture[hands_pinch_posture((hands_finger)f)].q[o2 + j]) < 1e-12;
        print_message("finger %d: %.2f mm from the block or the table%s\n", f, 1e3 * least, at_pinch ? " (its pinch)" : "");
        assert_true(least >= keep - 1e-6);
        assert_true(least <= keep + 0.002 || at_pinch);
        others++;
    }
    assert_true(others >= 1);
    free_world(&w);
}

/* A plan allocates nothing: a pinch of a block and a power wrap of a cylinder, with the arm's
 * workspace made beforehand. */
static void test_no_allocation(void **state)
{
    (void)state;
    world w;
    make_world(&w, v3_make(0.1, -0.2, 0.03), v3_make(0.04, 0.05, 0.06));
    static hands_plan p;
    hands_plan_options o = hands_plan_options_defaults();
    assert_no_allocation(assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK));
    o.mode = HANDS_GRASP_MODE_POWER;
    assert_no_allocation(assert_int_equal(hands_plan_make(&w.in, &o, w.ws, &p, NULL), HANDS_OK));
    free_world(&w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_block_on_table),
        cmocka_unit_test(test_tall_block_hooked),
        cmocka_unit_test(test_beyond_reach),
        cmocka_unit_test(test_forced_structure),
        cmocka_unit_test(test_power_by_weight),
        cmocka_unit_test(test_power_wrap_of_a_short_cylinder),
        cmocka_unit_test(test_small_tripod),
        cmocka_unit_test(test_other_fingers_touch),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
