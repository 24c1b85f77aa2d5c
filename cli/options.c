/* The option tables' parser and help printer (options.h). */
#include "options.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define MAX_OPTIONS 96 /* in one command, its groups' included */
#define WIDTH 100      /* of the usage lines */
#define HELP_COLUMN 26 /* where an option's help starts */

#if defined(__GNUC__)
#define PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF(f, a)
#endif

/* A finite double: 0, or -1 if s is none. */
static int cli_parse_double(const char *s, double *out)
{
    if (!s || !*s)
        return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

cli_group cli_group_of(const cli_option *table, size_t n)
{
    cli_group g;
    memset(&g, 0, sizeof g);
    if (n >= CLI_GROUP_SIZE) { /* a programming error: make CLI_GROUP_SIZE larger */
        fprintf(stderr, "hands: an option group of %zu options (at most %d)\n", n, CLI_GROUP_SIZE - 1);
        abort();
    }
    memcpy(g.options, table, n * sizeof *table);
    return g;
}

/* ---- the table: its groups flattened, checked ---- */

typedef struct parser {
    const cli_command *cmd;
    const cli_option *opt[MAX_OPTIONS];
    bool given[MAX_OPTIONS];
    int n, words;
} parser;

/* A table that cannot be parsed is a programming error; the e2e tests ask every command for its
 * help, which walks the whole table, so they find one before a user does. */
static void table_error(const parser *p, const char *name, const char *what)
{
    fprintf(stderr, "hands %s: option table: %s: %s\n", p->cmd->name, name ? name : "(group)", what);
    abort();
}

/* How many values an array destination holds. */
static int count(const cli_option *o)
{
    return (int)(o->size / (o->kind == CLI_STRINGS ? sizeof(const char *) : sizeof(double)));
}

static bool size_fits(const cli_option *o)
{
    switch (o->kind) {
    case CLI_FLAG: return o->size == sizeof(bool);
    case CLI_INT: return o->size == sizeof(int) && (!o->names || o->values);
    case CLI_DOUBLE: return o->size == sizeof(double);
    case CLI_STRING: return o->size == sizeof(const char *);
    case CLI_ENUM: return o->names && (o->size == sizeof(int) || o->size == sizeof(bool)); /* enums are int-sized */
    case CLI_DOUBLES: return o->size % sizeof(double) == 0;
    case CLI_SOME_DOUBLES: return o->counter && o->size % sizeof(double) == 0;
    case CLI_STRINGS: return o->counter && o->size % sizeof(const char *) == 0;
    case CLI_CALL: return o->parse != NULL;
    default: return false;
    }
}

/* The length of the option in a name ("--target" of "--target X Y Z"). */
static int name_len(const char *name) { return (int)strcspn(name, " "); }

static bool same(const char *a, const char *b)
{
    return name_len(a) == name_len(b) && !strncmp(a, b, (size_t)name_len(a));
}

void cli_group_seen(cli_group *g, const char *name, bool *seen)
{
    for (cli_option *o = g->options; o->name; o++)
        if (!name || same(o->name, name))
            o->seen = seen;
}

static int find(const parser *p, const char *word)
{
    for (int k = 0; k < p->n; k++)
        if (same(p->opt[k]->name, word) || (p->opt[k]->alias && same(p->opt[k]->alias, word)))
            return k;
    return -1;
}

static void flatten(parser *p, const cli_option *table, int depth)
{
    for (const cli_option *o = table; o->name || o->kind == CLI_GROUP; o++) {
        if (o->kind == CLI_GROUP && depth < 4) {
            flatten(p, o->group, depth + 1);
            continue;
        }
        if (o->kind == CLI_GROUP || !o->dest || !size_fits(o))
            table_error(p, o->name, "groups nested too deep, or a destination that does not fit the kind");
        if (find(p, o->name) >= 0 || (o->alias && find(p, o->alias) >= 0) || p->n == MAX_OPTIONS)
            table_error(p, o->name, "given twice, or too many options");
        p->given[p->n] = false;
        p->opt[p->n++] = o;
    }
}

static void start(parser *p, const cli_command *cmd)
{
    p->cmd = cmd, p->n = p->words = 0;
    flatten(p, cmd->options, 0);
    for (const cli_subcommand *s = cmd->subcommands; s && s->name; s++)
        for (int i = 0; s->options && s->options[i]; i++)
            if (find(p, s->options[i]) < 0)
                table_error(p, s->options[i], "a subcommand reads an option the table has not");
}

/* ---- text ---- */

typedef struct text {
    char s[1024];
    size_t n;
} text;

PRINTF(2, 3) static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(t->s + t->n, sizeof t->s - t->n, fmt, ap);
    va_end(ap);
    if (k > 0) /* keeps n inside s when the text is cut */
        t->n = t->n + (size_t)k < sizeof t->s ? t->n + (size_t)k : sizeof t->s - 1;
}

