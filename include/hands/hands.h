/* HANDS: synthesis of natural human grasping motion (after Rijpkema & Girard, SIGGRAPH 1991).
 * The umbrella header: include this one, link with -lhands (pkg-config hands). */
#ifndef HANDS_H
#define HANDS_H

#include "hands/core.h"
#include "hands/kin.h"
#include "hands/hand.h"
#include "hands/arm.h"
#include "hands/mesh.h"
#include "hands/geom.h"
#include "hands/query.h"
#include "hands/goal.h"
#include "hands/structure.h"
#include "hands/scene.h"
#include "hands/library.h"
#include "hands/pose.h"
#include "hands/rig.h"
#include "hands/body.h"
#include "hands/plan.h"
#include "hands/classify.h"
#include "hands/environment.h"
#include "hands/quality.h"
#include "hands/simulate.h"
#include "hands/validate.h"
#include "hands/timeline.h"
#include "hands/export.h"
#include "hands/render.h"

#endif /* HANDS_H */
