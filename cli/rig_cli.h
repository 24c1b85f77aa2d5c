/* Reading a rig for `hands posture import` and `hands model --from-rig`: the file, the side it
 * is read as, and its joints in that side's palm frame. */
#ifndef HANDS_CLI_RIG_CLI_H
#define HANDS_CLI_RIG_CLI_H

#include "hand_cli.h"

/* Loads the rig at path and expresses it in the palm frame of its side: the model's when
 * `model` is not NULL (a --model file), else --side when given, else the side the rig's names
 * give, else right. A rig whose names say the other side than the one asked for is refused
 * (the fit would read it mirrored). On success returns 0 with *side and *palm set; otherwise
 * prints "hands: FILE: what is wrong" and returns CLI_EXIT_FAIL. */
int rig_cli_load(const char *path, const hand_cli *h, const hands_hand_model *model, hands_side *side,
                 hands_rig_joints *palm);

/* The hand built from the bind pose of the rig at path (hands_hand_spec_from_rig), of the side
 * rig_cli_load reads it as; NULL after printing the error (*rc = 1). */
hands_hand_model *rig_cli_model(const char *path, const hand_cli *h, int *rc);

/* Prints "hands: PATH: message" (the path only when the message does not already start with
 * it); returns CLI_EXIT_FAIL. */
int rig_cli_fail(const char *path, const hands_error *err);

#endif
