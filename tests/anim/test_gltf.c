/* The glTF exporter, read back with a small reader of our own (container, JSON, accessors, the
 * node tree and its animation sampled key by key): the structure the specification asks for,
 * every joint node's world position at every frame against hands_hand_joint_poses and the arm's
 * forward kinematics (in the Y-up axes), the skin's joints through the file's inverse bind
 * matrices within 2 mm of the rig model's joints, the object and table, the clip's length, and
 * atomic writing. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "anim_fixture.h"

/* ---- a reader ------------------------------------------------------------------------------ */

typedef struct rd {
    cJSON *doc;
    const unsigned char *bin;
    size_t bin_len;
} rd;

static uint32_t u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void read_glb(const unsigned char *d, size_t n, rd *r)
{
    assert_true(n >= 28);
    assert_memory_equal(d, "glTF", 4);
    assert_int_equal(u32(d + 4), 2);
    assert_int_equal(u32(d + 8), n);
    uint32_t jlen = u32(d + 12);
    assert_int_equal(jlen % 4, 0);
    assert_memory_equal(d + 16, "JSON", 4);
    r->doc = cJSON_ParseWithLength((const char *)d + 20, jlen);
    assert_non_null(r->doc);
    const unsigned char *b = d + 20 + jlen;
    assert_int_equal(u32(b) % 4, 0);
    assert_memory_equal(b + 4, "BIN\0", 4);
    r->bin = b + 8;
    r->bin_len = u32(b);
    assert_int_equal(20 + jlen + 8 + r->bin_len, n);
}

static cJSON *arr(const rd *r, const char *key, int i) { return cJSON_GetArrayItem(cJSON_GetObjectItem(r->doc, key), i); }
static int num(const cJSON *o, const char *key) { return cJSON_GetObjectItem(o, key)->valueint; }

/* Accessor a's floats (malloc'd, count x comps), asserting its type. */
static float *floats(const rd *r, int a, int *count, int comps)
{
    const cJSON *acc = arr(r, "accessors", a), *view = arr(r, "bufferViews", num(acc, "bufferView"));
    static const char *const types[17] = {[1] = "SCALAR", [3] = "VEC3", [4] = "VEC4", [16] = "MAT4"};
    assert_int_equal(num(acc, "componentType"), 5126);
    assert_string_equal(cJSON_GetObjectItem(acc, "type")->valuestring, types[comps]);
    *count = num(acc, "count");
    size_t at = (size_t)num(view, "byteOffset"), bytes = sizeof(float) * (size_t)*count * (size_t)comps;
    const cJSON *off = cJSON_GetObjectItem(acc, "byteOffset");
    at += off ? (size_t)off->valueint : 0;
    assert_true(at + bytes <= r->bin_len);
    float *v = malloc(bytes);
    memcpy(v, r->bin + at, bytes);
    return v;
}

static int node_named(const rd *r, const char *name)
{
    int found = -1;
    cJSON *n;
    int i = 0;
    cJSON_ArrayForEach(n, cJSON_GetObjectItem(r->doc, "nodes"))
    {
        const cJSON *nm = cJSON_GetObjectItem(n, "name");
        if (nm && !strcmp(nm->valuestring, name)) {
            assert_int_equal(found, -1); /* names are unique */
            found = i;
        }
        i++;
    }
    return found;
}

/* ---- poses of the node tree ---------------------------------------------------------------- */

typedef struct tq {
    double q[4]; /* x y z w */
    double t[3];
} tq;

static void qmul(const double *a, const double *b, double *o)
{
    double r[4] = {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
                   a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
                   a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
                   a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]};
    memcpy(o, r, sizeof r);
}

static void qrot(const double *q, const double *v, double *o)
{
    double p[4] = {v[0], v[1], v[2], 0}, c[4] = {-q[0], -q[1], -q[2], q[3]}, t[4];
    qmul(q, p, t);
    qmul(t, c, p);
    memcpy(o, p, 3 * sizeof(double));
}

static tq tq_mul(tq a, tq b)
{
    tq o;
    qmul(a.q, b.q, o.q);
    qrot(a.q, b.t, o.t);
    for (int k = 0; k < 3; k++)
        o.t[k] += a.t[k];
    return o;
}

/* The whole tree's world transforms at key k: static TRS, replaced by the animation's keys. */
typedef struct tree {
    int n, parent[128];
    tq local[128], world[128];
    float *key_t[128], *key_r[128];
    int keys;
} tree;

