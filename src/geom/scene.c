/* Flattening of an assimp scene. Two walks over the node tree: the first counts (so that the
 * triangle limit is checked before anything big is allocated), the second copies. */
#include "geom/scene.h"

#include <assimp/scene.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

#define MAX_NODE_DEPTH 1024

/* What the check of one mesh found (each mesh is checked once, however often it is placed). */
typedef struct mesh_count {
    int checked;
    uint64_t tris, points, lines;
} mesh_count;

typedef struct walk {
    const struct aiScene *scene;
    mesh_count *counts; /* [scene->mNumMeshes] */
    const char *name;
    hands_error *err;
    double factor;
    hands_up_axis up;
    int max_triangles;
    hands__soup *out;
    int filling;      /* 0: count, 1: copy */
    uint64_t tris, verts, parts, points, lines;
} walk;

typedef struct m4 {
    double m[4][4];
} m4;

static m4 m4_from_ai(const struct aiMatrix4x4 *a)
{
    m4 r = {{{a->a1, a->a2, a->a3, a->a4}, {a->b1, a->b2, a->b3, a->b4},
             {a->c1, a->c2, a->c3, a->c4}, {a->d1, a->d2, a->d3, a->d4}}};
    return r;
}

static m4 m4_mul(const m4 *a, const m4 *b)
{
    m4 r;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r.m[i][j] = a->m[i][0] * b->m[0][j] + a->m[i][1] * b->m[1][j] + a->m[i][2] * b->m[2][j] +
                        a->m[i][3] * b->m[3][j];
    return r;
}

