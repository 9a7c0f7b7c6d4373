/* amb_base.h - status codes, diagnostics and checked allocation shared by every stage.
 *
 * Every stage function returns one of the AMB_* codes (negative = error, positive =
 * a condition the caller may act on, 0 = done). Parsers fill an amb_diag with the
 * file, line, column and a message saying what was wrong and what was expected; only
 * src/ turns it into words on stderr and into an exit status (docs/conventions.md: 2 bad input,
 * 3 internal failure).
 *
 * All stage allocations go through amb_alloc/amb_calloc/amb_realloc, which check the
 * n*size product for overflow and can be made to fail after k successful calls, so the
 * tests can prove every error path unwinds without leaks (SQLite faultsim, CSparse Tcov).
 */
#ifndef AMB_BASE_H
#define AMB_BASE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
    AMB_OK = 0,          /* done */
    AMB_EOF = 1,         /* a source has no more blocks */
    AMB_WCOND = 2,       /* done, but ill-conditioned or with a warning in the result */
    AMB_ENOMEM = -1,     /* an allocation failed */
    AMB_EINPUT = -2,     /* bad input: the amb_diag says where and what */
    AMB_ESINGULAR = -3,  /* a matrix was singular or a solve did not converge */
    AMB_EIO = -4,        /* the operating system refused a read or write (errno kept) */
    AMB_EINTERNAL = -5,  /* a broken invariant: a bug */
    AMB_EMODULE = -6     /* a loadable module is missing or broken (amb_module.h) */
};

/* Where bad input was found. line/col are 1-based; 0 means "not known".
 * block >= 0 names a block of a binary log instead of a line. */
typedef struct amb_diag {
    char file[256];
    long line, col;
    long block;
    char what[320];      /* "what is wrong; what was expected" */
} amb_diag;

/* Clear d (NULL allowed) and remember the file name. */
void amb_diag_init(amb_diag *d, const char *file);

/* Fill d (NULL allowed) with a printf-style message at line/col; returns AMB_EINPUT. */
int amb_diag_set(amb_diag *d, long line, long col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* A short English name of a status code ("out of memory", ...). */
const char *amb_status_str(int rc);

/* Checked allocation: NULL on overflow of n*size, on failure, or when fault injection
 * says so. amb_alloc(0, s) returns a valid pointer to at least one byte. */
void *amb_alloc(size_t n, size_t size);
void *amb_calloc(size_t n, size_t size);
void *amb_realloc(void *p, size_t n, size_t size);   /* p is kept on failure */
void *amb_free(void *p);                             /* returns NULL */
char *amb_strdup(const char *s);

/* Test hook: the next k allocations succeed and every one after fails (k < 0: never
 * fail, the default). Returns how many allocations have been made since the last call.
 * It is the one piece of mutable process state in the stages, kept here on purpose
 * (as FFTW keeps its planner) and used only by tests. */
long amb_alloc_fail_after(long k);

#ifdef __cplusplus
}
#endif
#endif
