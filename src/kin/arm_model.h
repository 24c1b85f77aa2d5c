/* Internal: the arm model's layout, shared by the model, seed, least-squares and JSON files.
 *
 * Every arm is solved as a RIGHT arm in its shoulder frame S; a left arm maps world frames
 * into that space by the mirror Y_S -> -Y_S (conjugating rotations: R -> M R M, M = diag(1,-1,1),
 * which stays a proper rotation), and back. Distances and rotation angles are unchanged by the
 * mirror, so errors measured in S are the world errors. */
#ifndef HANDS_SRC_KIN_ARM_MODEL_H
#define HANDS_SRC_KIN_ARM_MODEL_H

#include "hands/arm.h"
#include "kin/chain.h"

struct hands_arm_model {
    hands_arm_params p; /* as given, lengths derived, shoulder quaternion normalised */
    chain right;        /* right arm in S: base = frame 0 in S, tool = identity */
    rframe shoulder;    /* S in the world */
    double upper_arm;   /* m */
    double forearm;     /* m */
    double dmin, dmax;  /* shoulder-wrist distance range allowed by the elbow limits (m) */
};

/* Right-arm frame in S -> world frame (mirrored first for a left arm). */
rframe hands__arm_to_world(const hands_arm_model *m, const rframe *f);

/* World frame -> the frame a right arm in S must reach (inverse of hands__arm_to_world). */
rframe hands__arm_from_world(const hands_arm_model *m, const rframe *w);

/* Wraps angle a by multiples of 2 pi into [lo, hi], or, if no multiple lands inside, to the
 * multiple nearest to the interval. Inline: the seed calls it 6 times per swivel sample. */
static inline double hands__arm_wrap(double a, double lo, double hi)
{
    const double tau = 2 * HANDS_PI;
    double b = a;
    if (b < lo - 4 * tau || b > lo + 4 * tau) /* far off: fmod; near (the common case): loops */
        b = lo + fmod(b - lo, tau);
    while (b < lo)
        b += tau;
    while (b >= lo + tau)
        b -= tau;
    if (b <= hi)
        return b;
    /* outside: b overshoots hi, b - tau undershoots lo; keep the nearer */
    return (b - hi) < (lo - (b - tau)) ? b : b - tau;
}

/* Squared distance of q (7) outside the limits (0 when within), rad^2. */
double hands__arm_violation(const hands_arm_model *m, const double *q);

/* Squared distance to the rest posture plus a heavy penalty on limit violation: the cost by
 * which the analytic seed chooses among swivel angles and branches. The penalty is exact (L1)
 * and steeper than the rest term can ever be, so minima of the sum sit on or inside the limits,
 * not just outside them as with a quadratic penalty. */
static inline double hands__arm_joint_cost(const hands_arm_model *m, int j, double q)
{
    double lo = m->p.lower[j] - q, hi = q - m->p.upper[j];
    double o = lo > hi ? lo : hi, d = q - m->p.rest[j];
    return d * d + (o > 0 ? 1e6 * o : 0);
}

/* Analytic seed (arm_seed.c): elbow from the shoulder-wrist distance, swivel angle and branches
 * chosen by hands__arm_joint_cost over `samples` swivel angles (then refined), forearm and wrist
 * from the remaining orientation. target: palm frame in S for the right arm. q: 7 angles out,
 * wrapped but not clamped. Returns the seed's summed cost. No allocation. */
double hands__arm_seed(const hands_arm_model *m, const rframe *target, int samples, double *q);

/* hands__arm_seed without its finer grid: a target whose feasible swivel interval falls
 * between the samples keeps the best sample, outside the limits (the screen's cheap miss). */
double hands__arm_seed_coarse(const hands_arm_model *m, const rframe *target, int samples, double *q);

/* How far the target's palm X axis lies beyond the wrist's reach from the forearm: the least
 * angle between them over the elbow's swivel circle (the forearm's directions for the target's
 * wrist, its distance clamped into the elbow's range) less the largest angle the wrist's
 * flexion and deviation limits allow (acos of the least cos q5 cos q6), rad. > 0: no posture
 * within the wrist's limits reaches the orientation (a necessary condition, in closed form). */
double hands__arm_bend_excess(const hands_arm_model *m, const rframe *target);

/* The screen's seed: 0 when the least joint-limit violation (hands__arm_violation, rad^2) over
 * `samples` evenly spaced swivel angles exceeds `refuse` (q: that sample's angles), else 1 with
 * hands__arm_seed_coarse's seed in q, from the same samples. */
int hands__arm_seed_screen(const hands_arm_model *m, const rframe *target, int samples, double refuse, double *q);

/* A second seed for targets the sampled search may miss: the swivel angle that brings the
 * humerus nearest to the shoulder's gimbal posture (humerus along the flexion axis), with q0 and
 * q2 slid together into the limits along the gimbal's invariant q2 -/+ q0 (approximate: the
 * polish makes it exact). Returns 0 (q untouched) when the elbow circle stays more than 6 deg
 * away from the gimbal. */
int hands__arm_seed_gimbal(const hands_arm_model *m, const rframe *target, double *q);

#endif
