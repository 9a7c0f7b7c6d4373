/* test_acq_num.c - the fast decimal parser against strtod, bit for bit.
 * strtod (glibc) rounds correctly, so equality with it is the independent check. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "acq_num.h"
#include "acq_num_fast.h"

static uint64_t rng = 0x9e3779b97f4a7c15ULL;
static uint64_t next_rand(void)
{   /* xorshift64*: a fixed seed keeps failures reproducible */
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return rng * 2685821657736338717ULL;
}

static int parse_all(const char *s, double *v)
{
    const char *end;
    int rc = acq_num_parse(s, s + strlen(s), v, &end);
    if (rc == ACQ_NUM_OK && end != s + strlen(s))
        return 99;
    return rc;
}

static void check_same(const char *s)
{
    double a = 0, b = strtod(s, NULL);
    int rc = parse_all(s, &a);
    if (isinf(b)) {   /* overflow: strtod says HUGE_VAL, we say "out of range" */
        if (rc != ACQ_NUM_RANGE) {
            print_error("'%s': overflows, got rc %d\n", s, rc);
            fail();
        }
        return;
    }
    if (rc != ACQ_NUM_OK || memcmp(&a, &b, sizeof a) != 0) {
        print_error("'%s': got %.17g (rc %d), strtod %.17g\n", s, a, rc, b);
        fail();
    }
    /* the terminated form, as the CSV reader calls it: the number, then a separator */
    char t[128];
    snprintf(t, sizeof t, "%s,7", s);
    const char *end;
    double c = 0;
    if (acq_num_parse_term(t, &c, &end) != ACQ_NUM_OK || end != t + strlen(s)
        || memcmp(&c, &b, sizeof c) != 0) {
        print_error("'%s' (terminated): got %.17g, strtod %.17g\n", t, c, b);
        fail();
    }
    /* the padded form (eight digits at a time), as the CSV row parser calls it */
    char pad[128 + ACQ_NUM_PAD];
    memset(pad, '\n', sizeof pad);
    memcpy(pad, t, strlen(t));
    if (acq_num_parse_padded(pad, '.', &c, &end) != ACQ_NUM_OK || end != pad + strlen(s)
        || memcmp(&c, &b, sizeof c) != 0) {
        print_error("'%s' (padded): got %.17g, strtod %.17g\n", t, c, b);
        fail();
    }
    /* the field form (the whole of [p, e), eight bytes at once), where it takes it */
    if (acq_num_fast_field(pad, pad + strlen(s), '.', &c) == ACQ_NUM_OK
        && memcmp(&c, &b, sizeof c) != 0) {
        print_error("'%s' (field): got %.17g, strtod %.17g\n", s, c, b);
        fail();
    }
    /* the same number with a decimal comma (European logs, fields split by ';') */
    char *pt = strchr(t, '.');
    if (pt)
        *pt = ',';
    t[strlen(s)] = ';';
    if (acq_num_parse_dec(t, ',', &c, &end) != ACQ_NUM_OK || end != t + strlen(s)
        || memcmp(&c, &b, sizeof c) != 0) {
        print_error("'%s' (decimal comma): got %.17g, strtod %.17g\n", t, c, b);
        fail();
    }
    memcpy(pad, t, strlen(t));
    if (acq_num_parse_padded(pad, ',', &c, &end) != ACQ_NUM_OK || end != pad + strlen(s)
        || memcmp(&c, &b, sizeof c) != 0) {
        print_error("'%s' (padded, decimal comma): got %.17g, strtod %.17g\n", t, c, b);
        fail();
    }
}

/* A random decimal: sign, 1..25 digits (with leading zeros sometimes), a point
 * anywhere, an exponent sometimes. */
