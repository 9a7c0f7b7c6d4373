/* zdense.c - dense complex LU and QR least squares through LAPACK (zdense.h). */
#include "zdense.h"

#include <lapacke.h>
#include <math.h>

#define NPIV_STACK 64

/* OpenBLAS's thread count and the end of its thread pool, when the BLAS linked is
 * OpenBLAS (weak: absent elsewhere). */
extern void openblas_set_num_threads(int n) __attribute__((weak));
extern void blas_thread_shutdown_(void) __attribute__((weak));

/* One BLAS thread: the program parallelises its own work (AMBKIT_THREADS). OpenBLAS
 * starts its pool when it is loaded, and each idle thread of it spins (sched_yield)
 * for some 10^8 cycles before it sleeps: on two cores that took a core from the
 * program's own second thread for the first ~0.1 s of every command (measured on
 * `ambkit info` of a 115 MB .amb: 9 % of its samples in OpenBLAS's sched_yield). With
 * one thread set, OpenBLAS never uses the pool again, so it is ended here. */
void zdense_blas_serial(void)
{
    if (openblas_set_num_threads)
        openblas_set_num_threads(1);
    if (openblas_set_num_threads && blas_thread_shutdown_)
        blas_thread_shutdown_();
}

static double cabs1(double complex a)
{
    return fabs(creal(a)) + fabs(cimag(a));
}

int zdense_solve(size_t n, size_t nrhs, double complex *A, double complex *B)
{
    if (n == 0)
        return AMB_OK;
    lapack_int stack[NPIV_STACK], *piv = n <= NPIV_STACK ? stack : amb_alloc(n, sizeof *piv);
    if (!piv)
        return AMB_ENOMEM;
    double anorm = 0;
    for (size_t k = 0; k < n * n; k++)
        anorm = fmax(anorm, cabs1(A[k]));   /* fmax drops NaN: caught at the pivots */
    lapack_int ln = (lapack_int)n;
    int rc = AMB_ESINGULAR;
    if (LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, ln, ln, (lapack_complex_double *)A, ln, piv) < 0)
        goto done;
    for (size_t k = 0; k < n; k++)
        if (!(cabs1(A[k * n + k]) > 1e-14 * anorm))
            goto done;
    if (LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', ln, (lapack_int)nrhs,
                            (lapack_complex_double *)A, ln, piv, (lapack_complex_double *)B,
                            ln) == 0)
        rc = AMB_OK;
done:
    if (piv != stack)
        amb_free(piv);
    return rc;
}

int zdense_lstsq(size_t m, size_t n, size_t nrhs, double complex *A, double complex *B)
{
    if (m < n)
        return AMB_ESINGULAR;
    if (n == 0)
        return AMB_OK;
    lapack_int lm = (lapack_int)m, ln = (lapack_int)n, lr = (lapack_int)nrhs;
    lapack_complex_double q;
    if (LAPACKE_zgels_work(LAPACK_COL_MAJOR, 'N', lm, ln, lr, (lapack_complex_double *)A, lm,
                           (lapack_complex_double *)B, lm, &q, -1) != 0)
        return AMB_ESINGULAR;
    size_t lwork = (size_t)creal(q) > 1 ? (size_t)creal(q) : 1;
    double complex *work = amb_alloc(lwork, sizeof *work);
    if (!work)
        return AMB_ENOMEM;
    lapack_int info = LAPACKE_zgels_work(LAPACK_COL_MAJOR, 'N', lm, ln, lr,
                                         (lapack_complex_double *)A, lm,
                                         (lapack_complex_double *)B, lm,
                                         (lapack_complex_double *)work, (lapack_int)lwork);
    amb_free(work);
    if (info != 0)
        return AMB_ESINGULAR;
    double rmax = 0;             /* R is in A's upper triangle */
    for (size_t k = 0; k < n; k++)
        rmax = fmax(rmax, cabs1(A[k * m + k]));
    for (size_t k = 0; k < n; k++)
        if (!(cabs1(A[k * m + k]) > 1e-14 * rmax))
            return AMB_ESINGULAR;
    for (size_t k = 0; k < n * nrhs; k++)   /* a NaN in the data comes out as NaN */
        if (isnan(creal(B[(k / n) * m + k % n])) || isnan(cimag(B[(k / n) * m + k % n])))
            return AMB_ESINGULAR;
    return AMB_OK;
}
