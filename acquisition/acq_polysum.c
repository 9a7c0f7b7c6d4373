/* acq_polysum.c - power sums of a polynomial least-squares fit (acq_polysum.h). */
#include "acq_polysum.h"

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
