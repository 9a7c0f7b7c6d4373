/* amb_module.h - the parts of ambkit that live in loadable modules, loaded the first time
 * a command needs them (docs/develop.md, "Modules").
 *
 * OpenCV (the canvas of the pictures) and matio (the .mat reader and writer) bring some
 * 60 shared libraries with them; linked into the program they cost every command,
 * `ambkit --version` included, about 30 ms of dynamic loading. They are built as the
 * modules ambkit-<name>.so, each exporting one table of function pointers, and a small
 * loader beside the code that uses them (plots/canvas_load.c, acquisition/acq_matload.c)
 * keeps the C interface and fetches the table here on first use.
 *
 * Where a module is looked for: in $AMBKIT_MODULE_DIR if that is set (and only there),
 * else in the program's own folder (/proc/self/exe: the build tree), then in
 * <program's folder>/../lib/ambkit (an installed ambkit). A module is loaded at most
 * once per process (thread-safe) and never unloaded; a failure is remembered too, so
 * the next call fails the same way without trying again.
 *
 * This load-once cache is, with amb_alloc's fault injection, the only mutable process
 * state of the stages: what dlopen itself keeps, written once.
 */
#ifndef AMB_MODULE_H
#define AMB_MODULE_H

#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a loader asks for. Every module table starts with an `unsigned abi` member equal
 * to the loader's abi: a module from another build of ambkit is refused. */
typedef struct amb_module_spec {
    const char *name;      /* "canvas": the file ambkit-canvas.so */
    const char *purpose;   /* "pictures (OpenCV)", for the message */
    const char *symbol;    /* the table's exported symbol */
    unsigned abi;          /* the table layout's version */
} amb_module_spec;

#define AMB_MODULE_MAX 4   /* distinct modules a process may ask for */

/* The module's table in *table: AMB_OK, or AMB_EMODULE (also on every later call) with d
 * (NULL allowed) naming the module file and saying where it was looked for, and why it
 * could not be loaded (dlerror's text). */
int amb_module_get(const amb_module_spec *spec, const void **table, amb_diag *d);

/* 1 and *d filled (NULL allowed) with the first module failure of this process, 0 if no
 * module failed. For src/, which turns AMB_EMODULE into words. */
int amb_module_failure(amb_diag *d);

#ifdef __cplusplus
}
#endif
#endif
