/* glitches.h - the glitch samples a despiked log had (acq_despike.h) as the reports show
 * them: one table line with the count per channel, a list with times and sizes, and the
 * JSON object "glitches". src/ only: the stage counts and lists, this file words them. */
#ifndef GLITCHES_H
#define GLITCHES_H

#include <stdio.h>

#include "acq_despike.h"
#include "acq_source.h"
#include "synvec_pipe.h"

struct json_t;

typedef struct glitches {
    int looked;                 /* 0: despiking was off (nothing else is set) */
    double sigma;               /* threshold, robust sigmas of the residual */
    size_t nchan;
    char (*name)[ACQ_NAME_MAX]; /* nchan channel names (owned) */
    int *is_len;                /* nchan: 1 if the channel is a length (sizes in um) */
    long long *count;           /* nchan glitches per channel (owned) */
    long long total;
    acq_despike_event *list;    /* nlist listed glitches (owned), chan indexes name */
    size_t nlist;
} glitches;

/* What the pipe found in the channels of its list l; g must be released. sigma: the
 * threshold the pipe was given (0: the default). AMB_OK or AMB_ENOMEM. */
int glitches_from_pipe(glitches *g, const synvec_pipe *p, const synvec_list *l,
                       double sigma);
/* What a despiker over the log channels idx[0..nchan-1] of `in` found. */
int glitches_from(glitches *g, const acq_despike *d, const acq_info *in, const int *idx,
                  size_t nchan, double sigma);
void glitches_release(glitches *g);
/* Room for nchan channels and nlist listed glitches in g (for glitches_from_pipe, which
 * lives in glitches_pipe.c); released on failure. AMB_OK or AMB_ENOMEM. */
int glitches_alloc(glitches *g, size_t nchan, size_t nlist);

/* A log's length channels (ACQ_Q_LENGTH: the displacements; the first 256) despiked,
 * to count and list their glitches (info); the samples themselves are not kept. */
typedef struct glitches_scan glitches_scan;
/* *out NULL (and AMB_OK) if the log has no length channel. AMB_OK or AMB_ENOMEM. */
int glitches_scan_create(const acq_info *in, glitches_scan **out);
int glitches_scan_add(glitches_scan *s, const acq_block *b);   /* AMB_OK, AMB_ENOMEM */
/* The end of the log: what was found into g (released by the caller). */
int glitches_scan_finish(glitches_scan *s, const acq_info *in, glitches *g);
glitches_scan *glitches_scan_free(glitches_scan *s);         /* NULL allowed */

/* "glitches  2 samples replaced ... (xA 1, yB 1)" and one line per listed glitch (at
 * most 20, then a count), each line starting with `indent`; "none found" or "not looked
 * for (--despike off)" otherwise. */
void glitches_print(FILE *f, const char *indent, const glitches *g);
/* {"looked_for": b, "threshold_sigma": x, "replaced": n, "per_channel": {"xA": n, ...},
 *  "list": [{"t_s": t, "channel": "xA", "size_si": x}, ...]}; NULL out of memory. */
struct json_t *glitches_json(const glitches *g);

#endif
