/* Grasp quality (quality.h): the primitive wrenches worked out by hand; Q1 and the volume of a
 * frictionless box grasp from the direct-sum rule (docs/quality.md); Q1 of six frictional
 * contacts on a unit sphere worked out by hand and checked against a dense search over
 * directions; Q1 against an enumeration of every 6-subset of the wrenches (no qhull, no LP);
 * the whole-hull and grown-hull paths against each other; invariances; grasps that are not
 * force closure, degenerate input, and bad input. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

#include "hands/quality.h"

#define PI 3.14159265358979323846

static hands_vec3 v(double x, double y, double z) { return (hands_vec3){x, y, z}; }
static hands_vec3 neg(hands_vec3 a) { return v(-a.x, -a.y, -a.z); }

/* A grasp of n contacts and the options most tests use: torque scale 1. */
typedef struct grasp {
    hands_vec3 p[64], n[64];
    int count;
    hands_quality_input in;
    hands_quality_options o;
} grasp;

static void grasp_init(grasp *g, double mu)
{
    memset(g, 0, sizeof *g);
    g->o = hands_quality_options_defaults();
    g->o.friction = mu;
    g->o.torque_scale = 1;
}

static void grasp_add(grasp *g, hands_vec3 p, hands_vec3 n)
{
    g->p[g->count] = p, g->n[g->count] = n, g->count++;
    g->in = (hands_quality_input){g->count, g->p, g->n, {0, 0, 0}, NULL, 0};
}

/* A contact on the unit sphere about the origin at unit p, pushing toward the centre. */
static void sphere_add(grasp *g, hands_vec3 p) { grasp_add(g, p, neg(p)); }

static hands_quality eval(grasp *g, bool volume)
{
    hands_quality q;
    hands_error e;
    g->o.volume = volume;
    hands_status st = hands_quality_evaluate(&g->in, &g->o, &q, &e);
    if (st != HANDS_OK)
        fail_msg("evaluate: %s", e.message);
    return q;
}

static int wrenches(grasp *g, double *w, int cap)
{
    int n = 0;
    assert_int_equal(hands_quality_wrenches(&g->in, &g->o, w, cap, &n, NULL, NULL), HANDS_OK);
    return n;
}

/* h(u) = max over the wrenches of u . w: the hull's support function. */
static double support(const double *w, int n, const double *u)
{
    double h = -INFINITY;
    for (int i = 0; i < n; i++) {
        double d = 0;
        for (int k = 0; k < 6; k++)
            d += u[k] * w[6 * i + k];
        h = fmax(h, d);
    }
    return h;
}

/* ---- wrenches ---------------------------------------------------------------------------- */

static void test_defaults(void **state)
{
    (void)state;
    hands_quality_options o = hands_quality_options_defaults();
    assert_near(o.friction, 0.5, 0);
    assert_int_equal(o.cone_edges, 8);
    assert_near(o.torque_scale, 0, 0);
    assert_near(o.tolerance, 1e-9, 0);
    assert_true(o.volume);
}

/* The top of the unit sphere pushed down, mu 0.5: GraspIt!'s frame gives t1 = n x X = (0,-1,0),
 * t2 = n x t1 = (-1,0,0). Edge 0: f = (0,-mu,-1), r x f = (0,0,1) x f = (mu,0,0); edge 2:
 * f = (-mu,0,-1), r x f = (0,-mu,0). Torques over the scale, here 2: the object points are
 * 2 m from the centre. A normal along X takes t1 = n x Z instead: n = (-1,0,0) gives
 * t1 = (0,1,0), edge 0 the force (-1, mu, 0). */
