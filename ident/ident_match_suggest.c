/* ident_match_suggest.c - the next run's kp from Method 1 joint's covariance
 * (ident_match_suggest.h). */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "amb_base.h"
#include "ident_match_suggest.h"

enum { NGRID_DEFAULT = 41, NGRID_MAX = 201 };

/* T of a run at kp (x = T theta, theta = (ki_r, ki_s, ks_r, ks_s), x = (ke_r, ke_s, ki_r,
 * ki_s)), as ident_match_joint.c forms it */
static void tmat(const double kp[2], double T[4][4])
{
    memset(T, 0, 16 * sizeof T[0][0]);
    T[0][0] = kp[0];
    T[0][2] = -1;
    T[1][1] = kp[1];
    T[1][3] = -1;
    T[2][0] = 1;
    T[3][1] = 1;
}

/* N += T^T L T */
static void add_info(double N[4][4], const double T[4][4], const double L[4][4])
{
    for (int p = 0; p < 4; p++)
        for (int q = 0; q < 4; q++)
            for (int a = 0; a < 4; a++)
                for (int b = 0; b < 4; b++)
                    N[p][q] += T[a][p] * L[a][b] * T[b][q];
}

/* diag of N^-1 (N symmetric positive definite, scaled to unit diagonal first: kp ~ 1e4
 * against 1 spreads the entries over eight decades); -1 if not positive definite */
static int inv_diag(const double N[4][4], double d[4])
{
    double A[16], s[4];
    for (int p = 0; p < 4; p++) {
        if (!(N[p][p] > 0))
            return -1;
        s[p] = 1 / sqrt(N[p][p]);
    }
    for (int p = 0; p < 4; p++)
        for (int q = 0; q < 4; q++)
            A[4 * q + p] = N[p][q] * s[p] * s[q];
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', 4, A, 4) != 0 ||
        LAPACKE_dpotri(LAPACK_COL_MAJOR, 'L', 4, A, 4) != 0)
        return -1;
    for (int p = 0; p < 4; p++)
        d[p] = A[5 * p] * s[p] * s[p];
    return 0;
}

static void run_kp(const ident_problem *pb, size_t j, double kp[2])
{
    kp[0] = pb->run[j].pid[0].kp;
    kp[1] = pb->run[j].pid[1].kp;
}

/* the runs in the order of their kp (r, then s), then of their solution: the sums do
 * not depend on the order of the arguments (insertion sort; a few runs) */
static int before(const ident_problem *pb, const ident_match_result *res, size_t i, size_t j)
{
    double ki[2], kj[2];
    run_kp(pb, i, ki);
    run_kp(pb, j, kj);
    if (ki[0] != kj[0])
        return ki[0] < kj[0];
    if (ki[1] != kj[1])
        return ki[1] < kj[1];
    for (int a = 0; a < 4; a++)
        if (res->run[i].x0[a] != res->run[j].x0[a])
            return res->run[i].x0[a] < res->run[j].x0[a];
    return i < j;
}

/* the measured run nearest kp (sum over the axes of ln(kp_a / kp_ja)^2), first in the
 * canonical order on a tie */
static size_t nearest_run(const ident_problem *pb, const size_t *ord, const double kp[2])
{
    size_t best = ord[0];
    double dbest = INFINITY;
    for (size_t jj = 0; jj < pb->nrun; jj++) {
        double kj[2], d = 0;
        run_kp(pb, ord[jj], kj);
        for (int a = 0; a < 2; a++)
            d += log(kp[a] / kj[a]) * log(kp[a] / kj[a]);
        if (d < dbest) {
            dbest = d;
            best = ord[jj];
        }
    }
    return best;
}

/* L' of a new run at kp from the reference run's L (ident_match_suggest.h): every column
 * of axis a (ke_a, ki_a) scaled by (ke'_a / ke_ref_a)^(1/4); -1 if a ke is not positive */
static int transplant(const ident_match_run *ref, const ident_match_joint *jr,
                      const double kp[2], double Ln[4][4])
{
    double d[4];
    for (int a = 0; a < 2; a++) {
        double ke = kp[a] * jr->ki[a] - jr->ks[a];   /* N/m, thesis eq. 5.1 */
        if (!(ke > 0 && ref->x0[a] > 0))
            return -1;
        d[a] = d[2 + a] = pow(ke / ref->x0[a], 0.25);
    }
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++)
            Ln[a][b] = ref->jtj[a][b] * d[a] * d[b];
    return 0;
}

