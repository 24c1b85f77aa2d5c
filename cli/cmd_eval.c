/* hands eval: plans, grasps and validates every mesh file of a folder, each in a child process of
 * its own (a file that crashes the importer or the simulation becomes a failure row, never the
 * end of the run), up to -j of them at once, and sums it up: the stable and force-closure rates,
 * the mean and worst Q1, the worst penetration, the time per object and the failures with their
 * reasons; --json writes every row and the totals. */
#define _POSIX_C_SOURCE 200809L /* fork, pipe, poll, waitpid, kill, clock_gettime, fileno */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "grasp_run.h"

static const char *const NOTES =
    "Plans, grasps (as hands grasp) and validates (as hands validate) every mesh file in DIR, in\n"
    "name order (the extensions the importer reads; other files and folders are skipped), each in\n"
    "a child process. A progress bar on stderr, then the stable and force-closure rates, the mean\n"
    "and worst Q1, the worst penetration, the time per object and the failures with their reasons;\n"
    "--json: every object's row and the totals (written atomically; '-' prints them instead of the\n"
    "summary). Exit 0 when the run completed, failures or not; 1 when DIR cannot be read or holds\n"
    "no mesh.";

#define MAX_JOBS 64

typedef struct args {
    const char *dir, *json, *goal;
    hands_scene_object object; /* units, up, scale */
    double fit_size;           /* m; 0: none */
    int side, webxr, jobs, attempts;
    double timeout;
    bool quiet, scale_given;
} args;

/* Whether the built-in knowledge base has the goal. */
static bool known_goal(const char *name)
{
    hands_goal_base *kb = malloc(sizeof *kb);
    bool found = kb && hands_goal_base_builtin(kb, NULL) == HANDS_OK && hands_goal_find(kb, name);
    free(kb);
    return found;
}

static int parse_args(int argc, char **argv, args *a)
{
    memset(a, 0, sizeof *a);
    hands_scene_object_defaults(&a->object);
    a->side = -1, a->webxr = 1, a->jobs = 1, a->timeout = 120, a->attempts = CLI_GRASP_ATTEMPTS;
    cli_group object = cli_object_options(&a->object);
    cli_group_seen(&object, "--scale", &a->scale_given);
    const cli_option options[] = {
        {.kind = CLI_GROUP, .group = object.options},
        {"--fit-size L", CLI_DOUBLE, CLI_DEST(a->fit_size), "scale each object to a largest extent of L m",
         .min = 0, .max = 10, .exclusive = true},
        {"--goal G", CLI_STRING, CLI_DEST(a->goal), "what the grasps are for (data/goals.json)"},
        {"--side", CLI_ENUM, CLI_DEST(a->side), "the hand and arm (default right)", .names = cli_side_names,
         .values = cli_side_values},
        {"--hand", CLI_ENUM, CLI_DEST(a->webxr), "the WebXR generic hand, or the sized model",
         .names = cli_hand_names, .values = cli_hand_values},
        {"--json OUT.json|-", CLI_STRING, CLI_DEST(a->json), "every object's row and the totals"},
        {"--jobs N", CLI_INT, CLI_DEST(a->jobs), "children at once (default 1)", .alias = "-j", .min = 1,
         .max = MAX_JOBS},
        {"--timeout S", CLI_DOUBLE, CLI_DEST(a->timeout), "seconds for each object (default 120)", .min = 0,
         .max = 86400, .exclusive = true},
        {"--attempts N", CLI_INT, CLI_DEST(a->attempts),
         "grasps made and tested per object until one holds (default 8; 1: the chosen one only)", .min = 1,
         .max = CLI_GRASP_MAX_ATTEMPTS},
        {"--quiet", CLI_FLAG, CLI_DEST(a->quiet), "no progress bar"},
        {NULL}};
    const cli_command cmd = {"eval", "DIR", cli_about("eval"), NOTES, options, .words = &a->dir, .max_words = 1};
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    if (!a->dir)
        return cli_usage(&cmd, "no DIR given");
    if (a->fit_size > 0 && a->scale_given)
        return cli_usage(&cmd, "give --scale or --fit-size, not both");
    if (a->goal && !known_goal(a->goal)) /* refused once, not in every object's row */
        return cli_usage(&cmd, "--goal %s is not a goal of the knowledge base (data/goals.json)", a->goal);
    return -1;
}

