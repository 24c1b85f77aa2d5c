/* Reading a .glb into a render scene (render_internal.h). The renderer reads files rather than
 * the exporter's internals so that a picture shows what the file holds: the exporter's own
 * output (hands_render_scene_from_export encodes it in memory) and any other glTF binary. */
#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "render/render_internal.h"

typedef struct rd {
    const cJSON *doc, *accessors, *views;
    const unsigned char *bin;
    size_t bin_size;
    const char *name;
    hands_error *err;
} rd;

static uint32_t u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static int item_int(const cJSON *o, const char *key, int fallback)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valueint : fallback;
}

static int comps_of(const char *type)
{
    static const char *const names[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT4"};
    static const int n[] = {1, 2, 3, 4, 16};
    for (int i = 0; type && i < 5; i++)
        if (!strcmp(type, names[i]))
            return n[i];
    return 0;
}

static int comp_size(int ct)
{
    return ct == 5120 || ct == 5121 ? 1 : ct == 5122 || ct == 5123 ? 2 : ct == 5125 || ct == 5126 ? 4 : 0;
}

/* One component as a float; normalized integers map to 0..1 as glTF says. */
static float comp_float(const unsigned char *p, int ct, int normalized)
{
    switch (ct) {
    case 5126: {
        float f;
        memcpy(&f, p, 4);
        return f;
    }
    case 5121:
        return normalized ? p[0] / 255.0f : p[0];
    case 5123:
        return normalized ? (uint16_t)(p[0] | p[1] << 8) / 65535.0f : (float)(uint16_t)(p[0] | p[1] << 8);
    case 5125:
        return (float)u32(p);
    default:
        return 0;
    }
}

/* Reads accessor a as count x want floats into *out (malloc'd). */
static hands_status read_floats(const rd *r, int a, int want, float **out, int *count)
{
    const cJSON *acc = cJSON_GetArrayItem(r->accessors, a);
    const cJSON *view = cJSON_GetArrayItem(r->views, item_int(acc, "bufferView", -1));
    int ct = item_int(acc, "componentType", 0), n = item_int(acc, "count", -1);
    int comps = comps_of(cJSON_GetStringValue(cJSON_GetObjectItem(acc, "type")));
    int cs = comp_size(ct), norm = cJSON_IsTrue(cJSON_GetObjectItem(acc, "normalized"));
    if (!acc || !view || n < 0 || !cs || comps < want)
        return hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: accessors[%d]: not a readable %d-component accessor",
                           r->name, a, want);
    size_t elem = (size_t)cs * (size_t)comps, stride = (size_t)item_int(view, "byteStride", 0);
    if (stride < elem)
        stride = elem;
    size_t at = (size_t)item_int(view, "byteOffset", 0) + (size_t)item_int(acc, "byteOffset", 0);
    size_t end = n > 0 ? at + stride * (size_t)(n - 1) + elem : at;
    size_t view_end = (size_t)item_int(view, "byteOffset", 0) + (size_t)item_int(view, "byteLength", 0);
    if (end > r->bin_size || end > view_end)
        return hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: accessors[%d]: outside its buffer view or the binary chunk",
                           r->name, a);
    float *f = malloc(sizeof(float) * (size_t)want * (size_t)(n ? n : 1));
    if (!f)
        return hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory for accessors[%d]", r->name, a);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < want; k++)
            f[(size_t)i * want + k] = comp_float(r->bin + at + stride * (size_t)i + (size_t)cs * k, ct, norm);
    *out = f;
    *count = n;
    return HANDS_OK;
}

/* ---- meshes ---- */

static int grow(void **p, size_t elem, int need, int *cap)
{
    if (need <= *cap)
        return 0;
    int c = *cap ? *cap : 256;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, elem * (size_t)c);
    if (!q)
        return -1;
    *p = q;
    *cap = c;
    return 0;
}

