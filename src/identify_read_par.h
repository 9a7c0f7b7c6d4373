/* identify_read_par.h - `identify`'s runs read side by side: each run's log is read and
 * its 1X vectors extracted (identify_log_read) on one of a few worker threads; the runs
 * do not share state (FFTW's planner, which they do share, is serialised inside
 * synvec_extract.c), so every run's vectors are the same to the bit as read alone.
 * MATLAB logs are read one at a time (matio is not known to be thread-safe). */
#ifndef IDENTIFY_READ_PAR_H
#define IDENTIFY_READ_PAR_H

#include "identify_cli.h"

/* Reads runs 0..o->nrun-1 into lg[] (zeroed by the caller) on nworker threads (how many:
 * workers.h). AMB_OK, or the status and diag of the first run (in argument order) that
 * failed: the same error a one-by-one read stops at. The runs read stay in lg[] either
 * way (the caller releases them with identify_log_release). */
int identify_read_par(const identify_opts *o, const rig *r, identify_log *lg, size_t nworker,
                      amb_diag *diag);

#endif