static void random_number(char *buf, size_t n)
{
    size_t k = 0;
    uint64_t r = next_rand();
    if (r & 1)
        buf[k++] = '-';
    else if (r & 2)
        buf[k++] = '+';
    int nd = 1 + (int)((r >> 8) % 25);
    int point = (int)((r >> 16) % (uint64_t)(nd + 2)) - 1;   /* -1: no point */
    int lead0 = (r >> 24) & 1 ? (int)((r >> 28) % 6) : 0;
    for (int i = 0; i < lead0; i++)
        buf[k++] = '0';
    for (int i = 0; i < nd; i++) {
        if (i == point)
            buf[k++] = '.';
        buf[k++] = (char)('0' + next_rand() % 10);
    }
    if (point == nd)
        buf[k++] = '.';
    uint64_t r2 = next_rand();
    if (r2 & 1) {
        int e = (int)((r2 >> 8) % 661) - 330;
        if (r2 & 2)
            e = (int)((r2 >> 8) % 61) - 30;   /* the range where the fast path works */
        k += (size_t)snprintf(buf + k, n - k, "%c%d", (r2 & 4) ? 'e' : 'E', e);
    }
    buf[k] = '\0';
}

static void test_random_against_strtod(void **state)
{
    (void)state;
    char buf[64];
    for (int i = 0; i < 300000; i++) {
        random_number(buf, sizeof buf);
        check_same(buf);
    }
}

/* Doubles printed the way loggers print them (%.Ng), read back exactly. */
static void test_printed_doubles(void **state)
{
    (void)state;
    char buf[64];
    for (int i = 0; i < 100000; i++) {
        uint64_t bits = next_rand();
        double x;
        memcpy(&x, &bits, sizeof x);
        if (!isfinite(x))
            continue;
        snprintf(buf, sizeof buf, "%.*g", 1 + (int)(next_rand() % 17), x);
        check_same(buf);
        snprintf(buf, sizeof buf, "%.4f", ldexp((double)(next_rand() % 100000), -10));
        check_same(buf);
    }
}

static void test_edges(void **state)
{
    (void)state;
    static const char *const ok[] = {
        "0", "-0", "0.0", "1", "-1", ".5", "5.", "-.5e1", "1e22", "1e23", "9007199254740993",
        "9007199254740992", "123456789012345678901234567890", "0.000000000000000000000000001",
        "1e-22", "1e-23", "2.2250738585072011e-308", "4.9e-324", "2e-400", "1.7976931348623157e308",
        "0e99999999999", "00000000000000000000000000001.5", "0.1", "0.2", "0.3",
        "3.14159265358979323846264338327950288", "1e+5", "1E-5",
        /* the ends of Clinger's fast path: mantissa 2^53 +- 1, powers of ten 10^+-22
         * and 10^+-23 with it, 19 and 20 digit mantissas (the most the 64-bit
         * accumulator holds exactly, and one more), subnormals, signed zeros, leading
         * zeros before and after the point */
        "9007199254740991", "9007199254740991e22", "9007199254740992e22",
        "9007199254740993e22", "9007199254740991e-22", "9007199254740993e-22",
        "9007199254740991e23", "9007199254740991e-23", "1e-22", "4e22", "4e23", "-1e22",
        "9999999999999999999", "1999999999999999999e-3", "9223372036854775807",
        "9223372036854775808", "18446744073709551615", "18446744073709551616",
        "12345678901234567890e-20", "1234567890123456789e22", "1234567890123456789e-22",
        "2.2250738585072009e-308", "2.225073858507201e-308", "1e-310", "-4.9e-324",
        "-0.0", "-0e-5", "-0.000e22", "+0", "0000000000000000000000012",
        "000.000000000000000000001e22", "0.00000000000000000000000000000000001234",
        "-00012.5000", "00000000.00000001",
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++)
        check_same(ok[i]);
    double v;
    assert_int_equal(parse_all("nan", &v), ACQ_NUM_NONFINITE);
    assert_int_equal(parse_all("-Inf", &v), ACQ_NUM_NONFINITE);
    assert_int_equal(parse_all("INFINITY", &v), ACQ_NUM_NONFINITE);
    assert_int_equal(parse_all("1e999", &v), ACQ_NUM_RANGE);
    assert_int_equal(parse_all("-1e400", &v), ACQ_NUM_RANGE);
    assert_int_equal(parse_all("", &v), ACQ_NUM_SYNTAX);
    assert_int_equal(parse_all("-", &v), ACQ_NUM_SYNTAX);
    assert_int_equal(parse_all(".", &v), ACQ_NUM_SYNTAX);
    assert_int_equal(parse_all("abc", &v), ACQ_NUM_SYNTAX);
    assert_int_equal(parse_all("1e", &v), ACQ_NUM_SYNTAX);
    assert_int_equal(parse_all("1e+", &v), ACQ_NUM_SYNTAX);
    assert_int_equal(parse_all("0x10", &v), 99);   /* stops after the 0 */
    assert_int_equal(parse_all("1,5", &v), 99);
    const char *end;
    assert_int_equal(acq_num_parse_dec("1.5;", ',', &v, &end), ACQ_NUM_OK);
    assert_true(v == 1.0 && *end == '.');   /* with ',' as decimal separator '.' ends it */
    assert_int_equal(acq_num_parse_dec(",25e1;", ',', &v, &end), ACQ_NUM_OK);
    assert_true(v == 2.5 && *end == ';');
    /* the parser stops at the end it is given, not at a NUL */
    const char *s = "12345";
    assert_int_equal(acq_num_parse(s, s + 3, &v, &end), ACQ_NUM_OK);
    assert_true(v == 123.0 && end == s + 3);
}

