/* acq_mat.c - MATLAB .mat rig logs (dSPACE recordings and the plain layout, see
 * acq_mat.h) read block by block through matio. */
#include "acq_mat.h"

#include <errno.h>
#include <math.h>
#include <matio.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "acq_meta.h"
#include "acq_num.h"
#include "acq_writer.h"

#define VARS_MAX (ACQ_CHAN_MAX + 256)   /* top-level variables looked at */
#define TEXT_MAX 4096                   /* a name, a unit or one char variable */

typedef struct matsrc {
    acq_info info;
    acq_channel *chan;        /* nchan */
    matvar_t **var;           /* nchan: what to read for each channel (borrowed) */
    matvar_t **keep;          /* nkeep variables owned here (they own var[] and fields) */
    size_t nkeep;
    acq_meta_list meta;
    mat_t *mat;
    char name[256];
    size_t n;                 /* samples per channel */
    size_t pos;               /* next sample */
    size_t blk;
    unsigned char *tmp;       /* blk values of 8 bytes */
    int tcol;
    double prev_t, dt_lo, dt_hi;
    int have_prev;
    long long seq;
    int err_rc;
    amb_diag err;
} matsrc;

static void quiet(int level, char *message)
{
    (void)level;
    (void)message;   /* matio's own messages stay out of ambkit's output */
}

static int is_numeric(const matvar_t *v)
{
    return v->class_type >= MAT_C_DOUBLE && v->class_type <= MAT_C_UINT64 && !v->isComplex;
}

/* A real vector (1xN or Nx1, N >= 1) in *n; 0 if it is not one. */
static int vector_len(const matvar_t *v, size_t *n)
{
    if (!is_numeric(v) || v->rank != 2 || !v->dims)
        return 0;
    if (v->dims[0] != 1 && v->dims[1] != 1)
        return 0;
    *n = v->dims[0] * v->dims[1];
    return *n >= 1;
}

/* Values [pos, pos + cnt) of v as doubles: from its data if the variable was read whole
 * (a compressed v5 file), else through matio's linear read. */
static int read_values(matsrc *m, matvar_t *v, size_t pos, size_t cnt, double *out)
{
    const unsigned char *t = m->tmp;
    if (v->data) {
        size_t esz = Mat_SizeOfClass(v->class_type), n = 0;
        if (esz == 0 || !vector_len(v, &n) || pos > n || cnt > n - pos
            || v->nbytes < (pos + cnt) * esz)
            return -1;
        t = (const unsigned char *)v->data + pos * esz;
    } else {
        if (pos > INT32_MAX || cnt > INT32_MAX)
            return -1;
        if (Mat_VarReadDataLinear(m->mat, v, m->tmp, (int)pos, 1, (int)cnt) != 0)
            return -1;
    }
#define CONV(T) do { const T *p = (const T *)(const void *)t; \
        for (size_t i = 0; i < cnt; i++) out[i] = (double)p[i]; } while (0)
    switch (v->class_type) {
    case MAT_C_DOUBLE: memcpy(out, t, cnt * sizeof *out); break;
    case MAT_C_SINGLE: CONV(float); break;
    case MAT_C_INT8: CONV(int8_t); break;
    case MAT_C_UINT8: CONV(uint8_t); break;
    case MAT_C_INT16: CONV(int16_t); break;
    case MAT_C_UINT16: CONV(uint16_t); break;
    case MAT_C_INT32: CONV(int32_t); break;
    case MAT_C_UINT32: CONV(uint32_t); break;
    case MAT_C_INT64: CONV(int64_t); break;
    case MAT_C_UINT64: CONV(uint64_t); break;
    default: return -1;
    }
#undef CONV
    return 0;
}

/* UTF-8 of code point u into out (room checked by the caller: 3 bytes). */
static size_t put_utf8(char *out, unsigned u)
{
    if (u < 0x80) {
        out[0] = (char)u;
        return 1;
    }
    if (u < 0x800) {
        out[0] = (char)(0xc0 | (u >> 6));
        out[1] = (char)(0x80 | (u & 0x3f));
        return 2;
    }
    out[0] = (char)(0xe0 | (u >> 12));
    out[1] = (char)(0x80 | ((u >> 6) & 0x3f));
    out[2] = (char)(0x80 | (u & 0x3f));
    return 3;
}

