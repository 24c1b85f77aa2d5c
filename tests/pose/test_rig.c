/* Reading rigs (src/pose/rig.c): the WebXR generic hand checked against a small independent
 * reader, node hierarchies with TRS, matrices and scale, joint lists, the palm frame and its
 * mirror, and every refusal with the status and a message naming what is wrong. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "hands/rig.h"

static char *slurp(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    buf[n] = '\0';
    *size = (size_t)n;
    return buf;
}

static const char *rig_path(const char *side)
{
    static char path[2][4096];
    int k = !strcmp(side, "left");
    snprintf(path[k], sizeof path[k], "%s", test_source_path(k ? "data/generic-hand/left.glb" : "data/generic-hand/right.glb"));
    return path[k];
}

/* ---- a tiny independent glb reader: quaternions, parents by search, recursion ----------- */

static void qrot(const double q[4], const double v[3], double out[3]) /* q = x, y, z, w */
{
    double x = q[0], y = q[1], z = q[2], w = q[3];
    double t[3] = {2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])};
    out[0] = v[0] + w * t[0] + (y * t[2] - z * t[1]);
    out[1] = v[1] + w * t[1] + (z * t[0] - x * t[2]);
    out[2] = v[2] + w * t[2] + (x * t[1] - y * t[0]);
}

static void get3(const cJSON *n, const char *key, double *v, double d)
{
    const cJSON *a = cJSON_GetObjectItem(n, key);
    for (int i = 0; i < 3; i++)
        v[i] = a ? cJSON_GetArrayItem(a, i)->valuedouble : d;
}

/* World position of point p given in node i's frame. */
static void world_point(const cJSON *nodes, int i, const double p[3], double out[3])
{
    const cJSON *n = cJSON_GetArrayItem(nodes, i);
    double t[3], s[3], q[4] = {0, 0, 0, 1}, v[3];
    get3(n, "translation", t, 0);
    get3(n, "scale", s, 1);
    const cJSON *r = cJSON_GetObjectItem(n, "rotation");
    for (int k = 0; r && k < 4; k++)
        q[k] = cJSON_GetArrayItem(r, k)->valuedouble;
    double sp[3] = {p[0] * s[0], p[1] * s[1], p[2] * s[2]};
    qrot(q, sp, v);
    for (int k = 0; k < 3; k++)
        v[k] += t[k];
    int parent = -1;
    for (int j = 0; j < cJSON_GetArraySize(nodes) && parent < 0; j++) {
        const cJSON *ch = cJSON_GetObjectItem(cJSON_GetArrayItem(nodes, j), "children");
        for (int c = 0; ch && c < cJSON_GetArraySize(ch); c++)
            if (cJSON_GetArrayItem(ch, c)->valueint == i)
                parent = j;
    }
    if (parent >= 0)
        world_point(nodes, parent, v, out);
    else
        memcpy(out, v, sizeof v);
}

static void reference_joints(const char *path, hands_vec3 *out, unsigned char *present)
{
    size_t size;
    char *d = slurp(path, &size);
    uint32_t len;
    memcpy(&len, d + 12, 4); /* little-endian host assumed, as the test machines are */
    cJSON *g = cJSON_ParseWithLength(d + 20, len);
    assert_non_null(g);
    const cJSON *nodes = cJSON_GetObjectItem(g, "nodes");
    memset(present, 0, HANDS_JOINT_COUNT);
    for (int i = 0; i < cJSON_GetArraySize(nodes); i++) {
        const cJSON *nm = cJSON_GetObjectItem(cJSON_GetArrayItem(nodes, i), "name");
        for (int j = 0; nm && j < HANDS_JOINT_COUNT; j++)
            if (!strcmp(nm->valuestring, hands_joint_name(j))) {
                double o[3] = {0, 0, 0}, w[3];
                world_point(nodes, i, o, w);
                out[j] = (hands_vec3){w[0], w[1], w[2]};
                present[j] = 1;
            }
    }
    cJSON_Delete(g);
    free(d);
}

