/* bench_despike.c - what the despiker (acquisition/acq_despike.c) and the channel
 * ranges (acq_logstat_add, acquisition/acq_range.c) cost on a log, CPU of the process,
 * medians of 5:
 *   memory    LOG's channels NAME... read once into memory, then the stage's feed over
 *             them in blocks of 4096 (its input streams from RAM: 8 bytes a sample and
 *             channel more than a pipeline moves)
 *   despike   as `ambkit info` runs it: the reader's blocks straight into the stage (its
 *             glitch scan, src/glitches.c), minus a pass that only reads
 *   ranges    the same with acq_logstat_add (every channel's range, no key) instead
 * and prints ns per sample and channel for each and the glitches found. Run by hand
 * (docs/performance.md, "Glitch scan and ranges"):
 *   cc -O2 -std=c11 -D_DEFAULT_SOURCE -Iacquisition -Iacquisition/base \
 *      tests/bench/bench_despike.c build/acquisition/libamb_acq.a \
 *      build/acquisition/base/libamb_base.a $(pkg-config --libs fftw3 matio zlib libisal) \
 *      -lm -lpthread -o bench_despike
 *   ./bench_despike LOG xA yA xB yB */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "acq_despike.h"
#include "acq_logstat.h"
#include "acq_source.h"

static double cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* runs of each figure: 5, or BENCH_REPS (1 under callgrind, for instruction counts) */
static int reps(void)
{
    const char *e = getenv("BENCH_REPS");
    int n = e ? atoi(e) : 5;
    return n >= 1 && n <= 5 ? n : 5;
}

static double median(double *t)
{
    qsort(t, (size_t)reps(), sizeof *t, cmp);
    return t[reps() / 2];
}

/* One pass over LOG as a pipeline makes it: 0 read only, 1 the reader's blocks into the
 * despiker (channels idx[0..nch-1]), 2 into acq_logstat_add. CPU s, or -1. */
static double stream(const char *log, int what, const int *idx, size_t nch, long long *ns)
{
    acq_source *s;
    amb_diag d;
    if (acq_source_open(log, &s, &d) != AMB_OK)
        return -1;
    const acq_info *in = acq_source_info(s);
    acq_despike *ds = NULL;
    acq_logstat *st = NULL;
    acq_logstat_opts lo;
    memset(&lo, 0, sizeof lo);
    lo.key_chan = -1;
    double t0 = cpu_s(), out = -1;
    if ((what == 1 && acq_despike_create(NULL, nch, in->fs_hz, &ds) != AMB_OK) ||
        (what == 2 && acq_logstat_create(in, &lo, &st) != AMB_OK))
        goto done;
    acq_block b;
    acq_block_init(&b);
    acq_despike_out o;
    long long next = -1;
    int rc;
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
        if (what == 1) {
            if (next >= 0 && (b.first != next || b.gap_before))
                acq_despike_break(ds, &o);
            next = b.first + (long long)b.nsamp;
            const double *xc[64];
            for (size_t c = 0; c < nch; c++)
                xc[c] = b.x + (size_t)idx[c] * b.stride;
            if (acq_despike_feed(ds, xc, b.nsamp, b.first, b.t0, &o) != AMB_OK)
                break;
        } else if (what == 2 && acq_logstat_add(st, &b) != AMB_OK) {
            break;
        }
    }
    if (what == 1)
        acq_despike_break(ds, &o);
    acq_block_release(&b);
    if (rc == AMB_EOF)
        out = cpu_s() - t0;
    if (ds) {
        acq_despike_stats sst;
        acq_despike_stats_get(ds, &sst);
        *ns = sst.nspike;
    }
done:
    acq_despike_free(ds);
    acq_logstat_free(st);
    acq_source_close(s);
    return out;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_despike LOG CHANNEL...\n");
        return 1;
    }
    size_t nch = (size_t)argc - 2, n = 0, cap = 1 << 20;
    acq_source *s;
    amb_diag d;
    if (acq_source_open(argv[1], &s, &d) != AMB_OK) {
        fprintf(stderr, "%s: %s\n", argv[1], d.what);
        return 1;
    }
    const acq_info *in = acq_source_info(s);
    int idx[64];
    double *x[64];
    for (size_t c = 0; c < nch && c < 64; c++) {
        idx[c] = acq_info_channel(in, argv[c + 2]);
        x[c] = malloc(cap * sizeof *x[c]);
        if (idx[c] < 0 || !x[c]) {
            fprintf(stderr, "no channel %s\n", argv[c + 2]);
            return 1;
        }
    }
    acq_block b;
    acq_block_init(&b);
    while (acq_source_next(s, &b, &d) == AMB_OK) {
        if (n + b.nsamp > cap) {
            cap = 2 * (n + b.nsamp);
            for (size_t c = 0; c < nch; c++)
                if (!(x[c] = realloc(x[c], cap * sizeof *x[c])))
                    return 1;
        }
        for (size_t c = 0; c < nch; c++)
            memcpy(x[c] + n, b.x + (size_t)idx[c] * b.stride, b.nsamp * sizeof *x[c]);
        n += b.nsamp;
    }
    double t[5];
    acq_despike_stats st = { 0 };
    for (int rep = 0; rep < reps(); rep++) {
        acq_despike *ds;
        if (acq_despike_create(NULL, nch, in->fs_hz, &ds) != AMB_OK)
            return 1;
        double t0 = cpu_s();
        acq_despike_out o;
        const size_t blk = 4096;
        for (size_t i = 0; i < n; i += blk) {
            const double *xc[64];
            for (size_t c = 0; c < nch; c++)
                xc[c] = x[c] + i;
            if (acq_despike_feed(ds, xc, n - i < blk ? n - i : blk, (long long)i,
                                 (double)i / in->fs_hz, &o) != AMB_OK)
                return 1;
        }
        acq_despike_break(ds, &o);
        t[rep] = cpu_s() - t0;
        acq_despike_stats_get(ds, &st);
        acq_despike_free(ds);
    }
    double tm = median(t);
    printf("%zu samples x %zu channels: despike %.4f s CPU (median of 5), %.2f ns per "
           "sample and channel; %lld glitches, %lld of %lld chunks examined\n", n, nch, tm,
           1e9 * tm / ((double)n * (double)nch), st.nspike, st.nexam, st.nchunk);
    double tr[3][5];
    long long ns = 0;
    for (int rep = 0; rep < reps(); rep++)
        for (int w = 0; w < 3; w++)
            if ((tr[w][rep] = stream(argv[1], w, idx, nch, &ns)) < 0)
                return 1;
    double r0 = median(tr[0]), r1 = median(tr[1]), r2 = median(tr[2]);
    printf("streamed: read %.4f s, + despike %.4f s (%.2f ns per sample and channel, %lld "
           "glitches), + ranges %.4f s (%.2f ns per sample and channel, %zu channels)\n", r0,
           r1 - r0, 1e9 * (r1 - r0) / ((double)n * (double)nch), ns, r2 - r0,
           1e9 * (r2 - r0) / ((double)n * (double)in->nchan), in->nchan);
    acq_block_release(&b);
    acq_source_close(s);
    for (size_t c = 0; c < nch; c++)
        free(x[c]);
    return 0;
}
