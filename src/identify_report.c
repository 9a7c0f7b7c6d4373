/* identify_report.c - tables and JSON for the ke fit (identify_report.h). */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "cli_text.h"
#include "ident_ci.h"
#include "ident_sweep.h"
#include "identify_report.h"
#include "identify_unb.h"

json_t *identify_json_num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

json_t *identify_json_rs(double r, double s)
{
    return json_pack("{s:o,s:o}", "r", identify_json_num(r), "s", identify_json_num(s));
}

const char *identify_report_stop_word(int stop)
{
    return stop == IDENT_FIT_XTOL ? "step_tolerance" : stop == IDENT_FIT_GTOL
           ? "gradient_tolerance" : stop == IDENT_FIT_FTOL ? "cost_tolerance"
           : stop == IDENT_FIT_MAXITER ? "max_iterations" : "none";
}

static const char *ci_words(int src)
{
    return src == KEFIT_CI_SCATTER ? "from the scatter of the runs about the line, Student t"
         : src == KEFIT_CI_PROPAGATED ? "propagated from each run's own ke uncertainty, normal"
         : "none";
}

void identify_report_kefit(FILE *f, const char *label, const kefit_run *runs, size_t n,
                           const char *const *names, const kefit_result *res,
                           const double *resid, const double *lev)
{
    fprintf(f, "ke = kp ki - ks (thesis eq. 5.1), %s: %zu run%s, %zu distinct kp\n", label, n,
            n == 1 ? "" : "s", res->nkp);
    fprintf(f, "  run  %-28s %10s %14s %12s %14s %8s\n", "name", "kp [A/m]", "ke [N/m]",
            "+- [N/m]", "resid [N/m]", "lever.");
    for (size_t j = 0; j < n; j++) {
        char sd[32] = "-", rs[32] = "-", lv[16] = "-";
        if (isfinite(runs[j].ke_sd) && runs[j].ke_sd > 0)
            snprintf(sd, sizeof sd, "%.4g", runs[j].ke_sd);
        if (resid && isfinite(resid[j]))
            snprintf(rs, sizeof rs, "%+.4g", resid[j]);
        if (lev && res->nkp >= 2)
            snprintf(lv, sizeof lv, "%.3f", lev[j]);
        char nm[128];
        fprintf(f, "  %3zu  %s %10.6g %14.6g %12s %14s %8s\n", j + 1,
                cli_text_cell(nm, sizeof nm, names && names[j] ? names[j] : "", 28), runs[j].kp,
                runs[j].ke, sd, rs, lv);
    }
    if (res->nkp >= 2) {
        int lvl = (int)lround(100 * res->level);
        fprintf(f, "  %-4s %12s %12s   %-29s %s\n", "", "estimate", "std. error",
                "interval", "design (rig)");
        char ci[2][64];
        for (int k = 0; k < 2; k++) {
            const double *c = k ? res->ci_ks : res->ci_ki;
            double sc = k ? 1e-6 : 1.0;
            if (isfinite(c[0]))
                snprintf(ci[k], sizeof ci[k], "[%.5g, %.5g] %s", c[0] * sc, c[1] * sc,
                         k ? "MN/m" : "N/A");
            else
                snprintf(ci[k], sizeof ci[k], "cannot be estimated");
        }
        char se[2][32];
        if (isfinite(res->se_ki)) {
            snprintf(se[0], sizeof se[0], "%8.3g N/A", res->se_ki);
            snprintf(se[1], sizeof se[1], "%7.3g MN/m", res->se_ks * 1e-6);
        } else {
            snprintf(se[0], sizeof se[0], "%12s", "-");
            snprintf(se[1], sizeof se[1], "%12s", "-");
        }
        char dk[2][32];
        cli_text_num(dk[0], sizeof dk[0], "%.2f N/A", res->ki_design, "-");
        cli_text_num(dk[1], sizeof dk[1], "%.3f MN/m", res->ks_design * 1e-6, "-");
        fprintf(f, "  ki   %8.5g N/A %s   %-29s %s\n", res->ki, se[0], ci[0], dk[0]);
        fprintf(f, "  ks   %7.5g MN/m %s   %-29s %s\n", res->ks * 1e-6, se[1], ci[1], dk[1]);
        if (isfinite(res->ki_design) && isfinite(res->ks_design))
            fprintf(f, "  differences from design: ki %+.2f%%, ks %+.2f%%\n",
                    100 * (res->ki / res->ki_design - 1), 100 * (res->ks / res->ks_design - 1));
        if (res->ci_source != KEFIT_CI_NONE)
            fprintf(f, "  %d%% intervals %s (quantile %.4g%s)\n", lvl,
                    ci_words(res->ci_source), res->quantile,
                    res->ci_source == KEFIT_CI_SCATTER ? "" : "");
        if (res->ci_widened)
            fprintf(f, "  the runs scatter less than their own ke uncertainty allows: the "
                    "intervals are the wider, propagated ones (normal)\n");
        if (res->ci_source == KEFIT_CI_SCATTER)
            fprintf(f, "  residual std. deviation %.4g N/m on %d degree%s of freedom; "
                    "ki-ks correlation %.4f\n", res->sigma, res->dof, res->dof == 1 ? "" : "s",
                    res->corr);
        if (res->dof <= 0 && res->ci_source == KEFIT_CI_NONE)
            fprintf(f, "  two runs leave no residual degree of freedom: the interval cannot "
                    "be estimated from the scatter, and the runs' own ke uncertainty is not "
                    "known\n");
        if (isfinite(res->se_ki_prop) && res->ci_source == KEFIT_CI_SCATTER)
            fprintf(f, "  propagated from the runs' ke uncertainty instead: se ki %.3g N/A, "
                    "se ks %.3g MN/m; chi2 = %.3g on %d dof\n", res->se_ki_prop,
                    res->se_ks_prop * 1e-6, res->chi2, res->dof);
        if (n >= 3 && res->leverage_max > 0.95)
            fprintf(f, "  note: one run has leverage %.3f: it fixes the line by itself and "
                    "its residual checks nothing\n", res->leverage_max);
    }
    char cn[64], rse[64];
    fprintf(f, "  separation: condition %s (equilibrated normal matrix), relative std. "
            "error of ki %s\n", isinf(res->cond) ? "inf (one kp: no slope)" :
            cli_text_num(cn, sizeof cn, "%.4g", res->cond, "one kp"),
            cli_text_num(rse, sizeof rse, "%.3g%%", 100 * res->rel_se_ki,
                         res->nkp < 2 ? "one kp value" : "no scatter"));
    if (!res->separable) {
        fprintf(f, "  THE DATA CANNOT SEPARATE ki FROM ks: %s.\n", res->why);
        char rs[32];
        fprintf(f, "  What is known is ke per run (above). Runs at kp = %.0f, %.0f and %.0f A/m\n"
                "  (the smallest spread about these runs' kp, inside the usable kp range "
                "%.0f..%.0f A/m (see below),\n  that gives ki a relative standard error of "
                "%.2g%% with the ke uncertainty above) would give ki to about %s.\n",
                res->suggest_kp[0], res->suggest_kp[1], res->suggest_kp[2], res->kp_lo,
                res->kp_hi, 100 * res->suggest_target,
                cli_text_num(rs, sizeof rs, "%.2g%%", 100 * res->suggest_rel_se_ki,
                             "an unknown error (no ki to scale it with)"));
    }
}

