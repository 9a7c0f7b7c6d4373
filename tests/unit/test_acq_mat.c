/* test_acq_mat.c - .mat logs: dSPACE recordings (v5 and v7.3) and the plain layout
 * written here with matio, the writer's round trip, and the files that must be refused.
 * Reference values: the samples written (doubles: exact; unit factors as in the unit
 * table, one rounding: 4e-16). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <matio.h>

#include "acq_mat.h"
#include "acq_test.h"
#include "acq_writer.h"

#define N 70000   /* more than one block (65536) for 3 channels */

static void assert_close(double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fabs(want) + 1e-300)) {
        print_error("got %.17g, want %.17g\n", got, want);
        fail();
    }
}

/* Open path, which must succeed (the reader's message if not). */
static acq_source *open_ok(const char *path)
{
    acq_source *s = NULL;
    amb_diag d;
    if (acq_source_open(path, &s, &d) != AMB_OK) {
        print_error("%s: %s\n", path, d.what);
        fail();
    }
    return s;
}

static matvar_t *text_var(const char *name, const char *s)
{
    size_t dims[2] = { 1, strlen(s) };
    return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, (void *)s, 0);
}

static matvar_t *vec(const char *name, const double *x, size_t n)
{
    size_t dims[2] = { 1, n };
    return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)x, 0);
}

static double sig(int k, size_t i)
{
    return k == 0 ? (double)i / 1000.0 : (double)k * 0.5 + 1e-3 * (double)(i % 1000);
}

/* rec.X.Name = 'Time', rec.X.Data = t; rec.Y(k).Name = path with [unit], rec.Y(k).Data,
 * rec.Y(k).Unit = units[k] (no Unit field if units is NULL) */
