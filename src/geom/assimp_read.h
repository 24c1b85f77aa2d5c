/* Internal: one read through assimp's C API, with assimp's log captured and what it hands back
 * checked before any of its post-processing runs. */
#ifndef HANDS_SRC_GEOM_ASSIMP_READ_H
#define HANDS_SRC_GEOM_ASSIMP_READ_H

#include <stdbool.h>
#include <stddef.h>

#include "core/error.h"
#include "hands/mesh.h"

struct aiScene;

/* What an importer log line means for the file. */
typedef enum hands__message_kind {
    HANDS__MESSAGE_IGNORE = 0, /* not about the shape: materials, textures, animation, cameras */
    HANDS__MESSAGE_WARN,       /* worth showing */
    HANDS__MESSAGE_DAMAGE      /* as an error, says the geometry was changed: a face ignored, an
                                  index clamped, a header count wrong */
} hands__message_kind;

/* Classifies the text of one assimp log line (without its "Error, T0: " prefix). */
hands__message_kind hands__importer_message_kind(const char *text);

/* Reads path (data NULL) or data[0..size) (with format hint, NULL for none) without
 * post-processing, fails on what assimp reports as damage (strict) or on a scene
 * hands__scene_check rejects, then triangulates. assimp's warnings go to r. name is used in
 * messages. *out: the scene (free with aiReleaseImport) or NULL on failure. Reads are
 * serialised by a process-wide lock: assimp's logger and its last-error string are global. */
hands_status hands__assimp_read(const char *path, const void *data, size_t size, const char *hint,
                                const char *name, int max_triangles, bool strict,
                                hands_import_report *r, const struct aiScene **out, hands_error *err);

/* Whether assimp has a reader for the extension ext (".obj", case-insensitive). Under the
 * read lock. */
bool hands__assimp_extension_supported(const char *ext);

/* Appends a printf-style warning to r (counted in warnings_dropped once the list is full). */
void hands__import_warn(hands_import_report *r, const char *fmt, ...) HANDS_PRINTF(2, 3);

#endif