static void test_generic_hand_against_an_independent_reader(void **state)
{
    (void)state;
    for (int side = 0; side < 2; side++) {
        const char *path = rig_path(side ? "left" : "right");
        hands_rig_joints j;
        hands_error e;
        assert_int_equal(hands_rig_load(path, &j, &e), HANDS_OK);
        assert_int_equal(j.side_hint, side ? HANDS_LEFT : HANDS_RIGHT); /* "l_handMeshNode" / "r_..." */
        hands_vec3 ref[HANDS_JOINT_COUNT];
        unsigned char present[HANDS_JOINT_COUNT];
        reference_joints(path, ref, present);
        for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
            assert_int_equal(j.present[k], present[k]);
            if (present[k])
                assert_near(test_dist(j.position[k], ref[k]), 0, 1e-12);
        }
        assert_int_equal(j.present[25], 0); /* no palm joint in the rig: 25 joints */
        /* the same bytes from memory */
        size_t size;
        char *buf = slurp(path, &size);
        hands_rig_joints m;
        assert_int_equal(hands_rig_parse(buf, size, path, &m, &e), HANDS_OK);
        assert_memory_equal(&m, &j, sizeof m);
        free(buf);
    }
}

static void test_palm_frame_of_the_rig(void **state)
{
    (void)state;
    hands_rig_joints w, p;
    hands_transform pose;
    hands_error e;
    assert_int_equal(hands_rig_load(rig_path("right"), &w, &e), HANDS_OK);
    assert_int_equal(hands_rig_palm_frame(&w, HANDS_RIGHT, &p, &pose, &e), HANDS_OK);
    assert_near(test_dist(p.position[0], (hands_vec3){0, 0, 0}), 0, 1e-15);
    hands_vec3 mid = p.position[11], idx = p.position[6], pinky = p.position[21];
    assert_true(mid.x > 0.05);                  /* +X toward the middle knuckle ... */
    assert_near(mid.y, 0, 1e-12);
    assert_near(mid.z, 0, 1e-12);
    assert_true(idx.y > 0 && pinky.y < 0);      /* +Y toward the thumb side */
    assert_near(idx.z, pinky.z, 1e-12);         /* the knuckle vector lies in the XY plane */
    assert_true(p.position[4].y > idx.y);       /* the bind pose's thumb tip: radial ... */
    assert_true(p.position[4].z < -0.02);       /* ... and on the palm side (-Z) */
    /* palm_pose maps back to the file's frame */
    for (int k = 0; k < 25; k++) {
        hands_vec3 q = p.position[k];
        double x = pose.rot.x, y = pose.rot.y, z = pose.rot.z, ww = pose.rot.w;
        double t[3] = {2 * (y * q.z - z * q.y), 2 * (z * q.x - x * q.z), 2 * (x * q.y - y * q.x)};
        hands_vec3 r = {q.x + ww * t[0] + (y * t[2] - z * t[1]) + pose.pos.x,
                        q.y + ww * t[1] + (z * t[0] - x * t[2]) + pose.pos.y,
                        q.z + ww * t[2] + (x * t[1] - y * t[0]) + pose.pos.z};
        assert_near(test_dist(r, w.position[k]), 0, 1e-12);
    }
    /* in place */
    hands_rig_joints again = w;
    assert_int_equal(hands_rig_palm_frame(&again, HANDS_RIGHT, &again, NULL, &e), HANDS_OK);
    assert_memory_equal(&again, &p, sizeof p);
}

/* The left rig read as a left hand comes out as the mirror image of the right one read as a
 * right hand: the same right-hand palm coordinates after y -> -y. The two files agree to
 * 0.16 mm at every knuckle, phalanx joint and tip but the index knuckle, and at the thumb's and
 * the pinky's metacarpal; the middle and ring metacarpals differ by 0.4 mm, and the index
 * finger's metacarpal and knuckle by 7.4 mm and 3.4 mm: the left rig's own geometry (the
 * independent reader above reads the same). */
