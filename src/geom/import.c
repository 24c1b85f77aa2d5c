/* Mesh import: check the raw bytes, read with assimp (assimp_read.c), flatten (scene.c), weld
 * and drop degenerate triangles (weld.c), orient (validate.c), report. assimp is asked for
 * triangulation only: joining vertices or dropping "invalid" data is done (and reported)
 * here, not hidden inside it. */
#define _POSIX_C_SOURCE 200809L
#include <assimp/cimport.h>
#include <assimp/scene.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/error.h"
#include "geom/assimp_read.h"
#include "geom/scene.h"
#include "geom/sniff.h"
#include "geom/validate.h"
#include "geom/weld.h"

/* Larger files are refused before anything is parsed. */
#define MAX_FILE_BYTES ((size_t)1 << 31)
/* The header checks see this much of a file, or all of it where every line matters (OFF). */
#define SNIFF_BYTES 65536

hands_import_options hands_import_options_defaults(void)
{
    hands_import_options o = {HANDS_UNIT_M, 1.0, HANDS_UP_Z, 5000000, 1e-6, true};
    return o;
}

double hands_length_unit_metres(hands_length_unit unit)
{
    switch (unit) {
    case HANDS_UNIT_M: return 1.0;
    case HANDS_UNIT_CM: return 0.01;
    case HANDS_UNIT_MM: return 0.001;
    case HANDS_UNIT_IN: return 0.0254;
    }
    return 0;
}

const char *hands_length_unit_name(hands_length_unit unit)
{
    switch (unit) {
    case HANDS_UNIT_M: return "m";
    case HANDS_UNIT_CM: return "cm";
    case HANDS_UNIT_MM: return "mm";
    case HANDS_UNIT_IN: return "in";
    }
    return "?";
}

hands_status hands_length_unit_parse(const char *name, hands_length_unit *unit, hands_error *err)
{
    static const hands_length_unit all[] = {HANDS_UNIT_M, HANDS_UNIT_CM, HANDS_UNIT_MM, HANDS_UNIT_IN};
    for (size_t i = 0; name && i < sizeof all / sizeof all[0]; i++)
        if (!strcmp(name, hands_length_unit_name(all[i]))) {
            *unit = all[i];
            return HANDS_OK;
        }
    return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "unknown length unit '%s' (m, cm, mm or in)",
                       name ? name : "(null)");
}

static hands_status check_options(const hands_import_options *o, const char *name, hands_error *err)
{
    if (hands_length_unit_metres(o->units) == 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: unknown length unit %d", name, (int)o->units);
    if (!(o->scale > 0) || !isfinite(o->scale))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: scale %g is not a positive number", name, o->scale);
    if (o->up != HANDS_UP_Z && o->up != HANDS_UP_Y)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: unknown up axis %d", name, (int)o->up);
    if (o->max_triangles <= 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: triangle limit %d is not positive", name,
                           o->max_triangles);
    if (!(o->weld_tolerance >= 0) || !isfinite(o->weld_tolerance) || o->weld_tolerance > 0.1)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: weld tolerance %g is outside [0, 0.1]", name,
                           o->weld_tolerance);
    return HANDS_OK;
}

/* ---- the steps after assimp ---- */

static void soup_bounds(const hands__soup *s, double lo[3], double hi[3])
{
    for (int a = 0; a < 3; a++)
        lo[a] = hi[a] = s->v[a];
    for (size_t i = 1; i < 3 * (size_t)s->nt; i++)
        for (int a = 0; a < 3; a++) {
            lo[a] = fmin(lo[a], s->v[3 * i + a]);
            hi[a] = fmax(hi[a], s->v[3 * i + a]);
        }
}

/* A hand grasps things between a few millimetres and a couple of metres across: outside
 * that, name the unit that would bring the size to that of a typical object. */
static void check_size(double size, const hands_import_options *o, hands_import_report *r)
{
    if (size >= 0.005 && size <= 2.0)
        return;
    /* metric units first, inches only when none of them fits */
    static const hands_length_unit order[] = {HANDS_UNIT_M, HANDS_UNIT_CM, HANDS_UNIT_MM, HANDS_UNIT_IN};
    double raw = size / (hands_length_unit_metres(o->units) * o->scale);
    int best = -1;
    double best_score = INFINITY;
    for (int i = 0; i < 4; i++) {
        if (i == 3 && best >= 0)
            break;
        double s = raw * hands_length_unit_metres(order[i]) * o->scale;
        double score = fabs(log(s / 0.15));
        if (order[i] != o->units && s >= 0.005 && s <= 2.0 && score < best_score) {
            best = i;
            best_score = score;
        }
    }
    char what[48];
    if (size >= 1)
        snprintf(what, sizeof what, "%.3g m", size);
    else
        snprintf(what, sizeof what, "%.3g mm", size * 1000);
    if (best >= 0)
        hands__import_warn(r, "mesh is %s across: is it in %s? try --units %s", what, hands_length_unit_name(order[best]),
             hands_length_unit_name(order[best]));
    else
        hands__import_warn(r, "mesh is %s across, an odd size for a hand to grasp: check --units and --scale", what);
}

