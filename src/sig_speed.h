/* sig_speed.h - the rotor speed at every sample of a log, for the spectrum commands
 * ('ambkit spectrum', 'plot waterfall'): the rig's speed channel if the log has it, else
 * 2 pi over the last complete revolution of its keyphasor, else none. And the rig's
 * calibration of a log channel. src/ only. */
#ifndef SIG_SPEED_H
#define SIG_SPEED_H

#include "acq_map.h"
#include "acq_source.h"
#include "amb_base.h"

typedef struct sig_speed sig_speed;

enum { SIG_SPEED_NONE = 0, SIG_SPEED_CHANNEL = 1, SIG_SPEED_KEY = 2 };

/* The speed source of a log with info in, from map's speed channel and keyphasor.
 * AMB_OK, AMB_ENOMEM, or the key detector's error. */
int sig_speed_create(const acq_map *map, const acq_info *in, sig_speed **out);
sig_speed *sig_speed_free(sig_speed *s);           /* NULL allowed; returns NULL */
/* SIG_SPEED_NONE, _CHANNEL or _KEY. */
int sig_speed_source(const sig_speed *s);
/* The speed (rad/s; NaN before the key's second edge) of each sample of block b, in
 * *w (b's own channel or s's buffer, valid until the next call), or *w = NULL without a
 * speed. Blocks are fed in order. AMB_OK, AMB_ENOMEM, the key detector's error (d). */
int sig_speed_block(sig_speed *s, const acq_block *b, const double **w, amb_diag *d);

/* The calibration (*cal, ncoef 0: none) of log channel name from map's stations, and the
 * quantity the channel then is (a length if a station's, else q). */
acq_quantity sig_speed_channel_cal(const acq_map *map, const char *name, acq_quantity q,
                                   acq_poly *cal);

#endif
