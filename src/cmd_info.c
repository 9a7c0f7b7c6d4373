/* cmd_info.c - `ambkit info [RIG] LOG [--json]`: what a rig log holds, read in one
 * streaming pass: channels with units and ranges, samples, rate, duration, keyphasor
 * revolutions and the speed range, metadata. */
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "acq_logstat.h"
#include "acq_writer.h"
#include "cli_logargs.h"
#include "qty.h"
#include "commands.h"
#include "glitches.h"
#include "key_faults.h"
#include "rig.h"
#include "rig_channels.h"
#include "workers.h"

const char cmd_info_help[] =
    "usage: ambkit info [RIG] LOG [--key NAME] [--threshold V] [--max-speed SPEED] [--json]\n"
    "\n"
    "Read the rig log LOG (.csv, .txt, .tsv, .mat or .amb; see docs/logs.md) once, in\n"
    "blocks, and print its format, samples, sample rate (Hz), duration (s), each channel\n"
    "with its unit, quantity and range (min and max in the channel's own unit, e.g. mm),\n"
    "the keyphasor's rising edges, revolutions and the speed range from the revolution\n"
    "periods, the range of a speed channel, and the metadata.\n"
    "\n"
    "The keyphasor is the rig's key channel (threshold and hysteresis from RIG) when RIG\n"
    "(a .yaml rig description) is given, else the channel named 'key' (or --key), with\n"
    "the threshold in the middle of its range in the first block where it varies and a\n"
    "hysteresis of a tenth of that range. The speed channel is the rig's, else the first\n"
    "channel with a speed unit (rad/s, rpm, Hz).\n"
    "\n"
    "The revolutions and the speed range come from the key's edges smoothed by a local\n"
    "fit (docs/signals.md); the 'key' line gives the edges' timing scatter about the fit\n"
    "(us rms: a step key sampled at fs has 1/(fs sqrt 12), 58 us at 5 kHz), the angle's\n"
    "error its sampling leaves (us rms; the revolutions known to a sample only, as at a\n"
    "whole number of samples per revolution, are counted) and the key\n"
    "faults, each listed with its time: a spurious pulse or a double trigger (dropped), a\n"
    "missed pulse (re-inserted from the fit), a jump (no smooth speed explains the edge:\n"
    "the run of revolutions ends there).\n"
    "\n"
    "The 'glitches' line counts the isolated samples of the length channels that no\n"
    "smooth signal explains (A/D spikes beyond 12 robust sigmas of the residual of a\n"
    "local cubic, docs/signals.md), each listed with its time, channel and size: those\n"
    "that sync, balance and identify replace before extracting the 1X.\n"
    "\n"
    "With RIG, the rig's channels: map (docs/rig.md) names the log's channels. When the\n"
    "log lacks some of the rig's names, info lists them and prints a channels: block\n"
    "that places each role it can (by name, then by unit), to check and paste into RIG.\n"
    "A CSV that is not plain ',' and '.' (';' with a decimal comma, a pandas index\n"
    "column) is said so in a 'read as' line (docs/logs.md).\n"
    "\n"
    "A log that cannot be read to its end (a bad row, a damaged .amb block) is summarised\n"
    "up to the error, marked incomplete, and the error is reported (exit 2). So is a\n"
    "keyphasor with no consistent pulse train left (a fault in more than one revolution\n"
    "in four).\n"
    "\n"
    QTY_SPEED_HELP "\n"
    "options:\n"
    "  --key NAME         keyphasor channel (default: the rig's, else 'key')\n"
    "  --threshold V      key rising-edge level in V (default: see above); hysteresis is\n"
    "                     then a tenth of it\n"
    "  --max-speed SPEED  an edge closer than one revolution at SPEED to the last is an\n"
    "                     extra pulse, a fault (rad/s, or with a unit: 30000rpm;\n"
    "                     default 3000 rad/s)\n"
    "  --json             print one JSON document instead of the table; channel ranges\n"
    "                     in the channel's unit and in SI\n"
    "  -h, --help         this text\n"
    "\n"
    "Environment: AMBKIT_THREADS=1 keeps the CSV parse and the key's smoothing fit in\n"
    "the reader's thread (default, where there is a second core: a second thread parses\n"
    "part of each stretch of a CSV log, and the key fit runs beside the reader); the\n"
    "output is the same either way (docs/performance.md). AMBKIT_MMAP=1 reads a complete\n"
    ".amb log through a mapping of the file instead of read(2); the same output.\n"
    "\n"
    "examples:\n"
    "  ambkit info samples/runup-kp15900.amb\n"
    "  ambkit info samples/bath-rig.yaml samples/runup-kp15900.amb --json\n"
    "  ambkit info samples/bath-rig.yaml tests/data/controldesk-v7.mat\n"
    "                     (MATLAB's default save of a ControlDesk recording)\n";

