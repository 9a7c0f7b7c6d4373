/* plot_cmd.h - the handlers of 'ambkit plot KIND' (argv[0] is KIND), one file each
 * (plot_cmd_<kind>.c), dispatched from the table in cmd_plot.c. Each returns an exit
 * status. Adding a picture: a plot_cmd_<kind>.c over plot_cli.h, a row in the table, its
 * lines in cmd_plot_help, a test. src/ only. */
#ifndef PLOT_CMD_H
#define PLOT_CMD_H

#include "amb_env.h"

int plot_cmd_orbit(int argc, char **argv, const amb_env *env);
int plot_cmd_waterfall(int argc, char **argv, const amb_env *env);
int plot_cmd_bode(int argc, char **argv, const amb_env *env);
int plot_cmd_polar(int argc, char **argv, const amb_env *env);
int plot_cmd_campbell(int argc, char **argv, const amb_env *env);
int plot_cmd_modes(int argc, char **argv, const amb_env *env);
int plot_cmd_balance(int argc, char **argv, const amb_env *env);
int plot_cmd_apht(int argc, char **argv, const amb_env *env);
int plot_cmd_centerline(int argc, char **argv, const amb_env *env);
int plot_cmd_ident(int argc, char **argv, const amb_env *env);   /* plot_cmd_ident.c */
int plot_cmd_fullspectrum(int argc, char **argv, const amb_env *env);   /* plot_cmd_waterfall.c */

#endif
