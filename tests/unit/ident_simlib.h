/* ident_simlib.h - run-ups of the thesis rig (bath_fixture.h: the real 14-element rotor,
 * its disks, the outboard sensors) made by the project's simulator (simulate.h, what
 * `ambkit simulate` runs) with known ki, ks per axis, kp per run, unbalance and noise,
 * then through the signal chain (synvec_pipe.h: keyphasor, angle, 1X per revolution)
 * into an ident_problem. Included by the identification tests. Nothing is written to
 * disk. */
#ifndef IDENT_SIMLIB_H
#define IDENT_SIMLIB_H

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bath_fixture.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "ident_run.h"
#include "sim_gravity.h"
#include "simulate.h"
#include "synvec_pipe.h"

typedef struct simset {
    double ki[2], ks[2];        /* N/A, N/m per axis r, s (both bearings) */
    size_t nrun;
    double kp[4][2];            /* A/m per run, axis */
    rotor_unbalance unb[3];
    size_t nunb;
    double noise;               /* m rms per logged displacement */
    double w0, w1, duration;    /* run-up: rad/s, rad/s, s */
    double fs;                  /* Hz */
    int nonlinear;
    unsigned long long seed;
    double speed_step;          /* rad/s between the simulator's discretisation speeds */
    double wmax;                /* rad/s, free-free modes the simulator keeps (0: 5e4, its
                                   linear default, and the identification's) */
    int step_key;               /* 1: the simulator's step key (SIM_KEY_STEP: a probe over
                                   a notch as the A/D sees it); 0: its ideal key */
    double theta0;              /* rad, added to every run's start angle (key phase) */
} simset;

typedef struct simdata {
    bath_fixture f;
    size_t station_node[2], plane_node[3];
    const char *station_name[2];
    ident_run run[4];
    double *speed[4], *t[4];
    double complex *X[4];
    ident_problem pb;
    double sim_s;               /* wall time of the simulation */
} simdata;

static void simdata_release(simdata *s)
{
    for (int j = 0; j < 4; j++) {
        free(s->speed[j]);
        free(s->t[j]);
        free(s->X[j]);
    }
}

