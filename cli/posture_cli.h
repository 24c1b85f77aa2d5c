/* Shared pieces of `hands posture`: its parsed arguments, the context every subcommand works in
 * (model, system postures, library path) and the printing of a posture. */
#ifndef HANDS_CLI_POSTURE_CLI_H
#define HANDS_CLI_POSTURE_CLI_H

#include "hand_cli.h"
#include "hands/pose.h"

#define POSTURE_MAX_WORDS 4

typedef struct posture_args {
    hand_cli hand;              /* --hand-length, --hand-breadth, --side, --model, --json */
    const char *library;        /* --library FILE (NULL: the default path) */
    const char *words[POSTURE_MAX_WORDS]; /* subcommand and its positional arguments */
    int nwords;
    int command;                /* the subcommand: its index in cmd_posture.c's table */
    const char *from, *save, *description, *group;
    const char *name;           /* import --name NAME */
    double amount, angles[HANDS_HAND_DOF];
    bool has_amount, has_angles, overwrite;
    bool fit_size;              /* import --fit-size */
    const char *output;         /* export -o FILE */
    const char *rig;            /* --from-rig RIG: the hand model built from a rig */
    double duration, fps;       /* export --duration S, --fps N (0: not given) */
    const cli_command *cmd;     /* the command's table, for usage errors after parsing */
} posture_args;

/* The system postures, computed on first use (list, delete, rename and save --angles need none). */
typedef struct posture_system {
    int state;                  /* 0 not yet, 1 computed, -1 failed */
    hands_system_postures value;
} posture_system;

typedef struct posture_ctx {
    const posture_args *a;
    hands_hand_model *model;
    posture_system *sys;
    char library[4096];         /* the library's path */
} posture_ctx;

/* c's system postures, computed now if need be; NULL after printing the error (*rc = 1). */
const hands_system_postures *posture_system_get(const posture_ctx *c, int *rc);

/* A resolved posture to print: its angles and where it came from. */
typedef struct posture_view {
    const char *name;           /* NULL for an unsaved result */
    const char *kind;           /* "system", "user" or NULL */
    const char *description;    /* may be NULL */
    double angles[HANDS_HAND_DOF];
} posture_view;

/* A name the library may take, checked before any file is touched: prints the usage error and
 * returns CLI_EXIT_USAGE if not, else 0. */
int posture_check_new_name(const posture_ctx *c, const char *name);

/* Stores angles[21] under name in c's library as `posture save` does (lock, put, commit; with
 * --description and --overwrite); 0, or the exit code after printing the error. */
int posture_store(const posture_ctx *c, const char *name, const double *angles);

/* Resolves a posture name (system first, then c's library) into v's angles; desc[desc_cap]
 * receives a user posture's description. 0, or the exit code after printing the error. */
int posture_resolve(const posture_ctx *c, const char *name, posture_view *v, char *desc, size_t desc_cap);

/* `hands posture export NAME -o FILE` (posture_export.c). */
int posture_cmd_export(const posture_ctx *c, const char *name);

/* `hands posture import FILE` (posture_import.c). */
int posture_cmd_import(const posture_ctx *c, const char *file);

/* {"thumb": [5], "index": [4], ..., "little": [4]} of angles[21]. */
cJSON *posture_json_angles(const double *angles);

/* Adds "angles" (thumb .. little arrays) and "tips" (palm frame [x, y, z] per digit, for the
 * posture applied to the model) to o. */
void posture_json_body(const posture_ctx *c, const double *angles, cJSON *o);

/* Prints one posture: JSON (name, kind, angles, tips, description, and for a system pinch
 * tip_gap, min_gap, flexion, pad_angle) or text. extra (may be NULL) is merged into the JSON. */
void posture_print(const posture_ctx *c, const posture_view *v, cJSON *extra);

#endif
