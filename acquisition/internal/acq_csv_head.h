/* acq_csv_head.h - pieces of a CSV log's header row for the reader (acq_csv.c). */
#ifndef ACQ_CSV_HEAD_H
#define ACQ_CSV_HEAD_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The separator the header row [ls, le) uses: the most frequent of , \t ; outside
 * brackets and parentheses (ties in that order); a single column reads as comma
 * separated. */
char acq_csv_head_sep(const char *ls, const char *le);

/* Where the unit of header cell [s, e) is: name [unit], name (unit) (the unit must be
 * one of the table), or name/unit and name in unit (only when it is one: otherwise the
 * '/' or the word belongs to the name). Sets *ne (end of the name), *us, *ue (the unit,
 * us == ue: none) and returns the bracket that opens it ('[', '(', or 0). */
char acq_csv_head_unit(const char *s, const char *e, const char **ne, const char **us,
                       const char **ue);

/* Cell i ([s, ne) its name, [us, ue) its unit) is a pandas index column: the first
 * column, unnamed, "index" or "Unnamed: 0", no unit. */
int acq_csv_head_is_index(size_t i, const char *s, const char *ne, const char *us,
                          const char *ue);

#ifdef __cplusplus
}
#endif
#endif
