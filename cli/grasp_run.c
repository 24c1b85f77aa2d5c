/* The grasp's pipeline shared by hands grasp, validate and eval (grasp_run.h). */
#define _XOPEN_SOURCE 700 /* realpath */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grasp_run.h"

static int fail(cli_grasp *g, const char *stage, const hands_error *err)
{
    g->stage = stage;
    fprintf(stderr, "hands: %s: %s\n", g->p.name, err->message);
    return CLI_EXIT_FAIL;
}

/* The plan's chosen candidate, then the untested ones by cost: into order, how many. */
static int candidate_order(const hands_plan *first, int *order)
{
    int n = 0;
    order[n++] = first->chosen;
    for (int i = 0; i < first->count; i++) {
        if (first->candidates[i].status != HANDS_CANDIDATE_UNTESTED)
            continue;
        int k = n++;
        while (k > 1 && first->candidates[order[k - 1]].cost > first->candidates[i].cost)
            order[k] = order[k - 1], k--;
        order[k] = i;
    }
    return n;
}

/* The motion of the candidate p holds now, in place of the last one. */
static hands_status make_motion(cli_grasp *g, const hands_motion_options *mo, hands_error *err)
{
    cli_planned *p = &g->p;
    hands_scene_world *w = p->world;
    hands_timeline_destroy(g->t);
    g->t = NULL;
    hands_motion_input in = {w->hand, w->arm, &p->postures, &p->plan, p->parts, p->part_count, g->bvh,
                             &w->support, w->obstacles, w->obstacle_count, w->arm_start.q, &w->hand_start};
    return hands_motion_make(&in, mo, p->ws, &g->t, &g->rep, err);
}

bool cli_validation_ok(const hands_validation *v)
{
    return v->sim.stable && v->quality.force_closure && v->max_penetration <= CLI_PENETRATION_LIMIT;
}

/* Whether grasp a is better than b: ok, then more directions held, then the larger Q1. */
static bool better(const cli_grasp_attempt *a, const cli_grasp_attempt *b)
{
    if (a->ok != b->ok)
        return a->ok;
    return a->directions_ok != b->directions_ok ? a->directions_ok > b->directions_ok : a->q1 > b->q1;
}

/* Validates the motion just made and records it; 1 when it is ok (cli_validation_ok). */
static int attempt(cli_grasp *g, int pick, hands_status *st, hands_error *err)
{
    if ((*st = cli_grasp_validate(g, err)) != HANDS_OK)
        return 0;
    cli_grasp_attempt *r = &g->attempt[g->attempts++];
    r->pick = pick, r->candidate = g->p.plan.chosen, r->directions_ok = g->v.sim.directions_ok, r->q1 = g->v.quality.q1;
    r->ok = cli_validation_ok(&g->v);
    return r->ok;
}

