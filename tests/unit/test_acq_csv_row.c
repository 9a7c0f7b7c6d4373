/* test_acq_csv_row.c - one CSV data row: decimal comma, skipped (index) fields, and the
 * messages for rows that do not fit, with the row parser's fields set directly.
 * Expected values are strtod of the same text with '.' (glibc rounds correctly), times
 * the factor to SI (one rounding, so an exact product is compared exactly). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "acq_csv_row.h"
#include "acq_num.h"

static acq_channel chan[3] = { { "t", "s", ACQ_Q_TIME, 1 }, { "xA", "mm", ACQ_Q_LENGTH, 1e-3 },
                               { "v", "V", ACQ_Q_VOLTAGE, 1 } };
static const double to_si[3] = { 1, 1e-3, 1 };

/* Parse the text (its own NUL is the terminator) with row r; dst gets 3 values. */
static int parse(const acq_csv_row *r, const char *text, double *dst, amb_diag *d)
{
    char buf[128 + ACQ_NUM_PAD];   /* the row parser reads up to ACQ_NUM_PAD bytes past */
    size_t n = strlen(text);
    assert_true(n < 128);
    memcpy(buf, text, n);
    memset(buf + n, '\n', ACQ_NUM_PAD);
    amb_diag_init(d, "row.csv");
    return acq_csv_row_parse(r, 7, buf, buf + n, dst, 1, d);
}

static void test_decimal_comma(void **state)
{
    (void)state;
    acq_csv_row r = { "row.csv", ';', ',', 3, NULL, 3, to_si, chan, 1 };
    double x[3] = { 0 };
    amb_diag d;
    assert_int_equal(parse(&r, "0,0002; -1,25e1 ;5", x, &d), AMB_OK);
    assert_true(x[0] == strtod("0.0002", NULL));
    assert_true(x[1] == strtod("-1.25e1", NULL) * 1e-3);
    assert_true(x[2] == 5.0);
    assert_int_equal(parse(&r, "1;2\t;,5", x, &d), AMB_OK);   /* tab is a blank here */
    assert_true(x[0] == 1.0 && x[1] == 2 * 1e-3 && x[2] == 0.5);

    /* a decimal point in a decimal-comma file: column 2, at the '.' */
    assert_int_equal(parse(&r, "1;2.5;3", x, &d), AMB_EINPUT);
    assert_int_equal(d.line, 7);
    assert_int_equal(d.col, 4);
    assert_non_null(strstr(d.what, "decimal point in column 2; expected ','"));
    assert_int_equal(parse(&r, "1;x;3", x, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "'x' in column 2 ('xA') is not a number"));
    assert_non_null(strstr(d.what, "',' as decimal point"));

    /* the usual '.' file with ';': a decimal comma is named as such */
    r.dec = '.';
    assert_int_equal(parse(&r, "1;2,5;3", x, &d), AMB_EINPUT);
    assert_int_equal(d.col, 4);
    assert_non_null(strstr(d.what, "decimal comma in column 2"));
}

static void test_skipped_index(void **state)
{
    (void)state;
    /* a pandas index in front: 4 fields, the first one no channel */
    static const unsigned char skip[4] = { 1, 0, 0, 0 };
    acq_csv_row r = { "row.csv", ',', '.', 4, skip, 3, to_si, chan, 1 };
    double x[3] = { 0 };
    amb_diag d;
    assert_int_equal(parse(&r, "17,0.25,3.5,-1", x, &d), AMB_OK);
    assert_true(x[0] == 0.25 && x[1] == 3.5 * 1e-3 && x[2] == -1.0);
    /* skipped fields are not parsed: a date stamp or an empty index are fine */
    assert_int_equal(parse(&r, "2024-05-01 10:00:00.1,1,2,3", x, &d), AMB_OK);
    assert_true(x[0] == 1.0 && x[1] == 2 * 1e-3 && x[2] == 3.0);
    assert_int_equal(parse(&r, ",1,2,3", x, &d), AMB_OK);
    assert_true(x[0] == 1.0);
    /* columns in messages count the file's fields, the skipped one too */
    assert_int_equal(acq_csv_row_col(&r, "17,0.25,3.5,-1", "17,0.25,3.5,-1" + 14, 1), 9);
    assert_int_equal(parse(&r, "17,0.25,a,-1", x, &d), AMB_EINPUT);
    assert_int_equal(d.col, 9);
    assert_non_null(strstr(d.what, "'a' in column 3 ('xA')"));
    assert_int_equal(parse(&r, "17,0.25,3.5", x, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "3 fields; expected 4"));
    assert_int_equal(parse(&r, "17,0.25,3.5,1,2", x, &d), AMB_EINPUT);
    assert_int_equal(d.col, 14);
    assert_non_null(strstr(d.what, "5 fields; expected 4"));

    /* a skipped field in the middle and at the end, with a decimal comma */
    static const unsigned char mid[5] = { 0, 1, 0, 0, 1 };
    acq_csv_row m = { "row.csv", ';', ',', 5, mid, 3, to_si, chan, 1 };
    assert_int_equal(parse(&m, "1,5;zz;2;3;end", x, &d), AMB_OK);
    assert_true(x[0] == 1.5 && x[1] == 2 * 1e-3 && x[2] == 3.0);
    assert_int_equal(acq_csv_row_col(&m, "1,5;zz;2;3;end", "1,5;zz;2;3;end" + 14, 2), 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decimal_comma),
        cmocka_unit_test(test_skipped_index),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
