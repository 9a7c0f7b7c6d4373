/* test_sim_gravity.c - the rotor's weight in `simulate` (ident/sim_gravity.h) against an
 * independent static calculation, on the three sample rigs; the recording chain's
 * offsets, gain errors and glitches (ident/sim_record.h). (Allocation faults with gravity
 * and the recording chain on: test_simulate.c's fault test.)
 *
 * The independent calculation: the full FE stiffness K (fe_model_dense) with every
 * bearing axis j as its static law, force f_j = ki i_j + ks d_j along u_j at the bearing
 * node, and the controller's DC law: i_j = -kp y_j without integral action (a spring
 * ke = kp ki - ks for a collocated sensor), y_j = 0 with it (the integrator holds the
 * sensor on zero, the current is an unknown). Unknowns q (every dof) and i (every axis):
 *     (K - sum_j ks b_j b_j^T) q - sum_j ki b_j i_j = f_g
 *     kint = 0:  kp s_j^T q + i_j = 0;      kint > 0:  s_j^T q = 0
 * b_j, s_j the axis direction at the bearing and sensor nodes, f_g the weight (M times
 * the rigid translation by g), solved by Gaussian elimination here (not LAPACK, not the
 * simulator's closed loop). The simulated log of a run with no unbalance and no noise is
 * then that static displacement in every sample (the ideal case on purpose: the test is
 * about gravity alone). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "amb_base.h"
#include "amb_model.h"
#include "fe_assemble.h"
#include "rig.h"
#include "sim_gravity.h"
#include "sim_record.h"
#include "simulate.h"

static const char *sample(const char *name)
{
    static char buf[1024];
    const char *dir = getenv("AMBKIT_SAMPLES");
    snprintf(buf, sizeof buf, "%s/%s", dir ? dir : "samples", name);
    return buf;
}

typedef struct fixture {
    rig *r;
    fe_model *m;
    amb_axis ax[8];
} fixture;

static void fixture_load(fixture *f, const char *name)
{
    amb_diag d;
    amb_diag_init(&d, name);
    assert_int_equal(rig_load(sample(name), &f->r, &d), AMB_OK);
    assert_int_equal(fe_model_create(&f->r->rotor, &f->m, NULL), AMB_OK);
    assert_true(f->r->rotor.namb <= 4);
    amb_model_axes(&f->r->rotor, f->ax);
}

static void fixture_free(fixture *f)
{
    fe_model_free(f->m);
    rig_free(f->r);
}

/* Solve the n x n column-major system A x = b in place (b becomes x), partial pivoting. */
static void gauss(size_t n, double *A, double *b)
{
    for (size_t c = 0; c < n; c++) {
        size_t p = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(A[c * n + r]) > fabs(A[c * n + p]))
                p = r;
        assert_true(fabs(A[c * n + p]) > 0);
        for (size_t k = 0; k < n; k++) {
            double t = A[k * n + c];
            A[k * n + c] = A[k * n + p];
            A[k * n + p] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (size_t r = c + 1; r < n; r++) {
            double l = A[c * n + r] / A[c * n + c];
            for (size_t k = c; k < n; k++)
                A[k * n + r] -= l * A[k * n + c];
            b[r] -= l * b[c];
        }
    }
    for (size_t c = n; c-- > 0;) {
        for (size_t k = c + 1; k < n; k++)
            b[c] -= A[k * n + c] * b[k];
        b[c] /= A[c * n + c];
    }
}

/* The independent static solution: q (ndof) and i (naxis) into x (ndof + naxis). */
static void static_solve(const fixture *f, const double g[2], double *x)
{
    const fe_model *m = f->m;
    const rotor_desc *d = &f->r->rotor;
    size_t nd = m->ndof, J = 2 * d->namb, n = nd + J;
    double *A = calloc(n * n, sizeof *A), *K = calloc(nd * nd, sizeof *K);
    double *u = calloc(nd, sizeof *u);
    assert_non_null(A);
    assert_non_null(K);
    assert_non_null(u);
    fe_model_dense(m, 'K', K);
    for (size_t c = 0; c < nd; c++)
        for (size_t r = 0; r < nd; r++)
            A[c * n + r] = K[c * nd + r];
    for (size_t k = 0; k < m->nnode; k++) {
        u[4 * k] = g[0];
        u[4 * k + 1] = g[1];
    }
    fe_model_mult(m, 'M', u, x);       /* f_g */
    for (size_t j = 0; j < J; j++) {
        const rotor_amb *b = &d->amb[j / 2];
        const amb_axis *a = &f->ax[j];
        double e[2];
        amb_model_axis_dir(b->axis_angle, (int)(j % 2), e);
        size_t bn = 4 * b->node, sn = 4 * b->sensor_node;
        for (int p = 0; p < 2; p++) {
            for (int q = 0; q < 2; q++)
                A[(bn + (size_t)q) * n + bn + (size_t)p] -= a->ks * e[p] * e[q];
            A[(nd + j) * n + bn + (size_t)p] = -a->ki * e[p];
            double w = a->pid.kint > 0 ? 1.0 : a->pid.kp;
            A[(sn + (size_t)p) * n + nd + j] = w * e[p];
        }
        A[(nd + j) * n + nd + j] = a->pid.kint > 0 ? 0.0 : 1.0;
        x[nd + j] = 0;
    }
    gauss(n, A, x);
    free(A);
    free(K);
    free(u);
}

