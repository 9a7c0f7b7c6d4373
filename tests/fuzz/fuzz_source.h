/* fuzz_source.h - what every reader's output must hold, for the fuzz targets: a finite
 * positive rate, 1 to ACQ_CHAN_MAX channels, blocks within their limits with sample
 * numbers in order, finite values. Reads s to its end and closes it; abort() on any
 * breach (libFuzzer reports it). */
#ifndef FUZZ_SOURCE_H
#define FUZZ_SOURCE_H

#include <math.h>
#include <stdlib.h>

#include "acq_source.h"

static void fuzz_source_check(acq_source *s)
{
    amb_diag d;
    const acq_info *info = acq_source_info(s);
    if (!(info->fs_hz > 0) || !isfinite(info->fs_hz) || info->nchan < 1
        || info->nchan > ACQ_CHAN_MAX)
        abort();
    acq_block b;
    acq_block_init(&b);
    long long next = 0;
    while (acq_source_next(s, &b, &d) == AMB_OK) {
        if (b.nchan != info->nchan || b.nsamp < 1 || b.nsamp > acq_block_samples(b.nchan)
            || b.first != next)
            abort();
        for (size_t c = 0; c < b.nchan; c++)
            for (size_t i = 0; i < b.nsamp; i++)
                if (!isfinite(b.x[c * b.stride + i]))
                    abort();
        next += (long long)b.nsamp;
    }
    acq_block_release(&b);
    acq_source_close(s);
}

#endif
