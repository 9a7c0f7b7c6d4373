/* cmd_balance.c - `ambkit balance`: influence-coefficient balancing corrections with
 * Gram-Schmidt elimination of non-independent planes (thesis 5.2, Appendix E), least
 * squares or minimax, mass limits, and the split into balancing holes. */
#include <errno.h>
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bal_polar.h"
#include "bal_problem.h"
#include "bal_runs.h"
#include "cli_units.h"
#include "commands.h"
#include "ic_holes.h"
#include "ic_json.h"
#include "ic_minmax.h"
#include "ic_predict.h"
#include "ic_rank.h"
#include "ic_solve.h"
#include "qty.h"
#include "rig.h"

const char cmd_balance_help[] =
    "usage: ambkit balance --problem FILE.yaml [options]\n"
    "   or: ambkit balance RIG --ref REF.log --trial P=7g@45:T.log ... --speeds S1,S2,...\n"
    "                      [--revs 20] [--speed-tol 5] [options]\n"
    "\n"
    "Compute balancing corrections by the influence-coefficient method (thesis 5.2 and\n"
    "Appendix E). The planes are ranked by Gram-Schmidt orthogonalisation (Darlow): each\n"
    "plane's significance factor is the part of its influence column that the planes\n"
    "before it cannot produce (1: independent, 0: a combination of them); planes below\n"
    "the threshold are dropped. The correction C (the mass to ADD, a mass m at angle\n"
    "alpha being m e^{i alpha}, alpha from the zero mark in the direction of rotation)\n"
    "minimises the residual vibration |V + beta C| over all points (least squares, eq.\n"
    "E.14; the thesis' W solving beta W = V is -C) or its largest amplitude (minimax).\n"
    "Each correction is split into the plane's balancing holes, and the residual at\n"
    "every point is predicted before and after that rounding.\n"
    "\n"
    "The problem file (YAML, see docs/balance.md) holds planes (names, or mappings with\n"
    "holes, radius, hole0_angle, correction_max), optional points (row names), influence\n"
    "(one row per point, one \"amplitude@degrees\" per plane: vibration per gram, in\n"
    "influence_unit, default um/g) and vibration (one \"amplitude@degrees\" per point, in\n"
    "vibration_unit, default um); optional weights and max_mass.\n"
    "\n"
    "From rig logs: RIG is the rig description (YAML, docs/rig.md; its planes give the\n"
    "holes and correction_max). Each log (.csv, .mat, .amb) needs the keyphasor. From\n"
    "each log the --revs revolutions nearest each speed are averaged (constant-speed\n"
    "logs or run-ups); the rows are speeds x the x and y channels of every sensor\n"
    "station. beta_j = (V_trial_j - V_ref) / W_trial_j (thesis eq. E.9) for each plane\n"
    "with a --trial; with --coefficients F.json (trim run) no trial is needed, and the\n"
    "correction is for the vibration of --ref.\n"
    "\n"
    "options:\n"
    "  --problem FILE         the problem file\n"
    "  --ref LOG[,LOG...]     rig mode: the run to correct (reference run); a run may\n"
    "                         be several logs (one per speed, say), comma separated\n"
    "  --trial P=M@A:LOG[,LOG...]  rig mode: the run with trial mass M (grams: 7g) at A\n"
    "                         degrees on plane P; once per plane\n"
    "  --speeds S1,S2,...     rig mode: balancing speeds (rpm, rad/s or Hz; bare: rpm)\n"
    "  --revs N               rig mode: revolutions averaged per speed (default 20)\n"
    "  --speed-tol PCT        rig mode: use revolutions within PCT % of each speed\n"
    "                         (default 5)\n"
    "  --threshold X          drop planes whose significance factor is below X\n"
    "                         (a number in [0, 1]; default 0.2)\n"
    "  --keep-all             report the factors but drop no plane\n"
    "  --order P1,P2,...      rank the planes in this order (all planes, by name) instead\n"
    "                         of largest influence norm first\n"
    "  --objective ls|minmax  least squares (default) or minimise the largest residual\n"
    "  --max-mass P=M,...     limit the correction of plane P to M (grams: \"10g\", \"10\")\n"
    "  --masses M1,M2,...     balancing masses available (grams): each correction is\n"
    "                         rounded to the best pair of holes and masses; default: the\n"
    "                         exact split between the two holes either side\n"
    "  --weights W1,W2,...    one weight >= 0 per point, or POINT=W pairs (others 1)\n"
    "  --coefficients F.json  influence coefficients from a file saved earlier (trim run);\n"
    "                         replaces the influence of the problem file\n"
    "  --save-coefficients F.json  save the influence coefficients (all planes)\n"
    "  --force                overwrite the file of --save-coefficients\n"
    "  --json                 one JSON document instead of the tables\n"
    "  -h, --help             this text\n"
    "\n"
    "Planes are numbered as in the file; holes from 0 (hole 0 at hole0_angle).\n"
    "Exit: 0 done, 1 usage, 2 bad input (file:line:column), 3 internal failure.\n"
    "\n"
    "examples:\n"
    "  ambkit balance --problem tests/data/balance-thesis-e26.yaml --masses 0.5g,1g,2g\n"
    "  ambkit balance samples/bath-rig.yaml --ref ref.csv --trial disk1=7g@0:t1.csv \\\n"
    "      --trial disk3=7g@30:t3.csv --speeds 2000,2400,3500 --save-coefficients ic.json\n";

#define DEG (180.0 / M_PI)
#define UM 1e-6              /* m per um */
#define GRAM 1e-3            /* kg per g */
#define UMG (UM / GRAM)      /* m/kg per um/g */
#define RPM (60.0 / (2 * M_PI))

enum { OPT_PROBLEM = 256, OPT_THRESHOLD, OPT_KEEPALL, OPT_ORDER, OPT_OBJECTIVE, OPT_MAXMASS,
       OPT_MASSES, OPT_WEIGHTS, OPT_COEF, OPT_SAVE, OPT_FORCE, OPT_JSON, OPT_REF, OPT_TRIAL,
       OPT_SPEEDS, OPT_REVS, OPT_SPEEDTOL };