typedef struct caps {
    int v, n, i, p, j, w;
} caps;

static void material_of(const rd *r, int m, rs_prim *p)
{
    const cJSON *mat = cJSON_GetArrayItem(cJSON_GetObjectItem(r->doc, "materials"), m);
    const cJSON *pbr = cJSON_GetObjectItem(mat, "pbrMetallicRoughness");
    const cJSON *col = cJSON_GetObjectItem(pbr, "baseColorFactor");
    const float grey[4] = {0.6f, 0.6f, 0.6f, 1};
    memcpy(p->color, grey, sizeof grey);
    for (int k = 0; k < 4 && cJSON_GetArraySize(col) == 4; k++)
        p->color[k] = (float)cJSON_GetArrayItem(col, k)->valuedouble;
    const cJSON *rough = cJSON_GetObjectItem(pbr, "roughnessFactor");
    p->roughness = cJSON_IsNumber(rough) ? (float)rough->valuedouble : 1.0f;
}

/* Smooth normals from the triangles, for a primitive that has none. */
static void make_normals(hands_render_scene *s, const rs_prim *p)
{
    float *n = s->nrm + 3 * (size_t)p->first_vertex;
    const float *v = s->pos + 3 * (size_t)p->first_vertex;
    memset(n, 0, sizeof(float) * 3 * (size_t)p->vertex_count);
    for (int t = 0; t + 2 < p->index_count; t += 3) {
        const uint32_t *ix = s->indices + p->first_index + t;
        vec3 a, b, c;
        glm_vec3_sub((float *)(v + 3 * ix[1]), (float *)(v + 3 * ix[0]), a);
        glm_vec3_sub((float *)(v + 3 * ix[2]), (float *)(v + 3 * ix[0]), b);
        glm_vec3_cross(a, b, c);
        for (int k = 0; k < 3; k++)
            glm_vec3_add(n + 3 * ix[k], c, n + 3 * ix[k]);
    }
    for (int i = 0; i < p->vertex_count; i++)
        glm_vec3_normalize(n + 3 * i);
}

static hands_status append_attr(const rd *r, const cJSON *attrs, const char *key, int want, int n, float *dst,
                                int required)
{
    int a = item_int(attrs, key, -1), count = 0;
    if (a < 0)
        return required ? hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: a primitive without %s", r->name, key)
                        : HANDS_OK;
    float *f = NULL;
    hands_status st = read_floats(r, a, want, &f, &count);
    if (st == HANDS_OK && count != n)
        st = hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: %s has %d items, POSITION %d", r->name, key, count, n);
    if (st == HANDS_OK)
        memcpy(dst, f, sizeof(float) * (size_t)want * (size_t)n);
    free(f);
    return st;
}

#define CREASE_COS 0.766f /* 40 degrees: a vertex normal further from its face's is a crease */

static int creased(const float *n, const float *f) { return glm_vec3_dot((float *)n, (float *)f) < CREASE_COS; }

/* Face normals of p's triangles into f[index_count / 3][3]; the number of corners whose
 * vertex normal strays from them into *corners. */
static void face_normals(const hands_render_scene *s, const rs_prim *p, float *f, int *corners)
{
    const float *v = s->pos + 3 * (size_t)p->first_vertex, *n = s->nrm + 3 * (size_t)p->first_vertex;
    *corners = 0;
    for (int t = 0; t + 2 < p->index_count; t += 3) {
        const uint32_t *ix = s->indices + p->first_index + t;
        vec3 a, b;
        glm_vec3_sub((float *)(v + 3 * ix[1]), (float *)(v + 3 * ix[0]), a);
        glm_vec3_sub((float *)(v + 3 * ix[2]), (float *)(v + 3 * ix[0]), b);
        glm_vec3_cross(a, b, f + t);
        glm_vec3_normalize(f + t);
        for (int k = 0; k < 3; k++)
            *corners += creased(n + 3 * ix[k], f + t);
    }
}

