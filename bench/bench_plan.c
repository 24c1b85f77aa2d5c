/* The target approach on primitives (plan.h): plans per second on one core, each a block, a
 * sphere or a cylinder somewhere on the table in front of the default right arm: gather its
 * environment, then hands_plan_make (candidates, tests 1-6, structure, preshape, ranking).
 * The hand model's system postures and spreads are per model: computed once before timing, as
 * a planner that keeps its models does. Median of 5 rounds over 30 scenes after a warm-up. */
#include <math.h>
#include <stdio.h>

#include "benchutil.h"
#include "hands/hands.h"

#define SCENES 30
#define ROUNDS 5

static hands_primitive scene_target(int k)
{
    double x = -0.05 + 0.05 * (k % 4), y = -0.25 + 0.05 * ((k / 4) % 4);
    hands_primitive p = {HANDS_PRIMITIVE_BLOCK, {0.04, 0.05, 0.06}, {{1, 0, 0, 0}, {x, y, 0.03}}};
    if (k % 3 == 1)
        p = (hands_primitive){HANDS_PRIMITIVE_SPHERE, {0.03, 0, 0}, {{1, 0, 0, 0}, {x, y, 0.03}}};
    else if (k % 3 == 2)
        p = (hands_primitive){HANDS_PRIMITIVE_CYLINDER, {0.025, 0.08, 0}, {{1, 0, 0, 0}, {x, y, 0.04}}};
    return p;
}

int main(void)
{
    hands_hand_model *hand = NULL;
    hands_arm_model *arm = NULL;
    hands_arm_ik_workspace *ws = NULL;
    hands_arm_params ap = hands_arm_params_defaults();
    if (hands_hand_model_create(NULL, &hand, NULL) || hands_arm_model_create(&ap, &arm, NULL) ||
        hands_arm_ik_workspace_create(&ws, NULL))
        return 1;
    double spreads[HANDS_FINGER_COUNT], q[HANDS_ARM_JOINTS];
    hands_hand_spreads(hand, spreads);
    hands_arm_default_rest(q);
    hands_arm_pose start;
    hands_arm_fk(arm, q, &start, NULL);
    hands_scene_support table = {HANDS_SUPPORT_PLANE, 0.0, {HANDS_PRIMITIVE_BLOCK, {1, 1, 1}, {{1, 0, 0, 0}, {0, 0, 0}}}};
    static hands_plan plan;
    hands_system_postures sys;
    hands_system_postures_compute(hand, &sys, NULL);
    double rate[ROUNDS];
    int feasible = 0, total = 0;
    for (int r = -1; r < ROUNDS; r++) {
        double t0 = bench_now();
        for (int k = 0; k < SCENES; k++) {
            hands_primitive target = scene_target(k);
            hands_plan_part part;
            hands_plan_part_make("whole", &target, 0, target.pose.pos, true, &table, NULL, 0, start.shoulder, NULL, &part,
                                 NULL);
            hands_plan_input in = {hand, arm, &part, 1, &table, NULL, 0, NULL, &sys, NULL};
            int ok = hands_plan_make(&in, NULL, ws, &plan, NULL) == HANDS_OK;
            if (r == 0)
                feasible += ok, total++;
        }
        if (r >= 0)
            rate[r] = SCENES / (bench_now() - t0);
    }
    bench_print("plans_per_s", bench_median(rate, ROUNDS), "1/s");
    bench_print("plans_feasible", feasible, "count");
    bench_print("plans_total", total, "count");
    hands_arm_ik_workspace_destroy(ws);
    hands_arm_model_destroy(arm);
    hands_hand_model_destroy(hand);
    return 0;
}
