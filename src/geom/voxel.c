/* Solid occupancy by scanline ray parity; see voxel.h for the method. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "geom/voxel.h"

#define JITTER 1e-3 /* of a cell: rays never pass exactly through grid-aligned edges */

typedef struct pt2 {
    double x, y;
} pt2;

/* min / max of three without the NaN rules of fmin / fmax (library calls); no NaN reaches here */
static inline double min3(double a, double b, double c) { return a < b ? (a < c ? a : c) : (b < c ? b : c); }
static inline double max3(double a, double b, double c) { return a > b ? (a > c ? a : c) : (b > c ? b : c); }

static const double *vtx(const hands_mesh *m, int t, int c) { return m->vertices + 3 * m->triangles[3 * t + c]; }

/* A fixed pseudo-random offset in [-JITTER, JITTER] cells per column and axis. */
static double jitter(int i, int j, int axis)
{
    uint64_t h = (uint64_t)(uint32_t)i * 0x9E3779B97F4A7C15ull ^ (uint64_t)(uint32_t)j * 0xC2B2AE3D27D4EB4Full ^
                 (uint64_t)axis * 0x165667B19E3779F9ull;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return JITTER * (2.0 * (double)(h >> 11) / 9007199254740992.0 - 1.0);
}

static void column_xy(const hands__voxels *v, int i, int j, double *x, double *y)
{
    *x = v->origin.x + (i + 0.5 + jitter(i, j, 0)) * v->cell;
    *y = v->origin.y + (j + 0.5 + jitter(i, j, 1)) * v->cell;
}

/* Edge function of p against edge u->v, evaluated with the endpoints in a canonical order so
 * that the two triangles sharing an edge compute exactly opposite values. *sign is +1 when the
 * canonical order is u->v. */
