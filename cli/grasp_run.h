/* What `hands grasp`, `hands validate` and `hands eval` share: the grasp's pipeline (plan, the
 * motion of the chosen candidate or of the next ones by cost), the grasp frame and its
 * validation (hands_grasp_validate), the report's keys that let a grasp be rebuilt ("source",
 * "final") and the validation's JSON. */
#ifndef HANDS_CLI_GRASP_RUN_H
#define HANDS_CLI_GRASP_RUN_H

#include <stdbool.h>

#include "hands/motion.h"
#include "hands/validate.h"
#include "plan_cli.h"

#define CLI_GRASP_MAX_ATTEMPTS 8
#define CLI_GRASP_ATTEMPTS 8 /* the commands' default */
#define CLI_PENETRATION_LIMIT 0.0005 /* m: issue 13's target, the closing's contact tolerance */

/* One grasp validated on the way (cli_grasp_make with attempts > 0). */
typedef struct cli_grasp_attempt {
    int pick;          /* the candidate asked for (hands plan --pick) */
    int candidate;     /* the plan's chosen one then */
    int directions_ok; /* of the six-direction test: stable when all HANDS_SIM_DIRECTIONS */
    double q1;
    bool ok; /* cli_validation_ok */
} cli_grasp_attempt;

/* A grasp made by cli_grasp_make. */
typedef struct cli_grasp {
    const cli_task *task;     /* what it was made from */
    cli_planned p;            /* the scene, its world, the plan */
    hands_bvh *bvh;           /* the object's query tree */
    hands_timeline *t;        /* the motion */
    hands_motion_report rep;
    double ms[6];             /* plan, approach, close, lift, timeline, export */
    const char *stage;        /* where it failed: "plan", "motion" (NULL when it did not) */
    hands_validation v;       /* when validated */
    bool validated;
    double validate_ms;       /* the validations' time */
    int attempts;             /* grasps validated while it was made, in order (the last is the
                                 one kept, unless none was ok: then the best is) */
    cli_grasp_attempt attempt[CLI_GRASP_MAX_ATTEMPTS];
} cli_grasp;

/* Plans the task (cli_plan_make) and makes the motion of the chosen candidate; when its motion
 * cannot be made, of the next untested ones by their costs (up to 8 motions; candidates the
 * plan's tests reject cost none). attempts > 0: each grasp made is validated too (g->v), and
 * one that is not ok (cli_validation_ok) is followed by the next, until one is or `attempts`
 * (at most CLI_GRASP_MAX_ATTEMPTS) were validated; if none was, the best (ok, then the most
 * directions held, then the larger Q1) is made again and kept. who: the command's name for the
 * progress lines on stderr ("hands grasp: plan ... ms"), NULL for none. Errors are printed
 * ("hands: NAME: message") and left in err. Returns -1 when the motion was made, else an exit
 * status (g->stage says which step failed: "plan", "motion", "validate"). g is zeroed first;
 * free it with cli_grasp_free. */
int cli_grasp_make(const cli_task *task, const hands_motion_options *mo, const char *who, int attempts,
                   cli_grasp *g, hands_error *err);

void cli_grasp_free(cli_grasp *g);

/* Validates a grasp in world w (its hand, arm and target; the target's mass, density and
 * friction from the scene object; tree: the target's query tree, or NULL to build one): the
 * hand at `hand` with the palm at `palm` (world), the arm at arm_q (7 angles, rad), the contacts
 * (points on the object, outward normals, world) and the closing's max penetration (m). */
hands_status cli_validate_state(const hands_scene_world *w, const hands_scene_object *target, const hands_bvh *tree,
                                const hands_hand_state *hand, hands_transform palm, const double *arm_q,
                                int contact_count, const hands_vec3 *points, const hands_vec3 *normals,
                                double max_penetration, hands_validation *v, hands_error *err);

/* Validates the grasp frame of g's motion into g->v (g->validated set on success). */
hands_status cli_grasp_validate(cli_grasp *g, hands_error *err);

/* {stable, directions [{axis, moved, turned, ok}], q1, gws_volume, force_closure,
 * max_penetration, contacts, links [{digit, link, contacts, penetration}]}: the report's
 * "validation" and `hands validate --json`. */
cJSON *cli_validation_json(const hands_validation *v);

/* Whether a validated grasp is what the issue asks: stable in all six directions, force
 * closure, no deeper than CLI_PENETRATION_LIMIT in the object. */
bool cli_validation_ok(const hands_validation *v);

/* [{candidate, directions_ok, q1, stable, ok}]: the grasps validated while g was made, in order
 * (the report's "attempts"). */
cJSON *cli_attempts_json(const cli_grasp *g);

/* The validation's scalar measures into object o: q1, gws_volume, force_closure,
 * max_penetration, contacts (the report's keys, and an eval row's). */
void cli_validation_measures(cJSON *o, const hands_validation *v);

/* The report's "source": what the grasp was made from (the scene or mesh file as an absolute
 * path, the object's units, up axis and scale, the hand's side and model, the goal, the target's
 * mass, density, friction and world bounds), and "final": the grasp frame (index, time, hand and
 * arm angles, palm pose, the contacts and the max penetration), numbers with 17 significant
 * digits so that they read back exactly. */
cJSON *cli_grasp_source_json(const cli_grasp *g);
cJSON *cli_grasp_final_json(const cli_grasp *g);

#endif
