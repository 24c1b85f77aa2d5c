/* Segmentation and parts of a one-piece object: the primitive of greatest IoU with the whole
 * (a pattern search from each type's circumscribing fit; it may leave a handle out), the
 * connected pieces of the solid outside it, and the large pieces as parts. Both are found on
 * the solid with its cavities filled (along grid lines), so that a cup matches as the solid it
 * bounds; the parts then take the real solid's cells. The body is all of the solid but the
 * large pieces. Each part is then classified
 * from its cells: the boundary cells' centres are circumscribed (grown by a quarter cell: the
 * outermost of many centres lies between 0 and half a cell inside the surface) and scored
 * against the part's cells. */
#include <string.h>

#include "core/error.h"
#include "grasp/classify_internal.h"

#define MAX_EVALS 600
#define COARSE_SAMPLE 128 /* the coarse phase needs at least this many cells */
#define COARSE_STEP 0.02  /* the attribute step below which every sample cell counts */
#define STEP_MIN 0.004 /* relative: the search stops when the attribute step falls below this */

static double iou_of(const hands_primitive *p, const double *sample, int ns, double volume)
{
    double inter = volume * fit__count_inside(p, sample, ns, 3) / ns;
    double uni = volume + hands_primitive_volume(p) - inter;
    return uni > 0 ? inter / uni : 0;
}

static bool valid(const hands_primitive *p)
{
    return p->type != HANDS_PRIMITIVE_TORUS || p->dims[0] > p->dims[1];
}

/* One trial move: kind 0 = scale attribute k (k = 3: all), 1 = shift along local axis k,
 * 2 = turn about local axis k; sgn = +-1. */
static hands_primitive moved(const hands_primitive *p, int kind, int k, int sgn, double sd, double st, double sr)
{
    static const v3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    hands_primitive q = *p;
    if (kind == 0) {
        for (int a = 0; a < 3; a++)
            if (a == k || k == 3)
                q.dims[a] *= 1 + sgn * sd;
    } else if (kind == 1) {
        q.pose.pos = v3_madd(q.pose.pos, quat_rotate(q.pose.rot, e[k]), sgn * st);
    } else {
        q.pose.rot = quat_normalize(quat_mul(q.pose.rot, quat_from_axis_angle(e[k], sgn * sr)));
    }
    return q;
}

double fit__max_iou(hands_primitive_type type, const hands_primitive *start, const double *sample, int ns,
                    double volume, double size, hands_primitive *out)
{
    *out = *start;
    out->type = type;
    if (ns <= 0)
        return 0;
    int attrs = hands_primitive_attribute_count(type);
    int turns = type == HANDS_PRIMITIVE_SPHERE ? 0 : (type == HANDS_PRIMITIVE_BLOCK ? 3 : 2);
    /* coarse steps count a quarter of the sample (shuffled: any prefix is uniform), fine
     * steps all of it */
    int coarse = ns > 4 * COARSE_SAMPLE ? ns / 4 : ns, n = coarse;
    double best = iou_of(out, sample, n, volume), sd = 0.15, st = 0.08 * size, sr = 0.15;
    int evals = 0;
    while (sd > STEP_MIN && evals < MAX_EVALS) {
        if (n < ns && sd < COARSE_STEP)
            n = ns, best = iou_of(out, sample, n, volume);
        bool improved = false;
        for (int kind = 0; kind < 3; kind++) {
            int nk = kind == 0 ? (attrs > 1 ? attrs + 1 : 1) : (kind == 1 ? 3 : turns);
            for (int k = 0; k < nk; k++)
                for (int sgn = -1; sgn <= 1; sgn += 2) {
                    hands_primitive q = moved(out, kind, kind == 0 && k == attrs ? 3 : k, sgn, sd, st, sr);
                    if (!valid(&q))
                        continue;
                    double v = iou_of(&q, sample, n, volume);
                    evals++;
                    if (v > best + 1e-12)
                        best = v, *out = q, improved = true;
                }
        }
        if (!improved)
            sd *= 0.5, st *= 0.5, sr *= 0.5;
    }
    return best;
}

