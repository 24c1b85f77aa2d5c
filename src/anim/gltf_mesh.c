/* Meshes of the glTF export (gltf_mesh.h), built into temporary float arrays (an exporter may
 * allocate) and handed to the glb with normals averaged over the triangles around a vertex. */
#include <stdlib.h>
#include <string.h>

#include "anim/gltf_mesh.h"

/* Area-weighted vertex normals of pos[nv][3] over idx[nt][3]; out[nv][3]. */
static void smooth_normals(const float *pos, int nv, const uint32_t *idx, int nt, float *out)
{
    memset(out, 0, sizeof(float) * 3 * (size_t)nv);
    for (int t = 0; t < nt; t++) {
        const float *a = pos + 3 * idx[3 * t], *b = pos + 3 * idx[3 * t + 1], *c = pos + 3 * idx[3 * t + 2];
        float e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, f[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        float n[3] = {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]};
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++)
                out[3 * idx[3 * t + k] + d] += n[d];
    }
    for (int v = 0; v < nv; v++) {
        float *n = out + 3 * v;
        double len = sqrt((double)n[0] * n[0] + (double)n[1] * n[1] + (double)n[2] * n[2]);
        if (len > 0)
            n[0] = (float)(n[0] / len), n[1] = (float)(n[1] / len), n[2] = (float)(n[2] / len);
        else
            n[0] = 0, n[1] = 1, n[2] = 0; /* an unused or degenerate vertex still needs a unit normal */
    }
}

/* Adds positions, normals (computed) and indices as one mesh; -1 on failure. */
static int add_mesh(glb *g, const char *name, const float *pos, int nv, const uint32_t *idx, int nt, int material)
{
    float *nrm = malloc(sizeof(float) * 3 * (size_t)(nv > 0 ? nv : 1));
    if (!nrm) {
        g->failed = 1;
        return -1;
    }
    smooth_normals(pos, nv, idx, nt, nrm);
    int p = glb_floats(g, pos, nv, 3, "VEC3", GLB_ARRAY_BUFFER, 1);
    int n = glb_floats(g, nrm, nv, 3, "VEC3", GLB_ARRAY_BUFFER, 0);
    int i = glb_indices(g, idx, 3 * nt);
    free(nrm);
    return p < 0 || n < 0 || i < 0 ? -1 : glb_mesh(g, name, p, n, i, material);
}

#define LIMB_SIDES 20
#define LIMB_BODY 12 /* rings along the shaft */
#define LIMB_CAP 5   /* rings on each rounded end, the pole excluded */
#define LIMB_RINGS (LIMB_CAP + LIMB_BODY + LIMB_CAP)

/* Triangles of a tube of `rings` rings of `sides` vertices, closed by two pole vertices (the
 * first after the rings, then the last). Returns the triangle count. */
static int tube_triangles(int rings, int sides, uint32_t *idx)
{
    int n = 0;
    uint32_t p0 = (uint32_t)(rings * sides), p1 = p0 + 1;
    for (int r = 0; r + 1 < rings; r++)
        for (int s = 0; s < sides; s++) {
            uint32_t a = (uint32_t)(r * sides + s), b = (uint32_t)(r * sides + (s + 1) % sides);
            uint32_t c = a + (uint32_t)sides, d = b + (uint32_t)sides;
            uint32_t q[6] = {a, b, d, a, d, c};
            memcpy(idx + 3 * n, q, sizeof q);
            n += 2;
        }
    for (int s = 0; s < sides; s++) {
        uint32_t a = (uint32_t)s, b = (uint32_t)((s + 1) % sides);
        uint32_t c = (uint32_t)((rings - 1) * sides + s), d = (uint32_t)((rings - 1) * sides + (s + 1) % sides);
        uint32_t q[6] = {p0, b, a, p1, c, d};
        memcpy(idx + 3 * n, q, sizeof q);
        n += 2;
    }
    return n;
}

/* Ring k of the limb: its position along the axis (m) and the factor on its radii. The shaft's
 * radii also swell a little in its proximal half, as a muscle belly does. */