static void tree_read(const rd *r, tree *t)
{
    memset(t, 0, sizeof *t);
    t->n = cJSON_GetArraySize(cJSON_GetObjectItem(r->doc, "nodes"));
    assert_true(t->n <= 128);
    for (int i = 0; i < t->n; i++) {
        t->parent[i] = -1;
        tq l = {{0, 0, 0, 1}, {0, 0, 0}};
        const cJSON *node = arr(r, "nodes", i), *tr = cJSON_GetObjectItem(node, "translation"),
                    *ro = cJSON_GetObjectItem(node, "rotation");
        assert_null(cJSON_GetObjectItem(node, "scale"));
        assert_null(cJSON_GetObjectItem(node, "matrix"));
        for (int k = 0; tr && k < 3; k++)
            l.t[k] = cJSON_GetArrayItem(tr, k)->valuedouble;
        for (int k = 0; ro && k < 4; k++)
            l.q[k] = cJSON_GetArrayItem(ro, k)->valuedouble;
        t->local[i] = l;
    }
    for (int i = 0; i < t->n; i++) {
        cJSON *c;
        cJSON_ArrayForEach(c, cJSON_GetObjectItem(arr(r, "nodes", i), "children"))
        {
            assert_int_equal(t->parent[c->valueint], -1); /* a tree */
            t->parent[c->valueint] = i;
        }
    }
    const cJSON *anim = arr(r, "animations", 0);
    cJSON *ch;
    cJSON_ArrayForEach(ch, cJSON_GetObjectItem(anim, "channels"))
    {
        const cJSON *target = cJSON_GetObjectItem(ch, "target"),
                    *smp = cJSON_GetArrayItem(cJSON_GetObjectItem(anim, "samplers"), num(ch, "sampler"));
        int node = num(target, "node"), count;
        int rot = !strcmp(cJSON_GetObjectItem(target, "path")->valuestring, "rotation");
        assert_string_equal(cJSON_GetObjectItem(smp, "interpolation")->valuestring, "LINEAR");
        float *v = floats(r, num(smp, "output"), &count, rot ? 4 : 3);
        assert_int_equal(count, t->keys ? t->keys : count);
        t->keys = count;
        if (rot)
            t->key_r[node] = v;
        else
            t->key_t[node] = v;
    }
}

static void tree_pose(tree *t, int k)
{
    for (int i = 0; i < t->n; i++) {
        tq l = t->local[i];
        for (int c = 0; t->key_t[i] && c < 3; c++)
            l.t[c] = t->key_t[i][3 * k + c];
        for (int c = 0; t->key_r[i] && c < 4; c++)
            l.q[c] = t->key_r[i][4 * k + c];
        double len = sqrt(l.q[0] * l.q[0] + l.q[1] * l.q[1] + l.q[2] * l.q[2] + l.q[3] * l.q[3]);
        assert_near(len, 1, 1e-6);
        t->local[i] = l;
    }
    /* parents first: walk up until a computed ancestor */
    int done[128] = {0};
    for (int pass = 0; pass < t->n; pass++)
        for (int i = 0; i < t->n; i++)
            if (!done[i] && (t->parent[i] < 0 || done[t->parent[i]])) {
                t->world[i] = t->parent[i] < 0 ? t->local[i] : tq_mul(t->world[t->parent[i]], t->local[i]);
                done[i] = 1;
            }
}

static void tree_free(tree *t)
{
    for (int i = 0; i < t->n; i++)
        free(t->key_t[i]), free(t->key_r[i]);
}

