/* hands posture: system postures, the posture library, and group control (paper section 3). */
#include <stdio.h>
#include <string.h>

#include "posture_cli.h"
#include "rig_cli.h"

static const char *const USAGE =
    "hands posture [--library FILE] [--hand-length L] [--hand-breadth B] [--side left|right] [--preset P]"
    " [--model FILE] [--json] COMMAND\n"
    "  list | show NAME | pinch TI|TM|TR|TL | spreads\n"
    "  save NAME (--from POSTURE | --angles q1 .. q21) [--overwrite] [--description TEXT]\n"
    "  delete NAME | rename OLD NEW [--overwrite]\n"
    "  close|open|spread --group LETTERS --amount A [--from POSTURE] [--save NAME]\n"
    "  paste POSTURE --group LETTERS [--from POSTURE] [--save NAME]\n"
    "  export NAME -o FILE.glb|FILE.bvh [--from POSTURE] [--duration S] [--fps N] [--from-rig RIG]\n"
    "    (an animation from --from (rest) to NAME, the arm at rest: glTF with the WebXR hand's skin\n"
    "    when the model is the rig's (--from-rig data/generic-hand/right.glb), else its own joints)\n"
    "  import FILE [--name NAME] [--fit-size]   (a glTF .glb/.gltf rig with WebXR hand joint names, or\n"
    "    a joint list as 'show --json' writes it: fits the angles, --fit-size the hand's size too,\n"
    "    reports the residual of every joint (m); --name saves the posture)\n"
    "  angles: thumb q1..q5, then index, middle, ring, little q1..q4 (rad); groups from TIMRL;\n"
    "  amounts in [-1, 1]: close 0 rest .. 1 fist, open 0 rest .. 1 flat (negative: the other way),\n"
    "  spread 1 fans the group out, -1 draws it in (rules in include/hands/pose.h)";

/* ---- arguments ---------------------------------------------------------------------------- */

static int take_value(int argc, char **argv, int *i, const char **out)
{
    const char *o = argv[*i];
    if (!(*out = cli_take_string(argc, argv, i)))
        return cli_usage_text(USAGE, "%s needs a value", o);
    return 0;
}

static int parse_option(int argc, char **argv, int *i, posture_args *a)
{
    const char *o = argv[*i];
    if (!strcmp(o, "--library"))
        return take_value(argc, argv, i, &a->library);
    if (!strcmp(o, "--from"))
        return take_value(argc, argv, i, &a->from);
    if (!strcmp(o, "--save"))
        return take_value(argc, argv, i, &a->save);
    if (!strcmp(o, "--description"))
        return take_value(argc, argv, i, &a->description);
    if (!strcmp(o, "--group"))
        return take_value(argc, argv, i, &a->group);
    if (!strcmp(o, "--name"))
        return take_value(argc, argv, i, &a->name);
    if (!strcmp(o, "--from-rig"))
        return take_value(argc, argv, i, &a->rig);
    int x = posture_export_option(argc, argv, i, a, USAGE);
    if (x)
        return x == 1 ? 0 : x;
    if (!strcmp(o, "--fit-size")) {
        a->fit_size = 1;
        return 0;
    }
    if (!strcmp(o, "--overwrite")) {
        a->overwrite = 1;
        return 0;
    }
    if (!strcmp(o, "--amount")) {
        if (cli_take_doubles(argc, argv, i, 1, &a->amount) != 0)
            return cli_usage_text(USAGE, "--amount needs a number");
        a->has_amount = 1;
        return 0;
    }
    if (!strcmp(o, "--angles")) {
        double v[HANDS_HAND_DOF + 1];
        int n = cli_take_some_doubles(argc, argv, i, HANDS_HAND_DOF + 1, v);
        if (n != HANDS_HAND_DOF)
            return cli_usage_text(USAGE, "--angles takes %d angles (thumb q1..q5, then index .. little q1..q4), got %d%s",
                             HANDS_HAND_DOF, n, n > HANDS_HAND_DOF ? " or more" : "");
        memcpy(a->angles, v, sizeof a->angles);
        a->has_angles = 1;
        return 0;
    }
    return cli_usage_text(USAGE, "unknown option '%s'", o);
}

/* 0 to go on, -1 after --help, else an exit code. Options may come before or after the words. */
static int parse(int argc, char **argv, posture_args *a)
{
    memset(a, 0, sizeof *a);
    hand_cli_init(&a->hand);
    for (int i = 1; i < argc; i++) {
        int r = hand_cli_option(&a->hand, argc, argv, &i, USAGE);
        if (r < 0)
            return CLI_EXIT_USAGE;
        if (r > 0)
            continue;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: %s\n", USAGE);
            return -1;
        }
        if (!strncmp(argv[i], "--", 2) || !strcmp(argv[i], "-o")) {
            int rc = parse_option(argc, argv, &i, a);
            if (rc)
                return rc;
            continue;
        }
        if (a->nwords == POSTURE_MAX_WORDS)
            return cli_usage_text(USAGE, "unexpected argument '%s'", argv[i]);
        a->words[a->nwords++] = argv[i];
    }
    if (a->nwords == 0)
        return cli_usage_text(USAGE, "a command is required (list, show, save, delete, rename, close, open, spread,"
                                " paste, pinch, spreads, import, export)");
    if (a->rig && (a->hand.model_path || a->hand.size_given))
        return cli_usage_text(USAGE, "--from-rig takes its sizes from the rig: no --model, --hand-length or --hand-breadth");
    return 0;
}

