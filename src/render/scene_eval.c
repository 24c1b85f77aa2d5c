/* Posing a render scene at a time: the animation sampled, the node tree composed, the skin
 * applied, everything put into one world-space (Z up) vertex array. Done on the CPU so that the
 * GL side draws one buffer with one simple shader, and so that the bounds the cameras frame (and
 * the tests check) are those of the vertices as drawn. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "render/render_internal.h"

double rs_clamp_time(const hands_render_scene *s, double t)
{
    return !(t > 0) ? 0 : t > s->duration ? s->duration : t;
}

/* The channel's value at time t (from the channel's first key): linear (normalized for a
 * rotation) between the keys around it, or the earlier key for STEP. */
static void sample(const rs_channel *c, float t, float *out)
{
    int comps = c->path == RS_PATH_R ? 4 : 3, lo = 0, hi = c->count - 1;
    t += c->times[0];
    if (t <= c->times[0] || c->count == 1) {
        memcpy(out, c->values, sizeof(float) * (size_t)comps);
        return;
    }
    if (t >= c->times[hi]) {
        memcpy(out, c->values + (size_t)hi * comps, sizeof(float) * (size_t)comps);
        return;
    }
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        *(c->times[mid] <= t ? &lo : &hi) = mid;
    }
    float span = c->times[hi] - c->times[lo], u = span > 0 && !c->step ? (t - c->times[lo]) / span : 0;
    const float *a = c->values + (size_t)lo * comps, *b = c->values + (size_t)hi * comps;
    float sign = 1;
    if (comps == 4 && a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0)
        sign = -1; /* the short way round */
    for (int k = 0; k < comps; k++)
        out[k] = a[k] + u * (sign * b[k] - a[k]);
    if (comps == 4)
        glm_vec4_normalize(out);
}

/* Our Z-up world from glTF's Y up: (x, y, z) -> (x, -z, y). */
static void y_up_to_z_up(mat4 m)
{
    glm_mat4_identity(m);
    m[1][1] = 0, m[1][2] = 1; /* column 1 (glTF y) goes to world z */
    m[2][1] = -1, m[2][2] = 0; /* column 2 (glTF z) goes to world -y */
}

static void local_matrix(const rs_node *n, const float *t, const float *r, const float *s, mat4 out)
{
    if (n->has_matrix) {
        glm_mat4_copy((vec4 *)n->matrix, out);
        return;
    }
    mat4 rot;
    versor q = {r[0], r[1], r[2], r[3]};
    glm_quat_mat4(q, rot);
    glm_mat4_identity(out);
    glm_translate(out, (float *)t);
    glm_mat4_mul(out, rot, out);
    glm_scale(out, (float *)s);
}

/* World matrices of every node at time t into w[node_count]. */
static hands_status node_worlds(const hands_render_scene *s, float t, mat4 *w, hands_error *err)
{
    float *trs = malloc(sizeof(float) * 10 * (size_t)s->node_count);
    char *done = calloc((size_t)s->node_count, 1);
    if (!trs || !done) {
        free(trs), free(done);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory to pose %d nodes", s->node_count);
    }
    for (int i = 0; i < s->node_count; i++) {
        memcpy(trs + 10 * i, s->nodes[i].t, 12);
        memcpy(trs + 10 * i + 3, s->nodes[i].r, 16);
        memcpy(trs + 10 * i + 7, s->nodes[i].s, 12);
    }
    for (int c = 0; c < s->channel_count; c++) {
        const rs_channel *ch = &s->channels[c];
        sample(ch, t, trs + 10 * ch->node + (ch->path == RS_PATH_T ? 0 : ch->path == RS_PATH_R ? 3 : 7));
    }
    mat4 root;
    y_up_to_z_up(root);
    /* parents before children: walk up to the first posed ancestor (trees are shallow) */
    for (int i = 0; i < s->node_count; i++) {
        while (!done[i]) {
            int a = i;
            while (s->nodes[a].parent >= 0 && !done[s->nodes[a].parent])
                a = s->nodes[a].parent;
            const rs_node *n = &s->nodes[a];
            mat4 local;
            local_matrix(n, trs + 10 * a, trs + 10 * a + 3, trs + 10 * a + 7, local);
            glm_mat4_mul(n->parent >= 0 ? w[n->parent] : root, local, w[a]);
            done[a] = 1;
        }
    }
    free(trs), free(done);
    return HANDS_OK;
}

static hands_status reserve(rs_draw *d, int nv, int ni, hands_error *err)
{
    if (nv > d->cap_v) {
        rs_vertex *v = realloc(d->v, sizeof(rs_vertex) * (size_t)nv);
        if (!v)
            return hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory for %d vertices", nv);
        d->v = v, d->cap_v = nv;
    }
    if (ni > d->cap_i) {
        uint32_t *i = realloc(d->idx, sizeof(uint32_t) * (size_t)ni);
        if (!i)
            return hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory for %d indices", ni);
        d->idx = i, d->cap_i = ni;
    }
    return HANDS_OK;
}

