/* acq_chmap.c - a rig's channel roles resolved against a log, and the source that gives
 * the log's channels the rig's names and units. */
#include "acq_chmap.h"

#include <fnmatch.h>
#include <stdio.h>
#include <string.h>

#include "acq_writer.h"

void acq_chmap_release(acq_chmap *m)
{
    amb_free(m->role);
    m->role = NULL;
    m->n = 0;
}

acq_chmap_role *acq_chmap_find(const acq_chmap *m, const char *role)
{
    for (size_t i = 0; i < m->n; i++)
        if (strcmp(m->role[i].role, role) == 0)
            return &m->role[i];
    return NULL;
}

static int quantity_fits(acq_role_kind k, acq_quantity q)
{
    switch (k) {
    case ACQ_ROLE_SENSOR: return q == ACQ_Q_LENGTH || q == ACQ_Q_VOLTAGE || q == ACQ_Q_NONE;
    case ACQ_ROLE_KEY: return q == ACQ_Q_VOLTAGE || q == ACQ_Q_NONE;
    default: return q == ACQ_Q_SPEED || q == ACQ_Q_NONE;
    }
}

int acq_chmap_unit_fits(acq_role_kind k, const char *unit)
{
    acq_quantity q;
    double f;
    return acq_channel_unit(unit, &q, &f) == AMB_OK && quantity_fits(k, q);
}

const char *acq_chmap_kind_units(acq_role_kind k)
{
    switch (k) {
    case ACQ_ROLE_SENSOR: return "a length (m, mm, um, mil, in) or a voltage (V, mV)";
    case ACQ_ROLE_KEY: return "a voltage (V, mV)";
    default: return "a speed (rad/s, rpm, Hz, kHz)";
    }
}

static int is_glob(const char *p)
{
    return strpbrk(p, "*?[") != NULL;
}

int acq_chmap_match(const acq_chmap_role *r, const acq_info *info, const int *taken,
                    int *first, int *second)
{
    *first = *second = -1;
    for (size_t i = 0; i < info->nchan; i++)
        if (strcmp(info->chan[i].name, r->pattern) == 0)
            return *first = (int)i;   /* an exact name wins over a pattern */
    if (!is_glob(r->pattern))
        return -1;
    for (size_t i = 0; i < info->nchan; i++) {
        if ((int)i == info->time_chan || (taken && taken[i] >= 0)
            || fnmatch(r->pattern, info->chan[i].name, 0) != 0)
            continue;
        if (*first >= 0) {
            *second = (int)i;
            return -2;
        }
        *first = (int)i;
    }
    return *first;
}

typedef struct chsrc {
    acq_source *in;
    acq_info info;            /* the inner info with the channels below */
    acq_channel *chan;        /* nchan: renamed, with units given by the rig */
    double *scale;            /* nchan: factor applied to the inner values (1: none) */
} chsrc;

static int ch_next(void *impl, acq_block *b, amb_diag *d)
{
    chsrc *s = impl;
    int rc = acq_source_next(s->in, b, d);
    if (rc != AMB_OK)
        return rc;
    for (size_t c = 0; c < s->info.nchan && c < b->nchan; c++)
        if (s->scale[c] != 1.0) {
            double *x = b->x + c * b->stride;
            for (size_t i = 0; i < b->nsamp; i++)
                x[i] *= s->scale[c];
        }
    return AMB_OK;
}

static void ch_close(void *impl)
{
    chsrc *s = impl;
    if (!s)
        return;
    acq_source_close(s->in);
    amb_free(s->chan);
    amb_free(s->scale);
    amb_free(s);
}

static const acq_backend ch_backend = { "chmap", ch_next, ch_close };

/* An error at the role's line in the rig file. */
static int at_rig(amb_diag *d, const acq_chmap_role *r, const char *fmt, const char *a,
                  const char *b)
{
    char msg[400];
    snprintf(msg, sizeof msg, fmt, a, b);
    return acq_diag_put(d, r->file, r->line, r->col, -1, "channels.%s: %s", r->role, msg);
}

/* The log channel of role r among those not taken: its index, or an error (given roles
 * only) in d. */
static int place(const acq_chmap_role *r, const acq_info *info, const int *taken,
                 const char *log, int *idx, amb_diag *d)
{
    int a, b;
    *idx = acq_chmap_match(r, info, taken, &a, &b);
    if (*idx == -2)
        return acq_diag_put(d, r->file, r->line, r->col, -1, "channels.%s: '%s' matches "
                            "more than one channel of the log ('%s' and '%s'); expected a "
                            "pattern that matches one", r->role, r->pattern,
                            info->chan[a].name, info->chan[b].name);
    if (*idx == -1 && r->given) {
        char list[300] = "";
        size_t k = 0;
        for (size_t i = 0; i < info->nchan && k + 70 < sizeof list; i++)
            if ((int)i != info->time_chan)
                k += (size_t)snprintf(list + k, sizeof list - k, "%s'%s'", k ? ", " : "",
                                      info->chan[i].name);
        return acq_diag_put(d, r->file, r->line, r->col, -1, "channels.%s: no channel of "
                            "%.100s matches '%s'; expected one of %s", r->role, log,
                            r->pattern, list);
    }
    return AMB_OK;
}