/* The field form takes every number of at most 8 bytes (after the sign: digits and at
 * most one point) that fills its field, bit for bit as strtod, and leaves everything
 * else to the other forms (1234.5678 is 9 bytes: acq_num_fast's). */
static void test_field_form(void **state)
{
    (void)state;
    static const char *const ok[] = {
        "5.", ".5", "-0.0", "-0", "0", "12345678", "123.4567", "99999999", "-.5", "+7.25",
        "0.000001", "999999.9", "-41.6352", "240.123", ".1234567", "1234567.",
    };
    static const char *const no[] = {
        ".", "1.2.3", "1e5", "123456789", "", "-", "+", "1,5", "1 5", "12.34x", "--1",
        "1234.5678", "0.00000001",
    };
    char pad[64];
    double v;
    for (size_t k = 0; k < sizeof ok / sizeof ok[0]; k++) {
        memset(pad, '\n', sizeof pad);
        memcpy(pad, ok[k], strlen(ok[k]));
        double b = strtod(ok[k], NULL);
        if (acq_num_fast_field(pad, pad + strlen(ok[k]), '.', &v) != ACQ_NUM_OK
            || memcmp(&v, &b, sizeof v) != 0) {
            print_error("field '%s': got %.17g, strtod %.17g\n", ok[k], v, b);
            fail();
        }
        char *pt = memchr(pad, '.', strlen(ok[k]));   /* and with a decimal comma */
        if (pt)
            *pt = ',';
        assert_int_equal(acq_num_fast_field(pad, pad + strlen(ok[k]), ',', &v), ACQ_NUM_OK);
        assert_memory_equal(&v, &b, sizeof v);
    }
    for (size_t k = 0; k < sizeof no / sizeof no[0]; k++) {
        memset(pad, '\n', sizeof pad);
        memcpy(pad, no[k], strlen(no[k]));
        if (acq_num_fast_field(pad, pad + strlen(no[k]), '.', &v) != ACQ_NUM_SYNTAX) {
            print_error("field '%s' taken\n", no[k]);
            fail();
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edges),
        cmocka_unit_test(test_field_form),
        cmocka_unit_test(test_random_against_strtod),
        cmocka_unit_test(test_printed_doubles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