static void test_wrenches_by_hand(void **state)
{
    (void)state;
    grasp g;
    grasp_init(&g, 0.5);
    g.o.torque_scale = 0;
    sphere_add(&g, v(0, 0, 1));
    sphere_add(&g, v(1, 0, 0));
    hands_vec3 obj[2] = {{0, 0, 2}, {0, -1.2, 1.6}}; /* both 2 m from the centre */
    g.in.object_points = obj, g.in.object_point_count = 2;
    double w[6 * 16], scale = 0;
    int n = 0;
    assert_no_allocation(assert_int_equal(hands_quality_wrenches(&g.in, &g.o, w, 16, &n, &scale, NULL), HANDS_OK));
    assert_int_equal(n, 16);
    assert_near(scale, 2, 1e-15);
    const double e0[6] = {0, -0.5, -1, 0.25, 0, 0}, e2[6] = {-0.5, 0, -1, 0, -0.25, 0};
    const double x0[3] = {-1, 0.5, 0};
    for (int k = 0; k < 6; k++) {
        assert_near(w[k], e0[k], 1e-15);
        assert_near(w[12 + k], e2[k], 1e-15);
    }
    for (int k = 0; k < 3; k++)
        assert_near(w[48 + k], x0[k], 1e-15);
    /* every edge: normal component 1 (unit normal force), tangential mu */
    for (int i = 0; i < n; i++) {
        const double *f = w + 6 * i;
        hands_vec3 nn = g.n[i / 8];
        double normal = f[0] * nn.x + f[1] * nn.y + f[2] * nn.z;
        assert_near(normal, 1, 1e-15);
        assert_near(f[0] * f[0] + f[1] * f[1] + f[2] * f[2], 1 + 0.25, 1e-14);
    }
    /* no object points: the farthest contact sets the scale; frictionless: one wrench each */
    g.in.object_points = NULL, g.in.object_point_count = 0;
    g.o.friction = 0;
    assert_int_equal(hands_quality_wrenches(&g.in, &g.o, w, 16, &n, &scale, NULL), HANDS_OK);
    assert_int_equal(n, 2);
    assert_near(scale, 1, 1e-15);
}

/* ---- worked by hand ---------------------------------------------------------------------- */

/* Twelve frictionless contacts on the cube [-1,1]^3 in opposed, collinear pairs: on the x faces
 * at (y, z) = (+-h, 0), the y faces at (x, z) = (0, +-h), the z faces at (x, y) = (+-h, 0).
 * Torque scale sqrt 3 (the corners), k = h / sqrt 3. The wrenches are +-(-1,0,0, 0,0,+-k) and
 * the like: three rectangles [-1,1] x [-k,k] in the orthogonal planes (fx, tz), (fy, tx),
 * (fz, ty). The hull is their direct sum, whose support is the largest of theirs, so
 * 1/Q1^2 = 3/k^2 (each rectangle's inradius is k < 1): Q1 = k / sqrt 3 = h / 3; and its volume
 * is 2! 2! 2! / 6! times the product of the areas (4k)^3. docs/quality.md works it out. */
