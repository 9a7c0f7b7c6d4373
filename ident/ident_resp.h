/* ident_resp.h - the rotor's synchronous unbalance response as the identification needs
 * it: many evaluations for changing bearing parameters, cheaply.
 *
 * The rotor is the FE model of fe_assemble.h with the structural damping of
 * fe_damping.h, reduced on its nmode lowest free-free modes (fe_reduce.h; thesis sec.
 * 3.1). At speed w the synchronous (Omega = w) response eta = Re{H e^{i theta}} solves
 *     [K - w^2 M + i w (C + w G) + sum_j (ki_j g_j(iw) b_j s_j^T - ks_j b_j b_j^T)] H = F
 * (rows s_j, b_j: displacement along axis j at its sensor and at its bearing node;
 * g_j the controller of amb_model.h with amplifier and exact delay). A unit unbalance
 * W = 1 kg m at plane node n (docs/conventions.md: m e (cos(theta + alpha), sin(theta + alpha)))
 * is the force w^2 (e_x - i e_y) at n; the output is x and y at every sensor station.
 *
 * Column p of R(w) (2 nstation outputs) is the response to a unit unbalance in plane p
 * without the w^2 factor ("per unit force"): the 1X vectors are X(w) = w^2 R(w) W.
 *
 * Run-ups are not steady: at angular acceleration a = dw/dt (constant over the memory
 * of the rotor) the unbalance force is Re{(w^2 - i a) e^{i theta} W (e_x - i e_y)}
 * (thesis eq. 3.10: the tangential term of the acceleration). In the convolution
 * y(t) = int h(tau) f(t - tau) dtau, theta(t - tau) = theta - w tau + a tau^2/2 and
 * w(t - tau) = w - a tau; expanding e^{i a tau^2/2} and the force amplitude and using
 * int tau^k h e^{-i w tau} dtau = i^k R^(k)(w) gives, to second order in a,
 *     X = [(w^2 - i a) R - 2 i a w R1 - (i a/2) w^2 R2
 *          + a^2 (-3/2 R2 - w R3 - w^2/8 R4)] W
 * (Rd the d-th derivative in w). On the thesis rig the first-order terms are 5e-3 of X
 * at 40 rad/s^2 and the second-order ones 1e-3 (3 (a/s^2)^2, s the modes' decay rate);
 * what is left is ~1e-5. ident_resp_run evaluates R on a uniform speed grid covering a
 * run and interpolates R and its derivatives with the 6-point Lagrange polynomial
 * (error O(h^6) in R), so the cost does not grow with the number of revolutions.
 *
 * Plan once: the bearings enter Z(w) = Z0(w) + sum_j b_j v_j^T as one rank-1 term per
 * bearing axis, v_j = ki_j g_j(iw) s_j - ks_j b_j, with Z0 the rotor alone. With a speed
 * range given at creation, Y = Z0^-1 [F b_1 .. b_J] is solved once per grid speed and
 * only its projections on the sensor, bearing and output rows are kept; any ki, ks and
 * PID then cost one J x J solve per speed (Woodbury identity:
 * Z^-1 F = Y_F - Y_B (I + V^T Y_B)^-1 V^T Y_F), equal to the direct solve to rounding.
 */
#ifndef IDENT_RESP_H
#define IDENT_RESP_H

#include <complex.h>
#include <stddef.h>

#include "amb_base.h"
#include "amb_model.h"
#include "fe_dense.h"
#include "rotor_desc.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ident_resp ident_resp;   /* opaque */

typedef struct ident_resp_params {
    size_t nmode;       /* free-free modes kept (used if wmax is 0) */
    double wmax;        /* rad/s: keep every free-free mode up to wmax (as simulate.h's
                           wmax does); 0 and nmode 0: 5e4, simulate's default (28 modes
                           on the thesis rig) */
    double grid_step;   /* rad/s, speed grid of ident_resp_run; 0: 2, or with a range
                           [wlo, whi] a quarter of the smallest decay rate of the
                           description's closed-loop modes in it if that is smaller
                           (sharp peaks; ident_resp_grid_step tells) */
    double wlo, whi;    /* rad/s: if whi > wlo > 0, the bearing-free rotor is solved once
                           at the grid speeds of [wlo, whi] and every evaluation there is a
                           small Woodbury update (exact; see below) */
} ident_resp_params;

