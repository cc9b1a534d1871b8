/* fit_result.c -- what a fit hands on: values, errors, series at the frames.
 *
 * The psi and ball-speed series exist for every ball fitted; the frame's
 * combined series (AB_FS_PSI_CHI2, _FLOOR, _COUNT) sum over the balls seen
 * in each frame, each in its own ball's sigma, which is what the
 * diagnosis's per-frame tests read.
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

/* The series kept for every ball; the others belong to the frame. */
static int per_ball(int which) {
  return which == AB_FS_PSI_MEAS || which == AB_FS_PSI_FIT || which == AB_FS_PSI_RESIDUAL ||
         which == AB_FS_BALL_SPEED_MEAS || which == AB_FS_BALL_SPEED_FIT || which == AB_FS_DRIVE_VAR;
}

/* Sums over the balls for the summary. */
typedef struct totals {
  double psi2, speed2, sigma2_psi, sigma2_speed;
  long n_psi, n_speed;
} totals;

/* Ball k's series and statistics, and its share of the frame's combined
 * series (AB_FS_PSI_CHI2, _FLOOR, _COUNT, zeroed before the first ball). */
static void fill_ball(ab_fit *f, const fit_data *data, const ab_sim *sim, int k, const double *drive_var,
                      double delay_s, totals *tot) {
  size_t n = data->n, at = (size_t)k * n;
  const double *psi = ab_sim_ball_psi(sim, k), *speed = ab_sim_ball_speed(sim, k);
  const double *psi_meas = data->psi + at, *speed_meas = data->ball_speed + at;
  double *const *S = f->series[k], *const *S0 = f->series[0];
  double sigma = data->sigma_psi[k], s2 = sigma * sigma, sum_psi = 0, sum_speed = 0;
  long n_psi = 0, n_speed = 0;
  for (size_t i = 0; i < n; i++) {
    size_t g = i + data->offset;
    double psi_fit = fit_recorded_psi(psi[g], speed[g], delay_s);
    double rp = psi_meas[i] - psi_fit, rs = speed_meas[i] - speed[g];
    double dv = drive_var ? drive_var[at + i] : 0; /* in sigma^2 */
    double gv = 0; /* the geometry tolerance's share, ball 0 */
    for (int key = 0; k == 0 && key < f->n_geom; key++) {
      double dev = f->geom_dev[(size_t)key * n + i];
      gv += dev * dev;
    }
    S[AB_FS_PSI_MEAS][i] = psi_meas[i];
    S[AB_FS_PSI_FIT][i] = psi_fit;
    S[AB_FS_PSI_RESIDUAL][i] = rp;
    S[AB_FS_BALL_SPEED_MEAS][i] = speed_meas[i];
    S[AB_FS_BALL_SPEED_FIT][i] = speed[g];
    S[AB_FS_DRIVE_VAR][i] = dv * s2;
    if (isfinite(rp)) {
      sum_psi += rp * rp, n_psi++;
      S0[AB_FS_PSI_CHI2][i] += rp * rp / s2;
      S0[AB_FS_PSI_FLOOR][i] += 1 + (isfinite(dv) ? dv : 0) + gv;
      S0[AB_FS_PSI_COUNT][i] += 1;
    }
    if (isfinite(rs)) sum_speed += rs * rs, n_speed++;
  }
  ab_fit_ball *b = &f->ball[k];
  b->rms_psi_rad = n_psi ? sqrt(sum_psi / n_psi) : NAN;
  b->rms_speed_rad_s = n_speed ? sqrt(sum_speed / n_speed) : NAN;
  b->sigma_psi_rad = sigma, b->sigma_speed_rad_s = data->sigma_speed[k];
  b->n_frames = n_psi;
  tot->psi2 += sum_psi, tot->speed2 += sum_speed, tot->n_psi += n_psi, tot->n_speed += n_speed;
  tot->sigma2_psi += n_psi * s2;
  tot->sigma2_speed += n_speed * data->sigma_speed[k] * data->sigma_speed[k];
}

/* The summary over every ball: pooled RMS and noise, frames and residuals. */
static void summarise(ab_fit *f, const fit_data *data, const totals *tot) {
  ab_fit_summary *s = &f->summary;
  s->rms_angle_rad = tot->n_psi ? sqrt(tot->psi2 / tot->n_psi) : NAN;
  s->rms_speed_rad_s = tot->n_speed ? sqrt(tot->speed2 / tot->n_speed) : NAN;
  s->sigma_psi_rad = tot->n_psi ? sqrt(tot->sigma2_psi / tot->n_psi) : data->sigma_psi[0];
  s->sigma_speed_rad_s = tot->n_speed ? sqrt(tot->sigma2_speed / tot->n_speed) : data->sigma_speed[0];
  s->n_balls = f->n_balls;
  s->n_residuals = tot->n_psi + (data->use_speed ? tot->n_speed : 0);
  s->n_frames = 0;
  for (size_t i = 0; i < data->n; i++) {
    double *chi2 = &f->series[0][AB_FS_PSI_CHI2][i];
    s->n_frames += f->series[0][AB_FS_PSI_COUNT][i] > 0;
    if (!(f->series[0][AB_FS_PSI_COUNT][i] > 0)) *chi2 = NAN;
  }
}

