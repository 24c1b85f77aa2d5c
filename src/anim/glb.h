/* Internal: building a glTF 2.0 binary: the JSON document (cJSON) and its one binary buffer,
 * accessors with the min / max the validator checks, and the .glb container. */
#ifndef HANDS_SRC_ANIM_GLB_H
#define HANDS_SRC_ANIM_GLB_H

#include <cjson/cJSON.h>
#include <stdint.h>

#include "hands/core.h"

#define GLB_FLOAT 5126
#define GLB_UINT 5125
#define GLB_ARRAY_BUFFER 34962
#define GLB_ELEMENT_ARRAY_BUFFER 34963

typedef struct glb {
    cJSON *doc;                     /* the JSON document */
    cJSON *nodes, *meshes, *accessors, *views, *materials, *skins, *animations;
    unsigned char *bin;             /* the binary buffer */
    size_t size, cap;
    int failed;                     /* an allocation failed: every later call is a no-op */
} glb;

/* A document with asset, empty arrays and no data. 0, or -1 when out of memory. */
int glb_init(glb *g);
void glb_free(glb *g);

/* Appends bytes (4-byte aligned) as a new buffer view (target 0: none); its index, or -1. */
int glb_view(glb *g, const void *data, size_t bytes, int target);
/* Floats v[count * comps] as an accessor of type "SCALAR", "VEC3", "VEC4" or "MAT4" in a
 * view of its own; with_bounds adds min and max (of the floats as stored). Index or -1. */
int glb_floats(glb *g, const float *v, int count, int comps, const char *type, int target, int with_bounds);
/* Triangle indices idx[count] (unsigned int), with min and max. Index or -1. */
int glb_indices(glb *g, const uint32_t *idx, int count);
/* A material of one colour (linear RGBA), not metallic. Index or -1. */
int glb_material(glb *g, const char *name, const float *rgba, float roughness);
/* A mesh of one triangle primitive; normal may be -1. Index or -1. */
int glb_mesh(glb *g, const char *name, int position, int normal, int indices, int material);
/* Appends a node (takes ownership of node); its index or -1. */
int glb_node(glb *g, cJSON *node);

/* A JSON number array of n floats (as stored in the file). */
cJSON *glb_float_array(const float *v, int n);

/* The .glb bytes of g (header, JSON chunk, BIN chunk), malloc'd. */
hands_status glb_finish(glb *g, unsigned char **data, size_t *size, hands_error *err);

#endif
