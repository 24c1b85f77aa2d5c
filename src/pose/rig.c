/* Reading a rig's hand joints (glTF 2.0 binary or JSON, or a WebXR joint list) and the palm
 * frame recovered from them (include/hands/rig.h).
 *
 * glTF: only the JSON part matters. A node's local transform is its "matrix" (16 numbers,
 * column-major) or T * R * S from "translation", "rotation" (x, y, z, w) and "scale"; a node's
 * world transform is its parents' composed with its own (glTF 2.0 spec, 5.25 "node"). The joint
 * positions are the world transforms' origins. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "core/error.h"
#include "core/json_read.h"
#include "core/vecmath.h"
#include "hands/rig.h"

#define RIG_MAX_JSON (64u << 20)
#define GLB_MAGIC 0x46546C67u   /* "glTF" */
#define GLB_JSON 0x4E4F534Au    /* "JSON" */
#define PALM_JOINT 25

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static int joint_index(const char *name)
{
    for (int j = 0; name && j < HANDS_JOINT_COUNT; j++)
        if (!strcmp(name, hands_joint_name(j)))
            return j;
    return -1;
}

static void clear_joints(hands_rig_joints *j)
{
    memset(j, 0, sizeof *j);
    j->side_hint = HANDS_RIG_SIDE_UNKNOWN;
}

/* ---- side hints from names ---------------------------------------------------------------- */

/* Votes of one name: bit 0 right, bit 1 left. Words "left"/"right" anywhere (LeftHand,
 * hand_right), or a lone l / r at either end separated by _ . - or a space (l_hand, hand.R). */
static unsigned side_votes(const char *name)
{
    if (!name)
        return 0;
    char low[128];
    size_t n = strlen(name);
    if (n >= sizeof low)
        n = sizeof low - 1;
    for (size_t i = 0; i < n; i++)
        low[i] = (char)tolower((unsigned char)name[i]);
    low[n] = '\0';
    unsigned v = 0;
    if (strstr(low, "right"))
        v |= 1;
    if (strstr(low, "left"))
        v |= 2;
    const char *sep = "_.- ";
    if (n >= 2 && strchr(sep, low[1]) && (low[0] == 'r' || low[0] == 'l'))
        v |= low[0] == 'r' ? 1 : 2;
    if (n >= 2 && strchr(sep, low[n - 2]) && (low[n - 1] == 'r' || low[n - 1] == 'l'))
        v |= low[n - 1] == 'r' ? 1 : 2;
    return v;
}

static unsigned array_side_votes(const cJSON *root, const char *key)
{
    unsigned v = 0;
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(root, key);
    for (const cJSON *it = cJSON_IsArray(arr) ? arr->child : NULL; it; it = it->next) {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(it, "name");
        if (cJSON_IsString(nm))
            v |= side_votes(nm->valuestring);
    }
    return v;
}

/* ---- the checks every source shares -------------------------------------------------------- */

static hands_status require_joints(const hands_rig_joints *j, const char *name, hands_error *err)
{
    char list[400] = "";
    int missing = 0;
    for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
        if (k == PALM_JOINT || j->present[k])
            continue;
        size_t l = strlen(list);
        if (missing < 8)
            snprintf(list + l, sizeof list - l, "%s%s", missing ? ", " : "", hands_joint_name(k));
        else if (missing == 8)
            snprintf(list + l, sizeof list - l, ", ...");
        missing++;
    }
    if (missing == HANDS_JOINT_COUNT - 1)
        return hands__fail(err, HANDS_ERR_SCHEMA,
                           "%s: no hand joints: nothing is named after the WebXR hand joints (wrist,"
                           " thumb-metacarpal, ..., pinky-finger-tip)", name);
    if (missing)
        return hands__fail(err, HANDS_ERR_SCHEMA, "%s: %d of the 25 WebXR hand joints missing: %s", name, missing,
                           list);
    return HANDS_OK;
}

/* After a cJSON parse failure at `at`: a NaN / Infinity token is named, with the joint whose
 * record it is in (the last "name" string before it). */
