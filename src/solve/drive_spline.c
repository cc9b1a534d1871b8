/* drive_spline.c -- the recorded rotor angle, smoothed, as the drive.
 *
 * A least-squares cubic B-spline (GSL) on uniform knots through the valid
 * frames; knots every knot_dt seconds average the camera noise over several
 * frames while following the run-up's acceleration changes. The spline is
 * then stored piecewise (Taylor coefficients at each interval's midpoint),
 * so the right-hand side evaluates it with one index and a Horner step.
 */
#include <gsl/gsl_bspline.h>
#include <gsl/gsl_multifit.h>
#include <stdlib.h>

#include "core/ctx.h"
#include "sim_impl.h"
#include "smooth.h"

int sim_fit_drive_spline(ab_ctx *ctx, size_t n, const double *t, const double *phi,
                         double knot_dt, mdl_drive *drive, double **coef_out) {
  size_t valid = 0;
  double t_lo = INFINITY, t_hi = -INFINITY;
  for (size_t i = 0; i < n; i++)
    if (isfinite(t[i]) && isfinite(phi[i])) {
      valid++;
      t_lo = fmin(t_lo, t[i]), t_hi = fmax(t_hi, t[i]);
    }
  if (!(knot_dt > 0)) return ab_fail(ctx, AB_ERR_ARG, "drive spline: knot spacing must be positive");
  int intervals = (int)ceil((t_hi - t_lo) / knot_dt - 1e-9);
  if (intervals < 1) intervals = 1;
  size_t ncoef = (size_t)intervals + 3;
  if (valid < ncoef + 2)
    return ab_fail(ctx, AB_ERR_RECORDING, "drive spline: %zu valid rotor frames, need at least %zu",
                   valid, ncoef + 2);
  gsl_bspline_workspace *bw = gsl_bspline_alloc(4, (size_t)intervals + 1);
  gsl_matrix *X = gsl_matrix_alloc(valid, ncoef), *cov = gsl_matrix_alloc(ncoef, ncoef);
  gsl_vector *yv = gsl_vector_alloc(valid), *c = gsl_vector_alloc(ncoef), *B = gsl_vector_alloc(ncoef);
  gsl_matrix *dB = gsl_matrix_alloc(ncoef, 4);
  gsl_multifit_linear_workspace *mw = gsl_multifit_linear_alloc(valid, ncoef);
  double *coef = malloc(4 * (size_t)intervals * sizeof *coef);
  int status = AB_OK;
  if (!bw || !X || !cov || !yv || !c || !B || !dB || !mw || !coef) {
    status = ab_fail(ctx, AB_ERR_NOMEM, "drive spline of %d intervals", intervals);
    goto done;
  }
  double h = (t_hi - t_lo) / intervals;
  gsl_bspline_knots_uniform(t_lo, t_hi, bw);
  size_t row = 0;
  for (size_t i = 0; i < n; i++) {
    if (!(isfinite(t[i]) && isfinite(phi[i]))) continue;
    gsl_bspline_eval(t[i], B, bw);
    for (size_t j = 0; j < ncoef; j++) gsl_matrix_set(X, row, j, gsl_vector_get(B, j));
    gsl_vector_set(yv, row, phi[i]);
    row++;
  }
  double chisq;
  if (gsl_multifit_linear(X, yv, c, cov, &chisq, mw) != 0) {
    status = ab_fail(ctx, AB_ERR_RECORDING, "drive spline: least-squares fit failed");
    goto done;
  }
  for (int k = 0; k < intervals; k++) {
    double mid = t_lo + (k + 0.5) * h;
    gsl_bspline_deriv_eval(mid, 3, dB, bw);
    double d[4] = {0, 0, 0, 0};
    for (size_t j = 0; j < ncoef; j++)
      for (int q = 0; q < 4; q++) d[q] += gsl_vector_get(c, j) * gsl_matrix_get(dB, j, (size_t)q);
    coef[4 * k + 0] = d[0];
    coef[4 * k + 1] = d[1];
    coef[4 * k + 2] = d[2] / 2.0;
    coef[4 * k + 3] = d[3] / 6.0;
  }
  drive->kind = MDL_DRIVE_PIECEWISE;
  drive->n = intervals;
  drive->t0 = t_lo;
  drive->h = h;
  drive->coef = coef;
  *coef_out = coef;
  coef = NULL;
done:
  free(coef);
  if (mw) gsl_multifit_linear_free(mw);
  if (dB) gsl_matrix_free(dB);
  if (B) gsl_vector_free(B);
  if (c) gsl_vector_free(c);
  if (yv) gsl_vector_free(yv);
  if (cov) gsl_matrix_free(cov);
  if (X) gsl_matrix_free(X);
  if (bw) gsl_bspline_free(bw);
  return status;
}

int sim_smooth_angle(ab_ctx *ctx, size_t n, const double *t, const double *angle,
                     double knot_dt, double *speed, double *accel) {
  mdl_drive spline;
  double *coef = NULL;
  int status = sim_fit_drive_spline(ctx, n, t, angle, knot_dt, &spline, &coef);
  if (status != AB_OK) return status;
  for (size_t i = 0; i < n; i++) {
    double phi, omega, alpha;
    mdl_drive_eval(&spline, t[i], &phi, &omega, &alpha);
    if (speed) speed[i] = omega;
    if (accel) accel[i] = alpha;
  }
  free(coef);
  return AB_OK;
}
