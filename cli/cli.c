#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int cli_fail(const hands_error *err)
{
    fprintf(stderr, "hands: %s\n", err->message[0] ? err->message : hands_status_name(err->code));
    return CLI_EXIT_FAIL;
}

const char *const cli_side_names[] = {"left", "right", NULL};
const int cli_side_values[] = {HANDS_LEFT, HANDS_RIGHT};
_Static_assert((int)HANDS_LEFT == (int)HANDS_ARM_LEFT && (int)HANDS_RIGHT == (int)HANDS_ARM_RIGHT,
               "one --side table serves the hand and the arm");

const char *const cli_hand_names[] = {"webxr", "default", NULL};
const int cli_hand_values[] = {1, 0};

const char *const cli_finger_names[] = {"thumb", "index", "middle", "ring", "little", NULL};

static const char *const unit_names[] = {"m", "cm", "mm", "in", NULL}; /* hands_length_unit's order */
static const char *const up_names[] = {"y", "z", NULL};
static const int up_values[] = {1, 0}; /* y_up */

cli_group cli_object_options(hands_scene_object *obj)
{
    const cli_option t[] = {
        {"--units", CLI_ENUM, CLI_DEST(obj->units), "the length unit of the mesh file", .names = unit_names},
        {"--up", CLI_ENUM, CLI_DEST(obj->y_up), "the file's up axis", .names = up_names, .values = up_values},
        {"--scale S", CLI_DOUBLE, CLI_DEST(obj->scale), "a scale factor after the unit", CLI_POSITIVE},
    };
    return cli_group_of(t, sizeof t / sizeof t[0]);
}

bool cli_ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcmp(s + n - m, tail);
}

int cli_file_or_scene(const char **file, const char **scene, const cli_command *cmd)
{
    if (*file && !*scene && cli_ends_with(*file, ".json")) /* a scene given as FILE */
        *scene = *file, *file = NULL;
    if (!*file == !*scene)
        return cli_usage(cmd, *file ? "give FILE or --scene, not both" : "no FILE given");
    return -1;
}

cJSON *cli_json_doubles(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int k = 0; k < n; k++)
        cJSON_AddItemToArray(a, cJSON_CreateNumber(v[k]));
    return a;
}

cJSON *cli_json_pose(hands_transform t)
{
    cJSON *o = cJSON_CreateObject();
    double q[4] = {t.rot.w, t.rot.x, t.rot.y, t.rot.z};
    cJSON_AddItemToObject(o, "position", cli_json_vec3(t.pos));
    cJSON_AddItemToObject(o, "orientation", cli_json_doubles(q, 4));
    return o;
}

cJSON *cli_json_vec3(hands_vec3 v)
{
    double a[3] = {v.x, v.y, v.z};
    return cli_json_doubles(a, 3);
}

void cli_print_json(cJSON *obj)
{
    char *s = cJSON_PrintUnformatted(obj);
    if (s) {
        fputs(s, stdout);
        fputc('\n', stdout);
        free(s);
    }
    cJSON_Delete(obj);
}

double cli_now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

void cli_progress(const char *who, const char *what, double ms)
{
    if (who)
        fprintf(stderr, "%s: %-34s %8.1f ms\n", who, what, ms);
}