/* Options of a run at constant speed w (rad/s), fs (Hz), dur (s), nothing else. */
static void opts_init(simulate_opts *o, double fs, double dur, double w)
{
    memset(o, 0, sizeof *o);
    o->fs_hz = fs;
    o->duration = dur;
    o->w0 = o->w1 = w;
}

/* A run at constant speed, no unbalance, no noise: every sample of every displacement
 * channel against the static solution x (within tol m), and the static currents (within
 * tol_i A). */
static void check_run(const fixture *f, const double g[2], int full, int digital,
                      const double *x, double tol, double tol_i)
{
    const rotor_desc *d = &f->r->rotor;
    simulate_opts o;
    opts_init(&o, 2000, 0.05, 100);
    o.ax = f->ax;
    o.full_model = full;
    o.digital = digital;
    o.gravity[0] = g[0];
    o.gravity[1] = g[1];
    simulate *s = NULL;
    assert_int_equal(simulate_create(f->m, NULL, &o, &s, NULL), AMB_OK);
    const simulate_info *in = simulate_get_info(s);
    acq_block b;
    acq_block_init(&b);
    double err = 0;
    while (simulate_next(s, 40, &b) == AMB_OK)
        for (size_t c = 0; c < 2 * d->nsensor; c++) {
            double want = x[4 * d->sensor[c / 2].node + c % 2];
            for (size_t k = 0; k < b.nsamp; k++)
                err = fmax(err, fabs(b.x[(1 + c) * b.stride + k] - want));
        }
    double erri = 0;
    for (size_t j = 0; j < 2 * d->namb; j++)
        erri = fmax(erri, fabs(in->current[j] - x[f->m->ndof + j]));
    print_message("    %s%s: sensor error %.3g m, current error %.3g A\n",
                  full ? "full model" : "modal model", digital ? ", digital" : "", err, erri);
    assert_true(err <= tol);
    assert_true(erri <= tol_i);
    acq_block_release(&b);
    simulate_free(s);
}

/* The heavy two-disk rotor (kint 0, collocated): the sag is load / ke at each bearing.
 * Its weight from the geometry (docs: shaft 1.5 m x 50 mm, disks 280/50 and 350/50 x
 * 70 mm, steel 7810 kg/m^3) is the simulator's to 1e-9. The file says vertical (its PD
 * cannot hold it horizontally inside the clearance): gravity given here, down. */
static void test_heavy_sag(void **state)
{
    (void)state;
    fixture f;
    fixture_load(&f, "heavy-rig.yaml");
    assert_true(f.r->gravity[0] == 0 && f.r->gravity[1] == 0);
    double g[2] = { 0, -SIM_GRAVITY_G0 };
    size_t n = f.m->ndof + 2 * f.r->rotor.namb;
    double *x = calloc(n, sizeof *x);
    assert_non_null(x);
    static_solve(&f, g, x);
    /* the sag at the sensors is 0.5-0.6 mm down, nothing sideways */
    for (size_t k = 0; k < f.r->rotor.nsensor; k++) {
        size_t nd = 4 * f.r->rotor.sensor[k].node;
        assert_true(x[nd + 1] < -4e-4 && x[nd + 1] > -8e-4);
        assert_true(fabs(x[nd]) < 1e-12);
    }
    check_run(&f, g, 1, 0, x, 1e-12, 1e-9);
    /* the modal model (24 free-free modes to 2e4 rad/s): measured 3e-16 m, 4e-12 A */
    check_run(&f, g, 0, 0, x, 1e-12, 1e-9);
    /* the digital PID keeps the continuous one's equilibrium */
    check_run(&f, g, 1, 1, x, 1e-12, 1e-9);
    double rho = 7810, L = 1.5, di = 0.05;
    double mass = rho * M_PI / 4 * (di * di * L + (0.28 * 0.28 - di * di) * 0.07 +
                                    (0.35 * 0.35 - di * di) * 0.07);
    simulate_opts o;
    opts_init(&o, 1000, 0.01, 100);
    o.full_model = 1;
    o.gravity[1] = -SIM_GRAVITY_G0;
    simulate *s = NULL;
    assert_int_equal(simulate_create(f.m, NULL, &o, &s, NULL), AMB_OK);
    assert_float_equal(simulate_get_info(s)->weight, mass * SIM_GRAVITY_G0,
                       1e-9 * mass * SIM_GRAVITY_G0);
    simulate_free(s);
    free(x);
    fixture_free(&f);
}

