#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/vecmath.h"
#include "hands/classify.h"

#if defined(__SANITIZE_ADDRESS__)
#define SHAPES 40 /* the sanitizer build is ~20 times slower: fewer shapes, same checks */
#else
#define SHAPES 250
#endif

static quat random_rotation(test_rng *r)
{
    /* uniform on SO(3) (Shoemake): three uniforms to a unit quaternion */
    double u1 = test_rng_uniform(r, 0, 1), u2 = test_rng_uniform(r, 0, 2 * HANDS_PI), u3 = test_rng_uniform(r, 0, 2 * HANDS_PI);
    double a = sqrt(1 - u1), b = sqrt(u1);
    return quat_make(a * sin(u2), a * cos(u2), b * sin(u3), b * cos(u3));
}

/* A primitive of random attributes (1..25 cm, sane shapes) and pose. */
static hands_primitive random_primitive(test_rng *r, hands_primitive_type t)
{
    hands_primitive p = {t, {0, 0, 0}, xform_make(random_rotation(r), v3_make(test_rng_uniform(r, -0.5, 0.5),
                                                                            test_rng_uniform(r, -0.5, 0.5),
                                                                            test_rng_uniform(r, 0, 0.5)))};
    for (int a = 0; a < hands_primitive_attribute_count(t); a++)
        p.dims[a] = test_rng_uniform(r, 0.01, 0.25);
    if (t == HANDS_PRIMITIVE_TORUS) { /* tube 1..12 cm, ring at least 1.5 tubes */
        p.dims[1] = test_rng_uniform(r, 0.01, 0.12);
        p.dims[0] = test_rng_uniform(r, 1.5 * p.dims[1] > 0.01 ? 1.5 * p.dims[1] : 0.01, 0.25);
        if (p.dims[0] < 1.5 * p.dims[1])
            p.dims[0] = 1.5 * p.dims[1];
    }
    return p;
}

/* Moves every vertex radially by up to +-noise of its distance from the centre, or for the
 * torus from the tube's centre circle (else the noise would swamp a thin tube: 0.5 % of a
 * 25 cm ring is 8 % of a 1.5 cm tube). */
static void add_noise(hands_mesh *m, const hands_primitive *p, double noise, test_rng *r)
{
    for (int i = 0; i < m->vertex_count; i++) {
        double *v = m->vertices + 3 * i, f = 1 + test_rng_uniform(r, -noise, noise);
        v3 w = v3_make(v[0], v[1], v[2]), c = p->pose.pos;
        if (p->type == HANDS_PRIMITIVE_TORUS) {
            v3 q = xform_apply(xform_inv(p->pose), w), ring = v3_make(q.x, q.y, 0);
            c = xform_apply(p->pose, v3_scale(v3_normalize_or(ring, v3_make(1, 0, 0)), p->dims[0]));
        }
        for (int a = 0; a < 3; a++)
            v[a] = v3_get(c, a) + (v[a] - v3_get(c, a)) * f;
    }
}

