/* phases.c -- where in a run-up a fit's residual is systematic.
 *
 * The run-up splits by the rotor speed against the critical speed
 * omega_1 = sqrt(k / M_tot) (acceleration below 0.85 omega_1, passage up to
 * 1.15 omega_1, approach to nominal speed), then by the fitted ball speed
 * (positioning until the last time it is more than 1 % off nominal,
 * synchronous after). A stretch is systematic, not noise, when its mean
 * (r / sigma)^2 is far above 1 by a chi-square test, or when its residual
 * changes sign far less often than independent noise would (runs test).
 */
#include <gsl/gsl_cdf.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "core/design.h"
#include "diagnose.h"
#include "model/params.h"

#define WINDOW_S 1.0
#define CHI2_P 1e-4     /* a window is systematic below this chi-square p-value */
#define RUNS_Z (-4.0)   /* or with a runs-test z below this */

const char *dx_phase_name(int phase) {
  static const char *const names[DX_N_PHASES] = {"acceleration", "critical-speed passage",
                                                 "approach to nominal speed", "positioning",
                                                 "synchronous running"};
  return phase >= 0 && phase < DX_N_PHASES ? names[phase] : "?";
}

void dx_model_stats_of(const ab_fit *fit, dx_model_stats *s) {
  ab_fit_summary sum;
  ab_fit_get_summary(fit, &sum);
  s->rms_angle_rad = sum.rms_angle_rad;
  s->rms_speed_rad_s = sum.rms_speed_rad_s;
  s->chi2 = 2 * sum.cost_final;
  s->n_params = ab_fit_n_params(fit);
  s->n_frames = sum.n_frames;
  double n = (double)sum.n_frames, k = s->n_params;
  s->bic = s->chi2 + k * log(n);
  s->aicc = s->chi2 + 2 * k + (n - k - 1 > 0 ? 2 * k * (k + 1) / (n - k - 1) : INFINITY);
}

/* Statistics of the residual r (already in sigmas) over frames [lo, hi). */
static void stretch_stats(const double *r, const double *psi, size_t lo, size_t hi,
                          double *chi2_per_frame, double *runs_z, double *lag1, long *count,
                          double *harmonic, double sigma) {
  double sum2 = 0, lag = 0;
  long n = 0, pos = 0, runs = 0;
  int last_sign = 0;
  double prev = NAN;
  double hs[6] = {0}, hc[6] = {0};
  for (size_t i = lo; i < hi; i++) {
    if (!isfinite(r[i])) continue;
    sum2 += r[i] * r[i];
    n++;
    int sign = r[i] >= 0 ? 1 : -1;
    pos += sign > 0;
    if (sign != last_sign) runs++, last_sign = sign;
    if (isfinite(prev)) lag += r[i] * prev;
    prev = r[i];
    for (int k = 0; k < 6 && harmonic; k++) {
      hs[k] += r[i] * sigma * sin((k + 1) * psi[i]);
      hc[k] += r[i] * sigma * cos((k + 1) * psi[i]);
    }
  }
  *count = n;
  *chi2_per_frame = n ? sum2 / n : NAN;
  *lag1 = n > 1 && sum2 > 0 ? lag / sum2 : NAN;
  double n1 = (double)pos, n2 = (double)(n - pos);
  double mean = 2 * n1 * n2 / (n1 + n2) + 1;
  double var = 2 * n1 * n2 * (2 * n1 * n2 - n1 - n2) / ((n1 + n2) * (n1 + n2) * (n1 + n2 - 1));
  *runs_z = n > 10 && var > 0 ? ((double)runs - mean) / sqrt(var) : 0;
  for (int k = 0; k < 6 && harmonic; k++)
    harmonic[k] = n ? 2 * hypot(hs[k], hc[k]) / (double)n : NAN;
}

static int is_systematic(double chi2_per_frame, long n, double runs_z) {
  if (n < 5) return 0;
  double p = gsl_cdf_chisq_Q(chi2_per_frame * (double)n, (double)n);
  return p < CHI2_P || runs_z < RUNS_Z;
}

