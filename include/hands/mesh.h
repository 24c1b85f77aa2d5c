/* HANDS meshes: an indexed triangle mesh in metres, world frame (right-handed, Z up);
 * importing one from a file (assimp), checking its topology, and its mass properties. */
#ifndef HANDS_MESH_H
#define HANDS_MESH_H

#include <stdbool.h>
#include <stddef.h>

#include "hands/core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HANDS_MESH_PART_NAME_MAX 64

/* A named run of triangles (a sub-mesh of the source file). */
typedef struct hands_mesh_part {
    char name[HANDS_MESH_PART_NAME_MAX];
    int first_triangle; /* index into hands_mesh.triangles */
    int triangle_count;
} hands_mesh_part;

/* An indexed triangle mesh. Read-only once built: many threads may query one mesh. */
typedef struct hands_mesh {
    int vertex_count;
    int triangle_count;
    double *vertices;  /* [vertex_count][3], metres */
    int *triangles;    /* [triangle_count][3], vertex indices, counter-clockwise seen from outside */
    int part_count;
    hands_mesh_part *parts; /* [part_count]; together they cover every triangle once, in order */
} hands_mesh;

/* Copies vertices [nv][3] and triangles [nt][3] into a new mesh with a single part.
 * Fails on NULL arrays, non-finite coordinates or out-of-range indices. */
hands_status hands_mesh_create(int nv, const double *vertices, int nt, const int *triangles,
                               hands_mesh **out, hands_error *err);

/* Frees a mesh; NULL is a no-op. */
void hands_mesh_destroy(hands_mesh *mesh);

/* Axis-aligned bounds of the vertices, metres, mesh frame. A mesh without vertices gives
 * min = max = (0, 0, 0). min and max must not be NULL. */
void hands_mesh_bounds(const hands_mesh *mesh, hands_vec3 *min, hands_vec3 *max);

/* The largest extent of those bounds (m): the import report's size. 0 without vertices. */
double hands_mesh_size(const hands_mesh *mesh);

/* The largest distance from centre (m, mesh frame) to a vertex (m): about the centre of mass,
 * GraspIt!'s "max radius" that grasp quality divides torques by. 0 without vertices. */
double hands_mesh_radius(const hands_mesh *mesh, hands_vec3 centre);

/* ---------------------------------------------------------------------------------------- */
/* Import                                                                                     */

/* Length unit of the numbers in a mesh file. */
typedef enum hands_length_unit {
    HANDS_UNIT_M = 0, /* metres (the default) */
    HANDS_UNIT_CM,    /* centimetres */
    HANDS_UNIT_MM,    /* millimetres */
    HANDS_UNIT_IN     /* inches (0.0254 m) */
} hands_length_unit;

/* Metres per unit (1, 0.01, 0.001, 0.0254); 0 for a value outside the enum. */
double hands_length_unit_metres(hands_length_unit unit);

/* "m", "cm", "mm", "in"; "?" for a value outside the enum. */
const char *hands_length_unit_name(hands_length_unit unit);

/* Parses "m", "cm", "mm" or "in" into *unit; HANDS_ERR_INVALID_ARGUMENT otherwise. */
hands_status hands_length_unit_parse(const char *name, hands_length_unit *unit, hands_error *err);

/* Which file axis points up. Files that are Y up (glTF, most OBJ exporters) are turned into our
 * Z up by the proper rotation of +90 degrees about X: (x, y, z)_file -> (x, -z, y). */
typedef enum hands_up_axis {
    HANDS_UP_Z = 0, /* the file is Z up already (the default): no rotation */
    HANDS_UP_Y      /* the file is Y up */
} hands_up_axis;

