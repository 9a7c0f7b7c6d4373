/* test_rig_load.c - the rig description: samples/bath-rig.yaml against the reference
 * rig (the thesis, Tables 2.1-2.2: docs/rig.md), every schema feature,
 * bad files with their line:column (counted by hand), and fault injection. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rig.h"

static void assert_rel(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol * fabs(want))) {
        print_error("got %.10g, want %.10g (rel tol %g)\n", got, want, tol);
        fail();
    }
}

#define EXACT 1e-12     /* values typed in the file: only decimal-to-binary rounding */

static char *path_in(const char *envvar, const char *name)
{
    const char *dir = getenv(envvar);
    static char buf[2][1024];
    static int k;
    k ^= 1;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir ? dir : ".", name);
    return buf[k];
}

static rig *load_ok(const char *text)
{
    rig *r = NULL;
    amb_diag d;
    int rc = rig_load_string("t.yaml", text, strlen(text), &r, &d);
    if (rc != AMB_OK) {
        print_error("%s:%ld:%ld: %s\n", d.file, d.line, d.col, d.what);
        fail();
    }
    return r;
}

/* --- the thesis rig ------------------------------------------------------------------- */

static void test_bath_rig(void **state)
{
    (void)state;
    rig *r = NULL;
    amb_diag d;
    int rc = rig_load(path_in("AMBKIT_SAMPLES", "bath-rig.yaml"), &r, &d);
    if (rc != AMB_OK)
        print_error("%s:%ld:%ld: %s\n", d.file, d.line, d.col, d.what);
    assert_int_equal(rc, AMB_OK);
    const rotor_desc *rd = &r->rotor;

    /* shaft: bath-rig.md's element table, 30 mm solid, E 200 GPa, nu 0.3, 7850 kg/m^3 */
    static const double len_mm[14] = { 38, 86, 46.5, 46.5, 76, 53.5, 53.5, 53.5, 53.5, 76,
                                       46.5, 46.5, 86, 38 };
    assert_int_equal(rd->nelem, 14);
    for (size_t e = 0; e < 14; e++) {
        assert_rel(rd->elem[e].length, len_mm[e] * 1e-3, EXACT);
        assert_rel(rd->elem[e].od, 0.030, EXACT);
        assert_true(rd->elem[e].id == 0.0);
        assert_rel(rd->elem[e].E, 200e9, EXACT);
        assert_rel(rd->elem[e].G, 200e9 / (2 * 1.3), EXACT);
        assert_rel(rd->elem[e].rho, 7850, EXACT);
        assert_true(rd->elem[e].kappa == 0.0);          /* the solid-circle formula */
    }
    /* node z from bath-rig.md's node table, 1-based there */
    static const struct { size_t node; double z_mm; } zs[] = {
        { 1, 0 }, { 2, 38 }, { 3, 124 }, { 4, 170.5 }, { 5, 217 }, { 6, 293 }, { 8, 400 },
        { 10, 507 }, { 11, 583 }, { 12, 629.5 }, { 13, 676 }, { 14, 762 }, { 15, 800 },
    };
    assert_int_equal(rotor_desc_nnodes(rd), 15);
    for (size_t i = 0; i < sizeof zs / sizeof zs[0]; i++) {
        double z = rotor_desc_node_z(rd, zs[i].node - 1);
        if (zs[i].z_mm == 0)
            assert_true(z == 0.0);
        else
            assert_rel(z, zs[i].z_mm * 1e-3, 1e-12);
    }

    /* attachments: bath-rig.md's table, given there to 5 significant figures. The file
     * gives them by shape (and density, or mass for the 1.08 kg disks); the computed
     * values agree to 4 significant figures: the worst, the sleeve mass 0.304549 vs
     * 0.3045, differs by 1.6e-4 relative, so 2e-4 is the tolerance. */
    static const struct { const char *name; size_t node; double m, Id, Ip; } dk[] = {
        { "disk1", 2, 1.0800, 5.7375e-4, 9.8550e-4 },
        { "TDB-A", 3, 0.3045, 8.6047e-5, 1.2641e-4 },
        { "core-A", 5, 0.9029, 4.4493e-4, 6.6096e-4 },
        { "disk2", 8, 1.0800, 5.7375e-4, 9.8550e-4 },
        { "core-B", 11, 0.9029, 4.4493e-4, 6.6096e-4 },
        { "TDB-B", 13, 0.3045, 8.6047e-5, 1.2641e-4 },
        { "disk3", 14, 1.0800, 5.7375e-4, 9.8550e-4 },
    };
    assert_int_equal(rd->ndisk, 7);
    for (size_t k = 0; k < 7; k++) {
        assert_string_equal(rd->disk[k].name, dk[k].name);
        assert_int_equal(rd->disk[k].node, dk[k].node - 1);
        assert_rel(rd->disk[k].m, dk[k].m, 2e-4);
        assert_rel(rd->disk[k].Id, dk[k].Id, 2e-4);
        assert_rel(rd->disk[k].Ip, dk[k].Ip, 2e-4);
    }
    /* total: shaft pi/4 d^2 L rho plus the table's masses (about 10.1 kg, bath-rig.md) */
    double m_shaft = M_PI / 4 * 0.03 * 0.03 * 0.8 * 7850;
    assert_rel(rotor_desc_mass(rd), m_shaft + 3 * 1.08 + 2 * 0.3045 + 2 * 0.9029, 2e-4);

    /* AMBs at nodes 5 and 11 reading the stations at 4 and 12 (thesis Table 2.2) */
    assert_int_equal(rd->namb, 2);
    static const size_t amb_node[2] = { 5, 11 }, sens_node[2] = { 4, 12 };
    for (size_t k = 0; k < 2; k++) {
        const rotor_amb *a = &rd->amb[k];
        assert_string_equal(a->name, k ? "B" : "A");
        assert_int_equal(a->node, amb_node[k] - 1);
        assert_int_equal(a->sensor_node, sens_node[k] - 1);
        assert_rel(a->axis_angle, M_PI / 4, EXACT);
        assert_rel(a->i0, 2.5, EXACT);
        assert_rel(a->s0, 0.8e-3, EXACT);
        assert_rel(a->kmag, 6.269e-6, EXACT);
        assert_rel(a->pole_angle, 22.5 * M_PI / 180, EXACT);
        assert_rel(a->turns, 200, EXACT);
        assert_rel(a->pole_area, 5.4e-4, EXACT);
        assert_rel(a->i_max, 5.0, EXACT);
        assert_true(a->amp_bw == 0 && a->delay == 0);
        /* the design values are consistent: eq. 2.10 gives 97.95 N/A and 0.306 MN/m
         * from k, i0, s0 to the 4 figures the thesis prints (eq. 2.11); eq. 2.5 gives k
         * from n, Ap and alpha to the 4 figures it prints */
        assert_rel(4 * a->kmag * a->i0 / (a->s0 * a->s0), 97.95, 1e-4);
        assert_rel(4 * a->kmag * a->i0 * a->i0 / pow(a->s0, 3), 0.306e6, 5e-4);
        assert_rel(4e-7 * M_PI * a->turns * a->turns * a->pole_area * cos(a->pole_angle) / 4,
                   6.269e-6, 1e-4);
        for (int x = 0; x < 2; x++) {
            assert_rel(a->ki[x], 97.95, EXACT);
            assert_rel(a->ks[x], 0.306e6, EXACT);
            assert_rel(a->pid[x].kp, 15300, EXACT);
            assert_rel(a->pid[x].kint, 1020, EXACT);
            assert_rel(a->pid[x].kd, 13.3, EXACT);
            assert_rel(a->pid[x].fb, 1500, EXACT);
        }
    }

    /* sensors and channels (DESIGN.md's log example) */
    const acq_map *am = &r->map;
    assert_int_equal(am->nstation, 2);
    assert_int_equal(rd->nsensor, 2);
    static const char *const ch[2][2] = { { "xA", "yA" }, { "xB", "yB" } };
    for (size_t k = 0; k < 2; k++) {
        assert_string_equal(am->station[k].name, k ? "B" : "A");
        assert_int_equal(am->station[k].node, sens_node[k] - 1);
        assert_string_equal(am->station[k].xchan, ch[k][0]);
        assert_string_equal(am->station[k].ychan, ch[k][1]);
        assert_int_equal(am->station[k].xcal.ncoef, 0);
        assert_int_equal(am->station[k].ycal.ncoef, 0);
        assert_rel(am->station[k].clearance, 0.4e-3, EXACT);
        assert_string_equal(rd->sensor[k].name, am->station[k].name);
        assert_int_equal(rd->sensor[k].node, am->station[k].node);
    }
    assert_string_equal(am->keychan, "key");
    assert_rel(am->key_threshold, 2.5, EXACT);
    assert_rel(am->key_hysteresis, 0.5, EXACT);
    assert_string_equal(am->speedchan, "speed");
    assert_rel(am->axis_angle, M_PI / 4, EXACT);
    assert_rel(r->fs_hz, 5000, EXACT);

    /* planes: 8 holes on a 35 mm radius at nodes 2, 8, 14; hole 0 at 0, 15, 30 deg */
    assert_int_equal(r->nplane, 3);
    static const size_t pnode[3] = { 2, 8, 14 };
    for (size_t k = 0; k < 3; k++) {
        char name[8];
        snprintf(name, sizeof name, "disk%zu", k + 1);
        assert_string_equal(r->plane[k].name, name);
        assert_int_equal(r->plane[k].node, pnode[k] - 1);
        assert_int_equal(r->plane[k].nholes, 8);
        assert_rel(r->plane[k].hole_radius, 0.035, EXACT);
        if (k)
            assert_rel(r->plane[k].hole0_angle, 15.0 * k * M_PI / 180, EXACT);
        else
            assert_true(r->plane[k].hole0_angle == 0.0);
        assert_true(r->plane[k].trial_max == 0 && r->plane[k].corr_max == 0);
    }
    assert_rel(rd->damping.modal_ratio, 0.005, EXACT);
    assert_true(rd->damping.eta_v == 0 && rd->damping.eta_h == 0);
    assert_string_equal(r->name, "Bath AMB/TDB rig (Li 2015)");
    r = rig_free(r);
    assert_null(r);
}