static void write_dspace_u(const char *path, enum mat_ft ver, const char *const *names,
                           const char *const *units, size_t ny, size_t n, int compress)
{
    mat_t *m = Mat_CreateVer(path, NULL, ver);
    assert_non_null(m);
    const char *top[] = { "X", "Y", "Description", NULL };
    const char *xf[] = { "Name", "Type", "Data", "Unit", NULL };
    size_t one[2] = { 1, 1 }, yd[2] = { 1, ny };
    matvar_t *rec = Mat_VarCreateStruct2("rec", 2, one, top);
    matvar_t *X = Mat_VarCreateStruct2("X", 2, one, xf);
    matvar_t *Y = units ? Mat_VarCreateStruct2("Y", 2, yd, xf)
                        : Mat_VarCreateStruct("Y", 2, yd, xf, 3);
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++)
        x[i] = sig(0, i);
    Mat_VarSetStructFieldByName(X, "Name", 0, text_var(NULL, "Time"));
    Mat_VarSetStructFieldByName(X, "Data", 0, vec(NULL, x, n));
    Mat_VarSetStructFieldByName(X, "Unit", 0, text_var(NULL, "s"));
    for (size_t k = 0; k < ny; k++) {
        for (size_t i = 0; i < n; i++)
            x[i] = sig((int)k + 1, i);
        Mat_VarSetStructFieldByName(Y, "Name", k, text_var(NULL, names[k]));
        Mat_VarSetStructFieldByName(Y, "Data", k, vec(NULL, x, n));
        Mat_VarSetStructFieldByName(Y, "Type", k, text_var(NULL, "Continuous"));
        if (units)
            Mat_VarSetStructFieldByName(Y, "Unit", k, text_var(NULL, units[k]));
    }
    Mat_VarSetStructFieldByName(rec, "X", 0, X);
    Mat_VarSetStructFieldByName(rec, "Y", 0, Y);
    Mat_VarSetStructFieldByName(rec, "Description", 0, text_var(NULL, "test recording"));
    assert_int_equal(Mat_VarWrite(m, rec, compress ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE), 0);
    matvar_t *meta = text_var("meta", "kp_r: 18400\noperator: J. Li");
    assert_int_equal(Mat_VarWrite(m, meta, compress ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(meta);
    Mat_VarFree(rec);
    Mat_Close(m);
    free(x);
}

static void write_dspace(const char *path, enum mat_ft ver, const char *const *names, size_t ny,
                         size_t n, int compress)
{
    write_dspace_u(path, ver, names, NULL, ny, n, compress);
}

static void test_dspace(void **state)
{
    (void)state;
    static const char *const names[] = { "Platform/Model Root/\"xA[mm]\"", "Model Root/yA [um]",
                                         "key" };
    static const enum mat_ft vers[] = { MAT_FT_MAT5, MAT_FT_MAT73 };
    for (int v = 0; v < 2; v++) {
        const char *path = tmp_path(v ? "ds73.mat" : "ds5.mat");
        write_dspace(path, vers[v], names, 3, N, 0);
        acq_source *s = open_ok(path);
        amb_diag d;
        const acq_info *in = acq_source_info(s);
        assert_string_equal(in->format, "mat");
        assert_int_equal(in->nchan, 4);
        assert_string_equal(in->chan[0].name, "Time");
        assert_int_equal(in->time_chan, 0);
        assert_string_equal(in->chan[1].name, "xA");
        assert_string_equal(in->chan[1].unit, "mm");
        assert_string_equal(in->chan[2].name, "yA");
        assert_string_equal(in->chan[2].unit, "um");
        assert_string_equal(in->chan[3].name, "key");
        assert_int_equal(in->chan[3].quantity, ACQ_Q_NONE);
        assert_close(in->fs_hz, 1000.0, 1e-12);   /* (N-1) / t[N-1], t = i/1000 */
        assert_int_equal(in->nsamp_hint, N);
        assert_string_equal(acq_info_meta(in, "operator"), "J. Li");
        acq_block b;
        acq_block_init(&b);
        long long total = 0;
        int rc;
        while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
            assert_int_equal(b.first, total);
            for (size_t i = 0; i < b.nsamp; i += 997) {
                size_t g = (size_t)b.first + i;
                assert_close(b.x[i], sig(0, g), 0);
                assert_close(b.x[b.stride + i], sig(1, g) * 1e-3, 4e-16);
                assert_close(b.x[2 * b.stride + i], sig(2, g) * 1e-6, 4e-16);
                assert_close(b.x[3 * b.stride + i], sig(3, g), 0);
            }
            total += (long long)b.nsamp;
        }
        assert_int_equal(rc, AMB_EOF);
        assert_int_equal(total, N);
        acq_block_release(&b);
        acq_source_close(s);
    }
    acq_source *s = NULL;
    amb_diag d;
    const char *path = tmp_path("ds73.mat");
    /* a bad unit in a signal name */
    static const char *const bad[] = { "x[furlong]" };
    write_dspace(path, MAT_FT_MAT73, bad, 1, 10, 0);
    assert_int_equal(acq_source_open(path, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "unknown unit '[furlong]'"));
}

/* Names and units as ControlDesk writes them: block paths, the unit in Y(k).Unit or in
 * brackets at the end of the name with a '/' in it, quotes around the name; compressed
 * (MATLAB's default save) and not. */
static void test_dspace_controldesk(void **state)
{
    (void)state;
    static const char *const names[] = { "Model Root/Sensors/xA", " \"Model Root/Sensors/speed[rad/s]\"",
                                         "Model Root/Sensors/yA", "Platform/Model Root/\"key\"",
                                         "Model Root/Sensors/n[rpm]" };
    static const char *const units[] = { "mm", "", "[\xc2\xb5m]", " V ", "rad/s" };
    static const char *const want_name[] = { "xA", "speed", "yA", "key", "n" };
    static const char *const want_unit[] = { "mm", "rad/s", "\xc2\xb5m", "V", "rpm" };
    static const double want_si[] = { 1e-3, 1.0, 1e-6, 1.0, 6.283185307179586 / 60 };
    {
        const char *path = tmp_path("cd.mat");
        write_dspace_u(path, MAT_FT_MAT5, names, units, 5, 3000, 0);
        acq_source *s = open_ok(path);
        amb_diag d;
        const acq_info *in = acq_source_info(s);
        assert_int_equal(in->nchan, 6);
        for (int k = 0; k < 5; k++) {
            assert_string_equal(in->chan[k + 1].name, want_name[k]);
            assert_string_equal(in->chan[k + 1].unit, want_unit[k]);   /* the name's wins */
            assert_close(in->chan[k + 1].to_si, want_si[k], 1e-15);
        }
        acq_block b;
        acq_block_init(&b);
        assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
        assert_int_equal(b.nsamp, 3000);
        for (int k = 0; k < 5; k++)
            assert_close(b.x[(size_t)(k + 1) * b.stride + 2999], sig(k + 1, 2999) * want_si[k],
                         4e-16);
        acq_block_release(&b);
        acq_source_close(s);
    }
    /* a unit of the wrong sort in Unit is refused, naming the signal */
    static const char *const bad_u[] = { "mm", "furlong", "um", "V", "rpm" };
    const char *path = tmp_path("cd.mat");
    write_dspace_u(path, MAT_FT_MAT5, names, bad_u, 5, 10, 0);
    acq_source *s = NULL;
    amb_diag d;
    assert_int_equal(acq_source_open(path, &s, &d), AMB_OK);   /* speed's [rad/s] wins */
    acq_source_close(s);
    static const char *const bad_u2[] = { "mm", "", "furlong", "V", "rpm" };
    write_dspace_u(path, MAT_FT_MAT5, names, bad_u2, 5, 10, 0);
    assert_int_equal(acq_source_open(path, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "signal Y(3) 'yA': unknown unit '[furlong]' (its Unit)"));
}

