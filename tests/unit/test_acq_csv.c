/* test_acq_csv.c - the CSV reader: the DESIGN.md example, separators, the sample rate,
 * blocks, and every kind of bad input with its line and column.
 * Expected numbers are the file's text converted by hand (mm -> m is 1e-3 exactly as
 * written in the unit table; the product is one rounding, so 1 ulp tolerance, 4e-16). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "acq_test.h"
#include "acq_writer.h"

#define REL 4e-16

static void assert_close(double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fabs(want) + 1e-300)) {
        print_error("got %.17g, want %.17g (rel %g)\n", got, want, rel);
        fail();
    }
}

static const char design_example[] =
    "# fs_hz: 5000\n"
    "# kp_r: 18400\n"
    "# kd_r: 13.3\n"
    "# fb: 1500\n"
    "t[s],xA[mm],yA[mm],xB[mm],yB[mm],speed[rad/s],key[V]\n"
    "0.0000,0.0123,-0.0040,0.0101,0.0033,240.0,0.0\n"
    "0.0002,0.0124,-0.0041,0.0102,0.0034,240.5,5.0\n";

static void test_design_example(void **state)
{
    (void)state;
    acq_source *s = NULL;
    amb_diag d;
    assert_int_equal(csv_from_text(design_example, &s, &d), AMB_OK);
    const acq_info *in = acq_source_info(s);
    assert_int_equal(in->nchan, 7);
    assert_string_equal(in->format, "csv");
    assert_true(in->fs_hz == 5000.0);
    assert_int_equal(in->time_chan, 0);
    assert_int_equal(in->nmeta, 4);
    assert_string_equal(in->meta[1].key, "kp_r");
    assert_string_equal(acq_info_meta(in, "kd_r"), "13.3");
    assert_null(acq_info_meta(in, "nope"));
    assert_int_equal(acq_info_channel(in, "speed"), 5);
    assert_int_equal(acq_info_channel(in, "nope"), -1);
    assert_string_equal(in->chan[1].unit, "mm");
    assert_int_equal(in->chan[1].quantity, ACQ_Q_LENGTH);
    assert_int_equal(in->chan[5].quantity, ACQ_Q_SPEED);
    assert_int_equal(in->chan[6].quantity, ACQ_Q_VOLTAGE);

    acq_block b;
    acq_block_init(&b);
    assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
    assert_int_equal(b.nsamp, 2);
    assert_int_equal(b.nchan, 7);
    assert_int_equal(b.first, 0);
    assert_true(b.t0 == 0.0);
    assert_close(b.x[1 * b.stride + 0], 0.0123e-3, REL);
    assert_close(b.x[2 * b.stride + 1], -0.0041e-3, REL);
    assert_close(b.x[5 * b.stride + 1], 240.5, REL);
    assert_close(b.x[0 * b.stride + 1], 0.0002, REL);
    assert_int_equal(acq_source_next(s, &b, &d), AMB_EOF);
    acq_block_release(&b);
    s = acq_source_close(s);
    assert_null(s);
}

static void test_separators_and_details(void **state)
{
    (void)state;
    static const char *const texts[] = {
        "# fs_hz: 100\nt[s]\tx [mm]\tn[rpm]\n0\t1\t60\n0.01\t2\t120\n",
        "# fs_hz: 100\r\nt[s];x[mm];n[rpm]\r\n0;1;60\r\n0.01;2;120\r\n",
        "\xef\xbb\xbf# fs_hz : 100\n\"t\" , \"x[mm]\",n[ rpm ]\n 0 , 1 , 60 \n\n0.01,2,120",
    };
    for (size_t k = 0; k < 3; k++) {
        acq_source *s = NULL;
        amb_diag d;
        assert_int_equal(csv_from_text(texts[k], &s, &d), AMB_OK);
        const acq_info *in = acq_source_info(s);
        assert_int_equal(in->nchan, 3);
        assert_string_equal(in->chan[1].name, "x");
        assert_string_equal(in->chan[2].unit, "rpm");
        assert_int_equal(in->time_chan, 0);
        acq_block b;
        acq_block_init(&b);
        assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
        assert_int_equal(b.nsamp, 2);
        assert_close(b.x[b.stride + 1], 2e-3, REL);
        /* 120 rpm = 120 * 2 pi / 60 rad/s = 4 pi rad/s */
        assert_close(b.x[2 * b.stride + 1], 4 * M_PI, 1e-15);
        assert_int_equal(acq_source_next(s, &b, &d), AMB_EOF);
        acq_block_release(&b);
        acq_source_close(s);
    }
}

