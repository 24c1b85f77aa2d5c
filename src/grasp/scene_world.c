/* The world a scene describes: where its bodies stand (the default placement on the support),
 * and (hands_scene_world_build) the target, support, obstacles, hand and arm built from it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/vecmath.h"
#include "grasp/scene_internal.h"
#include "hands/classify.h"
#include "hands/environment.h"
#include "hands/pose.h"
#include "hands/rig.h"
#include "hands/scene.h"

const char *scene__hand_mismatch(const hands_scene_hand *h, const hands_hand_spec *spec, unsigned given, char *why,
                                 size_t cap)
{
    if ((given & SCENE_HAND_LENGTH) && fabs(h->length - spec->hand_length) > 1e-9) {
        snprintf(why, cap, "%g m, but the hand model %s is %g m long (give the model or the size, not both)", h->length,
                 h->model_path, spec->hand_length);
        return "length";
    }
    if ((given & SCENE_HAND_BREADTH) && fabs(h->breadth - spec->hand_breadth) > 1e-9) {
        snprintf(why, cap, "%g m, but the hand model %s is %g m broad (give the model or the size, not both)",
                 h->breadth, h->model_path, spec->hand_breadth);
        return "breadth";
    }
    if ((given & SCENE_HAND_SIDE) && h->left != (spec->side == HANDS_LEFT)) {
        snprintf(why, cap, "%s, but the hand model %s is a %s hand", h->left ? "left" : "right", h->model_path,
                 spec->side == HANDS_LEFT ? "left" : "right");
        return "side";
    }
    return NULL;
}

double hands_scene_support_top(const hands_scene_support *support)
{
    if (!support || support->kind == HANDS_SUPPORT_NONE)
        return 0;
    if (support->kind == HANDS_SUPPORT_PLANE)
        return support->height;
    /* a box: its highest corner (the top face's height when the box is not tilted) */
    const hands_primitive *b = &support->box;
    double top = -INFINITY;
    for (int k = 0; k < 8; k++) {
        v3 corner = v3_make((k & 1 ? 0.5 : -0.5) * b->dims[0], (k & 2 ? 0.5 : -0.5) * b->dims[1],
                            (k & 4 ? 0.5 : -0.5) * b->dims[2]);
        top = fmax(top, xform_apply(b->pose, corner).z);
    }
    return top;
}

hands_status hands_scene_object_primitive(const hands_scene_support *support, const hands_scene_object *obj,
                                          hands_primitive *out, hands_error *err)
{
    if (!obj || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "scene object: NULL argument");
    if (obj->is_mesh)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "scene object %s: a mesh, not a primitive", obj->name);
    hands_error why;
    hands_status st = hands_primitive_validate(&obj->primitive, &why);
    if (st != HANDS_OK)
        return hands__fail(err, st, "scene object %s: %s", obj->name, why.message);
    *out = obj->primitive;
    if (!obj->has_pose) {
        /* upright (identity orientation): every primitive is centred on its local z axis, and its
         * lowest point lies the half extent along z below its centre */
        double half_z = hands_primitive_local_half_extents(&obj->primitive).z;
        out->pose = xform_make(quat_identity(), v3_make(0, 0, hands_scene_support_top(support) + half_z));
    }
    return HANDS_OK;
}

/* ---- the hand and the arm: one source, the scene's hand ---- */

hands_status hands_scene_hand_model_create(const hands_scene *scene, hands_hand_model **out, hands_error *err)
{
    if (!scene || !out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "scene hand: NULL argument");
    *out = NULL;
    const hands_scene_hand *h = &scene->hand;
    hands_hand_model *m = NULL;
    hands_error why;
    if (h->webxr) {
        if (hands_hand_model_create_webxr(h->left ? HANDS_LEFT : HANDS_RIGHT, &m, &why) != HANDS_OK)
            return hands__fail(err, why.code, "hand.rig: %s", why.message);
    } else if (h->model_path[0]) {
        if (hands_hand_model_load(h->model_path, &m, &why) != HANDS_OK)
            return hands__fail(err, why.code, "hand.model: %s", why.message);
        char reason[HANDS_ERROR_MESSAGE_MAX];
        const char *key = scene__hand_mismatch(h, hands_hand_model_spec(m),
                                               SCENE_HAND_LENGTH | SCENE_HAND_BREADTH | SCENE_HAND_SIDE, reason,
                                               sizeof reason);
        if (key) {
            hands_hand_model_destroy(m);
            return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "hand.%s: %s", key, reason);
        }
    } else {
        hands_hand_params p = hands_hand_params_defaults();
        p.hand_length = h->length;
        p.hand_breadth = h->breadth;
        p.side = h->left ? HANDS_LEFT : HANDS_RIGHT;
        if (hands_hand_model_create(&p, &m, &why) != HANDS_OK)
            return hands__fail(err, why.code, "hand: %s", why.message);
    }
    *out = m;
    return HANDS_OK;
}

