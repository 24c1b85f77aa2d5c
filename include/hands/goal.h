/* HANDS goals: the knowledge base that maps what a grasp is for to constraints (paper 4.3).
 *
 * A goal names the grasp modes it allows and which surfaces of the fitted primitive may or may
 * not be touched. Surface tags are judged in the world: "top" faces up (outward normal within
 * 45 degrees of +Z), "bottom" faces down, "side" is every other surface, and "ends" are the two
 * faces at the ends of the primitive's longest axis. The built-in base (data/goals.json) has
 * pick, place, drink, pour, hand-over, pound and pull; users extend it with their own file in
 * the same schema ("schema": "hands.goals", "version": 1). */
#ifndef HANDS_GOAL_H
#define HANDS_GOAL_H

#include <stdbool.h>

#include "hands/core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HANDS_GOAL_NAME_MAX 32
#define HANDS_GOAL_TEXT_MAX 160
#define HANDS_GOAL_MAX 64

/* Grasp modes (paper 4.4.3, fig. 14): lateral and palmar are the paper's two; power is the
 * grasp it names for heavy objects and forceful use ("if an object is very heavy, a power grasp
 * is needed"): the object held against the palm by the flexed fingers, the thumb over them. */
typedef enum hands_grasp_mode {
    HANDS_GRASP_MODE_AUTO = 0, /* decided from the goal */
    HANDS_GRASP_MODE_LATERAL,  /* "lateral" */
    HANDS_GRASP_MODE_PALMAR,   /* "palmar" */
    HANDS_GRASP_MODE_POWER,    /* "power" */
    HANDS_GRASP_MODE_COUNT     /* number of values, AUTO included */
} hands_grasp_mode;

/* A goal lists each real mode (all but AUTO) at most once. */
#define HANDS_GOAL_MAX_MODES (HANDS_GRASP_MODE_COUNT - 1)

/* Bit set of surface tags. */
typedef enum hands_surface_tag {
    HANDS_SURFACE_TOP = 1 << 0,
    HANDS_SURFACE_BOTTOM = 1 << 1,
    HANDS_SURFACE_SIDE = 1 << 2,
    HANDS_SURFACE_ENDS = 1 << 3
} hands_surface_tag;

/* Where along the primitive's longest axis the hand goes. */
typedef enum hands_axis_region {
    HANDS_AXIS_ANY = 0,
    HANDS_AXIS_MIDDLE,
    HANDS_AXIS_END
} hands_axis_region;

typedef struct hands_goal {
    char name[HANDS_GOAL_NAME_MAX];
    char description[HANDS_GOAL_TEXT_MAX];
    int mode_count;            /* 1 .. HANDS_GOAL_MAX_MODES */
    hands_grasp_mode modes[HANDS_GOAL_MAX_MODES]; /* allowed modes, most preferred first, no
                                                   * repeats, never AUTO */
    unsigned keep_free;        /* hands_surface_tag bits that must not be touched */
    unsigned touch;            /* if not 0: contacts only on these surfaces */
    hands_axis_region along_axis;
    bool power;                /* a power grasp is wanted (heavy use of the object): true
                                * exactly when HANDS_GRASP_MODE_POWER is among the modes (the
                                * reader derives it; a file's optional "power" must agree) */
} hands_goal;

/* A read-only set of goals. */
typedef struct hands_goal_base {
    int count;
    hands_goal goals[HANDS_GOAL_MAX];
} hands_goal_base;

/* Fills base with the built-in goals (data/goals.json, compiled in). */
hands_status hands_goal_base_builtin(hands_goal_base *base, hands_error *err);

/* Adds (or replaces, by name) the goals of a user file to base. On error base is unchanged;
 * the message names the file and the JSON path at fault. */
hands_status hands_goal_base_load(hands_goal_base *base, const char *path, hands_error *err);

/* Parses a goals document from memory; `name` is used in error messages. */
hands_status hands_goal_base_parse(hands_goal_base *base, const char *text, size_t len,
                                   const char *name, hands_error *err);

/* The goal called name, or NULL. */
const hands_goal *hands_goal_find(const hands_goal_base *base, const char *name);

/* Whether a goal allows a grasp mode. */
bool hands_goal_allows_mode(const hands_goal *goal, hands_grasp_mode mode);

/* "auto", "lateral", "palmar", "power" ("unknown" for a value out of range); parse returns
 * false (and leaves *mode) on anything else. The scene reader (task.grasp_mode) and the goal
 * reader (goals[i].modes) both read modes with hands_grasp_mode_parse. */
const char *hands_grasp_mode_name(hands_grasp_mode mode);
bool hands_grasp_mode_parse(const char *name, hands_grasp_mode *mode);

/* "top", "bottom", "side", "ends" for a single tag bit; NULL otherwise. */
const char *hands_surface_tag_name(hands_surface_tag tag);

#ifdef __cplusplus
}
#endif

#endif
