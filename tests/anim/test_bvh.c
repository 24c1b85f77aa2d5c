/* The BVH exporter, read back with a parser of our own and played with the usual BVH rules
 * (a joint at its parent's position plus the parent's world rotation times its offset; the
 * channels' rotations multiplied in their order): the hierarchy's names and channels, the frame
 * count and time, zero rotations in the first frame, and every joint's position in every frame
 * against the model (hands_hand_joint_poses, hands_arm_fk) in centimetres, Y up. */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anim_fixture.h"

#define MAXJ 64
#define SKEL_WANT (2 + HANDS_JOINT_COUNT)
#define PI 3.14159265358979323846

typedef struct bvh {
    int n;                     /* joints, End Sites excluded */
    char name[MAXJ][64];
    int parent[MAXJ], channels[MAXJ], end_sites;
    char order[MAXJ][6][12];   /* channel names */
    double offset[MAXJ][3];
    int frames;
    double frame_time;
    double *values;            /* [frames][sum of channels] */
    int stride;
} bvh;

static char *next(char **s)
{
    char *t = strtok_r(NULL, " \t\r\n", s);
    assert_non_null(t);
    return t;
}

static void expect(char **s, const char *word) { assert_string_equal(next(s), word); }

static void read_offset(char **s, double *o)
{
    expect(s, "OFFSET");
    for (int k = 0; k < 3; k++)
        o[k] = strtod(next(s), NULL);
}

/* Reads "{ OFFSET .. CHANNELS .. (JOINT ..)* (End Site {..})? }" of joint j (name read). */
static void read_joint(bvh *b, char **s, int j)
{
    expect(s, "{");
    read_offset(s, b->offset[j]);
    expect(s, "CHANNELS");
    b->channels[j] = atoi(next(s));
    assert_true(b->channels[j] <= 6);
    for (int c = 0; c < b->channels[j]; c++)
        snprintf(b->order[j][c], sizeof b->order[j][c], "%s", next(s));
    b->stride += b->channels[j];
    for (;;) {
        char *w = next(s);
        if (!strcmp(w, "}"))
            return;
        if (!strcmp(w, "End")) {
            double o[3];
            expect(s, "Site");
            expect(s, "{");
            read_offset(s, o);
            expect(s, "}");
            b->end_sites++;
            continue;
        }
        assert_string_equal(w, "JOINT");
        int k = b->n++;
        assert_true(k < MAXJ);
        snprintf(b->name[k], sizeof b->name[k], "%s", next(s));
        b->parent[k] = j;
        read_joint(b, s, k);
    }
}

static void parse(char *text, bvh *b)
{
    memset(b, 0, sizeof *b);
    char *s = NULL;
    assert_string_equal(strtok_r(text, " \t\r\n", &s), "HIERARCHY");
    expect(&s, "ROOT");
    snprintf(b->name[0], sizeof b->name[0], "%s", next(&s));
    b->parent[0] = -1;
    b->n = 1;
    read_joint(b, &s, 0);
    expect(&s, "MOTION");
    expect(&s, "Frames:");
    b->frames = atoi(next(&s));
    expect(&s, "Frame");
    expect(&s, "Time:");
    b->frame_time = strtod(next(&s), NULL);
    b->values = malloc(sizeof(double) * (size_t)b->frames * (size_t)b->stride);
    for (int i = 0; i < b->frames * b->stride; i++)
        b->values[i] = strtod(next(&s), NULL);
    assert_null(strtok_r(NULL, " \t\r\n", &s));
}

