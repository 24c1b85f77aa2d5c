/* Pictures (render.h): the renderer, the options, a scene posed and drawn in its views, the
 * views' labels, and where a world point lands. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "render/render_internal.h"

struct hands_renderer {
    rs_gl *gl;
    rs_draw draw;  /* the posed scene, kept to reuse its arrays from frame to frame */
    rs_draw fit;   /* the poses FIT_MOTION walks through */
};

hands_status hands_renderer_create(hands_renderer **out, hands_error *err)
{
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: NULL output");
    hands_renderer *r = calloc(1, sizeof *r);
    if (!r)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory");
    hands_status st = rs_gl_create(&r->gl, err);
    if (st != HANDS_OK) {
        free(r);
        return st;
    }
    *out = r;
    return HANDS_OK;
}

void hands_renderer_destroy(hands_renderer *r)
{
    if (!r)
        return;
    rs_gl_destroy(r->gl);
    rs_draw_free(&r->draw);
    rs_draw_free(&r->fit);
    free(r);
}

const char *hands_renderer_name(const hands_renderer *r) { return r ? rs_gl_name(r->gl) : "none"; }

hands_render_options hands_render_options_defaults(void)
{
    hands_render_options o;
    memset(&o, 0, sizeof o);
    o.width = 1024, o.height = 768;
    o.view_count = 1;
    o.views[0] = HANDS_VIEW_PERSP;
    o.fit = HANDS_RENDER_FIT_FRAME;
    o.labels = true;
    o.shadows = true;
    o.samples = -1;
    return o;
}

static const char *const VIEW_NAMES[HANDS_VIEW_COUNT] = {"front", "side", "top", "persp"};

const char *hands_render_view_name(hands_render_view v)
{
    return (unsigned)v < HANDS_VIEW_COUNT ? VIEW_NAMES[v] : NULL;
}

hands_status hands_render_views_parse(const char *list, hands_render_view *views, int *count, hands_error *err)
{
    if (!list || !views || !count)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "views: NULL argument");
    int n = 0;
    const char *p = list;
    for (;;) {
        size_t len = strcspn(p, ",");
        int v = -1;
        for (int k = 0; k < HANDS_VIEW_COUNT; k++)
            if (len == strlen(VIEW_NAMES[k]) && !strncmp(p, VIEW_NAMES[k], len))
                v = k;
        for (int k = 0; v >= 0 && k < n; k++)
            if (views[k] == (hands_render_view)v)
                return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "views: '%.*s' given twice", (int)len, p);
        if (v < 0)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                               "views: '%.*s' is no view (front, side, top, persp)", (int)len, p);
        views[n++] = (hands_render_view)v;
        if (!p[len])
            break;
        p += len + 1;
    }
    *count = n;
    return HANDS_OK;
}

/* Each view's name in its corner and the caption under it. */
static void labels(const hands_render_options *o, unsigned char *rgb)
{
    static const unsigned char ink[3] = {250, 250, 250}, plate[3] = {40, 44, 52};
    int scale = o->height >= 360 ? 2 : 1, pad = 6 * scale;
    for (int i = 0; i < o->view_count && o->labels; i++) {
        int x = i * (o->width / o->view_count);
        rs_text(rgb, o->width, o->height, x + pad, pad, scale, VIEW_NAMES[o->views[i]], ink, plate);
    }
    if (o->caption[0])
        rs_text(rgb, o->width, o->height, pad, o->labels ? pad + 12 * scale : pad, scale, o->caption, ink, plate);
    /* a thin rule between views */
    for (int i = 1; i < o->view_count; i++) {
        int x = i * (o->width / o->view_count);
        for (int y = 0; y < o->height; y++)
            memset(rgb + 3 * ((size_t)y * o->width + x), 150, 3);
    }
}

/* Poses the scene at t into d and frames it: on this frame's hand and object, or on the whole
 * motion's (posed in `fit`). */