int cli_grasp_make(const cli_task *task, const hands_motion_options *mo, const char *who, int attempts,
                   cli_grasp *g, hands_error *err)
{
    memset(g, 0, sizeof *g);
    g->task = task;
    double t0 = cli_now_ms();
    int rc = cli_plan_make(task, false, &g->p, err);
    if (rc >= 0) {
        g->stage = "plan";
        return rc;
    }
    g->ms[0] = cli_now_ms() - t0;
    cli_progress(who, "plan", g->ms[0]);
    cli_planned *p = &g->p;
    if (p->status != HANDS_OK)
        return fail(g, "plan", err);
    if (hands_bvh_build(p->world->target, NULL, &g->bvh, err) != HANDS_OK)
        return fail(g, "motion", err);
    attempts = attempts < CLI_GRASP_MAX_ATTEMPTS ? attempts : CLI_GRASP_MAX_ATTEMPTS;
    /* the chosen grasp; when its motion cannot be made, or (attempts > 0) it does not hold, the
       next ones by their costs */
    int order[HANDS_CANDIDATE_MAX];
    static hands_plan first;
    first = p->plan;
    int n = candidate_order(&first, order), made = -1, current = -1, best = -1;
    hands_status st = HANDS_ERR_UNREACHABLE;
    hands_error why;
    /* at most 8 motions tried; a candidate the plan's tests reject costs no motion. A pick the
       user made is kept: no other candidate is tried. */
    int last = task->pick >= 0 ? 1 : n;
    for (int k = 0, tries = 0; k < last && tries < 8 && g->attempts < (attempts > 0 ? attempts : 1); k++) {
        if (k > 0) {
            current = -1; /* p is replaced, whether or not the pick passes */
            cli_plan_pick(task, order[k], p, &why);
            if (p->status != HANDS_OK)
                continue;
        }
        tries++;
        st = make_motion(g, mo, made < 0 ? err : &why);
        current = st == HANDS_OK ? k : -1;
        if (st != HANDS_OK) {
            if (who)
                fprintf(stderr, "%s: candidate %d: %s\n", who, order[k], (made < 0 ? err : &why)->message);
            continue;
        }
        made = k;
        if (attempts <= 0)
            break;
        hands_status vs;
        int holds = attempt(g, order[k], &vs, err);
        if (vs != HANDS_OK)
            return fail(g, "validate", err);
        if (best < 0 || better(&g->attempt[g->attempts - 1], &g->attempt[best]))
            best = g->attempts - 1;
        if (holds)
            break;
        if (who)
            fprintf(stderr, "%s: candidate %d holds in %d of 6 directions, %s\n", who, g->p.plan.chosen,
                    g->v.sim.directions_ok, g->v.quality.force_closure ? "force closure" : "not force closure");
    }
    if (made < 0)
        return fail(g, "motion", err);
    /* none was ok: the best, made again (the last tried may be another, or none: a later pick
       that failed replaced the plan) */
    if (best >= 0 && (current < 0 || g->attempt[best].pick != order[current])) {
        int c = g->attempt[best].pick;
        cli_plan_pick(task, c, p, err);
        if (p->status != HANDS_OK || (st = make_motion(g, mo, err)) != HANDS_OK)
            return fail(g, "motion", err);
        if ((st = cli_grasp_validate(g, err)) != HANDS_OK)
            return fail(g, "validate", err);
    }
    for (int i = 0; i < 4; i++) {
        g->ms[1 + i] = g->rep.timings_ms[i];
        cli_progress(who, hands_motion_phase_name((hands_motion_phase)i), g->ms[1 + i]);
    }
    return -1;
}

void cli_grasp_free(cli_grasp *g)
{
    if (!g)
        return;
    hands_timeline_destroy(g->t);
    hands_bvh_destroy(g->bvh);
    cli_planned_free(&g->p);
    g->t = NULL, g->bvh = NULL;
}

/* The frame of the grasp: the end of the closing (the last frame without a close phase). */
static int cli_grasp_frame(const hands_timeline *t)
{
    const hands_timeline_phase *close = hands_timeline_find_phase(t, "close");
    int k = close ? (int)lround(close->end * t->fps) : t->frame_count - 1;
    return k < t->frame_count ? k : t->frame_count - 1;
}

/* ---- validation (issue 13's measures on the final grasp) ---- */

hands_status cli_validate_state(const hands_scene_world *w, const hands_scene_object *target, const hands_bvh *tree,
                                const hands_hand_state *hand, hands_transform palm, const double *arm_q,
                                int contact_count, const hands_vec3 *points, const hands_vec3 *normals,
                                double max_penetration, hands_validation *v, hands_error *err)
{
    hands_arm_pose ap;
    hands_status st = hands_arm_fk(w->arm, arm_q, &ap, err);
    if (st != HANDS_OK)
        return st;
    hands_validate_input in = {w->hand,   hand,        palm,           &ap,     w->target,      tree,
                               target->mass, target->density, target->friction, contact_count, points, normals,
                               max_penetration};
    return hands_grasp_validate(&in, NULL, v, err);
}

