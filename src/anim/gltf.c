/* The glTF 2.0 binary exporter (export.h): the scene's nodes, their motion as one animation,
 * and the file. Everything is placed in our Z-up world under one node that turns it Y up, so
 * the only conversion is that node's rotation. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anim/gltf_mesh.h"
#include "anim/gltf_rig.h"
#include "anim/skeleton.h"
#include "core/error.h"

/* world, the bones, object, table, skin: fixed by the scene's layout */
#define MAX_NODES (SKEL_BONES + 4)

/* Node indices of the scene, and each node's parent for the children lists. */
typedef struct scene {
    cJSON *node[MAX_NODES];
    int parent[MAX_NODES];
    int count;
    int world, bone[SKEL_BONES], object, table, skin;
    int object_moves;
} scene;

typedef struct poses {
    int frames;
    xform *bone;   /* [frames][SKEL_BONES], world (Z up) */
    double radius[HANDS_JOINT_COUNT];
} poses;

static const float SKIN[4] = {0.80f, 0.58f, 0.46f, 1}, ARM[4] = {0.74f, 0.53f, 0.42f, 1};
static const float OBJECT[4] = {0.20f, 0.42f, 0.78f, 1}, TABLE[4] = {0.52f, 0.37f, 0.22f, 1};

/* ---- poses ---------------------------------------------------------------------------------- */

static hands_status compute_poses(const hands_export_input *in, const gltf_rig *rig, poses *p, hands_error *err)
{
    const hands_timeline *t = in->timeline;
    p->frames = t->frame_count;
    p->bone = malloc(sizeof(xform) * SKEL_BONES * (size_t)t->frame_count);
    if (!p->bone)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "glTF: no memory for %d frames", t->frame_count);
    const quat *rot = rig->fits ? rig->hand_rot : NULL;
    for (int i = 0; i < t->frame_count; i++) {
        hands_status st = hands__skel_pose(in, &t->frames[i], rot, p->bone + SKEL_BONES * i, i ? NULL : p->radius, err);
        if (st != HANDS_OK)
            return st;
    }
    return HANDS_OK;
}

/* Bone b's transform relative to its parent at frame i (the root's: to the world node). */
static xform bone_local(const poses *p, int i, int b)
{
    const xform *w = p->bone + SKEL_BONES * i;
    int parent = hands__skel_parent(b);
    return parent < 0 ? w[b] : xform_mul(xform_inv(w[parent]), w[b]);
}

/* ---- nodes ---------------------------------------------------------------------------------- */

static void put_trs(cJSON *n, xform t)
{
    float tr[3] = {(float)t.pos.x, (float)t.pos.y, (float)t.pos.z};
    quat q = quat_normalize(t.rot);
    float r[4] = {(float)q.x, (float)q.y, (float)q.z, (float)q.w};
    cJSON_AddItemToObject(n, "translation", glb_float_array(tr, 3));
    cJSON_AddItemToObject(n, "rotation", glb_float_array(r, 4));
}

static int add_node(scene *s, const char *name, int parent)
{
    cJSON *n = cJSON_CreateObject();
    cJSON_AddStringToObject(n, "name", name);
    s->node[s->count] = n;
    s->parent[s->count] = parent;
    return s->count++;
}

/* The arm's two limbs, shaped in their bones' frames at the first frame. */
static void add_arm_meshes(glb *g, scene *s, const poses *p, const hands_export_input *in, int material)
{
    const xform *w = p->bone;
    xform up = w[SKEL_UPPER_ARM], fore = w[SKEL_FOREARM], wrist = w[SKEL_HAND];
    quat iu = quat_conj(up.rot), jf = quat_conj(fore.rot);
    v3 d_up = quat_rotate(iu, v3_sub(fore.pos, up.pos)), d_fore = quat_rotate(jf, v3_sub(wrist.pos, fore.pos));
    /* across the forearm: the palm's radial axis, so the wrist end is wide across the hand */
    v3 radial = quat_rotate(jf, quat_rotate(in->timeline->frames[0].palm.rot, v3_make(0, 1, 0)));
    /* the upper arm: round-ish; half-widths from a 28 cm to 24 cm circumference, the forearm's
     * from 25 cm at the elbow to a 6 x 4 cm wrist */
    int mu = hands__mesh_limb(g, "upper-arm", d_up, v3_make(1, 0, 0), v3_norm(d_up), 0.047, 0.044, 0.039, 0.036,
                              material);
    int mf = hands__mesh_limb(g, "forearm", d_fore, radial, v3_norm(d_fore), 0.042, 0.038, 0.030, 0.020, material);
    cJSON_AddNumberToObject(s->node[s->bone[SKEL_UPPER_ARM]], "mesh", mu);
    cJSON_AddNumberToObject(s->node[s->bone[SKEL_FOREARM]], "mesh", mf);
}

