/* hands eval across both cores: a folder of 12 generated primitives (blocks, spheres, cylinders
 * and cones of 2 - 10 cm, as OBJ files in a temporary folder) planned, grasped and validated by
 * the hands program with -j 2, each object in a child process. eval_objects_per_s is the objects
 * over the run's wall time (process start to exit, the summary included); eval_seconds_per_object
 * the mean time of one object's child (import, plan, motion, the six-direction hold test, Q1).
 * Medians of 3 runs after a warm-up. Also prints how many of the objects were stable. */
#define _POSIX_C_SOURCE 200809L /* fork, mkdtemp */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "benchutil.h"
#include "hands/hands.h"

#define RUNS 3

static const hands_primitive objects[] = {
    {HANDS_PRIMITIVE_BLOCK, {0.02, 0.02, 0.02}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_BLOCK, {0.05, 0.05, 0.05}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_BLOCK, {0.04, 0.06, 0.10}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_SPHERE, {0.01, 0, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_SPHERE, {0.025, 0, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_SPHERE, {0.04, 0, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_CYLINDER, {0.01, 0.04, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_CYLINDER, {0.02, 0.08, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_CYLINDER, {0.035, 0.10, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_CONE, {0.015, 0.04, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_CONE, {0.025, 0.06, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
    {HANDS_PRIMITIVE_CONE, {0.04, 0.10, 0}, {{1, 0, 0, 0}, {0, 0, 0}}},
};
#define COUNT ((int)(sizeof objects / sizeof objects[0]))

static int write_obj(const char *path, const hands_mesh *m)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    for (int i = 0; i < m->vertex_count; i++)
        fprintf(f, "v %.9g %.9g %.9g\n", m->vertices[3 * i], m->vertices[3 * i + 1], m->vertices[3 * i + 2]);
    for (int i = 0; i < m->triangle_count; i++)
        fprintf(f, "f %d %d %d\n", m->triangles[3 * i] + 1, m->triangles[3 * i + 1] + 1, m->triangles[3 * i + 2] + 1);
    return fclose(f);
}

/* Runs hands eval DIR -j 2 --json OUT --quiet; its wall time, or -1. */
static double run_eval(const char *dir, const char *out)
{
    double t0 = bench_now();
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout))
            _exit(127);
        execl(HANDS_EXE, HANDS_EXE, "eval", dir, "-j", "2", "--json", out, "--quiet", (char *)NULL);
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    return bench_now() - t0;
}

/* totals.<key> of the summary at path, NAN when missing. */
static double summary_number(const char *path, const char *key)
{
    char *text = NULL;
    size_t size;
    if (hands_file_read(path, 1 << 24, &text, &size, NULL) != HANDS_OK)
        return NAN;
    cJSON *o = cJSON_Parse(text);
    free(text);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, "totals"), key);
    double d = cJSON_IsNumber(v) ? v->valuedouble : NAN;
    cJSON_Delete(o);
    return d;
}

int main(void)
{
    char dir[] = "/tmp/hands-bench-eval-XXXXXX";
    if (!mkdtemp(dir)) {
        perror("bench_eval: mkdtemp");
        return 1;
    }
    char path[256], out[256];
    static const char *const kinds[] = {"block", "sphere", "cylinder", "cone", "torus"};
    for (int i = 0; i < COUNT; i++) {
        hands_mesh *m = NULL;
        hands_error err;
        if (hands_primitive_mesh(&objects[i], 48, &m, &err) != HANDS_OK) {
            fprintf(stderr, "bench_eval: %s\n", err.message);
            return 1;
        }
        snprintf(path, sizeof path, "%s/%02d-%s.obj", dir, i, kinds[objects[i].type]);
        int bad = write_obj(path, m);
        hands_mesh_destroy(m);
        if (bad) {
            perror(path);
            return 1;
        }
    }
    snprintf(out, sizeof out, "%s/eval.json", dir);
    double rate[RUNS], per[RUNS], stable = NAN;
    int failed = 0;
    for (int r = -1; r < RUNS && !failed; r++) {
        double s = run_eval(dir, out);
        if (s <= 0) {
            fprintf(stderr, "bench_eval: %s eval %s failed\n", HANDS_EXE, dir);
            failed = 1;
        } else if (r >= 0) {
            rate[r] = COUNT / s;
            per[r] = summary_number(out, "seconds_per_object");
            stable = summary_number(out, "stable");
        }
    }
    if (!failed) {
        bench_print("eval_objects_per_s", bench_median(rate, RUNS), "1/s");
        bench_print("eval_seconds_per_object", bench_median(per, RUNS), "s");
        bench_print("eval_objects", COUNT, "count");
        bench_print("eval_stable", stable, "count");
    }
    for (int i = 0; i < COUNT; i++) {
        snprintf(path, sizeof path, "%s/%02d-%s.obj", dir, i, kinds[objects[i].type]);
        remove(path);
    }
    remove(out);
    rmdir(dir);
    return failed;
}
