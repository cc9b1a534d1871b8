/* measurement.c -- a recording prepared for fitting, once.
 *
 * psi is measured as the ball angle relative to the smoothed rotor angle,
 * the very spline that drives the simulation, not to the same frame's noisy
 * rotor angle: the rotor's frame noise is then not counted twice (it is
 * already in the drive), and where the spline misses the rotor (a kink
 * when the motor reaches nominal speed) model and measurement miss it alike.
 *
 * Everything here depends on the recording alone: the drive spline, the
 * measured psi and speeds, the noise levels, and the drive bootstrap's
 * replicates (the rotor angle with its own noise added again, seeds fixed),
 * so a diagnosis builds them once and every fit, candidate and scan point
 * borrows them. What depends on the design (the 2 pi alignment of psi to
 * the design's start angle) is a per-fit view, fit_data_view.
 *
 * Every ball of the recording is prepared: its psi (n_balls x n frames,
 * ball k's frames from psi + k n), speed and noise level of its own. A
 * frame where one ball is NAN (occluded, or swapped with another so that
 * the tracker could not tell them apart) is missing for that ball alone.
 */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "fit_impl.h"
#include "core/design.h"
#include "model/params.h"
#include "solve/smooth.h"

#define SPEED_KNOT_DT_S 0.2 /* speeds for the paper's C_D*(Re*): finer than the drive */

/* The frame interval: the median of the intervals within 1.5 times the
 * shortest. Dropped frames only lengthen intervals, so neither the first
 * interval nor the median of all of them will do: on a 50 fps recording
 * with a fifth of the frames dropped the first interval was 0.06 s, no
 * five frames were that far apart, and the noise read as 0 (so the floor
 * as 1e-6 rad and the true model as 5e6 times it). */
static double frame_interval(size_t n, const double *t, double *scratch) {
  size_t m = 0;
  double shortest = INFINITY;
  for (size_t i = 1; i < n; i++)
    if (t[i] - t[i - 1] > 0 && t[i] - t[i - 1] < shortest) shortest = t[i] - t[i - 1];
  for (size_t i = 1; i < n; i++)
    if (t[i] - t[i - 1] > 0 && t[i] - t[i - 1] <= 1.5 * shortest) scratch[m++] = t[i] - t[i - 1];
  if (m == 0) return NAN;
  gsl_sort(scratch, 1, m);
  return gsl_stats_median_from_sorted_data(scratch, 1, m);
}

