/* The hand model: names, the default anthropometric hand, validation and the precomputed
 * tables of the finger IK.
 *
 * Sources of the default numbers (hand length L, breadth B):
 * - Segment lengths, joint centre to joint centre, as fractions of L: Buchholz, Armstrong &
 *   Goldstein, "Anthropometric data for describing the kinematics of the human hand",
 *   Ergonomics 35(3):261-273, 1992 (their table of segment-length coefficients):
 *       thumb  metacarpal 0.251  proximal 0.196  distal 0.158
 *       index  metacarpal 0.374  proximal 0.265  middle 0.143  distal 0.097
 *       middle metacarpal 0.373  proximal 0.277  middle 0.170  distal 0.108
 *       ring   metacarpal 0.336  proximal 0.259  middle 0.165  distal 0.107
 *       little metacarpal 0.295  proximal 0.206  middle 0.117  distal 0.093
 *   Their distal segment ends at the end of the finger; our tip point is the pad centre, at
 *   0.65 (fingers) / 0.58 (thumb) of it, about one pad radius inside the skin, which is where the
 *   WebXR generic hand rig (MIT licence) puts its "-tip" joints.
 * - MCP and CMC positions: the middle MCP lies at x = L - (middle finger length to its end)
 *   + WRIST_TO_CREASE L, the other knuckles on the usual arc behind it (index -0.015 L, ring
 *   -0.040 L, little -0.10 L; y = +0.25 B, -0.23 B, -0.44 B), half the rig's transverse arch in
 *   z (the anatomical preset), CMC joints and the thumb CMC from the WebXR generic hand rig
 *   normalised by L and B.
 * - Joint ranges (active, adult): finger MCP flexion -20..90 deg, PIP 0..100 deg, DIP via the
 *   coupling (0..67 deg), MCP abduction about +-20 deg (little finger -26..17 deg), after the
 *   AAOS "Joint motion: method of measuring and recording" (1965) and Kapandji, "The physiology
 *   of the joints" vol. 1. Thumb (relative to the rig's relaxed thumb; docs/hand-model.md says
 *   why each is what it is): q1 -0.60..1.20, q2 -0.35..1.00, q3 -0.40..1.20, MCP -0.15..1.00,
 *   IP -0.25..1.40 (Barakat et al. 2013: MCP 60 / 8 deg, IP 88 / 12 deg).
 * - Capsule radii: half the segment breadths of adult hands, as fractions of B (Buchholz &
 *   Armstrong 1991 ellipsoid breadths, rounded). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "kin/hand_internal.h"

static const char *const finger_names[HANDS_FINGER_COUNT] = {"thumb", "index", "middle", "ring", "little"};

const char *hands_finger_name(hands_finger f)
{
    return (unsigned)f < HANDS_FINGER_COUNT ? finger_names[f] : NULL;
}

hands_status hands_finger_from_name(const char *name, hands_finger *out, hands_error *err)
{
    for (int f = 0; name && f < HANDS_FINGER_COUNT; f++)
        if (!strcmp(name, finger_names[f])) {
            *out = (hands_finger)f;
            return HANDS_OK;
        }
    return hands__fail(err, HANDS_ERR_NOT_FOUND,
                       "unknown finger '%s' (expected thumb, index, middle, ring or little)",
                       name ? name : "(null)");
}

int hands_finger_dof(hands_finger f)
{
    if ((unsigned)f >= HANDS_FINGER_COUNT)
        return 0;
    return f == HANDS_THUMB ? HANDS_THUMB_DOF : HANDS_FINGER_DOF;
}

int hands_finger_offset(hands_finger f)
{
    if ((unsigned)f >= HANDS_FINGER_COUNT)
        return -1;
    return f == HANDS_THUMB ? 0 : HANDS_THUMB_DOF + HANDS_FINGER_DOF * ((int)f - 1);
}

static const char *const joint_names[HANDS_JOINT_COUNT] = {
    "wrist",
    "thumb-metacarpal", "thumb-phalanx-proximal", "thumb-phalanx-distal", "thumb-tip",
    "index-finger-metacarpal", "index-finger-phalanx-proximal", "index-finger-phalanx-intermediate",
    "index-finger-phalanx-distal", "index-finger-tip",
    "middle-finger-metacarpal", "middle-finger-phalanx-proximal", "middle-finger-phalanx-intermediate",
    "middle-finger-phalanx-distal", "middle-finger-tip",
    "ring-finger-metacarpal", "ring-finger-phalanx-proximal", "ring-finger-phalanx-intermediate",
    "ring-finger-phalanx-distal", "ring-finger-tip",
    "pinky-finger-metacarpal", "pinky-finger-phalanx-proximal", "pinky-finger-phalanx-intermediate",
    "pinky-finger-phalanx-distal", "pinky-finger-tip", "palm"};

const char *hands_joint_name(int j)
{
    return j >= 0 && j < HANDS_JOINT_COUNT ? joint_names[j] : NULL;
}

hands_hand_params hands_hand_params_defaults(void)
{
    hands_hand_params p = {0.19, 0.085, HANDS_RIGHT, HANDS_PRESET_ANATOMICAL};
    return p;
}

static const char *const preset_names[2] = {"anatomical", "paper"};

const char *hands_hand_preset_name(hands_hand_preset p)
{
    return (unsigned)p < 2 ? preset_names[p] : NULL;
}

hands_status hands_hand_preset_from_name(const char *name, hands_hand_preset *out, hands_error *err)
{
    for (int i = 0; name && i < 2; i++)
        if (!strcmp(name, preset_names[i])) {
            *out = (hands_hand_preset)i;
            return HANDS_OK;
        }
    return hands__fail(err, HANDS_ERR_NOT_FOUND, "unknown hand preset '%s' (expected anatomical or paper)",
                       name ? name : "(null)");
}

/* ---- the default hand -------------------------------------------------------------------- */