#define TRIALS_MAX 64

typedef struct args {
    const char *problem, *order, *maxmass, *masses, *weights, *coef, *save;
    const char *rig, *ref, *speeds, *trial[TRIALS_MAX];
    size_t ntrial;
    long revs;
    double threshold, speed_tol;
    int keep_all, minmax, force, json;
    const char *source;         /* what the report names: the problem file or the rig */
} args;

/* rig mode: what each log gave */
typedef struct run_report {
    const char *log;
    long plane;                 /* -1: the reference run */
    double complex w;           /* kg, trial mass */
    bal_runs_speed *sp;         /* nspeed */
    key_faults kf;              /* the run's key faults and scatter */
} run_report;

typedef struct runs {
    size_t nrun, nspeed;
    run_report *run;
} runs;

/* everything the report needs, computed before anything is printed */
typedef struct result {
    ic_rank *rank;
    double complex *c;          /* nplane, kg (0 for dropped planes) */
    double complex *placed;     /* nplane, kg: after the split into holes */
    ic_split *split;            /* nplane */
    double complex *r, *rh;     /* nrow, m: residual after C, after the holes */
    double *pct, *pcth;         /* nrow, % of |v| */
    ic_predict_sum sum, sumh;
    ic_solve_info info;
    int solve_rc;               /* AMB_OK or AMB_WCOND */
} result;

static void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) {
        fprintf(stderr, "ambkit: out of memory\n");
        exit(EXIT_INTERNAL);
    }
    return p;
}

/* --- options ------------------------------------------------------------------------ */

/* grams: "10g", "10 g", "0.01kg", or a bare number of grams */
static int parse_mass(const char *s, double *kg, char *err, size_t errlen)
{
    char *end;
    double x = strtod(s, &end);
    if (end != s && *end == '\0') {
        *kg = x * GRAM;
        return isfinite(x) ? 0 : -1;
    }
    return qty_parse(s, "kg", kg, err, errlen);
}

static long plane_index(const bal_problem *p, const char *name, size_t len)
{
    for (size_t j = 0; j < p->nplane; j++)
        if (strlen(p->plane[j].name) == len && strncmp(p->plane[j].name, name, len) == 0)
            return (long)j;
    return -1;
}

/* split "a,b,c" in place; returns the count (at most max) */
static size_t split_list(char *s, char **item, size_t max)
{
    size_t n = 0;
    for (char *tok = strtok(s, ","); tok && n < max; tok = strtok(NULL, ","))
        item[n++] = tok;
    return n;
}

static int bad_option(const amb_env *env, const char *opt, const char *fmt, const char *what)
{
    fprintf(env->err, "%s balance: %s: ", env->argv0, opt);
    fprintf(env->err, fmt, what);
    fprintf(env->err, "\n");
    return EXIT_INPUT;
}

static int apply_order(const amb_env *env, const bal_problem *p, const char *text, size_t *order)
{
    char *buf = xcalloc(strlen(text) + 1, 1), *item[64];
    strcpy(buf, text);
    size_t n = split_list(buf, item, 64);
    int *seen = xcalloc(p->nplane, sizeof *seen), rc = EXIT_DONE;
    if (n != p->nplane)
        rc = bad_option(env, "--order", "%s; expected every plane once", "wrong number of planes");
    for (size_t k = 0; rc == EXIT_DONE && k < n; k++) {
        long j = plane_index(p, item[k], strlen(item[k]));
        if (j < 0)
            rc = bad_option(env, "--order", "no plane named '%s'", item[k]);
        else if (seen[j]++)
            rc = bad_option(env, "--order", "plane '%s' given twice", item[k]);
        else
            order[k] = (size_t)j;
    }
    free(seen);
    free(buf);
    return rc;
}

static int apply_max_mass(const amb_env *env, bal_problem *p, const char *text)
{
    char *buf = xcalloc(strlen(text) + 1, 1), *item[64], err[200];
    strcpy(buf, text);
    size_t n = split_list(buf, item, 64);
    int rc = EXIT_DONE;
    for (size_t k = 0; rc == EXIT_DONE && k < n; k++) {
        char *eq = strchr(item[k], '=');
        long j = eq ? plane_index(p, item[k], (size_t)(eq - item[k])) : -1;
        double kg;
        if (!eq)
            rc = bad_option(env, "--max-mass", "'%s'; expected PLANE=MASS such as disk1=10g",
                            item[k]);
        else if (j < 0)
            rc = bad_option(env, "--max-mass", "'%s': no such plane", item[k]);
        else if (parse_mass(eq + 1, &kg, err, sizeof err) != 0 || !(kg > 0))
            rc = bad_option(env, "--max-mass", "'%s'; expected a mass > 0 such as 10g", item[k]);
        else
            p->max_mass[j] = kg;
    }
    free(buf);
    return rc;
}

static int parse_masses(const amb_env *env, const char *text, double **out, size_t *n)
{
    char *buf = xcalloc(strlen(text) + 1, 1), *item[64], err[200];
    strcpy(buf, text);
    *n = split_list(buf, item, 64);
    *out = xcalloc(*n, sizeof **out);
    int rc = EXIT_DONE;
    for (size_t k = 0; rc == EXIT_DONE && k < *n; k++)
        if (parse_mass(item[k], &(*out)[k], err, sizeof err) != 0 || !((*out)[k] > 0))
            rc = bad_option(env, "--masses", "'%s'; expected masses > 0 such as 1g,2g,5g",
                            item[k]);
    free(buf);
    return rc;
}