/* MATLAB's default save (compressed v5) of a ControlDesk recording, written by hand
 * with zlib by tests/data/dspace_mat.py (not matio) from `ambkit simulate
 * samples/bath-rig.yaml --speed 300 --duration 0.1 --fs 2000 --noise-um 0.3`: units in
 * Y(k).Unit ('mm', 'V') and in the name ("Model Root/Sensors/speed[rad/s]"), read whole
 * within the memory limit, and refused above it. */
static void test_dspace_compressed(void **state)
{
    (void)state;
    char path[600];
    const char *dir = getenv("AMBKIT_TESTDATA");
    snprintf(path, sizeof path, "%s/controldesk-v7.mat", dir ? dir : "tests/data");
    static const char *const want_name[] = { "Time", "xA", "yA", "xB", "yB", "speed", "key" };
    static const char *const want_unit[] = { "s", "mm", "mm", "mm", "mm", "rad/s", "V" };
    acq_source *s = open_ok(path);
    const acq_info *in = acq_source_info(s);
    assert_int_equal(in->nchan, 7);
    for (int k = 0; k < 7; k++) {
        assert_string_equal(in->chan[k].name, want_name[k]);
        assert_string_equal(in->chan[k].unit, want_unit[k]);
    }
    assert_close(in->fs_hz, 2000.0, 1e-9);   /* 200 samples, t = i / 2000 */
    assert_string_equal(acq_info_meta(in, "kp_r"), "15300");
    acq_block b;
    acq_block_init(&b);
    amb_diag d;
    assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
    assert_int_equal(b.nsamp, 200);
    for (size_t i = 0; i < b.nsamp; i++) {
        assert_close(b.x[5 * b.stride + i], 300.0, 1e-15);   /* --speed 300, in rad/s */
        assert_true(fabs(b.x[b.stride + i]) < 1e-3);          /* xA in m: mm went to SI */
    }
    assert_int_equal(acq_source_next(s, &b, &d), AMB_EOF);
    acq_block_release(&b);
    acq_source_close(s);
    setenv("AMBKIT_MAT_MAX_MIB", "0.001", 1);   /* 1 KiB; the file needs 7 x 200 x 8 B + */
    assert_int_equal(acq_source_open(path, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "above the limit of 0.001 MiB"));
    setenv("AMBKIT_MAT_MAX_MIB", "lots", 1);
    assert_int_equal(acq_source_open(path, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "AMBKIT_MAT_MAX_MIB='lots'"));
    unsetenv("AMBKIT_MAT_MAX_MIB");
}

