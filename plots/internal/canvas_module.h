/* canvas_module.h - the table the canvas module (ambkit-canvas.so, canvas.cpp over
 * OpenCV) exports, one pointer per function of canvas.h; plots/canvas_load.c loads it
 * on the first call (amb_module.h) and forwards. Change CANVAS_MODULE_ABI with the
 * layout. */
#ifndef CANVAS_MODULE_H
#define CANVAS_MODULE_H

#include "canvas.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CANVAS_MODULE_ABI 1u
#define CANVAS_MODULE_SYMBOL "ambkit_canvas_module"

typedef struct canvas_module {
    unsigned abi;   /* CANVAS_MODULE_ABI */
    int (*create)(int width, int height, plot_rgb bg, canvas **out);
    canvas *(*free)(canvas *c);
    int (*width)(const canvas *c);
    int (*height)(const canvas *c);
    int (*font_load)(canvas *c, const char *path);
    int (*font_is_truetype)(const canvas *c);
    int (*clip)(canvas *c, const canvas_box *r);
    int (*line)(canvas *c, double x0, double y0, double x1, double y1, plot_rgb col,
                double width);
    int (*polyline)(canvas *c, const double *x, const double *y, size_t n, int closed,
                    plot_rgb col, double width);
    int (*fill_polygon)(canvas *c, const double *x, const double *y, size_t n, plot_rgb col);
    int (*circle)(canvas *c, double cx, double cy, double r, plot_rgb col, double width);
    int (*rect)(canvas *c, const canvas_box *r, plot_rgb col, double width);
    int (*text_measure)(canvas *c, const char *s, double size, canvas_box *box);
    int (*text)(canvas *c, const char *s, double x, double y, double size, int halign,
                int valign, int vertical, plot_rgb col, canvas_box *drawn);
    int (*blit_rgb)(canvas *c, int x, int y, int w, int h, const unsigned char *rgb);
    int (*colormap_viridis)(plot_rgb lut[256]);
    int (*get_pixel)(const canvas *c, int x, int y, plot_rgb *col);
    int (*write_png)(const canvas *c, const char *path);
    int (*png_read)(const char *path, int *w, int *h, unsigned char **rgb);
} canvas_module;

#ifdef __cplusplus
}
#endif
#endif