#define RPM_PER_RAD_S (60.0 / (2.0 * M_PI))

typedef struct info_opts {
    const char *key;         /* --key, NULL: default */
    double threshold;        /* V; NAN: automatic */
    double max_speed;        /* rad/s */
    int json;
} info_opts;

/* Pick the key and speed channels and the detector parameters. */
static int choose_channels(const rig *r, const acq_info *in, const info_opts *o,
                           const char *log, acq_logstat_opts *lo, int *speed_chan, amb_diag *d)
{
    const char *key = o->key ? o->key : (r ? r->map.keychan : "key");
    lo->key_chan = key[0] ? acq_info_channel(in, key) : -1;
    if (lo->key_chan < 0 && (o->key || (r && key[0])))
        return acq_diag_put(d, log, 0, 0, -1, "no keyphasor channel '%s'%s; expected it in "
                            "the log", key, o->key ? "" : " (named by the rig)");
    lo->auto_threshold = 1;
    lo->key.min_period = 2.0 * M_PI / o->max_speed;
    if (!isnan(o->threshold)) {
        lo->auto_threshold = 0;
        lo->key.threshold = o->threshold;
        lo->key.hysteresis = fabs(o->threshold) / 10.0;
    } else if (r && !o->key) {
        lo->auto_threshold = 0;
        lo->key.threshold = r->map.key_threshold;
        lo->key.hysteresis = r->map.key_hysteresis;
    }
    *speed_chan = -1;
    if (r && r->map.speedchan[0]) {
        *speed_chan = acq_info_channel(in, r->map.speedchan);
        if (*speed_chan < 0)
            return acq_diag_put(d, log, 0, 0, -1, "no speed channel '%s' (named by the rig); "
                                "expected it in the log", r->map.speedchan);
    } else {
        for (size_t c = 0; c < in->nchan && *speed_chan < 0; c++)
            if (in->chan[c].quantity == ACQ_Q_SPEED)
                *speed_chan = (int)c;
    }
    return AMB_OK;
}

/* A channel's range in its own unit. */
static double in_unit(const acq_channel *ch, double si)
{
    return si / ch->to_si;
}