static double largest_dim(const hands_primitive *p)
{
    v3 h = hands_primitive_local_half_extents(p);
    return 2 * fmax(h.x, fmax(h.y, h.z));
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Relative error of the attributes; a block's edges are compared sorted (any axis order). */
static double attribute_error(const hands_primitive *truth, const hands_primitive *fit)
{
    double a[3], b[3];
    int n = hands_primitive_attribute_count(truth->type);
    memcpy(a, truth->dims, sizeof a);
    memcpy(b, fit->dims, sizeof b);
    if (truth->type == HANDS_PRIMITIVE_BLOCK) {
        qsort(a, 3, sizeof(double), cmp_double);
        qsort(b, 3, sizeof(double), cmp_double);
    }
    double worst = 0;
    for (int i = 0; i < n; i++)
        worst = fmax(worst, fabs(b[i] - a[i]) / a[i]);
    return worst;
}

/* Angle in degrees between the symmetry axes (local z); the cone's direction counts. */
static double axis_error_deg(const hands_primitive *truth, const hands_primitive *fit)
{
    v3 a = quat_rotate(truth->pose.rot, v3_make(0, 0, 1)), b = quat_rotate(fit->pose.rot, v3_make(0, 0, 1));
    double d = v3_dot(a, b);
    if (truth->type != HANDS_PRIMITIVE_CONE)
        d = fabs(d);
    return acos(fmin(1, d)) * 180 / HANDS_PI;
}

/* Random shapes of every type: >= 98 % classified right, attributes within 5 %, centre within
 * 5 % of the size, axial types' axes within 3 degrees. */
static void test_random_shapes(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 20240601);
    int confusion[HANDS_PRIMITIVE_COUNT][HANDS_PRIMITIVE_COUNT] = {{0}}, right = 0;
    double worst_attr = 0, worst_centre = 0, worst_axis = 0;
    int filled = 0; /* shapes whose envelope is more than their solid */
    hands_classify_options opt = hands_classify_options_defaults();
    for (int s = 0; s < SHAPES; s++) {
        hands_primitive_type t = (hands_primitive_type)(s % HANDS_PRIMITIVE_COUNT);
        hands_primitive truth = random_primitive(&rng, t);
        hands_mesh *m = NULL;
        assert_int_equal(hands_primitive_mesh(&truth, (s / HANDS_PRIMITIVE_COUNT) % 2 ? 48 : 16, &m, NULL), HANDS_OK);
        add_noise(m, &truth, 0.005, &rng);
        hands_classification c;
        hands_error err;
        assert_int_equal(hands_classify(m, &opt, &c, &err), HANDS_OK);
        confusion[t][c.primitive.type]++;
        /* none has a cavity: the convex ones cannot, and a torus's hole sees through both ways */
        if (c.envelope_volume != c.volume) {
            filled++;
            print_message("shape %d (%s): envelope %.6g m^3 is more than the solid %.6g m^3\n", s,
                          hands_primitive_type_name(t), c.envelope_volume, c.volume);
        }
        /* the attributes and pose of the right type's fit, whatever was chosen */
        const hands_primitive *fit = &c.fits[t];
        double ae = attribute_error(&truth, fit), ce = v3_dist(fit->pose.pos, truth.pose.pos) / largest_dim(&truth);
        double xe = t == HANDS_PRIMITIVE_BLOCK || t == HANDS_PRIMITIVE_SPHERE ? 0 : axis_error_deg(&truth, fit);
        if (c.primitive.type == t)
            right++;
        else
            print_message("shape %d: %s classified as %s (scores %.3f %.3f %.3f %.3f %.3f)\n", s,
                          hands_primitive_type_name(t), hands_primitive_type_name(c.primitive.type), c.scores[0],
                          c.scores[1], c.scores[2], c.scores[3], c.scores[4]);
        if (ae > 0.05 || ce > 0.05 || xe > 3)
            print_message("shape %d (%s %.3f %.3f %.3f): attribute error %.3f, centre %.3f, axis %.2f deg\n", s,
                          hands_primitive_type_name(t), truth.dims[0], truth.dims[1], truth.dims[2], ae, ce, xe);
        worst_attr = fmax(worst_attr, ae), worst_centre = fmax(worst_centre, ce), worst_axis = fmax(worst_axis, xe);
        hands_mesh_destroy(m);
    }
    print_message("classified %d of %d right (%.1f %%); worst attribute error %.2f %%, centre %.2f %%, axis %.2f deg\n",
                  right, SHAPES, 100.0 * right / SHAPES, 100 * worst_attr, 100 * worst_centre, worst_axis);
    print_message("confusion (row: truth, column: chosen; block sphere cylinder cone torus):\n");
    for (int i = 0; i < HANDS_PRIMITIVE_COUNT; i++)
        print_message("  %-9s %4d %4d %4d %4d %4d\n", hands_primitive_type_name(i), confusion[i][0], confusion[i][1],
                      confusion[i][2], confusion[i][3], confusion[i][4]);
    assert_int_equal(right, SHAPES); /* every generated shape is its own type */
    assert_int_equal(filled, 0);
    assert_true(worst_attr <= 0.05);
    assert_true(worst_centre <= 0.05);
    assert_true(worst_axis <= 3);
}

/* ---- IoU against an independent Monte Carlo estimate ---- */

static v3 mvert(const hands_mesh *m, int i) { return v3_make(m->vertices[3 * i], m->vertices[3 * i + 1], m->vertices[3 * i + 2]); }

/* Brute-force ray parity (Moller-Trumbore against every triangle, one fixed skew direction). */
static bool inside_mesh(const hands_mesh *m, v3 o)
{
    v3 d = v3_normalize_or(v3_make(0.5377, 0.3183, 0.7809), v3_make(0, 0, 1));
    int crossings = 0;
    for (int t = 0; t < m->triangle_count; t++) {
        v3 a = mvert(m, m->triangles[3 * t]), b = mvert(m, m->triangles[3 * t + 1]), c = mvert(m, m->triangles[3 * t + 2]);
        v3 e1 = v3_sub(b, a), e2 = v3_sub(c, a), p = v3_cross(d, e2);
        double det = v3_dot(e1, p);
        if (fabs(det) < 1e-18)
            continue;
        v3 s = v3_sub(o, a);
        double u = v3_dot(s, p) / det;
        if (u < 0 || u > 1)
            continue;
        v3 q = v3_cross(s, e1);
        double v = v3_dot(d, q) / det;
        if (v < 0 || u + v > 1)
            continue;
        crossings += v3_dot(e2, q) / det > 0;
    }
    return crossings & 1;
}

static double mesh_area(const hands_mesh *m)
{
    double a = 0;
    for (int t = 0; t < m->triangle_count; t++) {
        v3 p = mvert(m, m->triangles[3 * t]), q = mvert(m, m->triangles[3 * t + 1]), r = mvert(m, m->triangles[3 * t + 2]);
        a += 0.5 * v3_norm(v3_cross(v3_sub(q, p), v3_sub(r, p)));
    }
    return a;
}