/* Where a mesh has sharp edges (a box, a table) but shared smooth normals, a corner on the
 * crease gets a vertex of its own with its face's normal, so flat faces are drawn flat. */
static hands_status split_creases(const rd *r, hands_render_scene *s, caps *c, rs_prim *p)
{
    int corners = 0;
    float *f = malloc(sizeof(float) * (size_t)(p->index_count + 3));
    if (!f)
        return hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory", r->name);
    face_normals(s, p, f, &corners);
    int need = s->vertex_count + p->vertex_count + corners;
    if (corners && (grow((void **)&s->pos, 12, need, &c->v) || grow((void **)&s->nrm, 12, need, &c->n) ||
                    (p->skinned && (grow((void **)&s->joints, 8, need, &c->j) ||
                                    grow((void **)&s->weights, 16, need, &c->w))))) {
        free(f);
        return hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory for the meshes", r->name);
    }
    for (int t = 0; corners && t + 2 < p->index_count; t += 3)
        for (int k = 0; k < 3; k++) {
            uint32_t *ix = s->indices + p->first_index + t + k;
            size_t from = (size_t)p->first_vertex + *ix, to = (size_t)p->first_vertex + p->vertex_count;
            if (!creased(s->nrm + 3 * from, f + t))
                continue; /* each corner is seen once: no split vertex comes back here */
            memcpy(s->pos + 3 * to, s->pos + 3 * from, 12);
            memcpy(s->nrm + 3 * to, f + t, 12);
            if (p->skinned) {
                memcpy(s->joints + 4 * to, s->joints + 4 * from, 8);
                memcpy(s->weights + 4 * to, s->weights + 4 * from, 16);
            }
            *ix = (uint32_t)p->vertex_count++;
        }
    free(f);
    return HANDS_OK;
}

/* Reads one triangle primitive (mode 4) into the scene's arrays. */
static hands_status read_prim(const rd *r, hands_render_scene *s, caps *c, const cJSON *prim)
{
    const cJSON *attrs = cJSON_GetObjectItem(prim, "attributes");
    if (item_int(prim, "mode", 4) != 4)
        return HANDS_OK; /* points and lines are not drawn */
    float *pos = NULL, *idx = NULL;
    int n = 0, ni = 0;
    hands_status st = read_floats(r, item_int(attrs, "POSITION", -1), 3, &pos, &n);
    if (st == HANDS_OK && item_int(prim, "indices", -1) >= 0)
        st = read_floats(r, item_int(prim, "indices", -1), 1, &idx, &ni);
    int skinned = item_int(attrs, "JOINTS_0", -1) >= 0 && item_int(attrs, "WEIGHTS_0", -1) >= 0;
    if (st == HANDS_OK && (grow((void **)&s->pos, 12, s->vertex_count + n, &c->v) ||
                           grow((void **)&s->nrm, 12, s->vertex_count + n, &c->n) ||
                           grow((void **)&s->indices, 4, s->index_count + (idx ? ni : n), &c->i) ||
                           grow((void **)&s->prims, sizeof(rs_prim), s->prim_count + 1, &c->p)))
        st = hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory for the meshes", r->name);
    if (st == HANDS_OK && skinned && (grow((void **)&s->joints, 8, s->vertex_count + n, &c->j) ||
                                      grow((void **)&s->weights, 16, s->vertex_count + n, &c->w)))
        st = hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory for the skin", r->name);
    rs_prim p = {s->vertex_count, n, s->index_count, idx ? ni : n, {0}, 1, skinned};
    for (int i = 0; st == HANDS_OK && idx && i < ni; i++)
        if (!(idx[i] >= 0 && idx[i] < n))
            st = hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: index %g outside the %d vertices", r->name, idx[i], n);
    if (st == HANDS_OK) {
        memcpy(s->pos + 3 * (size_t)s->vertex_count, pos, sizeof(float) * 3 * (size_t)n);
        for (int i = 0; i < p.index_count; i++)
            s->indices[s->index_count + i] = idx ? (uint32_t)idx[i] : (uint32_t)i;
        s->index_count += p.index_count;
        st = append_attr(r, attrs, "NORMAL", 3, n, s->nrm + 3 * (size_t)s->vertex_count, 0);
        if (st == HANDS_OK && item_int(attrs, "NORMAL", -1) < 0)
            make_normals(s, &p);
    }
    if (st == HANDS_OK && skinned) {
        float *j = malloc(sizeof(float) * 4 * (size_t)(n ? n : 1));
        st = j ? append_attr(r, attrs, "JOINTS_0", 4, n, j, 1) : hands__fail(r->err, HANDS_ERR_NO_MEMORY, "no memory");
        for (int i = 0; st == HANDS_OK && i < 4 * n; i++)
            s->joints[4 * (size_t)s->vertex_count + i] = (uint16_t)j[i];
        free(j);
        if (st == HANDS_OK)
            st = append_attr(r, attrs, "WEIGHTS_0", 4, n, s->weights + 4 * (size_t)s->vertex_count, 1);
    }
    if (st == HANDS_OK)
        st = split_creases(r, s, c, &p);
    if (st == HANDS_OK) {
        material_of(r, item_int(prim, "material", -1), &p);
        s->prims[s->prim_count++] = p;
        s->vertex_count += p.vertex_count; /* with the crease vertices */
    }
    free(pos);
    free(idx);
    return st;
}

