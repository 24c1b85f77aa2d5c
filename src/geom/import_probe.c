/* The fuzzing probe: import from memory, then check what came back (see import_probe.h). */
#include "geom/import_probe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/vecmath.h"
#include "geom/sniff.h"
#include "geom/tri_dist.h"
#include "hands/query.h"

#define PROBE_NAME "probe"
#define PROBE_MAX_TRIANGLES 100000

/* A broken invariant: stop loudly, so the fuzzer records the input. */
#define PROBE_CHECK(cond)                                                                          \
    do {                                                                                           \
        if (!(cond))                                                                               \
            abort();                                                                               \
    } while (0)

const char *hands__probe_hint(const unsigned char *data, size_t size)
{
    static const char *fallback[] = {"", "obj", "stl", "ply", "off", "glb", "gltf", "dae", "fbx", "3ds"};
    const char *guess = hands__sniff_format(data, size);
    if (guess)
        return guess;
    return fallback[size ? data[0] % (sizeof fallback / sizeof fallback[0]) : 0];
}

static void check_mesh(const hands_mesh *m, const hands_import_report *r)
{
    PROBE_CHECK(m->vertex_count > 0 && m->triangle_count > 0);
    PROBE_CHECK(r->vertices == m->vertex_count && r->triangles == m->triangle_count);
    PROBE_CHECK(r->input_triangles == m->triangle_count + r->degenerate_triangles);
    PROBE_CHECK(r->triangles <= PROBE_MAX_TRIANGLES && r->part_count == m->part_count);
    PROBE_CHECK(r->warning_count >= 0 && r->warning_count <= HANDS_IMPORT_WARNINGS_MAX);
    for (int i = 0; i < r->warning_count; i++)
        PROBE_CHECK(memchr(r->warnings[i], '\0', HANDS_IMPORT_WARNING_LEN) != NULL);
    for (long i = 0; i < 3L * m->vertex_count; i++)
        PROBE_CHECK(isfinite(m->vertices[i]));
    for (long t = 0; t < m->triangle_count; t++) {
        const int *v = m->triangles + 3 * t;
        for (int k = 0; k < 3; k++)
            PROBE_CHECK(v[k] >= 0 && v[k] < m->vertex_count);
        PROBE_CHECK(v[0] != v[1] && v[1] != v[2] && v[0] != v[2]);
    }
    int next = 0;
    for (int p = 0; p < m->part_count; p++) {
        PROBE_CHECK(m->parts[p].first_triangle == next && m->parts[p].triangle_count >= 0);
        PROBE_CHECK(memchr(m->parts[p].name, '\0', HANDS_MESH_PART_NAME_MAX) != NULL);
        next += m->parts[p].triangle_count;
    }
    PROBE_CHECK(next == m->triangle_count);
    hands_mesh_topology topo;
    PROBE_CHECK(hands_mesh_topology_compute(m, &topo, NULL) == HANDS_OK);
    PROBE_CHECK(topo.open_edges == r->open_edges && topo.nonmanifold_edges == r->nonmanifold_edges);
    PROBE_CHECK(topo.watertight == r->watertight);
    PROBE_CHECK(topo.edges >= topo.open_edges + topo.nonmanifold_edges && topo.components >= 1);
}

static void check_mass(const hands_mesh *m, const hands_mass_properties *mp)
{
    hands_vec3 lo, hi;
    hands_mesh_bounds(m, &lo, &hi);
    double size = hands_mesh_size(m);
    PROBE_CHECK(mp->volume > 0 && isfinite(mp->volume) && mp->mass > 0 && isfinite(mp->mass));
    double slack = 1e-6 * size;
    PROBE_CHECK(mp->center_of_mass.x >= lo.x - slack && mp->center_of_mass.x <= hi.x + slack);
    PROBE_CHECK(mp->center_of_mass.y >= lo.y - slack && mp->center_of_mass.y <= hi.y + slack);
    PROBE_CHECK(mp->center_of_mass.z >= lo.z - slack && mp->center_of_mass.z <= hi.z + slack);
    const double (*I)[3] = mp->inertia;
    double scale = fabs(I[0][0]) + fabs(I[1][1]) + fabs(I[2][2]);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            PROBE_CHECK(isfinite(I[i][j]) && I[i][j] == I[j][i]);
    /* Ixx + Iyy - Izz = 2 integral(z^2 dm) >= 0, and likewise for the other axes */
    double tol = 1e-6 * scale;
    PROBE_CHECK(I[0][0] >= -tol && I[1][1] >= -tol && I[2][2] >= -tol);
    PROBE_CHECK(I[0][0] + I[1][1] >= I[2][2] - tol && I[1][1] + I[2][2] >= I[0][0] - tol &&
                I[2][2] + I[0][0] >= I[1][1] - tol);
}