static double dist_to(const tq *w, hands_vec3 p)
{
    double dx = w->t[0] - p.x, dy = w->t[1] - p.y, dz = w->t[2] - p.z;
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* ---- tests ---------------------------------------------------------------------------------- */

static void encode(anim_fixture *f, unsigned char **d, size_t *n, hands_gltf_info *info, rd *r)
{
    hands_error err;
    hands_status st = hands_gltf_encode(&f->in, d, n, info, &err);
    if (st != HANDS_OK)
        fail_msg("encode: %s", err.message);
    read_glb(*d, *n, r);
}

static void test_structure(void **state)
{
    (void)state;
    anim_fixture f;
    fixture_make(&f, 25, 24, 0, HANDS_RIGHT, 1);
    unsigned char *d;
    size_t n;
    hands_gltf_info info;
    rd r;
    encode(&f, &d, &n, &info, &r);
    assert_string_equal(cJSON_GetObjectItem(cJSON_GetObjectItem(r.doc, "asset"), "version")->valuestring, "2.0");
    assert_int_equal(info.skinned, 0);
    assert_true(info.rig_residual > HANDS_GLTF_RIG_TOLERANCE);
    assert_null(cJSON_GetObjectItem(r.doc, "skins"));
    assert_int_equal(info.keyframes, 25);
    assert_near(info.duration, 1.0, 1e-12);
    /* the root turns Z up into Y up: -90 degrees about X */
    int world = node_named(&r, "world");
    const cJSON *rot = cJSON_GetObjectItem(arr(&r, "nodes", world), "rotation");
    assert_near(cJSON_GetArrayItem(rot, 0)->valuedouble, -sqrt(0.5), 1e-7);
    assert_near(cJSON_GetArrayItem(rot, 3)->valuedouble, sqrt(0.5), 1e-7);
    const cJSON *roots = cJSON_GetObjectItem(arr(&r, "scenes", 0), "nodes");
    assert_int_equal(cJSON_GetArraySize(roots), 1);
    assert_int_equal(cJSON_GetArrayItem(roots, 0)->valueint, world);
    /* every joint by name, once */
    assert_true(node_named(&r, "upper-arm") >= 0 && node_named(&r, "forearm") >= 0);
    for (int j = 0; j < HANDS_JOINT_COUNT; j++)
        assert_true(node_named(&r, hands_joint_name(j)) >= 0);
    assert_true(node_named(&r, "object") >= 0 && node_named(&r, "table") >= 0);
    /* one clip: its key times are the frames', from 0 to the duration */
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(r.doc, "animations")), 1);
    const cJSON *anim = arr(&r, "animations", 0);
    assert_string_equal(cJSON_GetObjectItem(anim, "name")->valuestring, "motion");
    int input = num(cJSON_GetArrayItem(cJSON_GetObjectItem(anim, "samplers"), 0), "input"), count;
    float *times = floats(&r, input, &count, 1);
    assert_int_equal(count, 25);
    for (int i = 0; i < count; i++)
        assert_near(times[i], i / 24.0, 1e-6);
    assert_near(cJSON_GetArrayItem(cJSON_GetObjectItem(arr(&r, "accessors", input), "max"), 0)->valuedouble, 1.0,
                1e-6);
    free(times);
    /* 28 bones and the lifted object, translation and rotation each */
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(anim, "channels")), 2 * 29);
    cJSON_Delete(r.doc);
    free(d);
    fixture_free(&f);
}

/* Every joint, every frame: the file's world position (Y up) is the model's. */
static void check_positions(int rig, hands_side side)
{
    anim_fixture f;
    fixture_make(&f, 16, 30, rig, side, 1);
    unsigned char *d;
    size_t n;
    hands_gltf_info info;
    rd r;
    encode(&f, &d, &n, &info, &r);
    assert_int_equal(info.skinned, rig);
    tree t;
    tree_read(&r, &t);
    assert_int_equal(t.keys, 16);
    int obj = node_named(&r, "object"), up = node_named(&r, "upper-arm"), fore = node_named(&r, "forearm");
    double worst = 0;
    for (int k = 0; k < 16; k++) {
        tree_pose(&t, k);
        hands_vec3 j[HANDS_JOINT_COUNT];
        fixture_joints(&f, k, j);
        for (int i = 0; i < HANDS_JOINT_COUNT; i++)
            worst = fmax(worst, dist_to(&t.world[node_named(&r, hands_joint_name(i))], fixture_y_up(j[i])));
        hands_arm_pose arm;
        assert_int_equal(hands_arm_fk(f.arm, f.timeline->frames[k].arm, &arm, NULL), HANDS_OK);
        worst = fmax(worst, dist_to(&t.world[up], fixture_y_up(arm.shoulder)));
        worst = fmax(worst, dist_to(&t.world[fore], fixture_y_up(arm.elbow)));
        assert_true(dist_to(&t.world[obj], fixture_y_up(f.timeline->frames[k].object.pos)) < 1e-6);
    }
    assert_true(worst < 1e-5); /* float rounding only */
    tree_free(&t);
    cJSON_Delete(r.doc);
    free(d);
    fixture_free(&f);
}

static void test_positions_default(void **state)
{
    (void)state;
    check_positions(0, HANDS_RIGHT);
    check_positions(0, HANDS_LEFT);
}

static void test_positions_rig(void **state)
{
    (void)state;
    check_positions(1, HANDS_RIGHT);
    check_positions(1, HANDS_LEFT);
}

/* The bytes of accessor a (as stored). */
static const unsigned char *raw(const rd *r, int a)
{
    const cJSON *acc = arr(r, "accessors", a), *view = arr(r, "bufferViews", num(acc, "bufferView"));
    return r->bin + num(view, "byteOffset");
}

