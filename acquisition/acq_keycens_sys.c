/* acq_keycens_sys.c - the centring's Newton system in four fixed lanes, AVX or SSE2. */
#include "acq_keycens_sys.h"

#include <math.h>

#define NL 4               /* lanes: edge i in lane i mod NL */

/* One edge into lane l of the sums: s[0..6] the moments, s[7..10] the right-hand side. */
static inline __attribute__((always_inline)) void edge(double x, double yi, double hdi,
                                                       const double c[4], double s[11][NL],
                                                       double sm[NL], int l)
{
    const double ei = yi - (c[0] + x * (c[1] + x * (c[2] + x * c[3])));
    const double a = hdi - ei, b = hdi + ei;
    const double iab = 1.0 / (a * b), ia = b * iab, ib = a * iab;
    const double w = ia * ia + ib * ib, g = ia - ib, x2 = x * x, x3 = x2 * x;
    const double sl = a < b ? a : b, wx2 = w * x2, wx3 = w * x3;
    sm[l] = sl < sm[l] ? sl : sm[l];
    s[0][l] += w, s[1][l] += w * x, s[2][l] += wx2, s[3][l] += wx3;
    s[4][l] += wx2 * x2, s[5][l] += wx2 * x3, s[6][l] += wx3 * x3;
    s[7][l] += g, s[8][l] += g * x, s[9][l] += g * x2, s[10][l] += g * x3;
}

static inline __attribute__((always_inline)) int sys(const double *u, const double *y,
                                                     const double *hd, size_t m,
                                                     const double c[4], double S[7],
                                                     double rhs[4], double *slack, int vl)
{
    double s[11][NL] = { { 0 } }, sm[NL] = { INFINITY, INFINITY, INFINITY, INFINITY };
    size_t i = 0;
    for (; i + NL <= m; i += NL)
        for (int h = 0; h < NL; h += vl)            /* vl lanes a vector */
            for (int l = h; l < h + vl; l++)
                edge(u[i + l], y[i + l], hd[i + l], c, s, sm, l);
    for (int l = 0; i < m; i++, l++)                /* the last m mod 4 edges */
        edge(u[i], y[i], hd[i], c, s, sm, l);
    for (int j = 0; j < 11; j++) {
        const double v = (s[j][0] + s[j][1]) + (s[j][2] + s[j][3]);
        if (j < 7)
            S[j] = v;
        else
            rhs[j - 7] = v;
    }
    const double a = sm[0] < sm[1] ? sm[0] : sm[1], b = sm[2] < sm[3] ? sm[2] : sm[3];
    *slack = a < b ? a : b;
    return *slack > 0 && isfinite(S[0]) ? 0 : -1;
}

__attribute__((target("avx"))) static int sys_avx(const double *u, const double *y,
                                                  const double *hd, size_t m,
                                                  const double c[4], double S[7],
                                                  double rhs[4], double *slack)
{
    return sys(u, y, hd, m, c, S, rhs, slack, 4);
}

static int sys_sse2(const double *u, const double *y, const double *hd, size_t m,
                    const double c[4], double S[7], double rhs[4], double *slack)
{
    return sys(u, y, hd, m, c, S, rhs, slack, 2);
}

/* Element by element (no sums across the edges), four edges a block: the same numbers in
 * either form. */
#define BLOCKS(m, ...)                                                                  \
    do {                                                                                \
        size_t i_ = 0;                                                                  \
        for (; i_ + NL <= (m); i_ += NL)                                                \
            for (size_t i = i_; i < i_ + NL; i++)                                       \
                __VA_ARGS__;                                                            \
        for (size_t i = i_; i < (m); i++)                                               \
            __VA_ARGS__;                                                                \
    } while (0)

static inline __attribute__((always_inline)) double pv(const double c[4], double x)
{
    return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}

static inline __attribute__((always_inline)) double pd(const double c[4], double x)
{
    return c[1] + x * (2.0 * c[2] + x * 3.0 * c[3]);
}

static inline __attribute__((always_inline)) int delta_(const double *restrict u,
                                                        const double *restrict y, size_t m,
                                                        const double c[4],
                                                        double *restrict delta,
                                                        double *restrict d)
{
    const double k0 = c[0], k1 = c[1], k2 = c[2], k3 = c[3];
    int bad = 0;
    BLOCKS(m, {
        const double x = u[i], di = k1 + x * (2.0 * k2 + x * 3.0 * k3);
        bad |= !(di > 0);
        d[i] = di;
        delta[i] = (y[i] - (k0 + x * (k1 + x * (k2 + x * k3)))) / di;
    });
    return bad;
}

