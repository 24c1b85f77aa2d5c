/* The glTF document and buffer under construction (glb.h). */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "anim/glb.h"
#include "core/error.h"

int glb_init(glb *g)
{
    memset(g, 0, sizeof *g);
    g->doc = cJSON_CreateObject();
    cJSON *asset = cJSON_AddObjectToObject(g->doc, "asset");
    cJSON_AddStringToObject(asset, "version", "2.0");
    cJSON_AddStringToObject(asset, "generator", "HANDS " HANDS_VERSION_STRING);
    cJSON_AddNumberToObject(g->doc, "scene", 0);
    cJSON_AddArrayToObject(g->doc, "scenes");
    g->nodes = cJSON_AddArrayToObject(g->doc, "nodes");
    g->meshes = cJSON_AddArrayToObject(g->doc, "meshes");
    g->materials = cJSON_AddArrayToObject(g->doc, "materials");
    g->skins = cJSON_AddArrayToObject(g->doc, "skins");
    g->animations = cJSON_AddArrayToObject(g->doc, "animations");
    g->accessors = cJSON_AddArrayToObject(g->doc, "accessors");
    g->views = cJSON_AddArrayToObject(g->doc, "bufferViews");
    g->failed = !g->doc || !asset || !g->nodes || !g->meshes || !g->materials || !g->skins || !g->animations ||
                !g->accessors || !g->views;
    return g->failed ? -1 : 0;
}

void glb_free(glb *g)
{
    cJSON_Delete(g->doc);
    free(g->bin);
    memset(g, 0, sizeof *g);
}

static int grow(glb *g, size_t need)
{
    if (need <= g->cap)
        return 0;
    size_t cap = g->cap ? g->cap : 65536;
    while (cap < need)
        cap *= 2;
    unsigned char *p = realloc(g->bin, cap);
    if (!p)
        return -1;
    g->bin = p;
    g->cap = cap;
    return 0;
}

/* Index of the item just appended to arr, or -1 (and failed) when item is NULL. */
static int append(glb *g, cJSON *arr, cJSON *item)
{
    if (g->failed || !item || !cJSON_AddItemToArray(arr, item)) {
        cJSON_Delete(item);
        g->failed = 1;
        return -1;
    }
    return cJSON_GetArraySize(arr) - 1;
}

int glb_view(glb *g, const void *data, size_t bytes, int target)
{
    size_t at = (g->size + 3) & ~(size_t)3;
    if (g->failed || grow(g, at + bytes) != 0) {
        g->failed = 1;
        return -1;
    }
    memset(g->bin + g->size, 0, at - g->size);
    memcpy(g->bin + at, data, bytes);
    g->size = at + bytes;
    cJSON *v = cJSON_CreateObject();
    cJSON_AddNumberToObject(v, "buffer", 0);
    cJSON_AddNumberToObject(v, "byteOffset", (double)at);
    cJSON_AddNumberToObject(v, "byteLength", (double)bytes);
    if (target)
        cJSON_AddNumberToObject(v, "target", target);
    return append(g, g->views, v);
}

cJSON *glb_float_array(const float *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; i++)
        cJSON_AddItemToArray(a, cJSON_CreateNumber((double)v[i]));
    return a;
}

static cJSON *accessor(int view, int type, int count, const char *shape)
{
    cJSON *a = cJSON_CreateObject();
    cJSON_AddNumberToObject(a, "bufferView", view);
    cJSON_AddNumberToObject(a, "componentType", type);
    cJSON_AddNumberToObject(a, "count", count);
    cJSON_AddStringToObject(a, "type", shape);
    return a;
}

int glb_floats(glb *g, const float *v, int count, int comps, const char *type, int target, int with_bounds)
{
    int view = glb_view(g, v, sizeof(float) * (size_t)count * (size_t)comps, target);
    if (view < 0)
        return -1;
    cJSON *a = accessor(view, GLB_FLOAT, count, type);
    if (with_bounds && comps <= 4) {
        float lo[4] = {FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX}, hi[4] = {-FLT_MAX, -FLT_MAX, -FLT_MAX, -FLT_MAX};
        for (int i = 0; i < count; i++)
            for (int c = 0; c < comps; c++) {
                float x = v[(size_t)i * comps + c];
                lo[c] = x < lo[c] ? x : lo[c];
                hi[c] = x > hi[c] ? x : hi[c];
            }
        cJSON_AddItemToObject(a, "min", glb_float_array(lo, comps));
        cJSON_AddItemToObject(a, "max", glb_float_array(hi, comps));
    }
    return append(g, g->accessors, a);
}

