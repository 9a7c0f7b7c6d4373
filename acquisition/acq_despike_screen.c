/* acq_despike_screen.c - the despiker's chunk screen, residuals 4, 8 or 16 at a time
 * (acq_despike_screen.h). */
#include "acq_despike_screen.h"

#include "acq_despike.h"

#include <math.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SCREEN_X86 1
#endif

#define MARGIN 1e-9        /* relative: the ordered sum decides within it */
#define SUM_LO 1e-280      /* the unordered sum's range where the margin holds: */
#define SUM_HI 1e300       /* no underflow in 5 sum / m, no overflow of the sum */

/* |x_0 - cubic prediction| (acq_despike.c's resid, operation for operation). */
static inline double absres(const double *x)
{
    return fabs(x[0] - (4.0 * (x[-1] + x[1]) - (x[-2] + x[2])) * (1.0 / 6.0));
}

/* The decision with the sum added in order, as the scalar screen always did. */
static int ordered(const double *x, size_t m, double mx)
{
    double sum = 0;
    for (size_t j = 0; j < m; j++)
        sum += absres(x + j);
    return mx > ACQ_DESPIKE_SCREEN * sum / (double)m;
}

/* The decision from an unordered sum where the margin settles it, else the ordered. */
static int settle(const double *x, size_t m, double sum, double mx)
{
    if (!(mx > 0))
        return 0;          /* every |r| is 0 (or NaN): the ordered test fails too */
    if (sum >= SUM_LO && sum <= SUM_HI) {
        double t = ACQ_DESPIKE_SCREEN * sum / (double)m;
        if (mx > t * (1 + MARGIN))
            return 1;
        if (mx < t * (1 - MARGIN))
            return 0;
    }
    return ordered(x, m, mx);
}

/* The scalar form: sum and max in one pass. */
static int screen_plain(const double *x, size_t m, double *mx)
{
    double sum = 0, hi = 0;
    for (size_t j = 0; j < m; j++) {
        double v = absres(x + j);
        sum += v;
        hi = v > hi ? v : hi;
    }
    *mx = hi;
    return hi > ACQ_DESPIKE_SCREEN * sum / (double)m;
}

/* The last m % step residuals, one at a time, into *sum and *hi. */
static void tail(const double *x, size_t j, size_t m, double *sum, double *hi)
{
    for (; j < m; j++) {
        double v = absres(x + j);
        *sum += v;
        *hi = v > *hi ? v : *hi;
    }
}

#ifdef SCREEN_X86
/* |r| of the two samples at p: the scalar formula's operations, lane by lane. */
static inline __m128d res2(const double *p)
{
    const __m128d four = _mm_set1_pd(4.0), sixth = _mm_set1_pd(1.0 / 6.0),
                  absm = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
    __m128d a = _mm_add_pd(_mm_loadu_pd(p - 1), _mm_loadu_pd(p + 1)),
            b = _mm_add_pd(_mm_loadu_pd(p - 2), _mm_loadu_pd(p + 2)),
            q = _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(four, a), b), sixth);
    return _mm_and_pd(_mm_sub_pd(_mm_loadu_pd(p), q), absm);
}

static int screen_sse2(const double *x, size_t m, double *mx)
{
    __m128d s0 = _mm_setzero_pd(), s1 = s0, h0 = s0, h1 = s0;
    size_t j = 0;
    for (; j + 4 <= m; j += 4) {
        __m128d v0 = res2(x + j), v1 = res2(x + j + 2);
        s0 = _mm_add_pd(s0, v0);
        s1 = _mm_add_pd(s1, v1);
        h0 = _mm_max_pd(v0, h0);      /* a NaN v leaves h as it was */
        h1 = _mm_max_pd(v1, h1);
    }
    double s[2], h[2];
    _mm_storeu_pd(s, _mm_add_pd(s0, s1));
    _mm_storeu_pd(h, _mm_max_pd(h0, h1));
    double sum = s[0] + s[1], hi = h[0] > h[1] ? h[0] : h[1];
    tail(x, j, m, &sum, &hi);
    *mx = hi;
    return settle(x, m, sum, hi);
}

/* |r| of the four samples at p, as res2. */
__attribute__((target("avx2"), always_inline)) static inline __m256d res4(const double *p)
{
    const __m256d four = _mm256_set1_pd(4.0), sixth = _mm256_set1_pd(1.0 / 6.0),
                  absm = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
    __m256d a = _mm256_add_pd(_mm256_loadu_pd(p - 1), _mm256_loadu_pd(p + 1)),
            b = _mm256_add_pd(_mm256_loadu_pd(p - 2), _mm256_loadu_pd(p + 2)),
            q = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(four, a), b), sixth);
    return _mm256_and_pd(_mm256_sub_pd(_mm256_loadu_pd(p), q), absm);
}