/* Per finger (index .. little): Buchholz coefficients (x L), knuckle placement, rest yaw,
 * abduction range, capsule radii (x B). */
typedef struct finger_anthro {
    double seg[4];      /* metacarpal, proximal, middle, distal (to the end of the finger) */
    double mcp_dx;      /* x of the MCP relative to the middle MCP, x L */
    double mcp_y;       /* x B */
    double cmc[2];      /* CMC x (x L), y (x B) */
    double yaw;         /* rest direction in the palm plane, rad */
    double abd[2];      /* q1 range, rad */
    double radius[4];   /* metacarpal, proximal, middle, distal; x B */
    double pad;         /* the pad's axial rotation toward the thumb, rad */
    double arch[2];     /* z of the MCP and of the CMC, x L: the palm's transverse arch */
} finger_anthro;

static const finger_anthro anthro[5] = {
    {{0}, 0, 0, {0}, 0, {0}, {0}, 0, {0}}, /* thumb: below */
    {{0.374, 0.265, 0.143, 0.097}, -0.015, 0.25, {0.166, 0.10}, 0.05, {-0.35, 0.35}, {0.11, 0.105, 0.095, 0.085}, 0.21, {-0.0200, -0.0200}},
    {{0.373, 0.277, 0.170, 0.108}, 0.0, 0.0, {0.165, 0.03}, 0.0, {-0.30, 0.30}, {0.11, 0.105, 0.095, 0.085}, 0.14, {0.0000, -0.0150}},
    {{0.336, 0.259, 0.165, 0.107}, -0.040, -0.23, {0.152, -0.11}, -0.05, {-0.30, 0.30}, {0.105, 0.10, 0.09, 0.08}, 0.07, {-0.0050, -0.0115}},
    {{0.295, 0.206, 0.117, 0.093}, -0.100, -0.44, {0.190, -0.29}, -0.12, {-0.45, 0.30}, {0.10, 0.09, 0.08, 0.075}, 0.16, {-0.0200, -0.0155}},
};

/* The palm frame's origin, the wrist joint centre, lies this far (x L) proximal of the distal
 * wrist crease, from which the anthropometric hand length L and Buchholz's knuckle positions
 * are measured: the WebXR generic hand's wrist joint, fitted with the default hand (hands
 * posture import --fit-size), sits 0.04 L behind them. */
#define WRIST_TO_CREASE 0.03
#define TIP_FRACTION_FINGER 0.65
#define TIP_FRACTION_THUMB 0.58
#define THUMB_METACARPAL 0.21  /* x L: CMC -> MCP */
#define THUMB_PAD_ROTATION 0.0 /* rad: the thumb pad's axial rotation (none in the default) */

static hands_transform yaw_frame(double yaw, v3 pos)
{
    return xform_make(quat_from_axis_angle(v3_make(0, 0, 1), yaw), pos);
}

