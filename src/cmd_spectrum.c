/* cmd_spectrum.c - `ambkit spectrum RIG LOG --channel NAME`: short-time spectra of one
 * channel (the waterfall's data) with the speed of each frame and the order lines. */
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "acq_calib.h"
#include "cli_logargs.h"
#include "qty.h"
#include "commands.h"
#include "rig.h"
#include "sig_cli.h"
#include "sig_speed.h"
#include "spectrum.h"
#include "rig_channels.h"

const char cmd_spectrum_help[] =
    "usage: ambkit spectrum RIG LOG --channels NAME [--window W] [--nfft N] [--overlap F]\n"
    "                       [--orders LIST] [--fmax HZ] [--csv FILE [--force]] [--json]\n"
    "\n"
    "Short-time Fourier spectra of one channel of the rig log LOG, read with the rig\n"
    "description RIG: frames of --nfft samples overlapping by --overlap, each windowed\n"
    "and transformed; amplitudes are zero-to-peak in the channel's unit (um for a\n"
    "displacement, calibrated with the rig's polynomial), scaled so that a sinusoid on a\n"
    "bin reads its amplitude (between bins the window's scalloping loss applies: Hann up\n"
    "to 1.42 dB, flattop < 0.02 dB). Each frame gets its time (s, the frame's centre) and\n"
    "the mean rotor speed over it, from the rig's speed channel if the log has it, else\n"
    "from the keyphasor (2 pi over the last complete revolution), else none.\n"
    "The table prints, per frame, the time, the speed (rad/s, rpm) and the order lines:\n"
    "for each order n of --orders the frequency n speed / 2 pi (Hz) and the largest\n"
    "amplitude within one bin of it; and the strongest bin. --csv writes the whole\n"
    "spectrogram, one row per frame and bin (time, speed, frequency, amplitude), for\n"
    "waterfall and cascade plots. The log streams through in bounded memory.\n"
    "\n"
    "options:\n"
    "  --channels NAME  the log channel, one (required; --channel is the deprecated\n"
    "                   spelling)\n"
    "  --window W       rect, hann, hamming, blackman-harris or flattop (default hann)\n"
    "  --nfft N         samples per frame, a power of two >= 16 (default 4096)\n"
    "  --overlap F      fraction shared by consecutive frames, 0 to 0.95 (default 0.5)\n"
    "  --orders LIST    order lines, e.g. 1,2 (default 1,2)\n"
    "  --fmax HZ        highest frequency written to the CSV (default fs/2)\n"
    "  --csv FILE       write the spectrogram as CSV\n"
    "  -f, --force      let --csv replace an existing FILE\n"
    "  --json           one JSON document (frames with their order lines) instead of the\n"
    "                   table\n"
    "  -h, --help       this text\n"
    "\n"
    "examples:\n"
    "  ambkit spectrum samples/bath-rig.yaml samples/runup-kp15900.amb --channels xB --csv xB-waterfall.csv\n"
    "  ambkit spectrum samples/bath-rig.yaml samples/runup-kp15900.amb --channels yA --window flattop --nfft 8192\n";

#define RPM (60.0 / (2.0 * M_PI))
#define MAXORD 16

typedef struct spec_opts {
    spectrum_params sp;
    const char *chan, *csv;
    size_t orders[MAXORD], norders;
    double fmax;
    int force, json;
} spec_opts;

enum { O_CHAN = 256, O_WIN, O_NFFT, O_OVER, O_ORDERS, O_FMAX, O_CSV, O_FORCE, O_JSON };