static hands_status parse_error(const char *text, size_t len, const char *at, const char *name, hands_error *err)
{
    int line = 1, col = 1;
    const char *end = at && at >= text && at <= text + len ? at : text;
    for (const char *p = text; p < end; p++) {
        if (*p == '\n')
            line++, col = 1;
        else
            col++;
    }
    /* cJSON stops at the start of the value it could not read, or just inside it */
    const char *tok = end;
    while (tok > text && (isalpha((unsigned char)tok[-1]) || tok[-1] == '-'))
        tok--;
    size_t rest = (size_t)(text + len - tok);
    int bad = 0;
    const char *words[] = {"NaN", "nan", "Infinity", "-Infinity", "inf", "-inf"};
    for (size_t w = 0; w < sizeof words / sizeof words[0] && !bad; w++) {
        size_t wl = strlen(words[w]);
        bad = rest >= wl && !strncmp(tok, words[w], wl);
    }
    if (!bad)
        return hands__fail(err, HANDS_ERR_PARSE, "%s: not valid JSON (line %d, column %d)", name, line, col);
    char joint[80] = "";
    for (const char *p = tok; p > text; p--) {
        if (p + 6 <= text + len && !strncmp(p, "\"name\"", 6)) {
            const char *q = p + 6;
            while (q < tok && (*q == ' ' || *q == ':' || *q == '\t' || *q == '\n' || *q == '\r'))
                q++;
            if (q < tok && *q == '"') {
                const char *e = memchr(q + 1, '"', (size_t)(tok - q - 1));
                if (e && (size_t)(e - q) < sizeof joint - 16)
                    snprintf(joint, sizeof joint, " (in '%.*s')", (int)(e - q - 1), q + 1);
            }
            break;
        }
    }
    return hands__fail(err, HANDS_ERR_PARSE,
                       "%s: line %d, column %d%s: a non-finite number (NaN or Infinity is not a number in"
                       " JSON, and a joint position must be finite)", name, line, col, joint);
}

/* ---- a joint list (`hands posture show --json` "joints") ------------------------------------ */

static hands_status read_joint_list(const cJSON *arr, const char *path, const char *name, hands_rig_joints *out,
                                    hands_error *err)
{
    jr_ctx c;
    jr_init(&c, name, err);
    int i = 0;
    for (const cJSON *it = arr->child; it; it = it->next, i++) {
        char at[64], jn[64];
        jr_path_index(at, sizeof at, path, i);
        if (!cJSON_IsObject(it)) {
            jr_fail(&c, HANDS_ERR_SCHEMA, at, NULL, "expected a joint object {\"name\", \"position\"}");
            return c.status;
        }
        if (jr_string(&c, it, at, "name", true, jn, sizeof jn) < 0)
            return c.status;
        int k = joint_index(jn);
        if (k < 0) {
            jr_fail(&c, HANDS_ERR_SCHEMA, at, "name",
                    "unknown joint '%s' (expected a WebXR / OpenXR hand joint name: wrist, thumb-metacarpal,"
                    " ..., index-finger-phalanx-proximal, ..., pinky-finger-tip, palm)", jn);
            return c.status;
        }
        if (out->present[k]) {
            jr_fail(&c, HANDS_ERR_SCHEMA, at, "name", "joint '%s' appears twice", jn);
            return c.status;
        }
        double p[3];
        char jp[200];
        snprintf(jp, sizeof jp, "%s (%s)", at, jn);
        if (jr_numbers(&c, it, jp, "position", true, 3, p) < 0)
            return c.status;
        out->position[k] = v3_make(p[0], p[1], p[2]);
        out->present[k] = 1;
    }
    return HANDS_OK;
}

/* ---- glTF nodes ------------------------------------------------------------------------------ */

/* An affine transform: rows of [R | t] (R may carry scale). */
typedef struct affine {
    double m[3][4];
} affine;

static affine affine_mul(const affine *a, const affine *b)
{
    affine r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++) {
            double s = j == 3 ? a->m[i][3] : 0;
            for (int k = 0; k < 3; k++)
                s += a->m[i][k] * b->m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

static affine affine_identity(void)
{
    affine a = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}};
    return a;
}

