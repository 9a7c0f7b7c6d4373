/* cli_units.h - numbers with units as users type them on the command line.
 * Each returns 0 and the value in SI, or -1 with a message in err (what was expected). */
#ifndef CLI_UNITS_H
#define CLI_UNITS_H

#include <stddef.h>

/* A plain number, the whole string. */
int cli_number(const char *s, double *v, char *err, size_t errlen);
/* Speed: "380", "380rad/s", "2000rpm", "50Hz" -> rad/s. A bare number is in def_unit
 * ("rad/s" or "rpm"). */
int cli_speed(const char *s, const char *def_unit, double *rad_s, char *err, size_t errlen);
/* Length: "0.4mm", "400um", "0.0004m" -> m. A bare number is in def_unit. */
int cli_length(const char *s, const char *def_unit, double *m, char *err, size_t errlen);
/* Mass at an angle: "7g@45" or "7g@45deg" -> kg and rad (docs/conventions.md convention). */
int cli_mass_angle(const char *s, double *kg, double *rad, char *err, size_t errlen);
/* A range "a:b" or "a:b:step" of speeds (each part as cli_speed). n is 2 or 3. */
int cli_speed_range(const char *s, const char *def_unit, double v[3], int *n,
                    char *err, size_t errlen);

#endif
