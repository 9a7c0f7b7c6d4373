/* acq_amb.c - .amb header and block codec (layout in docs/logs.md and acq_amb.h).
 * No file I/O here: bytes in, structs out, and back. */
#include "acq_amb.h"

#include <math.h>
#include <string.h>
#include <isa-l/crc.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

static const unsigned char blk_magic[4] = { 'A', 'B', 'L', 'K' };
static const unsigned char end_magic[4] = { 'A', 'E', 'N', 'D' };

static uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint64_t get64(const unsigned char *p)
{
    return (uint64_t)get32(p) | (uint64_t)get32(p + 4) << 32;
}

static double getf64(const unsigned char *p)
{
    uint64_t u = get64(p);
    double v;
    memcpy(&v, &u, sizeof v);
    return v;
}

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static void put64(unsigned char *p, uint64_t v)
{
    put32(p, (uint32_t)v);
    put32(p + 4, (uint32_t)(v >> 32));
}

static void putf64(unsigned char *p, double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    put64(p, u);
}

void acq_amb_put_f32(unsigned char *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    put32(p, u);
}

float acq_amb_get_f32(const unsigned char *p)
{
    uint32_t u = get32(p);
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define AMB_X86_UPPER 1
/* ISA-L's CRC runs AVX-512 code on the CPUs that have it and returns with the upper
 * halves of the vector registers dirty; until a vzeroupper, every SSE instruction of the
 * code that follows (this program is built for plain x86-64) paid for it: measured on
 * an AMD EPYC (Zen 4), the key fit after an .amb block ran 3.5x slower (`ambkit info`
 * on 115 MB of .amb: 0.67 s of CPU without the vzeroupper, 0.19 s with it). */
__attribute__((target("avx"))) static void clear_upper(void)
{
    __asm__ volatile("vzeroupper" ::: "memory");
}
#endif

/* The CRC-32 of zlib and gzip, by ISA-L's folded (carry-less multiply) form: tens of
 * GB/s, against zlib's 1.5 GB/s; the same numbers (tests/unit/test_acq_amb.c checks). */
static uint32_t crc_of(const unsigned char *p, size_t n)
{
    uint32_t c = crc32_gzip_refl(0, p, (uint64_t)n);
#ifdef AMB_X86_UPPER
    if (__builtin_cpu_supports("avx"))
        clear_upper();
#endif
    return c;
}

int acq_amb_prefix_decode(const unsigned char *p, size_t *len, amb_diag *d)
{
    if (memcmp(p, ACQ_AMB_MAGIC, 8) != 0)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "not an .amb log (the first 8 bytes are not the .amb magic)");
    uint32_t ver = get32(p + 8);
    if (ver != ACQ_AMB_VERSION)
        return acq_diag_put(d, NULL, 0, 0, -1, ".amb version %u; expected version %u",
                            (unsigned)ver, ACQ_AMB_VERSION);
    uint32_t n = get32(p + 12);
    if (n < ACQ_AMB_FIXED_LEN + 3 + ACQ_AMB_CRC_LEN || n > ACQ_AMB_HEADER_MAX)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "header length %u bytes; expected %u to %u (damaged header?)",
                            (unsigned)n, ACQ_AMB_FIXED_LEN + 3 + ACQ_AMB_CRC_LEN,
                            ACQ_AMB_HEADER_MAX);
    *len = n;
    return AMB_OK;
}

acq_amb_header *acq_amb_header_free(acq_amb_header *h)
{
    if (h) {
        amb_free(h->col);
        amb_free(h->scale);
        amb_free(h->chan);
        acq_meta_release(&h->meta);
    }
    return amb_free(h);
}

/* A cursor over the variable part of the header; every take checks the bytes left. */
typedef struct cursor {
    const unsigned char *p, *e;
} cursor;

static int take(cursor *c, size_t n, const unsigned char **out)
{
    if ((size_t)(c->e - c->p) < n)
        return 0;
    *out = c->p;
    c->p += n;
    return 1;
}

/* A string of len bytes: no NUL, no control characters. */
static int clean_text(const unsigned char *s, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (s[i] < 0x20 || s[i] == 0x7f)
            return 0;
    return 1;
}

