/* HANDS scenes: what is to be grasped, what is around it, who grasps it, and what for
 * (paper 4.3, task initialization). World frame: metres, Z up, the support's top at z = 0
 * unless the scene says otherwise.
 *
 * Default placement (a scene made from flags alone, `hands ... mug.obj --units cm --up y`):
 * the object rests on a table top (the plane z = 0): its bounding box is centred on the world
 * origin in x and y and its lowest point touches z = 0. In a scene file every object without a
 * pose (target or obstacle, mesh or primitive) rests so on the support's top. The person stands
 * at -X facing +X; the right shoulder is where the arm model's defaults put it
 * (hands_arm_params_defaults). The arm starts at its rest posture and the hand at rest, every
 * hand joint and the elbow HANDS_ARM_REST_CLEARANCE (3 cm) or more over the table; the goal is
 * "pick", and the planner chooses mode, structure and candidate.
 *
 * File format: JSON, "schema": "hands.scene", "version": 1; see docs/scene.md. */
#ifndef HANDS_SCENE_H
#define HANDS_SCENE_H

#include <stdbool.h>

#include "hands/arm.h"
#include "hands/core.h"
#include "hands/goal.h"
#include "hands/hand.h"
#include "hands/mesh.h"
#include "hands/primitive.h"
#include "hands/structure.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HANDS_SCENE_PATH_MAX 1024
/* The default support (hands_scene_defaults): a table top HANDS_SCENE_TABLE_DEPTH x _WIDTH m
 * and _THICKNESS thick, its top at z = 0, its near edge at x = HANDS_SCENE_TABLE_EDGE (18 cm
 * before the default shoulder at x = -0.30), centred on y = 0. */
#define HANDS_SCENE_TABLE_DEPTH 1.2
#define HANDS_SCENE_TABLE_WIDTH 1.2
#define HANDS_SCENE_TABLE_THICKNESS 0.03
#define HANDS_SCENE_TABLE_EDGE (-0.12)

#define HANDS_SCENE_NAME_MAX 64
#define HANDS_SCENE_MAX_OBSTACLES 16
#define HANDS_SCENE_ARM_DOF 7

/* A body of the scene: a mesh file or a primitive. */
typedef struct hands_scene_object {
    char name[HANDS_SCENE_NAME_MAX];
    bool is_mesh;
    char mesh_path[HANDS_SCENE_PATH_MAX]; /* resolved against the scene file's folder */
    hands_length_unit units;             /* of the mesh file (hands/mesh.h) */
    double scale;                         /* applied after units */
    double fit_size;                      /* m, > 0: then scaled again, about the file's origin,
                                           * so that its largest extent is this; 0 (default):
                                           * as imported. Mesh files only */
    bool y_up;                            /* the file is Y up: convert to Z up */
    hands_primitive primitive;            /* when !is_mesh: shape and, when has_pose, pose (local ->
                                           * world); without a pose it rests on the support: use
                                           * hands_scene_object_primitive for its world placement */
    bool has_pose;                        /* a pose was given; else the default placement (resting
                                           * on the support, centred on x = y = 0) */
    hands_transform pose;                 /* object frame (a mesh's after unit / up conversion) -> world */
    double mass;                          /* kg; 0: from density */
    double density;                       /* kg/m^3 */
    double friction;                      /* Coulomb coefficient against skin */
} hands_scene_object;

/* A user override of the classification (type, pose, or both). */
typedef struct hands_scene_classify {
    bool force_type;
    hands_primitive_type type;
    bool force_dims;
    double dims[3];
    bool force_pose;
    hands_transform pose;
} hands_scene_classify;

typedef enum hands_support_kind {
    HANDS_SUPPORT_PLANE = 0, /* the plane z = height, solid below */
    HANDS_SUPPORT_BOX,       /* a table top as a box */
    HANDS_SUPPORT_NONE
} hands_support_kind;

typedef struct hands_scene_support {
    hands_support_kind kind;
    double height;       /* PLANE: z of the top, metres */
    hands_primitive box; /* BOX: a block primitive */
} hands_scene_support;

typedef struct hands_scene_arm {
    double stature;                /* metres; segment lengths scale with it */
    bool has_shoulder;             /* else the arm model's default shoulder */
    hands_transform shoulder;      /* shoulder frame in the world */
    bool has_start;                /* else the arm model's rest posture (hands_arm_default_rest) */
    double start[HANDS_SCENE_ARM_DOF]; /* radians, the arm model's joint order */
} hands_scene_arm;