static double edge_fn(pt2 u, pt2 w, pt2 p, int *sign)
{
    int swap = u.x > w.x || (u.x == w.x && u.y > w.y);
    pt2 a = swap ? w : u, b = swap ? u : w;
    *sign = swap ? -1 : 1;
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

/* z of the crossing of the vertical line through p with triangle t, or NAN when it misses. */
static double crossing(const hands_mesh *m, int t, pt2 p)
{
    const double *a = vtx(m, t, 0), *b = vtx(m, t, 1), *c = vtx(m, t, 2);
    pt2 A = {a[0], a[1]}, B = {b[0], b[1]}, C = {c[0], c[1]};
    double area = (B.x - A.x) * (C.y - A.y) - (B.y - A.y) * (C.x - A.x);
    if (area == 0)
        return NAN; /* vertical triangle: the ray runs along it, the neighbours count */
    int side = area > 0 ? 1 : -1, s[3];
    double f[3] = {edge_fn(B, C, p, &s[0]), edge_fn(C, A, p, &s[1]), edge_fn(A, B, p, &s[2])};
    for (int e = 0; e < 3; e++) {
        int o = side * s[e]; /* the triangle lies where o * f > 0 */
        if (o * f[e] < 0 || (f[e] == 0 && o < 0))
            return NAN;
    }
    /* barycentric weights in the triangle's own winding */
    double wa = s[0] * f[0], wb = s[1] * f[1], wc = s[2] * f[2];
    return (wa * a[2] + wb * b[2] + wc * c[2]) / (wa + wb + wc);
}

static void insertion_sort(double *z, int n)
{
    for (int i = 1; i < n; i++) {
        double x = z[i];
        int j = i - 1;
        while (j >= 0 && z[j] > x) {
            z[j + 1] = z[j];
            j--;
        }
        z[j + 1] = x;
    }
}

/* Column range [*lo, *hi] of the jittered column centres that may lie in [a, b] along an axis. */
static void cover(double a, double b, double origin, double cell, int n, int *lo, int *hi)
{
    double margin = 2 * JITTER;
    *lo = (int)ceil((a - origin) / cell - 0.5 - margin);
    *hi = (int)floor((b - origin) / cell - 0.5 + margin);
    if (*lo < 0)
        *lo = 0;
    if (*hi > n - 1)
        *hi = n - 1;
}

static hands_status setup_grid(const hands_mesh *m, int first, int count, int max_cells, hands__voxels *v)
{
    v3 lo = v3_make(INFINITY, INFINITY, INFINITY), hi = v3_neg(lo);
    for (int t = first; t < first + count; t++)
        for (int c = 0; c < 3; c++) {
            const double *p = vtx(m, t, c);
            lo = v3_min(lo, v3_make(p[0], p[1], p[2]));
            hi = v3_max(hi, v3_make(p[0], p[1], p[2]));
        }
    v3 ext = v3_sub(hi, lo);
    double longest = fmax(ext.x, fmax(ext.y, ext.z));
    v->cell = longest > 0 ? longest / max_cells : 1.0;
    for (int a = 0; a < 3; a++) {
        double e = v3_get(ext, a) / v->cell;
        v->n[a] = (int)ceil(e - 1e-9) + 2;
        if (v->n[a] < 3)
            v->n[a] = 3;
    }
    v->origin = v3_make(lo.x - v->cell, lo.y - v->cell, lo.z - v->cell);
    size_t cells = (size_t)v->n[0] * (size_t)v->n[1] * (size_t)v->n[2];
    v->solid = calloc(cells, 1);
    return v->solid ? HANDS_OK : HANDS_ERR_NO_MEMORY;
}

/* Buckets: start[c]..start[c+1] in list are the triangles over column c. */
static hands_status bucket(const hands_mesh *m, int first, int count, const hands__voxels *v, int **start_out,
                           int **list_out)
{
    int ncol = v->n[0] * v->n[1];
    int *start = calloc((size_t)ncol + 1, sizeof *start);
    if (!start)
        return HANDS_ERR_NO_MEMORY;
    for (int pass = 0; pass < 2; pass++) {
        int *fill = NULL;
        if (pass == 1) {
            for (int c = 0; c < ncol; c++)
                start[c + 1] += start[c];
            *list_out = malloc(sizeof(int) * (size_t)(start[ncol] ? start[ncol] : 1));
            fill = calloc((size_t)ncol, sizeof *fill);
            if (!*list_out || !fill) {
                free(fill);
                free(start);
                return HANDS_ERR_NO_MEMORY;
            }
        }
        for (int t = first; t < first + count; t++) {
            const double *a = vtx(m, t, 0), *b = vtx(m, t, 1), *c = vtx(m, t, 2);
            int i0, i1, j0, j1;
            cover(min3(a[0], b[0], c[0]), max3(a[0], b[0], c[0]), v->origin.x, v->cell, v->n[0], &i0, &i1);
            cover(min3(a[1], b[1], c[1]), max3(a[1], b[1], c[1]), v->origin.y, v->cell, v->n[1], &j0, &j1);
            for (int j = j0; j <= j1; j++)
                for (int i = i0; i <= i1; i++) {
                    int col = j * v->n[0] + i;
                    if (pass == 0)
                        start[col + 1]++;
                    else
                        (*list_out)[start[col] + fill[col]++] = t;
                }
        }
        free(fill);
    }
    *start_out = start;
    return HANDS_OK;
}

/* Marks the solid cells of every column; counts odd and hit columns. */
static hands_status fill_columns(const hands_mesh *m, const int *start, const int *list, hands__voxels *v)
{
    int ncol = v->n[0] * v->n[1], widest = 1;
    for (int c = 0; c < ncol; c++)
        if (start[c + 1] - start[c] > widest)
            widest = start[c + 1] - start[c];
    double *z = malloc(sizeof(double) * (size_t)widest);
    if (!z)
        return HANDS_ERR_NO_MEMORY;
    for (int j = 0; j < v->n[1]; j++)
        for (int i = 0; i < v->n[0]; i++) {
            int col = j * v->n[0] + i, nz = 0;
            pt2 p;
            column_xy(v, i, j, &p.x, &p.y);
            for (int s = start[col]; s < start[col + 1]; s++) {
                double zc = crossing(m, list[s], p);
                if (!isnan(zc))
                    z[nz++] = zc;
            }
            if (!nz)
                continue;
            v->hit_columns++;
            v->odd_columns += nz & 1;
            insertion_sort(z, nz);
            for (int q = 0; q + 1 < nz; q += 2) {
                int k0 = (int)ceil((z[q] - v->origin.z) / v->cell - 0.5);
                int k1 = (int)floor((z[q + 1] - v->origin.z) / v->cell - 0.5);
                for (int k = k0 < 0 ? 0 : k0; k <= k1 && k < v->n[2]; k++)
                    v->solid[hands__voxel_index(v, i, j, k)] = 1;
            }
        }
    free(z);
    return HANDS_OK;
}

static hands_status list_solid(hands__voxels *v)
{
    int cells = v->n[0] * v->n[1] * v->n[2], n = 0;
    for (int c = 0; c < cells; c++)
        n += v->solid[c];
    v->solid_count = n;
    v->centres = malloc(sizeof(double) * 3 * (size_t)(n ? n : 1));
    v->index = malloc(sizeof(int) * (size_t)(n ? n : 1));
    if (!v->centres || !v->index)
        return HANDS_ERR_NO_MEMORY;
    n = 0;
    for (int k = 0; k < v->n[2]; k++)
        for (int j = 0; j < v->n[1]; j++)
            for (int i = 0; i < v->n[0]; i++) {
                int c = hands__voxel_index(v, i, j, k);
                if (!v->solid[c])
                    continue;
                v->index[n] = c;
                v->centres[3 * n] = v->origin.x + (i + 0.5) * v->cell;
                v->centres[3 * n + 1] = v->origin.y + (j + 0.5) * v->cell;
                v->centres[3 * n + 2] = v->origin.z + (k + 0.5) * v->cell;
                n++;
            }
    return HANDS_OK;
}

hands_status hands__voxelize(const hands_mesh *mesh, int first, int count, int max_cells, hands__voxels *out,
                             hands_error *err)
{
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "voxelize: out is NULL");
    memset(out, 0, sizeof *out);
    if (!mesh || first < 0 || count <= 0 || first + count > mesh->triangle_count)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "voxelize: no triangles in range [%d, %d)", first,
                           first + count);
    if (max_cells < 4 || max_cells > 1024)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "voxelize: max_cells must be in [4, 1024], got %d",
                           max_cells);
    hands_status st = setup_grid(mesh, first, count, max_cells, out);
    /* each sub-mesh on its own, so that interpenetrating parts give their union, not the
     * even-odd difference of their shells */
    int nparts = mesh->part_count > 0 && mesh->parts ? mesh->part_count : 1;
    for (int p = 0; p < nparts && st == HANDS_OK; p++) {
        int a = nparts > 1 ? mesh->parts[p].first_triangle : first;
        int b = nparts > 1 ? a + mesh->parts[p].triangle_count : first + count;
        a = a > first ? a : first;
        b = b < first + count ? b : first + count;
        if (a >= b)
            continue;
        int *start = NULL, *list = NULL;
        st = bucket(mesh, a, b - a, out, &start, &list);
        if (st == HANDS_OK)
            st = fill_columns(mesh, start, list, out);
        free(start);
        free(list);
    }
    if (st == HANDS_OK)
        st = list_solid(out);
    if (st != HANDS_OK)
        return hands__fail(err, st, "voxelize: out of memory for a %d x %d x %d grid", out->n[0], out->n[1], out->n[2]);
    return HANDS_OK;
}