static int apply_weights(const amb_env *env, bal_problem *p, const char *text)
{
    char *buf = xcalloc(strlen(text) + 1, 1), **item = xcalloc(p->nrow + 1, sizeof *item);
    strcpy(buf, text);
    size_t n = split_list(buf, item, p->nrow + 1);
    int rc = EXIT_DONE, pairs = strchr(text, '=') != NULL;
    if (!p->weight)
        p->weight = xcalloc(p->nrow, sizeof *p->weight);
    if (pairs)
        for (size_t i = 0; i < p->nrow; i++)
            p->weight[i] = 1;
    else if (n != p->nrow)
        rc = bad_option(env, "--weights", "%s; expected one weight per point, or POINT=W",
                        "wrong number of weights");
    for (size_t k = 0; rc == EXIT_DONE && k < n; k++) {
        char *eq = strchr(item[k], '='), *num = eq ? eq + 1 : item[k], *end;
        size_t i = k;
        if (pairs) {
            if (!eq) {
                rc = bad_option(env, "--weights", "'%s'; expected POINT=W", item[k]);
                break;
            }
            *eq = 0;
            for (i = 0; i < p->nrow && strcmp(p->point[i], item[k]) != 0; i++)
                ;
            if (i == p->nrow) {
                rc = bad_option(env, "--weights", "no point named '%s'", item[k]);
                break;
            }
        }
        double w = strtod(num, &end);
        if (end == num || *end || !(w >= 0) || !isfinite(w))
            rc = bad_option(env, "--weights", "'%s'; expected a number >= 0", num);
        else
            p->weight[i] = w;
    }
    free(item);
    free(buf);
    return rc;
}

/* Influence coefficients from --coefficients: the planes must be the problem's (same
 * names, any order) and the rows as many as the points. */
static int load_coefficients(const amb_env *env, bal_problem *p, const char *path)
{
    amb_diag d;
    ic_json_doc *doc = NULL;
    amb_diag_init(&d, path);
    int rc = ic_json_load(path, &doc, &d);
    if (rc != AMB_OK)
        return amb_env_fail(env, rc, &d);
    if (doc->beta->nrow != p->nrow) {
        amb_diag_set(&d, 0, 0, "%zu rows of influence coefficients; expected one per point "
                     "of the problem (%zu)", doc->beta->nrow, p->nrow);
        ic_json_free(doc);
        return amb_env_fail(env, AMB_EINPUT, &d);
    }
    ic_matrix *b = NULL;
    if (ic_matrix_create(p->nrow, p->nplane, &b) != AMB_OK) {
        ic_json_free(doc);
        return amb_env_fail(env, AMB_ENOMEM, NULL);
    }
    for (size_t j = 0; j < p->nplane; j++) {
        size_t k = 0;
        while (k < doc->beta->nplane && strcmp(doc->plane[k], p->plane[j].name) != 0)
            k++;
        if (k == doc->beta->nplane) {
            amb_diag_set(&d, 0, 0, "no influence coefficients for plane '%s'; expected the "
                         "problem's planes", p->plane[j].name);
            ic_json_free(doc);
            ic_matrix_free(b);
            return amb_env_fail(env, AMB_EINPUT, &d);
        }
        memcpy(b->a + j * p->nrow, doc->beta->a + k * p->nrow, p->nrow * sizeof *b->a);
    }
    ic_matrix_free(p->beta);
    p->beta = b;
    ic_json_free(doc);
    return EXIT_DONE;
}

static int save_coefficients(const amb_env *env, const bal_problem *p, const char *path,
                             int force)
{
    struct stat st;
    amb_diag d;
    amb_diag_init(&d, path);
    if (!force && stat(path, &st) == 0) {
        amb_diag_set(&d, 0, 0, "file exists; expected a new file name, or --force");
        return amb_env_fail(env, AMB_EINPUT, &d);
    }
    const char **planes = xcalloc(p->nplane, sizeof *planes);
    const char **rows = xcalloc(p->nrow, sizeof *rows);
    for (size_t j = 0; j < p->nplane; j++)
        planes[j] = p->plane[j].name;
    for (size_t i = 0; i < p->nrow; i++)
        rows[i] = p->point[i];
    int rc = ic_json_save(path, p->beta, planes, rows, &d);
    free(rows);
    free(planes);
    return rc == AMB_OK ? EXIT_DONE : amb_env_fail(env, rc, &d);
}

/* --- rig mode: the problem from logs ------------------------------------------------ */

static void runs_release(runs *rs)
{
    for (size_t k = 0; rs->run && k < rs->nrun; k++) {
        free(rs->run[k].sp);
        key_faults_release(&rs->run[k].kf);
    }
    free(rs->run);
}

/* "disk1=7g@45:T1.log" */
static int parse_trial(const amb_env *env, const rig *r, const char *text, long *plane,
                       double complex *w, const char **log)
{
    char err[200], mass[64];
    const char *eq = strchr(text, '='), *at = eq ? strchr(eq, '@') : NULL;
    const char *colon = at ? strchr(at, ':') : NULL;
    if (!eq || !at || !colon || colon[1] == '\0' || (size_t)(colon - eq - 1) >= sizeof mass)
        return bad_option(env, "--trial", "'%s'; expected PLANE=MASS@DEG:LOG such as "
                          "disk1=7g@45:t1.csv", text);
    *plane = -1;
    for (size_t j = 0; j < r->nplane; j++)
        if (strlen(r->plane[j].name) == (size_t)(eq - text) &&
            strncmp(r->plane[j].name, text, (size_t)(eq - text)) == 0)
            *plane = (long)j;
    if (*plane < 0)
        return bad_option(env, "--trial", "'%s': no such plane in the rig", text);
    memcpy(mass, eq + 1, (size_t)(colon - eq - 1));
    mass[colon - eq - 1] = '\0';
    double kg, rad;
    if (cli_mass_angle(mass, &kg, &rad, err, sizeof err) != 0 || !(kg > 0))
        return bad_option(env, "--trial", "%s", err[0] ? err : "expected a mass > 0");
    *w = kg * cexp(I * rad);                    /* W = m e^{i alpha} */
    *log = colon + 1;
    return EXIT_DONE;
}

static int parse_speeds(const amb_env *env, const char *text, double **out, size_t *n)
{
    char *buf = xcalloc(strlen(text) + 1, 1), *item[256], err[200];
    strcpy(buf, text);
    *n = split_list(buf, item, 256);
    *out = xcalloc(*n, sizeof **out);
    int rc = *n ? EXIT_DONE : bad_option(env, "--speeds", "%s", "expected speeds such as "
                                         "2000rpm,2400rpm");
    for (size_t k = 0; rc == EXIT_DONE && k < *n; k++)
        if (cli_speed(item[k], "rpm", &(*out)[k], err, sizeof err) != 0 || !((*out)[k] > 0))
            rc = bad_option(env, "--speeds", "%s", err);
    free(buf);
    return rc;
}

