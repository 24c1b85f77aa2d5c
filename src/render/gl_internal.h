/* Internal: the GL side's state, shared by the context (gl_context.c) and the drawing
 * (gl_draw.c). OpenGL 3.3 core entry points come from libOpenGL (glvnd) directly. */
#ifndef HANDS_SRC_RENDER_GL_INTERNAL_H
#define HANDS_SRC_RENDER_GL_INTERNAL_H

#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include "render/render_internal.h"

#define RS_SHADOW_SIZE 1024

struct rs_gl {
    EGLDisplay dpy;
    EGLContext ctx;
    char name[128];
    int max_samples;
    int software;   /* llvmpipe / softpipe: the CPU draws */
    /* programs */
    GLuint lit, depth, dots, bg, fxaa;
    GLuint vao, vbo, ibo, dot_vao, dot_vbo, bg_vao;
    size_t vbo_bytes, ibo_bytes;
    /* framebuffers: multisampled colour + depth, the resolved colour, the shadow map */
    GLuint fbo_ms, rb_color_ms, rb_depth_ms, fbo_tex, tex_color, rb_depth, fbo, rb_color;
    int fb_w, fb_h, fb_samples;
    GLuint shadow_fbo, shadow_tex;
    unsigned char *row; /* one row, for flipping the read-back picture */
    size_t row_cap;
};

/* gl_draw.c: the programs, buffers and shadow map of a new context; released with it. */
hands_status rs_gl_setup(rs_gl *g, hands_error *err);
void rs_gl_teardown(rs_gl *g);
/* Makes g's context current on this thread. */
hands_status rs_gl_current(rs_gl *g, hands_error *err);

#endif