static void test_left_rig_is_the_mirror_of_the_right(void **state)
{
    (void)state;
    hands_rig_joints r, l;
    hands_error e;
    assert_int_equal(hands_rig_load(rig_path("right"), &r, &e), HANDS_OK);
    assert_int_equal(hands_rig_load(rig_path("left"), &l, &e), HANDS_OK);
    assert_int_equal(hands_rig_palm_frame(&r, HANDS_RIGHT, &r, NULL, &e), HANDS_OK);
    assert_int_equal(hands_rig_palm_frame(&l, HANDS_LEFT, &l, NULL, &e), HANDS_OK);
    double worst = 0;
    for (int k = 0; k < 25; k++) {
        hands_vec3 m = {l.position[k].x, -l.position[k].y, l.position[k].z};
        double d = test_dist(m, r.position[k]);
        if (k == 5 || k == 6)
            assert_true(d < 8e-3);
        else if (k == 10 || k == 15)
            assert_true(d < 5e-4);
        else
            worst = fmax(worst, d);
    }
    assert_true(worst < 2e-4);
    assert_true(l.position[4].y < 0 && l.position[4].z < -0.02); /* left: thumb at -y, palm side -Z */
    /* read as the wrong side, the thumb ends up on the back of the hand */
    hands_rig_joints wrong;
    assert_int_equal(hands_rig_load(rig_path("left"), &wrong, &e), HANDS_OK);
    assert_int_equal(hands_rig_palm_frame(&wrong, HANDS_RIGHT, &wrong, NULL, &e), HANDS_OK);
    assert_true(wrong.position[4].z > 0.02);
}

static void random_rotation(test_rng *g, double R[3][3])
{
    double q[4], n = 0;
    for (int i = 0; i < 4; i++)
        q[i] = test_rng_uniform(g, -1, 1), n += q[i] * q[i];
    n = sqrt(n);
    double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
    double M[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    memcpy(R, M, sizeof M);
}

static void test_palm_frame_ignores_rigid_motion(void **state)
{
    (void)state;
    hands_rig_joints w, p, moved, pm;
    hands_error e;
    test_rng g;
    test_rng_seed(&g, 11);
    assert_int_equal(hands_rig_load(rig_path("right"), &w, &e), HANDS_OK);
    assert_int_equal(hands_rig_palm_frame(&w, HANDS_RIGHT, &p, NULL, &e), HANDS_OK);
    for (int trial = 0; trial < 10; trial++) {
        double R[3][3], t[3] = {test_rng_uniform(&g, -2, 2), test_rng_uniform(&g, -2, 2), test_rng_uniform(&g, -2, 2)};
        random_rotation(&g, R);
        moved = w;
        for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
            double v[3] = {w.position[k].x, w.position[k].y, w.position[k].z}, o[3];
            for (int i = 0; i < 3; i++)
                o[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2] + t[i];
            moved.position[k] = (hands_vec3){o[0], o[1], o[2]};
        }
        assert_int_equal(hands_rig_palm_frame(&moved, HANDS_RIGHT, &pm, NULL, &e), HANDS_OK);
        for (int k = 0; k < 25; k++)
            assert_near(test_dist(pm.position[k], p.position[k]), 0, 1e-12);
    }
}

/* A node tree: root (T R S, non-uniform scale, named "Hand_L") -> "wrist" (a matrix) -> the 24
 * other joints (translations t_k). By hand: wrist matrix M = Rx(90 deg) then +z 1, so
 * M t = (tx, -tz, ty + 1); the root maps v to (1 - 2 vy, 2 + vx, 3 + 3 vz) (scale (1, 2, 3), then
 * Rz(90 deg), then + (1, 2, 3)); so joint k lands at (1 + 2 tz, 2 + tx, 6 + 3 ty). */
