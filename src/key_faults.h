/* key_faults.h - a log's keyphasor faults and timing scatter as the reports show them
 * (docs/signals.md, "Key faults"): one table line and a list with times, and the JSON
 * object "key_faults". src/ only: the stages count and list, this file words them. */
#ifndef KEY_FAULTS_H
#define KEY_FAULTS_H

#include <stdio.h>

#include "acq_angle.h"
#include "synvec_pipe.h"

struct json_t;

typedef struct key_faults {
    int have_key;               /* 0: the angle did not come from a key */
    long long n[4];             /* faults by acq_key_fault_kind */
    long long nresid;           /* edges in the scatter estimate */
    double scatter_s;           /* s rms, key edge timing scatter about the fit (NaN: none) */
    long long nmark;            /* angle marks */
    double angle_sd_s;          /* s rms over the marks, the angle's time error the key's
                                   sampling may leave (acq_angle_stats) */
    long long nloose;           /* marks at a commensurate speed, known to a sample only */
    acq_key_fault *list;        /* nlist listed faults (owned) */
    size_t nlist;
} key_faults;

/* Copy what the pipe (or an angle's stats and list) found; kf must be released.
 * AMB_OK or AMB_ENOMEM. */
int key_faults_from_pipe(key_faults *kf, const synvec_pipe *p);
int key_faults_from(key_faults *kf, const acq_angle_stats *st, const acq_key_fault *list,
                    size_t nlist);
void key_faults_release(key_faults *kf);
/* Add b's counts and list to a (the logs of one run); the scatter is pooled. AMB_OK or
 * AMB_ENOMEM. */
int key_faults_merge(key_faults *a, const key_faults *b);
long long key_faults_total(const key_faults *kf);
const char *key_fault_name(acq_key_fault_kind k);

/* "key      scatter 57.9 us rms about the smooth fit; 2 faults: ..." and, if there are
 * faults, one line per listed fault (at most 20, then a count), each line starting with
 * `indent`. Nothing without a key. */
void key_faults_print(FILE *f, const char *indent, const key_faults *kf);
/* The same for run number `run` of a multi-log report: "  run 2 key ..." lines. */
void key_faults_print_run(FILE *f, size_t run, const key_faults *kf);
/* {"scatter_us": x|null, "angle_sd_us": x, "commensurate_revs": n, "spurious": n, "double": n, "missed": n, "jump": n,
 *  "list": [{"t_s": t, "kind": "missed"}, ...]}; NULL without a key. */
struct json_t *key_faults_json(const key_faults *kf);
/* key_faults_json, or JSON null without a key (never NULL unless out of memory). */
struct json_t *key_faults_json_or_null(const key_faults *kf);

#endif
