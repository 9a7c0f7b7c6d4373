/* acq_input.h - the bytes under a reader: a file, standard input, a pipe or a memory
 * buffer (the fuzz targets and a TCP source feed memory). Readers never call read(2)
 * themselves, so each reader runs the same on every kind of input.
 */
#ifndef ACQ_INPUT_H
#define ACQ_INPUT_H

#include <stddef.h>

#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct acq_input acq_input;   /* opaque */

/* Open path for reading ("-": standard input, not closed at the end). AMB_OK, AMB_EIO
 * (diag->what says why), AMB_ENOMEM. */
int acq_input_open_file(const char *path, acq_input **out, amb_diag *diag);
/* Read from data[0..len-1], which is borrowed and must outlive the input. */
int acq_input_open_mem(const void *data, size_t len, acq_input **out);
acq_input *acq_input_close(acq_input *in);   /* NULL allowed; returns NULL */

/* Read up to n bytes into buf, fewer only at the end of the input. *got = bytes read
 * (0: end). AMB_OK or AMB_EIO (errno kept). */
int acq_input_read(acq_input *in, void *buf, size_t n, size_t *got);
/* Bytes read so far (the offset of the next byte). */
long long acq_input_offset(const acq_input *in);
/* Size in bytes if the input is a regular file or memory, else -1. */
long long acq_input_size(const acq_input *in);
/* Look at the next n bytes without consuming them: *p points at them and *got = n, or
 * fewer only at the end of the input. No copy where the input allows: memory, and a
 * mapped file (acq_input_map), hand out a pointer into themselves; a pipe or an unmapped
 * file is read into a buffer of the input's own (grown to n; bytes peeked and not
 * skipped stay there for the next peek or read). *p is valid until the next call on in
 * other than acq_input_offset and acq_input_size. AMB_OK, AMB_EIO (errno kept),
 * AMB_ENOMEM. */
int acq_input_peek(acq_input *in, size_t n, const unsigned char **p, size_t *got);
/* Consume n bytes of those the last peek handed out (n <= its *got). */
void acq_input_skip(acq_input *in, size_t n);

/* Map a regular file opened by path (not "-") read-only, so that peeks hand out
 * pointers into the page cache instead of copies. Only for a file no one is writing:
 * a reader calls it when the file is known complete (an .amb with its end marker).
 * If the file is cut shorter while mapped, the input notices before the next peek or
 * read (it checks the file's size each time), gives the mapping up and reads the file
 * from there, so the reader finds the new end and reports a truncated file; a file
 * that grows is read past the mapping's end as before. Only with AMBKIT_MMAP=1 in the
 * environment: on the virtual machines measured (docs/performance.md) a mapped page
 * costs more on its first touch than read(2)'s copy of it, so reading is the default.
 * Returns 1 if the file is mapped, 0 if not (not asked for, not a regular file, empty,
 * or mmap failed: the input reads as before). */
int acq_input_map(acq_input *in);
/* 1 if the input is read through a mapping now. */
int acq_input_mapped(const acq_input *in);

/* Read n bytes at offset off without moving the read position (regular files and
 * memory only). AMB_OK, AMB_EOF if fewer than n bytes are there, AMB_EIO. */
int acq_input_pread(acq_input *in, void *buf, size_t n, long long off);

#ifdef __cplusplus
}
#endif
#endif