/* The text of a char variable whose data are loaded: rows joined by '\n', trailing
 * blanks of each row dropped. 0, or -1 if it is not char or too long. */
static int char_text(const matvar_t *v, char *out, size_t cap)
{
    if (v->class_type != MAT_C_CHAR || v->rank != 2 || !v->dims || !v->data)
        return -1;
    size_t rows = v->dims[0], cols = v->dims[1], k = 0;
    if (rows == 0 || cols == 0) {
        out[0] = '\0';
        return 0;
    }
    if (rows > cap || cols > cap || rows * cols > cap)
        return -1;
    int wide = v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16 || v->data_size == 2;
    if (v->nbytes < rows * cols * (wide ? 2u : 1u))
        return -1;
    for (size_t r = 0; r < rows; r++) {
        size_t start = k;
        for (size_t c = 0; c < cols; c++) {
            size_t i = r + c * rows;   /* column-major */
            unsigned u = wide ? ((const uint16_t *)v->data)[i] : ((const uint8_t *)v->data)[i];
            if (k + 4 >= cap)
                return -1;
            k += wide ? put_utf8(out + k, u) : (out[k] = (char)u, 1);
        }
        while (k > start && (out[k - 1] == ' ' || out[k - 1] == '\0'))
            k--;
        if (r + 1 < rows)
            out[k++] = '\n';
    }
    out[k] = '\0';
    return 0;
}

/* Load the data of a char field (read only as info so far) and take its text. */
static int field_text(matsrc *m, matvar_t *f, char *out, size_t cap)
{
    if (!f || f->class_type != MAT_C_CHAR || !f->dims || f->rank != 2
        || f->dims[0] * f->dims[1] >= cap)
        return -1;
    if (!f->data && Mat_VarReadDataAll(m->mat, f) != 0)
        return -1;
    return char_text(f, out, cap);
}

static int put_meta(matsrc *m, const char *k, size_t kl, const char *v, size_t vl,
                    amb_diag *d)
{
    char why[160];
    int rc = acq_meta_add(&m->meta, k, kl, v, vl, why, sizeof why);
    if (rc == AMB_EINPUT)
        return acq_diag_put(d, m->name, 0, 0, -1, "metadata: %s", why);
    return rc;
}

/* "key: value" lines. */
static int meta_lines(matsrc *m, const char *text, amb_diag *d)
{
    const char *p = text;
    while (*p) {
        const char *e = strchr(p, '\n');
        if (!e)
            e = p + strlen(p);
        const char *colon = memchr(p, ':', (size_t)(e - p));
        if (colon) {
            const char *ks = p, *ke = colon, *vs = colon + 1, *ve = e;
            while (ks < ke && *ks == ' ')
                ks++;
            if (ks < ke && *ks == '#')
                ks++;
            while (ks < ke && *ks == ' ')
                ks++;
            while (ke > ks && ke[-1] == ' ')
                ke--;
            while (vs < ve && *vs == ' ')
                vs++;
            while (ve > vs && (ve[-1] == ' ' || ve[-1] == '\r'))
                ve--;
            int rc = put_meta(m, ks, (size_t)(ke - ks), vs, (size_t)(ve - vs), d);
            if (rc != AMB_OK)
                return rc;
        }
        p = *e ? e + 1 : e;
    }
    return AMB_OK;
}

static void fmt_number(char *s, size_t n, double x)
{
    snprintf(s, n, "%.15g", x);
    if (strtod(s, NULL) != x)
        snprintf(s, n, "%.17g", x);
}

/* A numeric scalar's value (from a variable read as info). */
static int scalar_value(matsrc *m, matvar_t *v, double *x)
{
    return read_values(m, v, 0, 1, x);
}