json_t *identify_report_kefit_json(const kefit_run *runs, size_t n,
                                   const char *const *names, const kefit_result *res,
                                   const double *resid, const double *lev)
{
    json_t *o = json_object(), *a = json_array();
    for (size_t j = 0; j < n; j++)
        json_array_append_new(a, json_pack(
            "{s:s,s:f,s:f,s:o,s:o,s:o}", "name", names && names[j] ? names[j] : "",
            "kp_A_per_m", runs[j].kp, "ke_N_per_m", runs[j].ke, "ke_sd_N_per_m",
            identify_json_num(runs[j].ke_sd > 0 ? runs[j].ke_sd : NAN), "residual_N_per_m",
            identify_json_num(resid ? resid[j] : NAN), "leverage",
            identify_json_num(lev && res->nkp >= 2 ? lev[j] : NAN)));
    json_object_set_new(o, "runs", a);
    json_object_set_new(o, "separable", json_boolean(res->separable));
    json_object_set_new(o, "why_not", res->separable ? json_null() : json_string(res->why));
    json_object_set_new(o, "ki_N_per_A", identify_json_num(res->ki));
    json_object_set_new(o, "ks_N_per_m", identify_json_num(res->ks));
    json_object_set_new(o, "se_ki_N_per_A", identify_json_num(res->se_ki));
    json_object_set_new(o, "se_ks_N_per_m", identify_json_num(res->se_ks));
    json_object_set_new(o, "ci_ki_N_per_A", json_pack("[o,o]", identify_json_num(res->ci_ki[0]),
                                                      identify_json_num(res->ci_ki[1])));
    json_object_set_new(o, "ci_ks_N_per_m", json_pack("[o,o]", identify_json_num(res->ci_ks[0]),
                                                      identify_json_num(res->ci_ks[1])));
    json_object_set_new(o, "level", json_real(res->level));
    json_object_set_new(o, "interval_from", json_string(
        res->ci_source == KEFIT_CI_SCATTER ? "scatter" :
        res->ci_source == KEFIT_CI_PROPAGATED ? "propagated" : "none"));
    json_object_set_new(o, "dof", json_integer(res->dof));
    json_object_set_new(o, "interval_widened_to_propagated", json_boolean(res->ci_widened));
    json_object_set_new(o, "quantile", identify_json_num(res->quantile));
    json_object_set_new(o, "sigma_N_per_m", identify_json_num(res->sigma));
    json_object_set_new(o, "corr_ki_ks", identify_json_num(res->corr));
    json_object_set_new(o, "se_ki_propagated_N_per_A", identify_json_num(res->se_ki_prop));
    json_object_set_new(o, "se_ks_propagated_N_per_m", identify_json_num(res->se_ks_prop));
    json_object_set_new(o, "chi2", identify_json_num(res->chi2));
    json_object_set_new(o, "condition", identify_json_num(res->cond));
    json_object_set_new(o, "rel_se_ki", identify_json_num(res->rel_se_ki));
    json_object_set_new(o, "leverage_max", identify_json_num(res->leverage_max));
    json_object_set_new(o, "suggest_kp_A_per_m",
                        json_pack("[f,f,f]", res->suggest_kp[0], res->suggest_kp[1],
                                  res->suggest_kp[2]));
    json_object_set_new(o, "suggest_rel_se_ki", identify_json_num(res->suggest_rel_se_ki));
    json_object_set_new(o, "stable_kp_range_A_per_m", json_pack("[f,f]", res->kp_lo, res->kp_hi));
    int rig = isfinite(res->ki_design) && isfinite(res->ks_design);
    json_object_set_new(o, "design", json_pack("{s:o,s:o,s:s}", "ki_N_per_A",
                                               identify_json_num(res->ki_design), "ks_N_per_m",
                                               identify_json_num(res->ks_design), "source",
                                               rig ? "rig" : "none"));
    return o;
}