static void limb_ring(int k, double length, double r0, double r1, double *z, double *t, double *scale)
{
    if (k < LIMB_CAP) {
        double phi = -0.5 * HANDS_PI * (LIMB_CAP - k) / (LIMB_CAP + 1.0);
        *z = r0 * sin(phi), *t = 0, *scale = cos(phi);
    } else if (k < LIMB_CAP + LIMB_BODY) {
        *t = (k - LIMB_CAP) / (LIMB_BODY - 1.0);
        *z = *t * length;
        *scale = *t < 0.6 ? 1 + 0.1 * sin(HANDS_PI * *t / 0.6) : 1;
    } else {
        double phi = 0.5 * HANDS_PI * (k - LIMB_CAP - LIMB_BODY + 1) / (LIMB_CAP + 1.0);
        *z = length + r1 * sin(phi), *t = 1, *scale = cos(phi);
    }
}

int hands__mesh_limb(glb *g, const char *name, v3 axis, v3 across, double length, double u0, double w0, double u1,
                     double w1, int material)
{
    v3 a = v3_normalize_or(axis, v3_make(0, 0, 1));
    v3 u = v3_normalize_or(v3_sub(across, v3_scale(a, v3_dot(across, a))), v3_make(1, 0, 0));
    v3 w = v3_cross(a, u);
    enum { NV = LIMB_RINGS * LIMB_SIDES + 2, NT = 2 * LIMB_RINGS * LIMB_SIDES };
    float pos[3 * NV];
    uint32_t idx[3 * NT];
    for (int k = 0; k < LIMB_RINGS; k++) {
        double z, t, sc;
        limb_ring(k, length, fmin(u0, w0), fmin(u1, w1), &z, &t, &sc);
        double ru = sc * (u0 + t * (u1 - u0)), rw = sc * (w0 + t * (w1 - w0));
        for (int s = 0; s < LIMB_SIDES; s++) {
            double th = 2 * HANDS_PI * s / LIMB_SIDES;
            v3 p = v3_add(v3_scale(a, z), v3_add(v3_scale(u, ru * cos(th)), v3_scale(w, rw * sin(th))));
            float *f = pos + 3 * (k * LIMB_SIDES + s);
            f[0] = (float)p.x, f[1] = (float)p.y, f[2] = (float)p.z;
        }
    }
    v3 poles[2] = {v3_scale(a, -fmin(u0, w0)), v3_scale(a, length + fmin(u1, w1))};
    for (int i = 0; i < 2; i++) {
        float *f = pos + 3 * (LIMB_RINGS * LIMB_SIDES + i);
        f[0] = (float)poles[i].x, f[1] = (float)poles[i].y, f[2] = (float)poles[i].z;
    }
    int nt = tube_triangles(LIMB_RINGS, LIMB_SIDES, idx);
    return add_mesh(g, name, pos, NV, idx, nt, material);
}

int hands__mesh_box(glb *g, const char *name, v3 centre, v3 h, int material)
{
    /* 4 vertices per face, so that each face keeps its own normal */
    float pos[72];
    uint32_t idx[36];
    for (int f = 0; f < 6; f++) {
        int axis = f / 2;
        double sgn = f % 2 ? -1 : 1;
        double e[3] = {h.x, h.y, h.z};
        int i1 = (axis + 1) % 3, i2 = (axis + 2) % 3;
        static const double corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int c = 0; c < 4; c++) {
            double p[3];
            p[axis] = sgn * e[axis];
            p[i1] = corner[c][0] * e[i1] * sgn;
            p[i2] = corner[c][1] * e[i2];
            double o[3] = {centre.x, centre.y, centre.z};
            for (int d = 0; d < 3; d++)
                pos[12 * f + 3 * c + d] = (float)(p[d] + o[d]);
        }
        uint32_t b = (uint32_t)(4 * f), q[6] = {b, b + 1, b + 2, b, b + 2, b + 3};
        memcpy(idx + 6 * f, q, sizeof q);
    }
    return add_mesh(g, name, pos, 24, idx, 12, material);
}

int hands__mesh_object(glb *g, const hands_mesh *mesh, int material)
{
    float *pos = malloc(sizeof(float) * 3 * (size_t)mesh->vertex_count);
    uint32_t *idx = malloc(sizeof(uint32_t) * 3 * (size_t)mesh->triangle_count);
    int m = -1;
    if (pos && idx) {
        for (int i = 0; i < 3 * mesh->vertex_count; i++)
            pos[i] = (float)mesh->vertices[i];
        for (int i = 0; i < 3 * mesh->triangle_count; i++)
            idx[i] = (uint32_t)mesh->triangles[i];
        m = add_mesh(g, "object", pos, mesh->vertex_count, idx, mesh->triangle_count, material);
    } else {
        g->failed = 1;
    }
    free(pos);
    free(idx);
    return m;
}
