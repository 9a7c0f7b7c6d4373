/* sim_gravity.h - the rotor's weight in a simulation (simulate.h): the static load of
 * gravity on every node, and the closed loop's static equilibrium under it.
 *
 * Load: f = M u_g, with u_g the rigid translation by the gravity acceleration
 * g = (gx, gy) (m/s^2, in the sensor x-y frame) at every node (translations gx, gy,
 * no rotation): the consistent FE load of the shaft's own weight plus the disks' and
 * cores' weights at their nodes. Its sum over the rotor is m_rotor g.
 *
 * Static equilibrium of the linearised closed loop x' = A x + b_g (closed_loop.h, PID
 * controller states included): A0 x_s = -b_g. The velocities are zero there, so the
 * speed (the gyroscopic term) does not enter. With integral action the integrator
 * states take whatever current holds the rotor and the sensors read zero; without it
 * each bearing axis is a spring ke = kp ki - ks (collocated sensor) and the rotor sags
 * by load / ke. Amplifier and delay have unit gain at DC: the digital controller's
 * equilibrium is the same (Tustin's rule keeps the DC gain).
 *
 * Nonlinear bearings (eq. 2.8): the equilibrium of x' = A x + b_g + sum_j bf_j df_j(x),
 * df_j the difference between the force law and its linearisation at the centre, found
 * by the fixed-point iteration x <- -A0^-1 (b_g + sum_j bf_j df_j(x)) from the linear
 * equilibrium (the weight moves the operating point: the currents that carry it are no
 * longer small).
 */
#ifndef SIM_GRAVITY_H
#define SIM_GRAVITY_H

#include <stddef.h>

#include "amb_model.h"
#include "closed_loop.h"
#include "fe_dense.h"
#include "fe_assemble.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Standard gravity, m/s^2. */
#define SIM_GRAVITY_G0 9.80665

/* The weight on a closed loop, made by sim_gravity_create. */
typedef struct sim_gravity {
    size_t nx;                  /* states of the loop */
    double *bg;                 /* nx, force input of the weight */
    double *xs;                 /* nx, static equilibrium (m, m/s, controller states) */
    double *current;            /* naxis, A: static control current of each axis */
    double weight;              /* N, |sum of the load| = m_rotor |g| */
} sim_gravity;

/* The load of g (m/s^2, x and y) on m and the static equilibrium of cl under it (cl a
 * CLOSED_LOOP_CONTROLLER loop on d, or NULL: a continuous loop with the PIDs of ax is
 * made for it, as the digital controller's equilibrium), with the force laws nl (and
 * their inputs bf, naxis x nx) if not NULL. AMB_OK; AMB_ENOMEM; AMB_EINPUT (diag: no
 * equilibrium, the bearings cannot carry the weight). */
int sim_gravity_create(const fe_model *m, const fe_dense *d, const closed_loop *cl,
                       const amb_axis *ax, const double g[2], const amb_nl *nl,
                       const double *bf, sim_gravity **out, amb_diag *diag);
sim_gravity *sim_gravity_free(sim_gravity *g);   /* NULL allowed; returns NULL */

/* f (m->ndof, N and N m) = M u_g for the acceleration g (m/s^2, x and y). AMB_OK or
 * AMB_ENOMEM. */
int sim_gravity_load(const fe_model *m, const double g[2], double *f);

/* Sensor displacement y (m), bearing displacement d (m) and control current i (A) of
 * axis j in the state x of a CLOSED_LOOP_CONTROLLER loop. Any output may be NULL. */
void sim_gravity_axis_state(const closed_loop *cl, size_t j, const double *x, double *y,
                            double *d, double *i);

/* The static equilibrium xs (cl->nx) of the CONTROLLER loop cl under the force input bg
 * (cl->nx, closed_loop_force_input of the load). nl (cl->naxis force laws) NULL: the
 * linearised bearings; else bf (naxis x nx, the force input of each axis) with it.
 * AMB_OK; AMB_ENOMEM; AMB_ESINGULAR (A0 singular: no static equilibrium, or the
 * nonlinear iteration did not converge: the bearings cannot carry the weight). */
int sim_gravity_static(const closed_loop *cl, const double *bg, const amb_nl *nl,
                       const double *bf, double *xs);

#ifdef __cplusplus
}
#endif
#endif