/* `meta` as a char variable or a struct of char / numeric scalar fields. */
static int meta_var(matsrc *m, matvar_t *v, amb_diag *d)
{
    char *buf = amb_alloc(ACQ_META_BYTES_MAX + 4 * ACQ_META_MAX, 1);
    int rc = AMB_ENOMEM;
    if (!buf)
        return rc;
    matvar_t *full = NULL;
    if (v->class_type == MAT_C_CHAR) {
        rc = acq_diag_put(d, m->name, 0, 0, -1, "variable 'meta' is not readable text; "
                          "expected \"key: value\" lines");
        if (v->dims && v->rank == 2 && v->dims[0] * v->dims[1] <= ACQ_META_BYTES_MAX + 2 * ACQ_META_MAX
            && (full = Mat_VarRead(m->mat, v->name)) != NULL
            && char_text(full, buf, ACQ_META_BYTES_MAX + 4 * ACQ_META_MAX) == 0)
            rc = meta_lines(m, buf, d);
    } else if (v->class_type == MAT_C_STRUCT) {
        rc = AMB_OK;
        unsigned nf = Mat_VarGetNumberOfFields(v);
        char *const *fn = Mat_VarGetStructFieldnames(v);
        for (unsigned i = 0; i < nf && rc == AMB_OK; i++) {
            matvar_t *f = Mat_VarGetStructFieldByIndex(v, i, 0);
            size_t one;
            if (!f || !fn || !fn[i])
                continue;
            if (f->class_type == MAT_C_CHAR) {
                if (field_text(m, f, buf, ACQ_META_VALUE_MAX) != 0)
                    rc = acq_diag_put(d, m->name, 0, 0, -1, "meta.%s is not one line of text",
                                      fn[i]);
                else
                    rc = put_meta(m, fn[i], strlen(fn[i]), buf, strlen(buf), d);
            } else if (vector_len(f, &one) && one == 1) {
                double x;
                if (scalar_value(m, f, &x) != 0)
                    rc = acq_diag_put(d, m->name, 0, 0, -1, "meta.%s cannot be read", fn[i]);
                else {
                    fmt_number(buf, 64, x);
                    rc = put_meta(m, fn[i], strlen(fn[i]), buf, strlen(buf), d);
                }
            }
        }
    } else {
        rc = acq_diag_put(d, m->name, 0, 0, -1, "variable 'meta' is neither char nor struct; "
                          "expected \"key: value\" text or a struct of values");
    }
    Mat_VarFree(full);
    amb_free(buf);
    return rc;
}

/* [*b, *e) without blanks (and the double quotes ControlDesk puts around names) at
 * either end. */
static void trim(char **b, char **e)
{
    while (*b < *e && (**b == ' ' || **b == '"'))
        (*b)++;
    while (*e > *b && ((*e)[-1] == ' ' || (*e)[-1] == '"'))
        (*e)--;
}

/* A ControlDesk signal name: "Model Root/Sensors/xA" is xA; a trailing [unit] is the unit
 * even with a '/' in it ("Model Root/Sensors/\"speed[rad/s]\"" is speed in rad/s);
 * without one, `unit_field` (Y(k).Unit, NULL if absent) is. Quotes and blanks trimmed. */
static int dspace_name(matsrc *m, const char *text, const char *unit_field, size_t k,
                       acq_channel *ch, amb_diag *d)
{
    char clean[TEXT_MAX];
    size_t n = 0;
    for (const char *s = text; *s && n + 1 < sizeof clean; s++)
        if (*s != '"' && *s != '\n' && *s != '\r')
            clean[n++] = *s;
    clean[n] = '\0';
    char *b = clean, *e = clean + n;
    trim(&b, &e);
    char unit[TEXT_MAX] = "";
    char *br = NULL;
    if (e > b && e[-1] == ']')
        for (char *q = b; q < e - 1; q++)
            if (*q == '[')
                br = q;
    if (br) {
        char *us = br + 1, *ue = e - 1;
        trim(&us, &ue);
        snprintf(unit, sizeof unit, "%.*s", (int)(ue - us), us);
        e = br;
    } else if (unit_field) {
        char tmp[TEXT_MAX];
        snprintf(tmp, sizeof tmp, "%s", unit_field);
        char *us = tmp, *ue = tmp + strlen(tmp);
        trim(&us, &ue);
        if (ue - us >= 2 && *us == '[' && ue[-1] == ']') {
            us++;
            ue--;
            trim(&us, &ue);
        }
        snprintf(unit, sizeof unit, "%.*s", (int)(ue - us), us);
    }
    for (char *q = b; q < e; q++)   /* the last path component */
        if (*q == '/')
            b = q + 1;
    trim(&b, &e);
    *e = '\0';
    if (!*b || strlen(b) >= ACQ_NAME_MAX)
        return acq_diag_put(d, m->name, 0, 0, -1, "signal Y(%zu) name '%.60s' is empty or longer "
                            "than %d bytes", k + 1, text, ACQ_NAME_MAX - 1);
    if (strlen(unit) >= ACQ_UNIT_MAX || acq_channel_set(ch, b, unit) != AMB_OK)
        return acq_diag_put(d, m->name, 0, 0, -1, "signal Y(%zu) '%s': unknown unit '[%.16s]'%s; "
                            "expected %s", k + 1, b, unit, br || !unit_field ? "" : " (its Unit)",
                            acq_channel_known_units());
    return AMB_OK;
}

