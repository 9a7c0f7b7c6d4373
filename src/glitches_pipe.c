/* glitches_pipe.c - glitches_from_pipe (glitches.h), apart from glitches.c: the pipe
 * brings the synchronous extraction and with it FFTW, which `info` (glitches_scan) has no
 * need to link. */
#include "glitches.h"

#include <stdio.h>
#include <string.h>

int glitches_from_pipe(glitches *g, const synvec_pipe *p, const synvec_list *l,
                       double sigma)
{
    memset(g, 0, sizeof *g);
    synvec_pipe_stats st;
    synvec_pipe_stats_get(p, &st);
    if (!st.despike)
        return AMB_OK;
    size_t n;
    const acq_despike_event *ev = synvec_pipe_spikes(p, &n);
    if (glitches_alloc(g, l->nchan, n) != AMB_OK)
        return AMB_ENOMEM;
    g->looked = 1;
    g->sigma = sigma > 0 ? sigma : ACQ_DESPIKE_SIGMA;
    g->total = st.spikes.nspike;
    for (size_t c = 0; c < l->nchan; c++) {
        snprintf(g->name[c], sizeof g->name[c], "%s", l->name[c]);
        g->is_len[c] = synvec_pipe_quantity(p, c) == ACQ_Q_LENGTH;
        g->count[c] = synvec_pipe_spike_count(p, c);
    }
    if (n)
        memcpy(g->list, ev, n * sizeof *ev);
    return AMB_OK;
}
