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
    "usage: ambkit spectrum RIG LOG (--channels NAME | --full STATION) [--window W]\n"
    "                       [--nfft N] [--overlap F] [--pad N] [--orders LIST] [--fmax HZ]\n"
    "                       [--csv FILE [--force]] [--json]\n"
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
    "amplitude within one bin of it; the strongest bin (peak) outside DC's main lobe\n"
    "(a sensor's offset spreads over the bins within the window's main-lobe half-width\n"
    "of 0 Hz: rect 1, hann and hamming 2, blackman-harris 4, flattop 5 times fs/nfft);\n"
    "and DC, the mean of the frame's samples. --csv writes the whole\n"
    "spectrogram, one row per frame and bin (time, speed, frequency, amplitude), for\n"
    "waterfall and cascade plots. The log streams through in bounded memory.\n"
    "\n"
    "Full spectrum (--full STATION): the spectrum of z = x + i y of a sensor station,\n"
    "two-sided. ambkit's rotation is from +x toward +y (docs/conventions.md; a rotor that\n"
    "turns the other way is described with its y channel reversed), so positive\n"
    "frequencies are forward whirl (with the rotor) and negative ones backward. An\n"
    "amplitude is the radius of that whirl's circle: a forward circular orbit of radius R\n"
    "reads R at +1X and 0 at -1X; a line x = A cos reads A/2 at both. With the 1X\n"
    "vectors X, Y of 'ambkit sync', forward = |X + iY|/2 and backward = |X - iY|/2. The\n"
    "table prints, per order n, the forward (+nX) and backward (-nX) amplitudes, and DC\n"
    "x and DC y, the means of x and y (the shaft's centre); the CSV has the signed\n"
    "frequencies.\n"
    "\n"
    "options:\n"
    "  --channels NAME  the log channel, one (this or --full; --channel is the\n"
    "                   deprecated spelling)\n"
    "  --full STATION   the full spectrum of a sensor station (by name, A, or one of its\n"
    "                   channels, xA)\n"
    "  --window W       rect, hann, hamming, blackman-harris or flattop (default hann)\n"
    "  --nfft N         samples per frame, a power of two >= 16 (default 4096)\n"
    "  --overlap F      fraction shared by consecutive frames, 0 to 0.95 (default 0.5)\n"
    "  --pad N          zero padding: frames transformed at N nfft points, N a power of\n"
    "                   two to 16 (default 1); finer bins, Hann scalloping at most\n"
    "                   0.36 dB (2) or 0.09 dB (4)\n"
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
    "  ambkit spectrum samples/bath-rig.yaml samples/runup-kp15900.amb --channels yA --window flattop --nfft 8192\n"
    "  ambkit spectrum samples/bath-rig.yaml samples/runup-kp15900.amb --full A --nfft 2048 --pad 4\n"
    "  ambkit spectrum samples/bath-rig.yaml samples/balance-ref-2400rpm.amb --channels xA --pad 4\n";

#define RPM (60.0 / (2.0 * M_PI))
#define MAXORD 16

typedef struct spec_opts {
    spectrum_params sp;
    const char *chan, *csv;
    const char *full;      /* --full STATION, or NULL */
    size_t orders[MAXORD], norders;
    double fmax;
    int force, json;
} spec_opts;

enum { O_CHAN = 256, O_WIN, O_NFFT, O_OVER, O_ORDERS, O_FMAX, O_CSV, O_FORCE, O_JSON, O_FULL,
       O_PAD };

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
        { "full", required_argument, NULL, O_FULL },
        { "pad", required_argument, NULL, O_PAD },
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
        case O_FULL: o->full = optarg; break;
        case O_PAD:
            if (qty_read(optarg, "", QTY_BARE, &v, err, sizeof err) != 0 || v < 1 || v > 16 ||
                v != floor(v) || ((unsigned)v & ((unsigned)v - 1)))
                return amb_env_usage(env, "spectrum", "--pad '%s': expected 1, 2, 4, 8 or 16",
                                     optarg);
            o->sp.pad = (unsigned)v;
            break;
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
    if (!o->chan == !o->full)
        return amb_env_usage(env, "spectrum", o->chan ? "--channels and --full: expected one "
                             "of them" : "missing --channels NAME (the log channel to analyse) "
                             "or --full STATION");
    o->sp.full = o->full != NULL;
    return -1;
}

/* What the frames need: the log, the channel's calibration and unit, the speed. */
typedef struct spec_run {
    const char *logp;
    const acq_info *in;
    int ci;                /* the channel (full: x) */
    int cy;                /* full: the y channel */
    acq_poly cal, caly;
    char chan[3 * ACQ_NAME_MAX + 48];   /* the channel, or "xA + i yA" */
    const char *unit;
    double fac;            /* display units per SI unit */
    char speednote[160];
    size_t nbin;           /* bins */
    double df, f0;         /* Hz per bin, Hz of bin 0 */
    double lobe;           /* Hz, half-width of the window's main lobe: DC's bins */
    double fmax;           /* Hz, |frequency| written to the CSV */
} spec_run;