/* Farthest skin vertex (skinned by the file's joints, weights and matrices at the tree's
 * current pose) from the nearest model joint, m. */
static double skin_spread(const rd *r, const tree *t, const float *ibm, const hands_vec3 *model)
{
    const cJSON *prim = cJSON_GetArrayItem(cJSON_GetObjectItem(arr(r, "meshes", num(arr(r, "nodes", node_named(r, "hand-skin")), "mesh")), "primitives"), 0);
    const cJSON *attr = cJSON_GetObjectItem(prim, "attributes");
    const cJSON *joints = cJSON_GetObjectItem(arr(r, "skins", 0), "joints");
    int nv, nw;
    float *pos = floats(r, num(attr, "POSITION"), &nv, 3), *w = floats(r, num(attr, "WEIGHTS_0"), &nw, 4);
    assert_int_equal(num(arr(r, "accessors", num(attr, "JOINTS_0")), "componentType"), 5121);
    const unsigned char *jt = raw(r, num(attr, "JOINTS_0"));
    double worst = 0;
    for (int v = 0; v < nv; v++) {
        double out[3] = {0, 0, 0};
        for (int k = 0; k < 4; k++) {
            int i = jt[4 * v + k];
            const float *m = ibm + 16 * i;
            double local[3], world[3];
            for (int a = 0; a < 3; a++)
                local[a] = m[a] * pos[3 * v] + m[4 + a] * pos[3 * v + 1] + m[8 + a] * pos[3 * v + 2] + m[12 + a];
            const tq *jw = &t->world[cJSON_GetArrayItem(joints, i)->valueint];
            qrot(jw->q, local, world);
            for (int a = 0; a < 3; a++)
                out[a] += w[4 * v + k] * (world[a] + jw->t[a]);
        }
        tq p = {{0, 0, 0, 1}, {out[0], out[1], out[2]}};
        double near = 1e9;
        for (int j = 0; j < HANDS_JOINT_COUNT; j++)
            near = fmin(near, dist_to(&p, fixture_y_up(model[j])));
        worst = fmax(worst, near);
    }
    free(pos), free(w);
    return worst;
}

/* The skin, through the file's own inverse bind matrices: joint i's bind position carried by
 * (joint world x inverse bind) lands within 2 mm of the model's joint in every frame; at the
 * first frame every skin vertex lies near the model's hand. */
static void check_skin(hands_side side)
{
    anim_fixture f;
    fixture_make(&f, 12, 30, 1, side, 0);
    unsigned char *d;
    size_t n;
    rd r;
    encode(&f, &d, &n, NULL, &r);
    tree t;
    tree_read(&r, &t);
    const cJSON *skin = arr(&r, "skins", 0), *joints = cJSON_GetObjectItem(skin, "joints");
    int nj = cJSON_GetArraySize(joints), count;
    assert_int_equal(nj, 25);
    float *ibm = floats(&r, num(skin, "inverseBindMatrices"), &count, 16);
    assert_int_equal(count, nj);
    int skinned = node_named(&r, "hand-skin");
    assert_int_equal(num(arr(&r, "nodes", skinned), "skin"), 0);
    double worst = 0;
    for (int k = 0; k < 12; k++) {
        tree_pose(&t, k);
        hands_vec3 model[HANDS_JOINT_COUNT];
        fixture_joints(&f, k, model);
        for (int i = 0; i < nj; i++) {
            const float *m = ibm + 16 * i; /* column-major; bind position = -R^T t */
            double bind[3], local[3], world[3];
            for (int a = 0; a < 3; a++)
                bind[a] = -(m[4 * a] * m[12] + m[4 * a + 1] * m[13] + m[4 * a + 2] * m[14]);
            for (int a = 0; a < 3; a++)
                local[a] = m[a] * bind[0] + m[4 + a] * bind[1] + m[8 + a] * bind[2] + m[12 + a];
            int node = cJSON_GetArrayItem(joints, i)->valueint;
            qrot(t.world[node].q, local, world);
            tq p = {{0, 0, 0, 1}, {world[0] + t.world[node].t[0], world[1] + t.world[node].t[1],
                                   world[2] + t.world[node].t[2]}};
            const char *name = cJSON_GetObjectItem(arr(&r, "nodes", node), "name")->valuestring;
            int j = 0;
            while (strcmp(hands_joint_name(j), name) != 0)
                j++;
            worst = fmax(worst, dist_to(&p, fixture_y_up(model[j])));
        }
        /* the rig's farthest vertex (the wrist's edge) is 3.2 cm from a joint at bind; the
         * closing hand keeps its skin as close */
        if (k == 0 || k == 11)
            assert_true(skin_spread(&r, &t, ibm, model) < 0.035);
    }
    assert_true(worst < 0.002);
    assert_true(worst < 1e-5); /* in fact exact but for float rounding */
    free(ibm);
    tree_free(&t);
    cJSON_Delete(r.doc);
    free(d);
    fixture_free(&f);
}

