/* hands mesh-info: import a mesh file and report its geometry, topology and mass properties,
 * and with --index the spatial index the queries use. */
#define _POSIX_C_SOURCE 200809L
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"

typedef struct args {
    const char *file;
    hands_import_options import;
    hands_mass_options mass;
    bool json;
    bool index;
} args;

/* The BVH of the mesh and how long its build took. */
typedef struct index_report {
    hands_bvh_info info;
    double build_ms;
} index_report;

/* Returns -1 to go on, otherwise the exit code. */
static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    a->import = hands_import_options_defaults();
    a->mass = hands_mass_options_defaults();
    hands_scene_object obj;
    hands_scene_object_defaults(&obj);
    bool have_density = false;
    cli_group object = cli_object_options(&obj);
    const cli_option options[] = {
        {.kind = CLI_GROUP, .group = object.options},
        {"--density D", CLI_DOUBLE, CLI_DEST(a->mass.density), "the material's density (kg/m^3; default 1000)",
         CLI_POSITIVE, .seen = &have_density},
        {"--mass M", CLI_DOUBLE, CLI_DEST(a->mass.mass), "the object's mass (kg), instead of a density", CLI_POSITIVE},
        {"--max-triangles N", CLI_INT, CLI_DEST(a->import.max_triangles), "refuse more triangles", CLI_AT_LEAST(1)},
        {"--index", CLI_FLAG, CLI_DEST(a->index), "also build the query BVH: its size and build time"},
        CLI_JSON_OPTION(a->json),
        {NULL}};
    const cli_command cmd = {"mesh-info", "FILE", cli_about("mesh-info"), .options = options, .words = &a->file,
                             .max_words = 1};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    if (!a->file)
        return cli_usage(&cmd, "no FILE given");
    if (have_density && a->mass.mass > 0)
        return cli_usage(&cmd, "give --density or --mass, not both");
    a->import.units = obj.units;
    a->import.up = obj.y_up ? HANDS_UP_Y : HANDS_UP_Z;
    a->import.scale = obj.scale;
    return -1;
}

static cJSON *json_inertia(const double in[3][3])
{
    cJSON *rows = cJSON_CreateArray();
    for (int i = 0; i < 3; i++)
        cJSON_AddItemToArray(rows, cli_json_doubles(in[i], 3));
    return rows;
}

static cJSON *json_index(const index_report *x)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "kind", "bvh4");
    cJSON_AddNumberToObject(o, "build_ms", x->build_ms);
    cJSON_AddNumberToObject(o, "bytes", (double)x->info.bytes);
    cJSON_AddNumberToObject(o, "bytes_per_triangle", (double)x->info.bytes / x->info.triangle_count);
    cJSON_AddNumberToObject(o, "nodes", x->info.node_count);
    cJSON_AddNumberToObject(o, "leaves", x->info.leaf_count);
    cJSON_AddNumberToObject(o, "depth", x->info.depth);
    cJSON_AddBoolToObject(o, "solid", x->info.solid);
    if (x->info.solid)
        cJSON_AddNumberToObject(o, "volume", x->info.volume < 0 ? -x->info.volume : x->info.volume);
    return o;
}

static void print_json(const args *a, const hands_mesh *m, const hands_import_report *r,
                       const hands_mass_properties *mp, const index_report *x)
{
    hands_vec3 lo, hi;
    hands_mesh_bounds(m, &lo, &hi);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "file", a->file);
    cJSON_AddStringToObject(o, "units", hands_length_unit_name(a->import.units));
    cJSON_AddNumberToObject(o, "scale", a->import.scale);
    cJSON_AddStringToObject(o, "up", a->import.up == HANDS_UP_Y ? "y" : "z");
    cJSON_AddNumberToObject(o, "vertices", m->vertex_count);
    cJSON_AddNumberToObject(o, "triangles", m->triangle_count);
    cJSON_AddNumberToObject(o, "input_vertices", r->input_vertices);
    cJSON_AddNumberToObject(o, "input_triangles", r->input_triangles);
    cJSON_AddItemToObject(o, "bounds_min", cli_json_vec3(lo));
    cJSON_AddItemToObject(o, "bounds_max", cli_json_vec3(hi));
    cJSON_AddBoolToObject(o, "watertight", r->watertight);
    cJSON_AddNumberToObject(o, "open_edges", r->open_edges);
    cJSON_AddNumberToObject(o, "nonmanifold_edges", r->nonmanifold_edges);
    cJSON_AddNumberToObject(o, "degenerate_triangles", r->degenerate_triangles);
    cJSON_AddNumberToObject(o, "flipped_triangles", r->flipped_triangles);
    cJSON_AddNumberToObject(o, "weld_distance", r->weld_distance);
    cJSON *parts = cJSON_AddArrayToObject(o, "parts");
    for (int i = 0; i < m->part_count; i++) {
        cJSON *p = cJSON_CreateObject();
        cJSON_AddStringToObject(p, "name", m->parts[i].name);
        cJSON_AddNumberToObject(p, "triangles", m->parts[i].triangle_count);
        cJSON_AddItemToArray(parts, p);
    }
    cJSON_AddNumberToObject(o, "volume", mp->volume);
    cJSON_AddNumberToObject(o, "mass", mp->mass);
    cJSON_AddNumberToObject(o, "density", mp->density);
    cJSON_AddStringToObject(o, "mass_source", hands_mass_source_name(mp->source));
    cJSON_AddStringToObject(o, "mass_source_reason", mp->reason);
    cJSON_AddItemToObject(o, "center_of_mass", cli_json_vec3(mp->center_of_mass));
    cJSON_AddItemToObject(o, "inertia", json_inertia(mp->inertia));
    if (x)
        cJSON_AddItemToObject(o, "index", json_index(x));
    cJSON *w = cJSON_AddArrayToObject(o, "warnings");
    for (int i = 0; i < r->warning_count; i++)
        cJSON_AddItemToArray(w, cJSON_CreateString(r->warnings[i]));
    if (mp->source == HANDS_MASS_SOURCE_CONVEX_HULL) {
        char note[160];
        snprintf(note, sizeof note, "mass properties are those of the convex hull: %s", mp->reason);
        cJSON_AddItemToArray(w, cJSON_CreateString(note));
    }
    if (r->warnings_dropped) {
        char more[64];
        snprintf(more, sizeof more, "%d more warnings not shown", r->warnings_dropped);
        cJSON_AddItemToArray(w, cJSON_CreateString(more));
    }
    cli_print_json(o);
}

