/* residuals.c -- weighted residuals of a recording against the model.
 *
 * r_ik = (psi_model,k(t_i) - psi_measured,k(t_i)) / sigma_psi,k for every
 * ball k fitted, on the unwrapped relative angle: the ball slips back many
 * turns during a run-up, and a residual wrapped to (-pi, pi] would saturate
 * and hide the minimum. Divided by each ball's own noise estimated from the
 * data, 2 x cost is a chi-square and the covariance comes out in physical
 * units. Optionally each ball's speed adds a residual. The Jacobian is
 * CVODES's forward sensitivity of that ball, scaled to the fit's variables
 * x_j = p_j / scale_j. Rows: fit_row (fit_impl.h).
 */
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/clock.h"
#include "core/ctx.h"
#include "ceres_adapter.h"
#include "fit_impl.h"

#define FIT_STALL_TURNS 0.1 /* ab_sim_set_stall_limit: see integrate.c */
#define FIT_DELAY_KEY "rotor.mark_delay_ms" /* fit_recorded_psi's delay */

int fit_eval_init(fit_eval *e, const ab_design *d, const fit_data *data, int n_params, const char *const *names, const double *scale) {
  memset(e, 0, sizeof *e);
  e->data = data;
  e->n_params = n_params;
  e->names = names;
  e->scale = scale;
  e->ctx = ab_ctx_create();
  if (!e->ctx) return AB_ERR_NOMEM;
  /* the sim keeps its own copy of the numbers (and table, profile): the
   * evaluations set them with ab_sim_set_value, the design stays untouched */
  int status = ab_sim_create(e->ctx, d, &e->sim);
  /* a Jacobian needs a few per cent, not the state's accuracy: half the cost */
  if (status == AB_OK) status = ab_sim_set_sensitivity_error_control(e->sim, 0);
  /* angles and speeds only: no model evaluation per frame */
  if (status == AB_OK) status = ab_sim_set_force_columns(e->sim, 0);
  /* a trial point that stalls is refused at once, not after
   * solver.max_steps: integrate.c, ab_sim_set_stall_limit */
  if (status == AB_OK) status = ab_sim_set_stall_limit(e->sim, FIT_STALL_TURNS);
  if (status == AB_OK)
    status = ab_sim_use_drive(e->sim, data->drive);
  e->delay_param = -1;
  for (int j = 0; j < n_params; j++)
    if (strcmp(names[j], FIT_DELAY_KEY) == 0) e->delay_param = j;
  if (status == AB_OK && !(e->sens_row = malloc((size_t)(n_params > 0 ? n_params : 1) * sizeof *e->sens_row)))
    status = AB_ERR_NOMEM;
  return status;
}

double fit_eval_delay_s(fit_eval *e) {
  double delay_ms = 0;
  return ab_sim_get_value(e->sim, FIT_DELAY_KEY, -1, &delay_ms) == AB_OK ? 1e-3 * delay_ms : 0.0;
}

/* Ball k's psi sensitivities at output g as the recording sees them
 * (fit_recorded_psi): those of psi, the delay times those of the ball's
 * speed and, for the delay itself, the ball's speed (per ms). Returns
 * sens_psi's own row where no delay acts, else row. */
static const double *recorded_sens(const fit_eval *e, const double *sens_psi, const double *sens_speed,
                                   const double *speed, size_t g, double delay_s, double *row) {
  size_t np = (size_t)e->n_params;
  if (delay_s == 0 && e->delay_param < 0) return sens_psi + g * np;
  for (size_t j = 0; j < np; j++) row[j] = sens_psi[g * np + j] + delay_s * sens_speed[g * np + j];
  if (e->delay_param >= 0) row[e->delay_param] += 1e-3 * speed[g];
  return row;
}

void fit_eval_free(fit_eval *e) {
  for (int k = 0; k < 2; k++) free(e->last[k].x), free(e->last[k].r), free(e->last[k].jac);
  free(e->sens_row);
  ab_sim_destroy(e->sim);
  ab_ctx_destroy(e->ctx);
  memset(e, 0, sizeof *e);
}