int fit__components(const hands__voxels *v, const unsigned char *member, int *label, int *queue, int *sizes,
                    int max_pieces)
{
    int nx = v->n[0], ny = v->n[1], nz = v->n[2], cells = nx * ny * nz, count = 0;
    memset(label, 0, sizeof(int) * (size_t)cells);
    memset(sizes, 0, sizeof(int) * (size_t)max_pieces);
    for (int seed = 0; seed < cells; seed++) {
        if (!member[seed] || label[seed])
            continue;
        int id = count < max_pieces ? ++count : max_pieces, head = 0, tail = 0;
        label[seed] = id;
        queue[tail++] = seed;
        while (head < tail) {
            int c = queue[head++], i = c % nx, j = (c / nx) % ny, k = c / (nx * ny);
            int nb[6] = {i > 0 ? c - 1 : -1, i < nx - 1 ? c + 1 : -1, j > 0 ? c - nx : -1,
                         j < ny - 1 ? c + nx : -1, k > 0 ? c - nx * ny : -1, k < nz - 1 ? c + nx * ny : -1};
            for (int q = 0; q < 6; q++)
                if (nb[q] >= 0 && member[nb[q]] && !label[nb[q]]) {
                    label[nb[q]] = id;
                    queue[tail++] = nb[q];
                }
        }
        sizes[id - 1] += tail;
    }
    return count;
}

#define MAX_PIECES 64
#define MATCH_TYPES 3 /* types tried for the best-matching primitive */

/* Marks in fill[] the solid cells and the cells between two solid cells on a grid line along
 * z, then y, then x: all of them lie in the convex hull of the solid (a mug's cavity fills). */
void cls__fill_lines(const hands__voxels *v, unsigned char *fill)
{
    const int *n = v->n, stride[3] = {1, n[0], n[0] * n[1]};
    memcpy(fill, v->solid, (size_t)n[0] * n[1] * n[2]);
    for (int a = 2; a >= 0; a--) { /* along axis a, for every line across the other two */
        int b = (a + 1) % 3, c = (a + 2) % 3;
        for (int jb = 0; jb < n[b]; jb++)
            for (int jc = 0; jc < n[c]; jc++) {
                int base = jb * stride[b] + jc * stride[c], lo = -1, hi = -1;
                for (int k = 0; k < n[a]; k++)
                    if (fill[base + k * stride[a]])
                        hi = k, lo = lo < 0 ? k : lo;
                for (int k = lo + 1; lo >= 0 && k < hi; k++)
                    fill[base + k * stride[a]] = 1;
            }
    }
}

void cls__insert_part(hands_classification *out, const hands_classify_part *part)
{
    int n = out->part_count, i = n < HANDS_CLASSIFY_MAX_PARTS ? n : HANDS_CLASSIFY_MAX_PARTS - 1;
    if (n == HANDS_CLASSIFY_MAX_PARTS && part->volume <= out->parts[i].volume)
        return;
    while (i > 0 && out->parts[i - 1].volume < part->volume) {
        out->parts[i] = out->parts[i - 1];
        i--;
    }
    out->parts[i] = *part;
    if (n < HANDS_CLASSIFY_MAX_PARTS)
        out->part_count++;
}

static bool is_boundary(const hands__voxels *v, const unsigned char *m, int c)
{
    int nx = v->n[0], ny = v->n[1], i = c % nx, j = (c / nx) % ny, k = c / (nx * ny);
    if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == v->n[2] - 1)
        return true;
    return !m[c - 1] || !m[c + 1] || !m[c - nx] || !m[c + nx] || !m[c - nx * ny] || !m[c + nx * ny];
}

/* Per grid line along z, y and x, the first and last member cell: a cell can only be a hull
 * vertex of the cells if it is first or last on all three of its lines. */
static void line_extremes(cls_work *w)
{
    const hands__voxels *v = &w->vox;
    int nx = v->n[0], ny = v->n[1], nz = v->n[2], total = nx * ny + nx * nz + ny * nz;
    int *zl = w->lines, *yl = zl + 2 * nx * ny, *xl = yl + 2 * nx * nz;
    for (int q = 0; q < total; q++)
        w->lines[2 * q] = 1 << 30, w->lines[2 * q + 1] = -1;
    for (int s = 0; s < v->solid_count; s++) {
        int c = v->index[s], i = c % nx, j = (c / nx) % ny, k = c / (nx * ny);
        if (!w->member[c])
            continue;
        int *a = zl + 2 * (j * nx + i), *b = yl + 2 * (k * nx + i), *d = xl + 2 * (k * ny + j);
        a[0] = k < a[0] ? k : a[0], a[1] = k > a[1] ? k : a[1];
        b[0] = j < b[0] ? j : b[0], b[1] = j > b[1] ? j : b[1];
        d[0] = i < d[0] ? i : d[0], d[1] = i > d[1] ? i : d[1];
    }
}

