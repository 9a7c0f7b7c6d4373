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
#include "plot_spec_pass.h"
#include "plot_fullspec.h"
#include "plot_units.h"
#include "plot_waterfall.h"
#include "rig.h"
#include "rig_channels.h"
#include "sig_speed.h"
#include "spectrum.h"
#include "qty.h"

#define RPM PLOT_RPM_PER_RAD_S

static int wf_frame(void *ctx, double t, double speed, const double *amp, size_t nbin, double df)
{
    return plot_waterfall_add(ctx, t, speed, amp, nbin, df);
}

/* The options of plot waterfall. */
typedef struct wf_args {
    spectrum_params spp;      /* nfft 0: chosen from the log */
    plot_waterfall_spec ws;
    const char *chname, *ops[2];
    int against;              /* PLOT_WF_SPEED, PLOT_WF_TIME, -1: chosen from the log */
    double fmax;              /* Hz, 0: chosen from the log */
    int full;                 /* plot fullspectrum: --channels names a station */
    int map;                  /* fullspectrum --map: the colour map */
    double speed;             /* fullspectrum: rad/s of the frame shown; NaN: the strongest */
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
        { "speed", required_argument, NULL, 's' }, { "map", no_argument, NULL, 'M' },
    };
    const char *cmd = a->full ? "plot fullspectrum" : "plot waterfall";
    enum { NK = sizeof kopts / sizeof kopts[0] };
    struct option t[NK + PLOT_CLI_NCOMMON + 1];
    plot_cli_opt_table(t, kopts, NK);
    plot_cli_init(c, a->full ? "fullspectrum" : "waterfall");
    a->spp = (spectrum_params){ 0, 0.75, SPECTRUM_HANN, 0, 4, 0 };   /* nfft 0: chosen from the log;
                                                                pad 4: the ridge's scalloping
                                                                at most 0.09 dB */
    plot_waterfall_spec_init(&a->ws);
    a->ws.db = !a->full;      /* whirl radii read best linear */
    a->chname = NULL;
    a->speed = NAN;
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
        case 'M': a->map = 1; break;
        case 's':
            if (qty_read(optarg, "rad/s", QTY_BARE, &a->speed, qerr, sizeof qerr) != 0 ||
                !(a->speed > 0))
                return amb_env_usage(env, cmd, "--speed '%s': %s", optarg,
                                     a->speed > 0 ? qerr : "expected a speed > 0");
            break;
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
        return amb_env_usage(env, cmd, a->full ? "--channels STATION is required" :
                             "--channel NAME is required");
    if (!a->full && (a->map || !isnan(a->speed)))
        return amb_env_usage(env, cmd, "--map and --speed are plot fullspectrum's");
    if (a->full && a->map)
        a->ws.style = PLOT_WF_MAP;
    else if (a->full && a->ws.style != PLOT_WF_CASCADE && a->against >= 0)
        return amb_env_usage(env, cmd, "--against is for --cascade and --map");
    return -1;
}

/* What both pictures need: the parsed options, the log's channel(s), the spectrum. */
typedef struct wf_job {
    plot_cli c;
    wf_args a;
    rig *rg;
    spectrum *sp;
    plot_spec_pass p;
    acq_quantity q;
    const char *unit;          /* display unit */
    double fac;                /* display units per SI unit */
    char format[16];
    char chan[3 * ACQ_NAME_MAX + 48];   /* "xA", or "A (xA + i yA)" */
    char station[32];
    int against;
    double fmax;               /* Hz */
} wf_job;

