/* bal_polar.c - amplitude/angle conversions. */
#include "bal_polar.h"

#include <math.h>

double complex bal_polar(double amplitude, double deg)
{
    double r = deg * M_PI / 180.0;
    return amplitude * (cos(r) + I * sin(r));
}

double bal_polar_deg(double complex z)
{
    double d = carg(z) * 180.0 / M_PI;
    if (d < 0)
        d += 360.0;
    if (d >= 360.0)
        d -= 360.0;
    return d;
}