/* Phase of every frame. */
static void phase_of_frames(const ab_fit *fit, int *phase) {
  const ab_design *d = ab_fit_design(fit);
  size_t n = ab_fit_n_series(fit);
  const double *t = ab_fit_series(fit, AB_FS_T), *rotor = ab_fit_series(fit, AB_FS_ROTOR_SPEED_FIT);
  const double *ball = ab_fit_series(fit, AB_FS_BALL_SPEED_FIT);
  mdl_params p;
  char err[128];
  double omega_1 = 50, nominal = 0;
  if (mdl_params_build(d->value, NULL, &p, err, sizeof err) == 0) omega_1 = sqrt(p.k / p.M_tot);
  for (size_t i = 0; i < n; i++) nominal = fmax(nominal, rotor[i]);
  size_t t_nominal = n, t_sync = n;
  for (size_t i = 0; i < n && t_nominal == n; i++)
    if (rotor[i] >= 0.995 * nominal) t_nominal = i;
  t_sync = t_nominal;
  for (size_t i = t_nominal; i < n; i++)
    if (fabs(ball[i] - nominal) > 0.01 * nominal) t_sync = i + 1;
  (void)t;
  for (size_t i = 0; i < n; i++) {
    if (i >= t_sync) phase[i] = DX_SYNCHRONOUS;
    else if (i >= t_nominal) phase[i] = DX_POSITIONING;
    else if (rotor[i] < 0.85 * omega_1) phase[i] = DX_ACCELERATION;
    else if (rotor[i] <= 1.15 * omega_1) phase[i] = DX_CRITICAL;
    else phase[i] = DX_APPROACH;
  }
}

int dx_locate(ab_ctx *ctx, const ab_fit *fit, dx_mismatch *out) {
  memset(out, 0, sizeof *out);
  size_t n = ab_fit_n_series(fit);
  const double *t = ab_fit_series(fit, AB_FS_T), *res = ab_fit_series(fit, AB_FS_PSI_RESIDUAL);
  const double *psi = ab_fit_series(fit, AB_FS_PSI_FIT);
  ab_fit_summary sum;
  ab_fit_get_summary(fit, &sum);
  double sigma = sum.sigma_psi_rad;
  out->sigma_psi = sigma;
  double *r = malloc(n * sizeof *r);
  int *phase = malloc(n * sizeof *phase);
  if (!r || !phase) {
    free(r), free(phase);
    return ab_fail(ctx, AB_ERR_NOMEM, "diagnosis");
  }
  double total = 0;
  for (size_t i = 0; i < n; i++) {
    r[i] = res[i] / sigma;
    if (isfinite(r[i])) total += r[i] * r[i];
  }
  phase_of_frames(fit, phase);
  for (int ph = 0; ph < DX_N_PHASES; ph++) {
    dx_phase_stats *s = &out->phase[ph];
    size_t lo = 0;
    while (lo < n && phase[lo] != ph) lo++;
    size_t hi = lo;
    while (hi < n && phase[hi] == ph) hi++;
    s->t_start_s = lo < n ? t[lo] : NAN;
    s->t_end_s = hi > lo ? t[hi - 1] : NAN;
    stretch_stats(r, psi, lo, hi, &s->chi2_per_frame, &s->runs_z, &s->lag1, &s->n_frames,
                  s->harmonic, sigma);
    double part = 0;
    for (size_t i = lo; i < hi; i++)
      if (isfinite(r[i])) part += r[i] * r[i];
    s->share = total > 0 ? part / total : 0;
    s->systematic = is_systematic(s->chi2_per_frame, s->n_frames, s->runs_z);
  }
  /* windows of WINDOW_S, merged where neighbours are both systematic */
  size_t lo = 0;
  while (lo < n && out->n_windows < DX_MAX_WINDOWS) {
    size_t hi = lo;
    while (hi < n && t[hi] < t[lo] + WINDOW_S) hi++;
    double c2, z, lag;
    long count;
    stretch_stats(r, psi, lo, hi, &c2, &z, &lag, &count, NULL, sigma);
    if (is_systematic(c2, count, z)) {
      dx_window *w = out->n_windows > 0 ? &out->window[out->n_windows - 1] : NULL;
      double part = 0;
      for (size_t i = lo; i < hi; i++)
        if (isfinite(r[i])) part += r[i] * r[i];
      int ph = phase[(lo + hi - 1) / 2];
      if (w && fabs(w->t_end_s - t[lo]) < 0.5 * WINDOW_S && w->phase == ph) {
        w->t_end_s = t[hi - 1];
        w->share += total > 0 ? part / total : 0;
        w->chi2_per_frame = fmax(w->chi2_per_frame, c2);
        w->runs_z = fmin(w->runs_z, z);
      } else {
        dx_window *nw = &out->window[out->n_windows++];
        nw->t_start_s = t[lo], nw->t_end_s = t[hi - 1], nw->phase = ph;
        nw->share = total > 0 ? part / total : 0;
        nw->chi2_per_frame = c2, nw->runs_z = z;
      }
    }
    lo = hi;
  }
  free(r), free(phase);
  return AB_OK;
}