/* An enum's names as words ("a, b or c") or as the usage shows them ("a|b|c"). */
static void names_text(text *t, const cli_option *o, bool words)
{
    for (int i = 0; o->names[i]; i++)
        put(t, "%s%s", i == 0 ? "" : !words ? "|" : o->names[i + 1] ? ", " : " or ", o->names[i]);
}

/* What a number option takes: "a positive number", "a whole number in [8, 512]". */
static void range_text(text *t, const cli_option *o)
{
    bool whole = o->kind == CLI_INT;
    const char *what = whole ? "whole number" : "number";
    double none = whole ? (double)INT_MAX : (double)INFINITY;
    if (o->min == o->max)
        put(t, "a %s", what);
    else if (o->max >= none && ((o->min == 0 && o->exclusive) || (whole && o->min == 1 && !o->exclusive)))
        put(t, "a positive %s", what);
    else if (o->max >= none)
        put(t, "a %s %s %g", what, o->exclusive ? ">" : ">=", o->min);
    else
        put(t, "a %s in %c%g, %g]", what, o->exclusive ? '(' : '[', o->min, o->max);
}

/* What the help calls the value: the name's second part, else an enum's names or a call's takes. */
static void meta_text(text *t, const cli_option *o)
{
    const char *meta = strchr(o->name, ' ');
    if (meta || o->kind != CLI_ENUM)
        put(t, "%s", meta ? meta + 1 : o->takes ? o->takes : "VALUE");
    else
        names_text(t, o, false);
}

/* "--x" or "-x" (the alias when there is one) and what the value is called. */
static void option_text(text *t, const cli_option *o, bool alias)
{
    const char *name = alias && o->alias ? o->alias : o->name;
    put(t, "%.*s%s", name_len(name), name, o->kind != CLI_FLAG ? " " : "");
    if (o->kind != CLI_FLAG)
        meta_text(t, o);
}

static void synopsis_item(text *t, const cli_option *o)
{
    put(t, "%s", o->required ? "" : "[");
    option_text(t, o, true);
    put(t, "%s%s", o->required ? "" : "]", o->kind == CLI_STRINGS ? "..." : "");
}

static bool reads(const cli_subcommand *s, const cli_option *o)
{
    for (int i = 0; s->options && s->options[i]; i++)
        if (same(s->options[i], o->name))
            return true;
    return false;
}

/* Whether the command's own usage line shows o: not when a subcommand reads it (it is shown with
 * that one), nor when the positional part names it already ("FILE|--scene SCENE"). */
static bool own(const cli_command *cmd, const cli_option *o)
{
    text name = {.n = 0};
    option_text(&name, o, false);
    for (const cli_subcommand *s = cmd->subcommands; s && s->name; s++)
        if (reads(s, o))
            return false;
    return !(cmd->args && strstr(cmd->args, name.s));
}

/* Words after what the line holds, wrapped at WIDTH with the next lines indented. */
typedef struct line {
    FILE *f;
    size_t col, indent;
} line;

