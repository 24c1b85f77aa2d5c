/* Balanced contact forces (balance.c): answers worked out by hand for an antipodal pair, a thumb
 * off the fingers' middle, a finger against the fixed palm, a wedge inside and outside its
 * friction cones, a lone contact; the pulls an antipodal pair and a wedge resist; no allocation. */
#include <math.h>

#include "testutil.h"

#include "sim/balance.h"

static sim_contact contact(double px, double py, double pz, double nx, double ny, double nz, int driven)
{
    sim_contact c = {v3_make(px, py, pz), v3_normalize_or(v3_make(nx, ny, nz), v3_make(0, 0, 1)), driven};
    return c;
}

static double normal_force(const sim_contact *c, v3 f)
{
    return -v3_dot(c->normal, f);
}

static void assert_v3_near(v3 a, double x, double y, double z, double tol)
{
    assert_true(fabs(a.x - x) <= tol && fabs(a.y - y) <= tol && fabs(a.z - z) <= tol);
}

/* Two contacts through the centre: each pushes half, straight in (symmetry), and nothing is left. */
static void test_antipodal_pair(void **state)
{
    (void)state;
    sim_contact c[2] = {contact(1, 0, 0, 1, 0, 0, 1), contact(-1, 0, 0, -1, 0, 0, 1)};
    v3 f[2];
    double r = sim__balance(c, 2, v3_make(0, 0, 0), 0.3, 1, f);
    assert_true(r < 1e-6);
    assert_v3_near(f[0], -0.5, 0, 0, 1e-6);
    assert_v3_near(f[1], 0.5, 0, 0, 1e-6);
}

/* Three fingers on x = +1 at y = -1, 0, 1 against a thumb on x = -1 at y = 0.5, nearly without
 * friction: the x forces give the thumb half of the unit, the torque about z puts the fingers'
 * centre of pressure on the thumb's line: sum y N = 0.5 x 0.5. */
static void test_thumb_off_middle(void **state)
{
    (void)state;
    sim_contact c[4] = {contact(1, -1, 0, 1, 0, 0, 1), contact(1, 0, 0, 1, 0, 0, 1), contact(1, 1, 0, 1, 0, 0, 1),
                        contact(-1, 0.5, 0, -1, 0, 0, 1)};
    v3 f[4];
    double r = sim__balance(c, 4, v3_make(0, 0, 0), 1e-4, 1, f);
    assert_true(r < 1e-3);
    assert_true(fabs(normal_force(&c[3], f[3]) - 0.5) < 1e-3);
    double moment = 0, fingers = 0;
    for (int i = 0; i < 3; i++) {
        moment += c[i].point.y * normal_force(&c[i], f[i]);
        fingers += normal_force(&c[i], f[i]);
        assert_true(normal_force(&c[i], f[i]) >= -1e-12);
    }
    assert_true(fabs(fingers - 0.5) < 1e-3);
    assert_true(fabs(moment - 0.25) < 2e-3);
}

/* A finger presses the object against the palm, which pushes back as hard: the palm's force is
 * free, the finger's is the unit. */
static void test_against_palm(void **state)
{
    (void)state;
    sim_contact c[2] = {contact(1, 0, 0, 1, 0, 0, 1), contact(-1, 0, 0, -1, 0, 0, 0)};
    v3 f[2];
    double r = sim__balance(c, 2, v3_make(0, 0, 0), 0.5, 1, f);
    assert_true(r < 1e-6);
    assert_v3_near(f[0], -1, 0, 0, 1e-6);
    assert_v3_near(f[1], 1, 0, 0, 1e-6);
}

/* Two contacts on a cone's sides (normals tilted 22.6 deg toward the apex, +z): pushing in drives
 * the object toward its base. Friction above tan 22.6 = 0.416 holds it (the 8-edge cone keeps at
 * least cos 22.5 of 0.5 = 0.46); at 0.3 the net force is at least 2 x 0.5 (sin a - 0.3 cos a) =
 * 0.107 whatever the split. (The spread term leaves a little: the upward edges carry the load.) */
static void test_wedge(void **state)
{
    (void)state;
    double a = 22.6 * 3.14159265358979 / 180;
    sim_contact c[2] = {contact(1, 0, 0, cos(a), 0, sin(a), 1), contact(-1, 0, 0, -cos(a), 0, sin(a), 1)};
    v3 f[2];
    assert_true(sim__balance(c, 2, v3_make(0, 0, 0), 0.5, 1, f) < 1e-2);
    double r = sim__balance(c, 2, v3_make(0, 0, 0), 0.3, 1, f);
    assert_true(r > 2 * 0.5 * (sin(a) - 0.3 * cos(a)) - 1e-9);
    assert_true(r < 0.2);
    assert_true(f[0].z + f[1].z < 0); /* toward the base */
}

/* One contact alone cannot balance: its force has a unit normal part, so the net force is >= 1.
 * With no driven contact nothing pushes. */
static void test_unbalanced(void **state)
{
    (void)state;
    sim_contact c[2] = {contact(0, 0, 1, 0, 0, 1, 1), contact(0, 0, -1, 0, 0, -1, 0)};
    v3 f[2];
    assert_true(sim__balance(c, 1, v3_make(0, 0, 0), 0.5, 1, f) >= 1 - 1e-9);
    assert_true(fabs(normal_force(&c[0], f[0]) - 1) < 1e-9);
    c[0].driven = 0;
    assert_true(sim__balance(c, 2, v3_make(0, 0, 0), 0.5, 1, f) == 0);
    assert_v3_near(f[0], 0, 0, 0, 0);
    assert_v3_near(f[1], 0, 0, 0, 0);
}