/* ---- nodes ---- */

hands_render_part rs_part_of_name(const char *name)
{
    if (!strcmp(name, "upper-arm") || !strcmp(name, "forearm"))
        return HANDS_RENDER_ARM;
    if (!strcmp(name, "table"))
        return HANDS_RENDER_TABLE;
    if (!strcmp(name, "hand-skin") || !strcmp(name, "wrist") || !strcmp(name, "palm") || strstr(name, "thumb-") ||
        strstr(name, "-finger-"))
        return HANDS_RENDER_HAND;
    return HANDS_RENDER_OBJECT;
}

static void read_floats_json(const cJSON *arr, float *out, int n)
{
    if (cJSON_GetArraySize(arr) != n)
        return;
    for (int k = 0; k < n; k++)
        out[k] = (float)cJSON_GetArrayItem(arr, k)->valuedouble;
}

static void read_node(const cJSON *jn, rs_node *n)
{
    const char *name = cJSON_GetStringValue(cJSON_GetObjectItem(jn, "name"));
    snprintf(n->name, sizeof n->name, "%s", name ? name : "");
    float t[3] = {0, 0, 0}, r[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1}, m[16];
    read_floats_json(cJSON_GetObjectItem(jn, "translation"), t, 3);
    read_floats_json(cJSON_GetObjectItem(jn, "rotation"), r, 4);
    read_floats_json(cJSON_GetObjectItem(jn, "scale"), s, 3);
    memcpy(n->t, t, sizeof t), memcpy(n->r, r, sizeof r), memcpy(n->s, s, sizeof s);
    const cJSON *mat = cJSON_GetObjectItem(jn, "matrix");
    if (cJSON_GetArraySize(mat) == 16) {
        read_floats_json(mat, m, 16);
        memcpy(n->matrix, m, sizeof(mat4)); /* both column-major */
        n->has_matrix = 1;
    }
    n->part = rs_part_of_name(n->name);
}

