/* plot_balance.h - a balancing result: the 1X vibration before balancing and the
 * predicted vibration after it, per sensor and speed (bars), and for each balancing
 * plane a polar sketch of the disk with its holes, the correction (and trial) mass as a
 * vector and the correction split over the holes.
 *
 * Angles follow docs/conventions.md: a mass at angle alpha sits alpha from the zero mark in the
 * direction of rotation; the sketch draws the rotation counter-clockwise (x right,
 * y up, shaft turning from +x toward +y) with the zero mark at the right. The numbers
 * are the caller's (balance/); nothing is computed here.
 */
#ifndef PLOT_BALANCE_H
#define PLOT_BALANCE_H

#include <stddef.h>

#include "plot_fig.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct plot_balance_point {
    const char *sensor;      /* "xA" */
    double speed;            /* rad/s */
    double before;           /* m, 1X zero-to-peak measured before balancing */
    double after;            /* m, predicted (or measured) after; < 0: not known */
} plot_balance_point;

typedef struct plot_balance_plane {
    const char *name;        /* "disk1" */
    size_t nholes;           /* equally spaced holes; 0: any angle */
    double hole0_angle;      /* rad, angle of hole 0 from the zero mark */
    double mass;             /* kg, correction mass (0: none) */
    double angle;            /* rad, its angle */
    const double *hole_mass; /* kg, nholes: the correction split over the holes; NULL */
    double trial_mass;       /* kg, trial mass used (0: not shown) */
    double trial_angle;      /* rad */
} plot_balance_plane;

#define PLOT_BALANCE_MAX_PLANES 6

typedef struct plot_balance_data {
    size_t npoint;
    const plot_balance_point *p;     /* npoint (borrowed) */
    size_t nplane;                   /* 0..PLOT_BALANCE_MAX_PLANES */
    const plot_balance_plane *plane; /* nplane (borrowed) */
} plot_balance_data;

int plot_balance_draw(plot_fig *f, const plot_balance_data *d, const plot_opts *o);
/* sensor,speed[rpm],before[um],after[um] rows, then plane,hole,angle[deg],mass[g]. */
int plot_balance_csv(const plot_balance_data *d, const char *path);
int plot_balance_write(const plot_balance_data *d, const plot_opts *o, const char *png,
                       const char *csv);

#ifdef __cplusplus
}
#endif
#endif
