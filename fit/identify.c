/* identify.c -- ab_fit_run: design parameters from a recorded run-up.
 *
 * The cost over a whole run-up is rugged: psi integrates the ball's slip,
 * so a few per cent off in beta_fl shifts psi by turns late in the run, and
 * with friction free too there are several valleys. Over the acceleration
 * phase alone the cost is smooth with one minimum. So the fit runs on a
 * progressive horizon: several starts on the first window (default 8 s),
 * the best continued on windows growing by a factor (default 1.5) up to
 * the whole recording, each stage a bounded Levenberg-Marquardt (Ceres)
 * from the previous stage's optimum. Starts run in parallel (OpenMP), each
 * with its own simulation; the best is chosen by cost and then by index,
 * so the answer does not depend on the thread count.
 */
#include <omp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>

#include "core/ctx.h"
#include "core/design.h"
#include "fit_impl.h"
#include "model/params.h"
#include "solve/smooth.h"

#define FIT_BEAM_MAX 8

struct ab_fit {
  int n;
  char *name[AB_FIT_MAX_PARAMS];
  double initial[AB_FIT_MAX_PARAMS], value[AB_FIT_MAX_PARAMS], stderr_[AB_FIT_MAX_PARAMS];
  double stderr_ls[AB_FIT_MAX_PARAMS]; /* least-squares part only, without the drive's */
  double corr[AB_FIT_MAX_PARAMS * AB_FIT_MAX_PARAMS];
  ab_fit_summary summary;
  ab_design *fitted;
  size_t n_series;
  double *series[AB_N_FIT_SERIES];
};

void ab_fit_options_default(ab_fit_options *o) {
  memset(o, 0, sizeof *o);
  o->n_params = 2;
  o->params[0] = "fluid.beta_fl";
  o->params[1] = "friction.mu";
  o->loss_scale = 3.0;
  o->knot_dt_s = 1.0;
  o->drive_bootstrap = 24;
  o->max_iterations = 40;
  o->beam = 3;
  o->first_horizon_s = 8.0;
  o->horizon_growth = 1.5;
  o->n_starts = 5;
}