/* Welds the soup into an indexed mesh; takes the soup's arrays. */
static hands_status weld_soup(hands__soup *s, const hands_import_options *o, const char *name,
                              hands_mesh **out, hands_import_report *r, hands_error *err)
{
    double lo[3], hi[3];
    soup_bounds(s, lo, hi);
    double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    if (!(diag > 0))
        return hands__fail(err, HANDS_ERR_BAD_MESH, "%s: all %d triangles collapse to one point", name, s->nt);
    int nv = 3 * s->nt;
    double tol = o->weld_tolerance * diag;
    hands_mesh *m = calloc(1, sizeof *m);
    int *map = malloc(sizeof(int) * (size_t)nv);
    if (!m || !map) {
        free(m);
        free(map);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "%s: out of memory welding %d vertices", name, nv);
    }
    m->vertices = s->v;
    m->parts = s->parts;
    m->part_count = s->np;
    s->v = NULL;
    s->parts = NULL;
    int kept = hands__weld_vertices(m->vertices, nv, tol, map);
    if (kept < 0) {
        free(map);
        hands_mesh_destroy(m);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "%s: out of memory welding %d vertices", name, nv);
    }
    m->vertex_count = kept;
    m->triangles = map; /* triangle t uses soup corners 3t, 3t+1, 3t+2: the map is the index array */
    int dropped = hands__drop_degenerate(m->vertices, m->triangles, s->nt, tol * tol, m->parts, m->part_count);
    m->triangle_count = s->nt - dropped;
    r->input_triangles = s->nt;
    r->degenerate_triangles = dropped;
    r->weld_distance = tol;
    r->size = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
    if (m->triangle_count == 0) {
        hands_mesh_destroy(m);
        return hands__fail(err, HANDS_ERR_BAD_MESH, "%s: all %d triangles have zero area", name, s->nt);
    }
    /* give back what welding freed (realloc to a smaller size does not fail in practice) */
    double *v = realloc(m->vertices, sizeof(double) * 3 * (size_t)kept);
    int *t = realloc(m->triangles, sizeof(int) * 3 * (size_t)m->triangle_count);
    m->vertices = v ? v : m->vertices;
    m->triangles = t ? t : m->triangles;
    *out = m;
    return HANDS_OK;
}

/* Everything after assimp: flatten, weld, orient, report. */
static hands_status finish(const struct aiScene *scene, const hands_import_options *o, const char *name,
                           hands_mesh **out, hands_import_report *r, hands_error *err)
{
    hands__soup soup;
    double factor = hands_length_unit_metres(o->units) * o->scale;
    hands_status st = hands__scene_flatten(scene, factor, o->up, o->max_triangles, name, &soup, err);
    if (st != HANDS_OK)
        return st;
    hands_mesh *m = NULL;
    st = weld_soup(&soup, o, name, &m, r, err);
    r->input_vertices = soup.input_vertices;
    r->ignored_points = soup.points;
    r->ignored_lines = soup.lines;
    hands__soup_free(&soup);
    if (st != HANDS_OK)
        return st;
    hands_mesh_topology topo;
    st = hands__mesh_orient(m, &r->flipped_triangles, &topo, err);
    if (st != HANDS_OK) {
        hands_mesh_destroy(m);
        return st;
    }
    r->vertices = m->vertex_count;
    r->triangles = m->triangle_count;
    r->open_edges = topo.open_edges;
    r->nonmanifold_edges = topo.nonmanifold_edges;
    r->watertight = topo.watertight;
    r->part_count = m->part_count;
    if (r->ignored_points || r->ignored_lines)
        hands__import_warn(r, "ignored %d point and %d line primitives (only triangles are kept)", r->ignored_points,
             r->ignored_lines);
    if (r->degenerate_triangles)
        hands__import_warn(r, "dropped %d degenerate (zero-area) triangles", r->degenerate_triangles);
    if (r->flipped_triangles)
        hands__import_warn(r, "reversed %d triangles to make the winding consistent and outward", r->flipped_triangles);
    if (!r->watertight)
        hands__import_warn(r, "mesh is not watertight (%d open, %d non-manifold edges)", r->open_edges, r->nonmanifold_edges);
    check_size(r->size, o, r);
    *out = m;
    return HANDS_OK;
}

/* The shared tail of both entry points: assimp, then finish. */
static hands_status import_locked(const char *path, const void *data, size_t size, const char *hint,
                                  const char *name, const hands_import_options *o, hands_mesh **out,
                                  hands_import_report *r, hands_error *err)
{
    const struct aiScene *scene = NULL;
    hands_status st = hands__assimp_read(path, data, size, hint, name, o->max_triangles, o->strict, r, &scene, err);
    if (st == HANDS_OK)
        st = finish(scene, o, name, out, r, err);
    if (scene)
        aiReleaseImport(scene);
    return st;
}