void hands__voxels_free(hands__voxels *v)
{
    if (!v)
        return;
    free(v->solid);
    free(v->centres);
    free(v->index);
    memset(v, 0, sizeof *v);
}

/* ---- the outer envelope (see voxel.h for the rule) ----
 * Each byte of env holds, while the envelope is built: bit 0 the envelope, bits 1 + 2 d and
 * 2 + 2 d that the set has a cell below and above the cell along axis d (on its grid line),
 * bit 7 that the flood of the current axis has seen the cell. */

#define ENV_IN 1u
#define ENV_BELOW(d) (2u << (2 * (d)))
#define ENV_ABOVE(d) (4u << (2 * (d)))
#define ENV_BOTH(d) (ENV_BELOW(d) | ENV_ABOVE(d))
#define ENV_SEEN 128u

/* Whether some byte x of row[0, n) has (x & mask) == value; eight bytes at a time (SWAR: a
 * byte of x ^ value, masked, is zero exactly where it matches). */
static bool row_has(const unsigned char *row, int n, unsigned mask, unsigned value)
{
    const uint64_t ones = 0x0101010101010101ull, high = 0x8080808080808080ull;
    const uint64_t m = ones * (mask & 0xffu), v = ones * (value & 0xffu);
    int i = 0;
    for (; i + 8 <= n; i += 8) {
        uint64_t w;
        memcpy(&w, row + i, 8);
        uint64_t x = (w & m) ^ v;
        if ((x - ones) & ~x & high)
            return true;
    }
    for (; i < n; i++)
        if ((row[i] & mask) == value)
            return true;
    return false;
}

