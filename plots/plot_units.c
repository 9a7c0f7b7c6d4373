/* plot_units.c - display units and CSV files. */
#include "plot_units.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>

#include "amb_base.h"

const char *plot_units_length(double max_m, double *scale)
{
    double a = fabs(max_m);
    if (isfinite(a) && a < 2e-8) {   /* below 0.02 µm: nanometres */
        *scale = 1e9;
        return "nm";
    }
    if (!isfinite(a) || a < 2e-3) {
        *scale = 1e6;
        return "\u00b5m";
    }
    if (a < 2) {
        *scale = 1e3;
        return "mm";
    }
    *scale = 1;
    return "m";
}

const char *plot_units_length_ascii(double scale)
{
    return scale == 1e9 ? "nm" : scale == 1e6 ? "um" : scale == 1e3 ? "mm" : "m";
}

const char *plot_units_mass(double max_kg, double *scale)
{
    if (!isfinite(max_kg) || fabs(max_kg) < 2) {
        *scale = 1e3;
        return "g";
    }
    *scale = 1;
    return "kg";
}

const char *plot_units_format_length(double m, char *buf, size_t len)
{
    double a = fabs(m);
    if (!isfinite(m))
        snprintf(buf, len, "%g m", m);
    else if (a == 0)
        snprintf(buf, len, "0 \u00b5m");
    else if (a < 1e-6)
        snprintf(buf, len, "%.3g nm", m * 1e9);
    else if (a < 1e-3)
        snprintf(buf, len, "%.3g \u00b5m", m * 1e6);
    else if (a < 1)
        snprintf(buf, len, "%.3g mm", m * 1e3);
    else
        snprintf(buf, len, "%.3g m", m);
    return buf;
}
