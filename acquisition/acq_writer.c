/* acq_writer.c - one writer for every log format: checks the spec, never replaces a
 * file without force, writes into "<path>.part" and renames it at close. */
#include "acq_writer.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "acq_matload.h"

struct acq_writer {
    const acq_writer_backend *be;
    void *impl;
    char path[4096], tmp[4096];
    int force;
    size_t nchan;
    double fs_hz;
    long long sync_every;       /* samples between automatic syncs; 0: none */
    long long since_sync;
    int err;                    /* first error; later calls return it */
    amb_diag errd;
};

/* d->file = s, cut to fit. */
static void set_file(amb_diag *d, const char *s)
{
    size_t n = strlen(s);
    if (n >= sizeof d->file)
        n = sizeof d->file - 1;
    memcpy(d->file, s, n);
    d->file[n] = '\0';
}

static int put(amb_diag *d, const char *path, const char *fmt, const char *a, size_t i)
{
    return acq_diag_put(d, path, 0, 0, -1, fmt, a, i);
}

/* Names every format can carry: printable, none of , ; tab [ ] " (CSV header syntax). */
static int name_ok(const char *s)
{
    if (!s[0])
        return 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if (*p < 0x20 || *p == 0x7f || strchr(",;[]\"", *p))
            return 0;
    return s[0] != ' ' && s[strlen(s) - 1] != ' ' && s[0] != '#';
}

static int check_spec(const acq_writer_spec *sp, const char *path, amb_diag *d)
{
    if (sp->nchan < 1 || sp->nchan > ACQ_CHAN_MAX)
        return acq_diag_put(d, path, 0, 0, -1, "%zu channels; expected 1 to %d", sp->nchan,
                            ACQ_CHAN_MAX);
    if (sp->time_chan < -1 || sp->time_chan >= (int)sp->nchan)
        return acq_diag_put(d, path, 0, 0, -1, "time channel %d; expected -1 to %zu",
                            sp->time_chan, sp->nchan - 1);
    if (!(sp->fs_hz >= ACQ_FS_MIN) || !(sp->fs_hz <= ACQ_FS_MAX))
        return acq_diag_put(d, path, 0, 0, -1, "sample rate %g Hz; expected 1e-6 to 1e9",
                            sp->fs_hz);
    for (size_t i = 0; i < sp->nchan; i++) {
        const acq_channel *c = &sp->chan[i];
        acq_channel chk;
        if (strnlen(c->name, ACQ_NAME_MAX) >= ACQ_NAME_MAX || !name_ok(c->name))
            return put(d, path, "channel name '%.63s' (channel %zu); expected printable text "
                       "without , ; [ ] \" or surrounding blanks", c->name, i + 1);
        if (strnlen(c->unit, ACQ_UNIT_MAX) >= ACQ_UNIT_MAX
            || acq_channel_set(&chk, c->name, c->unit) != AMB_OK)
            return put(d, path, "unknown unit of channel '%s' (%zu)", c->name, i + 1);
        if (!(c->to_si > 0) || !isfinite(c->to_si))
            return put(d, path, "channel '%s' (%zu): factor to SI not positive", c->name, i + 1);
        for (size_t j = 0; j < i; j++)
            if (strcmp(sp->chan[j].name, c->name) == 0)
                return put(d, path, "channel name '%s' given twice (channel %zu)", c->name, i + 1);
    }
    if (sp->nmeta > ACQ_META_MAX)
        return acq_diag_put(d, path, 0, 0, -1, "%zu metadata items; expected at most %d",
                            sp->nmeta, ACQ_META_MAX);
    size_t bytes = 0;
    for (size_t i = 0; i < sp->nmeta; i++) {
        const acq_meta_item *m = &sp->meta[i];
        size_t kl = strlen(m->key), vl = strlen(m->value);
        int bad = kl == 0 || kl >= ACQ_META_KEY_MAX || vl >= ACQ_META_VALUE_MAX
                  || strpbrk(m->value, "\r\n") || m->key[0] == ' ' || m->key[kl - 1] == ' ';
        for (const unsigned char *p = (const unsigned char *)m->key; *p && !bad; p++)
            bad = *p < 0x20 || *p == 0x7f || *p == ':';
        if (bad)
            return put(d, path, "metadata key '%.63s' (item %zu) or its value; expected a key "
                       "without ':' or control characters and a one-line value", m->key, i + 1);
        for (size_t j = 0; j < i; j++)
            if (strcmp(sp->meta[j].key, m->key) == 0)
                return put(d, path, "metadata key '%s' given twice (item %zu)", m->key, i + 1);
        bytes += kl + vl;
    }
    if (bytes > ACQ_META_BYTES_MAX)
        return acq_diag_put(d, path, 0, 0, -1, "%zu bytes of metadata; expected at most %d",
                            bytes, ACQ_META_BYTES_MAX);
    return AMB_OK;
}

static const char *extension(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const char *dot = strrchr(base, '.');
    return dot && dot != base ? dot + 1 : "";
}