static void print_table(FILE *f, const char *log, const acq_info *in, const acq_logstat *st,
                        const key_faults *kf, int speed_chan, int complete)
{
    double dur = (double)st->nsamp / in->fs_hz;
    fprintf(f, "log         %s (%s)%s\n", log, in->format, complete ? "" : "  INCOMPLETE: "
            "read stopped at an error (below)");
    if (in->assumed)
        fprintf(f, "read as     %s\n", in->assumed);
    fprintf(f, "samples     %lld\n", st->nsamp);
    fprintf(f, "rate        %.9g Hz\n", in->fs_hz);
    fprintf(f, "duration    %.6g s (t = %.9g s to %.9g s)\n", dur, st->t_first, st->t_last);
    if (st->gaps)
        fprintf(f, "gaps        %lld (samples lost between blocks)\n", st->gaps);
    fprintf(f, "channels    %zu\n", in->nchan);
    fprintf(f, "  %-20s %-6s %-8s %14s %14s\n", "name", "unit", "quantity", "min", "max");
    for (size_t c = 0; c < in->nchan; c++) {
        const acq_channel *ch = &in->chan[c];
        if (st->nsamp)
            fprintf(f, "  %-20s %-6s %-8s %14.7g %14.7g\n", ch->name, ch->unit[0] ? ch->unit : "-",
                    acq_quantity_name(ch->quantity), in_unit(ch, st->min[c]),
                    in_unit(ch, st->max[c]));
        else
            fprintf(f, "  %-20s %-6s %-8s %14s %14s\n", ch->name, ch->unit[0] ? ch->unit : "-",
                    acq_quantity_name(ch->quantity), "-", "-");
    }
    if (st->key_started || st->nedges || st->key_rc) {
        fprintf(f, "keyphasor   rising through %.6g V (hysteresis %.6g V)\n", st->key_threshold,
                st->key_hysteresis);
        fprintf(f, "  edges        %lld", st->nedges);
        if (st->nedges)
            fprintf(f, " (first at %.6f s, last at %.6f s)", st->t_edge_first, st->t_edge_last);
        fprintf(f, "\n  revolutions  %lld (complete, between consecutive marks of the smoothed "
                "angle)\n", st->nperiods);
        if (st->nperiods)
            fprintf(f, "  speed        %.6g to %.6g rad/s (%.6g to %.6g rpm), from the periods\n",
                    2 * M_PI / st->period_max, 2 * M_PI / st->period_min,
                    2 * M_PI / st->period_max * RPM_PER_RAD_S,
                    2 * M_PI / st->period_min * RPM_PER_RAD_S);
        else if (st->nedges == 0 && !st->key_rc)
            fprintf(f, "  note         the key never rose through its threshold: no revolution "
                    "to count\n");
        key_faults_print(f, "  ", kf);
        if (st->key_rc)
            fprintf(f, "  ERROR        %s\n", st->key_diag.what);
    }
    if (speed_chan >= 0 && st->nsamp) {
        const acq_channel *ch = &in->chan[speed_chan];
        fprintf(f, "speed       channel '%s': %.6g to %.6g rad/s (%.6g to %.6g rpm)\n", ch->name,
                st->min[speed_chan], st->max[speed_chan], st->min[speed_chan] * RPM_PER_RAD_S,
                st->max[speed_chan] * RPM_PER_RAD_S);
    }
    if (in->nmeta) {
        fprintf(f, "metadata    %zu\n", in->nmeta);
        for (size_t i = 0; i < in->nmeta; i++)
            fprintf(f, "  %-20s %s\n", in->meta[i].key, in->meta[i].value);
    }
}

static json_t *diag_json(const amb_diag *d)
{
    json_t *o = json_pack("{s:s, s:s}", "file", d->file, "what", d->what);
    if (o && d->block >= 0)
        json_object_set_new(o, "block", json_integer(d->block));
    else if (o && d->line > 0) {
        json_object_set_new(o, "line", json_integer(d->line));
        json_object_set_new(o, "col", json_integer(d->col));
    }
    return o;
}