/* The plain layout through the writer and back; CSV text -> .mat -> values. */
static void test_plain_round_trip(void **state)
{
    (void)state;
    acq_channel ch[3];
    acq_channel_set(&ch[0], "t", "s");
    acq_channel_set(&ch[1], "xA", "mm");
    acq_channel_set(&ch[2], "speed", "rpm");
    acq_meta_item meta[2] = { { "kp_r", "18400" }, { "run date", "2015-03-04" } };
    acq_writer_spec sp = { 3, ch, 0, 2000, 2, meta, 0, 0 };
    const char *path = tmp_path("plain.mat");
    acq_writer *w = NULL;
    amb_diag d;
    assert_int_equal(acq_writer_open(path, &sp, 0, &w, &d), AMB_OK);
    acq_block b;
    acq_block_init(&b);
    for (int k = 0; k < 3; k++) {
        assert_int_equal(acq_block_reserve(&b, 3, 40000), AMB_OK);
        b.nsamp = 40000;
        b.first = k * 40000;
        for (size_t i = 0; i < b.nsamp; i++) {
            double g = (double)(b.first + (long long)i);
            b.x[i] = g / 2000.0;
            b.x[b.stride + i] = 1e-6 * g;
            b.x[2 * b.stride + i] = 100 + g * 1e-3;
        }
        b.t0 = b.x[0];
        assert_int_equal(acq_writer_write(w, &b, &d), AMB_OK);
    }
    assert_int_equal(acq_writer_close(w, &d), AMB_OK);
    acq_source *s = NULL;
    assert_int_equal(acq_source_open(path, &s, &d), AMB_OK);
    const acq_info *in = acq_source_info(s);
    assert_int_equal(in->nchan, 3);
    assert_string_equal(in->chan[0].name, "t");   /* the writer's order, kept by units */
    assert_string_equal(in->chan[1].name, "xA");
    assert_string_equal(in->chan[1].unit, "mm");
    assert_string_equal(in->chan[2].unit, "rpm");
    assert_int_equal(in->time_chan, 0);
    assert_true(in->fs_hz == 2000.0);
    assert_string_equal(in->meta[0].key, "fs_hz");
    assert_string_equal(acq_info_meta(in, "run date"), "2015-03-04");
    long long total = 0;
    int rc;
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
        for (size_t i = 0; i < b.nsamp; i++) {
            double g = (double)(b.first + (long long)i);
            assert_close(b.x[i], g / 2000.0, 0);
            assert_close(b.x[b.stride + i], 1e-6 * g, 1e-15);   /* m -> mm -> m: 2 roundings */
            assert_close(b.x[2 * b.stride + i], 100 + g * 1e-3, 1e-15);
        }
        total += (long long)b.nsamp;
    }
    assert_int_equal(rc, AMB_EOF);
    assert_int_equal(total, 120000);
    acq_source_close(s);
    acq_block_release(&b);

    /* names MATLAB cannot take are refused before anything is written */
    strcpy(ch[1].name, "x-A");
    assert_int_equal(acq_writer_open(tmp_path("bad.mat"), &sp, 0, &w, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "not a MATLAB variable name"));
    assert_int_equal(access(tmp_path("bad.mat"), F_OK), -1);
    assert_int_equal(access(tmp_path("bad.mat.part"), F_OK), -1);
}

/* Plain files written by hand: meta as a struct, scalars as metadata, no units. */
static void test_plain_by_hand(void **state)
{
    (void)state;
    const char *path = tmp_path("hand.mat");
    mat_t *m = Mat_CreateVer(path, NULL, MAT_FT_MAT5);
    double x[5] = { 1, 2, 3, 4, 5 }, y[5] = { 0.5, 0.25, 0, -0.25, -0.5 }, fs = 50;
    matvar_t *v = vec("x", x, 5);
    Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    v = vec("y", y, 5);
    Mat_VarWrite(m, v, MAT_COMPRESSION_ZLIB);   /* compressed plain vectors read too */
    Mat_VarFree(v);
    v = vec("fs_hz", &fs, 1);
    Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    const char *mf[] = { "operator", "kp", NULL };
    size_t one[2] = { 1, 1 };
    double kp = 18400;
    v = Mat_VarCreateStruct2("meta", 2, one, mf);
    Mat_VarSetStructFieldByName(v, "operator", 0, text_var(NULL, "J. Li"));
    Mat_VarSetStructFieldByName(v, "kp", 0, vec(NULL, &kp, 1));
    Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    Mat_Close(m);
    acq_source *s = NULL;
    amb_diag d;
    assert_int_equal(acq_source_open(path, &s, &d), AMB_OK);
    const acq_info *in = acq_source_info(s);
    assert_int_equal(in->nchan, 2);
    assert_true(in->fs_hz == 50);
    assert_int_equal(in->time_chan, -1);
    assert_string_equal(acq_info_meta(in, "operator"), "J. Li");
    assert_string_equal(acq_info_meta(in, "kp"), "18400");
    double *vals;
    long long n;
    assert_int_equal(read_all(s, 1, &vals, &n, &d, NULL), AMB_EOF);
    assert_int_equal(n, 5);
    assert_true(vals[4] == -0.5);
    free(vals);
    acq_source_close(s);
}