static const char *fit_from(int from)
{
    return from == IDENT_CI_BLOCK ? "block" : from == IDENT_CI_RUNS ? "runs" : "white";
}

void identify_report_fit_ci(FILE *f, const ident_fit_result *m, const double ki_design[2],
                            const double ks_design[2], int axes)
{
    static const char *const axn[2] = { "r", "s" };
    int lvl = (int)lround(100 * m->level);
    fprintf(f, "  %-4s %12s %12s   %d%% interval %-17s %-6s %s\n", "", "estimate", "std. error",
            lvl, "", "from", "design (rig)");
    for (int a = 0; a < 2; a++) {
        if (!(axes & (1 << a)))
            continue;
        char ci[64];
        snprintf(ci, sizeof ci, "[%.5g, %.5g] N/A", m->ci_ki[a][0], m->ci_ki[a][1]);
        fprintf(f, "  ki_%s %9.5g N/A %8.3g N/A   %-30s %-6s %.2f N/A (%+.2f%%)\n", axn[a],
                m->ki[a], m->se_ki[a], ci, fit_from(m->from_ki[a]), ki_design[a],
                100 * (m->ki[a] / ki_design[a] - 1));
        snprintf(ci, sizeof ci, "[%.5g, %.5g] MN/m", m->ci_ks[a][0] * 1e-6, m->ci_ks[a][1] * 1e-6);
        fprintf(f, "  ks_%s %8.5g MN/m %7.3g MN/m  %-30s %-6s %.3f MN/m (%+.2f%%)\n", axn[a],
                m->ks[a] * 1e-6, m->se_ks[a] * 1e-6, ci, fit_from(m->from_ks[a]),
                ks_design[a] * 1e-6, 100 * (m->ks[a] / ks_design[a] - 1));
    }
    fprintf(f, "  intervals: the widest of 'white', s^2 (J^T J)^-1 with s the residual (%.3f "
            "times the noise: the Birge ratio%s, t on %ld dof), 'block', a jackknife over %zu "
            "blocks of consecutive revolutions (t on %zu dof), and 'runs', a jackknife over "
            "the runs (%s) (docs/identify.md)\n", m->birge,
            m->birge > 1 ? ", applied" : "; below 1 the noise is used", m->dof, m->nblock,
            m->nblock ? m->nblock - 1 : 0, isfinite(m->quantile_runs) ? "t on nrun - 1 dof"
            : "not formed: fewer than 3 runs, or an axis not separable without one");
}

