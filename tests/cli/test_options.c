/* The option tables of the hands commands (cli/options.c): each kind of option, ranges, enums,
 * missing values, unknown options, repeated options, positional words, subcommands and the help
 * printed from the table. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"

/* What one parse did: its exit code (-1: go on) and what it printed. */
typedef struct result {
    int rc;
    char out[8192], err[4096];
} result;

static void slurp(FILE *f, char *buf, size_t cap)
{
    rewind(f);
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = '\0';
    fclose(f);
}

/* Parses line (words separated by single spaces) as `hands test LINE`. */
static result parse_line(cli_command *cmd, const char *line)
{
    static result r;
    static char copy[1024];
    char *argv[64] = {"test"};
    int argc = 1;
    snprintf(copy, sizeof copy, "%s", line);
    for (char *w = strtok(copy, " "); w && argc < 64; w = strtok(NULL, " "))
        argv[argc++] = w;
    cmd->out = tmpfile();
    cmd->err = tmpfile();
    assert_non_null(cmd->out);
    assert_non_null(cmd->err);
    r.rc = cli_parse(cmd, argc, argv);
    slurp(cmd->out, r.out, sizeof r.out);
    slurp(cmd->err, r.err, sizeof r.err);
    cmd->out = cmd->err = NULL;
    return r;
}

#define assert_contains(haystack, needle)                                                                         \
    do {                                                                                                           \
        if (!strstr((haystack), (needle)))                                                                         \
            fail_msg("'%s' not in:\n%s", (needle), (haystack));                                                    \
    } while (0)

/* One table with every kind, as a command would write it. */
typedef struct values {
    bool json, json_seen, target_seen;
    double scale, amount, target[3], angles[5];
    int grid, side, nangles, ntags, half, frame;
    bool y_up;
    const char *model, *tags[2];
    const char *words[2];
    int nwords;
} values;

static const char *const side_names[] = {"left", "right", NULL};
static const int side_values[] = {7, 9};
static const char *const up_names[] = {"y", "z", NULL};
static const char *const last_names[] = {"last", NULL};
static const int last_values[] = {1000};
static const int up_values[] = {1, 0};

/* "half" takes an even number and stores half of it; says why it refuses an odd one. */
static int parse_half(const char *v, void *dest, char *why, size_t cap)
{
    int n = atoi(v);
    if (n % 2) {
        snprintf(why, cap, "%d is odd", n);
        return -1;
    }
    *(int *)dest = n / 2;
    return 0;
}

typedef struct fixture {
    values v;
    cli_option group[3];
    cli_option table[16];
    cli_command cmd;
} fixture;

static fixture *make(void)
{
    static fixture f;
    memset(&f, 0, sizeof f);
    values *v = &f.v;
    v->scale = 1;
    const cli_option group[] = {
        {"--up", CLI_ENUM, CLI_DEST(v->y_up), "the up axis", .names = up_names, .values = up_values},
        {"--scale S", CLI_DOUBLE, CLI_DEST(v->scale), "a scale factor", .min = 0, .max = INFINITY, .exclusive = true},
        {NULL}};
    memcpy(f.group, group, sizeof group);
    const cli_option table[] = {
        {"--json", CLI_FLAG, CLI_DEST(v->json), "print JSON", .seen = &v->json_seen},
        {"--amount A", CLI_DOUBLE, CLI_DEST(v->amount), "how far", .min = -1, .max = 1},
        {"--grid N", CLI_INT, CLI_DEST(v->grid), "cells", .min = 8, .max = 512},
        {"--frame N|last", CLI_INT, CLI_DEST(v->frame), "a frame", CLI_AT_LEAST(0), .names = last_names,
         .values = last_values},
        {"--model FILE", CLI_STRING, CLI_DEST(v->model), "a model file", .alias = "-m"},
        {"--side", CLI_ENUM, CLI_DEST(v->side), "which hand", .names = side_names, .values = side_values},
        {"--target X Y Z", CLI_DOUBLES, CLI_DEST(v->target), "where to", .required = true, .seen = &v->target_seen},
        {"--angles Q ..", CLI_SOME_DOUBLES, CLI_DEST(v->angles), "1 to 5 angles", .counter = &v->nangles},
        {"--tag T", CLI_STRINGS, CLI_DEST(v->tags), "a tag, repeated", .counter = &v->ntags},
        {"--half EVEN", CLI_CALL, CLI_DEST(v->half), "halved", .parse = parse_half, .takes = "an even number"},
        {.kind = CLI_GROUP, .group = f.group},
        {NULL}};
    memcpy(f.table, table, sizeof table);
    f.cmd = (cli_command){"test", "FILE", "tests the parser", "Some notes.", f.table, .words = v->words,
                          .max_words = 1, .word_count = &v->nwords};
    return &f;
}

