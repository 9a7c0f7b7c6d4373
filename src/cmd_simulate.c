/* cmd_simulate.c - `ambkit simulate RIG ... -o LOG`: a simulated rig log (run-up or
 * constant speed) from the FE rotor on its PID bearings, written as CSV, .mat or .amb. */
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "acq_writer.h"
#include "cli_serve.h"
#include "qty.h"
#include "commands.h"
#include "model_cli.h"
#include "sim_cli.h"
#include "simulate.h"

const char cmd_simulate_help[] =
    "usage: ambkit simulate RIG (--runup A:B | --speed W) -o LOG [--duration S] [--fs HZ]\n"
    "                       [--unbalance PLANE:MASS@ANGLE ...] [--noise-um X] [--seed N]\n"
    "                       [--key step|ideal] [--key-width DEG] [--key-jitter S]\n"
    "                       [--nonlinear | --digital] [--wmax W] [--undamped] [--force]\n"
    "                       [--json]\n"
    "                       [--serve ADDR]\n"
    "                       [bearing parameters] [recording options]\n"
    "\n"
    "Simulate the rig and write a rig log, as the rig would record it: x and y at every\n"
    "sensor station (mm), the encoder speed (rad/s), the keyphasor pulse (V; its rising\n"
    "edge where the rotor angle is 0, i.e. 2 pi k, sampled as the A/D samples a probe\n"
    "over a notch) and the time (s), with the run's controller settings, current gain,\n"
    "negative stiffness and unbalance in the metadata ('# key: value' lines, see\n"
    "docs/logs.md). The format follows the extension of\n"
    "LOG: .csv, .mat or .amb. The data are SIMULATED; the metadata say so.\n"
    "\n"
    "Model: the Timoshenko FE rotor with the rig's structural damping, reduced to its\n"
    "free-free modes up to --wmax, and each bearing axis with its PID on the sensor\n"
    "displacement, force ki i + ks x (or the force law of thesis eq. 2.8 with\n"
    "--nonlinear). The speed is a given ramp; the gyroscopic term follows it, and the\n"
    "unbalance force includes the tangential term m e Omega' of a run-up. Linear runs are\n"
    "discretised exactly at the sample rate; their steady 1X response equals the model's\n"
    "frequency response. The run starts on the synchronous steady state, with the\n"
    "static equilibrium under the rotor's weight added (gravity: on for a horizontal\n"
    "rotor, the rig file's default). The log carries what a recording adds: noise, the\n"
    "sampled key, and on request sensor offsets, gain errors and A/D glitches (below).\n"
    "\n"
    QTY_SPEED_HELP "\n"
    "options:\n"
    "  --runup A:B        speed ramp from A to B over the duration, rad/s or with a unit\n"
    "                     ('2000rpm:6000rpm')\n"
    "  --speed W          constant speed instead, rad/s or 2400rpm\n"
    "  -o, --output LOG   the log to write (.csv, .mat, .amb); required\n"
    "  --duration S       s; default 20 for a run-up, 5 at constant speed\n"
    "  --fs HZ            sample rate, Hz; default the rig's sample_rate, else 5000\n"
    "  --unbalance SPEC   PLANE:MASS@ANGLE[:RADIUS], e.g. disk1:7g@0 or disk3:7g@90:35mm;\n"
    "                     PLANE a balancing plane (radius: its hole radius), a disk, or\n"
    "                     nodeN; the angle in deg from the zero mark in the direction of\n"
    "                     rotation; repeat for several masses; default none\n"
    "  --noise-um X       Gaussian sensor noise, um rms, on each displacement (logged\n"
    "                     signal only, not fed to the controllers); default 0\n"
    "  --seed N           noise seed (also of the key jitter); default 1\n"
    "  --key MODEL        the keyphasor: 'step' (default), the 0/5 V pulse of a probe over\n"
    "                     a notch as the A/D samples it, high while the notch is under\n"
    "                     the probe, so an edge is only known to within one sample; or\n"
    "                     'ideal', linear flanks whose threshold crossing is the exact\n"
    "                     edge time (for tests of the ideal case). docs/signals.md\n"
    "  --key-width DEG    notch width, deg of rotation, 0 < DEG < 180; default 90\n"
    "  --key-jitter S     Gaussian jitter of each key edge, s rms (a noisy probe), step\n"
    "                     key only, e.g. 20us; default 0\n"
    "  --nonlinear        the bearing force law of eq. 2.8 (Runge-Kutta integration)\n"
    "  --digital          the PID as a digital controller at the sample rate (Tustin's\n"
    "                     rule), its current held from the next sample on (one sample of\n"
    "                     computation delay, or the rig's delay if longer); to the rotor\n"
    "                     about a continuous PID with 1.5 samples of delay. The thesis\n"
    "                     PID on the sample rig is unstable so (flexural mode 4)\n"
    "  --wmax W           free-free modes kept up to W rad/s; default 5e4 (1e4 nonlinear)\n"
    "  --undamped         leave out the structural damping\n"
    "  -f, --force        replace LOG if it exists\n"
    "  --serve ADDR       also stream the run live, in real time, to one client (ambkit\n"
    "                     acquire) on ADDR, e.g. tcp://127.0.0.1:7300 (docs/acquire.md)\n"
    "  --json             print the run's summary as one JSON document\n"
    "  -h, --help         this text\n"
    MODEL_CLI_AXIS_HELP
    SIM_CLI_HELP
    "\n"
    "examples:\n"
    "  ambkit simulate samples/bath-rig.yaml --runup 200:600 --duration 20 --kp 15900 \\\n"
    "      --unbalance disk1:7g@0 --noise-um 1.5 -o run.amb\n"
    "  ambkit simulate samples/bath-rig.yaml --speed 2400rpm --duration 4 \\\n"
    "      --unbalance disk2:7g@90 -o trial.csv\n"
    "  ambkit simulate samples/heavy-rig.yaml --speed 100 --duration 2 --gravity -90deg \\\n"
    "      --offset-um 20,-35,10,15 --noise-um 2 -o sag.amb\n";