static void box_grasp(grasp *g, double h)
{
    grasp_init(g, 0);
    g->o.torque_scale = 0;
    for (int s = -1; s <= 1; s += 2)
        for (int t = -1; t <= 1; t += 2) {
            grasp_add(g, v(s, t * h, 0), v(-s, 0, 0));
            grasp_add(g, v(0, s, t * h), v(0, -s, 0));
            grasp_add(g, v(t * h, 0, s), v(0, 0, -s));
        }
    static hands_vec3 corners[8];
    for (int i = 0; i < 8; i++)
        corners[i] = v(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
    g->in.object_points = corners, g->in.object_point_count = 8;
}

static void test_box_by_hand(void **state)
{
    (void)state;
    const double h = 0.6, k = h / sqrt(3);
    grasp g;
    box_grasp(&g, h);
    for (int volume = 0; volume < 2; volume++) {
        hands_quality q = eval(&g, volume);
        assert_true(q.force_closure);
        assert_int_equal(q.wrench_count, 12);
        assert_int_equal(q.rank, 6);
        assert_near(q.torque_scale, sqrt(3), 1e-15);
        assert_near(q.q1, h / 3, 1e-9);
        if (volume)
            assert_near(q.gws_volume, 8.0 / 720 * pow(4 * k, 3), 1e-9);
        /* the weakest direction: 1/sqrt 3 in each plane, along a rectangle's short side */
        for (int a = 0; a < 3; a++) {
            double tk[3] = {q.weakest[5], q.weakest[3], q.weakest[4]}; /* tz, tx, ty */
            assert_near(fabs(tk[a]), 1 / sqrt(3), 1e-9);
            assert_near(q.weakest[a], 0, 1e-9);
        }
    }
}

/* Six contacts on the unit sphere at +-X, +-Y, +-Z, friction mu, torque scale 1. A wrench is
 * (-p + mu d, mu p x d) for contact p and edge d; u . w = -F.p + mu d.(F + T x p) for
 * u = (F, T). The pure torque T = (1,1,1)/sqrt 3 gives at every contact a vector T x p of
 * length sqrt(2/3) along a diagonal of the contact's tangent plane, which is an edge of the
 * 8-edge cone (GraspIt!'s frames put the edges along the axes and diagonals there), so
 * h(u) = mu sqrt(2/3); with 4 edges (axes only) the best edge is 45 degrees off: mu / sqrt 3.
 * That the minimum over all directions is there is checked below by a dense search. */
static void octahedron(grasp *g, double mu, int edges)
{
    grasp_init(g, mu);
    g->o.cone_edges = edges;
    for (int a = 0; a < 3; a++)
        for (int s = -1; s <= 1; s += 2)
            sphere_add(g, v(a == 0 ? s : 0, a == 1 ? s : 0, a == 2 ? s : 0));
}

/* A random unit 6-vector (Gaussian directions). */
static void random_direction(test_rng *r, double *u)
{
    double len = 0;
    for (int k = 0; k < 6; k++) {
        double a = test_rng_uniform(r, 1e-12, 1), b = test_rng_uniform(r, 0, 2 * PI);
        u[k] = sqrt(-2 * log(a)) * cos(b);
        len += u[k] * u[k];
    }
    for (int k = 0; k < 6; k++)
        u[k] /= sqrt(len);
}

/* The least support over unit directions, searched: many random directions, then the best few
 * refined by random steps that shrink. An upper bound of Q1 that comes down toward it (slowly:
 * the support has a corner at its minimum). */
static double searched_q1(const double *w, int n, test_rng *r)
{
    enum { SAMPLES = 40000, KEEP = 24, STEPS = 4000 };
    double best[KEEP][6], val[KEEP];
    for (int i = 0; i < KEEP; i++)
        val[i] = INFINITY;
    for (int s = 0; s < SAMPLES; s++) {
        double u[6];
        random_direction(r, u);
        double h = support(w, n, u);
        int worst = 0;
        for (int i = 1; i < KEEP; i++)
            if (val[i] > val[worst])
                worst = i;
        if (h < val[worst])
            val[worst] = h, memcpy(best[worst], u, sizeof u);
    }
    double least = INFINITY;
    for (int i = 0; i < KEEP; i++) {
        double step = 0.2;
        for (int t = 0; t < STEPS; t++, step *= 0.997) {
            double u[6], d[6], len = 0;
            random_direction(r, d);
            for (int k = 0; k < 6; k++)
                u[k] = best[i][k] + step * d[k], len += u[k] * u[k];
            for (int k = 0; k < 6; k++)
                u[k] /= sqrt(len);
            double h = support(w, n, u);
            if (h < val[i])
                val[i] = h, memcpy(best[i], u, sizeof u);
        }
        least = fmin(least, val[i]);
    }
    return least;
}

static void test_sphere_by_hand(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 13);
    const double mus[3] = {0.2, 0.5, 1.0};
    for (int m = 0; m < 3; m++)
        for (int edges = 4; edges <= 8; edges += 4) {
            grasp g;
            octahedron(&g, mus[m], edges);
            double expect = mus[m] * (edges == 8 ? sqrt(2.0 / 3) : 1 / sqrt(3));
            double w[6 * 48];
            int n = wrenches(&g, w, 48);
            const double u[6] = {0, 0, 0, 1 / sqrt(3), 1 / sqrt(3), 1 / sqrt(3)};
            assert_near(support(w, n, u), expect, 1e-12); /* the hand calculation, on our wrenches */
            for (int volume = 0; volume < 2; volume++) {
                hands_quality q = eval(&g, volume);
                assert_true(q.force_closure);
                assert_near(q.q1, expect, 1e-6);
                /* nearest facet: a pure torque about a body diagonal */
                for (int k = 0; k < 3; k++) {
                    assert_near(q.weakest[k], 0, 1e-6);
                    assert_near(fabs(q.weakest[3 + k]), 1 / sqrt(3), 1e-6);
                }
            }
            /* no direction the search finds has a lower support; it comes down to Q1 */
            double s = searched_q1(w, n, &r);
            assert_true(s >= expect - 1e-12);
            assert_true(s <= expect * 1.01);
        }
}

