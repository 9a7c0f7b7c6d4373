// canvas.cpp - the canvas of canvas.h over OpenCV 4 (imgproc, freetype) and libpng, built
// as the module ambkit-canvas.so (plots/canvas_load.c loads it on the first call).
// The only C++ in ambkit: every extern "C" function runs its body under guard(), which
// turns any exception into a status code, so nothing unwinds into C.
#include "canvas.h"
#include "canvas_module.h"

#include <opencv2/core.hpp>
#include <png.h>
#include <opencv2/imgproc.hpp>
#if __has_include(<opencv2/freetype.hpp>)
#include <opencv2/freetype.hpp>
#define CANVAS_HAVE_FREETYPE 1
#endif

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

struct canvas {
    cv::Mat img;        // CV_8UC3, BGR
    cv::Rect clip;      // inside img
#ifdef CANVAS_HAVE_FREETYPE
    cv::Ptr<cv::freetype::FreeType2> ft;   // empty: Hershey
#endif
};

namespace {

const int SHIFT = 4;            // sub-pixel bits of OpenCV's drawing functions
const double ONE = 16.0;        // 1 << SHIFT
const double CAP_HEIGHT = 0.73; // capital height / em of DejaVu Sans; Hershey is sized to it

template <class F> int guard(F f)
{
    try {
        return f();
    } catch (const std::bad_alloc &) {
        return AMB_ENOMEM;
    } catch (const cv::Exception &e) {
        return e.code == cv::Error::StsNoMem ? AMB_ENOMEM : AMB_EINTERNAL;
    } catch (...) {
        return AMB_EINTERNAL;
    }
}

cv::Scalar bgr(plot_rgb c) { return cv::Scalar(c.b, c.g, c.r); }

bool finite2(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

int thick(double width) { return std::max(1, (int)std::lround(width)); }

// Liang-Barsky: clip the segment p0-p1 to [lo, hi]^2 box; false if nothing is left.
bool clip_segment(double &x0, double &y0, double &x1, double &y1, double xlo, double ylo,
                  double xhi, double yhi)
{
    double t0 = 0, t1 = 1, dx = x1 - x0, dy = y1 - y0;
    const double p[4] = { -dx, dx, -dy, dy };
    const double q[4] = { x0 - xlo, xhi - x0, y0 - ylo, yhi - y0 };
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0)
                return false;
        } else {
            double t = q[i] / p[i];
            if (p[i] < 0) {
                if (t > t1) return false;
                if (t > t0) t0 = t;
            } else {
                if (t < t0) return false;
                if (t < t1) t1 = t;
            }
        }
    }
    double nx0 = x0 + t0 * dx, ny0 = y0 + t0 * dy, nx1 = x0 + t1 * dx, ny1 = y0 + t1 * dy;
    x0 = nx0; y0 = ny0; x1 = nx1; y1 = ny1;
    return true;
}

cv::Point fixpt(double x, double y)
{
    return cv::Point((int)std::lround(x * ONE), (int)std::lround(y * ONE));
}

// The drawing target: the clip rectangle as a sub-image, and the offset into it.
struct target {
    cv::Mat roi;
    double ox, oy;      // subtract from canvas coordinates
    double xlo, ylo, xhi, yhi;   // safe box in roi coordinates (margin beyond the roi)
};

target make_target(canvas *c, double width)
{
    target t;
    t.roi = c->img(c->clip);
    t.ox = c->clip.x;
    t.oy = c->clip.y;
    double m = 64 + 2 * width;
    t.xlo = -m;
    t.ylo = -m;
    t.xhi = c->clip.width + m;
    t.yhi = c->clip.height + m;
    return t;
}

