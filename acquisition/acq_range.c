/* acq_range.c - a channel's range widened by a block, 8 or 16 samples a step
 * (acq_range.h). */
#include "acq_range.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define RANGE_X86 1
#endif

/* The plain loop: four running pairs keep the CPU's pipelines busy. */
static void plain(const double *x, size_t n, double *lo, double *hi)
{
    double l[4] = { *lo, *lo, *lo, *lo }, h[4] = { *hi, *hi, *hi, *hi };
    size_t i = 0;
    for (; i + 4 <= n; i += 4)
        for (int k = 0; k < 4; k++) {
            l[k] = x[i + k] < l[k] ? x[i + k] : l[k];
            h[k] = x[i + k] > h[k] ? x[i + k] : h[k];
        }
    for (; i < n; i++) {
        l[0] = x[i] < l[0] ? x[i] : l[0];
        h[0] = x[i] > h[0] ? x[i] : h[0];
    }
    for (int k = 1; k < 4; k++) {
        l[0] = l[k] < l[0] ? l[k] : l[0];
        h[0] = h[k] > h[0] ? h[k] : h[0];
    }
    *lo = l[0];
    *hi = h[0];
}

#ifdef RANGE_X86
/* The zero the plain loop keeps where a block's extreme is zero and the range's was
 * not: the first zero of the first of its pairs that has one (pair 0 also holds the
 * last n % 4 samples). */
static double first_zero(const double *x, size_t n)
{
    size_t n4 = n - n % 4;
    for (size_t k = 0; k < 4; k++) {
        for (size_t i = k; i < n4; i += 4)
            if (x[i] == 0)
                return x[i];
        for (size_t i = n4; k == 0 && i < n; i++)
            if (x[i] == 0)
                return x[i];
    }
    return 0.0;
}

/* The lanes' extremes and the last samples into [*lo, *hi], then the zeros' signs. */
static void finish(const double *x, size_t n, size_t i, const double *l, const double *h,
                   int nl, double *lo, double *hi)
{
    double a = l[0], b = h[0];
    for (int k = 1; k < nl; k++) {
        a = l[k] < a ? l[k] : a;
        b = h[k] > b ? h[k] : b;
    }
    for (; i < n; i++) {
        a = x[i] < a ? x[i] : a;
        b = x[i] > b ? x[i] : b;
    }
    if (a == 0 && !(*lo == 0))
        a = first_zero(x, n);
    if (b == 0 && !(*hi == 0))
        b = first_zero(x, n);
    *lo = a;
    *hi = b;
}

#define NO_CLEAR() ((void)0)

/* One fast form, W samples a vector, four vectors a step: P the intrinsics' prefix, V
 * its vector type, CLEAR what ends its vector code (a vzeroupper before the scalar SSE
 * code: dirty upper halves slowed the key fit after it 3x). min_pd(x, l) is
 * x < l ? x : l, a NaN x leaving l: the plain loop's step. */
#define RANGE_STEP(P, a, l, h) (l = P##_min_pd(a, l), h = P##_max_pd(a, h))
#define RANGE_FORM(NAME, ATTR, V, W, P, CLEAR)                                             \
    ATTR static void NAME(const double *x, size_t n, double *lo, double *hi)             \
    {                                                                                     \
        V l0 = P##_set1_pd(*lo), l1 = l0, l2 = l0, l3 = l0;                               \
        V h0 = P##_set1_pd(*hi), h1 = h0, h2 = h0, h3 = h0;                               \
        size_t i = 0;                                                                     \
        for (; i + 4 * (W) <= n; i += 4 * (W)) {                                          \
            RANGE_STEP(P, P##_loadu_pd(x + i), l0, h0);                                   \
            RANGE_STEP(P, P##_loadu_pd(x + i + (W)), l1, h1);                             \
            RANGE_STEP(P, P##_loadu_pd(x + i + 2 * (W)), l2, h2);                         \
            RANGE_STEP(P, P##_loadu_pd(x + i + 3 * (W)), l3, h3);                         \
        }                                                                                 \
        double ls[W], hs[W];                                                              \
        P##_storeu_pd(ls, P##_min_pd(P##_min_pd(l0, l1), P##_min_pd(l2, l3)));            \
        P##_storeu_pd(hs, P##_max_pd(P##_max_pd(h0, h1), P##_max_pd(h2, h3)));            \
        CLEAR();                                                                          \
        finish(x, n, i, ls, hs, (W), lo, hi);                                             \
    }

RANGE_FORM(fast_sse2, , __m128d, 2, _mm, NO_CLEAR)
RANGE_FORM(fast_avx2, __attribute__((target("avx2"))), __m256d, 4, _mm256, _mm256_zeroupper)
#endif

int acq_range_widen_form(int form, const double *x, size_t n, double *lo, double *hi)
{
    switch (form) {
    case ACQ_RANGE_PLAIN:
        plain(x, n, lo, hi);
        return 0;
#ifdef RANGE_X86
    case ACQ_RANGE_SSE2:
        fast_sse2(x, n, lo, hi);
        return 0;
    case ACQ_RANGE_AVX2:
        if (!__builtin_cpu_supports("avx2"))
            return -1;
        fast_avx2(x, n, lo, hi);
        return 0;
#endif
    default:
        return -1;
    }
}

void acq_range_widen(const double *x, size_t n, double *lo, double *hi)
{
#ifdef RANGE_X86
    if (__builtin_cpu_supports("avx2"))
        fast_avx2(x, n, lo, hi);
    else
        fast_sse2(x, n, lo, hi);
#else
    plain(x, n, lo, hi);
#endif
}