/* Parents from the children lists; marks the nodes under the default scene's roots. */
static hands_status link_nodes(const rd *r, hands_render_scene *s, const cJSON *jnodes)
{
    for (int i = 0; i < s->node_count; i++) {
        const cJSON *k;
        cJSON_ArrayForEach(k, cJSON_GetObjectItem(cJSON_GetArrayItem(jnodes, i), "children"))
        {
            int c = k->valueint;
            if (!cJSON_IsNumber(k) || c < 0 || c >= s->node_count || c == i || s->nodes[c].parent >= 0)
                return hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: nodes[%d].children: bad child", r->name, i);
            s->nodes[c].parent = i;
        }
    }
    const cJSON *scenes = cJSON_GetObjectItem(r->doc, "scenes"), *k;
    const cJSON *roots = cJSON_GetObjectItem(cJSON_GetArrayItem(scenes, item_int(r->doc, "scene", 0)), "nodes");
    cJSON_ArrayForEach(k, roots) if (cJSON_IsNumber(k) && k->valueint >= 0 && k->valueint < s->node_count)
        s->nodes[k->valueint].in_scene = 1;
    if (!roots)
        for (int i = 0; i < s->node_count; i++)
            s->nodes[i].in_scene = s->nodes[i].parent < 0;
    /* children inherit: a node is in the scene when its root is (at most node_count steps) */
    for (int i = 0; i < s->node_count; i++) {
        int a = i, steps = 0;
        while (s->nodes[a].parent >= 0 && steps++ < s->node_count)
            a = s->nodes[a].parent;
        if (steps > s->node_count)
            return hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: the node tree has a cycle", r->name);
        s->nodes[i].in_scene = s->nodes[a].in_scene;
    }
    return HANDS_OK;
}

static hands_status read_meshes(const rd *r, hands_render_scene *s, const cJSON *jnodes)
{
    caps c = {0};
    const cJSON *meshes = cJSON_GetObjectItem(r->doc, "meshes");
    for (int i = 0; i < s->node_count; i++) {
        const cJSON *jn = cJSON_GetArrayItem(jnodes, i);
        int m = item_int(jn, "mesh", -1);
        if (m < 0 || !s->nodes[i].in_scene)
            continue;
        const cJSON *mesh = cJSON_GetArrayItem(meshes, m), *prim;
        if (!mesh)
            return hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: nodes[%d].mesh: no mesh %d", r->name, i, m);
        /* a mesh used by several nodes is read once per node: simpler, and rare in our files */
        s->nodes[i].first_prim = s->prim_count;
        cJSON_ArrayForEach(prim, cJSON_GetObjectItem(mesh, "primitives"))
        {
            hands_status st = read_prim(r, s, &c, prim);
            if (st != HANDS_OK)
                return st;
        }
        s->nodes[i].prim_count = s->prim_count - s->nodes[i].first_prim;
        s->nodes[i].skinned = item_int(jn, "skin", -1) >= 0;
    }
    return HANDS_OK;
}

static hands_status read_skin(const rd *r, hands_render_scene *s)
{
    const cJSON *skin = cJSON_GetArrayItem(cJSON_GetObjectItem(r->doc, "skins"), 0), *k;
    if (!skin)
        return HANDS_OK;
    const cJSON *joints = cJSON_GetObjectItem(skin, "joints");
    int n = cJSON_GetArraySize(joints), count = 0, i = 0;
    s->skin_joints = malloc(sizeof(int) * (size_t)(n ? n : 1));
    s->ibm = malloc(sizeof(mat4) * (size_t)(n ? n : 1));
    if (!s->skin_joints || !s->ibm)
        return hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory for the skin", r->name);
    cJSON_ArrayForEach(k, joints)
    {
        if (!cJSON_IsNumber(k) || k->valueint < 0 || k->valueint >= s->node_count)
            return hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: skins[0].joints[%d]: no such node", r->name, i);
        s->skin_joints[i++] = k->valueint;
    }
    s->skin_joint_count = n;
    float *m = NULL;
    for (i = 0; i < n; i++)
        glm_mat4_identity(s->ibm[i]);
    int a = item_int(skin, "inverseBindMatrices", -1);
    if (a < 0)
        return HANDS_OK;
    hands_status st = read_floats(r, a, 16, &m, &count);
    if (st == HANDS_OK && count < n)
        st = hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: skins[0]: %d inverse bind matrices for %d joints", r->name,
                         count, n);
    for (i = 0; st == HANDS_OK && i < n; i++)
        memcpy(s->ibm[i], m + 16 * i, sizeof(mat4));
    free(m);
    return st;
}

