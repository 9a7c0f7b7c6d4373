/* report_balance.c - `ambkit report balance ... -o report.html`: the balance command's own
 * pieces (bal_cli.h: parse, problem, compute, the table) run once; the page gets the
 * corrections and predicted vibration as tables, the balancing picture (`plot balance`
 * on the command's JSON), the warnings and the inputs (report_page.h). */
#include "report_page.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bal_cli.h"
#include "plot_cmd.h"
#include "report_html.h"
#include "report_spectra.h"

#define DEG (180.0 / M_PI)

static void planes_table(FILE *f, const bal_problem *p, const bal_cli_result *res)
{
    static const char *const head[] = { "plane", "kept", "significance", "correction [g]",
                                        "at [deg]", "in holes" };
    report_html_table_begin(f, "corrections", "Correction masses (angle from the zero mark in "
                            "the direction of rotation)", head, 6);
    for (size_t k = 0; k < p->nplane; k++) {
        int keep = res->rank->keep[k];
        char holes[160] = "-";
        const ic_split *s = &res->split[k];
        size_t u = 0;
        for (size_t m = 0; keep && m < s->nused && u < sizeof holes; m++) {
            if (s->hole[m] >= 0)
                u += (size_t)snprintf(holes + u, sizeof holes - u, "%s%.3f g in hole %ld "
                                      "(%.1f deg)", m ? ", " : "", s->mass[m] * 1e3,
                                      s->hole[m], s->angle[m] * DEG);
            else
                u += (size_t)snprintf(holes + u, sizeof holes - u, "%s%.3f g at %.1f deg",
                                      m ? ", " : "", s->mass[m] * 1e3, s->angle[m] * DEG);
        }
        double a = carg(res->c[k]) * DEG;
        /* one format per column (fixed decimals, never an exponent) */
        report_html_rowf(f, "%s|%s|%.3f|%.3f|%.1f|%s", p->plane[k].name, keep ? "yes" : "dropped",
                         res->rank->factor[k], cabs(res->c[k]) * 1e3, a < 0 ? a + 360 : a, holes);
    }
    report_html_table_end(f);
}

static void rows_table(FILE *f, const bal_problem *p, const bal_cli_result *res)
{
    static const char *const head[] = { "point", "before [um]", "predicted after [um]",
                                        "after [%]", "after, holes [um]" };
    report_html_table_begin(f, "residuals", "1X vibration (0-pk) before and predicted after "
                            "balancing", head, 5);
    for (size_t i = 0; i < p->nrow; i++)
        report_html_rowf(f, "%s|%.3f|%.3f|%.2f|%.3f", p->point[i], cabs(p->v[i]) * 1e6,
                         cabs(res->r[i]) * 1e6, res->pct[i], cabs(res->rh[i]) * 1e6);
    report_html_rowf(f, "largest|%.3f|%.3f|%.2f|%.3f", res->sum.max_before * 1e6,
                     res->sum.max_after * 1e6,
                     res->sum.max_before > 0 ? 100 * res->sum.max_after / res->sum.max_before : NAN,
                     res->sumh.max_after * 1e6);
    report_html_table_end(f);
}

static void warnings(FILE *w, const bal_problem *p, const bal_cli_runs *rs,
                     const bal_cli_result *res)
{
    for (size_t k = 0; k < p->nplane; k++)
        if (!res->rank->keep[k])
            fprintf(w, "plane %s dropped: not independent of the kept planes (significance "
                    "%.3g below the threshold %.3g)\n", p->plane[k].name, res->rank->factor[k],
                    res->rank->threshold);
    if (res->solve_rc == AMB_WCOND)
        fprintf(w, "the solution is limited (mass limits or conditioning); see the text report\n");
    for (size_t j = 0; j < rs->nrun; j++) {
        long long nf = key_faults_total(&rs->run[j].kf);
        if (nf > 0)
            fprintf(w, "%s: %lld keyphasor faults (revolutions lost, not the log)\n",
                    rs->run[j].log, nf);
    }
}