hands_arm_params hands_scene_arm_params(const hands_scene *scene)
{
    hands_arm_params p = hands_arm_params_defaults();
    if (!scene)
        return p;
    p.side = scene->hand.left ? HANDS_ARM_LEFT : HANDS_ARM_RIGHT;
    p.stature = scene->arm.stature;
    p.shoulder = scene->arm.has_shoulder ? scene->arm.shoulder : hands_arm_default_shoulder(p.side);
    p.hand_length = scene->hand.length; /* the hand's own length: the arm keeps no other */
    return p;
}

/* ---- the assembled world ---- */

hands_scene_world_options hands_scene_world_options_defaults(void)
{
    hands_scene_world_options o = {64, 64};
    return o;
}

/* "name: message" for errors of a scene object (the message of `why`, not err itself). */
static hands_status object_fail(hands_error *err, hands_status st, const char *what, const hands_error *why)
{
    return hands__fail(err, st, "%s: %s", what, why->message[0] ? why->message : hands_status_name(st));
}

static hands_status place_target(hands_scene_world *w, const hands_scene *s, const hands_scene_world_options *o,
                                 hands_error *err)
{
    const hands_scene_object *t = &s->target;
    hands_error why;
    hands_error_clear(&why);
    w->classify = s->classify;
    w->target_fit = 1;
    if (t->is_mesh) {
        hands_status st = hands_scene_object_load_mesh(t, true, w->support_top, &w->target, &w->target_fit, &why);
        return st == HANDS_OK ? st : hands__fail(err, st, "%s", why.message); /* names the file */
    }
    hands_status st = hands_scene_object_primitive(&s->support, t, &w->target_primitive, &why);
    if (st == HANDS_OK)
        st = hands_primitive_mesh(&w->target_primitive, o->primitive_segments, &w->target, &why);
    if (st != HANDS_OK)
        return object_fail(err, st, "target", &why);
    w->target_is_primitive = true;
    hands_scene_classify *k = &w->classify;
    if (!k->force_type && !k->force_pose) { /* classifying the triangulation gives the primitive itself */
        k->force_type = k->force_dims = k->force_pose = true;
        k->type = w->target_primitive.type;
        memcpy(k->dims, w->target_primitive.dims, sizeof k->dims);
        k->pose = w->target_primitive.pose;
    }
    return HANDS_OK;
}

/* Obstacles as primitives: a primitive as placed, a mesh by its circumscribing best fit. */
static hands_status place_obstacles(hands_scene_world *w, const hands_scene *s, const hands_scene_world_options *o,
                                    hands_error *err)
{
    for (int i = 0; i < s->obstacle_count; i++) {
        const hands_scene_object *ob = &s->obstacles[i];
        hands_environment_body *b = &w->obstacles[i];
        snprintf(b->name, sizeof b->name, "%s", ob->name);
        char what[96];
        snprintf(what, sizeof what, "obstacles[%d] (%s)", i, ob->name);
        hands_error why;
        hands_error_clear(&why);
        hands_status st;
        if (!ob->is_mesh) {
            if ((st = hands_scene_object_primitive(&s->support, ob, &b->primitive, &why)) != HANDS_OK)
                return object_fail(err, st, what, &why);
            continue;
        }
        hands_mesh *m = NULL;
        hands_classify_options co = hands_classify_options_defaults();
        co.segment = false;
        co.grid_cells = o->obstacle_grid_cells;
        hands_classification *c = malloc(sizeof *c);
        if (!c)
            return hands__fail(err, HANDS_ERR_NO_MEMORY, "%s: out of memory", what);
        st = hands_scene_object_load_mesh(ob, true, w->support_top, &m, NULL, &why);
        if (st == HANDS_OK)
            st = hands_classify(m, &co, c, &why);
        if (st == HANDS_OK)
            b->primitive = c->primitive;
        hands_mesh_destroy(m);
        free(c);
        if (st != HANDS_OK)
            return object_fail(err, st, what, &why);
    }
    w->obstacle_count = s->obstacle_count;
    return HANDS_OK;
}

static hands_status hand_start(hands_scene_world *w, const hands_scene *s, hands_error *err)
{
    hands_system_posture p;
    if (!hands_system_posture_from_name(s->hand.start_posture, &p))
        return hands__fail(err, HANDS_ERR_NOT_FOUND,
                           "hand.start: '%s' is not a system posture (rest, fist, flat, pinch-TI, pinch-TM, pinch-TR, "
                           "pinch-TL)", s->hand.start_posture);
    if (p == HANDS_POSTURE_REST) {
        hands_hand_state_rest(w->hand, &w->hand_start);
        return HANDS_OK;
    }
    hands_system_postures *all = malloc(sizeof *all);
    if (!all)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "hand.start: out of memory");
    hands_error why;
    hands_status st = hands_system_postures_compute(w->hand, all, &why);
    if (st == HANDS_OK)
        w->hand_start = all->posture[p];
    free(all);
    return st == HANDS_OK ? st : hands__fail(err, st, "hand.start: %s", why.message);
}