/* AVX2 without FMA: no multiply-add may fuse the formula's roundings. */
__attribute__((target("avx2"))) static int screen_avx2(const double *x, size_t m,
                                                       double *mx)
{
    __m256d s0 = _mm256_setzero_pd(), s1 = s0, h0 = s0, h1 = s0;
    size_t j = 0;
    for (; j + 8 <= m; j += 8) {
        __m256d v0 = res4(x + j), v1 = res4(x + j + 4);
        s0 = _mm256_add_pd(s0, v0);
        s1 = _mm256_add_pd(s1, v1);
        h0 = _mm256_max_pd(v0, h0);
        h1 = _mm256_max_pd(v1, h1);
    }
    double s[4], h[4];
    _mm256_storeu_pd(s, _mm256_add_pd(s0, s1));
    _mm256_storeu_pd(h, _mm256_max_pd(h0, h1));
    _mm256_zeroupper();   /* before scalar SSE code: dirty upper halves slow it 3x */
    double sum = (s[0] + s[1]) + (s[2] + s[3]), hi = 0;
    for (int k = 0; k < 4; k++)
        hi = h[k] > hi ? h[k] : hi;
    tail(x, j, m, &sum, &hi);
    *mx = hi;
    return settle(x, m, sum, hi);
}

/* |r| of the eight samples at p, as res2. */
__attribute__((target("avx512f"), always_inline)) static inline __m512d res8(const double *p)
{
    const __m512d four = _mm512_set1_pd(4.0), sixth = _mm512_set1_pd(1.0 / 6.0);
    __m512d a = _mm512_add_pd(_mm512_loadu_pd(p - 1), _mm512_loadu_pd(p + 1)),
            b = _mm512_add_pd(_mm512_loadu_pd(p - 2), _mm512_loadu_pd(p + 2)),
            q = _mm512_mul_pd(_mm512_sub_pd(_mm512_mul_pd(four, a), b), sixth);
    return _mm512_abs_pd(_mm512_sub_pd(_mm512_loadu_pd(p), q));
}

/* AVX-512F (no FMA either: the compiler is told to fuse nothing). */
__attribute__((target("avx512f"), optimize("fp-contract=off"))) static int
screen_avx512(const double *x, size_t m, double *mx)
{
    __m512d s0 = _mm512_setzero_pd(), s1 = s0, h0 = s0, h1 = s0;
    size_t j = 0;
    for (; j + 16 <= m; j += 16) {
        __m512d v0 = res8(x + j), v1 = res8(x + j + 8);
        s0 = _mm512_add_pd(s0, v0);
        s1 = _mm512_add_pd(s1, v1);
        h0 = _mm512_max_pd(v0, h0);
        h1 = _mm512_max_pd(v1, h1);
    }
    double s[8], h[8];
    _mm512_storeu_pd(s, _mm512_add_pd(s0, s1));
    _mm512_storeu_pd(h, _mm512_max_pd(h0, h1));
    _mm256_zeroupper();
    double sum = 0, hi = 0;
    for (int k = 0; k < 8; k++) {
        sum += s[k];
        hi = h[k] > hi ? h[k] : hi;
    }
    tail(x, j, m, &sum, &hi);
    *mx = hi;
    return settle(x, m, sum, hi);
}
#endif

int acq_despike_screen_form(int form, const double *x, size_t m, double *mx)
{
    switch (form) {
    case ACQ_DESPIKE_SCREEN_PLAIN:
        return screen_plain(x, m, mx);
#ifdef SCREEN_X86
    case ACQ_DESPIKE_SCREEN_SSE2:
        return screen_sse2(x, m, mx);
    case ACQ_DESPIKE_SCREEN_AVX2:
        return __builtin_cpu_supports("avx2") ? screen_avx2(x, m, mx) : -1;
    case ACQ_DESPIKE_SCREEN_AVX512:
        return __builtin_cpu_supports("avx512f") ? screen_avx512(x, m, mx) : -1;
#endif
    default:
        return -1;
    }
}

int acq_despike_screen(const double *x, size_t m, double *mx)
{
#ifdef SCREEN_X86
    if (__builtin_cpu_supports("avx512f"))
        return screen_avx512(x, m, mx);
    if (__builtin_cpu_supports("avx2"))
        return screen_avx2(x, m, mx);
    return screen_sse2(x, m, mx);
#else
    return screen_plain(x, m, mx);
#endif
}