static json_t *info_json(const char *log, const acq_info *in, const acq_logstat *st,
                         const key_faults *kf, int key_chan, int speed_chan,
                         const amb_diag *err)
{
    json_t *o = json_object(), *chans = json_array(), *meta = json_object();
    if (!o || !chans || !meta) {
        json_decref(o);
        json_decref(chans);
        json_decref(meta);
        return NULL;
    }
    json_object_set_new(o, "log", json_string(log));
    json_object_set_new(o, "format", json_string(in->format));
    json_object_set_new(o, "complete", json_boolean(err == NULL));
    json_object_set_new(o, "read_as", in->assumed ? json_string(in->assumed) : json_null());
    json_object_set_new(o, "samples", json_integer(st->nsamp));
    json_object_set_new(o, "fs_Hz", json_real(in->fs_hz));
    json_object_set_new(o, "duration_s", json_real((double)st->nsamp / in->fs_hz));
    json_object_set_new(o, "t_first_s", json_real(st->t_first));
    json_object_set_new(o, "t_last_s", json_real(st->t_last));
    json_object_set_new(o, "gaps", json_integer(st->gaps));
    for (size_t c = 0; c < in->nchan; c++) {
        const acq_channel *ch = &in->chan[c];
        json_t *j = st->nsamp ? json_pack("{s:s, s:s, s:s, s:f, s:f, s:f, s:f}", "name", ch->name,
                              "unit", ch->unit, "quantity", acq_quantity_name(ch->quantity),
                              "min", in_unit(ch, st->min[c]), "max", in_unit(ch, st->max[c]),
                              "min_si", st->min[c], "max_si", st->max[c])
                              : json_pack("{s:s, s:s, s:s}", "name", ch->name, "unit", ch->unit,
                                          "quantity", acq_quantity_name(ch->quantity));
        json_array_append_new(chans, j);
    }
    json_object_set_new(o, "channels", chans);
    if (key_chan >= 0) {
        json_t *k = json_pack("{s:s, s:I, s:I}", "channel", in->chan[key_chan].name,
                              "edges", (json_int_t)st->nedges, "revolutions",
                              (json_int_t)st->nperiods);
        if (st->key_started) {
            json_object_set_new(k, "threshold_V", json_real(st->key_threshold));
            json_object_set_new(k, "hysteresis_V", json_real(st->key_hysteresis));
        }
        if (st->nedges) {
            json_object_set_new(k, "t_first_edge_s", json_real(st->t_edge_first));
            json_object_set_new(k, "t_last_edge_s", json_real(st->t_edge_last));
        }
        if (st->nperiods) {
            json_object_set_new(k, "speed_min_rad_per_s", json_real(2 * M_PI / st->period_max));
            json_object_set_new(k, "speed_max_rad_per_s", json_real(2 * M_PI / st->period_min));
        }
        json_t *jf = key_faults_json(kf);
        json_object_set_new(k, "faults", jf ? jf : json_null());
        if (st->key_rc)
            json_object_set_new(k, "error", json_string(st->key_diag.what));
        json_object_set_new(o, "key", k);
    } else {
        json_object_set_new(o, "key", json_null());
    }
    if (speed_chan >= 0 && st->nsamp)
        json_object_set_new(o, "speed", json_pack("{s:s, s:f, s:f}", "channel",
                            in->chan[speed_chan].name, "min_rad_per_s", st->min[speed_chan],
                            "max_rad_per_s", st->max[speed_chan]));
    else
        json_object_set_new(o, "speed", json_null());
    for (size_t i = 0; i < in->nmeta; i++)
        json_object_set_new(meta, in->meta[i].key, json_string(in->meta[i].value));
    json_object_set_new(o, "metadata", meta);
    if (err)
        json_object_set_new(o, "error", diag_json(err));
    return o;
}

