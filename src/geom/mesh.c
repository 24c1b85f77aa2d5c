#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "hands/mesh.h"

hands_status hands_mesh_create(int nv, const double *vertices, int nt, const int *triangles,
                               hands_mesh **out, hands_error *err)
{
    *out = NULL;
    if (nv < 0 || nt < 0 || (nv > 0 && !vertices) || (nt > 0 && !triangles))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "mesh: bad array sizes or NULL arrays");
    for (long i = 0; i < 3L * nv; i++)
        if (!isfinite(vertices[i]))
            return hands__fail(err, HANDS_ERR_BAD_MESH, "mesh: vertex %ld has a non-finite coordinate", i / 3);
    for (long i = 0; i < 3L * nt; i++)
        if (triangles[i] < 0 || triangles[i] >= nv)
            return hands__fail(err, HANDS_ERR_BAD_MESH, "mesh: triangle %ld has vertex index %d out of range [0, %d)",
                               i / 3, triangles[i], nv);
    hands_mesh *m = calloc(1, sizeof *m);
    if (!m)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "mesh: out of memory");
    m->vertices = malloc(sizeof(double) * 3 * (size_t)(nv ? nv : 1));
    m->triangles = malloc(sizeof(int) * 3 * (size_t)(nt ? nt : 1));
    m->parts = calloc(1, sizeof *m->parts);
    if (!m->vertices || !m->triangles || !m->parts) {
        hands_mesh_destroy(m);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "mesh: out of memory");
    }
    if (nv)
        memcpy(m->vertices, vertices, sizeof(double) * 3 * (size_t)nv);
    if (nt)
        memcpy(m->triangles, triangles, sizeof(int) * 3 * (size_t)nt);
    m->vertex_count = nv;
    m->triangle_count = nt;
    m->part_count = 1;
    strcpy(m->parts[0].name, "mesh");
    m->parts[0].triangle_count = nt;
    *out = m;
    return HANDS_OK;
}

void hands_mesh_destroy(hands_mesh *mesh)
{
    if (!mesh)
        return;
    free(mesh->vertices);
    free(mesh->triangles);
    free(mesh->parts);
    free(mesh);
}

void hands_mesh_bounds(const hands_mesh *mesh, hands_vec3 *min, hands_vec3 *max)
{
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int i = 0; mesh && i < mesh->vertex_count; i++)
        for (int a = 0; a < 3; a++) {
            double x = mesh->vertices[3 * (size_t)i + a];
            lo[a] = i == 0 || x < lo[a] ? x : lo[a];
            hi[a] = i == 0 || x > hi[a] ? x : hi[a];
        }
    *min = (hands_vec3){lo[0], lo[1], lo[2]};
    *max = (hands_vec3){hi[0], hi[1], hi[2]};
}

double hands_mesh_size(const hands_mesh *mesh)
{
    hands_vec3 lo, hi;
    hands_mesh_bounds(mesh, &lo, &hi);
    return fmax(hi.x - lo.x, fmax(hi.y - lo.y, hi.z - lo.z));
}

double hands_mesh_radius(const hands_mesh *mesh, hands_vec3 centre)
{
    double r2 = 0;
    for (int i = 0; mesh && i < mesh->vertex_count; i++) {
        const double *x = mesh->vertices + 3 * (size_t)i;
        r2 = fmax(r2, v3_norm2(v3_sub(v3_make(x[0], x[1], x[2]), centre)));
    }
    return sqrt(r2);
}
