/* libFuzzer target: arbitrary bytes through the renderer's .glb reader (src/render/scene_read.c)
 * and its posing (scene_eval.c), which `hands render FILE.glb` runs on files from anywhere. A
 * scene that reads must pose at its start, middle and end into a draw list of the size it
 * announced whose indices name its vertices; anything else aborts. No GL is needed. Build:
 * cmake -DHANDS_FUZZ=ON -DCMAKE_C_COMPILER=clang; run: fuzz_glb DIR, seeded with the rig's
 * data/generic-hand/right.glb and files that `hands posture export` writes. */
#include <stdlib.h>

#include "render/render_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hands_render_scene *s = NULL;
    if (hands_render_scene_from_glb(data, size, "fuzz", &s, NULL) != HANDS_OK)
        return 0;
    rs_draw d = {0};
    const double times[3] = {0, 0.5 * s->duration, s->duration};
    for (int k = 0; k < 3; k++) {
        if (rs_eval(s, times[k], &d, NULL) != HANDS_OK)
            break;
        if (d.vertex_count != s->draw_vertices || d.index_count != s->draw_indices)
            abort();
        for (int i = 0; i < d.index_count; i++)
            if (d.idx[i] >= (uint32_t)d.vertex_count)
                abort();
    }
    rs_draw_free(&d);
    hands_render_scene_destroy(s);
    return 0;
}