hands_status cli_grasp_validate(cli_grasp *g, hands_error *err)
{
    double t0 = cli_now_ms();
    const hands_timeline *t = g->t;
    const hands_timeline_frame *f = &t->frames[cli_grasp_frame(t)];
    hands_vec3 points[HANDS_TIMELINE_MAX_CONTACTS], normals[HANDS_TIMELINE_MAX_CONTACTS];
    for (int i = 0; i < t->contact_count; i++)
        points[i] = t->contacts[i].point, normals[i] = t->contacts[i].normal;
    hands_status st = cli_validate_state(g->p.world, &g->p.scene.target, g->bvh, &f->hand, f->palm, f->arm,
                                         t->contact_count, points, normals, g->rep.max_penetration, &g->v, err);
    g->validated = st == HANDS_OK;
    g->validate_ms += cli_now_ms() - t0;
    return st;
}

void cli_validation_measures(cJSON *o, const hands_validation *v)
{
    cJSON_AddNumberToObject(o, "q1", v->quality.q1);
    cJSON_AddNumberToObject(o, "gws_volume", v->quality.gws_volume);
    cJSON_AddBoolToObject(o, "force_closure", v->quality.force_closure);
    cJSON_AddNumberToObject(o, "max_penetration", v->max_penetration);
    cJSON_AddNumberToObject(o, "contacts", v->contacts);
}

cJSON *cli_validation_json(const hands_validation *v)
{
    cJSON *o = cJSON_CreateObject(), *dirs = cJSON_CreateArray();
    cJSON_AddBoolToObject(o, "stable", v->sim.stable);
    for (int i = 0; i < HANDS_SIM_DIRECTIONS; i++) {
        const hands_sim_direction *d = &v->sim.direction[i];
        cJSON *q = cJSON_CreateObject();
        cJSON_AddStringToObject(q, "axis", d->axis);
        cJSON_AddNumberToObject(q, "moved", d->moved);
        cJSON_AddNumberToObject(q, "turned", d->turned);
        cJSON_AddBoolToObject(q, "ok", d->ok);
        cJSON_AddItemToArray(dirs, q);
    }
    cJSON_AddItemToObject(o, "directions", dirs);
    cli_validation_measures(o, v);
    cJSON *links = cJSON_CreateArray();
    for (int i = 0; i < v->link_count; i++) {
        const hands_validation_link *l = &v->links[i];
        cJSON *q = cJSON_CreateObject();
        cJSON_AddStringToObject(q, "digit", l->digit < 0 ? "palm" : hands_finger_name((hands_finger)l->digit));
        if (l->digit < 0)
            cJSON_AddNullToObject(q, "link");
        else
            cJSON_AddNumberToObject(q, "link", l->link);
        cJSON_AddNumberToObject(q, "contacts", l->contacts);
        cJSON_AddNumberToObject(q, "penetration", l->penetration);
        cJSON_AddItemToArray(links, q);
    }
    cJSON_AddItemToObject(o, "links", links);
    return o;
}

/* ---- the keys that let a report be rebuilt ---- */

/* A number that reads back to the same double (17 significant digits); null when not finite. */
static cJSON *cli_json_exact(double v)
{
    if (!isfinite(v))
        return cJSON_CreateNull();
    char s[40];
    snprintf(s, sizeof s, "%.17g", v);
    return cJSON_CreateRaw(s);
}

static cJSON *cli_json_exact_doubles(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; i < n; i++)
        cJSON_AddItemToArray(a, cli_json_exact(v[i]));
    return a;
}

static cJSON *exact_vec3(hands_vec3 v)
{
    double a[3] = {v.x, v.y, v.z};
    return cli_json_exact_doubles(a, 3);
}

static cJSON *exact_pose(hands_transform t)
{
    cJSON *o = cJSON_CreateObject();
    double q[4] = {t.rot.w, t.rot.x, t.rot.y, t.rot.z};
    cJSON_AddItemToObject(o, "position", exact_vec3(t.pos));
    cJSON_AddItemToObject(o, "orientation", cli_json_exact_doubles(q, 4));
    return o;
}

static cJSON *absolute_path(const char *path)
{
    if (!path)
        return cJSON_CreateNull();
    char *abs = realpath(path, NULL);
    cJSON *s = cJSON_CreateString(abs ? abs : path);
    free(abs);
    return s;
}

