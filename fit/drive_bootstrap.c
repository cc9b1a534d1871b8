/* drive_bootstrap.c -- the part of the parameters' uncertainty that comes
 * from the drive.
 *
 * The simulation follows the recorded rotor angle, smoothed; the camera's
 * noise on that angle therefore reaches the model, and the ball's response
 * to it is correlated over seconds, which the least-squares covariance
 * (white noise on psi only) does not see. On the reference rig it is the
 * larger part: measured over 8 noise seeds, beta_fl spread five times its
 * least-squares standard error. So the rotor angles are perturbed again by
 * their own estimated noise, B times; for each replicate one simulation at
 * the fitted values gives the residual change, and one Gauss-Newton step
 * dx_b = -(J^T J)^-1 J^T (r_b - r_0) the parameter change it would cause.
 * Their second moment is the drive's covariance, added to the fit's.
 */
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "fit_impl.h"

/* r(x) on replicate b of the prepared measurement. */
static int replicate_residuals(const ab_design *d, const fit_data *base, const fit_drive_setup *s,
                               int b, double *r) {
  fit_data data;
  fit_eval e;
  memset(&e, 0, sizeof e);
  ab_ctx *ctx = ab_ctx_create();
  if (!ctx) return AB_ERR_NOMEM;
  int status = fit_data_view(ctx, base->m, b, base->n_balls, s->start_psi, &data);
  if (status == AB_OK) {
    /* weights and options of the original: only the drive changes */
    data.use_speed = base->use_speed;
    data.loss = base->loss;
    data.loss_scale = base->loss_scale;
    status = fit_eval_init(&e, d, &data, s->n_params, s->names, s->scale);
  }
  if (status == AB_OK) status = fit_eval_set_horizon(&e, s->t_end_s);
  if (status == AB_OK && fit_eval_residuals(&e, s->x, r, NULL) != 0) status = AB_ERR_FIT;
  fit_eval_free(&e);
  fit_data_free(&data);
  ab_ctx_destroy(ctx);
  return status;
}

void fit_gauss_newton_step(int np, size_t nr, const double *J, const double *r, const double *r0,
                           const double *cov_x, double *dx) {
  double g[FIT_MAX_PARAMS] = {0};
  for (size_t i = 0; i < nr; i++)
    for (int j = 0; j < np; j++) g[j] += J[i * (size_t)np + j] * (r0 ? r[i] - r0[i] : r[i]);
  for (int i = 0; i < np; i++) {
    dx[i] = 0;
    for (int j = 0; j < np; j++) dx[i] -= cov_x[i * np + j] * g[j];
  }
}

/* One Gauss-Newton step per replicate; their second moment. Each
 * replicate's residual is then moved by its step, rb += J dx: what is left
 * is the change a fit at its optimum cannot absorb, which is the floor a
 * fitted model is judged against (the parameters take up part of the
 * drive's bend: with beta_fl and mu fitted, the true model left RMS psi
 * at 1.0-1.07 times sigma_psi on the reference rig, where the unabsorbed
 * change predicted 1.2-1.3). */
static int accumulate(const fit_drive_setup *s, size_t nr, const double *J, const double *r0,
                      double *rb, const int *failed, double *cov_drive) {
  int np = s->n_params, used = 0;
  for (int b = 0; b < s->n_boot; b++) {
    if (failed[b]) continue;
    double dx[FIT_MAX_PARAMS];
    double *r = rb + (size_t)b * nr;
    fit_gauss_newton_step(np, nr, J, r, r0, s->cov_x, dx);
    for (int i = 0; i < np; i++)
      for (int j = 0; j < np; j++) cov_drive[i * np + j] += dx[i] * dx[j];
    for (size_t i = 0; i < nr; i++)
      for (int j = 0; j < np; j++) r[i] += J[i * (size_t)np + j] * dx[j];
    used++;
  }
  for (int k = 0; used > 0 && k < np * np; k++) cov_drive[k] /= used;
  return used;
}

/* A replicate whose psi changes by more than FIT_FLIP_CHI2 sigma^2 per
 * residual on average, after the Gauss-Newton step, did not answer the
 * drive's noise with a small change: the model flipped (a ball held by
 * static friction near its threshold sticks or slips for seconds longer).
 * True models move 0.13 sigma^2 (the reference rig's largest replicate) to
 * 4.2 (high friction, mu = 4e-4, at 0.004 rad): a continuum that belongs
 * in the floor. A static-friction model of eccentricity + rolling friction
 * moved 1770-1800 in all 24, its floor was 0.31 rad RMS (60 times the
 * noise), and it was called at its floor. Such a replicate says the model
 * is fragile, not that the data may lie far from it: it is left out of the
 * floor and kept in the covariance. */