static v3 corner(const hands_mesh *m, int t, int k)
{
    const double *v = m->vertices + 3 * m->triangles[3 * t + k];
    return v3_make(v[0], v[1], v[2]);
}

/* The exact distances a brute-force loop over every triangle finds. */
static double brute_point(const hands_mesh *m, v3 p)
{
    double best = INFINITY;
    for (int t = 0; t < m->triangle_count; t++) {
        v3 q;
        int f;
        double d2 = hands__point_triangle(p, corner(m, t, 0), corner(m, t, 1), corner(m, t, 2), &q, &f);
        best = d2 < best ? d2 : best;
    }
    return sqrt(best);
}

static double brute_segment(const hands_mesh *m, v3 p0, v3 p1)
{
    double best = INFINITY;
    for (int t = 0; t < m->triangle_count; t++) {
        double s;
        v3 q;
        int f;
        double d2 =
            hands__segment_triangle(p0, p1, corner(m, t, 0), corner(m, t, 1), corner(m, t, 2), INFINITY, &s, &q, &f);
        best = d2 < best ? d2 : best;
    }
    return sqrt(best);
}

static bool finite3(hands_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

/* The index over an imported mesh, and a few point and capsule queries spread over its box:
 * the distances the brute force finds, finite results, unit normals. */
static void check_queries(const hands_mesh *m)
{
    hands_bvh *bvh = NULL;
    hands_error err;
    hands_status st = hands_bvh_build(m, NULL, &bvh, &err);
    if (st != HANDS_OK) {
        PROBE_CHECK(bvh == NULL && st == HANDS_ERR_BAD_MESH && err.message[0]);
        return;
    }
    hands_vec3 lo, hi;
    hands_mesh_bounds(m, &lo, &hi);
    v3 size = v3_sub(hi, lo), mid = v3_scale(v3_add(lo, hi), 0.5);
    double big = fmax(size.x, fmax(size.y, size.z));
    for (int i = 0; i < 8; i++) {
        /* points from the centre to beyond each corner */
        v3 f = v3_make(i & 1 ? 0.7 : -0.7, i & 2 ? 0.7 : -0.7, i & 4 ? 0.7 : -0.7);
        v3 p = v3_add(mid, v3_mul(f, v3_scale(size, 0.25 * (i % 4 + 1))));
        hands_point_result pr;
        PROBE_CHECK(hands_mesh_closest_point(bvh, p, &pr, NULL) == HANDS_OK);
        double want = brute_point(m, p), tol = 1e-12 * (big + want);
        PROBE_CHECK(fabs(pr.distance - want) <= tol && finite3(pr.point));
        hands_capsule cap = {v3_sub(p, v3_scale(v3_make(f.z, f.x, f.y), 0.3 * big)),
                             v3_add(p, v3_scale(v3_make(f.z, f.x, f.y), 0.3 * big)), 0.05 * big};
        hands_capsule_result cr;
        PROBE_CHECK(hands_mesh_capsule_query(bvh, &cap, &cr, NULL) == HANDS_OK);
        want = brute_segment(m, cap.p0, cap.p1), tol = 1e-12 * (big + want);
        PROBE_CHECK(fabs(cr.segment_distance - want) <= tol);
        PROBE_CHECK(isfinite(cr.distance) && cr.depth >= 0 && finite3(cr.capsule_point) && finite3(cr.mesh_point));
        PROBE_CHECK(fabs(v3_norm(cr.normal) - 1) <= 1e-9 && cr.triangle >= 0 && cr.triangle < m->triangle_count);
    }
    hands_bvh_destroy(bvh);
}

hands_status hands__import_probe(const unsigned char *data, size_t size)
{
    hands_import_options o = hands_import_options_defaults();
    o.max_triangles = PROBE_MAX_TRIANGLES;
    hands_mesh *m = (hands_mesh *)&o; /* must be reset to NULL on failure */
    hands_import_report r;
    hands_error err;
    hands_status st = hands_mesh_import_memory(data, size, hands__probe_hint(data, size), PROBE_NAME, &o, &m,
                                               &r, &err);
    if (st != HANDS_OK) {
        PROBE_CHECK(m == NULL && err.code == st);
        PROBE_CHECK(memchr(err.message, '\0', sizeof err.message) && !strncmp(err.message, PROBE_NAME, 5));
        return st;
    }
    check_mesh(m, &r);
    check_queries(m);
    hands_mass_properties mp;
    hands_status ms = hands_mesh_mass_properties(m, NULL, &mp, &err);
    if (ms == HANDS_OK)
        check_mass(m, &mp);
    else
        PROBE_CHECK(ms == HANDS_ERR_BAD_MESH && err.message[0]);
    hands_mesh_destroy(m);
    return ms;
}
