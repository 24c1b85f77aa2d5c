/* hands posture: system postures, the posture library, and group control (paper section 3). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "posture_cli.h"
#include "rig_cli.h"

static const char *const NOTES =
    "Angles: thumb q1..q5, then index, middle, ring, little q1..q4 (rad); groups from TIMRL.\n"
    "Amounts in [-1, 1]: close 0 rest .. 1 fist, open 0 rest .. 1 flat (negative: the other way),\n"
    "spread 1 fans the group out, -1 draws it in (rules in include/hands/pose.h).\n"
    "export writes glTF with the WebXR hand's skin when the model is the rig's\n"
    "(--from-rig data/generic-hand/right.glb), else with the model's own joints.\n"
    "import reads a glTF .glb/.gltf rig with WebXR hand joint names, or a joint list as\n"
    "'show --json' writes it.";

/* The table's order is the enum's, which run() dispatches on. */
enum { LIST, SHOW, SAVE, DELETE, RENAME, CLOSE, OPEN, SPREAD, PASTE, PINCH, SPREADS, IMPORT, EXPORT };
#define OPTIONS(...) ((const char *const[]){__VA_ARGS__, NULL})
static const cli_subcommand subcommands[] = {
    {"list", NULL, 0, NULL, "the system postures and the library's"},
    {"show", "NAME", 1, NULL, "a posture's angles and tips (--json: the 26 WebXR / OpenXR joint poses too)"},
    {"save", "NAME", 1, OPTIONS("--from", "--angles", "--overwrite", "--description"),
     "store a posture (exactly one of --from and --angles) in the library"},
    {"delete", "NAME", 1, NULL, "remove a posture from the library"},
    {"rename", "OLD NEW", 2, OPTIONS("--overwrite"), "rename a posture of the library"},
    {"close", NULL, 0, OPTIONS("--group", "--amount", "--from", "--save"), "close the group's fingers"},
    {"open", NULL, 0, OPTIONS("--group", "--amount", "--from", "--save"), "open the group's fingers"},
    {"spread", NULL, 0, OPTIONS("--group", "--amount", "--from", "--save"), "fan the group's fingers out"},
    {"paste", "POSTURE", 1, OPTIONS("--group", "--from", "--save"), "the group's angles from POSTURE"},
    {"pinch", "TI|TM|TR|TL", 1, NULL, "a relaxed pinch, with its tip gap"},
    {"spreads", NULL, 0, NULL, "the maximum spread of each thumb-finger pair"},
    {"import", "FILE", 1, OPTIONS("--name", "--fit-size"),
     "a hand pose from a rig, fitted: the angles and the residual of every joint (m)"},
    {"export", "NAME", 1, OPTIONS("--output", "--from", "--duration", "--fps"),
     "an animation from --from (rest) to NAME, the arm at rest, as .glb or .bvh"},
    {NULL}};

/* ---- library helpers ---------------------------------------------------------------------- */

/* A library opened read-only; NULL after printing the error. */
static hands_posture_library *open_read(const posture_ctx *c, int *rc)
{
    hands_posture_library *lib = NULL;
    hands_error err;
    if (hands_posture_library_open(c->library, false, &lib, &err) != HANDS_OK) {
        *rc = cli_fail(&err);
        return NULL;
    }
    return lib;
}

/* Looks a posture up: system names first (no library needed), then the library. */
static int resolve(const posture_ctx *c, const char *name, posture_view *v, char *desc, size_t desc_cap)
{
    memset(v, 0, sizeof *v);
    v->name = name;
    hands_system_posture p;
    if (hands_system_posture_from_name(name, &p)) {
        int rc = 0;
        const hands_system_postures *sys = posture_system_get(c, &rc);
        if (!sys)
            return rc;
        memcpy(v->angles, sys->posture[p].q, sizeof v->angles);
        v->kind = "system";
        return 0;
    }
    int rc = 0;
    hands_posture_library *lib = open_read(c, &rc);
    if (!lib)
        return rc;
    const hands_posture *u = hands_posture_library_find(lib, name);
    if (u) {
        memcpy(v->angles, u->angles, sizeof v->angles);
        snprintf(desc, desc_cap, "%s", u->description);
        v->description = desc;
        v->kind = "user";
    }
    hands_posture_library_close(lib);
    if (!u) {
        fprintf(stderr, "hands: no posture named '%s'\n", name);
        return CLI_EXIT_FAIL;
    }
    return 0;
}

int posture_resolve(const posture_ctx *c, const char *name, posture_view *v, char *desc, size_t desc_cap)
{
    return resolve(c, name, v, desc, desc_cap);
}