static void print_head(FILE *f, const spec_opts *o, const spec_run *r)
{
    fprintf(f, "log       %s (%s, %.9g Hz)\n", r->logp, r->in->format, r->in->fs_hz);
    fprintf(f, "%s %s, amplitude in %s zero-to-peak%s\n", o->full ? "station  " : "channel  ",
            r->chan, r->unit, r->cal.ncoef ? " (calibrated with the rig's polynomial)" : "");
    if (o->full)
        fprintf(f, "full      two-sided spectrum of x + i y: +nX forward whirl (rotation from "
                "+x toward +y), -nX backward; amplitudes are the whirl circles' radii\n");
    fprintf(f, "frames    %zu samples (%.4g s), %s window, overlap %.2f, zero padding x%u, "
            "%.6g Hz per bin\n", o->sp.nfft, (double)o->sp.nfft / r->in->fs_hz,
            spectrum_window_name(o->sp.window), o->sp.overlap, o->sp.pad ? o->sp.pad : 1, r->df);
    fprintf(f, "speed     %s\n\n", r->speednote);
    fprintf(f, "%10s %10s %8s", "time[s]", "speed", "speed");
    for (size_t k = 0; k < o->norders; k++) {
        char h[32], hb[32];
        snprintf(h, sizeof h, "%s%zuX", o->full ? "+" : "", o->orders[k]);
        snprintf(hb, sizeof hb, "-%zuX", o->orders[k]);
        fprintf(f, " %9s %11s", h, h);
        if (o->full)
            fprintf(f, " %11s", hb);
    }
    fprintf(f, " %9s %11s %11s", "peak", "peak", o->full ? "DC x" : "DC");
    if (o->full)
        fprintf(f, " %11s", "DC y");
    fprintf(f, "\n%10s %10s %8s", "", "[rad/s]", "[rpm]");
    char hu[32];
    snprintf(hu, sizeof hu, "[%s]", r->unit);
    for (size_t k = 0; k <= o->norders; k++) {
        fprintf(f, " %9s %11s", "[Hz]", hu);
        if (o->full && k < o->norders)
            fprintf(f, " %11s", hu);
    }
    fprintf(f, " %11s", hu);
    if (o->full)
        fprintf(f, " %11s", hu);
    fputc('\n', f);
}

/* The order line n at frequency fo (Hz) of a frame: a JSON object appended to ol, or
 * its table columns (one amplitude, or forward and backward for a full spectrum). */
static void report_order(FILE *f, const spec_opts *o, const spec_run *r, const double *amp,
                         size_t n, double fo, json_t *ol)
{
    double a, b = NAN;
    if (o->full) {
        a = spectrum_full_amp_at(amp, r->nbin, r->df, fo) * r->fac;
        b = spectrum_full_amp_at(amp, r->nbin, r->df, -fo) * r->fac;
    } else {
        a = spectrum_amp_at(amp, r->nbin, r->df, fo) * r->fac;
    }
#define JNUM(v) (isnan(v) ? json_null() : json_real(v))
    if (ol && o->full)
        json_array_append_new(ol, json_pack("{s:I, s:o, s:o, s:o}", "order", (json_int_t)n,
                                            "frequency_Hz", JNUM(fo), "forward_amp", JNUM(a),
                                            "backward_amp", JNUM(b)));
    else if (ol)
        json_array_append_new(ol, json_pack("{s:I, s:o, s:o}", "order", (json_int_t)n,
                                            "frequency_Hz", JNUM(fo), "amp", JNUM(a)));
#undef JNUM
    else if (isnan(a))
        fprintf(f, o->full ? " %9s %11s %11s" : " %9s %11s", "-", "-", "-");
    else if (o->full)
        fprintf(f, " %9.3f %11.4f %11.4f", fo, a, b);
    else
        fprintf(f, " %9.3f %11.4f", fo, a);
}