static void test_gltf_json_hierarchy(void **state)
{
    (void)state;
    char json[16384];
    int n = snprintf(json, sizeof json,
                     "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], \"nodes\": ["
                     "{\"name\": \"Hand_L\", \"translation\": [1, 2, 3], \"rotation\": [0, 0, 0.7071067811865476,"
                     " 0.7071067811865476], \"scale\": [1, 2, 3], \"children\": [1]},"
                     "{\"name\": \"wrist\", \"matrix\": [1,0,0,0, 0,0,1,0, 0,-1,0,0, 0,0,1,1], \"children\": [");
    for (int k = 1; k < 25; k++)
        n += snprintf(json + n, sizeof json - (size_t)n, "%s%d", k > 1 ? "," : "", k + 1);
    n += snprintf(json + n, sizeof json - (size_t)n, "]}");
    for (int k = 1; k < 25; k++)
        n += snprintf(json + n, sizeof json - (size_t)n, ", {\"name\": \"%s\", \"translation\": [%g, %g, %g]}",
                      hands_joint_name(k), 0.01 * k, 0.002 * k, -0.001 * k * k);
    n += snprintf(json + n, sizeof json - (size_t)n, "]}");
    hands_rig_joints j;
    hands_error e;
    assert_int_equal(hands_rig_parse(json, (size_t)n, "tree.gltf", &j, &e), HANDS_OK);
    assert_int_equal(j.side_hint, HANDS_LEFT);
    assert_near(test_dist(j.position[0], (hands_vec3){1, 2, 6}), 0, 1e-12);
    for (int k = 1; k < 25; k++) {
        double tx = 0.01 * k, ty = 0.002 * k, tz = -0.001 * k * k;
        assert_near(test_dist(j.position[k], (hands_vec3){1 + 2 * tz, 2 + tx, 6 + 3 * ty}), 0, 1e-12);
    }
}

/* ---- joint lists -------------------------------------------------------------------------- */

/* The joints of the default model's rest posture as `posture show --json` writes them. */
static int joint_list(char *out, size_t cap, const hands_vec3 *p, int count, const char *rename_from,
                      const char *rename_to, const char *bad_number)
{
    int n = snprintf(out, cap, "[");
    for (int k = 0; k < count; k++) {
        const char *name = hands_joint_name(k);
        if (rename_from && !strcmp(name, rename_from))
            name = rename_to;
        if (!name)
            continue;
        char x[64];
        if (bad_number && k == 4)
            snprintf(x, sizeof x, "%s", bad_number);
        else
            snprintf(x, sizeof x, "%.17g", p[k].x);
        n += snprintf(out + n, cap - (size_t)n,
                      "%s{\"name\": \"%s\", \"position\": [%s, %.17g, %.17g], \"orientation\": [1, 0, 0, 0],"
                      " \"radius\": 0.01}", n > 1 ? ", " : "", name, x, p[k].y, p[k].z);
    }
    return n + snprintf(out + n, cap - (size_t)n, "]");
}

static void rest_joints(hands_vec3 *p)
{
    hands_hand_model *m = test_hand_model(HANDS_RIGHT);
    hands_hand_state s;
    hands_hand_state_rest(m, &s);
    assert_int_equal(hands_hand_joint_positions(m, &s, NULL, p, NULL), HANDS_OK);
    hands_hand_model_destroy(m);
}