/* The channel of --channels, or the station's x and y (fullspectrum). */
static int find_channels(wf_job *j, const acq_info *in, amb_diag *d)
{
    const acq_map *m = &j->rg->map;
    const char *xn = j->a.chname, *yn = NULL;
    if (j->a.full) {
        size_t s = 0;
        while (s < m->nstation && strcmp(m->station[s].name, xn) != 0 &&
               strcmp(m->station[s].xchan, xn) != 0 && strcmp(m->station[s].ychan, xn) != 0)
            s++;
        if (s == m->nstation)
            return amb_diag_set(d, 0, 0, "--channels '%s': no sensor station or station "
                                "channel of that name in the rig", xn);
        xn = m->station[s].xchan;
        yn = m->station[s].ychan;
        snprintf(j->station, sizeof j->station, "%s", m->station[s].name);
        snprintf(j->chan, sizeof j->chan, "%s (%s + i %s)", j->station, xn, yn);
    } else {
        snprintf(j->chan, sizeof j->chan, "%s", xn);
    }
    if ((j->p.ci = acq_info_channel(in, xn)) < 0 || (yn && (j->p.cy = acq_info_channel(in, yn)) < 0))
        return amb_diag_set(d, 0, 0, "no channel '%s'; expected one of the log's columns",
                            j->p.ci < 0 ? xn : yn);
    j->q = sig_speed_channel_cal(m, xn, in->chan[j->p.ci].quantity, &j->p.cal);
    if (yn)
        sig_speed_channel_cal(m, yn, in->chan[j->p.cy].quantity, &j->p.caly);
    j->unit = sig_unit(j->q, &j->fac);
    return AMB_OK;
}

/* Rig, channels, the first pass (ranges), the spectrum. -1, or the exit status. */
static int setup(wf_job *j, const amb_env *env, amb_diag *d)
{
    acq_source *s = NULL;
    int rc;
    amb_diag_init(d, NULL);
    if ((rc = rig_load(j->a.ops[0], &j->rg, d)) != AMB_OK ||
        (rc = rig_open_log(j->rg, j->a.ops[1], &s, NULL, d)) != AMB_OK)
        return amb_env_fail(env, rc, d);
    const acq_info *in = acq_source_info(s);
    j->p = (plot_spec_pass){ -1, -1, { 0, { 0 } }, { 0, { 0 } }, in->fs_hz, 0, 0, 0, 0 };
    const double fs = in->fs_hz;
    snprintf(j->format, sizeof j->format, "%s", in->format ? in->format : "?");
    amb_diag_init(d, j->a.ops[1]);
    rc = find_channels(j, in, d);
    acq_source_close(s);   /* each pass opens the log again */
    if (rc != AMB_OK)
        return amb_env_fail(env, rc, d);
    /* pass 1: the speed and time ranges */
    if ((rc = plot_spec_pass_run(j->a.ops[1], j->rg, &j->p, NULL, NULL, NULL, NULL, d)) != AMB_OK)
        return amb_env_fail(env, rc, d);
    const plot_spec_pass *p = &j->p;
    int have_speed = p->smax >= p->smin && p->smax > 0;
    j->against = j->a.against;
    if (j->against < 0)
        j->against = have_speed && (p->smax - p->smin) > 0.02 * p->smax ? PLOT_WF_SPEED : PLOT_WF_TIME;
    if (j->against == PLOT_WF_SPEED && !have_speed) {
        amb_diag_set(d, 0, 0, "no speed in the log (neither the rig's speed channel nor its "
                     "keyphasor); use --against time");
        return amb_env_fail(env, AMB_EINPUT, d);
    }
    if (!isnan(j->a.speed) && !(have_speed && j->a.speed >= 0.95 * p->smin &&
                                j->a.speed <= 1.05 * p->smax)) {
        amb_diag_set(d, 0, 0, "--speed %.6g rad/s (%.0f rpm): the log holds %s", j->a.speed,
                     j->a.speed * RPM, have_speed ? "other speeds" : "no speed");
        return amb_env_fail(env, AMB_EINPUT, d);
    }
    spectrum_params spp = j->a.spp;
    spp.full = j->a.full;
    if (spp.nfft == 0) {
        /* enough frames for a smooth picture: about 40 frame lengths in the log, a power
         * of two from 256 to 4096 samples */
        double nsamp = (p->t1 - p->t0) * fs;
        spp.nfft = 4096;
        while (spp.nfft > 256 && (double)spp.nfft * 40 > nsamp)
            spp.nfft /= 2;
    }
    j->fmax = j->a.fmax > 0 ? j->a.fmax : have_speed ? 5 * p->smax / (2 * M_PI) : fs / 2;
    j->fmax = fmin(j->fmax, fs / 2);
    j->a.spp = spp;
    /* only the bins the picture shows are computed (their values as with all bins) */
    spp.fmax_hz = j->fmax;
    if ((rc = spectrum_create(&spp, fs, &j->sp)) != AMB_OK) {
        amb_diag_set(d, 0, 0, "spectrum parameters do not suit the log (fs %g Hz)", fs);
        return amb_env_fail(env, rc, d);
    }
    return -1;
}

