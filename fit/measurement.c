/* measurement.c -- the measured side of a fit: psi aligned to the model,
 * speeds as a video tool derives them, and the noise level from the data.
 *
 * psi is measured as the ball angle relative to the smoothed rotor angle,
 * the very spline that drives the simulation, not to the same frame's noisy
 * rotor angle: the rotor's frame noise is then not counted twice (it is
 * already in the drive), and where the spline misses the rotor (a kink
 * when the motor reaches nominal speed) model and measurement miss it alike.
 *
 * The recording's psi is unwrapped from its first frame, which lies in
 * (-pi, pi]; the model starts at the design's start_psi. Both describe the
 * same ball, so they differ by a whole number of turns, removed here once.
 */
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "fit_impl.h"
#include "solve/smooth.h"

double fit_noise_sigma(size_t n, const double *t, const double *y) {
  if (n < 6) return NAN;
  double *d4 = malloc(n * sizeof *d4);
  if (!d4) return NAN;
  size_t m = 0;
  double dt_ref = NAN;
  for (size_t i = 1; i < n && isnan(dt_ref); i++) dt_ref = t[i] - t[i - 1];
  for (size_t i = 0; i + 4 < n; i++) {
    int ok = 1;
    for (size_t k = i; k <= i + 4; k++) ok &= isfinite(y[k]);
    for (size_t k = i + 1; k <= i + 4 && ok; k++) ok &= fabs(t[k] - t[k - 1] - dt_ref) < 1e-3 * dt_ref;
    if (ok) d4[m++] = y[i] - 4 * y[i + 1] + 6 * y[i + 2] - 4 * y[i + 3] + y[i + 4];
  }
  double sigma = NAN;
  if (m >= 10) {
    for (size_t i = 0; i < m; i++) d4[i] = fabs(d4[i]);
    gsl_sort(d4, 1, m);
    /* white noise: Var(fourth difference) = 70 sigma^2; MAD -> sigma of a
     * Gaussian by 1.4826 */
    sigma = 1.4826 * gsl_stats_median_from_sorted_data(d4, 1, m) / sqrt(70.0);
  }
  free(d4);
  return sigma;
}

/* Central difference where both neighbours exist, one-sided at gaps. */
static void difference_speed(size_t n, const double *t, const double *angle, double *speed) {
  for (size_t i = 0; i < n; i++) {
    size_t lo = i > 0 && isfinite(angle[i - 1]) ? i - 1 : i;
    size_t hi = i + 1 < n && isfinite(angle[i + 1]) ? i + 1 : i;
    speed[i] = hi > lo && isfinite(angle[i]) ? (angle[hi] - angle[lo]) / (t[hi] - t[lo]) : NAN;
  }
}

int fit_data_build(ab_ctx *ctx, const ab_recording *rec, const double *rotor_override,
                   double start_psi, int use_speed, double knot_dt, fit_data *out) {
  memset(out, 0, sizeof *out);
  size_t n = ab_recording_n_frames(rec);
  const double *t = ab_recording_time(rec), *psi = ab_recording_psi(rec);
  const double *ball = ab_recording_ball_angle(rec);
  const double *rotor = rotor_override ? rotor_override : ab_recording_rotor_angle(rec);
  if (n < 10) return ab_fail(ctx, AB_ERR_RECORDING, "recording has %zu frames; a fit needs at least 10", n);
  if (t[0] < 0) return ab_fail(ctx, AB_ERR_RECORDING, "recording starts at t = %g s < 0", t[0]);
  out->n = n;
  out->offset = t[0] > 0 ? 1 : 0;
  out->t = malloc(n * sizeof(double));
  out->psi = malloc(n * sizeof(double));
  out->rotor_angle = malloc(n * sizeof(double));
  out->ball_speed = malloc(n * sizeof(double));
  out->rotor_speed = malloc(n * sizeof(double));
  out->grid = malloc((n + 1) * sizeof(double));
  if (!out->t || !out->psi || !out->rotor_angle || !out->ball_speed || !out->rotor_speed || !out->grid) {
    fit_data_free(out);
    return ab_fail(ctx, AB_ERR_NOMEM, "fit data of %zu frames", n);
  }
  memcpy(out->t, t, n * sizeof(double));
  memcpy(out->rotor_angle, rotor, n * sizeof(double));
  out->grid[0] = 0;
  memcpy(out->grid + out->offset, t, n * sizeof(double));

  /* the smoothed rotor angle goes into psi for now, then the ball angle */
  int status = sim_smooth_angle(ctx, n, t, rotor, knot_dt, out->psi, NULL, NULL);
  if (status != AB_OK) {
    fit_data_free(out);
    return status;
  }
  for (size_t i = 0; i < n; i++) out->psi[i] = isfinite(psi[i]) ? ball[i] - out->psi[i] : NAN;
  double first = NAN;
  for (size_t i = 0; i < n && isnan(first); i++) first = out->psi[i];
  if (isnan(first)) {
    fit_data_free(out);
    return ab_fail(ctx, AB_ERR_RECORDING, "recording has no frame with both angles");
  }
  double shift = 2 * M_PI * round((start_psi - first) / (2 * M_PI));
  out->n_valid = 0;
  for (size_t i = 0; i < n; i++) {
    out->psi[i] += shift;
    if (isfinite(psi[i])) out->n_valid++;
  }
  const double *ball_col = ab_recording_column(rec, "ball_speed_rad_s");
  const double *rotor_col = ab_recording_column(rec, "rotor_speed_rad_s");
  if (ball_col) memcpy(out->ball_speed, ball_col, n * sizeof(double));
  else difference_speed(n, t, ball, out->ball_speed);
  if (rotor_col) memcpy(out->rotor_speed, rotor_col, n * sizeof(double));
  else difference_speed(n, t, rotor, out->rotor_speed);

  out->sigma_psi = fit_noise_sigma(n, t, out->psi);
  out->sigma_rotor = fit_noise_sigma(n, t, rotor);
  out->sigma_speed = fit_noise_sigma(n, t, out->ball_speed);
  out->use_speed = use_speed;
  if (!(out->sigma_psi > 0)) {
    /* A noise-free recording: weight by a floor instead of dividing by 0. */
    out->sigma_psi = 1e-6;
  }
  if (use_speed && !(out->sigma_speed > 0)) out->sigma_speed = 1e-4;
  return AB_OK;
}

void fit_data_free(fit_data *d) {
  free(d->t), free(d->psi), free(d->rotor_angle), free(d->ball_speed), free(d->rotor_speed);
  free(d->grid);
  memset(d, 0, sizeof *d);
}