// Polyline through canvas points, clipped segment by segment to the safe box so that
// far-away points neither overflow OpenCV's fixed point nor change the visible part.
void draw_runs(canvas *c, const double *x, const double *y, size_t n, bool closed,
               plot_rgb col, double width)
{
    target t = make_target(c, width);
    std::vector<std::vector<cv::Point>> runs;
    std::vector<cv::Point> run;
    size_t nseg = closed ? n : (n ? n - 1 : 0);
    bool open = false;   // the run goes on from the last segment's unclipped end
    auto flush = [&]() {
        if (run.size() >= 2)
            runs.push_back(run);
        run.clear();
    };
    for (size_t i = 0; i < nseg; i++) {
        size_t j = (i + 1) % n;
        double ox0 = x[i] - t.ox, oy0 = y[i] - t.oy, ox1 = x[j] - t.ox, oy1 = y[j] - t.oy;
        double x0 = ox0, y0 = oy0, x1 = ox1, y1 = oy1;
        if (!finite2(x0, y0) || !finite2(x1, y1) ||
            !clip_segment(x0, y0, x1, y1, t.xlo, t.ylo, t.xhi, t.yhi)) {
            flush();
            open = false;
            continue;
        }
        if (!open || x0 != ox0 || y0 != oy0) {
            flush();
            run.push_back(fixpt(x0, y0));
        }
        run.push_back(fixpt(x1, y1));
        open = x1 == ox1 && y1 == oy1;
        if (!open)
            flush();
    }
    flush();
    if (!runs.empty())
        cv::polylines(t.roi, runs, false, bgr(col), thick(width), cv::LINE_AA, SHIFT);
}

// Sutherland-Hodgman against one edge of the safe box.
typedef std::vector<cv::Point2d> poly2;
poly2 clip_edge(const poly2 &in, int edge, double v)
{
    poly2 out;
    auto inside = [&](const cv::Point2d &p) {
        switch (edge) {
        case 0: return p.x >= v;
        case 1: return p.x <= v;
        case 2: return p.y >= v;
        default: return p.y <= v;
        }
    };
    auto cross = [&](const cv::Point2d &a, const cv::Point2d &b) {
        double t = (edge < 2) ? (v - a.x) / (b.x - a.x) : (v - a.y) / (b.y - a.y);
        return cv::Point2d(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
    };
    for (size_t i = 0; i < in.size(); i++) {
        const cv::Point2d &a = in[i], &b = in[(i + 1) % in.size()];
        bool ia = inside(a), ib = inside(b);
        if (ia && ib) out.push_back(b);
        else if (ia && !ib) out.push_back(cross(a, b));
        else if (!ia && ib) { out.push_back(cross(a, b)); out.push_back(b); }
    }
    return out;
}

// UTF-8 spelt in ASCII for the Hershey font, which has no other glyphs.
std::string ascii_for_hershey(const char *s)
{
    static const struct { const char *u, *a; } map[] = {
        { "\xC2\xB5", "u" },  { "\xCE\xBC", "u" },  { "\xC3\x97", "x" },
        { "\xC2\xB0", "deg" }, { "\xE2\x88\x92", "-" }, { "\xE2\x80\x93", "-" },
        { "\xE2\x80\x94", "-" }, { "\xC2\xB7", "." }, { "\xCE\xA9", "Omega" },
        { "\xCF\x89", "w" }, { "\xCE\xB6", "zeta" }, { "\xE2\x89\x88", "~" },
        { "\xC2\xB1", "+/-" }, { "\xE2\x86\x92", "->" }, { "\xE2\x80\xA6", "..." },
    };
    // superscripts: U+2070 0, U+00B9 1, U+00B2 2, U+00B3 3, U+2074..2079 4..9, U+207B minus
    std::string out;
    bool in_sup = false;
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        char sup = 0;
        size_t len = 1;
        if (p[0] == 0xC2 && (p[1] == 0xB9 || p[1] == 0xB2 || p[1] == 0xB3)) {
            sup = p[1] == 0xB9 ? '1' : p[1] == 0xB2 ? '2' : '3';
            len = 2;
        } else if (p[0] == 0xE2 && p[1] == 0x81 && p[2] &&
                   (p[2] == 0xB0 || (p[2] >= 0xB4 && p[2] <= 0xB9) || p[2] == 0xBB)) {
            sup = p[2] == 0xB0 ? '0' : p[2] == 0xBB ? '-' : (char)('4' + (p[2] - 0xB4));
            len = 3;
        }
        if (sup) {
            if (!in_sup)
                out += '^';
            in_sup = true;
            out += sup;
            p += len;
            continue;
        }
        in_sup = false;
        if (*p < 0x80) {
            out += (char)*p++;
            continue;
        }
        bool found = false;
        for (const auto &m : map) {
            size_t ml = std::strlen(m.u);
            if (std::strncmp((const char *)p, m.u, ml) == 0) {
                out += m.a;
                p += ml;
                found = true;
                break;
            }
        }
        if (found)
            continue;
        out += '?';   // skip the whole multi-byte sequence
        p++;
        while ((*p & 0xC0) == 0x80)
            p++;
    }
    return out;
}