static void write_vars(const char *path, int kind)
{
    mat_t *m = Mat_CreateVer(path, NULL, MAT_FT_MAT73);
    double a[4] = { 0, 1, 2, 3 }, t[4] = { 0, 0.1, 0.1, 0.3 }, nan4[4] = { 1, NAN, 2, 3 };
    matvar_t *v = NULL;
    switch (kind) {
    case 0: v = text_var("comment", "no numbers here"); break;
    case 1: v = vec("a", a, 4); Mat_VarWrite(m, v, MAT_COMPRESSION_NONE); Mat_VarFree(v);
            v = vec("b", a, 3); break;
    case 2: v = vec("a", a, 4); break;   /* no fs_hz, no time */
    case 3: v = vec("t", t, 4); Mat_VarWrite(m, v, MAT_COMPRESSION_NONE); Mat_VarFree(v);
            v = vec("a", a, 4); break;   /* time repeats */
    case 4: v = vec("fs_hz", a + 3, 1); Mat_VarWrite(m, v, MAT_COMPRESSION_NONE); Mat_VarFree(v);
            v = vec("a", nan4, 4); break;
    default: {
        const char *uf[] = { "a", NULL };
        size_t one[2] = { 1, 1 };
        v = vec("fs_hz", a + 3, 1); Mat_VarWrite(m, v, MAT_COMPRESSION_NONE); Mat_VarFree(v);
        v = vec("a", a, 4); Mat_VarWrite(m, v, MAT_COMPRESSION_NONE); Mat_VarFree(v);
        v = Mat_VarCreateStruct2("units", 2, one, uf);
        Mat_VarSetStructFieldByName(v, "a", 0, text_var(NULL, "inch"));
    } }
    Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    Mat_Close(m);
}

static void test_bad_mat(void **state)
{
    (void)state;
    static const struct { int at_open; const char *words; } cases[] = {
        { 1, "no channel variables" },
        { 1, "has 3 samples and 'a' 4" },
        { 1, "sample rate missing" },
        { 0, "expected increasing time" },
        { 0, "NaN or Inf in 'a', sample 1" },
        { 1, "units.a = 'inch': unknown unit" },
    };
    for (int k = 0; k < 6; k++) {
        const char *path = tmp_path("v.mat");
        unlink(path);
        write_vars(path, k);
        acq_source *s = NULL;
        amb_diag d;
        int rc = acq_source_open(path, &s, &d);
        if (!cases[k].at_open) {
            if (rc != AMB_OK)
                print_error("case %d: open: %s\n", k, d.what);
            assert_int_equal(rc, AMB_OK);
            long long n;
            rc = read_all(s, -1, NULL, &n, &d, NULL);
            acq_source_close(s);
        }
        if (rc != AMB_EINPUT || !strstr(d.what, cases[k].words)) {
            print_error("case %d: rc %d '%s'\n", k, rc, d.what);
            fail();
        }
        assert_string_equal(d.file, path);
    }
    acq_source *s = NULL;
    amb_diag d;
    write_text(tmp_path("text.mat"), "hello\n", 6);
    assert_int_equal(acq_source_open(tmp_path("text.mat"), &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "not a MATLAB .mat file"));
    write_text(tmp_path("empty.mat"), "", 0);
    assert_int_equal(acq_source_open(tmp_path("empty.mat"), &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "empty file"));
    assert_int_equal(acq_source_open(tmp_path("none.mat"), &s, &d), AMB_EIO);
}

static int setup(void **state)
{
    (void)state;
    return tmpdir_make() ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tmpdir_remove();
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dspace),
        cmocka_unit_test(test_dspace_controldesk),
        cmocka_unit_test(test_dspace_compressed),
        cmocka_unit_test(test_plain_round_trip),
        cmocka_unit_test(test_plain_by_hand),
        cmocka_unit_test(test_bad_mat),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
