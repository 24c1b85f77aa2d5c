/* The six-direction hold test in MuJoCo (simulate.h): loading the model from memory, MuJoCo's
 * error and warning handlers, and the protocol. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "sim/mjcf.h"

hands_sim_options hands_sim_options_defaults(void)
{
    hands_sim_options o;
    memset(&o, 0, sizeof o);
    o.grip = 6;
    o.grip_min = 3;
    o.grip_friction = 0.6;
    o.grip_safety = 2;
    o.grip_max = 60;
    o.touch_distance = 0.002;
    o.stiffness = 2.5;
    o.load_scale = 1;
    o.damping = 0.05;
    o.armature = 2e-4;
    o.torsional_friction = 0.005;
    o.settle_time = 0.2;
    o.pull_time = 1;
    o.gravity = 9.81;
    o.pull_factor = 1;
    o.max_move = 0.02;
    o.max_turn = 15 * HANDS_PI / 180;
    o.timestep = 0.002;
    o.iterations = 50;
    o.noslip_iterations = 10;
    o.impratio = 10;
    o.max_hulls = 16;
    o.concavity = 0.15;
    return o;
}

/* ---- MuJoCo's handlers ---------------------------------------------------------------------
 * MuJoCo 2.2 reports fatal errors through mju_user_error, which must not return (the default
 * prints and exits). Inside a HANDS call the handler jumps back to the call with the message;
 * everything it jumps over is plain C engine code (the XML compiler installs handlers of its
 * own while it runs). Outside, both handlers hand over to whatever was installed before. */

static pthread_once_t handlers_once = PTHREAD_ONCE_INIT;
static pthread_mutex_t compile_lock = PTHREAD_MUTEX_INITIALIZER;
static void (*previous_error)(const char *);
static void (*previous_warning)(const char *);
static _Thread_local jmp_buf *error_jump;
static _Thread_local char error_text[256];
static _Thread_local int inside_call;

static void on_error(const char *msg)
{
    if (error_jump) {
        snprintf(error_text, sizeof error_text, "%s", msg ? msg : "");
        longjmp(*error_jump, 1);
    }
    if (previous_error)
        previous_error(msg);
    /* MuJoCo's own behaviour for a caller that installed nothing: it cannot go on */
    fprintf(stderr, "ERROR: %s\n", msg ? msg : "");
    exit(EXIT_FAILURE);
}

static void on_warning(const char *msg)
{
    if (inside_call) { /* counted from mjData.warning; the library never prints */
        hands__log(HANDS_LOG_DEBUG, "simulation: MuJoCo warning: %s", msg ? msg : "");
        return;
    }
    if (previous_warning)
        previous_warning(msg);
}

static void install_handlers(void)
{
    previous_error = mju_user_error;
    previous_warning = mju_user_warning;
    mju_user_error = on_error;
    mju_user_warning = on_warning;
}

/* ---- one run ---------------------------------------------------------------------------------- */

typedef struct sim_run {
    const char *xml;
    const sim_plan *plan;
    const hands_sim_options *o;
    double mass;
    mjVFS *vfs;
    mjModel *m;
    mjData *d;
    mjtNum *saved;  /* the settled state each direction starts from: qpos, qvel, the solver's
                       warm start, ctrl (all that mj_step reads besides the applied forces);
                       restoring these is exact and much cheaper than mj_copyData */
    int saved_warnings;
    int locked;
    int object;     /* body id */
    char load_error[512];
    hands_sim_result r;
} sim_run;

#define MODEL_FILE "hands-hold.xml"

/* Compiles the XML from a virtual file (MuJoCo 2.2's XML compiler swaps global handlers, so
 * compiles are serialised). 0 on success, else load_error says why. */
static int load(sim_run *s)
{
    int len = (int)strlen(s->xml);
    if (mj_makeEmptyFileVFS(s->vfs, MODEL_FILE, len) != 0) {
        snprintf(s->load_error, sizeof s->load_error, "the virtual file system refused the model file");
        return -1;
    }
    memcpy(s->vfs->filedata[mj_findFileVFS(s->vfs, MODEL_FILE)], s->xml, (size_t)len);
    pthread_mutex_lock(&compile_lock);
    s->locked = 1;
    s->m = mj_loadXML(MODEL_FILE, s->vfs, s->load_error, (int)sizeof s->load_error);
    s->locked = 0;
    pthread_mutex_unlock(&compile_lock);
    if (!s->m)
        return -1;
    s->d = mj_makeData(s->m);
    s->saved = malloc(sizeof(mjtNum) * (size_t)(s->m->nq + 2 * s->m->nv + s->m->nu));
    if (!s->d || !s->saved) {
        snprintf(s->load_error, sizeof s->load_error, "out of memory for its data");
        return -1;
    }
    s->object = mj_name2id(s->m, mjOBJ_BODY, "object");
    return 0;
}