/* ---- brute force: every 6-subset ------------------------------------------------------------ */

/* Solves m a = 1 (6 x 6, rows the wrenches) by elimination with partial pivoting; false when
 * the rows are (nearly) dependent or their hyperplane passes (nearly) through the origin. */
static bool plane_through(double m[6][6], double *a)
{
    double b[6] = {1, 1, 1, 1, 1, 1};
    for (int c = 0; c < 6; c++) {
        int p = c;
        for (int rr = c + 1; rr < 6; rr++)
            if (fabs(m[rr][c]) > fabs(m[p][c]))
                p = rr;
        if (fabs(m[p][c]) < 1e-10)
            return false;
        for (int k = 0; k < 6; k++) {
            double t = m[c][k];
            m[c][k] = m[p][k], m[p][k] = t;
        }
        double t = b[c];
        b[c] = b[p], b[p] = t;
        for (int rr = c + 1; rr < 6; rr++) {
            double f = m[rr][c] / m[c][c];
            for (int k = c; k < 6; k++)
                m[rr][k] -= f * m[c][k];
            b[rr] -= f * b[c];
        }
    }
    for (int c = 5; c >= 0; c--) {
        double s = b[c];
        for (int k = c + 1; k < 6; k++)
            s -= m[c][k] * a[k];
        a[c] = s / m[c][c];
    }
    return true;
}

/* Q1 as the least distance 1/|a| over the hyperplanes a.w = 1 through six of the wrenches that
 * no wrench lies beyond: when the origin is strictly inside, these are exactly the facets'
 * hyperplanes. No hull, no LP: C(n, 6) small solves. */
static double enumerated_q1(const double *w, int n)
{
    int idx[6] = {0, 1, 2, 3, 4, 5};
    double least = INFINITY;
    for (;;) {
        double m[6][6], a[6];
        for (int i = 0; i < 6; i++)
            memcpy(m[i], w + 6 * idx[i], sizeof m[i]);
        if (plane_through(m, a) && support(w, n, a) <= 1 + 1e-9) {
            double len = 0;
            for (int k = 0; k < 6; k++)
                len += a[k] * a[k];
            least = fmin(least, 1 / sqrt(len));
        }
        int i = 5;
        while (i >= 0 && idx[i] == n - 6 + i)
            i--;
        if (i < 0)
            break;
        idx[i]++;
        for (int j = i + 1; j < 6; j++)
            idx[j] = idx[j - 1] + 1;
    }
    return least;
}

static hands_vec3 rotate(hands_quat q, hands_vec3 p)
{
    double cx = q.y * p.z - q.z * p.y, cy = q.z * p.x - q.x * p.z, cz = q.x * p.y - q.y * p.x;
    double dx = q.y * cz - q.z * cy, dy = q.z * cx - q.x * cz, dz = q.x * cy - q.y * cx;
    return v(p.x + 2 * (q.w * cx + dx), p.y + 2 * (q.w * cy + dy), p.z + 2 * (q.w * cz + dz));
}

static hands_quat random_rotation(test_rng *r)
{
    double u[4], len = 0;
    for (int k = 0; k < 4; k++)
        u[k] = test_rng_uniform(r, -1, 1), len += u[k] * u[k];
    len = sqrt(len);
    return (hands_quat){u[0] / len, u[1] / len, u[2] / len, u[3] / len};
}

