/* sim_record.h - the imperfections of the recording chain of a simulated log
 * (simulate.h): what a rig's sensors, conditioning and A/D add to the true displacement
 * of each logged channel c (x, y of every sensor station):
 *
 *     logged_c = (1 + gain_c) (true_c + static_c) + offset_c + noise + glitch_c(k)
 *
 * static_c  the static displacement under the rotor's weight (sim_gravity.h), m;
 * gain_c    the sensor's gain (calibration) error, a ratio (0.01: reads 1 % high);
 * offset_c  the channel's DC offset, m (a probe not zeroed on the magnetic centre);
 * glitch_c  isolated spikes, as an A/D recording shows: at sample k, with probability
 *           rate / fs, one sample of +-size (sign at random), independent of the other
 *           channels and samples. Drawn from (seed, channel, sample) alone (a counter-
 *           based stream), so a log is the same whatever the block sizes.
 * Offsets and gain errors are given per channel, or drawn once from the seed with a
 * given rms (Gaussian). They are in the logged signal only: the controllers read the
 * true displacement (as for the noise). An offset the controller also saw would, with
 * integral action, move the rotor by -offset and the sensor would read zero mean.
 */
#ifndef SIM_RECORD_H
#define SIM_RECORD_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Up to this many logged displacement channels take given (not drawn) values. */
#define SIM_RECORD_MAXCH 32

typedef struct sim_record_opts {
    size_t noffset;             /* given offsets (0: draw them with offset_rms) */
    double offset[SIM_RECORD_MAXCH];     /* m, per channel x, y of each station in turn */
    double offset_rms;          /* m, rms of drawn offsets (0: none) */
    double gain_rms;            /* ratio, rms of drawn gain errors (0: none) */
    double glitch_size;         /* m, size of a spike (0: none) */
    double glitch_rate;         /* 1/s per channel, mean rate of spikes */
} sim_record_opts;

typedef struct sim_record {
    size_t nch;                 /* displacement channels */
    double *stat;               /* nch, m: static displacement (gravity) */
    double *offset;             /* nch, m */
    double *gain;               /* nch, ratio */
    double glitch_size;         /* m */
    double glitch_p;            /* probability per sample and channel */
    uint64_t seed;
} sim_record;

/* Check o for nch channels: 0, or -1 with a message in err. */
int sim_record_check(const sim_record_opts *o, size_t nch, char *err, size_t nerr);

/* Fill r for nch channels at fs_hz (offsets and gains drawn from seed if asked; the
 * static displacements zero: set r->stat). AMB_OK or AMB_ENOMEM. */
int sim_record_init(sim_record *r, const sim_record_opts *o, size_t nch, double fs_hz,
                    uint64_t seed);
void sim_record_release(sim_record *r);

/* The logged value of channel c at sample k from its true dynamic displacement y (m)
 * plus its noise (m). */
double sim_record_value(const sim_record *r, size_t c, long long k, double y, double noise);

#ifdef __cplusplus
}
#endif
#endif
