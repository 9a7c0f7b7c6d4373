/* report_identify.c - `ambkit report identify RIG RUN... -o report.html`: the identify
 * command itself runs (its options, its computation, its table), watched by an observer
 * (identify_view.h) that tabulates the results and draws the identification picture; the
 * page is then put together (report_page.h). */
#include "report_page.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "identify_picture.h"
#include "identify_view.h"
#include "key_faults.h"
#include "report_html.h"

static const char *const axn[2] = { "r", "s" };

static void num(char *b, size_t n, double v, const char *fmt)
{
    if (isfinite(v))
        snprintf(b, n, fmt, v);
    else
        snprintf(b, n, "-");
}

/* The estimates of both methods, one row per axis and method. */
static void results_table(FILE *f, const identify_view *v)
{
    static const char *const head[] = { "axis", "method", "ki [N/A]", "95 % interval [N/A]",
                                         "ks [MN/m]", "95 % interval [MN/m]", "design ki [N/A]",
                                         "design ks [MN/m]" };
    report_html_table_begin(f, "results", "Identified current gain ki and negative stiffness ks",
                            head, 8);
    for (int a = 0; a < 2; a++) {
        if (!(v->o->axes & (1 << a)))
            continue;
        const rotor_amb *b = &v->r->rotor.amb[0];
        char c[6][64];
        if (v->have_m1) {
            const kefit_result *k = &v->m1->fit[a];
            num(c[0], 64, k->ki, "%.3f");
            snprintf(c[1], 64, "[%.3f, %.3f]", k->ci_ki[0], k->ci_ki[1]);
            num(c[2], 64, k->ks * 1e-6, "%.4f");
            snprintf(c[3], 64, "[%.4f, %.4f]", k->ci_ks[0] * 1e-6, k->ci_ks[1] * 1e-6);
            if (!k->separable) {
                snprintf(c[1], 64, "not separable");
                snprintf(c[3], 64, "-");
            }
            report_html_rowf(f, "%s|Method 1 (critical speeds)|%s|%s|%s|%s|%.3f|%.4f", axn[a],
                             c[0], c[1], c[2], c[3], b->ki[a], b->ks[a] * 1e-6);
        }
        if (v->have_m2) {
            const ident_fit_result *m = v->m2;
            report_html_rowf(f, "%s|Method 2 (whole response)|%.3f|[%.3f, %.3f]|%.4f|[%.4f, %.4f]|"
                             "%.3f|%.4f", axn[a], m->ki[a], m->ci_ki[a][0], m->ci_ki[a][1],
                             m->ks[a] * 1e-6, m->ci_ks[a][0] * 1e-6, m->ci_ks[a][1] * 1e-6,
                             b->ki[a], b->ks[a] * 1e-6);
        }
    }
    report_html_table_end(f);
}

static void runs_table(FILE *f, const identify_view *v)
{
    static const char *const head[] = { "run", "file", "kp r [A/m]", "kp s [A/m]",
                                        "speeds [rad/s]", "vector sets", "noise [um]",
                                        "ke r [MN/m]", "ke s [MN/m]" };
    report_html_table_begin(f, "runs", "Runs (ke: Method 1, per run)", head, 9);
    for (size_t j = 0; j < v->nrun; j++) {
        const identify_log *l = &v->lg[j];
        const ident_run *r = &l->run;
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < r->n; i++) {
            lo = fmin(lo, r->speed[i]);
            hi = fmax(hi, r->speed[i]);
        }
        char ke[2][32];
        for (int a = 0; a < 2; a++)
            num(ke[a], 32, j < v->m1->nrun && v->have_m1 ? v->m1->run[j].ke[a] * 1e-6 : NAN,
                "%.4f");
        /* one format per column: kp in whole A/m, ke in MN/m to 4 decimals */
        report_html_rowf(f, "%zu|%s|%.0f|%.0f|%.1f to %.1f|%zu|%.4f|%s|%s", j + 1,
                         v->o->run_paths[j], r->pid[0].kp, r->pid[1].kp, lo, hi, r->n,
                         l->noise * 1e6, ke[0], ke[1]);
    }
    report_html_table_end(f);
}

