/* acq_csv_fast.c - the CSV reader's fast path: a plain row found and parsed in one pass
 * (acq_csv_fast.h). Two forms of the same loop: for any x86-64 (SSE2) or other CPU, and
 * for AVX2 (32-byte compares, four fields at a time: acq_csv_lanes.h), chosen per call
 * by what the CPU has. */
#include "acq_csv_fast.h"

#include "acq_csv_lanes.h"
#include "acq_num_fast.h"

#if (defined(__SSE2__) || defined(__x86_64__)) && !defined(ACQ_CSV_NO_SIMD)
#include <emmintrin.h>
#define CSV_FAST_SSE2 1
#endif

#define INLINE static inline __attribute__((always_inline))

/* Field f of the row at ls, ending at ls + at[f], into *dst (times its factor). */
INLINE int one_field(const acq_csv_row *r, const char *ls, const unsigned *at, size_t f,
                     double *dst)
{
    const char *p = ls + (at[(ptrdiff_t)f - 1] + 1u), *e = ls + at[f];
    double v, s = r->to_si[f];
    /* a field of at most 8 bytes is below 1e8: times a factor below 1e300 it stays
     * finite; other numbers are checked (1e308 Hz is no finite rad/s) */
    if (!((acq_num_fast_field(p, e, r->dec, &v) == ACQ_NUM_OK) & r->small_si)) {
        const char *q;
        if (acq_num_parse_padded(p, r->dec, &v, &q) != ACQ_NUM_OK || q != e
            || !(v * s - v * s == 0))
            return 0;
    }
    *dst = v * s;
    return 1;
}

/* Fields f .. nf-1, one at a time. */
INLINE int fields_from(const acq_csv_row *r, const char *ls, const unsigned *at, size_t f,
                       double *dst, size_t stride)
{
    for (; f < r->nfield; f++)
        if (!one_field(r, ls, at, f, dst + f * stride))
            return 0;
    return 1;
}

/* The separators of one 64-byte step (sm) before its first '\n' (nm) into at[] (at
 * most max in all). */
INLINE int take_seps(uint64_t sm, uint64_t nm, unsigned base, size_t max, unsigned *at,
                     size_t *n)
{
    if (nm)
        sm &= (nm & (0 - nm)) - 1;   /* below the lowest '\n' */
    while (sm) {
        if (*n == max)
            return 0;
        at[(*n)++] = base + (unsigned)__builtin_ctzll(sm);
        sm &= sm - 1;
    }
    return 1;
}

/* The row's end: '\r' before its '\n' is not part of the last field. */
INLINE const char *row_end(const char *ls, const char *nl)
{
    return nl > ls && nl[-1] == '\r' ? nl - 1 : nl;
}

#ifdef ACQ_CSV_LANES
__attribute__((target("avx2,bmi"))) static int fields_avx2(const acq_csv_row *r,
                                                           const char *ls, const unsigned *at,
                                                           double *dst, size_t stride)
{
    size_t f = 0;
    /* no call in this loop, so the lanes' constants stay in registers; from the first
     * group they do not take on, the fields go one at a time */
    if (r->small_si)
        while (f + 4 <= r->nfield
               && acq_csv_lanes4(ls, at + f, r->dec, r->to_si + f, dst + f * stride, stride))
            f += 4;
    return fields_from(r, ls, at, f, dst, stride);
}

/* acq_csv_fast_row with AVX2: the row's separators into at[] and its '\n' found 64
 * bytes a step (reading up to 63 bytes past lim), then its fields. */