static void test_joint_list(void **state)
{
    (void)state;
    hands_vec3 p[HANDS_JOINT_COUNT];
    rest_joints(p);
    static char json[16384], wrapped[17000];
    int n = joint_list(json, sizeof json, p, HANDS_JOINT_COUNT, NULL, NULL, NULL);
    hands_rig_joints j;
    hands_error e;
    assert_int_equal(hands_rig_parse(json, (size_t)n, "rest.json", &j, &e), HANDS_OK);
    assert_int_equal(j.side_hint, HANDS_RIG_SIDE_UNKNOWN);
    for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
        assert_int_equal(j.present[k], 1);
        assert_near(test_dist(j.position[k], p[k]), 0, 0);
    }
    /* as a whole `posture show --json` object */
    int m = snprintf(wrapped, sizeof wrapped, "{\"name\": \"rest\", \"joints\": %s}", json);
    hands_rig_joints k2;
    assert_int_equal(hands_rig_parse(wrapped, (size_t)m, "rest.json", &k2, &e), HANDS_OK);
    assert_memory_equal(&k2, &j, sizeof j);
    /* the palm joint is optional */
    n = joint_list(json, sizeof json, p, 25, NULL, NULL, NULL);
    assert_int_equal(hands_rig_parse(json, (size_t)n, "rest.json", &j, &e), HANDS_OK);
    assert_int_equal(j.present[25], 0);
    /* the model's own palm frame is the one recovered from its joints */
    hands_rig_joints pf;
    assert_int_equal(hands_rig_palm_frame(&j, HANDS_RIGHT, &pf, NULL, &e), HANDS_OK);
    for (int k = 0; k < 25; k++)
        assert_near(test_dist(pf.position[k], p[k]), 0, 1e-12);
}

static void expect(hands_status want, hands_status got, const hands_error *e, const char *needle, const char *needle2)
{
    if (got != want || !strstr(e->message, needle) || (needle2 && !strstr(e->message, needle2)))
        fail_msg("status %s (want %s), message '%s' (want '%s'%s%s)", hands_status_name(got), hands_status_name(want),
                 e->message, needle, needle2 ? " and " : "", needle2 ? needle2 : "");
}

static void test_bad_joint_lists(void **state)
{
    (void)state;
    hands_vec3 p[HANDS_JOINT_COUNT];
    rest_joints(p);
    static char json[16384];
    hands_rig_joints j;
    memset(&j, 0x5a, sizeof j);
    hands_rig_joints before = j;
    hands_error e;
    int n = joint_list(json, sizeof json, p, HANDS_JOINT_COUNT, "wrist", NULL, NULL);
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(json, (size_t)n, "nowrist.json", &j, &e), &e, "nowrist.json", "wrist");
    n = joint_list(json, sizeof json, p, HANDS_JOINT_COUNT, "thumb-tip", "thumb-top", NULL);
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(json, (size_t)n, "typo.json", &j, &e), &e, "typo.json", "'thumb-top'");
    n = joint_list(json, sizeof json, p, HANDS_JOINT_COUNT, "thumb-tip", "wrist", NULL);
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(json, (size_t)n, "twice.json", &j, &e), &e, "'wrist' appears twice", NULL);
    n = joint_list(json, sizeof json, p, HANDS_JOINT_COUNT, NULL, NULL, "NaN");
    expect(HANDS_ERR_PARSE, hands_rig_parse(json, (size_t)n, "nan.json", &j, &e), &e, "nan.json", "'thumb-tip'");
    assert_non_null(strstr(e.message, "NaN"));
    n = joint_list(json, sizeof json, p, HANDS_JOINT_COUNT, NULL, NULL, "-Infinity");
    expect(HANDS_ERR_PARSE, hands_rig_parse(json, (size_t)n, "inf.json", &j, &e), &e, "non-finite", "'thumb-tip'");
    n = joint_list(json, sizeof json, p, HANDS_JOINT_COUNT, NULL, NULL, "1e999");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(json, (size_t)n, "big.json", &j, &e), &e, "thumb-tip", "finite");
    const char *s = "[{\"name\": \"wrist\", \"position\": [0, 0]}]";
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(s, strlen(s), "short.json", &j, &e), &e, "position", "3 numbers");
    s = "[{\"name\": \"wrist\", \"position\": [0, 0, 0]}, 7]";
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(s, strlen(s), "seven.json", &j, &e), &e, "[1]", NULL);
    s = "[{\"name\": \"wrist\", \"position\": [0, 0, 0]}";
    expect(HANDS_ERR_PARSE, hands_rig_parse(s, strlen(s), "cut.json", &j, &e), &e, "cut.json", "not valid JSON");
    assert_memory_equal(&j, &before, sizeof j); /* nothing written on failure */
}

