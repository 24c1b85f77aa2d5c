/* Balanced contact forces (balance.h): the least net wrench over the friction cones' edges, by
 * accelerated projected gradient (FISTA) on the set where the driven contacts' normal forces sum
 * to 1, the fixed ones' at most 1, and every edge's weight is >= 0. */
#include <math.h>
#include <string.h>

#include "sim/balance.h"

#define VARS (SIM_BALANCE_MAX_CONTACTS * SIM_BALANCE_EDGES)
#define ITERATIONS 400
#define CAPACITY_STEPS 10 /* bisection: to 1/1024 of the unit */
#define CAPACITY_ITERATIONS 150 /* each from the last step's answer */
#define SPREAD 1e-2 /* the driven forces' own weight in the objective: the load spreads over the digits
                     (and the answer is unique) at a net wrench of a few thousandths */

typedef struct problem {
    int n;             /* variables: contacts x edges */
    double a[VARS][6]; /* each edge's wrench per newton of normal force */
    unsigned char driven[VARS];
    int driven_count;
    double external[6]; /* a wrench on the object the forces must also balance */
    double spread;      /* SPREAD, or 0 for a plain test of feasibility */
    double lipschitz;   /* the largest eigenvalue of A A^T (largest_eigenvalue) */
} problem;

static void tangents(v3 n, v3 *t1, v3 *t2)
{
    v3 h = fabs(n.x) < 0.9 ? v3_make(1, 0, 0) : v3_make(0, 1, 0);
    *t1 = v3_normalize_or(v3_cross(n, h), v3_make(0, 0, 1));
    *t2 = v3_cross(n, *t1);
}

/* Edge e of contact c: the force into the object with unit normal part. */
static v3 edge(const sim_contact *c, int e, double friction)
{
    v3 t1, t2;
    tangents(c->normal, &t1, &t2);
    double th = 2 * HANDS_PI * e / SIM_BALANCE_EDGES;
    return v3_madd(v3_madd(v3_neg(c->normal), t1, friction * cos(th)), t2, friction * sin(th));
}

static double largest_eigenvalue(const problem *p);

static void build(problem *p, const sim_contact *c, int n, v3 com, double friction, double scale)
{
    p->n = n * SIM_BALANCE_EDGES, p->driven_count = 0;
    for (int i = 0; i < n; i++)
        for (int e = 0; e < SIM_BALANCE_EDGES; e++) {
            int k = i * SIM_BALANCE_EDGES + e;
            v3 d = edge(&c[i], e, friction), t = v3_scale(v3_cross(v3_sub(c[i].point, com), d), 1 / scale);
            double w[6] = {d.x, d.y, d.z, t.x, t.y, t.z};
            memcpy(p->a[k], w, sizeof w);
            p->driven[k] = (unsigned char)(c[i].driven != 0);
            p->driven_count += c[i].driven != 0;
        }
    p->lipschitz = largest_eigenvalue(p);
}

/* The largest eigenvalue of A A^T (6 x 6), by power iteration: the gradient's Lipschitz constant. */
static double largest_eigenvalue(const problem *p)
{
    double m[6][6] = {{0}};
    for (int k = 0; k < p->n; k++)
        for (int r = 0; r < 6; r++)
            for (int s = 0; s < 6; s++)
                m[r][s] += p->a[k][r] * p->a[k][s];
    double v[6] = {1, 1, 1, 1, 1, 1}, lambda = 0;
    for (int it = 0; it < 60; it++) {
        double w[6] = {0}, norm = 0;
        for (int r = 0; r < 6; r++) {
            for (int s = 0; s < 6; s++)
                w[r] += m[r][s] * v[s];
            norm += w[r] * w[r];
        }
        norm = sqrt(norm);
        if (!(norm > 0))
            return 0;
        for (int r = 0; r < 6; r++)
            v[r] = w[r] / norm;
        lambda = norm;
    }
    return lambda;
}

/* Michelot's method on the weights of one kind (driven or fixed): the level tau such that the
 * active ones less tau sum to 1, those below it inactive. */
static double simplex_level(const problem *p, const double *x, unsigned char driven)
{
    unsigned char active[VARS];
    for (int k = 0; k < p->n; k++)
        active[k] = p->driven[k] == driven;
    double tau = 0;
    for (int changed = 1; changed;) {
        double sum = 0;
        int count = 0;
        for (int k = 0; k < p->n; k++)
            if (active[k])
                sum += x[k], count++;
        tau = count ? (sum - 1) / count : 0;
        changed = 0;
        for (int k = 0; k < p->n; k++)
            if (active[k] && x[k] <= tau)
                active[k] = 0, changed = 1;
    }
    return tau;
}

