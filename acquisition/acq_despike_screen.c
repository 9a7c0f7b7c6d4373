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

#ifdef SCREEN_X86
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

/* The last m % step residuals, one at a time, into *sum and *hi. */
static void tail(const double *x, size_t j, size_t m, double *sum, double *hi)
{
    for (; j < m; j++) {
        double v = absres(x + j);
        *sum += v;
        *hi = v > *hi ? v : *hi;
    }
}

/* |v| lane by lane, for each vector width. */
static inline __m128d abs2(__m128d v)
{
    return _mm_and_pd(v, _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL)));
}
__attribute__((target("avx2"), always_inline)) static inline __m256d abs4(__m256d v)
{
    return _mm256_and_pd(v, _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL)));
}
#define NO_CLEAR() ((void)0)

/* x_p - the cubic prediction, lane by lane: the scalar formula's operations in order. */
#define RES(P, p)                                                                          \
    P##_sub_pd(P##_loadu_pd(p),                                                            \
               P##_mul_pd(P##_sub_pd(P##_mul_pd(four, P##_add_pd(P##_loadu_pd((p) - 1),    \
                                                                 P##_loadu_pd((p) + 1))), \
                                     P##_add_pd(P##_loadu_pd((p) - 2),                     \
                                                P##_loadu_pd((p) + 2))),                   \
                          sixth))

/* One form of the screen, W residuals a vector, two vectors a step (two sums and two
 * maxima in flight): P the intrinsics' prefix, V its vector type, ABS its |v|, CLEAR
 * what ends its vector code (a vzeroupper: GCC left the upper halves dirty here, and
 * the scalar SSE code after them, the key fit, ran 3x slower until it was there). A
 * NaN |r| leaves the maximum as it was (max_pd(v, h) is v > h ? v : h). */
#define SCREEN_FORM(NAME, ATTR, V, W, P, ABS, CLEAR)                                       \
    ATTR static int NAME(const double *x, size_t m, double *mx)                          \
    {                                                                                     \
        const V four = P##_set1_pd(4.0), sixth = P##_set1_pd(1.0 / 6.0);                  \
        V s0 = P##_setzero_pd(), s1 = s0, h0 = s0, h1 = s0;                               \
        size_t j = 0;                                                                     \
        for (; j + 2 * (W) <= m; j += 2 * (W)) {                                          \
            V v0 = ABS(RES(P, x + j)), v1 = ABS(RES(P, x + j + (W)));                      \
            s0 = P##_add_pd(s0, v0);                                                      \
            s1 = P##_add_pd(s1, v1);                                                      \
            h0 = P##_max_pd(v0, h0);                                                      \
            h1 = P##_max_pd(v1, h1);                                                      \
        }                                                                                 \
        double s[W], h[W], sum = 0, hi = 0;                                               \
        P##_storeu_pd(s, P##_add_pd(s0, s1));                                             \
        P##_storeu_pd(h, P##_max_pd(h0, h1));                                             \
        CLEAR();                                                                          \
        for (int k = 0; k < (W); k++) {                                                   \
            sum += s[k];                                                                  \
            hi = h[k] > hi ? h[k] : hi;                                                   \
        }                                                                                 \
        tail(x, j, m, &sum, &hi);                                                         \
        *mx = hi;                                                                         \
        return settle(x, m, sum, hi);                                                     \
    }

/* SSE2 (any x86-64), AVX2 and AVX-512F; none with FMA (-mavx512f would bring it: the
 * compiler is told to fuse nothing there). */
SCREEN_FORM(screen_sse2, , __m128d, 2, _mm, abs2, NO_CLEAR)
SCREEN_FORM(screen_avx2, __attribute__((target("avx2"))), __m256d, 4, _mm256, abs4,
            _mm256_zeroupper)
SCREEN_FORM(screen_avx512, __attribute__((target("avx512f"), optimize("fp-contract=off"))),
            __m512d, 8, _mm512, _mm512_abs_pd, _mm256_zeroupper)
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