/* A dSPACE recording: struct with X (time) and Y (signals). 1 if v is one. */
static int is_dspace(matvar_t *v)
{
    if (v->class_type != MAT_C_STRUCT)
        return 0;
    matvar_t *x = Mat_VarGetStructFieldByName(v, "X", 0);
    matvar_t *y = Mat_VarGetStructFieldByName(v, "Y", 0);
    return x && y && x->class_type == MAT_C_STRUCT && y->class_type == MAT_C_STRUCT
           && Mat_VarGetStructFieldByName(x, "Data", 0) && Mat_VarGetStructFieldByName(y, "Data", 0)
           && Mat_VarGetStructFieldByName(y, "Name", 0);
}

static int alloc_chans(matsrc *m, size_t n)
{
    m->chan = amb_calloc(n, sizeof *m->chan);
    m->var = amb_calloc(n, sizeof *m->var);
    return m->chan && m->var ? AMB_OK : AMB_ENOMEM;
}

static int open_dspace(matsrc *m, matvar_t *rec, amb_diag *d)
{
    matvar_t *X = Mat_VarGetStructFieldByName(rec, "X", 0);
    matvar_t *Y = Mat_VarGetStructFieldByName(rec, "Y", 0);
    size_t ny = Mat_VarGetSize(Y) ? Y->dims[0] * Y->dims[1] : 0, n;
    if (ny < 1 || ny >= ACQ_CHAN_MAX)
        return acq_diag_put(d, m->name, 0, 0, -1, "dSPACE recording '%s': %zu signals in Y; "
                            "expected 1 to %d", rec->name, ny, ACQ_CHAN_MAX - 1);
    matvar_t *tv = Mat_VarGetStructFieldByName(X, "Data", 0);
    if (!vector_len(tv, &m->n) || m->n < 1)
        return acq_diag_put(d, m->name, 0, 0, -1, "dSPACE recording '%s': X(1).Data is not a "
                            "real vector; expected the time in s", rec->name);
    int rc = alloc_chans(m, ny + 1);
    if (rc != AMB_OK)
        return rc;
    char text[TEXT_MAX];
    matvar_t *xn = Mat_VarGetStructFieldByName(X, "Name", 0);
    const char *tname = "t";
    if (xn && field_text(m, xn, text, sizeof text) == 0 && text[0] && strlen(text) < ACQ_NAME_MAX
        && !strchr(text, '/') && !strchr(text, '['))
        tname = text;
    acq_channel_set(&m->chan[0], tname, "s");
    m->var[0] = tv;
    for (size_t k = 0; k < ny; k++) {
        matvar_t *nm = Mat_VarGetStructFieldByName(Y, "Name", k);
        matvar_t *dv = Mat_VarGetStructFieldByName(Y, "Data", k);
        if (field_text(m, nm, text, sizeof text) != 0)
            return acq_diag_put(d, m->name, 0, 0, -1, "dSPACE recording '%s': Y(%zu).Name is "
                                "not text; expected the signal's name", rec->name, k + 1);
        matvar_t *uv = Mat_VarGetStructFieldByName(Y, "Unit", k);
        char *unit = NULL;
        if (uv && uv->class_type == MAT_C_CHAR) {
            if (!(unit = amb_alloc(TEXT_MAX, 1)))
                return AMB_ENOMEM;
            if (field_text(m, uv, unit, TEXT_MAX) != 0)
                unit[0] = '\0';
        }
        rc = dspace_name(m, text, unit, k, &m->chan[k + 1], d);
        amb_free(unit);
        if (rc != AMB_OK)
            return rc;
        if (!dv || !vector_len(dv, &n) || n != m->n)
            return acq_diag_put(d, m->name, 0, 0, -1, "dSPACE recording '%s': Y(%zu).Data "
                                "('%s') is not a real vector of %zu samples like X(1).Data",
                                rec->name, k + 1, m->chan[k + 1].name, m->n);
        m->var[k + 1] = dv;
    }
    m->info.nchan = ny + 1;
    m->tcol = 0;
    return AMB_OK;
}

