/* Rig import of the WebXR generic hand (data/generic-hand/right.glb, 25 joints):
 *   posture_import_ms       read the .glb's JSON + palm frame + angle and size fit (--fit-size):
 *                           what `hands posture import right.glb --fit-size` does
 *   posture_fit_ms          the same with the plain angle fit on the default model (made once)
 *   rig_model_ms            hands_hand_spec_from_rig + hands_hand_model_create_from_spec
 *   rig_read_ms             reading and the palm frame alone
 * and the fits' quality: posture_import_max_residual_m (default model sized to the rig) and
 * rig_model_max_residual_m (the rig's pose on the model built from it).
 * Medians of RUNS runs after WARMUP. */
#include <stdio.h>
#include <stdlib.h>

#include "benchutil.h"
#include "hands/hands.h"

#ifndef HANDS_SOURCE_DIR
#define HANDS_SOURCE_DIR "."
#endif
#define RIG HANDS_SOURCE_DIR "/data/generic-hand/right.glb"
#define RUNS 41
#define WARMUP 5

static void die(const hands_error *e)
{
    fprintf(stderr, "bench_rig: %s\n", e->message);
    exit(1);
}

static void read_rig(hands_rig_joints *palm)
{
    hands_rig_joints w;
    hands_error e;
    if (hands_rig_load(RIG, &w, &e) != HANDS_OK || hands_rig_palm_frame(&w, HANDS_RIGHT, palm, NULL, &e) != HANDS_OK)
        die(&e);
}

int main(void)
{
    double t_import[RUNS], t_fit[RUNS], t_model[RUNS], t_read[RUNS];
    hands_hand_model *def = NULL, *rigm = NULL;
    hands_error e;
    if (hands_hand_model_create(NULL, &def, &e) != HANDS_OK)
        die(&e);
    hands_posture_fit_result sized, own;
    for (int r = -WARMUP; r < RUNS; r++) {
        hands_rig_joints p;
        hands_hand_state s;
        hands_posture_fit_result res;
        hands_hand_params size;
        double t0 = bench_now();
        read_rig(&p);
        double t1 = bench_now();
        if (hands_posture_fit_size(HANDS_RIGHT, &p, NULL, &size, &s, &sized, &e) != HANDS_OK)
            die(&e);
        double t2 = bench_now();
        read_rig(&p);
        if (hands_posture_fit(def, &p, NULL, &s, &res, &e) != HANDS_OK)
            die(&e);
        double t3 = bench_now();
        hands_hand_spec spec;
        hands_hand_model_destroy(rigm);
        rigm = NULL;
        if (hands_hand_spec_from_rig(&p, HANDS_RIGHT, &spec, &e) != HANDS_OK ||
            hands_hand_model_create_from_spec(&spec, &rigm, &e) != HANDS_OK)
            die(&e);
        double t4 = bench_now();
        if (r >= 0) {
            t_read[r] = 1e3 * (t1 - t0);
            t_import[r] = 1e3 * (t2 - t0);
            t_fit[r] = 1e3 * (t3 - t2);
            t_model[r] = 1e3 * (t4 - t3);
        }
    }
    hands_rig_joints p;
    hands_hand_state s;
    read_rig(&p);
    if (hands_posture_fit(rigm, &p, NULL, &s, &own, &e) != HANDS_OK)
        die(&e);
    bench_print("posture_import_ms", bench_median(t_import, RUNS), "ms");
    bench_print("posture_fit_ms", bench_median(t_fit, RUNS), "ms");
    bench_print("rig_model_ms", bench_median(t_model, RUNS), "ms");
    bench_print("rig_read_ms", bench_median(t_read, RUNS), "ms");
    bench_print("posture_import_max_residual_m", sized.max_residual, "m");
    bench_print("posture_import_rms_residual_m", sized.rms_residual, "m");
    bench_print("rig_model_max_residual_m", own.max_residual, "m");
    hands_hand_model_destroy(rigm);
    hands_hand_model_destroy(def);
    return 0;
}