/* --- schema features ------------------------------------------------------------------ */

#define MAT "materials:\n  steel: {E: 210 GPa, G: 80 GPa, density: 7.8 g/cm^3}\n"

static void test_features(void **state)
{
    (void)state;
    rig *r = load_ok(
        MAT
        "axis_angle: 30 deg\n"
        "sample_rate: 10 kHz\n"
        "shaft:\n"
        "  od: 40 mm\n"
        "  kappa: 0.8\n"
        "  elements:\n"
        "    - {length: 0.1 m, material: steel, repeat: 2}\n"
        "    - {length: 50 mm, od: 20 mm, id: 10 mm, material: steel, kappa: auto}\n"
        "disks:\n"
        "  - {name: point, node: 1, mass: 500 g}\n"
        "  - {name: given, node: 2, mass: 2 kg, Id: 0.01 kg m^2, Ip: 0.02 kg m^2}\n"
        "  - {name: shape, node: 3, od: 100 mm, length: 20 mm, density: 8000 kg/m^3}\n"
        "  - {name: steel, node: 4, od: 100 mm, id: 40 mm, length: 20 mm, material: steel}\n"
        "sensors:\n"
        "  - {name: S, node: 2, x: vx, y: vy, x_cal: [0.01 mm, 0.127 mm/V, 0.5 um/V^2]}\n"
        "ambs:\n"
        "  - name: M\n"
        "    node: 3\n"
        "    i0: 2.5 A\n"
        "    s0: 0.8 mm\n"
        "    turns: 200\n"
        "    pole_area: 540 mm^2\n"
        "    pole_angle: 22.5 deg\n"
        "    axis_angle: 0 deg\n"
        "    amp_bandwidth: 1 kHz\n"
        "    delay: 0.2 ms\n"
        "    pid: {kp: 15900 A/m, kd: 13.3 A s/m, fb: 1500 rad/s}\n"
        "    r: {kp: 12400 A/m, ki: 90 N/A}\n"
        "    s: {kp: 13500 A/m, kint: 1 A/(mm s), ks: 0.3 MN/m}\n"
        "  - {name: N, node: 4, ki: 100 N/A, ks: 3e5 N/m,\n"
        "     pid: {kp: 1 A/mm, kd: 0.01 A s/mm, fb: 100 Hz}}\n"
        "keyphasor: {channel: key, threshold: 2500 mV}\n"
        "planes:\n"
        "  - {name: P, node: 3, radius: 40 mm, trial_max: 10 g, correction_max: 0.02 kg}\n"
        "damping: {modal_ratio: 1 %, eta_v: 1e-5 s, eta_h: 0.001}\n");
    const rotor_desc *rd = &r->rotor;
    assert_int_equal(rd->nelem, 3);
    assert_rel(rd->elem[1].length, 0.1, EXACT);
    assert_rel(rd->elem[1].od, 0.040, EXACT);         /* shaft default */
    assert_rel(rd->elem[1].kappa, 0.8, EXACT);
    assert_rel(rd->elem[1].G, 80e9, EXACT);           /* G given, not nu */
    assert_rel(rd->elem[1].rho, 7800, EXACT);
    assert_rel(rd->elem[2].od, 0.020, EXACT);
    assert_rel(rd->elem[2].id, 0.010, EXACT);
    assert_true(rd->elem[2].kappa == 0.0);             /* 'auto' overrides the default */
    assert_rel(r->fs_hz, 10000, EXACT);
    assert_rel(r->map.axis_angle, M_PI / 6, EXACT);

    /* disks: a point mass; given inertias; shapes, Id = m (3 (ro^2+ri^2) + L^2) / 12 */
    assert_rel(rd->disk[0].m, 0.5, EXACT);
    assert_true(rd->disk[0].Id == 0 && rd->disk[0].Ip == 0);
    assert_rel(rd->disk[1].Id, 0.01, EXACT);
    assert_rel(rd->disk[1].Ip, 0.02, EXACT);
    double m3 = 8000 * M_PI * 0.05 * 0.05 * 0.02;     /* solid: 1.2566 kg */
    assert_rel(rd->disk[2].m, m3, 1e-12);
    assert_rel(rd->disk[2].Id, m3 * (3 * 0.0025 + 0.0004) / 12, 1e-12);
    assert_rel(rd->disk[2].Ip, m3 * 0.0025 / 2, 1e-12);
    double m4 = 7800 * M_PI * (0.0025 - 0.0004) * 0.02;
    assert_rel(rd->disk[3].m, m4, 1e-12);
    assert_rel(rd->disk[3].Ip, m4 * (0.0025 + 0.0004) / 2, 1e-12);

    /* calibration: c_k in m/V^k */
    const acq_poly *p = &r->map.station[0].xcal;
    assert_int_equal(p->ncoef, 3);
    assert_rel(p->c[0], 1e-5, EXACT);
    assert_rel(p->c[1], 1.27e-4, EXACT);
    assert_rel(p->c[2], 5e-7, EXACT);
    assert_int_equal(r->map.station[0].ycal.ncoef, 0);

    /* AMB M: k from eq. 2.5 (no k, no ki), ki and ks from eq. 2.10; per-axis overrides */
    const rotor_amb *a = &rd->amb[0];
    double k = 4e-7 * M_PI * 200 * 200 * 5.4e-4 * cos(M_PI / 8) / 4;
    assert_rel(a->kmag, k, 1e-12);
    assert_rel(a->ki[0], 90, EXACT);                       /* r override */
    assert_rel(a->ki[1], 4 * k * 2.5 / (0.8e-3 * 0.8e-3), 1e-12);
    assert_rel(a->ks[0], 4 * k * 2.5 * 2.5 / pow(0.8e-3, 3), 1e-12);
    assert_rel(a->ks[1], 0.3e6, EXACT);
    assert_rel(a->pid[0].kp, 12400, EXACT);
    assert_rel(a->pid[1].kp, 13500, EXACT);
    assert_true(a->pid[0].kint == 0.0);                     /* default */
    assert_rel(a->pid[1].kint, 1000, EXACT);
    assert_rel(a->pid[0].kd, 13.3, EXACT);
    assert_int_equal(a->sensor_node, a->node);              /* no sensor: collocated */
    assert_true(a->axis_angle == 0.0);
    assert_rel(a->amp_bw, 2 * M_PI * 1000, EXACT);          /* 1 kHz as rad/s */
    assert_rel(a->delay, 2e-4, EXACT);
    /* AMB N: units converted, fb in Hz taken as cycles/s, top-level axis angle */
    const rotor_amb *b = &rd->amb[1];
    assert_rel(b->pid[0].kp, 1000, EXACT);
    assert_rel(b->pid[1].kd, 10, EXACT);
    assert_rel(b->pid[0].fb, 200 * M_PI, EXACT);
    assert_rel(b->axis_angle, M_PI / 6, EXACT);
    assert_true(b->kmag == 0.0);                            /* nothing to compute it from */

    assert_string_equal(r->map.keychan, "key");
    assert_rel(r->map.key_threshold, 2.5, EXACT);
    assert_true(r->map.key_hysteresis == 0.0);
    assert_string_equal(r->map.speedchan, "");
    assert_rel(r->plane[0].trial_max, 0.010, EXACT);
    assert_rel(r->plane[0].corr_max, 0.020, EXACT);
    assert_int_equal(r->plane[0].nholes, 0);
    assert_rel(rd->damping.modal_ratio, 0.01, EXACT);
    assert_rel(rd->damping.eta_v, 1e-5, EXACT);
    assert_rel(rd->damping.eta_h, 1e-3, EXACT);
    rig_free(r);

    /* the smallest rig: defaults */
    r = load_ok(MAT "shaft: {material: steel, od: 30 mm, elements: [{length: 1 m}]}\n");
    assert_int_equal(r->rotor.nelem, 1);
    assert_int_equal(r->rotor.ndisk + r->rotor.namb + r->rotor.nsensor + r->nplane, 0);
    assert_rel(r->rotor.damping.modal_ratio, 0.005, EXACT);
    assert_true(r->fs_hz == 0.0);
    assert_rel(r->map.axis_angle, M_PI / 4, EXACT);
    assert_string_equal(r->map.keychan, "");
    rig_free(r);
}

