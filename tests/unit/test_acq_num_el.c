/* test_acq_num_el.c - the Eisel-Lemire step (acq_num_el.c) and the parser through it,
 * against glibc's strtod (correctly rounded: the independent reference), bit for bit:
 * millions of random mantissas of 1..19 digits at every exponent of the table and past
 * its ends, printed doubles of 17 digits, exact halfway cases and their neighbours,
 * subnormals and the limits of the exponent range. Declining is allowed (the caller
 * then takes strtod) but must be rare where the result is a normal double. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "acq_num.h"
#include "acq_num_el.h"

#include "test_sanitized.h"

#if AMB_TEST_SANITIZED
#define NRAND 200000    /* the sanitizers make each call 20x slower */
#else
#define NRAND 2000000
#endif

static uint64_t rng = 0x853c49e6748fea9bULL;
static uint64_t next_rand(void)   /* xorshift64*, fixed seed: failures reproduce */
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return rng * 2685821657736338717ULL;
}

/* Text through the parser against strtod. */
static void check_text(const char *txt)
{
    double ref = strtod(txt, NULL), v = 0;
    const char *end;
    int rc = acq_num_parse(txt, txt + strlen(txt), &v, &end);
    if (isinf(ref)) {
        if (rc != ACQ_NUM_RANGE) {
            print_error("'%s' overflows; rc %d\n", txt, rc);
            fail();
        }
        return;
    }
    if (rc != ACQ_NUM_OK || end != txt + strlen(txt) || memcmp(&v, &ref, sizeof v) != 0) {
        print_error("'%s': %.17g (rc %d), strtod %.17g\n", txt, v, rc, ref);
        fail();
    }
    char pad[128 + ACQ_NUM_PAD];   /* the CSV rows' form: eight digits at a time */
    size_t n = strlen(txt);
    if (n + 1 > 128)
        return;
    memset(pad, '\n', sizeof pad);
    memcpy(pad, txt, n);
    pad[n] = ',';
    rc = acq_num_parse_padded(pad, '.', &v, &end);
    if (rc != ACQ_NUM_OK || end != pad + n || memcmp(&v, &ref, sizeof v) != 0) {
        print_error("'%s' (padded): %.17g (rc %d), strtod %.17g\n", txt, v, rc, ref);
        fail();
    }
}

static long declined, decided;

/* w 10^q with sign neg: acq_num_el (if it decides) and acq_num_parse of the text both
 * give strtod's double. */
static void check_wq(uint64_t w, long q, int neg)
{
    char txt[64];
    snprintf(txt, sizeof txt, "%s%" PRIu64 "e%ld", neg ? "-" : "", w, q);
    double ref = strtod(txt, NULL), v = 0;
    if (w != 0 && acq_num_el(w, q, neg, &v)) {
        decided++;
        if (memcmp(&v, &ref, sizeof v) != 0) {
            print_error("acq_num_el(%s): %.17g, strtod %.17g\n", txt, v, ref);
            fail();
        }
    } else {
        declined += isnormal(ref) != 0;
    }
    check_text(txt);
}

static uint64_t random_mantissa(void)
{
    static const uint64_t p10[20] = { 1, 10, 100, 1000, 10000, 100000, 1000000, 10000000,
        100000000, 1000000000, 10000000000ULL, 100000000000ULL, 1000000000000ULL,
        10000000000000ULL, 100000000000000ULL, 1000000000000000ULL, 10000000000000000ULL,
        100000000000000000ULL, 1000000000000000000ULL, 10000000000000000000ULL };
    int nd = 1 + (int)(next_rand() % 19);
    uint64_t w = next_rand() % (p10[nd] - p10[nd - 1]) + p10[nd - 1];
    return w;
}

static void test_random(void **state)
{
    (void)state;
    declined = decided = 0;
    for (long i = 0; i < NRAND; i++) {
        uint64_t w = random_mantissa();
        long q = (long)(next_rand() % 700) - 360;   /* past both ends of the table */
        check_wq(w, q, (int)(next_rand() & 1));
    }
    /* where the result is a normal double, almost every case is decided here */
    print_message("decided %ld, declined %ld (normal results)\n", decided, declined);
    assert_true(declined * 1000 < decided);
}

