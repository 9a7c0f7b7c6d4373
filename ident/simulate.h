/* simulate.h - time simulation of the rotor on its PID bearings: a run-up or a run at
 * constant speed, with unbalance, sampled like the rig's logs (sensor x, y at every
 * station, encoder speed, keyphasor pulse).
 *
 *   simulate *s = NULL;
 *   simulate_create(model, damping, &opts, &s, &diag);
 *   acq_block b;  acq_block_init(&b);
 *   while (simulate_next(s, 4096, &b) == AMB_OK) ...write b...       AMB_EOF at the end
 *   s = simulate_free(s);
 *
 * Model: the closed loop of closed_loop.h (continuous PID, amplifier and Pade delay as
 * controller states) on a modal reduction of the rotor to its free-free modes up to
 * wmax (fe_reduce.h; or the full model), gyroscopic term scaled by the instantaneous
 * speed.  Speed and angle are given functions of time: Omega(t) = w0 + (w1 - w0) t/Tr up
 * to Tr, then w1; theta = theta0 + integral of Omega.  Unbalance force (thesis eq. 3.10,
 * with the angle convention of docs/signals.md), per mass m at radius e and angle alpha:
 *     f = m e (Omega^2 cos(phi) + Omega' sin(phi),  Omega^2 sin(phi) - Omega' cos(phi)),
 *     phi = theta + alpha,   i.e.  f = Re{ (Omega^2 - i Omega') e^{i theta} F_u },
 * F_u = sum m e e^{i alpha} (e_x - i e_y).
 *
 * Linear bearings: exact discretisation at the sample rate.  Over one step the speed is
 * taken constant (its change, Omega' / fs ~ 4e-3 rad/s for a 20 rad/s^2 run-up, is
 * negligible) and the rotating force is integrated exactly:
 *     x_{k+1} = Phi x_k + Re{ (Omega^2 - i Omega') e^{i theta_k} Psi },
 *     Phi = e^{A T},  Psi = (i Omega I - A)^-1 (e^{i Omega T} I - Phi) b_u,
 * A = A(Omega) at the step's mean speed.  During a run-up Phi and Psi are interpolated
 * linearly between speeds speed_step apart (errors ~ (speed_step)^2: 1e-7 relative at
 * 2 rad/s); at constant speed they are exact.  So the simulated steady 1X response equals
 * the frequency response of unbalance_resp.h up to the modal truncation.
 *
 * Nonlinear bearings (eq. 2.8, amb_model_nl, coil currents clipped to 0..i_max): the same
 * state space with the difference between the nonlinear and the linearised force as an
 * extra input, classical fourth-order Runge-Kutta with enough sub-steps per sample that
 * h |lambda|max <= 1.5 (modes up to 1e4 rad/s by default keep that at 4 sub-steps).
 *
 * Digital controller (`digital`, linear bearings): as the rig's dSPACE board, the PID
 * runs at the sample rate on the sampled sensor displacement, as the difference equations
 * z+ = z + T y, w+ = a w + (1 - a) y (a = e^{-fb T}), i = -(kp y + kint z + kd fb (y - w)),
 * and the current computed from sample k is held (zero-order hold) from sample k + d on,
 * d = max(1, round(delay fs)) (one sample for a controller delay of 0); the plant (rotor,
 * negative stiffness, continuous amplifiers) is discretised exactly with held currents.
 * To the rotor this is close to the continuous PID with a delay of (d + 1/2)/fs (the
 * hold adds half a sample): set amb_axis.delay so to compare with unbalance_resp.h.
 *
 * The run starts on the synchronous steady state of the first speed (no start-up
 * transient).  Gravity (`gravity`, the acceleration in the sensor x-y frame; {0, 0} for
 * none, a vertical rotor): the rotor's weight on every node (sim_gravity.h).  The linear
 * loops are linear, so the weight adds the static equilibrium to every sample
 * (superposition): with integral action the sensors read zero mean and the controller
 * currents carry the weight; without it the rotor sags by load / ke.  The nonlinear
 * bearings carry the weight as a constant input, starting on their static equilibrium
 * (the operating point moves).  Sensor noise (Gaussian, rms `noise`) and the recording
 * chain's offsets, gain errors and glitches (`rec`, sim_record.h) are in the logged
 * displacements only; they do not enter the controller.
 *
 * Keyphasor (sim_key.h): by default the sampled 0/key_level step of a probe over a notch
 * key_duty of a revolution wide, rising at theta = 2 pi k, each edge with a timing jitter
 * of key_jitter s rms; or (key_model SIM_KEY_IDEAL) the ideal linear ramps through
 * key_threshold whose interpolated crossing is the exact edge time.
 *
 * Channels of each block (SI): 0 time (s), then x, y (m) of each sensor station in the
 * description's order, then speed (rad/s), then key (V).
 */