static int rig_problem(const amb_env *env, const args *a, bal_problem **out, runs *rs)
{
    rig *r = NULL;
    bal_problem *p = NULL;
    double *speed = NULL;
    double complex *vt = NULL;
    ic_json_doc *doc = NULL;
    size_t nspeed = 0;
    amb_diag d;
    amb_diag_init(&d, a->rig);
    int rc = rig_load(a->rig, &r, &d);
    if (rc != AMB_OK)
        return amb_env_fail(env, rc, &d);
    if ((rc = parse_speeds(env, a->speeds, &speed, &nspeed)) != EXIT_DONE)
        goto done;
    size_t nchan = 2 * r->map.nstation, nrow = nspeed * nchan;
    if (nchan == 0) {
        amb_diag_set(&d, 0, 0, "the rig has no sensor stations; expected sensors");
        rc = amb_env_fail(env, AMB_EINPUT, &d);
        goto done;
    }
    p = xcalloc(1, sizeof *p);
    rs->nspeed = nspeed;
    rs->run = xcalloc(a->ntrial + 1, sizeof *rs->run);

    /* planes: those with a trial, in the order given; or the coefficient file's */
    size_t np = a->ntrial;
    if (!np) {
        amb_diag_init(&d, a->coef);
        if ((rc = ic_json_load(a->coef, &doc, &d)) != AMB_OK) {
            rc = amb_env_fail(env, rc, &d);
            goto done;
        }
        np = doc->beta->nplane;
    }
    p->plane = xcalloc(np, sizeof *p->plane);
    p->max_mass = xcalloc(np, sizeof *p->max_mass);
    double complex *w = xcalloc(np ? np : 1, sizeof *w);
    const char **tlog = xcalloc(np ? np : 1, sizeof *tlog);
    for (size_t k = 0; k < np; k++) {
        long j = -1;
        if (a->ntrial) {
            if ((rc = parse_trial(env, r, a->trial[k], &j, &w[k], &tlog[k])) != EXIT_DONE)
                break;
            for (size_t q = 0; q < k; q++)
                if (strcmp(p->plane[q].name, r->plane[j].name) == 0) {
                    rc = bad_option(env, "--trial", "plane '%s' has two trial runs",
                                    r->plane[j].name);
                    break;
                }
            if (rc != EXIT_DONE)
                break;
        } else {
            for (size_t q = 0; q < r->nplane; q++)
                if (strcmp(r->plane[q].name, doc->plane[k]) == 0)
                    j = (long)q;
            if (j < 0) {
                amb_diag_init(&d, a->coef);
                amb_diag_set(&d, 0, 0, "plane '%s' is not a plane of the rig %s",
                             doc->plane[k], a->rig);
                rc = amb_env_fail(env, AMB_EINPUT, &d);
                break;
            }
        }
        p->plane[k] = r->plane[j];
        p->max_mass[k] = r->plane[j].corr_max;
    }
    p->nplane = np;
    if (rc != EXIT_DONE) {
        free(w);
        free(tlog);
        goto done;
    }

    p->nrow = nrow;
    p->point = xcalloc(nrow, sizeof *p->point);
    for (size_t sp = 0; sp < nspeed; sp++)
        for (size_t c = 0; c < nchan; c++) {
            const acq_station *st = &r->map.station[c / 2];
            snprintf(p->point[sp * nchan + c], sizeof p->point[0], "%.6grpm %.30s",
                     speed[sp] * 60 / (2 * M_PI), c % 2 ? st->ychan : st->xchan);
        }
    p->v = xcalloc(nrow, sizeof *p->v);
    p->vib_unit = UM;
    snprintf(p->vib_unit_name, sizeof p->vib_unit_name, "um");
    vt = xcalloc(nrow * (a->ntrial ? a->ntrial : 1), sizeof *vt);
    for (size_t k = 0; k <= a->ntrial; k++) {
        run_report *rr = &rs->run[rs->nrun++];
        rr->log = k == 0 ? a->ref : tlog[k - 1];
        rr->plane = k == 0 ? -1 : (long)(k - 1);
        rr->w = k == 0 ? 0 : w[k - 1];
        rr->sp = xcalloc(nspeed, sizeof *rr->sp);
        int st = bal_runs_log_kf(r, rr->log, speed, nspeed, (size_t)a->revs, a->speed_tol,
                                 k == 0 ? p->v : vt + (k - 1) * nrow, rr->sp, &rr->kf, &d);
        if (st != AMB_OK) {
            rc = amb_env_fail(env, st, &d);
            break;
        }
    }
    if (rc == EXIT_DONE && a->ntrial) {
        amb_diag_init(&d, a->rig);
        int st = ic_matrix_from_runs(nrow, np, p->v, vt, w, &p->beta, &d);
        if (st != AMB_OK)
            rc = amb_env_fail(env, st, &d);
    }
    if (rc == EXIT_DONE && doc) {           /* trim run: the saved coefficients */
        if (doc->beta->nrow != nrow) {
            amb_diag_init(&d, a->coef);
            amb_diag_set(&d, 0, 0, "%zu rows; expected %zu (%zu speeds x %zu channels)",
                         doc->beta->nrow, nrow, nspeed, nchan);
            rc = amb_env_fail(env, AMB_EINPUT, &d);
        }
        for (size_t i = 0; rc == EXIT_DONE && i < nrow; i++)
            if (strcmp(doc->row[i], p->point[i]) != 0) {
                amb_diag_init(&d, a->coef);
                amb_diag_set(&d, 0, 0, "row %zu is '%s'; expected '%s' (same speeds and "
                             "channels as the saved run)", i + 1, doc->row[i], p->point[i]);
                rc = amb_env_fail(env, AMB_EINPUT, &d);
            }
        if (rc == EXIT_DONE && ic_matrix_weighted(doc->beta, NULL, &p->beta) != AMB_OK)
            rc = amb_env_fail(env, AMB_ENOMEM, NULL);     /* a copy of the saved beta */
    }
    free(w);
    free(tlog);
done:
    ic_json_free(doc);
    free(vt);
    free(speed);
    rig_free(r);
    if (rc == EXIT_DONE)
        *out = p;
    else
        bal_problem_free(p);
    return rc;
}

