/* cmd_sync.c - `ambkit sync RIG LOG`: the synchronous (1X, nX) vectors of a log as an
 * amplitude-phase-time (APHT) table. */
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_logargs.h"
#include "qty.h"
#include "commands.h"
#include "iso_zones.h"
#include "sig_cli.h"
#include "synvec_orbit.h"

const char cmd_sync_help[] =
    "usage: ambkit sync RIG LOG [--revs N] [--orders LIST] [--channels LIST] [--points N]\n"
    "                   [--slow-roll SPEED] [--no-key] [--max-speed SPEED] [--lag]\n"
    "                   [--orbit] [--despike on|off|SIGMA] [--csv FILE [--force]] [--json]\n"
    "\n"
    "Synchronous vectors of the rig log LOG (.csv, .mat or .amb) read with the rig\n"
    "description RIG (.yaml): an amplitude-phase-time (APHT) table with, for every N\n"
    "revolutions, the time (s, middle of the span), the mean speed (rad/s and rpm) and,\n"
    "for each channel and order, the amplitude (um zero-to-peak for displacements) and\n"
    "the phase (deg). Convention (docs/signals.md): x(t) ~ Re{X e^{i n theta(t)}}, theta\n"
    "= 0 at each keyphasor rising edge and growing with rotation; the phase is a LEAD\n"
    "(arg X) unless --lag. Each revolution, key edge to key edge, is resampled to\n"
    "--points points in angle with a speed-tracking anti-alias filter and transformed\n"
    "with an FFT; N consecutive revolutions are averaged coherently. Station channels\n"
    "are calibrated with the rig's polynomials first. Without a keyphasor the angle is\n"
    "the integral of the speed channel and the phase zero is arbitrary (the output says\n"
    "so). The log streams through in bounded memory.\n"
    "\n"
    "The key's edge times are smoothed by a local fit over up to 301 revolutions (an edge\n"
    "sampled at 5 kHz is known to +-half a sample; the fit, which keeps every edge inside\n"
    "its sample, brings the angle error well below that), and the 'key' line gives their\n"
    "timing scatter about the fit (us rms) and the angle's error the sampling leaves (us\n"
    "rms). At a whole number of samples per revolution the edges all sit at one place in\n"
    "their samples and the angle is known to a sample only: those revolutions are counted\n"
    "(log at another rate or run a little off that speed).\n"
    "Key faults are data: a spurious pulse or a double trigger is dropped, a missed\n"
    "pulse re-inserted from the fit, each listed with its time; only a log with no\n"
    "consistent key left is bad input (docs/signals.md).\n"
    "Glitches are data too: an isolated sample that no smooth signal explains (an A/D\n"
    "spike beyond 12 robust sigmas of the residual of a local cubic through its four\n"
    "neighbours) is replaced by that cubic before the extraction, and the 'glitches' line\n"
    "lists each with its time, channel and size; clean samples pass bit for bit. A spike\n"
    "below the threshold, or one wider than a sample, is not caught (docs/signals.md).\n"
    "\n"
    QTY_SPEED_HELP "\n"
    "options:\n"
    "  --revs N          revolutions averaged per vector (default 20, as thesis App. E)\n"
    "  --orders LIST     orders shown, e.g. 1,2 (default 1; at most points/4)\n"
    "  --channels LIST   log channels, e.g. xA,yA (default: x and y of every station)\n"
    "  --points N        points per revolution, a power of two >= 8 (default 64)\n"
    "  --slow-roll SPEED subtract the mean vector of the revolutions within 5% of SPEED\n"
    "                    (rad/s, or with a unit: 300rpm, 5Hz) from every vector\n"
    "  --no-key          ignore the keyphasor and integrate the speed channel\n"
    "  --max-speed SPEED a key edge closer than one revolution at SPEED to the last is\n"
    "                    an extra pulse (a fault; rad/s or 30000rpm; default: 8 samples\n"
    "                    per revolution)\n"
    "  --lag             print phases as lags (-arg X), labelled so\n"
    "  --despike on|off|SIGMA  replace isolated glitch samples (default on, 12 robust\n"
    "                    sigmas; a number sets the threshold); off: extract the samples\n"
    "                    as logged\n"
    "  --orbit           also, for each station with x and y, the orbit ellipse of each\n"
    "                    order: semi-axes (um), inclination of the major axis from +x\n"
    "                    (deg) and precession (forward: with the rotation); the JSON has\n"
    "                    them always, with the forward and backward circles\n"
    "  --csv FILE        also write the table as CSV (one row per vector set)\n"
    "  -f, --force       let --csv replace an existing FILE\n"
    "  --json            one JSON document instead of the table\n"
    "  -h, --help        this text\n"
    "\n"
    "examples:\n"
    "  ambkit sync samples/bath-rig.yaml samples/balance-ref-2400rpm.amb --orders 1,2\n"
    "  ambkit sync samples/bath-rig.yaml samples/runup-kp15900.amb --revs 10 --slow-roll 2000rpm --csv apht.csv\n"
    "  ambkit sync samples/heavy-rig.yaml samples/heavy-runup-kp11000.amb --despike off\n";

