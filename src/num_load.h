/* num_load.h - the program's side of the numerics module (num_module.h): the help text
 * of one of its commands, or the command run, the module loaded on first use through
 * amb_module.h (the same folders and the same errors as the canvas and .mat modules:
 * exit status 2 and a message naming the file, the reason and the folders looked in). */
#ifndef NUM_LOAD_H
#define NUM_LOAD_H

#include "commands.h"

/* The help text of the module's command `name` into *help: EXIT_DONE, or the exit
 * status of the failure, printed on env->err. */
int num_load_help(const amb_env *env, const char *name, const char **help);

/* Run the module's command argv[0] (its start function first): the command's exit
 * status, or that of the failure to load it, printed on env->err. */
int num_load_run(const amb_env *env, int argc, char **argv);

#endif