/* Three contacts 120 degrees apart on the equator, then four at a tetrahedron's corners turned
 * and moved at random (so that the tangent frames and the data are generic). */
static void test_enumeration(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 7);
    for (int c = 0; c < 4; c++) {
        grasp g;
        grasp_init(&g, c == 0 ? 0.5 : test_rng_uniform(&r, 0.3, 1));
        if (c == 0) {
            for (int i = 0; i < 3; i++)
                sphere_add(&g, v(cos(2 * PI * i / 3), sin(2 * PI * i / 3), 0));
        } else {
            hands_quat q = random_rotation(&r);
            hands_vec3 shift = test_rng_point(&r, v(-1, -1, -1), v(1, 1, 1), 0);
            const double s = 1 / sqrt(3);
            hands_vec3 corner[4] = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
            for (int i = 0; i < 4; i++) {
                hands_vec3 p = rotate(q, corner[i]);
                grasp_add(&g, v(p.x + shift.x, p.y + shift.y, p.z + shift.z), neg(p));
            }
            g.in.centre_of_mass = shift;
        }
        double w[6 * 32];
        int n = wrenches(&g, w, 32);
        double expect = enumerated_q1(w, n);
        for (int volume = 0; volume < 2; volume++) {
            hands_quality q = eval(&g, volume);
            assert_true(q.force_closure);
            assert_near(q.q1, expect, 1e-9);
            assert_near(support(w, n, q.weakest), q.q1, 1e-9); /* the facet supports the hull */
        }
    }
}

/* ---- the two paths, invariances ------------------------------------------------------------- */

/* Random five-contact grasps of a unit sphere, half of them on one half of it (some force
 * closure, some not): the grown hull
 * (no volume) and the whole hull agree; so do translated, rescaled (metres to millimetres,
 * default torque scale) and outward-normal copies. */
static void test_paths_and_invariance(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 11);
    int closed = 0;
    for (int t = 0; t < 40; t++) {
        grasp g, h;
        grasp_init(&g, test_rng_uniform(&r, 0.2, 1));
        g.o.torque_scale = 0;
        for (int i = 0; i < 5; i++) {
            double u[6];
            random_direction(&r, u);
            double len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            /* every other grasp on one half of the sphere: fewer of those hold */
            sphere_add(&g, v((t % 2 ? fabs(u[0]) : u[0]) / len, u[1] / len, u[2] / len));
        }
        hands_quality a = eval(&g, false), b = eval(&g, true);
        assert_int_equal(a.force_closure, b.force_closure);
        assert_near(a.q1, b.q1, 1e-9);
        closed += b.force_closure;
        /* 1000 times the size, 0.3 m away, the normals outward: the same numbers */
        h = g;
        for (int i = 0; i < 5; i++) {
            h.p[i] = v(1000 * g.p[i].x + 300, 1000 * g.p[i].y - 300, 1000 * g.p[i].z + 100);
            h.n[i] = neg(g.n[i]);
        }
        h.in.points = h.p, h.in.normals = h.n;
        h.in.centre_of_mass = v(300, -300, 100);
        hands_quality c = eval(&h, true);
        assert_int_equal(c.force_closure, b.force_closure);
        assert_near(c.q1, b.q1, 1e-9);
        assert_near(c.gws_volume, b.gws_volume, 1e-9 * (1 + b.gws_volume));
    }
    assert_true(closed > 5 && closed < 35); /* both kinds were tried */
}

/* Two threads evaluating the same grasps at once get what one thread got alone: each call has
 * its own qhull state. */
#define THREAD_GRASPS 12

typedef struct thread_job {
    grasp g[THREAD_GRASPS];
    hands_quality q[THREAD_GRASPS][2];
} thread_job;

static void *thread_run(void *arg)
{
    thread_job *j = arg;
    for (int i = 0; i < THREAD_GRASPS; i++)
        for (int volume = 0; volume < 2; volume++) {
            j->g[i].o.volume = volume;
            hands_quality_evaluate(&j->g[i].in, &j->g[i].o, &j->q[i][volume], NULL);
        }
    return NULL;
}

