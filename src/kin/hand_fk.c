/* Forward kinematics of the hand: digit frames, tips, the 26 WebXR joint positions, reach and
 * the paper's maximum spread. All computed on the right-hand chains, then mirrored for a left
 * hand, then placed in the world by the palm pose. */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "kin/hand_internal.h"

xform hands__hand_mirror_xform(xform t)
{
    /* M R M with M = diag(1, -1, 1) keeps the frame right-handed; on quaternions it flips the
     * x and z parts of the axis. */
    return xform_make(quat_make(t.rot.w, -t.rot.x, t.rot.y, -t.rot.z), hand_mirror_v3(t.pos));
}

const char *hands_ik_status_name(hands_ik_status s)
{
    switch (s) {
    case HANDS_IK_REACHED: return "reached";
    case HANDS_IK_CLAMPED: return "clamped";
    }
    return NULL;
}

/* Palm (right) -> side -> world. */
static xform place(const hands_hand_model *m, const hands_transform *palm, xform t)
{
    if (m->spec.side == HANDS_LEFT)
        t = hands__hand_mirror_xform(t);
    return palm ? xform_mul(*palm, t) : t;
}

static v3 place_point(const hands_hand_model *m, const hands_transform *palm, v3 p)
{
    p = hand_side_point(m, p);
    return palm ? xform_apply(*palm, p) : p;
}

hands_status hands_digit_fk(const hands_hand_model *model, hands_finger f, const double *q,
                            const hands_transform *palm_pose, hands_digit_pose *out, hands_error *err)
{
    int n = hands_finger_dof(f);
    if (!model || !q || !out || n == 0)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "digit fk: bad model, finger or output");
    for (int j = 0; j < n; j++)
        if (!isfinite(q[j]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "digit fk: %s q%d is not finite",
                               hands_finger_name(f), j + 1);
    rframe frames[HANDS_CHAIN_MAX];
    const chain *c = &model->chain[f];
    rframe tool = chain_fk(c, q, frames);
    out->dof = n;
    out->base = place(model, palm_pose, rframe_to_xform(&c->base));
    for (int j = 0; j < n; j++)
        out->frame[j] = place(model, palm_pose, rframe_to_xform(&frames[j]));
    out->tip = place_point(model, palm_pose, tool.p);
    v3 pad = v3_make(tool.R.m[0][1], tool.R.m[1][1], tool.R.m[2][1]);
    pad = hand_side_point(model, pad);
    out->pad_normal = palm_pose ? xform_apply_dir(*palm_pose, pad) : pad;
    return HANDS_OK;
}

hands_status hands__hand_state_check(const hands_hand_model *model, const hands_hand_state *state, const void *out,
                                     const char *what, hands_error *err)
{
    if (!model || !state || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: NULL argument", what);
    for (int j = 0; j < HANDS_HAND_DOF; j++)
        if (!isfinite(state->q[j]))
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "%s: angle %d is not finite", what, j);
    return HANDS_OK;
}

hands_status hands_hand_joint_positions(const hands_hand_model *model, const hands_hand_state *state,
                                        const hands_transform *palm_pose, hands_vec3 *out, hands_error *err)
{
    hands_status st = hands__hand_state_check(model, state, out, "joint positions", err);
    if (st != HANDS_OK)
        return st;
    out[0] = place_point(model, palm_pose, v3_make(0, 0, 0));
    int k = 1;
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &model->spec.digit[f];
        rframe frames[HANDS_CHAIN_MAX];
        rframe tip = chain_fk(&model->chain[f], state->q + hands_finger_offset((hands_finger)f), frames);
        v3 pts[5];
        int np;
        if (f == HANDS_THUMB) { /* CMC, MCP (after the metacarpal link), IP, tip */
            pts[0] = d->base.pos, pts[1] = frames[2].p, pts[2] = frames[3].p, pts[3] = tip.p;
            np = 4;
        } else {                /* CMC, MCP, PIP, DIP, tip */
            pts[0] = d->metacarpal, pts[1] = d->base.pos, pts[2] = frames[1].p, pts[3] = frames[2].p;
            pts[4] = tip.p;
            np = 5;
        }
        for (int i = 0; i < np; i++)
            out[k++] = place_point(model, palm_pose, pts[i]);
    }
    /* OpenXR's palm joint: the middle of the middle finger's metacarpal */
    const hands_digit_spec *mid = &model->spec.digit[HANDS_MIDDLE];
    out[k] = place_point(model, palm_pose, v3_lerp(mid->metacarpal, mid->base.pos, 0.5));
    return HANDS_OK;
}

