/* fit_result.c -- what a fit hands on: values, errors, series at the frames.
 *
 * The series are the fitted run beside the measurement, plus the paper's
 * fig. 9 quantities: C_D* and Re* from the measured speeds, the force that
 * accelerates the ball over 1/2 rho A v*^2 with v* = R (Omega - omega_b).
 */
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "core/design.h"
#include "fit_impl.h"
#include "model/params.h"

static void drag_from_measurement(const ab_design *d, const ab_measurement *m, ab_sim *sim,
                                  double *re_star, double *cd_star, double *cd_law) {
  mdl_params p;
  char err[128];
  for (size_t i = 0; i < m->n; i++) re_star[i] = cd_star[i] = cd_law[i] = NAN;
  if (mdl_params_build(d->value, NULL, &p, err, sizeof err) != 0) return;
  const mdl_ball *b = &p.ball[0];
  double m_eff = b->m_b + p.ca * p.rho_fl * b->V + b->i_star;
  for (size_t i = 0; i < m->n; i++) {
    double v = b->R * (m->rotor_speed_smooth[i] - m->ball_speed_smooth[i]);
    double force = m_eff * b->R * m->ball_accel_smooth[i];
    if (!(v > 0) || !(force > 0)) continue;
    re_star[i] = v * b->d / p.nu;
    if (re_star[i] < 1) {
      re_star[i] = NAN;
      continue;
    }
    cd_star[i] = force / (0.5 * p.rho_fl * b->area * v * v);
  }
  ab_sim_drag_cd(sim, m->n, re_star, cd_law);
}

int fit_fill_series(ab_ctx *ctx, ab_fit *f, const fit_data *data, fit_eval *e, const double *drive_var) {
  size_t n = data->n;
  const ab_measurement *m = data->m;
  f->n_series = n;
  for (int s = 0; s < AB_N_FIT_SERIES; s++)
    if (!(f->series[s] = malloc(n * sizeof(double))))
      return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: fit series of %zu frames", n);
  const double *psi = ab_sim_column(e->sim, AB_COL_PSI), *speed = ab_sim_column(e->sim, AB_COL_BALL_SPEED);
  const double *rotor = ab_sim_column(e->sim, AB_COL_ROTOR_SPEED), *fluid = ab_sim_column(e->sim, AB_COL_FLUID_SPEED);
  double sum_psi = 0, sum_speed = 0, s2 = data->sigma_psi * data->sigma_psi;
  long n_psi = 0, n_speed = 0;
  for (size_t i = 0; i < n; i++) {
    size_t g = i + data->offset;
    double *const *S = f->series;
    S[AB_FS_T][i] = data->t[i];
    S[AB_FS_PSI_MEAS][i] = data->psi[i];
    S[AB_FS_PSI_FIT][i] = psi[g];
    S[AB_FS_PSI_RESIDUAL][i] = data->psi[i] - psi[g];
    S[AB_FS_BALL_SPEED_MEAS][i] = data->ball_speed[i];
    S[AB_FS_BALL_SPEED_FIT][i] = speed[g];
    S[AB_FS_ROTOR_SPEED_MEAS][i] = m->rotor_speed[i];
    S[AB_FS_ROTOR_SPEED_FIT][i] = rotor[g];
    S[AB_FS_FLUID_SPEED_FIT][i] = fluid[g];
    S[AB_FS_DRIVE_VAR][i] = drive_var ? drive_var[i] * s2 : 0;
    double rp = data->psi[i] - psi[g], rs = data->ball_speed[i] - speed[g];
    if (isfinite(rp)) sum_psi += rp * rp, n_psi++;
    if (isfinite(rs)) sum_speed += rs * rs, n_speed++;
  }
  f->summary.rms_angle_rad = n_psi ? sqrt(sum_psi / n_psi) : NAN;
  f->summary.rms_speed_rad_s = n_speed ? sqrt(sum_speed / n_speed) : NAN;
  drag_from_measurement(f->fitted, m, e->sim, f->series[AB_FS_RE_STAR], f->series[AB_FS_CD_STAR],
                        f->series[AB_FS_CD_LAW]);
  return AB_OK;
}

void ab_fit_destroy(ab_fit *f) {
  if (!f) return;
  for (int j = 0; j < f->n; j++) free(f->name[j]);
  for (int s = 0; s < AB_N_FIT_SERIES; s++) free(f->series[s]);
  ab_design_destroy(f->fitted);
  free(f);
}

static int valid(const ab_fit *f, int i) { return f && i >= 0 && i < f->n; }

int ab_fit_n_params(const ab_fit *f) { return f ? f->n : 0; }
const char *ab_fit_param_name(const ab_fit *f, int i) { return valid(f, i) ? f->name[i] : NULL; }
double ab_fit_value(const ab_fit *f, int i) { return valid(f, i) ? f->value[i] : NAN; }
double ab_fit_initial_value(const ab_fit *f, int i) { return valid(f, i) ? f->initial[i] : NAN; }
double ab_fit_stderr(const ab_fit *f, int i) { return valid(f, i) ? f->stderr_[i] : NAN; }
double ab_fit_stderr_least_squares(const ab_fit *f, int i) { return valid(f, i) ? f->stderr_ls[i] : NAN; }
int ab_fit_at_bound(const ab_fit *f, int i) { return valid(f, i) ? f->at_bound[i] : 0; }
double ab_fit_lower_bound(const ab_fit *f, int i) { return valid(f, i) ? f->lower[i] : NAN; }
double ab_fit_upper_bound(const ab_fit *f, int i) { return valid(f, i) ? f->upper[i] : NAN; }
double ab_fit_correlation(const ab_fit *f, int i, int j) {
  if (!valid(f, i) || !valid(f, j)) return NAN;
  return f->corr[i * AB_FIT_MAX_PARAMS + j];
}
int ab_fit_get_summary(const ab_fit *f, ab_fit_summary *s) {
  if (!f || !s) return AB_ERR_ARG;
  *s = f->summary;
  return AB_OK;
}
const ab_design *ab_fit_design(const ab_fit *f) { return f ? f->fitted : NULL; }
size_t ab_fit_n_series(const ab_fit *f) { return f ? f->n_series : 0; }
const double *ab_fit_series(const ab_fit *f, int which) {
  return f && which >= 0 && which < AB_N_FIT_SERIES ? f->series[which] : NULL;
}