static void peaks_table(FILE *f, const identify_view *v)
{
    static const char *const head[] = { "run", "station", "axis", "measured Nc [rad/s]",
                                        "+- [rad/s]", "amplitude [um]", "model M1 [rad/s]",
                                        "used" };
    report_html_table_begin(f, "peaks", "Measured critical speeds and the model's with Method "
                            "1's values", head, 8);
    for (size_t q = 0; q < v->m1->npeak; q++) {
        const ident_peak *p = &v->m1->peak[q];
        char m[32];
        num(m, sizeof m, v->model_m1 ? v->model_m1[q] : NAN, "%.2f");
        report_html_rowf(f, "%zu|%s|%s|%.2f|%.3f|%.2f|%s|%s", p->run + 1,
                         v->pb->station_name[p->station], axn[p->axis], p->nc, p->u,
                         p->m.amp * 1e6, m, p->used ? "yes" : "no");
    }
    report_html_table_end(f);
}

/* Warnings the numbers show, one a line. */
static void warnings(FILE *w, const identify_view *v)
{
    for (int a = 0; a < 2; a++)
        if (v->have_m1 && (v->o->axes & (1 << a)) && !v->m1->fit[a].separable)
            fprintf(w, "axis %s, Method 1: ki and ks not separable: %s\n", axn[a],
                    v->m1->fit[a].why);
    if (v->have_m2 && v->m2->birge > 1.2)
        fprintf(w, "Method 2: the residual is %.3g times the noise: a model error is left\n",
                v->m2->birge);
    if (v->have_m1 && v->have_m2 && v->have_m1_whole && v->p_m1 < 0.05)
        fprintf(w, "the 1X vectors reject Method 1's values in the whole-response model "
                "(chi2 test, p %s %.2g); Method 2's are the better supported\n",
                v->p_m1 < 1e-16 ? "<" : "=", v->p_m1 < 1e-16 ? 1e-16 : v->p_m1);
    for (size_t j = 0; j < v->nrun; j++) {
        long long nf = key_faults_total(&v->lg[j].kf);
        if (nf > 0)
            fprintf(w, "run %zu (%s): %lld keyphasor faults (revolutions lost, not the log)\n",
                    j + 1, v->o->run_paths[j], nf);
        if (v->lg[j].no_key)
            fprintf(w, "run %zu (%s): no keyphasor: phases arbitrary\n", j + 1,
                    v->o->run_paths[j]);
    }
    for (size_t q = 0; q < v->m1->npeak; q++)
        if (v->m1->peak[q].flags && !v->m1->peak[q].used)
            fprintf(w, "run %zu station %s axis %s: peak at %.1f rad/s not used (flags %#x; see "
                    "the text report)\n", v->m1->peak[q].run + 1,
                    v->pb->station_name[v->m1->peak[q].station], axn[v->m1->peak[q].axis],
                    v->m1->peak[q].nc, v->m1->peak[q].flags);
}

static int observe(void *ctx, const identify_view *v)
{
    report_page *pg = ctx;
    report_html_h2(pg->body, "results-h", "Results");
    results_table(pg->body, v);
    identify_picture *pic = NULL;
    int rc = identify_picture_create(v, &pic);
    if (rc == AMB_OK) {
        rc = identify_picture_write(pic, NULL, pg->png);
        identify_picture_free(pic);
    }
    if (rc >= 0) {
        report_html_png(pg->body, pg->png, "ke against kp per axis, and each run's 1X",
                        "ke against kp per axis: Method 1's ke per run with its 95 % bar, the "
                        "fitted line ke = kp ki - ks and its 95 % band; below, each run's 1X "
                        "(r and s components at one station) around its critical speeds, "
                        "measured (solid) and the model's with the identified values (dashed).");
        remove(pg->png);
    } else {
        fprintf(pg->warn, "no identification picture: Method 1 gave no ke per run\n");
    }
    runs_table(pg->body, v);
    peaks_table(pg->body, v);
    warnings(pg->warn, v);
    /* the inputs: the rig and the runs */
    report_page_input(pg, "rig", v->o->rig_path);
    for (size_t j = 0; j < v->nrun; j++) {
        char role[32];
        snprintf(role, sizeof role, "run %zu", j + 1);
        report_page_input(pg, role, v->o->run_paths[j]);
    }
    return EXIT_DONE;
}

int report_identify(int argc, char **argv, report_page *pg, const amb_env *env)
{
    amb_observer obs = { pg, observe };
    amb_env e = { env->argv0, pg->text, pg->err, &obs };
    argv[0] = "identify";
    return cmd_identify(argc, argv, &e);
}
