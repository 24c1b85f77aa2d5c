#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "core/vecmath.h"
#include "geom/voxel.h"
#include "hands/primitive.h"

static hands_mesh *prim_mesh(hands_primitive_type t, double a, double b, double c, xform pose, int segments)
{
    hands_primitive p = {t, {a, b, c}, pose};
    hands_mesh *m = NULL;
    assert_int_equal(hands_primitive_mesh(&p, segments, &m, NULL), HANDS_OK);
    return m;
}

/* The same triangles with every corner its own vertex (a "triangle soup", like unwelded seams). */
static hands_mesh *soup(const hands_mesh *m)
{
    int nt = m->triangle_count;
    double *v = malloc(sizeof(double) * 9 * (size_t)nt);
    int *t = malloc(sizeof(int) * 3 * (size_t)nt);
    for (int i = 0; i < 3 * nt; i++) {
        memcpy(v + 3 * i, m->vertices + 3 * m->triangles[i], 3 * sizeof(double));
        t[i] = i;
    }
    hands_mesh *s = NULL;
    assert_int_equal(hands_mesh_create(3 * nt, v, nt, t, &s, NULL), HANDS_OK);
    free(v);
    free(t);
    return s;
}

/* Faces of an axis-aligned block fall on cell boundaries: every centre is half a cell from a
 * face, so the count is exact: 40 x 20 x 10 cells. */
static void test_axis_aligned_block_is_exact(void **state)
{
    (void)state;
    hands_mesh *m = prim_mesh(HANDS_PRIMITIVE_BLOCK, 0.1, 0.05, 0.025,
                              xform_make(quat_identity(), v3_make(0.0123, -0.4, 0.2)), 3);
    hands__voxels v;
    assert_int_equal(hands__voxelize(m, 0, m->triangle_count, 40, &v, NULL), HANDS_OK);
    assert_int_equal(v.solid_count, 40 * 20 * 10);
    assert_int_equal(v.odd_columns, 0);
    assert_int_equal(v.hit_columns, 40 * 20);
    assert_near(v.cell, 0.0025, 1e-15);
    /* the padding layer is empty */
    for (int c = 0; c < v.solid_count; c++) {
        int i = v.index[c] % v.n[0];
        assert_true(i >= 1 && i <= v.n[0] - 2);
    }
    hands__voxels_free(&v);
    hands_mesh_destroy(m);
}

/* A rotated cylinder: no odd column (shared edges counted once), the volume within the bound
 * of half a cell times the surface area, and a triangle soup gives the same cells. */
static void test_rotated_cylinder_volume_and_soup(void **state)
{
    (void)state;
    double r = 0.03, h = 0.08;
    int n = 48;
    xform pose = xform_make(quat_normalize(quat_make(0.9, 0.3, -0.2, 0.4)), v3_make(0.1, 0.2, 0.3));
    hands_mesh *m = prim_mesh(HANDS_PRIMITIVE_CYLINDER, r, h, 0, pose, n);
    hands__voxels v, w;
    assert_int_equal(hands__voxelize(m, 0, m->triangle_count, 64, &v, NULL), HANDS_OK);
    assert_int_equal(v.odd_columns, 0);
    double area = 0.5 * n * r * r * sin(2 * HANDS_PI / n), exact = area * h;
    double surface = 2 * area + n * 2 * r * sin(HANDS_PI / n) * h;
    double est = v.solid_count * v.cell * v.cell * v.cell;
    assert_near(est, exact, 0.5 * surface * v.cell);
    assert_true(fabs(est - exact) < 0.02 * exact); /* in practice far better than the bound */
    hands_mesh *s = soup(m);
    assert_int_equal(hands__voxelize(s, 0, s->triangle_count, 64, &w, NULL), HANDS_OK);
    assert_int_equal(w.solid_count, v.solid_count);
    assert_memory_equal(w.solid, v.solid, (size_t)v.n[0] * v.n[1] * v.n[2]);
    hands__voxels_free(&v);
    hands__voxels_free(&w);
    hands_mesh_destroy(m);
    hands_mesh_destroy(s);
}

/* Every solid centre is inside the exact torus or within one cell of its surface; the hole
 * at the centre is empty. */
