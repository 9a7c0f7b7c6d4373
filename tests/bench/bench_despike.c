/* bench_despike.c - what the despiker (acquisition/acq_despike.c) costs on a log: reads
 * LOG once into memory (channels NAME...), then times, CPU of the process, the stage's
 * feed over it (median of 5), and prints ns per sample and channel and the glitches it
 * found. Run by hand (docs/signals.md, "Glitches"):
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
    for (int rep = 0; rep < 5; rep++) {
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
    qsort(t, 5, sizeof *t, cmp);
    printf("%zu samples x %zu channels: despike %.4f s CPU (median of 5), %.2f ns per "
           "sample and channel; %lld glitches, %lld of %lld chunks examined\n", n, nch, t[2],
           1e9 * t[2] / ((double)n * (double)nch), st.nspike, st.nexam, st.nchunk);
    acq_block_release(&b);
    acq_source_close(s);
    return 0;
}