/* The hand: the one source of its size and side for the hand model and the arm (see
 * hands_scene_hand_model_create, hands_scene_arm_params). The reader accepts the sizes the hand
 * model accepts (hands_hand_spec_default); with a model file it sets length, breadth and left
 * from the file (and refuses a scene whose own values disagree with it). Defaults: the default
 * hand model's size (hands_hand_params_defaults), right. */
typedef struct hands_scene_hand {
    double length;               /* metres, wrist crease to middle fingertip */
    double breadth;              /* metres, across the MCP joints */
    bool left;                   /* the left hand (mirror image); default right */
    char model_path[HANDS_SCENE_PATH_MAX]; /* optional hand model JSON; "" for the sized default */
    bool webxr;                  /* "rig": "webxr": the WebXR generic hand the library carries
                                    (hands_hand_model_create_webxr; its own length and breadth,
                                    the skin the glTF exporter draws); default false */
    char start_posture[HANDS_SCENE_NAME_MAX]; /* posture name the hand starts in ("rest") */
} hands_scene_hand;

typedef struct hands_scene_task {
    char goal[HANDS_GOAL_NAME_MAX]; /* a goal of the knowledge base ("pick") */
    char goals_path[HANDS_SCENE_PATH_MAX]; /* optional user goal file, "" for none */
    hands_grasp_mode mode;          /* AUTO: from the goal */
    hands_structure structure;      /* AUTO: chosen by the planner */
    int candidate;                  /* -1: the best ranked; else this candidate's index */
} hands_scene_task;

typedef struct hands_scene {
    hands_scene_object target;
    hands_scene_classify classify;
    int obstacle_count;
    hands_scene_object obstacles[HANDS_SCENE_MAX_OBSTACLES];
    hands_scene_support support;
    hands_scene_arm arm;
    hands_scene_hand hand;
    hands_scene_task task;
} hands_scene;

/* A body near the target: an obstacle as a primitive (world frame); see hands/environment.h. */
typedef struct hands_environment_body {
    char name[HANDS_SCENE_NAME_MAX];
    hands_primitive primitive;
} hands_environment_body;

/* The default scene (see the header comment), with no target set. */
void hands_scene_defaults(hands_scene *scene);

/* Defaults for one object: 1 m units, scale 1, Z up, density 1000 kg/m^3 (water), friction 0.5. */
void hands_scene_object_defaults(hands_scene_object *obj);

/* Loads a scene file. On error *scene is left at defaults and the message names the file and
 * the JSON path at fault ("target.pose.position[2]: expected a number"); unknown keys are errors.
 * Relative mesh and model paths are resolved against the scene file's folder. */
hands_status hands_scene_load(const char *path, hands_scene *scene, hands_error *err);

/* Parses a scene from memory; name is used in messages, base_dir resolves relative paths
 * (NULL: leave them as written). */
hands_status hands_scene_parse(const char *text, size_t len, const char *name, const char *base_dir,
                               hands_scene *scene, hands_error *err);

/* Writes a scene as JSON (atomically); every field is written, so the file documents itself. */
hands_status hands_scene_save(const hands_scene *scene, const char *path, hands_error *err);

/* Serializes a scene to a new JSON text (free with free()). */
char *hands_scene_to_json(const hands_scene *scene);

/* ---- the world of a scene ---- */

/* Height (world z, metres) of the support's top, on which objects without a pose rest: a
 * plane's height; a box's highest point (its top face when the box is not tilted); 0 (the
 * default table top) when there is no support. NULL: 0. */
double hands_scene_support_top(const hands_scene_support *support);

/* A primitive object (target or obstacle) in the world: at its pose when it has one, else
 * upright (identity orientation), centred on x = y = 0 with its lowest point on the support's
 * top (hands_scene_support_top): a block dz / 2 above it, a sphere r, a cylinder or cone h / 2,
 * a torus (lying flat) its tube radius r. support may be NULL (top z = 0). Fails
 * (HANDS_ERR_INVALID_ARGUMENT, naming the object) for a mesh object or invalid attributes.
 * (Mesh objects without a pose rest on the support the same way, by their bounding box:
 * hands_scene_object_load_mesh in hands/environment.h.) */
hands_status hands_scene_object_primitive(const hands_scene_support *support, const hands_scene_object *obj,
                                          hands_primitive *out, hands_error *err);

