/* The cameras: each view frames the hand and the object (not the whole table, which would make
 * the hand a speck), side by side in the picture. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "render/render_internal.h"

#define PERSP_FOV_DEG 35.0f
#define MARGIN 1.18f /* the framed box fills 1 / MARGIN of the view */

static void box_union(float *lo, float *hi, const float *a, const float *b, int *any)
{
    if (!*any) {
        memcpy(lo, a, 12), memcpy(hi, b, 12);
        *any = 1;
        return;
    }
    glm_vec3_minv(lo, (float *)a, lo);
    glm_vec3_maxv(hi, (float *)b, hi);
}

/* first: start the box afresh from d (else grow b). */
void rs_box_from_draw(const rs_draw *d, rs_frame_box *b, int first)
{
    int focus = !first, all = !first;
    for (int p = 0; p < HANDS_RENDER_PART_COUNT; p++)
        if (d->has[p])
            box_union(b->scene_lo, b->scene_hi, d->lo[p], d->hi[p], &all);
    const int main_parts[2] = {HANDS_RENDER_HAND, HANDS_RENDER_OBJECT};
    for (int k = 0; k < 2; k++)
        if (d->has[main_parts[k]])
            box_union(b->lo, b->hi, d->lo[main_parts[k]], d->hi[main_parts[k]], &focus);
    if (!focus && all) /* only an arm or a table: frame what there is */
        memcpy(b->lo, b->scene_lo, 12), memcpy(b->hi, b->scene_hi, 12);
}

hands_status rs_frame_box_for(const hands_render_scene *s, const hands_render_options *o, double t, rs_draw *scratch,
                              rs_frame_box *b, hands_error *err)
{
    int n = o->fit == HANDS_RENDER_FIT_MOTION ? s->frame_count : 1;
    int step = n > 64 ? (n + 63) / 64 : 1; /* a long clip: every step-th key and the last */
    for (int k = 0; k < n; k += step) {
        double at = o->fit == HANDS_RENDER_FIT_MOTION ? s->frame_times[k] : t;
        hands_status st = rs_eval(s, at, scratch, err);
        if (st != HANDS_OK)
            return st;
        rs_box_from_draw(scratch, b, k == 0);
        if (k + step >= n && k != n - 1)
            k = n - 1 - step;
    }
    for (int i = 0; i < s->contact_count; i++) {
        int any = 1;
        box_union(b->lo, b->hi, s->contacts[i], s->contacts[i], &any);
    }
    return HANDS_OK;
}

/* The view direction (from the target toward the eye) and the picture's up. */
static void view_axes(hands_render_view v, vec3 back, vec3 up)
{
    static const float dirs[HANDS_VIEW_COUNT][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}, {0.62f, -0.66f, 0.42f}};
    glm_vec3_copy((float *)dirs[v], back);
    glm_vec3_normalize(back);
    glm_vec3_copy(v == HANDS_VIEW_TOP ? (vec3){0, 1, 0} : (vec3){0, 0, 1}, up);
}

static void viewport(const hands_render_options *o, int i, rs_camera *c)
{
    int w = o->width / o->view_count;
    c->x = i * w;
    c->w = i == o->view_count - 1 ? o->width - c->x : w;
    c->y = 0;
    c->h = o->height;
}

/* The box's corners in view space: extents along the view's right, up and depth. */
static void view_extents(mat4 view, const float *lo, const float *hi, float *mn, float *mx)
{
    for (int k = 0; k < 8; k++) {
        vec3 p = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]}, q;
        glm_mat4_mulv3(view, p, 1, q);
        for (int a = 0; a < 3; a++) {
            mn[a] = k ? fminf(mn[a], q[a]) : q[a];
            mx[a] = k ? fmaxf(mx[a], q[a]) : q[a];
        }
    }
}

void rs_camera_make(const hands_render_options *o, int i, const rs_frame_box *b, rs_camera *c)
{
    hands_render_view v = o->views[i];
    viewport(o, i, c);
    vec3 back, up, centre, eye;
    view_axes(v, back, up);
    glm_vec3_center((float *)b->lo, (float *)b->hi, centre);
    float radius = 0.5f * glm_vec3_distance((float *)b->lo, (float *)b->hi);
    float scene_r = 0.5f * glm_vec3_distance((float *)b->scene_lo, (float *)b->scene_hi) +
                    glm_vec3_distance((float *)b->scene_lo, centre) + 0.05f;
    if (radius < 1e-3f)
        radius = 0.05f;
    float aspect = (float)c->w / (float)c->h;
    if (v == HANDS_VIEW_PERSP) {
        float fy = glm_rad(PERSP_FOV_DEG), fx = 2 * atanf(tanf(fy / 2) * aspect);
        float dist = radius * 1.05f / sinf(fminf(fx, fy) / 2);
        glm_vec3_scale(back, dist, eye);
        glm_vec3_add(centre, eye, eye);
        glm_lookat(eye, centre, up, c->view);
        glm_perspective(fy, aspect, fmaxf(0.01f, dist - scene_r), dist + scene_r, c->proj);
    } else {
        glm_vec3_scale(back, scene_r, eye);
        glm_vec3_add(centre, eye, eye);
        glm_lookat(eye, centre, up, c->view);
        float mn[3], mx[3];
        view_extents(c->view, b->lo, b->hi, mn, mx);
        float cx = 0.5f * (mn[0] + mx[0]), cy = 0.5f * (mn[1] + mx[1]);
        float hw = 0.5f * (mx[0] - mn[0]) * MARGIN, hh = 0.5f * (mx[1] - mn[1]) * MARGIN;
        if (hw < hh * aspect)
            hw = hh * aspect;
        else
            hh = hw / aspect;
        glm_ortho(cx - hw, cx + hw, cy - hh, cy + hh, 0.01f, 2 * scene_r, c->proj);
    }
    glm_vec3_copy(eye, c->eye);
}

hands_status rs_check_options(const hands_render_options *o, hands_error *err)
{
    if (!o)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: NULL options");
    if (o->width < 1 || o->height < 1 || o->width > HANDS_RENDER_MAX_SIZE || o->height > HANDS_RENDER_MAX_SIZE)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: size %d x %d outside 1 .. %d", o->width,
                           o->height, HANDS_RENDER_MAX_SIZE);
    if (o->view_count < 1 || o->view_count > HANDS_VIEW_COUNT || o->width < o->view_count)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: view_count %d (1 .. %d, at most one per pixel)",
                           o->view_count, HANDS_VIEW_COUNT);
    for (int i = 0; i < o->view_count; i++)
        if ((unsigned)o->views[i] >= HANDS_VIEW_COUNT)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: views[%d] = %d is no view", i, (int)o->views[i]);
    if (!(o->grey >= 0 && o->grey <= 1) || o->samples < -1 || o->samples > 16)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: grey %g (0 .. 1) or samples %d (-1 .. 16)",
                           o->grey, o->samples);
    if ((unsigned)o->fit > HANDS_RENDER_FIT_MOTION)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: fit %d", (int)o->fit);
    for (int k = 0; o->use_box && k < 3; k++)
        if (!isfinite(o->box_lo[k]) || !isfinite(o->box_hi[k]) || o->box_lo[k] > o->box_hi[k])
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: box_lo[%d] .. box_hi[%d] is no box", k, k);
    return HANDS_OK;
}
