/* The motion timeline: creation and its limits, frame times, phases, contacts, and the checks
 * the exporters rely on (each failure naming the frame and field). */
#include <math.h>
#include <string.h>

#include "testutil.h"

#include "hands/timeline.h"

static void test_create(void **state)
{
    (void)state;
    hands_timeline *t = NULL;
    assert_int_equal(hands_timeline_create(31, 30, &t, NULL), HANDS_OK);
    assert_int_equal(t->frame_count, 31);
    assert_near(t->fps, 30, 0);
    for (int i = 0; i < 31; i++) {
        assert_near(t->frames[i].time, i / 30.0, 1e-15);
        assert_near(t->frames[i].palm.rot.w, 1, 0);
        assert_near(t->frames[i].object.rot.w, 1, 0);
    }
    assert_near(hands_timeline_duration(t), 1.0, 1e-12);
    assert_int_equal(t->phase_count, 0);
    assert_int_equal(t->contact_count, 0);
    assert_int_equal(hands_timeline_validate(t, NULL), HANDS_OK);
    hands_timeline_destroy(t);
    hands_timeline_destroy(NULL);

    assert_int_equal(hands_timeline_create(1, 24, &t, NULL), HANDS_OK);
    assert_near(hands_timeline_duration(t), 0, 0);
    hands_timeline_destroy(t);
}

static void test_create_refuses(void **state)
{
    (void)state;
    hands_timeline *t = (hands_timeline *)&t; /* must stay untouched */
    hands_timeline *const before = t;
    hands_error err;
    assert_int_equal(hands_timeline_create(0, 30, &t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame_count 0"));
    assert_int_equal(hands_timeline_create(HANDS_TIMELINE_MAX_FRAMES + 1, 30, &t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_timeline_create(10, 0, &t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "fps"));
    assert_int_equal(hands_timeline_create(10, NAN, &t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_timeline_create(10, 30, NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_ptr_equal(t, before);
}

static void test_phases(void **state)
{
    (void)state;
    hands_timeline *t = NULL;
    hands_error err;
    assert_int_equal(hands_timeline_create(10, 30, &t, NULL), HANDS_OK);
    static const char *const names[] = {"approach", "preshape", "close", "hold", "lift", "place"};
    for (int i = 0; i < 6; i++)
        assert_int_equal(hands_timeline_add_phase(t, names[i], 0.1 * i, 0.1 * i + 0.05, &err), HANDS_OK);
    const hands_timeline_phase *p = hands_timeline_find_phase(t, "hold");
    assert_non_null(p);
    assert_string_equal(p->name, "hold");
    assert_near(p->start, 0.3, 1e-15);
    assert_near(p->end, 0.35, 1e-15);
    assert_null(hands_timeline_find_phase(t, "wave"));
    assert_int_equal(hands_timeline_add_phase(t, "wave", 0, 1, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "'wave'"));
    assert_int_equal(hands_timeline_add_phase(t, "hold", 0.5, 0.4, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_timeline_add_phase(t, "hold", -1, 0.4, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_timeline_add_phase(t, "hold", 0, NAN, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_timeline_add_phase(t, "hold", 0, 1, &err), HANDS_OK);
    assert_int_equal(hands_timeline_add_phase(t, "lift", 0, 1, &err), HANDS_OK);
    assert_int_equal(t->phase_count, HANDS_TIMELINE_MAX_PHASES);
    assert_int_equal(hands_timeline_add_phase(t, "lift", 0, 1, &err), HANDS_ERR_LIMIT);
    hands_timeline_destroy(t);
}

static void test_contacts(void **state)
{
    (void)state;
    hands_timeline *t = NULL;
    hands_error err;
    assert_int_equal(hands_timeline_create(2, 30, &t, NULL), HANDS_OK);
    hands_timeline_contact c = {HANDS_INDEX, 3, {0.01, 0.02, 0.03}, {0, 0, 1}, 1e-4};
    assert_int_equal(hands_timeline_add_contact(t, &c, &err), HANDS_OK);
    assert_int_equal(t->contact_count, 1);
    assert_int_equal(t->contacts[0].digit, HANDS_INDEX);
    assert_int_equal(t->contacts[0].link, 3);
    assert_near(t->contacts[0].point.y, 0.02, 0);
    c.digit = -1; /* the palm */
    assert_int_equal(hands_timeline_add_contact(t, &c, &err), HANDS_OK);
    c.digit = 5;
    assert_int_equal(hands_timeline_add_contact(t, &c, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "digit 5"));
    c.digit = 0, c.depth = INFINITY;
    assert_int_equal(hands_timeline_add_contact(t, &c, &err), HANDS_ERR_INVALID_ARGUMENT);
    c.depth = 0;
    while (t->contact_count < HANDS_TIMELINE_MAX_CONTACTS)
        assert_int_equal(hands_timeline_add_contact(t, &c, NULL), HANDS_OK);
    assert_int_equal(hands_timeline_add_contact(t, &c, &err), HANDS_ERR_LIMIT);
    hands_timeline_destroy(t);
}

/* Each broken field is found and named with its frame. */
static void test_validate(void **state)
{
    (void)state;
    hands_timeline *t = NULL;
    hands_error err;
    assert_int_equal(hands_timeline_create(20, 30, &t, NULL), HANDS_OK);
    hands_timeline_frame *f = &t->frames[12], keep = *f;

    f->arm[3] = NAN;
    assert_int_equal(hands_timeline_validate(t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame 12: arm[3]"));
    *f = keep, f->hand.q[7] = INFINITY;
    assert_int_equal(hands_timeline_validate(t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame 12: hand.q[7]"));
    *f = keep, f->palm.rot.w = 0.5;
    assert_int_equal(hands_timeline_validate(t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame 12: palm.rot"));
    *f = keep, f->object.pos.z = NAN;
    assert_int_equal(hands_timeline_validate(t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame 12: object.pos"));
    *f = keep, f->aperture = NAN;
    assert_int_equal(hands_timeline_validate(t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "aperture"));
    *f = keep, f->time = t->frames[11].time;
    assert_int_equal(hands_timeline_validate(t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(err.message, "frame 12: time"));
    *f = keep;
    assert_int_equal(hands_timeline_validate(t, &err), HANDS_OK);
    t->fps = 0;
    assert_int_equal(hands_timeline_validate(t, &err), HANDS_ERR_INVALID_ARGUMENT);
    assert_int_equal(hands_timeline_validate(NULL, &err), HANDS_ERR_INVALID_ARGUMENT);
    hands_timeline_destroy(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_create),   cmocka_unit_test(test_create_refuses), cmocka_unit_test(test_phases),
        cmocka_unit_test(test_contacts), cmocka_unit_test(test_validate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