static double now_s(void)
{
    return 1e-3 * cli_now_ms();
}

/* ---- the folder ---- */

static int by_name(const void *x, const void *y)
{
    return strcmp(*(char *const *)x, *(char *const *)y);
}

/* The mesh files of dir (regular files, not hidden, with an extension the importer reads),
 * sorted by name: *names malloc'd, each strdup'd. -1 with errno when dir cannot be read. */
static int list_meshes(const char *dir, char ***names)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int n = 0, cap = 0;
    char **v = NULL;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.' || !hands_mesh_format_supported(e->d_name))
            continue;
        size_t len = strlen(dir) + strlen(e->d_name) + 2;
        char *path = malloc(len);
        struct stat st;
        if (!path)
            break;
        snprintf(path, len, "%s/%s", dir, e->d_name);
        int regular = stat(path, &st) == 0 && S_ISREG(st.st_mode);
        free(path);
        if (!regular)
            continue;
        if (n == cap) {
            char **w = realloc(v, sizeof *v * (size_t)(cap = cap ? 2 * cap : 32));
            if (!w)
                break;
            v = w;
        }
        if (!(v[n] = malloc(strlen(e->d_name) + 1)))
            break;
        strcpy(v[n++], e->d_name);
    }
    int saved = errno;
    closedir(d);
    errno = saved;
    if (n > 1)
        qsort(v, (size_t)n, sizeof *v, by_name);
    *names = v;
    return n;
}

/* ---- one object, in the child ---- */

/* The row of a failure: the stage, its message (the keys it leaves out become null with every
 * row's, in the parent). */
static void failure_keys(cJSON *row, const char *stage, const char *message)
{
    cJSON_AddFalseToObject(row, "ok");
    cJSON_AddStringToObject(row, "stage", stage);
    cJSON_AddStringToObject(row, "error", message && message[0] ? message : "failed");
    char reason[HANDS_ERROR_MESSAGE_MAX + 32];
    size_t n = strlen(stage);
    if (message && !strncmp(message, stage, n) && message[n] == ':') /* "motion: ..." already */
        snprintf(reason, sizeof reason, "%s", message);
    else
        snprintf(reason, sizeof reason, "%s: %s", stage, message && message[0] ? message : "failed");
    cJSON_AddStringToObject(row, "reason", reason);
    cJSON_AddFalseToObject(row, "stable");
    cJSON_AddFalseToObject(row, "force_closure");
}

/* The plan's keys of a row whose object imported (p->world made). */
static void plan_keys(cJSON *row, const cli_planned *p)
{
    cJSON_AddStringToObject(row, "primitive", hands_primitive_type_name(p->cls.primitive.type));
    if (p->status == HANDS_OK) {
        const hands_plan *pl = &p->plan;
        cJSON_AddStringToObject(row, "part", p->parts[pl->candidates[pl->chosen].part].name);
        cJSON_AddNumberToObject(row, "candidate", pl->chosen);
        cJSON_AddStringToObject(row, "structure", hands_structure_name(pl->structure));
        cJSON_AddStringToObject(row, "mode", hands_grasp_mode_name(pl->mode));
    }
}

