/* fuzz_csv.c - libFuzzer target: the CSV reader on any bytes, from memory.
 * Must never crash, leak or allocate much (scripts/fuzz.sh sets -malloc_limit_mb), and
 * whatever it delivers must hold: finite values, blocks within their limits, sample
 * numbers in order. Short inputs also go through the number parser (its bounded and its
 * padded form, the field form), compared bit for bit with strtod whenever the parser
 * takes them whole, and as one row through the reader's fast path (acq_csv_fast_row),
 * whose every accepted field must be a whole number to strtod, with strtod's value.
 * Every other input goes through a rig's channel map too (patterns, units for unitless
 * columns, renames). And every input is read on one thread and on two (the buffer cut
 * for the worker wherever 16 bytes are left, acq_csv_par.h): the same status, message,
 * blocks and values, bit for bit. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "acq_chmap.h"
#include "acq_csv.h"
#include "acq_csv_fast.h"
#include "acq_num_fast.h"
#include "acq_num.h"
#include "fuzz_source.h"

static void check_number(const uint8_t *data, size_t size)
{
    char buf[64];
    if (size >= sizeof buf || memchr(data, 0, size))
        return;
    memcpy(buf, data, size);
    buf[size] = '\0';
    double v, w;
    const char *end;
    if (acq_num_parse(buf, buf + size, &v, &end) != ACQ_NUM_OK || end != buf + size)
        return;   /* only whole numbers: strtod would also take "0x1p3" past our "0" */
    char *send;
    w = strtod(buf, &send);
    if (send != end || memcmp(&v, &w, sizeof v) != 0)
        abort();   /* the fast path and strtod disagree */
    char pad[64 + ACQ_NUM_PAD];   /* the CSV rows' padded form (eight digits at a time) */
    memset(pad, '\n', sizeof pad);
    memcpy(pad, data, size);
    if (acq_num_parse_padded(pad, '.', &v, &end) != ACQ_NUM_OK || end != pad + size
        || memcmp(&v, &w, sizeof v) != 0)
        abort();   /* the padded form disagrees with strtod */
    if (acq_num_fast_field(pad, pad + size, '.', &v) == ACQ_NUM_OK && memcmp(&v, &w, sizeof v))
        abort();   /* the field form disagrees with strtod */
}

/* The input up to its first '\n' as one row of the fast path, with ',' and '.' (or ';'
 * and ',' if it has a ';'): where the fast path takes the row, each field must be all
 * one number to strtod (with '.') and have strtod's value, bit for bit. */
static void check_fast_row(const uint8_t *data, size_t size)
{
    char buf[256 + ACQ_CSV_PAD];
    const uint8_t *nl = memchr(data, '\n', size);
    size_t n = nl ? (size_t)(nl - data) : size;
    if (n >= 256 || memchr(data, 0, n))
        return;
    char sep = memchr(data, ';', n) ? ';' : ',', dec = sep == ';' ? ',' : '.';
    size_t nf = 1;
    for (size_t i = 0; i < n; i++)
        nf += data[i] == (uint8_t)sep;
    static const double one[16] = { 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1 };
    if (nf > 16)
        return;
    memcpy(buf, data, n);
    memset(buf + n, '\n', 1 + ACQ_CSV_PAD);
    acq_csv_row r = { "fuzz.csv", sep, dec, nf, NULL, nf, one, NULL, 1 };
    double got[16];
    const char *next;
    if (acq_csv_fast_row(&r, buf, buf + n + 1, got, 1, &next) != 1)
        return;
    if (next != buf + n + 1)
        abort();   /* the row ends at its '\n' */
    size_t le = n > 0 && buf[n - 1] == '\r' ? n - 1 : n, fs = 0, f = 0;
    for (size_t i = 0; i <= le; i++) {
        if (i < le && buf[i] != sep)
            continue;
        char num[256];
        memcpy(num, buf + fs, i - fs);
        num[i - fs] = '\0';
        char *pt = dec != '.' ? strchr(num, dec) : NULL, *end;
        if (pt)
            *pt = '.';
        double w = strtod(num, &end);
        if (i == fs || *end != '\0' || memcmp(&w, &got[f], sizeof w) != 0 || num[0] == ' ')
            abort();   /* the fast path took a field that is not this number */
        f++;
        fs = i + 1;
    }
}

