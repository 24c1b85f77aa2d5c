/* The headless context (gl_context.c): a renderer starts without any display (this test runs
 * with DISPLAY and WAYLAND_DISPLAY unset), names its GL renderer, two live at once and draw in
 * turn on one thread; destroying NULL is a no-op. */
#define _POSIX_C_SOURCE 200809L /* unsetenv */
#include <stdlib.h>

#include "render_fixture.h"

static void test_no_display_needed(void **state)
{
    (void)state;
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    hands_renderer *r = render_fixture_renderer();
    const char *name = hands_renderer_name(r);
    print_message("renderer: %s\n", name);
    assert_true(strlen(name) > 0);
    hands_renderer_destroy(r);
    hands_renderer_destroy(NULL);
    assert_string_equal(hands_renderer_name(NULL), "none");
    assert_int_equal(hands_renderer_create(NULL, NULL), HANDS_ERR_INVALID_ARGUMENT);
}

static void test_two_renderers(void **state)
{
    (void)state;
    render_fixture f;
    render_fixture_make(&f, 1, 0, 1);
    hands_renderer *a = render_fixture_renderer(), *b = render_fixture_renderer();
    hands_render_options o = hands_render_options_defaults();
    o.width = 64, o.height = 48;
    unsigned char pa[3 * 64 * 48], pb[3 * 64 * 48];
    assert_int_equal(hands_render_image(a, f.scene, &o, 0, pa, NULL), HANDS_OK);
    assert_int_equal(hands_render_image(b, f.scene, &o, 0, pb, NULL), HANDS_OK);
    assert_memory_equal(pa, pb, sizeof pa);
    hands_renderer_destroy(a);
    assert_int_equal(hands_render_image(b, f.scene, &o, 0, pb, NULL), HANDS_OK); /* the display outlives a */
    assert_memory_equal(pa, pb, sizeof pa);
    hands_renderer_destroy(b);
    render_fixture_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_no_display_needed), cmocka_unit_test(test_two_renderers)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
