/* The exporters on a grasp-sized motion: 3 s at 30 fps (91 frames) of the default arm moving and
 * the hand built from the WebXR rig closing, the sample mug (24,544 triangles) lifted:
 *   export_glb_ms           hands_gltf_encode, the rig's skin driven by the model (it includes
 *                           reading the embedded rig and fitting the model to it)
 *   export_glb_own_ms       the same with the default hand: its own skeleton, no skin
 *   export_bvh_ms           hands_bvh_encode
 *   export_glb_bytes, export_bvh_bytes
 * Encoding into memory: the file write is the disk's. Medians of RUNS runs after WARMUP. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "benchutil.h"
#include "hands/hands.h"

#ifndef HANDS_SOURCE_DIR
#define HANDS_SOURCE_DIR "."
#endif
#define RIG HANDS_SOURCE_DIR "/data/generic-hand/right.glb"
#define MUG "/usr/share/mujoco/model/mug/mug.obj"
#define FRAMES 91
#define RUNS 21
#define WARMUP 3

static void die(const hands_error *e)
{
    fprintf(stderr, "bench_export: %s\n", e->message);
    exit(1);
}

static hands_hand_model *rig_model(void)
{
    hands_rig_joints w, palm;
    hands_hand_spec spec;
    hands_hand_model *m = NULL;
    hands_error e;
    if (hands_rig_load(RIG, &w, &e) != HANDS_OK || hands_rig_palm_frame(&w, HANDS_RIGHT, &palm, NULL, &e) != HANDS_OK ||
        hands_hand_spec_from_rig(&palm, HANDS_RIGHT, &spec, &e) != HANDS_OK ||
        hands_hand_model_create_from_spec(&spec, &m, &e) != HANDS_OK)
        die(&e);
    return m;
}

/* The arm drifts from rest, the hand closes, the mug rises 5 cm. */
static void fill(hands_timeline *t, const hands_hand_model *hand, const hands_arm_model *arm)
{
    double rest[HANDS_ARM_JOINTS];
    hands_arm_default_rest(rest);
    hands_hand_state r;
    hands_hand_state_rest(hand, &r);
    for (int i = 0; i < t->frame_count; i++) {
        hands_timeline_frame *f = &t->frames[i];
        double s = (double)i / (t->frame_count - 1);
        for (int j = 0; j < HANDS_ARM_JOINTS; j++)
            f->arm[j] = rest[j] + 0.3 * s * sin(1.0 + j);
        hands_arm_pose p;
        hands_error e;
        if (hands_arm_fk(arm, f->arm, &p, &e) != HANDS_OK)
            die(&e);
        f->palm = p.palm;
        f->hand = r;
        for (int g = HANDS_INDEX; g < HANDS_FINGER_COUNT; g++) {
            double *q = f->hand.q + hands_finger_offset((hands_finger)g);
            q[1] += 0.8 * s, q[2] += 0.8 * s;
            hands_finger_apply_coupling(hand, (hands_finger)g, q);
        }
        f->object.pos.z = 0.05 * s;
    }
}

static double encode_ms(const hands_export_input *in, int glb, size_t *bytes)
{
    double t[RUNS];
    for (int r = -WARMUP; r < RUNS; r++) {
        unsigned char *d = NULL;
        char *s = NULL;
        size_t n = 0;
        hands_error e;
        double t0 = bench_now();
        hands_status st = glb ? hands_gltf_encode(in, &d, &n, NULL, &e) : hands_bvh_encode(in, &s, &e);
        double t1 = bench_now();
        if (st != HANDS_OK)
            die(&e);
        *bytes = glb ? n : strlen(s);
        free(d), free(s);
        if (r >= 0)
            t[r] = 1e3 * (t1 - t0);
    }
    return bench_median(t, RUNS);
}

int main(void)
{
    hands_hand_model *rig = rig_model(), *def = NULL;
    hands_arm_model *arm = NULL;
    hands_timeline *t = NULL;
    hands_mesh *mug = NULL;
    hands_error e;
    hands_import_options io = hands_import_options_defaults();
    io.units = HANDS_UNIT_CM;
    io.up = HANDS_UP_Y;
    hands_arm_params ap = hands_arm_params_defaults();
    ap.hand_length = hands_hand_model_spec(rig)->hand_length;
    if (hands_hand_model_create(NULL, &def, &e) != HANDS_OK || hands_arm_model_create(&ap, &arm, &e) != HANDS_OK ||
        hands_timeline_create(FRAMES, 30, &t, &e) != HANDS_OK || hands_mesh_import(MUG, &io, &mug, NULL, &e) != HANDS_OK)
        die(&e);
    hands_scene_support table = {HANDS_SUPPORT_PLANE, 0, {0}};
    hands_export_input in = {t, rig, arm, mug, &table};
    fill(t, rig, arm);
    size_t glb_bytes, own_bytes, bvh_bytes;
    double glb = encode_ms(&in, 1, &glb_bytes), bvh = encode_ms(&in, 0, &bvh_bytes);
    in.hand = def;
    fill(t, def, arm);
    double own = encode_ms(&in, 1, &own_bytes);
    bench_print("export_glb_ms", glb, "ms");
    bench_print("export_glb_own_ms", own, "ms");
    bench_print("export_bvh_ms", bvh, "ms");
    bench_print("export_glb_bytes", (double)glb_bytes, "B");
    bench_print("export_bvh_bytes", (double)bvh_bytes, "B");
    hands_mesh_destroy(mug);
    hands_timeline_destroy(t);
    hands_arm_model_destroy(arm);
    hands_hand_model_destroy(rig);
    hands_hand_model_destroy(def);
    return 0;
}
