/* sim_noise.h - the Gaussian sensor noise of a simulated log: xoshiro256** (Blackman &
 * Vigna 2018) seeded by splitmix64, Box-Muller with both values used. Reproducible
 * from the seed on every platform. */
#ifndef SIM_NOISE_H
#define SIM_NOISE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sim_noise {
    uint64_t s[4];
    int have_spare;
    double spare;
} sim_noise;

void sim_noise_seed(sim_noise *n, uint64_t seed);
/* A standard normal deviate. */
double sim_noise_gauss(sim_noise *n);

#ifdef __cplusplus
}
#endif
#endif
