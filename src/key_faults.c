/* key_faults.c - keyphasor faults and scatter in words, for every report. */
#include "key_faults.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PRINT_MAX 20

static const char *const NAMES[4] = { "spurious", "double", "missed", "jump" };
static const char *const WHAT[4] = {
    "spurious pulse (dropped)", "double trigger (dropped)",
    "missed pulse (re-inserted from the fit)", "jump: no smooth speed explains it (run ended)",
};

const char *key_fault_name(acq_key_fault_kind k)
{
    return (unsigned)k < 4 ? NAMES[k] : "?";
}

int key_faults_from(key_faults *kf, const acq_angle_stats *st, const acq_key_fault *list,
                    size_t nlist)
{
    memset(kf, 0, sizeof *kf);
    kf->have_key = 1;
    memcpy(kf->n, st->nfault, sizeof kf->n);
    kf->nresid = st->nresid;
    kf->scatter_s = st->scatter_s;
    kf->nmark = st->nknot;
    kf->angle_sd_s = st->angle_sd_s;
    kf->nloose = st->nloose;
    if (nlist == 0)
        return AMB_OK;
    if (!(kf->list = malloc(nlist * sizeof *kf->list)))
        return AMB_ENOMEM;
    memcpy(kf->list, list, nlist * sizeof *kf->list);
    kf->nlist = nlist;
    return AMB_OK;
}

void key_faults_release(key_faults *kf)
{
    free(kf->list);
    kf->list = NULL;
    kf->nlist = 0;
}

int key_faults_merge(key_faults *a, const key_faults *b)
{
    if (!b->have_key)
        return AMB_OK;
    if (!a->have_key) {
        key_faults_release(a);
        return key_faults_from(a, &(acq_angle_stats){ .nfault = { b->n[0], b->n[1], b->n[2],
                               b->n[3] }, .nresid = b->nresid, .scatter_s = b->scatter_s,
                               .nknot = b->nmark, .angle_sd_s = b->angle_sd_s,
                               .nloose = b->nloose }, b->list, b->nlist);
    }
    if (b->nlist) {
        acq_key_fault *l = realloc(a->list, (a->nlist + b->nlist) * sizeof *l);
        if (!l)
            return AMB_ENOMEM;
        memcpy(l + a->nlist, b->list, b->nlist * sizeof *l);
        a->list = l;
        a->nlist += b->nlist;
    }
    for (int k = 0; k < 4; k++)
        a->n[k] += b->n[k];
    long long n = a->nresid + b->nresid;
    if (b->nresid > 0)
        a->scatter_s = a->nresid > 0 ? sqrt((a->scatter_s * a->scatter_s * (double)a->nresid +
                                             b->scatter_s * b->scatter_s * (double)b->nresid) /
                                            (double)n)
                                     : b->scatter_s;
    a->nresid = n;
    long long nm = a->nmark + b->nmark;
    if (nm > 0)
        a->angle_sd_s = sqrt((a->angle_sd_s * a->angle_sd_s * (double)a->nmark +
                              b->angle_sd_s * b->angle_sd_s * (double)b->nmark) / (double)nm);
    a->nmark = nm;
    a->nloose += b->nloose;
    return AMB_OK;
}

long long key_faults_total(const key_faults *kf)
{
    return kf->n[0] + kf->n[1] + kf->n[2] + kf->n[3];
}

void key_faults_print(FILE *f, const char *indent, const key_faults *kf)
{
    if (!kf->have_key)
        return;
    long long nf = key_faults_total(kf);
    fprintf(f, "%skey       ", indent);
    if (isnan(kf->scatter_s))
        fprintf(f, "timing scatter -");
    else
        fprintf(f, "timing scatter %.1f us rms about the smooth fit", kf->scatter_s * 1e6);
    if (kf->angle_sd_s > 0)
        fprintf(f, ", angle %.1f us rms left by its sampling", kf->angle_sd_s * 1e6);
    if (kf->nloose > 0)
        fprintf(f, " (%lld revolution%s whose key edges all sit at one place in their "
                "samples, as at a whole number of samples per revolution: the angle there "
                "known to a sample only)", kf->nloose, kf->nloose == 1 ? "" : "s");
    if (nf == 0) {
        fprintf(f, "; no faults\n");
        return;
    }
    fprintf(f, "; %lld fault%s (%lld spurious, %lld double, %lld missed, %lld jump)\n", nf,
            nf == 1 ? "" : "s", kf->n[0], kf->n[1], kf->n[2], kf->n[3]);
    for (size_t i = 0; i < kf->nlist && i < PRINT_MAX; i++)
        fprintf(f, "%s  fault   t = %.6f s  %s\n", indent, kf->list[i].t,
                WHAT[kf->list[i].kind & 3]);
    if ((long long)(kf->nlist < PRINT_MAX ? kf->nlist : PRINT_MAX) < nf)
        fprintf(f, "%s  ...     %lld more (the JSON lists the first %d)\n", indent,
                nf - (long long)(kf->nlist < PRINT_MAX ? kf->nlist : PRINT_MAX),
                ACQ_KEYFIT_MAX_FAULTS);
}

json_t *key_faults_json(const key_faults *kf)
{
    if (!kf->have_key)
        return NULL;
    json_t *o = json_object(), *l = json_array();
    if (!o || !l) {
        json_decref(o);
        json_decref(l);
        return NULL;
    }
    json_object_set_new(o, "scatter_us", isnan(kf->scatter_s) ? json_null()
                                                              : json_real(kf->scatter_s * 1e6));
    json_object_set_new(o, "angle_sd_us", json_real(kf->angle_sd_s * 1e6));
    json_object_set_new(o, "commensurate_revs", json_integer(kf->nloose));
    for (int k = 0; k < 4; k++)
        json_object_set_new(o, NAMES[k], json_integer(kf->n[k]));
    for (size_t i = 0; i < kf->nlist; i++)
        json_array_append_new(l, json_pack("{s:f, s:s}", "t_s", kf->list[i].t, "kind",
                                           NAMES[kf->list[i].kind & 3]));
    json_object_set_new(o, "list", l);
    return o;
}

void key_faults_print_run(FILE *f, size_t run, const key_faults *kf)
{
    char indent[32];
    snprintf(indent, sizeof indent, "  run %zu ", run);
    key_faults_print(f, indent, kf);
}

json_t *key_faults_json_or_null(const key_faults *kf)
{
    json_t *j = key_faults_json(kf);
    return j ? j : json_null();
}