double fit_noise_sigma(size_t n, const double *t, const double *y) {
  if (n < 6) return NAN;
  double *d4 = malloc(n * sizeof *d4);
  if (!d4) return NAN;
  size_t m = 0;
  double dt_ref = frame_interval(n, t, d4);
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

/* A drive from rotor angles and every ball's psi against it (psi: n_balls
 * x n, NAN where the ball or the rotor is missing). */
static int drive_and_psi(ab_ctx *ctx, const ab_measurement *m, const double *rotor, const ab_drive *like,
                         ab_drive **drive, double *psi) {
  int status = like ? ab_drive_from_samples_like(ctx, like, m->n, m->t, rotor, m->knot_dt_s, drive)
                    : ab_drive_from_samples(ctx, m->n, m->t, rotor, m->knot_dt_s, drive);
  if (status != AB_OK) return status;
  for (size_t i = 0; i < m->n; i++) {
    double phi;
    ab_drive_eval(*drive, m->t[i], &phi, NULL, NULL);
    for (int k = 0; k < m->n_balls; k++) {
      const double *ball = ab_recording_ball_angle_of(m->rec, k), *psi_rec = ab_recording_psi_of(m->rec, k);
      psi[(size_t)k * m->n + i] = isfinite(psi_rec[i]) ? ball[i] - phi : NAN;
    }
  }
  return AB_OK;
}

/* The bootstrap's replicate b: the rotor angle with fresh noise of its own
 * estimated level (seed fixed by b, so every fit sees the same ones), its
 * spline made as the recording's was, kinks and refinement included: where
 * the kink falls is part of the drive's uncertainty (on the same breaks as
 * the recording, mu's spread on a high-beta rig at 0.008 rad was 1.9 times
 * its standard error, 1.75 times re-made). The kinks are sought within a
 * second of the recording's (ab_drive_from_samples_like): a replicate has
 * its kinks, moved by noise, and the scan over the whole run was a quarter
 * of a fit's work (test_drive_kink: the same kinks as the full scan). */
static int make_replicate(const ab_measurement *m, int b, ab_drive **drive, double *psi) {
  double *rotor = malloc(m->n * sizeof *rotor);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  ab_ctx *ctx = ab_ctx_create();
  int status = rotor && rng && ctx ? AB_OK : AB_ERR_NOMEM;
  if (status == AB_OK) {
    gsl_rng_set(rng, 7919UL * (unsigned long)(b + 1));
    for (size_t i = 0; i < m->n; i++) rotor[i] = m->rotor_angle[i] + gsl_ran_gaussian(rng, m->sigma_rotor);
    status = drive_and_psi(ctx, m, rotor, m->drive, drive, psi);
  }
  ab_ctx_destroy(ctx);
  gsl_rng_free(rng);
  free(rotor);
  return status;
}

static int prepare_replicates(ab_ctx *ctx, ab_measurement *m, int n_boot) {
  if (n_boot < 2 || !(m->sigma_rotor > 0)) return AB_OK;
  m->boot_drive = calloc((size_t)n_boot, sizeof *m->boot_drive);
  m->boot_psi = calloc((size_t)n_boot, sizeof *m->boot_psi);
  if (!m->boot_drive || !m->boot_psi) return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: %d bootstrap replicates", n_boot);
  m->n_boot = n_boot;
  int failed = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : failed)
  for (int b = 0; b < n_boot; b++) {
    m->boot_psi[b] = malloc(m->n * (size_t)m->n_balls * sizeof(double));
    failed += !m->boot_psi[b] || make_replicate(m, b, &m->boot_drive[b], m->boot_psi[b]) != AB_OK;
  }
  if (failed) return ab_fail(ctx, AB_ERR_RECORDING, "%s: drive bootstrap: %d of %d replicate drives failed",
                             m->source, failed, n_boot);
  return AB_OK;
}

static int allocate(ab_measurement *m, size_t n) {
  size_t nb = (size_t)m->n_balls;
  double **arrays[] = {&m->t, &m->rotor_angle, &m->rotor_speed, &m->rotor_speed_smooth, &m->ball_speed_smooth,
                       &m->ball_accel_smooth};
  for (size_t k = 0; k < sizeof arrays / sizeof *arrays; k++)
    if (!(*arrays[k] = malloc(n * sizeof(double)))) return AB_ERR_NOMEM;
  if (!(m->psi = malloc(nb * n * sizeof(double))) || !(m->ball_speed = malloc(nb * n * sizeof(double))))
    return AB_ERR_NOMEM;
  return (m->grid = malloc((n + 1) * sizeof(double))) ? AB_OK : AB_ERR_NOMEM;
}

/* Speeds a video tool derives: each ball's column if recorded, else
 * differences; and the finer splines the paper's C_D* needs (ball 0). */
static int prepare_speeds(ab_ctx *ctx, ab_measurement *m) {
  const ab_recording *rec = m->rec;
  const double *rotor_col = ab_recording_column(rec, "rotor_speed_rad_s");
  for (int k = 0; k < m->n_balls; k++) {
    const double *col = ab_recording_ball_speed_of(rec, k);
    double *speed = m->ball_speed + (size_t)k * m->n;
    if (col) memcpy(speed, col, m->n * sizeof(double));
    else difference_speed(m->n, m->t, ab_recording_ball_angle_of(rec, k), speed);
  }
  if (rotor_col) memcpy(m->rotor_speed, rotor_col, m->n * sizeof(double));
  else difference_speed(m->n, m->t, m->rotor_angle, m->rotor_speed);
  int status = sim_smooth_angle(ctx, m->n, m->t, m->rotor_angle, SPEED_KNOT_DT_S, NULL,
                                m->rotor_speed_smooth, NULL);
  if (status == AB_OK)
    status = sim_smooth_angle(ctx, m->n, m->t, ab_recording_ball_angle(rec), SPEED_KNOT_DT_S, NULL,
                              m->ball_speed_smooth, m->ball_accel_smooth);
  if (status != AB_OK) /* C_D* is a picture, not a requirement */
    for (size_t i = 0; i < m->n; i++) m->rotor_speed_smooth[i] = m->ball_speed_smooth[i] = m->ball_accel_smooth[i] = NAN;
  ab_ctx_clear(ctx);
  return AB_OK;
}

