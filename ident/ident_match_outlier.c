/* ident_match_outlier.c - Method 1: a measured peak the run's other peaks of the same axis
 * contradict (ident_match.h, IDENT_PEAK_OUTLIER).
 *
 * At the run's solution ke_a every used peak q of axis a has a model peak model_q near
 * its measured nc_q. A rigid-body mode's speed goes with sqrt(ke), so peak q alone would
 * be matched at about ke_q = ke_a (nc_q / model_q)^2, with the standard uncertainty
 * s_q = 2 ke_q u_q / nc_q from its u(Nc). With three or more peaks on the axis the median
 * of the ke_q is what most of them say; a peak whose ke_q lies further from it than
 * 6 s_q and 3% of ke_a (a peak speed 1.5% off: far beyond the noise, and beyond what the
 * model's mode shapes make of a station's peak) is taken for no resonance of this axis:
 * the ringing a fast sweep leaves after a sharp peak, or a shoulder of a neighbouring
 * mode, that the peak finder took for a peak (such peaks often lack one half-power point
 * and carry a noise bias of several rad/s). With two peaks on an axis it cannot be told
 * which one is wrong: nothing is marked. The run's least squares would otherwise settle
 * on a compromise between the true peaks and the false one (chi2 in the thousands),
 * many standard errors from either. */
#include <math.h>
#include <stdlib.h>

#include "ident_match_ctx.h"

#define OUT_SD 6.0          /* standard uncertainties */
#define OUT_REL 0.03        /* of ke */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int ident_match_outliers(ident_match_result *res, size_t j, const double ke[2])
{
    int marked = 0;
    for (int a = 0; a < 2; a++) {
        double kq[64];
        size_t n = 0;
        for (size_t q = 0; q < res->npeak && n < 64; q++) {
            const ident_peak *pk = &res->peak[q];
            if (pk->run != j || pk->axis != a || !pk->used || !(pk->model > 0))
                continue;
            kq[n++] = ke[a] * (pk->nc / pk->model) * (pk->nc / pk->model);
        }
        if (n < 3 || !(ke[a] > 0))
            continue;
        double sorted[64];
        for (size_t k = 0; k < n; k++)
            sorted[k] = kq[k];
        qsort(sorted, n, sizeof *sorted, cmp_double);
        double med = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
        size_t k = 0;
        for (size_t q = 0; q < res->npeak && k < n; q++) {
            ident_peak *pk = &res->peak[q];
            if (pk->run != j || pk->axis != a || !pk->used || !(pk->model > 0))
                continue;
            double sq = 2.0 * kq[k] * pk->u / pk->nc;
            if (fabs(kq[k] - med) > fmax(OUT_SD * sq, OUT_REL * ke[a])) {
                pk->flags |= IDENT_PEAK_OUTLIER;
                pk->used = 0;
                marked++;
            }
            k++;
        }
    }
    return marked;
}