static int open_plain(matsrc *m, amb_diag *d)
{
    size_t nch = 0, n0 = 0, n;
    matvar_t *units = NULL;
    for (size_t i = 0; i < m->nkeep; i++) {
        matvar_t *v = m->keep[i];
        if (!v->name)
            continue;
        if (strcmp(v->name, "units") == 0 && v->class_type == MAT_C_STRUCT)
            units = v;
        else if (strcmp(v->name, "meta") == 0)
            continue;
        else if (vector_len(v, &n) && n >= 2)
            nch++;
    }
    if (nch == 0)
        return acq_diag_put(d, m->name, 0, 0, -1, "no channel variables; expected a dSPACE "
                            "recording (a struct with X and Y) or one numeric vector per channel");
    if (nch > ACQ_CHAN_MAX)
        return acq_diag_put(d, m->name, 0, 0, -1, "%zu channel variables; expected at most %d",
                            nch, ACQ_CHAN_MAX);
    int rc = alloc_chans(m, nch);
    if (rc != AMB_OK)
        return rc;
    size_t c = 0;
    char unit[TEXT_MAX], first[ACQ_NAME_MAX] = "";
    for (size_t i = 0; i < m->nkeep; i++) {
        matvar_t *v = m->keep[i];
        if (!v->name || !strcmp(v->name, "units") || !strcmp(v->name, "meta"))
            continue;
        if (!vector_len(v, &n))
            continue;
        if (n == 1) {   /* a numeric scalar is metadata */
            double x;
            char num[64];
            if (strlen(v->name) < ACQ_META_KEY_MAX && scalar_value(m, v, &x) == 0) {
                fmt_number(num, sizeof num, x);
                if ((rc = put_meta(m, v->name, strlen(v->name), num, strlen(num), d)) != AMB_OK)
                    return rc;
            }
            continue;
        }
        if (c == 0) {
            n0 = n;
            snprintf(first, sizeof first, "%s", v->name);
        } else if (n != n0) {
            return acq_diag_put(d, m->name, 0, 0, -1, "variable '%s' has %zu samples and '%s' "
                                "%zu; expected channels of one length", v->name, n, first, n0);
        }
        unit[0] = '\0';
        matvar_t *u = units ? Mat_VarGetStructFieldByName(units, v->name, 0) : NULL;
        if (u && field_text(m, u, unit, sizeof unit) != 0)
            return acq_diag_put(d, m->name, 0, 0, -1, "units.%s is not text; expected a unit "
                                "such as 'mm'", v->name);
        if (strlen(v->name) >= ACQ_NAME_MAX)
            return acq_diag_put(d, m->name, 0, 0, -1, "variable name '%.40s...' longer than %d",
                                v->name, ACQ_NAME_MAX - 1);
        if (strlen(unit) >= ACQ_UNIT_MAX || acq_channel_set(&m->chan[c], v->name, unit) != AMB_OK)
            return acq_diag_put(d, m->name, 0, 0, -1, "units.%s = '%.16s': unknown unit; "
                                "expected %s", v->name, unit, acq_channel_known_units());
        m->var[c++] = v;
    }
    m->n = n0;
    m->info.nchan = c;
    if (units) {   /* the channels in the order of the units struct (HDF5 lists by name) */
        unsigned nf = Mat_VarGetNumberOfFields(units);
        char *const *fn = Mat_VarGetStructFieldnames(units);
        size_t at = 0;
        for (unsigned f = 0; fn && f < nf; f++)
            for (size_t k = at; k < c; k++)
                if (fn[f] && strcmp(m->chan[k].name, fn[f]) == 0) {
                    acq_channel tc = m->chan[k];
                    matvar_t *tv = m->var[k];
                    memmove(m->chan + at + 1, m->chan + at, (k - at) * sizeof *m->chan);
                    memmove(m->var + at + 1, m->var + at, (k - at) * sizeof *m->var);
                    m->chan[at] = tc;
                    m->var[at++] = tv;
                    break;
                }
    }
    m->tcol = -1;
    for (size_t k = 0; k < c && m->tcol < 0; k++)
        if (m->chan[k].quantity == ACQ_Q_TIME)
            m->tcol = (int)k;
    for (size_t k = 0; k < c && m->tcol < 0; k++)
        if (m->chan[k].quantity == ACQ_Q_NONE && (!strcasecmp(m->chan[k].name, "t")
                                                  || !strcasecmp(m->chan[k].name, "time"))) {
            m->chan[k].quantity = ACQ_Q_TIME;
            m->tcol = (int)k;
        }
    return AMB_OK;
}