#define RPM (60.0 / (2.0 * M_PI))
#define DEG (180.0 / M_PI)
#define MAXORD 64

typedef struct sync_opts {
    synvec_pipe_params pp;
    size_t orders[MAXORD], norders;
    double slow_roll;          /* rad/s, 0: none */
    int lag, json, force, orbit;
    const char *csv;
    char *chbuf;
    const char **chan;
} sync_opts;

static double shown_phase(const sync_opts *o, double complex X)
{
    double p = carg(X) * DEG;
    return o->lag ? -p : p;
}

static void print_table(FILE *f, const sync_opts *o, const sig_run *r, const char *logp,
                        const char *srnote)
{
    const synvec_list *l = &r->l;
    fprintf(f, "log       %s (%s, %.9g Hz, %lld samples per channel)\n", logp, r->format,
            r->fs_hz, r->nsamp);
    fprintf(f, "rig       %s\n", r->rig->name);
    fprintf(f, "angle     %s\n", r->angle);
    fprintf(f, "vectors   %zu sets of %zu revolutions, %zu points per revolution; phase "
            "%s\n", l->n, o->pp.sv.nrev, o->pp.sv.npts,
            o->lag ? "LAG (-arg X), deg" : "lead (arg X), deg");
    fprintf(f, "revs      %lld used, %lld dropped, %lld in incomplete averages\n",
            r->st.sv.nrev_used, r->st.sv.nrev_dropped, r->st.sv.nrev_partial);
    key_faults_print(f, "", &r->kf);
    glitches_print(f, "", &r->gl);
    if (srnote[0])
        fprintf(f, "slow roll %s\n", srnote);
    if (l->zero_arbitrary)
        fprintf(f, "NOTE      no keyphasor: the phase zero is arbitrary (phases compare "
                "only within this run)\n");
    fprintf(f, "\n%10s %11s %9s", "time[s]", "speed", "speed");
    for (size_t c = 0; c < l->nchan; c++)
        for (size_t k = 0; k < o->norders; k++) {
            char h[96];
            snprintf(h, sizeof h, "%s %zuX", l->name[c], o->orders[k]);
            fprintf(f, " %21s", h);
        }
    fprintf(f, "\n%10s %11s %9s", "", "[rad/s]", "[rpm]");
    for (size_t c = 0; c < l->nchan; c++) {
        double fac;
        const char *u = sig_unit(r->qty[c], &fac);
        for (size_t k = 0; k < o->norders; k++) {
            char h[64];
            snprintf(h, sizeof h, "[%s]", u);
            fprintf(f, " %11s %9s", h, "[deg]");
        }
    }
    fputc('\n', f);
    for (size_t i = 0; i < l->n; i++) {
        const synvec_rev *v = &l->rev[i];
        fprintf(f, "%10.4f %11.3f %9.1f", v->t, v->speed, v->speed * RPM);
        for (size_t c = 0; c < l->nchan; c++) {
            double fac;
            sig_unit(r->qty[c], &fac);
            for (size_t k = 0; k < o->norders; k++) {
                double complex X = synvec_get(v, c, o->orders[k]);
                if (isnan(creal(X)))
                    fprintf(f, " %11s %9s", "-", "-");
                else
                    fprintf(f, " %11.4f %9.2f", cabs(X) * fac, shown_phase(o, X));
            }
        }
        fputc('\n', f);
    }
}

