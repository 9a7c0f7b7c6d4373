/* sig_cli.c - shared pieces of the signal commands. */
#include "sig_cli.h"
#include "rig_channels.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int sig_run_log(const char *rigp, const char *logp, const synvec_pipe_params *pp,
                sig_run *r, amb_diag *d)
{
    memset(r, 0, sizeof *r);
    int rc;
    acq_source *s = NULL;
    synvec_pipe *p = NULL;
    acq_block b;
    acq_block_init(&b);
    if ((rc = rig_load(rigp, &r->rig, d)) != AMB_OK)
        goto done;
    if ((rc = rig_open_log(r->rig, logp, &s, NULL, d)) != AMB_OK)
        goto done;
    const acq_info *in = acq_source_info(s);
    r->fs_hz = in->fs_hz;
    snprintf(r->format, sizeof r->format, "%s", in->format ? in->format : "?");
    amb_diag_init(d, logp);
    if ((rc = synvec_pipe_create(pp, &r->rig->map, in, &p, d)) != AMB_OK) {
        if (!d->file[0])
            snprintf(d->file, sizeof d->file, "%s", logp);
        goto done;
    }
    if ((rc = synvec_pipe_list_init(p, &r->l)) != AMB_OK)
        goto done;
    rc = AMB_ENOMEM;
    if (!(r->qty = calloc(r->l.nchan, sizeof *r->qty)))
        goto done;
    for (size_t c = 0; c < r->l.nchan; c++)
        r->qty[c] = synvec_pipe_quantity(p, c);
    const acq_map *m = &r->rig->map;
    r->have_key = m->keychan[0] && !pp->no_key;
    if (r->have_key)
        snprintf(r->angle, sizeof r->angle, "keyphasor '%s' rising through %g V: 0 deg at "
                 "the key mark", m->keychan, m->key_threshold);
    else
        snprintf(r->angle, sizeof r->angle, "integrated speed channel '%s' (no keyphasor): "
                 "the phase zero is ARBITRARY", m->speedchan);
    while ((rc = acq_source_next(s, &b, d)) == AMB_OK) {
        r->nsamp += (long long)b.nsamp;
        if ((rc = synvec_pipe_feed(p, &b, &r->l, d)) != AMB_OK)
            break;
    }
    if (rc == AMB_EOF)
        rc = synvec_pipe_finish(p, &r->l, d);
    if (rc != AMB_OK && !d->file[0])
        snprintf(d->file, sizeof d->file, "%s", logp);
    synvec_pipe_stats_get(p, &r->st);
    if (key_faults_from_pipe(&r->kf, p) != AMB_OK && rc == AMB_OK)
        rc = AMB_ENOMEM;
    if (glitches_from_pipe(&r->gl, p, &r->l, pp->despike_sigma) != AMB_OK && rc == AMB_OK)
        rc = AMB_ENOMEM;
done:
    synvec_pipe_free(p);
    acq_block_release(&b);
    acq_source_close(s);
    return rc;
}

void sig_run_release(sig_run *r)
{
    rig_free(r->rig);
    synvec_list_release(&r->l);
    key_faults_release(&r->kf);
    glitches_release(&r->gl);
    free(r->qty);
    memset(r, 0, sizeof *r);
}

int sig_parse_despike(const char *arg, synvec_pipe_params *pp, char *err, size_t errlen)
{
    char *end;
    double v = strtod(arg, &end);
    if (strcmp(arg, "on") == 0) {
        pp->no_despike = 0;
        pp->despike_sigma = 0;
    } else if (strcmp(arg, "off") == 0) {
        pp->no_despike = 1;
    } else if (end != arg && *end == 0 && v >= 3 && v <= 1e6) {
        pp->no_despike = 0;
        pp->despike_sigma = v;
    } else {
        snprintf(err, errlen, "'%s': expected on, off or a threshold in robust sigmas >= 3",
                 arg);
        return -1;
    }
    return 0;
}

const char *sig_unit(acq_quantity q, double *factor)
{
    *factor = 1.0;
    switch (q) {
    case ACQ_Q_LENGTH: *factor = 1e6; return "um";
    case ACQ_Q_VOLTAGE: return "V";
    case ACQ_Q_CURRENT: return "A";
    case ACQ_Q_SPEED: return "rad/s";
    case ACQ_Q_TIME: return "s";
    default: return "(unit)";
    }
}

