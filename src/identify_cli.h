/* identify_cli.h - the parts of `ambkit identify` (src/ only): options, per-run settings,
 * reading the runs, and the log mode. */
#ifndef IDENTIFY_CLI_H
#define IDENTIFY_CLI_H

#include <stddef.h>

#include "amb_env.h"
#include "cli_progress.h"
#include "ident_run.h"
#include "key_faults.h"
#include "rig.h"
#include "synvec.h"

enum { IDENTIFY_MATCH = 1, IDENTIFY_FIT = 2 };

/* Controller settings of one run given on the command line or in a log (NaN: not given). */
typedef struct identify_settings {
    double kp[2], kint[2], kd[2], fb[2];   /* per axis r, s: A/m, A/(m s), A s/m, rad/s */
} identify_settings;

typedef struct identify_opts {
    int method;                 /* IDENTIFY_MATCH | IDENTIFY_FIT */
    int axes;                   /* bit 0 r, bit 1 s */
    char axis_label[8];         /* "r", "s", "both" */
    size_t revs;                /* revolutions per vector */
    int no_despike;             /* 1: --despike off (glitch samples extracted as logged) */
    double despike_sigma;       /* glitch threshold, robust sigmas; 0: the default */
    const char *update_rig;
    int force, json, quiet;
    cli_progress *progress;     /* progress note on a terminal (--quiet: off), or NULL */
    const char *pairs;
    double kp_lo, kp_hi;        /* A/m, 0: not given */
    size_t nset;                /* --settings given */
    long *set_run;              /* nset: run index (0-based), -1 all */
    identify_settings *set;     /* nset */
    const char *rig_path;
    const char *const *run_paths;
    size_t nrun;
} identify_opts;

void identify_opts_init(identify_opts *o);
void identify_opts_release(identify_opts *o);
/* "I:key=value,..." (I 1-based or "all"). 0, or -1 with err. */
int identify_opts_add_settings(identify_opts *o, const char *arg, char *err, size_t errlen);
/* One "key=value" (kp_r, kp_s, kint_r, kint_s, kd_r, kd_s, fb, fb_r, fb_s; kp, kint, kd
 * for both axes) into s. 0, 1 if key is not a controller key, -1 with err for a bad value. */
int identify_settings_put(identify_settings *s, const char *key, const char *value,
                          char *err, size_t errlen);
void identify_settings_clear(identify_settings *s);


/* One run read from a log: the 1X vectors of every station, settings resolved. */
typedef struct identify_log {
    char name[256];
    ident_run run;              /* points into the arrays below */
    double *speed, *t;
    double complex *X;
    char pid_from[2][4][16];    /* per axis, per field: "log", "--settings", "rig" */
    double fs_hz;
    long long nsamp;
    int no_key;                 /* 1: phases arbitrary (no keyphasor): own unbalance */
    double noise;               /* m, noise level of the vectors (ident_noise.h) */
    double read_s;              /* s, wall time spent reading and extracting */
    key_faults kf;              /* the log's key faults and scatter (owned) */
} identify_log;

/* Read run i (path) with the rig's map, revs revolutions per vector; settings from the
 * log's metadata, then o's --settings, then the rig (not kp). AMB_OK; AMB_EINPUT etc.
 * with diag. */
int identify_log_read(const identify_opts *o, size_t i, const rig *r, identify_log *lg,
                      amb_diag *diag);
void identify_log_release(identify_log *lg);

/* The log mode: RIG and runs. Returns an exit status. */
int identify_logs(const identify_opts *o, const amb_env *env);

#endif
