/* test_amb_module.c - the module loader (amb_module.h): where it looks, what it says when
 * a module is missing, cannot be linked or has a table of another layout, that a failure
 * is remembered, and that a process asks for at most AMB_MODULE_MAX modules. ctest sets
 * AMBKIT_MODULE_DIR to the folder the modules are built in; the tests run in order in one
 * process (the loader's cache is per process). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amb_module.h"
#include "canvas_module.h"

static char module_dir[4096];

static void test_missing_is_remembered(void **state)
{
    (void)state;
    assert_int_equal(amb_module_failure(NULL), 0);
    setenv("AMBKIT_MODULE_DIR", "/nonexistent-ambkit-dir", 1);
    const amb_module_spec spec = { "nosuch", "testing", "ambkit_nosuch_module", 1 };
    const void *t = &spec;
    amb_diag d;
    assert_int_equal(amb_module_get(&spec, &t, &d), AMB_EMODULE);
    assert_null(t);
    assert_string_equal(d.file, "/nonexistent-ambkit-dir/ambkit-nosuch.so");
    assert_non_null(strstr(d.what, "cannot load the module for testing: "));
    assert_non_null(strstr(d.what, "No such file"));
    assert_non_null(strstr(d.what, "looked in /nonexistent-ambkit-dir (set by AMBKIT_MODULE_DIR)"));
    /* remembered: the same answer with another folder, and the first failure kept */
    setenv("AMBKIT_MODULE_DIR", module_dir, 1);
    amb_diag d2;
    assert_int_equal(amb_module_get(&spec, &t, &d2), AMB_EMODULE);
    assert_string_equal(d2.what, d.what);
    amb_diag f;
    assert_int_equal(amb_module_failure(&f), 1);
    assert_string_equal(f.file, d.file);
}

static void test_wrong_table(void **state)
{
    (void)state;
    char path[4200];
    amb_diag d;
    const void *t;
    /* the canvas module asked for with a layout version it does not have */
    const amb_module_spec abi = { "canvas", "testing", CANVAS_MODULE_SYMBOL, 999 };
    assert_int_equal(amb_module_get(&abi, &t, &d), AMB_EMODULE);
    snprintf(path, sizeof path, "%s/ambkit-canvas.so", module_dir);
    assert_string_equal(d.file, path);
    assert_non_null(strstr(d.what, "is from another build of ambkit (table version 1, this "
                                   "program needs 999)"));
    /* the mat module calls acq_* functions this test program does not have (it links only
     * the base's objects): the loader's reason names the first one missing */
    const amb_module_spec mat = { "mat", "testing", "ambkit_mat_module", 1 };
    assert_int_equal(amb_module_get(&mat, &t, &d), AMB_EMODULE);
    assert_non_null(strstr(d.what, "undefined symbol: "));
    /* the first failure stays the one reported */
    assert_int_equal(amb_module_failure(&d), 1);
    assert_non_null(strstr(d.file, "ambkit-nosuch.so"));
}

static void test_too_many(void **state)
{
    (void)state;
    const amb_module_spec s4 = { "fourth", "testing", "x", 1 }, s5 = { "fifth", "testing", "x", 1 };
    const void *t;
    amb_diag d;
    assert_int_equal(amb_module_get(&s4, &t, &d), AMB_EMODULE);   /* slots: 4 of 4 */
    assert_int_equal(amb_module_get(&s5, &t, &d), AMB_EINTERNAL);
    assert_non_null(strstr(d.what, "more than 4 modules"));
}

int main(void)
{
    const char *dir = getenv("AMBKIT_MODULE_DIR");
    if (!dir || !dir[0]) {
        fprintf(stderr, "test_amb_module: AMBKIT_MODULE_DIR must name the modules' folder\n");
        return 1;
    }
    snprintf(module_dir, sizeof module_dir, "%s", dir);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_missing_is_remembered),
        cmocka_unit_test(test_wrong_table),
        cmocka_unit_test(test_too_many),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