/* The model's own hand, without a skin: each bone a capsule-like limb on the joint it starts at
 * (a joint's -Z points along its bone, hands_joint_pose), and a slab on the palm joint. */
static void add_hand_bones(glb *g, scene *s, const poses *p, const hands_export_input *in, int material)
{
    const xform *w = p->bone + SKEL_HAND;
    for (int j = 1; j < 25; j++) {
        if (hands__skel_is_tip(SKEL_HAND + j))
            continue;
        double len = v3_dist(w[j].pos, w[j + 1].pos), r = p->radius[j] > 0 ? p->radius[j] : 0.006;
        int m = hands__mesh_limb(g, hands_joint_name(j), v3_make(0, 0, -1), v3_make(1, 0, 0), len, r, r, 0.9 * r,
                                 0.9 * r, material);
        cJSON_AddNumberToObject(s->node[s->bone[SKEL_HAND + j]], "mesh", m);
    }
    /* the palm joint sits on the middle metacarpal: -Z distal, -Y palmar, X across the hand; the
     * slab runs from the wrist (behind it, +Z) to the middle knuckle (ahead, -Z) */
    const hands_hand_spec *spec = hands_hand_model_spec(in->hand);
    double back = v3_dist(w[25].pos, w[0].pos), ahead = v3_dist(w[25].pos, w[11].pos);
    v3 h = v3_make(0.45 * spec->hand_breadth, 0.4 * spec->palm_thickness, 0.5 * (back + ahead));
    v3 c = v3_make(0, 0, 0.5 * (back - ahead));
    cJSON_AddNumberToObject(s->node[s->bone[SKEL_HAND + 25]], "mesh", hands__mesh_box(g, "palm", c, h, material));
}

/* The table: the support's box, or a table top under a plane support. */
static void add_table(glb *g, scene *s, const hands_export_input *in, const poses *p, int material)
{
    const hands_scene_support *sup = in->support;
    if (!sup || sup->kind == HANDS_SUPPORT_NONE)
        return;
    xform pose;
    v3 h;
    if (sup->kind == HANDS_SUPPORT_BOX) {
        pose = sup->box.pose;
        h = v3_make(0.5 * sup->box.dims[0], 0.5 * sup->box.dims[1], 0.5 * sup->box.dims[2]);
    } else {
        v3 mid = v3_lerp(p->bone[SKEL_UPPER_ARM].pos, p->bone[SKEL_HAND].pos, 0.5);
        h = v3_make(0.6, 0.4, 0.015);
        pose = xform_make(quat_identity(), v3_make(mid.x, mid.y, sup->height - h.z));
    }
    s->table = add_node(s, "table", s->world);
    cJSON_AddNumberToObject(s->node[s->table], "mesh", hands__mesh_box(g, "table", v3_make(0, 0, 0), h, material));
    put_trs(s->node[s->table], pose);
}

static int pose_differs(xform a, xform b)
{
    return v3_dist(a.pos, b.pos) > 1e-9 || fabs(fabs(quat_dot(a.rot, b.rot)) - 1) > 1e-12;
}

static void add_object(glb *g, scene *s, const hands_export_input *in, int material)
{
    if (!in->object)
        return;
    const hands_timeline *t = in->timeline;
    s->object = add_node(s, "object", s->world);
    cJSON_AddNumberToObject(s->node[s->object], "mesh", hands__mesh_object(g, in->object, material));
    put_trs(s->node[s->object], t->frames[0].object);
    for (int i = 1; i < t->frame_count && !s->object_moves; i++)
        s->object_moves = pose_differs(t->frames[i].object, t->frames[0].object);
}