/* d (borrowed, must outlive the handle), stations and planes by 0-based node.
 * AMB_OK, AMB_EINPUT (diag), AMB_ENOMEM, AMB_ESINGULAR. */
int ident_resp_create(const rotor_desc *d, const ident_resp_params *p,
                      const size_t *station_node, size_t nstation, const size_t *plane_node,
                      size_t nplane, ident_resp **out, amb_diag *diag);
ident_resp *ident_resp_free(ident_resp *r);   /* NULL allowed */

size_t ident_resp_nout(const ident_resp *r);     /* 2 nstation */
size_t ident_resp_nplane(const ident_resp *r);
size_t ident_resp_ncoord(const ident_resp *r);   /* modal coordinates used */
double ident_resp_grid_step(const ident_resp *r);  /* rad/s, the speed grid in use */
/* What the model is built of, for ident_sweep.h: the reduced rotor, the description, the
 * output rows (nout x ncoord, row c at c ncoord) and the unit-force unbalance loads
 * (nplane x ncoord, F = e_x - i e_y at the plane's node). */
const fe_dense *ident_resp_dense(const ident_resp *r);
const rotor_desc *ident_resp_desc(const ident_resp *r);
const double *ident_resp_out_rows(const ident_resp *r);
const double complex *ident_resp_forces(const ident_resp *r);

/* R(w), per unit force (see above): R[p * nout + c], c = 2 k + (0 x, 1 y). ax: the
 * 2 namb bearing axes. AMB_OK, AMB_ESINGULAR (the dynamic matrix is singular). */
int ident_resp_eval(const ident_resp *r, const amb_axis *ax, double w, double complex *R);

/* The 1X vectors per unit unbalance of a run: n speeds w_i (rad/s) with accelerations
 * acc_i (rad/s^2; NULL: steady state), out[(i * nplane + p) * nout + c] = X_c of a
 * unit unbalance in plane p (m per kg m). The grid is evaluated once here.
 * AMB_OK, AMB_ENOMEM, AMB_ESINGULAR, AMB_EINPUT (n = 0 or a speed not > 0). */
int ident_resp_run(const ident_resp *r, const amb_axis *ax, const double *w,
                   const double *acc, size_t n, double complex *out);

/* The grid behind ident_resp_run, kept for many interpolations at the same parameters:
 * R on a uniform grid (step grid_step) covering [lo, hi]. */
typedef struct ident_resp_grid ident_resp_grid;   /* opaque */
int ident_resp_grid_create(const ident_resp *r, const amb_axis *ax, double lo, double hi,
                           ident_resp_grid **out);
ident_resp_grid *ident_resp_grid_free(ident_resp_grid *g);   /* NULL allowed */
/* As ident_resp_run for speeds inside the grid's range (outside: extrapolated by the end
 * cubic; keep them inside). */
void ident_resp_grid_eval(const ident_resp_grid *g, const double *w, const double *acc,
                          size_t n, double complex *out);

/* The same for the ncols entries cols[k] of each speed's nplane x nout block (index
 * p * nout + c): out[i * ncols + k]. cols NULL: the first ncols. */
void ident_resp_grid_eval_cols(const ident_resp_grid *g, const double *w, const double *acc,
                               size_t n, const size_t *cols, size_t ncols,
                               double complex *out);

/* (w^2 - i a) R(w) alone, the steady response with the tangential force, without the
 * series' derivative terms (ident_sweep.h adds the run-up). */
void ident_resp_grid_eval_steady(const ident_resp_grid *g, const double *w,
                                 const double *acc, size_t n, double complex *out);
void ident_resp_grid_eval_steady_cols(const ident_resp_grid *g, const double *w,
                                      const double *acc, size_t n, const size_t *cols,
                                      size_t ncols, double complex *out);

/* Acceleration of a run from its speeds and times: the slope of a least-squares line
 * over +-half samples around each one (rad/s^2). */
void ident_resp_accel(const double *w, const double *t, size_t n, size_t half, double *acc);

#ifdef __cplusplus
}
#endif
#endif