static void bounds(const hands_mesh *m, v3 *lo, v3 *hi)
{
    *lo = v3_make(INFINITY, INFINITY, INFINITY), *hi = v3_neg(*lo);
    for (int i = 0; i < m->vertex_count; i++)
        *lo = v3_min(*lo, mvert(m, i)), *hi = v3_max(*hi, mvert(m, i));
}

static void check_iou_mc(const hands_mesh *m, const hands_primitive *p, test_rng *rng, int samples)
{
    const int grid = 64;
    double iou;
    assert_int_equal(hands_classify_iou(m, p, grid, &iou, NULL), HANDS_OK);
    hands_mesh *pm = NULL; /* the primitive's box and area via a fine triangulation */
    assert_int_equal(hands_primitive_mesh(p, 96, &pm, NULL), HANDS_OK);
    v3 lo, hi, plo, phi;
    bounds(m, &lo, &hi);
    bounds(pm, &plo, &phi);
    lo = v3_min(lo, plo), hi = v3_max(hi, phi);
    int both = 0, either = 0;
    for (int i = 0; i < samples; i++) {
        v3 x = v3_make(test_rng_uniform(rng, lo.x, hi.x), test_rng_uniform(rng, lo.y, hi.y), test_rng_uniform(rng, lo.z, hi.z));
        bool a = inside_mesh(m, x), b = hands_primitive_contains(p, x);
        both += a && b, either += a || b;
    }
    double mc = (double)both / either, sigma = sqrt(mc * (1 - mc) / either);
    v3 mlo, mhi;
    bounds(m, &mlo, &mhi);
    v3 ext = v3_sub(mhi, mlo);
    double cell = fmax(ext.x, fmax(ext.y, ext.z)) / grid, box = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    double v_union = box * either / samples;
    /* voxel resolution: one cell of the grid in relative terms (the worst case, every cell cut
     * by a surface judged wrong by half, is printed for comparison) */
    double voxel = 1.0 / grid, worst = 0.5 * cell * (mesh_area(m) + mesh_area(pm)) / v_union;
    print_message("iou %s: voxels %.4f, Monte Carlo %.4f +- %.4f (worst-case voxel bound %.4f)\n",
                  hands_primitive_type_name(p->type), iou, mc, sigma, worst);
    assert_near(iou, mc, 4 * sigma + voxel);
    hands_mesh_destroy(pm);
}

static void test_iou_matches_monte_carlo(void **state)
{
    (void)state;
    test_rng rng;
    test_rng_seed(&rng, 99);
#if defined(__SANITIZE_ADDRESS__)
    int samples = 3000;
#else
    int samples = 30000;
#endif
    hands_primitive torus = {HANDS_PRIMITIVE_TORUS, {0.06, 0.02, 0}, xform_make(random_rotation(&rng), v3_make(0.1, 0, 0.2))};
    hands_mesh *m = NULL;
    assert_int_equal(hands_primitive_mesh(&torus, 24, &m, NULL), HANDS_OK);
    add_noise(m, &torus, 0.01, &rng);
    hands_classification c;
    assert_int_equal(hands_classify(m, NULL, &c, NULL), HANDS_OK);
    for (int t = 0; t < HANDS_PRIMITIVE_COUNT; t++) /* every type's fit around the torus */
        check_iou_mc(m, &c.fits[t], &rng, samples);
    /* partial overlaps: a block through a cylinder, a sphere off a cone's apex */
    hands_primitive cyl = {HANDS_PRIMITIVE_CYLINDER, {0.03, 0.1, 0}, xform_make(random_rotation(&rng), v3_make(0, 0, 0))};
    hands_primitive blk = {HANDS_PRIMITIVE_BLOCK, {0.05, 0.04, 0.2}, xform_make(random_rotation(&rng), v3_make(0.01, 0.02, 0))};
    hands_mesh_destroy(m);
    assert_int_equal(hands_primitive_mesh(&cyl, 32, &m, NULL), HANDS_OK);
    check_iou_mc(m, &blk, &rng, samples);
    hands_primitive cone = {HANDS_PRIMITIVE_CONE, {0.04, 0.1, 0}, hands_transform_identity()};
    hands_primitive sph = {HANDS_PRIMITIVE_SPHERE, {0.04, 0, 0}, xform_make(quat_identity(), v3_make(0.01, 0, 0.04))};
    hands_mesh_destroy(m);
    assert_int_equal(hands_primitive_mesh(&cone, 32, &m, NULL), HANDS_OK);
    check_iou_mc(m, &sph, &rng, samples);
    hands_mesh_destroy(m);
}

/* ---- overrides ---- */

static hands_mesh *make_mesh(const hands_primitive *p, int segments)
{
    hands_mesh *m = NULL;
    assert_int_equal(hands_primitive_mesh(p, segments, &m, NULL), HANDS_OK);
    return m;
}

