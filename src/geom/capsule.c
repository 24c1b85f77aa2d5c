/* Capsule-mesh distance, penetration depth and contact normal (measure documented at
 * hands_capsule_result in include/hands/query.h). */
#include "core/error.h"
#include "geom/bvh.h"
#include "geom/tri_dist.h"

/* Below this segment-surface distance (m) the segment counts as touching the surface. */
#define TOUCH_EPS 1e-12

/* Fills the result from the core point q, the surface point m, the normal and the distance;
 * the capsule point is q moved by the radius against the normal. */
static void finish(hands_capsule_result *out, const hands_bvh *bvh, v3 q, v3 m, v3 n, double distance,
                   double radius, int tri, hands_capsule_case kind)
{
    out->distance = distance;
    out->depth = distance < 0 ? -distance : 0.0;
    out->capsule_point = v3_madd(q, n, -radius);
    out->mesh_point = m;
    out->normal = n;
    out->triangle = bvh->tri_id[tri];
    out->kind = kind;
}

static v3 outward_normal(const hands_bvh *bvh, int tri)
{
    return v3_scale(hands__bvh_face_normal(bvh, tri), bvh->outward);
}

/* The segment touches the surface: the face normal, outward for a solid; for an open surface
 * turned toward the segment's midpoint. */
static void surface_case(const hands_bvh *bvh, const hands_capsule *cap, const hands__closest *c, double d,
                         hands_capsule_result *out)
{
    v3 s = v3_lerp(cap->p0, cap->p1, c->s), n = outward_normal(bvh, c->tri);
    if (!bvh->solid && v3_dot(n, v3_sub(v3_lerp(cap->p0, cap->p1, 0.5), c->q)) < 0)
        n = v3_neg(n);
    finish(out, bvh, s, c->q, n, d - cap->radius, cap->radius, c->tri, HANDS_CAPSULE_SURFACE);
}

/* The deepest inside sample so far. */
typedef struct deepest {
    double e; /* its distance below the surface (m), -1 while none */
    v3 q;
    hands__closest c;
} deepest;

/* Samples core point q; `near` is a surface point known to be near it (a crossing), which
 * bounds the search. */
static void sample(const hands_bvh *bvh, v3 q, v3 near, int side, deepest *best)
{
    if (side < 0)
        return;
    hands__closest c;
    double bound2 = v3_norm2(v3_sub(q, near));
    hands__bvh_closest_point(bvh, q, bound2 * (1 + 1e-9) + 1e-300, &c);
    if (c.tri < 0) /* rounding kept even the bounding point out: search everything */
        hands__bvh_closest_point(bvh, q, INFINITY, &c);
    if (c.d2 == 0 || !(side > 0 || hands__bvh_inside_at(bvh, q, &c)))
        return;
    double e = sqrt(c.d2);
    if (e > best->e)
        best->e = e, best->q = q, best->c = c;
}

/* The side of the surface the segment (direction d) is on just after (after = 1) or just
 * before crossing k: +1 inside, -1 outside, 0 unsure. On a closed, consistently wound surface a
 * crossing enters the solid where the segment runs against the outward normal. Unsure when it
 * runs almost along the face, or when another crossing has the same parameter (a point on a
 * shared edge, which a grazing segment may touch without entering): the point test decides. */
static int side_at(const hands_bvh *bvh, v3 d, const double *t, const int *tri, int n, int k, int after)
{
    if ((k > 0 && t[k - 1] == t[k]) || (k + 1 < n && t[k + 1] == t[k]))
        return 0;
    double dn = v3_dot(d, outward_normal(bvh, tri[k]));
    if (fabs(dn) <= 1e-9 * v3_norm(d))
        return 0;
    return (dn < 0) == (after != 0) ? 1 : -1;
}

static void deep_result(const hands_bvh *bvh, const hands_capsule *cap, const deepest *b, hands_capsule_case kind,
                        hands_capsule_result *out)
{
    v3 n = b->e > TOUCH_EPS ? v3_scale(v3_sub(b->c.q, b->q), 1.0 / b->e) : outward_normal(bvh, b->c.tri);
    finish(out, bvh, b->q, b->c.q, n, -(cap->radius + b->e), cap->radius, b->c.tri, kind);
}

