/* The six-direction hold test (simulate.h) on one core: a 5 cm, 0.1 kg block held by the
 * default right hand in a five-finger palmar grasp (the fingers' pads on its distal face, the
 * thumb on the proximal one, placed by the digit IK as tests/sim/test_simulate.c does), with the
 * default options. validate_ms is one whole call: the object's hull, the model's text, MuJoCo's
 * compile, settling and the six one-second pulls. Median of 7 runs after a warm-up. */
#include <math.h>
#include <stdio.h>

#include "benchutil.h"
#include "hands/hands.h"
#include "hands/simulate.h"

#define RUNS 7
#define HALF 0.025

static const hands_vec3 centre = {0.085, -0.010, -0.060}; /* palm frame */
static const double spread_y[HANDS_FINGER_COUNT] = {0, 0.018, 0.006, -0.006, -0.018};
static const double raise_z[HANDS_FINGER_COUNT] = {0, 0, 0, 0.006, 0.014};

/* The nearest distance of digit f's links to the box (palm frame). */
static double digit_gap(const hands_body *b, hands_finger f, const hands_shape *box)
{
    double best = INFINITY;
    for (int i = 0; i < b->count; i++) {
        hands_convex_result r;
        if (b->part[i].kind == HANDS_BODY_LINK && b->part[i].digit == (int)f &&
            hands_convex_query(&b->part[i].shape, box, NULL, &r, NULL) == HANDS_OK)
            best = fmin(best, r.distance);
    }
    return best;
}

/* Each digit's pad onto its face, the target moved along the face normal until it just touches. */
static void make_grasp(const hands_hand_model *h, hands_hand_state *st)
{
    const hands_hand_spec *sp = hands_hand_model_spec(h);
    hands_shape box = hands_shape_box((hands_vec3){HALF, HALF, HALF}, (hands_transform){{1, 0, 0, 0}, centre});
    hands_hand_state_rest(h, st);
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        double n = f == HANDS_THUMB ? -1 : 1, r = sp->digit[f].radius[f == HANDS_THUMB ? 4 : 3];
        hands_vec3 t = {centre.x + n * (HALF + r), centre.y + spread_y[f], centre.z + raise_z[f]};
        for (int it = 0; it < 30; it++) {
            hands_body b;
            hands_pose_place_digit(h, (hands_finger)f, t, st, NULL, NULL);
            hands_body_of_hand(h, st, NULL, &b, NULL);
            double gap = digit_gap(&b, (hands_finger)f, &box);
            if (gap > -3e-4 && gap < 1e-4)
                break;
            t.x += n * (-1e-4 - gap);
        }
    }
}

int main(void)
{
    hands_hand_model *hand = NULL;
    if (hands_hand_model_create(NULL, &hand, NULL))
        return 1;
    hands_hand_state st;
    make_grasp(hand, &st);
    hands_transform palm = {{1, 0, 0, 0}, {0, 0, 0.3}};
    hands_primitive p = {HANDS_PRIMITIVE_BLOCK, {2 * HALF, 2 * HALF, 2 * HALF},
                         {{1, 0, 0, 0}, {centre.x, centre.y, centre.z + 0.3}}};
    hands_mesh *block = NULL;
    if (hands_primitive_mesh(&p, 8, &block, NULL)) {
        hands_hand_model_destroy(hand);
        return 1;
    }
    hands_sim_input in = {hand, &st, palm, NULL, block, 0.1, 0.5, NULL};
    double ms[RUNS];
    int stable = 0, failed = 0;
    hands_error err;
    for (int r = -1; r < RUNS && !failed; r++) {
        hands_sim_result res;
        double t0 = bench_now();
        failed = hands_sim_hold_test(&in, NULL, &res, &err) != HANDS_OK;
        if (failed)
            fprintf(stderr, "bench_simulate: %s\n", err.message);
        else if (r >= 0)
            ms[r] = 1e3 * (bench_now() - t0), stable += res.stable;
    }
    if (!failed) {
        bench_print("validate_ms", bench_median(ms, RUNS), "ms");
        bench_print("validate_stable", stable, "count");
        bench_print("validate_runs", RUNS, "count");
    }
    hands_mesh_destroy(block);
    hands_hand_model_destroy(hand);
    return failed;
}