static int write_csv(FILE *f, const sync_opts *o, const sig_run *r)
{
    const synvec_list *l = &r->l;
    fprintf(f, "t[s],t_start[s],t_end[s],speed[rad/s],speed[rpm],revs");
    for (size_t c = 0; c < l->nchan; c++) {
        double fac;
        const char *u = sig_unit(r->qty[c], &fac);
        for (size_t k = 0; k < o->norders; k++)
            fprintf(f, ",%s_%zuX_amp[%s],%s_%zuX_%s[deg]", l->name[c], o->orders[k], u,
                    l->name[c], o->orders[k], o->lag ? "lag" : "phase");
    }
    fputc('\n', f);
    for (size_t i = 0; i < l->n; i++) {
        const synvec_rev *v = &l->rev[i];
        fprintf(f, "%.6f,%.6f,%.6f,%.6f,%.4f,%zu", v->t, v->t_start, v->t_end, v->speed,
                v->speed * RPM, v->nrev);
        for (size_t c = 0; c < l->nchan; c++) {
            double fac;
            sig_unit(r->qty[c], &fac);
            for (size_t k = 0; k < o->norders; k++) {
                double complex X = synvec_get(v, c, o->orders[k]);
                if (isnan(creal(X)))
                    fprintf(f, ",,");
                else
                    fprintf(f, ",%.6g,%.4f", cabs(X) * fac, shown_phase(o, X));
            }
        }
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}

static json_t *vec_json(const sync_opts *o, const sig_run *r, const double complex *X,
                        size_t norder)
{
    json_t *chans = json_object();
    for (size_t c = 0; c < r->l.nchan; c++) {
        double fac;
        const char *u = sig_unit(r->qty[c], &fac);
        json_t *arr = json_array();
        for (size_t k = 0; k < o->norders; k++) {
            double complex x = X[c * norder + o->orders[k] - 1];
            json_t *e = json_pack("{s:I}", "order", (json_int_t)o->orders[k]);
            if (isnan(creal(x))) {
                json_object_set_new(e, "amp", json_null());
            } else {
                json_object_set_new(e, "amp", json_real(cabs(x) * fac));
                json_object_set_new(e, "unit", json_string(u));
                json_object_set_new(e, "phase_lead_deg", json_real(carg(x) * DEG));
                json_object_set_new(e, "re_si", json_real(creal(x)));
                json_object_set_new(e, "im_si", json_real(cimag(x)));
            }
            json_array_append_new(arr, e);
        }
        json_object_set_new(chans, r->l.name[c], arr);
    }
    return chans;
}

/* The stations whose x and y are both among the channels: their indices in the list. */
static size_t station_pairs(const sig_run *r, size_t *xi, size_t *yi, const char **name)
{
    size_t n = 0;
    const acq_map *m = &r->rig->map;
    for (size_t s = 0; s < m->nstation; s++) {
        int cx = synvec_list_channel(&r->l, m->station[s].xchan);
        int cy = synvec_list_channel(&r->l, m->station[s].ychan);
        if (cx >= 0 && cy >= 0) {
            xi[n] = (size_t)cx;
            yi[n] = (size_t)cy;
            name[n++] = m->station[s].name;
        }
    }
    return n;
}

/* Semi-axes equal to 0.1%: the inclination means nothing. */
static int is_circle(const synvec_orbit *ob)
{
    return ob->major - ob->minor <= 1e-3 * ob->major;
}

static const char *precession(int dir)
{
    return dir > 0 ? "forward" : dir < 0 ? "backward" : "line";
}

static json_t *orbit_json(const sync_opts *o, const synvec_rev *v, size_t np,
                          const size_t *xi, const size_t *yi, const char **name)
{
    json_t *st = json_object();
    for (size_t p = 0; p < np; p++) {
        json_t *arr = json_array();
        for (size_t k = 0; k < o->norders; k++) {
            double complex X = synvec_get(v, xi[p], o->orders[k]),
                           Y = synvec_get(v, yi[p], o->orders[k]);
            if (isnan(creal(X)) || isnan(creal(Y)))
                continue;
            synvec_orbit ob;
            synvec_orbit_make(X, Y, &ob);
            json_array_append_new(arr, json_pack(
                "{s:I, s:f, s:f, s:f, s:f, s:f, s:f, s:o, s:s}", "order",
                (json_int_t)o->orders[k], "forward_um", cabs(ob.fwd) * 1e6, "forward_deg",
                carg(ob.fwd) * DEG, "backward_um", cabs(ob.bwd) * 1e6, "backward_deg",
                carg(ob.bwd) * DEG, "major_um", ob.major * 1e6, "minor_um", ob.minor * 1e6,
                "inclination_deg", is_circle(&ob) ? json_null() : json_real(ob.incl * DEG),
                "precession", precession(ob.dir)));
        }
        json_object_set_new(st, name[p], arr);
    }
    return st;
}

/* Orbit ellipses of each station, order by order, one row per vector set. */
static void print_orbits(FILE *f, const sync_opts *o, const sig_run *r)
{
    size_t xi[64], yi[64];
    const char *name[64];
    size_t np = r->rig->map.nstation <= 64 ? station_pairs(r, xi, yi, name) : 0;
    for (size_t p = 0; p < np; p++) {
        fprintf(f, "\norbit of station %s (x %s, y %s): semi-axes zero-to-peak, major axis "
                "from +x toward +y, precession with or against the rotation\n", name[p],
                r->l.name[xi[p]], r->l.name[yi[p]]);
        fprintf(f, "%10s %11s", "time[s]", "speed[rad/s]");
        for (size_t k = 0; k < o->norders; k++)
            fprintf(f, "  %zuX major[um] minor[um] incl[deg] precession", o->orders[k]);
        fputc('\n', f);
        for (size_t i = 0; i < r->l.n; i++) {
            const synvec_rev *v = &r->l.rev[i];
            fprintf(f, "%10.4f %11.3f", v->t, v->speed);
            for (size_t k = 0; k < o->norders; k++) {
                double complex X = synvec_get(v, xi[p], o->orders[k]),
                               Y = synvec_get(v, yi[p], o->orders[k]);
                if (isnan(creal(X)) || isnan(creal(Y))) {
                    fprintf(f, "  %12s %9s %9s %10s", "-", "-", "-", "-");
                    continue;
                }
                synvec_orbit ob;
                synvec_orbit_make(X, Y, &ob);
                char inc[16] = "-";            /* a circle has no major axis */
                if (!is_circle(&ob))
                    snprintf(inc, sizeof inc, "%.2f", ob.incl * DEG);
                fprintf(f, "  %12.4f %9.4f %9s %10s", ob.major * 1e6, ob.minor * 1e6, inc,
                        precession(ob.dir));
            }
            fputc('\n', f);
        }
    }
    if (np == 0)
        fprintf(f, "\n(no orbit: no station has both its x and y among the channels)\n");
}

static json_t *sync_json(const sync_opts *o, const sig_run *r, const char *logp,
                         const double complex *ref, double sr_speed)
{
    const synvec_list *l = &r->l;
    json_t *j = json_object(), *vs = json_array(), *ords = json_array(), *ch = json_array();
    json_object_set_new(j, "log", json_string(logp));
    json_object_set_new(j, "format", json_string(r->format));
    json_object_set_new(j, "fs_Hz", json_real(r->fs_hz));
    json_object_set_new(j, "rig", json_string(r->rig->name));
    json_object_set_new(j, "angle", json_string(r->angle));
    json_object_set_new(j, "zero_arbitrary", json_boolean(l->zero_arbitrary));
    json_object_set_new(j, "convention", json_string("x(t) ~ Re{X exp(i n theta)}, amp "
                        "zero-to-peak, phase_lead_deg = arg X"));
    json_object_set_new(j, "revs_per_vector", json_integer((json_int_t)o->pp.sv.nrev));
    json_object_set_new(j, "points_per_rev", json_integer((json_int_t)o->pp.sv.npts));
    for (size_t k = 0; k < o->norders; k++)
        json_array_append_new(ords, json_integer((json_int_t)o->orders[k]));
    json_object_set_new(j, "orders", ords);
    for (size_t c = 0; c < l->nchan; c++) {
        double fac;
        json_array_append_new(ch, json_pack("{s:s, s:s}", "name", l->name[c], "unit",
                                            sig_unit(r->qty[c], &fac)));
    }
    json_object_set_new(j, "channels", ch);
    json_object_set_new(j, "revolutions", json_pack("{s:I, s:I, s:I}",
                        "used", (json_int_t)r->st.sv.nrev_used,
                        "dropped", (json_int_t)r->st.sv.nrev_dropped,
                        "incomplete", (json_int_t)r->st.sv.nrev_partial));
    json_t *kf = key_faults_json(&r->kf);
    json_object_set_new(j, "key_faults", kf ? kf : json_null());
    json_t *gl = glitches_json(&r->gl);
    json_object_set_new(j, "glitches", gl ? gl : json_null());
    if (ref) {
        json_t *s = json_pack("{s:f, s:f}", "speed_rad_per_s", sr_speed, "speed_rpm",
                              sr_speed * RPM);
        json_object_set_new(s, "vectors", vec_json(o, r, ref, l->norder));
        json_object_set_new(j, "slow_roll", s);
    } else {
        json_object_set_new(j, "slow_roll", json_null());
    }
    size_t xi[64], yi[64], np = 0;
    const char *sname[64];
    if (r->rig->map.nstation <= 64)
        np = station_pairs(r, xi, yi, sname);
    for (size_t i = 0; i < l->n; i++) {
        const synvec_rev *v = &l->rev[i];
        json_t *e = json_pack("{s:f, s:f, s:f, s:f, s:f, s:I, s:I}", "t_s", v->t,
                              "t_start_s", v->t_start, "t_end_s", v->t_end, "speed_rad_per_s",
                              v->speed, "speed_rpm", v->speed * RPM, "revs",
                              (json_int_t)v->nrev, "rev0", (json_int_t)v->rev0);
        json_object_set_new(e, "vectors", vec_json(o, r, v->X, l->norder));
        if (l->nchan && np)
            json_object_set_new(e, "orbits", orbit_json(o, v, np, xi, yi, sname));
        json_array_append_new(vs, e);
    }
    json_object_set_new(j, "vectors", vs);
    json_object_set_new(j, "iso14839_2", iso_zones_json(r, o->orders, o->norders));
    return j;
}

enum { O_REVS = 256, O_ORDERS, O_CHANNELS, O_POINTS, O_SLOW, O_NOKEY, O_MAXSPEED, O_LAG,
       O_CSV, O_FORCE, O_JSON, O_ORBIT, O_DESPIKE };

static int parse(int argc, char **argv, const amb_env *env, sync_opts *o, const char **rigp,
                 const char **logp)
{
    static const struct option opts[] = {
        { "revs", required_argument, NULL, O_REVS },
        { "orders", required_argument, NULL, O_ORDERS },
        { "channels", required_argument, NULL, O_CHANNELS },
        { "points", required_argument, NULL, O_POINTS },
        { "slow-roll", required_argument, NULL, O_SLOW },
        { "no-key", no_argument, NULL, O_NOKEY },
        { "max-speed", required_argument, NULL, O_MAXSPEED },
        { "lag", no_argument, NULL, O_LAG },
        { "csv", required_argument, NULL, O_CSV },
        { "force", no_argument, NULL, O_FORCE },
        { "json", no_argument, NULL, O_JSON },
        { "orbit", no_argument, NULL, O_ORBIT },
        { "despike", required_argument, NULL, O_DESPIKE },
        { NULL, 0, NULL, 0 },
    };
    char err[200];
    const char *orders = "1";
    double v;
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "f", opts, NULL)) != -1) {
        switch (c) {
        case O_REVS:
        case O_POINTS:
            if (qty_read(optarg, "", QTY_BARE, &v, err, sizeof err) != 0 || v < 1 || v > 1e6 ||
                v != floor(v))
                return amb_env_usage(env, "sync", "%s: '%s': expected a whole number >= 1",
                                     c == O_REVS ? "--revs" : "--points", optarg);
            if (c == O_REVS)
                o->pp.sv.nrev = (size_t)v;
            else
                o->pp.sv.npts = (size_t)v;
            break;
        case O_ORDERS: orders = optarg; break;
        case O_CHANNELS:
            free(o->chbuf);
            free(o->chan);
            if (sig_split_list(optarg, &o->chbuf, &o->chan, &o->pp.nchan, err, sizeof err))
                return amb_env_usage(env, "sync", "--channels: %s", err);
            o->pp.chan = o->chan;
            break;
        case O_SLOW:
            if (qty_read(optarg, "rad/s", QTY_BARE, &o->slow_roll, err, sizeof err) != 0 ||
                !(o->slow_roll > 0))
                return amb_env_usage(env, "sync", "--slow-roll: %s", err[0] ? err :
                                     "expected a speed > 0");
            break;
        case O_NOKEY: o->pp.no_key = 1; break;
        case O_MAXSPEED:
            if (qty_read(optarg, "rad/s", QTY_BARE, &o->pp.max_speed, err, sizeof err) != 0 ||
                !(o->pp.max_speed > 0))
                return amb_env_usage(env, "sync", "--max-speed: %s", err[0] ? err :
                                     "expected a speed > 0");
            break;
        case O_LAG: o->lag = 1; break;
        case O_CSV: o->csv = optarg; break;
        case 'f':
        case O_FORCE: o->force = 1; break;
        case O_JSON: o->json = 1; break;
        case O_ORBIT: o->orbit = 1; break;
        case O_DESPIKE:
            if (sig_parse_despike(optarg, &o->pp, err, sizeof err) != 0)
                return amb_env_usage(env, "sync", "--despike: %s", err);
            break;
        default:
            if (optopt)
                return amb_env_usage(env, "sync", "option '%s' needs a value", argv[optind - 1]);
            return amb_env_usage(env, "sync", "unknown option '%s'", argv[optind - 1]);
        }
    }
    size_t npts = o->pp.sv.npts;
    if (npts < 8 || (npts & (npts - 1)))
        return amb_env_usage(env, "sync", "--points %zu: expected a power of two >= 8", npts);
    if (sig_parse_orders(orders, o->orders, &o->norders, MAXORD, npts / 4, err, sizeof err))
        return amb_env_usage(env, "sync", "--orders: %s", err);
    for (size_t k = 0; k < o->norders; k++)
        if (o->orders[k] > o->pp.sv.norder)
            o->pp.sv.norder = o->orders[k];
    if (cli_logargs_split(argc - optind, argv + optind, rigp, logp, err, sizeof err) != 0)
        return amb_env_usage(env, "sync", "%s", err);
    if (!*rigp)
        return amb_env_usage(env, "sync", "missing RIG (a .yaml rig description) before LOG");
    return -1;
}