/* ---- the animation ---- */

static hands_status read_channel(const rd *r, hands_render_scene *s, const cJSON *anim, const cJSON *ch,
                                 float **store, int *used, int *cap)
{
    const cJSON *target = cJSON_GetObjectItem(ch, "target");
    const char *path = cJSON_GetStringValue(cJSON_GetObjectItem(target, "path"));
    int node = item_int(target, "node", -1);
    int kind = !path ? -1 : !strcmp(path, "translation") ? RS_PATH_T : !strcmp(path, "rotation") ? RS_PATH_R
                          : !strcmp(path, "scale") ? RS_PATH_S : -1;
    const cJSON *smp = cJSON_GetArrayItem(cJSON_GetObjectItem(anim, "samplers"), item_int(ch, "sampler", -1));
    if (kind < 0 || node < 0 || node >= s->node_count || !smp)
        return HANDS_OK; /* weights, or a channel of no node: nothing we draw */
    const char *interp = cJSON_GetStringValue(cJSON_GetObjectItem(smp, "interpolation"));
    int comps = kind == RS_PATH_R ? 4 : 3, n = 0, nv = 0;
    float *t = NULL, *v = NULL;
    hands_status st = read_floats(r, item_int(smp, "input", -1), 1, &t, &n);
    if (st == HANDS_OK)
        st = read_floats(r, item_int(smp, "output", -1), comps, &v, &nv);
    int cubic = interp && !strcmp(interp, "CUBICSPLINE");
    if (st == HANDS_OK && (n < 1 || nv != (cubic ? 3 * n : n)))
        st = hands__fail(r->err, HANDS_ERR_SCHEMA, "%s: an animation sampler with %d keys and %d values", r->name, n,
                         nv);
    if (st == HANDS_OK && grow((void **)store, sizeof(float), *used + n * (1 + comps), cap))
        st = hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory for the animation", r->name);
    if (st == HANDS_OK) {
        rs_channel *c = &s->channels[s->channel_count++];
        c->node = node, c->path = kind, c->count = n;
        c->step = interp && !strcmp(interp, "STEP");
        /* offsets for now: the storage may still move */
        c->times = (const float *)(size_t)*used;
        memcpy(*store + *used, t, sizeof(float) * (size_t)n);
        *used += n;
        c->values = (const float *)(size_t)*used;
        for (int i = 0; i < n; i++) /* a cubic spline's value is the middle of its three */
            memcpy(*store + *used + (size_t)i * comps, v + (size_t)(cubic ? 3 * i + 1 : i) * comps,
                   sizeof(float) * (size_t)comps);
        *used += n * comps;
    }
    free(t), free(v);
    return st;
}

/* The keyframe times: the longest channel's input, shifted to start at 0. */
static hands_status frame_times(const rd *r, hands_render_scene *s)
{
    const rs_channel *best = NULL;
    for (int i = 0; i < s->channel_count; i++)
        if (!best || s->channels[i].count > best->count)
            best = &s->channels[i];
    s->frame_count = best ? best->count : 1;
    s->frame_times = malloc(sizeof(float) * (size_t)s->frame_count);
    if (!s->frame_times)
        return hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory", r->name);
    for (int i = 0; i < s->frame_count; i++)
        s->frame_times[i] = best ? best->times[i] - best->times[0] : 0;
    s->duration = s->frame_times[s->frame_count - 1];
    return HANDS_OK;
}

