/* response_out.c - the table, CSV, JSON and pictures of `ambkit response` (response_out.h). */
#include "response_out.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot_bode.h"
#include "plot_polar.h"
#include "plot_units.h"

#define RPM PLOT_RPM_PER_RAD_S
#define DEG PLOT_DEG_PER_RAD

static double complex at(const response_result *r, size_t k, size_t s, int c)
{
    return r->X[(k * r->nsta + s) * 2 + (size_t)c];
}

/* The grid speed of the largest |X| of station s, component c; its index. */
static size_t grid_peak(const response_result *r, size_t s, int c)
{
    size_t best = 0;
    for (size_t k = 1; k < r->nw; k++)
        if (cabs(at(r, k, s, c)) > cabs(at(r, best, s, c)))
            best = k;
    return best;
}

static const char *support_words(const response_result *r, char *buf, size_t n)
{
    if (r->kind == CLOSED_LOOP_FREE)
        snprintf(buf, n, "free (no bearing force)");
    else if (r->kind == CLOSED_LOOP_STIFFNESS)
        snprintf(buf, n, "an isotropic spring of %.6g N/m on each bearing axis", r->stiffness);
    else
        snprintf(buf, n, "the PID bearings");
    return buf;
}

void response_out_table(FILE *f, const response_result *r)
{
    char sup[128];
    fprintf(f, "rig       %s (%s)\n", r->rig_name[0] ? r->rig_name : "(no name)", r->rig);
    fprintf(f, "support   %s%s\n", support_words(r, sup, sizeof sup),
            r->undamped ? ", no structural damping" : "");
    if (r->kind == CLOSED_LOOP_CONTROLLER)
        for (size_t j = 0; j < 2 * r->namb; j++) {
            const amb_axis *a = &r->ax[j];
            fprintf(f, "  bearing %s axis %c: kp %.6g A/m, kint %.6g A/(m s), kd %.6g A s/m, "
                    "fb %.6g rad/s, ki %.6g N/A, ks %.6g N/m, ke = kp ki - ks %.6g N/m\n",
                    r->amb[j / 2].name, j % 2 ? 's' : 'r', a->pid.kp, a->pid.kint, a->pid.kd,
                    a->pid.fb, a->ki, a->ks, a->pid.kp * a->ki - a->ks);
        }
    for (size_t u = 0; u < r->nunb; u++)
        fprintf(f, "unbalance %s (node %zu): %.4g g at %.4g deg, radius %.4g mm = %.4g g mm\n",
                r->unb_name[u], r->unb[u].node + 1, r->unb[u].m * 1e3, r->unb[u].alpha * DEG,
                r->unb[u].e * 1e3, r->unb[u].m * r->unb[u].e * 1e6);
    fprintf(f, "speeds    %.6g to %.6g rpm, %zu points\n\n", r->w[0] * RPM,
            r->w[r->nw - 1] * RPM, r->nw);
    fprintf(f, "largest 1X on the grid (0-pk, phase lead):\n");
    fprintf(f, "  %-10s %5s %4s %12s %12s %14s %12s\n", "station", "node", "dir", "amp [um]",
            "phase [deg]", "speed [rpm]", "[rad/s]");
    for (size_t s = 0; s < r->nsta; s++)
        for (int c = 0; c < 2; c++) {
            size_t k = grid_peak(r, s, c);
            double complex x = at(r, k, s, c);
            fprintf(f, "  %-10s %5zu %4s %12.4g %12.1f %14.1f %12.2f\n", r->sta[s].name,
                    r->sta[s].node + 1, c ? "y" : "x", cabs(x) * 1e6, carg(x) * DEG,
                    r->w[k] * RPM, r->w[k]);
        }
    fprintf(f, "\n%12s %10s", "speed [rpm]", "[rad/s]");
    for (size_t s = 0; s < r->nsta; s++)
        for (int c = 0; c < 2; c++) {
            char lab[48];
            snprintf(lab, sizeof lab, "%s%s [um]", c ? "y" : "x", r->sta[s].name);
            fprintf(f, " %17s %9s", lab, "[deg]");
        }
    fprintf(f, "\n");
    for (size_t k = 0; k < r->nw; k++) {
        fprintf(f, "%12.1f %10.2f", r->w[k] * RPM, r->w[k]);
        for (size_t s = 0; s < r->nsta; s++)
            for (int c = 0; c < 2; c++) {
                double complex x = at(r, k, s, c);
                fprintf(f, " %17.4g %9.1f", cabs(x) * 1e6, carg(x) * DEG);
            }
        fprintf(f, "\n");
    }
}

