/* The arm model: parameters, validation, the DH chain, forward kinematics. */
#include <stdlib.h>

#include "core/error.h"
#include "hands/hand.h"
#include "kin/arm_model.h"

#define DEG (HANDS_PI / 180.0)

static const char *const joint_names[HANDS_ARM_JOINTS] = {
    "shoulder-flexion", "shoulder-abduction", "shoulder-rotation", "elbow-flexion",
    "forearm-pronation", "wrist-flexion", "wrist-deviation",
};

const char *hands_arm_joint_name(int j)
{
    return j >= 0 && j < HANDS_ARM_JOINTS ? joint_names[j] : NULL;
}

void hands_arm_default_limits(double *lower, double *upper)
{
    static const double lo[HANDS_ARM_JOINTS] = {-60, -40, -90, 0, -80, -70, -30};
    static const double hi[HANDS_ARM_JOINTS] = {180, 150, 70, 150, 80, 80, 20};
    for (int j = 0; j < HANDS_ARM_JOINTS; j++) {
        lower[j] = lo[j] * DEG;
        upper[j] = hi[j] * DEG;
    }
}

void hands_arm_default_rest(double *q)
{
    /* degrees; hands/arm.h gives the clearance over the table these leave */
    static const double rest[HANDS_ARM_JOINTS] = {30, 20, 15, 70, 25, -10, 0};
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        q[j] = rest[j] * DEG;
}

hands_transform hands_arm_default_shoulder(hands_arm_side side)
{
    double y = side == HANDS_ARM_LEFT ? 0.15 : -0.15;
    return xform_make(quat_identity(), v3_make(-0.30, y, 0.30));
}

hands_arm_params hands_arm_params_defaults(void)
{
    hands_arm_params p;
    p.side = HANDS_ARM_RIGHT;
    p.stature = HANDS_ARM_DEFAULT_STATURE;
    p.upper_arm_length = 0;
    p.forearm_length = 0;
    p.hand_length = hands_hand_params_defaults().hand_length; /* the default hand's, not a copy */
    p.shoulder = hands_arm_default_shoulder(HANDS_ARM_RIGHT);
    hands_arm_default_limits(p.lower, p.upper);
    hands_arm_default_rest(p.rest);
    return p;
}

/* The right arm's DH table in S; derivation in docs of arm.h: frame 0 has x0 = -Z_S (down the
 * hanging arm), y0 = +X_S, z0 = -Y_S (the flexion axis, pointing lateral). Each later axis:
 * z1 = abduction (backward at zero), z2 = humerus pointing proximal, z3 = elbow (lateral),
 * z4 = forearm pointing proximal, z5 = flexion (toward the thumb), z6 = deviation (dorsal);
 * frame 7 is the palm frame. d3 and d5 are negative because z2, z4 point proximally (so that
 * internal rotation and pronation are positive). */
static void build_chain(chain *c, double upper_arm, double forearm)
{
    const double h = HANDS_PI / 2;
    const hands_dh dh[HANDS_ARM_JOINTS] = {
        {0, h, 0, 0},  {0, -h, 0, h}, {0, h, -upper_arm, h}, {0, -h, 0, 0},
        {0, h, -forearm, h}, {0, h, 0, -h}, {0, 0, 0, 0},
    };
    c->n = HANDS_ARM_JOINTS;
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        c->link[j] = dh[j];
    m3 R = {{{0, 1, 0}, {0, 0, -1}, {-1, 0, 0}}}; /* columns: x0, y0, z0 in S */
    c->base.R = R;
    c->base.p = v3_make(0, 0, 0);
    c->tool = rframe_identity();
}

static int bad_number(double v) { return !isfinite(v); }

static hands_status check_params(const hands_arm_params *p, hands_error *err)
{
    if (p->side != HANDS_ARM_RIGHT && p->side != HANDS_ARM_LEFT)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm params: side %d is neither right nor left", (int)p->side);
    if (bad_number(p->stature) || p->stature < 0.3 || p->stature > 3.0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "arm params: stature %g m is outside 0.3..3 m (metres expected)", p->stature);
    const struct { const char *name; double v; } len[3] = {
        {"upper_arm_length", p->upper_arm_length}, {"forearm_length", p->forearm_length},
        {"hand_length", p->hand_length}};
    for (int k = 0; k < 3; k++)
        if (bad_number(len[k].v) || len[k].v > 2.0)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                               "arm params: %s %g m is not a length under 2 m", len[k].name, len[k].v);
    hands_transform s = p->shoulder;
    if (!v3_isfinite(s.pos) || bad_number(s.rot.w) || bad_number(s.rot.x) || bad_number(s.rot.y) ||
        bad_number(s.rot.z))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "arm params: shoulder pose is not finite");
    double qn = sqrt(quat_dot(s.rot, s.rot));
    if (fabs(qn - 1) > 1e-6)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "arm params: shoulder orientation has norm %g, not a unit quaternion", qn);
    for (int j = 0; j < HANDS_ARM_JOINTS; j++) {
        double lo = p->lower[j], hi = p->upper[j], r = p->rest[j];
        if (bad_number(lo) || bad_number(hi) || !(lo < hi) || lo < -2 * HANDS_PI || hi > 2 * HANDS_PI ||
            hi - lo > 2 * HANDS_PI)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                               "arm params: limits of %s [%g, %g] rad are not an interval within "
                               "[-2 pi, 2 pi] no wider than 2 pi", joint_names[j], lo, hi);
        if (bad_number(r) || r < lo || r > hi)
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                               "arm params: rest angle of %s %g rad is outside its limits [%g, %g]",
                               joint_names[j], r, lo, hi);
    }
    return HANDS_OK;
}

