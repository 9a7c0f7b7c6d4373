/* test_rng.h - the seeded xorshift generator of the despiker's tests (static, header
 * only): urand uniform in (0, 1), grand standard normal (Box-Muller). */
#ifndef TEST_RNG_H
#define TEST_RNG_H

#include <math.h>
#include <stdint.h>

typedef struct rng {
    uint64_t s;
} rng;

static inline double urand(rng *r)
{
    r->s ^= r->s << 13;
    r->s ^= r->s >> 7;
    r->s ^= r->s << 17;
    return ((double)(r->s >> 11) + 0.5) / 9007199254740992.0;
}

static inline double grand(rng *r)
{
    return sqrt(-2.0 * log(urand(r))) * cos(2.0 * M_PI * urand(r));
}

#endif