int sig_split_list(const char *s, char **buf, const char ***items, size_t *n, char *err,
                   size_t errlen)
{
    *buf = NULL;
    *items = NULL;
    *n = 0;
    size_t len = strlen(s), cnt = 1;
    for (size_t i = 0; i < len; i++)
        cnt += s[i] == ',';
    char *b = malloc(len + 1);
    const char **it = calloc(cnt, sizeof *it);
    if (!b || !it) {
        free(b);
        free(it);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    memcpy(b, s, len + 1);
    size_t k = 0;
    char *p = b;
    for (;;) {
        char *c = strchr(p, ',');
        if (c)
            *c = 0;
        if (!*p) {
            snprintf(err, errlen, "'%s': empty item in the list; expected a,b,...", s);
            free(b);
            free(it);
            return -1;
        }
        it[k++] = p;
        if (!c)
            break;
        p = c + 1;
    }
    *buf = b;
    *items = it;
    *n = k;
    return 0;
}

int sig_parse_orders(const char *s, size_t *orders, size_t *n, size_t cap, size_t max,
                     char *err, size_t errlen)
{
    char *buf;
    const char **it;
    size_t k;
    if (sig_split_list(s, &buf, &it, &k, err, errlen) != 0)
        return -1;
    int rc = 0;
    *n = 0;
    for (size_t i = 0; i < k && rc == 0; i++) {
        char *end;
        errno = 0;
        long v = strtol(it[i], &end, 10);
        if (*end == 'X' || *end == 'x')
            end++;
        if (end == it[i] || *end || errno || v < 1 || (size_t)v > max) {
            snprintf(err, errlen, "'%s': expected orders 1..%zu, e.g. 1,2", it[i], max);
            rc = -1;
            break;
        }
        for (size_t j = 0; j < *n; j++)
            if (orders[j] == (size_t)v) {
                snprintf(err, errlen, "order %ld given twice", v);
                rc = -1;
            }
        if (rc == 0 && *n == cap) {
            snprintf(err, errlen, "at most %zu orders", cap);
            rc = -1;
        }
        if (rc == 0)
            orders[(*n)++] = (size_t)v;
    }
    free(buf);
    free(it);
    return rc;
}

int sig_out_open(sig_out *o, const char *path, int force, amb_diag *d)
{
    memset(o, 0, sizeof *o);
    amb_diag_init(d, path);
    struct stat st;
    if (!force && stat(path, &st) == 0)
        return amb_diag_set(d, 0, 0, "file exists; expected a new file name, or --force to "
                            "replace it");
    if (strlen(path) >= sizeof o->path)
        return amb_diag_set(d, 0, 0, "file name too long");
    snprintf(o->path, sizeof o->path, "%s", path);
    snprintf(o->tmp, sizeof o->tmp, "%s.part", path);
    if (!(o->f = fopen(o->tmp, "w"))) {
        amb_diag_set(d, 0, 0, "cannot create %s: %s", o->tmp, strerror(errno));
        return AMB_EIO;
    }
    return AMB_OK;
}

int sig_out_close(sig_out *o, int ok, amb_diag *d)
{
    if (!o->f)
        return AMB_OK;
    int bad = fflush(o->f) != 0 || ferror(o->f);
    if (!bad)
        bad = fsync(fileno(o->f)) != 0;
    int e = errno;
    bad |= fclose(o->f) != 0;
    o->f = NULL;
    if (!ok || bad) {
        remove(o->tmp);
        if (ok) {
            amb_diag_init(d, o->path);
            amb_diag_set(d, 0, 0, "cannot write: %s", strerror(e ? e : EIO));
            return AMB_EIO;
        }
        return AMB_OK;
    }
    if (rename(o->tmp, o->path) != 0) {
        amb_diag_init(d, o->path);
        amb_diag_set(d, 0, 0, "cannot rename %s into place: %s", o->tmp, strerror(errno));
        remove(o->tmp);
        return AMB_EIO;
    }
    return AMB_OK;
}

int sig_json_print(FILE *f, json_t *j)
{
    if (!j || json_dumpf(j, f, JSON_INDENT(2) | JSON_REAL_PRECISION(10)) != 0)
        return -1;
    fputc('\n', f);
    return 0;
}