static void test_override_type_dims_pose(void **state)
{
    (void)state;
    hands_primitive box = {HANDS_PRIMITIVE_BLOCK, {0.08, 0.05, 0.03}, xform_make(quat_normalize(quat_make(1, 0.2, 0.1, 0)), v3_make(0, 0, 0.1))};
    hands_mesh *m = make_mesh(&box, 3);
    hands_classify_options o = hands_classify_options_defaults();
    hands_classification c;
    /* type only: the cylinder's own fit is reported, the scores still say block */
    o.override.force_type = true;
    o.override.type = HANDS_PRIMITIVE_CYLINDER;
    assert_int_equal(hands_classify(m, &o, &c, NULL), HANDS_OK);
    assert_int_equal(c.primitive.type, HANDS_PRIMITIVE_CYLINDER);
    assert_true(c.forced);
    assert_true(c.scores[HANDS_PRIMITIVE_BLOCK] > 0.99);
    assert_memory_equal(&c.primitive, &c.fits[HANDS_PRIMITIVE_CYLINDER], sizeof c.primitive);
    /* everything forced: exactly that primitive, scored like hands_classify_iou */
    o.override.force_dims = o.override.force_pose = true;
    o.override.dims[0] = 0.05, o.override.dims[1] = 0.02, o.override.dims[2] = 0;
    o.override.pose = xform_make(quat_identity(), v3_make(0.01, 0, 0.1));
    assert_int_equal(hands_classify(m, &o, &c, NULL), HANDS_OK);
    assert_near(c.primitive.dims[0], 0.05, 0);
    assert_near(c.primitive.dims[1], 0.02, 0);
    assert_near(c.primitive.pose.pos.x, 0.01, 0);
    double iou;
    assert_int_equal(hands_classify_iou(m, &c.primitive, 64, &iou, NULL), HANDS_OK);
    assert_near(c.iou, iou, 1e-12);
    /* pose only, the box's own: every type fitted in that pose, the block wins with its dims */
    o.override.force_type = o.override.force_dims = false;
    o.override.pose = box.pose;
    assert_int_equal(hands_classify(m, &o, &c, NULL), HANDS_OK);
    assert_int_equal(c.primitive.type, HANDS_PRIMITIVE_BLOCK);
    for (int a = 0; a < 3; a++)
        assert_near(c.primitive.dims[a], box.dims[a], 1e-9);
    /* attributes without a type make no sense */
    hands_error err;
    o.override.force_dims = true;
    assert_int_equal(hands_classify(m, &o, &c, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "attributes need a primitive type"));
    hands_mesh_destroy(m);
}

/* A cone in a forced pose (its own) gets its own attributes back. */
static void test_override_pose_fits_attributes(void **state)
{
    (void)state;
    hands_primitive cone = {HANDS_PRIMITIVE_CONE, {0.05, 0.12, 0}, xform_make(quat_normalize(quat_make(0.7, 0.7, 0, 0)), v3_make(0, 0.1, 0.2))};
    hands_mesh *m = make_mesh(&cone, 48);
    hands_classify_options o = hands_classify_options_defaults();
    o.override.force_type = o.override.force_pose = true;
    o.override.type = HANDS_PRIMITIVE_CONE;
    o.override.pose = cone.pose;
    hands_classification c;
    assert_int_equal(hands_classify(m, &o, &c, NULL), HANDS_OK);
    assert_near(c.primitive.dims[0], 0.05, 0.05 * 0.01);
    assert_near(c.primitive.dims[1], 0.12, 0.12 * 0.01);
    /* half a pose: the position alone keeps the cone's fitted orientation; the orientation
     * alone lets the position be fitted */
    o.override.type = HANDS_PRIMITIVE_CONE;
    o.pose_position_only = true;
    o.override.pose.rot = quat_identity(); /* ignored */
    assert_int_equal(hands_classify(m, &o, &c, NULL), HANDS_OK);
    assert_near(c.primitive.dims[0], 0.05, 0.05 * 0.01);
    assert_near(c.primitive.dims[1], 0.12, 0.12 * 0.01);
    o.pose_position_only = false;
    o.pose_orientation_only = true;
    o.override.pose = xform_make(cone.pose.rot, v3_make(5, 5, 5)); /* position ignored */
    assert_int_equal(hands_classify(m, &o, &c, NULL), HANDS_OK);
    assert_near(v3_dist(c.primitive.pose.pos, cone.pose.pos), 0, 0.12 * 0.01);
    assert_near(c.primitive.dims[1], 0.12, 0.12 * 0.01);
    o.pose_position_only = true;
    hands_error err;
    assert_int_equal(hands_classify(m, &o, &c, &err), HANDS_ERR_INVALID_ARGUMENT);
    hands_mesh_destroy(m);
}

/* ---- parts ---- */

