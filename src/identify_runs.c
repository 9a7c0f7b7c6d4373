/* identify_runs.c - read one run-up log into 1X vectors with its controller settings
 * (identify_cli.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "acq_source.h"
#include "identify_cli.h"
#include "synvec_pipe.h"
#include "rig_channels.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void identify_log_release(identify_log *lg)
{
    free(lg->speed);
    free(lg->t);
    free(lg->X);
    lg->speed = lg->t = NULL;
    lg->X = NULL;
    key_faults_release(&lg->kf);
}


/* apply s over the run's pid where s gives a value; mark where it came from */
static void apply(identify_log *lg, const identify_settings *s, const char *from)
{
    for (int a = 0; a < 2; a++) {
        const double v[4] = { s->kp[a], s->kint[a], s->kd[a], s->fb[a] };
        double *dst[4] = { &lg->run.pid[a].kp, &lg->run.pid[a].kint, &lg->run.pid[a].kd,
                           &lg->run.pid[a].fb };
        for (int f = 0; f < 4; f++)
            if (!isnan(v[f])) {
                *dst[f] = v[f];
                snprintf(lg->pid_from[a][f], sizeof lg->pid_from[a][f], "%s", from);
            }
    }
}

int identify_log_read(const identify_opts *o, size_t i, const rig *r, identify_log *lg,
                      amb_diag *diag)
{
    const char *path = o->run_paths[i];
    acq_source *src = NULL;
    synvec_pipe *pipe = NULL;
    synvec_list l;
    acq_block b;
    int rc;
    double t0 = now_s();
    cli_progress_note(o->progress, "identify: reading run %zu of %zu, %s", i + 1, o->nrun, path);
    memset(lg, 0, sizeof *lg);
    memset(&l, 0, sizeof l);
    acq_block_init(&b);
    snprintf(lg->name, sizeof lg->name, "%s", path);
    lg->run.name = lg->name;

    /* settings: the rig's PID (not kp), then the log's metadata, then --settings */
    if (r->rotor.namb == 0) {
        amb_diag_init(diag, o->rig_path);
        rc = amb_diag_set(diag, 0, 0, "the rig has no magnetic bearing; expected an 'ambs' "
                          "list");
        goto done;
    }
    for (int a = 0; a < 2; a++) {
        lg->run.pid[a] = r->rotor.amb[0].pid[a];
        lg->run.pid[a].kp = NAN;
        for (int f = 1; f < 4; f++)
            snprintf(lg->pid_from[a][f], sizeof lg->pid_from[a][f], "rig");
    }
    if ((rc = rig_open_log(r, path, &src, NULL, diag)) != AMB_OK)
        goto done;
    const acq_info *info = acq_source_info(src);
    lg->fs_hz = info->fs_hz;
    identify_settings s;
    identify_settings_clear(&s);
    for (size_t m = 0; m < info->nmeta; m++) {
        char err[200];
        if (identify_settings_put(&s, info->meta[m].key, info->meta[m].value, err,
                                  sizeof err) < 0) {
            amb_diag_init(diag, path);
            rc = amb_diag_set(diag, 0, 0, "metadata %s", err);
            goto done;
        }
    }
    apply(lg, &s, "log");
    for (size_t k = 0; k < o->nset; k++)
        if (o->set_run[k] < 0 || (size_t)o->set_run[k] == i)
            apply(lg, &o->set[k], "--settings");
    for (int a = 0; a < 2; a++)
        if (isnan(lg->run.pid[a].kp)) {
            amb_diag_init(diag, path);
            rc = amb_diag_set(diag, 0, 0, "no proportional gain for axis %s; expected "
                              "'# kp_%s: <A/m>' in the log's metadata or --settings %zu:kp_%s=...",
                              a ? "s" : "r", a ? "s" : "r", i + 1, a ? "s" : "r");
            goto done;
        }

    synvec_pipe_params pp;
    memset(&pp, 0, sizeof pp);
    pp.sv.nrev = o->revs;
    pp.sv.norder = 1;
    pp.sv.npts = 16;
    pp.no_despike = o->no_despike;           /* glitch samples: docs/signals.md */
    pp.despike_sigma = o->despike_sigma;
    if ((rc = synvec_pipe_create(&pp, &r->map, info, &pipe, diag)) != AMB_OK) {
        if (!diag->file[0])
            snprintf(diag->file, sizeof diag->file, "%s", path);
        goto done;
    }
    if ((rc = synvec_pipe_list_init(pipe, &l)) != AMB_OK)
        goto done;
    while ((rc = acq_source_next(src, &b, diag)) == AMB_OK)
        if ((rc = synvec_pipe_feed(pipe, &b, &l, diag)) != AMB_OK)
            break;
    if (rc == AMB_EOF)
        rc = synvec_pipe_finish(pipe, &l, diag);
    if (rc != AMB_OK) {
        if (!diag->file[0])
            snprintf(diag->file, sizeof diag->file, "%s", path);
        goto done;
    }
    synvec_pipe_stats st;
    synvec_pipe_stats_get(pipe, &st);
    lg->nsamp = st.nsamp;
    if ((rc = key_faults_from_pipe(&lg->kf, pipe)) != AMB_OK)
        goto done;

    size_t ns = r->map.nstation, nc = 2 * ns;
    if (l.nchan != nc) {
        rc = AMB_EINTERNAL;
        goto done;
    }
    lg->speed = malloc((l.n ? l.n : 1) * sizeof *lg->speed);
    lg->t = malloc((l.n ? l.n : 1) * sizeof *lg->t);
    lg->X = malloc((l.n ? l.n : 1) * nc * sizeof *lg->X);
    if (!lg->speed || !lg->t || !lg->X) {
        rc = AMB_ENOMEM;
        goto done;
    }
    size_t n = 0;
    for (size_t k = 0; k < l.n; k++) {
        const synvec_rev *v = &l.rev[k];
        int ok = isfinite(v->speed);
        for (size_t c = 0; c < nc; c++)
            ok &= isfinite(creal(synvec_get(v, c, 1))) && isfinite(cimag(synvec_get(v, c, 1)));
        if (!ok)
            continue;
        lg->speed[n] = v->speed;
        lg->t[n] = v->t;
        for (size_t c = 0; c < nc; c++)
            lg->X[n * nc + c] = synvec_get(v, c, 1);
        n++;
    }
    if (n < 8) {
        amb_diag_init(diag, path);
        rc = amb_diag_set(diag, 0, 0, "only %zu complete revolutions; expected a run-up of "
                          "hundreds of revolutions", n);
        goto done;
    }
    /* the per-revolution vectors of a run-up carry a leak of the negative-frequency half
     * (ident_run.h); taken out here, before either method sees them */
    ident_run_deleak(lg->speed, lg->t, lg->X, n, nc, IDENT_RUN_DELEAK_HALF);
    lg->no_key = l.zero_arbitrary;
    lg->run.unbalance_group = l.zero_arbitrary ? (int)i + 1 : 0;
    lg->run.n = n;
    lg->run.speed = lg->speed;
    lg->run.t = lg->t;
    lg->run.X = lg->X;
    rc = AMB_OK;
done:
    synvec_list_release(&l);
    acq_block_release(&b);
    synvec_pipe_free(pipe);
    acq_source_close(src);
    lg->read_s = now_s() - t0;
    if (rc != AMB_OK)
        identify_log_release(lg);
    else if (i + 1 == o->nrun)
        cli_progress_note(o->progress, "identify: %zu runs read; fitting ki and ks", o->nrun);
    return rc;
}
