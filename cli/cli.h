/* Shared helpers of the hands subcommands: option groups, errors, JSON output.
 * Exit codes: 0 success, 1 the work failed (bad file, unreachable, ...), 2 bad usage. */
#ifndef HANDS_CLI_H
#define HANDS_CLI_H

#include <cjson/cJSON.h>

#include "hands/hands.h"
#include "options.h"

/* A subcommand: argv[0] is the subcommand's name. Returns the process exit code. */
typedef int (*cli_command_fn)(int argc, char **argv);

/* The one-line description of a command, as `hands --help` lists it (main.c). */
const char *cli_about(const char *name);

/* Prints "hands: <message>" from a library error to stderr; returns CLI_EXIT_FAIL. */
int cli_fail(const hands_error *err);

/* --json, as every command but grasp (whose --json names a file) takes it. */
#define CLI_JSON_OPTION(flag) {"--json", CLI_FLAG, CLI_DEST(flag), "print one JSON object on stdout"}

/* "left", "right": --side of the hand, the arm and the task (HANDS_LEFT and HANDS_ARM_LEFT are
 * both 1, the rights 0). */
extern const char *const cli_side_names[];
extern const int cli_side_values[];

/* --hand webxr|default: 1 the WebXR generic hand, 0 the sized default model. */
extern const char *const cli_hand_names[];
extern const int cli_hand_values[];

/* "thumb", "index", "middle", "ring", "little": hands_finger's order. */
extern const char *const cli_finger_names[];

/* The options of a mesh file: --units m|cm|mm|in, --up y|z, --scale S into obj. */
cli_group cli_object_options(hands_scene_object *obj);

/* Whether s ends with tail. */
bool cli_ends_with(const char *s, const char *tail);

/* After the options of a command that takes FILE or --scene SCENE: a FILE ending in .json is the
 * scene; then exactly one of the two. -1 when fine, else the exit status (the usage error
 * printed). */
int cli_file_or_scene(const char **file, const char **scene, const cli_command *cmd);

/* JSON helpers: arrays of doubles and vec3. */
cJSON *cli_json_doubles(const double *v, int n);
cJSON *cli_json_vec3(hands_vec3 v);
/* {"position": [x, y, z], "orientation": [w, x, y, z]} */
cJSON *cli_json_pose(hands_transform t);

/* A monotonic clock, ms (for timings and timeouts: differences only). */
double cli_now_ms(void);

/* "who: what   ms" on stderr, one line of a command's progress; who NULL: quiet. */
void cli_progress(const char *who, const char *what, double ms);

/* Prints obj on one line to stdout (followed by a newline) and frees it. */
void cli_print_json(cJSON *obj);

/* The subcommands. */
int cli_cmd_model(int argc, char **argv);
int cli_cmd_fk(int argc, char **argv);
int cli_cmd_ik(int argc, char **argv);
int cli_cmd_arm_ik(int argc, char **argv);
int cli_cmd_arm_fk(int argc, char **argv);
int cli_cmd_mesh_info(int argc, char **argv);
int cli_cmd_posture(int argc, char **argv);
int cli_cmd_classify(int argc, char **argv);
int cli_cmd_plan(int argc, char **argv);
int cli_cmd_grasp(int argc, char **argv);
int cli_cmd_render(int argc, char **argv);
int cli_cmd_validate(int argc, char **argv);
int cli_cmd_eval(int argc, char **argv);

#endif