/* Whether row[0, n) is all zero, eight bytes at a time. */
static bool row_all_zero(const unsigned char *row, int n)
{
    int i = 0;
    for (; i + 8 <= n; i += 8) {
        uint64_t w;
        memcpy(&w, row + i, 8);
        if (w)
            return false;
    }
    for (; i < n; i++)
        if (row[i])
            return false;
    return true;
}

size_t hands__envelope_scratch(const int n[3])
{
    size_t s[3] = {(size_t)n[1] * (size_t)n[2], (size_t)n[0] * (size_t)n[2], (size_t)n[0] * (size_t)n[1]};
    size_t m = s[0] > s[1] ? s[0] : s[1];
    return 2 * (s[0] + s[1] + s[2]) + (m > s[2] ? m : s[2]);
}

/* The holes of the slices across axis a, filled into env. A hole's cells are enclosed along
 * both axes of the slice (a straight run to the border would join them to the outside), so
 * only such candidates are flooded; a piece of candidates that touches any other empty cell
 * lies outside. */
static void fill_slice_holes(const int n[3], const unsigned char *occ, const int lo[3], const int hi[3], int a,
                             double open_max, bool last_axis, unsigned char *env, int *queue)
{
    const int stride[3] = {1, n[0], n[0] * n[1]};
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const unsigned cand = ENV_BOTH(b) | ENV_BOTH(c);
    int flooded_lo = hi[2] + 1, flooded_hi = lo[2] - 1; /* z range of the cells flooded */
    for (int k = lo[2]; k <= hi[2]; k++) /* in memory order: each seed floods its own slice */
        for (int j = lo[1]; j <= hi[1]; j++) {
            const unsigned char *row = env + (k * n[1] + j) * n[0];
            /* a cheap look for a candidate in the row first */
            bool any = row_has(row + lo[0], hi[0] - lo[0] + 1, cand | ENV_SEEN | ENV_IN, cand);
            for (int i = lo[0]; any && i <= hi[0]; i++) {
                int c0 = (k * n[1] + j) * n[0] + i;
                if ((env[c0] & (cand | ENV_SEEN | ENV_IN)) != cand)
                    continue;
                int head = 0, tail = 0, open_below = 0, open_above = 0;
                bool leak = false;
                env[c0] |= ENV_SEEN;
                queue[tail++] = c0;
                while (head < tail) {
                    int q = queue[head++];
                    open_below += !(env[q] & ENV_BELOW(a));
                    open_above += !(env[q] & ENV_ABOVE(a));
                    /* the neighbours in the slice; a candidate's lie inside the box */
                    int nbr[4] = {q - stride[b], q + stride[b], q - stride[c], q + stride[c]};
                    for (int e = 0; e < 4; e++) {
                        int r = nbr[e];
                        if (occ[r] || (env[r] & ENV_SEEN))
                            continue;
                        if ((env[r] & cand) != cand) {
                            leak = true; /* joined to the outside; the piece is still flooded */
                            continue;
                        }
                        env[r] |= ENV_SEEN;
                        queue[tail++] = r;
                    }
                }
                int zlo = a == 2 ? k : queue[0] / stride[2], zhi = zlo;
                if (a != 2) /* the slice spans z: take the piece's own z range */
                    for (int m = 1; m < tail; m++) {
                        int z = queue[m] / stride[2];
                        zlo = z < zlo ? z : zlo, zhi = z > zhi ? z : zhi;
                    }
                flooded_lo = zlo < flooded_lo ? zlo : flooded_lo, flooded_hi = zhi > flooded_hi ? zhi : flooded_hi;
                if (leak || (open_below > open_max * tail && open_above > open_max * tail))
                    continue;
                for (int m = 0; m < tail; m++)
                    env[queue[m]] |= ENV_IN;
            }
        }
    if (last_axis)
        return; /* the final pass keeps bit 0 only */
    for (int k = flooded_lo; k <= flooded_hi; k++) /* the next axis floods afresh */
        for (int j = lo[1]; j <= hi[1]; j++) {
            unsigned char *row = env + (k * n[1] + j) * n[0];
            for (int i = lo[0]; i <= hi[0]; i++)
                row[i] &= (unsigned char)~ENV_SEEN;
        }
}

