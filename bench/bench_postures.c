/* System postures for a new hand size: the time to compute all seven (rest, fist, flat, the four
 * relaxed pinches) once a model of that size exists, and the pieces. Medians over 40 hand sizes
 * (lengths 0.14 .. 0.22 m, breadth ratios 0.36 .. 0.58) after a warm-up; each size's time is the
 * best of 3 runs, so a descheduled run on a shared machine does not count. The maximum spreads
 * are computed once per model: the first call (with the digits' reach) is timed on its own, the
 * calls after it read the model. */
#include <math.h>
#include <stdio.h>

#include "benchutil.h"
#include "hands/pose.h"

#define SIZES 40
#define REPEATS 3

static hands_hand_model *size_model(int k)
{
    hands_hand_params p = hands_hand_params_defaults();
    p.hand_length = 0.14 + 0.08 * (k % 8) / 7.0;
    p.hand_breadth = p.hand_length * (0.36 + 0.055 * (k / 8));
    hands_hand_model *m = NULL;
    return hands_hand_model_create(&p, &m, NULL) == HANDS_OK ? m : NULL;
}

int main(void)
{
    double sys_ms[SIZES], pinch_us[SIZES], spread_ms[SIZES], cached_us[SIZES], pad[SIZES * 4], gap_max = 0;
    int n = 0, np = 0, failed = 0;
    hands_system_postures sys;
    for (int k = -2; k < SIZES; k++) { /* two warm-up sizes */
        hands_hand_model *m = size_model(k < 0 ? 0 : k);
        if (!m) {
            failed++;
            continue;
        }
        double best = INFINITY, best_pinch = INFINITY, first_spread = 0, best_cached = INFINITY;
        for (int r = 0; r < REPEATS; r++) {
            double t0 = bench_now();
            if (hands_system_postures_compute(m, &sys, NULL) != HANDS_OK)
                failed++;
            double t1 = bench_now();
            hands_hand_state s;
            hands_hand_state_rest(m, &s);
            hands_pinch_compute(m, HANDS_MIDDLE, NULL, &s, NULL, NULL);
            double t2 = bench_now();
            double spreads[HANDS_FINGER_COUNT];
            hands_hand_spreads(m, spreads);
            double t3 = bench_now();
            best = fmin(best, t1 - t0);
            best_pinch = fmin(best_pinch, t2 - t1);
            if (r == 0)
                first_spread = t3 - t2;
            else
                best_cached = fmin(best_cached, t3 - t2);
        }
        if (k >= 0) {
            sys_ms[n] = 1e3 * best;
            pinch_us[n] = 1e6 * best_pinch;
            spread_ms[n] = 1e3 * first_spread;
            cached_us[n] = 1e6 * best_cached;
            n++;
            for (int f = 0; f < 4; f++) {
                pad[np++] = sys.pinch[f].direction_error;
                gap_max = fmax(gap_max, sys.pinch[f].tip_gap);
            }
        }
        hands_hand_model_destroy(m);
    }
    bench_print("system_postures_ms", bench_median(sys_ms, n), "ms");
    bench_print("pinch_middle_us", bench_median(pinch_us, n), "us");
    bench_print("max_spreads_ms", bench_median(spread_ms, n), "ms");
    bench_print("max_spreads_cached_us", bench_median(cached_us, n), "us");
    bench_print("pinch_tip_gap_max_m", gap_max, "m");
    bench_print("pinch_pad_angle_median_rad", bench_median(pad, np), "rad");
    bench_print("system_postures_failures", failed, "count");
    return failed ? 1 : 0;
}