/* Import options; get them from hands_import_options_defaults(), then change fields. */
typedef struct hands_import_options {
    hands_length_unit units; /* unit of the file's numbers; default HANDS_UNIT_M */
    double scale;            /* extra uniform factor after the unit, > 0; default 1 */
    hands_up_axis up;        /* default HANDS_UP_Z */
    int max_triangles;       /* more triangles than this (as read) is HANDS_ERR_LIMIT; default 5,000,000 */
    double weld_tolerance;   /* vertices closer than this times the bounding-box diagonal are
                                merged; in [0, 0.1] (0: identical coordinates only); default 1e-6 */
    bool strict;             /* default true: an error the importer logs that says the geometry
                                was changed (a face ignored, an index clamped, a header count
                                wrong) fails the import; false makes it a warning. Complaints
                                about materials, textures or animation are never reported. */
} hands_import_options;

/* The defaults: metres, scale 1, Z up, 5,000,000 triangles, weld 1e-6, strict. */
hands_import_options hands_import_options_defaults(void);

#define HANDS_IMPORT_WARNINGS_MAX 16
#define HANDS_IMPORT_WARNING_LEN 200

/* What an import found and did. Warnings are for the caller to show; the library never prints. */
typedef struct hands_import_report {
    int input_vertices;       /* vertices as the importer handed them, before welding */
    int input_triangles;      /* triangles as read (polygons fan-triangulated), before dropping */
    int vertices;             /* vertices of the result (after welding) */
    int triangles;            /* triangles of the result */
    int degenerate_triangles; /* dropped: two corners welded together, or zero area */
    int ignored_points;       /* point primitives in the file, skipped (and warned about) */
    int ignored_lines;        /* line primitives in the file, skipped (and warned about) */
    int open_edges;           /* edges used by one triangle only (after welding) */
    int nonmanifold_edges;    /* edges used by three or more triangles */
    int flipped_triangles;    /* triangles whose winding was reversed to face outward */
    bool watertight;          /* open_edges == 0 && nonmanifold_edges == 0 */
    int part_count;           /* sub-meshes kept as hands_mesh.parts */
    double weld_distance;     /* metres: the absolute weld tolerance used */
    double size;              /* metres: the largest extent of the bounding box */
    int warning_count;        /* entries of warnings[] in use */
    int warnings_dropped;     /* further warnings that did not fit */
    char warnings[HANDS_IMPORT_WARNINGS_MAX][HANDS_IMPORT_WARNING_LEN];
} hands_import_report;

/* Imports every triangle of a mesh file (anything assimp reads: OBJ, STL, PLY, OFF, glTF/GLB,
 * COLLADA, FBX, ...). The node hierarchy is flattened with its transforms into one mesh in
 * metres, Z up (see the options); each placed sub-mesh becomes a part (mirroring transforms
 * keep the outside out). Duplicate vertices are welded, degenerate triangles dropped, the
 * winding made consistent and closed shells turned outward (nested shells alternate, so a
 * cavity stays a cavity). Points and lines are skipped with a warning. A size outside 5 mm to
 * 2 m gets a warning naming the likely unit. *out is then owned by the caller
 * (hands_mesh_destroy).
 * Fails (nothing allocated, *out NULL) with a message starting with the file name:
 * HANDS_ERR_IO (missing, unreadable, a directory, empty), HANDS_ERR_PARSE (not a mesh file,
 * malformed, truncated, header counts the file cannot hold), HANDS_ERR_BAD_MESH (no triangles,
 * only points or lines, NaN or infinite coordinates, zero area), HANDS_ERR_LIMIT (more than
 * max_triangles, or a file over 2 GiB). opts NULL means the defaults; report may be NULL.
 * Thread safe; the assimp part of imports is serialised (its logger and error are global). */
hands_status hands_mesh_import(const char *path, const hands_import_options *opts, hands_mesh **out,
                               hands_import_report *report, hands_error *err);

/* Same, from size bytes in memory. format_hint is a file extension without the dot ("obj",
 * "stl", "ply", "off", "glb", ...) or NULL to guess from the content (OBJ, STL, PLY, OFF, GLB,
 * glTF and COLLADA are recognised here, others by assimp). name (or NULL) is used in messages
 * in place of a file name. Files the data refers to (.mtl, .bin) are not found. */