/* The picture: `ambkit plot balance` on the command's JSON (written beside the page). */
static void picture(report_page *pg, const bal_problem *p, const bal_cli_args *a,
                    const bal_cli_runs *rs, const bal_cli_result *res, const amb_env *env)
{
    char js[1100];
    snprintf(js, sizeof js, "%.1000s.part.json", pg->png);
    FILE *f = fopen(js, "w");
    int ok = f && bal_cli_report_json(f, p, a, rs, res) == EXIT_DONE;
    if (f)
        ok = fclose(f) == 0 && ok;
    if (ok) {
        char *argv[] = { "balance", js, "-o", pg->png, "--force", "--rig", (char *)a->rig, NULL };
        amb_env e = { env->argv0, NULL, pg->err, NULL };
        FILE *sink = fopen("/dev/null", "w");
        e.out = sink ? sink : pg->err;
        ok = plot_cmd_balance(a->rig ? 7 : 5, argv, &e) == EXIT_DONE;
        if (sink)
            fclose(sink);
    }
    remove(js);
    if (ok && report_html_png(pg->body, pg->png, "balancing result",
                              "1X vibration before balancing and predicted after it, per "
                              "sensor and speed; each plane's correction on a sketch of the "
                              "disk with its holes.") == 0)
        remove(pg->png);
    else
        fprintf(pg->warn, "no balancing picture could be drawn\n");
}

/* The spectra of the reference run's logs (one per speed). */
static void reference_spectra(report_page *pg, const bal_cli_args *a, const bal_cli_runs *rs,
                              const amb_env *env)
{
    report_page ref;   /* only its list of inputs: the paths split at the commas */
    memset(&ref, 0, sizeof ref);
    for (size_t j = 0; j < rs->nrun; j++)
        if (rs->run[j].plane < 0)
            report_page_input(&ref, "reference run", rs->run[j].log);
    report_spectra(pg, a->rig, (const char *const *)ref.input, ref.ninput, env);
    for (size_t i = 0; i < ref.ninput; i++)
        free(ref.input[i]);
}

int report_balance(int argc, char **argv, report_page *pg, const amb_env *env)
{
    amb_env e = { env->argv0, pg->text, pg->err, NULL };
    bal_cli_args a;
    int rc = bal_cli_args_parse(argc, argv, &e, &a);
    if (rc != EXIT_DONE)
        return rc;
    if (a.json)
        return amb_env_usage(env, "report balance", "--json: the page is the report; use "
                             "'ambkit balance --json' for the JSON document");
    bal_problem *p = NULL;
    size_t *order = NULL, nmass = 0;
    double *masses = NULL;
    bal_cli_result res;
    memset(&res, 0, sizeof res);
    bal_cli_runs rs;
    memset(&rs, 0, sizeof rs);
    rc = a.rig ? bal_cli_rig_problem(&e, &a, &p, &rs) : bal_cli_args_problem(&e, &a, &p);
    if (rc == EXIT_DONE)
        rc = bal_cli_args_apply(&e, &a, p, &order, &masses, &nmass);
    if (rc == EXIT_DONE)
        rc = bal_cli_compute(&e, p, &a, order, masses, nmass, &res);
    if (rc == EXIT_DONE) {
        bal_cli_report_table(pg->text, p, &a, &rs, &res);
        report_html_h2(pg->body, "results-h", "Balancing corrections");
        planes_table(pg->body, p, &res);
        rows_table(pg->body, p, &res);
        picture(pg, p, &a, &rs, &res, env);
        warnings(pg->warn, p, &rs, &res);
        if (a.rig)
            reference_spectra(pg, &a, &rs, env);
        report_page_input(pg, a.rig ? "rig" : "problem", a.rig ? a.rig : a.problem);
        if (a.coef)
            report_page_input(pg, "coefficients", a.coef);
        for (size_t j = 0; j < rs.nrun; j++)
            report_page_input(pg, rs.run[j].plane < 0 ? "reference run" : "trial run",
                              rs.run[j].log);
    }
    bal_cli_runs_release(&rs);
    bal_cli_result_release(&res);
    free(masses);
    free(order);
    bal_problem_free(p);
    return rc;
}