const int HFONT = cv::FONT_HERSHEY_SIMPLEX;

double hershey_scale(double size, int th)
{
    int base = 0;
    cv::Size h1 = cv::getTextSize("H", HFONT, 1.0, th, &base);
    return CAP_HEIGHT * size / std::max(1, h1.height);
}

int hershey_thick(double size) { return std::max(1, (int)std::lround(size / 16.0)); }

// Text rendered white on black into a mask (CV_8U coverage), the left end of its
// baseline at (pad, pad + ascent-room). Returns the mask and the baseline row.
cv::Mat render_mask(canvas *c, const std::string &s, double size, int *base_row, int *left_col)
{
    int em = std::max(4, (int)std::lround(size));
    int pad = em;
    int w = 0;
#ifdef CANVAS_HAVE_FREETYPE
    if (!c->ft.empty()) {
        int b = 0;
        w = c->ft->getTextSize(s, em, -1, &b).width;
    } else
#endif
    {
        int th = hershey_thick(size), b = 0;
        w = cv::getTextSize(s, HFONT, hershey_scale(size, th), th, &b).width;
    }
    cv::Mat m(3 * em, std::max(1, w) + 2 * pad, CV_8UC3, cv::Scalar::all(0));
    int by = pad + em;   // baseline row, room for ascent above and descent below
#ifdef CANVAS_HAVE_FREETYPE
    if (!c->ft.empty())
        c->ft->putText(m, s, cv::Point(pad, by), em, cv::Scalar::all(255), -1, cv::LINE_AA, true);
    else
#endif
    {
        int th = hershey_thick(size);
        cv::putText(m, s, cv::Point(pad, by), HFONT, hershey_scale(size, th),
                    cv::Scalar::all(255), th, cv::LINE_AA, false);
    }
    cv::Mat g;
    cv::extractChannel(m, g, 0);
    *base_row = by;
    *left_col = pad;
    return g;
}

// Ink columns [x0, x1) of a mask; x0 == x1 when nothing is inked.
void ink_cols(const cv::Mat &g, int *x0, int *x1)
{
    cv::Mat col;
    cv::reduce(g, col, 0, cv::REDUCE_MAX, CV_8U);
    int a = -1, b = -1;
    for (int i = 0; i < col.cols; i++)
        if (col.at<unsigned char>(0, i)) {
            if (a < 0) a = i;
            b = i + 1;
        }
    *x0 = a < 0 ? 0 : a;
    *x1 = a < 0 ? 0 : b;
}

// Ascent and descent of the font at this size, from the ink of reference glyphs, so
// every string at one size gets the same box height.
void font_metrics(canvas *c, double size, double *asc, double *desc)
{
    int by = 0, lc = 0;
    cv::Mat g = render_mask(c, "H[(|gjy", size, &by, &lc);
    cv::Mat row;
    cv::reduce(g, row, 1, cv::REDUCE_MAX, CV_8U);
    int top = by, bot = by;
    for (int i = 0; i < row.rows; i++)
        if (row.at<unsigned char>(i, 0)) {
            if (top == by || i < top) top = std::min(top, i);
            bot = std::max(bot, i + 1);
        }
    *asc = by - top;
    *desc = bot - by;
}

std::string text_for(const canvas *c, const char *s)
{
#ifdef CANVAS_HAVE_FREETYPE
    if (!c->ft.empty())
        return std::string(s);
#endif
    return ascii_for_hershey(s);
}

