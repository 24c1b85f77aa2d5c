/* The bitmap font (font.c): text is drawn in its ink inside its measured box and nowhere else,
 * scaled glyphs are scale times larger, the plate darkens around it, text past the picture's
 * edge is clipped, characters outside ASCII draw as '?'. */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "render/render_internal.h"

#define W 120
#define H 40

static const unsigned char INK[3] = {255, 0, 0};

static int count_ink(const unsigned char *rgb, int x0, int y0, int x1, int y1)
{
    int n = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int inside = x >= x0 && x < x1 && y >= y0 && y < y1;
            if (!memcmp(rgb + 3 * (y * W + x), INK, 3))
                n += inside ? 1 : -100000;
        }
    return n;
}

static void test_ink_in_box(void **state)
{
    (void)state;
    unsigned char rgb[3 * W * H];
    memset(rgb, 255, sizeof rgb);
    assert_int_equal(rs_text_width("AB", 1), 11);
    rs_text(rgb, W, H, 5, 5, 1, "AB", INK, NULL);
    int n1 = count_ink(rgb, 5, 5, 5 + 11, 5 + 7);
    assert_true(n1 > 20);
    memset(rgb, 255, sizeof rgb);
    rs_text(rgb, W, H, 5, 5, 2, "AB", INK, NULL);
    assert_int_equal(count_ink(rgb, 5, 5, 5 + 22, 5 + 14), 4 * n1);
}

static void test_plate_and_clip(void **state)
{
    (void)state;
    unsigned char rgb[3 * W * H];
    static const unsigned char dark[3] = {0, 0, 0};
    memset(rgb, 255, sizeof rgb);
    rs_text(rgb, W, H, 100, 30, 2, "hands 0.1", INK, dark); /* runs off the right and bottom */
    assert_true(rgb[3 * (29 * W + 99)] < 255);             /* the plate, above-left of the text */
    assert_int_equal(rgb[3 * (5 * W + 5)], 255);            /* nothing far from it */
    memset(rgb, 255, sizeof rgb);
    rs_text(rgb, W, H, 5, 5, 1, "\x01", INK, NULL);
    unsigned char q[3 * W * H];
    memset(q, 255, sizeof q);
    rs_text(q, W, H, 5, 5, 1, "?", INK, NULL);
    assert_memory_equal(rgb, q, sizeof q);
    assert_int_equal(rs_text_width("", 3), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_ink_in_box), cmocka_unit_test(test_plate_and_clip)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