/* No fs_hz: the rate comes from the time column, 3 kHz printed to 7 decimals. */
static void test_rate_from_time(void **state)
{
    (void)state;
    size_t n = 3000, cap = n * 40 + 64, k = 0;
    char *text = malloc(cap);
    k += (size_t)snprintf(text + k, cap - k, "time,x[V]\n");
    for (size_t i = 0; i < n; i++)
        k += (size_t)snprintf(text + k, cap - k, "%.7f,%zu\n", (double)i / 3000.0, i % 7);
    acq_source *s = NULL;
    amb_diag d;
    assert_int_equal(csv_from_text(text, &s, &d), AMB_OK);
    const acq_info *in = acq_source_info(s);
    assert_int_equal(in->time_chan, 0);
    assert_int_equal(in->chan[0].quantity, ACQ_Q_TIME);
    /* (n-1) / (t[n-1] - t[0]); t rounded to 5e-8 s over 1 s: relative 5e-8 */
    assert_close(in->fs_hz, 3000.0, 1e-7);
    long long got;
    assert_int_equal(read_all(s, -1, NULL, &got, &d, NULL), AMB_EOF);
    assert_int_equal(got, (long long)n);
    acq_source_close(s);
    /* sample 700 missing: found in the first block (after it grew past 256 rows), the
     * 699 rows before it delivered, the line named (row i is on line i + 2) */
    k = (size_t)snprintf(text, cap, "time,x[V]\n");
    for (size_t i = 0; i < n; i++)
        if (i != 700)
            k += (size_t)snprintf(text + k, cap - k, "%.7f,%zu\n", (double)i / 3000.0, i % 7);
    assert_int_equal(csv_from_text(text, &s, &d), AMB_OK);
    assert_int_equal(read_all(s, -1, NULL, &got, &d, NULL), AMB_EINPUT);
    assert_int_equal(got, 700);
    assert_int_equal(d.line, 702);
    assert_non_null(strstr(d.what, "time step"));
    acq_source_close(s);
    free(text);
}

/* 200001 rows: blocks of 65536, first/t0 continuous; one bad row at the end is
 * reported after every good row has come out. */
static void test_blocks_then_error(void **state)
{
    (void)state;
    size_t n = 200001, cap = n * 24 + 64, k = 0;
    char *text = malloc(cap);
    k += (size_t)snprintf(text + k, cap - k, "# fs_hz: 1000\nt[s],x[um]\n");
    for (size_t i = 0; i < n; i++)
        k += (size_t)snprintf(text + k, cap - k, "%zu.%03zu,%zu\n", i / 1000, i % 1000, i);
    k += (size_t)snprintf(text + k, cap - k, "200.001,oops\n");
    acq_source *s = NULL;
    amb_diag d;
    assert_int_equal(csv_from_text(text, &s, &d), AMB_OK);
    acq_block b;
    acq_block_init(&b);
    long long total = 0, nb = 0;
    int rc;
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
        assert_int_equal(b.first, total);
        assert_true(b.nsamp <= acq_block_samples(2));
        assert_close(b.t0, (double)total / 1000.0, 1e-15);
        assert_close(b.x[b.stride + b.nsamp - 1], (double)(total + (long long)b.nsamp - 1) * 1e-6, REL);
        assert_int_equal(b.seq, nb);
        total += (long long)b.nsamp;
        nb++;
    }
    assert_int_equal(rc, AMB_EINPUT);
    assert_int_equal(total, (long long)n);
    assert_int_equal(nb, 4);   /* 3 x 65536 + 3393 */
    assert_int_equal(d.line, 3 + (long)n);
    assert_int_equal(d.col, 9);
    assert_string_equal(d.file, "mem.csv");
    assert_non_null(strstr(d.what, "'oops'"));
    /* the error stays */
    assert_int_equal(acq_source_next(s, &b, &d), AMB_EINPUT);
    acq_block_release(&b);
    acq_source_close(s);
    free(text);
}

