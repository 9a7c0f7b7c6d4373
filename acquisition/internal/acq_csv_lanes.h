/* acq_csv_lanes.h - four fields of a plain CSV row parsed at once, one in each 64-bit
 * lane of an AVX2 register, inline for the AVX2 form of acq_csv_fast.c's row loop.
 *
 * The same steps as acq_num_fast_field, lane by lane: each field's first 8 bytes
 * loaded; a leading '-' made a '0' (a leading zero digit) and remembered; the digits
 * made their values (xor '0') and shifted to the lane's top by its length (so the bytes
 * below are zeros); the lowest dec byte found by a byte compare and isolated as the
 * lowest set bit of its mask, the bytes below it moved up one over it; every byte
 * checked to be a digit; then the eight digits summed in three steps (pairs, quadruples
 * with multiply-adds, the two halves with a 32 x 32-bit product), converted to double
 * and divided by 10^k (k fraction digits, < 8) in one vector division, which rounds
 * each lane correctly as the scalar division does (Clinger): strtod's results. A
 * group with any field that does not fit (more than 8 bytes with its sign, a '+', an
 * exponent, no digit, a byte that is no digit) is left whole to the scalar path.
 */
#ifndef ACQ_CSV_LANES_H
#define ACQ_CSV_LANES_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(ACQ_CSV_NO_AVX2)
#include <immintrin.h>
#define ACQ_CSV_LANES 1

static inline uint64_t acq_csv_lanes_load8(const char *p)
{
    uint64_t w;
    memcpy(&w, p, sizeof w);
    return w;
}

/* Fields 0..3 of the row at ls, field k ending at ls + at[k] and starting at
 * ls + at[k-1] + 1 (at[-1] == (unsigned)-1), each of at most 8 bytes with its sign:
 * 1 and to_si[k] times field k into dst[k * stride], or 0 and nothing stored (the
 * scalar path takes them). Only for callers compiled for AVX2. */
__attribute__((target("avx2,bmi"), always_inline)) static inline int
acq_csv_lanes4(const char *ls, const unsigned *at, char dec, const double *to_si, double *dst,
               size_t stride)
{
    /* by the dec's byte j in a lane (8: none): 10^(7 - j), the fraction's divisor */
    static const double div[9] = { 1e7, 1e6, 1e5, 1e4, 1e3, 1e2, 1e1, 1, 1 };
    const __m256i zero = _mm256_setzero_si256();
    __m128i e32 = _mm_loadu_si128((const __m128i *)(const void *)at);
    __m128i s32 = _mm_add_epi32(_mm_loadu_si128((const __m128i *)(const void *)(at - 1)),
                                _mm_set1_epi32(1));   /* at[-1] + 1 == 0 */
    __m256i len = _mm256_sub_epi64(_mm256_cvtepu32_epi64(e32), _mm256_cvtepu32_epi64(s32));
    unsigned s0 = at[-1] + 1, s1 = at[0] + 1, s2 = at[1] + 1, s3 = at[2] + 1;
    __m256i w = _mm256_set_epi64x(
        (long long)acq_csv_lanes_load8(ls + s3), (long long)acq_csv_lanes_load8(ls + s2),
        (long long)acq_csv_lanes_load8(ls + s1), (long long)acq_csv_lanes_load8(ls + s0));
    /* 1 <= len <= 8 */
    __m256i bad = _mm256_or_si256(_mm256_cmpgt_epi64(len, _mm256_set1_epi64x(8)),
                                  _mm256_cmpgt_epi64(_mm256_set1_epi64x(1), len));
    __m256i neg = _mm256_cmpeq_epi64(_mm256_and_si256(w, _mm256_set1_epi64x(0xFF)),
                                     _mm256_set1_epi64x('-'));
    w = _mm256_xor_si256(w, _mm256_and_si256(neg, _mm256_set1_epi64x('-' ^ '0')));
    __m256i t = _mm256_xor_si256(w, _mm256_set1_epi8('0'));
    t = _mm256_sllv_epi64(t, _mm256_sub_epi64(_mm256_set1_epi64x(64),
                                              _mm256_slli_epi64(len, 3)));
    __m256i dm = _mm256_cmpeq_epi8(t, _mm256_set1_epi8((char)(dec ^ '0')));
    unsigned dmask = (unsigned)_mm256_movemask_epi8(dm);   /* 8 bits a lane */
    __m256i low = _mm256_and_si256(dm, _mm256_sub_epi64(zero, dm));   /* lowest bit */
    __m256i has = _mm256_xor_si256(_mm256_cmpeq_epi64(dm, zero), _mm256_set1_epi64x(-1));
    __m256i below = _mm256_and_si256(_mm256_sub_epi64(low, _mm256_set1_epi64x(1)), has);
    __m256i upto = _mm256_sub_epi64(_mm256_slli_epi64(low, 8), _mm256_set1_epi64x(1));
    __m256i keep = _mm256_or_si256(_mm256_andnot_si256(upto, has),
                                   _mm256_cmpeq_epi64(has, zero));
    t = _mm256_or_si256(_mm256_and_si256(t, keep),
                        _mm256_slli_epi64(_mm256_and_si256(t, below), 8));
    /* a digit is 0..9: 0x76 added leaves its top bit clear, and no other byte's */
    __m256i nodig = _mm256_or_si256(_mm256_add_epi8(t, _mm256_set1_epi8(0x76)), t);
    /* at least one digit: len - (1 if '-') - (1 if a dec) > 0 */
    __m256i nd = _mm256_add_epi64(_mm256_add_epi64(len, neg), has);
    bad = _mm256_or_si256(bad, _mm256_cmpgt_epi64(_mm256_set1_epi64x(1), nd));
    if (_mm256_movemask_epi8(_mm256_or_si256(bad, nodig)) != 0)
        return 0;
    __m256i d16 = _mm256_maddubs_epi16(t, _mm256_set1_epi16(0x010A));      /* 10 a + b */
    __m256i d32 = _mm256_madd_epi16(d16, _mm256_set1_epi32(0x00010064));   /* 100 a + b */
    __m256i d64 = _mm256_add_epi64(_mm256_mul_epu32(d32, _mm256_set1_epi64x(10000)),
                                   _mm256_srli_epi64(d32, 32));
    __m128i q = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(
        d64, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6)));
    __m256d r = _mm256_div_pd(_mm256_cvtepi32_pd(q),
                              _mm256_set_pd(div[__builtin_ctz((dmask >> 24) | 0x100)],
                                            div[__builtin_ctz(((dmask >> 16) & 0xFF) | 0x100)],
                                            div[__builtin_ctz(((dmask >> 8) & 0xFF) | 0x100)],
                                            div[__builtin_ctz((dmask & 0xFF) | 0x100)]));
    r = _mm256_xor_pd(r, _mm256_castsi256_pd(_mm256_and_si256(
                             neg, _mm256_set1_epi64x((long long)0x8000000000000000ULL))));
    r = _mm256_mul_pd(r, _mm256_loadu_pd(to_si));
    __m128d r01 = _mm256_castpd256_pd128(r), r23 = _mm256_extractf128_pd(r, 1);
    _mm_storel_pd(dst, r01);
    _mm_storeh_pd(dst + stride, r01);
    _mm_storel_pd(dst + 2 * stride, r23);
    _mm_storeh_pd(dst + 3 * stride, r23);
    return 1;
}
#endif
#endif