/* Two closed shells in one mesh (one part as far as the mesh knows). */
static hands_mesh *union_mesh(const hands_mesh *a, const hands_mesh *b, int parts)
{
    int nv = a->vertex_count + b->vertex_count, nt = a->triangle_count + b->triangle_count;
    double *v = malloc(sizeof(double) * 3 * (size_t)nv);
    int *t = malloc(sizeof(int) * 3 * (size_t)nt);
    memcpy(v, a->vertices, sizeof(double) * 3 * (size_t)a->vertex_count);
    memcpy(v + 3 * a->vertex_count, b->vertices, sizeof(double) * 3 * (size_t)b->vertex_count);
    memcpy(t, a->triangles, sizeof(int) * 3 * (size_t)a->triangle_count);
    for (int i = 0; i < 3 * b->triangle_count; i++)
        t[3 * a->triangle_count + i] = b->triangles[i] + a->vertex_count;
    hands_mesh *m = NULL;
    assert_int_equal(hands_mesh_create(nv, v, nt, t, &m, NULL), HANDS_OK);
    free(v);
    free(t);
    if (parts == 2) {
        m->parts = realloc(m->parts, 2 * sizeof *m->parts);
        m->part_count = 2;
        m->parts[0].triangle_count = a->triangle_count;
        strcpy(m->parts[1].name, "second");
        m->parts[1].first_triangle = a->triangle_count;
        m->parts[1].triangle_count = b->triangle_count;
    }
    return m;
}

/* A mug-like pair: a cylinder body and a block beside it, 3 mm apart. */
static void test_parts_of_body_and_handle(void **state)
{
    (void)state;
    hands_primitive body = {HANDS_PRIMITIVE_CYLINDER, {0.04, 0.09, 0}, xform_make(quat_identity(), v3_make(0, 0, 0.045))};
    hands_primitive handle = {HANDS_PRIMITIVE_BLOCK, {0.03, 0.015, 0.06}, xform_make(quat_identity(), v3_make(0.058, 0, 0.045))};
    hands_mesh *a = make_mesh(&body, 48), *b = make_mesh(&handle, 3);
    double vb = HANDS_PI * 0.04 * 0.04 * 0.09, vh = 0.03 * 0.015 * 0.06;
    for (int parts = 1; parts <= 2; parts++) { /* segmented, then as sub-meshes */
        hands_mesh *m = union_mesh(a, b, parts);
        hands_classification c;
        assert_int_equal(hands_classify(m, NULL, &c, NULL), HANDS_OK);
        assert_int_equal(c.part_count, 2);
        assert_int_equal(c.parts[0].primitive.type, HANDS_PRIMITIVE_CYLINDER);
        assert_near(c.parts[0].primitive.dims[0], 0.04, 0.04 * 0.05);
        assert_near(c.parts[0].primitive.dims[1], 0.09, 0.09 * 0.05);
        assert_near(c.parts[0].volume_fraction, vb / (vb + vh), 0.03);
        assert_int_equal(c.parts[1].primitive.type, HANDS_PRIMITIVE_BLOCK);
        assert_near(c.parts[1].volume_fraction, vh / (vb + vh), 0.03);
        assert_near(c.parts[1].primitive.pose.pos.x, 0.058, 0.003);
        assert_int_equal(c.parts[1].triangle_first, parts == 2 ? a->triangle_count : -1);
        hands_mesh_destroy(m);
    }
    hands_mesh_destroy(a);
    hands_mesh_destroy(b);
}

/* ---- a cup with a handle, built by hand ---- */

#define CUP_SEG 64

/* A mesh from vertices v[nv][3] and triangles t[nt][3] (fails the test if it does not build). */
static hands_mesh *mesh_of(const double *v, int nv, const int *t, int nt)
{
    hands_mesh *m = NULL;
    assert_int_equal(hands_mesh_create(nv, v, nt, t, &m, NULL), HANDS_OK);
    return m;
}

/* A cup standing on z = 0 about the z axis: outer radius a, height h, wall w, floor t; the
 * closed profile (0, 0) (a, 0) (a, h) (a - w, h) (a - w, t) (0, t) turned about the axis. */
static hands_mesh *cup_mesh(double a, double h, double w, double t)
{
    const double prof[6][2] = {{0, 0}, {a, 0}, {a, h}, {a - w, h}, {a - w, t}, {0, t}};
    static double v[3 * (4 * CUP_SEG + 2)];
    static int tri[3 * (10 * CUP_SEG)];
    int nv = 0, nt = 0, ring[6]; /* first vertex of each profile point's ring (the axis points: one) */
    for (int p = 0; p < 6; p++) {
        ring[p] = nv;
        int copies = prof[p][0] == 0 ? 1 : CUP_SEG;
        for (int s = 0; s < copies; s++, nv++) {
            double phi = 2 * HANDS_PI * s / CUP_SEG;
            v[3 * nv] = prof[p][0] * cos(phi), v[3 * nv + 1] = prof[p][0] * sin(phi), v[3 * nv + 2] = prof[p][1];
        }
    }
    for (int p = 0; p < 6; p++) { /* the band between profile points p and p + 1 */
        int q = (p + 1) % 6;
        for (int s = 0; s < CUP_SEG; s++) {
            int s1 = (s + 1) % CUP_SEG;
            int a0 = prof[p][0] == 0 ? ring[p] : ring[p] + s, a1 = prof[p][0] == 0 ? ring[p] : ring[p] + s1;
            int b0 = prof[q][0] == 0 ? ring[q] : ring[q] + s, b1 = prof[q][0] == 0 ? ring[q] : ring[q] + s1;
            if (a0 != a1) {
                int tr[3] = {a0, a1, b0};
                memcpy(tri + 3 * nt++, tr, sizeof tr);
            }
            if (b0 != b1) {
                int tr[3] = {a1, b1, b0};
                memcpy(tri + 3 * nt++, tr, sizeof tr);
            }
        }
    }
    return mesh_of(v, nv, tri, nt);
}

