/* acq_calib.c - calibration polynomials and the x-y -> r-s rotation. */
#include "acq_calib.h"

#include <math.h>
#include <string.h>

double acq_calib_eval(const acq_poly *p, double u)
{
    if (p->ncoef == 0)
        return u;
    double y = p->c[p->ncoef - 1];
    for (size_t k = p->ncoef - 1; k-- > 0;)
        y = y * u + p->c[k];               /* Horner */
    return y;
}

void acq_calib_apply(const acq_poly *p, double *x, size_t n)
{
    if (p->ncoef == 0)
        return;
    if (p->ncoef <= 2) {                   /* the common linear case, vectorisable */
        const double c0 = p->c[0], c1 = p->ncoef == 2 ? p->c[1] : 0.0;
        for (size_t i = 0; i < n; i++)
            x[i] = c0 + c1 * x[i];
        return;
    }
    for (size_t i = 0; i < n; i++)
        x[i] = acq_calib_eval(p, x[i]);
}

/* dy/du at u. */
static double slope(const acq_poly *p, double u)
{
    double d = 0.0;
    for (size_t k = p->ncoef; k-- > 1;)
        d = d * u + (double)k * p->c[k];
    return d;
}

int acq_calib_check(const acq_poly *p, double umin, double umax, amb_diag *diag)
{
    if (p->ncoef > ACQ_POLY_MAX)
        return amb_diag_set(diag, 0, 0, "calibration polynomial has %zu coefficients; "
                            "expected at most %d", p->ncoef, ACQ_POLY_MAX);
    for (size_t k = 0; k < p->ncoef; k++)
        if (!isfinite(p->c[k]))
            return amb_diag_set(diag, 0, 0, "calibration coefficient c%zu is not a finite "
                                "number", k);
    if (p->ncoef == 1)
        return amb_diag_set(diag, 0, 0, "calibration polynomial is a constant (c0 only); "
                            "expected at least c0 and c1");
    if (p->ncoef == 0 || umin >= umax)
        return AMB_OK;
    /* Monotonic on [umin, umax]: dy/du keeps its sign at 257 points (a polynomial of
     * degree <= 5 has at most 4 turning points, far apart on a probe's range). */
    double s0 = 0.0;
    for (int i = 0; i <= 256; i++) {
        double u = umin + (umax - umin) * i / 256.0, s = slope(p, u);
        if (s == 0.0 || (s0 != 0.0 && (s > 0) != (s0 > 0)))
            return amb_diag_set(diag, 0, 0, "calibration polynomial is not monotonic "
                                "near u = %g (dy/du = %g); a sensor curve must be", u, s);
        s0 = s;
    }
    return AMB_OK;
}

void acq_calib_rs(double a, const double *x, const double *y, double *r, double *s,
                  size_t n)
{
    const double c = cos(a), sn = sin(a);
    for (size_t i = 0; i < n; i++) {
        double xi = x[i], yi = y[i];
        r[i] = c * xi + sn * yi;           /* docs/conventions.md: r = (x + y)/sqrt 2 at 45 deg */
        s[i] = -sn * xi + c * yi;          /*            s = (-x + y)/sqrt 2 */
    }
}

void acq_calib_rs_vec(double a, double complex X, double complex Y, double complex *R,
                      double complex *S)
{
    const double c = cos(a), sn = sin(a);
    double complex r = c * X + sn * Y, s = -sn * X + c * Y;
    *R = r;
    *S = s;
}

/* Channel index by name (as acq_info_channel; kept here so calibration does not need
 * the readers). */
static int find_chan(const acq_info *info, const char *name)
{
    for (size_t i = 0; i < info->nchan; i++)
        if (strcmp(info->chan[i].name, name) == 0)
            return (int)i;
    return -1;
}

static int check_chan(const acq_info *info, const char *station, const char *axis,
                      const char *name, const acq_poly *cal, int *idx, amb_diag *diag)
{
    int i = find_chan(info, name);
    if (i < 0)
        return amb_diag_set(diag, 0, 0, "station %s: the log has no channel '%s' for %s; "
                            "expected one of the log's column names", station, name, axis);
    acq_quantity q = info->chan[i].quantity;
    if (q == ACQ_Q_LENGTH) {
        *idx = i;
        return AMB_OK;
    }
    if (q != ACQ_Q_VOLTAGE && q != ACQ_Q_NONE)
        return amb_diag_set(diag, 0, 0, "station %s: channel '%s' [%s] is not a "
                            "displacement; expected a length (m, mm, um) or a voltage (V)",
                            station, name, info->chan[i].unit);
    if (cal->ncoef == 0)
        return amb_diag_set(diag, 0, 0, "station %s: channel '%s' is in %s and the rig "
                            "gives no calibration for it; expected a calibration polynomial "
                            "or a column in mm/um", station, name,
                            q == ACQ_Q_VOLTAGE ? "V" : "no unit");
    *idx = i;
    return AMB_OK;
}

int acq_calib_resolve(const acq_map *map, const acq_info *info, int *xi, int *yi,
                      amb_diag *diag)
{
    for (size_t s = 0; s < map->nstation; s++) {
        const acq_station *st = &map->station[s];
        int rc = check_chan(info, st->name, "x", st->xchan, &st->xcal, &xi[s], diag);
        if (rc == AMB_OK)
            rc = check_chan(info, st->name, "y", st->ychan, &st->ycal, &yi[s], diag);
        if (rc != AMB_OK)
            return rc;
    }
    return AMB_OK;
}
