/* plot_cmd_waterfall.c - 'ambkit plot waterfall': spectra of one channel against speed or time,
 * the log streamed twice in bounded memory (plot_cmd.h). */
#include <complex.h>
#include <errno.h>
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "acq_calib.h"
#include "plot_cli.h"
#include "plot_cmd.h"
#include "plot_units.h"
#include "plot_waterfall.h"
#include "rig.h"
#include "rig_channels.h"
#include "sig_speed.h"
#include "spectrum.h"
#include "qty.h"

#define RPM PLOT_RPM_PER_RAD_S

/* One pass over the log: the channel's samples (calibrated) and speeds, block by block.
 * With sp == NULL only the speed and time ranges are gathered. */
typedef struct wf_pass {
    int ci;                     /* the channel */
    acq_poly cal;
    double fs;
    double smin, smax, t0, t1;
} wf_pass;

static int wf_run(const char *logp, const rig *rg, wf_pass *p, spectrum *sp, plot_waterfall *w,
                  double *amp, amb_diag *d)
{
    acq_source *s = NULL;
    acq_block b;
    sig_speed *spd = NULL;
    double *x = NULL;
    size_t cap = 0;
    int rc;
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
            double *nx = realloc(x, n * sizeof *x);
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
        if ((rc = spectrum_feed(sp, x, wp, n, b.first, b.t0)) != AMB_OK)
            goto done;
        double t, fsw;
        while (spectrum_next(sp, amp, &t, &fsw) == AMB_OK)
            if ((rc = plot_waterfall_add(w, t, fsw, amp, spectrum_nbin(sp), spectrum_df(sp))) != AMB_OK)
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

/* The options of plot waterfall. */
typedef struct wf_args {
    spectrum_params spp;      /* nfft 0: chosen from the log */
    plot_waterfall_spec ws;
    const char *chname, *ops[2];
    int against;              /* PLOT_WF_SPEED, PLOT_WF_TIME, -1: chosen from the log */
    double fmax;              /* Hz, 0: chosen from the log */
} wf_args;

/* -1 if fine, else the exit status (printed). */
static int parse(int argc, char **argv, const amb_env *env, plot_cli *c, wf_args *a)
{
    static const struct option kopts[] = {
        { "channels", required_argument, NULL, 'c' },
        { "channel", required_argument, NULL, 'c' },  /* deprecated spelling */
        { "nfft", required_argument, NULL, 'n' },
        { "overlap", required_argument, NULL, 'v' }, { "window", required_argument, NULL, 'W' },
        { "fmax", required_argument, NULL, 'f' },    { "linear", no_argument, NULL, 'L' },
        { "db-range", required_argument, NULL, 'd' }, { "cascade", no_argument, NULL, 'C' },
        { "against", required_argument, NULL, 'a' }, { "orders", required_argument, NULL, 'O' },
        { "lines", required_argument, NULL, 'N' }, { "pad", required_argument, NULL, 'P' },
    };
    const char *cmd = "plot waterfall";
    enum { NK = sizeof kopts / sizeof kopts[0] };
    struct option t[NK + PLOT_CLI_NCOMMON + 1];
    plot_cli_opt_table(t, kopts, NK);
    plot_cli_init(c, "waterfall");
    a->spp = (spectrum_params){ 0, 0.75, SPECTRUM_HANN, 0, 4 };   /* nfft 0: chosen from the log;
                                                                pad 4: the ridge's scalloping
                                                                at most 0.09 dB */
    plot_waterfall_spec_init(&a->ws);
    a->chname = NULL;
    int o, status = -1;
    a->against = -1;
    a->fmax = 0;
    char *e, err[256], qerr[256];
    while ((o = plot_cli_next(c, argc, argv, t, env, &status)) != -1) {
        if (o == PLOT_CLI_FAIL)
            return status;
        switch (o) {
        case 'c': a->chname = optarg; break;
        case 'n': {
            long v = strtol(optarg, &e, 10);
            if (*e || v < 16 || v > (1L << 22) || (v & (v - 1)))
                return amb_env_usage(env, cmd, "--nfft '%s': expected a power of two, 16 to "
                                     "4194304", optarg);
            a->spp.nfft = (size_t)v;
            break;
        }
        case 'v':
            if (qty_read(optarg, "", QTY_BARE, &a->spp.overlap, qerr, sizeof qerr) != 0 ||
                !(a->spp.overlap >= 0 && a->spp.overlap <= 0.95))
                return amb_env_usage(env, cmd, "--overlap '%s': expected 0 to 0.95", optarg);
            break;
        case 'W':
            if (spectrum_window_parse(optarg, &a->spp.window) != AMB_OK)
                return amb_env_usage(env, cmd, "--window '%s': expected rect, hann, hamming, "
                                     "blackman-harris or flattop", optarg);
            break;
        case 'f':
            if (qty_read(optarg, "Hz", QTY_BARE, &a->fmax, qerr, sizeof qerr) != 0 ||
                !(a->fmax > 0))
                return amb_env_usage(env, cmd, "--fmax '%s': expected a frequency > 0 in Hz", optarg);
            break;
        case 'L': a->ws.db = 0; break;
        case 'd':
            if (qty_read(optarg, "", QTY_BARE, &a->ws.db_range, qerr, sizeof qerr) != 0 ||
                !(a->ws.db_range >= 5 && a->ws.db_range <= 300))
                return amb_env_usage(env, cmd, "--db-range '%s': expected 5 to 300 dB", optarg);
            break;
        case 'C': a->ws.style = PLOT_WF_CASCADE; break;
        case 'a':
            if (!strcmp(optarg, "speed")) a->against = PLOT_WF_SPEED;
            else if (!strcmp(optarg, "time")) a->against = PLOT_WF_TIME;
            else
                return amb_env_usage(env, cmd, "--against '%s': expected speed or time", optarg);
            break;
        case 'O': {
            size_t ord[PLOT_WF_MAX_ORDERS], no = 0;
            if (sig_parse_orders(optarg, ord, &no, PLOT_WF_MAX_ORDERS, 64, err, sizeof err) != 0)
                return amb_env_usage(env, cmd, "--orders: %s", err);
            a->ws.norder = no;
            for (size_t k = 0; k < no; k++)
                a->ws.order[k] = (double)ord[k];
            break;
        }
        case 'P': {
            long v = strtol(optarg, &e, 10);
            if (*e || v < 1 || v > 16 || (v & (v - 1)))
                return amb_env_usage(env, cmd, "--pad '%s': expected 1, 2, 4, 8 or 16", optarg);
            a->spp.pad = (unsigned)v;
            break;
        }
        case 'N': {
            long v = strtol(optarg, &e, 10);
            if (*e || v < 2 || v > 1000)
                return amb_env_usage(env, cmd, "--lines '%s': expected 2 to 1000", optarg);
            a->ws.cascade_lines = (size_t)v;
            break;
        }
        default:
            return amb_env_usage(env, cmd, "unknown option '%s'", argv[optind - 1]);
        }
    }
    if ((status = plot_cli_operands(argc, argv, 2, a->ops, cmd, "RIG LOG", env)) >= 0)
        return status;
    if (!a->chname)
        return amb_env_usage(env, cmd, "--channel NAME is required");
    return -1;
}

int plot_cmd_waterfall(int argc, char **argv, const amb_env *env)
{
    plot_cli c;
    wf_args a;
    int status = parse(argc, argv, env, &c, &a);
    if (status >= 0)
        return status;
    spectrum_params spp = a.spp;
    plot_waterfall_spec ws = a.ws;
    const char *chname = a.chname, *const *ops = a.ops;
    int against = a.against;
    double fmax = a.fmax;
    if ((status = plot_cli_outputs_check(&c, env)) >= 0)
        return status;
    rig *rg = NULL;
    acq_source *s = NULL;
    spectrum *sp = NULL;
    plot_waterfall *w = NULL;
    double *amp = NULL;
    amb_diag d;
    int rc;
    amb_diag_init(&d, NULL);
    if ((rc = rig_load(ops[0], &rg, &d)) != AMB_OK || (rc = rig_open_log(rg, ops[1], &s, NULL, &d)) != AMB_OK) {
        status = amb_env_fail(env, rc, &d);
        goto done;
    }
    const acq_info *in = acq_source_info(s);
    wf_pass p = { -1, { 0, { 0 } }, in->fs_hz, 0, 0, 0, 0 };
    amb_diag_init(&d, ops[1]);
    if ((p.ci = acq_info_channel(in, chname)) < 0) {
        amb_diag_set(&d, 0, 0, "no channel '%s'; expected one of the log's columns", chname);
        status = amb_env_fail(env, AMB_EINPUT, &d);
        goto done;
    }
    acq_quantity q = sig_speed_channel_cal(&rg->map, chname, in->chan[p.ci].quantity, &p.cal);
    double fac;
    const char *unit = sig_unit(q, &fac);
    const double fs = in->fs_hz;
    char format[16];
    snprintf(format, sizeof format, "%s", in->format ? in->format : "?");
    s = acq_source_close(s);   /* each pass opens the log again */
    in = NULL;
    /* pass 1: the speed and time ranges */
    if ((rc = wf_run(ops[1], rg, &p, NULL, NULL, NULL, &d)) != AMB_OK) {
        status = amb_env_fail(env, rc, &d);
        goto done;
    }
    int have_speed = p.smax >= p.smin && p.smax > 0;
    if (against < 0)
        against = have_speed && (p.smax - p.smin) > 0.02 * p.smax ? PLOT_WF_SPEED : PLOT_WF_TIME;
    if (against == PLOT_WF_SPEED && !have_speed) {
        amb_diag_set(&d, 0, 0, "no speed in the log (neither the rig's speed channel nor its "
                     "keyphasor); use --against time");
        status = amb_env_fail(env, AMB_EINPUT, &d);
        goto done;
    }
    if (spp.nfft == 0) {
        /* enough frames for a smooth picture: about 40 frame lengths in the log, a power
         * of two from 256 to 4096 samples */
        double nsamp = (p.t1 - p.t0) * fs;
        spp.nfft = 4096;
        while (spp.nfft > 256 && (double)spp.nfft * 40 > nsamp)
            spp.nfft /= 2;
    }
    if ((rc = spectrum_create(&spp, fs, &sp)) != AMB_OK) {
        amb_diag_set(&d, 0, 0, "spectrum parameters do not suit the log (fs %g Hz)", fs);
        status = amb_env_fail(env, rc, &d);
        goto done;
    }
    if (fmax <= 0)
        fmax = have_speed ? 5 * p.smax / (2 * M_PI) : fs / 2;
    fmax = fmin(fmax, fs / 2);
    ws.channel = chname;
    ws.xaxis = (plot_wf_x)against;
    ws.xmin = against == PLOT_WF_SPEED ? p.smin : p.t0;
    ws.xmax = against == PLOT_WF_SPEED ? p.smax : p.t1;
    ws.fmax = fmax;
    ws.amp_scale = fac;
    ws.amp_unit = q == ACQ_Q_LENGTH ? "\u00b5m" : unit;
    ws.db_ref = 1.0 / fac;   /* 0 dB at one display unit (1 um for displacements) */
    int wc = plot_waterfall_create(&ws, &c.po, &w);
    if (wc < 0) {
        status = plot_cli_outputs_finish(&c, wc, env);
        goto done;
    }
    if (!(amp = malloc(spectrum_nbin(sp) * sizeof *amp))) {
        status = amb_env_fail(env, AMB_ENOMEM, NULL);
        goto done;
    }
    /* pass 2: spectra folded into the picture one by one */
    if ((rc = wf_run(ops[1], rg, &p, sp, w, amp, &d)) != AMB_OK) {
        status = amb_env_fail(env, rc, &d);
        goto done;
    }
    rc = plot_waterfall_finish(w, c.tmp_png, c.csv ? c.tmp_csv : NULL);
    if ((status = plot_cli_outputs_finish(&c, rc < 0 ? rc : wc, env)) >= 0)
        goto done;
    size_t added, dropped;
    plot_waterfall_counts(w, &added, &dropped);
    plot_cli_text tx = { 0 };
    plot_cli_printf(&tx, "log       %s (%s, %.9g Hz), channel %s in %s\n", ops[1], format, fs,
            chname, unit);
    plot_cli_printf(&tx, "spectra   %zu drawn, %zu dropped (no speed); %zu samples per frame (%s "
            "window, overlap %.2f, zero padding x%u), %.6g Hz per bin\n", added, dropped, spp.nfft,
            spectrum_window_name(spp.window), spp.overlap, spp.pad, spectrum_df(sp));
    plot_cli_printf(&tx, "axes      %s %.6g to %.6g %s, frequency 0 to %.6g Hz, amplitude %s\n",
            against == PLOT_WF_SPEED ? "speed" : "time",
            against == PLOT_WF_SPEED ? ws.xmin * RPM : ws.xmin,
            against == PLOT_WF_SPEED ? ws.xmax * RPM : ws.xmax,
            against == PLOT_WF_SPEED ? "rpm" : "s", fmax, ws.db ? "dB re 1 display unit" : "linear");
    plot_cli_printf(&tx, "memory    %zu bytes for the picture's accumulators, whatever the log's length\n",
            plot_waterfall_bytes(w));
    status = plot_cli_report(&c, wc, json_pack("{s:s, s:i, s:i, s:s, s:f, s:f, s:f, s:f, s:s, s:i}",
                                      "channel", chname, "spectra", (int)added, "dropped", (int)dropped,
                                      "against", against == PLOT_WF_SPEED ? "speed" : "time",
                                      against == PLOT_WF_SPEED ? "x_min_rpm" : "x_min_s",
                                      against == PLOT_WF_SPEED ? ws.xmin * RPM : ws.xmin,
                                      against == PLOT_WF_SPEED ? "x_max_rpm" : "x_max_s",
                                      against == PLOT_WF_SPEED ? ws.xmax * RPM : ws.xmax,
                                      "fmax_Hz", fmax, "df_Hz", spectrum_df(sp),
                                      "style", ws.style == PLOT_WF_CASCADE ? "cascade" : "map",
                                      "accumulator_bytes", (int)plot_waterfall_bytes(w)),
                    tx.s, env);
    free(tx.s);
done:
    free(amp);
    plot_waterfall_free(w);
    spectrum_free(sp);
    acq_source_close(s);
    rig_free(rg);
    return status;
}