static double m4_det3(const m4 *a)
{
    const double (*m)[4] = a->m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

static int m4_finite(const m4 *a)
{
    for (int i = 0; i < 16; i++)
        if (!isfinite(a->m[i / 4][i % 4]))
            return 0;
    return 1;
}

/* Transforms a file point into metres, Z up. */
static void place(const walk *w, const m4 *t, const struct aiVector3D *p, double *out)
{
    double q[3];
    for (int i = 0; i < 3; i++)
        q[i] = (t->m[i][0] * p->x + t->m[i][1] * p->y + t->m[i][2] * p->z + t->m[i][3]) * w->factor;
    if (w->up == HANDS_UP_Y) { /* +90 degrees about X: (x, y, z) -> (x, -z, y) */
        out[0] = q[0];
        out[1] = -q[2];
        out[2] = q[1];
    } else {
        memcpy(out, q, sizeof q);
    }
}

static void part_name(const struct aiNode *node, const struct aiMesh *mesh, uint64_t index, char *out)
{
    const char *n = mesh->mName.length ? mesh->mName.data : node ? node->mName.data : "";
    if (n[0])
        snprintf(out, HANDS_MESH_PART_NAME_MAX, "%.*s", HANDS_MESH_PART_NAME_MAX - 1, n);
    else
        snprintf(out, HANDS_MESH_PART_NAME_MAX, "part %llu", (unsigned long long)index);
}

/* Checks one mesh as assimp built it; counts its primitives. */
static hands_status check_mesh(walk *w, unsigned index, const struct aiMesh *m, mesh_count *c)
{
    if (!m || (m->mNumVertices && !m->mVertices) || (m->mNumFaces && !m->mFaces))
        return hands__fail(w->err, HANDS_ERR_PARSE, "%s: mesh %u is missing its vertices or faces", w->name,
                           index);
    for (unsigned f = 0; f < m->mNumFaces; f++) {
        const struct aiFace *face = &m->mFaces[f];
        if (!face->mNumIndices || !face->mIndices) /* assimp's own triangulation aborts on these */
            return hands__fail(w->err, HANDS_ERR_PARSE, "%s: face %u of mesh %u has no vertices", w->name, f, index);
        for (unsigned k = 0; k < face->mNumIndices; k++)
            if (face->mIndices[k] >= m->mNumVertices)
                return hands__fail(w->err, HANDS_ERR_PARSE,
                                   "%s: face %u of mesh %u refers to vertex %u, but the mesh has %u",
                                   w->name, f, index, face->mIndices[k], m->mNumVertices);
        if (face->mNumIndices == 1)
            c->points++;
        else if (face->mNumIndices == 2)
            c->lines++;
        else if (face->mNumIndices >= 3)
            c->tris += face->mNumIndices - 2;
    }
    for (unsigned i = 0; i < m->mNumVertices; i++) {
        const struct aiVector3D *p = &m->mVertices[i];
        if (!isfinite(p->x) || !isfinite(p->y) || !isfinite(p->z))
            return hands__fail(w->err, HANDS_ERR_BAD_MESH,
                               "%s: vertex %u of mesh '%s' has a non-finite coordinate (%g %g %g): NaN, "
                               "infinite, or beyond the 3.4e38 that the importer's single precision holds",
                               w->name, i, m->mName.data, p->x, p->y, p->z);
    }
    return HANDS_OK;
}

/* Copies the triangles of one placed mesh (fan-triangulating any polygon left). */
static hands_status copy_mesh(walk *w, const m4 *t, const struct aiMesh *m)
{
    hands__soup *s = w->out;
    int flip = m4_det3(t) < 0;
    for (unsigned f = 0; f < m->mNumFaces; f++) {
        const struct aiFace *face = &m->mFaces[f];
        for (unsigned k = 1; k + 1 < face->mNumIndices; k++) {
            unsigned c[3] = {face->mIndices[0], face->mIndices[k], face->mIndices[k + 1]};
            if (flip) {
                unsigned tmp = c[1];
                c[1] = c[2];
                c[2] = tmp;
            }
            double *dst = s->v + 9 * (size_t)s->nt;
            for (int j = 0; j < 3; j++)
                place(w, t, &m->mVertices[c[j]], dst + 3 * j);
            for (int j = 0; j < 9; j++)
                if (!isfinite(dst[j]))
                    return hands__fail(w->err, HANDS_ERR_BAD_MESH,
                                       "%s: coordinates overflow once transformed and scaled (mesh '%s')",
                                       w->name, m->mName.data);
            s->nt++;
        }
    }
    return HANDS_OK;
}

static hands_status visit_mesh(walk *w, const struct aiNode *node, const m4 *t, unsigned mi)
{
    if (mi >= w->scene->mNumMeshes || !w->scene->mMeshes)
        return hands__fail(w->err, HANDS_ERR_PARSE, "%s: a node refers to mesh %u of %u", w->name, mi,
                           w->scene->mNumMeshes);
    const struct aiMesh *m = w->scene->mMeshes[mi];
    if (!w->filling) {
        mesh_count *c = &w->counts[mi];
        if (!c->checked) {
            hands_status st = check_mesh(w, mi, m, c);
            if (st != HANDS_OK)
                return st;
            c->checked = 1;
        }
        w->tris += c->tris;
        w->points += c->points;
        w->lines += c->lines;
        w->verts += m->mNumVertices;
        w->parts += c->tris > 0;
        if (w->tris > (uint64_t)w->max_triangles)
            return hands__fail(w->err, HANDS_ERR_LIMIT,
                               "%s: more than the limit of %d triangles (%llu so far)", w->name,
                               w->max_triangles, (unsigned long long)w->tris);
        return HANDS_OK;
    }
    int first = w->out->nt;
    hands_status st = copy_mesh(w, t, m);
    if (st != HANDS_OK || w->out->nt == first)
        return st;
    hands_mesh_part *p = &w->out->parts[w->out->np];
    part_name(node, m, (uint64_t)w->out->np, p->name);
    p->first_triangle = first;
    p->triangle_count = w->out->nt - first;
    w->out->np++;
    return HANDS_OK;
}

static hands_status visit(walk *w, const struct aiNode *node, const m4 *parent, int depth)
{
    if (depth > MAX_NODE_DEPTH)
        return hands__fail(w->err, HANDS_ERR_PARSE, "%s: the node tree is deeper than %d", w->name, MAX_NODE_DEPTH);
    m4 local = m4_from_ai(&node->mTransformation);
    m4 t = m4_mul(parent, &local);
    if (!m4_finite(&t))
        return hands__fail(w->err, HANDS_ERR_BAD_MESH, "%s: node '%s' has a non-finite transform",
                           w->name, node->mName.data);
    for (unsigned i = 0; i < node->mNumMeshes; i++) {
        hands_status st = node->mMeshes ? visit_mesh(w, node, &t, node->mMeshes[i])
                                        : hands__fail(w->err, HANDS_ERR_PARSE, "%s: node '%s' has no mesh list",
                                                      w->name, node->mName.data);
        if (st != HANDS_OK)
            return st;
    }
    for (unsigned i = 0; i < node->mNumChildren; i++) {
        if (!node->mChildren || !node->mChildren[i])
            return hands__fail(w->err, HANDS_ERR_PARSE, "%s: node '%s' has a missing child", w->name,
                               node->mName.data);
        hands_status st = visit(w, node->mChildren[i], &t, depth + 1);
        if (st != HANDS_OK)
            return st;
    }
    return HANDS_OK;
}

static hands_status walk_nodes(walk *w)
{
    m4 id = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
    if (w->scene->mRootNode)
        return visit(w, w->scene->mRootNode, &id, 0);
    for (unsigned i = 0; i < w->scene->mNumMeshes; i++) {
        hands_status st = visit_mesh(w, NULL, &id, i);
        if (st != HANDS_OK)
            return st;
    }
    return HANDS_OK;
}

/* Walks the node tree, or every mesh once when a scene has no nodes. */
static hands_status walk_scene(walk *w)
{
    w->counts = calloc(w->scene->mNumMeshes ? w->scene->mNumMeshes : 1, sizeof *w->counts);
    if (!w->counts)
        return hands__fail(w->err, HANDS_ERR_NO_MEMORY, "%s: out of memory", w->name);
    hands_status st = walk_nodes(w);
    free(w->counts);
    w->counts = NULL;
    return st;
}

static hands_status no_triangles(const walk *w)
{
    if (w->points || w->lines)
        return hands__fail(w->err, HANDS_ERR_BAD_MESH,
                           "%s: no triangles, only %llu points and %llu lines (a point cloud or a "
                           "line drawing is not a surface)",
                           w->name, (unsigned long long)w->points, (unsigned long long)w->lines);
    if (w->verts)
        return hands__fail(w->err, HANDS_ERR_BAD_MESH,
                           "%s: no triangles, only %llu vertices without faces (a point cloud is not a "
                           "surface)", w->name, (unsigned long long)w->verts);
    return hands__fail(w->err, HANDS_ERR_BAD_MESH, "%s: no triangles and no vertices (%u meshes in the file)",
                       w->name, w->scene->mNumMeshes);
}

hands_status hands__scene_check(const struct aiScene *scene, int max_triangles, const char *name,
                                hands_error *err)
{
    walk w = {scene, NULL, name, err, 1.0, HANDS_UP_Z, max_triangles, NULL, 0, 0, 0, 0, 0, 0};
    hands_status st = walk_scene(&w);
    return st != HANDS_OK ? st : w.tris == 0 ? no_triangles(&w) : HANDS_OK;
}

hands_status hands__scene_flatten(const struct aiScene *scene, double factor, hands_up_axis up,
                                  int max_triangles, const char *name, hands__soup *out,
                                  hands_error *err)
{
    memset(out, 0, sizeof *out);
    walk w = {scene, NULL, name, err, factor, up, max_triangles, out, 0, 0, 0, 0, 0, 0};
    hands_status st = walk_scene(&w);
    if (st != HANDS_OK)
        return st;
    if (w.tris == 0)
        return no_triangles(&w);
    if (w.verts > INT32_MAX)
        return hands__fail(err, HANDS_ERR_LIMIT, "%s: more than %d vertices", name, INT32_MAX);
    out->v = malloc(sizeof(double) * 9 * (size_t)w.tris);
    out->parts = malloc(sizeof(hands_mesh_part) * (size_t)w.parts);
    if (!out->v || !out->parts) {
        hands__soup_free(out);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "%s: out of memory for %llu triangles", name,
                           (unsigned long long)w.tris);
    }
    w.filling = 1;
    st = walk_scene(&w);
    if (st != HANDS_OK) {
        hands__soup_free(out);
        return st;
    }
    out->input_vertices = (int)w.verts;
    out->points = (int)w.points;
    out->lines = (int)w.lines;
    return HANDS_OK;
}

void hands__soup_free(hands__soup *s)
{
    free(s->v);
    free(s->parts);
    memset(s, 0, sizeof *s);
}
