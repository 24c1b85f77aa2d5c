/* The target approach on primitives (plan.h): plans per second on one core, each a block, a
 * sphere or a cylinder somewhere on the table in front of the default right arm: gather its
 * environment, then hands_plan_make (candidates, tests 1-6, structure, preshape, ranking).
 * The hand model's system postures and spreads are per model: computed once before timing, as
 * a planner that keeps its models does. Median of 5 rounds over 30 scenes after a warm-up.
 * plan_mug_ms: the sample mug (libmujoco-samples) on the default scene's table with the goal
 * "drink", after import and classification (its parts gathered once): hands_plan_make with
 * its defaults (tests 5-6 until one passes), and with evaluate_all (every candidate tested). */
#include <math.h>
#include <stdio.h>
#include <string.h>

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

/* Median ms of hands_plan_make on the mug, all: evaluate_all; -1 when the mug is missing. */
static double plan_mug_ms(int all, int *ok)
{
    static hands_scene s;
    static hands_classification cls;
    static hands_plan_part parts[HANDS_CLASSIFY_MAX_PARTS];
    static hands_plan plan;
    hands_scene_defaults(&s);
    s.target.is_mesh = true;
    snprintf(s.target.mesh_path, sizeof s.target.mesh_path, "/usr/share/mujoco/model/mug/mug.obj");
    s.target.units = HANDS_UNIT_CM;
    s.target.y_up = true;
    snprintf(s.task.goal, sizeof s.task.goal, "drink");
    hands_scene_world *w = NULL;
    hands_arm_ik_workspace *ws = NULL;
    int n = 0;
    hands_classify_options co = hands_classify_options_defaults();
    if (hands_scene_world_create(&s, NULL, &w, NULL) != HANDS_OK)
        return -1;
    co.override = w->classify;
    hands_system_postures sys;
    if (hands_classify(w->target, &co, &cls, NULL) != HANDS_OK ||
        hands_plan_parts_from_classification(&cls, &w->support, w->obstacles, w->obstacle_count, w->shoulder, &w->goal,
                                             parts, HANDS_CLASSIFY_MAX_PARTS, &n, NULL) != HANDS_OK ||
        hands_arm_ik_workspace_create(&ws, NULL) != HANDS_OK || hands_system_postures_compute(w->hand, &sys, NULL)) {
        hands_scene_world_destroy(w);
        return -1;
    }
    hands_plan_input in = {w->hand, w->arm, parts, n, &w->support, w->obstacles, w->obstacle_count, w->arm_start.q, &sys,
                           &w->goal};
    hands_plan_options po = hands_plan_options_defaults();
    po.evaluate_all = all;
    double ms[ROUNDS];
    for (int r = -1; r < ROUNDS; r++) {
        double t0 = bench_now();
        *ok = hands_plan_make(&in, &po, ws, &plan, NULL) == HANDS_OK;
        if (r >= 0)
            ms[r] = 1e3 * (bench_now() - t0);
    }
    hands_arm_ik_workspace_destroy(ws);
    hands_scene_world_destroy(w);
    return bench_median(ms, ROUNDS);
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
    int ok = 0;
    bench_print("plan_mug_ms", plan_mug_ms(0, &ok), "ms");
    bench_print("plan_mug_feasible", ok, "bool");
    bench_print("plan_mug_all_ms", plan_mug_ms(1, &ok), "ms");
    hands_arm_ik_workspace_destroy(ws);
    hands_arm_model_destroy(arm);
    hands_hand_model_destroy(hand);
    return 0;
}