/* --- bad files ---------------------------------------------------------------------------- */

/* 1 (and a message) if the diagnostic is not the expected one. */
static int bad_mismatch(const char *what, int rc, const amb_diag *d, long line, long col,
                        const char *msg)
{
    if (rc != AMB_EINPUT || d->line != line || d->col != col || !strstr(d->what, msg)) {
        print_error("%s: rc %d, got %ld:%ld \"%s\"\n  want %ld:%ld \"%s\"\n", what, rc,
                    d->line, d->col, d->what, line, col, msg);
        return 1;
    }
    return 0;
}

static void test_bad_files(void **state)
{
    (void)state;
    static const struct { const char *file; long line, col; const char *msg; } c[] = {
        { "rig-bad-unknown-key.yaml", 9, 7, "shaft.elements[1]: unknown key 'lenght' (did "
          "you mean 'length'?); expected one of: length, od, id, material, kappa, repeat" },
        { "rig-bad-missing-key.yaml", 10, 5, "disks[1]: missing key 'node'" },
        { "rig-bad-type.yaml", 7, 13, "shaft.elements: found '38 mm'; expected a list of "
          "elements" },
        { "rig-bad-negative.yaml", 8, 16, "negative length '-100 mm'" },
        { "rig-bad-node.yaml", 10, 22, "node 6 out of range; expected a node from 1 to 5" },
        { "rig-bad-unit-missing.yaml", 8, 16, "unit missing; expected a length such as "
          "'38 mm'" },
        { "rig-bad-unit-kind.yaml", 5, 7, "shaft.od: '30 kg' is a mass; expected a length" },
        { "rig-bad-duplicate.yaml", 11, 12, "duplicate name 'A' (sensors item 1 has it too)" },
        { "rig-bad-syntax.yaml", 9, 1, "YAML syntax: missing comma in flow mapping" },
        { "rig-bad-material.yaml", 8, 34, "unknown material 'stel'; expected one of the "
          "materials: steel" },
        { "rig-bad-channel.yaml", 10, 34, "channel 'xA' is already this station's x" },
        { "rig-bad-sensor.yaml", 13, 13, "unknown sensor station 'C'" },
        { "rig-bad-pid.yaml", 14, 11, "ambs[1].pid: missing key 'kd' for axis r" },
    };
    int nbad = 0;
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        rig *r = (rig *)1;
        amb_diag d;
        const char *path = path_in("AMBKIT_TESTDATA", c[i].file);
        int rc = rig_load(path, &r, &d);
        assert_null(r);
        assert_string_equal(d.file, path);
        nbad += bad_mismatch(c[i].file, rc, &d, c[i].line, c[i].col, c[i].msg);
    }
    assert_int_equal(nbad, 0);
    rig *r = NULL;
    amb_diag d;
    assert_int_equal(rig_load(path_in("AMBKIT_TESTDATA", "no-such-rig.yaml"), &r, &d),
                     AMB_EIO);
    assert_null(r);
}

