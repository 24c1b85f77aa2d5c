/* Motion as pictures (video.c): a PNG sequence has one file per keyframe, each the asked size;
 * the video goes through ffmpeg (an MP4 file of every keyframe); no ffmpeg, an ffmpeg that
 * fails, odd sizes and missing folders are refused by name. */
#define _POSIX_C_SOURCE 200809L /* setenv, mkdtemp */
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "render_fixture.h"

#define FRAMES 6

static hands_renderer *R;
static render_fixture F;

static int setup(void **state)
{
    (void)state;
    R = render_fixture_renderer();
    render_fixture_make(&F, FRAMES, 0, 1);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    render_fixture_free(&F);
    hands_renderer_destroy(R);
    return 0;
}

static hands_render_options small(void)
{
    hands_render_options o = hands_render_options_defaults();
    o.width = 96, o.height = 64;
    return o;
}

static void test_png_sequence(void **state)
{
    (void)state;
    char dir[] = "/tmp/hands_frames_XXXXXX", path[64];
    assert_non_null(mkdtemp(dir));
    hands_render_options o = small();
    int n = 0;
    assert_int_equal(hands_render_png_sequence(R, F.scene, &o, dir, &n, NULL), HANDS_OK);
    assert_int_equal(n, FRAMES);
    for (int k = 0; k <= FRAMES; k++) {
        snprintf(path, sizeof path, "%s/frame-%05d.png", dir, k);
        unsigned char *rgb = NULL;
        int w, h;
        hands_status st = hands_png_read(path, &rgb, &w, &h, NULL);
        if (k == FRAMES) {
            assert_int_equal(st, HANDS_ERR_IO); /* no more than the keyframes */
            break;
        }
        assert_int_equal(st, HANDS_OK);
        assert_int_equal(w, 96);
        assert_int_equal(h, 64);
        free(rgb);
        unlink(path);
    }
    rmdir(dir);
    hands_error err;
    assert_int_equal(hands_render_png_sequence(R, F.scene, &o, "/nonexistent-dir", &n, &err), HANDS_ERR_IO);
    assert_non_null(strstr(err.message, "/nonexistent-dir"));
}

static void test_video(void **state)
{
    (void)state;
    char *ffmpeg = hands_render_find_ffmpeg();
    if (!ffmpeg)
        fail_msg("ffmpeg is not installed (scripts/install-deps installs it)");
    free(ffmpeg);
    char path[] = "/tmp/hands_video_XXXXXX";
    int fd = mkstemp(path);
    close(fd);
    char mp4[64];
    snprintf(mp4, sizeof mp4, "%s.mp4", path);
    hands_render_options o = small();
    int n = 0;
    assert_int_equal(hands_render_video(R, F.scene, &o, mp4, &n, NULL), HANDS_OK);
    assert_int_equal(n, FRAMES);
    struct stat st;
    assert_int_equal(stat(mp4, &st), 0);
    assert_true(st.st_size > 100);
    unlink(mp4), unlink(path);
}

static void test_video_refused(void **state)
{
    (void)state;
    hands_render_options o = small();
    hands_error err;
    int n = -1;
    o.width = 95;
    assert_int_equal(hands_render_video(R, F.scene, &o, "/tmp/x.mp4", &n, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(n, 0);
    o = small();
    setenv("HANDS_FFMPEG", "/nonexistent/ffmpeg", 1);
    assert_int_equal(hands_render_video(R, F.scene, &o, "/tmp/x.mp4", &n, &err), HANDS_ERR_NOT_FOUND);
    assert_non_null(strstr(err.message, "ffmpeg"));
    setenv("HANDS_FFMPEG", "/bin/false", 1); /* starts, takes nothing, fails */
    assert_int_equal(hands_render_video(R, F.scene, &o, "/tmp/x.mp4", &n, &err), HANDS_ERR_IO);
    assert_non_null(strstr(err.message, "ffmpeg"));
    unsetenv("HANDS_FFMPEG");
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_png_sequence), cmocka_unit_test(test_video),
                                       cmocka_unit_test(test_video_refused)};
    return cmocka_run_group_tests(tests, setup, teardown);
}