/* --- the computation ---------------------------------------------------------------- */

static void result_release(result *res)
{
    ic_rank_free(res->rank);
    free(res->c);
    free(res->placed);
    free(res->split);
    free(res->r);
    free(res->rh);
    free(res->pct);
    free(res->pcth);
}

static int compute(const amb_env *env, const bal_problem *p, const args *a,
                   const size_t *order, const double *masses, size_t nmass, result *res)
{
    size_t np = p->nplane, nr = p->nrow;
    amb_diag d;
    amb_diag_init(&d, a->source);
    int rc = ic_rank_planes(p->beta, p->weight, order, a->threshold, a->keep_all, &res->rank, &d);
    if (rc != AMB_OK)
        return amb_env_fail(env, rc, &d);
    res->c = xcalloc(np, sizeof *res->c);
    res->placed = xcalloc(np, sizeof *res->placed);
    res->split = xcalloc(np, sizeof *res->split);
    res->r = xcalloc(nr, sizeof *res->r);
    res->rh = xcalloc(nr, sizeof *res->rh);
    res->pct = xcalloc(nr, sizeof *res->pct);
    res->pcth = xcalloc(nr, sizeof *res->pcth);

    ic_matrix *sub = NULL;
    double complex *cs = xcalloc(np, sizeof *cs);
    double *lim = xcalloc(np, sizeof *lim);
    if ((rc = ic_matrix_select(p->beta, res->rank->keep, &sub)) != AMB_OK) {
        free(cs);
        free(lim);
        return amb_env_fail(env, rc, NULL);
    }
    for (size_t j = 0, k = 0; j < np; j++)
        if (res->rank->keep[j])
            lim[k++] = p->max_mass[j];
    ic_solve_opts o = { .weight = p->weight, .max_mass = lim };
    rc = a->minmax ? ic_minmax_solve(sub, p->v, &o, cs, &res->info)
                   : ic_solve_ls(sub, p->v, &o, cs, &res->info);
    ic_matrix_free(sub);
    free(lim);
    if (rc < 0) {
        free(cs);
        if (rc == AMB_ESINGULAR) {
            amb_diag_set(&d, 0, 0, "the kept planes' influence columns are not independent; "
                         "expected independent planes: drop --keep-all, raise --threshold, "
                         "or give --max-mass for every plane");
            amb_env_fail(env, AMB_EINPUT, &d);
            return EXIT_INPUT;
        }
        return amb_env_fail(env, rc, NULL);
    }
    res->solve_rc = rc;
    for (size_t j = 0, k = 0; j < np; j++)
        res->c[j] = res->rank->keep[j] ? cs[k++] : 0;
    free(cs);

    for (size_t j = 0; j < np; j++) {
        ic_holes_split(&p->plane[j], res->c[j], masses, nmass, &res->split[j]);
        res->placed[j] = res->split[j].placed;
    }
    ic_predict_rows(p->beta, p->v, res->c, res->r, res->pct, &res->sum);
    ic_predict_rows(p->beta, p->v, res->placed, res->rh, res->pcth, &res->sumh);
    return EXIT_DONE;
}

/* --- reports ------------------------------------------------------------------------ */

static const char *fmt_cond(double c, char *buf, size_t n)
{
    if (isinf(c))
        snprintf(buf, n, "inf (singular)");
    else
        snprintf(buf, n, "%.4g", c);
    return buf;
}

static void print_split(FILE *f, const ic_split *s, double complex c)
{
    if (s->nused == 0) {
        fprintf(f, "nothing");
        return;
    }
    for (size_t k = 0; k < s->nused; k++) {
        if (k)
            fprintf(f, " + ");
        if (s->hole[k] >= 0)
            fprintf(f, "hole %ld: %.3f g @ %.1f deg", s->hole[k], s->mass[k] / GRAM,
                    s->angle[k] * DEG);
        else
            fprintf(f, "%.3f g @ %.1f deg", s->mass[k] / GRAM, s->angle[k] * DEG);
    }
    fprintf(f, "   error %.3f g (%.1f %% of the correction)", s->err / GRAM,
            cabs(c) > 0 ? 100 * s->err / cabs(c) : 0.0);
}

static void print_runs(FILE *f, const bal_problem *p, const runs *rs)
{
    if (!rs->nrun)
        return;
    fprintf(f, "\nruns (1X of the revolutions nearest each speed, averaged)\n");
    fprintf(f, "  run        trial                     speed [rpm]  revs  mean [rpm]  "
               "worst [rpm off]  log\n");
    for (size_t k = 0; k < rs->nrun; k++) {
        const run_report *rr = &rs->run[k];
        char trial[96] = "reference";
        if (rr->plane >= 0)
            snprintf(trial, sizeof trial, "%s %.3f g @ %.1f deg", p->plane[rr->plane].name,
                     cabs(rr->w) / GRAM, bal_polar_deg(rr->w));
        for (size_t s = 0; s < rs->nspeed; s++)
            fprintf(f, "  %-10s %-25s %11.1f  %4zu  %10.2f  %15.2f  %s\n",
                    s ? "" : (rr->plane < 0 ? "reference" : "trial"), s ? "" : trial,
                    rr->sp[s].target * RPM, rr->sp[s].nrev, rr->sp[s].mean * RPM,
                    rr->sp[s].worst * RPM, s ? "" : rr->log);
    }
    for (size_t k = 0; k < rs->nrun; k++)
        key_faults_print_run(f, k + 1, &rs->run[k].kf);
}