/* The node's local transform; -1 after an error (in c). */
static int node_local(jr_ctx *c, const cJSON *node, const char *at, affine *out)
{
    double v[16];
    int r = jr_numbers(c, node, at, "matrix", false, 16, v);
    if (r < 0)
        return -1;
    if (r > 0) { /* column-major */
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 4; j++)
                out->m[i][j] = v[4 * j + i];
        return 0;
    }
    double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
    if (jr_numbers(c, node, at, "translation", false, 3, t) < 0 || jr_numbers(c, node, at, "rotation", false, 4, q) < 0 ||
        jr_numbers(c, node, at, "scale", false, 3, s) < 0)
        return -1;
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(n > 1e-6))
        return jr_fail(c, HANDS_ERR_SCHEMA, at, "rotation", "a zero quaternion");
    m3 R = m3_from_quat(quat_make(q[3] / n, q[0] / n, q[1] / n, q[2] / n));
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            out->m[i][j] = R.m[i][j] * s[j];
        out->m[i][3] = t[i];
    }
    return 0;
}

/* World transforms of the nodes that carry joint names, composed down the hierarchy. */
static hands_status read_gltf(const cJSON *root, const char *name, hands_rig_joints *out, hands_error *err)
{
    jr_ctx c;
    jr_init(&c, name, err);
    const cJSON *asset = NULL, *nodes = NULL;
    char version[32];
    if (jr_object(&c, root, "", "asset", true, &asset) < 0 || jr_string(&c, asset, "asset", "version", true, version,
                                                                       sizeof version) < 0) {
        if (c.status != HANDS_ERR_SCHEMA)
            return c.status;
        char why[HANDS_ERROR_MESSAGE_MAX];
        snprintf(why, sizeof why, "%s", err ? err->message : "");
        size_t n = strlen(name);
        const char *what = !strncmp(why, name, n) && why[n] == ':' ? why + n + 2 : why; /* drop the name */
        return hands__fail(err, HANDS_ERR_PARSE, "%s: not glTF (%s)", name, err ? what : "no asset.version");
    }
    if (version[0] != '2' || (version[1] != '\0' && version[1] != '.'))
        return hands__fail(err, HANDS_ERR_VERSION, "%s: asset.version: glTF %s (this reader takes glTF 2.x)", name,
                           version);
    if (jr_array(&c, root, "", "nodes", false, &nodes) < 0)
        return c.status;
    int n = nodes ? cJSON_GetArraySize(nodes) : 0;
    int *parent = NULL, *stack = NULL;
    affine *world = NULL;
    unsigned char *done = NULL;
    const cJSON **item = NULL;
    hands_status st = HANDS_OK;
    if (n > 0) {
        parent = malloc(sizeof *parent * (size_t)n);
        stack = malloc(sizeof *stack * (size_t)n);
        world = malloc(sizeof *world * (size_t)n);
        done = calloc((size_t)n, 1);
        item = malloc(sizeof *item * (size_t)n);
        if (!parent || !stack || !world || !done || !item) {
            st = hands__fail(err, HANDS_ERR_NO_MEMORY, "%s: out of memory for %d nodes", name, n);
            goto out;
        }
    }
    int i = 0;
    for (const cJSON *it = nodes ? nodes->child : NULL; it; it = it->next, i++)
        item[i] = it, parent[i] = -1;
    /* parents, from the children lists: a forest, every node at most one parent */
    unsigned votes = array_side_votes(root, "nodes") | array_side_votes(root, "meshes") |
                     array_side_votes(root, "skins") | array_side_votes(root, "scenes");
    int node_of[HANDS_JOINT_COUNT];
    for (int k = 0; k < HANDS_JOINT_COUNT; k++)
        node_of[k] = -1;
    for (i = 0; i < n; i++) {
        char at[48];
        jr_path_index(at, sizeof at, "nodes", i);
        if (!cJSON_IsObject(item[i])) {
            jr_fail(&c, HANDS_ERR_SCHEMA, at, NULL, "expected an object");
            st = c.status;
            goto out;
        }
        const cJSON *ch = NULL;
        if (jr_array(&c, item[i], at, "children", false, &ch) < 0) {
            st = c.status;
            goto out;
        }
        int k = 0;
        for (const cJSON *e = ch ? ch->child : NULL; e; e = e->next, k++) {
            char ck[96];
            snprintf(ck, sizeof ck, "%s.children[%d]", at, k);
            double v = cJSON_IsNumber(e) ? e->valuedouble : -1;
            if (!(v >= 0 && v < n && v == floor(v))) {
                jr_fail(&c, HANDS_ERR_SCHEMA, ck, NULL, "expected a node index in [0, %d)", n);
                st = c.status;
                goto out;
            }
            int child = (int)v;
            if (child == i || parent[child] >= 0) {
                jr_fail(&c, HANDS_ERR_SCHEMA, ck, NULL, "node %d %s (the node hierarchy must be a forest)", child,
                        child == i ? "is its own child" : "has two parents");
                st = c.status;
                goto out;
            }
            parent[child] = i;
        }
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(item[i], "name");
        int j = cJSON_IsString(nm) ? joint_index(nm->valuestring) : -1;
        if (j >= 0) {
            if (node_of[j] >= 0) {
                st = hands__fail(err, HANDS_ERR_SCHEMA, "%s: nodes[%d] and nodes[%d] are both named '%s'", name,
                                 node_of[j], i, nm->valuestring);
                goto out;
            }
            node_of[j] = i;
        }
    }
    for (int j = 0; j < HANDS_JOINT_COUNT; j++) {
        if (node_of[j] < 0)
            continue;
        /* climb to a done node or a root, then compose on the way down */
        int top = 0, at = node_of[j];
        while (at >= 0 && !done[at]) {
            if (top == n) {
                st = hands__fail(err, HANDS_ERR_SCHEMA, "%s: nodes: the hierarchy above '%s' has a cycle", name,
                                 hands_joint_name(j));
                goto out;
            }
            stack[top++] = at;
            at = parent[at];
        }
        while (top > 0) {
            int k = stack[--top];
            char path[48];
            jr_path_index(path, sizeof path, "nodes", k);
            affine local = affine_identity();
            if (node_local(&c, item[k], path, &local) < 0) {
                st = c.status;
                goto out;
            }
            if (parent[k] >= 0) {
                world[k] = affine_mul(&world[parent[k]], &local);
            } else {
                affine id = affine_identity();
                world[k] = affine_mul(&id, &local);
            }
            done[k] = 1;
        }
        const affine *w = &world[node_of[j]];
        out->position[j] = v3_make(w->m[0][3], w->m[1][3], w->m[2][3]);
        if (!v3_isfinite(out->position[j])) {
            st = hands__fail(err, HANDS_ERR_SCHEMA, "%s: nodes[%d] ('%s'): its world position is not finite", name,
                             node_of[j], hands_joint_name(j));
            goto out;
        }
        out->present[j] = 1;
    }
    if (votes == 1)
        out->side_hint = HANDS_RIGHT;
    else if (votes == 2)
        out->side_hint = HANDS_LEFT;
out:
    free(parent);
    free(stack);
    free(world);
    free(done);
    free(item);
    return st;
}

