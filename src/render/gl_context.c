/* The headless OpenGL context: EGL on Mesa's surfaceless platform, so that pictures need no
 * display and no window system. Mesa picks a GPU's driver when a render node is there, else
 * llvmpipe. Every failure names what is missing, since that is what the user has to install. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "render/gl_internal.h"

#ifndef EGL_PLATFORM_SURFACELESS_MESA
#define EGL_PLATFORM_SURFACELESS_MESA 0x31DD
#endif

static int has_word(const char *list, const char *word)
{
    size_t n = strlen(word);
    for (const char *p = list; p && (p = strstr(p, word)) != NULL; p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return 1;
    return 0;
}

static hands_status open_display(rs_gl *g, hands_error *err)
{
    const char *ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_word(ext, "EGL_MESA_platform_surfaceless"))
        return hands__fail(err, HANDS_ERR_NOT_FOUND,
                           "EGL: no surfaceless platform (EGL_MESA_platform_surfaceless; install libegl-mesa0)");
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_display)
        return hands__fail(err, HANDS_ERR_NOT_FOUND, "EGL: no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
    g->dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint major = 0, minor = 0;
    if (g->dpy == EGL_NO_DISPLAY || !eglInitialize(g->dpy, &major, &minor)) {
        g->dpy = EGL_NO_DISPLAY;
        return hands__fail(err, HANDS_ERR_NOT_FOUND,
                           "EGL: cannot initialize the surfaceless display (error 0x%04x; no GL driver: install "
                           "libgl1-mesa-dri)",
                           (unsigned)eglGetError());
    }
    return HANDS_OK;
}

static hands_status make_context(rs_gl *g, hands_error *err)
{
    if (!eglBindAPI(EGL_OPENGL_API))
        return hands__fail(err, HANDS_ERR_NOT_FOUND, "EGL: no desktop OpenGL API (error 0x%04x)",
                           (unsigned)eglGetError());
    const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig cfg = NULL;
    EGLint n = 0;
    int no_config = has_word(eglQueryString(g->dpy, EGL_EXTENSIONS), "EGL_KHR_no_config_context");
    if (!no_config && (!eglChooseConfig(g->dpy, want, &cfg, 1, &n) || n < 1))
        return hands__fail(err, HANDS_ERR_NOT_FOUND, "EGL: no OpenGL configuration");
    const EGLint attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    g->ctx = eglCreateContext(g->dpy, no_config ? (EGLConfig)0 : cfg, EGL_NO_CONTEXT, attrs);
    if (g->ctx == EGL_NO_CONTEXT)
        return hands__fail(err, HANDS_ERR_NOT_FOUND,
                           "OpenGL 3.3 core: no context (error 0x%04x; no GL driver: install libgl1-mesa-dri)",
                           (unsigned)eglGetError());
    return rs_gl_current(g, err);
}

hands_status rs_gl_current(rs_gl *g, hands_error *err)
{
    if (eglGetCurrentContext() == g->ctx)
        return HANDS_OK;
    if (!eglMakeCurrent(g->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, g->ctx))
        return hands__fail(err, HANDS_ERR_NOT_FOUND, "EGL: cannot make the context current without a surface "
                                                     "(EGL_KHR_surfaceless_context, error 0x%04x)",
                           (unsigned)eglGetError());
    return HANDS_OK;
}

hands_status rs_gl_create(rs_gl **out, hands_error *err)
{
    rs_gl *g = calloc(1, sizeof *g);
    if (!g)
        return hands__fail(err, HANDS_ERR_NO_MEMORY, "render: no memory");
    g->dpy = EGL_NO_DISPLAY;
    g->ctx = EGL_NO_CONTEXT;
    hands_status st = open_display(g, err);
    if (st == HANDS_OK)
        st = make_context(g, err);
    if (st == HANDS_OK) {
        const char *name = (const char *)glGetString(GL_RENDERER);
        snprintf(g->name, sizeof g->name, "%s", name ? name : "unknown");
        g->software = strstr(g->name, "llvmpipe") || strstr(g->name, "softpipe") || strstr(g->name, "swrast");
        st = rs_gl_setup(g, err);
    }
    if (st != HANDS_OK) {
        rs_gl_destroy(g);
        return st;
    }
    *out = g;
    return HANDS_OK;
}

void rs_gl_destroy(rs_gl *g)
{
    if (!g)
        return;
    if (g->ctx != EGL_NO_CONTEXT && rs_gl_current(g, NULL) == HANDS_OK)
        rs_gl_teardown(g);
    if (g->dpy != EGL_NO_DISPLAY) {
        eglMakeCurrent(g->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (g->ctx != EGL_NO_CONTEXT)
            eglDestroyContext(g->dpy, g->ctx);
        /* No eglTerminate: the display is the process's, shared with every other renderer and
         * with any other EGL user in the process, which terminating it would break. Mesa keeps
         * the driver loaded until exit. */
    }
    free(g->row);
    free(g);
}

const char *rs_gl_name(const rs_gl *g) { return g->name; }