int measure(canvas *c, const char *s, double size, canvas_box *box, cv::Mat *mask,
            int *mx0, int *mtop)
{
    std::string t = text_for(c, s);
    double asc = 0, desc = 0;
    font_metrics(c, size, &asc, &desc);
    int by = 0, lc = 0, x0 = 0, x1 = 0;
    cv::Mat g = render_mask(c, t, size, &by, &lc);
    ink_cols(g, &x0, &x1);
    box->x = 0;
    box->y = -asc;
    box->w = x1 - x0;
    box->h = asc + desc;
    if (mask) {
        int top = by - (int)asc;
        int hh = (int)(asc + desc);
        int ww = std::max(0, x1 - x0);
        top = std::max(0, top);
        hh = std::min(hh, g.rows - top);
        *mask = ww > 0 ? g(cv::Rect(x0, top, ww, hh)).clone() : cv::Mat();
        *mx0 = x0;
        *mtop = top;
    }
    return AMB_OK;
}

// Blend colour col through coverage mask a (CV_8U) onto the canvas at (x, y).
void composite(canvas *c, const cv::Mat &a, int x, int y, plot_rgb col)
{
    cv::Rect r(x, y, a.cols, a.rows);
    cv::Rect v = r & c->clip;
    if (v.empty())
        return;
    const double cb = col.b, cg = col.g, cr = col.r;
    for (int j = v.y; j < v.y + v.height; j++) {
        const unsigned char *ap = a.ptr<unsigned char>(j - y);
        cv::Vec3b *p = c->img.ptr<cv::Vec3b>(j);
        for (int i = v.x; i < v.x + v.width; i++) {
            double al = ap[i - x] / 255.0;
            if (al <= 0)
                continue;
            cv::Vec3b &q = p[i];
            q[0] = (unsigned char)std::lround(q[0] * (1 - al) + cb * al);
            q[1] = (unsigned char)std::lround(q[1] * (1 - al) + cg * al);
            q[2] = (unsigned char)std::lround(q[2] * (1 - al) + cr * al);
        }
    }
}

} // namespace

extern "C" {

int canvas_create(int width, int height, plot_rgb bg, canvas **out)
{
    *out = nullptr;
    if (width < 16 || height < 16 || width > CANVAS_MAX_SIDE || height > CANVAS_MAX_SIDE)
        return AMB_EINPUT;
    void *mem = amb_alloc(1, sizeof(canvas));
    if (!mem)
        return AMB_ENOMEM;
    canvas *c = new (mem) canvas();
    int rc = guard([&]() -> int {
        c->img.create(height, width, CV_8UC3);
        c->img.setTo(bgr(bg));
        c->clip = cv::Rect(0, 0, width, height);
        return AMB_OK;
    });
    if (rc != AMB_OK) {
        canvas_free(c);
        return rc;
    }
    *out = c;
    return AMB_OK;
}

canvas *canvas_free(canvas *c)
{
    if (c) {
        try {
            c->~canvas();
        } catch (...) {
        }
        amb_free(c);
    }
    return nullptr;
}

int canvas_width(const canvas *c) { return c->img.cols; }
int canvas_height(const canvas *c) { return c->img.rows; }

int canvas_font_load(canvas *c, const char *path)
{
#ifdef CANVAS_HAVE_FREETYPE
    // Check the file first: OpenCV 4.6 asserts on a bad file, and a FreeType2 object
    // whose load failed after an earlier success crashes in its destructor, so each
    // load gets a fresh object that is only kept when the load worked.
    FILE *f = std::fopen(path, "rb");
    if (!f)
        return AMB_EINPUT;
    unsigned char magic[4] = { 0, 0, 0, 0 };
    size_t got = std::fread(magic, 1, 4, f);
    std::fclose(f);
    bool sfnt = got == 4 && ((magic[0] == 0 && magic[1] == 1 && magic[2] == 0 && magic[3] == 0) ||
                             std::memcmp(magic, "OTTO", 4) == 0 || std::memcmp(magic, "true", 4) == 0 ||
                             std::memcmp(magic, "ttcf", 4) == 0);
    if (!sfnt)
        return AMB_EINPUT;
    return guard([&]() -> int {
        cv::Ptr<cv::freetype::FreeType2> ft = cv::freetype::createFreeType2();
        try {
            ft->loadFontData(path, 0);
        } catch (const cv::Exception &) {
            return AMB_EINPUT;
        }
        c->ft = ft;
        return AMB_OK;
    });
#else
    (void)c;
    (void)path;
    return AMB_EINTERNAL;
#endif
}

int canvas_font_is_truetype(const canvas *c)
{
#ifdef CANVAS_HAVE_FREETYPE
    return !c->ft.empty();
#else
    (void)c;
    return 0;
#endif
}

int canvas_clip(canvas *c, const canvas_box *r)
{
    return guard([&]() -> int {
        cv::Rect all(0, 0, c->img.cols, c->img.rows);
        if (!r) {
            c->clip = all;
            return AMB_OK;
        }
        if (!finite2(r->x, r->y) || !finite2(r->w, r->h))
            return AMB_EINPUT;
        int x0 = (int)std::floor(std::max(-1.0, r->x)), y0 = (int)std::floor(std::max(-1.0, r->y));
        int x1 = (int)std::ceil(std::min((double)all.width + 1, r->x + r->w));
        int y1 = (int)std::ceil(std::min((double)all.height + 1, r->y + r->h));
        cv::Rect q = cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)) & all;
        c->clip = q;
        return AMB_OK;
    });
}