void hands__thumb_fk_fast(const hands_hand_model *m, const double *q, v3 *tip, v3 *pad)
{
    rframe f = m->chain[HANDS_THUMB].base;
    for (int j = 0; j < HANDS_THUMB_DOF; j++) {
        const fast_link *l = &m->fast[HANDS_THUMB][j];
        double ct = cos(q[j] + l->theta), st = sin(q[j] + l->theta);
        rframe li = {{{{ct, -st * l->ca, st * l->sa}, {st, ct * l->ca, -ct * l->sa}, {0, l->sa, l->ca}}},
                     {l->a * ct, l->a * st, l->d}};
        f = rframe_mul(&f, &li);
    }
    *tip = f.p;
    if (pad)
        *pad = v3_make(f.R.m[0][1], f.R.m[1][1], f.R.m[2][1]);
}

/* Grid value i of n over [lo, hi]. */
static double grid(double lo, double hi, int i, int n)
{
    return n > 1 ? lo + (hi - lo) * i / (n - 1) : 0.5 * (lo + hi);
}

static double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* Largest distance from digit f's frame-0 origin to its tip within the limits. A finger's
 * depends on q3 only (its table has it). The thumb's: when its first three joints turn about
 * axes through frame 0's origin (a spherical CMC: links 1 and 2 with a = d = 0, link 3 with
 * d = 0), only q4 and q5 change it, searched on a grid; otherwise a grid over all five. */
static double compute_reach(const hands_hand_model *model, hands_finger f)
{
    if (f != HANDS_THUMB) {
        const finger_table *t = &model->table[f];
        return t->decreasing ? t->dist[0] : t->dist[HANDS_FT_N - 1];
    }
    const hands_digit_spec *d = &model->spec.digit[f];
    const chain *c = &model->chain[f];
    const hands_dh *l = d->link;
    int spherical = l[0].a == 0 && l[0].d == 0 && l[1].a == 0 && l[1].d == 0 && l[2].d == 0;
    double best = 0, q[5] = {0};
    enum { G = 7, G2 = 65 };
    if (spherical)
        for (int i = 0; i < G2 * G2; i++) {
            q[3] = grid(d->lower[3], d->upper[3], i % G2, G2);
            q[4] = grid(d->lower[4], d->upper[4], i / G2, G2);
            best = fmax(best, v3_dist(chain_fk(c, q, NULL).p, c->base.p));
        }
    else
        for (int i = 0; i < G * G * G * G * G; i++) {
            for (int j = 0, r = i; j < 5; j++, r /= G)
                q[j] = grid(d->lower[j], d->upper[j], r % G, G);
            best = fmax(best, v3_dist(chain_fk(c, q, NULL).p, c->base.p));
        }
    for (int j = 0; j < 5; j++) /* the straight thumb, if the limits allow it */
        q[j] = clampd(0, d->lower[j], d->upper[j]);
    return fmax(best, v3_dist(chain_fk(c, q, NULL).p, c->base.p));
}

static double compute_spread(const hands_hand_model *model, hands_finger f, double *thumb, double *finger);

/* The derived figures, computed by the first caller while the others wait. */
static const hands_hand_model *derived(const hands_hand_model *model)
{
    hands_hand_model *m = (hands_hand_model *)model; /* heap object: only the cache is written */
    int expect = 0;
    if (atomic_load_explicit(&m->derived, memory_order_acquire) == 2)
        return model;
    if (atomic_compare_exchange_strong(&m->derived, &expect, 1)) {
        for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
            m->reach[f] = compute_reach(model, (hands_finger)f);
            m->spread[f] = f == HANDS_THUMB ? 0 : compute_spread(model, (hands_finger)f, m->spread_thumb[f], m->spread_finger[f]);
        }
        atomic_store_explicit(&m->derived, 2, memory_order_release);
    }
    while (atomic_load_explicit(&m->derived, memory_order_acquire) != 2)
        ; /* another thread is computing them: well under 10 ms */
    return model;
}

