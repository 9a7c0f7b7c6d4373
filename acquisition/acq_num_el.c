/* acq_num_el.c - the Eisel-Lemire decimal-to-double step (acq_num_el.h). */
#include "acq_num_el.h"

#include <string.h>

#include "acq_num_pow5.h"

typedef struct u128 {
    uint64_t hi, lo;
} u128;

static u128 mul64(uint64_t a, uint64_t b)
{
#if defined(__SIZEOF_INT128__)
    __extension__ typedef unsigned __int128 wide;
    wide p = (wide)a * b;
    return (u128){ (uint64_t)(p >> 64), (uint64_t)p };
#else
    uint64_t a0 = (uint32_t)a, a1 = a >> 32, b0 = (uint32_t)b, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (uint32_t)p01 + (uint32_t)p10;
    return (u128){ p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32),
                   (mid << 32) | (uint32_t)p00 };
#endif
}

static int clz64(uint64_t x)
{
    return __builtin_clzll(x);   /* x != 0 */
}

/* floor(q log2 10) for |q| <= 400: 217706 / 2^16 = log2 10 to 6 digits. */
static long floor_log2_10(long q)
{
    long x = 217706L * q;
    return x >= 0 ? x >> 16 : -((-x + 65535) >> 16);
}

int acq_num_el(uint64_t w, long q, int neg, double *v)
{
    if (w == 0 || q < ACQ_NUM_POW5_QMIN || q > ACQ_NUM_POW5_QMAX)
        return 0;
    const uint64_t *p5 = acq_num_pow5[q - ACQ_NUM_POW5_QMIN];
    const int lz = clz64(w);
    w <<= lz;
    u128 pr = mul64(w, p5[0]);
    if ((pr.hi & 0x1FF) == 0x1FF) {   /* the low bits may carry into the kept ones */
        u128 p2 = mul64(w, p5[1]);
        pr.lo += p2.hi;
        pr.hi += p2.hi > pr.lo;
        if (pr.lo == UINT64_MAX && !(q >= -27 && q <= 55))
            return 0;                 /* still undecided: the exact path */
    }
    const int upper = (int)(pr.hi >> 63), shift = upper + 9;
    uint64_t m = pr.hi >> shift;      /* 54 or 55 bits: the mantissa and a rounding bit */
    long e2 = floor_log2_10(q) + 63 + upper - lz + 1023;   /* biased exponent */
    if (e2 <= 0)
        return 0;                     /* subnormal: the exact path */
    if (pr.lo <= 1 && q >= -4 && q <= 23 && (m & 3) == 1 && (m << shift) == pr.hi)
        m &= ~(uint64_t)1;            /* exactly halfway: round to even (down) */
    m += m & 1;
    m >>= 1;
    if (m >= (uint64_t)2 << 52) {     /* rounded up to the next power of two */
        m = (uint64_t)1 << 52;
        e2++;
    }
    if (e2 >= 0x7FF)
        return 0;                     /* overflow: the exact path says so */
    uint64_t bits = (m & ~((uint64_t)1 << 52)) | ((uint64_t)e2 << 52) | ((uint64_t)(neg != 0) << 63);
    memcpy(v, &bits, sizeof *v);
    return 1;
}