static hands_status pose_and_frame(const hands_render_scene *s, const hands_render_options *o, double t, rs_draw *d,
                                   rs_draw *fit, rs_frame_box *box, hands_error *err)
{
    hands_status st = HANDS_OK;
    if (o->fit == HANDS_RENDER_FIT_MOTION && !o->use_box)
        st = rs_frame_box_for(s, o, t, fit, box, err);
    if (st == HANDS_OK)
        st = rs_eval(s, t, d, err);
    if (st == HANDS_OK && d->index_count == 0)
        st = hands__fail(err, HANDS_ERR_BAD_MESH, "render: every part of the scene is hidden");
    if (st == HANDS_OK && o->fit == HANDS_RENDER_FIT_FRAME)
        rs_box_from_draw(d, box, 1);
    if (st == HANDS_OK && o->use_box) {
        rs_box_from_draw(d, box, 1); /* for the depth range */
        for (int k = 0; k < 3; k++)
            box->lo[k] = (float)o->box_lo[k], box->hi[k] = (float)o->box_hi[k];
    }
    return st;
}

hands_status rs_motion_options(const hands_render_scene *s, const hands_render_options *o, hands_render_options *out,
                               hands_error *err)
{
    hands_status st = rs_check_options(o, err);
    if (st != HANDS_OK)
        return st;
    *out = *o;
    out->fit = HANDS_RENDER_FIT_MOTION;
    if (o->use_box)
        return HANDS_OK;
    rs_draw d = {0};
    rs_frame_box box;
    st = rs_frame_box_for(s, out, 0, &d, &box, err);
    rs_draw_free(&d);
    for (int k = 0; st == HANDS_OK && k < 3; k++)
        out->box_lo[k] = box.lo[k], out->box_hi[k] = box.hi[k];
    out->use_box = st == HANDS_OK;
    return st;
}

hands_status hands_render_image(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                                double t, unsigned char *rgb, hands_error *err)
{
    if (!r || !s || !rgb)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: NULL renderer, scene or picture");
    hands_status st = rs_check_options(o, err);
    rs_frame_box box;
    if (st == HANDS_OK)
        st = pose_and_frame(s, o, t, &r->draw, &r->fit, &box, err);
    if (st == HANDS_OK)
        st = rs_gl_render(r->gl, &r->draw, &box, o, (const float(*)[3])s->contacts, s->contact_count, rgb, err);
    if (st == HANDS_OK)
        labels(o, rgb);
    return st;
}

hands_status hands_render_frame(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                                int frame, unsigned char *rgb, hands_error *err)
{
    if (!s || frame < 0 || frame >= s->frame_count)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: frame %d outside 0 .. %d", frame,
                           s ? s->frame_count - 1 : -1);
    return hands_render_image(r, s, o, s->frame_times[frame], rgb, err);
}

hands_status hands_render_project(const hands_render_scene *s, const hands_render_options *o, double t, int view,
                                  const double world[3], double px[2], hands_error *err)
{
    if (!s || !world || !px)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: project: NULL argument");
    hands_status st = rs_check_options(o, err);
    if (st == HANDS_OK && (view < 0 || view >= o->view_count))
        st = hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: view %d outside 0 .. %d", view, o->view_count - 1);
    rs_draw d = {0}, fit = {0};
    rs_frame_box box;
    if (st == HANDS_OK)
        st = pose_and_frame(s, o, t, &d, &fit, &box, err);
    rs_draw_free(&d);
    rs_draw_free(&fit);
    if (st != HANDS_OK)
        return st;
    rs_camera c;
    rs_camera_make(o, view, &box, &c);
    vec4 p = {(float)world[0], (float)world[1], (float)world[2], 1}, q;
    mat4 vp;
    glm_mat4_mul(c.proj, c.view, vp);
    glm_mat4_mulv(vp, p, q);
    px[0] = c.x + (q[0] / q[3] * 0.5 + 0.5) * c.w;
    px[1] = c.y + (0.5 - q[1] / q[3] * 0.5) * c.h;
    return HANDS_OK;
}