/* The lines both pictures print first. */
static void print_log_lines(const wf_job *j, plot_cli_text *tx)
{
    plot_cli_printf(tx, "log       %s (%s, %.9g Hz), %s %s in %s\n", j->a.ops[1], j->format,
                    j->p.fs, j->a.full ? "station" : "channel", j->chan, j->unit);
    if (j->a.full)
        plot_cli_printf(tx, "full      spectrum of x + i y: positive frequencies forward whirl "
                        "(rotation from +x toward +y), negative backward; amplitude = the "
                        "whirl circle's radius\n");
}

/* The waterfall, its cascade, or (fullspectrum) the cascade and map of full spectra. */
static int waterfall(wf_job *j, const amb_env *env, amb_diag *d)
{
    plot_waterfall_spec ws = j->a.ws;
    plot_waterfall *w = NULL;
    double *amp = NULL;
    int status = -1, rc, against = j->against;
    ws.channel = j->a.full ? j->chan : j->a.chname;
    ws.xaxis = (plot_wf_x)against;
    ws.xmin = against == PLOT_WF_SPEED ? j->p.smin : j->p.t0;
    ws.xmax = against == PLOT_WF_SPEED ? j->p.smax : j->p.t1;
    ws.fmax = j->fmax;
    ws.fmin = j->a.full ? -j->fmax : 0;
    ws.speed_max = isfinite(j->p.smax) && j->p.smax > 0 ? j->p.smax : 0;
    ws.f0 = spectrum_f0(j->sp);
    ws.title_kind = !j->a.full ? NULL : ws.style == PLOT_WF_CASCADE ? "Full-spectrum cascade" :
                    "Full-spectrum waterfall";
    ws.amp_scale = j->fac;
    ws.amp_unit = j->q == ACQ_Q_LENGTH ? "\u00b5m" : j->unit;
    ws.db_ref = 1.0 / j->fac;   /* 0 dB at one display unit (1 um for displacements) */
    int wc = plot_waterfall_create(&ws, &j->c.po, &w);
    if (wc < 0) {
        status = plot_cli_outputs_finish(&j->c, wc, env);
        goto done;
    }
    if (!(amp = malloc(spectrum_nbin(j->sp) * sizeof *amp))) {
        status = amb_env_fail(env, AMB_ENOMEM, NULL);
        goto done;
    }
    /* pass 2: spectra folded into the picture one by one */
    if ((rc = plot_spec_pass_run(j->a.ops[1], j->rg, &j->p, j->sp, wf_frame, w, amp, d)) != AMB_OK) {
        status = amb_env_fail(env, rc, d);
        goto done;
    }
    rc = plot_waterfall_finish(w, j->c.tmp_png, j->c.csv ? j->c.tmp_csv : NULL);
    if ((status = plot_cli_outputs_finish(&j->c, rc < 0 ? rc : wc, env)) >= 0)
        goto done;
    size_t added, dropped;
    plot_waterfall_counts(w, &added, &dropped);
    const spectrum_params *spp = &j->a.spp;
    plot_cli_text tx = { 0 };
    print_log_lines(j, &tx);
    plot_cli_printf(&tx, "spectra   %zu drawn, %zu dropped (no speed); %zu samples per frame (%s "
            "window, overlap %.2f, zero padding x%u), %.6g Hz per bin\n", added, dropped, spp->nfft,
            spectrum_window_name(spp->window), spp->overlap, spp->pad, spectrum_df(j->sp));
    plot_cli_printf(&tx, "axes      %s %.6g to %.6g %s, frequency %.6g to %.6g Hz, amplitude %s\n",
            against == PLOT_WF_SPEED ? "speed" : "time",
            against == PLOT_WF_SPEED ? ws.xmin * RPM : ws.xmin,
            against == PLOT_WF_SPEED ? ws.xmax * RPM : ws.xmax,
            against == PLOT_WF_SPEED ? "rpm" : "s", ws.fmin, j->fmax,
            ws.db ? "dB re 1 display unit" : "linear");
    plot_cli_printf(&tx, "memory    %zu bytes for the picture's accumulators, whatever the log's length\n",
            plot_waterfall_bytes(w));
    status = plot_cli_report(&j->c, wc, json_pack("{s:s, s:i, s:i, s:s, s:f, s:f, s:f, s:f, s:f, s:s, s:i}",
                                      "channel", j->chan, "spectra", (int)added, "dropped", (int)dropped,
                                      "against", against == PLOT_WF_SPEED ? "speed" : "time",
                                      against == PLOT_WF_SPEED ? "x_min_rpm" : "x_min_s",
                                      against == PLOT_WF_SPEED ? ws.xmin * RPM : ws.xmin,
                                      against == PLOT_WF_SPEED ? "x_max_rpm" : "x_max_s",
                                      against == PLOT_WF_SPEED ? ws.xmax * RPM : ws.xmax,
                                      "fmin_Hz", ws.fmin, "fmax_Hz", j->fmax, "df_Hz", spectrum_df(j->sp),
                                      "style", ws.style == PLOT_WF_CASCADE ? "cascade" : "map",
                                      "accumulator_bytes", (int)plot_waterfall_bytes(w)),
                    tx.s, env);
    free(tx.s);
done:
    free(amp);
    plot_waterfall_free(w);
    return status;
}