/* 17-digit printings of random doubles (what %.17g and repr() write), and 19 digits */
static void test_printed(void **state)
{
    (void)state;
    char txt[64];
    for (long i = 0; i < NRAND / 3; i++) {
        uint64_t bits = next_rand();
        double x;
        memcpy(&x, &bits, sizeof x);
        if (!isfinite(x))
            continue;
        snprintf(txt, sizeof txt, "%.17g", x);
        check_text(txt);
        snprintf(txt, sizeof txt, "%.18e", x);   /* 19 significant digits */
        check_text(txt);
    }
}

/* Numbers exactly halfway between two doubles, and one unit in the last digit either
 * side: an odd 54-bit integer n (doubles there are even) times 2^j; and for an integer
 * h of 54 - k bits (doubles there are 2^(1-k) apart, k = 1, 2, 3) h + 1/2, h + 1/4 and
 * h + 3/4, h + 1/8 .. h + 7/8: written with q = -1, -2, -3 and up to 19 digits. */
static void test_halfway(void **state)
{
    (void)state;
    for (int i = 0; i < 20000; i++) {
        uint64_t n = ((uint64_t)1 << 53) | (next_rand() & (((uint64_t)1 << 53) - 1)) | 1;
        for (int j = 0; j <= 10; j++) {
            uint64_t w = n << j;
            check_wq(w, 0, 0);
            check_wq(w - 1, 0, 0);
            check_wq(w + 1, 0, 1);
        }
        static const int frac[3][4] = { { 5 }, { 25, 75 }, { 125, 375, 625, 875 } };
        static const uint64_t scale[3] = { 10, 100, 1000 };
        for (int k = 1; k <= 3; k++)
            for (int f = 0; f < (1 << (k - 1)); f++) {
                uint64_t w = (n >> k) * scale[k - 1] + (uint64_t)frac[k - 1][f];
                check_wq(w, -k, 0);
                check_wq(w - 1, -k, 1);
                check_wq(w + 1, -k, 0);
            }
    }
}

static void test_subnormal_and_limits(void **state)
{
    (void)state;
    char txt[64];
    for (int i = 0; i < 100000; i++) {   /* random subnormals, printed fully and short */
        uint64_t bits = next_rand() & (((uint64_t)1 << 52) - 1);
        double x;
        memcpy(&x, &bits, sizeof x);
        snprintf(txt, sizeof txt, "%.17g", x);
        check_text(txt);
        snprintf(txt, sizeof txt, "%.*e", (int)(next_rand() % 19), x);
        check_text(txt);
    }
    static const char *const hard[] = {
        "4.9406564584124654e-324", "2.4703282292062327e-324", "2.4703282292062328e-324",
        "2.2250738585072011e-308", "2.2250738585072012e-308", "2.2250738585072014e-308",
        "2.225073858507201136057409796709131975934819546351645648e-308",
        "1.7976931348623157e308", "1.7976931348623158e308", "1.7976931348623159e308",
        "9.9999999999999999999e307", "1e308", "1e309", "1e-307", "1e-308", "1e-323",
        "1e-324", "1e-325", "1e-342", "1e-343", "9999999999999999999e-343",
        "9999999999999999999e-342", "9999999999999999999e288", "9999999999999999999e289",
        "1844674407370955161e1", "18446744073709551615", "9007199254740993",
        "9007199254740992.5", "4503599627370496.5", "4503599627370497.5",
        "7.2057594037927933e16", "123456789012345678e-30", "0.1", "0.3", "5e-324",
        "1e23", "8.98846567431158e307", "1.00000000000000011102230246251565404236316680908203125",
        "1.00000000000000011102230246251565404236316680908203124",
        "1.00000000000000011102230246251565404236316680908203126",
    };
    for (size_t i = 0; i < sizeof hard / sizeof hard[0]; i++)
        check_text(hard[i]);
    for (long q = -360; q <= 330; q++) {   /* every exponent, the ends of 19 digits */
        check_wq(1, q, 0);
        check_wq(9999999999999999999ULL, q, 0);
        check_wq(1000000000000000000ULL, q, 1);
        check_wq(5, q, 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random),
        cmocka_unit_test(test_printed),
        cmocka_unit_test(test_halfway),
        cmocka_unit_test(test_subnormal_and_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