cJSON *cli_grasp_source_json(const cli_grasp *g)
{
    const cli_planned *p = &g->p;
    const hands_scene_object *t = &p->scene.target;
    const hands_scene_hand *h = &p->scene.hand;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "scene", absolute_path(g->task ? g->task->scene : NULL));
    cJSON_AddItemToObject(o, "file", absolute_path(g->task ? g->task->file : NULL));
    if (t->is_mesh)
        cJSON_AddItemToObject(o, "mesh", absolute_path(t->mesh_path));
    else
        cJSON_AddNullToObject(o, "mesh");
    cJSON_AddStringToObject(o, "units", hands_length_unit_name(t->units));
    cJSON_AddStringToObject(o, "up", t->y_up ? "y" : "z");
    cJSON_AddItemToObject(o, "scale", cli_json_exact(t->scale));
    cJSON_AddStringToObject(o, "goal", p->scene.task.goal);
    cJSON_AddStringToObject(o, "side", h->left ? "left" : "right");
    cJSON_AddStringToObject(o, "hand", h->model_path[0] ? "model" : h->webxr ? "webxr" : "default");
    if (h->model_path[0])
        cJSON_AddItemToObject(o, "hand_model", absolute_path(h->model_path));
    else
        cJSON_AddNullToObject(o, "hand_model");
    cJSON_AddItemToObject(o, "mass", cli_json_exact(t->mass));
    cJSON_AddItemToObject(o, "density", cli_json_exact(t->density));
    cJSON_AddItemToObject(o, "friction", cli_json_exact(t->friction));
    hands_vec3 lo = {0, 0, 0}, hi = {0, 0, 0};
    if (p->world)
        hands_mesh_bounds(p->world->target, &lo, &hi);
    cJSON *b = cJSON_CreateObject();
    cJSON_AddItemToObject(b, "min", exact_vec3(lo));
    cJSON_AddItemToObject(b, "max", exact_vec3(hi));
    cJSON_AddItemToObject(o, "bounds", b);
    return o;
}

cJSON *cli_grasp_final_json(const cli_grasp *g)
{
    const hands_timeline *t = g->t;
    int k = cli_grasp_frame(t);
    const hands_timeline_frame *f = &t->frames[k];
    cJSON *o = cJSON_CreateObject(), *cs = cJSON_CreateArray();
    cJSON_AddNumberToObject(o, "frame", k);
    cJSON_AddItemToObject(o, "time", cli_json_exact(k / t->fps));
    cJSON_AddItemToObject(o, "hand", cli_json_exact_doubles(f->hand.q, HANDS_HAND_DOF));
    cJSON_AddItemToObject(o, "arm", cli_json_exact_doubles(f->arm, HANDS_ARM_JOINTS));
    cJSON_AddItemToObject(o, "palm", exact_pose(f->palm));
    for (int i = 0; i < t->contact_count; i++) {
        const hands_timeline_contact *c = &t->contacts[i];
        cJSON *q = cJSON_CreateObject();
        if (c->digit < 0)
            cJSON_AddStringToObject(q, "digit", "palm");
        else
            cJSON_AddStringToObject(q, "digit", hands_finger_name((hands_finger)c->digit));
        cJSON_AddNumberToObject(q, "link", c->link);
        cJSON_AddItemToObject(q, "point", exact_vec3(c->point));
        cJSON_AddItemToObject(q, "normal", exact_vec3(c->normal));
        cJSON_AddItemToObject(q, "depth", cli_json_exact(c->depth));
        cJSON_AddItemToArray(cs, q);
    }
    cJSON_AddItemToObject(o, "contacts", cs);
    cJSON_AddItemToObject(o, "max_penetration", cli_json_exact(g->rep.max_penetration));
    return o;
}

cJSON *cli_attempts_json(const cli_grasp *g)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; i < g->attempts; i++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "candidate", g->attempt[i].candidate);
        cJSON_AddNumberToObject(o, "directions_ok", g->attempt[i].directions_ok);
        cJSON_AddNumberToObject(o, "q1", g->attempt[i].q1);
        cJSON_AddBoolToObject(o, "stable", g->attempt[i].directions_ok == HANDS_SIM_DIRECTIONS);
        cJSON_AddBoolToObject(o, "ok", g->attempt[i].ok);
        cJSON_AddItemToArray(a, o);
    }
    return a;
}
