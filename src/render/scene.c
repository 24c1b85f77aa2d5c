/* Render scenes (render.h): made from .glb bytes, a file, or an export's input; contact points,
 * hidden parts, the clip's keyframes and a part's bounds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "render/render_internal.h"

#define GLB_MAX_BYTES ((size_t)1 << 30)

void hands_render_scene_destroy(hands_render_scene *s)
{
    if (!s)
        return;
    free(s->nodes), free(s->prims), free(s->pos), free(s->nrm), free(s->joints), free(s->weights);
    free(s->indices), free(s->skin_joints), free(s->ibm), free(s->channels), free(s->keys);
    free(s->frame_times), free(s->contacts);
    free(s);
}

hands_status hands_render_scene_from_glb(const unsigned char *data, size_t size, const char *name,
                                         hands_render_scene **out, hands_error *err)
{
    if (!data || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: NULL glb or output");
    hands_render_scene *s = calloc(1, sizeof *s);
    if (!s)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory");
    hands_status st = rs_read_glb(s, data, size, name, err);
    if (st != HANDS_OK) {
        hands_render_scene_destroy(s);
        return st;
    }
    *out = s;
    return HANDS_OK;
}

hands_status hands_render_scene_load(const char *path, hands_render_scene **out, hands_error *err)
{
    if (!path)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: NULL path");
    char *data = NULL;
    size_t size = 0;
    hands_status st = hands_file_read(path, GLB_MAX_BYTES, &data, &size, err);
    if (st == HANDS_OK)
        st = hands_render_scene_from_glb((const unsigned char *)data, size, path, out, err);
    free(data);
    return st;
}

hands_status hands_render_scene_from_export(const hands_export_input *in, hands_render_scene **out,
                                            hands_error *err)
{
    if (!in || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: NULL input or output");
    unsigned char *glb = NULL;
    size_t size = 0;
    hands_status st = hands_gltf_encode(in, &glb, &size, NULL, err);
    if (st == HANDS_OK)
        st = hands_render_scene_from_glb(glb, size, "the exported scene", out, err);
    free(glb);
    if (st != HANDS_OK)
        return st;
    const hands_timeline *t = in->timeline;
    hands_vec3 pts[HANDS_TIMELINE_MAX_CONTACTS];
    for (int i = 0; i < t->contact_count; i++)
        pts[i] = t->contacts[i].point;
    st = hands_render_scene_set_contacts(*out, pts, t->contact_count, err);
    if (st != HANDS_OK) {
        hands_render_scene_destroy(*out);
        *out = NULL;
    }
    return st;
}

hands_status hands_render_scene_set_contacts(hands_render_scene *s, const hands_vec3 *points, int n,
                                             hands_error *err)
{
    if (!s || n < 0 || (n > 0 && !points))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: contacts: NULL scene or points, or n = %d", n);
    for (int i = 0; i < n; i++)
        if (!isfinite(points[i].x) || !isfinite(points[i].y) || !isfinite(points[i].z))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: contact %d is not finite", i);
    float(*c)[3] = n ? malloc(sizeof *c * (size_t)n) : NULL;
    if (n && !c)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory for %d contacts", n);
    for (int i = 0; i < n; i++)
        c[i][0] = (float)points[i].x, c[i][1] = (float)points[i].y, c[i][2] = (float)points[i].z;
    free(s->contacts);
    s->contacts = c;
    s->contact_count = n;
    return HANDS_OK;
}

void hands_render_scene_hide(hands_render_scene *s, hands_render_part part, bool hidden)
{
    if (!s || (unsigned)part >= HANDS_RENDER_PART_COUNT)
        return;
    s->hidden[part] = hidden;
    rs_count_draw(s);
}

int hands_render_scene_frame_count(const hands_render_scene *s) { return s ? s->frame_count : 0; }

double hands_render_scene_frame_time(const hands_render_scene *s, int k)
{
    return s && k >= 0 && k < s->frame_count ? s->frame_times[k] : 0;
}

double hands_render_scene_duration(const hands_render_scene *s) { return s ? s->duration : 0; }

hands_status hands_render_scene_part_bounds(const hands_render_scene *s, hands_render_part part, double t,
                                            double lo[3], double hi[3], hands_error *err)
{
    if (!s || !lo || !hi || (unsigned)part >= HANDS_RENDER_PART_COUNT)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "render: part bounds: bad argument");
    rs_draw d = {0};
    hands_status st = rs_eval(s, t, &d, err);
    if (st == HANDS_OK && !d.has[part])
        st = hands__fail(err, HANDS_ERR_NOT_FOUND, "render: the scene shows no part %d", (int)part);
    for (int k = 0; st == HANDS_OK && k < 3; k++)
        lo[k] = d.lo[part][k], hi[k] = d.hi[part][k];
    rs_draw_free(&d);
    return st;
}
