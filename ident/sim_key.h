/* sim_key.h - the keyphasor channel of a simulated log (docs/signals.md).
 *
 * Two models of the voltage a keyphasor probe gives over the notch at the zero mark:
 *
 * SIM_KEY_STEP (the default, as a rig records it): the probe gives `level` volts while
 *   the notch is under it and 0 V otherwise, and the A/D samples that: the channel is a
 *   0/level step held sample by sample. The notch comes under the probe at theta = 2 pi k
 *   (the rising edge) and leaves it `width` radians later. Each edge may be displaced in
 *   time by a Gaussian jitter (s rms, a noisy probe or comparator), drawn from the seed
 *   and the edge's number, so the key is reproducible and independent of the sensor
 *   noise. The edge time is then only known to within one sample: a detector that
 *   interpolates across the threshold finds it half-way between the two samples that
 *   bracket it, an error uniform over +-T/2 (T/sqrt(12) rms, 58 us at 5 kHz).
 *
 * SIM_KEY_IDEAL (for tests of the ideal case): the edges are linear ramps `ramp` seconds
 *   wide that pass `threshold` exactly at the edge angle, so a detector interpolating
 *   linearly between the two samples around the crossing finds the exact edge time (for
 *   thresholds between 25 % and 75 % of level). No jitter.
 *
 * The voltage at one sample depends on the angle theta (rad), speed omega (rad/s) and
 * angular acceleration alpha (rad/s^2) at that sample only.
 */
#ifndef SIM_KEY_H
#define SIM_KEY_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { SIM_KEY_STEP = 0, SIM_KEY_IDEAL = 1 } sim_key_model;

typedef struct sim_key {
    sim_key_model model;
    double level;        /* V, high level */
    double threshold;    /* V, crossing level of the ideal ramps */
    double width;        /* rad, notch width (angle the key is high) */
    double jitter;       /* s rms, edge time jitter (step model) */
    uint64_t seed;       /* jitter seed */
    double ramp;         /* s, width of an ideal ramp */
} sim_key;

/* Fill k; duty = width / (2 pi) in (0, 0.5); fs_hz the sample rate, wtop (rad/s) the
 * highest speed of the run (the ideal ramps narrow so that they fit a revolution). */
void sim_key_init(sim_key *k, sim_key_model model, double level, double threshold,
                  double duty, double jitter, uint64_t seed, double fs_hz, double wtop);

/* The key voltage (V) at a sample where the rotor is at angle theta (rad, the rising
 * edges at 2 pi k), speed omega (rad/s) and acceleration alpha (rad/s^2). */
double sim_key_volts(const sim_key *k, double theta, double omega, double alpha);

#ifdef __cplusplus
}
#endif
#endif
