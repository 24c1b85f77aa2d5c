/* The main job (hands grasp) timed in its parts, on the sample mug (libmujoco-samples, cm, y up,
 * on the default scene's table) and on the 5 x 5 x 6 cm block of data/scenes/block-on-table.json,
 * each with the WebXR generic hand:
 *   grasp_*_end_to_end_ms  import, classification, plan, motion and the written .glb
 *   motion_*_ms            hands_motion_make (path, arm, closing, timeline)
 *   close_*_ms             hands_close alone: the plan's preshape closing on the real mesh
 * Median of 5 after a warm-up. A figure of -1 means that object's grasp fails in this build. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "benchutil.h"
#include "hands/hands.h"
#include "hands/motion.h"

#define ROUNDS 5

typedef struct run {
    hands_scene scene;
    hands_scene_world *w;
    hands_classification cls;
    hands_plan_part parts[HANDS_CLASSIFY_MAX_PARTS];
    int n;
    hands_system_postures sys;
    hands_arm_ik_workspace *ws;
    hands_plan plan;
    hands_bvh *bvh;
    hands_timeline *t;
} run;

/* One whole grasp; with times of its motion and closing. 0 when it works. */
static int grasp(run *r, const char *glb, double *motion_ms, double *close_ms)
{
    memset(&r->w, 0, sizeof *r - offsetof(run, w));
    int bad = hands_scene_world_create(&r->scene, NULL, &r->w, NULL) != HANDS_OK;
    hands_classify_options co = hands_classify_options_defaults();
    if (!bad)
        co.override = r->w->classify;
    bad = bad || hands_classify(r->w->target, &co, &r->cls, NULL) != HANDS_OK ||
          hands_plan_parts_from_classification(&r->cls, &r->w->support, r->w->obstacles, r->w->obstacle_count,
                                               r->w->shoulder, &r->w->goal, r->parts, HANDS_CLASSIFY_MAX_PARTS, &r->n,
                                               NULL) != HANDS_OK ||
          hands_system_postures_compute(r->w->hand, &r->sys, NULL) != HANDS_OK ||
          hands_arm_ik_workspace_create(&r->ws, NULL) != HANDS_OK;
    hands_plan_options po = hands_plan_options_defaults();
    if (!bad) {
        po.preferred = r->w->goal.modes[0];
        hands_plan_input in = {r->w->hand, r->w->arm, r->parts, r->n, &r->w->support, r->w->obstacles,
                               r->w->obstacle_count, r->w->arm_start.q, &r->sys, &r->w->goal};
        bad = hands_plan_make(&in, &po, r->ws, &r->plan, NULL) != HANDS_OK ||
              hands_bvh_build(r->w->target, NULL, &r->bvh, NULL) != HANDS_OK;
    }
    if (!bad) {
        hands_motion_input mi = {r->w->hand, r->w->arm, &r->sys, &r->plan, r->parts, r->n, r->bvh, &r->w->support,
                                 r->w->obstacles, r->w->obstacle_count, r->w->arm_start.q, &r->w->hand_start};
        double t0 = bench_now();
        bad = hands_motion_make(&mi, NULL, r->ws, &r->t, NULL, NULL) != HANDS_OK;
        *motion_ms = 1e3 * (bench_now() - t0);
    }
    if (!bad) {
        static hands_close_result cr;
        const hands_candidate *c = &r->plan.candidates[r->plan.chosen];
        hands_hand_state to = r->sys.posture[HANDS_POSTURE_FIST];
        double t0 = bench_now();
        hands_close(r->w->hand, &r->sys, r->bvh, &c->wrist, &r->plan.preshape, &to, 0x1f, NULL, &cr, NULL);
        *close_ms = 1e3 * (bench_now() - t0);
        hands_export_input ex = {r->t, r->w->hand, r->w->arm, r->w->target, &r->w->support};
        bad = hands_gltf_write(&ex, glb, NULL, NULL) != HANDS_OK;
    }
    hands_timeline_destroy(r->t);
    hands_bvh_destroy(r->bvh);
    hands_arm_ik_workspace_destroy(r->ws);
    hands_scene_world_destroy(r->w);
    return bad;
}

static void measure(const char *name, run *r)
{
    double total[ROUNDS], motion[ROUNDS], close[ROUNDS];
    int ok = 1;
    for (int k = -1; k < ROUNDS && ok; k++) {
        double m = 0, c = 0, t0 = bench_now();
        ok = grasp(r, "/tmp/hands-bench-grasp.glb", &m, &c) == 0;
        if (k >= 0)
            total[k] = 1e3 * (bench_now() - t0), motion[k] = m, close[k] = c;
    }
    char key[64];
    snprintf(key, sizeof key, "grasp_%s_end_to_end_ms", name);
    bench_print(key, ok ? bench_median(total, ROUNDS) : -1, "ms");
    snprintf(key, sizeof key, "motion_%s_ms", name);
    bench_print(key, ok ? bench_median(motion, ROUNDS) : -1, "ms");
    snprintf(key, sizeof key, "close_%s_ms", name);
    bench_print(key, ok ? bench_median(close, ROUNDS) : -1, "ms");
    remove("/tmp/hands-bench-grasp.glb");
}

int main(void)
{
    static run mug, block;
    hands_scene_defaults(&mug.scene);
    mug.scene.target.is_mesh = true;
    snprintf(mug.scene.target.mesh_path, sizeof mug.scene.target.mesh_path, "/usr/share/mujoco/model/mug/mug.obj");
    mug.scene.target.units = HANDS_UNIT_CM;
    mug.scene.target.y_up = true;
    mug.scene.hand.webxr = true;
    measure("mug", &mug);
    if (hands_scene_load(HANDS_SOURCE_DIR "/data/scenes/block-on-table.json", &block.scene, NULL) != HANDS_OK)
        return 1;
    block.scene.hand.webxr = true;
    measure("block", &block);
    return 0;
}