int response_out_csv(const char *path, const response_result *r)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "speed[rpm],speed[rad/s],station,node,x_amp[um],x_phase_lead[deg],y_amp[um],"
            "y_phase_lead[deg]\n");
    for (size_t k = 0; k < r->nw; k++)
        for (size_t s = 0; s < r->nsta; s++) {
            double complex x = at(r, k, s, 0), y = at(r, k, s, 1);
            fprintf(f, "%.9g,%.9g,%s,%zu,%.9g,%.9g,%.9g,%.9g\n", r->w[k] * RPM, r->w[k],
                    r->sta[s].name, r->sta[s].node + 1, cabs(x) * 1e6, carg(x) * DEG,
                    cabs(y) * 1e6, carg(y) * DEG);
        }
    int bad = ferror(f);
    return fclose(f) != 0 || bad ? -1 : 0;
}

static json_t *station_json(const response_result *r, size_t s)
{
    json_t *o = json_object();
    json_object_set_new(o, "name", json_string(r->sta[s].name));
    json_object_set_new(o, "node", json_integer((json_int_t)r->sta[s].node + 1));
    json_object_set_new(o, "kind", json_string(s < r->nsensor ? "sensor" : "node"));
    static const char *const key[2][2] = { { "x_amp_m", "x_phase_lead_deg" },
                                           { "y_amp_m", "y_phase_lead_deg" } };
    for (int c = 0; c < 2; c++) {
        json_t *amp = json_array(), *ph = json_array();
        for (size_t k = 0; k < r->nw; k++) {
            json_array_append_new(amp, json_real(cabs(at(r, k, s, c))));
            json_array_append_new(ph, json_real(carg(at(r, k, s, c)) * DEG));
        }
        json_object_set_new(o, key[c][0], amp);
        json_object_set_new(o, key[c][1], ph);
        size_t kp = grid_peak(r, s, c);
        json_t *pk = json_pack("{s:f, s:f, s:f}", "speed_rad_per_s", r->w[kp], "speed_rpm",
                               r->w[kp] * RPM, "amp_m", cabs(at(r, kp, s, c)));
        json_object_set_new(o, c ? "y_peak" : "x_peak", pk);
    }
    return o;
}