json_t *identify_report_fit_axis_json(const ident_fit_result *m, int ax)
{
    return json_pack("{s:f,s:f,s:o,s:o,s:[o,o],s:[o,o],s:s,s:s,s:o,s:o,s:o,s:o,s:o,s:o}",
                     "ki_N_per_A", m->ki[ax], "ks_N_per_m", m->ks[ax],
                     "se_ki_N_per_A", identify_json_num(m->se_ki[ax]),
                     "se_ks_N_per_m", identify_json_num(m->se_ks[ax]),
                     "ci_ki_N_per_A", identify_json_num(m->ci_ki[ax][0]),
                     identify_json_num(m->ci_ki[ax][1]),
                     "ci_ks_N_per_m", identify_json_num(m->ci_ks[ax][0]),
                     identify_json_num(m->ci_ks[ax][1]),
                     "ci_ki_from", fit_from(m->from_ki[ax]),
                     "ci_ks_from", fit_from(m->from_ks[ax]),
                     "se_ki_white_N_per_A", identify_json_num(m->se_ki_white[ax]),
                     "se_ks_white_N_per_m", identify_json_num(m->se_ks_white[ax]),
                     "se_ki_block_N_per_A", identify_json_num(m->se_ki_block[ax]),
                     "se_ks_block_N_per_m", identify_json_num(m->se_ks_block[ax]),
                     "se_ki_runs_N_per_A", identify_json_num(m->se_ki_runs[ax]),
                     "se_ks_runs_N_per_m", identify_json_num(m->se_ks_runs[ax]));
}

void identify_report_fit_ci_json(json_t *o, const ident_fit_result *m)
{
    json_object_set_new(o, "birge_ratio", identify_json_num(m->birge));
    json_object_set_new(o, "level", json_real(m->level));
    json_object_set_new(o, "quantile_white", identify_json_num(m->quantile_white));
    json_object_set_new(o, "quantile_block", identify_json_num(m->quantile_block));
    json_object_set_new(o, "quantile_runs", identify_json_num(m->quantile_runs));
    json_object_set_new(o, "blocks", json_integer((json_int_t)m->nblock));
}

void identify_report_match_runs(FILE *f, const ident_match_result *m, size_t nrun)
{
    static const char *const axn[2] = { "r", "s" };
    fprintf(f, "  run  ke_r [N/m]      +-   ke_s [N/m]      +-  peaks  cond   chi2\n");
    int given[2] = { 0, 0 };
    for (size_t j = 0; j < nrun; j++) {
        const ident_match_run *mr = &m->run[j];
        char sd[2][16];
        for (int a = 0; a < 2; a++) {
            given[a] |= mr->ke_given_ki[a];
            if (mr->ke_given_ki[a] || !isfinite(mr->ke_sd[a]))
                snprintf(sd[a], sizeof sd[a], "%7s", mr->ke_given_ki[a] ? "(a)" : "-");
            else
                snprintf(sd[a], sizeof sd[a], "%7.3g", mr->ke_sd[a]);
        }
        fprintf(f, "  %3zu  %10.6g %s  %10.6g %s  %5zu %5.3g %6.3g\n", j + 1, mr->ke[0], sd[0],
                mr->ke[1], sd[1], mr->nused, mr->cond, mr->chi2);
    }
    for (int a = 0; a < 2; a++) {
        if (!given[a])
            continue;
        fprintf(f, "  (a) axis %s NOT IDENTIFIED: the runs cannot separate ki from ks, so ke_%s "
                "was matched with the rig's assumed ki_%s and holds only for it; no interval "
                "is given (the noise alone would give one that ignores the assumption).\n",
                axn[a], axn[a], axn[a]);
        for (size_t j = 0; j < nrun; j++) {
            const ident_match_run *mr = &m->run[j];
            if (mr->ke_given_ki[a])
                fprintf(f, "      run %zu: ke_%s %.6g N/m at ki_%s = %.5g N/A; it moves by "
                        "%+.4g N/m per 1%% of ki_%s\n", j + 1, axn[a], mr->ke[a], axn[a],
                        mr->ki_assumed[a], 0.01 * mr->dke_dki[a] * mr->ki_assumed[a], axn[a]);
        }
    }
}

