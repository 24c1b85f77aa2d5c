/* Drawing (gl_draw.c): the shadow only darkens (the table beside the hand); the anti-aliasing
 * modes (MSAA, and the default: FXAA on llvmpipe) change the picture, but only in a small part
 * of it (its edges); washed-out pictures are grey; contact dots are red
 * where the contact projects, and only when asked. */
#include <math.h>

#include "render_fixture.h"

#define W 320
#define H 240

static hands_renderer *R;
static render_fixture F;

static int setup(void **state)
{
    (void)state;
    R = render_fixture_renderer();
    render_fixture_make(&F, 1, 1, 1);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    render_fixture_free(&F);
    hands_renderer_destroy(R);
    return 0;
}

static unsigned char *draw(const hands_render_options *o)
{
    unsigned char *rgb = malloc(3 * W * H);
    assert_int_equal(hands_render_image(R, F.scene, o, 0, rgb, NULL), HANDS_OK);
    return rgb;
}

static hands_render_options base(void)
{
    hands_render_options o = hands_render_options_defaults();
    o.width = W, o.height = H, o.labels = false;
    return o;
}

static double lum(const unsigned char *p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

static void test_shadow_darkens(void **state)
{
    (void)state;
    hands_render_options o = base();
    o.samples = 0;
    unsigned char *lit = draw(&o);
    o.shadows = false;
    unsigned char *flat = draw(&o);
    int darker = 0, lighter = 0;
    for (int i = 0; i < W * H; i++) {
        double d = lum(lit + 3 * i) - lum(flat + 3 * i);
        darker += d < -20, lighter += d > 1;
    }
    print_message("%d pixels in shadow, %d lighter\n", darker, lighter);
    assert_true(darker > W * H / 100);
    assert_int_equal(lighter, 0);
    free(lit), free(flat);
}

/* Channel values that differ by more than a little between two pictures. */
static int count_changes(const unsigned char *a, const unsigned char *b)
{
    int n = 0;
    for (int i = 0; i < 3 * W * H; i++)
        n += abs(a[i] - b[i]) > 8;
    return n;
}

static void test_antialiasing(void **state)
{
    (void)state;
    hands_render_options o = base();
    o.samples = 0;
    unsigned char *none = draw(&o);
    o.samples = 4;
    unsigned char *msaa = draw(&o);
    o.samples = -1;
    unsigned char *best = draw(&o);
    int dm = count_changes(none, msaa), db = count_changes(none, best);
    print_message("MSAA changes %d channel values, the default (%s) %d\n", dm, hands_renderer_name(R), db);
    assert_true(dm > 50 && dm < 3 * W * H / 5);
    assert_true(db > 50 && db < 3 * W * H / 5);
    free(none), free(msaa), free(best);
}

static void test_grey(void **state)
{
    (void)state;
    hands_render_options o = base();
    o.grey = 1;
    unsigned char *g = draw(&o);
    int coloured = 0;
    for (int i = 0; i < W * H; i++) {
        const unsigned char *p = g + 3 * i;
        coloured += abs(p[0] - p[1]) > 3 || abs(p[1] - p[2]) > 3;
    }
    assert_true(coloured < W * H / 200); /* only the contact dots, and none are shown */
    free(g);
}

static void test_contact_dots(void **state)
{
    (void)state;
    double lo[3], hi[3], px[2];
    assert_int_equal(hands_render_scene_part_bounds(F.scene, HANDS_RENDER_OBJECT, 0, lo, hi, NULL), HANDS_OK);
    hands_vec3 c = {0.5 * (lo[0] + hi[0]), lo[1], 0.5 * (lo[2] + hi[2])}; /* the cube's front face */
    assert_int_equal(hands_render_scene_set_contacts(F.scene, &c, 1, NULL), HANDS_OK);
    hands_render_options o = base();
    o.views[0] = HANDS_VIEW_FRONT;
    unsigned char *off = draw(&o);
    o.contacts = true;
    unsigned char *on = draw(&o);
    assert_int_equal(hands_render_project(F.scene, &o, 0, 0, (const double[3]){c.x, c.y, c.z}, px, NULL), HANDS_OK);
    const unsigned char *p = on + 3 * ((int)px[1] * W + (int)px[0]), *q = off + 3 * ((int)px[1] * W + (int)px[0]);
    assert_true(p[0] > 200 && p[1] < 60 && p[2] < 60);
    assert_false(q[0] > 200 && q[1] < 60 && q[2] < 60);
    assert_int_equal(hands_render_scene_set_contacts(F.scene, NULL, 0, NULL), HANDS_OK);
    free(off), free(on);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_shadow_darkens), cmocka_unit_test(test_antialiasing),
                                       cmocka_unit_test(test_grey), cmocka_unit_test(test_contact_dots)};
    return cmocka_run_group_tests(tests, setup, teardown);
}