/* A closed torus arc (tube and two end discs): ring radius R, tube r, over the angles
 * [-half, half] about its axis, in the frame `pose` (axis local z, the arc round local +x). */
static hands_mesh *torus_arc_mesh(double R, double r, double half, hands_transform pose)
{
    enum { NA = 48, NT = 16 };
    static double v[3 * ((NA + 1) * NT + 2)];
    static int tri[3 * (2 * NA * NT + 2 * NT)];
    int nv = 0, nt = 0;
    for (int i = 0; i <= NA; i++)
        for (int j = 0; j < NT; j++, nv++) {
            double phi = -half + 2 * half * i / NA, psi = 2 * HANDS_PI * j / NT, rho = R + r * cos(psi);
            v3 p = xform_apply(pose, v3_make(rho * cos(phi), rho * sin(phi), r * sin(psi)));
            v[3 * nv] = p.x, v[3 * nv + 1] = p.y, v[3 * nv + 2] = p.z;
        }
    for (int e = 0; e < 2; e++, nv++) { /* the end discs' centres */
        double phi = e ? half : -half;
        v3 p = xform_apply(pose, v3_make(R * cos(phi), R * sin(phi), 0));
        v[3 * nv] = p.x, v[3 * nv + 1] = p.y, v[3 * nv + 2] = p.z;
    }
    for (int i = 0; i < NA; i++)
        for (int j = 0; j < NT; j++) {
            int a = i * NT + j, b = i * NT + (j + 1) % NT, c = a + NT, d = b + NT;
            int t1[3] = {a, c, b}, t2[3] = {b, c, d};
            memcpy(tri + 3 * nt++, t1, sizeof t1);
            memcpy(tri + 3 * nt++, t2, sizeof t2);
        }
    for (int j = 0; j < NT; j++) {
        int j1 = (j + 1) % NT, t1[3] = {nv - 2, j1, j}, t2[3] = {nv - 1, NA * NT + j, NA * NT + j1};
        memcpy(tri + 3 * nt++, t1, sizeof t1);
        memcpy(tri + 3 * nt++, t2, sizeof t2);
    }
    return mesh_of(v, nv, tri, nt);
}

/* A cup (radius 4 cm, 9 cm tall, wall 4 mm, floor 6 mm) with a handle: a torus arc (R 2.5 cm,
 * tube 6 mm, its ring centre 1.2 cm outside the wall at mid height, axis along y) whose ends
 * stop 1.5 mm short of the wall: half its extent phi_e with 1.2 cm + (R + r) cos phi_e =
 * 1.5 mm, 219.6 degrees in all. As one piece (segmented) and as two sub-meshes, the body is a
 * cylinder of the cup's size scored on its envelope (its solid alone would give an IoU near
 * 0.3: the wall and floor hold 28 % of the cylinder), and the handle a torus arc of that
 * extent. */