int acq_amb_header_decode(const unsigned char *buf, size_t len, acq_amb_header **out,
                          amb_diag *d)
{
    *out = NULL;
    size_t hlen;
    int rc = acq_amb_prefix_decode(buf, &hlen, d);
    if (rc != AMB_OK)
        return rc;
    if (hlen != len)
        return acq_diag_put(d, NULL, 0, 0, -1, "header length %zu; expected %zu", len, hlen);
    uint32_t crc = get32(buf + len - ACQ_AMB_CRC_LEN);
    if (crc_of(buf, len - ACQ_AMB_CRC_LEN) != crc)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "header damaged (CRC mismatch); expected an intact .amb header");
    uint32_t nchan = get32(buf + 16);
    int32_t tch = (int32_t)get32(buf + 20);
    double fs = getf64(buf + 24);
    uint32_t bmax = get32(buf + 32), nmeta = get32(buf + 36);
    uint32_t flags = get32(buf + 40), resv = get32(buf + 44);
    if (nchan < 1 || nchan > ACQ_CHAN_MAX)
        return acq_diag_put(d, NULL, 0, 0, -1, "header: %u channels; expected 1 to %d",
                            (unsigned)nchan, ACQ_CHAN_MAX);
    /* Each channel takes at least 3 bytes: a count this header cannot hold is caught
     * before the channel table is allocated. */
    if ((size_t)nchan * 3 > len - ACQ_AMB_FIXED_LEN - ACQ_AMB_CRC_LEN)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "header: %u channels do not fit in %zu bytes", (unsigned)nchan, len);
    if (tch < -1 || tch >= (int32_t)nchan)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "header: time channel %d; expected -1 or 0 to %u", (int)tch,
                            (unsigned)nchan - 1);
    size_t nstored = nchan - (tch >= 0);
    if (nstored < 1)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "header: only a time channel; expected at least one stored channel");
    if (!(fs >= ACQ_FS_MIN) || !(fs <= ACQ_FS_MAX))
        return acq_diag_put(d, NULL, 0, 0, -1, "header: sample rate %g Hz; expected 1e-6 to 1e9",
                            fs);
    if (bmax < 1 || bmax > ACQ_BLOCK_SAMPLES || (size_t)bmax * nstored > ACQ_BLOCK_VALUES)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "header: %u samples per block for %zu channels; expected at most "
                            "%d and at most %d values", (unsigned)bmax, nstored,
                            ACQ_BLOCK_SAMPLES, ACQ_BLOCK_VALUES);
    if (nmeta > ACQ_META_MAX)
        return acq_diag_put(d, NULL, 0, 0, -1, "header: %u metadata items; expected at most %d",
                            (unsigned)nmeta, ACQ_META_MAX);
    if (flags != 0 || resv != 0)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "header: flags %#x; expected 0 (a newer ambkit wrote this file?)",
                            (unsigned)flags);

    acq_amb_header *h = amb_calloc(1, sizeof *h);
    if (!h)
        return AMB_ENOMEM;
    acq_meta_init(&h->meta);
    h->chan = amb_calloc(nchan, sizeof *h->chan);
    if (!h->chan) {
        rc = AMB_ENOMEM;
        goto fail;
    }
    cursor c = { buf + ACQ_AMB_FIXED_LEN, buf + len - ACQ_AMB_CRC_LEN };
    for (uint32_t i = 0; i < nchan; i++) {
        const unsigned char *n, *s, *u, *ul;
        if (!take(&c, 1, &n) || n[0] < 1 || n[0] >= ACQ_NAME_MAX || !take(&c, n[0], &s)
            || !clean_text(s, n[0]) || !take(&c, 1, &ul) || ul[0] >= ACQ_UNIT_MAX
            || !take(&c, ul[0], &u) || !clean_text(u, ul[0])) {
            rc = acq_diag_put(d, NULL, 0, 0, -1,
                              "header: channel %u name or unit cut short or out of limits", (unsigned)i + 1);
            goto fail;
        }
        char nm[ACQ_NAME_MAX], un[ACQ_UNIT_MAX];
        memcpy(nm, s, n[0]);
        nm[n[0]] = '\0';
        memcpy(un, u, ul[0]);
        un[ul[0]] = '\0';
        if (acq_channel_set(&h->chan[i], nm, un) != AMB_OK) {
            rc = acq_diag_put(d, NULL, 0, 0, -1, "header: unknown unit '[%s]' of channel '%s'; "
                              "expected %s", un, nm, acq_channel_known_units());
            goto fail;
        }
        for (uint32_t j = 0; j < i; j++)
            if (strcmp(h->chan[j].name, nm) == 0) {
                rc = acq_diag_put(d, NULL, 0, 0, -1, "header: channel name '%s' given twice", nm);
                goto fail;
            }
    }
    if (tch >= 0)
        h->chan[tch].quantity = ACQ_Q_TIME;
    for (uint32_t i = 0; i < nmeta; i++) {
        const unsigned char *kl, *k, *vl, *v;
        if (!take(&c, 1, &kl) || !take(&c, kl[0], &k) || !take(&c, 2, &vl)
            || !take(&c, (size_t)vl[0] | (size_t)vl[1] << 8, &v)) {
            rc = acq_diag_put(d, NULL, 0, 0, -1, "header: metadata item %u cut short",
                              (unsigned)i + 1);
            goto fail;
        }
        char why[160];
        rc = acq_meta_add(&h->meta, (const char *)k, kl[0], (const char *)v,
                          (size_t)vl[0] | (size_t)vl[1] << 8, why, sizeof why);
        if (rc == AMB_EINPUT) {
            acq_diag_put(d, NULL, 0, 0, -1, "header: metadata item %u: %s", (unsigned)i + 1, why);
            goto fail;
        }
        if (rc != AMB_OK)
            goto fail;
    }
    if (c.p != c.e) {
        rc = acq_diag_put(d, NULL, 0, 0, -1, "header: %zu bytes left over after the metadata",
                          (size_t)(c.e - c.p));
        goto fail;
    }
    h->col = amb_alloc(nstored, sizeof *h->col);
    h->scale = amb_alloc(nstored, sizeof *h->scale);
    if (!h->col || !h->scale) {
        rc = AMB_ENOMEM;
        goto fail;
    }
    for (size_t j = 0, k = 0; j < nchan; j++)
        if ((int32_t)j != tch) {
            h->col[k] = j;
            h->scale[k++] = h->chan[j].to_si;
        }
    h->nstored = nstored;
    h->block_max = bmax;
    h->header_len = len;
    h->info.nchan = nchan;
    h->info.chan = h->chan;
    h->info.time_chan = tch;
    h->info.fs_hz = fs;
    h->info.nsamp_hint = -1;
    h->info.nmeta = h->meta.n;
    h->info.meta = h->meta.item;
    h->info.format = "amb";
    *out = h;
    return AMB_OK;