#define MAX_UNB 32

typedef struct run_args {
    int runup;
    double w0, w1, duration, fs, noise;
    unsigned long long seed;
    int nonlinear, digital, undamped, force, json;
    double wmax;
    int key_ideal;              /* --key ideal */
    double key_width;           /* deg, notch width (0: 90) */
    double key_jitter;          /* s rms */
    const char *out;
    const char *serve;          /* --serve ADDR, NULL if not */
    sim_cli_rec rec;            /* gravity, offsets, gain errors, glitches */
    size_t nunb;
    char unb_spec[MAX_UNB][96];
} run_args;

/* The key model in words, for the metadata and the summary. */
static const char *key_text(const run_args *a, char *buf, size_t n)
{
    if (a->key_ideal)
        snprintf(buf, n, "ideal (linear flanks through the threshold, exact edge times), "
                 "notch %.6g deg", a->key_width);
    else
        snprintf(buf, n, "step (0/5 V sampled at the log's rate), notch %.6g deg, edge "
                 "jitter %.6g us rms", a->key_width, a->key_jitter * 1e6);
    return buf;
}

static int add_meta(acq_meta_item *m, size_t *n, const char *key, const char *fmt, double v)
{
    char buf[64];
    snprintf(buf, sizeof buf, fmt, v);
    return sim_cli_meta_add(m, n, key, buf);
}

/* The controller settings and bearing parameters of every axis, the keys of docs/logs.md
 * for the first bearing (kp_r, ..., fb), and "_B" keys for another bearing that differs. */
static int bearing_meta(acq_meta_item *m, size_t *n, const rotor_desc *d, const amb_axis *ax)
{
    static const char *const key[6] = { "kp", "kd", "kint", "ki", "ks", "fb" };
    for (size_t b = 0; b < d->namb; b++) {
        const amb_axis *a = ax + 2 * b;
        if (b > 0 && memcmp(a, ax, 2 * sizeof *a) == 0)
            continue;
        for (int p = 0; p < 6; p++)
            for (int s = 0; s < 2; s++) {
                double v[6] = { a[s].pid.kp, a[s].pid.kd, a[s].pid.kint, a[s].ki, a[s].ks,
                                a[s].pid.fb };
                char k[48];
                if (p == 5) {
                    if (s == 1 && a[1].pid.fb == a[0].pid.fb)
                        continue;
                    snprintf(k, sizeof k, "fb%s%s%s", s ? "_s" : "", b ? "_" : "",
                             b ? d->amb[b].name : "");
                } else {
                    snprintf(k, sizeof k, "%s_%c%s%s", key[p], s ? 's' : 'r', b ? "_" : "",
                             b ? d->amb[b].name : "");
                }
                if (add_meta(m, n, k, "%.10g", v[p]) != 0)
                    return -1;
            }
    }
    return 0;
}

