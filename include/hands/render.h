/* HANDS pictures: headless OpenGL previews of a grasp, contact sheets of the planner's
 * candidates, PNG files, PNG sequences and video.
 *
 * What is drawn is what the glTF exporter writes (hands/export.h): a render scene is read from
 * a .glb (a file, or the bytes hands_gltf_encode makes from a timeline), so the picture shows the
 * skinned WebXR hand, the tapered arm, the object and the table exactly as Blender or three.js
 * would load them, with the file's material colours. Nodes are classed by name: "hand-skin" and
 * the hand's joint meshes are the hand, "upper-arm" / "forearm" the arm, "object", "table";
 * any other mesh counts as the object.
 *
 * Frames. The scene is kept in our world: right-handed, Z up, metres (a .glb's Y up turned back
 * by (x, y, z)_gltf -> (x, -z, y)). Views look at the hand and the object:
 *   front  orthographic, looking along +Y (from -Y), Z up in the picture
 *   side   orthographic, looking along -X (from +X), Z up
 *   top    orthographic, looking down -Z, +Y up in the picture
 *   persp  perspective (35 degree vertical field), from the front-right, above
 * Pixels: 8-bit RGB (sRGB), rows top to bottom, width * height * 3 bytes, no padding.
 *
 * The renderer is an EGL context on Mesa's surfaceless platform (no display, no window): a GPU's
 * driver where there is one, else llvmpipe on the CPU; it draws into multisampled framebuffers
 * (anti-aliasing; FXAA on llvmpipe, see hands_render_options.samples) with a soft shadow of a
 * key light. One renderer is used by one thread at a
 * time. When EGL or OpenGL 3.3 is missing, hands_renderer_create fails with HANDS_ERR_NOT_FOUND
 * naming what is missing; nothing else in the library needs a renderer. */
#ifndef HANDS_RENDER_H
#define HANDS_RENDER_H

#include <stdbool.h>
#include <stddef.h>

#include "hands/export.h"
#include "hands/plan.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the renderer ---------------------------------------------------------------------------- */

typedef struct hands_renderer hands_renderer;

/* A headless OpenGL 3.3 core context (EGL surfaceless). HANDS_ERR_NOT_FOUND naming the missing
 * piece: "EGL: no surfaceless platform (EGL_MESA_platform_surfaceless)", "EGL: cannot
 * initialize the display", "OpenGL 3.3 core: no context (no GL driver: install
 * libgl1-mesa-dri)"; HANDS_ERR_NO_MEMORY; HANDS_ERR_INTERNAL when a shader does not compile.
 * *out: free with hands_renderer_destroy. */
hands_status hands_renderer_create(hands_renderer **out, hands_error *err);
void hands_renderer_destroy(hands_renderer *r);

/* The GL_RENDERER string ("llvmpipe (LLVM 15.0.6, 256 bits)", or a GPU's), never NULL. */
const char *hands_renderer_name(const hands_renderer *r);

/* ---- what is drawn ----------------------------------------------------------------------------- */

typedef struct hands_render_scene hands_render_scene;

/* The parts of a scene, by node name (above). */
typedef enum hands_render_part {
    HANDS_RENDER_HAND = 0,
    HANDS_RENDER_ARM,
    HANDS_RENDER_OBJECT,
    HANDS_RENDER_TABLE,
    HANDS_RENDER_PART_COUNT
} hands_render_part;

/* A scene from .glb bytes (copied: the caller keeps data). name is used in messages. Reads
 * the default scene's meshes (float positions, normals (made when absent), indices of any
 * size; a skin's JOINTS_0 / WEIGHTS_0), node transforms, base colours, the first skin and the
 * first animation (LINEAR or STEP translation / rotation / scale). HANDS_ERR_PARSE for a file
 * that is no .glb, HANDS_ERR_SCHEMA naming the field at fault (accessor out of its buffer,
 * bad index), HANDS_ERR_BAD_MESH when nothing is drawable, HANDS_ERR_NO_MEMORY. */
hands_status hands_render_scene_from_glb(const unsigned char *data, size_t size, const char *name,
                                         hands_render_scene **out, hands_error *err);

/* hands_render_scene_from_glb of a file; HANDS_ERR_IO names the path. */
hands_status hands_render_scene_load(const char *path, hands_render_scene **out, hands_error *err);

/* The scene of an export's input: hands_gltf_encode in memory, read back, and the timeline's
 * contacts (its contact points, world) kept for hands_render_options.contacts. Errors those of
 * hands_gltf_encode and hands_render_scene_from_glb. */
hands_status hands_render_scene_from_export(const hands_export_input *in, hands_render_scene **out,
                                            hands_error *err);

void hands_render_scene_destroy(hands_render_scene *s);

/* Replaces the contact points marked when hands_render_options.contacts is set: points[n],
 * world frame (Z up), m. n 0 clears them. HANDS_ERR_INVALID_ARGUMENT for n < 0, NULL points
 * with n > 0 or a non-finite point; HANDS_ERR_NO_MEMORY. */
