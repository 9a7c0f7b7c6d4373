/* acq_calib.h - sensor calibration (channel unit -> m) and the x-y -> r-s rotation.
 *
 * A displacement channel arrives from a source in V (raw probe voltage) or already in m
 * (a [mm] or [um] column, converted by the reader). The rig's polynomial (acq_map.h,
 * thesis section 2.8: second order, volts to mm, stored here to m) maps it to m:
 *   y = c0 + c1 u + c2 u^2 + ...   (Horner), ncoef = 0: y = u.
 * Calibration must come before resampling or filtering (a polynomial does not commute
 * with them), so it is applied to the samples of each block.
 *
 * AMB control axes (docs/conventions.md): the r axis is the x axis turned by the axis angle a
 * (pi/4 on the thesis rig):  r = x cos a + y sin a,  s = -x sin a + y cos a,
 * i.e. r = (x + y)/sqrt 2, s = (-x + y)/sqrt 2 for 45 deg. The same rotation applies to
 * real samples and to complex synchronous vectors (it is linear with real coefficients).
 */
#ifndef ACQ_CALIB_H
#define ACQ_CALIB_H

#include <complex.h>
#include <stddef.h>

#include "acq_map.h"
#include "acq_source.h"
#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* y(u) in m. */
double acq_calib_eval(const acq_poly *p, double u);
/* x[i] = y(x[i]), i < n, in place. */
void acq_calib_apply(const acq_poly *p, double *x, size_t n);
/* A usable sensor curve: ncoef <= ACQ_POLY_MAX, finite coefficients, and strictly
 * monotonic on [umin, umax] (dy/du keeps one sign: a probe curve must; umin >= umax:
 * range unknown, not tested). AMB_OK or AMB_EINPUT with diag->what saying which. */
int acq_calib_check(const acq_poly *p, double umin, double umax, amb_diag *diag);

/* r, s from x, y, n samples; r may alias x and s may alias y. */
void acq_calib_rs(double axis_angle, const double *x, const double *y, double *r,
                  double *s, size_t n);
/* The same for one pair of complex vectors (synchronous vectors of x and y). */
void acq_calib_rs_vec(double axis_angle, double complex X, double complex Y,
                      double complex *R, double complex *S);

/* The log channels of a map's sensor stations, resolved against a log's channels:
 * xi[s], yi[s] (arrays of map->nstation) are the channel indices of station s's x and y
 * in info. AMB_EINPUT (diag names the station and channel) if the log lacks one, if a
 * channel is a voltage or has no unit and the map gives no polynomial (ncoef = 0 would
 * leave it in V), or if it is some other quantity (a speed, a current). */
int acq_calib_resolve(const acq_map *map, const acq_info *info, int *xi, int *yi,
                      amb_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