static void print_text(const args *a, const hands_mesh *m, const hands_import_report *r,
                       const hands_mass_properties *mp, const index_report *x)
{
    hands_vec3 lo, hi;
    hands_mesh_bounds(m, &lo, &hi);
    printf("file          %s (units %s, scale %g, %s up)\n", a->file, hands_length_unit_name(a->import.units),
           a->import.scale, a->import.up == HANDS_UP_Y ? "Y" : "Z");
    printf("vertices      %d (%d before welding)\n", m->vertex_count, r->input_vertices);
    printf("triangles     %d (%d degenerate dropped)\n", m->triangle_count, r->degenerate_triangles);
    printf("bounds        [%.6g %.6g %.6g] .. [%.6g %.6g %.6g] m\n", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    printf("size          %.6g x %.6g x %.6g m\n", hi.x - lo.x, hi.y - lo.y, hi.z - lo.z);
    printf("watertight    %s (%d open, %d non-manifold edges)\n", r->watertight ? "yes" : "no", r->open_edges,
           r->nonmanifold_edges);
    printf("parts         %d\n", m->part_count);
    for (int i = 0; i < m->part_count && i < 20; i++)
        printf("  %-30s %d triangles\n", m->parts[i].name, m->parts[i].triangle_count);
    if (mp->source == HANDS_MASS_SOURCE_MESH)
        printf("volume        %.6g m^3 (of the closed mesh)\n", mp->volume);
    else
        printf("volume        %.6g m^3 (of the convex hull: %s)\n", mp->volume, mp->reason);
    printf("mass          %.6g kg (density %.6g kg/m^3)\n", mp->mass, mp->density);
    printf("centre        %.6g %.6g %.6g m\n", mp->center_of_mass.x, mp->center_of_mass.y,
           mp->center_of_mass.z);
    for (int i = 0; i < 3; i++)
        printf("%s%12.6g %12.6g %12.6g%s\n", i ? "              " : "inertia       ", mp->inertia[i][0],
               mp->inertia[i][1], mp->inertia[i][2], i == 2 ? " kg m^2 (about the centre)" : "");
    if (x)
        printf("index         4-wide BVH, %d nodes, %d leaves, depth %d, %.3g MB (%.0f B per triangle), "
               "built in %.3g ms; %s\n",
               x->info.node_count, x->info.leaf_count, x->info.depth, x->info.bytes / 1e6,
               (double)x->info.bytes / x->info.triangle_count, x->build_ms,
               x->info.solid ? "bounds a solid" : "an open surface (no inside)");
    for (int i = 0; i < r->warning_count; i++)
        printf("warning       %s\n", r->warnings[i]);
}

int cli_cmd_mesh_info(int argc, char **argv)
{
    args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    hands_mesh *mesh;
    hands_import_report report;
    hands_error err;
    if (hands_mesh_import(a.file, &a.import, &mesh, &report, &err) != HANDS_OK)
        return cli_fail(&err);
    hands_mass_properties mp;
    if (hands_mesh_mass_properties(mesh, &a.mass, &mp, &err) != HANDS_OK) {
        fprintf(stderr, "hands: %s: %s\n", a.file, err.message);
        hands_mesh_destroy(mesh);
        return CLI_EXIT_FAIL;
    }
    index_report x;
    if (a.index) {
        struct timespec t0, t1;
        hands_bvh *bvh = NULL;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        if (hands_bvh_build(mesh, NULL, &bvh, &err) != HANDS_OK) {
            fprintf(stderr, "hands: %s: %s\n", a.file, err.message);
            hands_mesh_destroy(mesh);
            return CLI_EXIT_FAIL;
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        x.build_ms = 1e3 * (double)(t1.tv_sec - t0.tv_sec) + 1e-6 * (double)(t1.tv_nsec - t0.tv_nsec);
        hands_bvh_get_info(bvh, &x.info);
        hands_bvh_destroy(bvh);
    }
    if (a.json)
        print_json(&a, mesh, &report, &mp, a.index ? &x : NULL);
    else
        print_text(&a, mesh, &report, &mp, a.index ? &x : NULL);
    hands_mesh_destroy(mesh);
    return CLI_EXIT_OK;
}