/* The first SNIFF_BYTES of path (*got of them) and its size; missing, unreadable, not a regular
 * file, empty or too large are errors. */
static hands_status read_head(const char *path, unsigned char *head, size_t *got, size_t *size, hands_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return hands__fail(err, HANDS_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat sb;
    hands_status st = HANDS_OK;
    if (fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode))
        st = hands__fail(err, HANDS_ERR_IO, "%s: not a regular file", path);
    else if (sb.st_size == 0)
        st = hands__fail(err, HANDS_ERR_IO, "%s: the file is empty", path);
    else if ((unsigned long long)sb.st_size > MAX_FILE_BYTES)
        st = hands__fail(err, HANDS_ERR_LIMIT, "%s: %lld bytes, over the limit of %zu", path,
                         (long long)sb.st_size, MAX_FILE_BYTES);
    if (st == HANDS_OK) {
        *size = (size_t)sb.st_size;
        *got = fread(head, 1, SNIFF_BYTES, f);
        if (ferror(f))
            st = hands__fail(err, HANDS_ERR_IO, "%s: read error: %s", path, strerror(errno));
    }
    fclose(f);
    return st;
}

static hands_status begin(const hands_import_options **opts, hands_import_options *defaults,
                          hands_mesh **out, hands_import_report *report, hands_import_report *scratch,
                          hands_import_report **r)
{
    if (out)
        *out = NULL;
    if (!*opts) {
        *defaults = hands_import_options_defaults();
        *opts = defaults;
    }
    *r = report ? report : scratch;
    memset(*r, 0, sizeof **r);
    return out ? HANDS_OK : HANDS_ERR_INVALID_ARGUMENT;
}

hands_status hands_mesh_import(const char *path, const hands_import_options *opts, hands_mesh **out,
                               hands_import_report *report, hands_error *err)
{
    hands_import_options defaults;
    hands_import_report scratch, *r;
    if (begin(&opts, &defaults, out, report, &scratch, &r) != HANDS_OK || !path)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "mesh import: NULL path or output");
    hands_status st = check_options(opts, path, err);
    if (st != HANDS_OK)
        return st;
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    const char *ext = dot && (!slash || dot > slash) ? dot + 1 : NULL;
    unsigned char head[SNIFF_BYTES];
    size_t got = 0, size = 0;
    st = read_head(path, head, &got, &size, err);
    if (st != HANDS_OK)
        return st;
    if (got < size && hands__sniff_wants_all(head, got, ext)) { /* every line is checked */
        char *bytes;
        st = hands_file_read(path, MAX_FILE_BYTES, &bytes, &size, err);
        if (st != HANDS_OK)
            return st;
        st = hands__sniff_header((const unsigned char *)bytes, size, size, opts->max_triangles, ext, path, err);
        free(bytes);
    } else {
        st = hands__sniff_header(head, got, size, opts->max_triangles, ext, path, err);
    }
    if (st != HANDS_OK)
        return st;
    return import_locked(path, NULL, 0, NULL, path, opts, out, r, err);
}

hands_status hands_mesh_import_memory(const void *data, size_t size, const char *format_hint,
                                      const char *name, const hands_import_options *opts,
                                      hands_mesh **out, hands_import_report *report,
                                      hands_error *err)
{
    hands_import_options defaults;
    hands_import_report scratch, *r;
    name = name ? name : "(memory)";
    if (begin(&opts, &defaults, out, report, &scratch, &r) != HANDS_OK || (!data && size))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "mesh import: NULL data or output");
    hands_status st = check_options(opts, name, err);
    if (st != HANDS_OK)
        return st;
    if (size == 0)
        return hands__fail(err, HANDS_ERR_IO, "%s: the data is empty", name);
    if (size > UINT_MAX)
        return hands__fail(err, HANDS_ERR_LIMIT, "%s: %zu bytes, more than the importer takes", name, size);
    st = hands__sniff_header(data, size, size, opts->max_triangles, format_hint, name, err);
    if (st != HANDS_OK)
        return st;
    if (format_hint && (strlen(format_hint) > 15 || strchr(format_hint, '.')))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: format hint '%s' is not an extension", name,
                           format_hint);
    if (!format_hint) /* assimp's own content detection misses some formats (GLB) */
        format_hint = hands__sniff_format(data, size);
    return import_locked(NULL, data, size, format_hint, name, opts, out, r, err);
}

bool hands_mesh_format_supported(const char *path)
{
    if (!path)
        return false;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    const char *dot = strrchr(base, '.');
    if (!dot || dot == base || !dot[1] || strlen(dot) > 15)
        return false;
    return hands__assimp_extension_supported(dot);
}
