/* plot_order_label.h - where an order line (1X, 2X, -1X, ...) leaves a data area, and
 * its label placed there: above the frame where the line leaves through the top, beside
 * the frame (outside it, clear of the data) where it leaves through a side.
 *
 *   double ex, ey;
 *   plot_side s = plot_order_label_exit(&a->area, px, py, n, &ex, &ey);
 *   plot_order_label_place(f, a, "2X", s, ex, ey, 1, &where);
 *
 * Sides are those of the picture: top is up (smaller y). Room outside the frame is the
 * caller's to make (plot_order_label_width gives the widest label).
 */
#ifndef PLOT_ORDER_LABEL_H
#define PLOT_ORDER_LABEL_H

#include <stddef.h>

#include "plot_axes.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum plot_side {
    PLOT_SIDE_NONE = 0,      /* the line never enters the area */
    PLOT_SIDE_INSIDE,        /* it ends inside the area */
    PLOT_SIDE_TOP,
    PLOT_SIDE_RIGHT,
    PLOT_SIDE_LEFT,
    PLOT_SIDE_BOTTOM
} plot_side;

/* The point (px) where the polyline px, py (n points, non-finite ones break it) leaves
 * the area for the last time: the end of its last piece inside the area, and the side it
 * lies on (a corner counts as the top, then the right). */
plot_side plot_order_label_exit(const canvas_box *area, const double *px, const double *py,
                                size_t n, double *ex, double *ey);

/* The label of an order n ("2X", "\u22122X" for n < 0) into s (len bytes). */
void plot_order_label_text(double n, char *s, size_t len);

/* Width (px) of the widest label of the orders (and their negatives if two_sided) with
 * the tick font, tag margin included. */
double plot_order_label_width(plot_fig *f, const double *order, size_t norder, int two_sided);

/* Where a placed label went. */
typedef enum plot_label_at {
    PLOT_LABEL_NOWHERE = 0,  /* no place was free (nothing drawn) */
    PLOT_LABEL_OUTSIDE,      /* outside the frame, at the side the line leaves through */
    PLOT_LABEL_INSIDE        /* inside the area, where the line leaves it */
} plot_label_at;

/* Draw the label lab of a line leaving a's area at (ex, ey) through side s, on a white
 * tag in the tick font. With outside: TOP above the frame over the exit (beside it if
 * taken); RIGHT right of the frame at the exit's height; LEFT left of the frame's tick
 * marks, among the tick labels; the side ones moved up or down by half label heights
 * until clear of what is there. Without outside, or if no place outside is free (or s is
 * INSIDE or BOTTOM): inside the area next to the exit. *at (NULL allowed) says which.
 * AMB_OK or a canvas error. */
int plot_order_label_place(plot_fig *f, const plot_axes *a, const char *lab, plot_side s,
                           double ex, double ey, int outside, plot_label_at *at);

#ifdef __cplusplus
}
#endif
#endif