static void test_skin(void **state)
{
    (void)state;
    check_skin(HANDS_RIGHT);
    check_skin(HANDS_LEFT);
}

/* An object that does not move has no channel; no object and no support: no such nodes. */
static void test_optional_parts(void **state)
{
    (void)state;
    anim_fixture f;
    fixture_make(&f, 5, 30, 0, HANDS_RIGHT, 0);
    unsigned char *d;
    size_t n;
    rd r;
    encode(&f, &d, &n, NULL, &r);
    int obj = node_named(&r, "object");
    cJSON *ch;
    cJSON_ArrayForEach(ch, cJSON_GetObjectItem(arr(&r, "animations", 0), "channels"))
        assert_int_not_equal(num(cJSON_GetObjectItem(ch, "target"), "node"), obj);
    tree t;
    tree_read(&r, &t);
    tree_pose(&t, 0);
    assert_near(t.world[obj].t[0], 0.05, 1e-7);
    assert_near(t.world[obj].t[1], 0.02, 1e-7); /* z up -> y */
    assert_near(t.world[obj].t[2], 0.1, 1e-7);  /* y -> -z */
    /* the table's top is at the plane's height, z = 0 -> y = 0 */
    int table = node_named(&r, "table");
    assert_near(t.world[table].t[1], -0.015, 1e-7);
    tree_free(&t);
    cJSON_Delete(r.doc);
    free(d);

    f.in.object = NULL;
    f.in.support = NULL;
    encode(&f, &d, &n, NULL, &r);
    assert_int_equal(node_named(&r, "object"), -1);
    assert_int_equal(node_named(&r, "table"), -1);
    cJSON_Delete(r.doc);
    free(d);
    fixture_free(&f);
}

static int entries(const char *dir)
{
    DIR *dp = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (dp && (e = readdir(dp)))
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    if (dp)
        closedir(dp);
    return n;
}

static void test_write(void **state)
{
    (void)state;
    anim_fixture f;
    fixture_make(&f, 4, 30, 0, HANDS_RIGHT, 0);
    char dir[256], path[300];
    snprintf(dir, sizeof dir, "%s", test_temp_dir());
    snprintf(path, sizeof path, "%s/out.glb", dir);
    hands_error err;
    assert_int_equal(hands_gltf_write(&f.in, path, NULL, &err), HANDS_OK);
    unsigned char *d;
    size_t n;
    assert_int_equal(hands_gltf_encode(&f.in, &d, &n, NULL, NULL), HANDS_OK);
    char *back;
    size_t m;
    assert_int_equal(hands_file_read(path, 1 << 24, &back, &m, NULL), HANDS_OK);
    assert_int_equal(m, n);
    assert_memory_equal(back, d, n);
    free(back), free(d);
    remove(path);
    /* a bad timeline: an error naming the frame, and nothing left in the folder */
    hands_quat keep = f.timeline->frames[2].palm.rot;
    f.timeline->frames[2].palm.rot.w = 2;
    assert_int_equal(hands_gltf_write(&f.in, path, NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame 2"));
    assert_int_equal(entries(dir), 0);
    f.timeline->frames[2].palm.rot = keep;
    char missing[320];
    snprintf(missing, sizeof missing, "%s/no-such-folder/out.glb", dir);
    assert_int_equal(hands_gltf_write(&f.in, missing, NULL, &err), HANDS_ERR_IO);
    assert_int_equal(entries(dir), 0);
    remove(dir);
    fixture_free(&f);
}

static void test_refuses(void **state)
{
    (void)state;
    anim_fixture f;
    fixture_make(&f, 2, 30, 0, HANDS_RIGHT, 0);
    unsigned char *d = NULL;
    size_t n;
    hands_error err;
    assert_int_equal(hands_gltf_encode(NULL, &d, &n, NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    f.in.arm = NULL;
    assert_int_equal(hands_gltf_encode(&f.in, &d, &n, NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_null(d);
    fixture_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_structure), cmocka_unit_test(test_positions_default),
        cmocka_unit_test(test_positions_rig), cmocka_unit_test(test_skin),
        cmocka_unit_test(test_optional_parts), cmocka_unit_test(test_write),
        cmocka_unit_test(test_refuses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
