/* bal_polar.h - complex numbers as "amplitude at degrees" (docs/conventions.md conventions). */
#ifndef BAL_POLAR_H
#define BAL_POLAR_H

#include <complex.h>

/* a e^{i deg pi/180} */
double complex bal_polar(double amplitude, double deg);
/* Angle of z in degrees, in [0, 360). */
double bal_polar_deg(double complex z);

#endif