static void word(line *l, const char *w)
{
    size_t n = strlen(w);
    if (l->col > l->indent && l->col + 1 + n > WIDTH) {
        fprintf(l->f, "\n%*s", (int)l->indent, "");
        l->col = l->indent;
    } else {
        l->col += (size_t)fprintf(l->f, " ");
    }
    l->col += (size_t)fprintf(l->f, "%s", w);
}

/* head, then the options of the command (sub NULL) or of subcommand sub, wrapped. */
static void synopsis(const parser *p, FILE *out, const char *head, const char *args, const cli_subcommand *sub)
{
    line l = {out, (size_t)fprintf(out, "%s", head), 0};
    l.indent = l.col + 1;
    if (args && !(p->cmd->subcommands && !sub))
        word(&l, args);
    for (int k = 0; k < p->n; k++) {
        text t = {.n = 0};
        synopsis_item(&t, p->opt[k]);
        if (sub ? reads(sub, p->opt[k]) : own(p->cmd, p->opt[k]))
            word(&l, t.s);
    }
    if (args && p->cmd->subcommands && !sub) /* "COMMAND" after the options of all */
        word(&l, args);
    fputc('\n', out);
}

static void usage_line(const parser *p, FILE *out)
{
    char head[64];
    snprintf(head, sizeof head, "usage: hands %s", p->cmd->name);
    synopsis(p, out, head, p->cmd->args, NULL);
}

static void subcommand_lines(const parser *p, FILE *out)
{
    fprintf(out, "\ncommands:\n");
    for (const cli_subcommand *s = p->cmd->subcommands; s->name; s++) {
        char head[64];
        snprintf(head, sizeof head, "  %s", s->name);
        synopsis(p, out, head, s->args, s);
        fprintf(out, "      %s\n", s->about);
    }
}

static void option_lines(const parser *p, FILE *out)
{
    fprintf(out, "\noptions:\n");
    for (int k = 0; k < p->n; k++) {
        const cli_option *o = p->opt[k];
        text t = {.n = 0};
        put(&t, "  %s%s", o->alias ? o->alias : "", o->alias ? ", " : "");
        option_text(&t, o, false);
        if (t.n + 2 > HELP_COLUMN) /* the help on a line of its own */
            fprintf(out, "%s\n%*s", t.s, HELP_COLUMN, "");
        else
            fprintf(out, "%-*s", HELP_COLUMN, t.s);
        fprintf(out, "%s%s\n", o->help ? o->help : "", o->required ? " (required)" : "");
    }
    fprintf(out, "  %-*s%s\n", HELP_COLUMN - 2, "-h, --help", "print this help");
}

void cli_help(const cli_command *cmd, FILE *out)
{
    parser p;
    start(&p, cmd);
    usage_line(&p, out);
    if (cmd->about)
        fprintf(out, "\n%s\n", cmd->about);
    if (cmd->subcommands)
        subcommand_lines(&p, out);
    option_lines(&p, out);
    if (cmd->notes)
        fprintf(out, "\n%s\n", cmd->notes);
}

static int vfail(const parser *p, const char *fmt, va_list ap)
{
    FILE *e = p->cmd->err ? p->cmd->err : stderr;
    fputs("hands: ", e);
    vfprintf(e, fmt, ap);
    fputc('\n', e);
    usage_line(p, e);
    return CLI_EXIT_USAGE;
}

PRINTF(2, 3) static int fail(const parser *p, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = vfail(p, fmt, ap);
    va_end(ap);
    return rc;
}

int cli_usage(const cli_command *cmd, const char *fmt, ...)
{
    parser p;
    start(&p, cmd);
    va_list ap;
    va_start(ap, fmt);
    int rc = vfail(&p, fmt, ap);
    va_end(ap);
    return rc;
}

/* ---- parsing ---- */

/* A word that starts an option rather than being a value: "-x", "--x", but not "-0.5". */
static bool option_word(const char *w)
{
    return w[0] == '-' && w[1] && !isdigit((unsigned char)w[1]) && w[1] != '.';
}