static void add_skin(glb *g, scene *s, const gltf_rig *rig, int material)
{
    int ibm;
    int mesh = hands__rig_copy_mesh(rig, g, material, &ibm);
    if (mesh < 0)
        return;
    cJSON *skin = cJSON_CreateObject(), *joints = cJSON_AddArrayToObject(skin, "joints");
    cJSON_AddStringToObject(skin, "name", "hand");
    cJSON_AddNumberToObject(skin, "inverseBindMatrices", ibm);
    cJSON_AddNumberToObject(skin, "skeleton", s->bone[SKEL_HAND]);
    for (int i = 0; i < rig->skin_count; i++)
        cJSON_AddItemToArray(joints, cJSON_CreateNumber(s->bone[SKEL_HAND + rig->skin_joint[i]]));
    cJSON_AddItemToArray(g->skins, skin);
    s->skin = add_node(s, "hand-skin", -1); /* at the scene root: glTF ignores a skinned node's parents */
    cJSON_AddNumberToObject(s->node[s->skin], "mesh", mesh);
    cJSON_AddNumberToObject(s->node[s->skin], "skin", cJSON_GetArraySize(g->skins) - 1);
}

static void build_nodes(glb *g, scene *s, const hands_export_input *in, const gltf_rig *rig, const poses *p)
{
    s->world = add_node(s, "world", -1);
    cJSON_AddItemToObject(s->node[s->world], "rotation", glb_float_array((const float[]){-0.70710678f, 0, 0, 0.70710678f}, 4));
    s->object = s->table = s->skin = -1;
    for (int b = 0; b < SKEL_BONES; b++) {
        int parent = hands__skel_parent(b);
        s->bone[b] = add_node(s, hands__skel_name(b), parent < 0 ? s->world : s->bone[parent]);
        put_trs(s->node[s->bone[b]], bone_local(p, 0, b));
    }
    int skin = glb_material(g, "skin", SKIN, 0.6f), arm = glb_material(g, "arm", ARM, 0.7f);
    add_arm_meshes(g, s, p, in, arm);
    if (rig->fits)
        add_skin(g, s, rig, skin);
    else
        add_hand_bones(g, s, p, in, skin);
    if (in->object)
        add_object(g, s, in, glb_material(g, "object", OBJECT, 0.4f));
    if (in->support && in->support->kind != HANDS_SUPPORT_NONE)
        add_table(g, s, in, p, glb_material(g, "table", TABLE, 0.8f));
}

/* Hands the nodes to the document with their children lists, and the scene's roots. */
static void emit_nodes(glb *g, scene *s)
{
    cJSON *scn = cJSON_CreateObject(), *roots = cJSON_AddArrayToObject(scn, "nodes");
    cJSON_AddStringToObject(scn, "name", "hands");
    for (int i = 0; i < s->count; i++) {
        cJSON *kids = NULL;
        for (int k = 0; k < s->count; k++)
            if (s->parent[k] == i) {
                if (!kids)
                    kids = cJSON_AddArrayToObject(s->node[i], "children");
                cJSON_AddItemToArray(kids, cJSON_CreateNumber(k));
            }
        if (s->parent[i] < 0)
            cJSON_AddItemToArray(roots, cJSON_CreateNumber(i));
        if (glb_node(g, s->node[i]) < 0)
            g->failed = 1;
        s->node[i] = NULL;
    }
    cJSON_AddItemToArray(cJSON_GetObjectItem(g->doc, "scenes"), scn);
}

/* ---- the animation -------------------------------------------------------------------------- */

static void add_channel(glb *g, cJSON *anim, int node, const char *path, int input, int output)
{
    cJSON *samplers = cJSON_GetObjectItem(anim, "samplers"), *channels = cJSON_GetObjectItem(anim, "channels");
    cJSON *smp = cJSON_CreateObject(), *ch = cJSON_CreateObject(), *target = cJSON_AddObjectToObject(ch, "target");
    cJSON_AddNumberToObject(smp, "input", input);
    cJSON_AddNumberToObject(smp, "output", output);
    cJSON_AddStringToObject(smp, "interpolation", "LINEAR");
    cJSON_AddNumberToObject(ch, "sampler", cJSON_GetArraySize(samplers));
    cJSON_AddNumberToObject(target, "node", node);
    cJSON_AddStringToObject(target, "path", path);
    cJSON_AddItemToArray(samplers, smp);
    cJSON_AddItemToArray(channels, ch);
    if (input < 0 || output < 0)
        g->failed = 1;
}

/* Translation and rotation keys of one node from its local transforms local[frames]; the
 * quaternions keep one sign from key to key, so that linear blending takes the short way. */
