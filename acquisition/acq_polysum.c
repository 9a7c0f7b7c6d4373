/* acq_polysum.c - power sums of a polynomial least-squares fit (acq_polysum.h). */
#include "acq_polysum.h"

#include <string.h>

/* Each power is the previous one times u (from w); each sum grows in the order of i. The
 * cubic and the quadratic (the key fit's windows) are written out with one variable a
 * sum, which the compiler keeps in registers; the rest take the general loop. */
static void sums4(const double *u, const double *y, const double *w, size_t m, double S[7],
                  double b[4])
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0;
    double b0 = 0, b1 = 0, b2 = 0, b3 = 0;
    for (size_t i = 0; i < m; i++) {
        const double x = u[i], p0 = w ? w[i] : 1.0, p1 = p0 * x, p2 = p1 * x, p3 = p2 * x,
                     p4 = p3 * x, p5 = p4 * x, p6 = p5 * x, yi = y[i];
        b0 += p0 * yi, b1 += p1 * yi, b2 += p2 * yi, b3 += p3 * yi;
        s0 += p0, s1 += p1, s2 += p2, s3 += p3, s4 += p4, s5 += p5, s6 += p6;
    }
    S[0] = s0, S[1] = s1, S[2] = s2, S[3] = s3, S[4] = s4, S[5] = s5, S[6] = s6;
    b[0] = b0, b[1] = b1, b[2] = b2, b[3] = b3;
}

static void sums3(const double *u, const double *y, const double *w, size_t m, double S[7],
                  double b[4])
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, b0 = 0, b1 = 0, b2 = 0;
    for (size_t i = 0; i < m; i++) {
        const double x = u[i], p0 = w ? w[i] : 1.0, p1 = p0 * x, p2 = p1 * x, p3 = p2 * x,
                     p4 = p3 * x, yi = y[i];
        b0 += p0 * yi, b1 += p1 * yi, b2 += p2 * yi;
        s0 += p0, s1 += p1, s2 += p2, s3 += p3, s4 += p4;
    }
    S[0] = s0, S[1] = s1, S[2] = s2, S[3] = s3, S[4] = s4;
    b[0] = b0, b[1] = b1, b[2] = b2;
}

static void sums_any(const double *u, const double *y, const double *w, size_t m, int nc,
                     double S[7], double b[4])
{
    for (size_t i = 0; i < m; i++) {
        double pw[7];
        pw[0] = w ? w[i] : 1.0;
        for (int j = 1; j < 2 * nc - 1; j++)
            pw[j] = pw[j - 1] * u[i];
        for (int j = 0; j < nc; j++)
            b[j] += pw[j] * y[i];
        for (int j = 0; j < 2 * nc - 1; j++)
            S[j] += pw[j];
    }
}

void acq_polysum(const double *u, const double *y, const double *w, size_t m, int nc,
                 double S[7], double b[4])
{
    for (int j = 0; j < 7; j++)
        S[j] = 0.0;
    for (int j = 0; j < 4; j++)
        b[j] = 0.0;
    nc = nc <= 1 ? 1 : nc >= 4 ? 4 : nc;
    if (nc == 4)
        sums4(u, y, w, m, S, b);
    else if (nc == 3)
        sums3(u, y, w, m, S, b);
    else
        sums_any(u, y, w, m, nc, S, b);
}

/* The cubic's sums with unit weights in four lanes (acq_polysum_lanes): edge i into lane
 * i mod 4, the lanes added as (0 + 1) + (2 + 3). */
static inline __attribute__((always_inline)) void lanes4(const double *u, const double *y,
                                                         size_t m, double S[7], double b[4])
{
    double s[11][4] = { { 0 } };
    size_t i = 0;
    for (; i + 4 <= m; i += 4)
        for (int l = 0; l < 4; l++) {
            const double x = u[i + l], p2 = x * x, p3 = p2 * x, yi = y[i + l];
            s[0][l] += 1.0, s[1][l] += x, s[2][l] += p2, s[3][l] += p3;
            s[4][l] += p3 * x, s[5][l] += p3 * p2, s[6][l] += p3 * p3;
            s[7][l] += yi, s[8][l] += x * yi, s[9][l] += p2 * yi, s[10][l] += p3 * yi;
        }
    for (int l = 0; i < m; i++, l++) {              /* the last m mod 4 */
        const double x = u[i], p2 = x * x, p3 = p2 * x, yi = y[i];
        s[0][l] += 1.0, s[1][l] += x, s[2][l] += p2, s[3][l] += p3;
        s[4][l] += p3 * x, s[5][l] += p3 * p2, s[6][l] += p3 * p3;
        s[7][l] += yi, s[8][l] += x * yi, s[9][l] += p2 * yi, s[10][l] += p3 * yi;
    }
    double v[11];                                   /* the lanes' sums, then S and b */
    for (int j = 0; j < 11; j++)
        v[j] = (s[j][0] + s[j][1]) + (s[j][2] + s[j][3]);
    memcpy(S, v, 7 * sizeof *S);
    memcpy(b, v + 7, 4 * sizeof *b);
}

__attribute__((target("avx"))) static void lanes4_avx(const double *u, const double *y,
                                                      size_t m, double S[7], double b[4])
{
    lanes4(u, y, m, S, b);
}

static void lanes4_sse2(const double *u, const double *y, size_t m, double S[7], double b[4])
{
    lanes4(u, y, m, S, b);
}

void acq_polysum_lanes(const double *u, const double *y, size_t m, double S[7], double b[4],
                       int avx)
{
    if (avx > 0 || (avx < 0 && __builtin_cpu_supports("avx")))
        lanes4_avx(u, y, m, S, b);
    else
        lanes4_sse2(u, y, m, S, b);
}