#ifndef SIMULATE_H
#define SIMULATE_H

#include <stddef.h>
#include <stdint.h>

#include "acq_source.h"
#include "amb_model.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "sim_key.h"
#include "sim_record.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct simulate_opts {
    double fs_hz;               /* samples per second (the controller rate, 5000) */
    double duration;            /* s */
    double w0, w1;              /* rad/s at t = 0 and at t = ramp_time (w1 = w0: constant) */
    double ramp_time;           /* s (0: the whole duration) */
    double theta0;              /* rad, rotor angle at t = 0 */
    const rotor_unbalance *unb; /* nunb masses */
    size_t nunb;
    const amb_axis *ax;         /* 2 namb bearing axes; NULL: the description's */
    double noise;               /* m rms on each logged displacement (0: none) */
    uint64_t seed;              /* noise generator seed */
    int nonlinear;              /* 1: force law of eq. 2.8 (Runge-Kutta) */
    double wmax;                /* rad/s, free-free modes kept (0: 5e4 linear, 1e4 nonlinear) */
    int full_model;             /* 1: no modal reduction (small models only) */
    double speed_step;          /* rad/s between discretisation speeds of a run-up (0: 2) */
    double key_level;           /* V (0: 5) */
    double key_threshold;       /* V (0: key_level / 2) */
    double key_duty;            /* fraction of a revolution the key is high (0: 0.25) */
    sim_key_model key_model;    /* SIM_KEY_STEP (sampled step, the default) or SIM_KEY_IDEAL */
    double key_jitter;          /* s rms, jitter of each key edge (step model; 0: none) */
    int digital;                /* 1: the controller runs at fs_hz (see above) */
    double gravity[2];          /* m/s^2, gravity in the sensor x-y frame ({0, 0}: none) */
    sim_record_opts rec;        /* offsets, gain errors, glitches of the logged channels */
} simulate_opts;

/* What was built, for reports and tests. */
typedef struct simulate_info {
    size_t nchan;               /* 2 nstation + 3 */
    long long nsamp;            /* samples the run will give */
    size_t nmode;               /* coordinates of the rotor model */
    size_t nstate;              /* first-order states (rotor + controllers) */
    size_t nsub;                /* Runge-Kutta sub-steps per sample (nonlinear), else 1 */
    double wmode_max;           /* rad/s, highest free-free mode kept (full model: 0) */
    double max_real;            /* 1/s, largest real part of the closed-loop eigenvalues at
                                   the first and the last speed (> 0: unstable) */
    const double *sag;          /* 2 nstation, m: static displacement of each logged
                                   channel under the weight (x, y of each station) */
    const double *offset;       /* 2 nstation, m: DC offset of each logged channel */
    const double *gain;         /* 2 nstation, ratio: gain error of each logged channel */
    const double *current;      /* 2 namb, A: static control current of each axis under
                                   the weight (all 0 without gravity) */
    double weight;              /* N, the rotor's weight (0 without gravity) */
} simulate_info;

typedef struct simulate simulate;   /* opaque */

/* AMB_OK; AMB_EINPUT (diag: bad option, unbalance node, bearing data for the force law);
 * AMB_ENOMEM; AMB_ESINGULAR. */
int simulate_create(const fe_model *m, const fe_damping *dmp, const simulate_opts *o,
                    simulate **out, amb_diag *diag);
simulate *simulate_free(simulate *s);   /* NULL allowed; returns NULL */
const simulate_info *simulate_get_info(const simulate *s);

/* The next up to nmax samples into b (reserved as needed, channel-major, b->first and
 * b->t0 set).  AMB_OK, AMB_EOF (no samples left, b->nsamp = 0), AMB_ENOMEM,
 * AMB_ESINGULAR (a discretisation failed). */
int simulate_next(simulate *s, size_t nmax, acq_block *b);

/* Rotor speed (rad/s) and angle (rad) of the run at time t (s). */
void simulate_speed(const simulate_opts *o, double t, double *omega, double *theta);

#ifdef __cplusplus
}
#endif
#endif
