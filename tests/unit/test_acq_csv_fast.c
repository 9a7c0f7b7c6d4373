/* test_acq_csv_fast.c - the CSV reader's fast path (acq_csv_fast_row): random plain rows
 * of 1 to 13 fields of every shape a logger writes (short fixed-point numbers, which
 * the four-lane AVX2 form takes, and longer ones, exponents, integers, signs, ".5",
 * "5."), with '.' and with the decimal comma, "\r\n" endings and rows longer than one
 * 64-byte step; every value must equal strtod's of the same text (with '.') times the
 * factor to SI, bit for bit. Rows that are not plain (blanks, empty or bad fields, too
 * many or too few separators, a line the buffer does not hold whole) must be left to
 * the sequential parser (0). tests/CMakeLists.txt also builds this file with the fast
 * path's portable forms (ACQ_CSV_NO_AVX2: SSE2 scan, scalar fields; ACQ_CSV_NO_SIMD:
 * byte by byte), so each form is tested on this machine whatever its CPU has. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "acq_csv_fast.h"

#define NF_MAX 13
#define STRIDE 3

static uint64_t rng = 0x9E3779B97F4A7C15ULL;

static uint64_t next_rand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

/* k random digits at p; returns the end. */
static char *digits(char *p, int k)
{
    for (int i = 0; i < k; i++)
        *p++ = (char)('0' + next_rand() % 10);
    return p;
}

/* One random number as loggers and programs print it, into out (NUL-terminated). */
static void random_number(char *out, size_t n)
{
    uint64_t r = next_rand();
    char *p = out;
    if ((r & 3) == 0)
        *p++ = '-';
    else if ((r & 31) == 1)
        *p++ = '+';
    int kind = (int)((r >> 5) % 10), ni = (int)((r >> 9) % 9), nf = (int)((r >> 13) % 8);
    switch (kind) {
    case 0: case 1: case 2: case 3:   /* fixed point of at most 8 bytes (the common case) */
        ni = ni ? ni : 1;
        if (ni + nf > 7)
            nf = 7 - ni;
        p = digits(p, ni);
        if (nf > 0) {
            *p++ = '.';
            p = digits(p, nf);
        }
        *p = '\0';
        break;
    case 4:                           /* an integer of 1 to 9 digits */
        p = digits(p, ni + 1);
        *p = '\0';
        break;
    case 5:                           /* ".5" and "5." */
        if ((r >> 20) & 1) {
            *p++ = '.';
            p = digits(p, nf + 1);
        } else {
            p = digits(p, ni + 1);
            *p++ = '.';
        }
        *p = '\0';
        break;
    case 6:                           /* 17 significant digits (repr, %.17g) */
        snprintf(p, n - (size_t)(p - out), "%.17g", (double)next_rand() / 1.8e19 * 1e3);
        break;
    case 7:                           /* exponents */
        snprintf(p, n - (size_t)(p - out), "%.6e", (double)(next_rand() % 100000000) * 1e-5);
        break;
    case 8:                           /* 9 to 16 bytes of fixed point */
        p = digits(p, ni + 1);
        *p++ = '.';
        p = digits(p, 8);
        *p = '\0';
        break;
    default:                          /* leading zeros, zeros */
        *p++ = '0';
        *p++ = '0';
        p = digits(p, nf % 3);
        *p++ = '.';
        *p++ = '0';
        p = digits(p, ni % 4);
        *p = '\0';
        break;
    }
}

static double to_si[NF_MAX] = { 1, 1e-3, 1e-6, 1, 0.10471975511965977, 1, 1e-3, 1, 1,
                                1e-3, 1, 1, 1e-6 };

/* A row of nf fields (text in row, strtod times to_si in want[]), ending in "\n" or
 * "\r\n", with dec as decimal separator and sep between the fields. */
static size_t random_row(char *row, size_t nf, char sep, char dec, double *want)
{
    size_t k = 0;
    for (size_t f = 0; f < nf; f++) {
        char num[64];
        random_number(num, sizeof num);
        want[f] = strtod(num, NULL) * to_si[f];
        if (dec != '.') {
            char *pt = strchr(num, '.');
            if (pt)
                *pt = dec;
        }
        size_t l = strlen(num);
        memcpy(row + k, num, l);
        k += l;
        if (f + 1 < nf)
            row[k++] = sep;
    }
    if (next_rand() % 5 == 0)
        row[k++] = '\r';
    row[k++] = '\n';
    return k;
}

/* Thousands of random rows, one buffer each: every one plain and as strtod says. */
static void check_random(char sep, char dec)
{
    static char buf[64 * 1024 + ACQ_CSV_PAD];
    static double want[200][NF_MAX], got[NF_MAX * STRIDE];
    for (int round = 0; round < 300; round++) {
        size_t nf = 1 + next_rand() % NF_MAX, len = 0, nrow = 200;
        size_t start[200];
        for (size_t i = 0; i < nrow; i++) {
            start[i] = len;
            len += random_row(buf + len, nf, sep, dec, want[i]);
        }
        memset(buf + len, '\n', ACQ_CSV_PAD);
        acq_csv_row r = { "fast.csv", sep, dec, nf, NULL, nf, to_si, NULL, 1 };
        for (size_t i = 0; i < nrow; i++) {
            const char *next = NULL;
            memset(got, 0, sizeof got);
            if (acq_csv_fast_row(&r, buf + start[i], buf + len, got, STRIDE, &next) != 1) {
                print_error("row '%.*s' not taken\n", (int)((i + 1 < nrow ? start[i + 1] : len)
                                                            - start[i] - 1), buf + start[i]);
                fail();
            }
            assert_ptr_equal(next, buf + (i + 1 < nrow ? start[i + 1] : len));
            for (size_t f = 0; f < nf; f++)
                if (memcmp(&got[f * STRIDE], &want[i][f], sizeof(double)) != 0) {
                    print_error("row '%.*s' field %zu: got %.17g, strtod %.17g\n",
                                (int)(next - buf - (ptrdiff_t)start[i] - 1), buf + start[i],
                                f + 1, got[f * STRIDE], want[i][f]);
                    fail();
                }
        }
    }
}

