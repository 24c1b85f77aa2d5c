/* The BVH exporter (export.h). BVH has no bone orientations of its own: a joint's rest frame is
 * the file's axes, so the channels carry each bone's rotation since the first frame, and the
 * offsets are the first frame's bone vectors; the pose implied by the file is then ours in
 * every frame. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anim/skeleton.h"
#include "core/error.h"

#define CM 100.0 /* BVH lengths are centimetres */

typedef struct text {
    char *s;
    size_t len, cap;
    int failed;
} text;

static void put(text *t, const char *fmt, ...) HANDS_PRINTF(2, 3);
static void put(text *t, const char *fmt, ...)
{
    if (t->failed)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(t->s ? t->s + t->len : NULL, t->s ? t->cap - t->len : 0, fmt, ap);
        va_end(ap);
        if (n < 0) {
            t->failed = 1;
            return;
        }
        if (t->s && t->len + (size_t)n < t->cap) {
            t->len += (size_t)n;
            return;
        }
        size_t cap = t->cap ? 2 * t->cap : 65536;
        while (cap < t->len + (size_t)n + 1)
            cap *= 2;
        char *s = realloc(t->s, cap);
        if (!s) {
            t->failed = 1;
            return;
        }
        t->s = s, t->cap = cap;
    }
}

/* ---- hierarchy ------------------------------------------------------------------------------ */

static void indent(text *t, int depth)
{
    for (int i = 0; i < depth; i++)
        put(t, "  ");
}

static int has_children(int b)
{
    for (int k = 0; k < SKEL_BONES; k++)
        if (hands__skel_parent(k) == b)
            return 1;
    return 0;
}

/* The first frame's vector from b's parent to b, in the file's axes (cm). */
static v3 offset_of(const xform *first, int b)
{
    int p = hands__skel_parent(b);
    return p < 0 ? v3_make(0, 0, 0) : v3_scale(hands__y_up(v3_sub(first[b].pos, first[p].pos)), CM);
}

/* Writes bone b and its subtree, and appends the bones in the order their channels come. */
static void write_joint(text *t, const xform *first, int b, int depth, int *order, int *n)
{
    v3 o = offset_of(first, b);
    order[(*n)++] = b;
    indent(t, depth);
    put(t, "%s %s\n", depth ? "JOINT" : "ROOT", hands__skel_name(b));
    indent(t, depth);
    put(t, "{\n");
    indent(t, depth + 1);
    put(t, "OFFSET %.5f %.5f %.5f\n", o.x, o.y, o.z);
    indent(t, depth + 1);
    put(t, "CHANNELS %s\n", depth ? "3 Zrotation Xrotation Yrotation"
                                  : "6 Xposition Yposition Zposition Zrotation Xrotation Yrotation");
    for (int k = 0; k < SKEL_BONES; k++)
        if (hands__skel_parent(k) == b)
            write_joint(t, first, k, depth + 1, order, n);
    if (!has_children(b)) { /* a leaf: its End Site continues its own bone by a quarter */
        v3 e = v3_scale(o, 0.25);
        indent(t, depth + 1);
        put(t, "End Site\n");
        indent(t, depth + 1);
        put(t, "{\n");
        indent(t, depth + 2);
        put(t, "OFFSET %.5f %.5f %.5f\n", e.x, e.y, e.z);
        indent(t, depth + 1);
        put(t, "}\n");
    }
    indent(t, depth);
    put(t, "}\n");
}

/* ---- motion --------------------------------------------------------------------------------- */

/* Angles (a, b, c) of R = Rz(a) Rx(b) Ry(c), degrees, each moved by whole turns to lie nearest
 * to prev (so that players interpolating the channels do not spin). */
static void euler_zxy(const m3 *r, double *prev, int first)
{
    double s = fmax(-1.0, fmin(1.0, r->m[2][1]));
    double e[3] = {atan2(-r->m[0][1], r->m[1][1]), asin(s), atan2(-r->m[2][0], r->m[2][2])};
    for (int k = 0; k < 3; k++) {
        double d = e[k] * 180.0 / HANDS_PI;
        if (!first)
            d -= 360.0 * floor((d - prev[k]) / 360.0 + 0.5);
        prev[k] = d;
    }
}

/* Rotation of bone b since the first frame, in the file's axes: C R(t) R(0)^T C^T. */
static m3 since_first(const xform *now, const xform *first, int b)
{
    quat c = hands__y_up_rot();
    quat w = quat_mul(c, quat_mul(quat_mul(now[b].rot, quat_conj(first[b].rot)), quat_conj(c)));
    return m3_from_quat(quat_normalize(w));
}

static void write_frame(text *t, const xform *now, const xform *first, const int *order, double (*prev)[3],
                        int frame)
{
    v3 root = v3_scale(hands__y_up(now[order[0]].pos), CM);
    put(t, "%.5f %.5f %.5f", root.x, root.y, root.z);
    for (int i = 0; i < SKEL_BONES; i++) {
        int b = order[i], p = hands__skel_parent(b);
        m3 wb = since_first(now, first, b), local = wb;
        if (p >= 0) {
            m3 wp = since_first(now, first, p), wpt = m3_transpose(&wp);
            local = m3_mul(&wpt, &wb);
        }
        euler_zxy(&local, prev[b], frame == 0);
        put(t, " %.5f %.5f %.5f", prev[b][0], prev[b][1], prev[b][2]);
    }
    put(t, "\n");
}

hands_status hands_bvh_encode(const hands_export_input *in, char **out, hands_error *err)
{
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "BVH: NULL output");
    hands_status st = hands__export_check(in, err);
    if (st != HANDS_OK)
        return st;
    const hands_timeline *tl = in->timeline;
    xform first[SKEL_BONES], now[SKEL_BONES];
    if ((st = hands__skel_pose(in, &tl->frames[0], NULL, first, NULL, err)) != HANDS_OK)
        return st;
    text t = {0};
    int order[SKEL_BONES], n = 0;
    double prev[SKEL_BONES][3] = {{0}};
    put(&t, "HIERARCHY\n");
    write_joint(&t, first, SKEL_UPPER_ARM, 0, order, &n);
    put(&t, "MOTION\nFrames: %d\nFrame Time: %.8f\n", tl->frame_count, 1.0 / tl->fps);
    for (int i = 0; i < tl->frame_count && st == HANDS_OK; i++) {
        st = hands__skel_pose(in, &tl->frames[i], NULL, now, NULL, err);
        if (st == HANDS_OK)
            write_frame(&t, now, first, order, prev, i);
    }
    if (st == HANDS_OK && t.failed)
        st = hands__fail(err, HANDS_ERR_NO_MEMORY, "BVH: no memory for %d frames", tl->frame_count);
    if (st != HANDS_OK) {
        free(t.s);
        return st;
    }
    *out = t.s;
    return HANDS_OK;
}

hands_status hands_bvh_write(const hands_export_input *in, const char *path, hands_error *err)
{
    if (!path)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "BVH: NULL path");
    char *s = NULL;
    hands_status st = hands_bvh_encode(in, &s, err);
    if (st == HANDS_OK)
        st = hands_file_write_atomic(path, s, strlen(s), err);
    free(s);
    return st;
}