/* Noise levels of one kind (psi or speed), ball by ball: the estimator of
 * fit_noise_sigma on each ball's own series. A ball seen in too few
 * unbroken stretches for an estimate takes another ball's (the same camera
 * saw them); a noise-free recording is weighted by floor_value instead of
 * dividing by 0. */
static int ball_noise(const ab_measurement *m, const double *series, double floor_value, double *sigma) {
  double other = NAN;
  int estimated = 0;
  for (int k = 0; k < m->n_balls; k++) {
    sigma[k] = fit_noise_sigma(m->n, m->t, series + (size_t)k * m->n);
    if (isnan(other) && isfinite(sigma[k])) other = sigma[k];
    estimated += isfinite(sigma[k]);
  }
  for (int k = 0; k < m->n_balls; k++) {
    if (isnan(sigma[k])) sigma[k] = other;
    if (!(sigma[k] > 0)) sigma[k] = floor_value;
  }
  return estimated;
}

/* The weights and the floor rest on the noise levels: a recording with
 * too few unbroken stretches to estimate them is refused, not weighted as
 * if it were noise-free. */
static int noise_fail(ab_ctx *ctx, const ab_measurement *m, const char *what) {
  return ab_fail(ctx, AB_ERR_RECORDING,
                 "%s: the noise of the %s cannot be estimated: it needs at least 10 runs of five frames "
                 "in a row at the frame interval, and too many frames are missing",
                 m->source, what);
}

static int prepare(ab_ctx *ctx, ab_measurement *m, const ab_recording *rec, double knot_dt_s, int n_boot) {
  size_t n = ab_recording_n_frames(rec);
  const double *t = ab_recording_time(rec);
  if (n < 10) return ab_fail(ctx, AB_ERR_RECORDING, "%s: recording has %zu frames; a fit needs at least 10", m->source, n);
  if (t[0] < 0) return ab_fail(ctx, AB_ERR_RECORDING, "%s: recording starts at t = %g s < 0", m->source, t[0]);
  if (!(knot_dt_s > 0)) return ab_fail(ctx, AB_ERR_ARG, "drive knot spacing must be positive, not %g s", knot_dt_s);
  m->n = n;
  m->n_balls = ab_recording_n_balls(rec);
  m->knot_dt_s = knot_dt_s;
  if (allocate(m, n) != AB_OK) return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: fit data of %zu frames", n);
  m->offset = t[0] > 0 ? 1 : 0;
  memcpy(m->t, t, n * sizeof(double));
  memcpy(m->rotor_angle, ab_recording_rotor_angle(rec), n * sizeof(double));
  m->grid[0] = 0;
  memcpy(m->grid + m->offset, t, n * sizeof(double));
  int status = drive_and_psi(ctx, m, m->rotor_angle, NULL, &m->drive, m->psi);
  if (status != AB_OK) return ab_fail(ctx, status, "%s: %s", m->source, ab_ctx_errmsg(ctx));
  long seen = 0;
  for (int k = 0; k < m->n_balls; k++) {
    for (size_t i = 0; i < n; i++) m->n_valid[k] += isfinite(m->psi[(size_t)k * n + i]);
    seen += m->n_valid[k];
  }
  if (seen == 0) return ab_fail(ctx, AB_ERR_RECORDING, "%s: recording has no frame with the rotor and a ball", m->source);
  if (ball_noise(m, m->psi, 1e-6, m->sigma_psi) == 0) return noise_fail(ctx, m, "ball angles");
  m->sigma_rotor = fit_noise_sigma(n, t, m->rotor_angle);
  if (isnan(m->sigma_rotor)) return noise_fail(ctx, m, "rotor angle");
  status = prepare_speeds(ctx, m);
  ball_noise(m, m->ball_speed, 1e-4, m->sigma_speed);
  return status == AB_OK ? prepare_replicates(ctx, m, n_boot) : status;
}

