/* Internal: pieces of the scene reader and writer shared between their files. */
#ifndef HANDS_SRC_GRASP_SCENE_INTERNAL_H
#define HANDS_SRC_GRASP_SCENE_INTERNAL_H

#include <cjson/cJSON.h>

#include "core/json_read.h"
#include "hands/hand.h"
#include "hands/scene.h"

/* The folder part of path ("." when it has none). */
void scene__dirname(const char *path, char *out, size_t cap);

/* Joins base_dir and a relative path into out[HANDS_SCENE_PATH_MAX]; absolute paths and a NULL
 * base_dir are copied as they are. Fails (naming path.key) when the result is too long or empty. */
int scene__resolve_path(jr_ctx *c, const char *path, const char *key, const char *base_dir,
                        const char *rel, char *out);

int scene__read_pose(jr_ctx *c, const cJSON *obj, const char *path, const char *key, hands_transform *out);
int scene__read_attributes(jr_ctx *c, const cJSON *obj, const char *path, hands_primitive_type type,
                           bool required, double *dims);

/* What a scene file gave of its hand (bits of `given` below). */
#define SCENE_HAND_LENGTH 1u
#define SCENE_HAND_BREADTH 2u
#define SCENE_HAND_SIDE 4u

/* Compares the scene's hand (the fields named by `given`) with a hand model's spec: NULL when
 * they agree (lengths to 1e-9 m), else the key at fault ("length", "breadth", "side") with the
 * reason in why[cap]. */
const char *scene__hand_mismatch(const hands_scene_hand *h, const hands_hand_spec *spec, unsigned given, char *why,
                                 size_t cap);

#endif