/* The station's log channels, from the rig's sensor map (by station name). */
static void station_channels(const rig *r, const rotor_sensor *s, char *xc, char *yc, size_t n)
{
    snprintf(xc, n, "x%s", s->name);
    snprintf(yc, n, "y%s", s->name);
    for (size_t k = 0; k < r->map.nstation; k++)
        if (strcmp(r->map.station[k].name, s->name) == 0) {
            if (r->map.station[k].xchan[0])
                snprintf(xc, n, "%s", r->map.station[k].xchan);
            if (r->map.station[k].ychan[0])
                snprintf(yc, n, "%s", r->map.station[k].ychan);
        }
}

static double clearance_of(const rig *r, const rotor_sensor *s)
{
    for (size_t k = 0; k < r->map.nstation; k++)
        if (strcmp(r->map.station[k].name, s->name) == 0)
            return r->map.station[k].clearance;
    return 0;
}

static int parse_args(int argc, char **argv, const amb_env *env, run_args *a,
                      model_cli_axes *ov)
{
    struct option opts[56] = {
        { "runup", required_argument, NULL, 'u' }, { "speed", required_argument, NULL, 'w' },
        { "output", required_argument, NULL, 'o' }, { "duration", required_argument, NULL, 'd' },
        { "fs", required_argument, NULL, 'f' }, { "unbalance", required_argument, NULL, 'U' },
        { "noise-um", required_argument, NULL, 'n' }, { "seed", required_argument, NULL, 's' },
        { "nonlinear", no_argument, NULL, 'N' }, { "wmax", required_argument, NULL, 'W' },
        { "undamped", no_argument, NULL, 'D' }, { "force", no_argument, NULL, 'F' },
        { "json", no_argument, NULL, 'j' }, { "serve", required_argument, NULL, 'S' },
        { "digital", no_argument, NULL, 'G' }, { "key", required_argument, NULL, 'K' },
        { "key-width", required_argument, NULL, 'Y' },
        { "key-jitter", required_argument, NULL, 'J' },
    };
    memcpy(opts + 18, model_cli_axis_options, sizeof model_cli_axis_options);
    memcpy(opts + 18 + MODEL_CLI_NAXISOPT, sim_cli_options, sizeof sim_cli_options);
    char err[256], *end;
    int c, nr, have_speed = 0;
    double v[3];
    optind = 1;
    opterr = 0;
    int li = -1;
    while ((c = getopt_long(argc, argv, "o:f", opts, &li)) != -1) {
        if (c == 'f' && li < 0)
            c = 'F';            /* -f is --force; --fs has the value 'f' */
        li = -1;
        switch (c) {
        case 'u':
            if (qty_range(optarg, "rad/s", QTY_BARE, v, &nr, err, sizeof err) != 0 || nr != 2 ||
                !(v[0] > 0) || !(v[1] > 0))
                return amb_env_usage(env, "simulate", "--runup '%s': expected A:B, speeds > 0",
                                     optarg);
            a->runup = 1;
            a->w0 = v[0];
            a->w1 = v[1];
            have_speed++;
            break;
        case 'w':
            if (qty_read(optarg, "rad/s", QTY_BARE, &a->w0, err, sizeof err) != 0 || !(a->w0 > 0))
                return amb_env_usage(env, "simulate", "--speed '%s': expected a speed > 0",
                                     optarg);
            a->w1 = a->w0;
            a->runup = 0;
            have_speed++;
            break;
        case 'o': a->out = optarg; break;
        case 'd':
            if (qty_read(optarg, "s", QTY_BARE, &a->duration, err, sizeof err) != 0 ||
                !(a->duration > 0) || a->duration > 1e5)
                return amb_env_usage(env, "simulate", "--duration '%s': expected seconds "
                                     "> 0", optarg);
            break;
        case 'f':
            if (qty_read(optarg, "Hz", QTY_BARE, &a->fs, err, sizeof err) != 0 || !(a->fs > 0) ||
                a->fs > 1e6)
                return amb_env_usage(env, "simulate", "--fs '%s': expected a rate in Hz "
                                     "> 0", optarg);
            break;
        case 'U':
            if (a->nunb == MAX_UNB)
                return amb_env_usage(env, "simulate", "more than %d --unbalance", MAX_UNB);
            if (strlen(optarg) >= sizeof a->unb_spec[0])
                return amb_env_usage(env, "simulate", "--unbalance '%s': too long", optarg);
            snprintf(a->unb_spec[a->nunb++], sizeof a->unb_spec[0], "%s", optarg);
            break;
        case 'n':
            if (qty_read(optarg, "um", QTY_BARE, &a->noise, err, sizeof err) != 0 ||
                !(a->noise >= 0) || a->noise > 1e6)
                return amb_env_usage(env, "simulate", "--noise-um '%s': expected um >= 0",
                                     optarg);
            break;
        case 's':
            a->seed = strtoull(optarg, &end, 10);
            if (end == optarg || *end)
                return amb_env_usage(env, "simulate", "--seed '%s': expected a whole number",
                                     optarg);
            break;
        case 'K':
            if (strcmp(optarg, "step") && strcmp(optarg, "ideal"))
                return amb_env_usage(env, "simulate", "--key '%s': expected step or ideal",
                                     optarg);
            a->key_ideal = !strcmp(optarg, "ideal");
            break;
        case 'Y':
            if (qty_read(optarg, "deg", QTY_BARE, &a->key_width, err, sizeof err) != 0 ||
                !(a->key_width > 0) || !(a->key_width < 180))
                return amb_env_usage(env, "simulate", "--key-width '%s': expected deg, "
                                     "0 < DEG < 180", optarg);
            break;
        case 'J':
            if (qty_read(optarg, "s", QTY_BARE, &a->key_jitter, err, sizeof err) != 0 ||
                !(a->key_jitter >= 0) || a->key_jitter > 1)
                return amb_env_usage(env, "simulate", "--key-jitter '%s': expected s rms "
                                     ">= 0, e.g. 20us", optarg);
            break;
        case 'N': a->nonlinear = 1; break;
        case 'G': a->digital = 1; break;
        case 'W':
            if (qty_read(optarg, "rad/s", QTY_BARE, &a->wmax, err, sizeof err) != 0 ||
                !(a->wmax > 0))
                return amb_env_usage(env, "simulate", "--wmax '%s': expected rad/s > 0", optarg);
            break;
        case 'D': a->undamped = 1; break;
        case 'F': a->force = 1; break;
        case 'j': a->json = 1; break;
        case 'S': a->serve = optarg; break;
        default:
            if (c >= SIM_CLI_OPT0 && c < SIM_CLI_OPT0 + SIM_CLI_NOPT) {
                if (sim_cli_set(&a->rec, c, optarg, err, sizeof err) != 0)
                    return amb_env_usage(env, "simulate", "%s", err);
                break;
            }
            if (c >= MODEL_CLI_AXIS_OPT0) {
                if (model_cli_axis_set(ov, c, optarg, err, sizeof err) != 0)
                    return amb_env_usage(env, "simulate", "%s", err);
                break;
            }
            return amb_env_usage(env, "simulate", "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (argc - optind != 1)
        return amb_env_usage(env, "simulate", argc - optind < 1 ? "missing RIG (a rig "
                             "description, YAML)" : "expected one RIG, found %d arguments",
                             argc - optind);
    if (have_speed != 1)
        return amb_env_usage(env, "simulate", "give one of --runup A:B or --speed W");
    if (!a->out)
        return amb_env_usage(env, "simulate", "missing -o LOG (the log to write)");
    if (a->nonlinear && a->digital)
        return amb_env_usage(env, "simulate", "give one of --nonlinear, --digital");
    if (a->duration == 0)
        a->duration = a->runup ? 20.0 : 5.0;
    if (a->key_width == 0)
        a->key_width = 90.0;
    if (a->key_ideal && a->key_jitter > 0)
        return amb_env_usage(env, "simulate", "--key-jitter is for the step key");
    return EXIT_DONE;
}

/* The log's metadata: the controller keys of docs/logs.md first, then what made the
 * run. 0, or -1 out of memory. */
static int make_meta(acq_meta_item *meta, size_t *pn, const run_args *a,
                     const simulate_opts *so, const model_cli *mc, const simulate_info *in,
                     const char *path, const char *unb_text, char *keytxt, size_t nk)
{
    const rig *r = mc->r;
    const rotor_desc *d = mc->desc;
    char buf[256], seedtxt[32];
    snprintf(seedtxt, sizeof seedtxt, "%llu", a->seed);
    if (add_meta(meta, pn, "fs_hz", "%.10g", so->fs_hz) != 0 ||
        bearing_meta(meta, pn, d, so->ax) != 0)
        return -1;
    if (a->runup)
        snprintf(buf, sizeof buf, "run-up %.10g rad/s to %.10g rad/s in %.10g s (linear ramp)",
                 a->w0, a->w1, a->duration);
    else
        snprintf(buf, sizeof buf, "constant %.10g rad/s (%.8g rpm)", a->w0, a->w0 * 30 / M_PI);
    if (sim_cli_meta_add(meta, pn, "speed_profile", buf) != 0 ||
        sim_cli_meta_add(meta, pn, "unbalance", a->nunb ? unb_text : "none") != 0 ||
        add_meta(meta, pn, "noise_um", "%.10g", a->noise) != 0 ||
        sim_cli_meta_add(meta, pn, "seed", seedtxt) != 0 ||
        sim_cli_meta_add(meta, pn, "key_model", key_text(a, keytxt, nk)) != 0 ||
        sim_cli_meta_add(meta, pn, "source", "SIMULATED by ambkit simulate (not measured)") != 0 ||
        sim_cli_meta_add(meta, pn, "rig", r->name[0] ? r->name : path) != 0)
        return -1;
    if (sim_cli_meta(meta, pn, so, in, d) != 0)
        return -1;
    snprintf(buf, sizeof buf, "Timoshenko FE %zu elements, %zu free-free modes to %.4g rad/s, "
             "modal damping %.3g, %s bearings, %s", d->nelem, in->nmode,
             in->wmode_max, mc->dmp ? mc->dmp->zeta : 0.0, a->nonlinear ? "nonlinear (eq. 2.8)"
                                                                       : "linearised",
             a->digital ? "digital PID at the sample rate (Tustin, hold, computation delay)"
                        : "continuous PID");
    return sim_cli_meta_add(meta, pn, "model", buf) != 0 ? -1 : 0;
}

/* Every block of the run into the writer (and the live stream), with the peak |x|, |y|
 * of the 2 nsta displacement channels. AMB_EOF at the end (or on Ctrl-C while serving),
 * else the error. */
static int run_blocks(simulate *sim, size_t bs, acq_block *blk, acq_writer *w,
                      cli_serve *srv, size_t ndisp, double *peak, long long *nsamp,
                      amb_diag *diag)
{
    int rc;
    while ((rc = simulate_next(sim, bs, blk)) == AMB_OK) {
        for (size_t c = 0; c < ndisp; c++)
            for (size_t k = 0; k < blk->nsamp; k++) {
                double v = fabs(blk->x[(1 + c) * blk->stride + k]);
                if (v > peak[c])
                    peak[c] = v;
            }
        if ((rc = acq_writer_write(w, blk, diag)) != AMB_OK)
            return rc;
        *nsamp += (long long)blk->nsamp;
        if (srv && (rc = cli_serve_push(srv, blk, diag)) != AMB_OK)
            return rc == AMB_EOF ? AMB_EOF : rc;   /* Ctrl-C: end here, keep the log */
    }
    return rc;
}

/* The log's channels: t, x/y per station (the rig's names), speed, key. */
static int set_channels(acq_channel *ch, size_t nch, const rig *r, const rotor_desc *d)
{
    int rc = acq_channel_set(&ch[0], "t", "s");
    for (size_t k = 0; k < d->nsensor && rc == AMB_OK; k++) {
        char xc[ACQ_NAME_MAX], yc[ACQ_NAME_MAX];
        station_channels(r, &d->sensor[k], xc, yc, sizeof xc);
        rc = acq_channel_set(&ch[1 + 2 * k], xc, "mm");
        if (rc == AMB_OK)
            rc = acq_channel_set(&ch[2 + 2 * k], yc, "mm");
    }
    if (rc == AMB_OK)
        rc = acq_channel_set(&ch[nch - 2], r->map.speedchan[0] ? r->map.speedchan : "speed",
                             "rad/s");
    if (rc == AMB_OK)
        rc = acq_channel_set(&ch[nch - 1], r->map.keychan[0] ? r->map.keychan : "key", "V");
    return rc;
}

/* The --unbalance masses, and their description for the metadata. 0, or -1 with err. */
static int parse_unbalances(const run_args *a, const model_cli *mc, rotor_unbalance *unb,
                            char *text, size_t ntext, char *err, size_t nerr)
{
    text[0] = 0;
    for (size_t k = 0; k < a->nunb; k++) {
        char name[32];
        if (model_cli_unbalance(mc, a->unb_spec[k], &unb[k], name, sizeof name, err,
                                nerr) != 0)
            return -1;
        size_t used = strlen(text);
        snprintf(text + used, ntext - used, "%s%s:%.6gg@%.6g:%.6gmm", k ? "; " : "", name,
                 unb[k].m * 1e3, unb[k].alpha * 180 / M_PI, unb[k].e * 1e3);
    }
    return 0;
}

/* What the run was made of, for the summary. */
typedef struct run_summary {
    const char *path;           /* the rig file */
    const rig *r;
    const rotor_desc *d;
    const simulate_opts *so;
    const simulate_info *in;
    const amb_axis *ax;
    const double *peak;         /* m, 2 nsta: peak |x|, |y| per station */
    double fs;                  /* Hz */
    long long nsamp;
    const char *unb_text, *keytxt;
    double elapsed;             /* s */
} run_summary;

static int summary_json(FILE *f, const run_args *a, const run_summary *u)
{
    const char *path = u->path, *unb_text = u->unb_text;
    const rig *r = u->r;
    const rotor_desc *d = u->d;
    const simulate_info *in = u->in;
    const double *peak = u->peak, fs = u->fs, elapsed = u->elapsed;
    const long long nsamp = u->nsamp;
    const size_t nsta = d->nsensor;
    int status = EXIT_DONE;
    json_t *root = json_object(), *st = json_array();
    json_object_set_new(root, "log", json_string(a->out));
    json_object_set_new(root, "rig", json_string(path));
    json_object_set_new(root, "simulated", json_true());
    json_object_set_new(root, "samples", json_integer(nsamp));
    json_object_set_new(root, "fs_Hz", json_real(fs));
    json_object_set_new(root, "duration_s", json_real(a->duration));
    json_object_set_new(root, "speed_start_rad_per_s", json_real(a->w0));
    json_object_set_new(root, "speed_end_rad_per_s", json_real(a->w1));
    json_object_set_new(root, "unbalance", json_string(a->nunb ? unb_text : "none"));
    json_object_set_new(root, "key_model", json_string(a->key_ideal ? "ideal" : "step"));
    json_object_set_new(root, "key_width_deg", json_real(a->key_width));
    json_object_set_new(root, "key_jitter_s", json_real(a->key_jitter));
    json_object_set_new(root, "modes", json_integer((json_int_t)in->nmode));
    json_object_set_new(root, "states", json_integer((json_int_t)in->nstate));
    json_object_set_new(root, "max_real_part_per_s", json_real(in->max_real));
    for (size_t k = 0; k < nsta; k++) {
        json_t *o = json_object();
        json_object_set_new(o, "station", json_string(d->sensor[k].name));
        json_object_set_new(o, "peak_x_m", json_real(peak[2 * k]));
        json_object_set_new(o, "peak_y_m", json_real(peak[2 * k + 1]));
        json_object_set_new(o, "clearance_m", json_real(clearance_of(r, &d->sensor[k])));
        json_array_append_new(st, o);
    }
    json_object_set_new(root, "stations", st);
    sim_cli_json(root, u->so, in, d);
    json_object_set_new(root, "elapsed_s", json_real(elapsed));
    if (json_dumpf(root, f, JSON_INDENT(2) | JSON_REAL_PRECISION(10)) != 0)
        status = EXIT_INTERNAL;
    else
        fputc('\n', f);
    json_decref(root);
    return status;
}

static void summary_text(FILE *f, const run_args *a, const run_summary *u)
{
    const char *path = u->path, *unb_text = u->unb_text, *keytxt = u->keytxt;
    const rig *r = u->r;
    const rotor_desc *d = u->d;
    const simulate_info *in = u->in;
    const amb_axis *ax = u->ax;
    const double *peak = u->peak, fs = u->fs, elapsed = u->elapsed;
    const long long nsamp = u->nsamp;
    const size_t nsta = d->nsensor;
    fprintf(f, "log          %s (SIMULATED)\n", a->out);
    fprintf(f, "rig          %s (%s)\n", r->name[0] ? r->name : "(no name)", path);
    fprintf(f, "samples      %lld at %.6g Hz, %.6g s\n", nsamp, fs, a->duration);
    if (a->runup)
        fprintf(f, "speed        %.6g -> %.6g rad/s (%.6g -> %.6g rpm)\n", a->w0, a->w1,
                a->w0 * 30 / M_PI, a->w1 * 30 / M_PI);
    else
        fprintf(f, "speed        %.6g rad/s (%.6g rpm)\n", a->w0, a->w0 * 30 / M_PI);
    fprintf(f, "unbalance    %s\n", a->nunb ? unb_text : "none");
    fprintf(f, "noise        %.6g um rms, seed %llu\n", a->noise, a->seed);
    fprintf(f, "key          %s\n", keytxt);
    sim_cli_text(f, u->so, in, d);
    for (size_t j = 0; j < 2 * d->namb; j++)
        fprintf(f, "bearing %s-%c  kp %.6g A/m, kint %.6g A/(m s), kd %.6g A s/m, fb %.6g rad/s, "
                "ki %.6g N/A, ks %.6g N/m\n", d->amb[j / 2].name, j % 2 ? 's' : 'r',
                ax[j].pid.kp, ax[j].pid.kint, ax[j].pid.kd, ax[j].pid.fb, ax[j].ki, ax[j].ks);
    fprintf(f, "model        %zu modes (to %.4g rad/s), %zu states, %s; largest "
            "eigenvalue real part %.4g 1/s\n", in->nmode, in->wmode_max, in->nstate,
            a->nonlinear ? "nonlinear bearings, Runge-Kutta" : a->digital
            ? "digital controller, exact discretisation" : "exact discretisation",
            in->max_real);
    fprintf(f, "\nstation  peak |x| [mm]  peak |y| [mm]  clearance [mm]\n");
    for (size_t k = 0; k < nsta; k++) {
        double cl = clearance_of(r, &d->sensor[k]);
        fprintf(f, "%-7s  %13.4f  %13.4f  %14.3f%s\n", d->sensor[k].name, peak[2 * k] * 1e3,
                peak[2 * k + 1] * 1e3, cl * 1e3,
                cl > 0 && fmax(peak[2 * k], peak[2 * k + 1]) > cl
                    ? "  the rotor would touch down here (no contact modelled)" : "");
    }
    fprintf(f, "\nelapsed      %.2f s\n", elapsed);
}

/* The simulator's options from the command line and the rig. */
static void fill_opts(const run_args *a, const rig *r, const rotor_unbalance *unb,
                      const amb_axis *ax, simulate_opts *so)
{
    memset(so, 0, sizeof *so);
    so->fs_hz = a->fs > 0 ? a->fs : r->fs_hz > 0 ? r->fs_hz : 5000.0;
    so->duration = a->duration;
    so->w0 = a->w0;
    so->w1 = a->w1;
    so->theta0 = -M_PI / 2;     /* the first key edge a quarter revolution in */
    so->unb = unb;
    so->nunb = a->nunb;
    so->ax = ax;
    so->noise = a->noise * 1e-6;
    so->seed = a->seed;
    so->nonlinear = a->nonlinear;
    so->digital = a->digital;
    so->wmax = a->wmax;
    so->key_level = 5.0;
    so->key_threshold = r->map.key_threshold > 0 && r->map.key_threshold < 5.0
                      ? r->map.key_threshold : 2.5;
    so->key_model = a->key_ideal ? SIM_KEY_IDEAL : SIM_KEY_STEP;
    so->key_duty = a->key_width / 360.0;
    so->key_jitter = a->key_jitter;
    sim_cli_apply(&a->rec, r, so);
}

int cmd_simulate(int argc, char **argv, const amb_env *env)
{
    run_args a;
    memset(&a, 0, sizeof a);
    a.seed = 1;
    model_cli_axes ov;
    memset(&ov, 0, sizeof ov);
    int status = parse_args(argc, argv, env, &a, &ov);
    if (status != EXIT_DONE)
        return status;
    const char *path = argv[optind];
    model_cli_blas_single();
    model_cli mc;
    status = model_cli_load(env, path, 1, a.undamped, &mc);
    if (status != EXIT_DONE)
        return status;
    const rig *r = mc.r;
    const rotor_desc *d = mc.desc;
    int rc = AMB_ENOMEM;
    amb_diag diag;
    amb_diag_init(&diag, path);
    rotor_unbalance unb[MAX_UNB];
    char unb_text[MAX_UNB * 48] = "";
    amb_axis *ax = calloc(2 * d->namb + 1, sizeof *ax);
    acq_channel *ch = NULL;
    acq_meta_item meta[64];
    size_t nmeta = 0, nsta = d->nsensor;
    simulate *sim = NULL;
    acq_writer *w = NULL;
    cli_serve *srv = NULL;
    acq_block blk;
    double *peak = NULL;
    acq_block_init(&blk);
    memset(meta, 0, sizeof meta);
    if (!ax)
        goto fail;
    char err[256];
    if (parse_unbalances(&a, &mc, unb, unb_text, sizeof unb_text, err, sizeof err) != 0) {
        free(ax);
        model_cli_release(&mc);
        return amb_env_usage(env, "simulate", "--unbalance %s", err);
    }
    model_cli_axes_apply(&ov, d, ax);
    if (nsta == 0) {
        rc = amb_diag_set(&diag, 0, 0, "the rig has no sensor station; expected one to log");
        goto fail;
    }

    simulate_opts so;
    fill_opts(&a, r, unb, ax, &so);
    clock_t c0 = clock();
    rc = simulate_create(mc.m, mc.dmp, &so, &sim, &diag);
    if (rc != AMB_OK)
        goto fail;
    const simulate_info *in = simulate_get_info(sim);
    if (in->max_real > 0) {
        rc = amb_diag_set(&diag, 0, 0, "the rotor on these bearings is unstable (an eigenvalue "
                          "with real part %+.4g 1/s at %s speed); expected stable controller "
                          "settings (see 'ambkit modes --controller')", in->max_real,
                          a.runup ? "the first or last" : "this");
        goto fail;
    }

    /* channels: t, x/y per station, speed, key */
    size_t nch = in->nchan;
    rc = AMB_ENOMEM;
    ch = calloc(nch, sizeof *ch);
    peak = calloc(2 * nsta, sizeof *peak);
    if (!ch || !peak)
        goto fail;
    if ((rc = set_channels(ch, nch, r, d)) != AMB_OK) {
        rc = amb_diag_set(&diag, 0, 0, "bad channel name in the rig's sensor map");
        goto fail;
    }

    char keytxt[160];
    rc = AMB_ENOMEM;
    if (make_meta(meta, &nmeta, &a, &so, &mc, in, path, unb_text, keytxt, sizeof keytxt) != 0)
        goto fail;

    acq_writer_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.nchan = nch;
    spec.chan = ch;
    spec.time_chan = 0;
    spec.fs_hz = so.fs_hz;
    spec.nmeta = nmeta;
    spec.meta = meta;
    spec.csv_digits = 9;
    amb_diag_init(&diag, a.out);
    rc = acq_writer_open(a.out, &spec, a.force, &w, &diag);
    if (rc != AMB_OK)
        goto fail;
    if (a.serve && (rc = cli_serve_open(env, "simulate", a.serve, &spec, &srv, &diag)) != AMB_OK)
        goto fail;
    long long nsamp = 0;
    size_t bs = srv ? (size_t)ceil(CLI_SERVE_BLOCK_S * so.fs_hz) : acq_block_samples(nch);
    if ((rc = run_blocks(sim, bs, &blk, w, srv, 2 * nsta, peak, &nsamp, &diag)) != AMB_EOF)
        goto fail;
    rc = cli_serve_close(srv, &diag);
    srv = NULL;
    if (rc != AMB_OK)
        goto fail;
    rc = acq_writer_close(w, &diag);
    w = NULL;
    if (rc != AMB_OK)
        goto fail;
    double elapsed = (double)(clock() - c0) / CLOCKS_PER_SEC;

    /* summary */
    run_summary u = { path, r, d, &so, in, ax, peak, so.fs_hz, nsamp, unb_text, keytxt, elapsed };
    if (a.json)
        status = summary_json(env->out, &a, &u);
    else
        summary_text(env->out, &a, &u);
    rc = AMB_OK;
fail:
    cli_serve_close(srv, NULL);
    acq_writer_abort(w);
    for (size_t k = 0; k < nmeta; k++) {
        amb_free(meta[k].key);
        amb_free(meta[k].value);
    }
    acq_block_release(&blk);
    simulate_free(sim);
    free(ch);
    free(peak);
    free(ax);
    model_cli_release(&mc);
    return rc == AMB_OK ? status : amb_env_fail(env, rc, &diag);
}
