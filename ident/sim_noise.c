/* sim_noise.c - Gaussian noise for simulated logs (xoshiro256**, Box-Muller). */
#include "sim_noise.h"

#include <math.h>

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

/* xoshiro256** (Blackman & Vigna 2018). */
static uint64_t rng_next(uint64_t s[4])
{
    uint64_t r = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return r;
}

/* Seeded by splitmix64. */
void sim_noise_seed(sim_noise *n, uint64_t seed)
{
    for (int k = 0; k < 4; k++) {
        uint64_t z = (seed += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        n->s[k] = z ^ (z >> 31);
    }
    n->have_spare = 0;
}

/* Box-Muller, both values used. */
double sim_noise_gauss(sim_noise *n)
{
    if (n->have_spare) {
        n->have_spare = 0;
        return n->spare;
    }
    double u1, u2;
    do
        u1 = (double)(rng_next(n->s) >> 11) * 0x1.0p-53;
    while (u1 <= 0.0);
    u2 = (double)(rng_next(n->s) >> 11) * 0x1.0p-53;
    double r = sqrt(-2.0 * log(u1));
    n->spare = r * sin(2.0 * M_PI * u2);
    n->have_spare = 1;
    return r * cos(2.0 * M_PI * u2);
}
