/* unbalance_resp.h - synchronous (1X) response to unbalance at every sensor station, with
 * the full dynamic stiffness of the PID bearings, and the speed of its peak (the
 * predicted critical speed that identification inverts).
 *
 * At speed Omega the rotor whirls as q(t) = Re{Q e^{i theta}} and
 *     Z(Omega) Q = F,   Z = K - Omega^2 M + i Omega (C + Omega G)
 *                          + sum_j U_j (ki_j g_j(i Omega) s_j^T - ks_j b_j^T)
 * (amb_model.h: g the controller with amplifier and exact delay; s_j, b_j pick the
 * displacement along axis j at the sensor and the bearing node, U_j = b_j^T puts the
 * force there).  A mass m at radius e, angle alpha on node n gives
 *     F_x = Omega^2 m e e^{i alpha},  F_y = -i Omega^2 m e e^{i alpha}
 * (docs/conventions.md: force m e Omega^2 (cos(theta+alpha), sin(theta+alpha))), and the result at
 * station k is X = (Q_x, Q_y) there: x(t) = Re{X e^{i theta}}, |X| zero-to-peak (m),
 * arg X the phase lead.
 *
 * Plan once, evaluate many times:
 *
 *   unbalance_resp *p;  unbalance_resp_create(model, damping, &opts, &p, &diag);
 *   unbalance_resp_work *w;  unbalance_resp_work_create(p, &w);   one per thread
 *   unbalance_resp_eval(p, w, ax, unb, nunb, omega, nw, X);       exact, any speeds
 *   unbalance_resp_peak(p, w, t, ax, unb, nunb, &spec, &wpk, Xpk); Brent on |X_dir|
 *
 *   unbalance_resp_table *t;  unbalance_resp_table_create(p, w, omega, nw, &t);
 *   unbalance_resp_table_eval(t, ax, unb, nunb, X);               microseconds per speed
 *
 * ax (2 namb, amb_model.h) carries the per-axis ki, ks and PID: NULL means the rotor
 * description's.  An evaluation factorises Z at each speed with the given axes: dense
 * LAPACK zgesv on the full model (small models) or on a modal reduction (large models:
 * the lowest free-free modes from ARPACK shift-invert, a cost linear in the model's size;
 * the truncation at 40 modes changes the 1X response of the thesis rig by ~1.3e-4), or
 * KLU on the full sparse model (complex, one ordering in the plan, a factorisation at the
 * first of every 32 speeds of an evaluation and refactorisations with the same pivots
 * after it; the modal
 * damping there is a low-rank Woodbury term on the ndamp lowest modes, which costs one
 * solve each).  A table stores, per speed, the solution of the
 * nominal Z for unit forces at the unbalance nodes and at the bearings; a change of any
 * axis's parameters is then a rank-4-per-bearing update solved by the Woodbury identity
 * (a few small complex solves), exactly equal to the direct result.
 *
 * Threads: a plan and a table are read-only after creation; each thread needs its own
 * work.  An evaluation on the sparse path splits its speeds over opts.nthread workers
 * of its own when asked (the caller's work and one more work per further worker).
 */
#ifndef UNBALANCE_RESP_H
#define UNBALANCE_RESP_H

#include <complex.h>
#include <stddef.h>

#include "amb_model.h"
#include "fe_assemble.h"
#include "fe_damping.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct unbalance_resp unbalance_resp;              /* opaque plan */
typedef struct unbalance_resp_work unbalance_resp_work;    /* opaque workspace */
typedef struct unbalance_resp_table unbalance_resp_table;  /* opaque table */

#define UNBALANCE_RESP_DENSE_MAX 400    /* DOFs up to which the dense path is automatic */

typedef struct unbalance_resp_opts {
    const size_t *nodes;    /* nodes that may carry unbalance in a table (0-based) */
    size_t nnodes;          /* 0: every disk node of the description */
    int solver;             /* 0 automatic: 1 up to UNBALANCE_RESP_DENSE_MAX DOFs, else 3;
                               1 dense LAPACK on the full model (exact);
                               2 sparse KLU on the full model (exact but for the
                                 damping of modes above the ndamp lowest);
                               3 dense on a modal reduction to nmode free-free modes */
    size_t nmode;           /* solver 3: modes kept (0: 40) */
    size_t ndamp;           /* solver 2: damped modes in the low-rank term (0: 16) */
    int sparse_umfpack;     /* solver 2: 0 KLU, refactorised with the same pivots from
                               speed to speed (unbalance_sparse.h); 1 UMFPACK, one full
                               factorisation per speed (the former path, 5-10x slower) */
    size_t nthread;         /* solver 2: worker threads an evaluation splits its speeds
                               over (0 or 1: the caller's thread); the speeds go in fixed
                               chunks of 32, each from a fresh factorisation, so the
                               result is the same to the bit for any number */
} unbalance_resp_opts;