static bool in_range(const cli_option *o, double v)
{
    return o->min == o->max || ((o->exclusive ? v > o->min : v >= o->min) && v <= o->max);
}

/* as: the option as the user spelled it (its name or its alias), for the messages. */
static int take_numbers(const parser *p, const cli_option *o, const char *as, int argc, char **argv, int *i)
{
    double *d = o->dest;
    int n = 0;
    text meta = {.n = 0};
    meta_text(&meta, o);
    for (; o->kind == CLI_DOUBLES && n < count(o); n++, (*i)++) {
        if (*i + 1 >= argc || option_word(argv[*i + 1]))
            return fail(p, "%s takes %d numbers (%s), got %d", as, count(o), meta.s, n);
        if (cli_parse_double(argv[*i + 1], &d[n]) != 0)
            return fail(p, "%s: '%s' is not a number", as, argv[*i + 1]);
    }
    if (o->kind == CLI_DOUBLES)
        return -1;
    while (n < count(o) && *i + 1 < argc && cli_parse_double(argv[*i + 1], &d[n]) == 0)
        n++, (*i)++;
    if (n == 0 && *i + 1 < argc && !option_word(argv[*i + 1]))
        return fail(p, "%s: '%s' is not a number", as, argv[*i + 1]);
    if (n == 0)
        return fail(p, "%s takes 1 to %d numbers (%s)", as, count(o), meta.s);
    *o->counter = n;
    return -1;
}

/* Takes the option at argv[*i] and its value; -1, or the exit code after an error. */
static int take(const parser *p, const cli_option *o, int argc, char **argv, int *i)
{
    const char *as = argv[*i], *v = *i + 1 < argc ? argv[*i + 1] : NULL;
    text t = {.n = 0};
    double d;
    if (o->kind == CLI_FLAG)
        return *(bool *)o->dest = true, -1;
    if (o->kind == CLI_DOUBLES || o->kind == CLI_SOME_DOUBLES)
        return take_numbers(p, o, as, argc, argv, i);
    if (o->kind == CLI_INT || o->kind == CLI_DOUBLE) {
        range_text(&t, o);
        if (o->names) {
            put(&t, " or ");
            names_text(&t, o, true);
        }
    } else if (o->kind == CLI_ENUM) {
        names_text(&t, o, true);
    } else {
        meta_text(&t, o);
    }
    if (!v)
        return fail(p, "%s needs %s", as, t.s);
    ++*i;
    switch (o->kind) {
    case CLI_STRING:
        return *(const char **)o->dest = v, -1;
    case CLI_STRINGS:
        if (*o->counter >= count(o))
            return fail(p, "%s: at most %d, not '%s' too", as, count(o), v);
        return ((const char **)o->dest)[(*o->counter)++] = v, -1;
    case CLI_INT:
        for (int k = 0; o->names && o->names[k]; k++) /* a word that stands for a number ("last") */
            if (!strcmp(v, o->names[k]))
                return *(int *)o->dest = o->values[k], -1;
        if (cli_parse_double(v, &d) == 0 && d == floor(d) && d >= INT_MIN && d <= INT_MAX && in_range(o, d))
            return *(int *)o->dest = (int)d, -1;
        break;
    case CLI_DOUBLE:
        if (cli_parse_double(v, &d) == 0 && in_range(o, d))
            return *(double *)o->dest = d, -1;
        break;
    case CLI_ENUM:
        for (int k = 0; o->names[k]; k++) {
            int value = o->values ? o->values[k] : k;
            bool b = value != 0;
            if (!strcmp(v, o->names[k])) /* an int, an (int-sized) enum, or a bool */
                return memcpy(o->dest, o->size == sizeof(bool) ? (void *)&b : (void *)&value, o->size), -1;
        }
        break;
    default: { /* CLI_CALL */
        char why[256] = "";
        if (o->parse(v, o->dest, why, sizeof why) == 0)
            return -1;
        if (why[0])
            return fail(p, "%s %s: %s", as, v, why);
        t.n = 0;
        put(&t, "%s", o->takes ? o->takes : "another value");
    }
    }
    return fail(p, "%s takes %s, not '%s'", as, t.s, v);
}

