/* test_acq_chmap.c - a rig's roles resolved against a log: exact names, patterns, units
 * for unitless channels (the values scaled by the unit table's factor, by hand), the
 * rig's names given to the log's channels, and the refusals (no match, two matches, a
 * unit of the wrong kind at the header cell, a channel taken twice); every allocation
 * may fail. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "acq_chmap.h"
#include "acq_test.h"
#include "acq_writer.h"

static const char lab_log[] =
    "# fs_hz: 100\n"
    "time[s],P1 X,P1 Y[um],rotor n,trig[V]\n"
    "0,1.5,2,3000,0\n"
    "0.01,1.5,2,3000,5\n";

static void role(acq_chmap_role *r, const char *name, const char *target, const char *pat,
                 const char *unit, acq_role_kind k)
{
    memset(r, 0, sizeof *r);
    snprintf(r->role, sizeof r->role, "%s", name);
    snprintf(r->target, sizeof r->target, "%s", target);
    snprintf(r->pattern, sizeof r->pattern, "%s", pat);
    snprintf(r->unit, sizeof r->unit, "%s", unit);
    snprintf(r->file, sizeof r->file, "rig.yaml");
    r->kind = k;
    r->given = strcmp(target, pat) != 0 || unit[0];
    r->line = 40;
    r->col = 8;
}

/* The map of the lab log: A.x by exact name with a unit, A.y by pattern, speed with a
 * unit, key by pattern. */
static void lab_map(acq_chmap *m, acq_chmap_role *r)
{
    role(&r[0], "A.x", "xA", "P1 X", "mm", ACQ_ROLE_SENSOR);
    role(&r[1], "A.y", "yA", "P1 ?", "", ACQ_ROLE_SENSOR);
    role(&r[2], "speed", "speed", "*n", "rpm", ACQ_ROLE_SPEED);
    role(&r[3], "key", "key", "tr*", "", ACQ_ROLE_KEY);
    m->n = 4;
    m->role = r;
}

static int open_mapped(const char *text, const acq_chmap *m, acq_source **s, amb_diag *d)
{
    acq_source *raw = NULL;
    int rc = csv_from_text(text, &raw, d);
    if (rc != AMB_OK)
        return rc;
    return acq_chmap_open(m, raw, "mem.csv", s, d);
}

static void test_resolve(void **state)
{
    (void)state;
    acq_chmap m;
    acq_chmap_role r[4];
    lab_map(&m, r);
    acq_source *s = NULL;
    amb_diag d;
    int rc = open_mapped(lab_log, &m, &s, &d);
    if (rc != AMB_OK) {
        print_error("%s\n", d.what);
        fail();
    }
    const acq_info *in = acq_source_info(s);
    static const char *const name[] = { "time", "xA", "yA", "speed", "key" };
    static const char *const unit[] = { "s", "mm", "um", "rpm", "V" };
    for (int c = 0; c < 5; c++) {
        assert_string_equal(in->chan[c].name, name[c]);
        assert_string_equal(in->chan[c].unit, unit[c]);
    }
    assert_int_equal(in->chan[1].quantity, ACQ_Q_LENGTH);
    assert_int_equal(in->chan[3].quantity, ACQ_Q_SPEED);
    assert_true(in->fs_hz == 100.0);
    acq_block b;
    acq_block_init(&b);
    assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
    assert_int_equal(b.nsamp, 2);
    assert_true(fabs(b.x[b.stride] - 1.5e-3) <= 1e-18);                 /* 1.5 mm */
    assert_true(fabs(b.x[2 * b.stride] - 2e-6) <= 1e-21);               /* 2 um (the log's) */
    assert_true(fabs(b.x[3 * b.stride] - 3000 * 2 * M_PI / 60) <= 1e-12);  /* rpm -> rad/s */
    assert_true(b.x[4 * b.stride + 1] == 5.0);
    assert_int_equal(acq_source_next(s, &b, &d), AMB_EOF);
    acq_block_release(&b);
    acq_source_close(s);

    /* nothing to change: the source comes back as it was */
    acq_chmap_role same[1];
    role(&same[0], "A.y", "P1 Y", "P1 Y", "", ACQ_ROLE_SENSOR);
    acq_chmap m1 = { 1, same };
    assert_int_equal(open_mapped(lab_log, &m1, &s, &d), AMB_OK);
    assert_string_equal(acq_source_info(s)->chan[2].name, "P1 Y");
    acq_source_close(s);
}

