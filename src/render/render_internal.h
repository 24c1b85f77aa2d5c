/* Internal: the render scene as read from a .glb (scene_read.c), posed on the CPU at a time
 * (scene_eval.c) into one world-space vertex array that the GL side (gl_draw.c) draws, and the
 * cameras that frame it (camera.c). Floats throughout: this is the drawing side. */
#ifndef HANDS_SRC_RENDER_RENDER_INTERNAL_H
#define HANDS_SRC_RENDER_RENDER_INTERNAL_H

/* Our float arrays (keys, vertices) are not 16-byte aligned: cglm must not use aligned SIMD loads. */
#define CGLM_ALL_UNALIGNED
#include <cglm/cglm.h>
#include <stdint.h>

#include "hands/render.h"

#define RS_NAME_MAX 64

/* One triangle primitive of a mesh: a range of the scene's vertex and index arrays. */
typedef struct rs_prim {
    int first_vertex, vertex_count;
    int first_index, index_count; /* indices are relative to first_vertex */
    float color[4];               /* linear base colour */
    float roughness;
    int skinned;                  /* has JOINTS_0 / WEIGHTS_0 */
} rs_prim;

typedef struct rs_node {
    char name[RS_NAME_MAX];
    int parent;          /* -1 for a root */
    float t[3], r[4], s[3]; /* rest translation, rotation (x, y, z, w), scale */
    int has_matrix;
    mat4 matrix;         /* when the node gives a matrix instead of TRS */
    int first_prim, prim_count; /* its mesh's primitives, prim_count 0 without a mesh */
    int skinned;         /* its mesh is drawn with the scene's skin */
    hands_render_part part;
    int in_scene;        /* reachable from the default scene's roots */
} rs_node;

enum { RS_PATH_T = 0, RS_PATH_R, RS_PATH_S };

/* One animation channel: keys times[first .. first + count), values (3 or 4 floats each). */
typedef struct rs_channel {
    int node, path, step;
    int count;
    const float *times, *values; /* into the scene's key storage */
} rs_channel;

/* The vertex the GL side draws: world position, normal, linear colour and roughness. */
typedef struct rs_vertex {
    float p[3], n[3], c[4];
} rs_vertex;

struct hands_render_scene {
    int node_count;
    rs_node *nodes;
    int prim_count;
    rs_prim *prims;
    int vertex_count, index_count;
    float *pos, *nrm;    /* [vertex_count][3], the mesh's own frame */
    uint16_t *joints;    /* [vertex_count][4] skin joint slots, NULL without skinned primitives */
    float *weights;      /* [vertex_count][4] */
    uint32_t *indices;   /* [index_count] */
    int skin_joint_count;
    int *skin_joints;    /* [skin_joint_count] node indices */
    mat4 *ibm;           /* [skin_joint_count] inverse bind matrices */
    int channel_count;
    rs_channel *channels;
    float *keys;         /* storage of every channel's times and values */
    int frame_count;     /* keyframes of the longest channel (1 without animation) */
    float *frame_times;  /* [frame_count], from 0 */
    double duration;
    int contact_count;
    float (*contacts)[3]; /* world, Z up */
    int hidden[HANDS_RENDER_PART_COUNT];
    int draw_vertices, draw_indices; /* sizes of a posed draw list (every visible instance) */
};

/* ---- scene_read.c ---- */
/* Fills s (zeroed by the caller) from .glb bytes. */
hands_status rs_read_glb(hands_render_scene *s, const unsigned char *data, size_t size, const char *name,
                         hands_error *err);
/* The part a node's name says it is. */
hands_render_part rs_part_of_name(const char *name);
/* Recounts draw_vertices / draw_indices after a change of hidden parts. */
void rs_count_draw(hands_render_scene *s);

/* ---- scene_eval.c ---- */
/* A posed scene: world vertices, triangles and per-part bounds. */
typedef struct rs_draw {
    rs_vertex *v;        /* [vertex_count] */
    uint32_t *idx;       /* [index_count], into v */
    int vertex_count, index_count;
    int cap_v, cap_i;
    float lo[HANDS_RENDER_PART_COUNT][3], hi[HANDS_RENDER_PART_COUNT][3];
    int has[HANDS_RENDER_PART_COUNT];
} rs_draw;

/* Poses the scene at time t (clamped) into d, growing its arrays as needed. */
hands_status rs_eval(const hands_render_scene *s, double t, rs_draw *d, hands_error *err);
void rs_draw_free(rs_draw *d);
/* The time of keyframe t clamped to the clip. */
double rs_clamp_time(const hands_render_scene *s, double t);

/* ---- camera.c ---- */
typedef struct rs_camera {
    mat4 view, proj;
    vec3 eye;          /* for specular light; a far point along the view direction if ortho */
    int x, y, w, h;    /* viewport in the picture, px, y from the top */
} rs_camera;

/* The box the cameras frame: the hand and the object (the arm and table when there is nothing
 * else), over the frame or the whole motion; scene_lo / hi bound everything, for depth. */
typedef struct rs_frame_box {
    float lo[3], hi[3];
    float scene_lo[3], scene_hi[3];
} rs_frame_box;

void rs_box_from_draw(const rs_draw *d, rs_frame_box *b, int first);
/* The camera of view index i of the options' layout for the box. */
void rs_camera_make(const hands_render_options *o, int i, const rs_frame_box *b, rs_camera *c);
/* Checks the options. */
hands_status rs_check_options(const hands_render_options *o, hands_error *err);
/* The framing box of the options at time t (posing every keyframe for FIT_MOTION). */
hands_status rs_frame_box_for(const hands_render_scene *s, const hands_render_options *o, double t, rs_draw *scratch,
                              rs_frame_box *b, hands_error *err);

/* ---- image.c ---- */
/* o for drawing a whole motion: its cameras framed once on every keyframe (use_box), so that
 * each frame costs one pose, not one per keyframe. */
hands_status rs_motion_options(const hands_render_scene *s, const hands_render_options *o, hands_render_options *out,
                               hands_error *err);

/* ---- font.c ---- */
/* Draws text into rgb (w x h) at (x, y) (top-left of the first glyph, px) with glyphs `scale`
 * times 5 x 7 px, in colour col, over a translucent plate of colour plate (NULL: none). */
void rs_text(unsigned char *rgb, int w, int h, int x, int y, int scale, const char *text, const unsigned char col[3],
             const unsigned char *plate);
/* The width in px of text at that scale. */
int rs_text_width(const char *text, int scale);

/* ---- gl_draw.c ---- */
typedef struct rs_gl rs_gl;
hands_status rs_gl_create(rs_gl **out, hands_error *err);
void rs_gl_destroy(rs_gl *g);
const char *rs_gl_name(const rs_gl *g);
/* Draws the posed scene in every camera of o into the picture and reads it back into rgb
 * (rows top down). contacts[n][3] drawn as dots when n > 0. */
hands_status rs_gl_render(rs_gl *g, const rs_draw *d, const rs_frame_box *b, const hands_render_options *o,
                          const float (*contacts)[3], int n, unsigned char *rgb, hands_error *err);

#endif
