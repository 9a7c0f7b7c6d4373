/* sig_cli.h - what the signal commands (sync, critical, spectrum) share: running a log
 * through the synchronous-vector pipe, option lists, output files, units. src/ only. */
#ifndef SIG_CLI_H
#define SIG_CLI_H

#include <stdio.h>

#include "acq_source.h"
#include "amb_base.h"
#include "glitches.h"
#include "key_faults.h"
#include "rig.h"
#include "synvec.h"
#include "synvec_pipe.h"

/* A log read through the pipe. */
typedef struct sig_run {
    rig *rig;                  /* loaded description (owned) */
    synvec_list l;             /* the vector sets (owned) */
    synvec_pipe_stats st;
    key_faults kf;             /* the key's faults and scatter (owned) */
    glitches gl;               /* glitch samples replaced (owned) */
    acq_quantity *qty;         /* l.nchan: what each channel is after calibration */
    double fs_hz;
    long long nsamp;           /* samples per channel read */
    char format[16];           /* "csv", "amb", ... */
    char angle[160];           /* how the angle was obtained, for the reports */
    int have_key;
} sig_run;

/* Load RIG, open LOG, feed every block through a synvec_pipe with pp. AMB_OK or an error
 * with d filled (file, line, what). r is released by sig_run_release also on error. */
int sig_run_log(const char *rigp, const char *logp, const synvec_pipe_params *pp,
                sig_run *r, amb_diag *d);
void sig_run_release(sig_run *r);

/* "--despike on|off|SIGMA" into pp (no_despike, despike_sigma). 0 or -1 with err. */
int sig_parse_despike(const char *arg, synvec_pipe_params *pp, char *err, size_t errlen);

/* Display unit of a channel: "um" (factor 1e6) for lengths, else its SI unit. */
const char *sig_unit(acq_quantity q, double *factor);

/* "a,b,c" -> n strings pointing into a copy owned by *buf (free both with free()).
 * Empty items are an error. 0 or -1 with err. */
int sig_split_list(const char *s, char **buf, const char ***items, size_t *n, char *err,
                   size_t errlen);
/* "1,2,3" -> distinct orders in 1..max (sorted as given). 0 or -1 with err. */
int sig_parse_orders(const char *s, size_t *orders, size_t *n, size_t cap, size_t max,
                     char *err, size_t errlen);

/* An output file written as PATH.part and renamed when complete. Refuses an existing
 * PATH without force (AMB_EINPUT, d says so); AMB_EIO if it cannot be created. */
typedef struct sig_out {
    FILE *f;
    char path[1024], tmp[1040];
} sig_out;
int sig_out_open(sig_out *o, const char *path, int force, amb_diag *d);
/* ok: flush, check, rename into place (AMB_OK or AMB_EIO); !ok: remove the .part. */
int sig_out_close(sig_out *o, int ok, amb_diag *d);

/* Print a JSON value to f, with a newline; 0 or -1. */
struct json_t;
int sig_json_print(FILE *f, struct json_t *j);

#endif