/* Bad input: where it is reported (open or next), line, column, words of the message. */
static const struct bad {
    const char *text;
    int at_open;        /* 1: open fails, 0: first next() fails after the good rows */
    long line, col;
    const char *words;
} bad[] = {
    { "", 1, 0, 0, "empty file" },
    { "\n\n", 1, 0, 0, "empty file" },
    { "# fs_hz: 10\n# a: b\n", 1, 2, 0, "no header row" },
    { "# fs_hz: 10\nt[s],x[V]\n", 1, 3, 0, "no data rows" },
    { "# fs_hz: 10\nt[s],x[V]\n0,1,2\n", 1, 3, 4, "3 fields; expected 2" },
    { "# fs_hz: 10\nt[s],x[V],y[V]\n0,1\n", 1, 3, 4, "2 fields; expected 3" },
    { "# fs_hz: 10\nt[s],x[V],y[V]\n0,1,\n", 1, 3, 5, "empty field in column 3" },
    { "# fs_hz: 10\nt[s],x[V]\n0,1\n0.1,abc\n", 0, 4, 5, "'abc' in column 2 ('x') is not a number" },
    { "# fs_hz: 10\nt[s],x[V]\n0,1\n0.1,1,5\n", 0, 4, 6, "3 fields; expected 2" },
    { "# fs_hz: 10\nt[s];x[V]\n0;1\n0.1;1,5\n", 0, 4, 6, "decimal comma in column 2" },
    { "# fs_hz: 10\nt[s];x[V];y[V]\n0;1;2\n0.1;1,5;2\n", 0, 4, 6, "decimal comma in column 2" },
    { "# fs_hz: 10\nt[s],x[V]\n0,NaN\n", 1, 3, 3, "NaN or Inf" },
    { "# fs_hz: 10\nt[s],x[V]\n0,1\n0.1,-inf\n", 0, 4, 5, "NaN or Inf" },
    { "# fs_hz: 10\nt[s],x[V]\n0,1\n0.1,1e999\n", 0, 4, 5, "out of range" },
    { "# fs_hz: 10\nt[s],n[Hz]\n0,1\n0.1,1.7e308\n", 0, 4, 5, "out of range" },
    { "# fs_hz: 10\nt[s],x[V]\n2e12,1\n", 1, 3, 1, "expected |t| <= 1e12 s" },
    { "# fs_hz: 1e-7\nx[V]\n1\n", 1, 1, 10, "1e-6 to 1e9" },
    { "# fs_hz: 10\nt[s],x[V]\n0,1\n0.1,2\n0.05,3\n", 0, 5, 1, "is before" },
    { "# fs_hz: 10\nt[s],x[V]\n0,1\n0.1,2\n0.1,3\n", 0, 5, 1, "repeats" },
    { "t[s],x[V]\n0,1\n0.1,2\n0.1,3\n", 0, 4, 1, "repeats" },
    { "t[s],x[V]\n0,1\n0.1,2\n0.2,3\n0.3,3\n0.5,3\n", 0, 6, 0, "time step" },
    { "# fs_hz: 10\nt[s],x[V]\n0,1\n0.1,2\n0.3,3\n", 0, 5, 1, "time step" },
    { "x[V],y[V]\n0,1\n0.1,2\n", 1, 1, 0, "sample rate missing" },
    { "t[s],x[V]\n0,1\n", 1, 1, 0, "only one sample" },
    { "# fs_hz: fast\nx[V]\n1\n", 1, 1, 10, "fs_hz 'fast'" },
    { "# fs_hz: -5\nx[V]\n1\n", 1, 1, 10, "expected a sample rate" },
    { "# fs_hz: 10\nt[s],x[furlong]\n0,1\n", 1, 2, 8, "unknown unit '[furlong]'" },
    { "# fs_hz: 10\nt[s],x[mm\n0,1\n", 1, 2, 7, "not closed" },
    { "# fs_hz: 10\nt[s],,x\n0,1,2\n", 1, 2, 6, "no name" },
    { "# fs_hz: 10\nx,x\n0,1\n", 1, 2, 3, "given twice" },
    { "# fs_hz: 10\n# fs_hz: 20\nx\n1\n", 1, 2, 3, "given twice" },
    { "# fs_hz: 10\n0,1\n1,2\n", 1, 2, 1, "header row" },
    { "# fs_hz: 10\nx[V]\n1\n# late: 1\n", 0, 4, 1, "'#' line after the header" },
    { "# fs_hz: 10\nx[V]\n1\n1 2\n", 0, 4, 3, "'2' after the last number" },
};

static void test_bad_input(void **state)
{
    (void)state;
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        const struct bad *t = &bad[k];
        acq_source *s = NULL;
        amb_diag d;
        int rc = csv_from_text(t->text, &s, &d);
        if (!t->at_open) {
            if (rc != AMB_OK) {
                print_error("case %zu: open failed: %s\n", k, d.what);
                fail();
            }
            long long n;
            rc = read_all(s, -1, NULL, &n, &d, NULL);
            assert_true(n >= 1);   /* the good rows came out first */
            s = acq_source_close(s);
        }
        if (rc != AMB_EINPUT || d.line != t->line || d.col != t->col
            || !strstr(d.what, t->words)) {
            print_error("case %zu: rc %d at %ld:%ld '%s'; want %ld:%ld '%s'\n", k, rc, d.line,
                        d.col, d.what, t->line, t->col, t->words);
            fail();
        }
        assert_null(s);
    }
}