/* Plans, grasps and validates dir/name (its --fit-size applied on the one import); the row. */
static cJSON *eval_one(const args *a, const char *dir, const char *name)
{
    cJSON *row = cJSON_CreateObject();
    cJSON_AddStringToObject(row, "file", name);
    const char *crash = getenv("HANDS_EVAL_ABORT"); /* testing: this file's child aborts */
    if (crash && !strcmp(crash, name))
        abort();
    size_t len = strlen(dir) + strlen(name) + 2;
    char *path = malloc(len);
    if (!path) {
        failure_keys(row, "import", "no memory");
        return row;
    }
    size_t dl = strlen(dir);
    snprintf(path, len, "%s%s%s", dir, dl && dir[dl - 1] == '/' ? "" : "/", name);
    hands_error err;
    hands_error_clear(&err);
    cli_task task;
    cli_task_defaults(&task);
    task.file = path;
    task.object = a->object;
    task.object.fit_size = a->fit_size; /* applied on the one import, after the scale */
    task.goal = a->goal;
    task.side = a->side;
    task.webxr = a->webxr;
    static cli_grasp g;
    hands_motion_options mo = hands_motion_options_defaults();
    int rc = cli_grasp_make(&task, &mo, NULL, a->attempts, &g, &err);
    const hands_mesh *target = g.p.world ? g.p.world->target : NULL;
    if (!target) { /* no world: the file did not import */
        failure_keys(row, "import", err.message);
        cli_grasp_free(&g);
        free(path);
        return row;
    }
    cJSON_AddNumberToObject(row, "scale", a->object.scale * g.p.world->target_fit);
    cJSON_AddNumberToObject(row, "size", hands_mesh_size(target)); /* as the grasp imported it (scaled) */
    cJSON_AddNumberToObject(row, "triangles", target->triangle_count);
    plan_keys(row, &g.p);
    if (rc >= 0) {
        failure_keys(row, g.stage ? g.stage : "plan", err.message);
    } else {
        const hands_validation *v = &g.v; /* validated while it was made */
        cJSON_AddNumberToObject(row, "attempts", g.attempts);
        bool deep = v->max_penetration > CLI_PENETRATION_LIMIT, ok = cli_validation_ok(v);
        cJSON_AddBoolToObject(row, "ok", ok);
        char reason[256] = "", failed[64] = "";
        cJSON *fd = cJSON_CreateArray();
        for (int i = 0; i < HANDS_SIM_DIRECTIONS; i++)
            if (!v->sim.direction[i].ok) {
                cJSON_AddItemToArray(fd, cJSON_CreateString(v->sim.direction[i].axis));
                snprintf(failed + strlen(failed), sizeof failed - strlen(failed), "%s%s", failed[0] ? " " : "",
                         v->sim.direction[i].axis);
            }
        if (!v->sim.stable)
            snprintf(reason, sizeof reason, "not stable (%s failed)", failed);
        if (!v->quality.force_closure)
            snprintf(reason + strlen(reason), sizeof reason - strlen(reason), "%snot force closure",
                     reason[0] ? "; " : "");
        if (deep)
            snprintf(reason + strlen(reason), sizeof reason - strlen(reason), "%spenetration %.2f mm > %.1f mm",
                     reason[0] ? "; " : "", 1e3 * v->max_penetration, 1e3 * CLI_PENETRATION_LIMIT);
        if (!ok)
            cJSON_AddStringToObject(row, "reason", reason);
        cJSON_AddBoolToObject(row, "stable", v->sim.stable);
        cJSON_AddNumberToObject(row, "directions_ok", v->sim.directions_ok);
        cJSON_AddItemToObject(row, "failed_directions", fd);
        cli_validation_measures(row, v);
        cJSON_AddNumberToObject(row, "mass", v->mass);
    }
    cli_grasp_free(&g);
    free(path);
    return row;
}

/* ---- the children ---- */

typedef struct slot {
    pid_t pid;           /* 0: free */
    int index;           /* the object's */
    int out, err;        /* read ends, -1 once closed */
    char *text;          /* what the child wrote on out */
    size_t size, cap;
    char tail[2048];     /* the end of its stderr */
    size_t tail_len;
    double start;
} slot;

static const char *signal_name(int s)
{
    switch (s) {
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGPIPE: return "SIGPIPE";
    case SIGTRAP: return "SIGTRAP";
    case SIGXCPU: return "SIGXCPU";
    case SIGXFSZ: return "SIGXFSZ";
    case SIGSYS: return "SIGSYS";
    default: return NULL;
    }
}

static void write_all(int fd, const char *s, size_t n)
{
    while (n > 0) {
        ssize_t k = write(fd, s, n);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return;
        s += k, n -= (size_t)k;
    }
}

