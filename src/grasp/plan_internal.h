/* Shared by the planner's files: the candidate families' geometry (families.c). */
#ifndef HANDS_PLAN_INTERNAL_H
#define HANDS_PLAN_INTERNAL_H

#include <stdbool.h>

#include "hands/plan.h"

/* Appends the geometry of part's candidates (contacts, normals, pinch, palm side, gap, free
 * length, surfaces; status feasible, untested) to out[*count .. capacity - 1]. Returns false
 * when capacity ran out first. */
bool hands__plan_families(const hands_plan_part *part, int part_index, hands_candidate *out, int capacity, int *count);

#endif