/* The hand and the arm of a scene. The scene's hand (hands_scene_hand: length, breadth, side,
 * or a model file whose size and side the reader copied into those fields) is the one source
 * of the hand's size and side: the hand model is built from it and the arm takes its hand
 * length and side from it, so that the two cannot disagree. */

/* The scene's hand model: the model file when the scene names one (it must still agree with
 * the scene's length, breadth and side: HANDS_ERR_INVALID_ARGUMENT naming "hand.length" etc.
 * otherwise), else the default hand sized by length and breadth, of the scene's side. Errors
 * name the JSON path ("hand.model: ...", "hand: hand_length: ..."). *out: free with
 * hands_hand_model_destroy. */
hands_status hands_scene_hand_model_create(const hands_scene *scene, hands_hand_model **out, hands_error *err);

/* The scene's arm parameters: hands_arm_params_defaults() with the side of the scene's hand,
 * its stature, its shoulder pose (else the default shoulder of that side) and hand_length =
 * scene->hand.length (m). Pass them to hands_arm_model_create, which validates them. NULL:
 * the defaults. */
hands_arm_params hands_scene_arm_params(const hands_scene *scene);

/* ---- the assembled world ---- */

typedef struct hands_scene_world_options {
    int primitive_segments;  /* segments per full circle when a primitive target is triangulated
                              * (hands_primitive_mesh), 3..4096; default 64 */
    int obstacle_grid_cells; /* voxel cells along the longest side when a mesh obstacle is
                              * classified (hands_classify), 8..512; default 64 */
} hands_scene_world_options;

hands_scene_world_options hands_scene_world_options_defaults(void);

/* Everything a scene puts in the world, built once for every command and embedder that works
 * on it (hands classify --scene, the planner). World frame, metres, Z up. Read-only after
 * creation; it owns its mesh and models (freed by hands_scene_world_destroy). */
typedef struct hands_scene_world {
    /* the target */
    hands_mesh *target;              /* its mesh in the world: the file placed by its pose or
                                      * resting on the support (hands_scene_object_load_mesh), or
                                      * its primitive triangulated */
    double target_fit;               /* the factor its fit_size applied (1 without) */
    bool target_is_primitive;        /* the scene gave a primitive ... */
    hands_primitive target_primitive; /* ... placed in the world (hands_scene_object_primitive) */
    hands_scene_classify classify;   /* the override to classify `target` with (hands/classify.h):
                                      * the scene's classify section, or, for a primitive target
                                      * that section leaves open, its exact primitive */
    /* what stands around it */
    hands_scene_support support;     /* as in the scene */
    double support_top;              /* hands_scene_support_top(&support), m */
    int obstacle_count;
    hands_environment_body obstacles[HANDS_SCENE_MAX_OBSTACLES]; /* in scene order, in the world:
                                      * a primitive as placed, a mesh as its best circumscribing
                                      * primitive (hands_classify, no parts) */
    /* who grasps it */
    hands_hand_model *hand;          /* hands_scene_hand_model_create */
    hands_arm_model *arm;            /* from hands_scene_arm_params: the hand's side and length */
    hands_vec3 shoulder;             /* the shoulder centre, m (the arm's shoulder frame origin) */
    hands_arm_state arm_start;       /* arm.start, else the arm's rest posture (rad) */
    hands_arm_pose arm_start_pose;   /* its forward kinematics: elbow, wrist, palm frame */
    hands_hand_state hand_start;     /* hand.start: a system posture (rest, fist, flat, pinch-T*) */
    /* what for */
    hands_goal goal;                 /* task.goal from the built-in goals and task.goals */
} hands_scene_world;

/* Builds the world of a scene (opts NULL: the defaults). Fails, naming the scene's part at
 * fault (the target's mesh file, "target: ...", "obstacles[0] (name): ...", "hand.model: ...",
 * "arm.start[6]: ...", "hand.start: ...", "task.goal: ...") on a file that does not import, an invalid primitive, a hand or arm the models
 * refuse, a start outside the arm's joint limits or an unknown start posture or goal. A scene
 * from hands_scene_load has passed the reader's checks, so then only files, the models and the
 * start can fail. *out: free with hands_scene_world_destroy; NULL on failure. */
hands_status hands_scene_world_create(const hands_scene *scene, const hands_scene_world_options *opts,
                                      hands_scene_world **out, hands_error *err);

/* Frees the world, its mesh and models. NULL is a no-op. */
void hands_scene_world_destroy(hands_scene_world *world);

#ifdef __cplusplus
}
#endif

#endif
