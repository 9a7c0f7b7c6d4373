/* acq_source.h - one streaming interface for every rig-log source.
 *
 * A source yields blocks of samples, channel-major, in SI units: a channel whose header
 * says [mm] is delivered in m, [rpm] in rad/s, [V] stays V. Calibration of sensor volts
 * into displacement (rig polynomial) is a separate step (acq_calib.h), because the log
 * itself does not know the rig.
 *
 *   acq_source *s = NULL; amb_diag d;
 *   if (acq_source_open(path, &s, &d) != AMB_OK) ...report d...
 *   acq_block b; acq_block_init(&b);
 *   while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) ...use b...
 *   rc == AMB_EOF: finished; rc < 0: bad input or I/O error, d says where.
 *   acq_block_release(&b); s = acq_source_close(s);
 *
 * Memory is bounded by the block size whatever the length of the log.
 */
#ifndef ACQ_SOURCE_H
#define ACQ_SOURCE_H

#include <stddef.h>
#include <stdint.h>

#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a channel measures, from its unit tag. */
typedef enum {
    ACQ_Q_NONE = 0,      /* no unit given */
    ACQ_Q_TIME,          /* s */
    ACQ_Q_LENGTH,        /* m, mm, um -> delivered in m */
    ACQ_Q_SPEED,         /* rad/s, rpm, Hz -> delivered in rad/s */
    ACQ_Q_VOLTAGE,       /* V */
    ACQ_Q_CURRENT        /* A */
} acq_quantity;

#define ACQ_NAME_MAX 64
#define ACQ_UNIT_MAX 16

/* Limits every reader checks before it allocates (a hostile file must not make a reader
 * crash or allocate much): */
#define ACQ_CHAN_MAX 1024          /* channels in a log, the time channel included */
#define ACQ_META_MAX 1024          /* metadata items */
#define ACQ_META_KEY_MAX 64        /* bytes of a metadata key, the NUL included */
#define ACQ_META_VALUE_MAX 4096    /* bytes of a metadata value, the NUL included */
#define ACQ_META_BYTES_MAX 65536   /* all keys and values together */
#define ACQ_BLOCK_SAMPLES 65536    /* samples per block at most */
#define ACQ_BLOCK_VALUES 1048576   /* nchan * nsamp per block at most (8 MiB of doubles) */
#define ACQ_FS_MIN 1e-6            /* Hz: sample rates outside [ACQ_FS_MIN, ACQ_FS_MAX] */
#define ACQ_FS_MAX 1e9             /*     are refused */
#define ACQ_TIME_MAX 1e12          /* s: |time| of any sample at most */

typedef struct acq_channel {
    char name[ACQ_NAME_MAX];   /* as in the log header, e.g. "xA" */
    char unit[ACQ_UNIT_MAX];   /* as in the log header, e.g. "mm"; "" if none */
    acq_quantity quantity;
    double to_si;              /* factor applied: SI value = to_si * file value */
} acq_channel;

typedef struct acq_meta_item {
    char *key;                 /* "kp_r" */
    char *value;               /* "18400" (text as written) */
} acq_meta_item;

/* What a log holds, known once it is opened. Owned by the source. */
typedef struct acq_info {
    size_t nchan;              /* channels delivered in each block (time included) */
    acq_channel *chan;         /* nchan */
    int time_chan;             /* index of the time channel, -1 if none */
    double fs_hz;              /* sample rate, Hz (from metadata, header or time column) */
    long long nsamp_hint;      /* total samples if known from the format, else -1 */
    size_t nmeta;
    acq_meta_item *meta;       /* nmeta, in file order */
    const char *format;        /* "csv", "mat", "amb", "tcp", "comedi" */
    const char *assumed;       /* what the reader assumed, for people ("';' separated,
                                * decimal comma"); NULL: nothing worth saying */
    long header_line;          /* the line of a CSV header row, 0: none */
    const long *header_col;    /* nchan: column of each channel's header cell, or NULL */
} acq_info;

/* A block of samples: channel c, sample i is x[c * stride + i], i < nsamp. */
typedef struct acq_block {
    size_t nchan, nsamp;
    size_t stride;             /* >= nsamp; capacity per channel */
    double *x;                 /* SI units, owned by the block */
    long long first;           /* index of the block's first sample in the log */
    double t0;                 /* s, time of the first sample */
    long long seq;             /* block sequence number (.amb/tcp), else block count */
    int gap_before;            /* 1 if samples were lost between this block and the last */
    size_t cap;                /* doubles allocated in x (>= nchan * stride) */
} acq_block;

typedef struct acq_source acq_source;   /* opaque */

/* Open a log by its extension (.csv/.txt/.tsv, .mat, .amb; case ignored); "-" reads CSV
 * from standard input. AMB_OK; AMB_EINPUT (unknown extension, bad header: diag says
 * where); AMB_EIO (cannot open or read; diag->what has strerror); AMB_ENOMEM. */
int acq_source_open(const char *path, acq_source **out, amb_diag *diag);
const acq_info *acq_source_info(const acq_source *s);
/* Next block: AMB_OK, AMB_EOF, or < 0 with diag filled. */
int acq_source_next(acq_source *s, acq_block *b, amb_diag *diag);
acq_source *acq_source_close(acq_source *s);   /* NULL allowed; returns NULL */

void acq_block_init(acq_block *b);
void acq_block_release(acq_block *b);
/* Make room for nchan x nsamp (keeps nothing): sets nchan, stride = nsamp, nsamp = 0.
 * AMB_OK or AMB_ENOMEM (the block is left as it was). */
int acq_block_reserve(acq_block *b, size_t nchan, size_t nsamp);
/* Samples per block the readers use for nchan channels:
 * min(ACQ_BLOCK_SAMPLES, ACQ_BLOCK_VALUES / nchan), at least 1. */
size_t acq_block_samples(size_t nchan);

/* Look up a metadata value by key; NULL if absent. */
const char *acq_info_meta(const acq_info *info, const char *key);
/* Channel index by name, -1 if absent. */
int acq_info_channel(const acq_info *info, const char *name);

/* Back ends: each reader is one file implementing this table (acq_csv.c, acq_mat.c,
 * acq_amb.c, acq_tcp.c, acq_comedi.c). acq_source.c dispatches. */
typedef struct acq_backend {
    const char *name;
    int (*next)(void *impl, acq_block *b, amb_diag *diag);
    void (*close)(void *impl);
} acq_backend;

/* Wrap a back end; used by the readers' open functions. Takes ownership of impl
 * (closes it on failure). info is owned by impl and must live until close. */
int acq_source_wrap(const acq_backend *be, void *impl, const acq_info *info,
                    acq_source **out);
/* The back end's impl of s if s is read by be, else NULL (for a reader's own queries). */
void *acq_source_impl(const acq_source *s, const acq_backend *be);

/* For back ends: clear d (NULL allowed), name the file, set line, col (0: unknown) and
 * block (-1: none) and a printf-style message. Returns AMB_EINPUT. */
int acq_diag_put(amb_diag *d, const char *file, long line, long col, long block,
                 const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif
