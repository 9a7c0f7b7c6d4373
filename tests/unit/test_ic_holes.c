/* test_ic_holes.c - splitting corrections into balancing holes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>
#include <string.h>

#include "ic_holes.h"
#include "ic_testlib.h"

#define G 1e-3   /* kg per gram */

/* The exact two-hole split reconstructs the vector: the 2x2 solve loses a few eps /
 * sin(pitch); 1e-13 relative covers up to 36 holes. Masses are >= 0 and in the two holes
 * either side of the correction's angle. */
static void test_exact_reconstructs(void **state)
{
    (void)state;
    uint64_t s = 42;
    for (int trial = 0; trial < 500; trial++) {
        bal_plane p = { .nholes = 3 + (size_t)(tl_uniform(&s) * 34),
                        .hole0_angle = 2 * M_PI * (tl_uniform(&s) - 0.5) };
        double complex c = 10 * G * tl_cplx(&s);
        ic_split sp;
        assert_int_equal(ic_holes_split(&p, c, NULL, 0, &sp), AMB_OK);
        assert_true(sp.err <= 1e-13 * cabs(c));
        assert_true(cabs(sp.placed - c) == sp.err);
        assert_true(sp.nused >= 1 && sp.nused <= 2);
        for (size_t k = 0; k < sp.nused; k++) {
            assert_true(sp.mass[k] > 0);
            assert_true(sp.hole[k] >= 0 && (size_t)sp.hole[k] < p.nholes);
            assert_true(fabs(sp.angle[k] - ic_holes_angle(&p, (size_t)sp.hole[k])) < 1e-15);
        }
        if (sp.nused == 2) {
            long d = labs(sp.hole[0] - sp.hole[1]);
            assert_true(d == 1 || d == (long)p.nholes - 1);   /* adjacent holes */
        }
    }
}

/* 12 holes from 0 deg: 5 g at 45 deg lies halfway between holes 1 (30) and 2 (60):
 * m = 5 sin(15) / sin(30) in each. On a hole exactly: one mass. */
static void test_exact_known(void **state)
{
    (void)state;
    bal_plane p = { .nholes = 12 };
    ic_split sp;
    assert_int_equal(ic_holes_split(&p, 5 * G * cexp(I * M_PI / 4), NULL, 0, &sp), AMB_OK);
    assert_int_equal(sp.nused, 2);
    assert_int_equal(sp.hole[0], 1);
    assert_int_equal(sp.hole[1], 2);
    double m = 5 * G * sin(M_PI / 12) / sin(M_PI / 6);
    assert_true(fabs(sp.mass[0] - m) < 1e-15 && fabs(sp.mass[1] - m) < 1e-15);
    assert_int_equal(ic_holes_split(&p, 3 * G * cexp(I * M_PI / 2), NULL, 0, &sp), AMB_OK);
    assert_true(sp.mass[0] > 3 * G * (1 - 1e-14) || sp.mass[1] > 3 * G * (1 - 1e-14));
    assert_true(sp.err < 1e-15);
    /* any angle: the mass at its own angle */
    bal_plane f = { .nholes = 0 };
    assert_int_equal(ic_holes_split(&f, 2 * G * cexp(-I), NULL, 0, &sp), AMB_OK);
    assert_int_equal(sp.nused, 1);
    assert_int_equal(sp.hole[0], -1);
    assert_true(fabs(sp.angle[0] - (2 * M_PI - 1)) < 1e-14 && sp.err < 1e-18);
    /* two opposite holes: no exact split; the better hole carries the projection */
    bal_plane two = { .nholes = 2 };
    assert_int_equal(ic_holes_split(&two, 4 * G * cexp(I * 2.0), NULL, 0, &sp), AMB_OK);
    assert_int_equal(sp.hole[0], 1);
    assert_true(fabs(sp.mass[0] + 4 * G * cos(2.0)) < 1e-15);
    assert_true(fabs(sp.err - 4 * G * sin(2.0)) < 1e-15);
    /* zero correction: nothing */
    assert_int_equal(ic_holes_split(&p, 0, NULL, 0, &sp), AMB_OK);
    assert_int_equal(sp.nused, 0);
}

/* From a mass set: 2 g in hole 0 and 5 g in hole 1 is exact, and the search finds it
 * (error 0) among 1, 2, 5 g; with only 1 g and 5 g it finds the best, checked by an
 * independent exhaustive loop here. */
static void test_mass_set(void **state)
{
    (void)state;
    bal_plane p = { .nholes = 12, .hole0_angle = 0.1 };
    double complex c = 2 * G * cexp(I * 0.1) + 5 * G * cexp(I * (0.1 + M_PI / 6));
    double set[3] = { 1 * G, 2 * G, 5 * G };
    ic_split sp;
    assert_int_equal(ic_holes_split(&p, c, set, 3, &sp), AMB_OK);
    assert_true(sp.err < 1e-15);
    assert_int_equal(sp.nused, 2);
    double set2[2] = { 1 * G, 5 * G };
    assert_int_equal(ic_holes_split(&p, c, set2, 2, &sp), AMB_OK);
    double best = cabs(c);
    double m[3] = { 0, 1 * G, 5 * G };
    for (int a = 0; a < 12; a++)
        for (int b = 0; b < 12; b++)
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    if (a == b && i && j)
                        continue;
                    double complex z = m[i] * cexp(I * ic_holes_angle(&p, (size_t)a)) +
                                       m[j] * cexp(I * ic_holes_angle(&p, (size_t)b));
                    best = fmin(best, cabs(z - c));
                }
    assert_true(fabs(sp.err - best) < 1e-15);
    assert_true(fabs(cabs(sp.placed - c) - sp.err) < 1e-18);
    double bad = -1;
    assert_int_equal(ic_holes_split(&p, c, &bad, 1, &sp), AMB_EINPUT);
}

/* Free angles with a mass set: 3 g is |1 g + 2 g| exactly (both along it), 2.5 g needs
 * the law of cosines with 1 g and 2 g, 10 g is out of reach: 5 + 5 along it. */
static void test_free_angles(void **state)
{
    (void)state;
    bal_plane f = { .nholes = 0 };
    double set[3] = { 1 * G, 2 * G, 5 * G };
    double complex targets[3] = { 3 * G * cexp(I * 0.5), 2.5 * G * cexp(I * 4.0), 10 * G * I };
    for (int k = 0; k < 3; k++) {
        ic_split sp;
        assert_int_equal(ic_holes_split(&f, targets[k], set, 3, &sp), AMB_OK);
        assert_true(sp.err < 1e-15);
        assert_true(cabs(sp.placed - targets[k]) < 1e-15);
    }
    ic_split sp;
    assert_int_equal(ic_holes_split(&f, 11 * G, set, 3, &sp), AMB_OK);
    assert_true(fabs(sp.err - 1 * G) < 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_reconstructs),
        cmocka_unit_test(test_exact_known),
        cmocka_unit_test(test_mass_set),
        cmocka_unit_test(test_free_angles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