static int warnings(const mjData *d)
{
    int n = 0;
    for (int i = 0; i < mjNWARNING; i++)
        n += d->warning[i].number;
    return n;
}

static v3 body_com(const sim_run *s, const mjData *d)
{
    const mjtNum *p = d->xipos + 3 * s->object;
    return v3_make(p[0], p[1], p[2]);
}

static quat body_rot(const sim_run *s, const mjData *d)
{
    const mjtNum *q = d->xquat + 4 * s->object;
    return quat_make(q[0], q[1], q[2], q[3]);
}

static double turn_angle(quat a, quat b)
{
    double c = fabs(quat_dot(a, b));
    return 2 * acos(c > 1 ? 1 : c);
}

/* Copies the state into or out of s->saved. */
static void state_copy(sim_run *s, int restore)
{
    const mjModel *m = s->m;
    mjtNum *parts[4] = {s->d->qpos, s->d->qvel, s->d->qacc_warmstart, s->d->ctrl};
    int sizes[4] = {m->nq, m->nv, m->nv, m->nu};
    mjtNum *at = s->saved;
    for (int i = 0; i < 4; i++) {
        if (restore)
            memcpy(parts[i], at, sizeof(mjtNum) * (size_t)sizes[i]);
        else
            memcpy(at, parts[i], sizeof(mjtNum) * (size_t)sizes[i]);
        at += sizes[i];
    }
}

/* The grasp with its squeeze, settled: into s->saved. */
static void settle(sim_run *s, v3 *com0, quat *rot0)
{
    mj_resetData(s->m, s->d);
    for (int i = 0; i < s->plan->actuators; i++)
        s->d->ctrl[i] = s->plan->ctrl[i];
    mj_forward(s->m, s->d);
    *com0 = body_com(s, s->d), *rot0 = body_rot(s, s->d);
    int steps = (int)ceil(s->o->settle_time / s->o->timestep);
    for (int k = 0; k < steps; k++)
        mj_step(s->m, s->d);
    s->r.contacts = s->d->ncon;
    for (int i = 0; i < s->d->ncon; i++) {
        mjtNum f[6];
        mj_contactForce(s->m, s->d, i, f);
        s->r.grip_force += f[0]; /* the normal component, in the contact's frame */
    }
    s->r.settle_moved = v3_dist(body_com(s, s->d), *com0);
    s->r.warnings = warnings(s->d);
    s->saved_warnings = warnings(s->d);
    state_copy(s, 0);
}

static const char *const axis_names[HANDS_SIM_DIRECTIONS] = {"+x", "-x", "+y", "-y", "+z", "-z"};

/* One pull from the settled grasp. */
static void pull(sim_run *s, int k, v3 com0, quat rot0)
{
    hands_sim_direction *out = &s->r.direction[k];
    v3 dir = v3_make(0, 0, 0);
    dir.x = k == 0 ? 1 : k == 1 ? -1 : 0, dir.y = k == 2 ? 1 : k == 3 ? -1 : 0, dir.z = k == 4 ? 1 : k == 5 ? -1 : 0;
    snprintf(out->axis, sizeof out->axis, "%s", axis_names[k]);
    out->direction = dir;
    state_copy(s, 1);
    double force = s->mass * s->o->gravity * s->o->pull_factor;
    mjtNum *f = s->d->xfrc_applied + 6 * s->object;
    f[0] = force * dir.x, f[1] = force * dir.y, f[2] = force * dir.z;
    int bad = s->d->warning[mjWARN_BADQACC].number;
    int steps = (int)ceil(s->o->pull_time / s->o->timestep);
    out->ok = true;
    for (int i = 0; i < steps && out->ok; i++) {
        mj_step(s->m, s->d);
        out->moved = fmax(out->moved, v3_dist(body_com(s, s->d), com0));
        out->turned = fmax(out->turned, turn_angle(body_rot(s, s->d), rot0));
        /* MuJoCo resets a diverged simulation: that pull proves nothing */
        out->ok = out->moved < s->o->max_move && out->turned < s->o->max_turn &&
                  s->d->warning[mjWARN_BADQACC].number == bad;
    }
    s->r.warnings += warnings(s->d) - s->saved_warnings;
    s->saved_warnings = warnings(s->d);
}