json_t *identify_report_match_run_json(const ident_match_run *mr)
{
    json_t *o = json_pack("{s:o,s:I,s:o,s:o}", "ke_N_per_m",
                          identify_json_rs(mr->ke[0], mr->ke[1]), "peaks_used",
                          (json_int_t)mr->nused, "condition", identify_json_num(mr->cond),
                          "chi2", identify_json_num(mr->chi2));
    double sd[2], ka[2], dk[2];
    for (int a = 0; a < 2; a++) {
        sd[a] = mr->ke_given_ki[a] ? NAN : mr->ke_sd[a];
        ka[a] = mr->ke_given_ki[a] ? mr->ki_assumed[a] : NAN;
        dk[a] = mr->ke_given_ki[a] ? mr->dke_dki[a] : NAN;
    }
    json_object_set_new(o, "ke_sd_N_per_m", identify_json_rs(sd[0], sd[1]));
    json_object_set_new(o, "ke_at_assumed_ki", json_pack("{s:b,s:b}", "r", mr->ke_given_ki[0],
                                                         "s", mr->ke_given_ki[1]));
    json_object_set_new(o, "ki_assumed_N_per_A", identify_json_rs(ka[0], ka[1]));
    /* d ke / d ki: (N/m) per (N/A) = A/m */
    json_object_set_new(o, "dke_dki_A_per_m", identify_json_rs(dk[0], dk[1]));
    return o;
}

void identify_report_fit(FILE *f, const ident_fit_result *m, const ident_problem *pb,
                         const char *const *plane_names, int axes)
{
    static const char *const stop[] = { "", "relative step below tolerance",
                                        "gradient below tolerance",
                                        "relative cost decrease below tolerance",
                                        "maximum iterations reached" };
    fprintf(f, "\nMethod 2: whole-response fit (all 1X vectors, amplitude and phase; "
            "Levenberg-Marquardt, unbalance by variable projection)\n");
    fprintf(f, "  %d iterations, %d model evaluations, stopped: %s\n", m->iter, m->nfev,
            stop[m->stop]);
    identify_report_fit_ci(f, m, pb->desc->amb[0].ki, pb->desc->amb[0].ks, axes);
    double c01 = m->cov[1] / sqrt(m->cov[0] * m->cov[5]);
    double c23 = m->cov[11] / sqrt(m->cov[10] * m->cov[15]);
    fprintf(f, "  correlation ki-ks: r %.4f, s %.4f; residual %.4g um vs noise %.4g um per "
            "component (ratio %.3f; the noise from differences of order %d of consecutive "
            "vectors), %zu residuals, %ld dof\n", c01, c23, m->sigma * 1e6, m->noise * 1e6,
            m->sigma / m->noise, m->noise_order, m->nres, m->dof);
    fprintf(f, "  run  rms residual [um]  rms vector [um]  ke_r [N/m]  ke_s [N/m]  sweep model\n");
    for (size_t j = 0; j < pb->nrun; j++)
        fprintf(f, "  %3zu  %17.4g  %15.4g  %10.6g  %10.6g  %s\n", j + 1, m->run_rms[j] * 1e6,
                m->run_amp[j] * 1e6, pb->run[j].pid[0].kp * m->ki[0] - m->ks[0],
                pb->run[j].pid[1].kp * m->ki[1] - m->ks[1], ident_sweep_name(m->run_treat[j]));
    fprintf(f, "  (sweep model: 'series' the steady response with the second-order run-up "
            "correction,\n   'run-up' the swept modes integrated in time, for sharp peaks "
            "swept fast; docs/identify.md)\n");
    identify_unb_text(f, m, plane_names);
    if (m->sigma > 1.5 * m->noise)
        fprintf(f, "  WARNING: the fit residual is %.1f times the noise: the model does not "
                "explain the data to the noise level (a nonlinear bearing, a wrong rig "
                "description, a key-angle error, or a disturbance); the intervals above "
                "are widened for it (Birge ratio, block jackknife) but a model error can "
                "also bias the values\n", m->sigma / m->noise);
}