#define SHAFT "shaft:\n  material: steel\n  od: 30 mm\n  elements:\n" \
              "    - {length: 100 mm, repeat: 4}\n"

/* More errors, in memory: line 1-2 are MAT, 3-7 SHAFT. */
static void test_bad_strings(void **state)
{
    (void)state;
    static const struct { const char *text; long line, col; const char *msg; } c[] = {
        { "materials:\n  steel: {E: 200 GPa, G: 80 GPa, nu: 0.3, density: 7850 kg/m^3}\n"
          SHAFT, 2, 38, "both G and nu given" },
        { "materials:\n  steel: {E: 200 GPa, nu: 0.7, density: 7850 kg/m^3}\n" SHAFT,
          2, 27, "Poisson's ratio 0.7; expected -1 < nu < 0.5" },
        { "materials:\n  steel: {E: 200 GPa, nu: 0.3}\n" SHAFT, 4, 13,
          "material 'steel' lacks density" },
        { MAT "shaft: {material: steel, od: 30 mm, id: 30 mm, elements: [{length: 1 m}]}\n",
          3, 41, "inner diameter 30 mm is not below the outer 30 mm" },
        { MAT "shaft: {material: steel, elements: [{length: 1 m}]}\n", 3, 38,
          "missing key 'od'" },
        { MAT "shaft: {material: steel, od: 30 mm, elements: []}\n", 3, 37,
          "no elements; expected at least one" },
        { MAT "shaft: {material: steel, od: 30 mm, elements: [{length: 1 m, repeat: 0}]}\n",
          3, 70, "found '0'; expected a whole number from 1 to 10000" },
        { MAT "shaft: {material: steel, od: 3 cm, kappa: 3, elements: [{length: 1 m}]}\n",
          3, 43, "shear coefficient 3" },
        { MAT "shaft:\n  material: steel\n  od: 30 mm\n  elements:\n"
          "    - {length: 1 mm, repeat: 6000}\n    - {length: 1 mm, repeat: 6000}\n",
          8, 8, "more than 10000 elements" },
        { MAT "nme: x\n" SHAFT, 3, 1, "unknown key 'nme' (did you mean 'name'?)" },
        { MAT, 1, 1, "missing key 'shaft'; expected a shaft mapping" },
        { "version: 2\n" MAT SHAFT, 1, 10, "found '2'; expected a whole number from 1 to 1" },
        { MAT SHAFT "disks:\n  - {name: d, node: 2, mass: 1 kg, density: 7850 kg/m^3}\n",
          9, 45, "a density without a shape" },
        { MAT SHAFT "disks:\n  - {name: d, node: 2, od: 5 cm, length: 1 cm, mass: 1 kg,"
          " Id: 1 kg m^2}\n", 9, 64, "inertia given with a shape" },
        { MAT SHAFT "disks:\n  - {name: d, node: 2, od: 5 cm, length: 1 cm}\n", 9, 6,
          "expected a mass, a density or a material with the shape" },
        { MAT SHAFT "disks:\n  - {name: d, node: 2, od: 5 cm, length: 1 cm, mass: 1 kg, "
          "density: 1 kg/m^3}\n", 9, 69, "more than one of mass, density and material" },
        { MAT SHAFT "disks:\n  - {name: d, node: 0, mass: 1 kg}\n", 9, 21,
          "node 0 out of range" },
        { MAT SHAFT "sensors:\n  - {name: A, node: 2, x: a, y: b, x_cal: [1 mm, 2 mm/A]}\n",
          9, 50, "'2 mm/A' has the wrong kind of unit; expected a sensor gain" },
        { MAT SHAFT "sensors:\n  - {name: A, node: 2, x: a, y: b, x_cal: [1 mm, 2 mm/V, "
          "0 mm/V^2, 0 mm/V^3, 0 mm/V^4, 0 mm/V^5, 0 mm/V^6]}\n", 9, 44,
          "7 coefficients; expected 1 to 6" },
        { MAT SHAFT "sensors:\n  - {name: A, node: 2, x: a, y: b, y_cal: 3}\n", 9, 43,
          "found '3'; expected 'none' or a list of coefficients" },
        { MAT SHAFT "sensors:\n  - {name: A, node: 2, x: key, y: b}\n"
          "keyphasor: {channel: key, threshold: 1 V}\n", 10, 22,
          "channel 'key' is already station A's x" },
        { MAT SHAFT "keyphasor: {channel: key, threshold: 1 V}\nspeed: {channel: key}\n",
          9, 18, "channel 'key' is already the keyphasor channel" },
        { MAT SHAFT "keyphasor: {channel: key}\n", 8, 13, "missing key 'threshold'; "
          "expected a voltage such as '2.5 V'" },
        { MAT SHAFT "ambs:\n  - {name: A, node: 2, pid: {kp: 1 A/m, kd: 1 A s/m, fb: 1 Hz}}\n",
          9, 6, "missing key 'ki'; expected a current gain such as '97.95 N/A', or k, i0 "
          "and s0" },
        { MAT SHAFT "ambs:\n  - {name: A, node: 2, ki: 1 N/A, ks: 1 N/m, pole_angle: 90 deg,"
          " pid: {kp: 1 A/m, kd: 1 A s/m, fb: 1 Hz}}\n", 9, 58, "pole angle of 90 deg" },
        { MAT SHAFT "ambs:\n  - {name: A, node: 2, ki: 1 N/A, ks: 1 N/m, r: {kq: 1 A/m}}\n",
          9, 50, "unknown key 'kq' (did you mean 'ki'?)" },
        { MAT SHAFT "ambs:\n  - {name: A, node: 2, ki: 1 N/A, ks: 1 N/m,\n"
          "     pid: {kp: 1 A/m, kd: 1 A s/m, fb: 0 rad/s}}\n", 10, 40,
          "zero angular speed '0 rad/s'" },
        { MAT SHAFT "planes:\n  - {name: P, node: 2, holes: eight, radius: 35 mm}\n", 9, 31,
          "found 'eight'; expected a whole number from 0 to 360" },
        { MAT SHAFT "planes:\n  - {name: P, node: 2}\n", 9, 6, "missing key 'radius'; "
          "expected a length" },
        { MAT SHAFT "damping: {modal_ratio: 1.5}\n", 8, 24, "damping ratio 1.5" },
        { MAT SHAFT "sample_rate: 5 mm\n", 8, 14, "'5 mm' is a length; expected a frequency "
          "such as '5 kHz'" },
        { MAT SHAFT "disks: {name: d}\n", 8, 9, "disks: found a mapping; expected a list of "
          "disks" },
        { MAT SHAFT "name: [a]\n", 8, 8, "name: found a sequence; expected a name" },
        { "- a\n- b\n", 1, 3, "found a sequence; expected a mapping of rig sections" },
    };
    int nbad = 0;
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        rig *r = (rig *)1;
        amb_diag d;
        int rc = rig_load_string("s.yaml", c[i].text, strlen(c[i].text), &r, &d);
        assert_null(r);
        char what[32];
        snprintf(what, sizeof what, "case %zu", i + 1);
        nbad += bad_mismatch(what, rc, &d, c[i].line, c[i].col, c[i].msg);
    }
    assert_int_equal(nbad, 0);
}

/* Fail our allocations one after another (yaml_doc's buffers, the rig and each of its
 * arrays): every failure is AMB_ENOMEM with nothing handed out, and ASan finds no leak. */
static void test_fault_injection(void **state)
{
    (void)state;
    const char *path = path_in("AMBKIT_SAMPLES", "bath-rig.yaml");
    long k;
    for (k = 0; k < 200; k++) {
        rig *r = (rig *)1;
        amb_diag d;
        amb_alloc_fail_after(k);
        int rc = rig_load(path, &r, &d);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK) {
            assert_int_equal(r->rotor.nelem, 14);
            rig_free(r);
            break;
        }
        assert_int_equal(rc, AMB_ENOMEM);
        assert_null(r);
    }
    /* the file buffer, the document copy and struct, the rig, materials, elements,
     * disks, sensors (2), AMBs, planes: at least 10 allocations were tried */
    assert_true(k >= 10 && k < 200);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bath_rig),
        cmocka_unit_test(test_features),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_bad_strings),
        cmocka_unit_test(test_fault_injection),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