int ab_measurement_prepare(ab_ctx *ctx, const ab_recording *rec, double knot_dt_s, int n_boot,
                           ab_measurement **out) {
  *out = NULL;
  ab_measurement *m = calloc(1, sizeof *m);
  if (!m) return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: measurement");
  m->rec = rec;
  snprintf(m->source, sizeof m->source, "recording");
  int status = prepare(ctx, m, rec, knot_dt_s, n_boot);
  if (status != AB_OK) {
    ab_measurement_destroy(m);
    return status;
  }
  *out = m;
  return AB_OK;
}

void ab_measurement_destroy(ab_measurement *m) {
  if (!m) return;
  for (int b = 0; b < m->n_boot; b++) {
    if (m->boot_drive) ab_drive_destroy(m->boot_drive[b]);
    if (m->boot_psi) free(m->boot_psi[b]);
  }
  free(m->boot_drive), free(m->boot_psi);
  ab_drive_destroy(m->drive);
  free(m->t), free(m->rotor_angle), free(m->psi), free(m->ball_speed), free(m->rotor_speed);
  free(m->rotor_speed_smooth), free(m->ball_speed_smooth), free(m->ball_accel_smooth);
  free(m->grid);
  free(m);
}

double ab_measurement_sigma_psi(const ab_measurement *m) { return m ? m->sigma_psi[0] : NAN; }
double ab_measurement_sigma_psi_of(const ab_measurement *m, int ball) {
  return m && ball >= 0 && ball < m->n_balls ? m->sigma_psi[ball] : NAN;
}
int ab_measurement_n_balls(const ab_measurement *m) { return m ? m->n_balls : 0; }
int ab_measurement_n_boot(const ab_measurement *m) { return m ? m->n_boot : 0; }

int fit_start_psi(ab_ctx *ctx, const ab_design *d, double *start_psi) {
  int n = mdl_start_psi(d->value, start_psi);
  return n > 0 ? n : ab_fail(ctx, AB_ERR_SCHEMA, "ball.count and ball.races do not fit");
}

int fit_balls_used(ab_ctx *ctx, const ab_measurement *m, int design_balls, int max_balls) {
  int n = max_balls > 0 && max_balls < m->n_balls ? max_balls : m->n_balls;
  if (n > design_balls)
    return ab_fail(ctx, AB_ERR_ARG, "%s has %d balls, the design %d: ball %d has no model "
                   "(give the design ball.count %d)", ab_recording_source(m->rec), n, design_balls, design_balls, n);
  return n;
}

int fit_data_view(ab_ctx *ctx, const ab_measurement *m, int replicate, int n_balls, const double *start_psi,
                  fit_data *out) {
  memset(out, 0, sizeof *out);
  if (n_balls < 1 || n_balls > m->n_balls)
    return ab_fail(ctx, AB_ERR_ARG, "fit of %d balls on a recording of %d", n_balls, m->n_balls);
  out->m = m;
  out->n_balls = n_balls;
  out->drive = replicate < 0 ? m->drive : m->boot_drive[replicate];
  const double *psi = replicate < 0 ? m->psi : m->boot_psi[replicate];
  out->psi = malloc(m->n * (size_t)n_balls * sizeof(double));
  if (!out->psi) return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: fit data of %zu frames", m->n);
  /* Each ball's recorded psi is unwrapped from its first frame, which lies
   * in (-pi, pi]; the model starts it at the design's start angle. Both
   * describe the same ball, so they differ by a whole number of turns,
   * removed here ball by ball. */
  for (int k = 0; k < n_balls; k++) {
    const double *in = psi + (size_t)k * m->n;
    double *to = out->psi + (size_t)k * m->n, first = NAN;
    for (size_t i = 0; i < m->n && isnan(first); i++) first = in[i];
    double shift = isfinite(first) ? 2 * M_PI * round((start_psi[k] - first) / (2 * M_PI)) : 0;
    for (size_t i = 0; i < m->n; i++) to[i] = in[i] + shift;
    out->sigma_psi[k] = m->sigma_psi[k];
    out->sigma_speed[k] = m->sigma_speed[k];
    out->n_valid += m->n_valid[k];
  }
  out->n = m->n;
  out->t = m->t;
  out->grid = m->grid;
  out->offset = m->offset;
  out->ball_speed = m->ball_speed;
  return AB_OK;
}

void fit_data_free(fit_data *d) {
  free(d->psi);
  memset(d, 0, sizeof *d);
}