/* Check channel i's unit against role r and apply the rig's unit; *changed if it did. */
static int settle_unit(const acq_chmap_role *r, const acq_info *info, const char *log, size_t i,
                       acq_channel *ch, double *scale, amb_diag *d)
{
    if (!quantity_fits(r->kind, ch->quantity)) {
        long line = info->header_col ? info->header_line : 0;
        long col = info->header_col ? info->header_col[i] : 0;
        return acq_diag_put(d, log, line, col, -1, "channel '%s' is in %s (a %s), but it is "
                            "the rig's %s; expected %s", ch->name, ch->unit,
                            acq_quantity_name(ch->quantity), r->role,
                            acq_chmap_kind_units(r->kind));
    }
    if (!r->unit[0])
        return AMB_OK;
    if (ch->quantity == ACQ_Q_NONE) {
        acq_quantity q;
        double f;
        if (acq_channel_unit(r->unit, &q, &f) != AMB_OK)
            return AMB_EINTERNAL;   /* checked when the rig was read */
        snprintf(ch->unit, sizeof ch->unit, "%s", r->unit);
        ch->quantity = q;
        ch->to_si = f;
        *scale = f;
    } else if (strcmp(ch->unit, r->unit) != 0) {
        return at_rig(d, r, "unit %s, but the log's channel '%s' is in its own unit; expected "
                      "no unit here (the log's wins) or the same", r->unit, ch->name);
    }
    return AMB_OK;
}

int acq_chmap_open(const acq_chmap *m, acq_source *in, const char *log, acq_source **out,
                   amb_diag *diag)
{
    *out = NULL;
    const acq_info *info = acq_source_info(in);
    chsrc *s = amb_calloc(1, sizeof *s);
    int rc = AMB_ENOMEM, changed = 0;
    if (!s) {
        acq_source_close(in);
        return rc;
    }
    s->in = in;
    s->info = *info;
    s->chan = amb_alloc(info->nchan, sizeof *s->chan);
    s->scale = amb_alloc(info->nchan, sizeof *s->scale);
    int *used = amb_alloc(info->nchan, sizeof *used);
    if (!s->chan || !s->scale || !used)
        goto fail;
    memcpy(s->chan, info->chan, info->nchan * sizeof *s->chan);
    for (size_t i = 0; i < info->nchan; i++) {
        s->scale[i] = 1.0;
        used[i] = -1;
    }
    for (size_t n = 0; n < 2 * m->n; n++) {   /* exact names first, then patterns */
        const acq_chmap_role *r = &m->role[n % m->n];
        int i;
        if ((n < m->n) != (acq_info_channel(info, r->pattern) >= 0))
            continue;
        size_t k = n % m->n;
        if ((rc = place(r, info, used, log, &i, diag)) != AMB_OK)
            goto fail;
        if (i < 0)
            continue;
        if (used[i] >= 0) {
            rc = at_rig(diag, r, "the log's channel '%s' is already %s; expected a channel "
                        "used once", info->chan[i].name, m->role[used[i]].role);
            goto fail;
        }
        used[i] = (int)k;
        if ((rc = settle_unit(r, info, log, (size_t)i, &s->chan[i], &s->scale[i], diag)) != AMB_OK)
            goto fail;
        changed |= s->scale[i] != 1.0;
        if (strcmp(s->chan[i].name, r->target) != 0) {
            snprintf(s->chan[i].name, sizeof s->chan[i].name, "%s", r->target);
            changed = 1;
        }
    }
    for (size_t i = 0; i < info->nchan; i++)   /* a renamed channel takes no one's name */
        for (size_t j = 0; j < i; j++)
            if (strcmp(s->chan[i].name, s->chan[j].name) == 0) {
                size_t mapped = used[i] >= 0 ? i : j;
                if (used[mapped] < 0) {
                    rc = AMB_EINTERNAL;   /* the readers refuse two channels of one name */
                    goto fail;
                }
                rc = at_rig(diag, &m->role[used[mapped]], "the log has a channel '%s' of its "
                            "own besides the one mapped here ('%s'); expected distinct names",
                            s->chan[mapped].name, info->chan[mapped].name);
                goto fail;
            }
    amb_free(used);
    if (!changed) {   /* nothing to rename or scale: the log as it is */
        ch_close((s->in = NULL, s));
        *out = in;
        return AMB_OK;
    }
    s->info.chan = s->chan;
    return acq_source_wrap(&ch_backend, s, &s->info, out);
fail:
    amb_free(used);
    ch_close(s);
    return rc;
}