int posture_check_new_name(const posture_ctx *c, const char *name)
{
    hands_error err;
    if (hands_posture_name_check(name, &err) != HANDS_OK)
        return cli_usage(c->a->cmd, "'%s': %s", name, err.message);
    if (hands_posture_name_reserved(name))
        return cli_usage(c->a->cmd, "'%s' is reserved for the system postures (rest, fist, flat, pinch-*)", name);
    return 0;
}

int posture_store(const posture_ctx *c, const char *name, const double *angles)
{
    hands_posture p;
    memset(&p, 0, sizeof p);
    snprintf(p.name, sizeof p.name, "%s", name);
    if (c->a->description)
        snprintf(p.description, sizeof p.description, "%s", c->a->description);
    memcpy(p.angles, angles, sizeof p.angles);
    hands_posture_library *lib = NULL;
    hands_error err;
    hands_status st = hands_posture_library_open(c->library, true, &lib, &err);
    if (st == HANDS_OK)
        st = hands_posture_library_put(lib, &p, c->a->overwrite != 0, &err);
    if (st == HANDS_OK)
        st = hands_posture_library_commit(lib, &err);
    hands_posture_library_close(lib);
    return st == HANDS_OK ? 0 : cli_fail(&err);
}

/* ---- the commands ------------------------------------------------------------------------- */

static int cmd_show(const posture_ctx *c, const char *name)
{
    posture_view v;
    char desc[HANDS_POSTURE_TEXT_MAX];
    int rc = resolve(c, name, &v, desc, sizeof desc);
    if (rc == 0)
        posture_print(c, &v, NULL);
    return rc;
}

static int cmd_pinch(const posture_ctx *c, const char *pair)
{
    char name[16];
    unsigned g, fingers;
    if (hands_group_parse(pair, &g, NULL) != HANDS_OK || !(g & HANDS_FINGER_BIT_THUMB) ||
        (fingers = g & ~HANDS_FINGER_BIT_THUMB) == 0 || (fingers & (fingers - 1)) != 0)
        return cli_usage(c->a->cmd, "pinch takes TI, TM, TR or TL, not '%s'", pair);
    char letters[8];
    snprintf(name, sizeof name, "pinch-%s", hands_group_format(g, letters));
    return cmd_show(c, name);
}

static int cmd_list(const posture_ctx *c)
{
    int rc = 0;
    hands_posture_library *lib = open_read(c, &rc);
    if (!lib)
        return rc;
    int n = hands_posture_library_count(lib);
    if (c->a->hand.json) {
        cJSON *o = cJSON_CreateObject(), *arr = cJSON_AddArrayToObject(o, "postures");
        for (int i = 0; i < HANDS_SYSTEM_POSTURE_COUNT; i++) {
            cJSON *e = cJSON_CreateObject();
            cJSON_AddStringToObject(e, "name", hands_system_posture_name((hands_system_posture)i));
            cJSON_AddStringToObject(e, "kind", "system");
            cJSON_AddItemToArray(arr, e);
        }
        for (int i = 0; i < n; i++) {
            const hands_posture *p = hands_posture_library_at(lib, i);
            cJSON *e = cJSON_CreateObject();
            cJSON_AddStringToObject(e, "name", p->name);
            cJSON_AddStringToObject(e, "kind", "user");
            if (p->description[0])
                cJSON_AddStringToObject(e, "description", p->description);
            cJSON_AddItemToArray(arr, e);
        }
        cJSON_AddStringToObject(o, "library", c->library);
        cli_print_json(o);
    } else {
        for (int i = 0; i < HANDS_SYSTEM_POSTURE_COUNT; i++)
            printf("%-24s system\n", hands_system_posture_name((hands_system_posture)i));
        for (int i = 0; i < n; i++) {
            const hands_posture *p = hands_posture_library_at(lib, i);
            printf("%-24s user%s%s\n", p->name, p->description[0] ? "    " : "", p->description);
        }
        printf("(library: %s)\n", c->library);
    }
    hands_posture_library_close(lib);
    return 0;
}

static int cmd_spreads(const posture_ctx *c)
{
    double s[HANDS_FINGER_COUNT];
    double hand = hands_hand_spreads(c->model, s);
    if (c->a->hand.json) {
        cJSON *o = cJSON_CreateObject(), *m = cJSON_AddObjectToObject(o, "max_spread");
        for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++) {
            char key[8];
            snprintf(key, sizeof key, "T%c", "TIMRL"[f]);
            cJSON_AddNumberToObject(m, key, s[f]);
        }
        cJSON_AddNumberToObject(o, "hand_max_spread", hand);
        cli_print_json(o);
        return 0;
    }
    for (int f = HANDS_INDEX; f < HANDS_FINGER_COUNT; f++)
        printf("thumb-%-6s max spread %.4f m\n", hands_finger_name((hands_finger)f), s[f]);
    printf("hand         max spread %.4f m\n", hand);
    return 0;
}