static bool hull_candidate(const cls_work *w, int c)
{
    const hands__voxels *v = &w->vox;
    int nx = v->n[0], ny = v->n[1], nz = v->n[2], i = c % nx, j = (c / nx) % ny, k = c / (nx * ny);
    const int *a = w->lines + 2 * (j * nx + i), *b = w->lines + 2 * nx * ny + 2 * (k * nx + i),
              *d = w->lines + 2 * nx * ny + 2 * nx * nz + 2 * (k * ny + j);
    return (k == a[0] || k == a[1]) && (j == b[0] || j == b[1]) && (i == d[0] || i == d[1]);
}

/* Classifies the solid cells with member[] set, scored on their outer envelope: computed from
 * member[], or, with have_envelope, already in w->ecells. False when they span no volume. The
 * hull candidates go to w->pts from the front, the boundary cells (for the torus) from the
 * back. */
static bool classify_cells(cls_work *w, double whole_count, bool have_envelope, hands_classify_part *part,
                           hands_error *err)
{
    const hands__voxels *v = &w->vox;
    int m = 0, nh = 0, nb = 0;
    line_extremes(w);
    for (int s = 0; s < v->solid_count; s++) {
        int c = v->index[s];
        if (!w->member[c])
            continue;
        const double *p = v->centres + 3 * s;
        m++;
        if (hull_candidate(w, c))
            w->pts[nh++] = v3_make(p[0], p[1], p[2]);
        else if (is_boundary(v, w->member, c))
            w->pts[w->cap - 1 - nb++] = v3_make(p[0], p[1], p[2]);
    }
    /* the torus covers the boundary: the hull candidates are boundary cells too */
    for (int i = 0; i < nh && nh + nb < w->cap; i++)
        w->pts[w->cap - 1 - nb++] = w->pts[i];
    cls_result r;
    if (m == 0)
        return false;
    if (!have_envelope)
        cls__envelope(w, w->member);
    fit_cells env = cls__envelope_cells(w);
    if (cls__fit_all(w, &env, w->pts, nh, w->pts + w->cap - nb, nb, 0.25 * v->cell, true, &r, err) != HANDS_OK)
        return false;
    double dv = pow(v->cell, 3);
    *part = (hands_classify_part){r.fits[r.best], r.scores[r.best], m * dv, m / whole_count, -1, 0,
                                  r.best == HANDS_PRIMITIVE_TORUS ? r.torus_arc : 0};
    return true;
}

/* p grown by g on every side (the cone: base and height alike). */
static void grow_by(hands_primitive *p, double g)
{
    switch (p->type) {
    case HANDS_PRIMITIVE_BLOCK:
        for (int a = 0; a < 3; a++)
            p->dims[a] += 2 * g;
        break;
    case HANDS_PRIMITIVE_SPHERE: p->dims[0] += g; break;
    case HANDS_PRIMITIVE_TORUS: p->dims[1] += g; break;
    default: p->dims[0] += g, p->dims[1] += 2 * g; break; /* cylinder, cone */
    }
}

static v3 cell_centre(const hands__voxels *v, int c)
{
    int nx = v->n[0], ny = v->n[1];
    return v3_make(v->origin.x + (c % nx + 0.5) * v->cell, v->origin.y + ((c / nx) % ny + 0.5) * v->cell,
                   v->origin.z + (c / (nx * ny) + 0.5) * v->cell);
}

/* The type and pose of greatest IoU with the filled solid (w->fill: cavities filled, so that a
 * hollow body matches as a whole rather than as its thickest slab). */
