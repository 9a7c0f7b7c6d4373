/* report_spectra.c - the spectra of the logs at one speed on a report page
 * (report_spectra.h): `ambkit spectrum --full STATION --json` and `ambkit plot
 * fullspectrum` run in-process for every sensor station of the rig. */
#include "report_spectra.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "plot_cmd.h"
#include "report_html.h"
#include "rig.h"

#define RPM (60.0 / (2.0 * M_PI))
#define MAXST 8          /* stations tabulated (a rig has two or three) */

/* One station's full spectra of one log, averaged over the frames. */
typedef struct spec_row {
    double w0, w1, w;      /* rad/s: slowest, fastest and mean frame speed */
    double fwd[2], bwd[2]; /* 1X, 2X forward and backward whirl radii, display unit */
    double fpk, apk;       /* Hz, display unit: the strongest bin outside DC's main lobe */
    double dcx, dcy;       /* display unit: the means of x and y */
    size_t n;              /* frames */
    char unit[16];
} spec_row;

static double jnum(json_t *o, const char *k)
{
    json_t *v = json_object_get(o, k);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

/* The frames of a `spectrum --json` document into r. 0, or -1 (no frames). */
static int average(json_t *doc, spec_row *r)
{
    memset(r, 0, sizeof *r);
    r->w0 = INFINITY;
    r->w1 = -INFINITY;
    const char *u = json_string_value(json_object_get(doc, "unit"));
    snprintf(r->unit, sizeof r->unit, "%s", u ? u : "");
    json_t *fr = json_object_get(doc, "frames"), *f;
    size_t i;
    json_array_foreach(fr, i, f) {
        double w = jnum(f, "speed_rad_per_s");
        json_t *ol = json_object_get(f, "orders");
        r->w0 = fmin(r->w0, w);
        r->w1 = fmax(r->w1, w);
        r->w += w;
        for (size_t k = 0; k < 2; k++) {
            r->fwd[k] += jnum(json_array_get(ol, k), "forward_amp");
            r->bwd[k] += jnum(json_array_get(ol, k), "backward_amp");
        }
        r->fpk += jnum(f, "peak_Hz");
        r->apk += jnum(f, "peak_amp");
        r->dcx += jnum(f, "dc_x");
        r->dcy += jnum(f, "dc_y");
        r->n++;
    }
    if (r->n == 0)
        return -1;
    double n = (double)r->n;
    r->w /= n;
    for (size_t k = 0; k < 2; k++) {
        r->fwd[k] /= n;
        r->bwd[k] /= n;
    }
    r->fpk /= n;
    r->apk /= n;
    r->dcx /= n;
    r->dcy /= n;
    return 0;
}

/* `ambkit spectrum RIG LOG --full STATION --nfft N --pad 4 --orders 1,2 --json` into r.
 * 0 or -1. */
static int station_spectra(const char *rigp, const char *log, const char *station,
                           const char *nfft, const amb_env *env, FILE *err, spec_row *r)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len);
    if (!out)
        return -1;
    char *argv[] = { "spectrum", (char *)rigp, (char *)log, "--full", (char *)station, "--nfft",
                     (char *)nfft, "--pad", "4", "--orders", "1,2", "--json", NULL };
    amb_env e = { env->argv0, out, err, NULL };
    int st = cmd_spectrum(12, argv, &e);
    int bad = fclose(out) != 0;
    json_t *doc = !bad && st == EXIT_DONE ? json_loadb(buf, len, 0, NULL) : NULL;
    free(buf);
    int rc = doc ? average(doc, r) : -1;
    json_decref(doc);
    return rc;
}

/* `ambkit plot fullspectrum RIG LOG --channels STATION --nfft N --pad 4` onto the page
 * (the table's frames: a log at one speed needs no time resolution, and the long frame
 * keeps DC's main lobe narrow and the lines apart). */
static void station_picture(report_page *pg, const char *rigp, const char *log,
                            const char *station, const char *nfft, const amb_env *env)
{
    char *argv[] = { "fullspectrum", (char *)rigp, (char *)log, "--channels", (char *)station,
                     "--nfft", (char *)nfft, "--pad", "4", "-o", pg->png, "--force", "--size",
                     "1000x560", NULL };
    FILE *sink = fopen("/dev/null", "w");
    amb_env e = { env->argv0, sink ? sink : pg->err, pg->err, NULL };
    int st = plot_cmd_fullspectrum(14, argv, &e);
    if (sink)
        fclose(sink);
    char alt[160], cap[1400];
    snprintf(alt, sizeof alt, "full spectrum of station %s", station);
    snprintf(cap, sizeof cap, "The full spectrum of station %s in %s (the frame with the "
             "strongest line): whirl radius 0-pk against signed frequency, forward whirl "
             "(with the rotor) right of 0 Hz, backward left, the order lines +-1X, +-2X "
             "dashed.", station, log);
    if (st != EXIT_DONE || report_html_png(pg->body, pg->png, alt, cap) != 0)
        fprintf(pg->warn, "%s: no full-spectrum picture of station %s could be drawn\n", log,
                station);
    remove(pg->png);
}

