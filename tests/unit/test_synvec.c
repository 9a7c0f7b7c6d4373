/* test_synvec.c - synchronous vectors: known complex amplitudes through the angle map,
 * the resampler and the FFT, with a speed ramp, noise and harmonics; orbits, r-s,
 * slow roll; the pipe over blocks; fault injection.
 *
 * Reference values are the complex amplitudes the synthetic signals were built from
 * (x = dc + sum_n Re{X_n e^{i n theta(t)}}), with theta(t) integrated analytically from
 * the speed profile, so every comparison is against an independent truth. */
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

#include "acq_angle.h"
#include "acq_key.h"
#include "synvec.h"
#include "synvec_extract.h"
#include "synvec_orbit.h"
#include "synvec_pipe.h"

#define DEG (180.0 / M_PI)

/* ---- fixed-seed generator (xorshift64*) and Gaussian by Box-Muller; no rand() ---- */
typedef struct { uint64_t s; int have; double spare; } rng;
static double urand(rng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return ((double)((r->s * 2685821657736338717ULL) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
static double grand(rng *r)
{
    if (r->have) {
        r->have = 0;
        return r->spare;
    }
    double u = urand(r), v = urand(r), m = sqrt(-2.0 * log(u));
    r->spare = m * sin(2 * M_PI * v);
    r->have = 1;
    return m * cos(2 * M_PI * v);
}

/* ---- speed profile: w0 until t1, ramp a until t2, then constant; theta(0) = th0 ---- */
typedef struct { double th0, w0, t1, t2, a; } profile;
static double prof_omega(const profile *p, double t)
{
    if (t < p->t1)
        return p->w0;
    if (t < p->t2)
        return p->w0 + p->a * (t - p->t1);
    return p->w0 + p->a * (p->t2 - p->t1);
}
static double prof_theta(const profile *p, double t)
{
    if (t < p->t1)
        return p->th0 + p->w0 * t;
    double th1 = p->th0 + p->w0 * p->t1;
    if (t < p->t2) {
        double u = t - p->t1;
        return th1 + p->w0 * u + 0.5 * p->a * u * u;
    }
    double u = p->t2 - p->t1;
    return th1 + p->w0 * u + 0.5 * p->a * u * u + prof_omega(p, p->t2) * (t - p->t2);
}
/* t with theta(t) = th (Newton from the constant-speed guess; theta is smooth enough) */
static double prof_time(const profile *p, double th)
{
    double t = (th - p->th0) / p->w0;
    for (int i = 0; i < 60; i++) {
        double d = (prof_theta(p, t) - th) / prof_omega(p, t);
        t -= d;
        if (fabs(d) < 1e-15)
            break;
    }
    return t;
}

/* Key voltage as a function of the angle: rises linearly through 2.5 V exactly at
 * theta = 2 pi k over d rad, high until 1 rad + d, falls, low otherwise. The rise must
 * span two samples for the crossing to be interpolated exactly. */
static double key_volts(double th, double d)
{
    double ph = fmod(th, 2 * M_PI);
    if (ph < 0)
        ph += 2 * M_PI;
    if (ph >= 2 * M_PI - d / 2)
        return 5.0 * (ph - (2 * M_PI - d / 2)) / d;
    if (ph < d / 2)
        return 2.5 + 5.0 * ph / d;
    if (ph < 1.0 + d)
        return 5.0;
    if (ph < 1.0 + 2 * d)
        return 5.0 * (1.0 - (ph - 1.0 - d) / d);
    return 0.0;
}

/* Signal model of one channel: dc + sum_n Re{X[n-1] e^{i n theta}} */
#define NORD 3
typedef struct { double dc; double complex X[NORD]; } chan_model;
static double model(const chan_model *m, double th)
{
    double v = m->dc;
    for (int n = 1; n <= NORD; n++)
        v += creal(m->X[n - 1] * cexp(I * n * th));
    return v;
}

static const chan_model MX = { 20e-6, { 50e-6 * 0.8 + 50e-6 * 0.6 * I, 8e-6 * I, -3e-6 } };
static const chan_model MY = { -5e-6, { 30e-6 * cexp(-1.1 * I), 5e-6 * cexp(2.0 * I), 2e-6 } };

static void check_vec(double complex got, double complex want, double rel, double deg)
{
    double ea = fabs(cabs(got) / cabs(want) - 1.0), ep = fabs(carg(got / want)) * DEG;
    if (!(ea <= rel) || !(ep <= deg))
        print_error("got %.9g @ %.6f deg, want %.9g @ %.6f deg (amp %.3g, phase %.3g deg)\n",
                    cabs(got), carg(got) * DEG, cabs(want), carg(want) * DEG, ea, ep);
    assert_true(ea <= rel);
    assert_true(ep <= deg);
}

/* ---- 1. no noise, a 10 rad/s^2 ramp, exact key edges, every single revolution ----
 * The angle map is exact for a constant acceleration (acq_angle.h) and the Kaiser
 * passband response is divided out; measured errors are <= 2e-7 of |X1| and 1e-5 deg
 * (2X, 3X: 4e-6, 1.2e-4 deg, being 6-25x smaller). Tolerances: 1X 1e-6 and 1e-4 deg,
 * 2X/3X 1e-5 and 1e-3 deg - 1000x tighter than the brief's 0.1% / 0.1 deg, so a ramp
 * bias of the size a straight-line angle gives (0.28 deg at 50 rad/s) would fail.
 * Where the acceleration jumps (start and end of the ramp: infinite jerk) no key-only
 * angle can know where inside the revolution it happened; for the revolutions within
 * one period of a jump the bound is a straight line's worst case, n a T^2/8 rad in
 * phase and as a fraction of amplitude (measured: 1X 0.19 deg against 1.1 deg). */
static void test_ramp_exact_edges(void **state)
{
    (void)state;
    const profile pr = { -1.0, 50.0, 1.0, 6.0, 10.0 };   /* 50 -> 100 rad/s */
    const double fs = 5000.0, tend = 8.0;
    const size_t N = (size_t)(tend * fs), B = 1000;
    double *x = malloc(2 * N * sizeof *x);
    for (size_t i = 0; i < N; i++) {
        double th = prof_theta(&pr, (double)i / fs);
        x[i] = model(&MX, th);
        x[N + i] = model(&MY, th);
    }
    acq_angle_params ap = { ACQ_ANGLE_KEY, fs, 0.0, 0.0, 0.0 };
    acq_angle *ang = NULL;
    assert_int_equal(acq_angle_create(&ap, &ang), AMB_OK);
    synvec_params sp = { 64, 4, 1, 1.0, acq_angle_lag_s(ang, 1.0) };   /* the fit's look-ahead */
    synvec_extract *ex = NULL;
    assert_int_equal(synvec_extract_create(&sp, 2, fs, &ex), AMB_OK);
    synvec_list l;
    assert_int_equal(synvec_list_init(&l, 2, 4), AMB_OK);
    acq_angle_knot kn[256];
    amb_diag d;
    long long k = 0;
    double xb[2 * 1000];
    for (size_t i0 = 0; i0 < N; i0 += B) {
        double tb = (double)(i0 + B - 1) / fs;
        for (;;) {                                     /* edges inside this block */
            double te = prof_time(&pr, 2 * M_PI * (double)k);
            if (te > tb)
                break;
            assert_int_equal(acq_angle_push_edges(ang, &te, 1, &d), AMB_OK);
            k++;
        }
        size_t nk = acq_angle_pop(ang, kn, 256);
        memcpy(xb, x + i0, B * sizeof *xb);
        memcpy(xb + B, x + N + i0, B * sizeof *xb);
        assert_int_equal(synvec_extract_feed(ex, xb, B, B, (long long)i0, (double)i0 / fs,
                                             kn, nk, &l, &d), AMB_OK);
    }
    assert_int_equal(acq_angle_finish(ang), AMB_OK);
    size_t nk = acq_angle_pop(ang, kn, 256);
    assert_int_equal(synvec_extract_finish(ex, kn, nk, &l, &d), AMB_OK);
    /* ~ (50*1 + 75*5 + 100*2)/2pi = 99 revolutions; all but the last (its kernel would
     * run past the end of the log) are measured */
    assert_true(l.n >= 95);
    synvec_stats st;
    synvec_extract_stats_get(ex, &st);
    assert_int_equal(st.nhigh, 0);
    size_t nkink = 0;
    for (size_t i = 0; i < l.n; i++) {
        const synvec_rev *r = &l.rev[i];
        assert_int_equal(r->nrev, 1);
        const double T = r->t_end - r->t_start;
        int kink = (r->t_start - T < pr.t1 && r->t_end + T > pr.t1) ||
                   (r->t_start - T < pr.t2 && r->t_end + T > pr.t2);
        nkink += kink;
        for (int n = 1; n <= NORD; n++) {
            double b = kink ? n * pr.a * T * T / 8 : 0.0;
            double rel = kink ? b : n == 1 ? 1e-6 : 1e-5;
            double deg = kink ? b * DEG : n == 1 ? 1e-4 : 1e-3;
            check_vec(synvec_get(r, 0, (size_t)n), MX.X[n - 1], rel, deg);
            check_vec(synvec_get(r, 1, (size_t)n), MY.X[n - 1], rel, deg);
        }
        if (!kink)   /* no 4X in x */
            assert_true(cabs(synvec_get(r, 0, 4)) < 1e-6 * cabs(MX.X[0]));
        /* mean speed over the revolution: 2 pi over its duration, exactly (to rounding:
         * the key fit's windows of up to 301 edges, measured 1.2e-12) */
        double wtrue = (prof_theta(&pr, r->t_end) - prof_theta(&pr, r->t_start)) / T;
        assert_true(fabs(r->speed / wtrue - 1.0) < 1e-11);
        assert_true(fabs(prof_theta(&pr, r->t_start) - 2 * M_PI * (double)r->rev0) < 1e-9);
    }
    assert_true(nkink <= 6);
    synvec_list_release(&l);
    ex = synvec_extract_free(ex);
    ang = acq_angle_free(ang);
    free(x);
}

/* ---- the pipe on blocks: a log with key, x, y channels ---- */
typedef struct {
    acq_channel ch[5];
    acq_info info;
    acq_station st;
    acq_map map;
} fake_log;

static void fake_log_init(fake_log *f, double fs, int with_key, int with_speed)
{
    memset(f, 0, sizeof *f);
    const char *names[5] = { "t", "xA", "yA", "key", "speed" };
    const acq_quantity q[5] = { ACQ_Q_TIME, ACQ_Q_LENGTH, ACQ_Q_LENGTH, ACQ_Q_VOLTAGE,
                                ACQ_Q_SPEED };
    for (int c = 0; c < 5; c++) {
        snprintf(f->ch[c].name, sizeof f->ch[c].name, "%s", names[c]);
        f->ch[c].quantity = q[c];
        f->ch[c].to_si = 1.0;
    }
    f->info = (acq_info){ .nchan = 5, .chan = f->ch, .time_chan = 0, .fs_hz = fs,
                          .nsamp_hint = -1, .format = "test" };
    snprintf(f->st.name, sizeof f->st.name, "A");
    snprintf(f->st.xchan, sizeof f->st.xchan, "xA");
    snprintf(f->st.ychan, sizeof f->st.ychan, "yA");
    f->map.nstation = 1;
    f->map.station = &f->st;
    if (with_key)
        snprintf(f->map.keychan, sizeof f->map.keychan, "key");
    f->map.key_threshold = 2.5;
    f->map.key_hysteresis = 0.5;
    if (with_speed)
        snprintf(f->map.speedchan, sizeof f->map.speedchan, "speed");
    f->map.axis_angle = M_PI / 4;
}

/* Generate samples [i0, i0 + n) of the log into a block (channel-major, stride n). */
static void fill_block(acq_block *b, double *buf, size_t i0, size_t n, double fs,
                       const profile *pr, rng *r, double sigma, double key_rise)
{
    for (size_t i = 0; i < n; i++) {
        double t = (double)(i0 + i) / fs, th = prof_theta(pr, t);
        buf[i] = t;
        buf[n + i] = model(&MX, th) + sigma * grand(r);
        buf[2 * n + i] = model(&MY, th) + sigma * grand(r);
        buf[3 * n + i] = key_rise > 0 ? key_volts(th, key_rise)             /* ramps */
                       : key_rise < 0 ? (fmod(th + 8 * M_PI * 1e3, 2 * M_PI) < 1.0 ? 5.0 : 0.0)
                       : 0.02;                         /* < 0: sampled step; 0: dead key */
        buf[4 * n + i] = prof_omega(pr, t);
    }
    *b = (acq_block){ .nchan = 5, .nsamp = n, .stride = n, .x = buf,
                      .first = (long long)i0, .t0 = (double)i0 / fs, .seq = 0 };
}

static int run_pipe(const fake_log *f, const synvec_pipe_params *pp, const profile *pr,
                    double tend, size_t B, double sigma, double key_rise, uint64_t seed,
                    synvec_list *l, amb_diag *d)
{
    rng r = { seed, 0, 0 };
    synvec_pipe *p = NULL;
    double *buf = NULL;
    memset(l, 0, sizeof *l);
    int rc = synvec_pipe_create(pp, &f->map, &f->info, &p, d);
    if (rc != AMB_OK)
        return rc;
    if ((rc = synvec_pipe_list_init(p, l)) != AMB_OK)
        goto done;
    rc = AMB_ENOMEM;
    if (!(buf = malloc(5 * B * sizeof *buf)))
        goto done;
    const double fs = f->info.fs_hz;
    const size_t N = (size_t)(tend * fs);
    for (size_t i0 = 0; i0 < N; i0 += B) {
        size_t n = N - i0 < B ? N - i0 : B;
        acq_block b;
        fill_block(&b, buf, i0, n, fs, pr, &r, sigma, key_rise);
        if ((rc = synvec_pipe_feed(p, &b, l, d)) != AMB_OK)
            goto done;
    }
    rc = synvec_pipe_finish(p, l, d);
done:
    free(buf);
    synvec_pipe_free(p);
    return rc;
}

/* ---- 2. the brief's accuracy case: key channel, 10 rad/s^2 ramp, white noise at 5%
 * of the 1X amplitude on every sample, a 2X and a 3X component, 20-revolution averages.
 * Each average must give 1X within 0.1% and 0.1 deg.
 * Noise alone gives each component of X a standard deviation of sigma sqrt(2/S) / sqrt
 * (20) with S = fs T samples per revolution (resampling keeps the in-band noise; the
 * DFT of npts points averages it), i.e. 0.031% of |X1| at 120 rad/s and 50 kHz: the
 * 0.1% bound is >= 3.2 sigma. The RMS of the normalised errors over all averages must
 * also be near 1 (< 2): the errors are the noise's, not a bias. */
static void test_pipe_noise_ramp_20rev(void **state)
{
    (void)state;
    const double fs = 50000.0;
    const profile pr = { -1.0, 80.0, 2.0, 6.0, 10.0 };   /* 80 -> 120 rad/s */
    fake_log f;
    fake_log_init(&f, fs, 1, 1);
    synvec_pipe_params pp = { .sv = { 64, 4, 20, 1.0 } };
    synvec_list l;
    amb_diag d;
    amb_diag_init(&d, "synthetic");
    const double sigma = 0.05 * cabs(MX.X[0]);
    int rc = run_pipe(&f, &pp, &pr, 8.0, 4096, sigma, 0.2, 42, &l, &d);
    if (rc != AMB_OK)
        print_error("%s\n", d.what);
    assert_int_equal(rc, AMB_OK);
    assert_int_equal(l.zero_arbitrary, 0);
    assert_string_equal(l.name[0], "xA");
    assert_string_equal(l.name[1], "yA");
    assert_true(l.n >= 5);   /* ~ 127 revolutions: 6 averages of 20 */
    double s2 = 0;
    size_t m = 0;
    for (size_t i = 0; i < l.n; i++) {
        const synvec_rev *r = &l.rev[i];
        assert_int_equal(r->nrev, 20);
        check_vec(synvec_get(r, 0, 1), MX.X[0], 1e-3, 0.1);
        check_vec(synvec_get(r, 1, 1), MY.X[0], 1e-3 * cabs(MX.X[0]) / cabs(MY.X[0]),
                  0.1 * cabs(MX.X[0]) / cabs(MY.X[0]));
        double S = fs * 2 * M_PI / r->speed, sx = sigma * sqrt(2.0 / (S * 20));
        double complex ex = synvec_get(r, 0, 1) - MX.X[0];
        s2 += (creal(ex) * creal(ex) + cimag(ex) * cimag(ex)) / (2 * sx * sx);
        m++;
        /* the 2X comes back too (8 um; same noise, so 6x the relative tolerance) */
        check_vec(synvec_get(r, 0, 2), MX.X[1], 6.25e-3, 0.6);
        /* mean speed from the detected key edges against the profile's mean over the
         * same span: the key times are right to ~1e-9 s (a 100-sample linear rise) */
        double wtrue = (prof_theta(&pr, r->t_end) - prof_theta(&pr, r->t_start)) /
                       (r->t_end - r->t_start);
        assert_true(fabs(r->speed / wtrue - 1.0) < 1e-7);
    }
    double rms = sqrt(s2 / (double)m);
    print_message("    1X noise error: RMS %.2f of the predicted sigma over %zu averages\n",
                  rms, m);
    assert_true(rms < 2.0);
    synvec_list_release(&l);
}

/* ---- issue 11's accuracy case with a realistic key: a 0/5 V step sampled at 5 kHz (an
 * edge known to +-half a sample, 57.7 us rms), a 10 rad/s^2 ramp 100 -> 300 rad/s, white
 * noise at 5 % of |X1|, 20-revolution averages: every 1X average within 0.5 % and
 * 0.3 deg (the smoothed key angle; without the smoothing the phases scattered by 0.24 deg
 * sd and up to 0.8 deg), and the key's scatter reported as the quantisation's. */
static void test_pipe_step_key_ramp(void **state)
{
    (void)state;
    const double fs = 5000.0;
    const profile pr = { -1.0, 100.0, 0.0, 20.0, 10.0 };
    fake_log f;
    fake_log_init(&f, fs, 1, 1);
    synvec_pipe_params pp = { .sv = { 64, 4, 20, 1.0, 0 } };
    synvec_pipe *p = NULL;
    synvec_list l;
    amb_diag d;
    amb_diag_init(&d, "synthetic");
    const double sigma = 0.05 * cabs(MX.X[0]);
    assert_int_equal(synvec_pipe_create(&pp, &f.map, &f.info, &p, &d), AMB_OK);
    assert_int_equal(synvec_pipe_list_init(p, &l), AMB_OK);
    const size_t B = 4096, N = (size_t)(20.0 * fs);
    double *buf = malloc(5 * B * sizeof *buf);
    rng r = { 7, 0, 0 };
    for (size_t i0 = 0; i0 < N; i0 += B) {
        size_t n = N - i0 < B ? N - i0 : B;
        acq_block b;
        fill_block(&b, buf, i0, n, fs, &pr, &r, sigma, -1.0);
        assert_int_equal(synvec_pipe_feed(p, &b, &l, &d), AMB_OK);
    }
    assert_int_equal(synvec_pipe_finish(p, &l, &d), AMB_OK);
    synvec_pipe_stats st;
    synvec_pipe_stats_get(p, &st);
    assert_float_equal(st.angle.scatter_s * fs * sqrt(12.0), 1.0, 0.1);
    assert_true(l.n >= 30);                               /* ~ 636 revolutions */
    double ea = 0, ep = 0;
    for (size_t i = 0; i < l.n; i++) {
        double complex g = synvec_get(&l.rev[i], 0, 1);
        ea = fmax(ea, fabs(cabs(g) / cabs(MX.X[0]) - 1));
        ep = fmax(ep, fabs(carg(g / MX.X[0])) * DEG);

        check_vec(g, MX.X[0], 5e-3, 0.3);
    }
    print_message("    step key: %zu averages, worst 1X %.3f %% and %.3f deg, key scatter "
                  "%.1f us\n", l.n, 100 * ea, ep, st.angle.scatter_s * 1e6);
    free(buf);
    synvec_list_release(&l);
    synvec_pipe_free(p);
}

/* ---- 3. no key: the angle from the speed channel. The zero is arbitrary, so only the
 * amplitudes and the phase of y relative to x are compared (same tolerances as 1). */
static void test_pipe_speed_only(void **state)
{
    (void)state;
    const double fs = 5000.0;
    const profile pr = { -1.0, 60.0, 1.0, 4.0, 10.0 };
    fake_log f;
    fake_log_init(&f, fs, 0, 1);
    synvec_pipe_params pp = { .sv = { 64, 4, 5, 1.0 } };
    synvec_list l;
    amb_diag d;
    int rc = run_pipe(&f, &pp, &pr, 5.0, 777, 0.0, 0.2, 1, &l, &d);
    if (rc != AMB_OK)
        print_error("%s\n", d.what);
    assert_int_equal(rc, AMB_OK);
    assert_int_equal(l.zero_arbitrary, 1);
    assert_true(l.n >= 8);
    const double complex rel_true = MY.X[0] / MX.X[0];
    for (size_t i = 0; i < l.n; i++) {
        double complex X = synvec_get(&l.rev[i], 0, 1), Y = synvec_get(&l.rev[i], 1, 1);
        assert_true(fabs(cabs(X) / cabs(MX.X[0]) - 1) < 1e-4);
        assert_true(fabs(carg((Y / X) / rel_true)) * DEG < 0.01);
    }
    synvec_list_release(&l);
}

/* ---- 4. a key that never fires is bad input, and says what the signal did ---- */
static void test_pipe_key_never_fires(void **state)
{
    (void)state;
    const profile pr = { -1.0, 100.0, 10, 10, 0 };
    fake_log f;
    fake_log_init(&f, 5000.0, 1, 0);
    synvec_pipe_params pp = { .sv = { 64, 4, 1, 1.0 } };
    synvec_list l;
    amb_diag d;
    amb_diag_init(&d, "dead.csv");
    assert_int_equal(run_pipe(&f, &pp, &pr, 1.0, 1000, 0.0, 0, 1, &l, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "never rose"));
    assert_non_null(strstr(d.what, "2.5 V"));
    synvec_list_release(&l);
    /* key edges faster than max_speed: bad input naming the time */
    fake_log_init(&f, 5000.0, 1, 0);
    pp.max_speed = 50.0;                           /* the rotor turns at 100 rad/s */
    amb_diag_init(&d, "fast.csv");
    assert_int_equal(run_pipe(&f, &pp, &pr, 1.0, 1000, 0.0, 0.2, 1, &l, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "t = "));
    synvec_list_release(&l);
    /* neither key nor speed */
    fake_log_init(&f, 5000.0, 0, 0);
    pp.max_speed = 0;
    synvec_pipe *p = NULL;
    assert_int_equal(synvec_pipe_create(&pp, &f.map, &f.info, &p, &d), AMB_EINPUT);
    assert_null(p);
    /* a channel the log lacks */
    fake_log_init(&f, 5000.0, 1, 0);
    const char *nm[1] = { "zz" };
    pp.nchan = 1;
    pp.chan = nm;
    assert_int_equal(synvec_pipe_create(&pp, &f.map, &f.info, &p, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "'zz'"));
}

/* ---- 5. orbit ellipse against a sampled orbit (computed independently) ---- */
static void test_orbit(void **state)
{
    (void)state;
    const double a = 40e-6, b = 15e-6;
    const double phis[3] = { 0.0, 0.6, -1.2 };
    for (int dirn = -1; dirn <= 1; dirn += 2)
        for (int k = 0; k < 3; k++) {
            /* z = e^{i phi} (a cos th + i dirn b sin th) with x = Re z, y = Im z */
            double complex e = cexp(I * phis[k]);
            /* x = Re{X e^{i th}}: X = coefficient of e^{i th} in x, times 2 */
            double complex zp = e * (a + dirn * b) / 2, zm = e * (a - dirn * b) / 2;
            /* z = zp e^{i th} + zm e^{-i th};  x = Re z = Re{(zp + conj zm) e^{i th}} */
            double complex X = zp + conj(zm), Y = -I * (zp - conj(zm));
            synvec_orbit o;
            synvec_orbit_make(X, Y, &o);
            double rmax = 0, rmin = INFINITY, amax = 0;
            for (int j = 0; j < 36000; j++) {
                double th = 2 * M_PI * j / 36000.0;
                double x = creal(X * cexp(I * th)), y = creal(Y * cexp(I * th));
                double rr = hypot(x, y);
                if (rr > rmax)
                    rmax = rr, amax = atan2(y, x);
                if (rr < rmin)
                    rmin = rr;
            }
            assert_true(fabs(o.major / rmax - 1) < 1e-6);
            assert_true(fabs(o.minor / rmin - 1) < 1e-6);
            double dinc = fmod(o.incl - amax + 2.5 * M_PI, M_PI) - M_PI / 2;
            assert_true(fabs(dinc) < 1e-3);
            assert_true(fabs(o.incl - phis[k]) < 1e-12 || fabs(fabs(o.incl - phis[k]) - M_PI) < 1e-12);
            assert_int_equal(o.dir, dirn);
            assert_true(fabs(cabs(o.fwd) - (dirn > 0 ? (a + b) / 2 : (a - b) / 2)) < 1e-15);
        }
    synvec_orbit o;
    synvec_orbit_make(1e-6, 0, &o);                 /* a line along x */
    assert_int_equal(o.dir, 0);
    assert_true(fabs(o.minor) < 1e-20);
    assert_true(fabs(o.incl) < 1e-12);
}

/* ---- 6. r-s vectors equal the vectors of the r-s signals extracted directly ---- */
static void test_rs(void **state)
{
    (void)state;
    const double fs = 5000.0;
    const profile pr = { -1.0, 100.0, 10, 10, 0 };
    const size_t N = 20000;
    double *x = malloc(3 * N * sizeof *x);
    for (size_t i = 0; i < N; i++) {
        double th = prof_theta(&pr, (double)i / fs);
        double xv = model(&MX, th), yv = model(&MY, th);
        x[i] = xv;
        x[N + i] = yv;
        x[2 * N + i] = (xv + yv) / sqrt(2.0);          /* r = (x + y)/sqrt 2 */
    }
    acq_angle_params ap = { ACQ_ANGLE_KEY, fs, 0.0, 0.0, 0.0 };
    acq_angle *ang = NULL;
    assert_int_equal(acq_angle_create(&ap, &ang), AMB_OK);
    double te[80];
    size_t ne = 0;
    for (long long k = 0; ne < 80; k++) {
        double t = prof_time(&pr, 2 * M_PI * (double)k);
        if (t > (double)(N - 1) / fs)
            break;
        te[ne++] = t;
    }
    amb_diag d;
    assert_int_equal(acq_angle_push_edges(ang, te, ne, &d), AMB_OK);
    assert_int_equal(acq_angle_finish(ang), AMB_OK);
    acq_angle_knot kn[100];
    size_t nk = acq_angle_pop(ang, kn, 100);
    synvec_params sp = { 64, 4, 10, 1.0, acq_angle_lag_s(ang, 1.0) };
    synvec_extract *ex = NULL;
    assert_int_equal(synvec_extract_create(&sp, 3, fs, &ex), AMB_OK);
    synvec_list l, rs;
    assert_int_equal(synvec_list_init(&l, 3, 4), AMB_OK);
    assert_int_equal(synvec_extract_feed(ex, x, N, N, 0, 0.0, kn, nk, &l, &d), AMB_OK);
    assert_int_equal(synvec_extract_finish(ex, NULL, 0, &l, &d), AMB_OK);
    assert_true(l.n >= 2);
    size_t xi = 0, yi = 1;
    double ang45 = M_PI / 4;
    const char *rn[1] = { "rA" }, *sn[1] = { "sA" };
    assert_int_equal(synvec_orbit_rs_list(&l, 1, &xi, &yi, &ang45, rn, sn, &rs), AMB_OK);
    assert_int_equal(rs.n, l.n);
    assert_string_equal(rs.name[1], "sA");
    for (size_t i = 0; i < l.n; i++) {
        double complex R = synvec_get(&rs.rev[i], 0, 1), S = synvec_get(&rs.rev[i], 1, 1);
        check_vec(R, synvec_get(&l.rev[i], 2, 1), 1e-9, 1e-7);
        check_vec(S, (-MX.X[0] + MY.X[0]) / sqrt(2.0), 2e-5, 2e-3);
    }
    synvec_list_release(&rs);
    /* bad index */
    size_t bad = 7;
    assert_int_equal(synvec_orbit_rs_list(&l, 1, &bad, &yi, &ang45, rn, sn, &rs), AMB_EINPUT);
    synvec_list_release(&rs);
    synvec_list_release(&l);
    ex = synvec_extract_free(ex);
    ang = acq_angle_free(ang);
    free(x);
}

/* ---- 7. slow-roll reference: mean of the sets near the speed, then subtracted ---- */
static void test_slowroll(void **state)
{
    (void)state;
    synvec_list l;
    assert_int_equal(synvec_list_init(&l, 1, 1), AMB_OK);
    const double sp[4] = { 30.0, 31.0, 100.0, 200.0 };
    const double complex xs[4] = { 1 + 1 * I, 3 + 1 * I, 10, 20 * I };
    for (int i = 0; i < 4; i++) {
        double complex X = xs[i];
        synvec_rev r = { .t = i, .speed = sp[i], .nrev = 1, .nchan = 1, .norder = 1, .X = &X };
        assert_int_equal(synvec_list_push(&l, &r), AMB_OK);
    }
    double complex ref;
    amb_diag d;
    assert_int_equal(synvec_orbit_slowroll(&l, 31.4, 0.05, &ref, &d), AMB_OK);
    assert_true(cabs(ref - (2 + 1 * I)) < 1e-15);
    synvec_orbit_subtract(&l, &ref);
    assert_true(cabs(l.rev[2].X[0] - (8 - 1 * I)) < 1e-15);
    assert_int_equal(synvec_orbit_slowroll(&l, 60.0, 0.05, &ref, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "nearest is 31.0"));
    synvec_list_release(&l);
}

/* ---- 8. lost samples in the middle: the run breaks, the vectors after it are right ---- */
static void test_pipe_gap(void **state)
{
    (void)state;
    const double fs = 5000.0;
    const profile pr = { -1.0, 100.0, 10, 10, 0 };
    fake_log f;
    fake_log_init(&f, fs, 1, 0);
    synvec_pipe_params pp = { .sv = { 64, 4, 5, 1.0 } };
    synvec_pipe *p = NULL;
    amb_diag d;
    assert_int_equal(synvec_pipe_create(&pp, &f.map, &f.info, &p, &d), AMB_OK);
    synvec_list l;
    assert_int_equal(synvec_pipe_list_init(p, &l), AMB_OK);
    rng r = { 5, 0, 0 };
    double *buf = malloc(5 * 1000 * sizeof *buf);
    for (size_t i0 = 0; i0 < 40000; i0 += 1000) {
        if (i0 == 13000)
            continue;                                  /* a lost block */
        acq_block b;
        fill_block(&b, buf, i0, 1000, fs, &pr, &r, 0.0, 0.2);
        assert_int_equal(synvec_pipe_feed(p, &b, &l, &d), AMB_OK);
    }
    assert_int_equal(synvec_pipe_finish(p, &l, &d), AMB_OK);
    synvec_pipe_stats st;
    synvec_pipe_stats_get(p, &st);
    assert_int_equal(st.ngap, 1);
    assert_true(l.n >= 10);                            /* 127 revs, a few lost at the gap */
    int after = 0;
    for (size_t i = 0; i < l.n; i++) {
        const synvec_rev *v = &l.rev[i];
        assert_true(v->t_end < 13000 / fs || v->t_start > 14000 / fs);
        after += v->t_start > 14000 / fs;
        check_vec(synvec_get(v, 0, 1), MX.X[0], 2e-5, 2e-3);
    }
    assert_true(after > 0);
    synvec_list_release(&l);
    p = synvec_pipe_free(p);
    free(buf);
}

/* ---- 9. orders above 0.3 fs are NaN, not wrong numbers ---- */
static void test_high_orders(void **state)
{
    (void)state;
    const double fs = 1000.0;                          /* 1X at 95 Hz: 4X at 0.38 fs */
    const profile pr = { -1.0, 600.0, 10, 10, 0 };
    fake_log f;
    fake_log_init(&f, fs, 1, 0);
    synvec_pipe_params pp = { .sv = { 64, 4, 1, 1.0 } };
    synvec_list l;
    amb_diag d;
    /* 600 rad/s at 1 kHz is 0.6 rad per sample: the key must rise over 2.5 samples */
    assert_int_equal(run_pipe(&f, &pp, &pr, 1.0, 500, 0.0, 1.5, 1, &l, &d), AMB_OK);
    assert_true(l.n > 10);
    for (size_t i = 0; i < l.n; i++) {
        assert_true(isnan(creal(synvec_get(&l.rev[i], 0, 4))));
        assert_false(isnan(creal(synvec_get(&l.rev[i], 0, 3))));
        /* 1X is at 0.095 fs: still accurate when upsampling (fs < npts / T) */
        check_vec(synvec_get(&l.rev[i], 0, 1), MX.X[0], 1e-4, 1e-2);
    }
    synvec_list_release(&l);
}

/* ---- 9b. a probe logged in volts goes through the rig's polynomial before anything
 * else. u = 2.5 + cos(theta + phi) V through y = c0 + c1 u + c2 u^2 gives, in closed
 * form, a 1X of (c1 + 5 c2) e^{i phi} and a 2X of (c2 / 2) e^{2 i phi} (cos^2 = (1 +
 * cos 2x)/2): both must come back (1e-6, as test 1), the 2X only if the polynomial is
 * applied to the samples rather than to the vectors. */
static void test_pipe_calibration(void **state)
{
    (void)state;
    const double fs = 5000.0, phi = 0.7, c0 = 1e-5, c1 = 1e-4, c2 = 2e-6;
    const profile pr = { -1.0, 100.0, 10, 10, 0 };
    fake_log f;
    fake_log_init(&f, fs, 1, 0);
    f.ch[1].quantity = ACQ_Q_VOLTAGE;              /* xA in V */
    snprintf(f.ch[1].unit, sizeof f.ch[1].unit, "V");
    f.st.xcal = (acq_poly){ 3, { c0, c1, c2 } };
    synvec_pipe_params pp = { .sv = { 64, 4, 5, 1.0 }, .nchan = 1 };
    const char *nm[1] = { "xA" };
    pp.chan = nm;
    synvec_pipe *p = NULL;
    amb_diag d;
    assert_int_equal(synvec_pipe_create(&pp, &f.map, &f.info, &p, &d), AMB_OK);
    assert_int_equal(synvec_pipe_quantity(p, 0), ACQ_Q_LENGTH);
    synvec_list l;
    assert_int_equal(synvec_pipe_list_init(p, &l), AMB_OK);
    rng r = { 3, 0, 0 };
    double *buf = malloc(5 * 1000 * sizeof *buf);
    for (size_t i0 = 0; i0 < 20000; i0 += 1000) {
        acq_block b;
        fill_block(&b, buf, i0, 1000, fs, &pr, &r, 0.0, 0.2);
        for (size_t i = 0; i < 1000; i++)        /* replace xA by the probe voltage */
            buf[1000 + i] = 2.5 + cos(prof_theta(&pr, (double)(i0 + i) / fs) + phi);
        assert_int_equal(synvec_pipe_feed(p, &b, &l, &d), AMB_OK);
    }
    assert_int_equal(synvec_pipe_finish(p, &l, &d), AMB_OK);
    assert_true(l.n >= 5);
    for (size_t i = 0; i < l.n; i++) {
        check_vec(synvec_get(&l.rev[i], 0, 1), (c1 + 5 * c2) * cexp(I * phi), 1e-6, 1e-4);
        check_vec(synvec_get(&l.rev[i], 0, 2), 0.5 * c2 * cexp(2 * I * phi), 1e-5, 1e-3);
    }
    synvec_list_release(&l);
    p = synvec_pipe_free(p);
    /* the same channel without a polynomial cannot be a displacement: bad input */
    f.st.xcal.ncoef = 0;
    assert_int_equal(synvec_pipe_create(&pp, &f.map, &f.info, &p, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "no calibration"));
    free(buf);
}

/* ---- 10. parameters ---- */
static void test_params(void **state)
{
    (void)state;
    synvec_extract *e = NULL;
    synvec_params p = { 48, 4, 1, 1.0, 0 };               /* not a power of two */
    assert_int_equal(synvec_extract_create(&p, 2, 5000, &e), AMB_EINPUT);
    p.npts = 64;
    p.norder = 17;                                     /* > npts/4 */
    assert_int_equal(synvec_extract_create(&p, 2, 5000, &e), AMB_EINPUT);
    p.norder = 16;
    assert_int_equal(synvec_extract_create(&p, 0, 5000, &e), AMB_EINPUT);
    assert_int_equal(synvec_extract_create(&p, 2, 5000, &e), AMB_OK);
    synvec_list l;
    amb_diag d;
    assert_int_equal(synvec_list_init(&l, 2, 4), AMB_OK);   /* wrong norder */
    assert_int_equal(synvec_extract_feed(e, NULL, 0, 0, 0, 0, NULL, 0, &l, &d), AMB_EINPUT);
    synvec_list_release(&l);
    e = synvec_extract_free(e);
    assert_null(synvec_extract_free(NULL));
    assert_int_equal(synvec_list_init(&l, 0, 4), AMB_EINPUT);
    synvec_list_release(&l);
}

/* ---- 11. fault injection: every allocation of the pipe (and so of the key, angle,
 * extractor and list) fails in turn; each failure is AMB_ENOMEM and ASan sees no leak */
static void test_fault_injection(void **state)
{
    (void)state;
    const profile pr = { -1.0, 200.0, 10, 10, 0 };
    fake_log f;
    fake_log_init(&f, 2000.0, 1, 0);
    synvec_pipe_params pp = { .sv = { 16, 2, 2, 0.1 } };
    int ok = 0;
    long fail;
    for (fail = 0; fail < 200 && !ok; fail++) {
        synvec_list l;
        amb_diag d;
        amb_alloc_fail_after(fail);
        int rc = run_pipe(&f, &pp, &pr, 0.5, 128, 0.0, 0.5, 1, &l, &d);
        amb_alloc_fail_after(-1);
        if (rc != AMB_OK && rc != AMB_ENOMEM)
            print_error("fail after %ld: rc %d %s\n", fail, rc, d.what);
        assert_true(rc == AMB_OK || rc == AMB_ENOMEM);
        ok = rc == AMB_OK;
        if (ok)
            assert_true(l.n > 5);
        synvec_list_release(&l);
    }
    assert_true(ok);
    assert_true(fail > 10);   /* it did go through the allocations */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ramp_exact_edges),
        cmocka_unit_test(test_pipe_noise_ramp_20rev),
        cmocka_unit_test(test_pipe_step_key_ramp),
        cmocka_unit_test(test_pipe_speed_only),
        cmocka_unit_test(test_pipe_key_never_fires),
        cmocka_unit_test(test_orbit),
        cmocka_unit_test(test_rs),
        cmocka_unit_test(test_slowroll),
        cmocka_unit_test(test_pipe_gap),
        cmocka_unit_test(test_high_orders),
        cmocka_unit_test(test_pipe_calibration),
        cmocka_unit_test(test_params),
        cmocka_unit_test(test_fault_injection),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