static int settle_rate(matsrc *m, amb_diag *d)
{
    const char *fs = acq_info_meta(&m->info, "fs_hz");
    if (fs) {
        double v;
        const char *end;
        if (acq_num_parse(fs, fs + strlen(fs), &v, &end) != ACQ_NUM_OK || *end
            || !(v >= ACQ_FS_MIN) || !(v <= ACQ_FS_MAX))
            return acq_diag_put(d, m->name, 0, 0, -1, "fs_hz '%.40s'; expected a sample rate in "
                                "Hz, 1e-6 to 1e9", fs);
        m->info.fs_hz = v;
    } else {
        if (m->tcol < 0)
            return acq_diag_put(d, m->name, 0, 0, -1, "sample rate missing: no fs_hz in the "
                                "metadata and no time vector; expected one of them");
        if (m->n < 2)
            return acq_diag_put(d, m->name, 0, 0, -1, "sample rate missing: no fs_hz and only "
                                "one sample in the time vector");
        double t0, t1;
        if (read_values(m, m->var[m->tcol], 0, 1, &t0) != 0
            || read_values(m, m->var[m->tcol], m->n - 1, 1, &t1) != 0)
            return acq_diag_put(d, m->name, 0, 0, -1, "cannot read the time vector '%s'",
                                m->chan[m->tcol].name);
        double v = (double)(m->n - 1) / (t1 - t0);
        if (!(v >= ACQ_FS_MIN) || !(v <= ACQ_FS_MAX))
            return acq_diag_put(d, m->name, 0, 0, -1, "sample rate from the time vector is %g "
                                "Hz; expected 1e-6 to 1e9 Hz (time increasing)", v);
        m->info.fs_hz = v;
    }
    if (m->tcol >= 0) {
        m->dt_lo = 0.5 / m->info.fs_hz;
        m->dt_hi = 1.5 / m->info.fs_hz;
    }
    return AMB_OK;
}

