/* ident_noise.h - the noise level of run-ups' 1X vectors without any model of the rotor.
 *
 * The vectors of consecutive revolutions share the response and differ by the noise; a
 * difference of order k along the revolutions, D_k X_i = sum_j (-1)^(k-j) C(k, j) X_(i+j),
 * of white noise of variance s^2 per real component has C(2k, k) s^2 per component, so
 *     s^2 = mean |D_k X|^2 / (2 C(2k, k))
 * over the channels and revolutions. The response passes it only as much as it changes
 * from one revolution to the next: the power gain of D_k, (2 sin(phi / 2))^(2k) /
 * C(2k, k) for a vector that turns by phi per revolution, is about sqrt(pi k) at phi = pi
 * and falls off towards phi = 0 the faster the higher k. On a slow sweep the second
 * difference (k = 2) is enough and uses every vector; on a sharp peak swept fast (the
 * heavy rotor at AF 30 and 20 rad/s^2: the speed moves by a peak width per revolution,
 * and the mode left ringing after the peak turns its vector by up to 2.5 rad per
 * revolution against the key for the rest of the run) it reads 2.6 times the noise, and
 * only high orders reach the noise.
 *
 * So the order is chosen from the data: over k = 2, 4, 8, 16, 32 (each while every run has
 * at least 3k vector sets: a higher order's estimate from fewer outputs is too uncertain
 * to choose on), pooled over all runs and channels, a higher order is taken where its
 * estimate of s^2 is lower than the best so far by more than 10 % and by more than 2
 * standard errors of that relative drop. The two estimates share the noise: with h, g the
 * weights of the two differences and r(l) = sum_m h_m g_(m+l) / (|h| |g|), M outputs of
 * white noise give their normalised estimates the covariance sum_l r(l)^2 / M (complex
 * Gaussian: cov(|a|^2, |b|^2) = |E a conj(b)|^2), and the drop the variance
 * (S_kk + S_bb - 2 S_kb) / M. The 10 % allows for noise that is not quite white along the
 * revolutions: the extractor's interpolation kernel reaches into the neighbouring
 * revolutions (correlation 0.01-0.05 between consecutive vectors measured on the three
 * sample rigs), which lowers the noise near phi = pi, and with it the high orders'
 * estimate, by up to 5 % in s^2; on slow sweeps the test keeps k = 2. Every run's noise
 * is then its own estimate at that common order.
 *
 * Measured against the simulator's noise and the noise the vectors actually carry (the
 * same simulated run-ups with and without noise, docs/identify.md): 0.99-1.01 on slow
 * sweeps of the three rigs (k = 2, as before), 1.02 pooled on the heavy rotor at AF 30 and
 * 20 rad/s^2 (k = 16; 0.96-1.12 over five sets of seeds), where the second difference
 * read 2.6.
 */
#ifndef IDENT_NOISE_H
#define IDENT_NOISE_H

#include <stddef.h>

#include "ident_run.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IDENT_NOISE_KMAX 32   /* the highest order tried */

/* The common order (above) of the nrun runs' vectors (nout channels each: X[i * nout + c]);
 * runs with fewer than 3 vector sets are left out; 2 if none qualifies. */
int ident_noise_order(const ident_run *run, size_t nrun, size_t nout);

/* Noise level (m per real component) of one run's vectors from differences of order k
 * (1..IDENT_NOISE_KMAX); NaN if the run has at most k vector sets. */
double ident_noise_run(const ident_run *run, size_t nout, int k);

/* Every run's noise at the common order: noise[nrun] (m per real component), the order
 * into *order if not NULL; the pooled level (weighted by vector sets) returned. */
double ident_noise_runs(const ident_run *run, size_t nrun, size_t nout, double *noise,
                        int *order);

#ifdef __cplusplus
}
#endif
#endif
