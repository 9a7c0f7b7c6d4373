/* bath_fixture.h - the thesis rig (shared/rigs/bath-rig.md) as a rotor_desc, built in C so
 * the model tests do not depend on the YAML loader.  Included by the model's unit tests. */
#ifndef BATH_FIXTURE_H
#define BATH_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "amb_base.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "rotor_desc.h"

/* OpenBLAS's threads spin on a loaded two-core machine and buy nothing on matrices of a
 * few hundred rows: the model tests run it single-threaded when it is the BLAS. */
extern void openblas_set_num_threads(int) __attribute__((weak));
static inline void model_test_blas_single(void)
{
    if (openblas_set_num_threads)
        openblas_set_num_threads(1);
}

typedef struct bath_fixture {
    rotor_element elem[14];
    rotor_disk disk[7];
    rotor_amb amb[2];
    rotor_sensor sensor[2];
    rotor_desc d;
} bath_fixture;

enum { BATH_OUTBOARD = 0, BATH_INBOARD = 1 };

/* The thesis PID of eq. 3.6 in current units for ki = 97.95 N/A (bath-rig.md):
 * kP = 1.5e6 N/m, kI = 0.1e6 N/(m s), kD = 1300 N s/m, fb = 1500 rad/s. */
static inline void bath_fixture_init(bath_fixture *f, int sensors)
{
    static const double len_mm[14] = { 38, 86, 46.5, 46.5, 76, 53.5, 53.5, 53.5, 53.5, 76,
                                       46.5, 46.5, 86, 38 };
    static const struct { const char *name; size_t node; double m, Id, Ip; } dk[7] = {
        { "disk1", 1, 1.0800, 5.7375e-4, 9.8550e-4 },
        { "TDB-A", 2, 0.3045, 8.6047e-5, 1.2641e-4 },
        { "core A", 4, 0.9029, 4.4493e-4, 6.6096e-4 },
        { "disk2", 7, 1.0800, 5.7375e-4, 9.8550e-4 },
        { "core B", 10, 0.9029, 4.4493e-4, 6.6096e-4 },
        { "TDB-B", 12, 0.3045, 8.6047e-5, 1.2641e-4 },
        { "disk3", 13, 1.0800, 5.7375e-4, 9.8550e-4 } };
    memset(f, 0, sizeof *f);
    for (int e = 0; e < 14; e++) {
        f->elem[e].length = len_mm[e] * 1e-3;
        f->elem[e].od = 0.030;
        f->elem[e].id = 0.0;
        f->elem[e].E = 200e9;
        f->elem[e].G = 200e9 / (2.0 * 1.3);
        f->elem[e].rho = 7850.0;
        f->elem[e].kappa = 0.0;
    }
    for (int k = 0; k < 7; k++) {
        snprintf(f->disk[k].name, sizeof f->disk[k].name, "%s", dk[k].name);
        f->disk[k].node = dk[k].node;
        f->disk[k].m = dk[k].m;
        f->disk[k].Id = dk[k].Id;
        f->disk[k].Ip = dk[k].Ip;
    }
    const double ki = 97.95, ks = 0.306e6;
    for (int b = 0; b < 2; b++) {
        rotor_amb *a = &f->amb[b];
        snprintf(a->name, sizeof a->name, "%s", b ? "B" : "A");
        a->node = b ? 10 : 4;
        a->sensor_node = sensors == BATH_INBOARD ? (b ? 9 : 5) : (b ? 11 : 3);
        a->axis_angle = M_PI / 4.0;
        for (int ax = 0; ax < 2; ax++) {
            a->ki[ax] = ki;
            a->ks[ax] = ks;
            a->pid[ax].kp = 1.5e6 / ki;
            a->pid[ax].kint = 0.1e6 / ki;
            a->pid[ax].kd = 1300.0 / ki;
            a->pid[ax].fb = 1500.0;
        }
        a->i0 = 2.5;
        a->s0 = 0.8e-3;
        a->kmag = 6.269e-6;
        a->i_max = 5.0;
    }
    snprintf(f->sensor[0].name, sizeof f->sensor[0].name, "A");
    f->sensor[0].node = 3;
    snprintf(f->sensor[1].name, sizeof f->sensor[1].name, "B");
    f->sensor[1].node = 11;
    f->d.nelem = 14;
    f->d.elem = f->elem;
    f->d.ndisk = 7;
    f->d.disk = f->disk;
    f->d.namb = 2;
    f->d.amb = f->amb;
    f->d.nsensor = 2;
    f->d.sensor = f->sensor;
    f->d.damping.modal_ratio = 0.005;
}

/* The thesis rig initialised as above (sensors: BATH_OUTBOARD or BATH_INBOARD) with its
 * FE model and structural damping created: the set-up of the response and mode tests.
 * AMB_OK, or the first failing status with *m and *dm NULL (nothing left allocated).
 * Free with fe_damping_free(*dm) and fe_model_free(*m); f must outlive them. */
static inline int bath_fixture_model(bath_fixture *f, int sensors, fe_model **m,
                                     fe_damping **dm)
{
    bath_fixture_init(f, sensors);
    *m = NULL;
    *dm = NULL;
    int rc = fe_model_create(&f->d, m, NULL);
    if (rc == AMB_OK && (rc = fe_damping_create(*m, &f->d.damping, 0, dm, NULL)) != AMB_OK) {
        fe_model_free(*m);
        *m = NULL;
    }
    return rc;
}

#endif