/* One reader's output, hashed: every block's header and values, each status and
 * message (FNV-1a over the bytes). */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        h = (h ^ ((const unsigned char *)p)[i]) * 0x100000001b3ULL;
    return h;
}

static uint64_t digest(const uint8_t *data, size_t size, int threads)
{
    acq_input *in = NULL;
    acq_source *s = NULL;
    amb_diag d;
    if (acq_input_open_mem(data, size, &in) != AMB_OK)
        return 0;
    int rc = acq_csv_open_input_threads(in, "fuzz.csv", threads, 16, &s, &d);
    uint64_t h = fnv(0xcbf29ce484222325ULL, &rc, sizeof rc);
    if (rc != AMB_OK)
        return fnv(fnv(fnv(h, d.what, strlen(d.what)), &d.line, sizeof d.line), &d.col,
                   sizeof d.col);
    acq_block b;
    acq_block_init(&b);
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
        h = fnv(fnv(fnv(h, &b.nsamp, sizeof b.nsamp), &b.first, sizeof b.first), &b.t0,
                sizeof b.t0);
        for (size_t c = 0; c < b.nchan; c++)
            h = fnv(h, b.x + c * b.stride, b.nsamp * sizeof *b.x);
    }
    h = fnv(h, &rc, sizeof rc);
    if (rc != AMB_EOF)
        h = fnv(fnv(fnv(h, d.what, strlen(d.what)), &d.line, sizeof d.line), &d.col,
                sizeof d.col);
    acq_block_release(&b);
    acq_source_close(s);
    return h;
}

/* A map with patterns and units, none given (so a missing channel is no error). */
static void fuzz_map(acq_chmap *m, acq_chmap_role *r)
{
    static const struct { const char *role, *target, *pat, *unit; acq_role_kind k; } t[] = {
        { "A.x", "xA", "*x*", "mm", ACQ_ROLE_SENSOR },
        { "A.y", "yA", "y?", "", ACQ_ROLE_SENSOR },
        { "speed", "speed", "*sp[e]ed*", "rpm", ACQ_ROLE_SPEED },
        { "key", "key", "key", "V", ACQ_ROLE_KEY },
    };
    memset(r, 0, 4 * sizeof *r);
    for (int i = 0; i < 4; i++) {
        snprintf(r[i].role, sizeof r[i].role, "%s", t[i].role);
        snprintf(r[i].target, sizeof r[i].target, "%s", t[i].target);
        snprintf(r[i].pattern, sizeof r[i].pattern, "%s", t[i].pat);
        snprintf(r[i].unit, sizeof r[i].unit, "%s", t[i].unit);
        r[i].kind = t[i].k;
    }
    m->n = 4;
    m->role = r;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    check_number(data, size);
    check_fast_row(data, size);
    if (digest(data, size, 1) != digest(data, size, 2))
        abort();   /* two threads read it otherwise than one */
    acq_input *in = NULL;
    if (acq_input_open_mem(data, size, &in) != AMB_OK)
        return 0;
    acq_source *s = NULL, *raw = NULL;
    amb_diag d;
    if (acq_csv_open_input(in, "fuzz.csv", &raw, &d) != AMB_OK)
        return 0;
    acq_chmap m;
    acq_chmap_role roles[4];
    fuzz_map(&m, roles);
    if (size % 2 == 0 || acq_chmap_open(&m, raw, "fuzz.csv", &s, &d) != AMB_OK) {
        if (size % 2 == 1) {   /* refused by the map (and closed): read it plain */
            if (acq_input_open_mem(data, size, &in) != AMB_OK
                || acq_csv_open_input(in, "fuzz.csv", &raw, &d) != AMB_OK)
                return 0;
        }
        s = raw;
    }
    fuzz_source_check(s);
    return 0;
}