int canvas_line(canvas *c, double x0, double y0, double x1, double y1, plot_rgb col, double width)
{
    return guard([&]() -> int {
        double x[2] = { x0, x1 }, y[2] = { y0, y1 };
        if (c->clip.empty())
            return AMB_OK;
        draw_runs(c, x, y, 2, false, col, width);
        return AMB_OK;
    });
}

int canvas_polyline(canvas *c, const double *x, const double *y, size_t n, int closed,
                    plot_rgb col, double width)
{
    return guard([&]() -> int {
        if (n < 2 || c->clip.empty())
            return AMB_OK;
        draw_runs(c, x, y, n, closed != 0 && n > 2, col, width);
        return AMB_OK;
    });
}

int canvas_fill_polygon(canvas *c, const double *x, const double *y, size_t n, plot_rgb col)
{
    return guard([&]() -> int {
        if (n < 3 || c->clip.empty())
            return AMB_OK;
        target t = make_target(c, 0);
        poly2 p;
        for (size_t i = 0; i < n; i++) {
            if (!finite2(x[i], y[i]))
                return AMB_EINPUT;
            p.emplace_back(x[i] - t.ox, y[i] - t.oy);
        }
        p = clip_edge(p, 0, t.xlo);
        if (!p.empty()) p = clip_edge(p, 1, t.xhi);
        if (!p.empty()) p = clip_edge(p, 2, t.ylo);
        if (!p.empty()) p = clip_edge(p, 3, t.yhi);
        if (p.size() < 3)
            return AMB_OK;
        std::vector<cv::Point> q;
        for (const auto &v : p)
            q.push_back(fixpt(v.x, v.y));
        std::vector<std::vector<cv::Point>> qq(1, q);
        cv::fillPoly(t.roi, qq, bgr(col), cv::LINE_AA, SHIFT);
        return AMB_OK;
    });
}

int canvas_circle(canvas *c, double cx, double cy, double r, plot_rgb col, double width)
{
    return guard([&]() -> int {
        if (!finite2(cx, cy) || !std::isfinite(r) || r < 0)
            return AMB_EINPUT;
        if (c->clip.empty())
            return AMB_OK;
        double big = 4.0 * (c->img.cols + c->img.rows);
        if (r > big || std::fabs(cx) > big || std::fabs(cy) > big) {
            // far outside OpenCV's comfort: a fine polygon through the clipping path
            size_t n = (size_t)std::min(200000.0, std::max(64.0, std::ceil(2 * M_PI * r / 4)));
            std::vector<double> x(n), y(n);
            for (size_t i = 0; i < n; i++) {
                x[i] = cx + r * std::cos(2 * M_PI * i / n);
                y[i] = cy + r * std::sin(2 * M_PI * i / n);
            }
            if (width > 0) {
                draw_runs(c, x.data(), y.data(), n, true, col, width);
                return AMB_OK;
            }
            return canvas_fill_polygon(c, x.data(), y.data(), n, col);
        }
        target t = make_target(c, width);
        cv::circle(t.roi, fixpt(cx - t.ox, cy - t.oy), (int)std::lround(r * ONE), bgr(col),
                   width > 0 ? thick(width) : cv::FILLED, cv::LINE_AA, SHIFT);
        return AMB_OK;
    });
}

