/* acq_chmap.h - a rig's channel roles resolved against a log's channel names.
 *
 * Every role of a rig (each sensor station's x and y, the keyphasor, the speed) has the
 * name the rest of ambkit looks it up by (acq_map: "xA", "key", "speed") and a pattern
 * for the log's channel: that name itself, or what the rig's `channels:` section says
 * (an exact name or a glob pattern with * and ?), optionally with a unit for a log that
 * gives none. acq_chmap_open finds each role's channel in the log, checks that its unit
 * is of the role's kind (a length or a voltage for a sensor, a speed for the speed, a
 * voltage for the key), and wraps the source so that the channel carries the rig's
 * name and unit: a source whose info and blocks the rest of ambkit reads unchanged.
 */
#ifndef ACQ_CHMAP_H
#define ACQ_CHMAP_H

#include <stddef.h>

#include "acq_source.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    ACQ_ROLE_SENSOR,    /* a station's x or y: a length, or a voltage with a calibration */
    ACQ_ROLE_KEY,       /* the keyphasor: a voltage */
    ACQ_ROLE_SPEED      /* the encoder speed */
} acq_role_kind;

typedef struct acq_chmap_role {
    char role[40];                 /* "A.x", "key", "speed" */
    char target[ACQ_NAME_MAX];     /* the rig's name for it (acq_map), e.g. "xA" */
    char pattern[ACQ_NAME_MAX];    /* the log's channel: exact, or a glob (* ? [...]) */
    char unit[ACQ_UNIT_MAX];       /* unit for a log channel without one; "" none */
    acq_role_kind kind;
    int given;                     /* 1: from the rig's channels: section */
    char file[256];                /* where it was given (for messages), line, column */
    long line, col;
} acq_chmap_role;

typedef struct acq_chmap {
    size_t n;
    acq_chmap_role *role;          /* n (amb_alloc'd) */
} acq_chmap;

void acq_chmap_release(acq_chmap *m);
/* The role named `role` ("A.x"), NULL if none. */
acq_chmap_role *acq_chmap_find(const acq_chmap *m, const char *role);
/* Whether unit fits the role's kind (a length or V for a sensor, V for the key, a speed
 * for the speed). "" fits every role. */
int acq_chmap_unit_fits(acq_role_kind k, const char *unit);
/* "a length (m, mm, um, mil, in) or a voltage (V, mV)" and the like, for messages. */
const char *acq_chmap_kind_units(acq_role_kind k);

/* Index of the log channel role r names in info: its exact name, else the one channel
 * the pattern matches among those not taken (taken[i] >= 0; taken may be NULL) and not
 * the time; -1 if none, -2 if several (*first and *second: two of them). */
int acq_chmap_match(const acq_chmap_role *r, const acq_info *info, const int *taken,
                    int *first, int *second);

/* Resolve every role against in's channels and wrap in (taken over: closed on failure
 * too) into *out. A role given in channels: that matches no channel, or several, is an
 * error at the rig's line; a channel whose unit is of the wrong kind for its role is an
 * error at the log's header cell (line and column for CSV). A role not given and not in
 * the log is left for the commands to report (they say which one they need). */
int acq_chmap_open(const acq_chmap *m, acq_source *in, const char *log, acq_source **out,
                   amb_diag *diag);

#ifdef __cplusplus
}
#endif
#endif