/* One log: its table and pictures if it is at one speed. */
static void one_log(report_page *pg, const rig *rg, const char *rigp, const char *log,
                    size_t *ntab, const amb_env *env)
{
    const acq_map *m = &rg->map;
    spec_row r[MAXST];
    size_t ns = m->nstation < MAXST ? m->nstation : MAXST;
    /* frames of 4096 samples (1024 for a log shorter than that) */
    const char *nfft = "4096";
    for (size_t s = 0; s < ns; s++) {
        int rc = station_spectra(rigp, log, m->station[s].name, nfft, env, pg->err, &r[s]);
        if (rc != 0 && s == 0 && !strcmp(nfft, "4096")) {
            nfft = "1024";
            rc = station_spectra(rigp, log, m->station[s].name, nfft, env, pg->err, &r[s]);
        }
        if (rc != 0 || !(r[s].w1 - r[s].w0 <= 0.02 * r[s].w))
            return;   /* no spectra, or not at one speed (no speed: NaN) */
    }
    char id[32], cap[1200], h[9][48];
    const char *u = ns ? r[0].unit : "";
    snprintf(id, sizeof id, "spectrum%zu", ++*ntab);
    size_t nf = ns ? r[0].n : 0;
    snprintf(cap, sizeof cap, "Full spectra of %s at %.0f rpm (x + i y of each station, %zu "
             "frame%s of %s samples, Hann window, zero-padded 4 times%s): whirl radii 0-pk at "
             "+nX (forward) and -nX (backward), the strongest line outside DC's main lobe, "
             "and DC, the mean of x and y (probe offsets and the shaft's position)", log,
             ns ? r[0].w * RPM : 0, nf, nf == 1 ? "" : "s", nfft, nf == 1 ? "" : ", averaged");
    snprintf(h[0], sizeof h[0], "station");
    snprintf(h[1], sizeof h[1], "+1X [%s]", u);
    snprintf(h[2], sizeof h[2], "-1X [%s]", u);
    snprintf(h[3], sizeof h[3], "+2X [%s]", u);
    snprintf(h[4], sizeof h[4], "-2X [%s]", u);
    snprintf(h[5], sizeof h[5], "peak [Hz]");
    snprintf(h[6], sizeof h[6], "peak [%s]", u);
    snprintf(h[7], sizeof h[7], "DC x [%s]", u);
    snprintf(h[8], sizeof h[8], "DC y [%s]", u);
    const char *head[9];
    for (int k = 0; k < 9; k++)
        head[k] = h[k];
    report_html_table_begin(pg->body, id, cap, head, 9);
    for (size_t s = 0; s < ns; s++)
        report_html_rowf(pg->body, "%s|%.3f|%.3f|%.3f|%.3f|%.2f|%.3f|%.3f|%.3f",
                         m->station[s].name, r[s].fwd[0], r[s].bwd[0], r[s].fwd[1], r[s].bwd[1],
                         r[s].fpk, r[s].apk, r[s].dcx, r[s].dcy);
    report_html_table_end(pg->body);
    for (size_t s = 0; s < ns; s++)
        station_picture(pg, rigp, log, m->station[s].name, nfft, env);
}

void report_spectra(report_page *pg, const char *rigp, const char *const *logs, size_t nlog,
                    const amb_env *env)
{
    rig *rg = NULL;
    amb_diag d;
    amb_diag_init(&d, NULL);
    if (!rigp || rig_load(rigp, &rg, &d) != AMB_OK) {
        rig_free(rg);
        return;
    }
    size_t ntab = 0;
    for (size_t i = 0; i < nlog; i++) {
        if (ntab == 0 && i == 0)
            report_html_h2(pg->body, "spectra-h", "Spectra of the logs at one speed");
        one_log(pg, rg, rigp, logs[i], &ntab, env);
    }
    if (ntab == 0 && nlog)
        report_html_p(pg->body, "No log at one speed.");
    rig_free(rg);
}
