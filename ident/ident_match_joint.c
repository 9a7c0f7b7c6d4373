/* ident_match_joint.c - Method 1 joint: ki and ks of both axes from every run's peaks at
 * once (ident_match.h, ident_match_joint).
 *
 * The thesis's Method 1 matches each run's ke alone and fits the line ke = kp ki - ks;
 * the ki of the line's slope and the ki of the model's damping (ki kd, the PID's dynamic
 * terms) then meet only at the fixed point (ident_match_fixed.c). On a rotor whose peaks
 * are well damped (the overhung rotor, AF 2-6) the peaks' places at the two stations
 * depend on the damping so much that a run's peaks alone say more about ki than the
 * line's slope does: at the design ki, 5 % off, no ke matches them (chi2 in the
 * hundreds), while the per-run ke are too uncertain (u(ke) about 1 % of ke) for the line
 * to separate ki from ks at all. The joint fit uses both: unknowns
 * theta = (ki_r, ki_s, ks_r, ks_s), each run's model at ke_j = kp_j ki - ks and the same
 * ki in its damping, least squares over every used peak of every run.
 *
 * Gauss-Newton from the runs' own linearisations: each run's solve leaves its normal
 * equations J^T J, J^T e in its local unknowns x_j = (ke_r, ke_s, ki_r, ki_s) at its
 * solution x0_j (ident_match_gn.c); with x_j = T_j theta (ke_a = kp_a ki_a - ks_a),
 *     (sum T_j^T L_j T_j) theta = sum T_j^T (L_j x0_j - J^T e_j),
 * and the runs are solved again at the new ki (the caller's passes) until the step is
 * below 0.5 standard error (ident_match.c). Covariance (sum T^T L T)^-1, times the Birge ratio
 * chi2 / dof where above 1; 95 % intervals with Student t on dof = peaks - 4.
 * The sums run over the runs in the canonical order (the result is independent of the
 * order of the arguments and of the number of threads). */
#include <math.h>
#include <string.h>

#include "ident_match_ctx.h"
#include "stat_t.h"

/* Gauss-Jordan inverse of the 4 x 4 A into Ai; -1 if singular */
static int inv4(const double A[4][4], double Ai[4][4])
{
    double M[4][8];
    for (int i = 0; i < 4; i++)
        for (int k = 0; k < 8; k++)
            M[i][k] = k < 4 ? A[i][k] : (k - 4 == i);
    for (int i = 0; i < 4; i++) {
        int p = i;
        for (int r = i + 1; r < 4; r++)
            if (fabs(M[r][i]) > fabs(M[p][i]))
                p = r;
        if (!(fabs(M[p][i]) > 1e-300))
            return -1;
        for (int k = 0; k < 8; k++) {
            double t = M[i][k];
            M[i][k] = M[p][k];
            M[p][k] = t;
        }
        for (int r = 0; r < 4; r++) {
            if (r == i)
                continue;
            double f = M[r][i] / M[i][i];
            for (int k = 0; k < 8; k++)
                M[r][k] -= f * M[i][k];
        }
    }
    for (int i = 0; i < 4; i++)
        for (int k = 0; k < 4; k++)
            Ai[i][k] = M[i][k + 4] / M[i][i];
    return 0;
}

/* T_j of run j: x = T theta */
static void tmat(const ident_run *run, double T[4][4])
{
    memset(T, 0, 16 * sizeof T[0][0]);
    T[0][0] = run->pid[0].kp;
    T[0][2] = -1;
    T[1][1] = run->pid[1].kp;
    T[1][3] = -1;
    T[2][0] = 1;
    T[3][1] = 1;
}

int ident_match_joint_step(const mctx *c, ident_match_joint *jr)
{
    const ident_match_result *res = c->res;
    double N[4][4] = { { 0 } }, rhs[4] = { 0 }, chi0 = 0;
    size_t npk = 0;
    for (size_t jj = 0; jj < c->pb->nrun; jj++) {
        size_t j = c->ord[jj];
        const ident_match_run *mr = &res->run[j];
        if (!mr->jok)
            return AMB_ESINGULAR;
        double T[4][4], x0[4], Lx[4];
        tmat(&c->pb->run[j], T);
        for (int a = 0; a < 4; a++)
            x0[a] = isfinite(mr->x0[a]) ? mr->x0[a] : 0;
        for (int a = 0; a < 4; a++) {
            Lx[a] = -mr->jte[a];
            for (int b = 0; b < 4; b++)
                Lx[a] += mr->jtj[a][b] * x0[b];
        }
        for (int p = 0; p < 4; p++) {
            for (int a = 0; a < 4; a++)
                rhs[p] += T[a][p] * Lx[a];
            for (int q = 0; q < 4; q++)
                for (int a = 0; a < 4; a++)
                    for (int b = 0; b < 4; b++)
                        N[p][q] += T[a][p] * mr->jtj[a][b] * T[b][q];
        }
        chi0 += mr->chi2;
        npk += mr->nused;
    }
    double Ni[4][4], th[4] = { 0 };
    if (npk <= 4 || inv4(N, Ni) != 0)
        return AMB_ESINGULAR;
    for (int p = 0; p < 4; p++)
        for (int q = 0; q < 4; q++)
            th[p] += Ni[p][q] * rhs[q];
    /* chi2 at theta on the runs' linearisations: sum e^T e + 2 jte.d + d^T L d */
    double chi2 = 0;
    for (size_t jj = 0; jj < c->pb->nrun; jj++) {
        size_t j = c->ord[jj];
        const ident_match_run *mr = &res->run[j];
        double T[4][4], d[4];
        tmat(&c->pb->run[j], T);
        for (int a = 0; a < 4; a++) {
            d[a] = -(isfinite(mr->x0[a]) ? mr->x0[a] : 0);
            for (int p = 0; p < 4; p++)
                d[a] += T[a][p] * th[p];
        }
        chi2 += mr->chi2;
        for (int a = 0; a < 4; a++) {
            chi2 += 2 * mr->jte[a] * d[a];
            for (int b = 0; b < 4; b++)
                chi2 += d[a] * mr->jtj[a][b] * d[b];
        }
    }
    (void)chi0;
    jr->dof = (int)npk - 4;
    jr->chi2 = chi2;
    double birge2 = fmax(1, chi2 / jr->dof);
    jr->quantile = stat_t_quantile(0.975, jr->dof);
    for (int a = 0; a < 2; a++) {
        jr->ki[a] = th[a];
        jr->ks[a] = th[2 + a];
        jr->se_ki[a] = sqrt(Ni[a][a] * birge2);
        jr->se_ks[a] = sqrt(Ni[2 + a][2 + a] * birge2);
        jr->ci_ki[a][0] = th[a] - jr->quantile * jr->se_ki[a];
        jr->ci_ki[a][1] = th[a] + jr->quantile * jr->se_ki[a];
        jr->ci_ks[a][0] = th[2 + a] - jr->quantile * jr->se_ks[a];
        jr->ci_ks[a][1] = th[2 + a] + jr->quantile * jr->se_ks[a];
    }
    jr->ok = 1;
    return AMB_OK;
}