static int parse(int argc, char **argv, const amb_env *env, spec_opts *o, const char **rigp,
                 const char **logp)
{
    static const struct option opts[] = {
        { "channels", required_argument, NULL, O_CHAN },
        { "channel", required_argument, NULL, O_CHAN },   /* deprecated spelling */
        { "window", required_argument, NULL, O_WIN },
        { "nfft", required_argument, NULL, O_NFFT },
        { "overlap", required_argument, NULL, O_OVER },
        { "orders", required_argument, NULL, O_ORDERS },
        { "fmax", required_argument, NULL, O_FMAX },
        { "csv", required_argument, NULL, O_CSV },
        { "force", no_argument, NULL, O_FORCE },
        { "json", no_argument, NULL, O_JSON },
        { NULL, 0, NULL, 0 },
    };
    char err[200];
    const char *orders = "1,2";
    double v;
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "f", opts, NULL)) != -1) {
        switch (c) {
        case O_CHAN: o->chan = optarg; break;
        case O_WIN:
            if (spectrum_window_parse(optarg, &o->sp.window) != AMB_OK)
                return amb_env_usage(env, "spectrum", "--window '%s': expected rect, hann, "
                                     "hamming, blackman-harris or flattop", optarg);
            break;
        case O_NFFT:
            if (qty_read(optarg, "", QTY_BARE, &v, err, sizeof err) != 0 || v < 16 || v > (1 << 24) ||
                v != floor(v) || ((size_t)v & ((size_t)v - 1)))
                return amb_env_usage(env, "spectrum", "--nfft '%s': expected a power of two "
                                     ">= 16", optarg);
            o->sp.nfft = (size_t)v;
            break;
        case O_OVER:
            if (qty_read(optarg, "", QTY_BARE, &o->sp.overlap, err, sizeof err) != 0 ||
                !(o->sp.overlap >= 0 && o->sp.overlap <= 0.95))
                return amb_env_usage(env, "spectrum", "--overlap '%s': expected a fraction "
                                     "from 0 to 0.95", optarg);
            break;
        case O_ORDERS: orders = optarg; break;
        case O_FMAX:
            if (qty_read(optarg, "", QTY_BARE, &o->fmax, err, sizeof err) != 0 || !(o->fmax > 0))
                return amb_env_usage(env, "spectrum", "--fmax '%s': expected a frequency > 0 "
                                     "in Hz", optarg);
            break;
        case O_CSV: o->csv = optarg; break;
        case 'f':
        case O_FORCE: o->force = 1; break;
        case O_JSON: o->json = 1; break;
        default:
            if (optopt)
                return amb_env_usage(env, "spectrum", "option '%s' needs a value",
                                     argv[optind - 1]);
            return amb_env_usage(env, "spectrum", "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (sig_parse_orders(orders, o->orders, &o->norders, MAXORD, 1000, err, sizeof err))
        return amb_env_usage(env, "spectrum", "--orders: %s", err);
    if (cli_logargs_split(argc - optind, argv + optind, rigp, logp, err, sizeof err) != 0)
        return amb_env_usage(env, "spectrum", "%s", err);
    if (!*rigp)
        return amb_env_usage(env, "spectrum", "missing RIG (a .yaml rig description) before "
                             "LOG");
    if (!o->chan)
        return amb_env_usage(env, "spectrum", "missing --channels NAME (the log channel to "
                             "analyse)");
    return -1;
}

/* What the frames need: the log, the channel's calibration and unit, the speed. */
typedef struct spec_run {
    const char *logp;
    const acq_info *in;
    int ci;                /* the channel */
    acq_poly cal;
    const char *unit;
    double fac;            /* display units per SI unit */
    char speednote[160];
    size_t nbin, kmax;     /* bins, bins written to the CSV */
    double df;             /* Hz per bin */
} spec_run;

static void print_head(FILE *f, const spec_opts *o, const spec_run *r)
{
    fprintf(f, "log       %s (%s, %.9g Hz)\n", r->logp, r->in->format, r->in->fs_hz);
    fprintf(f, "channel   %s, amplitude in %s zero-to-peak%s\n", o->chan, r->unit,
            r->cal.ncoef ? " (calibrated with the rig's polynomial)" : "");
    fprintf(f, "frames    %zu samples (%.4g s), %s window, overlap %.2f, %.6g Hz per "
            "bin\n", o->sp.nfft, (double)o->sp.nfft / r->in->fs_hz,
            spectrum_window_name(o->sp.window), o->sp.overlap, r->df);
    fprintf(f, "speed     %s\n\n", r->speednote);
    fprintf(f, "%10s %10s %8s", "time[s]", "speed", "speed");
    for (size_t k = 0; k < o->norders; k++) {
        char h[32];
        snprintf(h, sizeof h, "%zuX", o->orders[k]);
        fprintf(f, " %9s %11s", h, h);
    }
    fprintf(f, " %9s %11s\n%10s %10s %8s", "peak", "peak", "", "[rad/s]", "[rpm]");
    for (size_t k = 0; k <= o->norders; k++) {
        char h[32];
        snprintf(h, sizeof h, "[%s]", r->unit);
        fprintf(f, " %9s %11s", "[Hz]", h);
    }
    fputc('\n', f);
}

/* One frame at time t, speed sw: a table line or a JSON object appended to frames, and
 * its bins to the CSV (csv may be NULL). */
static void report_frame(FILE *f, const spec_opts *o, const spec_run *r, const double *amp,
                         double t, double sw, json_t *frames, FILE *csv)
{
    size_t kp = 1;
    for (size_t k = 1; k < r->nbin; k++)
        if (amp[k] > amp[kp])
            kp = k;
    json_t *fr = NULL, *ol = NULL;
    if (o->json) {
        fr = json_pack("{s:f, s:o, s:f, s:f}", "t_s", t, "speed_rad_per_s",
                       isnan(sw) ? json_null() : json_real(sw), "peak_Hz", (double)kp * r->df,
                       "peak_amp", amp[kp] * r->fac);
        ol = json_array();
    } else {
        fprintf(f, "%10.4f %10.3f %8.1f", t, sw, sw * RPM);
    }
    for (size_t k = 0; k < o->norders; k++) {
        double fo = (double)o->orders[k] * sw / (2 * M_PI);
        double a = spectrum_amp_at(amp, r->nbin, r->df, fo) * r->fac;
        if (o->json)
            json_array_append_new(ol, json_pack("{s:I, s:o, s:o}", "order",
                                  (json_int_t)o->orders[k], "frequency_Hz",
                                  isnan(fo) ? json_null() : json_real(fo), "amp",
                                  isnan(a) ? json_null() : json_real(a)));
        else if (isnan(a))
            fprintf(f, " %9s %11s", "-", "-");
        else
            fprintf(f, " %9.3f %11.4f", fo, a);
    }
    if (o->json) {
        json_object_set_new(fr, "orders", ol);
        json_array_append_new(frames, fr);
    } else {
        fprintf(f, " %9.3f %11.4f\n", (double)kp * r->df, amp[kp] * r->fac);
    }
    for (size_t k = 0; csv && k < r->kmax; k++)
        fprintf(csv, "%.6f,%.6g,%.6g,%.6g\n", t, sw, (double)k * r->df, amp[k] * r->fac);
}

int cmd_spectrum(int argc, char **argv, const amb_env *env)
{
    spec_opts o;
    memset(&o, 0, sizeof o);
    o.sp = (spectrum_params){ 4096, 0.5, SPECTRUM_HANN, 0, 1 };
    const char *rigp = NULL, *logp = NULL;
    int status = parse(argc, argv, env, &o, &rigp, &logp);
    if (status >= 0)
        return status;
    status = EXIT_DONE;
    int rc;
    amb_diag d;
    amb_diag_init(&d, NULL);
    rig *rg = NULL;
    acq_source *s = NULL;
    spectrum *sp = NULL;
    sig_speed *spd = NULL;
    double *x = NULL, *amp = NULL;
    json_t *frames = NULL;
    sig_out out = { 0 };
    acq_block b;
    acq_block_init(&b);
    spec_run r;
    memset(&r, 0, sizeof r);
    r.logp = logp;
    if ((rc = rig_load(rigp, &rg, &d)) != AMB_OK || (rc = rig_open_log(rg, logp, &s, NULL, &d)) != AMB_OK)
        goto fail;
    const acq_info *in = r.in = acq_source_info(s);
    amb_diag_init(&d, logp);
    if ((r.ci = acq_info_channel(in, o.chan)) < 0) {
        rc = amb_diag_set(&d, 0, 0, "no channel '%s'; expected one of the log's columns",
                          o.chan);
        goto fail;
    }
    r.unit = sig_unit(sig_speed_channel_cal(&rg->map, o.chan, in->chan[r.ci].quantity, &r.cal),
                      &r.fac);
    if ((rc = sig_speed_create(&rg->map, in, &spd)) != AMB_OK)
        goto fail;
    if (sig_speed_source(spd) == SIG_SPEED_CHANNEL)
        snprintf(r.speednote, sizeof r.speednote, "speed channel '%s', mean over each frame",
                 rg->map.speedchan);
    else if (sig_speed_source(spd) == SIG_SPEED_KEY)
        snprintf(r.speednote, sizeof r.speednote, "keyphasor '%s': 2 pi over the last "
                 "complete revolution, mean over each frame", rg->map.keychan);
    else
        snprintf(r.speednote, sizeof r.speednote, "none (no speed channel or keyphasor in "
                 "the log)");
    if ((rc = spectrum_create(&o.sp, in->fs_hz, &sp)) != AMB_OK) {
        amb_diag_set(&d, 0, 0, "spectrum parameters do not suit the log (fs %g Hz)",
                     in->fs_hz);
        goto fail;
    }
    r.nbin = r.kmax = spectrum_nbin(sp);
    r.df = spectrum_df(sp);
    if (o.fmax > 0 && (size_t)floor(o.fmax / r.df) + 1 < r.nbin)
        r.kmax = (size_t)floor(o.fmax / r.df) + 1;
    rc = AMB_ENOMEM;
    if (!(amp = malloc(r.nbin * sizeof *amp)) || (o.json && !(frames = json_array())))
        goto fail;
    if (o.csv) {
        if ((rc = sig_out_open(&out, o.csv, o.force, &d)) != AMB_OK)
            goto fail;
        fprintf(out.f, "t[s],speed[rad/s],freq[Hz],amp[%s]\n", r.unit);
    }
    FILE *f = env->out;
    if (!o.json)
        print_head(f, &o, &r);
    size_t nframe = 0, cap = 0;
    int rrc;
    while ((rrc = acq_source_next(s, &b, &d)) == AMB_OK) {
        const size_t n = b.nsamp;
        if (n > cap) {
            double *nx = realloc(x, n * sizeof *x);
            rc = AMB_ENOMEM;
            if (!nx)
                goto fail;
            x = nx;
            cap = n;
        }
        memcpy(x, b.x + (size_t)r.ci * b.stride, n * sizeof *x);
        acq_calib_apply(&r.cal, x, n);
        const double *wp = NULL;
        amb_diag_init(&d, logp);
        if ((rc = sig_speed_block(spd, &b, &wp, &d)) != AMB_OK ||
            (rc = spectrum_feed(sp, x, wp, n, b.first, b.t0)) != AMB_OK)
            goto fail;
        double t, sw;
        for (; spectrum_next(sp, amp, &t, &sw) == AMB_OK; nframe++)
            report_frame(f, &o, &r, amp, t, sw, frames, out.f);
    }
    if (rrc != AMB_EOF) {
        rc = rrc;
        goto fail;
    }
    if (o.json) {
        json_t *j = json_pack("{s:s, s:s, s:f, s:s, s:s, s:I, s:f, s:s, s:f, s:I, s:s, s:o}",
                              "log", logp, "channel", o.chan, "fs_Hz", in->fs_hz, "unit", r.unit,
                              "window", spectrum_window_name(o.sp.window), "nfft",
                              (json_int_t)o.sp.nfft, "overlap", o.sp.overlap, "speed",
                              r.speednote, "df_Hz", r.df, "bins", (json_int_t)r.nbin, "csv",
                              o.csv ? o.csv : "", "frames", frames);
        frames = NULL;
        if (sig_json_print(f, j) != 0)
            status = EXIT_INTERNAL;
        json_decref(j);
    } else if (nframe == 0) {
        fprintf(f, "(no frame: the log is shorter than %zu samples)\n", o.sp.nfft);
    }
    if (out.f && (rc = sig_out_close(&out, 1, &d)) != AMB_OK)
        status = amb_env_fail(env, rc, &d);
    goto done;
fail:
    if (!d.file[0])
        snprintf(d.file, sizeof d.file, "%s", logp);
    status = amb_env_fail(env, rc, &d);
    sig_out_close(&out, 0, &d);
done:
    json_decref(frames);
    free(x);
    free(amp);
    sig_speed_free(spd);
    spectrum_free(sp);
    acq_block_release(&b);
    acq_source_close(s);
    rig_free(rg);
    return status;
}
