/* plot_units.h - display units the pictures choose for their axes, and CSV files of the
 * numbers behind a picture. */
#ifndef PLOT_UNITS_H
#define PLOT_UNITS_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PLOT_RPM_PER_RAD_S (60.0 / (2.0 * 3.14159265358979323846))   /* rpm per rad/s */
#define PLOT_HZ_PER_RAD_S (1.0 / (2.0 * 3.14159265358979323846))     /* Hz per rad/s */
#define PLOT_DEG_PER_RAD (180.0 / 3.14159265358979323846)

/* A length unit for values up to max_m (m): "nm" below 0.02 µm, "µm" below 2 mm, "mm"
 * below 2 m, else "m".
 * *scale converts m to that unit. Returns the unit (UTF-8, static). */
const char *plot_units_length(double max_m, double *scale);
/* The ASCII spelling of the same unit ("nm", "um", "mm", "m"), for CSV headers. */
const char *plot_units_length_ascii(double scale);
/* A mass unit for values up to max_kg: "g" below 2 kg, else "kg". */
const char *plot_units_mass(double max_kg, double *scale);

/* A length in the unit that suits it (nm, µm, mm, m) with 3 significant digits:
 * "1.5 m", "2 nm", "12.3 µm". Returns buf. */
const char *plot_units_format_length(double m, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