int fit_eval_set_horizon(fit_eval *e, double horizon) {
  size_t k = 0;
  while (k < e->data->n && e->data->t[k] <= horizon + 1e-9) k++;
  if (k < 2) return ab_fail(e->ctx, AB_ERR_ARG, "horizon %g s holds fewer than 2 frames", horizon);
  e->n_frames = k;
  return ab_sim_set_output_times(e->sim, k + e->data->offset, e->data->grid);
}

size_t fit_eval_n_residuals(const fit_eval *e) {
  return e->n_frames * (size_t)fit_per_frame(e->data);
}

/* A robust loss rho(z), z = r^2, applied per frame by rewriting the
 * residual as sign(r) sqrt(rho(r^2)) (so 1/2 sum of squares is Ceres's
 * robust cost), with its derivative d r~ / d r. Ceres's own loss functions
 * act per residual block, and here the whole recording is one block. */
static double robust(int loss, double scale, double r, double *slope) {
  double z = r * r, s2 = scale * scale, rho, drho;
  switch (loss) {
  case FIT_LOSS_HUBER:
    if (z <= s2) rho = z, drho = 1;
    else rho = 2 * scale * sqrt(z) - s2, drho = scale / sqrt(z);
    break;
  case FIT_LOSS_CAUCHY:
    rho = s2 * log1p(z / s2), drho = 1 / (1 + z / s2);
    break;
  default:
    *slope = 1;
    return r;
  }
  double out = copysign(sqrt(rho), r);
  *slope = out != 0 ? drho * r / out : 1;
  return out;
}

/* Residual and Jacobian row of one measured quantity. */
static void fill(const fit_eval *e, double model, double measured, double sigma,
                 const double *sens_row, double *r, double *jac_row) {
  int np = e->n_params;
  if (!isfinite(measured)) {
    /* A missing frame keeps its slot (Ceres fixes the residual count) but
     * contributes nothing. */
    *r = 0;
    if (jac_row) memset(jac_row, 0, (size_t)np * sizeof(double));
    return;
  }
  double slope;
  *r = robust(e->data->loss, e->data->loss_scale, (model - measured) / sigma, &slope);
  if (jac_row)
    for (int j = 0; j < np; j++) jac_row[j] = slope * sens_row[j] * e->scale[j] / sigma;
}

const char *fit_eval_last_failure(void *user) {
  const fit_eval *e = user;
  return ab_ctx_errcode(e->ctx) != AB_OK ? ab_ctx_errmsg(e->ctx) : NULL;
}

/* The kept run that answers this call: the same point, horizon and kind
 * of run, or NULL. */
static struct fit_eval_run *kept(fit_eval *e, const double *x, const double *jacobian) {
  struct fit_eval_run *run = &e->last[jacobian != NULL];
  if (!x || !run->have || run->frames != e->n_frames) return NULL;
  return memcmp(run->x, x, (size_t)e->n_params * sizeof *x) == 0 ? run : NULL;
}

/* Room for a run of n_res rows; the Jacobian's only in the slot that
 * keeps one (a 50 000-frame recording's is 0.8 MB a parameter). */
static int reserve(struct fit_eval_run *run, size_t n_res, size_t np, int with_jac) {
  if (!run->x && !(run->x = malloc((np > 0 ? np : 1) * sizeof *run->x))) return -1;
  if (n_res <= run->cap) return 0;
  double *r = realloc(run->r, n_res * sizeof *r);
  if (!r) return -1;
  run->r = r;
  if (with_jac) {
    double *jac = realloc(run->jac, n_res * (np > 0 ? np : 1) * sizeof *jac);
    if (!jac) return -1;
    run->jac = jac;
  }
  run->cap = n_res;
  return 0;
}

void fit_eval_forget(fit_eval *e) { e->last[0].have = e->last[1].have = 0; }

/* Simulate at x (NULL: at the sim's values as they stand) and fill r and,
 * if jacobian != NULL, the Jacobian. Returns 0, or 1 if x does not simulate.
 *
 * Tried and not kept: a trial point's step budget of 6 times the steps
 * per second of the evaluator's first run (at least 20 000). On a
 * shear-thinning drag through the test hook the screening of five
 * correction families had made 23 runs to the design's 100 000 steps
 * (18 times the reference rig's 5 487) and took 269 s, with the budget
 * 72 s; but the anisotropic support then ended partly explained, its
 * rotor_side fit on the base model no longer reaching the floor. The
 * correction's coefficient bounds (keys.def) keep the worst points out. */
