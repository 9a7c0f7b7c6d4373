/* acq_keycens_sys.h - the Newton system of the censored fit's centring (acq_keycens.h):
 * the sums over a window's edges that each step of the centring needs, the cost of the
 * key fit's every full window (docs/performance.md, "Key fit").
 *
 * At the point c (a polynomial in u of degree 3 at most), edge i's residual
 * e_i = y_i - p(u_i) must lie strictly inside +-hd_i; with a_i = hd_i - e_i,
 * b_i = hd_i + e_i the barrier -log a_i - log b_i has the weight w_i = 1/a_i^2 + 1/b_i^2
 * and the gradient g_i = 1/a_i - 1/b_i in e, and the step's normal equations the moments
 *
 *     S_j = sum_i w_i u_i^j (j <= 6),   rhs_j = sum_i g_i u_i^j (j <= 3),
 *
 * and *slack = min_i min(a_i, b_i). The sums run in four fixed lanes (edge i in lane
 * i mod 4, the lanes added as (0 + 1) + (2 + 3) at the end), so the numbers are the
 * same whichever form computes them: with AVX (four edges a vector instruction) where
 * the CPU has it, else SSE2 (two), with no fused multiply-add in either. */
#ifndef ACQ_KEYCENS_SYS_H
#define ACQ_KEYCENS_SYS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    ACQ_KEYCENS_SYS_AUTO = 0,   /* AVX if the CPU has it */
    ACQ_KEYCENS_SYS_SSE2 = 1,
    ACQ_KEYCENS_SYS_AVX = 2     /* only where the CPU has AVX */
} acq_keycens_sys_form;

/* The sums above over m edges (u_i, y_i, hd_i) at c. 0, or -1 if an edge is not
 * strictly inside its interval (or the sums are not finite). */
int acq_keycens_sys(const double *u, const double *y, const double *hd, size_t m,
                    const double c[4], double S[7], double rhs[4], double *slack,
                    acq_keycens_sys_form form);

/* The element-by-element loops of the censored fit in the same two forms (no sums
 * across the edges: the same numbers in both, and as the plain loops'):
 * delta: d_i = p'(u_i), delta_i = (y_i - p(u_i)) / d_i; 1 if some d_i is not > 0.
 * inside: 1 if every |y_i - p(u_i)| < hd_i.
 * places: hd_i = hh p'(u_i), q_i = (y_i - (c0 + u_i c1)) k1 + 1/2 (an edge's place in its
 * sample on the straight line c0 + c1 u); 1 if some hd_i is not > 0. */
int acq_keycens_sys_delta(const double *u, const double *y, size_t m, const double c[4],
                          double *delta, double *d, acq_keycens_sys_form form);
int acq_keycens_sys_inside(const double *u, const double *y, const double *hd, size_t m,
                           const double c[4], acq_keycens_sys_form form);
int acq_keycens_sys_places(const double *u, const double *y, size_t m, double hh,
                           const double c[4], double c0, double c1, double k1, double *hd,
                           double *q, acq_keycens_sys_form form);

/* scale: u_i = (t_i - t0) k (a window's times in periods about its mark). */
void acq_keycens_sys_scale(const double *t, size_t m, double t0, double k, double *u,
                           acq_keycens_sys_form form);

/* 1 if this CPU runs the AVX form. */
int acq_keycens_sys_has_avx(void);

#ifdef __cplusplus
}
#endif
#endif
