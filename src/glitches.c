/* glitches.c - glitch samples replaced by the despiker, in words, for the reports. */
#include "glitches.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PRINT_MAX 20   /* glitches listed in the text; the JSON lists ACQ_DESPIKE_LIST */
#define SCAN_MAX 256   /* length channels a scan looks at, at most */

int glitches_alloc(glitches *g, size_t nchan, size_t nlist)
{
    g->nchan = nchan;
    g->name = calloc(nchan ? nchan : 1, sizeof *g->name);
    g->is_len = calloc(nchan ? nchan : 1, sizeof *g->is_len);
    g->count = calloc(nchan ? nchan : 1, sizeof *g->count);
    g->list = calloc(nlist ? nlist : 1, sizeof *g->list);
    g->nlist = nlist;
    if (g->name && g->is_len && g->count && g->list)
        return AMB_OK;
    glitches_release(g);
    return AMB_ENOMEM;
}

int glitches_from(glitches *g, const acq_despike *d, const acq_info *in, const int *idx,
                  size_t nchan, double sigma)
{
    memset(g, 0, sizeof *g);
    size_t n;
    const acq_despike_event *ev = acq_despike_events(d, &n);
    if (glitches_alloc(g, nchan, n) != AMB_OK)
        return AMB_ENOMEM;
    acq_despike_stats st;
    acq_despike_stats_get(d, &st);
    g->looked = 1;
    g->sigma = sigma > 0 ? sigma : ACQ_DESPIKE_SIGMA;
    g->total = st.nspike;
    for (size_t c = 0; c < nchan; c++) {
        snprintf(g->name[c], sizeof g->name[c], "%s", in->chan[idx[c]].name);
        g->is_len[c] = in->chan[idx[c]].quantity == ACQ_Q_LENGTH;
        g->count[c] = acq_despike_count(d, c);
    }
    if (n)
        memcpy(g->list, ev, n * sizeof *ev);
    return AMB_OK;
}

struct glitches_scan {
    acq_despike *d;
    size_t n;
    int idx[SCAN_MAX];
    const double *xc[SCAN_MAX];
    long long next;
    int started;
};

int glitches_scan_create(const acq_info *in, glitches_scan **out)
{
    *out = NULL;
    glitches_scan *s = calloc(1, sizeof *s);
    if (!s)
        return AMB_ENOMEM;
    for (size_t c = 0; c < in->nchan && s->n < SCAN_MAX; c++)
        if (in->chan[c].quantity == ACQ_Q_LENGTH)
            s->idx[s->n++] = (int)c;
    int rc = s->n ? acq_despike_create(NULL, s->n, in->fs_hz, &s->d) : AMB_OK;
    if (rc != AMB_OK || !s->n) {
        glitches_scan_free(s);
        return rc == AMB_EINPUT ? AMB_OK : rc;       /* no rate: nothing to look at */
    }
    *out = s;
    return AMB_OK;
}

int glitches_scan_add(glitches_scan *s, const acq_block *b)
{
    acq_despike_out o;
    if (s->started && (b->first != s->next || b->gap_before))
        acq_despike_break(s->d, &o);
    s->started = 1;
    s->next = b->first + (long long)b->nsamp;
    for (size_t c = 0; c < s->n; c++)
        s->xc[c] = b->x + (size_t)s->idx[c] * b->stride;
    return acq_despike_feed(s->d, s->xc, b->nsamp, b->first, b->t0, &o);
}

int glitches_scan_finish(glitches_scan *s, const acq_info *in, glitches *g)
{
    acq_despike_out o;
    int rc = acq_despike_break(s->d, &o);
    if (rc == AMB_OK)
        rc = glitches_from(g, s->d, in, s->idx, s->n, 0);
    return rc;
}

glitches_scan *glitches_scan_free(glitches_scan *s)
{
    if (s)
        acq_despike_free(s->d);
    free(s);
    return NULL;
}

void glitches_release(glitches *g)
{
    free(g->name);
    free(g->is_len);
    free(g->count);
    free(g->list);
    memset(g, 0, sizeof *g);
}

void glitches_print(FILE *f, const char *indent, const glitches *g)
{
    fprintf(f, "%sglitches  ", indent);
    if (!g->looked) {
        fprintf(f, "not looked for (--despike off)\n");
        return;
    }
    if (g->total == 0) {
        fprintf(f, "none found (isolated samples beyond %g robust sigmas of a local "
                "cubic)\n", g->sigma);
        return;
    }
    fprintf(f, "%lld isolated sample%s beyond %g robust sigmas replaced by their "
            "neighbours' cubic (", g->total, g->total == 1 ? "" : "s", g->sigma);
    const char *sep = "";
    for (size_t c = 0; c < g->nchan; c++)
        if (g->count[c] > 0) {
            fprintf(f, "%s%s %lld", sep, g->name[c], g->count[c]);
            sep = ", ";
        }
    fprintf(f, ")\n");
    size_t np = g->nlist < PRINT_MAX ? g->nlist : PRINT_MAX;
    for (size_t i = 0; i < np; i++) {
        const acq_despike_event *e = &g->list[i];
        int len = g->is_len[e->chan];
        fprintf(f, "%s  glitch  t = %.6f s  %-8s %+.4g %s\n", indent, e->t,
                g->name[e->chan], len ? e->size * 1e6 : e->size, len ? "um" : "(SI)");
    }
    if ((long long)np < g->total)
        fprintf(f, "%s  ...     %lld more (the JSON lists the first %d)\n", indent,
                g->total - (long long)np, ACQ_DESPIKE_LIST);
}

json_t *glitches_json(const glitches *g)
{
    json_t *o = json_object(), *pc = json_object(), *l = json_array();
    if (!o || !pc || !l) {
        json_decref(o);
        json_decref(pc);
        json_decref(l);
        return NULL;
    }
    json_object_set_new(o, "looked_for", json_boolean(g->looked));
    json_object_set_new(o, "threshold_sigma", g->looked ? json_real(g->sigma) : json_null());
    json_object_set_new(o, "replaced", json_integer(g->total));
    for (size_t c = 0; c < g->nchan; c++)
        json_object_set_new(pc, g->name[c], json_integer(g->count[c]));
    for (size_t i = 0; i < g->nlist; i++)
        json_array_append_new(l, json_pack("{s:f, s:s, s:f}", "t_s", g->list[i].t,
                                           "channel", g->name[g->list[i].chan], "size_si",
                                           g->list[i].size));
    json_object_set_new(o, "per_channel", pc);
    json_object_set_new(o, "list", l);
    return o;
}