static hands_status read_animation(const rd *r, hands_render_scene *s)
{
    const cJSON *anim = cJSON_GetArrayItem(cJSON_GetObjectItem(r->doc, "animations"), 0), *ch;
    const cJSON *channels = cJSON_GetObjectItem(anim, "channels");
    int n = cJSON_GetArraySize(channels), used = 0, cap = 0;
    s->channels = calloc((size_t)(n ? n : 1), sizeof(rs_channel));
    if (!s->channels)
        return hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory", r->name);
    hands_status st = HANDS_OK;
    cJSON_ArrayForEach(ch, channels) if (st == HANDS_OK) st = read_channel(r, s, anim, ch, &s->keys, &used, &cap);
    for (int i = 0; i < s->channel_count; i++) {
        s->channels[i].times = s->keys + (size_t)s->channels[i].times;
        s->channels[i].values = s->keys + (size_t)s->channels[i].values;
    }
    return st == HANDS_OK ? frame_times(r, s) : st;
}

/* ---- the file ---- */

void rs_count_draw(hands_render_scene *s)
{
    s->draw_vertices = s->draw_indices = 0;
    for (int i = 0; i < s->node_count; i++) {
        const rs_node *n = &s->nodes[i];
        if (s->hidden[n->part])
            continue;
        for (int p = n->first_prim; p < n->first_prim + n->prim_count; p++) {
            s->draw_vertices += s->prims[p].vertex_count;
            s->draw_indices += s->prims[p].index_count;
        }
    }
}

static hands_status read_doc(rd *r, hands_render_scene *s)
{
    const cJSON *jnodes = cJSON_GetObjectItem(r->doc, "nodes");
    r->accessors = cJSON_GetObjectItem(r->doc, "accessors");
    r->views = cJSON_GetObjectItem(r->doc, "bufferViews");
    s->node_count = cJSON_GetArraySize(jnodes);
    s->nodes = calloc((size_t)(s->node_count ? s->node_count : 1), sizeof(rs_node));
    if (!s->nodes)
        return hands__fail(r->err, HANDS_ERR_NO_MEMORY, "%s: no memory", r->name);
    for (int i = 0; i < s->node_count; i++) {
        read_node(cJSON_GetArrayItem(jnodes, i), &s->nodes[i]);
        s->nodes[i].parent = -1;
    }
    hands_status st = link_nodes(r, s, jnodes);
    if (st == HANDS_OK)
        st = read_meshes(r, s, jnodes);
    if (st == HANDS_OK)
        st = read_skin(r, s);
    if (st == HANDS_OK)
        st = read_animation(r, s);
    if (st == HANDS_OK && s->index_count == 0)
        st = hands__fail(r->err, HANDS_ERR_BAD_MESH, "%s: no triangles to draw", r->name);
    rs_count_draw(s);
    return st;
}

hands_status rs_read_glb(hands_render_scene *s, const unsigned char *data, size_t size, const char *name,
                         hands_error *err)
{
    rd r = {.name = name ? name : "glb", .err = err};
    if (size < 20 || memcmp(data, "glTF", 4) != 0 || u32(data + 4) != 2 || u32(data + 16) != 0x4E4F534A ||
        (size_t)u32(data + 12) + 20 > size)
        return hands__fail(err, HANDS_ERR_PARSE, "%s: not a glTF 2.0 binary (.glb)", r.name);
    size_t jlen = u32(data + 12), at = 20 + ((jlen + 3) & ~(size_t)3);
    if (at + 8 <= size && u32(data + at + 4) == 0x004E4942 && at + 8 + u32(data + at) <= size) {
        r.bin = data + at + 8;
        r.bin_size = u32(data + at);
    }
    cJSON *doc = cJSON_ParseWithLength((const char *)data + 20, jlen);
    if (!doc)
        return hands__fail(err, HANDS_ERR_PARSE, "%s: the JSON chunk does not parse", r.name);
    r.doc = doc;
    hands_status st = read_doc(&r, s);
    cJSON_Delete(doc);
    return st;
}