hands_status hands_arm_model_create(const hands_arm_params *p, hands_arm_model **out, hands_error *err)
{
    if (!p || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_model_create: NULL argument");
    *out = NULL;
    hands_status st = check_params(p, err);
    if (st != HANDS_OK)
        return st;
    hands_arm_model *m = calloc(1, sizeof *m);
    if (!m)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "hands_arm_model_create: out of memory");
    m->p = *p;
    hands_arm_params *q = &m->p;
    if (q->upper_arm_length <= 0)
        q->upper_arm_length = HANDS_ARM_UPPER_ARM_RATIO * q->stature;
    if (q->forearm_length <= 0)
        q->forearm_length = HANDS_ARM_FOREARM_RATIO * q->stature;
    if (q->hand_length <= 0)
        q->hand_length = HANDS_ARM_HAND_RATIO * q->stature;
    q->shoulder.rot = quat_normalize(q->shoulder.rot);
    m->upper_arm = q->upper_arm_length;
    m->forearm = q->forearm_length;
    build_chain(&m->right, m->upper_arm, m->forearm);
    m->shoulder = rframe_from_xform(q->shoulder);
    /* |w|^2 = Lu^2 + Lf^2 + 2 Lu Lf cos(elbow): extremes at the elbow limits nearest 0 and pi */
    double lo = fmax(q->lower[3], 0), hi = fmin(q->upper[3], HANDS_PI);
    double a = m->upper_arm, b = m->forearm;
    m->dmax = sqrt(a * a + b * b + 2 * a * b * cos(lo));
    m->dmin = sqrt(fmax(a * a + b * b + 2 * a * b * cos(hi), 0));
    *out = m;
    return HANDS_OK;
}

void hands_arm_model_destroy(hands_arm_model *m) { free(m); }

const hands_arm_params *hands_arm_model_params(const hands_arm_model *m) { return &m->p; }
double hands_arm_length(const hands_arm_model *m) { return m->upper_arm + m->forearm; }
double hands_arm_hand_length(const hands_arm_model *m) { return m->p.hand_length; }
double hands_arm_fingertip_reach(const hands_arm_model *m) { return hands_arm_length(m) + m->p.hand_length; }
/* the paper's (arm with hand) - hand = the arm to the wrist: the hand is subtracted once */
double hands_arm_wrist_reach(const hands_arm_model *m) { return hands_arm_length(m); }

void hands_arm_model_dh(const hands_arm_model *m, hands_dh *dh, hands_transform *base)
{
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        dh[j] = m->right.link[j];
    if (base)
        *base = rframe_to_xform(&m->right.base);
}

hands_arm_state hands_arm_state_rest(const hands_arm_model *m)
{
    hands_arm_state s;
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        s.q[j] = m->p.rest[j];
    return s;
}

int hands_arm_within_limits(const hands_arm_model *m, const double *q)
{
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        if (!(q[j] >= m->p.lower[j] && q[j] <= m->p.upper[j]))
            return 0;
    return 1;
}

/* M f M with M = diag(1, -1, 1): negate the entries with exactly one index equal to 1. */
static rframe mirror(const rframe *f)
{
    rframe r = *f;
    r.R.m[0][1] = -r.R.m[0][1];
    r.R.m[1][0] = -r.R.m[1][0];
    r.R.m[1][2] = -r.R.m[1][2];
    r.R.m[2][1] = -r.R.m[2][1];
    r.p.y = -r.p.y;
    return r;
}

rframe hands__arm_to_world(const hands_arm_model *m, const rframe *f)
{
    rframe g = m->p.side == HANDS_ARM_LEFT ? mirror(f) : *f;
    return rframe_mul(&m->shoulder, &g);
}

rframe hands__arm_from_world(const hands_arm_model *m, const rframe *w)
{
    rframe inv = {m3_transpose(&m->shoulder.R), v3_make(0, 0, 0)};
    inv.p = v3_neg(m3_apply(&inv.R, m->shoulder.p));
    rframe f = rframe_mul(&inv, w);
    return m->p.side == HANDS_ARM_LEFT ? mirror(&f) : f;
}

double hands__arm_violation(const hands_arm_model *m, const double *q)
{
    double v = 0;
    for (int j = 0; j < HANDS_ARM_JOINTS; j++) {
        double o = fmax(m->p.lower[j] - q[j], q[j] - m->p.upper[j]);
        if (o > 0)
            v += o * o;
    }
    return v;
}

hands_status hands_arm_fk(const hands_arm_model *m, const double *q, hands_arm_pose *out, hands_error *err)
{
    if (!m || !q || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_fk: NULL argument");
    for (int j = 0; j < HANDS_ARM_JOINTS; j++)
        if (!isfinite(q[j]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hands_arm_fk: angle of %s is not finite",
                               joint_names[j]);
    rframe f[HANDS_ARM_JOINTS];
    chain_fk(&m->right, q, f);
    for (int j = 0; j < HANDS_ARM_JOINTS; j++) {
        rframe w = hands__arm_to_world(m, &f[j]);
        out->frame[j] = rframe_to_xform(&w);
    }
    out->shoulder = m->shoulder.p;
    out->elbow = out->frame[2].pos; /* frame 3's origin: d3 down the humerus */
    out->wrist = out->frame[4].pos; /* frame 5's origin: d5 down the forearm */
    out->palm = out->frame[6]; /* the tool frame is frame 7 itself */
    return HANDS_OK;
}
