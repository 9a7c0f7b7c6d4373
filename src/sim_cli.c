/* sim_cli.c - the recording options of `ambkit simulate` (sim_cli.h). */
#include "sim_cli.h"

#include <math.h>
#include <string.h>

#include "qty.h"
#include "sim_gravity.h"

const struct option sim_cli_options[SIM_CLI_NOPT] = {
    { "gravity", required_argument, NULL, SIM_CLI_OPT0 },
    { "offset-um", required_argument, NULL, SIM_CLI_OPT0 + 1 },
    { "offset-rms-um", required_argument, NULL, SIM_CLI_OPT0 + 2 },
    { "gain-error-rms", required_argument, NULL, SIM_CLI_OPT0 + 3 },
    { "glitch-um", required_argument, NULL, SIM_CLI_OPT0 + 4 },
    { "glitch-rate", required_argument, NULL, SIM_CLI_OPT0 + 5 },
};

int sim_cli_set(sim_cli_rec *a, int val, const char *arg, char *err, size_t n)
{
    char e[160];
    double v = 0;
    size_t nv = 0;
    sim_record_opts *o = &a->rec;
    switch (val - SIM_CLI_OPT0) {
    case 0:
        a->gravity_given = 1;
        a->gravity_off = !strcmp(arg, "off") || !strcmp(arg, "none");
        if (!a->gravity_off && (qty_read(arg, "rad", QTY_BARE, &a->gravity_dir, e, sizeof e)
                                != 0 || !(fabs(a->gravity_dir) <= 4 * M_PI)))
            goto bad;
        return 0;
    case 1:
        if (qty_list(arg, "um", QTY_BARE, o->offset, SIM_RECORD_MAXCH, &nv, e, sizeof e) != 0
            || nv == 0)
            goto bad;
        for (size_t k = 0; k < nv; k++)
            if (!(fabs(o->offset[k]) <= 1e4))
                goto bad;
            else
                o->offset[k] *= 1e-6;
        o->noffset = nv;
        return 0;
    default:
        if (qty_read(arg, val - SIM_CLI_OPT0 == 5 ? "Hz" : val - SIM_CLI_OPT0 == 3 ? "" : "um",
                     QTY_BARE, &v, e, sizeof e) != 0 || !(v >= 0) || !(v <= 1e4))
            goto bad;
        if (val - SIM_CLI_OPT0 == 2)
            o->offset_rms = v * 1e-6;
        else if (val - SIM_CLI_OPT0 == 3 && v < 0.5)
            o->gain_rms = v;
        else if (val - SIM_CLI_OPT0 == 4)
            o->glitch_size = v * 1e-6;
        else if (val - SIM_CLI_OPT0 == 5)
            o->glitch_rate = v;
        else
            goto bad;
        return 0;
    }
bad:;
    static const char *const what[SIM_CLI_NOPT] = {
        "an angle such as -90deg, or off", "a list of um, one per displacement channel, "
        "e.g. 12,-30,5,18 (each within +-1e4 um)", "um rms >= 0", "a ratio 0 <= R < 0.5 "
        "(0.01 or 1%)", "um >= 0", "spikes per second >= 0, e.g. 0.5" };
    const struct option *op = &sim_cli_options[val - SIM_CLI_OPT0];
    snprintf(err, n, "--%s '%s': expected %s", op->name, arg, what[val - SIM_CLI_OPT0]);
    return -1;
}

void sim_cli_apply(const sim_cli_rec *a, const rig *r, simulate_opts *o)
{
    o->rec = a->rec;
    if (!a->gravity_given) {
        o->gravity[0] = r->gravity[0];
        o->gravity[1] = r->gravity[1];
    } else if (a->gravity_off) {
        o->gravity[0] = o->gravity[1] = 0;
    } else {
        o->gravity[0] = SIM_GRAVITY_G0 * cos(a->gravity_dir);
        o->gravity[1] = SIM_GRAVITY_G0 * sin(a->gravity_dir);
    }
}

int sim_cli_meta_add(acq_meta_item *m, size_t *n, const char *key, const char *v)
{
    m[*n].key = amb_strdup(key);
    m[*n].value = amb_strdup(v);
    if (!m[*n].key || !m[*n].value)
        return -1;
    (*n)++;
    return 0;
}

