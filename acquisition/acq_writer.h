/* acq_writer.h - write a rig log (CSV, .mat or .amb, chosen by the file's extension)
 * block by block, so that simulate, convert and acquire share one writer.
 *
 *   acq_writer *w = NULL;
 *   acq_writer_open(path, &spec, force, &w, &diag);
 *   acq_writer_write(w, &block, &diag);   ... as many times as needed
 *   rc = acq_writer_close(w, &diag);      finishes the file (flush, fsync, trailer)
 *
 * Values in blocks are SI; the writer converts each channel to the unit named in its
 * spec (e.g. m -> mm for a channel with unit "mm") using acq_channel.to_si.
 * Refuses to replace an existing file unless force is non-zero (AMB_EINPUT, diag says so).
 *
 * The data go to "<path>.part" first; close renames it to path, so an existing file
 * is replaced only by a complete one, and a failed run (acq_writer_abort) leaves the
 * old file as it was. If the program dies, "<path>.part" holds what was written (for
 * .amb every block fsync'ed before, readable as it is).
 */
#ifndef ACQ_WRITER_H
#define ACQ_WRITER_H

#include "acq_source.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct acq_writer_spec {
    size_t nchan;
    const acq_channel *chan;    /* nchan: name, unit, quantity, to_si */
    int time_chan;              /* index of the time channel, -1 if none */
    double fs_hz;               /* sample rate, Hz */
    size_t nmeta;
    const acq_meta_item *meta;  /* written as "# key: value" lines / header fields */
    double sync_every_s;        /* s of data between automatic acq_writer_sync calls
                                   (the live recorder uses 1); 0: only at close */
    int csv_digits;             /* significant digits of CSV numbers; 0: 15 (exact for
                                   15-digit input); 9 suffices for data from .amb */
} acq_writer_spec;

typedef struct acq_writer acq_writer;  /* opaque */

int acq_writer_open(const char *path, const acq_writer_spec *spec, int force,
                    acq_writer **out, amb_diag *diag);
int acq_writer_write(acq_writer *w, const acq_block *b, amb_diag *diag);
/* Finish and free; returns the first error met while writing or closing. NULL allowed. */
int acq_writer_close(acq_writer *w, amb_diag *diag);
/* Put everything written so far on disk (.amb: the open block is sealed as a short
 * block, then fsync; CSV: flush and fsync; .mat: nothing, MAT files are complete only
 * when closed). AMB_OK or AMB_EIO. */
int acq_writer_sync(acq_writer *w, amb_diag *diag);
/* Give up: remove the partial file, leave any existing file at path alone, free w.
 * NULL allowed. */
void acq_writer_abort(acq_writer *w);

/* The table behind one output format (acq_csv_writer.c, acq_amb_writer.c,
 * acq_mat_writer.c); acq_writer.c checks the spec, handles force, the .part file and
 * automatic syncs, and dispatches. Each function returns an AMB_* code. */
typedef struct acq_writer_backend {
    const char *name;
    /* Create tmp_path (it does not exist) for spec; *impl on success. */
    int (*open)(const char *tmp_path, const acq_writer_spec *spec, const char *ext,
                void **impl, amb_diag *diag);
    int (*write)(void *impl, const acq_block *b, amb_diag *diag);
    int (*sync)(void *impl, amb_diag *diag);
    /* Trailer, flush, fsync, close, free (also on failure). */
    int (*finish)(void *impl, amb_diag *diag);
    /* Close and free without finishing. */
    void (*discard)(void *impl);
} acq_writer_backend;

extern const acq_writer_backend acq_csv_writer, acq_amb_writer, acq_mat_writer;

/* Fill ch from a name and a unit tag ("mm", "rad/s", "V", "s", ""); AMB_EINPUT if the
 * unit is unknown. Shared by the readers and the writers. */
int acq_channel_set(acq_channel *ch, const char *name, const char *unit);
/* "m, mm, um, s, ..." for messages that say which units are expected. */
const char *acq_channel_known_units(void);
/* The quantity of unit tag `unit` and its factor to SI; AMB_EINPUT if unknown. */
int acq_channel_unit(const char *unit, acq_quantity *q, double *to_si);
/* "length", "speed", ... (ACQ_Q_NONE: "none"). */
const char *acq_quantity_name(acq_quantity q);

#ifdef __cplusplus
}
#endif
#endif
