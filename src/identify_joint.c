/* identify_joint.c - Method 1 joint in `ambkit identify`'s report (identify_joint.h). */
#include <math.h>

#include "identify_joint.h"

static const char *const axn[2] = { "r", "s" };

void identify_joint_print(FILE *f, const ident_match_joint *jr, unsigned axes)
{
    if (!jr->ok) {
        fprintf(f, "\nMethod 1 joint (ki, ks of both axes from every run's peaks at once): not "
                   "formed (the runs' peaks do not determine the four unknowns)\n");
        return;
    }
    fprintf(f, "\nMethod 1 joint: ki, ks of both axes from every run's peaks at once "
               "(ke = kp ki - ks and the damping ki kd in the model), %d pass%s%s\n",
            jr->passes, jr->passes == 1 ? "" : "es", jr->converged ? "" : " (NOT converged)");
    fprintf(f, "  axis            estimate   std. error   95%% interval\n");
    for (int a = 0; a < 2; a++) {
        if (!(axes & (1u << a)))
            continue;
        fprintf(f, "  %s     ki   %9.5g N/A %8.3g N/A   [%.5g, %.5g] N/A\n", axn[a], jr->ki[a],
                jr->se_ki[a], jr->ci_ki[a][0], jr->ci_ki[a][1]);
        fprintf(f, "  %s     ks  %8.5g MN/m %7.3g MN/m  [%.5g, %.5g] MN/m\n", axn[a],
                jr->ks[a] * 1e-6, jr->se_ks[a] * 1e-6, jr->ci_ks[a][0] * 1e-6,
                jr->ci_ks[a][1] * 1e-6);
    }
    fprintf(f, "  chi2 %.3g on %d degrees of freedom (peaks - 4); intervals Student t "
               "(quantile %.3g)%s\n", jr->chi2, jr->dof, jr->quantile,
            jr->chi2 > jr->dof ? ", the errors scaled by sqrt(chi2/dof)" : "");
}

json_t *identify_joint_json(const ident_match_joint *jr)
{
    if (!jr->ok)
        return json_null();
    json_t *o = json_object();
    const char *keys[4] = { "ki_N_per_A", "ks_N_per_m", "se_ki_N_per_A", "se_ks_N_per_m" };
    const double *vals[4] = { jr->ki, jr->ks, jr->se_ki, jr->se_ks };
    for (int k = 0; k < 4; k++)
        json_object_set_new(o, keys[k], json_pack("{s:f, s:f}", "r", vals[k][0], "s",
                                                  vals[k][1]));
    json_object_set_new(o, "ci_ki_N_per_A",
                        json_pack("{s:[f,f], s:[f,f]}", "r", jr->ci_ki[0][0], jr->ci_ki[0][1],
                                  "s", jr->ci_ki[1][0], jr->ci_ki[1][1]));
    json_object_set_new(o, "ci_ks_N_per_m",
                        json_pack("{s:[f,f], s:[f,f]}", "r", jr->ci_ks[0][0], jr->ci_ks[0][1],
                                  "s", jr->ci_ks[1][0], jr->ci_ks[1][1]));
    json_object_set_new(o, "chi2", json_real(jr->chi2));
    json_object_set_new(o, "dof", json_integer(jr->dof));
    json_object_set_new(o, "passes", json_integer(jr->passes));
    json_object_set_new(o, "converged", json_boolean(jr->converged));
    return o;
}

void identify_joint_print_next(FILE *f, const ident_match_next *nx, int from_model,
                               const char *ref_name, unsigned axes)
{
    if (!nx->ok)
        return;
    fprintf(f, "\nNext run, from Method 1 joint's covariance (the run that would shrink its "
               "standard errors most):\n  kp_r %.0f A/m, kp_s %.0f A/m (predicted ke_r %.4g "
               "MN/m, ke_s %.4g MN/m),\n  searched over kp_r %.0f..%.0f and kp_s %.0f..%.0f "
               "A/m (%s)\n", nx->kp[0], nx->kp[1], nx->ke[0] * 1e-6, nx->ke[1] * 1e-6,
            nx->kp_lo[0], nx->kp_hi[0], nx->kp_lo[1], nx->kp_hi[1], from_model
            ? "where the model's closed loop is stable with ke >= ks/2 and the run-up still "
              "passes the peaks 3% inside its speed range for any ki, ks within two standard "
              "errors" : "--kp-range");
    fprintf(f, "  the new run is assumed to give its peaks the sensitivities and u(Nc) of run "
               "%zu (%s), the nearest in kp\n", nx->ref_run + 1, ref_name ? ref_name : "");
    fprintf(f, "  axis        std. error now   predicted with the run   factor\n");
    for (int a = 0; a < 2; a++) {
        if (!(axes & (1u << a)))
            continue;
        fprintf(f, "  %s     ki   %10.3g N/A   %10.3g N/A             %.2f\n", axn[a],
                nx->se_ki[a], nx->se_ki_next[a], nx->se_ki_next[a] / nx->se_ki[a]);
        fprintf(f, "  %s     ks   %9.3g MN/m   %9.3g MN/m             %.2f\n", axn[a],
                nx->se_ks[a] * 1e-6, nx->se_ks_next[a] * 1e-6, nx->se_ks_next[a] / nx->se_ks[a]);
    }
}

json_t *identify_joint_next_json(const ident_match_next *nx, int from_model)
{
    if (!nx->ok)
        return json_null();
    json_t *o = json_object();
    json_object_set_new(o, "from", json_string("joint"));
    json_object_set_new(o, "kp_A_per_m", json_pack("{s:f, s:f}", "r", nx->kp[0], "s",
                                                   nx->kp[1]));
    json_object_set_new(o, "ke_N_per_m", json_pack("{s:f, s:f}", "r", nx->ke[0], "s",
                                                   nx->ke[1]));
    json_object_set_new(o, "kp_range_A_per_m",
                        json_pack("{s:[f,f], s:[f,f]}", "r", nx->kp_lo[0], nx->kp_hi[0], "s",
                                  nx->kp_lo[1], nx->kp_hi[1]));
    json_object_set_new(o, "kp_range_from", json_string(from_model ? "model" : "kp_range"));
    json_object_set_new(o, "reference_run", json_integer((json_int_t)nx->ref_run + 1));
    const char *keys[4] = { "se_ki_N_per_A", "se_ks_N_per_m", "se_ki_predicted_N_per_A",
                            "se_ks_predicted_N_per_m" };
    const double *vals[4] = { nx->se_ki, nx->se_ks, nx->se_ki_next, nx->se_ks_next };
    for (int k = 0; k < 4; k++)
        json_object_set_new(o, keys[k], json_pack("{s:f, s:f}", "r", vals[k][0], "s",
                                                  vals[k][1]));
    return o;
}