static hands_status arm_and_hand(hands_scene_world *w, const hands_scene *s, hands_error *err)
{
    hands_error why;
    hands_status st = hands_scene_hand_model_create(s, &w->hand, err);
    if (st != HANDS_OK)
        return st;
    hands_arm_params p = hands_scene_arm_params(s);
    p.hand_length = hands_hand_model_spec(w->hand)->hand_length; /* the model's own, a rig's too */
    if ((st = hands_arm_model_create(&p, &w->arm, &why)) != HANDS_OK)
        return hands__fail(err, st, "arm: %s", why.message);
    w->shoulder = hands_arm_model_params(w->arm)->shoulder.pos;
    w->arm_start = hands_arm_state_rest(w->arm);
    if (s->arm.has_start) {
        const hands_arm_params *ap = hands_arm_model_params(w->arm);
        for (int j = 0; j < HANDS_ARM_JOINTS; j++) {
            if (!(s->arm.start[j] >= ap->lower[j] && s->arm.start[j] <= ap->upper[j]))
                return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                                   "arm.start[%d]: %s %g rad is outside its limits [%g, %g]", j, hands_arm_joint_name(j),
                                   s->arm.start[j], ap->lower[j], ap->upper[j]);
            w->arm_start.q[j] = s->arm.start[j];
        }
    }
    if ((st = hands_arm_fk(w->arm, w->arm_start.q, &w->arm_start_pose, &why)) != HANDS_OK)
        return hands__fail(err, st, "arm.start: %s", why.message);
    return hand_start(w, s, err);
}

static hands_status find_goal(hands_scene_world *w, const hands_scene *s, hands_error *err)
{
    hands_goal_base *kb = malloc(sizeof *kb);
    if (!kb)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "task.goal: out of memory");
    hands_error why;
    hands_status st = hands_goal_base_builtin(kb, &why);
    if (st == HANDS_OK && s->task.goals_path[0])
        st = hands_goal_base_load(kb, s->task.goals_path, &why);
    const hands_goal *g = st == HANDS_OK ? hands_goal_find(kb, s->task.goal) : NULL;
    if (g)
        w->goal = *g;
    free(kb);
    if (st != HANDS_OK)
        return hands__fail(err, st, "task.goals: %s", why.message);
    if (!g)
        return hands__fail(err, HANDS_ERR_NOT_FOUND, "task.goal: '%s' is not a goal of the knowledge base", s->task.goal);
    return HANDS_OK;
}

hands_status hands_scene_world_create(const hands_scene *scene, const hands_scene_world_options *opts,
                                      hands_scene_world **out, hands_error *err)
{
    if (!out)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "scene world: out is NULL");
    *out = NULL;
    hands_scene_world_options def = hands_scene_world_options_defaults();
    const hands_scene_world_options *o = opts ? opts : &def;
    if (!scene)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "scene world: scene is NULL");
    if (o->primitive_segments < 3 || o->primitive_segments > 4096 || o->obstacle_grid_cells < 8 ||
        o->obstacle_grid_cells > 512)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT,
                           "scene world: primitive_segments %d must be in 3..4096, obstacle_grid_cells %d in 8..512",
                           o->primitive_segments, o->obstacle_grid_cells);
    if (scene->obstacle_count < 0 || scene->obstacle_count > HANDS_SCENE_MAX_OBSTACLES)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "obstacles: %d, not 0..%d", scene->obstacle_count,
                           HANDS_SCENE_MAX_OBSTACLES);
    hands_scene_world *w = calloc(1, sizeof *w);
    if (!w)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "scene world: out of memory");
    w->support = scene->support;
    w->support_top = hands_scene_support_top(&scene->support);
    hands_status st = place_target(w, scene, o, err);
    if (st == HANDS_OK)
        st = place_obstacles(w, scene, o, err);
    if (st == HANDS_OK)
        st = arm_and_hand(w, scene, err);
    if (st == HANDS_OK)
        st = find_goal(w, scene, err);
    if (st != HANDS_OK) {
        hands_scene_world_destroy(w);
        return st;
    }
    *out = w;
    return HANDS_OK;
}

void hands_scene_world_destroy(hands_scene_world *w)
{
    if (!w)
        return;
    hands_mesh_destroy(w->target);
    hands_hand_model_destroy(w->hand);
    hands_arm_model_destroy(w->arm);
    free(w);
}
