/* PNG (png.c): encoding and reading back give the same pixels; the file is a PNG of the size;
 * bad arguments, a missing folder and a file that is no PNG are refused by name. */
#define _POSIX_C_SOURCE 200809L /* mkstemp */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"

#include "hands/render.h"

static unsigned char *pattern(int w, int h)
{
    unsigned char *p = malloc(3 * (size_t)w * h);
    for (int i = 0; i < 3 * w * h; i++)
        p[i] = (unsigned char)(i * 7 + i / (3 * w) * 13);
    return p;
}

static void test_round_trip(void **state)
{
    (void)state;
    int w = 37, h = 23, rw = 0, rh = 0;
    unsigned char *p = pattern(w, h), *back = NULL;
    char path[] = "/tmp/hands_png_XXXXXX";
    int fd = mkstemp(path);
    close(fd);
    assert_int_equal(hands_png_write(path, p, w, h, NULL), HANDS_OK);
    assert_int_equal(hands_png_read(path, &back, &rw, &rh, NULL), HANDS_OK);
    assert_int_equal(rw, w);
    assert_int_equal(rh, h);
    assert_memory_equal(back, p, 3 * (size_t)w * h);
    unlink(path);
    free(p), free(back);
}

static void test_encode_header(void **state)
{
    (void)state;
    unsigned char *p = pattern(640, 480), *png = NULL;
    size_t n = 0;
    assert_int_equal(hands_png_encode(p, 640, 480, &png, &n, NULL), HANDS_OK);
    assert_true(n > 33);
    assert_memory_equal(png, "\x89PNG\r\n\x1a\n", 8);
    /* IHDR: width and height big-endian at bytes 16 and 20 */
    assert_int_equal(png[16] << 24 | png[17] << 16 | png[18] << 8 | png[19], 640);
    assert_int_equal(png[20] << 24 | png[21] << 16 | png[22] << 8 | png[23], 480);
    free(p), free(png);
}

static void test_errors(void **state)
{
    (void)state;
    unsigned char px[12] = {0}, *out = NULL;
    size_t n;
    int w, h;
    hands_error err;
    assert_int_equal(hands_png_encode(px, 0, 2, &out, &n, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_png_encode(NULL, 2, 2, &out, &n, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_png_write("/nonexistent-dir/x.png", px, 2, 2, &err), HANDS_ERR_IO);
    assert_non_null(strstr(err.message, "/nonexistent-dir/x.png"));
    char path[] = "/tmp/hands_notpng_XXXXXX";
    int fd = mkstemp(path);
    assert_int_equal(write(fd, "hello, not a png", 16), 16);
    close(fd);
    assert_int_equal(hands_png_read(path, &out, &w, &h, &err), HANDS_ERR_PARSE);
    assert_non_null(strstr(err.message, "not a PNG"));
    unlink(path);
    assert_int_equal(hands_png_read("/nonexistent.png", &out, &w, &h, &err), HANDS_ERR_IO);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_round_trip), cmocka_unit_test(test_encode_header),
                                       cmocka_unit_test(test_errors)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
