/* info_phases.c - where `ambkit info`'s time goes, for tests/bench/bench_readers.sh:
 * three passes over one log, each timed in CPU seconds of this process,
 *   read    the reader alone (parse or decode, checks, blocks in SI)
 *   ranges  the same plus each channel's range and the time span (acq_logstat, no key)
 *   key     the same plus the keyphasor's edges and its smoothing fit, as info does it
 *           (channel 'key', automatic threshold, 3000 rad/s at most)
 *   glitch  the reader plus the glitch scan of the length channels, as info runs it
 *           (src/glitches.c: the despiker, acquisition/acq_despike.c)
 * and prints "read_s ranges_s key_s revolutions glitch_s". Start-up (the libraries ambkit loads)
 * is not in any of them: this program links only the acquisition stage.
 *   info_phases LOG */
#include <math.h>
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

/* The glitch scan's despiker over block b's length channels (created at the first). */
static int scan(acq_despike **ds, const acq_info *in, const acq_block *b, long long *next)
{
    int idx[ACQ_CHAN_MAX];
    const double *xc[ACQ_CHAN_MAX];
    size_t n = 0;
    for (size_t c = 0; c < in->nchan && n < ACQ_CHAN_MAX; c++)
        if (in->chan[c].quantity == ACQ_Q_LENGTH)
            idx[n++] = (int)c;
    if (n == 0)
        return AMB_OK;
    if (!*ds && acq_despike_create(NULL, n, in->fs_hz, ds) != AMB_OK)
        return AMB_ENOMEM;
    acq_despike_out o;
    if (*next >= 0 && (b->first != *next || b->gap_before))
        acq_despike_break(*ds, &o);
    *next = b->first + (long long)b->nsamp;
    for (size_t c = 0; c < n; c++)
        xc[c] = b->x + (size_t)idx[c] * b->stride;
    return acq_despike_feed(*ds, xc, b->nsamp, b->first, b->t0, &o);
}

/* One pass: 0 read, 1 ranges, 2 ranges and key, 3 glitch scan. CPU seconds, or -1 on an
 * error. */
static double pass(const char *log, int what, long long *revs)
{
    double t0 = cpu_s();
    acq_source *s = NULL;
    acq_logstat *st = NULL;
    amb_diag d;
    acq_block b;
    acq_block_init(&b);
    double out = -1;
    if (acq_source_open(log, &s, &d) != AMB_OK) {
        fprintf(stderr, "info_phases: %s: %s\n", log, d.what);
        return -1;
    }
    const acq_info *in = acq_source_info(s);
    acq_logstat_opts lo;
    memset(&lo, 0, sizeof lo);
    lo.key_chan = what == 2 ? acq_info_channel(in, "key") : -1;
    lo.auto_threshold = 1;
    lo.key.min_period = 2.0 * M_PI / 3000.0;
    lo.key_thread = getenv("AMBKIT_THREADS") && strcmp(getenv("AMBKIT_THREADS"), "1") == 0 ? 0 : 1;
    acq_despike *ds = NULL;
    long long next = -1;
    if (what > 0 && what < 3 && acq_logstat_create(in, &lo, &st) != AMB_OK)
        goto done;
    int rc;
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK)
        if ((st && acq_logstat_add(st, &b) != AMB_OK) ||
            (what == 3 && scan(&ds, in, &b, &next) != AMB_OK))
            goto done;
    if (ds) {
        acq_despike_out o;
        acq_despike_break(ds, &o);
    }
    if (rc != AMB_EOF || (st && acq_logstat_finish(st) != AMB_OK))
        goto done;
    if (st)
        *revs = st->nperiods;
    out = cpu_s() - t0;
done:
    acq_despike_free(ds);
    acq_logstat_free(st);
    acq_block_release(&b);
    acq_source_close(s);
    return out;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: info_phases LOG\n");
        return 1;
    }
    long long revs = 0;
    double t[4];
    for (int k = 0; k < 4; k++)
        if ((t[k] = pass(argv[1], k, &revs)) < 0)
            return 2;
    printf("%.3f %.3f %.3f %lld %.3f\n", t[0], t[1], t[2], revs, t[3]);
    return 0;
}