int acq_writer_open(const char *path, const acq_writer_spec *spec, int force,
                    acq_writer **out, amb_diag *diag)
{
    *out = NULL;
    amb_diag_init(diag, path);
    const char *ext = extension(path);
    const acq_writer_backend *be = NULL;
    if (!strcasecmp(ext, "csv") || !strcasecmp(ext, "txt") || !strcasecmp(ext, "tsv"))
        be = &acq_csv_writer;
    else if (!strcasecmp(ext, "amb"))
        be = &acq_amb_writer;
    else if (!strcasecmp(ext, "mat"))
        be = &acq_matload_writer;   /* through the module */
    else
        return acq_diag_put(diag, path, 0, 0, -1,
                            "unknown log type '.%s'; expected .csv, .txt, .tsv, .mat or .amb", ext);
    int rc = check_spec(spec, path, diag);
    if (rc != AMB_OK)
        return rc;
    if (strlen(path) + 6 > sizeof ((acq_writer *)0)->tmp)
        return acq_diag_put(diag, path, 0, 0, -1, "path too long");
    struct stat st;
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode))
            return acq_diag_put(diag, path, 0, 0, -1, "is a directory; expected a file name");
        if (!force)
            return acq_diag_put(diag, path, 0, 0, -1,
                                "exists; not replaced without force (--force)");
    }
    acq_writer *w = amb_calloc(1, sizeof *w);
    if (!w)
        return AMB_ENOMEM;
    snprintf(w->path, sizeof w->path, "%s", path);
    snprintf(w->tmp, sizeof w->tmp, "%s.part", path);
    if (lstat(w->tmp, &st) == 0) {
        if (!force) {
            rc = acq_diag_put(diag, w->tmp, 0, 0, -1,
                              "exists: another writer is at work, or one was interrupted; "
                              "expected it gone (remove it, or use force)");
            goto fail;
        }
        unlink(w->tmp);
    }
    w->be = be;
    w->force = force;
    w->nchan = spec->nchan;
    w->fs_hz = spec->fs_hz;
    if (spec->sync_every_s > 0) {
        double n = ceil(spec->sync_every_s * spec->fs_hz);
        w->sync_every = n < 1 ? 1 : (n > 1e15 ? (long long)1e15 : (long long)n);
    }
    rc = be->open(w->tmp, spec, ext, &w->impl, diag);
    if (rc != AMB_OK) {
        if (diag)
            set_file(diag, w->tmp);
        goto fail;
    }
    *out = w;
    return AMB_OK;
fail:
    amb_free(w);
    return rc;
}

static int fail_with(acq_writer *w, int rc, amb_diag *d)
{
    if (d && !d->file[0])
        set_file(d, w->tmp);
    w->err = rc;
    if (d)
        w->errd = *d;
    return rc;
}

int acq_writer_write(acq_writer *w, const acq_block *b, amb_diag *diag)
{
    amb_diag local, *d = diag ? diag : &local;
    if (w->err) {
        *d = w->errd;
        return w->err;
    }
    amb_diag_init(d, w->tmp);
    if (b->nchan != w->nchan)
        return fail_with(w, acq_diag_put(d, w->tmp, 0, 0, -1,
                                         "block of %zu channels; the writer was opened for %zu",
                                         b->nchan, w->nchan), d);
    if (b->nsamp == 0)
        return AMB_OK;
    int rc = w->be->write(w->impl, b, d);
    if (rc != AMB_OK)
        return fail_with(w, rc, d);
    w->since_sync += (long long)b->nsamp;
    if (w->sync_every > 0 && w->since_sync >= w->sync_every)
        return acq_writer_sync(w, diag);
    return AMB_OK;
}

int acq_writer_sync(acq_writer *w, amb_diag *diag)
{
    amb_diag local, *d = diag ? diag : &local;
    if (w->err) {
        *d = w->errd;
        return w->err;
    }
    amb_diag_init(d, w->tmp);
    int rc = w->be->sync(w->impl, d);
    if (rc != AMB_OK)
        return fail_with(w, rc, d);
    w->since_sync = 0;
    return AMB_OK;
}

/* fsync the directory holding path, so the rename itself survives a crash. */
static void sync_dir(const char *path)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", path);
    int fd = open(dirname(buf), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

/* Move the finished .part file to its name: rename with force; without force link()
 * fails if the name was taken meanwhile, so nothing is ever replaced by accident. */
static int publish(acq_writer *w, amb_diag *d)
{
    if (w->force) {
        if (rename(w->tmp, w->path) != 0)
            goto io;
    } else if (link(w->tmp, w->path) == 0) {
        unlink(w->tmp);
    } else if (errno == EEXIST) {
        return acq_diag_put(d, w->path, 0, 0, -1,
                            "appeared while writing; not replaced without force: the data "
                            "are in '%s'", w->tmp);
    } else {
        struct stat st;   /* no hard links here (some network and FAT file systems) */
        if (stat(w->path, &st) == 0)
            return acq_diag_put(d, w->path, 0, 0, -1, "appeared while writing; the data are "
                                "in '%s'", w->tmp);
        if (rename(w->tmp, w->path) != 0)
            goto io;
    }
    sync_dir(w->path);
    return AMB_OK;
io:
    acq_diag_put(d, w->path, 0, 0, -1, "cannot rename '%s' to it: %s", w->tmp, strerror(errno));
    return AMB_EIO;
}

int acq_writer_close(acq_writer *w, amb_diag *diag)
{
    if (!w)
        return AMB_OK;
    amb_diag local, *d = diag ? diag : &local;
    int rc = w->err;
    if (rc) {
        *d = w->errd;
        w->be->discard(w->impl);
        unlink(w->tmp);
    } else {
        amb_diag_init(d, w->tmp);
        rc = w->be->finish(w->impl, d);
        if (rc != AMB_OK) {
            if (!d->file[0])
                set_file(d, w->tmp);
            unlink(w->tmp);
        } else {
            rc = publish(w, d);
        }
    }
    amb_free(w);
    return rc;
}

void acq_writer_abort(acq_writer *w)
{
    if (!w)
        return;
    w->be->discard(w->impl);
    unlink(w->tmp);
    amb_free(w);
}
