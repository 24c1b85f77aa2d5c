/* Internal: the meshes the glTF exporter draws besides the rig: the arm's tapered limbs, boxes and
 * the object, each added to a glb with smooth normals. */
#ifndef HANDS_SRC_ANIM_GLTF_MESH_H
#define HANDS_SRC_ANIM_GLTF_MESH_H

#include "anim/glb.h"
#include "core/vecmath.h"
#include "hands/mesh.h"

/* A limb along the unit axis `axis` of its node's frame, from 0 to `length` (m), with an
 * elliptic cross-section of half-widths (u0, w0) at the start and (u1, w1) at the end, u along
 * `across` (made perpendicular to the axis) and w along axis x across; rounded ends. Returns
 * the mesh index, -1 on failure. */
int hands__mesh_limb(glb *g, const char *name, v3 axis, v3 across, double length, double u0, double w0, double u1,
                     double w1, int material);

/* A box of half extents h centred at `centre` in its node's frame. */
int hands__mesh_box(glb *g, const char *name, v3 centre, v3 h, int material);

/* The object's triangles in its own frame, m; Z up turned to Y up is left to the node above. */
int hands__mesh_object(glb *g, const hands_mesh *mesh, int material);

#endif
