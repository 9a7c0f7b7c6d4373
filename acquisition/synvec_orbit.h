/* synvec_orbit.h - what a pair of x-y synchronous vectors says about the orbit.
 *
 * With x ~ Re{X e^{i n theta}}, y ~ Re{Y e^{i n theta}} (synvec.h), the complex position
 * z = x + i y is a sum of two circles (full spectrum):
 *
 *     z = F e^{i n theta} + B e^{-i n theta},   F = (X + i Y)/2,  B = (conj X + i conj Y)/2
 *
 * F turns with the rotor (forward, from +x toward +y), B against it (backward). The
 * order-n orbit is the ellipse with semi-major axis |F| + |B|, semi-minor ||F| - |B||,
 * major axis at (arg F + arg B)/2 from +x, precessing forward if |F| > |B|.
 */
#ifndef SYNVEC_ORBIT_H
#define SYNVEC_ORBIT_H

#include <complex.h>
#include <stddef.h>

#include "acq_map.h"
#include "amb_base.h"
#include "synvec.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct synvec_orbit {
    double complex fwd;   /* F, channel units (m), zero-to-peak radius of the forward circle */
    double complex bwd;   /* B, the backward circle */
    double major, minor;  /* m, semi-axes (zero-to-peak), major >= minor >= 0 */
    double incl;          /* rad, angle of the major axis from +x toward +y, in (-pi/2, pi/2] */
    int dir;              /* +1 forward precession, -1 backward, 0 a straight line
                             (|F| and |B| equal to 1e-9 of the major axis) */
} synvec_orbit;

void synvec_orbit_make(double complex X, double complex Y, synvec_orbit *o);

/* A list of r-s vectors from an x-y list: for each pair p, channels xi[p], yi[p] of in
 * become channels 2p (r) and 2p+1 (s) of out, turned by axis_angle[p] (acq_calib.h);
 * out is initialised here (nchan = 2 npair) and named rname[p] / sname[p] (NULL: "").
 * AMB_OK, AMB_ENOMEM, AMB_EINPUT (an index out of range). On failure out is released. */
int synvec_orbit_rs_list(const synvec_list *in, size_t npair, const size_t *xi,
                         const size_t *yi, const double *axis_angle,
                         const char *const *rname, const char *const *sname,
                         synvec_list *out);

/* Slow-roll compensation. The reference is the coherent mean of the vector sets of l
 * whose speed is within rel_tol (0: 0.05) of speed; ref has nchan * norder entries.
 * AMB_OK; AMB_EINPUT if none is that close (diag names the nearest speed). */
int synvec_orbit_slowroll(const synvec_list *l, double speed, double rel_tol,
                          double complex *ref, amb_diag *diag);
/* X -= ref in every vector set of l. */
void synvec_orbit_subtract(synvec_list *l, const double complex *ref);

/* The order-1 orbit sampled at npts angles theta_j = 2 pi j / npts about (cx, cy):
 * x[j] = cx + Re{X e^{i theta_j}}, y[j] = cy + Re{Y e^{i theta_j}} (channel units). */
void synvec_orbit_sample(double complex X, double complex Y, double cx, double cy,
                         size_t npts, double *x, double *y);

/* The raw orbit: the calibrated x and y samples (m) of every station of map whose time
 * is in [t0, t1] s, read from src from where it stands. Station s's x is at
 * (*xy)[2 s * *cap + i], its y at (*xy)[(2 s + 1) * *cap + i], i < *n <= *cap, where
 * *cap is the window's length in samples, at most SYNVEC_ORBIT_RAW_MAX. *xy is from
 * amb_alloc (amb_free it) and NULL on failure. AMB_OK; AMB_ENOMEM; AMB_EINPUT (a station
 * channel missing from the log: diag names it); a reader's error. */
#define SYNVEC_ORBIT_RAW_MAX 400000
int synvec_orbit_raw(acq_source *src, const acq_map *map, double t0, double t1,
                     double **xy, size_t *cap, size_t *n, amb_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