fail:
    acq_amb_header_free(h);
    return rc;
}

size_t acq_amb_block_len(size_t nstored, size_t nsamp)
{
    return ACQ_AMB_BLOCK_HEAD_LEN + 4 * nstored * nsamp + ACQ_AMB_CRC_LEN;
}

int acq_amb_head_decode(const acq_amb_header *h, const unsigned char *p, long index,
                        acq_amb_head *out, amb_diag *d)
{
    memset(out, 0, sizeof *out);
    int end = memcmp(p, end_magic, 4) == 0;
    if (!end && memcmp(p, blk_magic, 4) != 0)
        return acq_diag_put(d, NULL, 0, 0, index,
                            "block head damaged (no ABLK/AEND mark); expected a block");
    out->end = end;
    out->seq = get32(p + 4);
    uint64_t first = get64(p + 8);
    uint32_t n = get32(p + 16), flags = get32(p + 20);
    out->t0 = getf64(p + 24);
    if (first > (uint64_t)ACQ_AMB_FIRST_MAX)
        return acq_diag_put(d, NULL, 0, 0, index, "block head damaged (first sample %llu)",
                            (unsigned long long)first);
    out->first = (long long)first;
    if (flags != 0)
        return acq_diag_put(d, NULL, 0, 0, index, "block head damaged (flags %#x; expected 0)",
                            (unsigned)flags);
    if (end) {
        if (n != 0)
            return acq_diag_put(d, NULL, 0, 0, index, "end marker damaged (count %u)",
                                (unsigned)n);
        out->len = ACQ_AMB_END_LEN;
        return AMB_OK;
    }
    if (n < 1 || n > h->block_max)
        return acq_diag_put(d, NULL, 0, 0, index,
                            "block head damaged (%u samples; expected 1 to %zu)", (unsigned)n,
                            h->block_max);
    if (!(fabs(out->t0) <= ACQ_TIME_MAX))
        return acq_diag_put(d, NULL, 0, 0, index, "block head damaged (start time %g s; expected "
                            "|t| <= 1e12 s)", out->t0);
    out->nsamp = n;
    out->len = acq_amb_block_len(h->nstored, n);
    return AMB_OK;
}

