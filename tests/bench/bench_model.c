/* bench_model.c - one measurement of the model benchmark (run by bench_model.sh, one
 * process per measurement so that the peak memory is the measurement's own):
 *     bench_model modes K        first 10 free-free modes of the rig refined K times
 *     bench_model resp K SOLVER  1X unbalance response at 500 speeds (SOLVER: sparse
 *                                (KLU on AMBKIT_THREADS workers, default 2), sparse1
 *                                (KLU, one), sparse-umfpack (the former path), modal,
 *                                dense)
 *     bench_model sim            a 20 s run-up of the 14-element rig at 5 kHz
 * Prints "elements seconds detail". */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "amb_base.h"
#include "bath_fixture.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "fe_modes.h"
#include "rotor_refine.h"
#include "simulate.h"
#include "unbalance_resp.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    model_test_blas_single();
    if (argc < 2)
        return 1;
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    size_t k = argc > 2 ? (size_t)atol(argv[2]) : 1;
    rotor_desc *d = NULL;
    if (rotor_refine_create(&f.d, k, &d) != AMB_OK)
        return 3;
    double t0 = now();
    fe_model *m = NULL;
    if (fe_model_create(d, &m, NULL) != AMB_OK)
        return 3;
    double t_asm = now() - t0;
    int rc = AMB_OK;
    char detail[200] = "";
    if (strcmp(argv[1], "modes") == 0) {
        fe_modes_opts o = { 0 };
        o.kind = CLOSED_LOOP_FREE;
        o.count = 10;
        fe_modes *r = NULL;
        rc = fe_modes_compute(m, NULL, &o, &r, NULL);
        if (rc == AMB_OK) {
            double w3 = 0;
            for (size_t q = 0; q < r->nmode; q++)
                if (r->mode[q].group == 3) {
                    w3 = r->mode[q].wd;
                    break;
                }
            snprintf(detail, sizeof detail, "mode3 %.10f rad/s, %s, assembly %.3f s", w3,
                     r->method, t_asm);
        }
        fe_modes_free(r);
    } else if (strcmp(argv[1], "resp") == 0) {
        const char *sv = argc > 3 ? argv[3] : "sparse";
        /* sparse: KLU on AMBKIT_THREADS workers (default 2); sparse1: one */
        const char *th = getenv("AMBKIT_THREADS");
        unbalance_resp_opts o = { NULL, 0, strcmp(sv, "dense") == 0 ? 1 :
                                  strcmp(sv, "modal") == 0 ? 3 : 2, 0, 0,
                                  strcmp(sv, "sparse-umfpack") == 0,
                                  strcmp(sv, "sparse") == 0 ? (th ? (size_t)atol(th) : 2) : 1 };
        fe_damping *dm = NULL;
        unbalance_resp *p = NULL;
        unbalance_resp_work *w = NULL;
        rc = fe_damping_create(m, &d->damping, 16, &dm, NULL);
        if (rc == AMB_OK)
            rc = unbalance_resp_create(m, dm, &o, &p, NULL);
        if (rc == AMB_OK)
            rc = unbalance_resp_work_create(p, &w);
        rotor_unbalance u = { 1 * k, 7e-3, 0.035, 0 };
        double om[500];
        for (int q = 0; q < 500; q++)
            om[q] = 2.0 * (q + 1);
        double complex *X = malloc(500 * 4 * sizeof *X);
        if (rc == AMB_OK)
            rc = unbalance_resp_eval(p, w, NULL, &u, 1, om, 500, X);
        if (rc == AMB_OK)
            snprintf(detail, sizeof detail, "%s, |xA| at 420 rad/s %.12e m", sv,
                     cabs(X[209 * 4]));
        free(X);
        unbalance_resp_work_free(w);
        unbalance_resp_free(p);
        fe_damping_free(dm);
    } else if (strcmp(argv[1], "sim") == 0) {
        fe_damping *dm = NULL;
        simulate *s = NULL;
        rc = fe_damping_create(m, &d->damping, 0, &dm, NULL);
        rotor_unbalance u[2] = { { 1, 7e-3, 0.035, 0 }, { 13, 5e-3, 0.035, 2.0 } };
        simulate_opts o = { 0 };
        o.fs_hz = 5000;
        o.duration = 20;
        o.w0 = 200;
        o.w1 = 600;
        o.unb = u;
        o.nunb = 2;
        if (rc == AMB_OK)
            rc = simulate_create(m, dm, &o, &s, NULL);
        acq_block b;
        acq_block_init(&b);
        long long n = 0;
        while (rc == AMB_OK && (rc = simulate_next(s, 4096, &b)) == AMB_OK)
            n += (long long)b.nsamp;
        if (rc == AMB_EOF) {
            rc = AMB_OK;
            snprintf(detail, sizeof detail, "%lld samples, %zu states", n,
                     simulate_get_info(s)->nstate);
        }
        acq_block_release(&b);
        simulate_free(s);
        fe_damping_free(dm);
    } else {
        return 1;
    }
    double t = now() - t0;
    printf("%zu %.4f %s\n", d->nelem, t, rc == AMB_OK ? detail : amb_status_str(rc));
    fe_model_free(m);
    rotor_refine_free(d);
    return rc == AMB_OK ? 0 : 3;
}