/* fullspectrum's one frame: the one nearest --speed, else the strongest. */
typedef struct frame_pick {
    double want;             /* rad/s, NaN: the strongest */
    double fmax, f0;         /* Hz */
    double lobe;             /* Hz, DC's main lobe: left out of the strongest */
    double *best;            /* nbin */
    double t, speed, score;  /* of the frame kept; score: lower is better */
    int have;
} frame_pick;

static int pick_frame(void *ctx, double t, double speed, const double *amp, size_t nbin, double df)
{
    frame_pick *k = ctx;
    double score = 0;
    if (!isnan(k->want)) {
        score = isfinite(speed) ? fabs(speed - k->want) : INFINITY;
    } else {
        /* the strongest bin outside DC's main lobe (a sensor offset's) */
        size_t kp = spectrum_peak_bin(amp, nbin, k->f0, df, k->lobe, k->fmax);
        score = kp < nbin ? -amp[kp] : 0;
    }
    if (!k->have || score < k->score) {
        memcpy(k->best, amp, nbin * sizeof *amp);
        k->t = t;
        k->speed = speed;
        k->score = score;
        k->have = 1;
    }
    return AMB_OK;
}

static int one_frame(wf_job *j, const amb_env *env, amb_diag *d)
{
    size_t nbin = spectrum_nbin(j->sp);
    double *amp = malloc(nbin * sizeof *amp), *best = malloc(nbin * sizeof *best);
    frame_pick k = { j->a.speed, j->fmax, spectrum_f0(j->sp), spectrum_lobe_hz(j->sp), best,
                     NAN, NAN, 0, 0 };
    int status = -1, rc;
    if (!amp || !best) {
        status = amb_env_fail(env, AMB_ENOMEM, NULL);
        goto done;
    }
    if ((rc = plot_spec_pass_run(j->a.ops[1], j->rg, &j->p, j->sp, pick_frame, &k, amp, d)) != AMB_OK) {
        status = amb_env_fail(env, rc, d);
        goto done;
    }
    if (!k.have) {
        amb_diag_set(d, 0, 0, "no frame: the log is shorter than %zu samples", j->a.spp.nfft);
        status = amb_env_fail(env, AMB_EINPUT, d);
        goto done;
    }
    plot_fullspec_data fd = { j->station, nbin, best, spectrum_f0(j->sp), spectrum_df(j->sp),
                              j->fmax, k.speed, k.t, j->a.ws.norder ? j->a.ws.norder : 2, { 1, 2 } };
    for (size_t i = 0; i < j->a.ws.norder; i++)
        fd.order[i] = j->a.ws.order[i];
    rc = plot_fullspec_write(&fd, &j->c.po, j->c.tmp_png, j->c.csv ? j->c.tmp_csv : NULL);
    if ((status = plot_cli_outputs_finish(&j->c, rc, env)) >= 0)
        goto done;
    plot_cli_text tx = { 0 };
    print_log_lines(j, &tx);
    plot_cli_printf(&tx, "frame     t = %.4f s, %.2f rad/s (%.0f rpm), %zu samples (%s window, "
                    "zero padding x%u), %.6g Hz per bin, %s\n", k.t, k.speed, k.speed * RPM,
                    j->a.spp.nfft, spectrum_window_name(j->a.spp.window), j->a.spp.pad,
                    spectrum_df(j->sp), isnan(j->a.speed) ? "the strongest" : "nearest --speed");
    json_t *ol = json_array();
    for (size_t i = 0; i < fd.norder && isfinite(k.speed); i++) {
        double fo = fd.order[i] * k.speed / (2 * M_PI);
        double fa = spectrum_full_amp_at(best, nbin, fd.df, fo) * j->fac;
        double ba = spectrum_full_amp_at(best, nbin, fd.df, -fo) * j->fac;
        plot_cli_printf(&tx, "%-9s %.3f Hz: forward %.4f um, backward %.4f um\n",
                        i == 0 ? "orders" : "", fo, fa, ba);
        json_array_append_new(ol, json_pack("{s:f, s:f, s:f, s:f}", "order", fd.order[i],
                                            "frequency_Hz", fo, "forward_um", fa,
                                            "backward_um", ba));
    }
    status = plot_cli_report(&j->c, AMB_OK, json_pack("{s:s, s:f, s:o, s:f, s:f, s:o}",
                                      "channel", j->chan, "t_s", k.t, "speed_rad_per_s",
                                      isfinite(k.speed) ? json_real(k.speed) : json_null(),
                                      "fmax_Hz", j->fmax, "df_Hz", fd.df, "orders", ol),
                             tx.s, env);
    free(tx.s);
done:
    free(amp);
    free(best);
    return status;
}

static int run(int argc, char **argv, const amb_env *env, int full)
{
    wf_job j;
    memset(&j, 0, sizeof j);
    j.a.full = full;
    int status = parse(argc, argv, env, &j.c, &j.a);
    if (status >= 0 || (status = plot_cli_outputs_check(&j.c, env)) >= 0)
        return status;
    amb_diag d;
    if ((status = setup(&j, env, &d)) < 0)
        status = full && j.a.ws.style != PLOT_WF_CASCADE && !j.a.map ? one_frame(&j, env, &d)
                                                                      : waterfall(&j, env, &d);
    spectrum_free(j.sp);
    rig_free(j.rg);
    return status;
}

int plot_cmd_waterfall(int argc, char **argv, const amb_env *env)
{
    return run(argc, argv, env, 0);
}

int plot_cmd_fullspectrum(int argc, char **argv, const amb_env *env)
{
    return run(argc, argv, env, 1);
}