static inline __attribute__((always_inline)) int inside_(const double *u, const double *y,
                                                         const double *hd, size_t m,
                                                         const double c[4])
{
    int bad = 0;
    BLOCKS(m, bad |= !(fabs(y[i] - pv(c, u[i])) < hd[i]));
    return !bad;
}

static inline __attribute__((always_inline)) int places_(const double *restrict u,
                                                         const double *restrict y, size_t m,
                                                         double hh, const double c[4],
                                                         double c0, double c1, double k1,
                                                         double *restrict hd,
                                                         double *restrict q)
{
    const double a1 = c[1], a2 = c[2], a3 = c[3];
    int bad = 0;
    BLOCKS(m, {
        const double x = u[i], h = hh * (a1 + x * (2.0 * a2 + x * 3.0 * a3));
        bad |= !(h > 0);
        hd[i] = h;
        q[i] = (y[i] - (c0 + x * c1)) * k1 + 0.5;
    });
    return bad;
}

__attribute__((target("avx"))) static int delta_avx(const double *u, const double *y,
                                                    size_t m, const double c[4],
                                                    double *delta, double *d)
{
    return delta_(u, y, m, c, delta, d);
}

static int delta_sse2(const double *u, const double *y, size_t m, const double c[4],
                      double *delta, double *d)
{
    return delta_(u, y, m, c, delta, d);
}

__attribute__((target("avx"))) static int inside_avx(const double *u, const double *y,
                                                     const double *hd, size_t m,
                                                     const double c[4])
{
    return inside_(u, y, hd, m, c);
}

static int inside_sse2(const double *u, const double *y, const double *hd, size_t m,
                       const double c[4])
{
    return inside_(u, y, hd, m, c);
}

__attribute__((target("avx"))) static int places_avx(const double *u, const double *y,
                                                     size_t m, double hh, const double c[4],
                                                     double c0, double c1, double k1,
                                                     double *hd, double *q)
{
    return places_(u, y, m, hh, c, c0, c1, k1, hd, q);
}

static int places_sse2(const double *u, const double *y, size_t m, double hh,
                       const double c[4], double c0, double c1, double k1, double *hd,
                       double *q)
{
    return places_(u, y, m, hh, c, c0, c1, k1, hd, q);
}

static inline __attribute__((always_inline)) void scale_(const double *restrict t, size_t m,
                                                         double t0, double k,
                                                         double *restrict u)
{
    BLOCKS(m, u[i] = (t[i] - t0) * k);
}

__attribute__((target("avx"))) static void scale_avx(const double *t, size_t m, double t0,
                                                    double k, double *u)
{
    scale_(t, m, t0, k, u);
}

static void scale_sse2(const double *t, size_t m, double t0, double k, double *u)
{
    scale_(t, m, t0, k, u);
}

static int use_avx(acq_keycens_sys_form form)
{
    return form == ACQ_KEYCENS_SYS_AVX ||
           (form == ACQ_KEYCENS_SYS_AUTO && __builtin_cpu_supports("avx"));
}

int acq_keycens_sys_delta(const double *u, const double *y, size_t m, const double c[4],
                          double *delta, double *d, acq_keycens_sys_form form)
{
    return use_avx(form) ? delta_avx(u, y, m, c, delta, d) : delta_sse2(u, y, m, c, delta, d);
}

int acq_keycens_sys_inside(const double *u, const double *y, const double *hd, size_t m,
                           const double c[4], acq_keycens_sys_form form)
{
    return use_avx(form) ? inside_avx(u, y, hd, m, c) : inside_sse2(u, y, hd, m, c);
}

int acq_keycens_sys_places(const double *u, const double *y, size_t m, double hh,
                           const double c[4], double c0, double c1, double k1, double *hd,
                           double *q, acq_keycens_sys_form form)
{
    return use_avx(form) ? places_avx(u, y, m, hh, c, c0, c1, k1, hd, q)
                         : places_sse2(u, y, m, hh, c, c0, c1, k1, hd, q);
}

void acq_keycens_sys_scale(const double *t, size_t m, double t0, double k, double *u,
                           acq_keycens_sys_form form)
{
    if (use_avx(form))
        scale_avx(t, m, t0, k, u);
    else
        scale_sse2(t, m, t0, k, u);
}

int acq_keycens_sys_has_avx(void)
{
    return __builtin_cpu_supports("avx");
}

int acq_keycens_sys(const double *u, const double *y, const double *hd, size_t m,
                    const double c[4], double S[7], double rhs[4], double *slack,
                    acq_keycens_sys_form form)
{
    if (use_avx(form))
        return sys_avx(u, y, hd, m, c, S, rhs, slack);
    return sys_sse2(u, y, hd, m, c, S, rhs, slack);
}
