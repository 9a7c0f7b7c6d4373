/* key_faults_pipe.c - key_faults_from_pipe (key_faults.h), apart from key_faults.c: the
 * pipe brings the synchronous extraction and with it FFTW, which `info` (key_faults_from
 * on its own key fit) has no need to link. */
#include "key_faults.h"

#include <math.h>
#include <string.h>

int key_faults_from_pipe(key_faults *kf, const synvec_pipe *p)
{
    synvec_pipe_stats st;
    synvec_pipe_stats_get(p, &st);
    size_t n;
    const acq_key_fault *l = synvec_pipe_faults(p, &n);
    if (!l) {                                   /* speed mode: no key */
        memset(kf, 0, sizeof *kf);
        kf->scatter_s = NAN;
        return AMB_OK;
    }
    return key_faults_from(kf, &st.angle, l, n);
}