static void test_threads(void **state)
{
    (void)state;
    static thread_job jobs[2];
    test_rng r;
    test_rng_seed(&r, 5);
    for (int i = 0; i < THREAD_GRASPS; i++) {
        grasp *g = &jobs[0].g[i];
        grasp_init(g, 0.5);
        for (int c = 0; c < 5; c++) {
            double u[6];
            random_direction(&r, u);
            double len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            sphere_add(g, v(u[0] / len, u[1] / len, u[2] / len));
        }
    }
    jobs[1] = jobs[0];
    for (int k = 0; k < 2; k++) /* the copies' inputs point at their own arrays */
        for (int i = 0; i < THREAD_GRASPS; i++)
            jobs[k].g[i].in.points = jobs[k].g[i].p, jobs[k].g[i].in.normals = jobs[k].g[i].n;
    hands_quality alone[THREAD_GRASPS][2];
    for (int i = 0; i < THREAD_GRASPS; i++)
        for (int volume = 0; volume < 2; volume++)
            alone[i][volume] = eval(&jobs[0].g[i], volume);
    pthread_t th[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&th[k], NULL, thread_run, &jobs[k]), 0);
    for (int k = 0; k < 2; k++)
        pthread_join(th[k], NULL);
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < THREAD_GRASPS; i++)
            for (int volume = 0; volume < 2; volume++) {
                assert_int_equal(jobs[k].q[i][volume].force_closure, alone[i][volume].force_closure);
                assert_near(jobs[k].q[i][volume].q1, alone[i][volume].q1, 1e-9);
                assert_near(jobs[k].q[i][volume].gws_volume, alone[i][volume].gws_volume, 1e-9);
            }
}

/* ---- not force closure, degenerate input ----------------------------------------------------- */

/* Two opposite contacts: every wrench has no torque about the line between them (p x d is
 * perpendicular to p), so the wrenches span 5 dimensions. */
static void test_two_opposite(void **state)
{
    (void)state;
    grasp g;
    grasp_init(&g, 1);
    sphere_add(&g, v(0, 0, 1));
    sphere_add(&g, v(0, 0, -1));
    for (int volume = 0; volume < 2; volume++) {
        hands_quality q = eval(&g, volume);
        assert_false(q.force_closure);
        assert_near(q.q1, 0, 0);
        assert_near(q.gws_volume, 0, 0);
        assert_int_equal(q.rank, 5);
        assert_int_equal(q.wrench_count, 16);
    }
}

/* Five contacts on one side: every normal has n.x <= -0.6 and mu 0.5 adds at most 0.5 * 0.8
 * to f.x, so f.x <= -0.2 for every wrench: the hyperplane f.x = 0 has them all on one side.
 * The hull has volume, but Q1 = 0. */
static void test_one_side(void **state)
{
    (void)state;
    grasp g;
    grasp_init(&g, 0.5);
    const hands_vec3 p[5] = {{1, 0, 0}, {0.8, 0.6, 0}, {0.8, -0.6, 0}, {0.8, 0, 0.6}, {0.6, 0, -0.8}};
    for (int i = 0; i < 5; i++)
        sphere_add(&g, p[i]);
    for (int volume = 0; volume < 2; volume++) {
        hands_quality q = eval(&g, volume);
        assert_false(q.force_closure);
        assert_near(q.q1, 0, 0);
        assert_int_equal(q.rank, 6);
        for (int k = 0; k < 6; k++)
            assert_near(q.weakest[k], 0, 0);
        if (volume)
            assert_true(q.gws_volume > 0);
    }
}

/* Degenerate sets, none force closure, none an error: no contacts; one contact (its torques
 * are r x f, linear in f: rank 3); six frictionless contacts (6 wrenches < 7); contacts all in
 * one plane without friction, pushing toward the centre (forces in the plane, no torques: rank 2); every
 * contact at one point; four contacts on a line. */
