/* cmd_identify.c - `ambkit identify`: the AMB current gain ki and negative stiffness ks
 * per control axis from run-ups at different proportional gains (thesis section 5.1),
 * or from given (kp, ke) pairs alone (step 3 of the method). */
#include <errno.h>
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "identify_cli.h"
#include "identify_report.h"
#include "kefit.h"
#include "qty.h"
#include "sig_cli.h"

const char cmd_identify_help[] =
    "usage: ambkit identify RIG RUN1 RUN2 [RUN3 ...] [--method match|fit|both]\n"
    "                       [--axis r|s|both] [--revs N] [--despike on|off|SIGMA]\n"
    "                       [--update-rig OUT.yaml [--force]]\n"
    "                       [--settings I:key=value,...] [--json]\n"
    "       ambkit identify --pairs kp:ke[:sd],kp:ke[:sd],... [--axis r|s] [--json]\n"
    "\n"
    "Identify the current gain ki (N/A) and negative stiffness ks (N/m) of the magnetic\n"
    "bearings, per control axis r and s, from run-ups at different proportional gains kp\n"
    "(thesis section 5.1). Each run's effective stiffness ke = kp ki - ks (eq. 5.1) is\n"
    "found from its 1X vectors, then ki and ks from a straight-line fit of ke against kp\n"
    "over the runs, with standard errors and 95% intervals (Student t on n - 2 degrees of\n"
    "freedom; with two runs only propagated from each run's own ke uncertainty), each\n"
    "run's residual, and the rig's design values (each axis's ki, ks of its first AMB)\n"
    "beside them. Where the runs cannot separate ki from ks (one kp, or kp values too\n"
    "close) it says so (NOT IDENTIFIED), shows ke per run at the rig's assumed ki without\n"
    "a +- (it holds only for that ki) and how far ke moves per 1% of ki, and suggests\n"
    "three kp values that would: the smallest spread about the runs' kp, inside the\n"
    "model's stable range, that gives ki a relative standard error of 0.5% with the ke\n"
    "uncertainty the runs show, e.g. (kp 15900 and 15950 A/m, too close)\n"
    "  ambkit identify --pairs 15900:1.25e6,15950:1.255e6 --kp-range 9000:20000\n"
    "In RIG mode, where Method 1 joint (below) was formed, the report also suggests one\n"
    "next run from the joint's covariance: the kp_r, kp_s (inside the usable range, or\n"
    "--kp-range) whose run would shrink the joint's standard errors of ki and ks most,\n"
    "with the standard errors now and those predicted with that run (the new run given\n"
    "the information of the measured run nearest in kp, scaled for its ke; the actual\n"
    "ones came within a factor of 2.5 of the prediction on the three sample rigs:\n"
    "docs/identify.md, 'The next run'); JSON match.next_run, match.suggest_from.\n"
    "\n"
    "Methods (RIG mode):\n"
    "  match  the thesis's method: measure every 1X peak (critical speed) of each axis at\n"
    "         both sensor stations, and find per run the ke_r, ke_s whose model peaks (the\n"
    "         run's full PID, ki*kd damping, the unbalance estimated from the same run)\n"
    "         fall at the measured speeds; iterate with the ke fit (Newton steps) until\n"
    "         the ki of the damping is the fitted one. Then 'Method 1 joint': ki, ks of\n"
    "         both axes fitted to every run's peaks at once (ke = kp ki - ks and ki*kd in\n"
    "         one model), which also uses what well damped peaks say about the damping\n"
    "         (on the overhung rotor the ke line alone cannot separate ki from ks), e.g.\n"
    "         ambkit identify samples/bath-rig.yaml samples/runup-kp12400.amb \\\n"
    "                samples/runup-kp15900.amb samples/runup-kp18400.amb --method match\n"
    "  fit    beyond the thesis: fit every 1X vector of every run (amplitude and phase, all\n"
    "         sensors, all speeds) with the FE model at once; unknowns ki, ks per axis and\n"
    "         the unbalance of each balancing plane (shared by the runs, eliminated by\n"
    "         variable projection), Levenberg-Marquardt. Its 95% intervals are the\n"
    "         widest of the least-squares one scaled by the Birge ratio (residual over\n"
    "         noise), a jackknife over blocks of consecutive revolutions and, with three\n"
    "         runs or more, a jackknife over the runs (these hold when the model leaves a\n"
    "         structured error); the table says which (docs/identify.md).\n"
    "         Each run's sweep is modelled by a second-order series in the acceleration\n"
    "         or, where a sharp peak is swept fast, by integrating the swept modes in\n"
    "         time (the report's 'sweep model': series or run-up), e.g.\n"
    "         ambkit identify samples/heavy-rig.yaml samples/heavy-runup-kp9000.amb \\\n"
    "                samples/heavy-runup-kp11000.amb samples/heavy-runup-kp13000.amb\n"
    "  both   (default) run both and say which the data support better.\n"
    "\n"
    "Each RUN is a rig log (.csv, .mat, .amb) whose metadata holds the run's controller\n"
    "settings kp_r, kp_s (A/m), kint_r, kint_s (A/(m s)), kd_r, kd_s (A s/m), fb (rad/s)\n"
    "(docs/conventions.md); settings missing there come from --settings, else the rig's PID (kp\n"
    "must be given by one of the first two).\n"
    "\n"
    "options:\n"
    "  --method M        match, fit or both (default both)\n"
    "  --axis A          r, s or both (default both): the axes reported and updated\n"
    "  --revs N          revolutions averaged per 1X vector (default 1, not sync's 20:\n"
    "                    the fit weighs every revolution's vector and models the sweep;\n"
    "                    averaging on a run-up would blur the peaks it matches)\n"
    "  --despike on|off|SIGMA  replace isolated glitch samples (A/D spikes) before the\n"
    "                    extraction, as sync does (default on, 12 robust sigmas)\n"
    "  --settings I:K=V,...  controller settings of run I (1-based; 'all' for every run),\n"
    "                    e.g. 2:kp_r=15900,kp_s=15900,kd_r=12 (units A/m, A/(m s), A s/m,\n"
    "                    rad/s unless written); repeatable\n"
    "  --update-rig OUT  write RIG with the identified ki, ks per axis to OUT.yaml (the\n"
    "                    input text copied, comments kept, the ki/ks keys of each AMB's r\n"
    "                    and s replaced or inserted); never over an existing file without\n"
    "                    --force\n"
    "  -f, --force       allow --update-rig to replace OUT\n"
    "  --pairs LIST      no logs: fit ke = kp ki - ks to the pairs kp:ke or kp:ke:sd\n"
    "                    (kp in A/m, ke and sd in N/m; suffixes k, M or units such as\n"
    "                    18.4kA/m, 0.919MN/m allowed)\n"
    "  --kp-range LO:HI  stable kp range (A/m) for suggested kp values and the next run\n"
    "                    (default: from the model in RIG mode, else 0.6..1.4 x the mean kp)\n"
    "  --json            one JSON document instead of the tables (SI units in the keys)\n"
    "  -q, --quiet       no progress line (shown on a terminal's stderr after 1 s)\n"
    "  -h, --help        this text\n"
    "\n"
    "Environment: AMBKIT_THREADS=N, the worker threads that read the runs and run\n"
    "Method 1's per-run solves (default one per core, at most 8 and the number of\n"
    "runs; 1: none beside the main one); the results are the same for any N\n"
    "(docs/performance.md).\n"
    "\n"
    "Exit: 0 done (also when ki and ks could not be separated: the report says so),\n"
    "1 usage, 2 bad input, 3 internal failure.\n"
    "\n"
    "examples:\n"
    "  ambkit identify samples/bath-rig.yaml samples/runup-kp12400.amb \\\n"
    "         samples/runup-kp15900.amb samples/runup-kp18400.amb\n"
    "  ambkit identify --pairs 18400:9.19e5,15900:7.2e5 --axis r\n";

