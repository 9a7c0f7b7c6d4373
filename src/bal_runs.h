/* bal_runs.h - the synchronous (1X) vectors of a balancing run, read from a rig log:
 * `ambkit balance RIG --ref REF.log --trial P=7g@45:T.log --speeds ...`. src/ only.
 *
 * The log streams through synvec_pipe (calibration, keyphasor, rotor angle, one vector
 * set per revolution). For each requested speed the nrev revolutions whose mean speed
 * is nearest it (within tol x speed) are taken, from constant-speed logs or run-ups
 * alike, and their 1X vectors averaged coherently (complex mean). Channels are the x
 * and y of every sensor station of the rig, in station order (xA, yA, xB, yB, ...).
 * Balancing needs the keyphasor: a log without one (arbitrary phase) is bad input.
 * A run may be several logs, "a.amb,b.amb,c.amb" (one per speed, say): the
 * revolutions of all of them are searched, and the nearest to each speed used.
 */
#ifndef BAL_RUNS_H
#define BAL_RUNS_H

#include <complex.h>
#include <stddef.h>

#include "amb_base.h"
#include "key_faults.h"
#include "rig.h"

typedef struct bal_runs_speed {
    double target;        /* rad/s, the speed asked for */
    double mean;          /* rad/s, mean speed of the revolutions used */
    double worst;         /* rad/s, largest |speed - target| among them */
    size_t nrev;          /* revolutions averaged (< the nrev asked when fewer are near) */
} bal_runs_speed;

/* paths: one log, or logs separated by commas (at most 64).
 * v: nspeed * nchan (nchan = 2 * rig station count), m: v[s * nchan + c]. st: nspeed
 * (may be NULL). AMB_EINPUT with d when the log cannot be read, has no key, or has no
 * revolution within tol of a speed (d names the nearest one); AMB_EIO, AMB_ENOMEM. */
int bal_runs_log(const rig *r, const char *paths, const double *speed, size_t nspeed,
                 size_t nrev, double tol, double complex *v, bal_runs_speed *st, amb_diag *d);
/* The same, with the key faults and scatter of all the run's logs in kf (zeroed here;
 * release with key_faults_release, also on error). */
int bal_runs_log_kf(const rig *r, const char *paths, const double *speed, size_t nspeed,
                    size_t nrev, double tol, double complex *v, bal_runs_speed *st,
                    key_faults *kf, amb_diag *d);

#endif
