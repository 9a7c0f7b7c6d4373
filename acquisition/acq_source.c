/* acq_source.c - one streaming interface over every log reader: dispatch by extension,
 * blocks, metadata and channel look-up. */
#include "acq_source.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "acq_amb.h"
#include "acq_csv.h"
#include "acq_matload.h"

struct acq_source {
    const acq_backend *be;
    void *impl;
    const acq_info *info;
};

int acq_diag_put(amb_diag *d, const char *file, long line, long col, long block,
                 const char *fmt, ...)
{
    if (d) {
        va_list ap;
        amb_diag_init(d, file);
        d->line = line;
        d->col = col;
        d->block = block;
        va_start(ap, fmt);
        vsnprintf(d->what, sizeof d->what, fmt, ap);
        va_end(ap);
    }
    return AMB_EINPUT;
}

/* The extension of path after the last '.' of its last component, or "". */
static const char *extension(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const char *dot = strrchr(base, '.');
    return dot && dot != base ? dot + 1 : "";
}

/* The readers by extension (case ignored); "-" (standard input) is CSV. A new format is
 * a row here and its reader file. */
static const struct reader {
    const char *ext;
    int (*open)(const char *path, acq_source **out, amb_diag *diag);
} readers[] = {
    { "csv", acq_csv_open },        { "txt", acq_csv_open }, { "tsv", acq_csv_open },
    { "mat", acq_matload_open },    { "amb", acq_amb_reader_open },
};
#define NREADER (sizeof readers / sizeof readers[0])

int acq_source_open(const char *path, acq_source **out, amb_diag *diag)
{
    *out = NULL;
    amb_diag_init(diag, path);
    if (strcmp(path, "-") == 0)
        return acq_csv_open(path, out, diag);
    const char *ext = extension(path);
    for (size_t k = 0; k < NREADER; k++)
        if (strcasecmp(ext, readers[k].ext) == 0)
            return readers[k].open(path, out, diag);
    char list[64] = "";
    for (size_t k = 0; k < NREADER; k++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s.%s",
                 k == 0 ? "" : k + 1 == NREADER ? " or " : ", ", readers[k].ext);
    return acq_diag_put(diag, path, 0, 0, -1, "unknown log type '.%s'; expected %s", ext, list);
}

void *acq_source_impl(const acq_source *s, const acq_backend *be)
{
    return s && s->be == be ? s->impl : NULL;
}

int acq_source_wrap(const acq_backend *be, void *impl, const acq_info *info,
                    acq_source **out)
{
    *out = NULL;
    acq_source *s = amb_calloc(1, sizeof *s);
    if (!s) {
        be->close(impl);
        return AMB_ENOMEM;
    }
    s->be = be;
    s->impl = impl;
    s->info = info;
    *out = s;
    return AMB_OK;
}

const acq_info *acq_source_info(const acq_source *s)
{
    return s->info;
}

int acq_source_next(acq_source *s, acq_block *b, amb_diag *diag)
{
    return s->be->next(s->impl, b, diag);
}

acq_source *acq_source_close(acq_source *s)
{
    if (s)
        s->be->close(s->impl);
    return amb_free(s);
}

void acq_block_init(acq_block *b)
{
    memset(b, 0, sizeof *b);
}

void acq_block_release(acq_block *b)
{
    amb_free(b->x);
    acq_block_init(b);
}

int acq_block_reserve(acq_block *b, size_t nchan, size_t nsamp)
{
    if (nsamp != 0 && nchan > (size_t)-1 / nsamp)
        return AMB_ENOMEM;
    size_t need = nchan * nsamp;
    if (need > b->cap || !b->x) {
        double *x = amb_alloc(need, sizeof *x);
        if (!x)
            return AMB_ENOMEM;
        amb_free(b->x);
        b->x = x;
        b->cap = need;
    }
    b->nchan = nchan;
    b->stride = nsamp;
    b->nsamp = 0;
    return AMB_OK;
}

size_t acq_block_samples(size_t nchan)
{
    size_t n = nchan ? ACQ_BLOCK_VALUES / nchan : ACQ_BLOCK_SAMPLES;
    if (n > ACQ_BLOCK_SAMPLES)
        n = ACQ_BLOCK_SAMPLES;
    return n ? n : 1;
}

const char *acq_info_meta(const acq_info *info, const char *key)
{
    for (size_t i = 0; i < info->nmeta; i++)
        if (strcmp(info->meta[i].key, key) == 0)
            return info->meta[i].value;
    return NULL;
}

int acq_info_channel(const acq_info *info, const char *name)
{
    for (size_t i = 0; i < info->nchan; i++)
        if (strcmp(info->chan[i].name, name) == 0)
            return (int)i;
    return -1;
}