int glb_indices(glb *g, const uint32_t *idx, int count)
{
    int view = glb_view(g, idx, sizeof(uint32_t) * (size_t)count, GLB_ELEMENT_ARRAY_BUFFER);
    if (view < 0)
        return -1;
    uint32_t lo = UINT32_MAX, hi = 0;
    for (int i = 0; i < count; i++) {
        lo = idx[i] < lo ? idx[i] : lo;
        hi = idx[i] > hi ? idx[i] : hi;
    }
    cJSON *a = accessor(view, GLB_UINT, count, "SCALAR");
    cJSON *mn = cJSON_AddArrayToObject(a, "min"), *mx = cJSON_AddArrayToObject(a, "max");
    cJSON_AddItemToArray(mn, cJSON_CreateNumber(lo));
    cJSON_AddItemToArray(mx, cJSON_CreateNumber(hi));
    return append(g, g->accessors, a);
}

int glb_material(glb *g, const char *name, const float *rgba, float roughness)
{
    cJSON *m = cJSON_CreateObject();
    cJSON_AddStringToObject(m, "name", name);
    cJSON *pbr = cJSON_AddObjectToObject(m, "pbrMetallicRoughness");
    cJSON_AddItemToObject(pbr, "baseColorFactor", glb_float_array(rgba, 4));
    cJSON_AddNumberToObject(pbr, "metallicFactor", 0);
    cJSON_AddNumberToObject(pbr, "roughnessFactor", roughness);
    return append(g, g->materials, m);
}

int glb_mesh(glb *g, const char *name, int position, int normal, int indices, int material)
{
    cJSON *m = cJSON_CreateObject();
    cJSON_AddStringToObject(m, "name", name);
    cJSON *prims = cJSON_AddArrayToObject(m, "primitives");
    cJSON *p = cJSON_CreateObject();
    cJSON *attr = cJSON_AddObjectToObject(p, "attributes");
    cJSON_AddNumberToObject(attr, "POSITION", position);
    if (normal >= 0)
        cJSON_AddNumberToObject(attr, "NORMAL", normal);
    cJSON_AddNumberToObject(p, "indices", indices);
    cJSON_AddNumberToObject(p, "material", material);
    cJSON_AddItemToArray(prims, p);
    return append(g, g->meshes, m);
}

int glb_node(glb *g, cJSON *node) { return append(g, g->nodes, node); }

/* Drops the arrays nobody filled: glTF forbids empty top-level arrays. */
static void drop_empty(cJSON *doc)
{
    static const char *const keys[] = {"meshes", "materials", "skins", "animations", "accessors", "bufferViews"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (cJSON_GetArraySize(cJSON_GetObjectItem(doc, keys[i])) == 0)
            cJSON_DeleteItemFromObject(doc, keys[i]);
}

static void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

hands_status glb_finish(glb *g, unsigned char **data, size_t *size, hands_error *err)
{
    size_t bin = (g->size + 3) & ~(size_t)3;
    if (!g->failed && bin > 0) {
        cJSON *buffers = cJSON_AddArrayToObject(g->doc, "buffers"), *b = cJSON_CreateObject();
        cJSON_AddNumberToObject(b, "byteLength", (double)bin);
        g->failed = !buffers || append(g, buffers, b) < 0;
    }
    drop_empty(g->doc);
    char *json = g->failed ? NULL : cJSON_PrintUnformatted(g->doc);
    if (!json || grow(g, bin) != 0) {
        free(json);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "glTF: no memory for the document");
    }
    size_t jlen = strlen(json), jpad = (jlen + 3) & ~(size_t)3;
    size_t total = 12 + 8 + jpad + (bin ? 8 + bin : 0);
    unsigned char *out = malloc(total);
    if (!out) {
        free(json);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "glTF: no memory for %zu bytes", total);
    }
    memcpy(out, "glTF", 4);
    put_u32(out + 4, 2);
    put_u32(out + 8, (uint32_t)total);
    put_u32(out + 12, (uint32_t)jpad);
    memcpy(out + 16, "JSON", 4);
    memcpy(out + 20, json, jlen);
    memset(out + 20 + jlen, ' ', jpad - jlen);
    free(json);
    if (bin) {
        unsigned char *c = out + 20 + jpad;
        put_u32(c, (uint32_t)bin);
        memcpy(c + 4, "BIN\0", 4);
        memset(g->bin + g->size, 0, bin - g->size);
        memcpy(c + 8, g->bin, bin);
    }
    *data = out;
    *size = total;
    return HANDS_OK;
}
