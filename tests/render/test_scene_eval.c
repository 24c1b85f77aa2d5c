/* Posing (scene_eval.c): the cube's drawn bounds are the cube at the timeline's object pose in
 * our Z-up world (turned back from the file's Y up), at the keyframes and linearly between them;
 * the skinned hand's bounds enclose the model's joints at every keyframe (the skin follows the
 * skeleton the exporter wrote), and so do the default hand's limb meshes. */
#include <math.h>

#include "render_fixture.h"

#include "render/render_internal.h"

#define FRAMES 5

/* The world box of the fixture's 2 cm half-size cube at frame i's pose (turned about z). */
static void cube_box(const hands_timeline_frame *fr, double *lo, double *hi)
{
    double a = 2 * atan2(fr->object.rot.z, fr->object.rot.w), e = 0.02 * (fabs(cos(a)) + fabs(sin(a)));
    double c[3] = {fr->object.pos.x, fr->object.pos.y, fr->object.pos.z}, h[3] = {e, e, 0.02};
    for (int k = 0; k < 3; k++)
        lo[k] = c[k] - h[k], hi[k] = c[k] + h[k];
}

static void test_object_at_its_pose(void **state)
{
    (void)state;
    render_fixture f;
    render_fixture_make(&f, FRAMES, 1, 1);
    for (int i = 0; i < FRAMES; i++) {
        double lo[3], hi[3], elo[3], ehi[3];
        double t = hands_render_scene_frame_time(f.scene, i);
        assert_int_equal(hands_render_scene_part_bounds(f.scene, HANDS_RENDER_OBJECT, t, lo, hi, NULL), HANDS_OK);
        cube_box(&f.a.timeline->frames[i], elo, ehi);
        for (int k = 0; k < 3; k++) {
            assert_near(lo[k], elo[k], 1e-5);
            assert_near(hi[k], ehi[k], 1e-5);
        }
    }
    /* half way between keyframes 1 and 2 the lift is half way too (linear keys) */
    double lo[3], hi[3];
    double t = 0.5 * (hands_render_scene_frame_time(f.scene, 1) + hands_render_scene_frame_time(f.scene, 2));
    assert_int_equal(hands_render_scene_part_bounds(f.scene, HANDS_RENDER_OBJECT, t, lo, hi, NULL), HANDS_OK);
    double z = 0.5 * (f.a.timeline->frames[1].object.pos.z + f.a.timeline->frames[2].object.pos.z);
    assert_near(0.5 * (lo[2] + hi[2]), z, 1e-5);
    render_fixture_free(&f);
}

static void hand_encloses_joints(int rig)
{
    render_fixture f;
    render_fixture_make(&f, FRAMES, rig, 1);
    for (int i = 0; i < FRAMES; i++) {
        double lo[3], hi[3];
        hands_vec3 j[HANDS_JOINT_COUNT];
        fixture_joints(&f.a, i, j);
        double t = hands_render_scene_frame_time(f.scene, i);
        assert_int_equal(hands_render_scene_part_bounds(f.scene, HANDS_RENDER_HAND, t, lo, hi, NULL), HANDS_OK);
        for (int k = 0; k < HANDS_JOINT_COUNT; k++) {
            const double p[3] = {j[k].x, j[k].y, j[k].z};
            for (int a = 0; a < 3; a++) {
                assert_true(p[a] >= lo[a] - 0.002);
                assert_true(p[a] <= hi[a] + 0.002);
            }
        }
        assert_true(hi[0] - lo[0] < 0.3 && hi[1] - lo[1] < 0.3 && hi[2] - lo[2] < 0.3); /* a hand, not a room */
    }
    render_fixture_free(&f);
}

static void test_skin_encloses_joints(void **state)
{
    (void)state;
    hand_encloses_joints(1);
}

static void test_limbs_enclose_joints(void **state)
{
    (void)state;
    hand_encloses_joints(0);
}

static void test_draw_list(void **state)
{
    (void)state;
    render_fixture f;
    render_fixture_make(&f, 2, 1, 1);
    rs_draw d = {0};
    assert_int_equal(rs_eval(f.scene, 0, &d, NULL), HANDS_OK);
    assert_int_equal(d.vertex_count, f.scene->draw_vertices);
    assert_int_equal(d.index_count, f.scene->draw_indices);
    for (int i = 0; i < d.index_count; i++)
        assert_true(d.idx[i] < (uint32_t)d.vertex_count);
    for (int i = 0; i < d.vertex_count; i += 97)
        assert_near(glm_vec3_norm(d.v[i].n), 1.0, 1e-4);
    assert_near(rs_clamp_time(f.scene, -1), 0, 0);
    assert_near(rs_clamp_time(f.scene, 99), f.scene->duration, 0);
    rs_draw_free(&d);
    render_fixture_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_object_at_its_pose), cmocka_unit_test(test_skin_encloses_joints),
                                       cmocka_unit_test(test_limbs_enclose_joints), cmocka_unit_test(test_draw_list)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
