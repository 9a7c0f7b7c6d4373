/* acq_channel.c - unit tags of log channels: what they measure and the factor to SI. */
#include <string.h>

#include "acq_writer.h"

#define TWO_PI 6.283185307179586476925286766559

/* Every unit a log header may carry (docs/logs.md "Units"), with its quantity and the
 * factor that takes a file value to SI: s, m, rad/s, V, A. The one table the log readers
 * (CSV, .mat, .amb, Comedi) and the rig's channel map look units up in. */
static const struct unit {
    const char *tag;
    acq_quantity q;
    double to_si;
} units[] = {
    { "",      ACQ_Q_NONE,    1.0 },
    { "s",     ACQ_Q_TIME,    1.0 },
    { "ms",    ACQ_Q_TIME,    1e-3 },
    { "us",    ACQ_Q_TIME,    1e-6 },
    { "\xc2\xb5s", ACQ_Q_TIME, 1e-6 },     /* U+00B5 micro sign */
    { "m",     ACQ_Q_LENGTH,  1.0 },
    { "mm",    ACQ_Q_LENGTH,  1e-3 },
    { "um",    ACQ_Q_LENGTH,  1e-6 },
    { "\xc2\xb5m", ACQ_Q_LENGTH, 1e-6 },   /* U+00B5 micro sign, as dSPACE writes it */
    { "\xce\xbcm", ACQ_Q_LENGTH, 1e-6 },   /* U+03BC Greek mu */
    { "mil",   ACQ_Q_LENGTH,  25.4e-6 },     /* a thousandth of an inch */
    { "in",    ACQ_Q_LENGTH,  0.0254 },
    { "rad/s", ACQ_Q_SPEED,   1.0 },
    { "rpm",   ACQ_Q_SPEED,   TWO_PI / 60.0 },
    { "Hz",    ACQ_Q_SPEED,   TWO_PI },      /* revolutions per second */
    { "kHz",   ACQ_Q_SPEED,   TWO_PI * 1e3 },
    { "V",     ACQ_Q_VOLTAGE, 1.0 },
    { "mV",    ACQ_Q_VOLTAGE, 1e-3 },
    { "A",     ACQ_Q_CURRENT, 1.0 },
    { "mA",    ACQ_Q_CURRENT, 1e-3 },
};

const char *acq_channel_known_units(void)
{
    return "s, ms, us, m, mm, um, mil, in, rad/s, rpm, Hz, kHz, V, mV, A, mA or none";
}

/* The entry of unit tag `unit` (NULL if unknown). */
static const struct unit *find_unit(const char *unit)
{
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (strcmp(units[i].tag, unit) == 0)
            return &units[i];
    return NULL;
}

int acq_channel_unit(const char *unit, acq_quantity *q, double *to_si)
{
    const struct unit *u = find_unit(unit);
    if (!u)
        return AMB_EINPUT;
    *q = u->q;
    *to_si = u->to_si;
    return AMB_OK;
}

int acq_channel_set(acq_channel *ch, const char *name, const char *unit)
{
    size_t nl = strlen(name), ul = strlen(unit);
    if (nl == 0 || nl >= ACQ_NAME_MAX || ul >= ACQ_UNIT_MAX)
        return AMB_EINPUT;
    const struct unit *u = find_unit(unit);
    if (!u)
        return AMB_EINPUT;
    memset(ch, 0, sizeof *ch);
    memcpy(ch->name, name, nl + 1);
    memcpy(ch->unit, unit, ul + 1);
    ch->quantity = u->q;
    ch->to_si = u->to_si;
    return AMB_OK;
}

const char *acq_quantity_name(acq_quantity q)
{
    switch (q) {
    case ACQ_Q_TIME: return "time";
    case ACQ_Q_LENGTH: return "length";
    case ACQ_Q_SPEED: return "speed";
    case ACQ_Q_VOLTAGE: return "voltage";
    case ACQ_Q_CURRENT: return "current";
    default: return "none";
    }
}
