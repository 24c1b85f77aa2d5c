/* Motion as pictures: every keyframe as a PNG sequence, or piped raw to Debian's ffmpeg for an
 * MP4. The cameras are framed on the whole motion so that they stand still. ffmpeg is looked up
 * before anything is drawn, so that a missing program is reported at once and by name. */
#define _POSIX_C_SOURCE 200809L /* popen, pclose, strdup, access */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/error.h"
#include "render/render_internal.h"

static int executable(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) && access(path, X_OK) == 0;
}

char *hands_render_find_ffmpeg(void)
{
    const char *env = getenv("HANDS_FFMPEG");
    if (env && *env)
        return executable(env) ? strdup(env) : NULL;
    const char *path = getenv("PATH");
    if (!path)
        path = "/usr/bin:/bin";
    for (const char *p = path; *p;) {
        size_t n = strcspn(p, ":");
        char *cand = malloc(n + 8);
        if (!cand)
            return NULL;
        snprintf(cand, n + 8, "%.*s/ffmpeg", (int)n, n ? p : ".");
        if (executable(cand))
            return cand;
        free(cand);
        p += n + (p[n] == ':');
    }
    return NULL;
}

hands_status hands_render_png_sequence(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                                       const char *dir, int *written, hands_error *err)
{
    if (written)
        *written = 0;
    if (!r || !s || !o || !dir)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "frames: NULL argument");
    struct stat sb;
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return hands__fail(err, HANDS_ERR_IO, "%s: no such folder", dir);
    hands_render_options m;
    hands_status st = rs_motion_options(s, o, &m, err);
    if (st != HANDS_OK)
        return st;
    unsigned char *rgb = malloc(3 * (size_t)o->width * (size_t)o->height);
    char *path = malloc(strlen(dir) + 32);
    st = rgb && path ? HANDS_OK : hands__fail(err, HANDS_ERR_NO_MEMORY, "frames: no memory");
    int n = hands_render_scene_frame_count(s);
    for (int k = 0; st == HANDS_OK && k < n; k++) {
        st = hands_render_frame(r, s, &m, k, rgb, err);
        sprintf(path, "%s/frame-%05d.png", dir, k);
        if (st == HANDS_OK)
            st = hands_png_write(path, rgb, o->width, o->height, err);
        if (st == HANDS_OK && written)
            *written = k + 1;
    }
    free(rgb), free(path);
    return st;
}

/* The shell command: the program and output path single-quoted (a quote inside as '\''). */
static char *command(const char *ffmpeg, const char *out, int w, int h, double fps)
{
    size_t n = 4 * (strlen(ffmpeg) + strlen(out)) + 512;
    char *cmd = malloc(n), *q = cmd;
    if (!cmd)
        return NULL;
    const char *parts[2] = {ffmpeg, out};
    for (int i = 0; i < 2; i++) {
        *q++ = '\'';
        for (const char *p = parts[i]; *p; p++) {
            if (*p == '\'') {
                memcpy(q, "'\\''", 4);
                q += 4;
            } else
                *q++ = *p;
        }
        *q++ = '\'';
        *q = '\0';
        if (i == 0)
            q += snprintf(q, n - (size_t)(q - cmd),
                          " -hide_banner -loglevel error -nostdin -y -f rawvideo -pix_fmt rgb24 -s %dx%d -r %.6g"
                          " -i - -an -c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p -movflags +faststart ",
                          w, h, fps);
    }
    return cmd;
}

static double scene_fps(const hands_render_scene *s)
{
    int n = hands_render_scene_frame_count(s);
    double d = hands_render_scene_duration(s);
    return n > 1 && d > 0 ? (n - 1) / d : 30.0;
}

/* Draws and pipes every frame; a write failure means ffmpeg quit (pclose says why). */
static hands_status pipe_frames(hands_renderer *r, const hands_render_scene *s, const hands_render_options *m,
                                FILE *p, unsigned char *rgb, int *written, hands_error *err)
{
    size_t bytes = 3 * (size_t)m->width * (size_t)m->height;
    int n = hands_render_scene_frame_count(s);
    for (int k = 0; k < n; k++) {
        hands_status st = hands_render_frame(r, s, m, k, rgb, err);
        if (st != HANDS_OK)
            return st;
        if (fwrite(rgb, 1, bytes, p) != bytes)
            return hands__fail(err, HANDS_ERR_IO, "ffmpeg: stopped taking frames at frame %d", k);
        if (written)
            *written = k + 1;
    }
    return HANDS_OK;
}

hands_status hands_render_video(hands_renderer *r, const hands_render_scene *s, const hands_render_options *o,
                                const char *path, int *written, hands_error *err)
{
    if (written)
        *written = 0;
    if (!r || !s || !o || !path)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "video: NULL argument");
    if (o->width % 2 || o->height % 2)
        return hands__fail(err, HANDS_ERR_INVALID_ARGUMENT, "video: %d x %d: width and height must be even",
                           o->width, o->height);
    char *ffmpeg = hands_render_find_ffmpeg();
    if (!ffmpeg)
        return hands__fail(err, HANDS_ERR_NOT_FOUND, "ffmpeg: not found on PATH (install ffmpeg)");
    hands_render_options m;
    hands_status st = rs_motion_options(s, o, &m, err);
    if (st != HANDS_OK) {
        free(ffmpeg);
        return st;
    }
    char *cmd = command(ffmpeg, path, o->width, o->height, scene_fps(s));
    unsigned char *rgb = malloc(3 * (size_t)o->width * (size_t)o->height);
    free(ffmpeg);
    st = cmd && rgb ? HANDS_OK : hands__fail(err, HANDS_ERR_NO_MEMORY, "video: no memory");
    /* a quitting ffmpeg must turn into a write error here, not kill the caller */
    void (*old)(int) = signal(SIGPIPE, SIG_IGN);
    FILE *p = st == HANDS_OK ? popen(cmd, "w") : NULL;
    if (st == HANDS_OK && !p)
        st = hands__fail(err, HANDS_ERR_IO, "ffmpeg: cannot start (%s)", strerror(errno));
    if (p) {
        st = pipe_frames(r, s, &m, p, rgb, written, err);
        int rc = pclose(p);
        if (st != HANDS_ERR_NO_MEMORY && st != HANDS_ERR_INTERNAL && st != HANDS_ERR_INVALID_ARGUMENT &&
            (rc == -1 || !WIFEXITED(rc) || WEXITSTATUS(rc) != 0))
            st = hands__fail(err, HANDS_ERR_IO, "ffmpeg: failed writing %s (exit status %d)", path,
                             rc == -1 ? -1 : WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc));
    }
    signal(SIGPIPE, old);
    free(cmd), free(rgb);
    return st;
}
