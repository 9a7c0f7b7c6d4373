/* key_marks.c - the key fit alone, for comparing two builds of it and timing it (run by
 * hand; tests/bench/bench_key.sh builds it against a build tree's acquisition stage).
 *
 *   key_marks LOG                 every mark "k t_s omega_rad_per_s start" (%.17g), then
 *                                 "# stats ..." with the fit's statistics
 *   key_marks LOG time N          the fit over the log's edges N times: the CPU us per mark
 *                                 (median of the N passes), the edges read beforehand
 *
 * The edges are those `ambkit info` finds: channel 'key', the threshold in the middle of
 * its range in the first block where it varies, a tenth of that range of hysteresis;
 * the fit as acq_angle sets it up for info (1 rad/s at least, 3000 rad/s at most). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "acq_key.h"
#include "acq_keyfit.h"
#include "acq_source.h"

static double cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct edges {
    double *t;
    size_t n, cap;
    double fs;
} edges;

static int add_edges(edges *e, const double *t, size_t n)
{
    if (e->n + n > e->cap) {
        size_t cap = 2 * (e->n + n);
        double *p = realloc(e->t, cap * sizeof *p);
        if (!p)
            return -1;
        e->t = p, e->cap = cap;
    }
    memcpy(e->t + e->n, t, n * sizeof *t);
    e->n += n;
    return 0;
}

static int read_edges(const char *log, edges *e)
{
    acq_source *s = NULL;
    amb_diag d;
    acq_block b;
    acq_block_init(&b);
    acq_key *k = NULL;
    int rc, kc, out = -1;
    if (acq_source_open(log, &s, &d) != AMB_OK) {
        fprintf(stderr, "key_marks: %s: %s\n", log, d.what);
        return -1;
    }
    const acq_info *in = acq_source_info(s);
    e->fs = in->fs_hz;
    if ((kc = acq_info_channel(in, "key")) < 0) {
        fprintf(stderr, "key_marks: %s: no channel 'key'\n", log);
        goto done;
    }
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
        const double *x = b.x + (size_t)kc * b.stride;
        if (!k) {
            double lo = INFINITY, hi = -INFINITY;
            for (size_t i = 0; i < b.nsamp; i++)
                lo = fmin(lo, x[i]), hi = fmax(hi, x[i]);
            if (!(hi > lo))
                continue;
            acq_key_params kp = { 0.5 * (lo + hi), 0.1 * (hi - lo), 0 };
            if (acq_key_create(&kp, in->fs_hz, &k) != AMB_OK)
                goto done;
        }
        double ev[1024];
        size_t nev, n = b.nsamp;
        do {
            if (acq_key_feed(k, x, n, b.first, b.t0, ev, 1024, &nev, NULL) != AMB_OK ||
                add_edges(e, ev, nev) != 0)
                goto done;
            n = 0;
        } while (nev == 1024);
    }
    out = rc == AMB_EOF ? 0 : -1;
done:
    acq_key_free(k);
    acq_block_release(&b);
    acq_source_close(s);
    return out;
}

/* The fit over all edges; marks printed if pr. The number of marks, or -1. */
static long long run_fit(const edges *e, int pr)
{
    acq_keyfit_params p = { e->fs, 1.0, 3000.0, 0.0 };
    acq_keyfit *f = NULL;
    if (acq_keyfit_create(&p, &f) != AMB_OK)
        return -1;
    long long nm = 0;
    acq_keyfit_mark m[64];
    for (size_t i = 0; i <= e->n; i++) {
        if ((i < e->n ? acq_keyfit_push(f, e->t[i]) : acq_keyfit_finish(f)) != AMB_OK) {
            acq_keyfit_free(f);
            return -1;
        }
        size_t n;
        while ((n = acq_keyfit_pop(f, m, 64)) > 0)
            for (size_t j = 0; j < n; j++, nm++)
                if (pr)
                    printf("%lld %.17g %.17g %d\n", m[j].k, m[j].t, m[j].omega, m[j].start);
    }
    if (pr) {
        acq_keyfit_stats st;
        acq_keyfit_stats_get(f, &st);
        printf("# stats marks %lld breaks %lld faults %lld %lld %lld %lld scatter_s %.17g "
               "angle_sd_s %.17g nloose %lld\n", st.nknot, st.nbreak, st.nfault[0],
               st.nfault[1], st.nfault[2], st.nfault[3], st.scatter_s, st.angle_sd_s,
               st.nloose);
    }
    acq_keyfit_free(f);
    return nm;
}

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv)
{
    if (argc != 2 && !(argc == 4 && strcmp(argv[2], "time") == 0)) {
        fprintf(stderr, "usage: key_marks LOG [time N]\n");
        return 1;
    }
    edges e = { 0 };
    if (read_edges(argv[1], &e) != 0)
        return 2;
    if (argc == 2)
        return run_fit(&e, 1) < 0 ? 2 : 0;
    int np = atoi(argv[3]);
    np = np < 1 ? 1 : np > 99 ? 99 : np;
    double us[99];
    long long nm = 0;
    for (int r = 0; r < np; r++) {
        double t0 = cpu_s();
        nm = run_fit(&e, 0);
        us[r] = (cpu_s() - t0) / (double)(nm > 0 ? nm : 1) * 1e6;
    }
    qsort(us, (size_t)np, sizeof *us, cmp_dbl);
    printf("%zu edges, %lld marks, key fit %.3f us per mark (median of %d)\n", e.n, nm,
           us[np / 2], np);
    free(e.t);
    return 0;
}