int acq_amb_end_check(const unsigned char *buf, long index, amb_diag *d)
{
    if (crc_of(buf, ACQ_AMB_BLOCK_HEAD_LEN) != get32(buf + ACQ_AMB_BLOCK_HEAD_LEN))
        return acq_diag_put(d, NULL, 0, 0, index, "end marker damaged (CRC mismatch)");
    return AMB_OK;
}

/* The frames at q (n frames of h->nstored float32) into the channels' rows of x (doubles,
 * rows of `stride`), each value times its channel's factor to SI. No branch per value:
 * a float's exponent bits all set means NaN or Inf, collected into the returned flag and
 * looked for only when it is set. The values are those of (double)v * scale in any
 * order, so every path gives the same bits. */
static uint32_t frames_scalar(const acq_amb_header *h, const unsigned char *q, size_t n,
                              double *x, size_t stride)
{
    uint32_t bad = 0;
    const size_t step = 4 * h->nstored;
    for (size_t k = 0; k < h->nstored; k++) {   /* channel by channel: the block is in cache */
        double *restrict xk = x + h->col[k] * stride;
        const double s = h->scale[k];
        const unsigned char *qk = q + 4 * k;
        uint32_t bk = 0;
        for (size_t i = 0; i < n; i++, qk += step) {
            uint32_t u = get32(qk);
            float v;
            memcpy(&v, &u, sizeof v);
            bk |= (u & 0x7f800000u) == 0x7f800000u;
            xk[i] = (double)v * s;
        }
        bad |= bk;
    }
    return bad;
}

#if defined(__SSE2__)
/* Four channels of two frames a step: two 16-byte loads, interleaved (unpacklo/hi) so
 * that each half holds one channel's two samples, converted, scaled and stored 16 bytes
 * at once: a third of the scalar loop's instructions. Channels past the last group of
 * four are done by a group that ends at the last channel (its first ones again, to the
 * same values); fewer than four channels, and an odd last frame, go the scalar way. */
static uint32_t frames_to_si(const acq_amb_header *h, const unsigned char *q, size_t n,
                             double *x, size_t stride)
{
    const size_t ns = h->nstored, step = 4 * ns, n2 = n & ~(size_t)1;
    if (ns < 4)
        return frames_scalar(h, q, n, x, stride);
    const __m128i expo = _mm_set1_epi32(0x7f800000);
    __m128i badv = _mm_setzero_si128();
    for (size_t g = 0; g < ns; g += 4) {
        size_t k = g + 4 <= ns ? g : ns - 4;
        double *restrict x0 = x + h->col[k] * stride, *restrict x1 = x + h->col[k + 1] * stride;
        double *restrict x2 = x + h->col[k + 2] * stride, *restrict x3 = x + h->col[k + 3] * stride;
        const __m128d s0 = _mm_set1_pd(h->scale[k]), s1 = _mm_set1_pd(h->scale[k + 1]);
        const __m128d s2 = _mm_set1_pd(h->scale[k + 2]), s3 = _mm_set1_pd(h->scale[k + 3]);
        const unsigned char *qk = q + 4 * k;
        for (size_t i = 0; i < n2; i += 2, qk += 2 * step) {
            __m128 a = _mm_loadu_ps((const float *)(const void *)qk);
            __m128 c = _mm_loadu_ps((const float *)(const void *)(qk + step));
            badv = _mm_or_si128(badv, _mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(a), expo), expo));
            badv = _mm_or_si128(badv, _mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(c), expo), expo));
            __m128 lo = _mm_unpacklo_ps(a, c), hi = _mm_unpackhi_ps(a, c);   /* a0 c0 a1 c1, a2 c2 a3 c3 */
            _mm_storeu_pd(x0 + i, _mm_mul_pd(_mm_cvtps_pd(lo), s0));
            _mm_storeu_pd(x1 + i, _mm_mul_pd(_mm_cvtps_pd(_mm_movehl_ps(lo, lo)), s1));
            _mm_storeu_pd(x2 + i, _mm_mul_pd(_mm_cvtps_pd(hi), s2));
            _mm_storeu_pd(x3 + i, _mm_mul_pd(_mm_cvtps_pd(_mm_movehl_ps(hi, hi)), s3));
        }
    }
    uint32_t bad = (uint32_t)_mm_movemask_epi8(badv) != 0;
    if (n2 < n)   /* the odd last frame, every channel */
        bad |= frames_scalar(h, q + n2 * step, 1, x + n2, stride);
    return bad;
}
#else
static uint32_t frames_to_si(const acq_amb_header *h, const unsigned char *q, size_t n,
                             double *x, size_t stride)
{
    return frames_scalar(h, q, n, x, stride);
}
#endif