__attribute__((target("avx2,bmi"))) static int row_avx2(const acq_csv_row *r, const char *ls,
                                                        const char *lim, double *dst,
                                                        size_t stride, const char **next)
{
    unsigned at_[ACQ_CHAN_MAX + 2], *at = at_ + 1;   /* at[-1] + 1: field 0's start */
    const __m256i vs = _mm256_set1_epi8(r->sep), vn = _mm256_set1_epi8('\n');
    const size_t max = r->nfield - 1;
    size_t n = 0;
    for (const char *p = ls; p < lim; p += 64) {
        __m256i c0 = _mm256_loadu_si256((const __m256i *)(const void *)p);
        __m256i c1 = _mm256_loadu_si256((const __m256i *)(const void *)(p + 32));
        uint64_t sm = (uint64_t)(unsigned)_mm256_movemask_epi8(_mm256_cmpeq_epi8(c0, vs))
                    | (uint64_t)(unsigned)_mm256_movemask_epi8(_mm256_cmpeq_epi8(c1, vs)) << 32;
        uint64_t nm = (uint64_t)(unsigned)_mm256_movemask_epi8(_mm256_cmpeq_epi8(c0, vn))
                    | (uint64_t)(unsigned)_mm256_movemask_epi8(_mm256_cmpeq_epi8(c1, vn)) << 32;
        if (!take_seps(sm, nm, (unsigned)(p - ls), max, at, &n))
            return 0;
        if (nm) {
            const char *nl = p + __builtin_ctzll(nm);
            if (nl >= lim || n != max)
                return 0;
            at[-1] = (unsigned)-1;
            at[max] = (unsigned)(row_end(ls, nl) - ls);
            if (!fields_avx2(r, ls, at, dst, stride))
                return 0;
            *next = nl + 1;
            return 1;
        }
    }
    return 0;
}
#endif

/* The same for any CPU: 16 bytes a step with SSE2, else byte by byte. */
static int row_plain(const acq_csv_row *r, const char *ls, const char *lim, double *dst,
                     size_t stride, const char **next)
{
    unsigned at_[ACQ_CHAN_MAX + 2], *at = at_ + 1;
    const size_t max = r->nfield - 1;
    size_t n = 0;
    const char *nl = NULL;
#ifdef CSV_FAST_SSE2
    const __m128i vs = _mm_set1_epi8(r->sep), vn = _mm_set1_epi8('\n');
    for (const char *p = ls; !nl && p < lim; p += 64) {
        uint64_t sm = 0, nm = 0;
        for (int k = 0; k < 4; k++) {
            __m128i c = _mm_loadu_si128((const __m128i *)(const void *)(p + 16 * k));
            sm |= (uint64_t)(unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(c, vs)) << (16 * k);
            nm |= (uint64_t)(unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(c, vn)) << (16 * k);
        }
        if (!take_seps(sm, nm, (unsigned)(p - ls), max, at, &n))
            return 0;
        if (nm)
            nl = p + __builtin_ctzll(nm);
    }
#else
    for (const char *p = ls; !nl && p < lim; p++) {
        if (*p == '\n')
            nl = p;
        else if (*p == r->sep) {
            if (n == max)
                return 0;
            at[n++] = (unsigned)(p - ls);
        }
    }
#endif
    if (!nl || nl >= lim || n != max)
        return 0;
    at[-1] = (unsigned)-1;
    at[max] = (unsigned)(row_end(ls, nl) - ls);
    if (!fields_from(r, ls, at, 0, dst, stride))
        return 0;
    *next = nl + 1;
    return 1;
}

int acq_csv_fast_fields(const acq_csv_row *r, const char *ls, const unsigned *at,
                        double *dst, size_t stride)
{
#ifdef ACQ_CSV_LANES
    if (__builtin_cpu_supports("avx2"))
        return fields_avx2(r, ls, at, dst, stride);
#endif
    return fields_from(r, ls, at, 0, dst, stride);
}

int acq_csv_fast_row(const acq_csv_row *r, const char *ls, const char *lim, double *dst,
                     size_t stride, const char **next)
{
    if (r->skip || r->nfield == 0 || r->nfield > ACQ_CHAN_MAX + 1)
        return 0;
#ifdef ACQ_CSV_LANES
    if (__builtin_cpu_supports("avx2"))
        return row_avx2(r, ls, lim, dst, stride, next);
#endif
    return row_plain(r, ls, lim, dst, stride, next);
}
