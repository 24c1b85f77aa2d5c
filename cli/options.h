/* The option tables of the hands commands. A command describes its options once, in a table of
 * cli_option; cli_parse reads argv by it, and the usage line and --help are printed from it, so
 * that what the help says is what is parsed. Options several commands share (the hand, the arm,
 * the object, the task) are groups: tables of their own, included as CLI_GROUP entries.
 * Bad usage prints "hands: <message naming the option and the bad value>" and the usage line to
 * stderr and gives CLI_EXIT_USAGE. */
#ifndef HANDS_CLI_OPTIONS_H
#define HANDS_CLI_OPTIONS_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#define CLI_EXIT_OK 0
#define CLI_EXIT_FAIL 1
#define CLI_EXIT_USAGE 2

typedef enum cli_kind {
    CLI_END = 0,      /* ends a table: {NULL} */
    CLI_GROUP,        /* .group: another table, included here */
    CLI_FLAG,         /* bool, set to true */
    CLI_INT,          /* int, a whole number in [min, max], or one of .names for its .values */
    CLI_DOUBLE,       /* double, a finite number in [min, max] (.exclusive: min is out) */
    CLI_STRING,       /* const char *: the next word, whatever it is (a path may start with '-') */
    CLI_ENUM,         /* one of .names: .values[i] (or i) into an int, an enum or a bool */
    CLI_DOUBLES,      /* double[n]: exactly n numbers (n from the destination's size) */
    CLI_SOME_DOUBLES, /* double[n]: 1 .. n numbers, the words after it while they are numbers;
                         how many into *.counter */
    CLI_STRINGS,      /* const char *[n]: repeated, one word each time; how many into *.counter */
    CLI_CALL          /* .parse reads the word into .dest */
} cli_kind;

/* 0, or -1 for a bad value; may write why it is bad into why[cap] (else: "takes .takes"). */
typedef int (*cli_parse_fn)(const char *value, void *dest, char *why, size_t cap);

/* The first five fields in order, the others by name:
 *     {"--target X Y Z", CLI_DOUBLES, CLI_DEST(a.target), "where the tip goes (m)", .required = true} */
typedef struct cli_option {
    const char *name;          /* "--target X Y Z": the option, then what the help calls its value
                                  (an enum: its names, unless it gives one); NULL ends the table */
    cli_kind kind;
    void *dest;                /* where the value goes, and its size: CLI_DEST(variable) */
    size_t size;
    const char *help;          /* one line */
    const char *alias;         /* a short name ("-o"), or NULL */
    bool required;
    bool *seen;                /* set when given (may be NULL) */
    double min, max;           /* CLI_INT, CLI_DOUBLE: the range; min == max: any number */
    bool exclusive;            /* min is out of the range: "a positive number" */
    const char *const *names;  /* CLI_ENUM, CLI_INT: the words, NULL-terminated */
    const int *values;         /* each word's value (CLI_ENUM without: its index) */
    int *counter;              /* CLI_SOME_DOUBLES, CLI_STRINGS: how many were given */
    cli_parse_fn parse;        /* CLI_CALL, with */
    const char *takes;         /* what it takes, for the error ("WxH") */
    const struct cli_option *group; /* CLI_GROUP */
} cli_option;

/* The usual ranges (.min, .max). */
#define CLI_POSITIVE .min = 0, .max = INFINITY, .exclusive = true
#define CLI_AT_LEAST(x) .min = (x), .max = INFINITY

/* The destination with its size, which the parser checks against the kind (a bool for a flag)
 * and takes an array's length from. */
#define CLI_DEST(lvalue) .dest = &(lvalue), .size = sizeof(lvalue)

/* A table with its own storage, so that a function can hand a group to a command. */
#define CLI_GROUP_SIZE 16
typedef struct cli_group {
    cli_option options[CLI_GROUP_SIZE];
} cli_group;

/* The n (< CLI_GROUP_SIZE) options of table, and the end. */
cli_group cli_group_of(const cli_option *table, size_t n);

/* Makes g's option name ("--scale") set *seen when given: for the one command of several that
 * needs to know; name NULL: any of g's options. */
void cli_group_seen(cli_group *g, const char *name, bool *seen);

/* A subcommand (hands posture list, show NAME ...): the first positional word names it. */
typedef struct cli_subcommand {
    const char *name;
    const char *args;           /* its words in the help ("OLD NEW"), or NULL */
    int nargs;                  /* how many it takes */
    const char *const *options; /* the names of the options it reads (the help shows them with it) */
    const char *about;
} cli_subcommand;

typedef struct cli_command {
    const char *name;          /* "ik" */
    const char *args;          /* the positional part of the usage ("FILE|--scene SCENE"), or NULL */
    const char *about;         /* one line */
    const char *notes;         /* more help after the options, or NULL */
    const cli_option *options;
    const char **words;        /* the positional words go here, the others NULL (NULL: none taken) */
    int max_words;
    int *word_count;           /* how many (may be NULL) */
    const cli_subcommand *subcommands; /* NULL, or {NULL}-ended: words[0] must be one, */
    int *subcommand;           /* and its index goes here */
    FILE *out, *err;           /* the help and the errors (NULL: stdout, stderr) */
} cli_command;

/* Parses argv[1 ..] by cmd's table: options in any order, each value after its option, other
 * words positional, every word after "--" too. An option given twice keeps the last value
 * (CLI_STRINGS: each). -1 to go on; CLI_EXIT_OK after -h / --help; CLI_EXIT_USAGE after a
 * usage error. */
int cli_parse(const cli_command *cmd, int argc, char **argv);

/* A usage error found after cli_parse: "hands: message" and cmd's usage line; CLI_EXIT_USAGE. */
int cli_usage(const cli_command *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The help: usage, description, subcommands, options, notes. */
void cli_help(const cli_command *cmd, FILE *f);

#endif
