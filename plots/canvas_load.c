/* canvas_load.c - canvas.h for the rest of plots/: each function fetches the table of the
 * canvas module (ambkit-canvas.so, canvas.cpp over OpenCV) and calls its entry, so OpenCV
 * is loaded the first time a picture is drawn, not when ambkit starts (amb_module.h).
 * A module that cannot be loaded makes every entry return AMB_EMODULE (src/ prints what
 * the loader remembers: which file, where it was looked for, dlerror's text). */
#include "canvas.h"

#include "amb_module.h"
#include "canvas_module.h"

static const amb_module_spec CANVAS_SPEC = {
    "canvas", "pictures (OpenCV)", CANVAS_MODULE_SYMBOL, CANVAS_MODULE_ABI
};

/* The table, or NULL if the module cannot be loaded. */
static const canvas_module *mod(void)
{
    const void *t;
    return amb_module_get(&CANVAS_SPEC, &t, NULL) == AMB_OK ? t : NULL;
}

int canvas_create(int width, int height, plot_rgb bg, canvas **out)
{
    const canvas_module *m = mod();
    if (!m) {
        *out = NULL;
        return AMB_EMODULE;
    }
    return m->create(width, height, bg, out);
}

/* The functions below take a canvas, made by the module: it is loaded. */
canvas *canvas_free(canvas *c)
{
    return c ? mod()->free(c) : NULL;
}

int canvas_width(const canvas *c) { return mod()->width(c); }
int canvas_height(const canvas *c) { return mod()->height(c); }
int canvas_font_load(canvas *c, const char *path) { return mod()->font_load(c, path); }
int canvas_font_is_truetype(const canvas *c) { return mod()->font_is_truetype(c); }
int canvas_clip(canvas *c, const canvas_box *r) { return mod()->clip(c, r); }

int canvas_line(canvas *c, double x0, double y0, double x1, double y1, plot_rgb col,
                double width)
{
    return mod()->line(c, x0, y0, x1, y1, col, width);
}

int canvas_polyline(canvas *c, const double *x, const double *y, size_t n, int closed,
                    plot_rgb col, double width)
{
    return mod()->polyline(c, x, y, n, closed, col, width);
}

int canvas_fill_polygon(canvas *c, const double *x, const double *y, size_t n, plot_rgb col)
{
    return mod()->fill_polygon(c, x, y, n, col);
}

int canvas_circle(canvas *c, double cx, double cy, double r, plot_rgb col, double width)
{
    return mod()->circle(c, cx, cy, r, col, width);
}

int canvas_rect(canvas *c, const canvas_box *r, plot_rgb col, double width)
{
    return mod()->rect(c, r, col, width);
}

int canvas_text_measure(canvas *c, const char *s, double size, canvas_box *box)
{
    return mod()->text_measure(c, s, size, box);
}

int canvas_text(canvas *c, const char *s, double x, double y, double size, int halign,
                int valign, int vertical, plot_rgb col, canvas_box *drawn)
{
    return mod()->text(c, s, x, y, size, halign, valign, vertical, col, drawn);
}

int canvas_blit_rgb(canvas *c, int x, int y, int w, int h, const unsigned char *rgb)
{
    return mod()->blit_rgb(c, x, y, w, h, rgb);
}

int canvas_get_pixel(const canvas *c, int x, int y, plot_rgb *col)
{
    return mod()->get_pixel(c, x, y, col);
}

int canvas_write_png(const canvas *c, const char *path)
{
    return mod()->write_png(c, path);
}

/* These two need no canvas: they may be the first call. */
int canvas_colormap_viridis(plot_rgb lut[256])
{
    const canvas_module *m = mod();
    return m ? m->colormap_viridis(lut) : AMB_EMODULE;
}

int canvas_png_read(const char *path, int *w, int *h, unsigned char **rgb)
{
    const canvas_module *m = mod();
    return m ? m->png_read(path, w, h, rgb) : AMB_EMODULE;
}