static int cmd_save(const posture_ctx *c, const char *name)
{
    const posture_args *a = c->a;
    if (!!a->from == !!a->has_angles)
        return cli_usage(c->a->cmd, "save needs exactly one of --from POSTURE and --angles q1 .. q21");
    int rc = posture_check_new_name(c, name);
    if (rc)
        return rc;
    posture_view v;
    char desc[HANDS_POSTURE_TEXT_MAX];
    if (a->from) {
        if ((rc = resolve(c, a->from, &v, desc, sizeof desc)) != 0)
            return rc;
    } else {
        /* typed angles are stored as the model applies them: clamped, couplings set */
        hands_hand_state s;
        hands_hand_state_rest(c->model, &s);
        hands_pose_paste(c->model, a->angles, HANDS_GROUP_ALL, &s, NULL);
        memset(&v, 0, sizeof v);
        memcpy(v.angles, s.q, sizeof v.angles);
    }
    if ((rc = posture_store(c, name, v.angles)) != 0)
        return rc;
    posture_view saved = {name, "user", a->description, {0}};
    memcpy(saved.angles, v.angles, sizeof saved.angles);
    posture_print(c, &saved, NULL);
    return 0;
}

static int edit_library(const posture_ctx *c, const char *name, const char *new_name)
{
    hands_posture_library *lib = NULL;
    hands_error err;
    hands_status st = hands_posture_library_open(c->library, true, &lib, &err);
    if (st == HANDS_OK)
        st = new_name ? hands_posture_library_rename(lib, name, new_name, c->a->overwrite != 0, &err)
                      : hands_posture_library_delete(lib, name, &err);
    if (st == HANDS_OK)
        st = hands_posture_library_commit(lib, &err);
    hands_posture_library_close(lib);
    if (st != HANDS_OK)
        return cli_fail(&err);
    if (c->a->hand.json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, new_name ? "renamed" : "deleted", name);
        if (new_name)
            cJSON_AddStringToObject(o, "name", new_name);
        cli_print_json(o);
    } else if (new_name) {
        printf("renamed '%s' to '%s'\n", name, new_name);
    } else {
        printf("deleted '%s'\n", name);
    }
    return 0;
}

static int cmd_delete(const posture_ctx *c, const char *name)
{
    if (hands_system_posture_from_name(name, NULL))
        return cli_usage(c->a->cmd, "'%s' is a system posture; it cannot be deleted", name);
    return edit_library(c, name, NULL);
}

static int cmd_rename(const posture_ctx *c, const char *old_name, const char *new_name)
{
    if (hands_system_posture_from_name(old_name, NULL))
        return cli_usage(c->a->cmd, "'%s' is a system posture; it cannot be renamed", old_name);
    int rc = posture_check_new_name(c, new_name);
    return rc ? rc : edit_library(c, old_name, new_name);
}

/* close, open, spread, paste: start from --from (rest), change the group, print, maybe save. */
static int cmd_control(const posture_ctx *c, const char *cmd, const char *source)
{
    const posture_args *a = c->a;
    unsigned group;
    hands_error err;
    if (!a->group)
        return cli_usage(c->a->cmd, "%s needs --group LETTERS (from TIMRL)", cmd);
    if (hands_group_parse(a->group, &group, &err) != HANDS_OK)
        return cli_usage(c->a->cmd, "--group: %s", err.message);
    int paste = !strcmp(cmd, "paste"), spread = !strcmp(cmd, "spread");
    if (!paste && !a->has_amount)
        return cli_usage(c->a->cmd, "%s needs --amount A", cmd);
    if (a->save) {
        int rc = posture_check_new_name(c, a->save);
        if (rc)
            return rc;
    }
    posture_view base, src;
    char desc[HANDS_POSTURE_TEXT_MAX];
    int rc = resolve(c, a->from ? a->from : "rest", &base, desc, sizeof desc);
    if (rc == 0 && paste)
        rc = resolve(c, source, &src, desc, sizeof desc);
    if (rc)
        return rc;
    hands_hand_state s;
    hands_hand_state_rest(c->model, &s);
    hands_status st = hands_pose_paste(c->model, base.angles, HANDS_GROUP_ALL, &s, &err);
    if (st == HANDS_OK && paste)
        st = hands_pose_paste(c->model, src.angles, group, &s, &err);
    else if (st == HANDS_OK && spread)
        st = hands_pose_spread(c->model, group, a->amount, &s, &err);
    else if (st == HANDS_OK) {
        const hands_system_postures *sys = posture_system_get(c, &rc);
        if (!sys)
            return rc;
        st = hands_pose_close(c->model, sys, group, !strcmp(cmd, "open") ? -a->amount : a->amount, &s, &err);
    }
    if (st != HANDS_OK)
        return cli_fail(&err);
    if (a->save && (rc = posture_store(c, a->save, s.q)) != 0)
        return rc;
    posture_view out = {a->save, a->save ? "user" : NULL, a->save ? a->description : NULL, {0}};
    memcpy(out.angles, s.q, sizeof out.angles);
    char letters[8];
    cJSON *extra = cJSON_CreateObject();
    cJSON_AddStringToObject(extra, "operation", cmd);
    cJSON_AddStringToObject(extra, "group", hands_group_format(group, letters));
    if (paste)
        cJSON_AddStringToObject(extra, "source", source);
    else
        cJSON_AddNumberToObject(extra, "amount", a->amount);
    cJSON_AddStringToObject(extra, "from", a->from ? a->from : "rest");
    posture_print(c, &out, extra);
    return 0;
}