static int mat_next(void *impl, acq_block *b, amb_diag *dd)
{
    matsrc *m = impl;
    amb_diag local, *d = dd ? dd : &local;
    if (m->err_rc) {
        *d = m->err;
        return m->err_rc;
    }
    if (m->pos >= m->n)
        return AMB_EOF;
    size_t cnt = m->n - m->pos < m->blk ? m->n - m->pos : m->blk;
    int rc = acq_block_reserve(b, m->info.nchan, cnt);
    if (rc != AMB_OK)
        return rc;
    for (size_t c = 0; c < m->info.nchan; c++) {
        double *x = b->x + c * b->stride;
        if (read_values(m, m->var[c], m->pos, cnt, x) != 0) {
            rc = acq_diag_put(d, m->name, 0, 0, -1, "cannot read samples %zu to %zu of '%s'; "
                              "expected a readable numeric vector", m->pos, m->pos + cnt - 1,
                              m->chan[c].name);
            goto fail;
        }
        const double s = m->chan[c].to_si;
        for (size_t i = 0; i < cnt; i++) {
            x[i] *= s;
            if (!isfinite(x[i]) || ((int)c == m->tcol && !(fabs(x[i]) <= ACQ_TIME_MAX))) {
                rc = acq_diag_put(d, m->name, 0, 0, -1, "NaN or Inf in '%s', sample %zu; "
                                  "expected finite values%s", m->chan[c].name, m->pos + i,
                                  (int)c == m->tcol ? " and |t| <= 1e12 s" : "");
                goto fail;
            }
        }
        if ((int)c == m->tcol)
            for (size_t i = 0; i < cnt; i++) {
                double dt = x[i] - m->prev_t;
                if (m->have_prev && (!(dt > 0) || dt < m->dt_lo || dt > m->dt_hi)) {
                    rc = acq_diag_put(d, m->name, 0, 0, -1, "time %.9g s at sample %zu after "
                                      "%.9g s; expected increasing time in steps of 1/fs = "
                                      "%.9g s (within 50%%)", x[i], m->pos + i, m->prev_t,
                                      1.0 / m->info.fs_hz);
                    goto fail;
                }
                m->prev_t = x[i];
                m->have_prev = 1;
            }
    }
    b->nsamp = cnt;
    b->first = (long long)m->pos;
    b->t0 = m->tcol >= 0 ? b->x[(size_t)m->tcol * b->stride] : (double)m->pos / m->info.fs_hz;
    b->seq = m->seq++;
    b->gap_before = 0;
    m->pos += cnt;
    return AMB_OK;
fail:
    m->err_rc = rc;
    m->err = *d;
    return rc;
}

static void mat_close(void *impl)
{
    matsrc *m = impl;
    if (!m)
        return;
    for (size_t i = 0; i < m->nkeep; i++)
        Mat_VarFree(m->keep[i]);
    amb_free(m->keep);
    amb_free(m->chan);
    amb_free(m->var);
    amb_free(m->tmp);
    acq_meta_release(&m->meta);
    if (m->mat)
        Mat_Close(m->mat);
    amb_free(m);
}

/* The memory limit for compressed v5 variables read whole, bytes: AMBKIT_MAT_MAX_MIB
 * (MiB) from the environment, else ACQ_MAT_MAX_MIB. 0 if the setting is not a number. */
static double whole_limit(void)
{
    const char *e = getenv("AMBKIT_MAT_MAX_MIB");
    double v = ACQ_MAT_MAX_MIB;
    if (e && *e) {
        const char *end;
        if (acq_num_parse(e, e + strlen(e), &v, &end) != ACQ_NUM_OK || *end || !(v > 0))
            return 0;
    }
    return v * 1048576.0;
}

/* A variable the reader needs whole: a struct (a dSPACE recording, units, meta) or a
 * numeric vector of two or more samples (a channel). */
static int wanted(matvar_t *v)
{
    size_t n;
    return v->class_type == MAT_C_STRUCT || (vector_len(v, &n) && n >= 2);
}

/* matio reads the fields of compressed v5 structs only with the whole variable, and
 * re-inflates a compressed vector from its start for every partial read: so compressed
 * variables are read whole, within the memory limit (their uncompressed size, summed). */
static int read_compressed(matsrc *m, amb_diag *d)
{
    double need = 0, limit = whole_limit();
    if (Mat_GetVersion(m->mat) != MAT_FT_MAT5)
        return AMB_OK;   /* v7.3 (HDF5) reads in blocks, compressed or not */
    for (size_t i = 0; i < m->nkeep; i++)
        if (m->keep[i]->compression != MAT_COMPRESSION_NONE && wanted(m->keep[i]))
            need += (double)Mat_VarGetSize(m->keep[i]);
    if (need == 0)
        return AMB_OK;
    if (limit == 0)
        return acq_diag_put(d, m->name, 0, 0, -1, "AMBKIT_MAT_MAX_MIB='%.20s'; expected a "
                            "memory limit in MiB > 0", getenv("AMBKIT_MAT_MAX_MIB"));
    if (need > limit)
        return acq_diag_put(d, m->name, 0, 0, -1, "a compressed (v7) .mat is read whole and this "
                            "one needs %.3g MiB, above the limit of %.3g MiB; expected a "
                            "smaller file, a higher AMBKIT_MAT_MAX_MIB, or the file saved with "
                            "-v7.3 or -v6 (read in blocks)", need / 1048576.0,
                            limit / 1048576.0);
    for (size_t i = 0; i < m->nkeep; i++) {
        matvar_t *v = m->keep[i];
        if (v->compression == MAT_COMPRESSION_NONE || !wanted(v) || !v->name)
            continue;
        matvar_t *w = Mat_VarRead(m->mat, v->name);
        if (!w)
            return acq_diag_put(d, m->name, 0, 0, -1, "cannot read the compressed variable "
                                "'%.60s' whole; expected a readable MAT v5 file", v->name);
        Mat_VarFree(v);
        m->keep[i] = w;
    }
    return AMB_OK;
}

