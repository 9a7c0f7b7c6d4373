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

/* min_pd(x, l) is x < l ? x : l, a NaN x leaving l: the plain loop's step. */
static void fast_sse2(const double *x, size_t n, double *lo, double *hi)
{
    __m128d l0 = _mm_set1_pd(*lo), l1 = l0, l2 = l0, l3 = l0;
    __m128d h0 = _mm_set1_pd(*hi), h1 = h0, h2 = h0, h3 = h0;
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        __m128d a = _mm_loadu_pd(x + i), b = _mm_loadu_pd(x + i + 2),
                c = _mm_loadu_pd(x + i + 4), e = _mm_loadu_pd(x + i + 6);
        l0 = _mm_min_pd(a, l0);
        l1 = _mm_min_pd(b, l1);
        l2 = _mm_min_pd(c, l2);
        l3 = _mm_min_pd(e, l3);
        h0 = _mm_max_pd(a, h0);
        h1 = _mm_max_pd(b, h1);
        h2 = _mm_max_pd(c, h2);
        h3 = _mm_max_pd(e, h3);
    }
    double l[2], h[2];
    _mm_storeu_pd(l, _mm_min_pd(_mm_min_pd(l0, l1), _mm_min_pd(l2, l3)));
    _mm_storeu_pd(h, _mm_max_pd(_mm_max_pd(h0, h1), _mm_max_pd(h2, h3)));
    finish(x, n, i, l, h, 2, lo, hi);
}

__attribute__((target("avx2"))) static void fast_avx2(const double *x, size_t n,
                                                      double *lo, double *hi)
{
    __m256d l0 = _mm256_set1_pd(*lo), l1 = l0, l2 = l0, l3 = l0;
    __m256d h0 = _mm256_set1_pd(*hi), h1 = h0, h2 = h0, h3 = h0;
    size_t i = 0;
    for (; i + 16 <= n; i += 16) {
        __m256d a = _mm256_loadu_pd(x + i), b = _mm256_loadu_pd(x + i + 4),
                c = _mm256_loadu_pd(x + i + 8), e = _mm256_loadu_pd(x + i + 12);
        l0 = _mm256_min_pd(a, l0);
        l1 = _mm256_min_pd(b, l1);
        l2 = _mm256_min_pd(c, l2);
        l3 = _mm256_min_pd(e, l3);
        h0 = _mm256_max_pd(a, h0);
        h1 = _mm256_max_pd(b, h1);
        h2 = _mm256_max_pd(c, h2);
        h3 = _mm256_max_pd(e, h3);
    }
    double l[4], h[4];
    _mm256_storeu_pd(l, _mm256_min_pd(_mm256_min_pd(l0, l1), _mm256_min_pd(l2, l3)));
    _mm256_storeu_pd(h, _mm256_max_pd(_mm256_max_pd(h0, h1), _mm256_max_pd(h2, h3)));
    _mm256_zeroupper();   /* before scalar SSE code: dirty upper halves slow it 3x */
    finish(x, n, i, l, h, 4, lo, hi);
}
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