/* ---- the entry points ------------------------------------------------------------------------ */

static hands_status parse_json_text(const char *text, size_t len, const char *name, hands_rig_joints *out,
                                    hands_error *err)
{
    if (len > RIG_MAX_JSON)
        return hands__fail(err, HANDS_ERR_LIMIT, "%s: %zu bytes of JSON (the limit is %u MB)", name, len,
                           RIG_MAX_JSON >> 20);
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len, &end, false);
    if (!root) {
        size_t i = 0;
        while (i < len && isspace((unsigned char)text[i]))
            i++;
        if (i == len || (text[i] != '{' && text[i] != '['))
            return hands__fail(err, HANDS_ERR_PARSE, "%s: not a glTF file (.glb or .gltf) nor a JSON joint list",
                               name);
        return parse_error(text, len, end, name, err);
    }
    hands_status st;
    const cJSON *joints = cJSON_IsObject(root) ? cJSON_GetObjectItemCaseSensitive(root, "joints") : NULL;
    if (cJSON_IsArray(root))
        st = read_joint_list(root, "", name, out, err);
    else if (cJSON_IsArray(joints) && !cJSON_GetObjectItemCaseSensitive(root, "nodes"))
        st = read_joint_list(joints, "joints", name, out, err);
    else if (cJSON_IsObject(root))
        st = read_gltf(root, name, out, err);
    else
        st = hands__fail(err, HANDS_ERR_PARSE, "%s: not a glTF file nor a JSON joint list", name);
    cJSON_Delete(root);
    return st;
}