/* A .glb around a JSON text (padded to 4 bytes) and no binary chunk. */
static size_t make_glb(unsigned char *out, const char *json)
{
    uint32_t jl = (uint32_t)strlen(json), pad = (4 - jl % 4) % 4, total = 12 + 8 + jl + pad;
    uint32_t head[5] = {0x46546C67u, 2, total, jl + pad, 0x4E4F534Au};
    memcpy(out, head, sizeof head);
    memcpy(out + 20, json, jl);
    memset(out + 20 + jl, ' ', pad);
    return total;
}

static void test_bad_gltf(void **state)
{
    (void)state;
    hands_rig_joints j;
    hands_error e;
    size_t size;
    const char *right = rig_path("right");
    char *whole = slurp(right, &size);
    expect(HANDS_ERR_PARSE, hands_rig_parse(whole, 1000, "cut.glb", &j, &e), &e, "cut.glb", "truncated");
    expect(HANDS_ERR_PARSE, hands_rig_parse(whole, 15, "tiny.glb", &j, &e), &e, "tiny.glb", "truncated");
    /* the same through a file: only the header and JSON chunk are read, the size is checked */
    char path[512];
    snprintf(path, sizeof path, "%s/cut.glb", test_temp_dir());
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(whole, 1, 5000, f);
    fclose(f);
    expect(HANDS_ERR_PARSE, hands_rig_load(path, &j, &e), &e, path, "truncated");
    f = fopen(path, "wb");
    fwrite(whole, 1, size - 10, f); /* the JSON is whole, the binary chunk is not */
    fclose(f);
    expect(HANDS_ERR_PARSE, hands_rig_load(path, &j, &e), &e, path, "truncated");
    free(whole);

    static unsigned char glb[4096];
    size_t n = make_glb(glb, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"name\": \"Cube\"}]}");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(glb, n, "cube.glb", &j, &e), &e, "cube.glb", "no hand joints");
    n = make_glb(glb, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"name\": \"wrist\"}, {\"name\": \"thumb-tip\"}]}");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(glb, n, "two.glb", &j, &e), &e, "23 of the 25", "thumb-metacarpal");
    n = make_glb(glb, "{\"asset\": {\"version\": \"1.0\"}, \"nodes\": []}");
    expect(HANDS_ERR_VERSION, hands_rig_parse(glb, n, "old.glb", &j, &e), &e, "old.glb", "glTF 1.0");
    n = make_glb(glb, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"name\": \"wrist\", \"children\": [1]},"
                      " {\"name\": \"thumb-tip\", \"children\": [0]}]}");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(glb, n, "loop.glb", &j, &e), &e, "loop.glb", "cycle");
    n = make_glb(glb, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"name\": \"wrist\", \"children\": [2]},"
                      " {\"name\": \"thumb-tip\", \"children\": [2]}, {\"name\": \"x\"}]}");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(glb, n, "two-parents.glb", &j, &e), &e, "nodes[1].children[0]",
           "two parents");
    n = make_glb(glb, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"name\": \"wrist\", \"children\": [9]}]}");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(glb, n, "nine.glb", &j, &e), &e, "nodes[0].children[0]", "node index");
    n = make_glb(glb, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"name\": \"wrist\", \"translation\": [0, 1e999, 0]}]}");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(glb, n, "inf.glb", &j, &e), &e, "nodes[0].translation[1]", "finite");
    n = make_glb(glb, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"name\": \"wrist\"}, {\"name\": \"wrist\"}]}");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(glb, n, "dup.glb", &j, &e), &e, "both named 'wrist'", NULL);
    n = make_glb(glb, "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"name\": \"wrist\", \"rotation\": [0, 0, 0, 0]}]}");
    expect(HANDS_ERR_SCHEMA, hands_rig_parse(glb, n, "zero.glb", &j, &e), &e, "rotation", "zero quaternion");
    glb[16] = 'X'; /* the first chunk is not JSON */
    expect(HANDS_ERR_PARSE, hands_rig_parse(glb, n, "chunk.glb", &j, &e), &e, "chunk.glb", "not JSON");

    const char *s = "hello, I am not a rig";
    expect(HANDS_ERR_PARSE, hands_rig_parse(s, strlen(s), "hello.txt", &j, &e), &e, "hello.txt", "not a glTF");
    s = "{\"schema\": \"hands.hand-model\"}";
    expect(HANDS_ERR_PARSE, hands_rig_parse(s, strlen(s), "model.json", &j, &e), &e, "model.json", "not glTF");
    expect(HANDS_ERR_PARSE, hands_rig_parse("", 0, "empty.glb", &j, &e), &e, "empty.glb", "not a glTF");
    expect(HANDS_ERR_IO, hands_rig_load("/nonexistent/rig.glb", &j, &e), &e, "/nonexistent/rig.glb", "cannot open");
    expect(HANDS_ERR_IO, hands_rig_load(test_temp_dir(), &j, &e), &e, "hands-test", "not a regular file");
    assert_int_equal(hands_rig_parse(NULL, 0, NULL, NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
}

static void test_degenerate_palms_are_refused(void **state)
{
    (void)state;
    hands_rig_joints w, out;
    hands_error e;
    assert_int_equal(hands_rig_load(rig_path("right"), &w, &e), HANDS_OK);
    hands_rig_joints b = w;
    b.position[11] = b.position[0]; /* the wrist at the middle knuckle */
    expect(HANDS_ERR_INVALID_ARGUMENT, hands_rig_palm_frame(&b, HANDS_RIGHT, &out, NULL, &e), &e, "wrist",
           "middle-finger-phalanx-proximal");
    b = w;
    b.position[21] = b.position[6]; /* index and pinky knuckles together */
    expect(HANDS_ERR_INVALID_ARGUMENT, hands_rig_palm_frame(&b, HANDS_RIGHT, &out, NULL, &e), &e,
           "index-finger-phalanx-proximal", "pinky-finger-phalanx-proximal");
    b = w; /* the knuckle line along the wrist-to-middle line */
    hands_vec3 o = b.position[0], m = b.position[11];
    b.position[6] = (hands_vec3){o.x + 1.2 * (m.x - o.x), o.y + 1.2 * (m.y - o.y), o.z + 1.2 * (m.z - o.z)};
    b.position[21] = (hands_vec3){o.x + 0.8 * (m.x - o.x), o.y + 0.8 * (m.y - o.y), o.z + 0.8 * (m.z - o.z)};
    expect(HANDS_ERR_INVALID_ARGUMENT, hands_rig_palm_frame(&b, HANDS_RIGHT, &out, NULL, &e), &e, "collinear", NULL);
    b = w;
    b.position[14].y = NAN;
    expect(HANDS_ERR_INVALID_ARGUMENT, hands_rig_palm_frame(&b, HANDS_RIGHT, &out, NULL, &e), &e, "middle-finger-tip",
           "not finite");
    b = w;
    b.present[21] = 0;
    expect(HANDS_ERR_INVALID_ARGUMENT, hands_rig_palm_frame(&b, HANDS_RIGHT, &out, NULL, &e), &e,
           "pinky-finger-phalanx-proximal", "missing");
    assert_int_equal(hands_rig_palm_frame(&w, (hands_side)7, &out, NULL, &e), HANDS_ERR_INVALID_ARGUMENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_generic_hand_against_an_independent_reader),
        cmocka_unit_test(test_palm_frame_of_the_rig),
        cmocka_unit_test(test_left_rig_is_the_mirror_of_the_right),
        cmocka_unit_test(test_palm_frame_ignores_rigid_motion),
        cmocka_unit_test(test_gltf_json_hierarchy),
        cmocka_unit_test(test_joint_list),
        cmocka_unit_test(test_bad_joint_lists),
        cmocka_unit_test(test_bad_gltf),
        cmocka_unit_test(test_degenerate_palms_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
