/* Import from files and memory: units, up axis, welding, degenerate triangles, parts,
 * warnings, and every kind of bad input failing with a message naming the file. */
#include "testutil.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hands/mesh.h"

static char dir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "%s", test_temp_dir());
    return 0;
}

static const char *write_file(const char *name, const char *text, size_t n)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(text, 1, n, f);
    fclose(f);
    return path;
}

static const char *write_text(const char *name, const char *text) { return write_file(name, text, strlen(text)); }

/* An axis-aligned box [0,a] x [0,b] x [0,c] as OBJ quads (8 shared vertices), outward. */
static const char *box_obj(double a, double b, double c, int inward)
{
    static char text[1024];
    int n = 0;
    for (int i = 0; i < 8; i++)
        n += snprintf(text + n, sizeof text - (size_t)n, "v %g %g %g\n", (i >> 2 & 1) * a, (i >> 1 & 1) * b, (i & 1) * c);
    static const int q[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (int f = 0; f < 6; f++)
        n += inward ? snprintf(text + n, sizeof text - (size_t)n, "f %d %d %d %d\n", q[f][3] + 1, q[f][2] + 1, q[f][1] + 1, q[f][0] + 1)
                    : snprintf(text + n, sizeof text - (size_t)n, "f %d %d %d %d\n", q[f][0] + 1, q[f][1] + 1, q[f][2] + 1, q[f][3] + 1);
    return text;
}

static hands_mesh *import_ok(const char *path, const hands_import_options *o, hands_import_report *r)
{
    hands_mesh *m;
    hands_error e;
    if (hands_mesh_import(path, o, &m, r, &e) != HANDS_OK)
        fail_msg("import of %s failed: %s", path, e.message);
    return m;
}

static int has_warning(const hands_import_report *r, const char *text)
{
    for (int i = 0; i < r->warning_count; i++)
        if (strstr(r->warnings[i], text))
            return 1;
    return 0;
}

static void test_box_units_and_up_axis(void **state)
{
    (void)state;
    const char *path = write_text("box.obj", box_obj(30, 20, 10, 0));
    hands_import_options o = hands_import_options_defaults();
    o.units = HANDS_UNIT_MM;
    hands_import_report r;
    hands_mesh *m = import_ok(path, &o, &r);
    hands_vec3 lo, hi;
    hands_mesh_bounds(m, &lo, &hi);
    assert_near(hi.x - lo.x, 0.030, 1e-9);
    assert_near(hi.y - lo.y, 0.020, 1e-9);
    assert_near(hi.z - lo.z, 0.010, 1e-9);
    assert_int_equal(m->vertex_count, 8);
    assert_int_equal(m->triangle_count, 12);
    assert_int_equal(r.triangles, 12);
    assert_true(r.watertight);
    assert_int_equal(r.open_edges + r.nonmanifold_edges + r.degenerate_triangles + r.flipped_triangles, 0);
    assert_near(r.size, 0.030, 1e-9);
    assert_int_equal(r.warning_count, 0);
    hands_mesh_destroy(m);
    /* Y up in inches, doubled: file y becomes z, file z becomes -y */
    o.units = HANDS_UNIT_IN;
    o.up = HANDS_UP_Y;
    o.scale = 2;
    m = import_ok(path, &o, &r);
    hands_mesh_bounds(m, &lo, &hi);
    assert_near(hi.x, 30 * 0.0254 * 2, 1e-9);
    assert_near(hi.z, 20 * 0.0254 * 2, 1e-9);
    assert_near(lo.y, -10 * 0.0254 * 2, 1e-9);
    assert_near(hi.y, 0, 1e-12);
    hands_mass_properties mp;
    assert_int_equal(hands_mesh_mass_properties(m, NULL, &mp, NULL), HANDS_OK);
    assert_true(mp.volume > 0); /* a proper rotation keeps the outside outside */
    hands_mesh_destroy(m);
}

static void test_weld_and_seams(void **state)
{
    (void)state;
    /* every face of a unit cube with its own four corners, some off by 1e-9 m: one solid */
    char text[2048];
    int n = 0;
    static const int q[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (int f = 0; f < 6; f++)
        for (int k = 0; k < 4; k++) {
            int i = q[f][k];
            n += snprintf(text + n, sizeof text - (size_t)n, "v %.12f %d %d\n", (i >> 2 & 1) + (f % 2) * 1e-9, i >> 1 & 1, i & 1);
        }
    for (int f = 0; f < 6; f++)
        n += snprintf(text + n, sizeof text - (size_t)n, "f %d %d %d %d\n", 4 * f + 1, 4 * f + 2, 4 * f + 3, 4 * f + 4);
    hands_import_report r;
    hands_mesh *m = import_ok(write_text("seams.obj", text), NULL, &r);
    assert_int_equal(m->vertex_count, 8);
    assert_true(r.input_vertices >= 24);
    assert_true(r.watertight);
    hands_mesh_destroy(m);
    /* with no welding tolerance the 1e-9 offsets stay apart: open edges */
    hands_import_options o = hands_import_options_defaults();
    o.weld_tolerance = 0;
    m = import_ok(write_text("seams.obj", text), &o, &r);
    assert_true(m->vertex_count > 8);
    assert_false(r.watertight);
    assert_true(r.open_edges > 0);
    assert_true(has_warning(&r, "not watertight"));
    hands_mesh_destroy(m);
}

static void test_degenerate_flipped_parts(void **state)
{
    (void)state;
    char text[2048];
    snprintf(text, sizeof text, "o first\n%s" "f 1 1 2\nf 1 5 9\nv 0.5 0 0\no second\nv 5 5 5\nv 6 5 5\nv 5 6 5\nv 5 5 6\n"
             "f 10 12 11\nf 10 11 13\nf 10 13 12\nf 11 12 13\n", box_obj(1, 1, 1, 1));
    hands_import_report r;
    hands_mesh *m = import_ok(write_text("parts.obj", text), NULL, &r);
    /* 12 box triangles (wound inward: reversed) + 2 degenerate + 4 of a tetrahedron */
    assert_int_equal(r.input_triangles, 18);
    assert_int_equal(r.degenerate_triangles, 2);
    assert_int_equal(m->triangle_count, 16);
    assert_int_equal(r.flipped_triangles, 12);
    assert_true(has_warning(&r, "dropped 2 degenerate"));
    assert_true(has_warning(&r, "reversed 12 triangles"));
    assert_int_equal(m->part_count, 2);
    assert_string_equal(m->parts[0].name, "first");
    assert_int_equal(m->parts[0].triangle_count, 12);
    assert_string_equal(m->parts[1].name, "second");
    assert_int_equal(m->parts[1].first_triangle, 12);
    assert_int_equal(m->parts[1].triangle_count, 4);
    assert_true(r.watertight);
    hands_mass_properties mp;
    assert_int_equal(hands_mesh_mass_properties(m, NULL, &mp, NULL), HANDS_OK);
    assert_near(mp.volume, 1 + 1.0 / 6, 1e-12);
    hands_mesh_destroy(m);
}

static void test_size_warnings(void **state)
{
    (void)state;
    char path[600]; /* a 3 cm box */
    snprintf(path, sizeof path, "%s", write_text("small.obj", box_obj(3, 2, 1, 0)));
    hands_import_options o = hands_import_options_defaults();
    o.units = HANDS_UNIT_MM;
    hands_import_report r;
    hands_mesh *m = import_ok(path, &o, &r);
    assert_true(has_warning(&r, "mesh is 3 mm across: is it in cm? try --units cm"));
    hands_mesh_destroy(m);
    m = import_ok(write_text("big.obj", box_obj(719, 300, 200, 0)), NULL, &r);
    assert_true(has_warning(&r, "mesh is 719 m across: is it in mm? try --units mm"));
    hands_mesh_destroy(m);
    o.units = HANDS_UNIT_CM;
    m = import_ok(path, &o, &r);
    assert_int_equal(r.warning_count, 0);
    hands_mesh_destroy(m);
}

static void test_memory_import(void **state)
{
    (void)state;
    const char *text = box_obj(0.1, 0.1, 0.1, 0);
    hands_mesh *m;
    hands_import_report r;
    hands_error e;
    assert_int_equal(hands_mesh_import_memory(text, strlen(text), "obj", "box", NULL, &m, &r, &e), HANDS_OK);
    assert_int_equal(m->triangle_count, 12);
    hands_mesh_destroy(m);
    assert_int_equal(hands_mesh_import_memory(text, strlen(text), NULL, NULL, NULL, &m, NULL, &e), HANDS_OK);
    hands_mesh_destroy(m);
    /* a binary glTF without a hint: recognised by its magic */
    char *glb;
    size_t glb_size;
    if (hands_file_read("/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 1 << 24, &glb,
                        &glb_size, NULL) == HANDS_OK) {
        assert_int_equal(hands_mesh_import_memory(glb, glb_size, NULL, "glb", NULL, &m, &r, &e), HANDS_OK);
        assert_int_equal(m->vertex_count, 8);
        hands_mesh_destroy(m);
        free(glb);
    }
    assert_int_equal(hands_mesh_import_memory("v 1 2", 5, "obj", "tiny", NULL, &m, &r, &e), HANDS_ERR_PARSE);
    assert_null(m);
    assert_true(!strncmp(e.message, "tiny: ", 6));
    assert_int_equal(hands_mesh_import_memory(text, 0, "obj", "z", NULL, &m, &r, &e), HANDS_ERR_IO);
    assert_int_equal(hands_mesh_import_memory(text, strlen(text), "../obj", "z", NULL, &m, &r, &e),
                     HANDS_ERR_INVALID_ARGUMENT);
}

static void test_strictness(void **state)
{
    (void)state;
    /* assimp drops an empty face line with an error in its log: strict fails, lenient warns */
    char text[1024];
    snprintf(text, sizeof text, "%sf\n", box_obj(0.1, 0.1, 0.1, 0));
    const char *path = write_text("empty_face.obj", text);
    hands_mesh *m;
    hands_import_report r;
    hands_error e;
    assert_int_equal(hands_mesh_import(path, NULL, &m, &r, &e), HANDS_ERR_PARSE);
    assert_non_null(strstr(e.message, "Ignoring empty face"));
    hands_import_options o = hands_import_options_defaults();
    o.strict = false;
    m = import_ok(path, &o, &r);
    assert_true(has_warning(&r, "importer: Obj: Ignoring empty face"));
    hands_mesh_destroy(m);
}

static void expect_failure(const char *path, const hands_import_options *o, hands_status code, const char *text)
{
    hands_mesh *m = (hands_mesh *)&m;
    hands_import_report r;
    hands_error e;
    hands_status st = hands_mesh_import(path, o, &m, &r, &e);
    if (st != code || !strstr(e.message, text) || strncmp(e.message, path, strlen(path)) != 0)
        fail_msg("%s: got %s '%s', wanted %s '%s'", path, hands_status_name(st), e.message, hands_status_name(code), text);
    assert_null(m);
}

static void test_bad_input(void **state)
{
    (void)state;
    char missing[600];
    snprintf(missing, sizeof missing, "%s/missing.obj", dir);
    expect_failure(missing, NULL, HANDS_ERR_IO, "cannot open");
    expect_failure(dir, NULL, HANDS_ERR_IO, "not a regular file");
    expect_failure(write_text("empty.stl", ""), NULL, HANDS_ERR_IO, "empty");
    expect_failure(write_text("nan.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n"), NULL, HANDS_ERR_BAD_MESH,
                   "non-finite");
    expect_failure(write_text("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n"), NULL, HANDS_ERR_BAD_MESH,
                   "non-finite");
    expect_failure(write_text("oob.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), NULL, HANDS_ERR_PARSE, "out of range");
    expect_failure(write_text("points.obj", "v 0 0 0\nv 1 0 0\np 1 2\n"), NULL, HANDS_ERR_BAD_MESH, "point cloud");
    expect_failure(write_text("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n"), NULL, HANDS_ERR_BAD_MESH, "lines");
    expect_failure(write_text("text.txt", "hello, I am not a mesh\n"), NULL, HANDS_ERR_PARSE, "not a mesh file");
    expect_failure(write_text("flat.obj", "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n"), NULL, HANDS_ERR_BAD_MESH,
                   "collapse to one point");
    expect_failure(write_text("zero.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"), NULL, HANDS_ERR_BAD_MESH,
                   "zero area");
    char stl[184] = {0};
    stl[80] = (char)0xe8;
    stl[81] = 3;
    memset(stl + 84, 1, 100);
    expect_failure(write_file("truncated.stl", stl, sizeof stl), NULL, HANDS_ERR_PARSE, "truncated");
    hands_import_options o = hands_import_options_defaults();
    o.max_triangles = 11;
    expect_failure(write_text("box.obj", box_obj(1, 1, 1, 0)), &o, HANDS_ERR_LIMIT, "limit of 11");
    o = hands_import_options_defaults();
    o.scale = 0;
    expect_failure(write_text("box.obj", box_obj(1, 1, 1, 0)), &o, HANDS_ERR_INVALID_ARGUMENT, "scale");
    o = hands_import_options_defaults();
    o.units = (hands_length_unit)42;
    expect_failure(write_text("box.obj", box_obj(1, 1, 1, 0)), &o, HANDS_ERR_INVALID_ARGUMENT, "unit");
    o = hands_import_options_defaults();
    o.weld_tolerance = -1;
    expect_failure(write_text("box.obj", box_obj(1, 1, 1, 0)), &o, HANDS_ERR_INVALID_ARGUMENT, "weld");
    hands_mesh *m;
    assert_int_equal(hands_mesh_import(NULL, NULL, &m, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
}

/* Imports from several threads at once: each gets its own, correct result and its own
 * warnings (assimp's log is captured under a lock). */
static void *import_many(void *arg)
{
    const char *path = arg;
    for (int i = 0; i < 10; i++) {
        hands_mesh *m;
        hands_import_report r;
        if (hands_mesh_import(path, NULL, &m, &r, NULL) != HANDS_OK)
            return (void *)1;
        int bad = m->triangle_count != 12 || m->vertex_count != 8 || r.warning_count != 1 ||
                  !strstr(r.warnings[0], "across");
        hands_mesh_destroy(m);
        if (bad)
            return (void *)1;
    }
    return NULL;
}

static void test_threads(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s", write_text("threads.obj", box_obj(3, 2, 1, 0))); /* 3 m: one warning */
    pthread_t t[4];
    for (int i = 0; i < 4; i++)
        assert_int_equal(pthread_create(&t[i], NULL, import_many, path), 0);
    for (int i = 0; i < 4; i++) {
        void *res;
        pthread_join(t[i], &res);
        assert_null(res);
    }
}

/* An OFF file longer than the part of a file the header checks usually see: its face lines
 * (beyond the first 64 KiB) are checked all the same. */
static void test_long_off(void **state)
{
    (void)state;
    enum { PAD = 20000 };
    size_t cap = 64 + 16 * (PAD + 16);
    char *text = malloc(cap);
    int n = snprintf(text, cap, "OFF\n%d 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n", PAD + 4);
    for (int i = 0; i < PAD; i++)
        n += snprintf(text + n, cap - (size_t)n, "0.5 0.5 0.5\n");
    int faces = n;
    n += snprintf(text + n, cap - (size_t)n, "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    hands_import_report r;
    hands_mesh *m = import_ok(write_text("long.off", text), NULL, &r);
    assert_int_equal(m->triangle_count, 4);
    hands_mesh_destroy(m);
    snprintf(text + faces, cap - (size_t)faces, "3 0 2 1\nv 0 1 3\n3 0 3 2\n3 1 2 3\n");
    expect_failure(write_text("long.off", text), NULL, HANDS_ERR_PARSE, "malformed OFF");
    free(text);
}

static void test_units(void **state)
{
    (void)state;
    hands_length_unit u;
    assert_int_equal(hands_length_unit_parse("cm", &u, NULL), HANDS_OK);
    assert_int_equal(u, HANDS_UNIT_CM);
    assert_near(hands_length_unit_metres(u), 0.01, 0);
    assert_near(hands_length_unit_metres(HANDS_UNIT_IN), 0.0254, 0);
    assert_string_equal(hands_length_unit_name(HANDS_UNIT_MM), "mm");
    hands_error e;
    assert_int_equal(hands_length_unit_parse("furlong", &u, &e), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(e.message, "furlong"));
    hands_import_options o = hands_import_options_defaults();
    assert_int_equal(o.max_triangles, 5000000);
    assert_near(o.weld_tolerance, 1e-6, 0);
    assert_true(o.strict);
}

/* The formats the importer takes, by file name. */
static void test_format_supported(void **state)
{
    (void)state;
    const char *yes[] = {"mug.obj", "/a/b/part.STL", "x.ply", "model.off", "scene.glb", "a.b.gltf", "y.dae", "z.fbx"};
    const char *no[] = {"report.json", "notes.txt", "README", "image.png", ".obj", "dir.obj/", "x.", "/a.obj/b", ""};
    for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++)
        assert_true(hands_mesh_format_supported(yes[i]));
    for (size_t i = 0; i < sizeof no / sizeof no[0]; i++)
        assert_false(hands_mesh_format_supported(no[i]));
    assert_false(hands_mesh_format_supported(NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_box_units_and_up_axis),
        cmocka_unit_test(test_weld_and_seams),
        cmocka_unit_test(test_degenerate_flipped_parts),
        cmocka_unit_test(test_size_warnings),
        cmocka_unit_test(test_memory_import),
        cmocka_unit_test(test_strictness),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_threads),
        cmocka_unit_test(test_long_off),
        cmocka_unit_test(test_units),
        cmocka_unit_test(test_format_supported),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