/* "xA 12.5, yA -3, ..." of the per-channel values v (times scale). */
static void per_channel(char *buf, size_t nb, const double *v, double scale,
                        const rotor_desc *d)
{
    buf[0] = 0;
    for (size_t c = 0; c < 2 * d->nsensor; c++) {
        size_t used = strlen(buf);
        snprintf(buf + used, nb - used, "%s%c%s %.6g", c ? ", " : "", c % 2 ? 'y' : 'x',
                 d->sensor[c / 2].name, v[c] * scale + 0.0);
    }
}

int sim_cli_meta(acq_meta_item *m, size_t *n, const simulate_opts *o,
                 const simulate_info *in, const rotor_desc *d)
{
    char buf[1024];
    snprintf(buf, sizeof buf, "%.6g %.6g (x, y; weight %.6g N)", o->gravity[0],
             o->gravity[1], in->weight);
    if (sim_cli_meta_add(m, n, "gravity_m_per_s2", buf) != 0)
        return -1;
    per_channel(buf, sizeof buf, in->offset, 1e6, d);
    if (sim_cli_meta_add(m, n, "sensor_offset_um", buf) != 0)
        return -1;
    per_channel(buf, sizeof buf, in->gain, 1.0, d);
    if (sim_cli_meta_add(m, n, "sensor_gain_error", buf) != 0)
        return -1;
    snprintf(buf, sizeof buf, "%.6g um at %.6g per s per channel", o->rec.glitch_size * 1e6,
             o->rec.glitch_size > 0 ? o->rec.glitch_rate : 0.0);
    return sim_cli_meta_add(m, n, "glitches", buf);
}

void sim_cli_text(FILE *f, const simulate_opts *o, const simulate_info *in,
                  const rotor_desc *d)
{
    if (in->weight > 0)
        fprintf(f, "gravity      (%.4g, %.4g) m/s^2 in x, y; weight %.5g N\n", o->gravity[0],
                o->gravity[1], in->weight);
    else
        fprintf(f, "gravity      off (a vertical rotor)\n");
    for (size_t j = 0; in->weight > 0 && j < 2 * d->namb; j++)
        fprintf(f, "bearing %s-%c  static control current %.4g A\n", d->amb[j / 2].name,
                j % 2 ? 's' : 'r', in->current[j]);
    fprintf(f, "sensors      static under the weight + offset [um]:");
    for (size_t c = 0; c < 2 * d->nsensor; c++) {
        double sag = fabs(in->sag[c]) < 5e-9 ? 0.0 : in->sag[c] * 1e6;   /* no "-0.00" */
        double off = fabs(in->offset[c]) < 5e-9 ? 0.0 : in->offset[c] * 1e6;
        fprintf(f, "  %c%s %.2f%+.2f", c % 2 ? 'y' : 'x', d->sensor[c / 2].name, sag, off);
    }
    fprintf(f, "\n");
    if (o->rec.glitch_size > 0 && o->rec.glitch_rate > 0)
        fprintf(f, "glitches     %.4g um spikes, %.4g per s per channel\n",
                o->rec.glitch_size * 1e6, o->rec.glitch_rate);
}

void sim_cli_json(json_t *root, const simulate_opts *o, const simulate_info *in,
                  const rotor_desc *d)
{
    json_t *g = json_object(), *st = json_object_get(root, "stations"), *br = json_array();
    json_object_set_new(g, "x", json_real(o->gravity[0]));
    json_object_set_new(g, "y", json_real(o->gravity[1]));
    json_object_set_new(root, "gravity_m_per_s2", g);
    json_object_set_new(root, "weight_N", json_real(in->weight));
    json_object_set_new(root, "glitch_size_m", json_real(o->rec.glitch_size));
    json_object_set_new(root, "glitch_rate_Hz", json_real(o->rec.glitch_rate));
    for (size_t k = 0; k < d->nsensor; k++) {
        json_t *s = json_array_get(st, k);
        json_object_set_new(s, "static_x_m", json_real(in->sag[2 * k]));
        json_object_set_new(s, "static_y_m", json_real(in->sag[2 * k + 1]));
        json_object_set_new(s, "offset_x_m", json_real(in->offset[2 * k]));
        json_object_set_new(s, "offset_y_m", json_real(in->offset[2 * k + 1]));
    }
    for (size_t b = 0; b < d->namb; b++) {
        json_t *o1 = json_object(), *c = json_object();
        json_object_set_new(c, "r", json_real(in->current[2 * b]));
        json_object_set_new(c, "s", json_real(in->current[2 * b + 1]));
        json_object_set_new(o1, "bearing", json_string(d->amb[b].name));
        json_object_set_new(o1, "static_current_A", c);
        json_array_append_new(br, o1);
    }
    json_object_set_new(root, "bearings", br);
}