static void test_torus_cells_lie_in_the_torus(void **state)
{
    (void)state;
    hands_primitive p = {HANDS_PRIMITIVE_TORUS, {0.05, 0.015, 0}, xform_make(quat_identity(), v3_make(0, 0, 0))};
    hands_mesh *m = NULL;
    assert_int_equal(hands_primitive_mesh(&p, 64, &m, NULL), HANDS_OK);
    hands__voxels v;
    assert_int_equal(hands__voxelize(m, 0, m->triangle_count, 50, &v, NULL), HANDS_OK);
    assert_int_equal(v.odd_columns, 0);
    for (int c = 0; c < v.solid_count; c++) {
        const double *q = v.centres + 3 * c;
        double tube = hypot(hypot(q[0], q[1]) - 0.05, q[2]);
        assert_true(tube <= 0.015 + 1e-12);
    }
    double exact = 2 * HANDS_PI * HANDS_PI * 0.05 * 0.015 * 0.015;
    assert_near(v.solid_count * pow(v.cell, 3), exact, 0.05 * exact);
    hands__voxels_free(&v);
    hands_mesh_destroy(m);
}

static void test_open_mesh_has_odd_columns(void **state)
{
    (void)state;
    hands_mesh *m = prim_mesh(HANDS_PRIMITIVE_SPHERE, 0.05, 0, 0, xform_make(quat_identity(), v3_make(0, 0, 0)), 24);
    m->triangle_count -= 24; /* drop the north cap fan: a hole at the top */
    hands__voxels v;
    assert_int_equal(hands__voxelize(m, 0, m->triangle_count, 32, &v, NULL), HANDS_OK);
    assert_true(v.odd_columns > 0);
    m->triangle_count += 24;
    hands__voxels_free(&v);
    hands_mesh_destroy(m);
}

/* Two cubes that overlap by half: as two sub-meshes their union, as one the even-odd rule
 * leaves the overlap out. */