double hands_digit_reach(const hands_hand_model *model, hands_finger f)
{
    if (!model || hands_finger_dof(f) == 0)
        return 0;
    return derived(model)->reach[f];
}

double hands_hand_max_spread(const hands_hand_model *model, hands_finger f)
{
    if (!model || f <= HANDS_THUMB || f >= HANDS_FINGER_COUNT)
        return 0;
    return derived(model)->spread[f];
}

double hands_hand_max_spread_posture(const hands_hand_model *model, hands_finger f, double *thumb, double *finger)
{
    if (!model || f <= HANDS_THUMB || f >= HANDS_FINGER_COUNT || !thumb || !finger)
        return 0;
    const hands_hand_model *m = derived(model);
    memcpy(thumb, m->spread_thumb[f], sizeof m->spread_thumb[f]);
    memcpy(finger, m->spread_finger[f], sizeof m->spread_finger[f]);
    return m->spread[f];
}

/* Thumb-finger aperture between the pads' surfaces, when a grasp can use it: the thumb tip on
 * the palm side and the pads within SPREAD_FACING of facing each other; -1 otherwise.
 * Right-hand palm frame. */
#define SPREAD_FACING 0.7
static double usable_aperture(v3 tt, v3 tp, double rt, v3 ft, v3 fp, double rf)
{
    if (!(tt.z < 0) || -v3_dot(tp, fp) < cos(SPREAD_FACING))
        return -1;
    return v3_dist(tt, ft) - rt - rf;
}

/* The maximum spread of finger f and its posture (thumb[5], finger[4]). */
static double compute_spread(const hands_hand_model *model, hands_finger f, double *thumb, double *finger)
{
    enum { G = 11 };
    const hands_digit_spec *dt = &model->spec.digit[HANDS_THUMB], *df = &model->spec.digit[f];
    double rt = dt->radius[HANDS_THUMB_DOF - 1], rf = df->radius[HANDS_FINGER_DOF - 1];
    v3 ftip[G], fpad[G];
    for (int i = 0; i < G; i++) {
        double q[4] = {grid(df->lower[0], df->upper[0], i, G), clampd(0, df->lower[1], df->upper[1]),
                       clampd(0, df->lower[2], df->upper[2]), 0};
        hands_finger_apply_coupling(model, f, q);
        rframe t = chain_fk(&model->chain[f], q, NULL);
        ftip[i] = t.p;
        fpad[i] = v3_make(t.R.m[0][1], t.R.m[1][1], t.R.m[2][1]);
    }
    double best = 0;
    int at = -1, ak = 0;
    for (int i = 0; i < G * G * G; i++) {
        double q[5];
        for (int j = 0, r = i; j < 3; j++, r /= G)
            q[j] = grid(dt->lower[j], dt->upper[j], r % G, G);
        q[3] = clampd(0, dt->lower[3], dt->upper[3]);
        q[4] = clampd(0, dt->lower[4], dt->upper[4]);
        v3 tt, tp;
        hands__thumb_fk_fast(model, q, &tt, &tp);
        for (int k = 0; k < G; k++) {
            double a = usable_aperture(tt, tp, rt, ftip[k], fpad[k], rf);
            if (a > best)
                best = a, at = i, ak = k;
        }
    }
    for (int j = 0, r = at < 0 ? 0 : at; j < 3; j++, r /= G) /* none: the straight thumb */
        thumb[j] = at < 0 ? clampd(0, dt->lower[j], dt->upper[j]) : grid(dt->lower[j], dt->upper[j], r % G, G);
    thumb[3] = clampd(0, dt->lower[3], dt->upper[3]);
    thumb[4] = clampd(0, dt->lower[4], dt->upper[4]);
    finger[0] = grid(df->lower[0], df->upper[0], ak, G);
    finger[1] = clampd(0, df->lower[1], df->upper[1]);
    finger[2] = clampd(0, df->lower[2], df->upper[2]);
    hands_finger_apply_coupling(model, f, finger);
    return best;
}
