/* The renderer on the mug scene: the hand built from the WebXR rig (skinned) over the sample mug
 * (24,544 triangles, centimetres, Y up) on the table, the default arm at rest, 1024 x 768:
 *   render_frame_ms         hands_render_image, one perspective view, 4x MSAA, the soft shadow
 *                           (posing and skinning on the CPU, drawing, read-back, labels)
 *   render_frame_msaa4_ms   the same with 4x MSAA instead of the default anti-aliasing (FXAA on
 *                           llvmpipe, which shades every sample of a multisampled pixel)
 *   render_3views_ms        the same picture as front, side and persp side by side
 *   png_encode_ms           hands_png_encode of that picture (into memory)
 *   render_encode_fps       1000 / (render_frame_ms + png_encode_ms): pictures per second
 *                           drawn and encoded (the target is >= 10)
 * It prints the GL renderer's name on stderr (llvmpipe on a machine without a GPU). Medians of
 * RUNS runs after WARMUP. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "benchutil.h"
#include "hands/hands.h"

#ifndef HANDS_SOURCE_DIR
#define HANDS_SOURCE_DIR "."
#endif
#define RIG HANDS_SOURCE_DIR "/data/generic-hand/right.glb"
#define MUG "/usr/share/mujoco/model/mug/mug.obj"
#define W 1024
#define H 768
#define RUNS 15
#define WARMUP 3

static void die(const hands_error *e)
{
    fprintf(stderr, "bench_render: %s\n", e->message);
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

/* One frame: the arm at rest, the hand at rest, the mug on the table under and ahead of the palm. */
static hands_render_scene *mug_scene(hands_hand_model *hand, hands_arm_model *arm, hands_mesh *mug)
{
    hands_timeline *t = NULL;
    hands_error e;
    hands_arm_pose p;
    double rest[HANDS_ARM_JOINTS];
    hands_arm_default_rest(rest);
    if (hands_timeline_create(1, 30, &t, &e) != HANDS_OK || hands_arm_fk(arm, rest, &p, &e) != HANDS_OK)
        die(&e);
    hands_timeline_frame *f = &t->frames[0];
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        f->arm[j] = rest[j];
    f->palm = p.palm;
    hands_hand_state_rest(hand, &f->hand);
    f->object.pos.x = p.palm.pos.x + 0.12;
    f->object.pos.y = p.palm.pos.y;
    hands_scene_support table = {HANDS_SUPPORT_PLANE, p.palm.pos.z - 0.08, {0}};
    f->object.pos.z = table.height;
    hands_export_input in = {t, hand, arm, mug, &table};
    hands_render_scene *s = NULL;
    if (hands_render_scene_from_export(&in, &s, &e) != HANDS_OK)
        die(&e);
    hands_timeline_destroy(t);
    return s;
}

static double render_ms(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                        unsigned char *rgb)
{
    double t[RUNS];
    hands_error e;
    for (int k = -WARMUP; k < RUNS; k++) {
        double t0 = bench_now();
        if (hands_render_image(r, s, o, 0, rgb, &e) != HANDS_OK)
            die(&e);
        if (k >= 0)
            t[k] = 1e3 * (bench_now() - t0);
    }
    return bench_median(t, RUNS);
}

static double encode_ms(const unsigned char *rgb)
{
    double t[RUNS];
    hands_error e;
    for (int k = -WARMUP; k < RUNS; k++) {
        unsigned char *png = NULL;
        size_t n = 0;
        double t0 = bench_now();
        if (hands_png_encode(rgb, W, H, &png, &n, &e) != HANDS_OK)
            die(&e);
        if (k >= 0)
            t[k] = 1e3 * (bench_now() - t0);
        free(png);
    }
    return bench_median(t, RUNS);
}

int main(void)
{
    hands_hand_model *hand = rig_model();
    hands_arm_model *arm = NULL;
    hands_mesh *mug = NULL;
    hands_renderer *r = NULL;
    hands_error e;
    hands_import_options io = hands_import_options_defaults();
    io.units = HANDS_UNIT_CM;
    io.up = HANDS_UP_Y;
    hands_arm_params ap = hands_arm_params_defaults();
    ap.hand_length = hands_hand_model_spec(hand)->hand_length;
    if (hands_arm_model_create(&ap, &arm, &e) != HANDS_OK || hands_mesh_import(MUG, &io, &mug, NULL, &e) != HANDS_OK ||
        hands_renderer_create(&r, &e) != HANDS_OK)
        die(&e);
    fprintf(stderr, "bench_render: %s\n", hands_renderer_name(r));
    hands_render_scene *s = mug_scene(hand, arm, mug);
    unsigned char *rgb = malloc(3 * W * H);
    if (!rgb)
        return 1;
    hands_render_options o = hands_render_options_defaults();
    o.width = W, o.height = H;
    double one = render_ms(r, s, &o, rgb);
    o.samples = 4;
    double msaa = render_ms(r, s, &o, rgb);
    o.samples = -1;
    o.view_count = 3;
    o.views[0] = HANDS_VIEW_FRONT, o.views[1] = HANDS_VIEW_SIDE, o.views[2] = HANDS_VIEW_PERSP;
    double three = render_ms(r, s, &o, rgb);
    o = hands_render_options_defaults();
    o.width = W, o.height = H;
    render_ms(r, s, &o, rgb); /* the one-view picture again, to encode it */
    double enc = encode_ms(rgb);
    bench_print("render_frame_ms", one, "ms");
    bench_print("render_frame_msaa4_ms", msaa, "ms");
    bench_print("render_3views_ms", three, "ms");
    bench_print("png_encode_ms", enc, "ms");
    bench_print("render_encode_fps", 1000 / (one + enc), "1/s");
    free(rgb);
    hands_render_scene_destroy(s);
    hands_renderer_destroy(r);
    hands_mesh_destroy(mug);
    hands_arm_model_destroy(arm);
    hands_hand_model_destroy(hand);
    return 0;
}
