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
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "fit_impl.h"

/* r(x) on a replicate whose rotor angles carry extra noise from seed. */
static int replicate_residuals(const ab_design *d, const ab_recording *rec, const fit_data *base,
                               const fit_drive_setup *s, unsigned long seed, double *r) {
  size_t n = base->n;
  double *rotor = malloc(n * sizeof *rotor);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  int status = rotor && rng ? AB_OK : AB_ERR_NOMEM;
  fit_data data;
  fit_eval e;
  memset(&data, 0, sizeof data);
  memset(&e, 0, sizeof e);
  ab_ctx *ctx = ab_ctx_create();
  if (status == AB_OK && !ctx) status = AB_ERR_NOMEM;
  if (status == AB_OK) {
    gsl_rng_set(rng, seed);
    for (size_t i = 0; i < n; i++) rotor[i] = base->rotor_angle[i] + gsl_ran_gaussian(rng, base->sigma_rotor);
    status = fit_data_build(ctx, rec, rotor, s->start_psi, base->use_speed, s->knot_dt, &data);
  }
  if (status == AB_OK) {
    /* weights of the original: only the drive changes between replicates */
    data.sigma_psi = base->sigma_psi;
    data.sigma_speed = base->sigma_speed;
    status = fit_eval_init(&e, d, &data, s->knot_dt, s->n_params, s->names, s->scale);
  }
  if (status == AB_OK) status = fit_eval_set_horizon(&e, base->t[n - 1]);
  if (status == AB_OK && fit_eval_residuals(&e, s->x, r, NULL) != 0) status = AB_ERR_FIT;
  fit_eval_free(&e);
  fit_data_free(&data);
  ab_ctx_destroy(ctx);
  gsl_rng_free(rng);
  free(rotor);
  return status;
}

int fit_drive_covariance(ab_ctx *ctx, const ab_design *d, const ab_recording *rec,
                         const fit_data *base, fit_eval *e0, const fit_drive_setup *s,
                         double *cov_drive) {
  int np = s->n_params;
  memset(cov_drive, 0, (size_t)(np * np) * sizeof *cov_drive);
  if (s->n_boot < 2 || !(base->sigma_rotor > 0)) return AB_OK;
  if (fit_eval_set_horizon(e0, base->t[base->n - 1]) != AB_OK)
    return ab_fail(ctx, AB_ERR_FIT, "drive bootstrap: %s", ab_ctx_errmsg(e0->ctx));
  size_t nr = fit_eval_n_residuals(e0);
  double *r0 = malloc(nr * sizeof *r0), *J = malloc(nr * (size_t)np * sizeof *J);
  double *rb = malloc((size_t)s->n_boot * nr * sizeof *rb);
  int *failed = calloc((size_t)s->n_boot, sizeof *failed);
  if (!r0 || !J || !rb || !failed) {
    free(r0), free(J), free(rb), free(failed);
    return ab_fail(ctx, AB_ERR_NOMEM, "drive bootstrap");
  }
  int status = AB_OK;
  if (fit_eval_residuals(e0, s->x, r0, J) != 0)
    status = ab_fail(ctx, AB_ERR_FIT, "drive bootstrap: fitted values do not simulate");
#pragma omp parallel for num_threads(s->n_threads) schedule(dynamic, 1)
  for (int b = 0; b < s->n_boot; b++)
    failed[b] = status != AB_OK ||
                replicate_residuals(d, rec, base, s, 7919UL * (unsigned long)(b + 1), rb + (size_t)b * nr) != AB_OK;
  int used = 0;
  for (int b = 0; b < s->n_boot && status == AB_OK; b++) {
    if (failed[b]) continue;
    double g[FIT_MAX_PARAMS] = {0}, dx[FIT_MAX_PARAMS] = {0};
    const double *r = rb + (size_t)b * nr;
    for (size_t i = 0; i < nr; i++)
      for (int j = 0; j < np; j++) g[j] += J[i * (size_t)np + j] * (r[i] - r0[i]);
    for (int i = 0; i < np; i++)
      for (int j = 0; j < np; j++) dx[i] -= s->cov_x[i * np + j] * g[j];
    for (int i = 0; i < np; i++)
      for (int j = 0; j < np; j++) cov_drive[i * np + j] += dx[i] * dx[j];
    used++;
  }
  if (status == AB_OK && used < 2) status = ab_fail(ctx, AB_ERR_FIT, "drive bootstrap: no replicate simulated");
  for (int k = 0; status == AB_OK && k < np * np; k++) cov_drive[k] /= used;
  free(r0), free(J), free(rb), free(failed);
  return status;
}