int cmd_info(int argc, char **argv, const amb_env *env)
{
    static const struct option opts[] = {
        { "json", no_argument, NULL, 'j' },
        { "key", required_argument, NULL, 'k' },
        { "threshold", required_argument, NULL, 't' },
        { "max-speed", required_argument, NULL, 'm' },
        { NULL, 0, NULL, 0 },
    };
    info_opts o = { NULL, NAN, 3000.0, 0 };
    char err[200];
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        switch (c) {
        case 'j': o.json = 1; break;
        case 'k': o.key = optarg; break;
        case 't':
            if (qty_read(optarg, "", QTY_BARE, &o.threshold, err, sizeof err) != 0)
                return amb_env_usage(env, "info", "--threshold: %s", err);
            break;
        case 'm':
            if (qty_read(optarg, "rad/s", QTY_BARE, &o.max_speed, err, sizeof err) != 0 || !(o.max_speed > 0))
                return amb_env_usage(env, "info", "--max-speed: %s", err[0] ? err : "expected > 0");
            break;
        default:
            if (optopt == 'k' || optopt == 't' || optopt == 'm')
                return amb_env_usage(env, "info", "option '%s' needs a value", argv[optind - 1]);
            return amb_env_usage(env, "info", "unknown option '%s'", argv[optind - 1]);
        }
    }
    const char *rigp, *log;
    if (cli_logargs_split(argc - optind, argv + optind, &rigp, &log, err, sizeof err) != 0)
        return amb_env_usage(env, "info", "%s", err);

    int status = EXIT_DONE, rc, speed_chan = -1;
    amb_diag d;
    rig *r = NULL;
    acq_source *s = NULL;
    acq_logstat *st = NULL;
    glitches_scan *gs = NULL;
    glitches gl = { 0 };
    acq_block b;
    acq_block_init(&b);
    if (rigp && (rc = rig_load(rigp, &r, &d)) != AMB_OK) {
        status = amb_env_fail(env, rc, &d);
        goto done;
    }
    int unplaced = 0;   /* roles of the rig the log lacks: a channels: block is suggested */
    if ((rc = r ? rig_open_log(r, log, &s, &unplaced, &d) : acq_source_open(log, &s, &d)) != AMB_OK) {
        status = amb_env_fail(env, rc, &d);
        goto done;
    }
    const acq_info *in = acq_source_info(s);
    acq_logstat_opts lo = { 0 };
    /* the key fit beside the reader when there is a second processor (AMBKIT_THREADS=1:
     * not); the same output either way (tests/cli/info_threads.sh) */
    lo.key_thread = workers_count(workers_parse(getenv("AMBKIT_THREADS")), 2) > 1;
    if ((rc = choose_channels(unplaced ? NULL : r, in, &o, log, &lo, &speed_chan, &d)) != AMB_OK) {
        status = amb_env_fail(env, rc, &d);
        goto done;
    }
    if ((rc = acq_logstat_create(in, &lo, &st)) != AMB_OK) {
        if (rc == AMB_EINPUT)
            acq_diag_put(&d, rigp ? rigp : log, 0, 0, -1, "keyphasor threshold %g V, "
                         "hysteresis %g V; expected finite values, hysteresis >= 0",
                         lo.key.threshold, lo.key.hysteresis);
        status = amb_env_fail(env, rc, rc == AMB_EINPUT ? &d : NULL);
        goto done;
    }
    int rrc;
    if ((rc = glitches_scan_create(in, &gs)) != AMB_OK) {
        status = amb_env_fail(env, rc, NULL);
        goto done;
    }
    while ((rrc = acq_source_next(s, &b, &d)) == AMB_OK)
        if ((rc = acq_logstat_add(st, &b)) != AMB_OK ||
            (gs && (rc = glitches_scan_add(gs, &b)) != AMB_OK)) {
            status = amb_env_fail(env, rc, NULL);
            goto done;
        }
    if ((rc = acq_logstat_finish(st)) != AMB_OK ||
        (gs && (rc = glitches_scan_finish(gs, in, &gl)) != AMB_OK)) {
        status = amb_env_fail(env, rc, NULL);
        goto done;
    }
    key_faults kf;
    memset(&kf, 0, sizeof kf);
    if (st->key_started && key_faults_from(&kf, &st->angle, st->faults, st->nfaults) != AMB_OK) {
        status = amb_env_fail(env, AMB_ENOMEM, NULL);
        goto done;
    }
    if (in->time_chan >= 0 && st->nsamp) {   /* the time column says exactly */
        st->t_first = st->min[in->time_chan];
        st->t_last = st->max[in->time_chan];
    }
    if (st->key_rc)
        snprintf(st->key_diag.file, sizeof st->key_diag.file, "%s", log);
    int complete = rrc == AMB_EOF;
    if (o.json) {
        json_t *j = info_json(log, in, st, &kf, lo.key_chan, speed_chan, complete ? NULL : &d);
        if (j)
            json_object_set_new(j, "glitches", gs ? glitches_json(&gl) : json_null());
        if (!j || json_dumpf(j, env->out, JSON_INDENT(2) | JSON_REAL_PRECISION(10)) != 0) {
            fprintf(env->err, "%s: info: cannot write the JSON document\n", env->argv0);
            status = EXIT_INTERNAL;
        } else {
            fputc('\n', env->out);
        }
        json_decref(j);
    } else {
        print_table(env->out, log, in, st, &kf, speed_chan, complete);
        if (gs)
            glitches_print(env->out, "", &gl);
    }
    if (unplaced)
        rig_channels_suggest(r, in, o.json ? env->err : env->out);
    if (!complete)
        status = amb_env_fail(env, rrc, &d);
    else if (st->key_rc)
        status = amb_env_fail(env, st->key_rc, &st->key_diag);
    key_faults_release(&kf);
done:
    glitches_release(&gl);
    glitches_scan_free(gs);
    acq_logstat_free(st);
    acq_block_release(&b);
    acq_source_close(s);
    rig_free(r);
    return status;
}