static int start(const args *a, char **names, int index, slot *slots, int nslots, slot *s)
{
    int out[2], err[2];
    if (pipe(out) != 0)
        return -1;
    if (pipe(err) != 0) {
        close(out[0]), close(out[1]);
        return -1;
    }
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        close(out[0]), close(out[1]), close(err[0]), close(err[1]);
        return -1;
    }
    if (pid == 0) { /* the child: stdout and stderr into its stderr pipe, the row into out */
        for (int i = 0; i < nslots; i++)
            if (slots[i].pid) {
                if (slots[i].out >= 0)
                    close(slots[i].out);
                if (slots[i].err >= 0)
                    close(slots[i].err);
            }
        close(out[0]), close(err[0]);
        dup2(err[1], STDOUT_FILENO);
        dup2(err[1], STDERR_FILENO);
        close(err[1]);
        cJSON *row = eval_one(a, a->dir, names[index]);
        char *text = cJSON_PrintUnformatted(row);
        if (text)
            write_all(out[1], text, strlen(text));
        fflush(stdout);
        fflush(stderr);
        _exit(text ? 0 : 3);
    }
    close(out[1]), close(err[1]);
    memset(s, 0, sizeof *s);
    s->pid = pid, s->index = index, s->out = out[0], s->err = err[0], s->start = now_s();
    return 0;
}

/* Reads what is there from one of s's pipes; closes it at its end. */
static void drain(slot *s, int which)
{
    char buf[8192];
    int *fd = which ? &s->err : &s->out;
    ssize_t k = read(*fd, buf, sizeof buf);
    if (k < 0 && (errno == EINTR || errno == EAGAIN))
        return;
    if (k <= 0) {
        close(*fd);
        *fd = -1;
        return;
    }
    if (!which) {
        if (s->size + (size_t)k + 1 > s->cap) {
            size_t cap = (s->size + (size_t)k + 1) * 2;
            char *t = realloc(s->text, cap);
            if (!t)
                return;
            s->text = t, s->cap = cap;
        }
        memcpy(s->text + s->size, buf, (size_t)k);
        s->size += (size_t)k;
        s->text[s->size] = '\0';
    } else { /* keep the last sizeof tail - 1 bytes */
        size_t n = (size_t)k, room = sizeof s->tail - 1;
        if (n >= room) {
            memcpy(s->tail, buf + n - room, room);
            s->tail_len = room;
        } else {
            if (s->tail_len + n > room) {
                size_t drop = s->tail_len + n - room;
                memmove(s->tail, s->tail + drop, s->tail_len - drop);
                s->tail_len -= drop;
            }
            memcpy(s->tail + s->tail_len, buf, n);
            s->tail_len += n;
        }
        s->tail[s->tail_len] = '\0';
    }
}

/* The last non-empty line of the child's stderr (in place). */
static const char *last_line(slot *s)
{
    size_t n = s->tail_len;
    while (n > 0 && (s->tail[n - 1] == '\n' || s->tail[n - 1] == '\r'))
        s->tail[--n] = '\0';
    char *nl = strrchr(s->tail, '\n');
    return nl ? nl + 1 : s->tail;
}

/* The row of a child that has ended (status from waitpid; timed_out: killed at its deadline). */
static cJSON *finish(const args *a, char **names, slot *s, int status, bool timed_out)
{
    cJSON *row = NULL;
    if (!timed_out && WIFEXITED(status) && WEXITSTATUS(status) == 0 && s->text)
        row = cJSON_Parse(s->text);
    if (!cJSON_IsObject(row)) {
        cJSON_Delete(row);
        row = cJSON_CreateObject();
        cJSON_AddStringToObject(row, "file", names[s->index]);
        char msg[HANDS_ERROR_MESSAGE_MAX];
        const char *why = last_line(s), *stage = "crash";
        if (timed_out) {
            snprintf(msg, sizeof msg, "timed out after %g s (killed)", a->timeout);
            stage = "timeout";
        } else if (WIFSIGNALED(status)) {
            const char *sn = signal_name(WTERMSIG(status));
            if (sn)
                snprintf(msg, sizeof msg, "killed by signal %s (%d)%s%.300s", sn, WTERMSIG(status), why[0] ? ": " : "",
                         why);
            else
                snprintf(msg, sizeof msg, "killed by signal %d%s%.300s", WTERMSIG(status), why[0] ? ": " : "", why);
        } else {
            snprintf(msg, sizeof msg, "exited with status %d without a result%s%.300s",
                     WIFEXITED(status) ? WEXITSTATUS(status) : -1, why[0] ? ": " : "", why);
        }
        failure_keys(row, stage, msg);
    }
    static const char *const keys[] = {"file", "ok", "stage", "error", "reason", "stable", "directions_ok",
                                       "failed_directions", "force_closure", "q1", "gws_volume", "max_penetration",
                                       "contacts", "mass", "primitive", "part", "candidate", "structure", "mode",
                                       "scale", "size", "triangles", "attempts"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) /* every row has every key */
        if (!cJSON_GetObjectItemCaseSensitive(row, keys[k]))
            cJSON_AddNullToObject(row, keys[k]);
    cJSON_AddNumberToObject(row, "seconds", now_s() - s->start);
    free(s->text);
    s->text = NULL;
    s->pid = 0;
    return row;
}

