/* Reading through assimp with its log captured (see assimp_read.h). */
#define _POSIX_C_SOURCE 200809L
#include "geom/assimp_read.h"

#include <assimp/cfileio.h>
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geom/scene.h"

static pthread_mutex_t read_lock = PTHREAD_MUTEX_INITIALIZER;

void hands__import_warn(hands_import_report *r, const char *fmt, ...)
{
    if (r->warning_count >= HANDS_IMPORT_WARNINGS_MAX) {
        r->warnings_dropped++;
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->warnings[r->warning_count++], HANDS_IMPORT_WARNING_LEN, fmt, ap);
    va_end(ap);
}

/* Whether text contains word (lower case), ignoring ASCII case. */
static int mentions(const char *text, const char *word)
{
    size_t n = strlen(word);
    for (; *text; text++) {
        size_t k = 0;
        while (k < n && text[k] && (text[k] | 0x20) == word[k])
            k++;
        if (k == n)
            return 1;
    }
    return 0;
}

static int mentions_any(const char *text, const char *const *words, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (mentions(text, words[i]))
            return 1;
    return 0;
}

hands__message_kind hands__importer_message_kind(const char *text)
{
    /* assimp logs many harmless things as errors (a missing material file, an unsupported
     * animation track, OBJ's default object name) */
    static const char *const other[] = {"material", "texture", "bone", "weight", "anim", "tangent",
                                        "binormal", "camera", "light", "no object detected"};
    static const char *const shape[] = {"face", "vertex", "vertices", "index", "indices", "header",
                                        "range", "truncat", "corrupt", "eof", "end of file"};
    if (mentions_any(text, other, sizeof other / sizeof other[0]))
        return HANDS__MESSAGE_IGNORE;
    return mentions_any(text, shape, sizeof shape / sizeof shape[0]) ? HANDS__MESSAGE_DAMAGE
                                                                      : HANDS__MESSAGE_WARN;
}

typedef struct capture {
    hands_import_report *report;
    bool strict;
    int errors;            /* damage reported, in strict mode */
    char first_error[200];
} capture;

/* One log line, "Error, T0: OBJ: Ignoring empty face\n": level 'E', text after the second ": ". */
static void on_log(const char *message, char *user)
{
    capture *c = (capture *)(void *)user;
    char level = message[0];
    if (level != 'E' && level != 'W')
        return;
    const char *text = strstr(message, ": ");
    text = text ? text + 2 : message;
    char line[HANDS_IMPORT_WARNING_LEN - 16];
    snprintf(line, sizeof line, "%s", text);
    line[strcspn(line, "\r\n")] = '\0';
    hands__message_kind kind = hands__importer_message_kind(line);
    if (kind == HANDS__MESSAGE_IGNORE)
        return;
    if (level == 'E' && c->strict && kind == HANDS__MESSAGE_DAMAGE) {
        if (!c->errors++)
            snprintf(c->first_error, sizeof c->first_error, "%s", line);
    } else {
        hands__import_warn(c->report, "importer: %s", line);
    }
}

/* ---- reading from memory through our own file system of exactly one file ----
 * assimp's aiImportFileFromMemory serves its buffer under a magic name to *every* file whose
 * name starts with that name, so the OBJ loader's fallback material file "<magic>.mtl" gets
 * the OBJ bytes again and its material parser crashes on some (found by fuzzing). Here the
 * data has a name of its own and every other file simply does not exist. */

#define MEMORY_NAME "hands-memory-input"

typedef struct memory_file {
    struct aiFile file;
    const char *data;
    size_t size, pos;
} memory_file;

typedef struct memory_fs {
    struct aiFileIO io;
    const char *name; /* the one file there is */
    const char *data;
    size_t size;
} memory_fs;

static size_t mem_read(struct aiFile *f, char *buf, size_t size, size_t count)
{
    memory_file *m = (memory_file *)(void *)f;
    if (!size || !count)
        return 0;
    size_t n = (m->size - m->pos) / size;
    n = n < count ? n : count;
    memcpy(buf, m->data + m->pos, n * size);
    m->pos += n * size;
    return n;
}

static size_t mem_write(struct aiFile *f, const char *buf, size_t size, size_t count)
{
    (void)f;
    (void)buf;
    (void)size;
    (void)count;
    return 0;
}