static int flipped(const fit_data *base, size_t nr, const double *r0, const double *r) {
  double sum = 0;
  long rows = 0;
  for (int k = 0; k < base->n_balls; k++)
    for (size_t i = 0; i < base->n && fit_row(base, i, k, 0) < nr; i++) { /* nr: the fit's span */
      size_t row = fit_row(base, i, k, 0);
      double dr = r[row] - r0[row];
      if (isfinite(dr)) sum += dr * dr, rows++;
    }
  return rows > 0 && sum > FIT_FLIP_CHI2 * (double)rows;
}

/* Mean square residual change per ball and frame (psi rows only), in that
 * ball's sigma^2; and, into rep ((n_used x n_balls) x n, if not NULL), each
 * replicate's signed change of each ball's residual. Replicates marked in
 * failed (failed or flipped) are left out. */
static void drive_floor(const fit_data *base, size_t nr, const double *r0, const double *rb,
                        const int *failed, int n_boot, double *drive_var, double *rep) {
  for (int k = 0; k < base->n_balls; k++)
    for (size_t i = 0; i < base->n; i++) {
      size_t row = fit_row(base, i, k, 0);
      double sum = 0;
      int used = 0;
      for (int b = 0; b < n_boot && row < nr; b++) { /* past the fit's span (end_s): no share */
        if (failed[b]) continue;
        double dr = rb[(size_t)b * nr + row] - r0[row];
        if (!isfinite(dr)) dr = 0;
        if (rep) rep[((size_t)used * base->n_balls + k) * base->n + i] = dr;
        sum += dr * dr, used++;
      }
      if (drive_var) drive_var[(size_t)k * base->n + i] = used ? sum / used : 0;
    }
}

int fit_drive_covariance(ab_ctx *ctx, const ab_design *d, const fit_data *base, fit_eval *e0,
                         const fit_drive_setup *s, double *cov_drive, double *drive_var, double **drive_rep,
                         int *n_rep, int *n_flipped) {
  int np = s->n_params, n_boot = s->n_boot < base->m->n_boot ? s->n_boot : base->m->n_boot;
  memset(cov_drive, 0, (size_t)(np * np) * sizeof *cov_drive);
  if (drive_var) memset(drive_var, 0, base->n * (size_t)base->n_balls * sizeof *drive_var);
  if (drive_rep) *drive_rep = NULL, *n_rep = 0;
  if (n_flipped) *n_flipped = 0;
  if (n_boot < 2) return AB_OK;
  if (fit_eval_set_horizon(e0, s->t_end_s) != AB_OK)
    return ab_fail(ctx, AB_ERR_FIT, "drive bootstrap: %s", ab_ctx_errmsg(e0->ctx));
  size_t nr = fit_eval_n_residuals(e0);
  double *r0 = malloc(nr * sizeof *r0), *J = malloc(nr * (size_t)np * sizeof *J);
  double *rb = malloc((size_t)n_boot * nr * sizeof *rb);
  int *failed = calloc((size_t)n_boot, sizeof *failed);
  if (!r0 || !J || !rb || !failed) {
    free(r0), free(J), free(rb), free(failed);
    return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: drive bootstrap of %d x %zu residuals", n_boot, nr);
  }
  int status = AB_OK;
  if (fit_eval_residuals(e0, s->x, r0, J) != 0)
    status = ab_fail(ctx, AB_ERR_FIT, "drive bootstrap: fitted values do not simulate: %s", ab_ctx_errmsg(e0->ctx));
  fit_drive_setup sb = *s;
  sb.n_boot = n_boot;
#pragma omp parallel for num_threads(s->n_threads) schedule(dynamic, 1)
  for (int b = 0; b < n_boot; b++)
    failed[b] = status != AB_OK || replicate_residuals(d, base, s, b, rb + (size_t)b * nr) != AB_OK;
  int used = status == AB_OK ? accumulate(&sb, nr, J, r0, rb, failed, cov_drive) : 0;
  if (status == AB_OK && used < 2) status = ab_fail(ctx, AB_ERR_FIT, "drive bootstrap: no replicate simulated");
  int flips = 0;
  for (int b = 0; status == AB_OK && b < n_boot; b++)
    if (!failed[b] && flipped(base, nr, r0, rb + (size_t)b * nr)) failed[b] = 1, flips++, used--;
  if (n_flipped) *n_flipped = flips;
  double *rep = status == AB_OK && drive_rep ? calloc((size_t)used * base->n_balls * base->n, sizeof *rep) : NULL;
  if (status == AB_OK && drive_rep && !rep) status = ab_fail(ctx, AB_ERR_NOMEM, "out of memory: drive replicates");
  if (status == AB_OK) drive_floor(base, nr, r0, rb, failed, n_boot, drive_var, rep);
  if (rep) *drive_rep = rep, *n_rep = used;
  free(r0), free(J), free(rb), free(failed);
  return status;
}