/* Projection onto the feasible set: the driven weights onto the simplex (they sum to 1), the
 * fixed ones onto {>= 0, sum <= 1}: a part fixed to the wrist pushes back at most as hard as the
 * digits push (two fixed parts facing each other would otherwise squeeze the object between
 * them with any force, and any friction). */
static void project(const problem *p, double *x)
{
    double driven = simplex_level(p, x, 1), fixed = 0, sum = 0;
    for (int k = 0; k < p->n; k++)
        if (!p->driven[k])
            sum += fmax(0, x[k]);
    if (sum > 1)
        fixed = simplex_level(p, x, 0);
    for (int k = 0; k < p->n; k++)
        x[k] = fmax(0, x[k] - (p->driven[k] ? driven : fixed));
}

static void wrench(const problem *p, const double *x, double *w)
{
    memcpy(w, p->external, 6 * sizeof *w);
    for (int k = 0; k < p->n; k++)
        for (int r = 0; r < 6; r++)
            w[r] += p->a[k][r] * x[k];
}

/* From x (warm) or from the driven contacts' even share; `iterations` steps. */
static void solve(const problem *p, double *x, int warm, int iterations)
{
    double y[VARS], prev[VARS], w[6], t = 1;
    /* the power iteration can fall short of the eigenvalue by a few per cent: a step a little
       under 1 / L keeps the descent stable */
    double step = 1 / (1.1 * p->lipschitz + p->spread);
    for (int k = 0; k < p->n && !warm; k++)
        x[k] = p->driven[k] ? 1.0 / p->driven_count : 0;
    memcpy(y, x, sizeof(double) * (size_t)p->n);
    for (int it = 0; it < iterations; it++) {
        wrench(p, y, w);
        memcpy(prev, x, sizeof(double) * (size_t)p->n);
        for (int k = 0; k < p->n; k++) {
            double g = p->driven[k] ? p->spread * y[k] : 0;
            for (int r = 0; r < 6; r++)
                g += p->a[k][r] * w[r];
            x[k] = y[k] - step * g;
        }
        project(p, x);
        double t2 = (1 + sqrt(1 + 4 * t * t)) / 2;
        for (int k = 0; k < p->n; k++)
            y[k] = x[k] + (t - 1) / t2 * (x[k] - prev[k]);
        t = t2;
    }
}

static double finish(const problem *p, const double *x, int n, v3 *force)
{
    for (int i = 0; i < n; i++) {
        force[i] = v3_make(0, 0, 0);
        for (int e = 0; e < SIM_BALANCE_EDGES; e++) {
            int k = i * SIM_BALANCE_EDGES + e;
            force[i] = v3_madd(force[i], v3_make(p->a[k][0], p->a[k][1], p->a[k][2]), x[k]);
        }
    }
    double w[6], r = 0;
    wrench(p, x, w);
    for (int s = 0; s < 6; s++)
        r += w[s] * w[s];
    return sqrt(r);
}

double sim__balance(const sim_contact *c, int n, v3 com, double friction, double torque_scale, v3 *force)
{
    n = n < SIM_BALANCE_MAX_CONTACTS ? n : SIM_BALANCE_MAX_CONTACTS;
    problem p;
    build(&p, c, n, com, friction, torque_scale);
    memset(p.external, 0, sizeof p.external);
    p.spread = SPREAD;
    double x[VARS] = {0};
    if (p.driven_count > 0)
        solve(&p, x, 0, ITERATIONS);
    return finish(&p, x, n, force); /* none driven: no force, and nothing to balance */
}

void sim__capacity(const sim_contact *c, int n, v3 com, double friction, double torque_scale, const v3 *directions,
                   int count, double tolerance, double *capacity)
{
    n = n < SIM_BALANCE_MAX_CONTACTS ? n : SIM_BALANCE_MAX_CONTACTS;
    problem p;
    build(&p, c, n, com, friction, torque_scale);
    p.spread = 0;
    double base[VARS], x[VARS];
    v3 f[SIM_BALANCE_MAX_CONTACTS];
    memset(p.external, 0, sizeof p.external);
    if (p.driven_count > 0) {
        solve(&p, base, 0, ITERATIONS);
        tolerance += finish(&p, base, n, f); /* what the contacts leave unbalanced without a pull */
    }
    for (int d = 0; d < count; d++) {
        double lo = 0, hi = 1;
        memcpy(x, base, sizeof(double) * (size_t)p.n);
        for (int it = 0; p.driven_count > 0 && it < CAPACITY_STEPS; it++) {
            double t = 0.5 * (lo + hi);
            double e[6] = {t * directions[d].x, t * directions[d].y, t * directions[d].z, 0, 0, 0};
            memcpy(p.external, e, sizeof e);
            solve(&p, x, 1, CAPACITY_ITERATIONS);
            if (finish(&p, x, n, f) <= tolerance)
                lo = t;
            else
                hi = t;
        }
        capacity[d] = lo;
    }
}