static void test_cup_with_a_torus_arc_handle(void **state)
{
    (void)state;
    const double a = 0.04, h = 0.09, R = 0.025, r = 0.006, d = 0.012, gap = 0.0015;
    double half = acos((gap - d) / (R + r));
    hands_transform pose = xform_make(quat_from_axis_angle(v3_make(1, 0, 0), -0.5 * HANDS_PI), v3_make(a + d, 0, 0.5 * h));
    hands_mesh *cup = cup_mesh(a, h, 0.004, 0.006), *handle = torus_arc_mesh(R, r, half, pose);
    double vcup = HANDS_PI * (a * a * h - (a - 0.004) * (a - 0.004) * (h - 0.006));
    print_message("cup: the solid is %.1f %% of its cylinder; handle arc %.1f deg\n", 100 * vcup / (HANDS_PI * a * a * h),
                  2 * half * 180 / HANDS_PI);
    for (int parts = 1; parts <= 2; parts++) {
        hands_mesh *m = union_mesh(cup, handle, parts);
        hands_classification c;
        assert_int_equal(hands_classify(m, NULL, &c, NULL), HANDS_OK);
        print_message("%s: %s IoU %.3f; %d parts: %s IoU %.3f, %s R %.4f r %.4f arc %.3f IoU %.3f\n",
                      parts == 1 ? "one piece" : "sub-meshes", hands_primitive_type_name(c.primitive.type), c.iou,
                      c.part_count, hands_primitive_type_name(c.parts[0].primitive.type), c.parts[0].iou,
                      hands_primitive_type_name(c.parts[c.part_count - 1].primitive.type),
                      c.parts[c.part_count - 1].primitive.dims[0], c.parts[c.part_count - 1].primitive.dims[1],
                      c.parts[c.part_count - 1].arc, c.parts[c.part_count - 1].iou);
        assert_int_equal(c.part_count, 2);
        const hands_classify_part *body = &c.parts[0], *hd = &c.parts[1];
        assert_int_equal(body->primitive.type, HANDS_PRIMITIVE_CYLINDER);
        assert_near(body->primitive.dims[0], a, a * 0.05);
        assert_near(body->primitive.dims[1], h, h * 0.05);
        assert_true(body->iou >= 0.9);
        assert_near(body->arc, 0, 0);
        /* the chosen primitive is the body's */
        assert_int_equal(c.primitive.type, HANDS_PRIMITIVE_CYLINDER);
        assert_near(c.iou, body->iou, 0);
        assert_true(c.envelope_volume > 2 * c.volume); /* the cup's inside counts */
        assert_int_equal(hd->primitive.type, HANDS_PRIMITIVE_TORUS);
        assert_near(hd->primitive.dims[0], R, R * 0.1);
        assert_near(hd->primitive.dims[1], r, r * 0.25); /* a tube of 3 cells each side */
        assert_near(hd->arc, 2 * half, 2 * half * 0.1);
        v3 axis = quat_rotate(hd->primitive.pose.rot, v3_make(0, 0, 1)), mid = quat_rotate(hd->primitive.pose.rot, v3_make(1, 0, 0));
        assert_true(fabs(axis.y) > cos(3 * HANDS_PI / 180));
        assert_true(mid.x > cos(5 * HANDS_PI / 180)); /* the arc bulges away from the cup, along +x */
        assert_near(hd->primitive.pose.pos.x, a + d, 0.003);
        assert_near(hd->primitive.pose.pos.z, 0.5 * h, 0.003);
        assert_int_equal(hd->triangle_first, parts == 2 ? cup->triangle_count : -1);
        hands_mesh_destroy(m);
    }
    hands_mesh_destroy(cup);
    hands_mesh_destroy(handle);
}

/* The MuJoCo sample mug (centimetres, Y up): it is its body, a cylinder of the mug's size
 * scored on the mug's outer envelope (IoU >= 0.8; on the hollow solid it was 0.27), and its
 * handle is a part of its own, a torus arc in the plane of the handle (xz). The body's radius
 * and height come from the mesh's own vertices: the handle sticks out along +x only and is
 * thin in y, so the largest |y| is the body's radius. */
static void test_mug(void **state)
{
    (void)state;
    const char *path = "/usr/share/mujoco/model/mug/mug.obj";
    hands_import_options io = hands_import_options_defaults();
    io.units = HANDS_UNIT_CM;
    io.up = HANDS_UP_Y;
    hands_mesh *m = NULL;
    hands_error err;
    if (hands_mesh_import(path, &io, &m, NULL, &err) != HANDS_OK) {
        print_message("skipped: %s\n", err.message);
        skip();
    }
    v3 lo, hi;
    bounds(m, &lo, &hi);
    double a = fmax(-lo.y, hi.y), h = hi.z - lo.z, vcyl = HANDS_PI * a * a * h;
    hands_classification c;
    assert_int_equal(hands_classify(m, NULL, &c, &err), HANDS_OK);
    print_message("mug: %s (IoU %.3f), %d parts; body %s r %.4f h %.4f IoU %.3f fraction %.3f; envelope %.1f cm^3, "
                  "solid %.1f cm^3, cylinder of the mesh (r %.4f h %.4f) %.1f cm^3\n",
                  hands_primitive_type_name(c.primitive.type), c.iou, c.part_count,
                  hands_primitive_type_name(c.parts[0].primitive.type), c.parts[0].primitive.dims[0],
                  c.parts[0].primitive.dims[1], c.parts[0].iou, c.parts[0].volume_fraction, 1e6 * c.envelope_volume,
                  1e6 * c.volume, a, h, 1e6 * vcyl);
    assert_true(c.part_count >= 2); /* the body and the handle */
    const hands_primitive *b = &c.parts[0].primitive;
    assert_int_equal(b->type, HANDS_PRIMITIVE_CYLINDER);
    assert_true(c.parts[0].iou >= 0.8);
    assert_true(b->dims[0] >= 0.035 && b->dims[0] <= 0.046); /* the body is 4.47 cm in radius */
    assert_true(b->dims[1] >= 0.069 && b->dims[1] <= 0.075); /* and 7.19 cm tall */
    v3 axis = quat_rotate(b->pose.rot, v3_make(0, 0, 1));
    assert_true(fabs(axis.z) > cos(3 * HANDS_PI / 180)); /* standing up */
    /* the mug is its body */
    assert_int_equal(c.primitive.type, HANDS_PRIMITIVE_CYLINDER);
    assert_near(c.iou, c.parts[0].iou, 0);
    /* the envelope: about the cylinder the body stands in (its rim and foot are rounded), plus
     * the handle; the hollow solid is well under half of it */
    int hi_part = c.part_count - 1;
    for (int i = 1; i < c.part_count; i++)
        if (c.parts[i].primitive.type == HANDS_PRIMITIVE_TORUS)
            hi_part = i;
    const hands_classify_part *hd = &c.parts[hi_part];
    assert_true(c.envelope_volume >= 0.9 * vcyl && c.envelope_volume <= vcyl + hd->volume);
    assert_true(c.volume < 0.4 * c.envelope_volume);
    /* the handle: a torus arc beside the body, its ring in the xz plane */
    print_message("mug handle: %s R %.4f r %.4f arc %.3f (%.0f deg) at (%.4f, %.4f, %.4f), IoU %.3f, fraction %.3f\n",
                  hands_primitive_type_name(hd->primitive.type), hd->primitive.dims[0], hd->primitive.dims[1], hd->arc,
                  hd->arc * 180 / HANDS_PI, hd->primitive.pose.pos.x, hd->primitive.pose.pos.y, hd->primitive.pose.pos.z,
                  hd->iou, hd->volume_fraction);
    assert_int_equal(hd->primitive.type, HANDS_PRIMITIVE_TORUS);
    assert_true(hd->arc > 0.5 * HANDS_PI && hd->arc < 2 * HANDS_PI); /* open where it meets the body */
    v3 ha = quat_rotate(hd->primitive.pose.rot, v3_make(0, 0, 1)), mid = quat_rotate(hd->primitive.pose.rot, v3_make(1, 0, 0));
    assert_true(fabs(ha.y) > cos(5 * HANDS_PI / 180));
    assert_true(mid.x > cos(30 * HANDS_PI / 180)); /* the arc bulges out along +x */
    assert_true(hd->primitive.pose.pos.x > a && hd->primitive.pose.pos.x < hi.x);
    assert_true(fabs(hd->primitive.pose.pos.y) < 0.002);
    assert_true(hd->volume_fraction > 0.03 && hd->volume_fraction < 0.1);
    hands_mesh_destroy(m);
}