static void test_random_rows(void **state)
{
    (void)state;
    check_random(',', '.');
    check_random('\t', '.');
    check_random(';', ',');
}

/* The row text (a '\n' added), parsed alone: the fast path's verdict. */
static int fast(const char *text, size_t nf, char sep, char dec, double *v)
{
    char buf[512 + ACQ_CSV_PAD];
    size_t n = strlen(text);
    assert_true(n < 512);
    memcpy(buf, text, n);
    buf[n] = '\n';
    memset(buf + n + 1, '\n', ACQ_CSV_PAD);
    acq_csv_row r = { "fast.csv", sep, dec, nf, NULL, nf, to_si, NULL,
                      acq_csv_row_small_si(to_si, nf) };
    const char *next;
    return acq_csv_fast_row(&r, buf, buf + n + 1, v, 1, &next);
}

static void test_not_plain(void **state)
{
    (void)state;
    double v[NF_MAX];
    static const char *const no[] = {
        "1, 2,3,4", "1,2 ,3,4", "1,,3,4", "1,2,3", "1,2,3,4,5", "#1,2,3,4", "1,2,x,4",
        "1,2,3,4e", "1,2,3,1.2.3", "1,2,3,--4", "1,2,3,nan", "1,2,3,inf", "", "1,2,3,4;",
        "1.5,2.5,3.5,4,5", "1,2,3,\r", "1,2\r,3,4", ".,2,3,4", "-,2,3,4", "+,2,3,4",
        "1,2,3,1e400",
    };
    for (size_t k = 0; k < sizeof no / sizeof no[0]; k++)
        if (fast(no[k], 4, ',', '.', v) != 0) {
            print_error("'%s' taken as plain\n", no[k]);
            fail();
        }
    assert_int_equal(fast("1,5;2", 2, ';', ',', v), 1);    /* decimal comma */
    assert_true(v[0] == 1.5 && v[1] == 2e-3);
    assert_int_equal(fast("1.5;2", 2, ';', ',', v), 0);    /* '.' is no dec there */
    /* a line not whole before the buffer's end (no '\n' before lim) */
    char buf[64 + ACQ_CSV_PAD];
    memset(buf, '\n', sizeof buf);
    memcpy(buf, "1,2", 3);
    acq_csv_row r = { "fast.csv", ',', '.', 2, NULL, 2, to_si, NULL, 1 };
    const char *next;
    assert_int_equal(acq_csv_fast_row(&r, buf, buf + 3, v, 1, &next), 0);
    assert_int_equal(acq_csv_fast_row(&r, buf, buf + 4, v, 1, &next), 1);
    assert_ptr_equal(next, buf + 4);
}

/* A factor of 1e300 or more: every number's product is checked (12345678 * 1e302
 * overflows to inf and is not taken; 1.234567 * 1e302 is finite). */
static void test_big_factors(void **state)
{
    (void)state;
    double big[2] = { 1e302, 1e-3 }, v[2];
    char buf[64 + ACQ_CSV_PAD];
    memset(buf, '\n', sizeof buf);
    memcpy(buf, "12345678,9", 10);
    acq_csv_row r = { "fast.csv", ',', '.', 2, NULL, 2, big, NULL,
                      acq_csv_row_small_si(big, 2) };
    assert_int_equal(r.small_si, 0);
    const char *next;
    assert_int_equal(acq_csv_fast_row(&r, buf, buf + 11, v, 1, &next), 0);   /* inf */
    memcpy(buf, "1.234567,9", 10);
    assert_int_equal(acq_csv_fast_row(&r, buf, buf + 11, v, 1, &next), 1);
    assert_true(v[0] == strtod("1.234567", NULL) * 1e302 && v[1] == 9 * 1e-3);
}

/* Rows longer than one 64-byte step, separators in both. */
static void test_long_rows(void **state)
{
    (void)state;
    char text[512];
    size_t k = 0;
    for (int f = 0; f < 13; f++)
        k += (size_t)snprintf(text + k, sizeof text - k, "%s%d.123456789012", f ? "," : "", f);
    double v[NF_MAX];
    assert_int_equal(fast(text, 13, ',', '.', v), 1);
    for (int f = 0; f < 13; f++) {
        char num[32];
        snprintf(num, sizeof num, "%d.123456789012", f);
        assert_true(v[f] == strtod(num, NULL) * to_si[f]);
    }
    assert_int_equal(fast(text, 12, ',', '.', v), 0);   /* one separator too many */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_rows),
        cmocka_unit_test(test_not_plain),
        cmocka_unit_test(test_big_factors),
        cmocka_unit_test(test_long_rows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