static hands_primitive best_matching(cls_work *w, const hands_classification *out)
{
    const hands__voxels *v = &w->vox;
    int cells = v->n[0] * v->n[1] * v->n[2], nf = 0, ns = 0;
    for (int c = 0; c < cells; c++)
        nf += w->fill[c];
    int step = (nf + CLS_SAMPLE_MAX - 1) / CLS_SAMPLE_MAX, seen = 0;
    for (int c = 0; c < cells && ns < CLS_SAMPLE_MAX; c++)
        if (w->fill[c] && seen++ % step == 0) {
            v3 p = cell_centre(v, c);
            w->sample[3 * ns] = p.x, w->sample[3 * ns + 1] = p.y, w->sample[3 * ns + 2] = p.z;
            ns++;
        }
    fit__shuffle(w->sample, ns, 3 * (int)sizeof(double), 0x5a3e); /* for the coarse prefix */
    double size = (fmax(fmax(v->n[0], v->n[1]), v->n[2]) - 2) * v->cell; /* the object's longest side */
    double volume = nf * pow(v->cell, 3);
    hands_primitive best = out->fits[0], p;
    double bi = -1;
    for (int t = 0; t < HANDS_PRIMITIVE_COUNT; t++) {
        int better = 0; /* only the MATCH_TYPES best circumscribing types are worth the search */
        for (int u = 0; u < HANDS_PRIMITIVE_COUNT; u++)
            better += out->scores[u] > out->scores[t] || (out->scores[u] == out->scores[t] && u < t);
        if (better >= MATCH_TYPES)
            continue;
        double s = fit__max_iou((hands_primitive_type)t, &out->fits[t], w->sample, ns, volume, size, &p);
        if (s > bi)
            bi = s, best = p;
    }
    return best;
}

hands_status cls__parts(cls_work *w, const hands_classify_options *o, hands_classification *out, hands_error *err)
{
    const hands__voxels *v = &w->vox;
    hands_classify_part whole = {out->fits[0], out->scores[0], out->volume, 1.0, -1, 0, 0};
    for (int t = 1; t < HANDS_PRIMITIVE_COUNT; t++)
        if (out->scores[t] > whole.iou)
            whole.primitive = out->fits[t], whole.iou = out->scores[t];
    whole.arc = whole.primitive.type == HANDS_PRIMITIVE_TORUS ? out->torus_arc : 0;
    out->part_count = 1;
    out->parts[0] = whole;
    if (whole.iou >= o->segment_below_iou)
        return HANDS_OK;
    /* the pieces of the filled solid outside the best match; a piece's share counts only its
     * real solid cells */
    hands_primitive match = best_matching(w, out);
    /* grown by a cell: the body's outermost layer of cells, which the best match may leave
     * out, stays with the body rather than joining a handle's ends into one piece */
    grow_by(&match, v->cell);
    fit_prep f = fit__prep(&match);
    int cells = v->n[0] * v->n[1] * v->n[2], sizes[MAX_PIECES], real[MAX_PIECES] = {0};
    for (int c = 0; c < cells; c++) {
        w->member[c] = 0;
        if (w->fill[c]) {
            v3 p = cell_centre(v, c);
            double x[3] = {p.x, p.y, p.z};
            w->member[c] = !fit__inside(&f, x);
        }
    }
    int pieces = fit__components(v, w->member, w->label, w->queue, sizes, MAX_PIECES);
    for (int s = 0; s < v->solid_count; s++)
        if (w->label[v->index[s]] > 0)
            real[w->label[v->index[s]] - 1]++;
    bool large[MAX_PIECES];
    int nlarge = 0;
    for (int k = 0; k < pieces; k++) {
        /* the last label may hold several small pieces merged: never a part */
        large[k] = real[k] > o->part_min_fraction * v->solid_count && (k < MAX_PIECES - 1 || pieces < MAX_PIECES);
        nlarge += large[k];
    }
    if (nlarge == 0)
        return HANDS_OK;
    hands_classify_part part;
    hands_classification parts;
    parts.part_count = 0;
    for (int k = -1; k < pieces; k++) { /* k = -1: the body, all but the large pieces */
        if (k >= 0 && !large[k])
            continue;
        memset(w->member, 0, (size_t)cells);
        for (int s = 0; s < v->solid_count; s++) {
            int c = v->index[s], l = w->label[c];
            w->member[c] = k < 0 ? !(l > 0 && large[l - 1]) : l == k + 1;
        }
        if (k < 0) /* the body's envelope: the whole's without the large pieces */
            for (int c = 0; c < cells; c++) {
                int l = w->label[c];
                if (w->env[c] && l > 0 && large[l - 1])
                    w->env[c] = 0, w->ecount--;
            }
        if (classify_cells(w, v->solid_count, k < 0, &part, err))
            cls__insert_part(&parts, &part);
    }
    if (parts.part_count > 1) {
        out->part_count = parts.part_count;
        memcpy(out->parts, parts.parts, sizeof parts.parts);
    }
    hands_error_clear(err);
    return HANDS_OK;
}
