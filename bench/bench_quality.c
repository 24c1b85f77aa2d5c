/* Grasp quality (quality.h) on realistic five-contact grasps, 8-edge cones, friction 0.5: a 5 cm
 * block held by the thumb on one face and four fingers on the other, a 6 cm ball held by five
 * tips, a 5 cm-wide cylinder wrapped by thumb, three fingers and the palm. The object's
 * corners or a ring of surface points give the torque scale, as a mesh's vertices would.
 * q1_ms: Q1 and force closure alone (volume off: the hull grown toward the nearest facet);
 * gws_ms: with the volume (the whole hull). Medians over the grasps of the median of ROUNDS
 * runs each, after a warm-up. */
#include <math.h>
#include <stdio.h>

#include "benchutil.h"
#include "hands/quality.h"

#define ROUNDS 31
#define GRASPS 3
#define RING 64

typedef struct grasp {
    hands_vec3 p[5], n[5], obj[RING];
    int objects;
} grasp;

static hands_vec3 v(double x, double y, double z) { return (hands_vec3){x, y, z}; }

static hands_vec3 unit(hands_vec3 a)
{
    double l = sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    return v(a.x / l, a.y / l, a.z / l);
}

static void make(int k, grasp *g)
{
    if (k == 0) { /* block, half size 25 mm: thumb on -y, fingertips on +y, a little uneven */
        g->p[0] = v(0.002, -0.025, 0.004), g->n[0] = v(0, 1, 0);
        const double x[4] = {-0.019, -0.006, 0.007, 0.018}, z[4] = {0.012, 0.015, 0.011, 0.003};
        for (int i = 0; i < 4; i++)
            g->p[i + 1] = v(x[i], 0.025, z[i]), g->n[i + 1] = v(0, -1, 0);
        g->objects = 8;
        for (int i = 0; i < 8; i++)
            g->obj[i] = v(i & 1 ? 0.025 : -0.025, i & 2 ? 0.025 : -0.025, i & 4 ? 0.025 : -0.025);
    } else if (k == 1) { /* ball, radius 30 mm: five tips around it */
        const hands_vec3 d[5] = {{1, 0, 0.1}, {-0.8, 0.6, 0.2}, {-0.85, -0.5, 0.1}, {-0.7, 0.1, 0.7}, {0.5, 0.2, -0.8}};
        for (int i = 0; i < 5; i++) {
            hands_vec3 u = unit(d[i]);
            g->p[i] = v(0.03 * u.x, 0.03 * u.y, 0.03 * u.z), g->n[i] = v(-u.x, -u.y, -u.z);
        }
        g->objects = RING;
        for (int i = 0; i < RING; i++)
            g->obj[i] = v(0.03 * cos(2 * 3.14159265358979323846 * i / RING), 0.03 * sin(2 * 3.14159265358979323846 * i / RING), 0);
    } else { /* cylinder, radius 25 mm, 10 cm tall, axis z: wrapped around its side */
        const double a[5] = {0.1, 2.0, 2.6, 3.3, 4.4}, z[5] = {0.01, 0.03, 0.0, -0.03, 0.005};
        for (int i = 0; i < 5; i++) {
            hands_vec3 u = v(cos(a[i]), sin(a[i]), 0);
            g->p[i] = v(0.025 * u.x, 0.025 * u.y, z[i]), g->n[i] = v(-u.x, -u.y, 0);
        }
        g->objects = RING;
        for (int i = 0; i < RING; i++)
            g->obj[i] = v(0.025 * cos(2 * 3.14159265358979323846 * i / 32), 0.025 * sin(2 * 3.14159265358979323846 * i / 32), i < 32 ? 0.05 : -0.05);
    }
}

static double median_ms(const hands_quality_input *in, bool volume, hands_quality *q)
{
    hands_quality_options o = hands_quality_options_defaults();
    o.volume = volume;
    double t[ROUNDS];
    hands_quality_evaluate(in, &o, q, NULL); /* warm-up */
    for (int r = 0; r < ROUNDS; r++) {
        double t0 = bench_now();
        hands_quality_evaluate(in, &o, q, NULL);
        t[r] = 1e3 * (bench_now() - t0);
    }
    return bench_median(t, ROUNDS);
}

int main(void)
{
    double q1_ms[GRASPS], gws_ms[GRASPS];
    int closed = 0;
    for (int k = 0; k < GRASPS; k++) {
        grasp g;
        make(k, &g);
        hands_quality_input in = {5, g.p, g.n, {0, 0, 0}, g.obj, g.objects};
        hands_quality q, qv;
        q1_ms[k] = median_ms(&in, false, &q);
        gws_ms[k] = median_ms(&in, true, &qv);
        closed += q.force_closure && qv.force_closure && fabs(q.q1 - qv.q1) < 1e-9;
        if (k == 0)
            bench_print("q1_block5", q.q1, "1");
    }
    bench_print("q1_ms", bench_median(q1_ms, GRASPS), "ms");
    bench_print("gws_ms", bench_median(gws_ms, GRASPS), "ms");
    bench_print("q1_grasps_closed", closed, "count");
    return 0;
}