static void test_degenerate(void **state)
{
    (void)state;
    grasp g;
    grasp_init(&g, 0.5);
    hands_quality q = eval(&g, true);
    assert_false(q.force_closure);
    assert_int_equal(q.wrench_count, 0);

    sphere_add(&g, v(0, 0, 1));
    q = eval(&g, true);
    assert_false(q.force_closure);
    assert_int_equal(q.rank, 3);

    octahedron(&g, 0, 8);
    q = eval(&g, true);
    assert_false(q.force_closure);
    assert_int_equal(q.wrench_count, 6);

    grasp_init(&g, 0);
    for (int i = 0; i < 8; i++)
        sphere_add(&g, v(cos(2 * PI * i / 8), sin(2 * PI * i / 8), 0));
    q = eval(&g, true);
    assert_false(q.force_closure);
    assert_int_equal(q.rank, 2);

    grasp_init(&g, 0.5);
    for (int i = 0; i < 4; i++)
        grasp_add(&g, v(0, 0, 1), i % 2 ? v(0, 0, -1) : v(0, 0.6, -0.8));
    q = eval(&g, true);
    assert_false(q.force_closure);
    assert_int_equal(q.rank, 3);

    grasp_init(&g, 0.5);
    for (int i = 0; i < 4; i++)
        grasp_add(&g, v(0, 0, i - 1.5), i % 2 ? v(1, 0, 0) : v(-1, 0, 0));
    for (int volume = 0; volume < 2; volume++) {
        q = eval(&g, volume);
        assert_false(q.force_closure);
        assert_near(q.q1, 0, 0);
    }
}

/* Each contact of the sphere grasp above doubled 1e-14 m away: qhull's fast options fail on
 * such input (precision, topology, wide-facet errors), and the library falls back to merged
 * facets and then joggled input, and from the grown hull to the whole one. The same Q1. */
static void doubled_octahedron(grasp *g, double eps)
{
    grasp h;
    octahedron(&h, 0.5, 8);
    *g = h;
    g->count = 0;
    for (int i = 0; i < 6; i++) {
        grasp_add(g, h.p[i], h.n[i]);
        grasp_add(g, v(h.p[i].x + eps * (i + 1), h.p[i].y - eps * (2 * i + 1), h.p[i].z + eps * 0.5 * i), h.n[i]);
    }
}

static void test_fallbacks(void **state)
{
    (void)state;
    const double eps[3] = {1e-8, 1e-12, 1e-14};
    for (int k = 0; k < 3; k++) {
        grasp g;
        doubled_octahedron(&g, eps[k]);
        for (int volume = 0; volume < 2; volume++) {
            hands_quality q = eval(&g, volume);
            assert_true(q.force_closure);
            assert_int_equal(q.wrench_count, 96);
            assert_near(q.q1, 0.5 * sqrt(2.0 / 3), 1e-6);
        }
    }
}

/* Nothing reaches stdout or stderr, from degenerate and symmetric hulls (where qhull complains
 * and the library retries) alike. */
static void test_silent(void **state)
{
    (void)state;
    fflush(stdout);
    fflush(stderr);
    FILE *tmp = tmpfile();
    assert_non_null(tmp);
    int out = dup(1), errfd = dup(2);
    dup2(fileno(tmp), 1);
    dup2(fileno(tmp), 2);
    grasp g;
    box_grasp(&g, 0.6);
    hands_quality q1 = eval(&g, true);
    octahedron(&g, 0.5, 8);
    hands_quality q2 = eval(&g, true), q3 = eval(&g, false);
    doubled_octahedron(&g, 1e-14);
    hands_quality q4 = eval(&g, true), q5 = eval(&g, false);
    grasp_init(&g, 0.5);
    for (int i = 0; i < 4; i++)
        grasp_add(&g, v(0, 0, i - 1.5), i % 2 ? v(1, 0, 0) : v(-1, 0, 0));
    eval(&g, true);
    fflush(stdout);
    fflush(stderr);
    dup2(out, 1);
    dup2(errfd, 2);
    close(out);
    close(errfd);
    fseek(tmp, 0, SEEK_END);
    long size = ftell(tmp);
    fclose(tmp);
    assert_int_equal(size, 0);
    assert_true(q1.force_closure && q2.force_closure && q3.force_closure && q4.force_closure && q5.force_closure);
}