static int parse_pairs(const char *list, kefit_run **out, size_t *n, char *err, size_t errlen)
{
    size_t cap = 1;
    for (const char *p = list; *p; p++)
        cap += *p == ',';
    kefit_run *r = calloc(cap, sizeof *r);
    char *copy = strdup(list);
    if (!r || !copy) {
        free(r);
        free(copy);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    size_t k = 0;
    char *save = NULL;
    for (char *tok = strtok_r(copy, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *f[3] = { tok, NULL, NULL };
        int nf = 1;
        for (char *c = tok; *c && nf < 4; c++)
            if (*c == ':') {
                *c = 0;
                if (nf == 3) {
                    nf = 4;
                    break;
                }
                f[nf++] = c + 1;
            }
        if (nf < 2 || nf > 3) {
            snprintf(err, errlen, "pair %zu: expected kp:ke or kp:ke:sd such as 18400:9.19e5",
                     k + 1);
            goto bad;
        }
        char e2[200];
        if (qty_read(f[0], "A/m", QTY_BARE, &r[k].kp, e2, sizeof e2) ||
            qty_read(f[1], "N/m", QTY_BARE, &r[k].ke, e2, sizeof e2) ||
            (nf == 3 && qty_read(f[2], "N/m", QTY_BARE, &r[k].ke_sd, e2, sizeof e2))) {
            snprintf(err, errlen, "pair %zu: %s", k + 1, e2);
            goto bad;
        }
        if (!(r[k].kp > 0)) {
            snprintf(err, errlen, "pair %zu: kp must be positive (A/m)", k + 1);
            goto bad;
        }
        if (nf == 3 && !(r[k].ke_sd > 0)) {
            snprintf(err, errlen, "pair %zu: sd must be positive (N/m)", k + 1);
            goto bad;
        }
        k++;
    }
    if (k == 0) {
        snprintf(err, errlen, "no pairs; expected kp:ke,kp:ke,...");
        goto bad;
    }
    free(copy);
    *out = r;
    *n = k;
    return 0;
bad:
    free(copy);
    free(r);
    return -1;
}

static int run_pairs(const identify_opts *o, const amb_env *env)
{
    kefit_run *runs = NULL;
    size_t n = 0;
    char err[320];
    if (parse_pairs(o->pairs, &runs, &n, err, sizeof err) != 0)
        return amb_env_usage(env, "identify", "--pairs: %s", err);
    kefit_params p = { 0 };
    p.kp_lo = o->kp_lo;
    p.kp_hi = o->kp_hi;
    kefit_result res;
    double *resid = calloc(n, sizeof *resid), *lev = calloc(n, sizeof *lev);
    if (!resid || !lev) {
        free(runs);
        free(resid);
        free(lev);
        return EXIT_INTERNAL;
    }
    int rc = kefit_solve(&p, runs, n, &res, resid, lev);
    int status = EXIT_DONE;
    if (rc < 0) {
        amb_diag d;
        amb_diag_init(&d, "--pairs");
        amb_diag_set(&d, 0, 0, "the pairs cannot be fitted; expected positive kp (A/m) and "
                     "finite ke (N/m)");
        status = amb_env_fail(env, rc, &d);
    } else if (o->json) {
        json_t *doc = json_object();
        json_object_set_new(doc, "command", json_string("identify"));
        json_object_set_new(doc, "mode", json_string("pairs"));
        json_object_set_new(doc, "axis", strcmp(o->axis_label, "-") ? json_string(o->axis_label)
                                                                   : json_null());  /* not given */
        json_object_set_new(doc, "kefit", identify_report_kefit_json(runs, n, NULL, &res,
                                                                     resid, lev));
        json_dumpf(doc, env->out, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
        fputc('\n', env->out);
        json_decref(doc);
    } else {
        char label[32];
        snprintf(label, sizeof label, "axis %s", o->axis_label);
        identify_report_kefit(env->out, label, runs, n, NULL, &res, resid, lev);
    }
    free(runs);
    free(resid);
    free(lev);
    return status;
}

static int parse_range(const char *s, double *lo, double *hi, char *err, size_t errlen)
{
    const char *c = strchr(s, ':');
    if (!c) {
        snprintf(err, errlen, "'%s': expected LO:HI in A/m such as 9000:20000", s);
        return -1;
    }
    char a[64];
    size_t la = (size_t)(c - s);
    if (la >= sizeof a) {
        snprintf(err, errlen, "'%s': too long", s);
        return -1;
    }
    memcpy(a, s, la);
    a[la] = 0;
    if (qty_read(a, "A/m", QTY_BARE, lo, err, errlen) ||
        qty_read(c + 1, "A/m", QTY_BARE, hi, err, errlen))
        return -1;
    if (!(*lo > 0 && *hi > *lo)) {
        snprintf(err, errlen, "'%s': expected 0 < LO < HI (A/m)", s);
        return -1;
    }
    return 0;
}

int cmd_identify(int argc, char **argv, const amb_env *env)
{
    enum { O_METHOD = 256, O_AXIS, O_REVS, O_UPDATE, O_FORCE, O_PAIRS, O_JSON, O_SETTINGS,
           O_KPRANGE, O_DESPIKE };
    static const struct option lopts[] = {
        { "method", required_argument, NULL, O_METHOD },
        { "axis", required_argument, NULL, O_AXIS },
        { "revs", required_argument, NULL, O_REVS },
        { "update-rig", required_argument, NULL, O_UPDATE },
        { "force", no_argument, NULL, O_FORCE },
        { "quiet", no_argument, NULL, 'q' },
        { "pairs", required_argument, NULL, O_PAIRS },
        { "json", no_argument, NULL, O_JSON },
        { "settings", required_argument, NULL, O_SETTINGS },
        { "kp-range", required_argument, NULL, O_KPRANGE },
        { "despike", required_argument, NULL, O_DESPIKE },
        { NULL, 0, NULL, 0 }
    };
    identify_opts o;
    identify_opts_init(&o);
    int status = EXIT_DONE, c;
    char err[320];
    optind = 0;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "fq", lopts, NULL)) != -1) {
        switch (c) {
        case O_METHOD:
            if (strcmp(optarg, "match") == 0)
                o.method = IDENTIFY_MATCH;
            else if (strcmp(optarg, "fit") == 0)
                o.method = IDENTIFY_FIT;
            else if (strcmp(optarg, "both") == 0)
                o.method = IDENTIFY_MATCH | IDENTIFY_FIT;
            else {
                status = amb_env_usage(env, "identify", "--method '%s': expected match, fit "
                                       "or both", optarg);
                goto done;
            }
            break;
        case O_AXIS:
            if (strcmp(optarg, "r") == 0)
                o.axes = 1;
            else if (strcmp(optarg, "s") == 0)
                o.axes = 2;
            else if (strcmp(optarg, "both") == 0)
                o.axes = 3;
            else {
                status = amb_env_usage(env, "identify", "--axis '%s': expected r, s or both",
                                       optarg);
                goto done;
            }
            snprintf(o.axis_label, sizeof o.axis_label, "%s", optarg);
            break;
        case O_REVS: {
            char *end;
            long v = strtol(optarg, &end, 10);
            if (*end || v < 1 || v > 1000) {
                status = amb_env_usage(env, "identify", "--revs '%s': expected a whole "
                                       "number of revolutions 1..1000", optarg);
                goto done;
            }
            o.revs = (size_t)v;
            break;
        }
        case O_DESPIKE: {
            synvec_pipe_params dp = { .no_despike = 0 };
            char why[160];
            if (sig_parse_despike(optarg, &dp, why, sizeof why) != 0) {
                status = amb_env_usage(env, "identify", "--despike: %s", why);
                goto done;
            }
            o.no_despike = dp.no_despike;
            o.despike_sigma = dp.despike_sigma;
            break;
        }
        case O_UPDATE:
            o.update_rig = optarg;
            break;
        case 'f':
        case O_FORCE:
            o.force = 1;
            break;
        case O_PAIRS:
            o.pairs = optarg;
            break;
        case O_JSON:
            o.json = 1;
            break;
        case 'q': o.quiet = 1; break;
        case O_SETTINGS:
            if (identify_opts_add_settings(&o, optarg, err, sizeof err) != 0) {
                status = amb_env_usage(env, "identify", "--settings: %s", err);
                goto done;
            }
            break;
        case O_KPRANGE:
            if (parse_range(optarg, &o.kp_lo, &o.kp_hi, err, sizeof err) != 0) {
                status = amb_env_usage(env, "identify", "--kp-range %s", err);
                goto done;
            }
            break;
        default:
            status = amb_env_usage(env, "identify", "unknown option '%s'; see 'ambkit help "
                                   "identify'", argv[optind - 1]);
            goto done;
        }
    }
    if (o.pairs) {
        if (optind != argc) {
            status = amb_env_usage(env, "identify", "--pairs takes no RIG or RUN arguments");
            goto done;
        }
        if (o.update_rig) {
            status = amb_env_usage(env, "identify", "--update-rig needs RIG and runs, not "
                                   "--pairs");
            goto done;
        }
        if (o.axes == 3)
            snprintf(o.axis_label, sizeof o.axis_label, "-");
        status = run_pairs(&o, env);
        goto done;
    }
    if (argc - optind < 2) {
        status = amb_env_usage(env, "identify", "expected RIG and at least one RUN (or "
                               "--pairs); see 'ambkit help identify'");
        goto done;
    }
    o.rig_path = argv[optind];
    o.run_paths = (const char *const *)argv + optind + 1;
    o.nrun = (size_t)(argc - optind - 1);
    cli_progress prog;
    cli_progress_start(&prog, env->err, o.quiet);
    o.progress = &prog;
    status = identify_logs(&o, env);
    cli_progress_end(&prog);
done:
    identify_opts_release(&o);
    return status;
}