int cmd_sync(int argc, char **argv, const amb_env *env)
{
    sync_opts o;
    memset(&o, 0, sizeof o);
    o.pp.sv = (synvec_params){ 64, 1, 20, 0, 0 };
    o.pp.sv.norder = 0;
    const char *rigp = NULL, *logp = NULL;
    int status = parse(argc, argv, env, &o, &rigp, &logp);
    sig_run r;
    memset(&r, 0, sizeof r);
    double complex *ref = NULL;
    if (status >= 0)
        goto done;
    status = EXIT_DONE;
    amb_diag d;
    amb_diag_init(&d, NULL);
    sig_out out = { 0 };
    if (o.csv) {
        int rc = sig_out_open(&out, o.csv, o.force, &d);
        if (rc != AMB_OK) {
            status = amb_env_fail(env, rc, &d);
            goto done;
        }
    }
    int rc = sig_run_log(rigp, logp, &o.pp, &r, &d);
    if (rc != AMB_OK) {
        status = amb_env_fail(env, rc, &d);
        sig_out_close(&out, 0, &d);
        goto done;
    }
    char srnote[200] = "";
    if (o.slow_roll > 0) {
        ref = calloc(r.l.nchan * r.l.norder, sizeof *ref);
        if (!ref) {
            status = amb_env_fail(env, AMB_ENOMEM, NULL);
            sig_out_close(&out, 0, &d);
            goto done;
        }
        amb_diag_init(&d, logp);
        if ((rc = synvec_orbit_slowroll(&r.l, o.slow_roll, 0.05, ref, &d)) != AMB_OK) {
            status = amb_env_fail(env, rc, &d);
            sig_out_close(&out, 0, &d);
            goto done;
        }
        synvec_orbit_subtract(&r.l, ref);
        snprintf(srnote, sizeof srnote, "subtracted: the mean vector of the sets within 5%% "
                 "of %.2f rad/s (%.0f rpm)", o.slow_roll, o.slow_roll * RPM);
    }
    if (o.json) {
        json_t *j = sync_json(&o, &r, logp, ref, o.slow_roll);
        if (sig_json_print(env->out, j) != 0)
            status = EXIT_INTERNAL;
        json_decref(j);
    } else {
        print_table(env->out, &o, &r, logp, srnote);
        if (o.orbit)
            print_orbits(env->out, &o, &r);
        iso_zones_table(env->out, &r, o.orders, o.norders);
    }
    if (out.f) {
        int ok = write_csv(out.f, &o, &r) == 0;
        if ((rc = sig_out_close(&out, ok, &d)) != AMB_OK)
            status = amb_env_fail(env, rc, &d);
    }
done:
    free(ref);
    sig_run_release(&r);
    free(o.chbuf);
    free(o.chan);
    return status;
}