/* ---- bad input ------------------------------------------------------------------------------- */

static void expect_error(grasp *g, hands_status code, const char *words)
{
    hands_quality q;
    hands_error e;
    assert_int_equal(hands_quality_evaluate(&g->in, &g->o, &q, &e), code);
    assert_int_equal(e.code, code);
    if (!strstr(e.message, words))
        fail_msg("\"%s\" does not say \"%s\"", e.message, words);
}

static void test_bad_input(void **state)
{
    (void)state;
    grasp g, b;
    octahedron(&g, 0.5, 8);
    hands_quality q;
    double w[6];
    int n;
    assert_int_equal(hands_quality_evaluate(NULL, NULL, &q, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_quality_evaluate(&g.in, NULL, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_quality_wrenches(&g.in, NULL, NULL, 4, &n, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_quality_wrenches(&g.in, NULL, w, 1, NULL, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_quality_wrenches(&g.in, NULL, w, 1, &n, NULL, NULL), HANDS_ERR_LIMIT);
    assert_int_equal(hands_quality_evaluate(&g.in, NULL, &q, NULL), HANDS_OK); /* NULL options: defaults */

    b = g, b.in.points = b.p, b.in.normals = b.n;
    b.p[2].y = NAN;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "contact 2's point (0, nan, 0) is not finite");
    b = g, b.in.points = b.p, b.in.normals = b.n;
    b.n[4] = v(0, 0, INFINITY);
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "contact 4's normal (0, 0, inf) is not finite");
    b = g, b.in.points = b.p, b.in.normals = b.n;
    b.n[1] = v(0.5, 0, 0);
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "contact 1's normal (0.5, 0, 0) has length 0.5, not 1");
    b = g;
    b.in.centre_of_mass.x = NAN;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "centre of mass (nan, 0, 0)");
    b = g;
    hands_vec3 obj[2] = {{0, 0, 1}, {NAN, 0, 0}};
    b.o.torque_scale = 0, b.in.object_points = obj, b.in.object_point_count = 2;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "object point 1 (nan, 0, 0)");
    b = g, b.in.object_points = NULL, b.in.object_point_count = 3;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "NULL object points");
    b = g, b.in.points = NULL;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "NULL contact points");
    b = g, b.in.contact_count = -1;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "-1 contacts");
    b = g, b.in.contact_count = HANDS_QUALITY_MAX_CONTACTS + 1;
    expect_error(&b, HANDS_ERR_LIMIT, "more than");
    b = g, b.o.friction = -0.1;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "friction -0.1");
    b = g, b.o.friction = NAN;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "friction nan");
    b = g, b.o.cone_edges = 2;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "cone_edges 2");
    b = g, b.o.cone_edges = HANDS_QUALITY_MAX_EDGES + 1;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "cone_edges 65");
    b = g, b.o.torque_scale = -1;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "torque_scale -1");
    b = g, b.o.torque_scale = INFINITY;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "torque_scale inf");
    b = g, b.o.tolerance = NAN;
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "tolerance nan");
    /* every point at the centre of mass: no torque scale to divide by */
    grasp_init(&b, 0.5);
    b.o.torque_scale = 0;
    grasp_add(&b, v(0, 0, 0), v(0, 0, 1));
    expect_error(&b, HANDS_ERR_INVALID_ARGUMENT, "torque scale is 0");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),    cmocka_unit_test(test_wrenches_by_hand),
        cmocka_unit_test(test_box_by_hand), cmocka_unit_test(test_sphere_by_hand),
        cmocka_unit_test(test_enumeration), cmocka_unit_test(test_paths_and_invariance),
        cmocka_unit_test(test_two_opposite), cmocka_unit_test(test_one_side),
        cmocka_unit_test(test_degenerate),  cmocka_unit_test(test_fallbacks),
        cmocka_unit_test(test_threads),     cmocka_unit_test(test_silent),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
