/* sim_record.c - the recording chain's offsets, gain errors and glitches
 * (sim_record.h). */
#include "sim_record.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "amb_base.h"
#include "rng.h"

int sim_record_check(const sim_record_opts *o, size_t nch, char *err, size_t nerr)
{
    if (o->noffset > 0 && o->noffset != nch) {
        snprintf(err, nerr, "%zu sensor offsets for %zu displacement channels; expected "
                 "one per channel (x, y of each station)", o->noffset, nch);
        return -1;
    }
    for (size_t c = 0; c < o->noffset; c++)
        if (!isfinite(o->offset[c])) {
            snprintf(err, nerr, "sensor offset %zu is not a number", c + 1);
            return -1;
        }
    if (o->noffset > SIM_RECORD_MAXCH || !(o->offset_rms >= 0) || !(o->gain_rms >= 0) ||
        !(o->gain_rms < 0.5) || !(o->glitch_size >= 0) || !(o->glitch_rate >= 0) ||
        !isfinite(o->offset_rms + o->glitch_size + o->glitch_rate)) {
        snprintf(err, nerr, "offset rms, gain error rms, glitch size and rate: expected "
                 ">= 0 (gain error below 0.5)");
        return -1;
    }
    return 0;
}

int sim_record_init(sim_record *r, const sim_record_opts *o, size_t nch, double fs_hz,
                    uint64_t seed)
{
    memset(r, 0, sizeof *r);
    r->stat = amb_calloc(nch + 1, sizeof *r->stat);
    r->offset = amb_calloc(nch + 1, sizeof *r->offset);
    r->gain = amb_calloc(nch + 1, sizeof *r->gain);
    if (!r->stat || !r->offset || !r->gain) {
        sim_record_release(r);
        return AMB_ENOMEM;
    }
    r->nch = nch;
    rng g;
    rng_seed(&g, seed ^ 0x6F66667365747321ull);    /* its own stream: "offsets!" */
    for (size_t c = 0; c < nch; c++) {
        r->offset[c] = o->noffset ? o->offset[c] : o->offset_rms * rng_gauss(&g);
        r->gain[c] = o->gain_rms * rng_gauss(&g);
    }
    r->glitch_size = o->glitch_size;
    double p = fs_hz > 0 ? o->glitch_rate / fs_hz : 0.0;
    r->glitch_p = o->glitch_size > 0 ? (p < 1 ? p : 1.0) : 0.0;
    r->seed = rng_mix(seed ^ 0x676C697463686573ull);   /* "glitches" */
    return AMB_OK;
}

void sim_record_release(sim_record *r)
{
    amb_free(r->stat);
    amb_free(r->offset);
    amb_free(r->gain);
    memset(r, 0, sizeof *r);
}

double sim_record_value(const sim_record *r, size_t c, long long k, double y, double noise)
{
    double v = (1.0 + r->gain[c]) * (y + r->stat[c]) + r->offset[c] + noise;
    if (r->glitch_p > 0) {
        uint64_t h = rng_mix(r->seed + (uint64_t)k * (uint64_t)r->nch + (uint64_t)c);
        double u = (double)(h >> 11) * 0x1.0p-53;
        if (u < r->glitch_p)
            v += (h & 1) ? r->glitch_size : -r->glitch_size;
    }
    return v;
}