static void print_table(FILE *f, const bal_problem *p, const args *a, const runs *rs,
                        const result *res)
{
    const ic_rank *rk = res->rank;
    char b1[32], b2[32];
    fprintf(f, "balance      %s\n", a->source);
    fprintf(f, "problem      %zu points x %zu planes; objective %s%s\n", p->nrow, p->nplane,
            a->minmax ? "minmax (largest residual)" : "least squares",
            p->weight ? ", weighted" : "");
    print_runs(f, p, rs);
    fprintf(f, "\nplane ranking (Gram-Schmidt, %s, threshold %.3g)\n",
            a->order ? "given order" : "largest norm first", rk->threshold);
    fprintf(f, "  rank  plane            |beta| [um/g]  factor  kept\n");
    for (size_t k = 0; k < rk->nplane; k++) {
        size_t j = rk->order[k];
        fprintf(f, "  %4zu  %-16s %13.4g  %6.3f  %s\n", k + 1, p->plane[j].name,
                rk->norm[j] / UMG, rk->factor[j], rk->keep[j] ? "yes" : "no (dropped)");
    }
    fprintf(f, "condition number of beta: %s with all planes, %s with the kept planes\n",
            fmt_cond(rk->cond_all, b1, sizeof b1), fmt_cond(rk->cond_kept, b2, sizeof b2));

    fprintf(f, "\ncorrection (mass to add; the thesis' W is its negative)\n");
    fprintf(f, "  plane            mass [g]  angle [deg]  limit [g]  unbalance [g mm]\n");
    for (size_t j = 0; j < p->nplane; j++) {
        char lim[24] = "-", gmm[24] = "-";
        if (p->max_mass[j] > 0)
            snprintf(lim, sizeof lim, "%.3f", p->max_mass[j] / GRAM);
        if (p->plane[j].hole_radius > 0)
            snprintf(gmm, sizeof gmm, "%.2f", cabs(res->c[j]) / GRAM *
                     p->plane[j].hole_radius * 1e3);
        if (!rk->keep[j])
            fprintf(f, "  %-16s %8s  %11s  %9s  %16s  (dropped)\n", p->plane[j].name, "-",
                    "-", lim, "-");
        else
            fprintf(f, "  %-16s %8.3f  %11.1f  %9s  %16s\n", p->plane[j].name,
                    cabs(res->c[j]) / GRAM, bal_polar_deg(res->c[j]), lim, gmm);
    }
    fprintf(f, "\nsplit into balancing holes (%s; holes from 0)\n", a->masses ?
            "best pair of holes and masses from --masses" : "exact, between neighbouring holes");
    for (size_t j = 0; j < p->nplane; j++) {
        if (!rk->keep[j])
            continue;
        fprintf(f, "  %-16s ", p->plane[j].name);
        print_split(f, &res->split[j], res->c[j]);
        fprintf(f, "\n");
    }
    const char *meth = res->info.method == IC_METHOD_CONE ? "cone (barrier)" : "zgelsd (SVD)";
    fprintf(f, "solver: %s", meth);
    if (res->info.method == IC_METHOD_SVD)
        fprintf(f, ", rank %d", res->info.rank);
    else
        fprintf(f, ", %d centring steps, %d Newton steps, optimality gap <= %.3g um",
                res->info.outer, res->info.newton, res->info.gap / UM);
    if (res->info.nactive)
        fprintf(f, ", %zu plane(s) at the mass limit", res->info.nactive);
    if (a->minmax)
        fprintf(f, ", %zu point(s) share the largest residual %.4g um", res->info.nequal,
                res->info.max_resid / UM);
    fprintf(f, "\n");
    if (res->solve_rc == AMB_WCOND)
        fprintf(f, "warning: rounding stopped the cone method before its gap target\n");

    fprintf(f, "\nresidual vibration (%s)\n", "predicted: V + beta C");
    fprintf(f, "  point              before [um @ deg]     after [um]  after [%%]  "
               "holes [um]  holes [%%]\n");
    for (size_t i = 0; i < p->nrow; i++)
        fprintf(f, "  %-18s %10.3f @ %6.1f  %10.3f  %9.1f  %10.3f  %9.1f\n", p->point[i],
                cabs(p->v[i]) / UM, bal_polar_deg(p->v[i]), cabs(res->r[i]) / UM, res->pct[i],
                cabs(res->rh[i]) / UM, res->pcth[i]);
    fprintf(f, "  %-18s %10.3f %8s  %10.3f  %9.1f  %10.3f  %9.1f\n", "largest",
            res->sum.max_before / UM, "", res->sum.max_after / UM,
            100 * res->sum.max_after / res->sum.max_before, res->sumh.max_after / UM,
            100 * res->sumh.max_after / res->sum.max_before);
    fprintf(f, "  %-18s %10.3f %8s  %10.3f  %9.1f  %10.3f  %9.1f\n", "rms",
            res->sum.rms_before / UM, "", res->sum.rms_after / UM,
            100 * res->sum.rms_after / res->sum.rms_before, res->sumh.rms_after / UM,
            100 * res->sumh.rms_after / res->sum.rms_before);
}