/* Directions of a response component at a station. */
enum { UNB_DIR_X = 0, UNB_DIR_Y = 1, UNB_DIR_R = 2, UNB_DIR_S = 3 };
/* Which peak: the largest in the bracket, or the lowest-speed local maximum. */
enum { UNB_PEAK_LARGEST = 0, UNB_PEAK_FIRST = 1 };

typedef struct unbalance_resp_peak_spec {
    size_t station;         /* index into desc->sensor */
    int dir;                /* UNB_DIR_*: r, s use the first bearing's axis angle */
    double wlo, whi;        /* rad/s, bracket (0 < wlo < whi) */
    size_t ngrid;           /* coarse scan points (0: 64) */
    int which;              /* UNB_PEAK_LARGEST or UNB_PEAK_FIRST */
} unbalance_resp_peak_spec;

/* dmp: structural damping (NULL: undamped).  AMB_OK, AMB_EINPUT (a node out of range,
 * no sensor station), AMB_ENOMEM, AMB_ESINGULAR (sparse analysis failed). */
int unbalance_resp_create(const fe_model *m, const fe_damping *dmp,
                          const unbalance_resp_opts *o, unbalance_resp **out, amb_diag *diag);
unbalance_resp *unbalance_resp_free(unbalance_resp *p);

size_t unbalance_resp_nstation(const unbalance_resp *p);
int unbalance_resp_is_sparse(const unbalance_resp *p);
int unbalance_resp_solver(const unbalance_resp *p);   /* 1, 2 or 3 as in the options */

int unbalance_resp_work_create(const unbalance_resp *p, unbalance_resp_work **out);
unbalance_resp_work *unbalance_resp_work_free(unbalance_resp_work *w);

/* X[(k nsta + s) 2 + c] (m): speed omega[k] > 0, station s, c = 0 x, 1 y.  Speeds <= 0
 * give 0.  AMB_OK, AMB_EINPUT (bad axis parameters, unbalance node out of range),
 * AMB_ESINGULAR (Z singular at a speed), AMB_ENOMEM. */
int unbalance_resp_eval(const unbalance_resp *p, unbalance_resp_work *w, const amb_axis *ax,
                        const rotor_unbalance *u, size_t nu, const double *omega, size_t nw,
                        double complex *X);

/* A table at speeds omega[0..nw-1] (> 0) for unbalance on the plan's nodes.  w is used
 * while building only. */
int unbalance_resp_table_create(const unbalance_resp *p, unbalance_resp_work *w,
                                const double *omega, size_t nw, unbalance_resp_table **out);
unbalance_resp_table *unbalance_resp_table_free(unbalance_resp_table *t);
/* As unbalance_resp_eval at the table's speeds; AMB_EINPUT if an unbalance sits on a
 * node the plan was not made for. */
int unbalance_resp_table_eval(const unbalance_resp_table *t, const amb_axis *ax,
                              const rotor_unbalance *u, size_t nu, double complex *X);

/* Component dir of a station's (X_x, X_y): x, y, or r/s with angle beta of the r axis. */
double complex unbalance_resp_component(const double complex xy[2], int dir, double beta);

/* Speed of the peak of |component| in [wlo, whi]: a scan, then Brent's minimisation of
 * -|X|^2 with exact evaluations and a final parabolic step (smooth in the
 * parameters, as identification needs).  The scan uses the table t if given (its speeds
 * ascending; the cheap way when the same bracket is searched many times), else ngrid
 * exact evaluations on a geometric grid.  *wpk (rad/s); Xpk (2 nsta, the whole response
 * there) may be NULL.  AMB_OK; AMB_WCOND if there is no interior local maximum (*wpk is
 * the larger end of the bracket); other codes as unbalance_resp_eval.  Repeatability
 * (table scan or not, rounding): about 1e-8 relative. */
int unbalance_resp_peak(const unbalance_resp *p, unbalance_resp_work *w,
                        const unbalance_resp_table *t, const amb_axis *ax,
                        const rotor_unbalance *u, size_t nu,
                        const unbalance_resp_peak_spec *spec, double *wpk,
                        double complex *Xpk);

#ifdef __cplusplus
}
#endif
#endif
