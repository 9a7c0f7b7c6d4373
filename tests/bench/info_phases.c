/* info_phases.c - where `ambkit info`'s time goes, for tests/bench/bench_readers.sh:
 * three passes over one log, each timed in CPU seconds of this process,
 *   read    the reader alone (parse or decode, checks, blocks in SI)
 *   ranges  the same plus each channel's range and the time span (acq_logstat, no key)
 *   key     the same plus the keyphasor's edges and its smoothing fit, as info does it
 *           (channel 'key', automatic threshold, 3000 rad/s at most)
 * and prints "read_s ranges_s key_s revolutions". Start-up (the libraries ambkit loads)
 * is not in any of them: this program links only the acquisition stage.
 *   info_phases LOG */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "acq_logstat.h"
#include "acq_source.h"

static double cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* One pass: 0 read, 1 ranges, 2 ranges and key. CPU seconds, or -1 on an error. */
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
    if (what > 0 && acq_logstat_create(in, &lo, &st) != AMB_OK)
        goto done;
    int rc;
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK)
        if (what > 0 && acq_logstat_add(st, &b) != AMB_OK)
            goto done;
    if (rc != AMB_EOF || (st && acq_logstat_finish(st) != AMB_OK))
        goto done;
    *revs = st ? st->nperiods : 0;
    out = cpu_s() - t0;
done:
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
    double t[3];
    for (int k = 0; k < 3; k++)
        if ((t[k] = pass(argv[1], k, &revs)) < 0)
            return 2;
    printf("%.3f %.3f %.3f %lld\n", t[0], t[1], t[2], revs);
    return 0;
}