static void protocol(sim_run *s)
{
    v3 com0;
    quat rot0;
    settle(s, &com0, &rot0);
    for (int k = 0; k < HANDS_SIM_DIRECTIONS; k++) {
        pull(s, k, com0, rot0);
        s->r.directions_ok += s->r.direction[k].ok;
    }
    s->r.stable = s->r.directions_ok == HANDS_SIM_DIRECTIONS;
}

/* Everything that calls MuJoCo, under the error jump. The state lives in *s, outside this frame,
 * so that it is still valid after a jump. */
static hands_status guarded(sim_run *s, hands_error *err)
{
    jmp_buf jump;
    if (setjmp(jump)) {
        error_jump = NULL;
        if (s->locked) {
            s->locked = 0;
            pthread_mutex_unlock(&compile_lock);
        }
        return hands__fail(err, HANDS_ERR_INTERNAL, "simulation: MuJoCo failed: %s", error_text);
    }
    error_jump = &jump;
    hands_status st = HANDS_OK;
    if (load(s) != 0) {
        char *nl;
        while ((nl = strchr(s->load_error, '\n')))
            *nl = ' ';
        st = hands__fail(err, HANDS_ERR_INTERNAL, "simulation: MuJoCo rejected the model: %s", s->load_error);
    } else if (!s->plan) { /* sim__compile: the load and 200 steps are the test */
        for (int k = 0; k < 200; k++)
            mj_step(s->m, s->d);
    } else if (s->object < 0 || s->m->nu != s->plan->actuators) {
        st = hands__fail(err, HANDS_ERR_INTERNAL, "simulation: the compiled model lacks its object or actuators");
    } else {
        protocol(s);
    }
    error_jump = NULL;
    return st;
}

double sim__now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Frees what a run holds. */
static void run_free(sim_run *s)
{
    free(s->saved);
    mj_deleteData(s->d);
    mj_deleteModel(s->m);
    if (s->vfs)
        mj_deleteVFS(s->vfs);
    free(s->vfs);
    free(s);
}

hands_status hands_sim_hold_test(const hands_sim_input *in, const hands_sim_options *opts, hands_sim_result *out,
                                 hands_error *err)
{
    double t0 = sim__now();
    hands_sim_options o = opts ? *opts : hands_sim_options_defaults();
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: NULL result");
    char *xml = NULL;
    sim_plan plan;
    hands_status st = sim__mjcf(in, &o, &xml, &plan, err);
    if (st != HANDS_OK)
        return st;
    sim_run *s = calloc(1, sizeof *s);
    mjVFS *vfs = malloc(sizeof *vfs); /* about 2 MB: never on the stack */
    if (!s || !vfs) {
        free(s), free(vfs), free(xml);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "simulation: out of memory");
    }
    mj_defaultVFS(vfs);
    s->xml = xml, s->plan = &plan, s->o = &o, s->mass = in->mass, s->vfs = vfs;
    pthread_once(&handlers_once, install_handlers);
    inside_call = 1;
    st = guarded(s, err);
    inside_call = 0;
    if (st == HANDS_OK) {
        s->r.hulls = plan.hulls;
        for (int f = 0; f < HANDS_FINGER_COUNT; f++)
            s->r.touching += (plan.touching_bits >> f) & 1u;
        s->r.seconds = sim__now() - t0;
        *out = s->r;
    }
    run_free(s);
    free(xml);
    return st;
}

hands_status sim__compile(const char *xml, hands_error *err)
{
    sim_run *s = calloc(1, sizeof *s);
    if (!s || !(s->vfs = malloc(sizeof *s->vfs))) {
        free(s);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "simulation: out of memory");
    }
    mj_defaultVFS(s->vfs);
    s->xml = xml;
    pthread_once(&handlers_once, install_handlers);
    inside_call = 1;
    hands_status st = guarded(s, err);
    inside_call = 0;
    run_free(s);
    return st;
}

hands_status hands_sim_mjcf(const hands_sim_input *in, const hands_sim_options *opts, char **xml, hands_error *err)
{
    hands_sim_options o = opts ? *opts : hands_sim_options_defaults();
    sim_plan plan;
    if (!xml)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "simulation: NULL output");
    return sim__mjcf(in, &o, xml, &plan, err);
}
