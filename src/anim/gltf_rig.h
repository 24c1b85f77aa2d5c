/* Internal: the WebXR generic hand rig compiled into the library (data/generic-hand, MIT), read
 * for the glTF exporter: its skin's joints and bind pose, whether a hand model is the rig's,
 * and its skinned mesh copied into a new file. */
#ifndef HANDS_SRC_ANIM_GLTF_RIG_H
#define HANDS_SRC_ANIM_GLTF_RIG_H

#include "anim/glb.h"
#include "core/vecmath.h"
#include "hands/hand.h"

typedef struct gltf_rig {
    cJSON *doc;                             /* the rig's JSON chunk */
    const unsigned char *bin;               /* its BIN chunk (inside the embedded bytes) */
    size_t bin_size;
    int skin_count;                         /* joints of its skin (25) */
    int skin_joint[HANDS_JOINT_COUNT];      /* skin joint i -> hand joint index (hands_joint_name) */
    xform bind[HANDS_JOINT_COUNT];          /* by hand joint: the bone's bind pose in the rig's
                                               space (the inverse of its inverse bind matrix) */
    quat hand_rot[HANDS_JOINT_COUNT];       /* by hand joint: the bone's bind rotation relative to
                                               the model's joint at the fitted bind posture */
    double residual;                        /* m: the model's fit to the rig's bind pose */
    int fits;                               /* residual <= HANDS_GLTF_RIG_TOLERANCE */
} gltf_rig;

/* Reads the rig of the model's side and fits the model to it. HANDS_ERR_INTERNAL when the
 * embedded rig is not what the exporter expects; a model that does not fit is not an error
 * (fits = 0). Free with hands__rig_close. */
hands_status hands__rig_open(const hands_hand_model *model, gltf_rig *rig, hands_error *err);
void hands__rig_close(gltf_rig *rig);

/* Copies the rig's skinned mesh (positions, normals, joints, weights, indices) into g with the
 * given material, and its inverse bind matrices; returns the mesh index (-1 on failure) and
 * sets *ibm to the matrices' accessor. */
int hands__rig_copy_mesh(const gltf_rig *rig, glb *g, int material, int *ibm);

#endif
