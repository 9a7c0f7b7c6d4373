/* test_acq_keyworker.c - the key's angle on a worker thread gives what it gives in the
 * caller's thread, to the bit (acq_keyworker.h).
 *
 * Edges of a sampled 0/5 V step key (5 kHz, each edge at the mid-point of its sample
 * interval) on a 10 rad/s^2 ramp from 100 rad/s, with a spurious pulse, a missed pulse,
 * a gap (a break) and the time advanced after every 37 edges, as a reader's blocks
 * would: 9000 edges, more than the worker's queue holds, so the caller also waits on a
 * full queue. Both ways must give the same knots' count and period range, statistics
 * and fault list to the bit (the same calls, only on another thread); and allocation
 * failures (fault injection, k = 0, 1, ... until success) come back as AMB_ENOMEM. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "acq_keyworker.h"

#define FS 5000.0
#define NE 9000

/* The edges (s), in te[0..NE-1]; the index after which the gap falls in *gap. */
static void make_edges(double *te, size_t *gap)
{
    size_t n = 0;
    for (long k = 0; n < NE; k++) {
        /* theta = 100 t + 5 t^2 = 2 pi k */
        double t = (-100.0 + sqrt(1e4 + 20.0 * 2.0 * M_PI * (double)k)) / 10.0 + 0.01234;
        double tq = (floor(t * FS) + 0.5) / FS;     /* the step's sample, mid-point */
        if (k == 1500)
            continue;                               /* a missed pulse */
        te[n++] = tq;
        if (k == 3000 && n < NE)
            te[n++] = tq + 40.0 / FS;               /* a spurious one */
    }
    *gap = 6000;
}

typedef struct outcome {
    acq_keyworker_periods per;
    acq_angle_stats st;
    size_t nfault;
    acq_key_fault fault[8];
} outcome;

static int run(const double *te, size_t gap, int threaded, outcome *o)
{
    acq_angle_params p = { ACQ_ANGLE_KEY, FS, 0.0, 0.0, 3000.0, 0.0 };
    acq_keyworker *w = NULL;
    int rc = acq_keyworker_create(&p, threaded, &w);
    for (size_t i = 0; i < NE && rc == AMB_OK; i += 37) {
        size_t n = i + 37 <= NE ? 37 : NE - i;
        if (i <= gap && gap < i + n) {              /* the gap: edges before, break, after */
            rc = acq_keyworker_edges(w, te + i, gap - i);
            if (rc == AMB_OK)
                rc = acq_keyworker_break(w);
            if (rc == AMB_OK)
                rc = acq_keyworker_edges(w, te + gap, i + n - gap);
        } else {
            rc = acq_keyworker_edges(w, te + i, n);
        }
        if (rc == AMB_OK)
            rc = acq_keyworker_advance(w, te[i + n - 1] + 1e-4);
    }
    if (rc == AMB_OK)
        rc = acq_keyworker_finish(w);
    if (rc == AMB_OK) {
        memset(o, 0, sizeof *o);
        acq_keyworker_periods_get(w, &o->per);
        acq_angle_stats_get(acq_keyworker_angle(w), &o->st);
        const acq_key_fault *f = acq_angle_faults(acq_keyworker_angle(w), &o->nfault);
        memcpy(o->fault, f, (o->nfault < 8 ? o->nfault : 8) * sizeof *f);
    }
    acq_keyworker_free(w);
    return rc;
}

static void test_same_both_ways(void **state)
{
    (void)state;
    static double te[NE];
    size_t gap;
    make_edges(te, &gap);
    outcome a, b;
    assert_int_equal(run(te, gap, 0, &a), AMB_OK);
    assert_int_equal(run(te, gap, 1, &b), AMB_OK);
    /* the log's content: one missed, one spurious, a break; about 9000 revolutions */
    assert_true(a.st.nfault[ACQ_KEY_MISSED] == 1 && a.st.nfault[ACQ_KEY_SPURIOUS] == 1);
    assert_true(a.st.nbreak == 1);
    assert_true(a.per.nperiods > 8900 && a.per.nperiods < NE);
    assert_true(a.per.period_min > 0 && a.per.period_max < 2.0 * M_PI / 100.0);
    /* the same to the bit */
    assert_memory_equal(&a.per, &b.per, sizeof a.per);
    assert_memory_equal(&a.st, &b.st, sizeof a.st);
    assert_int_equal(a.nfault, b.nfault);
    assert_memory_equal(a.fault, b.fault, sizeof a.fault);
}

static void test_fault_injection(void **state)
{
    (void)state;
    static double te[NE];
    size_t gap;
    make_edges(te, &gap);
    for (int threaded = 0; threaded < 2; threaded++) {
        int ok = 0;
        for (long f = 0; f < 200 && !ok; f++) {
            outcome o;
            amb_alloc_fail_after(f);
            int rc = run(te, gap, threaded, &o);
            amb_alloc_fail_after(-1);
            assert_true(rc == AMB_OK || rc == AMB_ENOMEM);
            ok = rc == AMB_OK;
        }
        assert_true(ok);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_both_ways),
        cmocka_unit_test(test_fault_injection),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