static void test_refusals(void **state)
{
    (void)state;
    acq_chmap m;
    acq_chmap_role r[4];
    acq_source *s = NULL;
    amb_diag d;
    /* a pattern that matches two channels not taken by exact names ('P1 X' is A.x's) */
    lab_map(&m, r);
    snprintf(r[1].pattern, sizeof r[1].pattern, "*r*");
    assert_int_equal(open_mapped(lab_log, &m, &s, &d), AMB_EINPUT);
    assert_string_equal(d.file, "rig.yaml");
    assert_int_equal(d.line, 40);
    assert_non_null(strstr(d.what, "channels.A.y: '*r*' matches more than one channel of the "
                                   "log ('rotor n' and 'trig')"));
    /* 'P1*' is one: P1 X is taken by its exact name */
    lab_map(&m, r);
    snprintf(r[1].pattern, sizeof r[1].pattern, "P1*");
    assert_int_equal(open_mapped(lab_log, &m, &s, &d), AMB_OK);
    assert_string_equal(acq_source_info(s)->chan[2].name, "yA");
    s = acq_source_close(s);
    /* none */
    lab_map(&m, r);
    snprintf(r[3].pattern, sizeof r[3].pattern, "key");
    assert_int_equal(open_mapped(lab_log, &m, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "channels.key: no channel of mem.csv matches 'key'; "
                                   "expected one of 'P1 X', 'P1 Y', 'rotor n', 'trig'"));
    /* a role not given and not in the log is left for the commands */
    lab_map(&m, r);
    role(&r[3], "key", "key", "key", "", ACQ_ROLE_KEY);
    assert_int_equal(open_mapped(lab_log, &m, &s, &d), AMB_OK);
    s = acq_source_close(s);
    /* one channel for two roles */
    lab_map(&m, r);
    snprintf(r[1].pattern, sizeof r[1].pattern, "P1 X");
    assert_int_equal(open_mapped(lab_log, &m, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "channels.A.y: the log's channel 'P1 X' is already A.x"));
    /* the rig's unit where the log has its own, different */
    lab_map(&m, r);
    snprintf(r[1].unit, sizeof r[1].unit, "mm");
    assert_int_equal(open_mapped(lab_log, &m, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "channels.A.y: unit mm, but the log's channel 'P1 Y'"));
    /* a unit of the wrong kind in the log: at its header cell (line 2, column 17) */
    lab_map(&m, r);
    snprintf(r[2].pattern, sizeof r[2].pattern, "P1 Y");
    r[1].pattern[0] = 'Q';
    r[1].given = 0;
    assert_int_equal(open_mapped(lab_log, &m, &s, &d), AMB_EINPUT);
    assert_string_equal(d.file, "mem.csv");
    assert_int_equal(d.line, 2);
    assert_int_equal(d.col, 14);
    assert_non_null(strstr(d.what, "channel 'P1 Y' is in um (a length), but it is the rig's "
                                   "speed; expected a speed (rad/s, rpm, Hz, kHz)"));
    /* the log's own channel with the name a mapped one is to get */
    lab_map(&m, r);
    snprintf(r[1].target, sizeof r[1].target, "trig");
    role(&r[3], "key", "key", "key", "", ACQ_ROLE_KEY);
    assert_int_equal(open_mapped(lab_log, &m, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "the log has a channel 'trig' of its own"));
    /* the units that fit each kind */
    assert_true(acq_chmap_unit_fits(ACQ_ROLE_SENSOR, "mil"));
    assert_true(acq_chmap_unit_fits(ACQ_ROLE_SENSOR, "mV"));
    assert_false(acq_chmap_unit_fits(ACQ_ROLE_SENSOR, "rpm"));
    assert_true(acq_chmap_unit_fits(ACQ_ROLE_SPEED, "kHz"));
    assert_false(acq_chmap_unit_fits(ACQ_ROLE_KEY, "mm"));
    assert_false(acq_chmap_unit_fits(ACQ_ROLE_KEY, "furlong"));
}

/* Every allocation may fail: AMB_ENOMEM, nothing leaked (ASan), then success. */
static void test_alloc_failures(void **state)
{
    (void)state;
    acq_chmap m;
    acq_chmap_role r[4];
    lab_map(&m, r);
    int ok = 0;
    for (long k = 0; k < 1000 && !ok; k++) {
        acq_source *raw = NULL, *s = NULL;
        amb_diag d;
        if (csv_from_text(lab_log, &raw, &d) != AMB_OK)
            fail();
        amb_alloc_fail_after(k);
        int rc = acq_chmap_open(&m, raw, "mem.csv", &s, &d);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK) {
            ok = 1;
            acq_source_close(s);
        } else {
            assert_int_equal(rc, AMB_ENOMEM);
        }
    }
    assert_true(ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resolve),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_alloc_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
