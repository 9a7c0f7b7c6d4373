/* amb_model.h - one active magnetic bearing axis: PID on the sensor displacement, current
 * amplifier, controller delay, linearised force, and the nonlinear force law.
 *
 * Per axis (docs/conventions.md, thesis eqs. 2.6, 2.8, 3.4-3.6):
 *     i = -g(s) y,   g(s) = (kp + kint/s + kd fb s/(s + fb)) * A(s) * D(s)
 *     f = ki i + ks d
 * y: displacement along the axis at the sensor node, d: at the bearing node (m); i (A),
 * f (N) along the axis.  A(s) = wa/(s + wa) is the current amplifier (wa = amp_bw, rad/s;
 * 0: ideal), D(s) = exp(-s tau) the controller delay (tau = delay, s; 0: none).  In the
 * frequency domain the delay is exact; in state space it is the (1,1) Pade approximant
 * (1 - s tau/2)/(1 + s tau/2), whose phase error is (w tau)^3/12 rad (1.4e-4 rad at
 * 600 rad/s for one 5 kHz sample).  The effective stiffness is ke = kp ki - ks (eq. 5.1).
 *
 * Axes r and s of bearing b point along u_r = (cos beta, sin beta), u_s = (-sin beta,
 * cos beta) in the x-y plane, beta = rotor_amb.axis_angle (pi/4: docs/conventions.md's r/s).
 * Parameters travel as amb_axis, one per bearing axis, ax[2 b + a] (a = ROTOR_AXIS_R/S),
 * so that identification can override ki, ks and the PID per axis without touching the
 * rotor description.
 */
#ifndef AMB_MODEL_H
#define AMB_MODEL_H

#include <complex.h>
#include <stddef.h>

#include "rotor_desc.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amb_axis {
    double ki;          /* N/A, current gain */
    double ks;          /* N/m, negative stiffness (positive number, force +ks d) */
    rotor_pid pid;      /* kp A/m, kint A/(m s), kd A s/m, fb rad/s */
    double amp_bw;      /* rad/s, amplifier bandwidth (0: ideal) */
    double delay;       /* s, controller delay (0: none) */
} amb_axis;

#define AMB_CTRL_MAXSTATE 4

/* A controller realisation, input y (m), output current i (A):
 *     xc' = A xc + B y,   i = C xc + D y   (the minus sign of the PID is inside C, D). */
typedef struct amb_ctrl_ss {
    int n;                                       /* states, 0..AMB_CTRL_MAXSTATE */
    double A[AMB_CTRL_MAXSTATE * AMB_CTRL_MAXSTATE];  /* 1/s, column-major n x n */
    double B[AMB_CTRL_MAXSTATE];                 /* state units per m */
    double C[AMB_CTRL_MAXSTATE];                 /* A per state unit */
    double D;                                    /* A/m */
} amb_ctrl_ss;

/* Nonlinear force law of one axis, thesis eq. 2.8:
 *     f = k [ (i0 + i)^2 / (s0 - d)^2 - (i0 - i)^2 / (s0 + d)^2 ]
 * with each coil current i0 +- i clipped to [0, i_max] (i_max 0: no limit).  Its
 * linearisation at d = i = 0 is ki = 4 k i0 / s0^2, ks = 4 k i0^2 / s0^3 (eq. 2.10). */
typedef struct amb_nl {
    double k;           /* N m^2/A^2 */
    double i0;          /* A */
    double s0;          /* m */
    double i_max;       /* A, 0: none */
} amb_nl;

/* ax[2 b + a] from the rotor description (2 * d->namb entries). */
void amb_model_axes(const rotor_desc *d, amb_axis *ax);

/* Unit vector of axis a (ROTOR_AXIS_R/S) of a bearing with r-axis angle beta, in x, y. */
void amb_model_axis_dir(double beta, int a, double u[2]);

/* The PID alone, kp + kint/s + kd fb s/(s + fb), A/m. */
double complex amb_model_pid(const amb_axis *a, double complex s);
/* g(s) = PID * amplifier * exact delay, A/m (i = -g y). */
double complex amb_model_ctrl(const amb_axis *a, double complex s);
/* Dynamic stiffness of a collocated axis, ki g(s) - ks, N/m (f = -H d). */
double complex amb_model_dynstiff(const amb_axis *a, double complex s);

/* State-space controller (Pade delay).  AMB_OK; AMB_EINPUT if a parameter is negative or
 * not finite, or kd != 0 with fb = 0 (an unfiltered derivative has no realisation). */
int amb_model_ctrl_ss(const amb_axis *a, amb_ctrl_ss *ss);

/* The force law of one axis with the linearisation (ki, ks) of amb_axis a, keeping the
 * air gap s0 of the bearing: i0 = s0 ks / ki, k = ki s0^2 / (4 i0).  With the design
 * values of the rig this returns the bearing's own i0 and k (eq. 2.11).  AMB_EINPUT if
 * ki, ks or s0 is not positive. */
int amb_model_nl(const rotor_amb *b, const amb_axis *a, amb_nl *nl);
/* Force (N) at bearing displacement d (m) and control current i (A); *dfdd, *dfdi (N/m,
 * N/A) the derivatives there (may be NULL). */
double amb_model_nl_force(const amb_nl *nl, double d, double i, double *dfdd, double *dfdi);

#ifdef __cplusplus
}
#endif
#endif