static void test_box_and_bad_meshes(void **state)
{
    (void)state;
    hands_primitive box = {HANDS_PRIMITIVE_BLOCK, {0.1, 0.1, 0.1}, hands_transform_identity()};
    hands_mesh *m = make_mesh(&box, 3);
    hands_classification c;
    hands_error err;
    assert_int_equal(hands_classify(m, NULL, &c, NULL), HANDS_OK);
    assert_int_equal(c.primitive.type, HANDS_PRIMITIVE_BLOCK);
    assert_int_equal(c.part_count, 1);
    assert_near(c.volume, 1e-3, 1e-3 * 0.01);
    /* split into two open sub-meshes (as by material): still one piece */
    m->parts = realloc(m->parts, 2 * sizeof *m->parts);
    m->part_count = 2;
    m->parts[0].triangle_count = 6;
    m->parts[1] = m->parts[0];
    m->parts[1].first_triangle = 6;
    assert_int_equal(hands_classify(m, NULL, &c, NULL), HANDS_OK);
    assert_int_equal(c.part_count, 1);
    assert_int_equal(c.primitive.type, HANDS_PRIMITIVE_BLOCK);
    assert_false(c.used_hull);
    m->part_count = 1;
    m->parts[0].triangle_count = 12;
    /* flat: a single triangle encloses nothing */
    double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    int t[3] = {0, 1, 2};
    hands_mesh *flat = NULL;
    assert_int_equal(hands_mesh_create(3, v, 1, t, &flat, NULL), HANDS_OK);
    assert_int_equal(hands_classify(flat, NULL, &c, &err), HANDS_ERR_BAD_MESH);
    assert_non_null(strstr(err.message, "no volume"));
    /* open: the box without its top (triangles 2, 3) still classifies, through its hull */
    hands_mesh *open = NULL;
    assert_int_equal(hands_mesh_create(m->vertex_count, m->vertices, m->triangle_count, m->triangles, &open, NULL), HANDS_OK);
    memcpy(open->triangles + 6, open->triangles + 30, 6 * sizeof(int));
    open->triangle_count -= 2;
    open->parts[0].triangle_count -= 2;
    assert_int_equal(hands_classify(open, NULL, &c, &err), HANDS_OK);
    assert_true(c.used_hull);
    assert_int_equal(c.primitive.type, HANDS_PRIMITIVE_BLOCK);
    assert_near(c.volume, 1e-3, 1e-3 * 0.01);
    hands_mesh_destroy(open);
    hands_classify_options o = hands_classify_options_defaults();
    o.grid_cells = 2;
    assert_int_equal(hands_classify(m, &o, &c, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "grid_cells"));
    hands_mesh_destroy(m);
    hands_mesh_destroy(flat);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_shapes),
        cmocka_unit_test(test_iou_matches_monte_carlo),
        cmocka_unit_test(test_override_type_dims_pose),
        cmocka_unit_test(test_override_pose_fits_attributes),
        cmocka_unit_test(test_parts_of_body_and_handle),
        cmocka_unit_test(test_cup_with_a_torus_arc_handle),
        cmocka_unit_test(test_mug),
        cmocka_unit_test(test_box_and_bad_meshes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