static int valid_range(const ident_match_design *p)
{
    for (int a = 0; a < 2; a++)
        if (!(isfinite(p->kp_lo[a]) && isfinite(p->kp_hi[a]) && p->kp_lo[a] > 0 &&
              p->kp_hi[a] > p->kp_lo[a]))
            return 0;
    return 1;
}

/* N of the measured runs (canonical order into ord); -1 if a run has no normal equations */
static int normal_matrix(const ident_problem *pb, const ident_match_result *res, size_t *ord,
                         double N[4][4])
{
    for (size_t j = 0; j < pb->nrun; j++) {
        size_t k = j;
        while (k > 0 && before(pb, res, j, ord[k - 1])) {
            ord[k] = ord[k - 1];
            k--;
        }
        ord[k] = j;
    }
    memset(N, 0, 16 * sizeof N[0][0]);
    for (size_t jj = 0; jj < pb->nrun; jj++) {
        size_t j = ord[jj];
        if (!res->run[j].jok)
            return -1;
        double T[4][4], kp[2];
        run_kp(pb, j, kp);
        tmat(kp, T);
        add_info(N, T, res->run[j].jtj);
    }
    return 0;
}

int ident_match_suggest(const ident_match_design *p, const ident_problem *pb,
                        const ident_match_result *res, ident_match_next *out)
{
    if (!out)
        return AMB_EINPUT;
    memset(out, 0, sizeof *out);
    if (!p || !pb || !res || !res->joint.ok || pb->nrun == 0 || pb->nrun > 4096 ||
        res->nrun != pb->nrun || !valid_range(p))
        return AMB_EINPUT;
    const ident_match_joint *jr = &res->joint;
    size_t ord[4096];
    double N[4][4], d0[4];
    if (normal_matrix(pb, res, ord, N) != 0 || inv_diag(N, d0) != 0)
        return AMB_ESINGULAR;
    int ng = p->ngrid > 1 ? (p->ngrid < NGRID_MAX ? p->ngrid : NGRID_MAX) : NGRID_DEFAULT;
    double best = INFINITY, dbest[4] = { 0 };
    for (int i = 0; i < ng; i++)
        for (int k = 0; k < ng; k++) {
            double kp[2], T[4][4], N1[4][4], d1[4];
            kp[0] = p->kp_lo[0] + (p->kp_hi[0] - p->kp_lo[0]) * i / (ng - 1);
            kp[1] = p->kp_lo[1] + (p->kp_hi[1] - p->kp_lo[1]) * k / (ng - 1);
            size_t ref = nearest_run(pb, ord, kp);
            double Ln[4][4];
            if (transplant(&res->run[ref], jr, kp, Ln) != 0)
                continue;
            memcpy(N1, N, sizeof N1);
            tmat(kp, T);
            add_info(N1, T, Ln);
            if (inv_diag(N1, d1) != 0)
                continue;
            double score = 0;
            for (int q = 0; q < 4; q++)
                score += 0.25 * d1[q] / d0[q];
            if (score < best) {
                best = score;
                memcpy(dbest, d1, sizeof dbest);
                out->kp[0] = kp[0];
                out->kp[1] = kp[1];
                out->ref_run = ref;
            }
        }
    if (!isfinite(best))
        return AMB_ESINGULAR;
    for (int a = 0; a < 2; a++) {
        out->ke[a] = out->kp[a] * jr->ki[a] - jr->ks[a];
        out->kp_lo[a] = p->kp_lo[a];
        out->kp_hi[a] = p->kp_hi[a];
        out->se_ki[a] = jr->se_ki[a];
        out->se_ks[a] = jr->se_ks[a];
        out->se_ki_next[a] = jr->se_ki[a] * sqrt(dbest[a] / d0[a]);
        out->se_ks_next[a] = jr->se_ks[a] * sqrt(dbest[2 + a] / d0[2 + a]);
    }
    out->ok = 1;
    return AMB_OK;
}