static int run(posture_ctx *c)
{
    const char *const *w = c->a->words;
    switch (c->a->command) {
    case LIST: return cmd_list(c);
    case SPREADS: return cmd_spreads(c);
    case SHOW: return cmd_show(c, w[1]);
    case PINCH: return cmd_pinch(c, w[1]);
    case SAVE: return cmd_save(c, w[1]);
    case DELETE: return cmd_delete(c, w[1]);
    case RENAME: return cmd_rename(c, w[1], w[2]);
    case IMPORT: return posture_cmd_import(c, w[1]);
    case EXPORT: return posture_cmd_export(c, w[1]);
    default: return cmd_control(c, w[0], w[1]);
    }
}

int cli_cmd_posture(int argc, char **argv)
{
    posture_args a;
    memset(&a, 0, sizeof a);
    hand_cli_init(&a.hand);
    cli_group hand = hand_cli_options(&a.hand);
    const cli_option options[] = {
        {"--library FILE", CLI_STRING, CLI_DEST(a.library), "the library (default $XDG_DATA_HOME/hands/postures.json)"},
        {.kind = CLI_GROUP, .group = hand.options},
        {"--from-rig RIG", CLI_STRING, CLI_DEST(a.rig), "the hand model built from a rig"},
        CLI_JSON_OPTION(a.hand.json),
        {"--from POSTURE", CLI_STRING, CLI_DEST(a.from), "the posture to start from (default rest)"},
        {"--angles Q1 .. Q21", CLI_DOUBLES, CLI_DEST(a.angles), "a posture's 21 angles (rad)", .seen = &a.has_angles},
        {"--overwrite", CLI_FLAG, CLI_DEST(a.overwrite), "replace a posture of the same name"},
        {"--description TEXT", CLI_STRING, CLI_DEST(a.description), "stored with the posture"},
        {"--group LETTERS", CLI_STRING, CLI_DEST(a.group), "the fingers, from TIMRL"},
        {"--amount A", CLI_DOUBLE, CLI_DEST(a.amount), "how far", .min = -1, .max = 1, .seen = &a.has_amount},
        {"--save NAME", CLI_STRING, CLI_DEST(a.save), "store the result under NAME"},
        {"--name NAME", CLI_STRING, CLI_DEST(a.name), "store the imported posture under NAME"},
        {"--fit-size", CLI_FLAG, CLI_DEST(a.fit_size), "fit the default hand's length and breadth too"},
        {"--output FILE.glb|FILE.bvh", CLI_STRING, CLI_DEST(a.output), "the animation's file", .alias = "-o"},
        {"--duration S", CLI_DOUBLE, CLI_DEST(a.duration), "the animation's length (s; default 1)", CLI_POSITIVE},
        {"--fps N", CLI_DOUBLE, CLI_DEST(a.fps), "its frames per second (default 30)", CLI_POSITIVE},
        {NULL}};
    const cli_command cmd = {"posture", "COMMAND", cli_about("posture"), NOTES, options, .words = a.words,
                             .max_words = POSTURE_MAX_WORDS, .word_count = &a.nwords, .subcommands = subcommands,
                             .subcommand = &a.command};
    a.cmd = &cmd;
    int rc = cli_parse(&cmd, argc, argv);
    if (rc >= 0)
        return rc;
    if (a.rig && (a.hand.model_path || a.hand.size_given))
        return cli_usage(&cmd, "--from-rig takes its sizes from the rig: no --model, --hand-length or --hand-breadth");
    posture_ctx c;
    memset(&c, 0, sizeof c);
    c.a = &a;
    hands_error err;
    if (a.library) {
        snprintf(c.library, sizeof c.library, "%s", a.library);
    } else if (hands_posture_library_default_path(c.library, sizeof c.library, &err) != HANDS_OK) {
        return cli_fail(&err);
    }
    c.model = a.rig ? rig_cli_model(a.rig, &a.hand, &rc) : hand_cli_model(&a.hand, &cmd, &rc);
    if (!c.model)
        return rc;
    posture_system sys = {0};
    c.sys = &sys;
    rc = run(&c);
    hands_hand_model_destroy(c.model);
    return rc;
}