/* A .glb in memory: total = the file's size (data may hold only its first bytes). */
static hands_status parse_glb(const unsigned char *d, size_t avail, size_t total, const char *name,
                              hands_rig_joints *out, hands_error *err)
{
    if (total < 20 || avail < 20)
        return hands__fail(err, HANDS_ERR_PARSE, "%s: truncated glTF binary (%zu bytes, the header alone is 20)",
                           name, total);
    uint32_t version = le32(d + 4), length = le32(d + 8), clen = le32(d + 12), ctype = le32(d + 16);
    if (version != 2)
        return hands__fail(err, HANDS_ERR_VERSION, "%s: glTF binary version %u (this reader takes 2)", name,
                           (unsigned)version);
    if (length > total)
        return hands__fail(err, HANDS_ERR_PARSE, "%s: truncated glTF binary: the header says %u bytes, the file has %zu",
                           name, (unsigned)length, total);
    if (ctype != GLB_JSON)
        return hands__fail(err, HANDS_ERR_PARSE, "%s: glTF binary: the first chunk is not JSON", name);
    if ((uint64_t)clen + 20 > length)
        return hands__fail(err, HANDS_ERR_PARSE, "%s: truncated glTF binary: the JSON chunk (%u bytes) runs past the"
                           " file's end (%u bytes)", name, (unsigned)clen, (unsigned)length);
    if ((uint64_t)clen + 20 > avail)
        return hands__fail(err, HANDS_ERR_INTERNAL, "%s: the JSON chunk was not read", name);
    return parse_json_text((const char *)d + 20, clen, name, out, err);
}

hands_status hands_rig_parse(const void *data, size_t size, const char *name, hands_rig_joints *out,
                             hands_error *err)
{
    if (!name)
        name = "rig";
    if (!out || (!data && size))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: NULL data or output", name);
    hands_rig_joints j;
    clear_joints(&j);
    const unsigned char *d = data;
    hands_status st;
    if (size >= 4 && le32(d) == GLB_MAGIC)
        st = parse_glb(d, size, size, name, &j, err);
    else
        st = parse_json_text((const char *)data, size, name, &j, err);
    if (st == HANDS_OK)
        st = require_joints(&j, name, err);
    if (st == HANDS_OK)
        *out = j;
    return st;
}

hands_status hands_rig_load(const char *path, hands_rig_joints *out, hands_error *err)
{
    if (!path || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "rig: NULL path or output");
    FILE *f = fopen(path, "rb");
    struct stat sb;
    if (!f)
        return hands__fail(err, HANDS_ERR_IO, "%s: cannot open", path);
    if (fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        fclose(f);
        return hands__fail(err, HANDS_ERR_IO, "%s: not a regular file", path);
    }
    size_t total = (size_t)sb.st_size;
    unsigned char head[20];
    size_t got = fread(head, 1, sizeof head, f);
    if (got >= 4 && le32(head) == GLB_MAGIC) { /* read the header and the JSON chunk only */
        size_t want = got == 20 ? 20 + (size_t)le32(head + 12) : got;
        if (got == 20 && want > total)
            want = total; /* parse_glb reports the truncation */
        if (want - 20 > RIG_MAX_JSON && got == 20) {
            fclose(f);
            return hands__fail(err, HANDS_ERR_LIMIT, "%s: a %zu-byte JSON chunk (the limit is %u MB)", path, want - 20,
                               RIG_MAX_JSON >> 20);
        }
        unsigned char *buf = malloc(want ? want : 1);
        if (!buf) {
            fclose(f);
            return hands__fail(err, HANDS_ERR_NO_MEMORY, "%s: out of memory", path);
        }
        memcpy(buf, head, got);
        size_t more = want > got ? fread(buf + got, 1, want - got, f) : 0;
        int bad = ferror(f);
        fclose(f);
        if (bad) {
            free(buf);
            return hands__fail(err, HANDS_ERR_IO, "%s: read error", path);
        }
        hands_rig_joints j;
        clear_joints(&j);
        hands_status st = parse_glb(buf, got + more, total, path, &j, err);
        free(buf);
        if (st == HANDS_OK)
            st = require_joints(&j, path, err);
        if (st == HANDS_OK)
            *out = j;
        return st;
    }
    fclose(f);
    char *text = NULL;
    size_t len = 0;
    hands_status st = hands_file_read(path, RIG_MAX_JSON, &text, &len, err);
    if (st != HANDS_OK)
        return st;
    st = hands_rig_parse(text, len, path, out, err);
    free(text);
    return st;
}

