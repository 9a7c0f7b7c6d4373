/* unbalance_par.h - the speeds of an exact sparse evaluation (unbalance_resp_eval, solver
 * 2) in fixed chunks of UNBALANCE_PAR_CHUNK consecutive speeds, on worker threads.
 *
 * Each chunk starts with a fresh KLU factorisation and refactorises from speed to speed
 * within it (unbalance_sparse.h), so the factorisations a speed meets depend on its
 * position in the list only: the result is the same to the bit for any number of
 * workers.  Worker t of T takes chunks t, t + T, ... with a work of its own (worker 0
 * the caller's, on the caller's thread).  Internal to unbalance_resp.c.
 */
#ifndef UNBALANCE_PAR_H
#define UNBALANCE_PAR_H

#include "unbalance_resp.h"

#define UNBALANCE_PAR_CHUNK 32
#define UNBALANCE_PAR_MAX 8     /* workers at most */

/* As unbalance_resp_eval (ax, u checked by the caller) with at most nthread workers
 * (0 or 1: the caller's thread only). */
int unbalance_par_eval(const unbalance_resp *p, unbalance_resp_work *w, const amb_axis *ax,
                       const rotor_unbalance *u, size_t nu, const double *omega, size_t nw,
                       double complex *X, size_t nthread);

/* In unbalance_resp.c: one speed's exact response into X (2 nsta), and the start of a
 * chunk (the next sparse solve factorises anew). */
int unbalance_resp_eval_one(const unbalance_resp *p, unbalance_resp_work *w,
                            const amb_axis *ax, const rotor_unbalance *u, size_t nu,
                            double om, double complex *X);
void unbalance_resp_work_restart(unbalance_resp_work *w);

#endif