/* The number of words (command included) a command takes, or -1 for an unknown command. */
static int words_of(const char *cmd)
{
    static const struct { const char *name; int words; } table[] = {
        {"list", 1}, {"spreads", 1}, {"show", 2}, {"pinch", 2}, {"save", 2}, {"delete", 2},
        {"rename", 3}, {"close", 1}, {"open", 1}, {"spread", 1}, {"paste", 2},
        {"import", 2}, {"export", 2}};
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (!strcmp(cmd, table[i].name))
            return table[i].words;
    return -1;
}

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

int posture_check_new_name(const char *name)
{
    hands_error err;
    if (hands_posture_name_check(name, &err) != HANDS_OK)
        return cli_usage_text(USAGE, "'%s': %s", name, err.message);
    if (hands_posture_name_reserved(name))
        return cli_usage_text(USAGE, "'%s' is reserved for the system postures (rest, fist, flat, pinch-*)", name);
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
        return cli_usage_text(USAGE, "pinch takes TI, TM, TR or TL, not '%s'", pair);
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
        return cli_usage_text(USAGE, "save needs exactly one of --from POSTURE and --angles q1 .. q21");
    int rc = posture_check_new_name(name);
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
        return cli_usage_text(USAGE, "'%s' is a system posture; it cannot be deleted", name);
    return edit_library(c, name, NULL);
}

static int cmd_rename(const posture_ctx *c, const char *old_name, const char *new_name)
{
    if (hands_system_posture_from_name(old_name, NULL))
        return cli_usage_text(USAGE, "'%s' is a system posture; it cannot be renamed", old_name);
    int rc = posture_check_new_name(new_name);
    return rc ? rc : edit_library(c, old_name, new_name);
}

/* close, open, spread, paste: start from --from (rest), change the group, print, maybe save. */
static int cmd_control(const posture_ctx *c, const char *cmd, const char *source)
{
    const posture_args *a = c->a;
    unsigned group;
    hands_error err;
    if (!a->group)
        return cli_usage_text(USAGE, "%s needs --group LETTERS (from TIMRL)", cmd);
    if (hands_group_parse(a->group, &group, &err) != HANDS_OK)
        return cli_usage_text(USAGE, "--group: %s", err.message);
    int paste = !strcmp(cmd, "paste"), spread = !strcmp(cmd, "spread");
    if (!paste && !a->has_amount)
        return cli_usage_text(USAGE, "%s needs --amount A", cmd);
    if (!paste && !(a->amount >= -1 && a->amount <= 1))
        return cli_usage_text(USAGE, "--amount %g is outside [-1, 1]", a->amount);
    if (a->save) {
        int rc = posture_check_new_name(a->save);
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
    const posture_args *a = c->a;
    const char *cmd = a->words[0];
    int want = words_of(cmd);
    if (want < 0)
        return cli_usage_text(USAGE, "unknown command '%s'", cmd);
    if (a->nwords != want)
        return cli_usage_text(USAGE, "%s takes %d argument%s, got %d", cmd, want - 1, want == 2 ? "" : "s", a->nwords - 1);
    if (!strcmp(cmd, "list"))
        return cmd_list(c);
    if (!strcmp(cmd, "spreads"))
        return cmd_spreads(c);
    if (!strcmp(cmd, "show"))
        return cmd_show(c, a->words[1]);
    if (!strcmp(cmd, "pinch"))
        return cmd_pinch(c, a->words[1]);
    if (!strcmp(cmd, "save"))
        return cmd_save(c, a->words[1]);
    if (!strcmp(cmd, "delete"))
        return cmd_delete(c, a->words[1]);
    if (!strcmp(cmd, "rename"))
        return cmd_rename(c, a->words[1], a->words[2]);
    if (!strcmp(cmd, "import"))
        return posture_cmd_import(c, a->words[1]);
    if (!strcmp(cmd, "export"))
        return posture_cmd_export(c, a->words[1]);
    return cmd_control(c, cmd, a->words[1]);
}

int cli_cmd_posture(int argc, char **argv)
{
    posture_args a;
    int rc = parse(argc, argv, &a);
    if (rc != 0)
        return rc < 0 ? CLI_EXIT_OK : rc;
    if (words_of(a.words[0]) < 0)
        return cli_usage_text(USAGE, "unknown command '%s'", a.words[0]);
    posture_ctx c;
    memset(&c, 0, sizeof c);
    c.a = &a;
    hands_error err;
    if (a.library) {
        snprintf(c.library, sizeof c.library, "%s", a.library);
    } else if (hands_posture_library_default_path(c.library, sizeof c.library, &err) != HANDS_OK) {
        return cli_fail(&err);
    }
    c.model = a.rig ? rig_cli_model(a.rig, &a.hand, &rc) : hand_cli_model(&a.hand, USAGE, &rc);
    if (!c.model)
        return rc;
    posture_system sys = {0};
    c.sys = &sys;
    rc = run(&c);
    hands_hand_model_destroy(c.model);
    return rc;
}
