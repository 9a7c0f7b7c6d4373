/* plot_csv.h - the numbers behind a picture as a CSV file: one opening, one closing,
 * the kind's rows in between (every picture's --csv goes through here). */
#ifndef PLOT_CSV_H
#define PLOT_CSV_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Write a picture's rows (header lines included) to f: AMB_OK or an error code. */
typedef int (*plot_csv_fn)(FILE *f, const void *data);

/* Create path, rows(f, data), close. AMB_OK; AMB_EIO if the file cannot be opened or a
 * write failed (errno kept); the rows' error (the file is closed, left to the caller). */
int plot_csv_write(const char *path, plot_csv_fn rows, const void *data);

#ifdef __cplusplus
}
#endif
#endif
