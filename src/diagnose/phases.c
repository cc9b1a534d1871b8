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

/* Statistics of the residual r (already in sigmas) over frames [lo, hi);
 * v[i] is what an adequate model leaves at frame i (1 + the drive's share). */
typedef struct stretch {
  double chi2_per_frame, floor_per_frame, runs_z, lag1, chi2, floor;
  long count;
} stretch;

static void stretch_stats(const double *r, const double *v, const double *psi, size_t lo, size_t hi,
                          stretch *st, double *harmonic, double sigma) {
  double sum2 = 0, lag = 0, floor = 0;
  long n = 0, pos = 0, runs = 0;
  int last_sign = 0;
  double prev = NAN;
  double hs[6] = {0}, hc[6] = {0};
  for (size_t i = lo; i < hi; i++) {
    if (!isfinite(r[i])) continue;
    sum2 += r[i] * r[i];
    floor += v[i];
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
  st->count = n;
  st->chi2 = sum2, st->floor = floor;
  st->chi2_per_frame = n ? sum2 / n : NAN;
  st->floor_per_frame = n ? floor / n : NAN;
  st->lag1 = n > 1 && sum2 > 0 ? lag / sum2 : NAN;
  double n1 = (double)pos, n2 = (double)(n - pos);
  double mean = 2 * n1 * n2 / (n1 + n2) + 1;
  double var = 2 * n1 * n2 * (2 * n1 * n2 - n1 - n2) / ((n1 + n2) * (n1 + n2) * (n1 + n2 - 1));
  st->runs_z = n > 10 && var > 0 ? ((double)runs - mean) / sqrt(var) : 0;
  for (int k = 0; k < 6 && harmonic; k++)
    harmonic[k] = n ? 2 * hypot(hs[k], hc[k]) / (double)n : NAN;
}

/* Systematic: far above the floor by a chi-square test on the residual
 * scaled to the floor, or with far too few sign changes, AND above it in
 * size (the drive's share is correlated over seconds, so significance
 * alone would call a correct model's slow wander systematic). */
static int is_systematic(const stretch *st, double tolerance) {
  if (st->count < 5 || !(st->floor > 0)) return 0;
  double excess = st->chi2 / st->floor;
  if (!(excess > tolerance)) return 0;
  double p = gsl_cdf_chisq_Q(excess * (double)st->count, (double)st->count);
  return p < CHI2_P || st->runs_z < RUNS_Z;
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

static void add_window(dx_mismatch *out, const stretch *st, double t0, double t1, int ph, double part) {
  dx_window *w = out->n_windows > 0 ? &out->window[out->n_windows - 1] : NULL;
  if (w && fabs(w->t_end_s - t0) < 0.5 * WINDOW_S && w->phase == ph) {
    w->t_end_s = t1;
    w->share += part;
    w->chi2_per_frame = fmax(w->chi2_per_frame, st->chi2_per_frame);
    w->excess = fmax(w->excess, st->chi2 / st->floor);
    w->runs_z = fmin(w->runs_z, st->runs_z);
  } else if (out->n_windows < DX_MAX_WINDOWS) {
    dx_window *nw = &out->window[out->n_windows++];
    nw->t_start_s = t0, nw->t_end_s = t1, nw->phase = ph;
    nw->share = part;
    nw->chi2_per_frame = st->chi2_per_frame, nw->runs_z = st->runs_z;
    nw->excess = st->chi2 / st->floor;
  }
}

/* Windows of WINDOW_S, merged where neighbours are both systematic. */
static void locate_windows(dx_mismatch *out, const double *t, const double *r, const double *v, const double *psi,
                           const int *phase, size_t n, double total, double tolerance) {
  size_t lo = 0;
  while (lo < n) {
    size_t hi = lo;
    while (hi < n && t[hi] < t[lo] + WINDOW_S) hi++;
    stretch st;
    stretch_stats(r, v, psi, lo, hi, &st, NULL, out->sigma_psi);
    if (is_systematic(&st, tolerance))
      add_window(out, &st, t[lo], t[hi - 1], phase[(lo + hi - 1) / 2], total > 0 ? st.chi2 / total : 0);
    lo = hi;
  }
}

int dx_locate(ab_ctx *ctx, const ab_fit *fit, double tolerance, dx_mismatch *out) {
  memset(out, 0, sizeof *out);
  size_t n = ab_fit_n_series(fit);
  const double *t = ab_fit_series(fit, AB_FS_T), *res = ab_fit_series(fit, AB_FS_PSI_RESIDUAL);
  const double *psi = ab_fit_series(fit, AB_FS_PSI_FIT), *drive = ab_fit_series(fit, AB_FS_DRIVE_VAR);
  ab_fit_summary sum;
  ab_fit_get_summary(fit, &sum);
  double sigma = sum.sigma_psi_rad;
  out->sigma_psi = sigma;
  double *r = malloc(n * sizeof *r), *v = malloc(n * sizeof *v);
  int *phase = malloc(n * sizeof *phase);
  if (!r || !v || !phase) {
    free(r), free(v), free(phase);
    return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: diagnosis of %zu frames", n);
  }
  for (size_t i = 0; i < n; i++) {
    r[i] = res[i] / sigma;
    v[i] = 1 + (isfinite(drive[i]) ? drive[i] / (sigma * sigma) : 0);
  }
  stretch whole;
  stretch_stats(r, v, psi, 0, n, &whole, NULL, sigma);
  double total = whole.chi2;
  out->chi2_per_frame = whole.chi2_per_frame;
  out->floor_per_frame = whole.floor_per_frame;
  out->excess = whole.floor > 0 ? whole.chi2 / whole.floor : NAN;
  phase_of_frames(fit, phase);
  int any = 0;
  for (int ph = 0; ph < DX_N_PHASES; ph++) {
    dx_phase_stats *s = &out->phase[ph];
    size_t lo = 0;
    while (lo < n && phase[lo] != ph) lo++;
    size_t hi = lo;
    while (hi < n && phase[hi] == ph) hi++;
    s->t_start_s = lo < n ? t[lo] : NAN;
    s->t_end_s = hi > lo ? t[hi - 1] : NAN;
    stretch st;
    stretch_stats(r, v, psi, lo, hi, &st, s->harmonic, sigma);
    s->n_frames = st.count;
    s->chi2_per_frame = st.chi2_per_frame, s->floor_per_frame = st.floor_per_frame;
    s->excess = st.floor > 0 ? st.chi2 / st.floor : NAN;
    s->runs_z = st.runs_z, s->lag1 = st.lag1;
    s->share = total > 0 ? st.chi2 / total : 0;
    s->systematic = is_systematic(&st, tolerance);
    any |= s->systematic;
  }
  locate_windows(out, t, r, v, psi, phase, n, total, tolerance);
  out->adequate = !any && out->n_windows == 0 && out->excess <= tolerance;
  free(r), free(v), free(phase);
  return AB_OK;
}