hands_status hands_render_scene_set_contacts(hands_render_scene *s, const hands_vec3 *points, int n,
                                             hands_error *err);

/* Leaves a part out of the pictures (the contact sheet draws the hand without its arm). */
void hands_render_scene_hide(hands_render_scene *s, hands_render_part part, bool hidden);

/* The animation's keyframes: their count (1 without an animation), the time of keyframe k (s
 * from the first key, 0 for k out of range) and the clip's length (s). */
int hands_render_scene_frame_count(const hands_render_scene *s);
double hands_render_scene_frame_time(const hands_render_scene *s, int k);
double hands_render_scene_duration(const hands_render_scene *s);

/* The world bounding box (Z up, m) of a part at time t (s, clamped to the clip): lo[3], hi[3]
 * of its vertices as drawn (the hand skinned). HANDS_ERR_NOT_FOUND when the scene has no such
 * part (or it is hidden); HANDS_ERR_NO_MEMORY. */
hands_status hands_render_scene_part_bounds(const hands_render_scene *s, hands_render_part part, double t,
                                            double lo[3], double hi[3], hands_error *err);

/* ---- pictures ---------------------------------------------------------------------------------- */

typedef enum hands_render_view {
    HANDS_VIEW_FRONT = 0,
    HANDS_VIEW_SIDE,
    HANDS_VIEW_TOP,
    HANDS_VIEW_PERSP,
    HANDS_VIEW_COUNT
} hands_render_view;

/* "front", "side", "top", "persp" (NULL for a bad value). */
const char *hands_render_view_name(hands_render_view v);

/* Parses a comma-separated list ("front,side,top") into views[HANDS_VIEW_COUNT] (*count of
 * them, each at most once). HANDS_ERR_INVALID_ARGUMENT naming the unknown or repeated name. */
hands_status hands_render_views_parse(const char *list, hands_render_view *views, int *count, hands_error *err);

/* How the cameras frame the scene: the hand and the object at this time, or over the whole
 * animation (still cameras for a video; each picture then poses up to 64 keyframes to find the
 * box: for many pictures use hands_render_png_sequence / hands_render_video, which find it once,
 * or give the box, use_box). */
typedef enum hands_render_fit {
    HANDS_RENDER_FIT_FRAME = 0,
    HANDS_RENDER_FIT_MOTION
} hands_render_fit;

#define HANDS_RENDER_MAX_SIZE 8192
#define HANDS_RENDER_LABEL_MAX 96

typedef struct hands_render_options {
    int width, height;          /* the whole picture, px (1 .. HANDS_RENDER_MAX_SIZE); default
                                   1024 x 768 */
    int view_count;             /* 1 .. HANDS_VIEW_COUNT views side by side, left to right, each
                                   width / view_count px wide (the last takes the remainder) */
    hands_render_view views[HANDS_VIEW_COUNT]; /* default: one persp view */
    hands_render_fit fit;       /* default FRAME */
    bool contacts;              /* mark the scene's contact points (red dots drawn over
                                   everything); default false */
    bool labels;                /* each view's name in its top-left corner; default true */
    bool shadows;               /* the key light's soft shadow; default true */
    int samples;                /* anti-aliasing: -1 (default) the renderer's best at speed: 4x
                                   MSAA on a GPU, FXAA (a post-pass on edges) on llvmpipe, which
                                   shades every sample; 0 or 1 none; 2 .. 16 that many MSAA
                                   samples (clamped to the driver's maximum) */
    double grey;                /* 0 (default) .. 1: how much the colours are washed out to
                                   grey (the contact sheet's rejected candidates) */
    char caption[HANDS_RENDER_LABEL_MAX]; /* "" (default) or a line of text under the labels */
    bool use_box;               /* frame box_lo .. box_hi (world, m) instead of `fit`: the same
                                   cameras for several scenes (the contact sheet's tiles);
                                   default false */
    double box_lo[3], box_hi[3];
} hands_render_options;

hands_render_options hands_render_options_defaults(void);

/* Draws the scene at time t (s from the first keyframe, clamped to the clip) into rgb (width *
 * height * 3 bytes, rows top down). HANDS_ERR_INVALID_ARGUMENT for bad options (naming the
 * field) or NULL arguments; HANDS_ERR_NO_MEMORY; HANDS_ERR_INTERNAL when GL fails (the message
 * names the GL error). */
hands_status hands_render_image(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                                double t, unsigned char *rgb, hands_error *err);

/* hands_render_image at keyframe `frame` (0 .. frame_count - 1; for a scene from a timeline,
 * the timeline's frame). HANDS_ERR_INVALID_ARGUMENT for a frame out of range. */
hands_status hands_render_frame(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                                int frame, unsigned char *rgb, hands_error *err);

/* Where a world point (Z up, m) lands in the picture hands_render_image draws with these
 * options at time t: px[2] = column, row (pixels from the top-left corner) in view `view`
 * (0 .. view_count - 1). For tests and overlays. HANDS_ERR_INVALID_ARGUMENT as above. */