/* Row-major 3x3 products and the axis rotations, degrees. */
static void mul(const double *a, const double *b, double *o)
{
    double r[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    memcpy(o, r, sizeof r);
}

static void axis_rot(char axis, double deg, double *o)
{
    double c = cos(deg * PI / 180), s = sin(deg * PI / 180);
    int i = axis - 'X', j = (i + 1) % 3, k = (i + 2) % 3;
    memset(o, 0, 9 * sizeof(double));
    o[3 * i + i] = 1;
    o[3 * j + j] = c, o[3 * j + k] = -s;
    o[3 * k + j] = s, o[3 * k + k] = c;
}

/* World positions pos[n][3] (cm) at frame f. */
static void play(const bvh *b, int f, double (*pos)[3])
{
    double rot[MAXJ][9];
    const double *v = b->values + (size_t)f * (size_t)b->stride;
    for (int j = 0; j < b->n; j++) {
        double local[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, p[3] = {b->offset[j][0], b->offset[j][1], b->offset[j][2]};
        for (int c = 0; c < b->channels[j]; c++, v++) {
            const char *ch = b->order[j][c];
            if (strstr(ch, "position")) {
                p[ch[0] - 'X'] += *v;
            } else {
                double r[9];
                axis_rot(ch[0], *v, r);
                mul(local, r, local);
            }
        }
        int q = b->parent[j];
        if (q < 0) {
            memcpy(rot[j], local, sizeof local);
            memcpy(pos[j], p, sizeof p);
            continue;
        }
        mul(rot[q], local, rot[j]);
        for (int a = 0; a < 3; a++)
            pos[j][a] = pos[q][a] + rot[q][3 * a] * p[0] + rot[q][3 * a + 1] * p[1] + rot[q][3 * a + 2] * p[2];
    }
}

static void encode(anim_fixture *f, bvh *b)
{
    char *text = NULL;
    hands_error err;
    if (hands_bvh_encode(&f->in, &text, &err) != HANDS_OK)
        fail_msg("encode: %s", err.message);
    parse(text, b);
    free(text);
}

static int find(const bvh *b, const char *name)
{
    for (int j = 0; j < b->n; j++)
        if (!strcmp(b->name[j], name))
            return j;
    fail_msg("no joint %s", name);
    return -1;
}

static void test_hierarchy(void **state)
{
    (void)state;
    anim_fixture f;
    fixture_make(&f, 20, 25, 0, HANDS_RIGHT, 0);
    bvh b;
    encode(&f, &b);
    assert_int_equal(b.n, 28);
    assert_string_equal(b.name[0], "upper-arm");
    assert_string_equal(b.name[1], "forearm");
    assert_int_equal(b.parent[find(&b, "wrist")], find(&b, "forearm"));
    for (int j = 0; j < HANDS_JOINT_COUNT; j++)
        find(&b, hands_joint_name(j));
    assert_int_equal(b.parent[find(&b, "index-finger-phalanx-distal")], find(&b, "index-finger-phalanx-intermediate"));
    assert_int_equal(b.parent[find(&b, "thumb-metacarpal")], find(&b, "wrist"));
    assert_int_equal(b.end_sites, 6); /* five tips and the palm */
    assert_int_equal(b.channels[0], 6);
    assert_string_equal(b.order[0][0], "Xposition");
    for (int j = 1; j < b.n; j++) {
        assert_int_equal(b.channels[j], 3);
        assert_string_equal(b.order[j][0], "Zrotation");
    }
    assert_int_equal(b.frames, 20);
    assert_near(b.frame_time, 1.0 / 25, 1e-8);
    /* the first frame is the rest: no rotation anywhere */
    for (int c = 3; c < b.stride; c++)
        assert_near(b.values[c], 0, 1e-9);
    free(b.values);
    fixture_free(&f);
}

/* Every joint, every frame, in centimetres and Y up. */
static void check_positions(int rig, hands_side side)
{
    anim_fixture f;
    fixture_make(&f, 15, 30, rig, side, 0);
    bvh b;
    encode(&f, &b);
    double worst = 0;
    for (int k = 0; k < b.frames; k++) {
        double pos[MAXJ][3];
        play(&b, k, pos);
        hands_vec3 want[SKEL_WANT];
        hands_arm_pose arm;
        assert_int_equal(hands_arm_fk(f.arm, f.timeline->frames[k].arm, &arm, NULL), HANDS_OK);
        want[0] = arm.shoulder, want[1] = arm.elbow;
        fixture_joints(&f, k, want + 2);
        for (int j = 0; j < SKEL_WANT; j++) {
            hands_vec3 w = fixture_y_up(want[j]);
            const double *p = pos[find(&b, j < 2 ? (j ? "forearm" : "upper-arm") : hands_joint_name(j - 2))];
            worst = fmax(worst, sqrt(pow(p[0] - 100 * w.x, 2) + pow(p[1] - 100 * w.y, 2) + pow(p[2] - 100 * w.z, 2)));
        }
    }
    assert_true(worst < 1e-3); /* cm: the file's five decimals */
    free(b.values);
    fixture_free(&f);
}

static void test_positions(void **state)
{
    (void)state;
    check_positions(0, HANDS_RIGHT);
    check_positions(0, HANDS_LEFT);
    check_positions(1, HANDS_RIGHT);
}

static void test_write(void **state)
{
    (void)state;
    anim_fixture f;
    fixture_make(&f, 3, 30, 0, HANDS_RIGHT, 0);
    char dir[256], path[300];
    snprintf(dir, sizeof dir, "%s", test_temp_dir());
    snprintf(path, sizeof path, "%s/out.bvh", dir);
    assert_int_equal(hands_bvh_write(&f.in, path, NULL), HANDS_OK);
    char *text, *back;
    size_t n;
    assert_int_equal(hands_bvh_encode(&f.in, &text, NULL), HANDS_OK);
    assert_int_equal(hands_file_read(path, 1 << 24, &back, &n, NULL), HANDS_OK);
    assert_string_equal(back, text);
    free(text), free(back);
    remove(path);
    hands_error err;
    f.timeline->frames[1].arm[0] = NAN;
    assert_int_equal(hands_bvh_write(&f.in, path, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame 1: arm[0]"));
    FILE *fp = fopen(path, "r");
    assert_null(fp);
    remove(dir);
    assert_int_equal(hands_bvh_encode(NULL, &text, &err), HANDS_ERR_INVALID_ARGUMENT);
    fixture_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hierarchy),
        cmocka_unit_test(test_positions),
        cmocka_unit_test(test_write),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
