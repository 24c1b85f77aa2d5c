/* Shared by the planner's files: the candidate families' geometry (families.c). */
#ifndef HANDS_PLAN_INTERNAL_H
#define HANDS_PLAN_INTERNAL_H

#include <stdbool.h>

#include "hands/body.h"
#include "hands/plan.h"

/* Appends the geometry of part's candidates (contacts, normals, pinch, palm side, gap, free
 * length, surfaces; status feasible, untested) to out[*count .. capacity - 1], a cylinder's and
 * a cone's side grasps at the heights `region` asks for (plan.h). Returns false when capacity
 * ran out first. */
bool hands__plan_families(const hands_plan_part *part, int part_index, hands_axis_region region, hands_candidate *out,
                          int capacity, int *count);

/* The parts of hands_plan_wrap: the palm brought to `clearance` from the target with the hand
 * at rest (state, palm_pose; errors as hands_plan_wrap's), then the fingers closed onto it,
 * then the thumb (state), each digit stopping as it comes as near the support plane (NULL:
 * none; a box support is not looked at) as the target. The palm does not move after the first,
 * so the arm can be tested in between, and the fingers before the thumb, whose place costs
 * the most. palm_local: the palm's part of the hand at rest in its palm frame
 * (hands_body_of_hand with no pose), to reuse; NULL: made here. The thumb's part returns the
 * turn (rad, as hands__wrap_thumb_point's) at which it put the thumb on a cylinder's, cone's
 * or sphere's side (0 on a sphere), NAN when the thumb closed from rest instead. */
hands_status hands__plan_wrap_place(const hands_hand_model *model, const hands_system_postures *sys,
                                    const hands_body_part *palm_local, const hands_primitive *target,
                                    hands_vec3 center, hands_vec3 pinch,
                                    hands_vec3 palm_side, double clearance, hands_hand_state *state,
                                    hands_transform *palm_pose, hands_error *err);
void hands__plan_wrap_fingers(const hands_hand_model *model, const hands_system_postures *sys,
                              const hands_primitive *target, const hands_scene_support *support,
                              const hands_transform *palm_pose, double clearance, hands_hand_state *state);
double hands__plan_wrap_thumb(const hands_hand_model *model, const hands_system_postures *sys,
                              const hands_primitive *target, const hands_scene_support *support,
                              const hands_transform *palm_pose, double clearance, hands_hand_state *state);

/* Where a wrapping thumb presses (world, m), opposite the fingers that wrap the far side: on a
 * cylinder or cone its side facing the wrist turned `turn` rad about the axis toward the palm
 * (< 0: away from it), level with the index finger's knuckle (hand `state` at palm_pose) but a
 * pad's breadth inside the ends; on a sphere the wrist side of its equator seen from the palm
 * (`turn` ignored); `off` metres out from the surface (< 0: into the solid). Returns 0 for the
 * other primitives, and for a turn other than 0 when the palm faces along the axis (no way
 * round is defined there); out untouched. */
int hands__wrap_thumb_point(const hands_hand_model *model, const hands_primitive *p, const hands_transform *palm_pose,
                            const hands_hand_state *state, double off, double turn, hands_vec3 *out);

/* The links of digit f alone (q: its dof(f) angles) as hands_body_of_hand makes them, in the
 * same order, at a fifth of the cost: the closing's searches move one digit at a time. */
hands_status hands__body_of_digit(const hands_hand_model *model, hands_finger f, const double *q,
                                  const hands_transform *palm_pose, hands_body *out);

/* Lowers *least (m, INFINITY: nothing found yet) to the body's least distance to p where that
 * is less: hands_body_primitive_distance pruned by what other primitives gave already, so
 * that the least over several costs little more than over the nearest. */
hands_status hands__body_primitive_least(const hands_body *body, const hands_primitive *p, double *least,
                                         hands_error *err);

#endif
