/* commands.h - every subcommand: a handler and its help text, one cmd_<name>.c each.
 * Adding a command: write cmd_<name>.c, declare it here, add a row to main.c's table
 * (and, for a command over the numerical libraries, to num_module.c's: it lives in the
 * module ambkit-num.so, num_module.h), add a CLI test under tests/cli/. */
#ifndef COMMANDS_H
#define COMMANDS_H

#include "amb_env.h"

/* Handler: argv[0] is the command name; returns an exit status (amb_env.h).
 * The help text is printed by main for 'help <cmd>', '<cmd> --help' and '<cmd> -h';
 * its first line is the usage line. */
typedef int (*cmd_fn)(int argc, char **argv, const amb_env *env);

#define AMB_COMMAND(name) \
    int cmd_##name(int argc, char **argv, const amb_env *env); \
    extern const char cmd_##name##_help[]

AMB_COMMAND(rig);
AMB_COMMAND(info);
AMB_COMMAND(convert);
AMB_COMMAND(balance);
AMB_COMMAND(sync);
AMB_COMMAND(critical);
AMB_COMMAND(spectrum);
AMB_COMMAND(identify);
AMB_COMMAND(acquire);
AMB_COMMAND(serve);
AMB_COMMAND(modes);
AMB_COMMAND(campbell);
AMB_COMMAND(critical_map);
AMB_COMMAND(simulate);
AMB_COMMAND(plot);
AMB_COMMAND(stability);
AMB_COMMAND(response);
AMB_COMMAND(report);
#endif
