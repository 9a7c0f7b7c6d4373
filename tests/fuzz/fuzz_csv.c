/* fuzz_csv.c - libFuzzer target: the CSV reader on any bytes, from memory.
 * Must never crash, leak or allocate much (scripts/fuzz.sh sets -malloc_limit_mb), and
 * whatever it delivers must hold: finite values, blocks within their limits, sample
 * numbers in order. Short inputs also go through the number parser (its bounded and its
 * padded form), compared bit for bit with strtod whenever the parser takes them whole.
 * Every other input goes through a rig's channel map too (patterns, units for unitless
 * columns, renames). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "acq_chmap.h"
#include "acq_csv.h"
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