int canvas_rect(canvas *c, const canvas_box *r, plot_rgb col, double width)
{
    double x[4] = { r->x, r->x + r->w, r->x + r->w, r->x };
    double y[4] = { r->y, r->y, r->y + r->h, r->y + r->h };
    if (width > 0)
        return canvas_polyline(c, x, y, 4, 1, col, width);
    return guard([&]() -> int {
        // a filled box snaps to whole pixels: crisp bars and backgrounds
        if (!finite2(r->x, r->y) || !finite2(r->w, r->h))
            return AMB_EINPUT;
        double x0 = std::max((double)c->clip.x, std::min(r->x, r->x + r->w));
        double x1 = std::min((double)c->clip.x + c->clip.width, std::max(r->x, r->x + r->w));
        double y0 = std::max((double)c->clip.y, std::min(r->y, r->y + r->h));
        double y1 = std::min((double)c->clip.y + c->clip.height, std::max(r->y, r->y + r->h));
        int ix0 = (int)std::lround(x0), ix1 = (int)std::lround(x1);
        int iy0 = (int)std::lround(y0), iy1 = (int)std::lround(y1);
        if (ix1 > ix0 && iy1 > iy0)
            c->img(cv::Rect(ix0, iy0, ix1 - ix0, iy1 - iy0)).setTo(bgr(col));
        return AMB_OK;
    });
}

int canvas_text_measure(canvas *c, const char *s, double size, canvas_box *box)
{
    return guard([&]() -> int {
        if (!std::isfinite(size) || size < 1 || size > 2000)
            return AMB_EINPUT;
        return measure(c, s, size, box, nullptr, nullptr, nullptr);
    });
}

int canvas_text(canvas *c, const char *s, double x, double y, double size, int halign,
                int valign, int vertical, plot_rgb col, canvas_box *drawn)
{
    return guard([&]() -> int {
        if (!std::isfinite(size) || size < 1 || size > 2000 || !finite2(x, y))
            return AMB_EINPUT;
        canvas_box b;
        cv::Mat m;
        int mx0 = 0, mtop = 0;
        measure(c, s, size, &b, &m, &mx0, &mtop);
        double asc = -b.y, w = b.w, h = b.h;
        double bw = vertical ? h : w, bh = vertical ? w : h;
        // box left/top from the alignment; for horizontal text BASELINE is the baseline,
        // for vertical text it is taken as MIDDLE
        double left = halign == CANVAS_CENTER ? x - bw / 2 : halign == CANVAS_RIGHT ? x - bw : x;
        double top;
        if (valign == CANVAS_TOP) top = y;
        else if (valign == CANVAS_BOTTOM) top = y - bh;
        else if (valign == CANVAS_BASELINE && !vertical) top = y - asc;
        else top = y - bh / 2;
        int il = (int)std::lround(left), it = (int)std::lround(top);
        if (!m.empty()) {
            cv::Mat a = m;
            if (vertical)
                cv::rotate(m, a, cv::ROTATE_90_COUNTERCLOCKWISE);
            composite(c, a, il, it, col);
        }
        if (drawn) {
            drawn->x = il;
            drawn->y = it;
            drawn->w = bw;
            drawn->h = bh;
        }
        return AMB_OK;
    });
}

int canvas_blit_rgb(canvas *c, int x, int y, int w, int h, const unsigned char *rgb)
{
    return guard([&]() -> int {
        if (w <= 0 || h <= 0)
            return AMB_OK;
        cv::Rect v = cv::Rect(x, y, w, h) & c->clip;
        for (int j = v.y; j < v.y + v.height; j++) {
            cv::Vec3b *p = c->img.ptr<cv::Vec3b>(j);
            const unsigned char *q = rgb + ((size_t)(j - y) * (size_t)w) * 3;
            for (int i = v.x; i < v.x + v.width; i++) {
                const unsigned char *s = q + (size_t)(i - x) * 3;
                p[i] = cv::Vec3b(s[2], s[1], s[0]);
            }
        }
        return AMB_OK;
    });
}