/* Two fixed parts facing each other across the object (x = +-1) and a digit pushing at y = 1: the
 * fixed parts push back at most as hard as the digit, so their friction along y holds at most
 * 0.5 x 1 of its unit push, and 0.5 is left; were they free, they would squeeze the object with
 * any force and hold it all. */
static void test_fixed_bounded(void **state)
{
    (void)state;
    sim_contact c[3] = {contact(1, 0, 0, 1, 0, 0, 0), contact(-1, 0, 0, -1, 0, 0, 0), contact(0, 1, 0, 0, 1, 0, 1)};
    v3 f[3];
    assert_true(fabs(sim__balance(c, 3, v3_make(0, 0, 0), 0.5, 1, f) - 0.5) < 1e-3);
    assert_true(fabs(normal_force(&c[0], f[0]) + normal_force(&c[1], f[1]) - 1) < 1e-3);
}

/* The torque scale: the same pair at ten times the size, scaled by ten, gives the same forces. */
static void test_scale(void **state)
{
    (void)state;
    sim_contact c[4] = {contact(1, -1, 0, 1, 0, 0, 1), contact(1, 1, 0, 1, 0, 0, 1), contact(-1, 0.3, 0.2, -1, 0, 0, 1),
                        contact(0, 0, 1, 0, 0, 1, 0)};
    sim_contact big[4];
    for (int i = 0; i < 4; i++)
        big[i] = c[i], big[i].point = v3_scale(c[i].point, 10);
    v3 f[4], g[4];
    double r = sim__balance(c, 4, v3_make(0, 0, 0), 0.4, 1, f), rb = sim__balance(big, 4, v3_make(0, 0, 0), 0.4, 10, g);
    assert_true(fabs(r - rb) < 1e-9);
    for (int i = 0; i < 4; i++)
        assert_true(v3_dist(f[i], g[i]) < 1e-9);
}

/* The capacity along one direction, contacts about the origin, torques unscaled. */
static double capacity(const sim_contact *c, int n, double mu, v3 direction, double tolerance)
{
    double r = -1;
    sim__capacity(c, n, v3_make(0, 0, 0), mu, 1, &direction, 1, tolerance, &r);
    return r;
}

/* The pull an antipodal pair resists per newton of grip: across the pinch line friction's
 * worth, mu (both contacts' tangents, torques cancelling); along it the unit itself (the bound of
 * the search: 1023/1024). */
static void test_capacity_pair(void **state)
{
    (void)state;
    sim_contact c[2] = {contact(1, 0, 0, 1, 0, 0, 1), contact(-1, 0, 0, -1, 0, 0, 1)};
    double across = capacity(c, 2, 0.3, v3_make(0, 1, 0), 1e-4);
    assert_true(fabs(across - 0.3) < 2.0 / 1024);
    assert_true(capacity(c, 2, 0.3, v3_make(1, 0, 0), 1e-4) > 1 - 2.0 / 1024);
}

/* The wedge of test_wedge at friction 0.5: toward its base (a pull along -z, the contacts
 * pushing up the slope) each newton of normal force holds mu cos a - sin a = 0.0773; toward the
 * apex sin a + mu cos a = 0.846. */
static void test_capacity_wedge(void **state)
{
    (void)state;
    double a = 22.6 * 3.14159265358979 / 180, mu = 0.5;
    sim_contact c[2] = {contact(1, 0, 0, cos(a), 0, sin(a), 1), contact(-1, 0, 0, -cos(a), 0, sin(a), 1)};
    double down = capacity(c, 2, mu, v3_make(0, 0, -1), 1e-4);
    double up = capacity(c, 2, mu, v3_make(0, 0, 1), 1e-4);
    assert_true(fabs(down - (mu * cos(a) - sin(a))) < 2.0 / 1024);
    assert_true(fabs(up - (mu * cos(a) + sin(a))) < 2.0 / 1024);
    /* both at once: each as alone (the contacts' own balance is solved once for all) */
    v3 both[2] = {v3_make(0, 0, -1), v3_make(0, 0, 1)};
    double r[2];
    sim__capacity(c, 2, v3_make(0, 0, 0), mu, 1, both, 2, 1e-4, r);
    assert_true(r[0] == down && r[1] == up);
}

static void test_no_allocation(void **state)
{
    (void)state;
    sim_contact c[SIM_BALANCE_MAX_CONTACTS];
    for (int i = 0; i < SIM_BALANCE_MAX_CONTACTS; i++) {
        double t = 2 * 3.14159265358979 * i / SIM_BALANCE_MAX_CONTACTS;
        c[i] = contact(cos(t), sin(t), 0.1 * (i % 3), cos(t), sin(t), 0, i % 4 != 0);
    }
    v3 f[SIM_BALANCE_MAX_CONTACTS];
    double r = 1;
    assert_no_allocation(r = sim__balance(c, SIM_BALANCE_MAX_CONTACTS, v3_make(0, 0, 0), 0.5, 1, f));
    assert_true(r < 1e-2);
    /* a pull along the ring's axis is held by friction alone, at 0.2 of the digits' unit and of
       the fixed parts' (at most as much): 0.4 */
    assert_no_allocation(r = capacity(c, SIM_BALANCE_MAX_CONTACTS, 0.2, v3_make(0, 0, 1), 1e-3));
    assert_true(fabs(r - 0.4) < 3.0 / 1024);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_antipodal_pair), cmocka_unit_test(test_thumb_off_middle),
        cmocka_unit_test(test_against_palm),   cmocka_unit_test(test_wedge),
        cmocka_unit_test(test_unbalanced),     cmocka_unit_test(test_scale),
        cmocka_unit_test(test_capacity_pair),  cmocka_unit_test(test_capacity_wedge),
        cmocka_unit_test(test_fixed_bounded),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