/* The progress bar on stderr: a line each time on a terminal redrawn in place. */
static void bar(const args *a, int done, int n, const char *name, bool tty)
{
    if (a->quiet)
        return;
    char b[24];
    int w = 20, k = n ? done * w / n : w;
    for (int i = 0; i < w; i++)
        b[i] = i < k ? '#' : '.';
    b[w] = '\0';
    if (tty)
        fprintf(stderr, "\r\033[K[%s] %d/%d %s%s", b, done, n, name, done == n ? "\n" : "");
    else
        fprintf(stderr, "[%s] %d/%d %s\n", b, done, n, name);
    fflush(stderr);
}

/* Kills and reaps the children still running (after an error of the run itself). */
static void stop_all(slot *slots, int n)
{
    for (int i = 0; i < n; i++)
        if (slots[i].pid) {
            kill(slots[i].pid, SIGKILL);
            while (waitpid(slots[i].pid, NULL, 0) < 0 && errno == EINTR)
                ;
            if (slots[i].out >= 0)
                close(slots[i].out);
            if (slots[i].err >= 0)
                close(slots[i].err);
            free(slots[i].text);
            slots[i].pid = 0;
        }
}

/* Runs every object, -j at once; rows[i] is object i's. 0, or -1 when a child cannot start. */
static int run_all(const args *a, char **names, int n, cJSON **rows)
{
    slot slots[MAX_JOBS];
    memset(slots, 0, sizeof slots);
    int next = 0, done = 0;
    bool tty = isatty(fileno(stderr));
    signal(SIGPIPE, SIG_IGN);
    while (done < n) {
        for (int i = 0; i < a->jobs && next < n; i++)
            if (!slots[i].pid) {
                if (start(a, names, next, slots, a->jobs, &slots[i]) != 0) {
                    fprintf(stderr, "hands: eval: cannot start a child process: %s\n", strerror(errno));
                    stop_all(slots, a->jobs);
                    return -1;
                }
                next++;
            }
        struct pollfd fds[2 * MAX_JOBS];
        int who[2 * MAX_JOBS], which[2 * MAX_JOBS], nf = 0;
        double wait = 1.0, t = now_s();
        for (int i = 0; i < a->jobs; i++) {
            slot *s = &slots[i];
            if (!s->pid)
                continue;
            wait = fmin(wait, fmax(0, s->start + a->timeout - t));
            if (s->out >= 0)
                fds[nf] = (struct pollfd){s->out, POLLIN, 0}, who[nf] = i, which[nf++] = 0;
            if (s->err >= 0)
                fds[nf] = (struct pollfd){s->err, POLLIN, 0}, who[nf] = i, which[nf++] = 1;
        }
        int r = poll(fds, (nfds_t)nf, (int)ceil(wait * 1e3));
        if (r < 0 && errno != EINTR) {
            fprintf(stderr, "hands: eval: poll: %s\n", strerror(errno));
            stop_all(slots, a->jobs);
            return -1;
        }
        for (int k = 0; r > 0 && k < nf; k++)
            if (fds[k].revents)
                drain(&slots[who[k]], which[k]);
        t = now_s();
        for (int i = 0; i < a->jobs; i++) {
            slot *s = &slots[i];
            if (!s->pid)
                continue;
            int status = 0;
            bool timed_out = false;
            if (s->out < 0 && s->err < 0) {
                while (waitpid(s->pid, &status, 0) < 0 && errno == EINTR)
                    ;
            } else if (t > s->start + a->timeout) {
                kill(s->pid, SIGKILL);
                while (waitpid(s->pid, &status, 0) < 0 && errno == EINTR)
                    ;
                if (s->out >= 0)
                    close(s->out);
                if (s->err >= 0)
                    close(s->err);
                s->out = s->err = -1;
                timed_out = true;
            } else {
                continue;
            }
            int index = s->index;
            rows[index] = finish(a, names, s, status, timed_out);
            done++;
            bar(a, done, n, names[index], tty);
        }
    }
    return 0;
}