static void default_finger(hands_digit_spec *d, int f, double L, double B, int paper)
{
    const finger_anthro *a = &anthro[f];
    double pad = paper ? 0 : a->pad, mcp_z = paper ? 0 : a->arch[0] * L, cmc_z = paper ? 0 : a->arch[1] * L;
    double mid_x = L * (1.0 - anthro[HANDS_MIDDLE].seg[1] - anthro[HANDS_MIDDLE].seg[2] -
                        anthro[HANDS_MIDDLE].seg[3]) + WRIST_TO_CREASE * L;
    memset(d, 0, sizeof *d);
    d->dof = 4;
    d->base = yaw_frame(a->yaw, v3_make(mid_x + a->mcp_dx * L, a->mcp_y * B, mcp_z));
    d->link[0] = (hands_dh){0, -HANDS_PI / 2, 0, 0};
    d->link[1] = (hands_dh){a->seg[1] * L, 0, 0, 0};
    d->link[2] = (hands_dh){a->seg[2] * L, 0, 0, 0};
    d->link[3] = (hands_dh){a->seg[3] * TIP_FRACTION_FINGER * L, pad, 0, 0};
    double lo[4] = {a->abd[0], -0.35, 0.0, 0}, hi[4] = {a->abd[1], 1.57, 1.75, 0};
    for (int j = 0; j < 4; j++) {
        d->lower[j] = lo[j];
        d->upper[j] = hi[j];
    }
    d->radius[0] = 0;
    for (int j = 1; j < 4; j++)
        d->radius[j] = a->radius[j] * B;
    d->metacarpal = v3_make((a->cmc[0] + WRIST_TO_CREASE) * L, a->cmc[1] * B, cmc_z);
    d->metacarpal_radius = a->radius[0] * B;
    d->coupling = hands_coupling_linear(2.0 / 3.0);
}

/* The thumb's frame 0 at the CMC, from the relaxed thumb of the WebXR generic hand rig (MIT
 * licence, data/generic-hand/right.glb, bind pose, in the palm frame): the metacarpal's direction
 * m (CMC -> MCP) and its pad direction p (the rig's -Y axis of the thumb-metacarpal joint, the
 * side the thumb flexes toward). With all angles 0 the thumb lies straight along m with its pad
 * facing p: z0 = -m, x0 = p, y0 = z0 x x0. The chain then gives (hand.h): q1 turns the thumb
 * about its relaxed axis (+ pronation: the pad turns from ulnar toward the fingers), q2 CMC
 * flexion toward the pad (ulnar, across the palm), q3 palmar abduction (away from the palm),
 * q4, q5 MCP and IP flexion toward the pad. The CMC sits where the rig puts its
 * thumb-metacarpal joint: 0.20 L distal, 0.295 B radial and 0.25 B palmar of the wrist. */
static hands_transform thumb_base(double L, double B)
{
    v3 m = v3_normalize_or(v3_make(0.741, 0.450, -0.497), v3_make(1, 0, 0));
    v3 p = v3_make(0.471, -0.877, -0.093);
    p = v3_normalize_or(v3_sub(p, v3_scale(m, v3_dot(p, m))), v3_make(0, -1, 0));
    v3 z0 = v3_neg(m), x0 = p, y0 = v3_cross(z0, x0);
    m3 R = {{{x0.x, y0.x, z0.x}, {x0.y, y0.y, z0.y}, {x0.z, y0.z, z0.z}}};
    return xform_make(quat_from_m3(&R), v3_make(0.20 * L, 0.295 * B, -0.25 * B));
}

static void default_thumb(hands_digit_spec *d, double L, double B)
{
    memset(d, 0, sizeof *d);
    d->dof = 5;
    d->base = thumb_base(L, B);
    d->link[0] = (hands_dh){0, HANDS_PI / 2, 0, 0};
    d->link[1] = (hands_dh){0, HANDS_PI / 2, 0, -HANDS_PI / 2};
    d->link[2] = (hands_dh){THUMB_METACARPAL * L, -HANDS_PI / 2, 0, 0};
    d->link[3] = (hands_dh){0.196 * L, 0, 0, 0};
    d->link[4] = (hands_dh){0.158 * TIP_FRACTION_THUMB * L, THUMB_PAD_ROTATION, 0, 0};
    double lo[5] = {-0.60, -0.35, -0.40, -0.15, -0.25}, hi[5] = {1.20, 1.00, 1.20, 1.00, 1.40};
    double r[5] = {0, 0, 0.14, 0.12, 0.115};
    for (int j = 0; j < 5; j++) {
        d->lower[j] = lo[j];
        d->upper[j] = hi[j];
        d->radius[j] = r[j] * B;
    }
    d->metacarpal = d->base.pos;
    d->metacarpal_radius = 0;
    d->coupling = hands_coupling_linear(0);
}