/* A positional word; after: the option just before it, when w follows its value. */
static int positional(parser *p, const cli_option *after, const char *w)
{
    const cli_command *cmd = p->cmd;
    double d;
    if (cmd->words && p->words < cmd->max_words)
        return cmd->words[p->words++] = w, -1;
    if (after && after->kind == CLI_SOME_DOUBLES) /* the word that ended its numbers */
        return cli_parse_double(w, &d) == 0 ? fail(p, "%.*s takes at most %d numbers, not '%s' too",
                                                   name_len(after->name), after->name, count(after), w)
                                            : fail(p, "%.*s: '%s' is not a number", name_len(after->name), after->name, w);
    if (cmd->words && cmd->max_words == 1) { /* "one FILE only": FILE of "FILE|--scene SCENE" */
        const char *a = cmd->args ? cmd->args : "WORD", *dash = strstr(a, "|-");
        int n = dash && dash - a < (int)strcspn(a, " [") ? (int)(dash - a) : (int)strcspn(a, " [");
        return fail(p, "one %.*s only ('%s' and '%s')", n, a, cmd->words[0], w);
    }
    return fail(p, "unexpected argument '%s'", w);
}

static int check_subcommand(const parser *p)
{
    const cli_command *cmd = p->cmd;
    int n = p->words;
    text t = {.n = 0};
    for (const cli_subcommand *s = cmd->subcommands; s->name; s++) {
        put(&t, "%s%s", s == cmd->subcommands ? "" : ", ", s->name);
        if (n == 0 || strcmp(s->name, cmd->words[0]))
            continue;
        if (n - 1 != s->nargs)
            return fail(p, "%s takes %d argument%s, got %d", s->name, s->nargs, s->nargs == 1 ? "" : "s", n - 1);
        *cmd->subcommand = (int)(s - cmd->subcommands);
        return -1;
    }
    return n ? fail(p, "unknown command '%s'", cmd->words[0]) : fail(p, "a command is required (%s)", t.s);
}

int cli_parse(const cli_command *cmd, int argc, char **argv)
{
    parser p;
    start(&p, cmd);
    for (int k = 0; cmd->words && k < cmd->max_words; k++)
        cmd->words[k] = NULL;
    for (int k = 0; k < p.n; k++)
        if (p.opt[k]->counter)
            *p.opt[k]->counter = 0;
    bool only_words = false;
    const cli_option *after = NULL;
    for (int i = 1; i < argc; i++) {
        const char *w = argv[i];
        int rc, k;
        if (!only_words && !strcmp(w, "--")) {
            only_words = true;
        } else if (only_words || !option_word(w)) {
            if ((rc = positional(&p, after, w)) >= 0)
                return rc;
            after = NULL;
            if (cmd->word_count)
                *cmd->word_count = p.words;
        } else if (!strcmp(w, "-h") || !strcmp(w, "--help")) {
            cli_help(cmd, cmd->out ? cmd->out : stdout);
            return CLI_EXIT_OK;
        } else if ((k = find(&p, w)) < 0) {
            return fail(&p, "unknown option '%s'", w);
        } else if ((rc = take(&p, after = p.opt[k], argc, argv, &i)) >= 0) {
            return rc;
        } else {
            p.given[k] = true;
            if (p.opt[k]->seen)
                *p.opt[k]->seen = true;
        }
    }
    for (int k = 0; k < p.n; k++) {
        text t = {.n = 0};
        if (p.opt[k]->required && !p.given[k])
            return synopsis_item(&t, p.opt[k]), fail(&p, "%s is required", t.s);
    }
    return cmd->subcommands ? check_subcommand(&p) : -1;
}