/* A row longer than the buffer, a name too long, too many columns. */
static void test_limits(void **state)
{
    (void)state;
    size_t n = (1u << 20) + 100;
    char *text = malloc(n + 64);
    assert_non_null(text);
    strcpy(text, "# fs_hz: 1\nx\n");
    memset(text + 13, '1', n);
    text[13 + n] = '\0';
    acq_source *s = NULL;
    amb_diag d;
    assert_int_equal(csv_from_text(text, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "line longer than"));
    assert_int_equal(d.line, 3);

    strcpy(text, "# fs_hz: 1\n");
    memset(text + 11, 'n', 70);
    strcpy(text + 81, "\n1\n");
    assert_int_equal(csv_from_text(text, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "column name of 70 bytes"));

    size_t k = (size_t)sprintf(text, "# fs_hz: 1\n");
    for (int i = 0; i < ACQ_CHAN_MAX + 1; i++)
        k += (size_t)sprintf(text + k, "%sc%d", i ? "," : "", i);
    strcpy(text + k, "\n");
    assert_int_equal(csv_from_text(text, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "1025 columns"));
    free(text);
}

/* Every allocation of open and read may fail: each failure is reported as AMB_ENOMEM
 * and (under ASan) leaks nothing. */
static void test_alloc_failures(void **state)
{
    (void)state;
    int ok = 0;
    for (long k = 0; k < 1000 && !ok; k++) {
        acq_source *s = NULL;
        amb_diag d;
        amb_alloc_fail_after(k);
        int rc = csv_from_text(design_example, &s, &d);
        if (rc == AMB_OK) {
            long long n;
            rc = read_all(s, -1, NULL, &n, &d, NULL);
            acq_source_close(s);
            if (rc == AMB_EOF)
                ok = 1;
            else
                assert_int_equal(rc, AMB_ENOMEM);
        } else {
            assert_int_equal(rc, AMB_ENOMEM);
        }
    }
    amb_alloc_fail_after(-1);
    assert_true(ok);
}

