/* num_module.h - the table the numerics module (ambkit-num.so) exports: the commands
 * that need the numerical libraries (BLAS, LAPACK, SuiteSparse, ARPACK, FFTW) or a
 * board (Comedi), each with its help text. The program keeps the dispatcher, the
 * overview and the commands that need none of them (rig, info, convert, serve), and
 * loads the module the first time a command or a help text of the table is asked for
 * (num_load.h), so that `ambkit --version` or `ambkit info` does not load some 25 shared
 * libraries it never calls. Change NUM_MODULE_ABI with the layout. */
#ifndef NUM_MODULE_H
#define NUM_MODULE_H

#include <stddef.h>

#include "commands.h"

#define NUM_MODULE_ABI 1u
#define NUM_MODULE_SYMBOL "ambkit_num_module"

typedef struct num_module_cmd {
    const char *name;   /* as on the command line: "critical-map" */
    cmd_fn fn;
    const char *help;
} num_module_cmd;

typedef struct num_module {
    unsigned abi;                  /* NUM_MODULE_ABI */
    void (*start)(void);           /* once, before the first command of the table runs */
    size_t ncmds;
    const num_module_cmd *cmds;
} num_module;

#endif