static void animate_node(glb *g, cJSON *anim, int node, int input, const xform *local, int n, float *tr, float *rot)
{
    quat prev = quat_identity();
    for (int i = 0; i < n; i++) {
        quat q = quat_normalize(local[i].rot);
        if (i > 0 && quat_dot(q, prev) < 0)
            q = quat_make(-q.w, -q.x, -q.y, -q.z);
        prev = q;
        float r[4] = {(float)q.x, (float)q.y, (float)q.z, (float)q.w}, t[3] = {(float)local[i].pos.x,
                                                                              (float)local[i].pos.y,
                                                                              (float)local[i].pos.z};
        memcpy(rot + 4 * i, r, sizeof r);
        memcpy(tr + 3 * i, t, sizeof t);
    }
    add_channel(g, anim, node, "translation", input, glb_floats(g, tr, n, 3, "VEC3", 0, 0));
    add_channel(g, anim, node, "rotation", input, glb_floats(g, rot, n, 4, "VEC4", 0, 0));
}

static hands_status build_animation(glb *g, const scene *s, const hands_export_input *in, const poses *p,
                                    hands_error *err)
{
    const hands_timeline *t = in->timeline;
    int n = t->frame_count;
    float *buf = malloc(sizeof(float) * 8 * (size_t)n);
    xform *local = malloc(sizeof(xform) * (size_t)n);
    if (!buf || !local) {
        free(buf), free(local);
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "glTF: no memory for the animation");
    }
    for (int i = 0; i < n; i++)
        buf[i] = (float)(t->frames[i].time - t->frames[0].time);
    int input = glb_floats(g, buf, n, 1, "SCALAR", 0, 1);
    cJSON *anim = cJSON_CreateObject();
    cJSON_AddStringToObject(anim, "name", "motion");
    cJSON_AddArrayToObject(anim, "samplers");
    cJSON_AddArrayToObject(anim, "channels");
    for (int b = 0; b < SKEL_BONES; b++) {
        for (int i = 0; i < n; i++)
            local[i] = bone_local(p, i, b);
        animate_node(g, anim, s->bone[b], input, local, n, buf + n, buf + 4 * n);
    }
    if (s->object_moves) {
        for (int i = 0; i < n; i++)
            local[i] = t->frames[i].object;
        animate_node(g, anim, s->object, input, local, n, buf + n, buf + 4 * n);
    }
    cJSON_AddItemToArray(g->animations, anim);
    free(buf), free(local);
    return HANDS_OK;
}

/* ---- the file ------------------------------------------------------------------------------- */

hands_status hands_gltf_encode(const hands_export_input *in, unsigned char **data, size_t *size,
                               hands_gltf_info *info, hands_error *err)
{
    if (!data || !size)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "glTF: NULL output");
    hands_status st = hands__export_check(in, err);
    if (st != HANDS_OK)
        return st;
    gltf_rig rig;
    if ((st = hands__rig_open(in->hand, &rig, err)) != HANDS_OK)
        return st;
    poses p = {0};
    glb g;
    scene s;
    memset(&s, 0, sizeof s);
    st = compute_poses(in, &rig, &p, err);
    if (st == HANDS_OK && glb_init(&g) != 0)
        st = hands__fail(err, HANDS_ERR_NO_MEMORY, "glTF: no memory");
    else if (st == HANDS_OK) {
        build_nodes(&g, &s, in, &rig, &p);
        st = build_animation(&g, &s, in, &p, err);
        emit_nodes(&g, &s);
        hands_gltf_info done = {rig.fits, rig.residual, s.count, cJSON_GetArraySize(g.meshes),
                                cJSON_GetArraySize(g.accessors), in->timeline->frame_count,
                                hands_timeline_duration(in->timeline)};
        if (st == HANDS_OK)
            st = glb_finish(&g, data, size, err);
        if (st == HANDS_OK && info)
            *info = done;
        for (int i = 0; i < s.count; i++)
            cJSON_Delete(s.node[i]);
        glb_free(&g);
    }
    free(p.bone);
    hands__rig_close(&rig);
    return st;
}

hands_status hands_gltf_write(const hands_export_input *in, const char *path, hands_gltf_info *info,
                              hands_error *err)
{
    if (!path)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "glTF: NULL path");
    unsigned char *data = NULL;
    size_t size = 0;
    hands_status st = hands_gltf_encode(in, &data, &size, info, err);
    if (st == HANDS_OK)
        st = hands_file_write_atomic(path, data, size, err);
    free(data);
    return st;
}