int fit_fill_series(ab_ctx *ctx, ab_fit *f, const fit_data *data, fit_eval *e, const double *drive_var) {
  size_t n = data->n;
  const ab_measurement *m = data->m;
  f->n_series = n;
  for (int k = 0; k < f->n_balls; k++)
    for (int s = 0; s < AB_N_FIT_SERIES; s++)
      if ((k == 0 || per_ball(s)) && !(f->series[k][s] = calloc(n, sizeof(double))))
        return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: fit series of %zu frames", n);
  const double *rotor = ab_sim_column(e->sim, AB_COL_ROTOR_SPEED), *fluid = ab_sim_column(e->sim, AB_COL_FLUID_SPEED);
  double *const *S = f->series[0];
  for (size_t i = 0; i < n; i++) {
    size_t g = i + data->offset;
    S[AB_FS_T][i] = data->t[i];
    S[AB_FS_ROTOR_SPEED_MEAS][i] = m->rotor_speed[i];
    S[AB_FS_ROTOR_SPEED_FIT][i] = rotor[g];
    S[AB_FS_FLUID_SPEED_FIT][i] = fluid[g];
  }
  totals tot = {0};
  double delay_s = fit_eval_delay_s(e);
  for (int k = 0; k < f->n_balls; k++) fill_ball(f, data, e->sim, k, drive_var, delay_s, &tot);
  summarise(f, data, &tot);
  drag_from_measurement(f->fitted, m, e->sim, S[AB_FS_RE_STAR], S[AB_FS_CD_STAR], S[AB_FS_CD_LAW]);
  return AB_OK;
}

void ab_fit_destroy(ab_fit *f) {
  if (!f) return;
  for (int j = 0; j < f->n; j++) free(f->name[j]);
  for (int k = 0; k < AB_MAX_BALLS; k++)
    for (int s = 0; s < AB_N_FIT_SERIES; s++) free(f->series[k][s]);
  free(f->drive_rep);
  free(f->geom_dev);
  ab_design_destroy(f->fitted);
  free(f);
}

static int valid(const ab_fit *f, int i) { return f && i >= 0 && i < f->n; }

int ab_fit_n_params(const ab_fit *f) { return f ? f->n : 0; }
const char *ab_fit_param_name(const ab_fit *f, int i) { return valid(f, i) ? f->name[i] : NULL; }
int ab_fit_param_index(const ab_fit *f, const char *name) {
  for (int i = 0; f && name && i < f->n; i++)
    if (strcmp(f->name[i], name) == 0) return i;
  return -1;
}
double ab_fit_value(const ab_fit *f, int i) { return valid(f, i) ? f->value[i] : NAN; }
double ab_fit_initial_value(const ab_fit *f, int i) { return valid(f, i) ? f->initial[i] : NAN; }
double ab_fit_stderr(const ab_fit *f, int i) { return valid(f, i) ? f->stderr_[i] : NAN; }
double ab_fit_stderr_least_squares(const ab_fit *f, int i) { return valid(f, i) ? f->stderr_ls[i] : NAN; }
double ab_fit_stderr_geometry(const ab_fit *f, int i) { return valid(f, i) ? f->stderr_geom[i] : NAN; }
int ab_fit_at_bound(const ab_fit *f, int i) { return valid(f, i) ? f->at_bound[i] : 0; }
int ab_fit_resolved(const ab_fit *f, int i) { return valid(f, i) && !isinf(ab_fit_stderr(f, i)); }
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
const double *ab_fit_series(const ab_fit *f, int which) { return ab_fit_ball_series(f, 0, which); }
const double *ab_fit_geometry_deviations(const ab_fit *f, int *n_keys) {
  if (n_keys) *n_keys = f ? f->n_geom : 0;
  return f ? f->geom_dev : NULL;
}
const double *ab_fit_drive_replicates(const ab_fit *f, int *n_replicates) {
  if (n_replicates) *n_replicates = f ? f->n_drive_rep : 0;
  return f ? f->drive_rep : NULL;
}
int ab_fit_n_balls(const ab_fit *f) { return f ? f->n_balls : 0; }
int ab_fit_get_ball(const ab_fit *f, int ball, ab_fit_ball *out) {
  if (!f || !out || ball < 0 || ball >= f->n_balls) return AB_ERR_ARG;
  *out = f->ball[ball];
  return AB_OK;
}
const double *ab_fit_ball_series(const ab_fit *f, int ball, int which) {
  if (!f || ball < 0 || ball >= f->n_balls || which < 0 || which >= AB_N_FIT_SERIES) return NULL;
  return f->series[per_ball(which) ? ball : 0][which];
}