int acq_amb_block_decode(const acq_amb_header *h, const acq_amb_head *hd,
                         const unsigned char *buf, long index, acq_block *b, amb_diag *d)
{
    size_t body = hd->len - ACQ_AMB_CRC_LEN;
    if (crc_of(buf, body) != get32(buf + body))
        return acq_diag_put(d, NULL, 0, 0, index, "block damaged (CRC mismatch)");
    size_t nch = h->info.nchan, n = hd->nsamp, ns = h->nstored;
    int rc = acq_block_reserve(b, nch, n);
    if (rc != AMB_OK)
        return rc;
    const unsigned char *q = buf + ACQ_AMB_FRAMES_OFFSET;
    int tch = h->info.time_chan;
    if (tch >= 0) {
        double *t = b->x + (size_t)tch * b->stride, dt = 1.0 / h->info.fs_hz;
        for (size_t i = 0; i < n; i++)
            t[i] = hd->t0 + (double)i * dt;
    }
    uint32_t bad = frames_to_si(h, q, n, b->x, b->stride);
    if (bad)
        for (size_t k = 0; k < ns; k++) {
            const double *x = b->x + h->col[k] * b->stride;
            for (size_t i = 0; i < n; i++)
                if (!isfinite(x[i]))
                    return acq_diag_put(d, NULL, 0, 0, index,
                                        "NaN or Inf in channel '%s', sample %lld; expected "
                                        "finite values", h->chan[h->col[k]].name,
                                        hd->first + (long long)i);
        }
    b->nsamp = n;
    b->first = hd->first;
    b->t0 = hd->t0;
    b->seq = hd->seq;
    b->gap_before = 0;
    return AMB_OK;
}

/* Bytes a string of the header takes, or 0 if it is out of limits. */
static int text_ok(const char *s, size_t max)
{
    size_t n = strlen(s);
    return n < max && clean_text((const unsigned char *)s, n);
}