/* Simulate every run of set and extract its 1X vectors. Returns 0 on success. */
static int simdata_make(const simset *set, simdata *s)
{
    memset(s, 0, sizeof *s);
    bath_fixture_init(&s->f, BATH_OUTBOARD);
    for (int b = 0; b < 2; b++)
        for (int a = 0; a < 2; a++) {
            s->f.amb[b].ki[a] = set->ki[a];
            s->f.amb[b].ks[a] = set->ks[a];
        }
    fe_model *m = NULL;
    fe_damping *dm = NULL;
    if (fe_model_create(&s->f.d, &m, NULL) != AMB_OK ||
        fe_damping_create(m, &s->f.d.damping, 0, &dm, NULL) != AMB_OK)
        return -1;
    s->station_node[0] = 3;
    s->station_node[1] = 11;
    s->station_name[0] = "A";
    s->station_name[1] = "B";
    s->plane_node[0] = 1;     /* disks 1, 2, 3 at nodes 2, 8, 14 (1-based) */
    s->plane_node[1] = 7;
    s->plane_node[2] = 13;

    /* the log's channels as simulate delivers them, and the rig's map */
    static acq_channel ch[7] = {
        { "t", "s", ACQ_Q_TIME, 1 }, { "xA", "m", ACQ_Q_LENGTH, 1 },
        { "yA", "m", ACQ_Q_LENGTH, 1 }, { "xB", "m", ACQ_Q_LENGTH, 1 },
        { "yB", "m", ACQ_Q_LENGTH, 1 }, { "speed", "rad/s", ACQ_Q_SPEED, 1 },
        { "key", "V", ACQ_Q_VOLTAGE, 1 } };
    acq_info info;
    memset(&info, 0, sizeof info);
    info.nchan = 7;
    info.chan = ch;
    info.time_chan = 0;
    info.fs_hz = set->fs;
    info.nsamp_hint = -1;
    info.format = "sim";
    acq_station st[2];
    memset(st, 0, sizeof st);
    for (int k = 0; k < 2; k++) {
        snprintf(st[k].name, sizeof st[k].name, "%s", k ? "B" : "A");
        st[k].node = s->station_node[k];
        snprintf(st[k].xchan, sizeof st[k].xchan, "x%s", k ? "B" : "A");
        snprintf(st[k].ychan, sizeof st[k].ychan, "y%s", k ? "B" : "A");
    }
    acq_map map;
    memset(&map, 0, sizeof map);
    map.nstation = 2;
    map.station = st;
    snprintf(map.keychan, sizeof map.keychan, "key");
    map.key_threshold = 2.5;
    map.key_hysteresis = 0.5;
    snprintf(map.speedchan, sizeof map.speedchan, "speed");
    map.axis_angle = M_PI / 4;

    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int bad = 0;
    for (size_t j = 0; j < set->nrun && !bad; j++) {
        amb_axis ax[4];
        amb_model_axes(&s->f.d, ax);
        rotor_pid pid[2];
        for (int a = 0; a < 2; a++) {
            pid[a] = s->f.amb[0].pid[a];
            pid[a].kp = set->kp[j][a];
        }
        for (int b = 0; b < 2; b++)
            for (int a = 0; a < 2; a++)
                ax[2 * b + a].pid = pid[a];
        simulate_opts o;
        memset(&o, 0, sizeof o);
        o.fs_hz = set->fs;
        o.duration = set->duration;
        o.w0 = set->w0;
        o.w1 = set->w1;
        o.theta0 = 0.3 * (double)j + set->theta0;
        o.unb = set->unb;
        o.nunb = set->nunb;
        o.ax = ax;
        o.noise = set->noise;
        o.seed = set->seed + 17 * j;
        o.nonlinear = set->nonlinear;
        o.speed_step = set->speed_step;
        o.wmax = set->wmax > 0 ? set->wmax : 5e4;
        /* the ideal key unless a set asks for the step key: these sets test the
         * identification to the noise limit (residual within 1.1 x noise, ks to its
         * interval); with the sampled step key and the smoothed angle the residual is
         * 1.08-1.26 x noise and ks is biased ~1.4 % at 2.5 kHz (the angle's slowly
         * varying error, 0.05 sample rms) with a least-squares key fit; the censored
         * key fit (acq_keycens.h) brings the coverage set (5 kHz, 1.5 um) to 1.03, but
         * at 2.5 kHz its marks still wander by 0.01-0.03 sample, more than 0.1 um of
         * sensor noise explains */
        o.key_model = set->step_key ? SIM_KEY_STEP : SIM_KEY_IDEAL;
        /* recorded as the rig records otherwise: the rotor's weight (horizontal, the
         * integral action holds the sensors on zero mean) and 20 um rms probe offsets
         * drawn from the seed; 1X ignores both (docs/simulate.md) */
        o.gravity[1] = -SIM_GRAVITY_G0;
        o.rec.offset_rms = 20e-6;
        simulate *sim = NULL;
        synvec_pipe *pipe = NULL;
        synvec_list l;
        memset(&l, 0, sizeof l);
        acq_block b;
        acq_block_init(&b);
        synvec_pipe_params pp;
        memset(&pp, 0, sizeof pp);
        pp.sv.nrev = 1;
        pp.sv.norder = 1;
        pp.sv.npts = 16;
        if (simulate_create(m, dm, &o, &sim, NULL) != AMB_OK ||
            synvec_pipe_create(&pp, &map, &info, &pipe, NULL) != AMB_OK ||
            synvec_pipe_list_init(pipe, &l) != AMB_OK) {
            bad = 1;
        } else {
            int rc;
            while ((rc = simulate_next(sim, 4096, &b)) == AMB_OK)
                if (synvec_pipe_feed(pipe, &b, &l, NULL) != AMB_OK) {
                    bad = 1;
                    break;
                }
            if (!bad && (rc != AMB_EOF || synvec_pipe_finish(pipe, &l, NULL) != AMB_OK))
                bad = 1;
        }
        if (!bad) {
            s->speed[j] = malloc(l.n * sizeof *s->speed[j]);
            s->t[j] = malloc(l.n * sizeof *s->t[j]);
            s->X[j] = malloc(l.n * 4 * sizeof *s->X[j]);
            size_t n = 0;
            for (size_t i = 0; i < l.n; i++) {
                int ok = 1;
                for (int c = 0; c < 4; c++)
                    ok &= isfinite(creal(synvec_get(&l.rev[i], (size_t)c, 1)));
                if (!ok)
                    continue;
                s->speed[j][n] = l.rev[i].speed;
                s->t[j][n] = l.rev[i].t;
                for (int c = 0; c < 4; c++)
                    s->X[j][n * 4 + c] = synvec_get(&l.rev[i], (size_t)c, 1);
                n++;
            }
            ident_run *r = &s->run[j];
            r->name = "sim";
            r->pid[0] = pid[0];
            r->pid[1] = pid[1];
            r->n = n;
            r->speed = s->speed[j];
            r->t = s->t[j];
            r->X = s->X[j];
            r->unbalance_group = 0;
        }
        synvec_list_release(&l);
        acq_block_release(&b);
        synvec_pipe_free(pipe);
        simulate_free(sim);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    s->sim_s = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    fe_damping_free(dm);
    fe_model_free(m);
    if (bad)
        return -1;
    /* the identification starts from the design values, not the truth */
    for (int b = 0; b < 2; b++)
        for (int a = 0; a < 2; a++) {
            s->f.amb[b].ki[a] = 97.95;
            s->f.amb[b].ks[a] = 0.306e6;
        }
    s->pb = (ident_problem){ &s->f.d, 2, s->station_node, s->station_name, 3, s->plane_node,
                             set->nrun, s->run };
    return 0;
}

#endif