/* The thesis rig and the overhung rotor (integral action, non-collocated sensors): the
 * sensors read zero mean, the currents carry the weight; the rig files say horizontal. */
static void test_integral_rigs(void **state)
{
    (void)state;
    const char *name[2] = { "bath-rig.yaml", "overhung-rig.yaml" };
    for (int r = 0; r < 2; r++) {
        fixture f;
        fixture_load(&f, name[r]);
        assert_true(f.r->gravity[0] == 0 && f.r->gravity[1] == -SIM_GRAVITY_G0);
        size_t n = f.m->ndof + 2 * f.r->rotor.namb;
        double *x = calloc(n, sizeof *x);
        assert_non_null(x);
        static_solve(&f, f.r->gravity, x);
        double isum = 0;        /* tenths of an amp hold these rotors */
        for (size_t j = 0; j < 2 * f.r->rotor.namb; j++)
            isum += fabs(x[f.m->ndof + j]);
        assert_true(isum > 0.2);
        print_message("  %s\n", name[r]);
        check_run(&f, f.r->gravity, 1, 0, x, 1e-12, 1e-9);
        /* the modal model: the currents within 1.4e-5 A of 0.35 A measured on the thesis
         * rig (the truncated modes' static flexibility between sensor and bearing) */
        check_run(&f, f.r->gravity, 0, 0, x, 1e-12, 5e-5);
        free(x);
        fixture_free(&f);
    }
}

/* The force law of eq. 2.8 on the thesis rig: the run starts on its static equilibrium
 * (no transient: every sample the same to 1e-10 m), the sensors read zero (integral
 * action) and the currents differ from the linearised law's a little (the operating
 * point moved), by less than 1 %. */
static void test_nonlinear_equilibrium(void **state)
{
    (void)state;
    fixture f;
    fixture_load(&f, "bath-rig.yaml");
    simulate_opts o;
    opts_init(&o, 5000, 0.1, 200);
    o.nonlinear = 1;
    o.gravity[1] = -SIM_GRAVITY_G0;
    simulate *s = NULL, *lin = NULL;
    assert_int_equal(simulate_create(f.m, NULL, &o, &s, NULL), AMB_OK);
    o.nonlinear = 0;
    assert_int_equal(simulate_create(f.m, NULL, &o, &lin, NULL), AMB_OK);
    const simulate_info *in = simulate_get_info(s), *il = simulate_get_info(lin);
    for (size_t j = 0; j < 4; j++) {
        double di = fabs(in->current[j] - il->current[j]);
        assert_true(di > 0 && di < 0.01 * fabs(il->current[j]));
    }
    acq_block b;
    acq_block_init(&b);
    double dev = 0;
    while (simulate_next(s, 100, &b) == AMB_OK)
        for (size_t c = 0; c < 4; c++)
            for (size_t k = 0; k < b.nsamp; k++)
                dev = fmax(dev, fabs(b.x[(1 + c) * b.stride + k]));
    print_message("  nonlinear: largest sensor reading %.3g m\n", dev);
    assert_true(dev < 1e-10);
    acq_block_release(&b);
    simulate_free(s);
    simulate_free(lin);
    fixture_free(&f);
}