/* If the segment crosses a solid's surface, samples its inside stretches and returns true. */
static bool crossing_case(const hands_bvh *bvh, const hands_capsule *cap, hands_capsule_result *out)
{
    double t[HANDS_CAPSULE_MAX_CROSSINGS];
    int tri[HANDS_CAPSULE_MAX_CROSSINGS];
    int n = hands__bvh_crossings(bvh, cap->p0, cap->p1, t, tri, HANDS_CAPSULE_MAX_CROSSINGS);
    if (n == 0)
        return false;
    deepest best = {.e = -1, .q = cap->p0};
    v3 d = v3_sub(cap->p1, cap->p0);
    if (t[0] > 0) { /* the stretch from p0: its end and its middle */
        int side = side_at(bvh, d, t, tri, n, 0, 0);
        v3 x = v3_lerp(cap->p0, cap->p1, t[0]);
        sample(bvh, cap->p0, x, side, &best);
        sample(bvh, v3_lerp(cap->p0, cap->p1, 0.5 * t[0]), x, side, &best);
    }
    for (int i = 0; i + 1 < n; i++)
        if (t[i + 1] > t[i]) /* equal parameters: one point met through a shared edge */
            sample(bvh, v3_lerp(cap->p0, cap->p1, 0.5 * (t[i] + t[i + 1])), v3_lerp(cap->p0, cap->p1, t[i]),
                   side_at(bvh, d, t, tri, n, i, 1), &best);
    /* The stretch to p1: its middle and its end. With the list full, it is unknown. */
    if (t[n - 1] < 1 && n < HANDS_CAPSULE_MAX_CROSSINGS) {
        int side = side_at(bvh, d, t, tri, n, n - 1, 1);
        v3 x = v3_lerp(cap->p0, cap->p1, t[n - 1]);
        sample(bvh, v3_lerp(cap->p0, cap->p1, 0.5 * (t[n - 1] + 1)), x, side, &best);
        sample(bvh, cap->p1, x, side, &best);
    }
    if (best.e >= 0) {
        deep_result(bvh, cap, &best, HANDS_CAPSULE_CROSSING, out);
        return true;
    }
    /* Grazing: no sample lies inside. */
    v3 x = v3_lerp(cap->p0, cap->p1, t[0]);
    finish(out, bvh, x, x, outward_normal(bvh, tri[0]), -cap->radius, cap->radius, tri[0], HANDS_CAPSULE_CROSSING);
    return true;
}

static hands_status check(const hands_bvh *bvh, const hands_capsule *cap, const hands_capsule_result *out,
                          hands_error *err)
{
    if (!bvh || !cap || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "capsule query: bvh, capsule or out is NULL");
    if (!hands__bvh_in_range(cap->p0) || !hands__bvh_in_range(cap->p1) || !isfinite(cap->radius))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "capsule query: a coordinate is not finite or lies 1e15 m or more from the origin");
    if (cap->radius < 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "capsule query: radius %g is negative", cap->radius);
    return HANDS_OK;
}

hands_status hands_mesh_capsule_query(const hands_bvh *bvh, const hands_capsule *cap, hands_capsule_result *out,
                                      hands_error *err)
{
    hands_status st = check(bvh, cap, out, err);
    if (st)
        return st;
    hands__closest c;
    hands__bvh_closest_segment(bvh, cap->p0, cap->p1, &c);
    double d = sqrt(c.d2);
    out->segment_distance = d;
    if (c.d2 == 0 && bvh->solid && crossing_case(bvh, cap, out))
        return HANDS_OK;
    if (c.d2 == 0 && !bvh->solid) { /* an open surface: contact at the first crossing, if any */
        double t;
        int tri;
        if (hands__bvh_crossings(bvh, cap->p0, cap->p1, &t, &tri, 1))
            c.s = t, c.q = v3_lerp(cap->p0, cap->p1, t), c.tri = tri, c.feature = HANDS__TRI_FACE;
    }
    if (d < TOUCH_EPS) {
        surface_case(bvh, cap, &c, d, out);
        return HANDS_OK;
    }
    v3 s = v3_lerp(cap->p0, cap->p1, c.s);
    if (!bvh->solid || !hands__bvh_inside_at(bvh, s, &c)) {
        finish(out, bvh, s, c.q, v3_scale(v3_sub(s, c.q), 1.0 / d), d - cap->radius, cap->radius, c.tri,
               HANDS_CAPSULE_OUTSIDE);
        return HANDS_OK;
    }
    /* Wholly inside: one stretch, its ends and its middle. */
    deepest best = {.e = -1, .q = cap->p0};
    sample(bvh, cap->p0, c.q, 1, &best);
    sample(bvh, v3_lerp(cap->p0, cap->p1, 0.5), c.q, 1, &best);
    sample(bvh, cap->p1, c.q, 1, &best);
    if (best.e < 0) /* both ends on the surface yet no crossing: rounding; call it touching */
        surface_case(bvh, cap, &c, d, out);
    else
        deep_result(bvh, cap, &best, HANDS_CAPSULE_INSIDE, out);
    return HANDS_OK;
}