/* The line is bad usage (exit 2) and stderr says `message`; the result for more checks. */
static result refused(fixture *f, const char *line, const char *message)
{
    result r = parse_line(&f->cmd, line);
    assert_int_equal(r.rc, CLI_EXIT_USAGE);
    assert_contains(r.err, message);
    return r;
}

static void test_every_kind_takes_its_value(void **state)
{
    (void)state;
    fixture *f = make();
    result r = parse_line(&f->cmd, "in.obj --json --amount -0.5 --grid 64 -m a.json --side right --target 1 -2 3.5 "
                                   "--angles 0.1 0.2 --tag a --tag b --half 8 --up y --scale 0.01");
    assert_int_equal(r.rc, -1);
    assert_string_equal(r.err, "");
    const values *v = &f->v;
    assert_true(v->json && v->json_seen && v->target_seen);
    assert_near(v->amount, -0.5, 0);
    assert_int_equal(v->grid, 64);
    assert_string_equal(v->model, "a.json");
    assert_int_equal(v->side, 9);
    assert_near(v->target[0], 1, 0);
    assert_near(v->target[1], -2, 0);
    assert_near(v->target[2], 3.5, 0);
    assert_int_equal(v->nangles, 2);
    assert_near(v->angles[1], 0.2, 0);
    assert_int_equal(v->ntags, 2);
    assert_string_equal(v->tags[1], "b");
    assert_int_equal(v->half, 4);
    assert_true(v->y_up);
    assert_near(v->scale, 0.01, 0);
    assert_int_equal(v->nwords, 1);
    assert_string_equal(v->words[0], "in.obj");
}

static void test_defaults_stay_when_not_given(void **state)
{
    (void)state;
    fixture *f = make();
    assert_int_equal(parse_line(&f->cmd, "--target 0 0 0").rc, -1);
    assert_false(f->v.json);
    assert_false(f->v.json_seen);
    assert_near(f->v.scale, 1, 0);
    assert_null(f->v.model);
    assert_int_equal(f->v.nwords, 0);
    assert_int_equal(f->v.nangles, 0);
}