hands_status hands_mesh_import_memory(const void *data, size_t size, const char *format_hint,
                                      const char *name, const hands_import_options *opts,
                                      hands_mesh **out, hands_import_report *report,
                                      hands_error *err);

/* Whether path (a file name or path) ends in the extension of a format the importer reads
 * (assimp's list, case-insensitive: .obj, .stl, .ply, .off, .glb, .gltf, .dae, .fbx, ...). The
 * extension is what follows the last dot of the last path component, a leading dot excluded
 * (".obj" alone has none). Looks at the name only, not the file; false for NULL. */
bool hands_mesh_format_supported(const char *path);

/* ---------------------------------------------------------------------------------------- */
/* Topology                                                                                   */

/* Edge statistics of a mesh; an edge is an unordered pair of vertex indices. */
typedef struct hands_mesh_topology {
    int edges;              /* distinct edges */
    int open_edges;         /* used by exactly one triangle */
    int nonmanifold_edges;  /* used by three or more triangles */
    int misoriented_edges;  /* used by two triangles in the same direction (inconsistent winding) */
    int components;         /* edge-connected groups of triangles */
    bool watertight;        /* open_edges == 0 && nonmanifold_edges == 0 */
} hands_mesh_topology;

/* Counts the edges of mesh by use and its pieces (expected linear time: a hash table of
 * edges and a flood fill). Fails only on NULL arguments or no memory. */
hands_status hands_mesh_topology_compute(const hands_mesh *mesh, hands_mesh_topology *out,
                                         hands_error *err);

/* ---------------------------------------------------------------------------------------- */
/* Mass properties                                                                            */

/* Where the mass properties came from. */
typedef enum hands_mass_source {
    HANDS_MASS_SOURCE_MESH = 0,   /* the closed mesh itself (divergence theorem) */
    HANDS_MASS_SOURCE_CONVEX_HULL /* its convex hull (open, non-manifold, inconsistently wound or
                                     self-intersecting mesh, or asked for) */
} hands_mass_source;

/* "mesh" or "convex-hull". */
const char *hands_mass_source_name(hands_mass_source source);

typedef struct hands_mass_options {
    double density;  /* kg/m^3, > 0; default 1000 (water) */
    double mass;     /* kg; when > 0 it overrides density (density = mass / volume); default 0 */
    bool force_hull; /* use the convex hull even for a closed mesh; default false */
} hands_mass_options;

hands_mass_options hands_mass_options_defaults(void);

#define HANDS_MASS_REASON_MAX 96

/* Mass properties of a solid of uniform density. */
typedef struct hands_mass_properties {
    hands_mass_source source;
    char reason[HANDS_MASS_REASON_MAX]; /* why the convex hull was used ("the mesh is open",
                                           ...); empty when source is HANDS_MASS_SOURCE_MESH */
    double volume;             /* m^3, > 0 */
    double mass;               /* kg */
    double density;            /* kg/m^3 */
    hands_vec3 center_of_mass; /* metres, mesh frame */
    double inertia[3][3];      /* kg m^2, about the centre of mass, mesh axes; symmetric:
                                  [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]] with the
                                  products of inertia signed as Ixy = -integral(x y dm) */
} hands_mass_properties;

/* Volume, centre of mass and inertia tensor. A watertight, consistently wound mesh is
 * integrated exactly (divergence theorem; wound inward throughout is fine too); any other
 * mesh, or a closed one whose integrals no solid can have (it passes through itself), is
 * replaced by its convex hull (qhull), and out->source and out->reason say so. Fails with
 * HANDS_ERR_BAD_MESH when the solid has no volume (flat or empty mesh),
 * HANDS_ERR_INVALID_ARGUMENT on a bad density or mass. opts NULL means the defaults. */
hands_status hands_mesh_mass_properties(const hands_mesh *mesh, const hands_mass_options *opts,
                                        hands_mass_properties *out, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif
