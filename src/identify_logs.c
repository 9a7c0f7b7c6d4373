/* identify_logs.c - `ambkit identify RIG RUN...`: read the runs, run Method 1 (critical-
 * speed matching) and/or Method 2 (whole-response fit), report, update the rig. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli_text.h"
#include "identify_joint.h"
#include "identify_cli.h"
#include "identify_read_par.h"
#include "workers.h"
#include "identify_report.h"
#include "identify_unb.h"
#include "identify_rigout.h"
#include "identify_view.h"
#include "ident_fit.h"
#include "ident_noise.h"
#include "ident_sweep.h"
#include "ident_match.h"
#include "ident_match_suggest.h"
#include "ident_resp.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "fe_modes.h"

#define DEG (180.0 / M_PI)
static const char *const axn[2] = { "r", "s" };

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* s, CPU time of the process so far (every thread's) */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* P(chi2 with 4 dof > x) = exp(-x/2)(1 + x/2) */
static double chi2_4_sf(double x)
{
    return x > 0 ? exp(-0.5 * x) * (1 + 0.5 * x) : 1.0;
}

typedef struct report {
    const identify_opts *o;
    const rig *r;
    identify_log *lg;
    size_t nrun;
    const ident_problem *pb;
    int have_m1, have_m2, rc_m1, rc_m2;
    ident_match_result m1;        /* peaks (always), Method 1 */
    double *model_m1, *model_m2;  /* npeak: model peaks with each method's final values */
    ident_fit_result m2;
    ident_fit_result m1_whole;    /* whole-response residual at Method 1's values */
    int have_m1_whole;
    double p_m1;                  /* F-type test of Method 1's values in the whole model */
    double t_read, t_model;       /* s, wall time of each stage */
    double c_read, c_model;       /* s, CPU time of each stage (all threads) */
    int update_from;              /* 1 or 2: the method whose values were written */
    int kp_range_from_model[2];   /* 1: the suggested kp lie in the model's stable range */
    ident_match_next next;        /* Method 1 joint's next run (ok 0: not formed) */
    int next_range_from_model;    /* 1: its range is the model's usable one, 0: --kp-range */
} report;

static const char *flag_words(unsigned f, char *buf, size_t n)
{
    buf[0] = 0;
    size_t u = 0;
    if (f & IDENT_PEAK_EDGE)
        u += (size_t)snprintf(buf + u, n - u, "%sedge of speed range (not used)", u ? "; " : "");
    if ((f & IDENT_PEAK_PHASE) && u < n)
        u += (size_t)snprintf(buf + u, n - u, "%sphase change < 60 deg: maybe no resonance",
                              u ? "; " : "");
    if ((f & IDENT_PEAK_RS_CLOSE) && u < n)
        u += (size_t)snprintf(buf + u, n - u, "%sr and s peaks not apart", u ? "; " : "");
    if ((f & IDENT_PEAK_NOMODEL) && u < n)
        u += (size_t)snprintf(buf + u, n - u, "%sno model peak near it (not used)",
                              u ? "; " : "");
    if ((f & IDENT_PEAK_OUTLIER) && u < n)
        u += (size_t)snprintf(buf + u, n - u,
                              "%sthe run's other peaks of the axis contradict it (not used)",
                              u ? "; " : "");
    if ((f & IDENT_PEAK_RINGING) && u < n)
        snprintf(buf + u, n - u, "%sringing after a stronger peak (not used)", u ? "; " : "");
    return buf;
}

/* The names of Method 2's first 8 planes, for its text and JSON (the rig's, else "plane"). */
static void plane_names(const report *R, const char *pn[8])
{
    for (size_t p = 0; p < R->m2.nplane && p < 8; p++)
        pn[p] = R->r->plane && p < R->r->nplane ? R->r->plane[p].name : "plane";
}

static void print_table(FILE *f, const report *R)
{
    const identify_opts *o = R->o;
    const ident_problem *pb = R->pb;
    fprintf(f, "ambkit identify: rig '%s', %zu run%s, method%s %s%s%s\n", R->r->name, R->nrun,
            R->nrun == 1 ? "" : "s", o->method == 3 ? "s" : "",
            (o->method & IDENTIFY_MATCH) ? "match (thesis 5.1)" : "",
            o->method == 3 ? " and " : "", (o->method & IDENTIFY_FIT) ? "fit (whole response)" : "");
    fprintf(f, "\nruns\n  run  %-30s %10s %10s %12s %9s %9s %15s %6s %10s\n", "file", "kp_r [A/m]",
            "kp_s [A/m]", "kint [A/m/s]", "kd [As/m]", "fb [r/s]", "speed [rad/s]", "revs",
            "noise [um]");
    for (size_t j = 0; j < R->nrun; j++) {
        const ident_run *run = &pb->run[j];
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < run->n; i++) {
            lo = fmin(lo, run->speed[i]);
            hi = fmax(hi, run->speed[i]);
        }
        char kint[32], kd[32];
        snprintf(kint, sizeof kint, run->pid[0].kint == run->pid[1].kint ? "%.4g" : "%.4g/%.4g",
                 run->pid[0].kint, run->pid[1].kint);
        snprintf(kd, sizeof kd, run->pid[0].kd == run->pid[1].kd ? "%.4g" : "%.4g/%.4g",
                 run->pid[0].kd, run->pid[1].kd);
        char nm[160];
        fprintf(f, "  %3zu  %s %10.6g %10.6g %12s %9s %9.5g %7.1f..%-7.1f %6zu %10.4f%s\n",
                j + 1, cli_text_cell(nm, sizeof nm, R->lg[j].name, 30), run->pid[0].kp, run->pid[1].kp, kint, kd, run->pid[0].fb,
                lo, hi, run->n, R->lg[j].noise * 1e6, R->lg[j].no_key ? "  (no key)" : "");
    }
    for (size_t j = 0; j < R->nrun; j++)
        key_faults_print_run(f, j + 1, &R->lg[j].kf);
    /* settings taken from the rig */
    for (size_t j = 0; j < R->nrun; j++)
        for (int a = 0; a < 2; a++)
            for (int k = 1; k < 4; k++)
                if (strcmp(R->lg[j].pid_from[a][k], "rig") == 0) {
                    fprintf(f, "  note: run %zu: %s_%s not in the log or --settings: the rig's "
                            "value was used\n", j + 1, k == 1 ? "kint" : k == 2 ? "kd" : "fb",
                            axn[a]);
                    goto notes_done;
                }
notes_done:
    fprintf(f, "\nmeasured critical speeds (1X peaks of the r and s components at each station)"
               " and the model's with the identified values\n");
    fprintf(f, "  run stn ax %10s %8s %8s %8s %6s %9s %11s %11s  %s\n", "Nc [rad/s]", "+-",
            "bias", "amp [um]", "AF", "dph [deg]", "M1 [rad/s]", "M2 [rad/s]", "notes");
    for (size_t q = 0; q < R->m1.npeak; q++) {
        const ident_peak *pk = &R->m1.peak[q];
        char m1[24] = "-", m2[24] = "-", af[16] = "-", dph[16] = "-", notes[200];
        if (R->model_m1 && !isnan(R->model_m1[q]))
            snprintf(m1, sizeof m1, "%.2f", R->model_m1[q]);
        if (R->model_m2 && !isnan(R->model_m2[q]))
            snprintf(m2, sizeof m2, "%.2f", R->model_m2[q]);
        if (!isnan(pk->m.af))
            snprintf(af, sizeof af, "%.2f", pk->m.af);
        if (!isnan(pk->m.dphase))
            snprintf(dph, sizeof dph, "%.0f", pk->m.dphase * DEG);
        fprintf(f, "  %3zu %3s %2s %10.2f %8.3f %8.3f %8.3f %6s %9s %11s %11s  %s\n", pk->run + 1,
                pb->station_name[pk->station], axn[pk->axis], pk->nc, pk->u, pk->bias,
                pk->m.amp * 1e6, af, dph, m1, m2, flag_words(pk->flags, notes, sizeof notes));
    }
    if (R->m1.npeak == 0)
        fprintf(f, "  (no peak found in any run: the runs may not pass a critical speed)\n");
    fprintf(f, "  Nc: critspeed's vertex less the noise bias of the peak finder; +-: its "
               "standard uncertainty (noise replicas)\n");

    if (R->have_m1) {
        const ident_match_result *m = &R->m1;
        fprintf(f, "\nMethod 1: critical-speed matching (thesis section 5.1), %d pass%s%s, %d "
                "model evaluations\n", m->outer, m->outer == 1 ? "" : "es",
                m->converged ? "" : " (NOT converged: the last pass is shown)", m->nfev);
        identify_report_match_runs(f, m, R->nrun);
        for (size_t j = 0; j < R->nrun; j++) {
            const ident_match_run *mr = &m->run[j];
            for (int a = 0; a < 2; a++)
                if (!mr->solved[a])
                    fprintf(f, "       run %zu has no usable %s peak: its ke_%s is not known\n",
                            j + 1, axn[a], axn[a]);
        }
        for (int a = 0; a < 2; a++) {
            if (!(o->axes & (1 << a)))
                continue;
            char label[48];
            snprintf(label, sizeof label, "axis %s (Method 1)", axn[a]);
            const char *names[64];
            for (size_t k = 0; k < m->npairs[a] && k < 64; k++)
                names[k] = R->lg[m->pair_run[a][k]].name;
            fputs("\n", f);
            if (m->npairs[a] == 0) {
                fprintf(f, "axis %s: no run has a usable peak: ki and ks cannot be identified\n",
                        axn[a]);
                continue;
            }
            kefit_run shown[64];      /* not separable: no +- that holds only at design ki */
            for (size_t k = 0; k < m->npairs[a] && k < 64; k++) {
                shown[k] = m->pairs[a][k];
                if (!m->fit[a].separable)
                    shown[k].ke_sd = NAN;
            }
            identify_report_kefit(f, label, m->npairs[a] <= 64 ? shown : m->pairs[a],
                                  m->npairs[a], m->npairs[a] <= 64 ? names : NULL, &m->fit[a],
                                  m->resid[a], m->lev[a]);
            if (!m->fit[a].separable)
                fprintf(f, "  (the kp range: %s)\n", R->kp_range_from_model[a]
                        ? "where the model's closed loop is stable at the runs' top speed with "
                          "ke >= ks/2 and the same run-up still passes the peaks 3% inside its "
                          "speed range; design ki/ks where not identified"
                        : o->kp_lo > 0 ? "--kp-range" : "0.6..1.4 x the runs' kp, ke >= ks/2 "
                                                        "(a rule of thumb)");
            if (!m->fit[a].separable)
                fprintf(f, "  (this suggestion is the ke line's%s)\n", R->next.ok
                        ? "; Method 1 joint's next run, from every run's peaks, follows below"
                        : ": Method 1 joint was not formed");
        }
        identify_joint_print(f, &m->joint, o->axes);
        identify_joint_print_next(f, &R->next, R->next_range_from_model,
                                  R->next.ok ? R->lg[R->next.ref_run].name : NULL, o->axes);
    } else if ((o->method & IDENTIFY_MATCH) && R->rc_m1 < 0) {
        fprintf(f, "\nMethod 1 failed: %s\n", amb_status_str(R->rc_m1));
    }

    if (R->have_m2) {
        const char *pn[8];
        plane_names(R, pn);
        identify_report_fit(f, &R->m2, pb, pn, o->axes);
    } else if ((o->method & IDENTIFY_FIT) && R->rc_m2 < 0) {
        fprintf(f, "\nMethod 2 failed: %s\n", amb_status_str(R->rc_m2));
    }

    if (R->have_m2 && R->have_m1_whole) {
        fprintf(f, "\nwhich method the data support\n");
        fprintf(f, "  whole-response residual with Method 1's ki, ks: %.4g um (%.3f x noise); "
                "with Method 2's: %.4g um (%.3f x noise)\n", R->m1_whole.sigma * 1e6,
                R->m1_whole.sigma / R->m2.noise, R->m2.sigma * 1e6, R->m2.sigma / R->m2.noise);
        char pv[32];
        if (R->p_m1 < 1e-16)
            snprintf(pv, sizeof pv, "p < 1e-16");
        else
            snprintf(pv, sizeof pv, "p = %.3g", R->p_m1);
        fprintf(f, "  test of Method 1's values in the whole-response model (chi2, 4 dof): "
                "%s: %s\n", pv, R->p_m1 < 0.05
                ? "the 1X vectors reject them; Method 2's are the better supported"
                : "consistent with the 1X vectors; Method 2's are the more precise");
    }
    if (o->update_rig)
        fprintf(f, "\nwrote %s with the ki, ks of Method %d\n", o->update_rig, R->update_from);
    fprintf(f, "\ntime: reading and synchronous extraction %.3f s, model solves %.3f s (CPU "
            "%.3f s and %.3f s)\n", R->t_read, R->t_model, R->c_read, R->c_model);
}

static json_t *report_json(const report *R)
{
    const ident_problem *pb = R->pb;
    json_t *doc = json_object(), *a = json_array();
    json_object_set_new(doc, "command", json_string("identify"));
    json_object_set_new(doc, "rig", json_string(R->o->rig_path));
    for (size_t j = 0; j < R->nrun; j++) {
        const ident_run *run = &pb->run[j];
        json_array_append_new(a, json_pack(
            "{s:s,s:o,s:o,s:o,s:o,s:I,s:f,s:b,s:o}", "file", R->lg[j].name,
            "kp_A_per_m", identify_json_rs(run->pid[0].kp, run->pid[1].kp), "kint_A_per_m_s",
            identify_json_rs(run->pid[0].kint, run->pid[1].kint), "kd_A_s_per_m",
            identify_json_rs(run->pid[0].kd, run->pid[1].kd), "fb_rad_per_s",
            identify_json_rs(run->pid[0].fb, run->pid[1].fb), "vectors", (json_int_t)run->n,
            "noise_m",
            R->lg[j].noise, "keyphasor", !R->lg[j].no_key, "key_faults",
            key_faults_json_or_null(&R->lg[j].kf)));
    }
    json_object_set_new(doc, "runs", a);
    a = json_array();
    for (size_t q = 0; q < R->m1.npeak; q++) {
        const ident_peak *pk = &R->m1.peak[q];
        json_t *fl = json_array();
        if (pk->flags & IDENT_PEAK_EDGE)
            json_array_append_new(fl, json_string("edge"));
        if (pk->flags & IDENT_PEAK_PHASE)
            json_array_append_new(fl, json_string("small_phase_change"));
        if (pk->flags & IDENT_PEAK_RS_CLOSE)
            json_array_append_new(fl, json_string("r_s_not_apart"));
        if (pk->flags & IDENT_PEAK_NOMODEL)
            json_array_append_new(fl, json_string("no_model_peak"));
        if (pk->flags & IDENT_PEAK_OUTLIER)
            json_array_append_new(fl, json_string("contradicted"));
        if (pk->flags & IDENT_PEAK_RINGING)
            json_array_append_new(fl, json_string("ringing"));
        json_array_append_new(a, json_pack(
            "{s:I,s:s,s:s,s:f,s:f,s:f,s:f,s:f,s:o,s:o,s:o,s:o,s:b,s:o}", "run",
            (json_int_t)(pk->run + 1), "station", pb->station_name[pk->station], "axis",
            axn[pk->axis], "speed_rad_per_s", pk->nc, "u_rad_per_s", pk->u, "bias_rad_per_s",
            pk->bias, "raw_speed_rad_per_s", pk->m.speed, "amp_m", pk->m.amp, "af",
            identify_json_num(pk->m.af), "dphase_rad", identify_json_num(pk->m.dphase),
            "model_m1_rad_per_s", identify_json_num(R->model_m1 ? R->model_m1[q] : NAN),
            "model_m2_rad_per_s", identify_json_num(R->model_m2 ? R->model_m2[q] : NAN),
            "used", pk->used, "flags", fl));
    }
    json_object_set_new(doc, "peaks", a);
    if (R->have_m1) {
        const ident_match_result *m = &R->m1;
        json_t *o = json_object(), *rr = json_array();
        for (size_t j = 0; j < R->nrun; j++)
            json_array_append_new(rr, identify_report_match_run_json(&m->run[j]));
        json_object_set_new(o, "runs", rr);
        json_object_set_new(o, "passes", json_integer(m->outer));
        json_object_set_new(o, "converged", json_boolean(m->converged));
        json_object_set_new(o, "model_evaluations", json_integer(m->nfev));
        for (int ax = 0; ax < 2; ax++) {
            const char *names[64];
            for (size_t k = 0; k < m->npairs[ax] && k < 64; k++)
                names[k] = R->lg[m->pair_run[ax][k]].name;
            json_object_set_new(o, axn[ax], m->npairs[ax]
                ? identify_report_kefit_json(m->pairs[ax], m->npairs[ax],
                                             m->npairs[ax] <= 64 ? names : NULL, &m->fit[ax],
                                             m->resid[ax], m->lev[ax])
                : json_null());
        }
        json_object_set_new(o, "joint", identify_joint_json(&m->joint));
        json_object_set_new(o, "next_run", identify_joint_next_json(&R->next,
                                                                    R->next_range_from_model));
        int unsep = (m->npairs[0] && !m->fit[0].separable) ||
                        (m->npairs[1] && !m->fit[1].separable);
        json_object_set_new(o, "suggest_from", json_string(R->next.ok ? "joint" : unsep
                                                           ? "line" : "none"));
        json_object_set_new(doc, "match", o);
    }
    if (R->have_m2) {
        const ident_fit_result *m = &R->m2;
        json_t *o = json_object(), *cov = json_array(), *rr = json_array();
        for (int ax = 0; ax < 2; ax++)
            json_object_set_new(o, axn[ax], identify_report_fit_axis_json(m, ax));
        identify_report_fit_ci_json(o, m);
        for (int k = 0; k < 16; k++)
            json_array_append_new(cov, identify_json_num(m->cov[k]));
        json_object_set_new(o, "covariance_ki_r_ks_r_ki_s_ks_s", cov);
        for (size_t j = 0; j < R->nrun; j++)
            json_array_append_new(rr, json_pack("{s:f,s:f,s:s}", "rms_residual_m", m->run_rms[j],
                                                "rms_vector_m", m->run_amp[j], "sweep_model",
                                                ident_sweep_name(m->run_treat[j])));
        json_object_set_new(o, "runs", rr);
        const char *pn[8];
        plane_names(R, pn);
        json_object_set_new(o, "unbalance", identify_unb_json(m, pn));
        json_object_set_new(o, "sigma_m", json_real(m->sigma));
        json_object_set_new(o, "noise_m", json_real(m->noise));
        json_object_set_new(o, "iterations", json_integer(m->iter));
        json_object_set_new(o, "model_evaluations", json_integer(m->nfev));
        json_object_set_new(o, "stop", json_string(identify_report_stop_word(m->stop)));
        json_object_set_new(o, "residuals", json_integer((json_int_t)m->nres));
        json_object_set_new(o, "dof", json_integer(m->dof));
        json_object_set_new(doc, "fit", o);
    }
    if (R->have_m2 && R->have_m1_whole)
        json_object_set_new(doc, "comparison", json_pack(
            "{s:f,s:f,s:f,s:s}", "sigma_m1_values_m", R->m1_whole.sigma, "sigma_m2_values_m",
            R->m2.sigma, "p_m1_values", R->p_m1, "better_supported",
            R->p_m1 < 0.05 ? "fit" : "both consistent; fit more precise"));
    json_object_set_new(doc, "updated_rig", R->o->update_rig ? json_string(R->o->update_rig)
                                                             : json_null());
    json_object_set_new(doc, "time_read_s", json_real(R->t_read));
    json_object_set_new(doc, "time_model_s", json_real(R->t_model));
    json_object_set_new(doc, "cpu_read_s", json_real(R->c_read));
    json_object_set_new(doc, "cpu_model_s", json_real(R->c_model));
    return doc;
}

/* The kp range (A/m, the same kp on both axes, the runs' other PID terms) over which the
 * closed loop with bearings ki, ks is stable at the runs' top speed (every eigenvalue of
 * fe_modes.h in the left half plane) with ke = kp ki - ks >= ks / 2 on both axes: the
 * contiguous stretch of a geometric scan (0.25 .. 4 times kp0, 25 points) around kp0.
 * 0 if it cannot be told (then kefit's heuristic stands). */
static int stable_kp_range(const rig *r, const rotor_pid pid[2], const double ki[2],
                           const double ks[2], double kp0, double wtop, double *lo,
                           double *hi)
{
    fe_model *m = NULL;
    fe_damping *dm = NULL;
    int ok = 0;
    amb_axis *ax = calloc(2 * r->rotor.namb, sizeof *ax);
    if (!ax || fe_model_create(&r->rotor, &m, NULL) != AMB_OK ||
        fe_damping_create(m, &r->rotor.damping, 0, &dm, NULL) != AMB_OK)
        goto done;
    enum { NS = 25 };
    int stable[NS];
    double kp[NS];
    for (int k = 0; k < NS; k++) {
        kp[k] = kp0 * pow(16.0, (double)k / (NS - 1)) / 4.0;
        amb_model_axes(&r->rotor, ax);
        int good = 1;
        for (size_t b = 0; b < r->rotor.namb; b++)
            for (int a = 0; a < 2; a++) {
                amb_axis *x = &ax[2 * b + a];
                x->ki = ki[a];
                x->ks = ks[a];
                x->pid = pid[a];
                x->pid.kp = kp[k];
                good &= kp[k] * ki[a] - ks[a] >= 0.5 * ks[a];
            }
        fe_modes_opts mo;
        memset(&mo, 0, sizeof mo);
        mo.kind = CLOSED_LOOP_CONTROLLER;
        mo.speed = wtop;
        mo.ax = ax;
        fe_modes *md = NULL;
        if (good && fe_modes_compute(m, dm, &mo, &md, NULL) == AMB_OK) {
            for (size_t q = 0; q < md->nmode; q++)
                good &= creal(md->mode[q].lambda) < 0;
        } else
            good = 0;
        fe_modes_free(md);
        stable[k] = good;
    }
    int c = NS / 2;                       /* kp0 itself */
    if (!stable[c])
        goto done;
    int a0 = c, a1 = c;
    while (a0 > 0 && stable[a0 - 1])
        a0--;
    while (a1 + 1 < NS && stable[a1 + 1])
        a1++;
    *lo = kp[a0];
    *hi = kp[a1];
    ok = 1;
done:
    fe_damping_free(dm);
    fe_model_free(m);
    free(ax);
    return ok;
}

/* One `identify` invocation: what is read (parse), computed and reported. */
typedef struct ilog {
    const identify_opts *o;
    const amb_env *env;
    rig *r;
    report R;
    amb_diag d;
    ident_run *runs;
    size_t *stn, *pln;
    const char **sname;
    ident_problem pb;
    ident_resp *resp;
    ident_match_params mp;
    size_t threads;               /* AMBKIT_THREADS' worker count asked for; 0: one a core */
    int m1_values;                /* 1: Method 1 gave separable, finite values on both axes */
    double ki1[2], ks1[2];        /* A/m, N/m: Method 1's values */
} ilog;

/* Parse: the rig and every run's log. EXIT_DONE or the exit status of the failure. */
static int ilog_read(ilog *L)
{
    const identify_opts *o = L->o;
    int rc;
    if ((rc = rig_load(o->rig_path, &L->r, &L->d)) != AMB_OK)
        return amb_env_fail(L->env, rc, &L->d);
    rig *r = L->r;
    L->R.r = r;
    if (r->rotor.namb == 0 || r->map.nstation == 0) {
        amb_diag_init(&L->d, o->rig_path);
        amb_diag_set(&L->d, 0, 0, "the rig needs magnetic bearings and sensor stations; "
                     "expected 'ambs' and 'sensors'");
        return amb_env_fail(L->env, AMB_EINPUT, &L->d);
    }
    L->R.lg = calloc(o->nrun, sizeof *L->R.lg);
    L->runs = calloc(o->nrun, sizeof *L->runs);
    if (!L->R.lg || !L->runs)
        return EXIT_INTERNAL;
    double t0 = now_s(), c0 = cpu_s();
    L->threads = workers_parse(getenv("AMBKIT_THREADS"));   /* docs/performance.md */
    size_t nw = workers_count(L->threads, o->nrun);
    if ((rc = identify_read_par(o, r, L->R.lg, nw, &L->d)) != AMB_OK)
        return amb_env_fail(L->env, rc, &L->d);
    for (size_t j = 0; j < o->nrun; j++)
        L->runs[j] = L->R.lg[j].run;
    int korder = ident_noise_order(L->runs, o->nrun, 2 * r->map.nstation);   /* ident_noise.h */
    for (size_t j = 0; j < o->nrun; j++)
        L->R.lg[j].noise = ident_noise_run(&L->runs[j], 2 * r->map.nstation, korder);
    L->R.t_read = now_s() - t0;
    L->R.c_read = cpu_s() - c0;
    return EXIT_DONE;
}

/* The problem: sensor stations and balancing planes (the rig's, else its first 8 disks). */
static int ilog_problem(ilog *L)
{
    const rig *r = L->r;
    size_t ns = r->map.nstation, np = r->nplane;
    L->stn = calloc(ns, sizeof *L->stn);
    L->sname = calloc(ns, sizeof *L->sname);
    L->pln = calloc(np ? np : r->rotor.ndisk, sizeof *L->pln);
    if (!L->stn || !L->sname || !L->pln)
        return EXIT_INTERNAL;
    for (size_t k = 0; k < ns; k++) {
        L->stn[k] = r->map.station[k].node;
        L->sname[k] = r->map.station[k].name;
    }
    if (np)
        for (size_t p = 0; p < np; p++)
            L->pln[p] = r->plane[p].node;
    else {
        np = r->rotor.ndisk < 8 ? r->rotor.ndisk : 8;
        for (size_t p = 0; p < np; p++)
            L->pln[p] = r->rotor.disk[p].node;
    }
    if (np == 0 || np > 8) {
        amb_diag_init(&L->d, L->o->rig_path);
        amb_diag_set(&L->d, 0, 0, "%zu balancing planes; expected 1 to 8 planes where the "
                     "unbalance can sit", np);
        return amb_env_fail(L->env, AMB_EINPUT, &L->d);
    }
    L->pb = (ident_problem){ &r->rotor, ns, L->stn, L->sname, np, L->pln, L->o->nrun,
                             L->runs };
    L->R.pb = &L->pb;
    return EXIT_DONE;
}

/* The model's peaks of every run at (ki, ks) into model (per peak). */
static int ilog_predict(ilog *L, const double ki[2], const double ks[2], double *model)
{
    for (size_t j = 0; j < L->o->nrun; j++) {
        int rc = ident_match_predict(&L->mp, &L->pb, L->resp, j, ki, ks, NULL, &L->R.m1, model);
        if (rc < 0)
            return amb_env_fail(L->env, rc, &L->d);
    }
    return EXIT_DONE;
}

/* Compute, Method 1 (or only the measured peaks when it is not asked for or fails). */
static int ilog_method1(ilog *L)
{
    const identify_opts *o = L->o;
    report *R = &L->R;
    int rc;
    amb_diag_init(&L->d, o->rig_path);
    ident_resp_params rp;
    memset(&rp, 0, sizeof rp);
    rp.wlo = INFINITY;
    for (size_t j = 0; j < o->nrun; j++)
        for (size_t i = 0; i < L->runs[j].n; i++) {
            rp.wlo = fmin(rp.wlo, L->runs[j].speed[i]);
            rp.whi = fmax(rp.whi, L->runs[j].speed[i]);
        }
    rp.wlo *= 0.7;     /* Method 1 searches +-25% around each peak */
    rp.whi *= 1.3;
    if ((rc = ident_resp_create(&L->r->rotor, &rp, L->stn, L->pb.nstation, L->pln,
                                L->pb.nplane, &L->resp, &L->d)) != AMB_OK)
        return amb_env_fail(L->env, rc, &L->d);
    memset(&L->mp, 0, sizeof L->mp);
    L->mp.fit.kp_lo = o->kp_lo;
    L->mp.fit.kp_hi = o->kp_hi;
    L->mp.threads = L->threads;                 /* Method 1's workers: the same count asked */
    if (o->method & IDENTIFY_MATCH) {
        R->rc_m1 = ident_match_solve(&L->mp, &L->pb, L->resp, &R->m1, &L->d);
        R->have_m1 = R->rc_m1 >= 0;
    }
    if (!R->have_m1) {
        ident_match_result_release(&R->m1);
        if ((rc = ident_match_measure(&L->mp, &L->pb, L->resp, &R->m1, &L->d)) < 0)
            return amb_env_fail(L->env, rc, &L->d);
    }
    R->model_m1 = calloc(R->m1.npeak + 1, sizeof *R->model_m1);
    R->model_m2 = calloc(R->m1.npeak + 1, sizeof *R->model_m2);
    if (!R->model_m1 || !R->model_m2)
        return EXIT_INTERNAL;
    for (size_t q = 0; q < R->m1.npeak; q++)
        R->model_m1[q] = R->model_m2[q] = NAN;
    if (!R->have_m1)
        return EXIT_DONE;
    L->m1_values = 1;
    for (int a = 0; a < 2; a++) {
        L->ki1[a] = R->m1.ki[a];
        L->ks1[a] = R->m1.ks[a];
        if (!(R->m1.fit[a].separable && isfinite(L->ks1[a])))
            L->m1_values = 0;
    }
    return L->m1_values ? ilog_predict(L, L->ki1, L->ks1, R->model_m1) : EXIT_DONE;
}

