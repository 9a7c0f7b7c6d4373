/* sim_cli.h - the recording options of `ambkit simulate` (cmd_simulate.c): gravity,
 * sensor offsets, gain errors and glitches (ident/sim_record.h, ident/sim_gravity.h),
 * their help text, their metadata and their summary. src/ only. */
#ifndef SIM_CLI_H
#define SIM_CLI_H

#include <getopt.h>
#include <jansson.h>
#include <stdio.h>

#include "acq_writer.h"
#include "rig.h"
#include "simulate.h"

#define SIM_CLI_OPT0 1100          /* getopt values of the options below */
#define SIM_CLI_NOPT 6
extern const struct option sim_cli_options[SIM_CLI_NOPT];

#define SIM_CLI_HELP \
    "recording (what the rig's sensors and A/D add; docs/simulate.md):\n" \
    "  --gravity DIR|off  direction of gravity in the sensor x-y frame (x horizontal, y\n" \
    "                     up): -90deg is down; 'off' for a vertical rotor; default the\n" \
    "                     rig's `gravity` key (absent: -90 deg, a horizontal rotor). The\n" \
    "                     weight is on every node: with integral action the sensors read\n" \
    "                     zero mean, without it the rotor sags by load / (kp ki - ks)\n" \
    "  --offset-um LIST   DC offset of each logged displacement channel, um, in the log's\n" \
    "                     order (xA,yA,xB,yB,...), e.g. 12,-30,5,18; default none\n" \
    "  --offset-rms-um X  or offsets drawn from the seed, Gaussian, X um rms\n" \
    "  --gain-error-rms R sensor gain errors drawn from the seed, ratio rms (0.01 or 1%%)\n" \
    "  --glitch-um X      isolated A/D spikes of +-X um ...\n" \
    "  --glitch-rate R    ... at R per second on each channel (e.g. 0.5); default none\n"

typedef struct sim_cli_rec {
    int gravity_given;          /* 1: --gravity */
    int gravity_off;            /* --gravity off */
    double gravity_dir;         /* rad, --gravity DIR */
    sim_record_opts rec;
} sim_cli_rec;

/* Handle getopt value val (SIM_CLI_OPT0 + k) with argument arg; 0 or -1 with err. */
int sim_cli_set(sim_cli_rec *a, int val, const char *arg, char *err, size_t n);

/* The options into o (gravity from the rig unless given). */
void sim_cli_apply(const sim_cli_rec *a, const rig *r, simulate_opts *o);

/* One metadata line key: v appended at m[*n] (copies). 0, or -1 out of memory. */
int sim_cli_meta_add(acq_meta_item *m, size_t *n, const char *key, const char *v);

/* Metadata lines gravity_m_per_s2, sensor_offset_um, sensor_gain_error, glitches
 * (docs/logs.md) into m from *n on. 0, or -1 out of memory. */
int sim_cli_meta(acq_meta_item *m, size_t *n, const simulate_opts *o,
                 const simulate_info *in, const rotor_desc *d);

/* The summary's recording lines (text) and keys (JSON object root). */
void sim_cli_text(FILE *f, const simulate_opts *o, const simulate_info *in,
                  const rotor_desc *d);
void sim_cli_json(json_t *root, const simulate_opts *o, const simulate_info *in,
                  const rotor_desc *d);

#endif
