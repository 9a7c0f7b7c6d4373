/* unbalance_dot.c - real rows against a complex vector (unbalance_dot.h). */
#include "unbalance_dot.h"

/* One row: two running sums of real and imaginary parts each, in plain doubles the
 * compiler keeps in registers (one add chain would wait on each add). */
static double complex dot1(const double *a, const double *v, size_t n)
{
    double r0 = 0, i0 = 0, r1 = 0, i1 = 0;
    size_t r = 0;
    for (; r + 2 <= n; r += 2) {
        r0 += a[r] * v[2 * r];
        i0 += a[r] * v[2 * r + 1];
        r1 += a[r + 1] * v[2 * r + 2];
        i1 += a[r + 1] * v[2 * r + 3];
    }
    if (r < n) {
        r0 += a[r] * v[2 * r];
        i0 += a[r] * v[2 * r + 1];
    }
    return (r0 + r1) + I * (i0 + i1);
}

void unbalance_dot_rows(const double *a, size_t nrow, size_t n, const double complex *y,
                        double complex *out)
{
    const double *v = (const double *)y;   /* (re, im) pairs (C11 6.2.5) */
    size_t k = 0;
    /* four rows a pass: y is loaded once for four products, eight independent sums */
    for (; k + 4 <= nrow; k += 4) {
        const double *a0 = a + k * n, *a1 = a0 + n, *a2 = a1 + n, *a3 = a2 + n;
        double s[8] = { 0, 0, 0, 0, 0, 0, 0, 0 };
        for (size_t r = 0; r < n; r++) {
            double yr = v[2 * r], yi = v[2 * r + 1];
            s[0] += a0[r] * yr;
            s[1] += a0[r] * yi;
            s[2] += a1[r] * yr;
            s[3] += a1[r] * yi;
            s[4] += a2[r] * yr;
            s[5] += a2[r] * yi;
            s[6] += a3[r] * yr;
            s[7] += a3[r] * yi;
        }
        for (int q = 0; q < 4; q++)
            out[k + (size_t)q] = s[2 * q] + I * s[2 * q + 1];
    }
    for (; k < nrow; k++)
        out[k] = dot1(a + k * n, v, n);
}
