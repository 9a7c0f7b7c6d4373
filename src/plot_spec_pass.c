/* plot_spec_pass.c - a pass over a log for the spectrum pictures (plot_spec_pass.h). */
#include "plot_spec_pass.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rig_channels.h"
#include "sig_speed.h"

int plot_spec_pass_run(const char *logp, const rig *rg, plot_spec_pass *p, spectrum *sp,
                       plot_spec_frame_fn fn, void *ctx, double *amp, amb_diag *d)
{
    acq_source *s = NULL;
    acq_block b;
    sig_speed *spd = NULL;
    double *x = NULL;
    size_t cap = 0;
    int rc, two = p->cy >= 0;
    acq_block_init(&b);
    if ((rc = rig_open_log(rg, logp, &s, NULL, d)) != AMB_OK ||
        (rc = sig_speed_create(&rg->map, acq_source_info(s), &spd)) != AMB_OK)
        goto done;
    p->smin = INFINITY;
    p->smax = -INFINITY;
    p->t0 = INFINITY;
    p->t1 = -INFINITY;
    while ((rc = acq_source_next(s, &b, d)) == AMB_OK) {
        const size_t n = b.nsamp;
        if (n > cap) {
            double *nx = realloc(x, 2 * n * sizeof *x);
            if (!nx) {
                rc = AMB_ENOMEM;
                goto done;
            }
            x = nx;
            cap = n;
        }
        const double *wp = NULL;
        if ((rc = sig_speed_block(spd, &b, &wp, d)) != AMB_OK)
            goto done;
        for (size_t i = 0; wp && i < n; i++)
            if (isfinite(wp[i])) {
                p->smin = fmin(p->smin, wp[i]);
                p->smax = fmax(p->smax, wp[i]);
            }
        p->t0 = fmin(p->t0, b.t0);
        p->t1 = fmax(p->t1, b.t0 + (double)n / p->fs);
        if (!sp)
            continue;
        memcpy(x, b.x + (size_t)p->ci * b.stride, n * sizeof *x);
        acq_calib_apply(&p->cal, x, n);
        if (two) {
            memcpy(x + n, b.x + (size_t)p->cy * b.stride, n * sizeof *x);
            acq_calib_apply(&p->caly, x + n, n);
        }
        if ((rc = spectrum_feed_xy(sp, x, two ? x + n : NULL, wp, n, b.first, b.t0)) != AMB_OK)
            goto done;
        double t, fsw;
        while (spectrum_next(sp, amp, &t, &fsw) == AMB_OK)
            if ((rc = fn(ctx, t, fsw, amp, spectrum_nbin(sp), spectrum_df(sp))) != AMB_OK)
                goto done;
    }
    if (rc == AMB_EOF)
        rc = AMB_OK;
done:
    sig_speed_free(spd);
    free(x);
    acq_block_release(&b);
    acq_source_close(s);
    return rc;
}