int response_out_json(FILE *f, const response_result *r)
{
    json_t *doc = json_object(), *unb = json_array(), *sta = json_array(), *w = json_array();
    json_object_set_new(doc, "command", json_string("response"));
    json_object_set_new(doc, "rig", json_string(r->rig));
    static const char *const kinds[] = { "free", "stiffness", "controller" };
    json_object_set_new(doc, "support", json_string(kinds[r->kind]));
    if (r->kind == CLOSED_LOOP_STIFFNESS)
        json_object_set_new(doc, "stiffness_N_per_m", json_real(r->stiffness));
    json_object_set_new(doc, "damped", json_boolean(!r->undamped));
    if (r->kind == CLOSED_LOOP_CONTROLLER) {
        json_t *ax = json_array();
        for (size_t j = 0; j < 2 * r->namb; j++) {
            const amb_axis *a = &r->ax[j];
            json_array_append_new(ax, json_pack(
                "{s:s, s:s, s:f, s:f, s:f, s:f, s:f, s:f, s:f}", "bearing", r->amb[j / 2].name,
                "axis", j % 2 ? "s" : "r", "kp_A_per_m", a->pid.kp, "kint_A_per_m_s", a->pid.kint,
                "kd_A_s_per_m", a->pid.kd, "fb_rad_per_s", a->pid.fb, "ki_N_per_A", a->ki, "ks_N_per_m", a->ks,
                "ke_N_per_m", a->pid.kp * a->ki - a->ks));
        }
        json_object_set_new(doc, "bearing_axes", ax);
    }
    for (size_t u = 0; u < r->nunb; u++)
        json_array_append_new(unb, json_pack("{s:s, s:I, s:f, s:f, s:f}", "name", r->unb_name[u],
                                             "node", (json_int_t)r->unb[u].node + 1, "mass_kg",
                                             r->unb[u].m, "angle_deg", r->unb[u].alpha * DEG,
                                             "radius_m", r->unb[u].e));
    json_object_set_new(doc, "unbalance", unb);
    for (size_t k = 0; k < r->nw; k++)
        json_array_append_new(w, json_real(r->w[k]));
    json_object_set_new(doc, "speeds_rad_per_s", w);
    for (size_t s = 0; s < r->nsta; s++)
        json_array_append_new(sta, station_json(r, s));
    json_object_set_new(doc, "stations", sta);
    int rc = json_dumpf(doc, f, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', f);
    json_decref(doc);
    return rc;
}

/* 1 if every station whirls in circles: |X_y| = |X_x| within 1e-6 at every speed (isotropic
 * bearings), so the y curves would hide under the x ones. */
static int circular(const response_result *r)
{
    for (size_t k = 0; k < r->nw; k++)
        for (size_t s = 0; s < r->nsta; s++) {
            double ax = cabs(at(r, k, s, 0)), ay = cabs(at(r, k, s, 1));
            if (fabs(ax - ay) > 1e-6 * fmax(ax, ay) + 1e-15)
                return 0;
        }
    return 1;
}

int response_out_plots(const response_result *r, const char *png_bode, const char *png_polar)
{
    int circ = circular(r), step = circ ? 2 : 1;
    size_t ns = 2 * r->nsta > 16 ? 16 : 2 * r->nsta;
    ns = circ ? (ns + 1) / 2 : ns;
    double *amp = malloc((ns * r->nw + 1) * sizeof *amp);
    double *ph = malloc((ns * r->nw + 1) * sizeof *ph);
    char (*lab)[40] = malloc((ns + 1) * sizeof *lab);
    plot_bode_series bs[16];
    plot_polar_series ps[16];
    int rc = AMB_ENOMEM;
    if (!amp || !ph || !lab)
        goto done;
    for (size_t q = 0; q < ns; q++) {
        size_t s = q * (size_t)step / 2;
        int c = (int)(q * (size_t)step % 2);
        for (size_t k = 0; k < r->nw; k++) {
            double complex x = at(r, k, s, c);
            amp[q * r->nw + k] = cabs(x);
            ph[q * r->nw + k] = carg(x);
        }
        snprintf(lab[q], sizeof lab[q], "%s%s", c ? "y" : "x", r->sta[s].name);
        bs[q] = (plot_bode_series){ lab[q], r->nw, r->w, amp + q * r->nw, ph + q * r->nw, 0 };
        ps[q] = (plot_polar_series){ lab[q], r->nw, r->w, amp + q * r->nw, ph + q * r->nw, 0 };
    }
    char title[300], sup[128], what[160] = "";
    size_t u = 0;
    for (size_t k = 0; k < r->nunb && u < sizeof what; k++)
        u += (size_t)snprintf(what + u, sizeof what - u, "%s%s %.3g g@%.0f\u00b0", k ? ", " : "",
                              r->unb_name[k], r->unb[k].m * 1e3, r->unb[k].alpha * DEG);
    snprintf(title, sizeof title, "Model 1X response to %s; %s%s", what,
             support_words(r, sup, sizeof sup), circ ? "; y as x, 90\u00b0 behind" : "");
    plot_opts o;
    plot_opts_init(&o);
    o.title = title;
    rc = AMB_OK;
    if (png_bode) {
        plot_bode_data d = { ns, bs, 0, NULL, 0, 0, NULL };
        rc = plot_bode_write(&d, &o, png_bode, NULL);
    }
    if (png_polar && rc >= 0) {
        plot_polar_data d = { ns, ps, 0, 0, NULL };
        int rp = plot_polar_write(&d, &o, png_polar, NULL);
        if (rp != AMB_OK)
            rc = rp;
    }
done:
    free(amp);
    free(ph);
    free(lab);
    return rc;
}
