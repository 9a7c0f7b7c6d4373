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

int acq_keycens_sys_has_avx(void)
{
    return __builtin_cpu_supports("avx");
}

int acq_keycens_sys(const double *u, const double *y, const double *hd, size_t m,
                    const double c[4], double S[7], double rhs[4], double *slack,
                    acq_keycens_sys_form form)
{
    if (form == ACQ_KEYCENS_SYS_AVX || (form == ACQ_KEYCENS_SYS_AUTO && acq_keycens_sys_has_avx()))
        return sys_avx(u, y, hd, m, c, S, rhs, slack);
    return sys_sse2(u, y, hd, m, c, S, rhs, slack);
}