/* ---- the palm frame ---------------------------------------------------------------------------- */

enum { J_WRIST = 0, J_INDEX_MCP = 6, J_MIDDLE_MCP = 11, J_PINKY_MCP = 21 };

hands_status hands_rig_palm_frame(const hands_rig_joints *in, hands_side side, hands_rig_joints *out,
                                  hands_transform *palm_pose, hands_error *err)
{
    if (!in || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "palm frame: NULL joints");
    if (side != HANDS_RIGHT && side != HANDS_LEFT)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "palm frame: unknown side %d", (int)side);
    const int need[4] = {J_WRIST, J_MIDDLE_MCP, J_INDEX_MCP, J_PINKY_MCP};
    for (int k = 0; k < 4; k++)
        if (!in->present[need[k]])
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "palm frame: joint '%s' missing (the palm frame needs"
                               " wrist, index-, middle- and pinky-finger-phalanx-proximal)", hands_joint_name(need[k]));
    for (int k = 0; k < HANDS_JOINT_COUNT; k++)
        if (in->present[k] && !v3_isfinite(in->position[k]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "joint '%s': position is not finite", hands_joint_name(k));
    v3 o = in->position[J_WRIST];
    v3 xv = v3_sub(in->position[J_MIDDLE_MCP], o);
    double lx = v3_norm(xv);
    if (!(lx > 1e-4))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "degenerate palm: the wrist is %.3g m from middle-finger-phalanx-proximal (the wrist at the"
                           " knuckles)", lx);
    v3 x = v3_scale(xv, 1.0 / lx);
    v3 yv = v3_sub(in->position[J_INDEX_MCP], in->position[J_PINKY_MCP]);
    double ly = v3_norm(yv);
    if (!(ly > 1e-4))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "degenerate palm: index-finger-phalanx-proximal and pinky-finger-phalanx-proximal are %.3g m"
                           " apart", ly);
    v3 yp = v3_sub(yv, v3_scale(x, v3_dot(yv, x)));
    if (!(v3_norm(yp) > sin(3.0 * HANDS_PI / 180) * ly))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "degenerate palm: the index-to-pinky knuckle line is collinear with the wrist and"
                           " middle-finger-phalanx-proximal (no palm plane)");
    v3 y = v3_normalize_or(yp, v3_make(0, 1, 0));
    v3 z = v3_cross(x, y);
    if (side == HANDS_LEFT) /* the mirror image: Y ulnar, Z still out of the back of the hand */
        y = v3_neg(y), z = v3_neg(z);
    hands_rig_joints r = *in;
    for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
        if (!in->present[k]) {
            r.position[k] = v3_make(0, 0, 0);
            continue;
        }
        v3 d = v3_sub(in->position[k], o);
        r.position[k] = v3_make(v3_dot(d, x), v3_dot(d, y), v3_dot(d, z));
    }
    if (palm_pose) {
        m3 R = {{{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}}};
        palm_pose->rot = quat_normalize(quat_from_m3(&R));
        palm_pose->pos = o;
    }
    *out = r;
    return HANDS_OK;
}