static void test_ranges(void **state)
{
    (void)state;
    struct {
        const char *line, *message;
    } bad[] = {
        {"--target 0 0 0 --scale -1", "hands: --scale takes a positive number, not '-1'"},
        {"--target 0 0 0 --scale 0", "--scale takes a positive number, not '0'"},
        {"--target 0 0 0 --amount 1.5", "--amount takes a number in [-1, 1], not '1.5'"},
        {"--target 0 0 0 --amount nan", "--amount takes a number in [-1, 1], not 'nan'"},
        {"--target 0 0 0 --grid 3", "--grid takes a whole number in [8, 512], not '3'"},
        {"--target 0 0 0 --grid 6.5", "--grid takes a whole number in [8, 512], not '6.5'"},
        {"--target 0 0 0 --grid abc", "not 'abc'"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        result r = refused(make(), bad[i].line, bad[i].message);
        assert_contains(r.err, "usage: hands test FILE");
        assert_string_equal(r.out, "");
    }
    fixture *f = make();
    assert_int_equal(parse_line(&f->cmd, "--target 0 0 0 --amount 1 --grid 512 --frame 3").rc, -1);
    assert_near(f->v.amount, 1, 0);
    assert_int_equal(f->v.grid, 512);
    assert_int_equal(f->v.frame, 3);
    /* a whole number or a word that stands for one */
    assert_int_equal(parse_line(&f->cmd, "--target 0 0 0 --frame last").rc, -1);
    assert_int_equal(f->v.frame, 1000);
    refused(f, "--target 0 0 0 --frame -2", "--frame takes a whole number >= 0 or last, not '-2'");
}

static void test_enums(void **state)
{
    (void)state;
    fixture *f = make();
    result r = refused(f, "--target 0 0 0 --side up", "--side takes left or right, not 'up'");
    r = parse_line(&f->cmd, "--target 0 0 0 --up z --side left");
    assert_int_equal(r.rc, -1);
    assert_false(f->v.y_up);
    assert_int_equal(f->v.side, 7);
}

static void test_numbers(void **state)
{
    (void)state;
    struct {
        const char *line, *message;
    } bad[] = {
        {"--target 1 2", "--target takes 3 numbers (X Y Z), got 2"},
        {"--target 1 2 --json", "--target takes 3 numbers (X Y Z), got 2"},
        {"--target 1 x 3", "--target: 'x' is not a number"},
        {"--target 1 2 inf", "--target: 'inf' is not a number"},
        {"--target 0 0 0 --angles", "--angles takes 1 to 5 numbers (Q ..)"},
        {"--target 0 0 0 --angles abc", "--angles: 'abc' is not a number"},
        {"f.obj --target 0 0 0 --angles 1 2 3 4 5 6", "--angles takes at most 5 numbers, not '6' too"},
        {"f.obj --angles 1 abc", "--angles: 'abc' is not a number"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        refused(make(), bad[i].line, bad[i].message);
    /* a FILE may follow the numbers of a variable count */
    fixture *f = make();
    assert_int_equal(parse_line(&f->cmd, "--target 0 0 0 --angles 1 -2.5 a.obj").rc, -1);
    assert_int_equal(f->v.nangles, 2);
    assert_near(f->v.angles[1], -2.5, 0);
    assert_string_equal(f->v.words[0], "a.obj");
}

static void test_missing_values(void **state)
{
    (void)state;
    struct {
        const char *line, *message;
    } bad[] = {
        {"--target 0 0 0 --model", "--model needs FILE"},
        {"--target 0 0 0 -m", "-m needs FILE"}, /* named as typed */
        {"--target 0 0 0 --scale", "--scale needs a positive number"},
        {"--target 0 0 0 --side", "--side needs left or right"},
        {"--target 0 0 0 --half", "--half needs EVEN"},
        {"--target", "--target takes 3 numbers (X Y Z), got 0"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        refused(make(), bad[i].line, bad[i].message);
    /* a string takes the next word whatever it is: a path may start with '-' */
    fixture *f = make();
    assert_int_equal(parse_line(&f->cmd, "--target 0 0 0 --model --json").rc, -1);
    assert_string_equal(f->v.model, "--json");
    assert_false(f->v.json);
}

static void test_unknown_options_and_words(void **state)
{
    (void)state;
    fixture *f = make();
    result r = refused(f, "--target 0 0 0 --no-such-option", "hands: unknown option '--no-such-option'");
    assert_contains(r.err, "usage: hands test");
    r = refused(f, "--target 0 0 0 a.obj b.obj", "one FILE only ('a.obj' and 'b.obj')");
    f->cmd.words = NULL; /* a command without positional words */
    r = refused(f, "--target 0 0 0 a.obj", "unexpected argument 'a.obj'");
}

static void test_double_dash_ends_the_options(void **state)
{
    (void)state;
    fixture *f = make();
    assert_int_equal(parse_line(&f->cmd, "--target 0 0 0 -- --json").rc, -1);
    assert_false(f->v.json);
    assert_string_equal(f->v.words[0], "--json");
}

static void test_required(void **state)
{
    (void)state;
    fixture *f = make();
    refused(f, "--json", "--target X Y Z is required");
}

static void test_repeated(void **state)
{
    (void)state;
    /* a scalar option keeps its last value; a repeated one collects each, up to its count */
    fixture *f = make();
    assert_int_equal(parse_line(&f->cmd, "--target 0 0 0 --grid 8 --grid 16 --tag a").rc, -1);
    assert_int_equal(f->v.grid, 16);
    assert_int_equal(f->v.ntags, 1);
    refused(f, "--target 0 0 0 --tag a --tag b --tag c", "--tag: at most 2, not 'c' too");
    /* counters start again at each parse */
    assert_int_equal(parse_line(&f->cmd, "--target 0 0 0").rc, -1);
    assert_int_equal(f->v.ntags, 0);
}

static void test_call_says_why(void **state)
{
    (void)state;
    fixture *f = make();
    refused(f, "--target 0 0 0 --half 3", "--half 3: 3 is odd");
}

static void test_help_comes_from_the_table(void **state)
{
    (void)state;
    fixture *f = make();
    for (int k = 0; k < 2; k++) {
        result r = parse_line(&f->cmd, k ? "--json -h --bogus" : "--help");
        assert_int_equal(r.rc, CLI_EXIT_OK);
        assert_string_equal(r.err, "");
        assert_contains(r.out, "usage: hands test FILE [--json]");
        assert_contains(r.out, "--target X Y Z");  /* required: no brackets */
        assert_contains(r.out, "[-m FILE]");       /* the alias in the usage line */
        assert_contains(r.out, "[--side left|right]");
        assert_contains(r.out, "[--tag T]...");
        assert_contains(r.out, "[--up y|z]");      /* from the group */
        assert_contains(r.out, "tests the parser");
        assert_contains(r.out, "  -m, --model FILE");
        assert_contains(r.out, "where to (required)");
        assert_contains(r.out, "  -h, --help");
        assert_contains(r.out, "Some notes.");
        /* every line fits the width the usage wraps at */
        for (const char *l = r.out; *l;) {
            size_t n = strcspn(l, "\n");
            assert_true(n <= 100);
            l += n + (l[n] != '\0');
        }
    }
}

/* ---- subcommands ---- */

static const cli_subcommand subs[] = {
    {"list", NULL, 0, NULL, "lists"},
    {"rename", "OLD NEW", 2, (const char *const[]){"--json", NULL}, "renames"},
    {NULL}};

static void test_subcommands(void **state)
{
    (void)state;
    bool json = false;
    const char *words[4];
    int nwords = 0, which = -1;
    const cli_option table[] = {{"--json", CLI_FLAG, CLI_DEST(json), .help = "JSON"}, {NULL}};
    cli_command cmd = {"tool", "COMMAND", "a tool", NULL, table, .words = words, .max_words = 4,
                       .word_count = &nwords, .subcommands = subs, .subcommand = &which};
    result r = parse_line(&cmd, "--json");
    assert_int_equal(r.rc, CLI_EXIT_USAGE);
    assert_contains(r.err, "a command is required (list, rename)");
    r = parse_line(&cmd, "frob");
    assert_contains(r.err, "unknown command 'frob'");
    r = parse_line(&cmd, "rename a");
    assert_contains(r.err, "rename takes 2 arguments, got 1");
    r = parse_line(&cmd, "list x");
    assert_contains(r.err, "list takes 0 arguments, got 1");
    assert_int_equal(parse_line(&cmd, "rename a --json b").rc, -1);
    assert_int_equal(which, 1);
    assert_string_equal(words[2], "b");
    assert_true(json);
    r = parse_line(&cmd, "-h");
    assert_int_equal(r.rc, CLI_EXIT_OK);
    assert_contains(r.out, "usage: hands tool COMMAND"); /* --json is rename's: shown there */
    assert_contains(r.out, "commands:\n  list\n      lists\n  rename OLD NEW [--json]\n      renames");
}

static void test_usage_after_parsing(void **state)
{
    (void)state;
    fixture *f = make();
    f->cmd.err = tmpfile();
    assert_int_equal(cli_usage(&f->cmd, "give %s or %s", "A", "B"), CLI_EXIT_USAGE);
    char err[4096];
    slurp(f->cmd.err, err, sizeof err);
    assert_contains(err, "hands: give A or B\nusage: hands test FILE");
}

static void test_group_of(void **state)
{
    (void)state;
    double x = 0;
    const cli_option t[] = {{"--x", CLI_DOUBLE, CLI_DEST(x)}};
    cli_group g = cli_group_of(t, 1);
    assert_string_equal(g.options[0].name, "--x");
    assert_null(g.options[1].name);
    assert_ptr_equal(g.options[0].dest, &x);
    /* a command that must know whether one option of a shared group was given */
    bool seen = false;
    cli_group_seen(&g, "--x", &seen);
    const cli_option table[] = {{.kind = CLI_GROUP, .group = g.options}, {NULL}};
    cli_command cmd = {"test", .options = table};
    assert_int_equal(parse_line(&cmd, "--x 2").rc, -1);
    assert_true(seen);
    assert_near(x, 2, 0);
    /* whether any of a group's options was given */
    double y = 0;
    const cli_option u[] = {{"--x", CLI_DOUBLE, CLI_DEST(x)}, {"--y", CLI_DOUBLE, CLI_DEST(y)}};
    cli_group h = cli_group_of(u, 2);
    bool any = false;
    cli_group_seen(&h, NULL, &any);
    const cli_option both[] = {{.kind = CLI_GROUP, .group = h.options}, {NULL}};
    cli_command two = {"test", .options = both};
    assert_int_equal(parse_line(&two, "").rc, -1);
    assert_false(any);
    assert_int_equal(parse_line(&two, "--y 3").rc, -1);
    assert_true(any);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_kind_takes_its_value),
        cmocka_unit_test(test_defaults_stay_when_not_given),
        cmocka_unit_test(test_ranges),
        cmocka_unit_test(test_enums),
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_missing_values),
        cmocka_unit_test(test_unknown_options_and_words),
        cmocka_unit_test(test_double_dash_ends_the_options),
        cmocka_unit_test(test_required),
        cmocka_unit_test(test_repeated),
        cmocka_unit_test(test_call_says_why),
        cmocka_unit_test(test_help_comes_from_the_table),
        cmocka_unit_test(test_subcommands),
        cmocka_unit_test(test_usage_after_parsing),
        cmocka_unit_test(test_group_of),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
