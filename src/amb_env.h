/* amb_env.h - what every subcommand gets from main: the program name and the streams.
 * No globals: state travels here (docs/develop.md, Style). */
#ifndef AMB_ENV_H
#define AMB_ENV_H

#include <stdio.h>

#include "amb_base.h"

struct amb_observer;        /* identify_view.h */

typedef struct amb_env {
    const char *argv0;     /* "ambkit" */
    FILE *out;             /* stdout: tables and JSON */
    FILE *err;             /* stderr: diagnostics */
    const struct amb_observer *obs;   /* what `ambkit report` collects; NULL otherwise */
} amb_env;

/* Exit statuses (docs/conventions.md). */
enum { EXIT_DONE = 0, EXIT_USAGE = 1, EXIT_INPUT = 2, EXIT_INTERNAL = 3 };

/* Print a diagnostic in the style "ambkit: file:line:col: what" and return the exit
 * status for rc (2 for bad input, I/O and a missing or broken module - AMB_EMODULE,
 * printed with what the module loader remembers -, 3 for the rest). */
int amb_env_fail(const amb_env *env, int rc, const amb_diag *d);

/* "ambkit <cmd>: message" on stderr; returns EXIT_USAGE. */
int amb_env_usage(const amb_env *env, const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