hands_status hands_hand_spec_default(const hands_hand_params *params, hands_hand_spec *spec,
                                     hands_error *err)
{
    hands_hand_params p = params ? *params : hands_hand_params_defaults();
    if (!spec)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hand spec: NULL output");
    if (!isfinite(p.hand_length) || p.hand_length < 0.12 || p.hand_length > 0.25)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "hand_length: %g m is outside 0.12 .. 0.25 m (child .. large adult)", p.hand_length);
    if (!isfinite(p.hand_breadth) || p.hand_breadth < 0.05 || p.hand_breadth > 0.13)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "hand_breadth: %g m is outside 0.05 .. 0.13 m", p.hand_breadth);
    double ratio = p.hand_breadth / p.hand_length;
    if (ratio < 0.3 || ratio > 0.65)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "hand_breadth: %g m is %.2f x the hand length; expected 0.3 .. 0.65", p.hand_breadth, ratio);
    if (p.side != HANDS_RIGHT && p.side != HANDS_LEFT)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "side: unknown value %d", (int)p.side);
    if (!hands_hand_preset_name(p.preset))
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "preset: unknown value %d", (int)p.preset);
    memset(spec, 0, sizeof *spec);
    spec->side = p.side;
    spec->hand_length = p.hand_length;
    spec->hand_breadth = p.hand_breadth;
    spec->palm_thickness = 0.3 * p.hand_breadth;
    default_thumb(&spec->digit[HANDS_THUMB], p.hand_length, p.hand_breadth);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        default_finger(&spec->digit[f], f, p.hand_length, p.hand_breadth, p.preset == HANDS_PRESET_PAPER);
    return HANDS_OK;
}

/* ---- model creation ---------------------------------------------------------------------- */

void hands__finger_planar(const finger_table *t, const hands_coupling *c, double q3, double *x, double *y)
{
    double q4 = hands_coupling_eval(c, q3, NULL);
    double A = q3 + t->theta3, Bq = A + q4 + t->theta4;
    *x = t->a2 + t->a3 * cos(A) + t->a4 * cos(Bq);
    *y = t->a3 * sin(A) + t->a4 * sin(Bq);
}

static hands_status build_table(hands_hand_model *m, int f, hands_status code, hands_error *err)
{
    const hands_digit_spec *d = &m->spec.digit[f];
    finger_table *t = &m->table[f];
    t->s = sin(d->link[0].alpha) > 0 ? 1.0 : -1.0;
    t->theta1 = d->link[0].theta, t->theta2 = d->link[1].theta;
    t->theta3 = d->link[2].theta, t->theta4 = d->link[3].theta;
    t->a2 = d->link[1].a, t->a3 = d->link[2].a, t->a4 = d->link[3].a;
    double lo = d->lower[2], hi = d->upper[2];
    t->h = (hi - lo) / (HANDS_FT_N - 1);
    for (int k = 0; k < HANDS_FT_N; k++) {
        double x, y;
        t->q3[k] = k == HANDS_FT_N - 1 ? hi : lo + t->h * k;
        hands__finger_planar(t, &d->coupling, t->q3[k], &x, &y);
        t->dist[k] = hypot(x, y);
        if (k % HANDS_FT_STRIDE == 0)
            t->px[k / HANDS_FT_STRIDE] = x, t->py[k / HANDS_FT_STRIDE] = y;
    }
    t->decreasing = t->dist[HANDS_FT_N - 1] < t->dist[0];
    for (int k = 1; k < HANDS_FT_N; k++) {
        double step = t->dist[k] - t->dist[k - 1];
        if (t->decreasing ? !(step < 0) : !(step > 0))
            return hands__fail(err, code,
                               "fingers.%s: the tip's distance from the MCP is not monotone in q3 near %g rad;"
                               " the finger IK needs it (check the coupling and the q3 limits)",
                               finger_names[f], t->q3[k]);
    }
    return HANDS_OK;
}