/* Compute, Method 2 (started where Method 1 ended), and Method 1's values in its model. */
static int ilog_method2(ilog *L)
{
    report *R = &L->R;
    if (!(L->o->method & IDENTIFY_FIT))
        return EXIT_DONE;
    ident_fit_params fp;
    memset(&fp, 0, sizeof fp);
    if (L->m1_values)
        for (int a = 0; a < 2; a++) {
            fp.ki0[a] = L->ki1[a] > 0 ? L->ki1[a] : 0;
            fp.ks0[a] = L->ks1[a] > 0 ? L->ks1[a] : 0;
        }
    R->rc_m2 = ident_fit_solve(&fp, &L->pb, L->resp, &R->m2);
    R->have_m2 = R->rc_m2 >= 0;
    if (!R->have_m2)
        return EXIT_DONE;
    int status = ilog_predict(L, R->m2.ki, R->m2.ks, R->model_m2);
    if (status != EXIT_DONE)
        return status;
    if (L->m1_values && ident_fit_eval(&fp, &L->pb, L->resp, L->ki1, L->ks1, &R->m1_whole) ==
                            AMB_OK) {
        R->have_m1_whole = 1;
        double x = (2 * R->m1_whole.cost - 2 * R->m2.cost) / (R->m2.sigma * R->m2.sigma);
        R->p_m1 = chi2_4_sf(x);
    }
    return EXIT_DONE;
}

/* The usable kp range of axis a (A/m) with bearings ki, ks (both axes): where the
 * model's closed loop is stable at the runs' top speed with ke >= ks/2, and the same
 * run-up still passes every used peak of the axis 3% inside its speed range; with u
 * (NULL: none) the standard errors of ki_a, ks_a, for every ki, ks within 2 u of them. 0
 * if it cannot be told. */
static int ilog_kp_range(const ilog *L, int a, const double ki[2], const double ks[2],
                         const double *u, double *lo, double *hi)
{
    const ident_run *runs = L->runs;
    size_t nrun = L->o->nrun;
    const report *R = &L->R;
    double kp0 = 0, wtop = 0;
    for (size_t j = 0; j < nrun; j++) {
        kp0 += runs[j].pid[a].kp / (double)nrun;
        for (size_t i = 0; i < runs[j].n; i++)
            wtop = fmax(wtop, runs[j].speed[i]);
    }
    /* the run-up must still pass every peak, 3% inside its speed range: a rigid
     * mode's speed goes with sqrt(ke), so ke stays within
     * ke_j ((1.03 wlo / Nc)^2 .. (0.97 wtop / Nc)^2) for each used peak */
    double wlo = INFINITY, kelo = 0, kehi = INFINITY;
    for (size_t j = 0; j < nrun; j++)
        for (size_t i = 0; i < runs[j].n; i++)
            wlo = fmin(wlo, runs[j].speed[i]);
    for (size_t q = 0; q < R->m1.npeak; q++) {
        const ident_peak *pk = &R->m1.peak[q];
        double kej = R->m1.run[pk->run].ke[a];
        if (!pk->used || pk->axis != a || !isfinite(kej))
            continue;
        kelo = fmax(kelo, kej * pow(1.03 * wlo / pk->nc, 2));
        kehi = fmin(kehi, kej * pow(0.97 * wtop / pk->nc, 2));
    }
    if (!stable_kp_range(L->r, runs[0].pid, ki, ks, kp0, wtop, lo, hi))
        return 0;
    double dki = u ? 2 * u[0] : 0, dks = u ? 2 * u[1] : 0;
    if (isfinite(kehi) && kehi > kelo && ki[a] > dki) {
        *lo = fmax(*lo, (kelo + ks[a] + dks) / (ki[a] - dki));
        *hi = fmin(*hi, (kehi + ks[a] - dks) / (ki[a] + dki));
    }
    return 1;
}

/* Compute: an axis Method 1 could not separate gets suggested kp inside the model's stable
 * range, refitted. */
static void ilog_suggest_kp(ilog *L, int a)
{
    const rig *r = L->r;
    report *R = &L->R;
    double ki[2], ks[2], lo, hi;
    for (int b = 0; b < 2; b++) {
        ki[b] = R->m1.fit[b].separable ? R->m1.fit[b].ki : r->rotor.amb[0].ki[b];
        ks[b] = R->m1.fit[b].separable ? R->m1.fit[b].ks : r->rotor.amb[0].ks[b];
    }
    if (!ilog_kp_range(L, a, ki, ks, NULL, &lo, &hi))
        return;
    kefit_params kp = L->mp.fit;
    kp.ki_design = r->rotor.amb[0].ki[a];
    kp.ks_design = r->rotor.amb[0].ks[a];
    kp.kp_lo = lo;
    kp.kp_hi = hi > lo ? hi : 0;
    kefit_solve(&kp, R->m1.pairs[a], R->m1.npairs[a], &R->m1.fit[a], R->m1.resid[a],
                R->m1.lev[a]);
    R->kp_range_from_model[a] = 1;
}

/* Compute: where an axis is not separable by the line and Method 1 joint was formed, the
 * next run's kp from the joint's covariance (ident_match_suggest.h), over --kp-range or
 * each axis's usable range for every ki, ks within two of the joint's standard errors
 * (near the range's ends a wrong ks moves the peaks out of the run-up). */