/* Offsets given and drawn, gain errors, glitches (sim_record.h). */
static void test_record(void **state)
{
    (void)state;
    char err[200];
    sim_record_opts o;
    memset(&o, 0, sizeof o);
    o.noffset = 3;
    assert_int_equal(sim_record_check(&o, 4, err, sizeof err), -1);
    o.noffset = 0;
    o.gain_rms = 0.6;
    assert_int_equal(sim_record_check(&o, 4, err, sizeof err), -1);
    o.gain_rms = 0;
    /* given offsets: exactly added; the static value scaled by the gain */
    o.noffset = 2;
    o.offset[0] = 20e-6;
    o.offset[1] = -35e-6;
    assert_int_equal(sim_record_check(&o, 2, err, sizeof err), 0);
    sim_record r;
    assert_int_equal(sim_record_init(&r, &o, 2, 5000, 7), AMB_OK);
    r.stat[1] = -1e-4;
    assert_true(sim_record_value(&r, 0, 5, 1e-6, 0) == 1e-6 + 20e-6);
    assert_true(sim_record_value(&r, 1, 5, 0, 1e-7) == -1e-4 - 35e-6 + 1e-7);
    sim_record_release(&r);
    /* drawn: 32 channels of 10 um rms offset and 1 % gain error, reproducible from the
     * seed; the sample rms within the chi-square 99.9 % band of 32 draws (0.62-1.38 rms) */
    memset(&o, 0, sizeof o);
    o.offset_rms = 10e-6;
    o.gain_rms = 0.01;
    sim_record r2;
    assert_int_equal(sim_record_init(&r, &o, 32, 5000, 7), AMB_OK);
    assert_int_equal(sim_record_init(&r2, &o, 32, 5000, 7), AMB_OK);
    double so = 0, sg = 0;
    for (size_t c = 0; c < 32; c++) {
        assert_true(r.offset[c] == r2.offset[c] && r.gain[c] == r2.gain[c]);
        so += r.offset[c] * r.offset[c];
        sg += r.gain[c] * r.gain[c];
    }
    so = sqrt(so / 32) / 10e-6;
    sg = sqrt(sg / 32) / 0.01;
    assert_true(so > 0.62 && so < 1.38);
    assert_true(sg > 0.62 && sg < 1.38);
    sim_record_release(&r);
    sim_record_release(&r2);
    /* glitches: 50 um spikes at 2 per s on 4 channels at 5 kHz over 200 s: 1600 expected,
     * Poisson, within 5 sigma (200); each exactly +-50 um, both signs */
    memset(&o, 0, sizeof o);
    o.glitch_size = 50e-6;
    o.glitch_rate = 2;
    assert_int_equal(sim_record_init(&r, &o, 4, 5000, 3), AMB_OK);
    long n = 0, up = 0;
    for (long long k = 0; k < 1000000; k++)
        for (size_t c = 0; c < 4; c++) {
            double v = sim_record_value(&r, c, k, 0, 0);
            if (v != 0) {
                assert_float_equal(fabs(v), 50e-6, 1e-18);
                n++;
                up += v > 0;
            }
        }
    print_message("  glitches: %ld (1600 expected), %ld up\n", n, up);
    assert_true(labs(n - 1600) < 200);
    assert_true(up > n / 2 - 100 && up < n / 2 + 100);
    sim_record_release(&r);
}

/* The rig file's gravity key (docs/rig.md): absent, none, angles; bad values name the
 * line and column. */
static void test_rig_key(void **state)
{
    (void)state;
    static const char *base = "materials:\n  steel: {E: 210 GPa, G: 80 GPa, density: 7.8 g/cm^3}\n"
                              "shaft: {material: steel, od: 30 mm, elements: [{length: 1 m}]}\n";
    static const struct { const char *line; double gx, gy; } ok[] = {
        { "", 0, -SIM_GRAVITY_G0 }, { "gravity: none\n", 0, 0 },
        { "gravity: 0 deg\n", SIM_GRAVITY_G0, 0 }, { "gravity: -90 deg\n", 0, -SIM_GRAVITY_G0 },
        { "gravity: 180 deg\n", -SIM_GRAVITY_G0, 0 } };
    char text[512];
    for (size_t k = 0; k < sizeof ok / sizeof ok[0]; k++) {
        snprintf(text, sizeof text, "%s%s", base, ok[k].line);
        rig *r = NULL;
        amb_diag d;
        amb_diag_init(&d, "t.yaml");
        assert_int_equal(rig_load_string("t.yaml", text, strlen(text), &r, &d), AMB_OK);
        assert_float_equal(r->gravity[0], ok[k].gx, 1e-12);
        assert_float_equal(r->gravity[1], ok[k].gy, 1e-12);
        rig_free(r);
    }
    static const char *const bad[] = { "gravity: sideways\n", "gravity: [0, -1]\n",
                                       "gravity: 1000 deg\n", "gravity:\n" };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        snprintf(text, sizeof text, "%s%s", base, bad[k]);
        rig *r = NULL;
        amb_diag d;
        amb_diag_init(&d, "t.yaml");
        assert_int_equal(rig_load_string("t.yaml", text, strlen(text), &r, &d), AMB_EINPUT);
        assert_null(r);
        assert_int_equal(d.line, 4);
        assert_true(d.col > 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heavy_sag),
        cmocka_unit_test(test_integral_rigs),
        cmocka_unit_test(test_nonlinear_equilibrium),
        cmocka_unit_test(test_record),
        cmocka_unit_test(test_rig_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