static void build_fast(hands_hand_model *m)
{
    for (int f = 0; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &m->spec.digit[f];
        chain *c = &m->chain[f];
        c->n = d->dof;
        c->base = rframe_from_xform(d->base);
        c->tool = rframe_identity();
        for (int j = 0; j < d->dof; j++) {
            c->link[j] = d->link[j];
            fast_link *l = &m->fast[f][j];
            l->a = d->link[j].a, l->d = d->link[j].d, l->theta = d->link[j].theta;
            l->ca = cos(d->link[j].alpha), l->sa = sin(d->link[j].alpha);
        }
    }
}

hands_status hands_hand_model_create_from_spec(const hands_hand_spec *spec, hands_hand_model **out,
                                               hands_error *err)
{
    return hands__hand_model_build(spec, HANDS_ERR_INVALID_ARGUMENT, out, err);
}

hands_status hands__hand_model_build(const hands_hand_spec *spec, hands_status code, hands_hand_model **out,
                                     hands_error *err)
{
    if (!spec || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hand model: NULL spec or output");
    hands_hand_model *m = calloc(1, sizeof *m);
    if (!m)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "hand model: out of memory");
    m->spec = *spec;
    hands_status st = hands__hand_spec_check(&m->spec, code, err);
    for (int f = HANDS_INDEX; st == HANDS_OK && f < HANDS_FINGER_COUNT; f++)
        st = build_table(m, f, code, err);
    if (st != HANDS_OK) {
        free(m);
        return st;
    }
    build_fast(m);
    /* rest thumb: the rig's relaxed thumb a little extended at the CMC and flexed at the MCP and
     * IP, on the joint-space goal q1 = q3, q5 = 7/5 q4, clamped into the limits */
    const hands_digit_spec *t = &m->spec.digit[HANDS_THUMB];
    double rest[5] = {0, -0.1, 0, 0.05, 0.07};
    for (int j = 0; j < 5; j++)
        m->thumb_rest[j] = fmin(fmax(rest[j], t->lower[j]), t->upper[j]);
    atomic_init(&m->derived, 0);
    *out = m;
    return HANDS_OK;
}

hands_status hands_hand_model_create(const hands_hand_params *params, hands_hand_model **out,
                                     hands_error *err)
{
    hands_hand_spec spec;
    hands_status st = hands_hand_spec_default(params, &spec, err);
    if (st != HANDS_OK)
        return st;
    return hands_hand_model_create_from_spec(&spec, out, err);
}

void hands_hand_model_destroy(hands_hand_model *model)
{
    free(model);
}

const hands_hand_spec *hands_hand_model_spec(const hands_hand_model *model)
{
    return model ? &model->spec : NULL;
}

/* ---- state helpers ----------------------------------------------------------------------- */

void hands_finger_apply_coupling(const hands_hand_model *model, hands_finger f, double *q)
{
    if (f >= HANDS_INDEX && f < HANDS_FINGER_COUNT)
        q[3] = hands_coupling_eval(&model->spec.digit[f].coupling, q[2], NULL);
}

void hands_hand_state_rest(const hands_hand_model *model, hands_hand_state *state)
{
    memcpy(state->q, model->thumb_rest, sizeof model->thumb_rest);
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
        const hands_digit_spec *d = &model->spec.digit[f];
        double *q = state->q + hands_finger_offset((hands_finger)f);
        double want[3] = {0, 0.3, 0.4};
        for (int j = 0; j < 3; j++)
            q[j] = fmin(fmax(want[j], d->lower[j]), d->upper[j]);
        hands_finger_apply_coupling(model, (hands_finger)f, q);
    }
}

int hands_finger_check_limits(const hands_hand_model *model, hands_finger f, const double *q,
                              int check_coupling)
{
    int n = hands_finger_dof(f);
    if (n == 0)
        return 0;
    const hands_digit_spec *d = &model->spec.digit[f];
    for (int j = 0; j < n; j++)
        if (!isfinite(q[j]) || q[j] < d->lower[j] - 1e-9 || q[j] > d->upper[j] + 1e-9)
            return j;
    if (f != HANDS_THUMB && check_coupling &&
        fabs(q[3] - hands_coupling_eval(&d->coupling, q[2], NULL)) > 1e-9)
        return 3;
    return -1;
}