static void test_overlapping_parts_join(void **state)
{
    (void)state;
    hands_mesh *a = prim_mesh(HANDS_PRIMITIVE_BLOCK, 0.04, 0.04, 0.04, xform_make(quat_identity(), v3_make(0, 0, 0)), 3);
    hands_mesh *b = prim_mesh(HANDS_PRIMITIVE_BLOCK, 0.04, 0.04, 0.04, xform_make(quat_identity(), v3_make(0.02, 0, 0)), 3);
    double v[48];
    int t[72];
    memcpy(v, a->vertices, 24 * sizeof(double));
    memcpy(v + 24, b->vertices, 24 * sizeof(double));
    for (int i = 0; i < 36; i++)
        t[i] = a->triangles[i], t[36 + i] = b->triangles[i] + 8;
    hands_mesh *m = NULL;
    assert_int_equal(hands_mesh_create(16, v, 24, t, &m, NULL), HANDS_OK);
    hands__voxels one, two;
    assert_int_equal(hands__voxelize(m, 0, 24, 30, &one, NULL), HANDS_OK);
    m->parts = realloc(m->parts, 2 * sizeof *m->parts);
    m->part_count = 2;
    m->parts[0].triangle_count = 12;
    m->parts[1] = m->parts[0];
    m->parts[1].first_triangle = 12;
    assert_int_equal(hands__voxelize(m, 0, 24, 30, &two, NULL), HANDS_OK);
    /* cells of 2 mm: the union is 30 x 20 x 20, the overlap 10 x 20 x 20 */
    assert_int_equal(two.solid_count, 30 * 20 * 20);
    assert_int_equal(one.solid_count, 20 * 20 * 20);
    hands__voxels_free(&one);
    hands__voxels_free(&two);
    hands_mesh_destroy(m);
    hands_mesh_destroy(a);
    hands_mesh_destroy(b);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    hands_mesh *m = prim_mesh(HANDS_PRIMITIVE_BLOCK, 0.1, 0.1, 0.1, xform_make(quat_identity(), v3_make(0, 0, 0)), 3);
    hands__voxels v;
    hands_error err;
    assert_int_equal(hands__voxelize(m, 0, 13, 32, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands__voxelize(m, 0, 0, 32, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands__voxelize(m, 0, 12, 2, &v, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "max_cells"));
    hands__voxels_free(&v);
    hands__voxels_free(NULL);
    hands_mesh_destroy(m);
}

/* ---- the outer envelope on hand-made grids ----
 * Each set is built cell by cell, and the envelope expected is worked out from the shape:
 * which cells a hand closing around it would take in. */

#define GN 24 /* grids of up to GN^3 cells */

typedef struct grid {
    int n[3];
    unsigned char set[GN * GN * GN], env[GN * GN * GN], want[GN * GN * GN];
} grid;

static grid g; /* large: not on the stack */

static void grid_clear(int nx, int ny, int nz)
{
    memset(&g, 0, sizeof g);
    g.n[0] = nx, g.n[1] = ny, g.n[2] = nz;
}

static int at(int i, int j, int k) { return (k * g.n[1] + j) * g.n[0] + i; }

/* Marks the cells of the box [i0, i1] x [j0, j1] x [k0, k1] in `cells` with v. */
static void box(unsigned char *cells, int i0, int i1, int j0, int j1, int k0, int k1, unsigned char v)
{
    for (int k = k0; k <= k1; k++)
        for (int j = j0; j <= j1; j++)
            for (int i = i0; i <= i1; i++)
                cells[at(i, j, k)] = v;
}

/* The envelope of g.set with the given opening share; the call allocates nothing. */
static int envelope(double open_max)
{
    int *scratch = malloc(sizeof(int) * hands__envelope_scratch(g.n)), count = 0;
    assert_non_null(scratch);
    assert_no_allocation(count = hands__envelope(g.n, g.set, open_max, g.env, scratch));
    free(scratch);
    return count;
}

/* The envelope is exactly g.want: every cell compared, and the count returned. */
static void check_envelope(double open_max)
{
    int cells = g.n[0] * g.n[1] * g.n[2], want = 0, count = envelope(open_max);
    for (int c = 0; c < cells; c++) {
        want += g.want[c] != 0;
        if ((g.env[c] != 0) != (g.want[c] != 0))
            fail_msg("cell (%d, %d, %d): envelope %d, expected %d", c % g.n[0], (c / g.n[0]) % g.n[1],
                     c / (g.n[0] * g.n[1]), g.env[c], g.want[c]);
        assert_true(g.env[c] == 0 || g.env[c] == 1);
    }
    assert_int_equal(count, want);
}

/* A box of 10 x 8 x 7 cells with walls one cell thick and no lid: the hand closes around the
 * whole box, 560 cells. The same box upside down, and on its side (open along x, then y). */
static void test_envelope_open_box_fills(void **state)
{
    (void)state;
    for (int open = 0; open < 6; open++) { /* the open face: +z, -z, +x, -x, +y, -y */
        grid_clear(14, 12, 11);
        box(g.set, 2, 11, 2, 9, 2, 8, 1);
        int a = open / 2, sgn = open % 2 ? -1 : 1;
        int lo[3] = {3, 3, 3}, hi[3] = {10, 8, 7}; /* the inside */
        if (sgn > 0)
            hi[a] += 1; /* through the wall on the + side */
        else
            lo[a] -= 1;
        box(g.set, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], 0);
        box(g.want, 2, 11, 2, 9, 2, 8, 1);
        check_envelope(0.05);
        assert_int_equal(envelope(0), 10 * 8 * 7); /* no opening tolerated: the same */
    }
}

/* A closed shell fills: a hollow box (walls 1 cell), and a hollow ball (cells with centres
 * between 4.5 and 6.5 cells of the centre), whose envelope is the whole ball. */
static void test_envelope_closed_shell_fills(void **state)
{
    (void)state;
    grid_clear(12, 12, 12);
    box(g.set, 1, 10, 1, 10, 1, 10, 1);
    box(g.set, 2, 9, 2, 9, 2, 9, 0);
    box(g.want, 1, 10, 1, 10, 1, 10, 1);
    check_envelope(0.05);
    grid_clear(18, 18, 18);
    for (int k = 0; k < 18; k++)
        for (int j = 0; j < 18; j++)
            for (int i = 0; i < 18; i++) {
                double x = i - 8.5, y = j - 8.5, z = k - 8.5, d = sqrt(x * x + y * y + z * z);
                g.set[at(i, j, k)] = d > 4.5 && d <= 6.5;
                g.want[at(i, j, k)] = d <= 6.5;
            }
    check_envelope(0.05);
}

/* Holes that go through stay empty: a square frame (a ring), a pipe open at both ends, and a
 * torus (R 7, r 3 cells, axis z) whose hole and inner grooves both stay out (a rule counting
 * 5 of the 6 axis directions would fill the grooves above and below the inner half of the
 * tube). */
static void test_envelope_ring_and_torus_hole_stay_empty(void **state)
{
    (void)state;
    grid_clear(14, 14, 6);
    box(g.set, 1, 12, 1, 12, 1, 4, 1);
    box(g.set, 4, 9, 4, 9, 1, 4, 0);
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    grid_clear(12, 12, 14); /* the pipe, along z */
    box(g.set, 1, 10, 1, 10, 1, 12, 1);
    box(g.set, 3, 8, 3, 8, 1, 12, 0);
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    grid_clear(24, 24, 10);
    int cells = 0;
    for (int k = 0; k < 10; k++)
        for (int j = 0; j < 24; j++)
            for (int i = 0; i < 24; i++) {
                double x = i - 11.5, y = j - 11.5, z = k - 4.5, rho = sqrt(x * x + y * y);
                cells += g.set[at(i, j, k)] = (rho - 7) * (rho - 7) + z * z <= 9;
            }
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    /* the same torus standing on edge (axis x): its hole is across x now */
    unsigned char flat[GN * GN * GN];
    memcpy(flat, g.set, sizeof flat);
    int nflat[3] = {24, 24, 10};
    grid_clear(10, 24, 24);
    for (int k = 0; k < 10; k++)
        for (int j = 0; j < 24; j++)
            for (int i = 0; i < 24; i++)
                g.set[at(k, j, i)] = flat[(k * nflat[1] + j) * nflat[0] + i];
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    assert_int_equal(envelope(0.05), cells);
}

/* A set without holes in any slice is its own envelope: a solid block, a ball, an L, a trough
 * open at both ends, two blocks apart, and nothing at all. */
static void test_envelope_solid_unchanged(void **state)
{
    (void)state;
    grid_clear(10, 8, 6);
    box(g.set, 1, 8, 1, 6, 1, 4, 1);
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    grid_clear(16, 16, 16);
    for (int k = 0; k < 16; k++)
        for (int j = 0; j < 16; j++)
            for (int i = 0; i < 16; i++) {
                double x = i - 7.5, y = j - 7.5, z = k - 7.5;
                g.set[at(i, j, k)] = x * x + y * y + z * z <= 36;
            }
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    grid_clear(12, 12, 5); /* an L */
    box(g.set, 1, 10, 1, 3, 1, 3, 1);
    box(g.set, 1, 3, 1, 10, 1, 3, 1);
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    grid_clear(12, 9, 8); /* a trough along x: floor and two walls */
    box(g.set, 1, 10, 1, 7, 1, 1, 1);
    box(g.set, 1, 10, 1, 1, 1, 6, 1);
    box(g.set, 1, 10, 7, 7, 1, 6, 1);
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    grid_clear(12, 5, 5); /* two blocks with a gap between them */
    box(g.set, 1, 4, 1, 3, 1, 3, 1);
    box(g.set, 7, 10, 1, 3, 1, 3, 1);
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
    grid_clear(5, 5, 5);
    check_envelope(0.05);
}

/* A small opening does not keep a cavity open, a large one does. The open box of
 * test_envelope_open_box_fills has a floor of 8 x 6 = 48 inner cells: a drain hole of one cell
 * is 1 / 48 = 2.1 % of every slice's hole, within 5 %: the inside fills, only the drain hole
 * itself stays (it sees out both ways). A hole of 2 x 2 cells is 4 / 48 = 8.3 %: the box stays
 * hollow. */
static void test_envelope_small_openings(void **state)
{
    (void)state;
    for (int size = 1; size <= 2; size++) {
        grid_clear(14, 12, 11);
        box(g.set, 2, 11, 2, 9, 2, 8, 1);
        box(g.set, 3, 10, 3, 8, 3, 8, 0);
        box(g.set, 5, 4 + size, 5, 4 + size, 2, 2, 0); /* the drain hole */
        if (size == 1) {
            box(g.want, 2, 11, 2, 9, 2, 8, 1);
            g.want[at(5, 5, 2)] = 0;
        } else {
            memcpy(g.want, g.set, sizeof g.set);
        }
        check_envelope(0.05);
        if (size == 1) { /* with no opening tolerated it stays hollow */
            memcpy(g.want, g.set, sizeof g.set);
            check_envelope(0);
        }
    }
}

/* A cup with a handle: the cup's inside fills, the handle's hole (a loop in the xz plane beside
 * the wall) stays empty: a finger goes through it. */
static void test_envelope_cup_with_handle(void **state)
{
    (void)state;
    grid_clear(20, 12, 14);
    box(g.set, 1, 10, 1, 10, 1, 12, 1); /* the cup: 10 x 10 x 12, walls and floor 1 cell */
    box(g.set, 2, 9, 2, 9, 2, 12, 0);
    box(g.set, 11, 16, 5, 6, 3, 4, 1); /* the handle: two arms and an upright, 2 cells wide */
    box(g.set, 11, 16, 5, 6, 9, 10, 1);
    box(g.set, 15, 16, 5, 6, 3, 10, 1);
    memcpy(g.want, g.set, sizeof g.set);
    box(g.want, 2, 9, 2, 9, 2, 12, 1);
    check_envelope(0.05);
    int cells = 0; /* the hole between the arms, the wall and the upright: x 11..14, z 5..8 */
    for (int k = 5; k <= 8; k++)
        for (int i = 11; i <= 14; i++)
            cells += g.env[at(i, 5, k)] + g.env[at(i, 6, k)];
    assert_int_equal(cells, 0);
}

/* A cup with a slit down one wall to the floor is open to the side: its slices across z are no
 * holes (the inside joins the outside through the slit, though the runs from most inner cells
 * along x and y meet a wall), and the other slices have none either. */
static void test_envelope_slit_cup_stays_open(void **state)
{
    (void)state;
    grid_clear(12, 12, 10);
    box(g.set, 1, 10, 1, 10, 1, 8, 1);
    box(g.set, 2, 9, 2, 9, 2, 8, 0);
    box(g.set, 10, 10, 5, 6, 2, 8, 0); /* the slit in the +x wall */
    memcpy(g.want, g.set, sizeof g.set);
    check_envelope(0.05);
}

/* A wall one cell thick that steps diagonally (a diamond |x| + |y| = 5 in every layer, over a
 * floor) still closes the cup: empty cells join through faces only. */
static void test_envelope_diagonal_wall_holds(void **state)
{
    (void)state;
    grid_clear(13, 13, 8);
    for (int k = 1; k <= 6; k++)
        for (int j = 0; j < 13; j++)
            for (int i = 0; i < 13; i++) {
                int d = abs(i - 6) + abs(j - 6);
                g.set[at(i, j, k)] = k == 1 ? d <= 5 : d == 5;
                g.want[at(i, j, k)] = d <= 5;
            }
    check_envelope(0.05);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axis_aligned_block_is_exact),
        cmocka_unit_test(test_rotated_cylinder_volume_and_soup),
        cmocka_unit_test(test_torus_cells_lie_in_the_torus),
        cmocka_unit_test(test_open_mesh_has_odd_columns),
        cmocka_unit_test(test_overlapping_parts_join),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_envelope_open_box_fills),
        cmocka_unit_test(test_envelope_closed_shell_fills),
        cmocka_unit_test(test_envelope_ring_and_torus_hole_stay_empty),
        cmocka_unit_test(test_envelope_solid_unchanged),
        cmocka_unit_test(test_envelope_small_openings),
        cmocka_unit_test(test_envelope_cup_with_handle),
        cmocka_unit_test(test_envelope_slit_cup_stays_open),
        cmocka_unit_test(test_envelope_diagonal_wall_holds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