static size_t mem_tell(struct aiFile *f) { return ((memory_file *)(void *)f)->pos; }
static size_t mem_size(struct aiFile *f) { return ((memory_file *)(void *)f)->size; }
static void mem_flush(struct aiFile *f) { (void)f; }

static enum aiReturn mem_seek(struct aiFile *f, size_t off, enum aiOrigin origin)
{
    memory_file *m = (memory_file *)(void *)f;
    size_t base = origin == aiOrigin_SET ? 0 : origin == aiOrigin_CUR ? m->pos : m->size;
    if (origin == aiOrigin_END) {
        if (off > m->size)
            return aiReturn_FAILURE;
        m->pos = m->size - off;
        return aiReturn_SUCCESS;
    }
    if (off > m->size - base)
        return aiReturn_FAILURE;
    m->pos = base + off;
    return aiReturn_SUCCESS;
}

static struct aiFile *mem_open(struct aiFileIO *io, const char *name, const char *mode)
{
    memory_fs *fs = (memory_fs *)(void *)io;
    if (!name || strcmp(name, fs->name) != 0 || !mode || strchr(mode, 'w') || strchr(mode, 'a'))
        return NULL;
    memory_file *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->file = (struct aiFile){mem_read, mem_write, mem_tell, mem_size, mem_seek, mem_flush, NULL};
    m->data = fs->data;
    m->size = fs->size;
    return &m->file;
}

static void mem_close(struct aiFileIO *io, struct aiFile *f)
{
    (void)io;
    free(f);
}

static const struct aiScene *import_memory(const void *data, size_t size, const char *hint)
{
    char name[64];
    snprintf(name, sizeof name, "%s%s%s", MEMORY_NAME, hint && hint[0] ? "." : "", hint ? hint : "");
    memory_fs fs = {{mem_open, mem_close, NULL}, name, data, size};
    return aiImportFileEx(name, 0, &fs.io);
}

static hands_status read_failed(const char *name, hands_error *err)
{
    const char *why = aiGetErrorString();
    if (why && strstr(why, "No suitable reader"))
        return hands__fail(err, HANDS_ERR_PARSE, "%s: not a mesh file (no importer knows its format)", name);
    return hands__fail(err, HANDS_ERR_PARSE, "%s: cannot read it as a mesh: %s", name,
                       why && why[0] ? why : "the importer gave no reason");
}

/* Under the lock: read raw, judge, check, triangulate (assimp's post-processing steps trust the
 * structure they are given, and abort on some broken ones). */
static hands_status read_locked(const char *path, const void *data, size_t size, const char *hint,
                                const char *name, int max_triangles, capture *cap,
                                const struct aiScene **out, hands_error *err)
{
    const struct aiScene *s = data ? import_memory(data, size, hint) : aiImportFile(path, 0);
    hands_status st;
    if (!s)
        st = read_failed(name, err);
    else if (cap->errors)
        st = hands__fail(err, HANDS_ERR_PARSE, "%s: malformed: %s%s", name, cap->first_error,
                         cap->errors > 1 ? " (and more errors)" : "");
    else
        st = hands__scene_check(s, max_triangles, name, err);
    if (st == HANDS_OK) {
        s = aiApplyPostProcessing(s, aiProcess_Triangulate); /* on failure it released the scene */
        if (!s)
            st = hands__fail(err, HANDS_ERR_PARSE, "%s: the importer could not triangulate the faces", name);
    }
    if (st != HANDS_OK && s) {
        aiReleaseImport(s);
        s = NULL;
    }
    *out = s;
    return st;
}

hands_status hands__assimp_read(const char *path, const void *data, size_t size, const char *hint,
                                const char *name, int max_triangles, bool strict,
                                hands_import_report *r, const struct aiScene **out, hands_error *err)
{
    capture cap = {r, strict, 0, ""};
    struct aiLogStream stream = {on_log, (char *)(void *)&cap};
    pthread_mutex_lock(&read_lock);
    aiAttachLogStream(&stream);
    hands_status st = read_locked(path, data, size, hint, name, max_triangles, &cap, out, err);
    aiDetachLogStream(&stream);
    pthread_mutex_unlock(&read_lock);
    return st;
}

bool hands__assimp_extension_supported(const char *ext)
{
    pthread_mutex_lock(&read_lock);
    bool yes = aiIsExtensionSupported(ext) == AI_TRUE;
    pthread_mutex_unlock(&read_lock);
    return yes;
}