static json_t *jnum(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

static json_t *jvec(double complex z, double unit, const char *amp_key)
{
    return json_pack("{s:o, s:o, s:o, s:o}", amp_key, jnum(cabs(z) / unit), "deg",
                     jnum(bal_polar_deg(z)), "re", jnum(creal(z) / unit), "im",
                     jnum(cimag(z) / unit));
}

static int print_json(FILE *f, const bal_problem *p, const args *a, const runs *rs,
                      const result *res)
{
    const ic_rank *rk = res->rank;
    json_t *root = json_object(), *planes = json_array(), *rows = json_array();
    json_t *order = json_array();
    for (size_t k = 0; k < rk->nplane; k++)
        json_array_append_new(order, json_string(p->plane[rk->order[k]].name));
    for (size_t j = 0; j < p->nplane; j++) {
        const ic_split *s = &res->split[j];
        json_t *holes = json_array();
        for (size_t k = 0; k < s->nused; k++)
            json_array_append_new(holes, json_pack("{s:o, s:o, s:o}", "hole",
                                  s->hole[k] >= 0 ? json_integer(s->hole[k]) : json_null(),
                                  "mass_g", jnum(s->mass[k] / GRAM), "angle_deg",
                                  jnum(s->angle[k] * DEG)));
        json_t *pl = json_pack("{s:s, s:o, s:o, s:b, s:o, s:o}", "name", p->plane[j].name,
                               "norm_um_per_g", jnum(rk->norm[j] / UMG), "factor",
                               jnum(rk->factor[j]), "kept", rk->keep[j],
                               "correction", jvec(res->c[j], GRAM, "mass_g"),
                               "max_mass_g", p->max_mass[j] > 0 ?
                               jnum(p->max_mass[j] / GRAM) : json_null());
        json_object_set_new(pl, "split", json_pack("{s:o, s:o, s:o}", "masses", holes,
                            "placed", jvec(s->placed, GRAM, "mass_g"),
                            "error_g", jnum(s->err / GRAM)));
        json_array_append_new(planes, pl);
    }
    for (size_t i = 0; i < p->nrow; i++) {
        json_t *row = json_pack("{s:s, s:o, s:o, s:o}", "point", p->point[i],
                                "before", jvec(p->v[i], UM, "amp_um"),
                                "after", jvec(res->r[i], UM, "amp_um"),
                                "after_holes", jvec(res->rh[i], UM, "amp_um"));
        json_object_set_new(json_object_get(row, "after"), "pct", jnum(res->pct[i]));
        json_object_set_new(json_object_get(row, "after_holes"), "pct", jnum(res->pcth[i]));
        if (p->weight)
            json_object_set_new(row, "weight", jnum(p->weight[i]));
        json_array_append_new(rows, row);
    }
    json_object_set_new(root, "mode", json_string(a->problem ? "problem" : "rig"));
    json_object_set_new(root, "source", json_string(a->source));
    json_object_set_new(root, "objective", json_string(a->minmax ? "minmax" : "ls"));
    json_object_set_new(root, "ranking", json_pack("{s:o, s:s, s:o, s:o, s:o}", "order", order,
                        "order_by", a->order ? "given" : "norm", "threshold",
                        jnum(rk->threshold), "cond_all", jnum(rk->cond_all), "cond_kept",
                        jnum(rk->cond_kept)));
    json_object_set_new(root, "planes", planes);
    json_object_set_new(root, "residual", rows);
    if (rs->nrun) {
        json_t *jr = json_array();
        for (size_t k = 0; k < rs->nrun; k++) {
            const run_report *rr = &rs->run[k];
            json_t *sp = json_array();
            for (size_t s = 0; s < rs->nspeed; s++)
                json_array_append_new(sp, json_pack("{s:o, s:i, s:o, s:o}", "target_rpm",
                                      jnum(rr->sp[s].target * RPM), "revs", (int)rr->sp[s].nrev,
                                      "mean_rpm", jnum(rr->sp[s].mean * RPM), "worst_rpm_off",
                                      jnum(rr->sp[s].worst * RPM)));
            json_t *one = json_pack("{s:s, s:o, s:o, s:o}", "log", rr->log, "speeds", sp,
                                    "key_faults", key_faults_json_or_null(&rr->kf), "trial",
                                    rr->plane < 0 ? json_null() :
                                    json_pack("{s:s, s:o, s:o}", "plane",
                                              p->plane[rr->plane].name, "mass_g",
                                              jnum(cabs(rr->w) / GRAM), "angle_deg",
                                              jnum(bal_polar_deg(rr->w))));
            json_array_append_new(jr, one);
        }
        json_object_set_new(root, "runs", jr);
    }
    json_object_set_new(root, "solver", json_pack("{s:s, s:i, s:i, s:i, s:o, s:o, s:i, s:i, s:b}",
                        "method", res->info.method == IC_METHOD_CONE ? "cone" : "zgelsd",
                        "rank", res->info.rank, "centring_steps", res->info.outer,
                        "newton_steps", res->info.newton, "gap_um", jnum(res->info.gap / UM),
                        "objective_um", jnum(res->info.objective / UM),
                        "planes_at_limit", (int)res->info.nactive,
                        "points_at_max", (int)res->info.nequal,
                        "gap_reached", res->solve_rc == AMB_OK));
    json_object_set_new(root, "summary", json_pack("{s:o, s:o, s:o, s:o, s:o, s:o}",
                        "max_before_um", jnum(res->sum.max_before / UM),
                        "max_after_um", jnum(res->sum.max_after / UM),
                        "max_after_holes_um", jnum(res->sumh.max_after / UM),
                        "rms_before_um", jnum(res->sum.rms_before / UM),
                        "rms_after_um", jnum(res->sum.rms_after / UM),
                        "rms_after_holes_um", jnum(res->sumh.rms_after / UM)));
    int rc = json_dumpf(root, f, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', f);
    json_decref(root);
    return rc == 0 ? EXIT_DONE : EXIT_INTERNAL;
}

/* --- entry -------------------------------------------------------------------------- */

static int parse_args(int argc, char **argv, const amb_env *env, args *a)
{
    static const struct option opts[] = {
        { "problem", required_argument, NULL, OPT_PROBLEM },
        { "threshold", required_argument, NULL, OPT_THRESHOLD },
        { "keep-all", no_argument, NULL, OPT_KEEPALL },
        { "order", required_argument, NULL, OPT_ORDER },
        { "objective", required_argument, NULL, OPT_OBJECTIVE },
        { "max-mass", required_argument, NULL, OPT_MAXMASS },
        { "masses", required_argument, NULL, OPT_MASSES },
        { "weights", required_argument, NULL, OPT_WEIGHTS },
        { "coefficients", required_argument, NULL, OPT_COEF },
        { "save-coefficients", required_argument, NULL, OPT_SAVE },
        { "force", no_argument, NULL, OPT_FORCE },
        { "json", no_argument, NULL, OPT_JSON },
        { "ref", required_argument, NULL, OPT_REF },
        { "trial", required_argument, NULL, OPT_TRIAL },
        { "speeds", required_argument, NULL, OPT_SPEEDS },
        { "revs", required_argument, NULL, OPT_REVS },
        { "speed-tol", required_argument, NULL, OPT_SPEEDTOL },
        { NULL, 0, NULL, 0 }
    };
    int c;
    char *end;
    memset(a, 0, sizeof *a);
    a->threshold = IC_RANK_THRESHOLD;
    a->revs = 20;
    a->speed_tol = 0.05;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":", opts, NULL)) != -1) {
        switch (c) {
        case OPT_PROBLEM: a->problem = optarg; break;
        case OPT_THRESHOLD:
            a->threshold = strtod(optarg, &end);
            if (end == optarg || *end || !(a->threshold >= 0 && a->threshold <= 1))
                return amb_env_usage(env, "balance", "--threshold '%s': expected a number "
                                     "in [0, 1]", optarg);
            break;
        case OPT_KEEPALL: a->keep_all = 1; break;
        case OPT_ORDER: a->order = optarg; break;
        case OPT_OBJECTIVE:
            if (strcmp(optarg, "ls") == 0)
                a->minmax = 0;
            else if (strcmp(optarg, "minmax") == 0)
                a->minmax = 1;
            else
                return amb_env_usage(env, "balance", "--objective '%s': expected ls or "
                                     "minmax", optarg);
            break;
        case OPT_MAXMASS: a->maxmass = optarg; break;
        case OPT_MASSES: a->masses = optarg; break;
        case OPT_WEIGHTS: a->weights = optarg; break;
        case OPT_COEF: a->coef = optarg; break;
        case OPT_SAVE: a->save = optarg; break;
        case OPT_FORCE: a->force = 1; break;
        case OPT_JSON: a->json = 1; break;
        case OPT_REF: a->ref = optarg; break;
        case OPT_TRIAL:
            if (a->ntrial == TRIALS_MAX)
                return amb_env_usage(env, "balance", "more than %d --trial runs", TRIALS_MAX);
            a->trial[a->ntrial++] = optarg;
            break;
        case OPT_SPEEDS: a->speeds = optarg; break;
        case OPT_REVS:
            a->revs = strtol(optarg, &end, 10);
            if (end == optarg || *end || a->revs < 1 || a->revs > 1000000)
                return amb_env_usage(env, "balance", "--revs '%s': expected a whole number "
                                     ">= 1", optarg);
            break;
        case OPT_SPEEDTOL:
            a->speed_tol = strtod(optarg, &end) / 100;
            if (end == optarg || *end || !(a->speed_tol > 0 && a->speed_tol < 1))
                return amb_env_usage(env, "balance", "--speed-tol '%s': expected a "
                                     "percentage between 0 and 100", optarg);
            break;
        case ':':
            return amb_env_usage(env, "balance", "option '%s' needs a value", argv[optind - 1]);
        default:
            return amb_env_usage(env, "balance", "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind < argc)
        a->rig = argv[optind++];
    if (optind < argc)
        return amb_env_usage(env, "balance", "unexpected argument '%s'", argv[optind]);
    if (a->problem && (a->rig || a->ref || a->ntrial || a->speeds))
        return amb_env_usage(env, "balance", "--problem and RIG --ref/--trial/--speeds "
                             "exclude each other");
    if (!a->problem && !a->rig)
        return amb_env_usage(env, "balance", "missing --problem FILE.yaml, or RIG with "
                             "--ref, --trial and --speeds");
    if (a->rig && (!a->ref || !a->speeds))
        return amb_env_usage(env, "balance", "RIG needs --ref LOG and --speeds S1,S2,...");
    if (a->rig && a->ntrial && a->coef)
        return amb_env_usage(env, "balance", "give --trial runs or --coefficients, not both");
    if (a->rig && !a->ntrial && !a->coef)
        return amb_env_usage(env, "balance", "RIG needs a --trial per plane, or "
                             "--coefficients F.json for a trim run");
    a->source = a->problem ? a->problem : a->rig;
    return EXIT_DONE;
}

int cmd_balance(int argc, char **argv, const amb_env *env)
{
    args a;
    int rc = parse_args(argc, argv, env, &a);
    if (rc != EXIT_DONE)
        return rc;

    bal_problem *p = NULL;
    size_t *order = NULL, nmass = 0;
    double *masses = NULL;
    result res;
    memset(&res, 0, sizeof res);
    runs rs;
    memset(&rs, 0, sizeof rs);
    amb_diag d;
    amb_diag_init(&d, a.source);
    if (a.rig) {
        if ((rc = rig_problem(env, &a, &p, &rs)) != EXIT_DONE)
            goto done;
    } else {
        int st = bal_problem_load(a.problem, &p, &d);
        if (st != AMB_OK) {
            rc = amb_env_fail(env, st, &d);
            goto done;
        }
        if (a.coef && (rc = load_coefficients(env, p, a.coef)) != EXIT_DONE)
            goto done;
    }
    if (!p->beta) {
        amb_diag_set(&d, 0, 0, "no influence coefficients; expected an 'influence' list in "
                     "the file, or --coefficients F.json");
        rc = amb_env_fail(env, AMB_EINPUT, &d);
        goto done;
    }
    if (a.order) {
        order = xcalloc(p->nplane, sizeof *order);
        if ((rc = apply_order(env, p, a.order, order)) != EXIT_DONE)
            goto done;
    }
    if ((a.maxmass && (rc = apply_max_mass(env, p, a.maxmass)) != EXIT_DONE) ||
        (a.masses && (rc = parse_masses(env, a.masses, &masses, &nmass)) != EXIT_DONE) ||
        (a.weights && (rc = apply_weights(env, p, a.weights)) != EXIT_DONE))
        goto done;
    if (a.save && (rc = save_coefficients(env, p, a.save, a.force)) != EXIT_DONE)
        goto done;
    if ((rc = compute(env, p, &a, order, masses, nmass, &res)) != EXIT_DONE)
        goto done;
    if (a.json)
        rc = print_json(env->out, p, &a, &rs, &res);
    else {
        print_table(env->out, p, &a, &rs, &res);
        rc = EXIT_DONE;
    }
done:
    runs_release(&rs);
    result_release(&res);
    free(masses);
    free(order);
    bal_problem_free(p);
    return rc;
}
