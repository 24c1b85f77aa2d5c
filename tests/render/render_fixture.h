/* Scenes for the renderer's tests: the exporter tests' motion (anim_fixture.h: the arm reaching,
 * the hand closing, a 4 cm cube) read back as a render scene, and the colour classes the
 * pictures are checked with. Header-only. */
#ifndef HANDS_TESTS_RENDER_FIXTURE_H
#define HANDS_TESTS_RENDER_FIXTURE_H

#include <stdlib.h>

#include "../anim/anim_fixture.h"

#include "hands/render.h"

typedef struct render_fixture {
    anim_fixture a;
    hands_render_scene *scene;
} render_fixture;

/* frames keyframes of the motion; rig: the skinned WebXR hand; table: a plane support. */
static inline void render_fixture_make(render_fixture *f, int frames, int rig, int table)
{
    fixture_make(&f->a, frames, 30, rig, HANDS_RIGHT, 1);
    if (!table)
        f->a.in.support = NULL;
    hands_error err;
    hands_status st = hands_render_scene_from_export(&f->a.in, &f->scene, &err);
    if (st != HANDS_OK)
        fail_msg("%s", err.message);
}

static inline void render_fixture_free(render_fixture *f)
{
    hands_render_scene_destroy(f->scene);
    fixture_free(&f->a);
}

static inline hands_renderer *render_fixture_renderer(void)
{
    hands_renderer *r = NULL;
    hands_error err;
    if (hands_renderer_create(&r, &err) != HANDS_OK)
        fail_msg("no renderer: %s", err.message);
    return r;
}

/* Colour classes of a shaded pixel: the skin and arm (warm: red well over blue), the object
 * (the exporter's blue), the backdrop (a light grey). */
static inline int px_warm(const unsigned char *p) { return p[0] > p[2] + 25 && p[0] >= p[1]; }
static inline int px_blue(const unsigned char *p) { return p[2] > p[0] + 25; }
static inline int px_backdrop(const unsigned char *p)
{
    int lo = p[0] < p[1] ? (p[0] < p[2] ? p[0] : p[2]) : (p[1] < p[2] ? p[1] : p[2]);
    int hi = p[0] > p[1] ? (p[0] > p[2] ? p[0] : p[2]) : (p[1] > p[2] ? p[1] : p[2]);
    return lo >= 190 && hi - lo <= 24;
}

/* The pixel rectangle [x0, x1) x [y0, y1) that a world box projects to in view v. */
typedef struct px_rect {
    int x0, y0, x1, y1;
} px_rect;

static inline px_rect render_fixture_project_box(const hands_render_scene *s, const hands_render_options *o, double t,
                                                 int v, const double lo[3], const double hi[3], int grow)
{
    px_rect r = {1 << 30, 1 << 30, -(1 << 30), -(1 << 30)};
    for (int k = 0; k < 8; k++) {
        double w[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]}, px[2];
        assert_int_equal(hands_render_project(s, o, t, v, w, px, NULL), HANDS_OK);
        int x = (int)floor(px[0]), y = (int)floor(px[1]);
        r.x0 = x < r.x0 ? x : r.x0, r.y0 = y < r.y0 ? y : r.y0;
        r.x1 = x + 1 > r.x1 ? x + 1 : r.x1, r.y1 = y + 1 > r.y1 ? y + 1 : r.y1;
    }
    r.x0 -= grow, r.y0 -= grow, r.x1 += grow, r.y1 += grow;
    return r;
}

static inline int px_in(px_rect r, int x, int y) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; }

#endif
