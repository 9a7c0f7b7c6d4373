/* plot_cli.h - what every 'ambkit plot' kind shares: the common options (-o, --csv,
 * --size, ...), output files written beside their place and renamed in when complete,
 * the report (a table or one JSON document), and the vectors of a log. src/ only. */
#ifndef PLOT_CLI_H
#define PLOT_CLI_H

#include <getopt.h>
#include <stddef.h>

#include "amb_env.h"
#include "plot_fig.h"
#include "sig_cli.h"

struct json_t;

typedef struct plot_cli {
    plot_opts po;
    const char *kind;           /* "orbit", ... */
    const char *png, *csv;      /* the outputs (csv NULL: none) */
    int force, json;
    char defpng[64];            /* KIND.png */
    char tmp_png[1100], tmp_csv[1100];   /* written first, renamed when complete */
    int started;                /* plot_cli_next has begun the scan */
} plot_cli;

#define PLOT_CLI_NCOMMON 9   /* the common options */

/* t = the kind's options (nk), then the common ones, then a zero entry:
 * t holds nk + PLOT_CLI_NCOMMON + 1 entries. */
void plot_cli_opt_table(struct option *t, const struct option *kind, size_t nk);
void plot_cli_init(plot_cli *c, const char *kind);
/* The next option of the kind from getopt_long over t (plot_cli_opt_table), the common
 * ones handled on the way (the first call starts the scan): its value (optarg set), -1
 * at the end, or PLOT_CLI_FAIL after a usage error (printed, *status the exit status). */
#define PLOT_CLI_FAIL (-2)
int plot_cli_next(plot_cli *c, int argc, char **argv, const struct option *t,
                  const amb_env *env, int *status);
/* 1 if opt was a common option (handled), 0 if not, -1 on a usage error (printed,
 * *status the exit status). */
int plot_cli_opt(plot_cli *c, int opt, const char *arg, const amb_env *env, int *status);
/* Exactly `want` operands after the options into out (what: "RIG LOG" for the message).
 * -1 if fine, else the exit status (printed). */
int plot_cli_operands(int argc, char **argv, int want, const char **out, const char *cmd,
                      const char *what, const amb_env *env);
/* --revs N: revolutions averaged per vector set, 1 to 1000. -1 if fine, else the exit
 * status (printed). */
int plot_cli_revs(const char *arg, long *revs, const char *cmd, const amb_env *env);
/* Refuse existing outputs without --force; name the temporary files. Exit status or -1. */
int plot_cli_outputs_check(plot_cli *c, const amb_env *env);
/* After the writer ran with status rc: move the files into place, or remove them. Exit
 * status on failure (printed), -1 when done. */
int plot_cli_outputs_finish(plot_cli *c, int rc, const amb_env *env);
/* The report: the table lines (may be NULL) after the picture's, or one JSON document
 * with the kind's fields in extra (taken, may be NULL). wcond: the writer's status. */
int plot_cli_report(const plot_cli *c, int wcond, struct json_t *extra, const char *lines,
                    const amb_env *env);

/* A growable text for the table lines; free(t.s) when done. */
typedef struct plot_cli_text {
    char *s;
    size_t n, cap;
} plot_cli_text;
void plot_cli_printf(plot_cli_text *t, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The 1X vectors of the given channels of a log (NULL: every station's x and y), nrev
 * revolutions each, into r (sig_run_release). -1 if fine, else the exit status (printed;
 * also when the log has no complete set). */
int plot_cli_run_vectors(const char *rigp, const char *logp, const char *const *chan,
                         size_t nchan, size_t nrev, sig_run *r, const amb_env *env);

#endif