/* The strongest bin outside DC's main lobe: its table columns or JSON keys, then DC. */
static void report_peak_dc(FILE *f, const spec_opts *o, const spec_run *r, const double *amp,
                           const double dc[2], json_t *fr)
{
    size_t kp = spectrum_peak_bin(amp, r->nbin, r->f0, r->df, r->lobe, INFINITY);
    double fpk = kp < r->nbin ? r->f0 + (double)kp * r->df : NAN;
    double apk = kp < r->nbin ? amp[kp] * r->fac : NAN;
    if (fr) {
        json_object_set_new(fr, "peak_Hz", isnan(fpk) ? json_null() : json_real(fpk));
        json_object_set_new(fr, "peak_amp", isnan(apk) ? json_null() : json_real(apk));
        json_object_set_new(fr, o->full ? "dc_x" : "dc", json_real(dc[0] * r->fac));
        if (o->full)
            json_object_set_new(fr, "dc_y", json_real(dc[1] * r->fac));
        return;
    }
    if (isnan(fpk))
        fprintf(f, " %9s %11s", "-", "-");
    else
        fprintf(f, " %9.3f %11.4f", fpk, apk);
    fprintf(f, " %11.4f", dc[0] * r->fac);
    if (o->full)
        fprintf(f, " %11.4f", dc[1] * r->fac);
    fputc('\n', f);
}

/* One frame at time t, speed sw, mean dc (x, y; SI): a table line or a JSON object
 * appended to frames, and its bins to the CSV (csv may be NULL). */
static void report_frame(FILE *f, const spec_opts *o, const spec_run *r, const double *amp,
                         double t, double sw, const double dc[2], json_t *frames, FILE *csv)
{
    json_t *fr = NULL, *ol = NULL;
    if (o->json) {
        fr = json_pack("{s:f, s:o}", "t_s", t, "speed_rad_per_s",
                       isnan(sw) ? json_null() : json_real(sw));
        ol = json_array();
    } else {
        fprintf(f, "%10.4f %10.3f %8.1f", t, sw, sw * RPM);
    }
    for (size_t k = 0; k < o->norders; k++)
        report_order(f, o, r, amp, o->orders[k], (double)o->orders[k] * sw / (2 * M_PI), ol);
    report_peak_dc(f, o, r, amp, dc, fr);
    if (o->json) {
        json_object_set_new(fr, "orders", ol);
        json_array_append_new(frames, fr);
    }
    for (size_t k = 0; csv && k < r->nbin; k++) {
        double fk = r->f0 + (double)k * r->df;
        if (fabs(fk) <= r->fmax)
            fprintf(csv, "%.6f,%.6g,%.6g,%.6g\n", t, sw, fk, amp[k] * r->fac);
    }
}

/* The channel (or the station's two), their calibrations and the display unit. */
static int find_channels(const rig *rg, const acq_info *in, const spec_opts *o, spec_run *r,
                         amb_diag *d)
{
    const char *xn = o->chan, *yn = NULL;
    if (o->full) {
        const acq_map *m = &rg->map;
        size_t s = 0;
        while (s < m->nstation && strcmp(m->station[s].name, o->full) != 0 &&
               strcmp(m->station[s].xchan, o->full) != 0 && strcmp(m->station[s].ychan, o->full) != 0)
            s++;
        if (s == m->nstation)
            return amb_diag_set(d, 0, 0, "--full '%s': no sensor station or station channel "
                                "of that name in the rig", o->full);
        xn = m->station[s].xchan;
        yn = m->station[s].ychan;
        snprintf(r->chan, sizeof r->chan, "%s (%s + i %s)", m->station[s].name, xn, yn);
    } else {
        snprintf(r->chan, sizeof r->chan, "%s", xn);
    }
    if ((r->ci = acq_info_channel(in, xn)) < 0 || (yn && (r->cy = acq_info_channel(in, yn)) < 0))
        return amb_diag_set(d, 0, 0, "no channel '%s'; expected one of the log's columns",
                            r->ci < 0 ? xn : yn);
    r->unit = sig_unit(sig_speed_channel_cal(&rg->map, xn, in->chan[r->ci].quantity, &r->cal),
                       &r->fac);
    if (yn)
        sig_speed_channel_cal(&rg->map, yn, in->chan[r->cy].quantity, &r->caly);
    return AMB_OK;
}

static void speed_note(const rig *rg, const sig_speed *spd, spec_run *r)
{
    if (sig_speed_source(spd) == SIG_SPEED_CHANNEL)
        snprintf(r->speednote, sizeof r->speednote, "speed channel '%s', mean over each frame",
                 rg->map.speedchan);
    else if (sig_speed_source(spd) == SIG_SPEED_KEY)
        snprintf(r->speednote, sizeof r->speednote, "keyphasor '%s': 2 pi over the last "
                 "complete revolution, mean over each frame", rg->map.keychan);
    else
        snprintf(r->speednote, sizeof r->speednote, "none (no speed channel or keyphasor in "
                 "the log)");
}

/* The --json document (takes frames). */
static int print_json(FILE *f, const spec_opts *o, const spec_run *r, json_t *frames)
{
    json_t *j = json_pack("{s:s, s:s, s:s, s:f, s:s, s:s, s:I, s:f, s:I, s:s, s:f, s:f, s:I, "
                          "s:s, s:o}",
                          "log", r->logp, "spectrum", o->full ? "full" : "channel", "channel",
                          r->chan, "fs_Hz", r->in->fs_hz, "unit", r->unit, "window",
                          spectrum_window_name(o->sp.window), "nfft", (json_int_t)o->sp.nfft,
                          "overlap", o->sp.overlap, "pad", (json_int_t)(o->sp.pad ? o->sp.pad : 1),
                          "speed", r->speednote, "df_Hz", r->df, "f0_Hz", r->f0, "bins",
                          (json_int_t)r->nbin, "csv", o->csv ? o->csv : "", "frames", frames);
    int rc = sig_json_print(f, j);
    json_decref(j);
    return rc;
}

/* The log block by block into the spectra; each frame reported. x: 2 cap samples. */
static int run_log(acq_source *s, sig_speed *spd, spectrum *sp, const spec_opts *o,
                   const spec_run *r, double *amp, json_t *frames, FILE *csv, FILE *f,
                   size_t *nframe, amb_diag *d)
{
    acq_block b;
    acq_block_init(&b);
    double *x = NULL;
    size_t cap = 0;
    int rc, rrc;
    while ((rrc = acq_source_next(s, &b, d)) == AMB_OK) {
        const size_t n = b.nsamp;
        if (n > cap) {
            double *nx = realloc(x, 2 * n * sizeof *x);
            rc = AMB_ENOMEM;
            if (!nx)
                goto done;
            x = nx;
            cap = n;
        }
        memcpy(x, b.x + (size_t)r->ci * b.stride, n * sizeof *x);
        acq_calib_apply(&r->cal, x, n);
        if (o->full) {
            memcpy(x + n, b.x + (size_t)r->cy * b.stride, n * sizeof *x);
            acq_calib_apply(&r->caly, x + n, n);
        }
        const double *wp = NULL;
        amb_diag_init(d, r->logp);
        if ((rc = sig_speed_block(spd, &b, &wp, d)) != AMB_OK ||
            (rc = spectrum_feed_xy(sp, x, o->full ? x + n : NULL, wp, n, b.first, b.t0)) != AMB_OK)
            goto done;
        double t, sw, dc[2];
        for (; spectrum_next(sp, amp, &t, &sw) == AMB_OK; (*nframe)++) {
            spectrum_mean(sp, &dc[0], &dc[1]);
            report_frame(f, o, r, amp, t, sw, dc, frames, csv);
        }
    }
    rc = rrc == AMB_EOF ? AMB_OK : rrc;
done:
    free(x);
    acq_block_release(&b);
    return rc;
}

int cmd_spectrum(int argc, char **argv, const amb_env *env)
{
    spec_opts o;
    memset(&o, 0, sizeof o);
    o.sp = (spectrum_params){ 4096, 0.5, SPECTRUM_HANN, 0, 1, 0 };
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
    double *amp = NULL;
    json_t *frames = NULL;
    sig_out out = { 0 };
    spec_run r;
    memset(&r, 0, sizeof r);
    r.logp = logp;
    if ((rc = rig_load(rigp, &rg, &d)) != AMB_OK || (rc = rig_open_log(rg, logp, &s, NULL, &d)) != AMB_OK)
        goto fail;
    const acq_info *in = r.in = acq_source_info(s);
    amb_diag_init(&d, logp);
    if ((rc = find_channels(rg, in, &o, &r, &d)) != AMB_OK ||
        (rc = sig_speed_create(&rg->map, in, &spd)) != AMB_OK)
        goto fail;
    speed_note(rg, spd, &r);
    if ((rc = spectrum_create(&o.sp, in->fs_hz, &sp)) != AMB_OK) {
        amb_diag_set(&d, 0, 0, "spectrum parameters do not suit the log (fs %g Hz)",
                     in->fs_hz);
        goto fail;
    }
    r.nbin = spectrum_nbin(sp);
    r.df = spectrum_df(sp);
    r.f0 = spectrum_f0(sp);
    r.lobe = spectrum_lobe_hz(sp);
    r.fmax = o.fmax > 0 ? o.fmax : INFINITY;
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
    size_t nframe = 0;
    if ((rc = run_log(s, spd, sp, &o, &r, amp, frames, out.f, f, &nframe, &d)) != AMB_OK)
        goto fail;
    if (o.json) {
        if (print_json(f, &o, &r, frames) != 0)
            status = EXIT_INTERNAL;
        frames = NULL;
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
    free(amp);
    sig_speed_free(spd);
    spectrum_free(sp);
    acq_source_close(s);
    rig_free(rg);
    return status;
}