static void ilog_suggest_joint(ilog *L)
{
    report *R = &L->R;
    ident_match_design dp;
    memset(&dp, 0, sizeof dp);
    const ident_match_joint *jr = &R->m1.joint;
    for (int a = 0; a < 2; a++) {
        double u[2] = { jr->se_ki[a], jr->se_ks[a] };
        if (L->o->kp_lo > 0) {
            dp.kp_lo[a] = L->o->kp_lo;
            dp.kp_hi[a] = L->o->kp_hi;
        } else if (!ilog_kp_range(L, a, jr->ki, jr->ks, u, &dp.kp_lo[a], &dp.kp_hi[a]))
            return;
    }
    ident_match_suggest(&dp, &L->pb, &R->m1, &R->next);
    R->next_range_from_model = !(L->o->kp_lo > 0);
}

/* --update-rig: the whole response's values if it ran, else Method 1's separable axes. */
static int ilog_update_rig(ilog *L)
{
    const identify_opts *o = L->o;
    report *R = &L->R;
    double ki[2], ks[2];
    int axes = 0, rc;
    if (R->have_m2) {              /* the whole response: the better supported */
        R->update_from = 2;
        for (int a = 0; a < 2; a++) {
            ki[a] = R->m2.ki[a];
            ks[a] = R->m2.ks[a];
            if (o->axes & (1 << a))
                axes |= 1 << a;
        }
    } else if (R->have_m1) {
        R->update_from = 1;
        for (int a = 0; a < 2; a++) {
            ki[a] = R->m1.ki[a];
            ks[a] = R->m1.ks[a];
            if ((o->axes & (1 << a)) && R->m1.fit[a].separable && isfinite(ks[a]))
                axes |= 1 << a;
        }
    }
    if (!axes) {
        amb_diag_init(&L->d, o->update_rig);
        amb_diag_set(&L->d, 0, 0, "no axis was identified; nothing to write (the report "
                     "says why)");
        print_table(L->env->err, R);
        return amb_env_fail(L->env, AMB_EINPUT, &L->d);
    }
    if ((rc = identify_rigout_write(o->rig_path, o->update_rig, o->force, axes, ki, ks,
                                    &L->d)) != AMB_OK)
        return amb_env_fail(L->env, rc, &L->d);
    return EXIT_DONE;
}

/* Report: the table or the JSON document. */
static int ilog_report(ilog *L)
{
    const identify_opts *o = L->o;
    if (o->json) {
        json_t *doc = report_json(&L->R);
        json_dumpf(doc, L->env->out, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
        fputc('\n', L->env->out);
        json_decref(doc);
    } else {
        print_table(L->env->out, &L->R);
    }
    if ((o->method & IDENTIFY_MATCH) && !L->R.have_m1 && !L->R.have_m2)
        return amb_env_fail(L->env, L->R.rc_m1, &L->d);
    return EXIT_DONE;
}

static void ilog_release(ilog *L)
{
    if (L->R.lg)
        for (size_t j = 0; j < L->o->nrun; j++)
            identify_log_release(&L->R.lg[j]);
    free(L->R.lg);
    free(L->runs);
    free(L->stn);
    free(L->sname);
    free(L->pln);
    free(L->R.model_m1);
    free(L->R.model_m2);
    ident_match_result_release(&L->R.m1);
    ident_fit_result_release(&L->R.m2);
    ident_fit_result_release(&L->R.m1_whole);
    ident_resp_free(L->resp);
    rig_free(L->r);
}

int identify_logs(const identify_opts *o, const amb_env *env)
{
    ilog L;
    memset(&L, 0, sizeof L);
    L.o = o;
    L.env = env;
    L.R.o = o;
    L.R.nrun = o->nrun;
    int status = ilog_read(&L);
    if (status == EXIT_DONE)
        status = ilog_problem(&L);
    double t0 = now_s(), c0 = cpu_s();
    if (status == EXIT_DONE)
        status = ilog_method1(&L);
    if (status == EXIT_DONE && (o->method & IDENTIFY_FIT))
        cli_progress_note(o->progress, "identify: fitting the whole response (Method 2)");
    if (status == EXIT_DONE)
        status = ilog_method2(&L);
    if (status == EXIT_DONE && L.R.have_m1 && !(o->kp_lo > 0))
        for (int a = 0; a < 2; a++)
            if (L.R.m1.npairs[a] > 0 && !L.R.m1.fit[a].separable)
                ilog_suggest_kp(&L, a);
    if (status == EXIT_DONE && L.R.have_m1 && L.R.m1.joint.ok &&
        (!L.R.m1.fit[0].separable || !L.R.m1.fit[1].separable))
        ilog_suggest_joint(&L);
    L.R.t_model = now_s() - t0;
    L.R.c_model = cpu_s() - c0;
    if (status == EXIT_DONE && o->update_rig)
        status = ilog_update_rig(&L);
    if (status == EXIT_DONE)
        status = ilog_report(&L);
    if (status == EXIT_DONE && env->obs && env->obs->identify)   /* ambkit report, plot ident */
        status = env->obs->identify(env->obs->ctx, &(identify_view){
            o, L.r, L.R.lg, o->nrun, &L.pb, L.resp, &L.R.m1, L.R.have_m1, L.R.model_m1, &L.R.m2,
            L.R.have_m2, &L.R.m1_whole, L.R.have_m1_whole, L.R.p_m1 });
    ilog_release(&L);
    return status;
}