static const acq_backend mat_backend = { "mat", mat_next, mat_close };

int acq_mat_open(const char *path, acq_source **out, amb_diag *diag)
{
    *out = NULL;
    amb_diag_init(diag, path);
    struct stat st;
    if (stat(path, &st) != 0) {
        acq_diag_put(diag, path, 0, 0, -1, "cannot open: %s", strerror(errno));
        return AMB_EIO;
    }
    if (S_ISDIR(st.st_mode)) {
        acq_diag_put(diag, path, 0, 0, -1, "is a directory; expected a log file");
        return AMB_EIO;
    }
    if (st.st_size == 0)
        return acq_diag_put(diag, path, 0, 0, -1, "empty file; expected a MATLAB .mat file");
    Mat_LogInitFunc("ambkit", quiet);
    matsrc *m = amb_calloc(1, sizeof *m);
    if (!m)
        return AMB_ENOMEM;
    snprintf(m->name, sizeof m->name, "%s", path);
    acq_meta_init(&m->meta);
    int rc = AMB_ENOMEM;
    m->keep = amb_calloc(VARS_MAX, sizeof *m->keep);
    m->tmp = amb_alloc(ACQ_BLOCK_SAMPLES, 8);   /* room for any block of one channel */
    if (!m->keep || !m->tmp)
        goto fail;
    m->mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!m->mat) {
        rc = acq_diag_put(diag, path, 0, 0, -1, "not a MATLAB .mat file that matio can open");
        goto fail;
    }
    matvar_t *v, *rec = NULL;
    while ((v = Mat_VarReadNextInfo(m->mat)) != NULL) {
        if (m->nkeep == VARS_MAX) {
            Mat_VarFree(v);
            rc = acq_diag_put(diag, path, 0, 0, -1, "more than %d variables; expected a log",
                              VARS_MAX);
            goto fail;
        }
        m->keep[m->nkeep++] = v;
    }
    if ((rc = read_compressed(m, diag)) != AMB_OK)
        goto fail;
    for (size_t i = 0; i < m->nkeep && !rec; i++)
        if (is_dspace(m->keep[i]))
            rec = m->keep[i];
    for (size_t i = 0; i < m->nkeep; i++)
        if (m->keep[i]->name && strcmp(m->keep[i]->name, "meta") == 0
            && (rc = meta_var(m, m->keep[i], diag)) != AMB_OK)
            goto fail;
    rc = rec ? open_dspace(m, rec, diag) : open_plain(m, diag);
    if (rc != AMB_OK)
        goto fail;
    for (size_t i = 0; i < m->info.nchan; i++)
        for (size_t j = 0; j < i; j++)
            if (strcmp(m->chan[i].name, m->chan[j].name) == 0) {
                rc = acq_diag_put(diag, path, 0, 0, -1, "two channels named '%s'; expected "
                                  "distinct names", m->chan[i].name);
                goto fail;
            }
    m->info.chan = m->chan;
    m->info.time_chan = m->tcol;
    m->info.meta = m->meta.item;
    m->info.nmeta = m->meta.n;
    m->info.nsamp_hint = (long long)m->n;
    m->info.format = "mat";
    m->blk = acq_block_samples(m->info.nchan);
    if ((rc = settle_rate(m, diag)) != AMB_OK)
        goto fail;
    return acq_source_wrap(&mat_backend, m, &m->info, out);
fail:
    mat_close(m);
    return rc;
}
