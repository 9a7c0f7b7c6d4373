/* test_synvec_orbit.c - the orbit pieces 'ambkit plot orbit' uses: the sampled 1X
 * ellipse and the calibrated raw samples of a time window; fault injection.
 *
 * The ellipse is checked against synvec_orbit_make's semi-axes (an independent closed
 * form, |F| + |B| and ||F| - |B||); the raw window against the same log read block by
 * block here, with the calibration polynomial evaluated by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "acq_source.h"
#include "synvec_orbit.h"

enum { NPTS = 3600 };

static void ellipse_axes(void **state)
{
    (void)state;
    /* X, Y of a tilted ellipse, forward precession, m */
    const double complex X = 30e-6 * cexp(I * 0.4), Y = 12e-6 * cexp(I * -1.1);
    const double cx = 5e-6, cy = -7e-6;
    static double x[NPTS], y[NPTS];
    synvec_orbit o;
    synvec_orbit_make(X, Y, &o);
    synvec_orbit_sample(X, Y, cx, cy, NPTS, x, y);
    double rmax = 0, rmin = INFINITY, sx = 0, sy = 0;
    for (size_t j = 0; j < NPTS; j++) {
        double r = hypot(x[j] - cx, y[j] - cy);
        rmax = fmax(rmax, r);
        rmin = fmin(rmin, r);
        sx += x[j];
        sy += y[j];
    }
    /* sampling at 0.1 deg misses an extreme by at most 1 - cos(0.05 deg) ~ 4e-7 */
    assert_true(fabs(rmax - o.major) <= 1e-6 * o.major);
    assert_true(fabs(rmin - o.minor) <= 1e-6 * o.major);
    /* a full revolution averages to the centre */
    assert_true(fabs(sx / NPTS - cx) < 1e-12 && fabs(sy / NPTS - cy) < 1e-12);
    /* theta = 0 is Re X, Re Y: the keyphasor point */
    assert_true(fabs(x[0] - (cx + creal(X))) < 1e-15 && fabs(y[0] - (cy + creal(Y))) < 1e-15);
}

static const char *sample_log(void)
{
    static char path[1024];
    const char *dir = getenv("AMBKIT_SAMPLES");
    snprintf(path, sizeof path, "%s/balance-ref-2000rpm.amb", dir ? dir : "samples");
    return path;
}

static void map_init(acq_map *m, acq_station *st)
{
    memset(m, 0, sizeof *m);
    memset(st, 0, 2 * sizeof *st);
    snprintf(st[0].name, sizeof st[0].name, "A");
    snprintf(st[0].xchan, sizeof st[0].xchan, "xA");
    snprintf(st[0].ychan, sizeof st[0].ychan, "yA");
    st[0].xcal = (acq_poly){ 2, { 1e-3, 2.0 } };   /* y = 1 mm + 2 u */
    snprintf(st[1].name, sizeof st[1].name, "B");
    snprintf(st[1].xchan, sizeof st[1].xchan, "xB");
    snprintf(st[1].ychan, sizeof st[1].ychan, "yB");
    m->nstation = 2;
    m->station = st;
}

static void raw_window(void **state)
{
    (void)state;
    acq_map m;
    acq_station st[2];
    map_init(&m, st);
    amb_diag d;
    acq_source *s = NULL;
    amb_diag_init(&d, sample_log());
    assert_int_equal(acq_source_open(sample_log(), &s, &d), AMB_OK);
    const double fs = acq_source_info(s)->fs_hz;
    /* half a sample off the grid, so no sample sits on an end */
    const double t0 = 0.1 + 0.5 / fs, t1 = 0.2 + 0.5 / fs;
    double *xy = NULL;
    size_t cap = 0, n = 0;
    assert_int_equal(synvec_orbit_raw(s, &m, t0, t1, &xy, &cap, &n, &d), AMB_OK);
    s = acq_source_close(s);
    /* the window holds (t1 - t0) fs samples (the log starts at t = 0) */
    assert_int_equal(n, (size_t)llround((t1 - t0) * fs));
    assert_true(n <= cap);
    /* the same samples read here, calibrated by hand */
    assert_int_equal(acq_source_open(sample_log(), &s, &d), AMB_OK);
    const acq_info *in = acq_source_info(s);
    const char *name[4] = { "xA", "yA", "xB", "yB" };
    int ci[4];
    for (int q = 0; q < 4; q++)
        assert_true((ci[q] = acq_info_channel(in, name[q])) >= 0);
    acq_block b;
    acq_block_init(&b);
    size_t k = 0;
    while (acq_source_next(s, &b, &d) == AMB_OK)
        for (size_t i = 0; i < b.nsamp; i++) {
            double t = b.t0 + (double)i / fs;
            if (t < t0 || t > t1)
                continue;
            assert_true(k < n);
            for (int q = 0; q < 4; q++) {
                double u = b.x[(size_t)ci[q] * b.stride + i];
                double want = q == 0 ? 1e-3 + 2.0 * u : u;
                assert_true(xy[(size_t)q * cap + k] == want);
            }
            k++;
        }
    assert_int_equal(k, n);
    acq_block_release(&b);
    acq_source_close(s);
    amb_free(xy);
}

static void raw_missing_channel(void **state)
{
    (void)state;
    acq_map m;
    acq_station st[2];
    map_init(&m, st);
    snprintf(st[1].ychan, sizeof st[1].ychan, "nope");
    amb_diag d;
    acq_source *s = NULL;
    amb_diag_init(&d, sample_log());
    assert_int_equal(acq_source_open(sample_log(), &s, &d), AMB_OK);
    double *xy = (double *)&m;   /* must come back NULL */
    size_t cap, n;
    assert_int_equal(synvec_orbit_raw(s, &m, 0, 0.1, &xy, &cap, &n, &d), AMB_EINPUT);
    assert_null(xy);
    assert_non_null(strstr(d.what, "nope"));
    acq_source_close(s);
}

/* fail allocation k = 0, 1, ... until success: each failure is AMB_ENOMEM with nothing
 * handed out (ASan checks that nothing leaks) */
static void raw_faults(void **state)
{
    (void)state;
    acq_map m;
    acq_station st[2];
    map_init(&m, st);
    for (long k = 0;; k++) {
        amb_diag d;
        acq_source *s = NULL;
        amb_diag_init(&d, sample_log());
        assert_int_equal(acq_source_open(sample_log(), &s, &d), AMB_OK);
        double *xy = NULL;
        size_t cap, n;
        amb_alloc_fail_after(k);
        int rc = synvec_orbit_raw(s, &m, 0.1, 0.3, &xy, &cap, &n, &d);
        amb_alloc_fail_after(-1);
        acq_source_close(s);
        if (rc == AMB_OK) {
            assert_true(n > 0);
            amb_free(xy);
            break;
        }
        assert_int_equal(rc, AMB_ENOMEM);
        assert_null(xy);
        assert_true(k < 1000);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ellipse_axes),
        cmocka_unit_test(raw_window),
        cmocka_unit_test(raw_missing_channel),
        cmocka_unit_test(raw_faults),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
