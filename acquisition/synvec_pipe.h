/* synvec_pipe.h - blocks in, synchronous vectors out: calibration, keyphasor, angle and
 * extractor composed for one log, so that commands (sync, critical, balance, ...) need
 * only feed the blocks of their source.
 *
 *   synvec_pipe *p; synvec_pipe_create(&par, &rig->map, acq_source_info(src), &p, &d);
 *   synvec_list l;  synvec_pipe_list_init(p, &l);
 *   while ((rc = acq_source_next(src, &b, &d)) == AMB_OK)
 *       if ((rc = synvec_pipe_feed(p, &b, &l, &d)) != AMB_OK) break;
 *   if (rc == AMB_EOF) rc = synvec_pipe_finish(p, &l, &d);
 *   p = synvec_pipe_free(p);  ... use l ...  synvec_list_release(&l);
 *
 * The angle comes from the map's key channel (acq_key + acq_angle key mode: edges
 * smoothed, key faults repaired or dropped) if it has one, else from its speed channel (speed mode: phases arbitrary, l.zero_arbitrary = 1),
 * else it is an error. Station channels are calibrated with the map's polynomials
 * before anything else; other tracked channels pass as delivered (SI). Then every
 * tracked channel goes through acq_despike (isolated glitch samples replaced by what
 * their neighbours predict, counted and listed; clean samples untouched) unless
 * no_despike: the vectors lag the blocks by up to ACQ_DESPIKE_CHUNK + 8 samples more.
 */
#ifndef SYNVEC_PIPE_H
#define SYNVEC_PIPE_H

#include <stddef.h>

#include "acq_angle.h"
#include "acq_despike.h"
#include "acq_map.h"
#include "acq_source.h"
#include "amb_base.h"
#include "synvec.h"
#include "synvec_extract.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct synvec_pipe_params {
    synvec_params sv;           /* resampling, orders, averaging (synvec_extract.h) */
    size_t nchan;               /* channels to track; 0: x and y of every map station,
                                   in station order (xA, yA, xB, yB, ...) */
    const char *const *chan;    /* nchan log channel names (borrowed during create) */
    double max_speed;           /* rad/s: a key edge closer than 2 pi / max_speed to the
                                   last is an extra pulse (a key fault, acq_keyfit.h);
                                   0: fs / 8 revolutions/s */
    int no_key;                 /* 1: ignore the key and take the angle from the speed
                                   channel */
    double key_window;          /* revolutions each side of a mark in the key fit (a live
                                   display wants few: less delay); 0: 150 */
    int no_despike;             /* 1: pass glitch samples to the extractor as they are */
    double despike_sigma;       /* glitch threshold in robust sigmas (acq_despike.h); 0: 12 */
} synvec_pipe_params;

typedef struct synvec_pipe_stats {
    acq_angle_stats angle;
    synvec_stats sv;
    double key_min, key_max;    /* V, range of the key signal seen (NaN without a key) */
    long long nsamp;            /* samples per channel fed */
    long long ngap;             /* blocks that did not continue the previous one */
    int despike;                /* 1: the tracked channels were despiked */
    acq_despike_stats spikes;   /* glitch samples replaced (all 0 without despiking) */
} synvec_pipe_stats;

typedef struct synvec_pipe synvec_pipe;   /* opaque */

/* AMB_OK, AMB_ENOMEM, AMB_EINPUT (a channel, the key or the speed channel missing from
 * the log, no way to get an angle, a calibration that cannot be used: diag says). */
int synvec_pipe_create(const synvec_pipe_params *p, const acq_map *map,
                       const acq_info *info, synvec_pipe **out, amb_diag *diag);
synvec_pipe *synvec_pipe_free(synvec_pipe *p);   /* NULL allowed */

/* An empty list for this pipe's output: channel names and zero_arbitrary set. */
int synvec_pipe_list_init(const synvec_pipe *p, synvec_list *l);
/* One block of the source (all its channels). AMB_OK, AMB_ENOMEM, AMB_EINPUT (a block
 * that does not match the log). Key faults are not errors: they are counted and listed
 * (synvec_pipe_faults). */
int synvec_pipe_feed(synvec_pipe *p, const acq_block *b, synvec_list *out, amb_diag *diag);
/* End of the log. AMB_EINPUT if the key never fired (diag gives the threshold and the
 * range the signal covered), if no consistent key is left (more than one key fault in
 * four revolutions, or none at all: diag says how many and when the first was), or no
 * revolution was complete. */
int synvec_pipe_finish(synvec_pipe *p, synvec_list *out, amb_diag *diag);
void synvec_pipe_stats_get(const synvec_pipe *p, synvec_pipe_stats *st);
/* The key faults listed so far (acq_keyfit.h), *n of them (NULL/0 without a key). */
const acq_key_fault *synvec_pipe_faults(const synvec_pipe *p, size_t *n);
/* The glitch samples replaced so far, the first ACQ_DESPIKE_LIST of them (*n; NULL/0
 * without despiking); their chan is the tracked channel's index. */
const acq_despike_event *synvec_pipe_spikes(const synvec_pipe *p, size_t *n);
/* Glitch samples replaced in tracked channel c. */
long long synvec_pipe_spike_count(const synvec_pipe *p, size_t c);
/* What tracked channel c is after calibration (ACQ_Q_LENGTH for station channels). */
acq_quantity synvec_pipe_quantity(const synvec_pipe *p, size_t c);

#ifdef __cplusplus
}
#endif
#endif