static void test_files_and_units(void **state)
{
    (void)state;
    acq_source *s = NULL;
    amb_diag d;
    write_text(tmp_path("a.csv"), design_example, strlen(design_example));
    assert_int_equal(acq_source_open(tmp_path("a.csv"), &s, &d), AMB_OK);
    assert_int_equal(acq_source_info(s)->nchan, 7);
    s = acq_source_close(s);
    write_text(tmp_path("b.TSV"), design_example, strlen(design_example));
    assert_int_equal(acq_source_open(tmp_path("b.TSV"), &s, &d), AMB_OK);
    s = acq_source_close(s);
    assert_int_equal(acq_source_open(tmp_path("missing.csv"), &s, &d), AMB_EIO);
    assert_non_null(strstr(d.what, "No such file"));
    assert_int_equal(acq_source_open(tmp_path("a.xls"), &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "unknown log type '.xls'"));
    assert_int_equal(acq_source_open(tmp_dir, &s, &d), AMB_EINPUT);

    /* the unit table: factors to SI, computed by hand */
    static const struct { const char *u; acq_quantity q; double f; } u[] = {
        { "m", ACQ_Q_LENGTH, 1 }, { "mm", ACQ_Q_LENGTH, 1e-3 }, { "um", ACQ_Q_LENGTH, 1e-6 },
        { "s", ACQ_Q_TIME, 1 }, { "rad/s", ACQ_Q_SPEED, 1 },
        { "rpm", ACQ_Q_SPEED, 0.10471975511965977 }, { "Hz", ACQ_Q_SPEED, 6.283185307179586 },
        { "V", ACQ_Q_VOLTAGE, 1 }, { "A", ACQ_Q_CURRENT, 1 }, { "", ACQ_Q_NONE, 1 },
    };
    for (size_t i = 0; i < sizeof u / sizeof u[0]; i++) {
        acq_channel ch;
        assert_int_equal(acq_channel_set(&ch, "c", u[i].u), AMB_OK);
        assert_int_equal(ch.quantity, u[i].q);
        assert_close(ch.to_si, u[i].f, 2e-16);
    }
    acq_channel ch;
    assert_int_equal(acq_channel_set(&ch, "c", "inch"), AMB_EINPUT);
    assert_int_equal(acq_channel_set(&ch, "", "m"), AMB_EINPUT);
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

/* Headers as labs write them: every unit form, a pandas index (unnamed, "index",
 * "Unnamed: 0"), time in ms and us, and a ';' file with a decimal comma. Each case is a
 * header and one data row with the value 2.5 (2,5) in every column; want: the channel's
 * name, unit and the SI value 2.5 x the unit's factor (from the unit table, by hand). */
static void test_lab_headers(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        const char *name[4], *unit[4];
        double si[4];          /* SI value of 2.5 in each channel */
        const char *assumed;   /* what the reader says it assumed, NULL: nothing */
    } cases[] = {
        { "# fs_hz: 10\nxA [mm],yA (um),speed/rad/s,key in mV\n2.5,2.5,2.5,2.5\n",
          { "xA", "yA", "speed", "key" }, { "mm", "um", "rad/s", "mV" },
          { 2.5e-3, 2.5e-6, 2.5, 2.5e-3 }, NULL },
        { "# fs_hz: 10\n,t (ms),x (mil),n (kHz)\n0,2.5,2.5,2.5\n",
          { "t", "x", "n", NULL }, { "ms", "mil", "kHz", NULL },
          { 2.5e-3, 2.5 * 25.4e-6, 2.5 * 2 * M_PI * 1e3, 0 }, "column 1 an index (not read)" },
        { "# fs_hz: 10\nindex,time in us,x in in,i (mA)\n7,2.5,2.5,2.5\n",
          { "time", "x", "i", NULL }, { "us", "in", "mA", NULL },
          { 2.5e-6, 2.5 * 0.0254, 2.5e-3, 0 }, "column 1 an index (not read)" },
        { "# fs_hz: 10\nUnnamed: 0,\"xA [um]\",speed (Hz),i [A]\n0,2.5,2.5,2.5\n",
          { "xA", "speed", "i", NULL }, { "um", "Hz", "A", NULL },
          { 2.5e-6, 2.5 * 2 * M_PI, 2.5, 0 }, "column 1 an index (not read)" },
        { "# fs_hz: 10\nt [s];x [mm];n (rpm)\n2,5;2,5;2,5\n",
          { "t", "x", "n", NULL }, { "s", "mm", "rpm", NULL },
          { 2.5, 2.5e-3, 2.5 * 2 * M_PI / 60, 0 }, "';' separated, decimal comma" },
        { "# fs_hz: 10\nt\tx/V\tA/B\n2.5\t2.5\t2.5\n",   /* "A/B": no unit, the name */
          { "t", "x", "A/B", NULL }, { "", "V", "", NULL },
          { 2.5, 2.5, 2.5, 0 }, "'tab' separated, decimal point" },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        acq_source *s = NULL;
        amb_diag d;
        if (csv_from_text(cases[k].text, &s, &d) != AMB_OK) {
            print_error("case %zu: %s\n", k, d.what);
            fail();
        }
        const acq_info *in = acq_source_info(s);
        size_t n = 0;
        while (n < 4 && cases[k].name[n])
            n++;
        assert_int_equal(in->nchan, n);
        if (cases[k].assumed)
            assert_string_equal(in->assumed, cases[k].assumed);
        else
            assert_null(in->assumed);
        acq_block b;
        acq_block_init(&b);
        assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
        for (size_t c = 0; c < n; c++) {
            assert_string_equal(in->chan[c].name, cases[k].name[c]);
            assert_string_equal(in->chan[c].unit, cases[k].unit[c]);
            assert_close(b.x[c * b.stride], cases[k].si[c], 2 * REL);
        }
        acq_block_release(&b);
        acq_source_close(s);
    }
    /* refusals at the header cell: an unknown (unit), an index only */
    static const struct { const char *text; long col; const char *words; } refused[] = {
        { "# fs_hz: 10\nt[s],x (furlong)\n0,1\n", 9, "unknown unit '(furlong)' of column 'x'" },
        { "# fs_hz: 10\nt[s],x (mm\n0,1\n", 8, "not closed" },
        { "# fs_hz: 10\nindex\n0\n", 1, "only an index column" },
    };
    for (size_t k = 0; k < sizeof refused / sizeof refused[0]; k++) {
        acq_source *s = NULL;
        amb_diag d;
        assert_int_equal(csv_from_text(refused[k].text, &s, &d), AMB_EINPUT);
        if (d.line != 2 || d.col != refused[k].col || !strstr(d.what, refused[k].words)) {
            print_error("bad %zu: %ld:%ld %s\n", k, d.line, d.col, d.what);
            fail();
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_design_example),
        cmocka_unit_test(test_separators_and_details),
        cmocka_unit_test(test_rate_from_time),
        cmocka_unit_test(test_blocks_then_error),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_alloc_failures),
        cmocka_unit_test(test_files_and_units),
        cmocka_unit_test(test_lab_headers),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