int acq_amb_header_encode(const acq_writer_spec *spec, size_t block_max,
                          unsigned char **buf, size_t *len, amb_diag *d)
{
    *buf = NULL;
    *len = 0;
    size_t nch = spec->nchan, nstored = nch - (spec->time_chan >= 0);
    if (nch < 1 || nch > ACQ_CHAN_MAX || spec->time_chan < -1 || spec->time_chan >= (int)nch
        || nstored < 1)
        return acq_diag_put(d, NULL, 0, 0, -1,
                            "%zu channels (time channel %d); expected 1 to %d and one besides time",
                            nch, spec->time_chan, ACQ_CHAN_MAX);
    if (!(spec->fs_hz >= ACQ_FS_MIN) || !(spec->fs_hz <= ACQ_FS_MAX))
        return acq_diag_put(d, NULL, 0, 0, -1, "sample rate %g Hz; expected 1e-6 to 1e9",
                            spec->fs_hz);
    if (block_max < 1 || block_max > ACQ_BLOCK_SAMPLES || block_max * nstored > ACQ_BLOCK_VALUES)
        return AMB_EINTERNAL;
    if (spec->nmeta > ACQ_META_MAX)
        return acq_diag_put(d, NULL, 0, 0, -1, "%zu metadata items; expected at most %d",
                            spec->nmeta, ACQ_META_MAX);
    size_t n = ACQ_AMB_FIXED_LEN + ACQ_AMB_CRC_LEN, mbytes = 0;
    for (size_t i = 0; i < nch; i++) {
        const acq_channel *ch = &spec->chan[i];
        if (!ch->name[0] || !text_ok(ch->name, ACQ_NAME_MAX) || !text_ok(ch->unit, ACQ_UNIT_MAX))
            return acq_diag_put(d, NULL, 0, 0, -1, "channel %zu: name or unit out of limits",
                                i + 1);
        n += 2 + strlen(ch->name) + strlen(ch->unit);
    }
    for (size_t i = 0; i < spec->nmeta; i++) {
        const acq_meta_item *m = &spec->meta[i];
        if (!m->key[0] || !text_ok(m->key, ACQ_META_KEY_MAX) || strchr(m->key, ':')
            || strlen(m->value) >= ACQ_META_VALUE_MAX || strpbrk(m->value, "\r\n"))
            return acq_diag_put(d, NULL, 0, 0, -1,
                                "metadata item '%.40s': key or value out of limits", m->key);
        mbytes += strlen(m->key) + strlen(m->value);
        n += 3 + strlen(m->key) + strlen(m->value);
    }
    if (mbytes > ACQ_META_BYTES_MAX || n > ACQ_AMB_HEADER_MAX)
        return acq_diag_put(d, NULL, 0, 0, -1, "metadata of %zu bytes; expected at most %d",
                            mbytes, ACQ_META_BYTES_MAX);
    unsigned char *p = amb_calloc(n, 1);
    if (!p)
        return AMB_ENOMEM;
    memcpy(p, ACQ_AMB_MAGIC, 8);
    put32(p + 8, ACQ_AMB_VERSION);
    put32(p + 12, (uint32_t)n);
    put32(p + 16, (uint32_t)nch);
    put32(p + 20, (uint32_t)(int32_t)spec->time_chan);
    putf64(p + 24, spec->fs_hz);
    put32(p + 32, (uint32_t)block_max);
    put32(p + 36, (uint32_t)spec->nmeta);
    size_t k = ACQ_AMB_FIXED_LEN;
    for (size_t i = 0; i < nch; i++) {
        const acq_channel *ch = &spec->chan[i];
        size_t a = strlen(ch->name), u = strlen(ch->unit);
        p[k++] = (unsigned char)a;
        memcpy(p + k, ch->name, a);
        k += a;
        p[k++] = (unsigned char)u;
        memcpy(p + k, ch->unit, u);
        k += u;
    }
    for (size_t i = 0; i < spec->nmeta; i++) {
        size_t a = strlen(spec->meta[i].key), v = strlen(spec->meta[i].value);
        p[k++] = (unsigned char)a;
        memcpy(p + k, spec->meta[i].key, a);
        k += a;
        p[k++] = (unsigned char)v;
        p[k++] = (unsigned char)(v >> 8);
        memcpy(p + k, spec->meta[i].value, v);
        k += v;
    }
    put32(p + k, crc_of(p, k));
    *buf = p;
    *len = n;
    return AMB_OK;
}

static void seal(unsigned char *buf, const unsigned char magic[4], uint32_t seq,
                 long long first, size_t nsamp, double t0, size_t body)
{
    memcpy(buf, magic, 4);
    put32(buf + 4, seq);
    put64(buf + 8, (uint64_t)first);
    put32(buf + 16, (uint32_t)nsamp);
    put32(buf + 20, 0);
    putf64(buf + 24, t0);
    put32(buf + body, crc_of(buf, body));
}

void acq_amb_block_seal(unsigned char *buf, uint32_t seq, long long first, size_t nsamp,
                        double t0, size_t nstored)
{
    seal(buf, blk_magic, seq, first, nsamp, t0,
         acq_amb_block_len(nstored, nsamp) - ACQ_AMB_CRC_LEN);
}

void acq_amb_end_encode(unsigned char *buf, uint32_t nblocks, long long nsamp)
{
    seal(buf, end_magic, nblocks, nsamp, 0, 0.0, ACQ_AMB_BLOCK_HEAD_LEN);
}