static int simulate(fit_eval *e, const double *x, double *r, double *jacobian) {
  const fit_data *data = e->data;
  ab_ctx_clear(e->ctx); /* fit_eval_last_failure tells only this call's failure */
  /* one key checked each, the design validated once (fit_eval_init) */
  for (int j = 0; x && j < e->n_params; j++)
    if (ab_sim_set_value(e->sim, e->names[j], -1, x[j] * e->scale[j]) != AB_OK) return 1;
  if (ab_sim_set_sensitivity(e->sim, jacobian ? e->n_params : 0, e->names) != AB_OK) return 1;
  /* timed here, not from the run's metrics, so that the runs that fail
   * count too: on the anisotropic support's diagnosis 67 runs to
   * solver.max_steps had taken 117 s that the summaries did not show */
  double t0_s = ab_clock_s();
  int status = ab_sim_run(e->sim);
  e->cvodes_time_s += ab_clock_s() - t0_s;
  e->n_sims++;
  if (status != AB_OK) return 1; /* infeasible step: Ceres shrinks it */

  size_t np = (size_t)e->n_params;
  double delay_s = fit_eval_delay_s(e);
  for (int k = 0; k < data->n_balls; k++) {
    const double *psi = ab_sim_ball_psi(e->sim, k), *speed = ab_sim_ball_speed(e->sim, k);
    const double *sens_psi = ab_sim_sens_psi_of(e->sim, k), *sens_speed = ab_sim_sens_ball_speed_of(e->sim, k);
    const double *psi_meas = data->psi + (size_t)k * data->n, *speed_meas = data->ball_speed + (size_t)k * data->n;
    for (size_t i = 0; i < e->n_frames; i++) {
      size_t g = i + data->offset, row = fit_row(data, i, k, 0);
      fill(e, fit_recorded_psi(psi[g], speed[g], delay_s), psi_meas[i], data->sigma_psi[k],
           jacobian ? recorded_sens(e, sens_psi, sens_speed, speed, g, delay_s, e->sens_row) : NULL, &r[row],
           jacobian ? jacobian + row * np : NULL);
      if (data->use_speed)
        fill(e, speed[g], speed_meas[i], data->sigma_speed[k], jacobian ? sens_speed + g * np : NULL,
             &r[row + 1], jacobian ? jacobian + (row + 1) * np : NULL);
    }
  }
  return 0;
}

/* A fit asks for the same run again: the covariance (its Jacobian) and then the
 * drive bootstrap want the Jacobian at the optimum the last iteration
 * evaluated, and Ceres ends each solve with the cost of a point it has
 * just evaluated. So the last run of each kind is kept and handed out
 * again for the same point and horizon: in bench_fit 38 of 151
 * simulations were such repeats, and the values are the same to the bit. A cost is
 * never answered from a run with sensitivities: those take other steps,
 * and on the two-ball spindle their psi differed from a plain run's by up
 * to 0.47 sigma; answered so, the fits' optima moved (test_fit_balls). */
int fit_eval_residuals(void *user, const double *x, double *r, double *jacobian) {
  fit_eval *e = user;
  size_t n_res = fit_eval_n_residuals(e), np = (size_t)e->n_params;
  struct fit_eval_run *run = kept(e, x, jacobian);
  if (run) {
    e->n_reused++;
    memcpy(r, run->r, n_res * sizeof *r);
    if (jacobian) memcpy(jacobian, run->jac, n_res * np * sizeof *jacobian);
    return 0;
  }
  run = &e->last[jacobian != NULL];
  run->have = 0;
  if (!x || reserve(run, n_res, np, jacobian != NULL) != 0) {
    fit_eval_forget(e); /* the sim's values moved under the kept runs */
    return simulate(e, x, r, jacobian);
  }
  if (simulate(e, x, run->r, jacobian ? run->jac : NULL) != 0) return 1;
  run->have = 1, run->frames = e->n_frames;
  memcpy(run->x, x, np * sizeof *x);
  memcpy(r, run->r, n_res * sizeof *r);
  if (jacobian) memcpy(jacobian, run->jac, n_res * np * sizeof *jacobian);
  return 0;
}