int canvas_colormap_viridis(plot_rgb lut[256])
{
    return guard([&]() -> int {
        cv::Mat g(1, 256, CV_8UC1), m;
        for (int i = 0; i < 256; i++)
            g.at<unsigned char>(0, i) = (unsigned char)i;
        cv::applyColorMap(g, m, cv::COLORMAP_VIRIDIS);
        for (int i = 0; i < 256; i++) {
            cv::Vec3b v = m.at<cv::Vec3b>(0, i);
            lut[i].r = v[2];
            lut[i].g = v[1];
            lut[i].b = v[0];
        }
        return AMB_OK;
    });
}

int canvas_get_pixel(const canvas *c, int x, int y, plot_rgb *col)
{
    if (x < 0 || y < 0 || x >= c->img.cols || y >= c->img.rows)
        return AMB_EINPUT;
    cv::Vec3b v = c->img.at<cv::Vec3b>(y, x);
    col->r = v[2];
    col->g = v[1];
    col->b = v[0];
    return AMB_OK;
}

/* PNG files go through libpng's simplified API rather than OpenCV's imgcodecs: on
 * Debian imgcodecs drags in GDAL and with it some 120 shared libraries, which every
 * ambkit start would pay for. The canvas stores BGR, PNG wants RGB. */
int canvas_write_png(const canvas *c, const char *path)
{
    return guard([&]() -> int {
        png_image im;
        std::memset(&im, 0, sizeof im);
        im.version = PNG_IMAGE_VERSION;
        im.width = (png_uint_32)c->img.cols;
        im.height = (png_uint_32)c->img.rows;
        im.format = PNG_FORMAT_BGR;
        FILE *f = std::fopen(path, "wb");
        if (!f)
            return AMB_EIO;
        int ok = png_image_write_to_stdio(&im, f, 0, c->img.data, (png_int_32)c->img.step,
                                          nullptr);
        png_image_free(&im);
        int bad = !ok || std::ferror(f);
        if (std::fclose(f) != 0)
            bad = 1;
        return bad ? AMB_EIO : AMB_OK;
    });
}

int canvas_png_read(const char *path, int *w, int *h, unsigned char **rgb)
{
    *rgb = nullptr;
    *w = *h = 0;
    return guard([&]() -> int {
        png_image im;
        std::memset(&im, 0, sizeof im);
        im.version = PNG_IMAGE_VERSION;
        if (!png_image_begin_read_from_file(&im, path))
            return AMB_EIO;
        im.format = PNG_FORMAT_RGB;
        if (im.width == 0 || im.height == 0 || im.width > 65536 || im.height > 65536) {
            png_image_free(&im);
            return AMB_EIO;
        }
        unsigned char *p = (unsigned char *)amb_alloc((size_t)im.width * im.height, 3);
        if (!p) {
            png_image_free(&im);
            return AMB_ENOMEM;
        }
        if (!png_image_finish_read(&im, nullptr, p, 0, nullptr)) {
            png_image_free(&im);
            amb_free(p);
            return AMB_EIO;
        }
        *rgb = p;
        *w = (int)im.width;
        *h = (int)im.height;
        png_image_free(&im);
        return AMB_OK;
    });
}

// The module's one exported symbol (it is built with -fvisibility=hidden): the table
// plots/canvas_load.c fetches, in canvas_module.h's order.
__attribute__((visibility("default"))) extern const canvas_module ambkit_canvas_module;
const canvas_module ambkit_canvas_module = {
    CANVAS_MODULE_ABI, canvas_create, canvas_free, canvas_width, canvas_height,
    canvas_font_load, canvas_font_is_truetype, canvas_clip, canvas_line, canvas_polyline,
    canvas_fill_polygon, canvas_circle, canvas_rect, canvas_text_measure, canvas_text,
    canvas_blit_rgb, canvas_colormap_viridis, canvas_get_pixel, canvas_write_png,
    canvas_png_read,
};

} // extern "C"