/* A vertex's skin matrix: the weighted sum of its joints' matrices. */
static void skin_matrix(const hands_render_scene *s, mat4 *joint, int v, mat4 out)
{
    glm_mat4_zero(out);
    const uint16_t *j = s->joints + 4 * (size_t)v;
    const float *wt = s->weights + 4 * (size_t)v;
    float sum = 0;
    for (int k = 0; k < 4; k++) {
        if (wt[k] <= 0 || j[k] >= s->skin_joint_count)
            continue;
        sum += wt[k];
        for (int c = 0; c < 4; c++)
            glm_vec4_muladds(joint[j[k]][c], wt[k], out[c]);
    }
    if (sum <= 0)
        glm_mat4_identity(out);
    else if (fabsf(sum - 1) > 1e-4f)
        glm_mat4_scale(out, 1 / sum);
}

static void grow_bounds(rs_draw *d, int part, const float *p)
{
    if (!d->has[part]) {
        glm_vec3_copy((float *)p, d->lo[part]);
        glm_vec3_copy((float *)p, d->hi[part]);
        d->has[part] = 1;
        return;
    }
    glm_vec3_minv(d->lo[part], (float *)p, d->lo[part]);
    glm_vec3_maxv(d->hi[part], (float *)p, d->hi[part]);
}

/* Appends one primitive of node n posed by m (or by the skin's joint matrices). */
static void emit_prim(const hands_render_scene *s, const rs_node *n, const rs_prim *p, mat4 m, mat4 *joint,
                      rs_draw *d)
{
    int base = d->vertex_count;
    for (int i = 0; i < p->vertex_count; i++) {
        int v = p->first_vertex + i;
        mat4 sk;
        if (n->skinned && p->skinned && joint)
            skin_matrix(s, joint, v, sk);
        else
            glm_mat4_copy(m, sk);
        rs_vertex *o = &d->v[base + i];
        glm_mat4_mulv3(sk, s->pos + 3 * (size_t)v, 1, o->p);
        glm_mat4_mulv3(sk, s->nrm + 3 * (size_t)v, 0, o->n);
        glm_vec3_normalize(o->n);
        memcpy(o->c, p->color, 12);
        o->c[3] = p->roughness;
        grow_bounds(d, n->part, o->p);
    }
    for (int i = 0; i < p->index_count; i++)
        d->idx[d->index_count + i] = (uint32_t)base + s->indices[p->first_index + i];
    d->vertex_count += p->vertex_count;
    d->index_count += p->index_count;
}

/* The skin's joint matrices: joint world x inverse bind (the skinned node's own transform is
 * ignored, as glTF says). */
static mat4 *joint_matrices(const hands_render_scene *s, mat4 *w, hands_error *err)
{
    mat4 *j = malloc(sizeof(mat4) * (size_t)(s->skin_joint_count ? s->skin_joint_count : 1));
    if (!j) {
        hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory for the skin");
        return NULL;
    }
    for (int k = 0; k < s->skin_joint_count; k++)
        glm_mat4_mul(w[s->skin_joints[k]], s->ibm[k], j[k]);
    return j;
}

hands_status rs_eval(const hands_render_scene *s, double t, rs_draw *d, hands_error *err)
{
    hands_status st = reserve(d, s->draw_vertices, s->draw_indices, err);
    mat4 *w = st == HANDS_OK ? malloc(sizeof(mat4) * (size_t)(s->node_count ? s->node_count : 1)) : NULL;
    if (st == HANDS_OK && !w)
        st = hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory to pose the scene");
    if (st == HANDS_OK)
        st = node_worlds(s, (float)rs_clamp_time(s, t), w, err);
    mat4 *joint = st == HANDS_OK && s->skin_joint_count ? joint_matrices(s, w, err) : NULL;
    if (st == HANDS_OK && s->skin_joint_count && !joint)
        st = HANDS_ERR_NO_MEMORY;
    if (st == HANDS_OK) {
        d->vertex_count = d->index_count = 0;
        memset(d->has, 0, sizeof d->has);
        for (int i = 0; i < s->node_count; i++) {
            const rs_node *n = &s->nodes[i];
            if (s->hidden[n->part])
                continue;
            for (int p = n->first_prim; p < n->first_prim + n->prim_count; p++)
                emit_prim(s, n, &s->prims[p], w[i], joint, d);
        }
    }
    free(joint);
    free(w);
    return st;
}

void rs_draw_free(rs_draw *d)
{
    if (!d)
        return;
    free(d->v);
    free(d->idx);
    memset(d, 0, sizeof *d);
}
