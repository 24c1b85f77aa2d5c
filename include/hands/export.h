/* HANDS exporters: a motion timeline (hands/timeline.h) as a glTF 2.0 binary (.glb) or a BVH
 * file, for Blender, three.js, game engines and motion tools.
 *
 * Both write the same skeleton: "upper-arm" (at the shoulder centre), "forearm" (at the elbow),
 * then the hand's 26 joints by their WebXR / OpenXR names (hands_joint_name: "wrist" at the
 * wrist centre, "thumb-metacarpal" ... "pinky-finger-tip", "palm"), each joint's parent the
 * previous joint of its digit, a digit's first joint's the wrist, the wrist's the forearm.
 * Joint positions are the model's (hands_hand_joint_poses at the frame's angles and palm pose,
 * hands_arm_fk for the shoulder and elbow); files store float (single precision).
 *
 * Axes and units. Our world is Z up (hands/timeline.h); both files are Y up, as glTF requires
 * and BVH readers assume: a world point (x, y, z) is written (x, z, -y) (a -90 degree turn
 * about X). glTF in metres, BVH in centimetres.
 *
 * Files are written atomically (hands_file_write_atomic): a temporary file in the same folder,
 * renamed when complete; a failure leaves no file and no temporary behind. The library reads
 * nothing from its source tree: the WebXR hand rig is compiled in. */
#ifndef HANDS_EXPORT_H
#define HANDS_EXPORT_H

#include "hands/mesh.h"
#include "hands/scene.h"
#include "hands/timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What to write. The pointers are borrowed for the call. */
typedef struct hands_export_input {
    const hands_timeline *timeline;     /* required: frames, fps (hands_timeline_validate) */
    const hands_hand_model *hand;       /* required: the model the timeline's hand angles are
                                           for; its side picks the rig */
    const hands_arm_model *arm;         /* required: the arm the timeline's arm angles are for */
    const hands_mesh *object;           /* may be NULL: the object's mesh in its own frame, m,
                                           placed per frame by hands_timeline_frame.object */
    const hands_scene_support *support; /* may be NULL: no table. A BOX support is drawn as its
                                           box; a PLANE as a 1.2 x 0.8 m top 3 cm thick at its
                                           height, centred between the shoulder and the wrist */
} hands_export_input;

/* ---- glTF 2.0 binary ------------------------------------------------------------------------ */

/* Largest fit residual (m) between a hand model and the WebXR generic hand's bind pose at which
 * the model counts as built from that rig (hands model --from-rig; about 1.3 mm for it, 15 mm
 * for the default hand), so that the rig's skin can be driven by the model. */
#define HANDS_GLTF_RIG_TOLERANCE 0.002

/* What hands_gltf_encode made, for callers and tests. */
typedef struct hands_gltf_info {
    int skinned;          /* 1: the WebXR generic hand's skinned mesh (the model is the rig's);
                             0: the model's own skeleton (nodes named as above, each bone a
                             rounded limb on the joint it starts at, a slab on the palm) and
                             no skin */
    double rig_residual;  /* m: the fit residual that decided it */
    int node_count, mesh_count, accessor_count;
    int keyframes;        /* = the timeline's frame_count */
    double duration;      /* s: the clip's length, hands_timeline_duration */
} hands_gltf_info;

/* The .glb for `in` in memory: *data (malloc'd, free with free()) of *size bytes. info may be
 * NULL. The file holds one scene: a root node "world" that turns our Z-up world to glTF's Y up
 * (rotation (-0.7071, 0, 0, 0.7071) as x, y, z, w) with under it the arm ("upper-arm" and
 * "forearm", each a tapered mesh), the hand's joint nodes (above) and, when given, "object" (its
 * mesh, animated only if it moves) and "table" (a box); and, at the scene root, the skinned
 * hand "hand-skin" when the model is the rig's (see hands_gltf_info). Node rest transforms are
 * the first frame's. One animation "motion": translation and rotation of every moving node at
 * every frame's time (linear), so its length is hands_timeline_duration.
 * The skin: every joint node's world position is the model's joint position; its rotation is
 * the model joint's rotation since the rig's bind pose (the fitted bind posture), so the skin
 * around a joint moves rigidly with it.
 * HANDS_ERR_INVALID_ARGUMENT (NULL input, an invalid timeline: naming the frame), the errors of
 * hands_arm_fk / hands_hand_joint_poses, HANDS_ERR_NO_MEMORY, HANDS_ERR_INTERNAL for a broken
 * embedded rig. */
hands_status hands_gltf_encode(const hands_export_input *in, unsigned char **data, size_t *size,
                               hands_gltf_info *info, hands_error *err);

/* hands_gltf_encode written to path (atomically). HANDS_ERR_IO names the path. */
hands_status hands_gltf_write(const hands_export_input *in, const char *path, hands_gltf_info *info,
                              hands_error *err);

/* ---- BVH ------------------------------------------------------------------------------------ */

/* The BVH for `in` in memory: a NUL-terminated text *text (malloc'd, free with free()).
 * HIERARCHY: ROOT "upper-arm" (6 channels: Xposition Yposition Zposition Zrotation Xrotation
 * Yrotation), every other joint 3 rotation channels in that order, each tip ends in an End
 * Site; OFFSETs in centimetres, Y up, the joints' offsets in the first frame, so that all zero
 * rotations give the first frame's pose. MOTION: one line per timeline frame, "Frame Time" 1 /
 * fps; the root's position is the shoulder centre (cm); rotations in degrees, each joint's
 * rotation since the first frame relative to its parent's, R = Rz Rx Ry. The object and table
 * are not written (BVH has no meshes). Errors as hands_gltf_encode. */
hands_status hands_bvh_encode(const hands_export_input *in, char **text, hands_error *err);

/* hands_bvh_encode written to path (atomically). */
hands_status hands_bvh_write(const hands_export_input *in, const char *path, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif /* HANDS_EXPORT_H */