/* ---- the summary ---- */

typedef struct totals {
    int objects, validated, ok, stable, force_closure;
    double mean_q1, worst_q1, worst_penetration, seconds;
    const char *worst_q1_file, *worst_penetration_file;
} totals;

static bool row_bool(const cJSON *row, const char *key)
{
    return cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(row, key));
}

static const char *row_string(const cJSON *row, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(row, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

static double row_number(const cJSON *row, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(row, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static totals sum_up(cJSON **rows, int n)
{
    totals t = {n, 0, 0, 0, 0, 0, INFINITY, -INFINITY, 0, NULL, NULL};
    for (int i = 0; i < n; i++) {
        const cJSON *r = rows[i];
        t.ok += row_bool(r, "ok");
        t.stable += row_bool(r, "stable");
        t.force_closure += row_bool(r, "force_closure");
        t.seconds += row_number(r, "seconds");
        double q1 = row_number(r, "q1"), pen = row_number(r, "max_penetration");
        if (!isfinite(q1))
            continue;
        t.validated++;
        t.mean_q1 += q1;
        if (q1 < t.worst_q1)
            t.worst_q1 = q1, t.worst_q1_file = row_string(r, "file");
        if (pen > t.worst_penetration)
            t.worst_penetration = pen, t.worst_penetration_file = row_string(r, "file");
    }
    t.mean_q1 = t.validated ? t.mean_q1 / t.validated : NAN;
    return t;
}

static cJSON *number_or_null(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static cJSON *totals_json(const totals *t, double wall, int jobs)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "objects", t->objects);
    cJSON_AddNumberToObject(o, "validated", t->validated);
    cJSON_AddNumberToObject(o, "errors", t->objects - t->validated);
    cJSON_AddNumberToObject(o, "ok", t->ok);
    cJSON_AddNumberToObject(o, "stable", t->stable);
    cJSON_AddNumberToObject(o, "force_closure", t->force_closure);
    cJSON_AddNumberToObject(o, "ok_rate", (double)t->ok / t->objects);
    cJSON_AddNumberToObject(o, "stable_rate", (double)t->stable / t->objects);
    cJSON_AddNumberToObject(o, "force_closure_rate", (double)t->force_closure / t->objects);
    cJSON_AddItemToObject(o, "mean_q1", number_or_null(t->mean_q1));
    cJSON_AddItemToObject(o, "worst_q1", number_or_null(t->worst_q1));
    if (t->worst_q1_file)
        cJSON_AddStringToObject(o, "worst_q1_file", t->worst_q1_file);
    else
        cJSON_AddNullToObject(o, "worst_q1_file");
    cJSON_AddItemToObject(o, "worst_penetration", number_or_null(t->worst_penetration));
    if (t->worst_penetration_file)
        cJSON_AddStringToObject(o, "worst_penetration_file", t->worst_penetration_file);
    else
        cJSON_AddNullToObject(o, "worst_penetration_file");
    cJSON_AddNumberToObject(o, "seconds_per_object", t->seconds / t->objects);
    cJSON_AddNumberToObject(o, "wall_seconds", wall);
    cJSON_AddNumberToObject(o, "objects_per_s", wall > 0 ? t->objects / wall : 0);
    cJSON_AddNumberToObject(o, "jobs", jobs);
    return o;
}

static void print_summary(const args *a, cJSON **rows, const totals *t, double wall)
{
    int n = t->objects;
    printf("hands eval %s: %d object%s, %d grasped and validated, %d failed before (-j %d)\n", a->dir, n,
           n == 1 ? "" : "s", t->validated, n - t->validated, a->jobs);
    printf("  stable          %d of %d (%.0f%%)\n", t->stable, n, 100.0 * t->stable / n);
    printf("  force closure   %d of %d (%.0f%%)\n", t->force_closure, n, 100.0 * t->force_closure / n);
    if (t->validated) {
        printf("  Q1              mean %.4f, worst %.4f (%s)\n", t->mean_q1, t->worst_q1, t->worst_q1_file);
        printf("  penetration     worst %.2f mm (%s)\n", 1e3 * t->worst_penetration, t->worst_penetration_file);
    }
    printf("  time            %.2f s per object, %.2f s in all (%.2f objects/s)\n", t->seconds / n, wall,
           wall > 0 ? n / wall : 0);
    if (t->ok == n) {
        printf("no failures: every object stable, force closure, penetration <= %.1f mm\n", 1e3 * CLI_PENETRATION_LIMIT);
        return;
    }
    printf("failures (%d):\n", n - t->ok);
    for (int i = 0; i < n; i++)
        if (!row_bool(rows[i], "ok"))
            printf("  %s: %s\n", row_string(rows[i], "file"), row_string(rows[i], "reason"));
}

static int write_json(const args *a, cJSON **rows, int n, const totals *t, double wall)
{
    cJSON *o = cJSON_CreateObject(), *opts = cJSON_CreateObject(), *arr = cJSON_CreateArray();
    cJSON_AddStringToObject(o, "schema", "hands.eval");
    cJSON_AddNumberToObject(o, "version", 1);
    cJSON_AddStringToObject(o, "dir", a->dir);
    cJSON_AddStringToObject(opts, "units", hands_length_unit_name(a->object.units));
    cJSON_AddStringToObject(opts, "up", a->object.y_up ? "y" : "z");
    cJSON_AddNumberToObject(opts, "scale", a->object.scale);
    cJSON_AddItemToObject(opts, "fit_size", a->fit_size > 0 ? cJSON_CreateNumber(a->fit_size) : cJSON_CreateNull());
    cJSON_AddItemToObject(opts, "goal", a->goal ? cJSON_CreateString(a->goal) : cJSON_CreateNull());
    cJSON_AddNumberToObject(opts, "jobs", a->jobs);
    cJSON_AddNumberToObject(opts, "timeout", a->timeout);
    cJSON_AddNumberToObject(opts, "penetration_limit", CLI_PENETRATION_LIMIT);
    cJSON_AddItemToObject(o, "options", opts);
    for (int i = 0; i < n; i++)
        cJSON_AddItemReferenceToArray(arr, rows[i]);
    cJSON_AddItemToObject(o, "rows", arr);
    cJSON_AddItemToObject(o, "totals", totals_json(t, wall, a->jobs));
    if (!strcmp(a->json, "-")) {
        cli_print_json(o);
        return CLI_EXIT_OK;
    }
    char *text = cJSON_PrintUnformatted(o);
    cJSON_Delete(o);
    hands_error err;
    hands_error_clear(&err);
    hands_status st = text ? hands_file_write_atomic(a->json, text, strlen(text), &err) : HANDS_ERR_NO_MEMORY;
    free(text);
    if (st != HANDS_OK) {
        fprintf(stderr, "hands: --json %s: %s\n", a->json, err.message[0] ? err.message : "no memory");
        return CLI_EXIT_FAIL;
    }
    if (!a->quiet)
        fprintf(stderr, "  wrote %s\n", a->json);
    return CLI_EXIT_OK;
}

int cli_cmd_eval(int argc, char **argv)
{
    static args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    char **names = NULL;
    errno = 0;
    int n = list_meshes(a.dir, &names);
    if (n < 0) {
        fprintf(stderr, "hands: %s: cannot read the folder: %s\n", a.dir, strerror(errno));
        return CLI_EXIT_FAIL;
    }
    if (n == 0) {
        fprintf(stderr, "hands: %s: no mesh file in the folder (.obj, .stl, .ply, .off, .glb, ...)\n", a.dir);
        free(names);
        return CLI_EXIT_FAIL;
    }
    cJSON **rows = calloc((size_t)n, sizeof *rows);
    double t0 = now_s();
    rc = rows && run_all(&a, names, n, rows) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    double wall = now_s() - t0;
    if (rc == CLI_EXIT_OK) {
        totals t = sum_up(rows, n);
        if (!a.json || strcmp(a.json, "-"))
            print_summary(&a, rows, &t, wall);
        if (a.json)
            rc = write_json(&a, rows, n, &t, wall);
    }
    for (int i = 0; i < n; i++) {
        cJSON_Delete(rows ? rows[i] : NULL);
        free(names[i]);
    }
    free(rows);
    free(names);
    return rc;
}