hands_status hands_render_project(const hands_render_scene *s, const hands_render_options *o, double t, int view,
                                  const double world[3], double px[2], hands_error *err);

/* ---- files --------------------------------------------------------------------------------- */

/* PNG bytes (8-bit RGB, no interlace, fast compression) of rgb[width * height * 3]: *data
 * malloc'd (free with free()), *size bytes. HANDS_ERR_INVALID_ARGUMENT, HANDS_ERR_NO_MEMORY,
 * HANDS_ERR_INTERNAL when libpng fails. */
hands_status hands_png_encode(const unsigned char *rgb, int width, int height, unsigned char **data, size_t *size,
                              hands_error *err);

/* hands_png_encode written to path (atomically). HANDS_ERR_IO names the path. */
hands_status hands_png_write(const char *path, const unsigned char *rgb, int width, int height, hands_error *err);

/* Reads an 8-bit RGB or RGBA PNG (alpha dropped) into *rgb (malloc'd), *width x *height.
 * HANDS_ERR_IO, HANDS_ERR_PARSE for a file that is no PNG. */
hands_status hands_png_read(const char *path, unsigned char **rgb, int *width, int *height, hands_error *err);

/* Draws every keyframe (fit forced to MOTION, so the cameras stand still) and writes them as
 * dir/frame-00000.png, frame-00001.png ... (dir must exist). *written (may be NULL) receives
 * how many were written. Errors those of hands_render_image and HANDS_ERR_IO naming the file. */
hands_status hands_render_png_sequence(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                                       const char *dir, int *written, hands_error *err);

/* Draws every keyframe (fit MOTION) and pipes the raw frames to Debian's ffmpeg (found on
 * PATH, or the program HANDS_FFMPEG names), which writes an H.264 MP4 at the scene's frame rate
 * (keyframes per second of the clip; 30 for a single frame) to path. Width and height must be
 * even (yuv420p). HANDS_ERR_NOT_FOUND "ffmpeg: not found on PATH (install ffmpeg)" before any
 * drawing; HANDS_ERR_IO when ffmpeg fails (its exit status); errors of hands_render_image.
 * SIGPIPE is ignored while frames are piped (a quitting ffmpeg is an error, not the end of the
 * process) and restored after. */
hands_status hands_render_video(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                                const char *path, int *written, hands_error *err);

/* The ffmpeg program hands_render_video would run (malloc'd path), or NULL when none is found. */
char *hands_render_find_ffmpeg(void);

/* ---- the contact sheet --------------------------------------------------------------------- */

/* What a contact sheet of a plan is drawn from (borrowed for the call). */
typedef struct hands_render_sheet_input {
    const hands_plan *plan;              /* required: hands_plan_make's result (UNREACHABLE too) */
    const hands_hand_model *hand;        /* required: the model the plan is for */
    const hands_arm_model *arm;          /* required (the exporter's; the arm is not drawn) */
    const hands_system_postures *postures; /* the hand's, NULL: computed here */
    const hands_mesh *object;            /* required: the object's mesh in the world, m */
    const hands_scene_support *support;  /* NULL: no table */
    hands_grasp_mode mode;               /* the grasp mode the hands are placed in (the plan's) */
    const hands_plan_part *parts;        /* NULL, or the plan's parts [part_count]: the tiles then
                                            name the thumb's and fingers' surfaces ("-x/+x") */
    int part_count;
} hands_render_sheet_input;

typedef struct hands_render_sheet_options {
    int tile_width, tile_height; /* px, 64 .. 2048; default 256 x 256 */
    int columns;                 /* tiles per row, >= 1; default 6 (a block's 24 in 6 x 4) */
    hands_render_view view;      /* default persp */
    int samples;                 /* as hands_render_options.samples; default -1 */
} hands_render_sheet_options;

hands_render_sheet_options hands_render_sheet_options_defaults(void);

/* One tile per candidate, in index order: the object, the table and the preshaped hand at the
 * candidate's palm pose (the plan's chosen preshape for the chosen one; for the others the
 * preshape of their structure opened to their gap plus 15 mm, placed by hands_plan_place; a
 * rejected candidate whose preshape cannot open that wide shows its two contact points
 * instead), labelled "#index family" (and the surfaces "thumb/fingers" with parts) and, when feasible, "rank R  STRUCTURE  cost C" (the chosen one
 * framed), when untested "untested", when rejected "rejected: TEST" on a washed-out tile.
 * *rgb (malloc'd) of *width x *height; *tiles (may be NULL) the number of tiles drawn.
 * Errors of hands_render_image, hands_render_scene_from_export; HANDS_ERR_INVALID_ARGUMENT. */
hands_status hands_render_plan_sheet(hands_renderer *r, const hands_render_sheet_input *in,
                                     const hands_render_sheet_options *o, unsigned char **rgb, int *width,
                                     int *height, int *tiles, hands_error *err);

#ifdef __cplusplus
}
#endif

#endif /* HANDS_RENDER_H */