static void progress(const ab_fit_options *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void progress(const ab_fit_options *o, const char *fmt, ...) {
  if (!o->progress) return;
  char text[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  o->progress(o->progress_user, text);
}

/* Bounds on p: within the key's physical range, and a factor 50 of the
 * start for positive quantities (a start of 0 uses the range). */
static int is_angle(int key);

static void bounds_of(int key, double start, double *lo, double *hi) {
  const ab_key_info *k = &ab_keys[key];
  *lo = k->lo, *hi = k->hi;
  if (is_angle(key)) {
    /* a turn and a half either way: the starts cover the turn, and a
     * periodic parameter has no reason to wander further */
    *lo = fmax(k->lo, start - 3 * M_PI), *hi = fmin(k->hi, start + 3 * M_PI);
  } else if (start > 0 && k->lo >= 0) {
    *lo = fmax(k->lo, start / 50), *hi = fmin(k->hi, start * 50);
  }
}

/* Halton point s (s >= 1) in [0, 1) for parameter j. */
static double halton(int s, int j) {
  static const int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  double f = 1, h = 0;
  for (int i = s; i > 0; i /= primes[j]) f /= primes[j], h += f * (i % primes[j]);
  return h;
}

/* An angle's cost is periodic: its starts are spread over a turn. */
static int is_angle(int key) {
  const char *name = ab_keys[key].name;
  size_t n = strlen(name);
  return n > 4 && strcmp(name + n - 4, "_rad") == 0;
}

/* Start s (scaled x) of parameter j: the design's value for s = 0, then
 * Halton points spread over a factor 0.5 .. 2 in log space, or over a
 * whole turn for an angle. */
static double start_value(int s, int j, int key, double x0) {
  if (s == 0) return x0;
  double h = halton(s + 1, j); /* from index 2: index 1 is the midpoint, i.e. s = 0 again */
  if (is_angle(key)) return x0 + 2 * M_PI * h;
  return x0 * exp2(2 * h - 1);
}

typedef struct stage_result {
  double x[AB_FIT_MAX_PARAMS];
  fit_outcome outcome;
  int status; /* 0 ran, -1 failed */
  long n_sims;
  double cvodes_time_s;
} stage_result;

static void solve_stage(fit_eval *e, const double *lower, const double *upper, double horizon,
                        const ab_fit_options *o, stage_result *res) {
  res->status = fit_eval_set_horizon(e, horizon) == AB_OK ? 0 : -1;
  if (res->status != 0) {
    snprintf(res->outcome.message, sizeof res->outcome.message, "%s", ab_ctx_errmsg(e->ctx));
    return;
  }
  fit_problem p = {.n_params = e->n_params, .n_residuals = (int)fit_eval_n_residuals(e),
                   .lower = lower, .upper = upper, .residuals = fit_eval_residuals, .user = e,
                   .last_failure = fit_eval_last_failure,
                   .loss = FIT_LOSS_NONE,
                   .max_iterations = o->max_iterations > 0 ? o->max_iterations : 40};
  long sims0 = e->n_sims;
  double cv0 = e->cvodes_time_s;
  res->status = fit_ceres_solve(&p, res->x, &res->outcome);
  res->n_sims = e->n_sims - sims0;
  res->cvodes_time_s = e->cvodes_time_s - cv0;
}

static int fail_stage(ab_ctx *ctx, const stage_result *r, double horizon) {
  return ab_fail(ctx, AB_ERR_FIT, "fit on t <= %.2f s failed: %s", horizon, r->outcome.message);
}

/* C_D* and Re* from the measured speeds (paper's fig. 9): the force that
 * accelerates the ball, over 1/2 rho A v*^2 with v* = R (Omega - omega_b). */
static void drag_from_measurement(ab_ctx *ctx, const ab_design *d, const fit_data *data,
                                  const ab_recording *rec, ab_sim *sim, double *re_star,
                                  double *cd_star, double *cd_law) {
  size_t n = data->n;
  double *omega = malloc(n * sizeof *omega), *omega_b = malloc(n * sizeof *omega_b),
         *alpha_b = malloc(n * sizeof *alpha_b);
  mdl_params p;
  char err[128];
  for (size_t i = 0; i < n; i++) re_star[i] = cd_star[i] = cd_law[i] = NAN;
  if (omega && omega_b && alpha_b && mdl_params_build(d->value, NULL, &p, err, sizeof err) == 0 &&
      sim_smooth_angle(ctx, n, data->t, data->rotor_angle, 0.2, NULL, omega, NULL) == AB_OK &&
      sim_smooth_angle(ctx, n, data->t, ab_recording_ball_angle(rec), 0.2, NULL, omega_b, alpha_b) == AB_OK) {
    const mdl_ball *b = &p.ball[0];
    double m_eff = b->m_b + p.ca * p.rho_fl * b->V + b->i_star;
    for (size_t i = 0; i < n; i++) {
      double v = b->R * (omega[i] - omega_b[i]), force = m_eff * b->R * alpha_b[i];
      if (v <= 0 || force <= 0) continue;
      re_star[i] = v * b->d / p.nu;
      if (re_star[i] < 1) {
        re_star[i] = NAN;
        continue;
      }
      cd_star[i] = force / (0.5 * p.rho_fl * b->area * v * v);
    }
    ab_sim_drag_cd(sim, n, re_star, cd_law);
  }
  free(omega), free(omega_b), free(alpha_b);
}

/* The final model's series at the frames, for reports and diagnosis. */
static int fill_series(ab_ctx *ctx, ab_fit *f, const fit_data *data, const ab_recording *rec,
                       fit_eval *e) {
  size_t n = data->n;
  f->n_series = n;
  for (int s = 0; s < AB_N_FIT_SERIES; s++)
    if (!(f->series[s] = malloc(n * sizeof(double)))) return ab_fail(ctx, AB_ERR_NOMEM, "fit series");
  const double *psi = ab_sim_column(e->sim, AB_COL_PSI), *speed = ab_sim_column(e->sim, AB_COL_BALL_SPEED);
  const double *rotor = ab_sim_column(e->sim, AB_COL_ROTOR_SPEED), *fluid = ab_sim_column(e->sim, AB_COL_FLUID_SPEED);
  double sum_psi = 0, sum_speed = 0;
  long n_psi = 0, n_speed = 0;
  for (size_t i = 0; i < n; i++) {
    size_t g = i + data->offset;
    f->series[AB_FS_T][i] = data->t[i];
    f->series[AB_FS_PSI_MEAS][i] = data->psi[i];
    f->series[AB_FS_PSI_FIT][i] = psi[g];
    f->series[AB_FS_PSI_RESIDUAL][i] = data->psi[i] - psi[g];
    f->series[AB_FS_BALL_SPEED_MEAS][i] = data->ball_speed[i];
    f->series[AB_FS_BALL_SPEED_FIT][i] = speed[g];
    f->series[AB_FS_ROTOR_SPEED_MEAS][i] = data->rotor_speed[i];
    f->series[AB_FS_ROTOR_SPEED_FIT][i] = rotor[g];
    f->series[AB_FS_FLUID_SPEED_FIT][i] = fluid[g];
    double rp = data->psi[i] - psi[g], rs = data->ball_speed[i] - speed[g];
    if (isfinite(rp)) sum_psi += rp * rp, n_psi++;
    if (isfinite(rs)) sum_speed += rs * rs, n_speed++;
  }
  f->summary.rms_angle_rad = n_psi ? sqrt(sum_psi / n_psi) : NAN;
  f->summary.rms_speed_rad_s = n_speed ? sqrt(sum_speed / n_speed) : NAN;
  drag_from_measurement(ctx, f->fitted, data, rec, e->sim, f->series[AB_FS_RE_STAR],
                        f->series[AB_FS_CD_STAR], f->series[AB_FS_CD_LAW]);
  return AB_OK;
}

static int check_params(ab_ctx *ctx, const ab_design *d, const ab_fit_options *o, int *key,
                        double *start) {
  if (o->n_params < 1 || o->n_params > AB_FIT_MAX_PARAMS)
    return ab_fail(ctx, AB_ERR_ARG, "fit: 1 to %d parameters, not %d", AB_FIT_MAX_PARAMS, o->n_params);
  for (int j = 0; j < o->n_params; j++) {
    key[j] = des_key_id(o->params[j]);
    if (key[j] < 0) return ab_fail(ctx, AB_ERR_SCHEMA, "fit parameter '%s' is not a design key", o->params[j]);
    if (ab_keys[key[j]].type != AB_T_NUM)
      return ab_fail(ctx, AB_ERR_SCHEMA, "fit parameter '%s' is not a real-valued key", o->params[j]);
    start[j] = d->value[key[j]];
    if (!isfinite(start[j]))
      return ab_fail(ctx, AB_ERR_SCHEMA, "fit parameter '%s' has no start value in the design", o->params[j]);
    for (int i = 0; i < j; i++)
      if (key[i] == key[j]) return ab_fail(ctx, AB_ERR_ARG, "fit parameter '%s' named twice", o->params[j]);
  }
  return AB_OK;
}

/* The recording's fluid, when its metadata states one, overrides the design
 * file's (the recording knows what was in the rig); a --set still wins. */
static int apply_metadata(ab_ctx *ctx, ab_design *d, const ab_recording *rec) {
  static const char *const meta[][2] = {{"fluid_density_kg_m3", "fluid.density_kg_m3"},
                                        {"fluid_viscosity_mm2_s", "fluid.viscosity_mm2_s"}};
  for (int i = 0; i < 2; i++) {
    const char *v = ab_recording_meta(rec, meta[i][0]);
    int key = des_key_id(meta[i][1]);
    if (d->line[key] == -1) continue; /* a --set on the command line wins */
    if (v && ab_design_set(ctx, d, meta[i][1], v) != AB_OK) return ctx->errcode;
  }
  return ab_design_validate(ctx, d);
}

int ab_fit_run(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, const ab_fit_options *o,
               ab_fit **out) {
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  *out = NULL;
  ab_fit *f = calloc(1, sizeof *f);
  if (!f) return ab_fail(ctx, AB_ERR_NOMEM, "fit");
  int key[AB_FIT_MAX_PARAMS];
  double start[AB_FIT_MAX_PARAMS], scale[AB_FIT_MAX_PARAMS], lower[AB_FIT_MAX_PARAMS], upper[AB_FIT_MAX_PARAMS];
  fit_data data;
  memset(&data, 0, sizeof data);
  fit_eval *evals = NULL;
  int n_starts = o->n_starts > 0 ? o->n_starts : 1, np = o->n_params;
  int status = ab_design_copy(ctx, d, &f->fitted);
  if (status == AB_OK) status = apply_metadata(ctx, f->fitted, rec);
  if (status == AB_OK) status = check_params(ctx, f->fitted, o, key, start);
  if (status == AB_OK) {
    if (o->use_speed && !ab_recording_column(rec, "ball_speed_rad_s"))
      status = ab_fail(ctx, AB_ERR_ARG, "residuals on ball speed need a ball_speed_rad_s column");
  }
  if (status == AB_OK)
    status = fit_data_build(ctx, rec, NULL, f->fitted->value[AB_KEY_BALL_START_PSI], o->use_speed,
                            o->knot_dt_s, &data);
  if (status != AB_OK) goto done;
  data.loss = o->loss;
  data.loss_scale = o->loss_scale > 0 ? o->loss_scale : 3.0;
  f->n = np;
  for (int j = 0; j < np; j++) {
    f->name[j] = strdup(o->params[j]);
    f->initial[j] = start[j];
    scale[j] = start[j] != 0 ? fabs(start[j]) : 1.0;
    double lo, hi;
    bounds_of(key[j], start[j], &lo, &hi);
    lower[j] = lo / scale[j], upper[j] = hi / scale[j];
  }

  int n_threads = o->n_threads > 0 ? o->n_threads : omp_get_max_threads();
  if (n_threads > n_starts) n_threads = n_starts;
  evals = calloc((size_t)n_threads, sizeof *evals);
  if (!evals) {
    status = ab_fail(ctx, AB_ERR_NOMEM, "fit evaluators");
    goto done;
  }
  for (int k = 0; k < n_threads && status == AB_OK; k++) {
    status = fit_eval_init(&evals[k], f->fitted, &data, o->knot_dt_s, np, (const char *const *)f->name, scale);
    if (status != AB_OK) ab_fail(ctx, status, "%s", evals[k].ctx ? ab_ctx_errmsg(evals[k].ctx) : "fit evaluator");
  }
  if (status != AB_OK) goto done;

  double t_end = data.t[data.n - 1];
  double horizon = fmin(o->first_horizon_s > 0 ? o->first_horizon_s : t_end, t_end);
  stage_result *starts = calloc((size_t)n_starts, sizeof *starts);
  if (!starts) {
    status = ab_fail(ctx, AB_ERR_NOMEM, "fit starts");
    goto done;
  }
  progress(o, "stage 1: %d starts on t <= %.1f s", n_starts, horizon);
#pragma omp parallel for num_threads(n_threads) schedule(dynamic, 1)
  for (int s = 0; s < n_starts; s++) {
    fit_eval *e = &evals[omp_get_thread_num()];
    for (int j = 0; j < np; j++)
      starts[s].x[j] = fmin(fmax(start_value(s, j, key[j], start[j] / scale[j]), lower[j]), upper[j]);
    solve_stage(e, lower, upper, horizon, o, &starts[s]);
  }
  /* Keep a beam of the best distinct stage-1 optima: a parameter the first
   * window hardly sees (friction) can sit in any of several valleys of the
   * later ones, so each is carried through every stage and the best wins. */
  for (int s = 0; s < n_starts; s++) {
    f->summary.n_simulations += starts[s].n_sims;
    f->summary.cvodes_time_s += starts[s].cvodes_time_s;
    f->summary.iterations += starts[s].outcome.iterations;
  }
  int beam_width = o->beam > 0 ? o->beam : 3, n_beam = 0;
  stage_result beam[FIT_BEAM_MAX];
  int taken[64] = {0};
  while (n_beam < beam_width && n_beam < FIT_BEAM_MAX) {
    int best = -1;
    for (int s = 0; s < n_starts && s < 64; s++) {
      if (taken[s] || starts[s].status != 0) continue;
      int duplicate = 0;
      for (int k = 0; k < n_beam; k++) {
        double dist = 0;
        for (int j = 0; j < np; j++) dist = fmax(dist, fabs(starts[s].x[j] - beam[k].x[j]) / fmax(fabs(beam[k].x[j]), 1e-3));
        duplicate |= dist < 1e-3;
      }
      if (duplicate) {
        taken[s] = 1;
        continue;
      }
      if (best < 0 || starts[s].outcome.cost_final < starts[best].outcome.cost_final) best = s;
    }
    if (best < 0) break;
    taken[best] = 1;
    beam[n_beam++] = starts[best];
  }
  if (n_beam == 0) {
    status = fail_stage(ctx, &starts[0], horizon);
    free(starts);
    goto done;
  }
  free(starts);
  if (o->abandon_cost > 0 && beam[0].outcome.cost_final > o->abandon_cost) {
    status = ab_fail(ctx, AB_ERR_FIT, "abandoned: cost %.4g on t <= %.1f s, worse than %.4g",
                     beam[0].outcome.cost_final, horizon, o->abandon_cost);
    goto done;
  }
  /* the stage-1 counts are in the summary already: the beam counts on */
  for (int k = 0; k < n_beam; k++) beam[k].n_sims = 0, beam[k].cvodes_time_s = 0, beam[k].outcome.iterations = 0;
  f->summary.n_stages = 1;
  double stage_horizon = horizon;
#pragma omp parallel for num_threads(n_threads < n_beam ? n_threads : n_beam) schedule(dynamic, 1)
  for (int k = 0; k < n_beam; k++) {
    fit_eval *e = &evals[omp_get_thread_num()];
    double h = stage_horizon;
    while (beam[k].status == 0 && h < t_end - 1e-9) {
      h = fmin(h * (o->horizon_growth > 1 ? o->horizon_growth : 1.5), t_end);
      if (t_end - h < 1.0) h = t_end; /* no sliver of a last stage */
      stage_result next = beam[k];
      next.n_sims = 0, next.cvodes_time_s = 0;
      solve_stage(e, lower, upper, h, o, &next);
      next.n_sims += beam[k].n_sims, next.cvodes_time_s += beam[k].cvodes_time_s;
      next.outcome.iterations += beam[k].outcome.iterations;
      beam[k] = next;
      if (k == 0) {
#pragma omp atomic
        f->summary.n_stages++;
      }
    }
  }
  int chosen = -1;
  for (int k = 0; k < n_beam; k++) {
    f->summary.n_simulations += beam[k].n_sims;
    f->summary.cvodes_time_s += beam[k].cvodes_time_s;
    f->summary.iterations += beam[k].outcome.iterations;
    if (beam[k].status == 0 && (chosen < 0 || beam[k].outcome.cost_final < beam[chosen].outcome.cost_final))
      chosen = k;
  }
  if (chosen < 0) {
    status = fail_stage(ctx, &beam[0], t_end);
    goto done;
  }
  stage_result current = beam[chosen];
  progress(o, "best of %d continued starts: cost %.4g", n_beam, current.outcome.cost_final);
  /* the chosen fit's evaluator must be on the whole recording for what follows */
  if (fit_eval_set_horizon(&evals[0], t_end) != AB_OK) {
    status = ab_fail(ctx, AB_ERR_FIT, "%s", ab_ctx_errmsg(evals[0].ctx));
    goto done;
  }
  f->summary.cost_final = current.outcome.cost_final;
  f->summary.converged = current.outcome.converged;
  if (!current.outcome.covariance_ok) {
    status = ab_fail(ctx, AB_ERR_FIT, "fit converged but its covariance is singular: "
                     "the parameters are not identifiable from this recording");
    goto done;
  }
  double cov[AB_FIT_MAX_PARAMS * AB_FIT_MAX_PARAMS], cov_drive[AB_FIT_MAX_PARAMS * AB_FIT_MAX_PARAMS];
  memcpy(cov, current.outcome.covariance, (size_t)(np * np) * sizeof *cov);
  progress(o, "drive bootstrap: %d replicates", o->drive_bootstrap);
  fit_drive_setup setup = {.n_params = np, .names = (const char *const *)f->name, .scale = scale,
                           .x = current.x, .cov_x = cov,
                           .start_psi = f->fitted->value[AB_KEY_BALL_START_PSI],
                           .knot_dt = o->knot_dt_s, .n_boot = o->drive_bootstrap, .n_threads = n_threads};
  status = fit_drive_covariance(ctx, f->fitted, rec, &data, &evals[0], &setup, cov_drive);
  if (status != AB_OK) goto done;
  for (int k = 0; k < np * np; k++) cov[k] += cov_drive[k];
  for (int j = 0; j < np; j++) {
    f->value[j] = current.x[j] * scale[j];
    f->stderr_[j] = sqrt(cov[j * np + j]) * scale[j];
    f->stderr_ls[j] = sqrt(current.outcome.covariance[j * np + j]) * scale[j];
  }
  for (int i = 0; i < np; i++)
    for (int j = 0; j < np; j++) {
      double den = sqrt(cov[i * np + i] * cov[j * np + j]);
      f->corr[i * AB_FIT_MAX_PARAMS + j] = den > 0 ? cov[i * np + j] / den : NAN;
    }

  /* cost at the start values over the whole recording, then the fitted run */
  {
    fit_eval *e = &evals[0];
    size_t nr = fit_eval_n_residuals(e);
    double *r = malloc(nr * sizeof *r), x1[AB_FIT_MAX_PARAMS];
    for (int j = 0; j < np; j++) x1[j] = start[j] / scale[j];
    if (!r) {
      status = ab_fail(ctx, AB_ERR_NOMEM, "residuals");
      goto done;
    }
    double cost0 = NAN;
    if (fit_eval_residuals(e, x1, r, NULL) == 0) {
      cost0 = 0;
      for (size_t i = 0; i < nr; i++) cost0 += 0.5 * r[i] * r[i];
    }
    f->summary.cost_initial = cost0;
    int bad = fit_eval_residuals(e, current.x, r, NULL);
    free(r);
    if (bad) {
      status = ab_fail(ctx, AB_ERR_FIT, "the fitted parameters do not simulate: %s", ab_ctx_errmsg(e->ctx));
      goto done;
    }
    for (int j = 0; j < np; j++) ab_design_set_number(ctx, f->fitted, f->name[j], f->value[j]);
    status = fill_series(ctx, f, &data, rec, e);
  }
  f->summary.sigma_psi_rad = data.sigma_psi;
  f->summary.sigma_speed_rad_s = data.sigma_speed;
  f->summary.n_frames = data.n_valid;
done:
  for (int k = 0; evals && k < n_threads; k++) fit_eval_free(&evals[k]);
  free(evals);
  fit_data_free(&data);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  f->summary.wall_time_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  if (status != AB_OK) {
    ab_fit_destroy(f);
    return status;
  }
  *out = f;
  return AB_OK;
}

void ab_fit_destroy(ab_fit *f) {
  if (!f) return;
  for (int j = 0; j < f->n; j++) free(f->name[j]);
  for (int s = 0; s < AB_N_FIT_SERIES; s++) free(f->series[s]);
  ab_design_destroy(f->fitted);
  free(f);
}

int ab_fit_n_params(const ab_fit *f) { return f ? f->n : 0; }
const char *ab_fit_param_name(const ab_fit *f, int i) { return f && i >= 0 && i < f->n ? f->name[i] : NULL; }
double ab_fit_value(const ab_fit *f, int i) { return f && i >= 0 && i < f->n ? f->value[i] : NAN; }
double ab_fit_initial_value(const ab_fit *f, int i) { return f && i >= 0 && i < f->n ? f->initial[i] : NAN; }
double ab_fit_stderr(const ab_fit *f, int i) { return f && i >= 0 && i < f->n ? f->stderr_[i] : NAN; }
double ab_fit_stderr_least_squares(const ab_fit *f, int i) {
  return f && i >= 0 && i < f->n ? f->stderr_ls[i] : NAN;
}
double ab_fit_correlation(const ab_fit *f, int i, int j) {
  if (!f || i < 0 || j < 0 || i >= f->n || j >= f->n) return NAN;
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

int ab_fit_cost(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, double horizon_s,
                double knot_dt_s, double *cost) {
  fit_data data;
  fit_eval e;
  memset(&e, 0, sizeof e);
  *cost = NAN;
  int status = fit_data_build(ctx, rec, NULL, d->value[AB_KEY_BALL_START_PSI], 0, knot_dt_s > 0 ? knot_dt_s : 1.0, &data);
  if (status != AB_OK) return status;
  status = fit_eval_init(&e, d, &data, knot_dt_s > 0 ? knot_dt_s : 1.0, 0, NULL, NULL);
  if (status == AB_OK) status = fit_eval_set_horizon(&e, horizon_s);
  size_t nr = status == AB_OK ? fit_eval_n_residuals(&e) : 0;
  double *r = nr ? malloc(nr * sizeof *r) : NULL;
  if (status == AB_OK && !r) status = ab_fail(ctx, AB_ERR_NOMEM, "residuals");
  if (status == AB_OK && fit_eval_residuals(&e, NULL, r, NULL) != 0)
    status = ab_fail(ctx, AB_ERR_SOLVER, "%s", ab_ctx_errmsg(e.ctx));
  if (status == AB_OK) {
    *cost = 0;
    for (size_t i = 0; i < nr; i++) *cost += 0.5 * r[i] * r[i];
  }
  free(r);
  fit_eval_free(&e);
  fit_data_free(&data);
  return status;
}