int hands__envelope(const int n[3], const unsigned char *occ, double open_max, unsigned char *env, int *scratch)
{
    int lo[3] = {n[0], n[1], n[2]}, hi[3] = {-1, -1, -1}, cells = n[0] * n[1] * n[2];
    memset(env, 0, (size_t)cells);
    for (int k = 0; k < n[2]; k++)
        for (int j = 0; j < n[1]; j++) {
            const unsigned char *row = occ + (k * n[1] + j) * n[0];
            bool any = !row_all_zero(row, n[0]);
            for (int i = 0; any && i < n[0]; i++)
                if (row[i]) {
                    lo[0] = i < lo[0] ? i : lo[0], hi[0] = i > hi[0] ? i : hi[0];
                    lo[1] = j < lo[1] ? j : lo[1], hi[1] = j > hi[1] ? j : hi[1];
                    lo[2] = k < lo[2] ? k : lo[2], hi[2] = k > hi[2] ? k : hi[2];
                }
        }
    if (hi[0] < 0)
        return 0;
    /* per grid line along x, y and z, the first and last cell of the set */
    int m0 = n[1] * n[2], m1 = n[0] * n[2], m2 = n[0] * n[1];
    int *f0 = scratch, *l0 = f0 + m0, *f1 = l0 + m0, *l1 = f1 + m1, *f2 = l1 + m1, *l2 = f2 + m2, *queue = l2 + m2;
    for (int q = 0; q < m0; q++)
        f0[q] = n[0], l0[q] = -1;
    for (int q = 0; q < m1; q++)
        f1[q] = n[1], l1[q] = -1;
    for (int q = 0; q < m2; q++)
        f2[q] = n[2], l2[q] = -1;
    for (int k = lo[2]; k <= hi[2]; k++)
        for (int j = lo[1]; j <= hi[1]; j++) {
            const unsigned char *row = occ + (k * n[1] + j) * n[0];
            for (int i = lo[0]; i <= hi[0]; i++) {
                if (!row[i])
                    continue;
                int q0 = j + k * n[1], q1 = i + k * n[0], q2 = i + j * n[0];
                /* memory order: along every line the index only grows */
                if (f0[q0] > i)
                    f0[q0] = i;
                l0[q0] = i;
                if (f1[q1] > j)
                    f1[q1] = j;
                l1[q1] = j;
                if (f2[q2] > k)
                    f2[q2] = k;
                l2[q2] = k;
            }
        }
    for (int k = lo[2]; k <= hi[2]; k++)
        for (int j = lo[1]; j <= hi[1]; j++) {
            int base = (k * n[1] + j) * n[0];
            const int q0 = j + k * n[1], q1 = k * n[0], q2 = j * n[0];
            for (int i = lo[0]; i <= hi[0]; i++) {
                unsigned f = occ[base + i] ? ENV_IN : 0;
                f |= (f0[q0] < i ? ENV_BELOW(0) : 0) | (l0[q0] > i ? ENV_ABOVE(0) : 0);
                f |= (f1[q1 + i] < j ? ENV_BELOW(1) : 0) | (l1[q1 + i] > j ? ENV_ABOVE(1) : 0);
                f |= (f2[q2 + i] < k ? ENV_BELOW(2) : 0) | (l2[q2 + i] > k ? ENV_ABOVE(2) : 0);
                env[base + i] = (unsigned char)f;
            }
        }
    for (int a = 0; a < 3; a++)
        fill_slice_holes(n, occ, lo, hi, a, open_max, a == 2, env, queue);
    int count = 0;
    for (int k = lo[2]; k <= hi[2]; k++)
        for (int j = lo[1]; j <= hi[1]; j++) {
            unsigned char *row = env + (k * n[1] + j) * n[0];
            for (int i = lo[0]; i <= hi[0]; i++)
                count += (row[i] &= ENV_IN);
        }
    return count;
}
