/* phases.c -- where in a run-up a fit's residual is systematic.
 *
 * The run-up splits by the rotor speed against the critical speed
 * omega_1 = sqrt(k / M_tot) (acceleration below 0.85 omega_1, passage up to
 * 1.15 omega_1, approach to nominal speed), then by the fitted ball speed
 * (positioning until the last time one is more than 1 % off nominal,
 * synchronous after). A stretch is systematic, not noise, when its mean
 * (r / sigma)^2 is far above 1 by a chi-square test, or when its residual
 * changes sign far less often than independent noise would (runs test).
 * With several balls every ball's psi residual counts (see frames below):
 * "per frame" in the statistics means per residual, one a ball seen.
 */
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "core/design.h"
#include "diagnose.h"
#include "model/params.h"

#define WINDOW_S 1.0
/* n Var(sigma^2 estimate / sigma^2 the recording holds) of fit_noise_sigma
 * on n frames: it misses the noise a recording holds by 5.3 % in sigma on
 * 625 frames (40 recordings of a correct model; the fourth differences
 * overlap, and a median is not a mean), n (2 x 0.053)^2 = 7 */
#define NOISE_LEVEL_VAR 7.0
#define CHI2_P 1e-4     /* a phase (or the whole) is systematic below this chi-square p-value */
#define WINDOWS_P 1e-3  /* the windows together: each below WINDOWS_P / their number */
#define RUNS_Z (-4.0)   /* or with a runs-test z below this */
#define RUNS_CHI2_P 0.01 /* ... and a chi-square p-value below this */

const char *dx_phase_name(int phase) {
  static const char *const names[DX_N_PHASES] = {"acceleration", "critical-speed passage",
                                                 "approach to nominal speed", "positioning",
                                                 "synchronous running"};
  return phase >= 0 && phase < DX_N_PHASES ? names[phase] : "?";
}

/* The floor is 1 + the drive's share per frame: 1.0-3.4 on every phase of
 * the reference rig's recordings and cases (with and without effects),
 * 19.4 where the two-ball spindle with a race eccentricity approaches
 * nominal speed. There psi answers 1e-6 of the ball mass with 1/2 chi^2
 * anywhere between 1400 and 4800: fits end in one of many optima of
 * nearly the same chi^2, and what rests on that stretch is fragile. */
int dx_phase_sensitive(const dx_phase_stats *s) { return s->n_frames > 0 && s->floor_per_frame >= DX_SENSITIVE_FLOOR; }

void dx_model_stats_of(const ab_fit *fit, dx_model_stats *s) {
  ab_fit_summary sum;
  ab_fit_get_summary(fit, &sum);
  s->rms_angle_rad = sum.rms_angle_rad;
  s->rms_speed_rad_s = sum.rms_speed_rad_s;
  s->chi2 = 2 * sum.cost_final;
  s->n_params = ab_fit_n_params(fit);
  s->n_frames = sum.n_frames;
  s->n_residuals = (long)sum.n_residuals;
  /* the information criteria count residuals: with several balls, a frame
   * holds one per ball seen */
  double n = (double)sum.n_residuals, k = s->n_params;
  s->bic = s->chi2 + k * log(n);
  s->aicc = s->chi2 + 2 * k + (n - k - 1 > 0 ? 2 * k * (k + 1) / (n - k - 1) : INFINITY);
}

/* What the tests read of a fit, frame by frame. The chi-square and its
 * floor combine the balls per frame (the fit's AB_FS_PSI_CHI2, _FLOOR,
 * _COUNT: each ball's squared residual in its own sigma, summed over the
 * balls seen); tests of sign and form (runs, lag, harmonics) take each
 * ball's own series, since balls sit at different angles and a shared
 * cause moves them differently. */
typedef struct frames {
  size_t n;
  int n_balls;
  const double *t, *chi2, *floor, *count;
  const double *psi[AB_MAX_BALLS]; /* fitted psi of ball k, rad */
  double *r[AB_MAX_BALLS];         /* residual of ball k in its sigmas, owned */
  double sigma[AB_MAX_BALLS];
  double level_var[AB_MAX_BALLS]; /* relative variance of sigma[k]^2 as estimated (fit_noise_sigma) */
  const double *drive_rep; /* the drive bootstrap's replicates (ab_fit_drive_replicates) */
  int n_rep;
  const double *geom_dev; /* the geometry tolerance's (ab_fit_geometry_deviations) */
  int n_geom;
  double *gram;   /* scratch: a stretch's Gram matrix of replicates or deviations */
  dx_chi2_mix mix; /* scratch: a stretch's floor as a sum of chi-squares */
} frames;

static void frames_free(frames *f) {
  for (int k = 0; k < f->n_balls; k++) free(f->r[k]);
  free(f->gram);
  dx_mix_free(&f->mix);
}

static int frames_of(const ab_fit *fit, frames *f) {
  memset(f, 0, sizeof *f);
  f->n = ab_fit_n_series(fit);
  f->n_balls = ab_fit_n_balls(fit);
  f->t = ab_fit_series(fit, AB_FS_T);
  f->chi2 = ab_fit_series(fit, AB_FS_PSI_CHI2);
  f->floor = ab_fit_series(fit, AB_FS_PSI_FLOOR);
  f->count = ab_fit_series(fit, AB_FS_PSI_COUNT);
  f->drive_rep = ab_fit_drive_replicates(fit, &f->n_rep);
  f->geom_dev = ab_fit_geometry_deviations(fit, &f->n_geom);
  int side = f->n_rep > f->n_geom ? f->n_rep : f->n_geom;
  f->gram = malloc(((size_t)side * (size_t)side + 1) * sizeof *f->gram);
  if (!f->gram || dx_mix_init(&f->mix, 1 + f->n_rep + f->n_geom) != 0) return AB_ERR_NOMEM;
  for (int k = 0; k < f->n_balls; k++) {
    ab_fit_ball b;
    ab_fit_get_ball(fit, k, &b);
    const double *res = ab_fit_ball_series(fit, k, AB_FS_PSI_RESIDUAL);
    f->sigma[k] = b.sigma_psi_rad;
    f->level_var[k] = b.n_frames > 0 ? NOISE_LEVEL_VAR / (double)b.n_frames : 0;
    f->psi[k] = ab_fit_ball_series(fit, k, AB_FS_PSI_FIT);
    if (!(f->r[k] = malloc(f->n * sizeof(double)))) return AB_ERR_NOMEM;
    for (size_t i = 0; i < f->n; i++) f->r[k][i] = res[i] / f->sigma[k];
  }
  return AB_OK;
}

/* Statistics over frames [lo, hi): chi2 and floor of every residual
 * (count), the frames with any; floor_var the variance of chi2 for a
 * correct model, p_value its chance to reach chi2 (floor_tail.c: the
 * noise's chi-square, the drive's share from the bootstrap's replicates,
 * the geometry tolerance's and the noise level's own error). */
typedef struct stretch {
  double chi2_per_frame, floor_per_frame, runs_z, lag1, chi2, floor, floor_var, p_value;
  double drive, geometry; /* the floor's shares: the drive's and the geometry tolerance's */
  long count, frames;
} stretch;

/* The drive's share over [lo, hi) as sum_j lambda_j chi2_1: lambda the
 * eigenvalues of the replicates' Gram matrix over the stretch over their
 * number (the covariance of the residual change the drive's noise causes,
 * as the replicates sample it). */
static double drive_terms(frames *f, size_t lo, size_t hi) {
  int nb = f->n_rep, rows = f->n_balls;
  double trace = 0;
  if (nb < 2) return 0;
  for (int a = 0; a < nb; a++)
    for (int b = 0; b <= a; b++) {
      double kab = 0;
      for (int k = 0; k < rows; k++) {
        const double *da = f->drive_rep + ((size_t)a * rows + k) * f->n;
        const double *db = f->drive_rep + ((size_t)b * rows + k) * f->n;
        for (size_t i = lo; i < hi; i++)
          if (f->count[i] > 0) kab += da[i] * db[i];
      }
      f->gram[a * nb + b] = f->gram[b * nb + a] = kab;
      if (a == b) trace += kab;
    }
  dx_mix_add_gram(&f->mix, nb, f->gram, 1.0 / nb);
  return trace / nb;
}

/* The geometry's share over [lo, hi): with the keys' errors independent
 * one-sigma normals z, it is |sum_g z_g d_g|^2 = z' G z, G the Gram matrix
 * of the deviations d_g: sum_j mu_j chi2_1 over G's eigenvalues. */
static double geometry_terms(frames *f, size_t lo, size_t hi) {
  int ng = f->n_geom;
  double trace = 0;
  for (int a = 0; a < ng; a++)
    for (int b = 0; b <= a; b++) {
      const double *da = f->geom_dev + (size_t)a * f->n, *db = f->geom_dev + (size_t)b * f->n;
      double gab = 0;
      for (size_t i = lo; i < hi; i++)
        if (f->count[i] > 0) gab += da[i] * db[i];
      f->gram[a * ng + b] = f->gram[b * ng + a] = gab;
      if (a == b) trace += gab;
    }
  dx_mix_add_gram(&f->mix, ng, f->gram, 1.0);
  return trace;
}

/* Variance of chi2 over [lo, hi) from the noise level's own error: each
 * ball's residuals are counted in a sigma estimated from the recording, and
 * an error e in sigma^2 scales that ball's count of chi2 by (1 - e) at
 * every frame at once. */
static double level_spread(const frames *f, size_t lo, size_t hi) {
  double var = 0;
  for (int k = 0; k < f->n_balls; k++) {
    double seen = 0;
    for (size_t i = lo; i < hi; i++) seen += isfinite(f->r[k][i]);
    var += f->level_var[k] * seen * seen;
  }
  return var;
}

/* Wald-Wolfowitz runs test on the signs of r over [lo, hi): z, and through
 * *used whether it says anything (more than 10 values, both signs). */
static double runs_z(const double *r, size_t lo, size_t hi, int *used) {
  long n = 0, pos = 0, runs = 0;
  int last_sign = 0;
  for (size_t i = lo; i < hi; i++) {
    if (!isfinite(r[i])) continue;
    int sign = r[i] >= 0 ? 1 : -1;
    n++, pos += sign > 0;
    if (sign != last_sign) runs++, last_sign = sign;
  }
  double n1 = (double)pos, n2 = (double)(n - pos);
  double mean = 2 * n1 * n2 / (n1 + n2) + 1;
  double var = 2 * n1 * n2 * (2 * n1 * n2 - n1 - n2) / ((n1 + n2) * (n1 + n2) * (n1 + n2 - 1));
  *used = n > 10 && var > 0;
  return *used ? ((double)runs - mean) / sqrt(var) : 0;
}

/* Each ball's runs z combined as Stouffer's sum / sqrt(balls); the lag-1
 * autocorrelation over every ball; the harmonics of the residual on
 * sin/cos(n psi) of its own ball, pooled. */
static void stretch_form(const frames *f, size_t lo, size_t hi, stretch *st, double *harmonic) {
  double z = 0, lag = 0, hs[6] = {0}, hc[6] = {0};
  int used_balls = 0;
  for (int k = 0; k < f->n_balls; k++) {
    int used;
    z += runs_z(f->r[k], lo, hi, &used);
    used_balls += used;
    double prev = NAN;
    for (size_t i = lo; i < hi; i++) {
      double r = f->r[k][i];
      if (!isfinite(r)) continue;
      if (isfinite(prev)) lag += r * prev;
      prev = r;
      for (int m = 0; m < 6 && harmonic; m++) {
        hs[m] += r * f->sigma[k] * sin((m + 1) * f->psi[k][i]);
        hc[m] += r * f->sigma[k] * cos((m + 1) * f->psi[k][i]);
      }
    }
  }
  st->runs_z = used_balls ? z / sqrt((double)used_balls) : 0;
  st->lag1 = st->count > 1 && st->chi2 > 0 ? lag / st->chi2 : NAN;
  for (int m = 0; m < 6 && harmonic; m++)
    harmonic[m] = st->count ? 2 * hypot(hs[m], hc[m]) / (double)st->count : NAN;
}

static void stretch_stats(frames *f, size_t lo, size_t hi, stretch *st, double *harmonic) {
  memset(st, 0, sizeof *st);
  for (size_t i = lo; i < hi; i++) {
    if (!(f->count[i] > 0)) continue;
    st->chi2 += f->chi2[i], st->floor += f->floor[i];
    st->count += (long)f->count[i], st->frames++;
  }
  st->chi2_per_frame = st->count ? st->chi2 / (double)st->count : NAN;
  st->floor_per_frame = st->count ? st->floor / (double)st->count : NAN;
  dx_chi2_mix *q = &f->mix;
  q->n = 0;
  q->normal_var = level_spread(f, lo, hi);
  dx_mix_add(q, 1, (double)st->count);
  st->drive = drive_terms(f, lo, hi);
  st->geometry = geometry_terms(f, lo, hi);
  st->floor_var = dx_mix_var(q);
  st->p_value = st->floor > 0 && st->count > 0 ? dx_mix_tail(q, st->chi2) : NAN;
  stretch_form(f, lo, hi, st, harmonic);
}

/* Systematic: above the floor in size AND far above it by a test, since
 * the drive's share is correlated over seconds and significance alone
 * would call a correct model's slow wander systematic. The test takes
 * chi2 against the weighted sum of chi-squares a correct model's is
 * (stretch_stats): where the drive's share is large it has few degrees of
 * freedom and a long tail (on rolling
 * friction at 0.004 rad, replicates of one recording spread its RMS share
 * over 0.16-0.94 sigma; the recording itself drew 0.91), so a stretch must
 * stand out of that tail, not merely out of white noise. Far too few sign
 * changes tell a misfit from white noise, not from a drive's bend, which
 * has few too: they count only where the drive's spread is below the
 * noise's, and with some chi-square excess. */
static int is_systematic(const stretch *st, double tolerance, double p_below) {
  if (st->count < 5 || !(st->floor > 0)) return 0;
  double excess = st->chi2 / st->floor;
  if (!(excess > tolerance)) return 0;
  double p = st->p_value;
  int runs_tell = st->floor_var < 4 * (double)st->count; /* the drive's spread below the noise's */
  return p < p_below || (runs_tell && st->runs_z < RUNS_Z && p < RUNS_CHI2_P);
}

/* Phase of every frame. */
static void phase_of_frames(const ab_fit *fit, int *phase) {
  const ab_design *d = ab_fit_design(fit);
  size_t n = ab_fit_n_series(fit);
  const double *rotor = ab_fit_series(fit, AB_FS_ROTOR_SPEED_FIT);
  mdl_params p;
  char err[128];
  double omega_1 = 50, nominal = 0;
  if (mdl_params_build(d->value, NULL, &p, err, sizeof err) == 0) omega_1 = sqrt(p.k / p.M_tot);
  for (size_t i = 0; i < n; i++) nominal = fmax(nominal, rotor[i]);
  size_t t_nominal = n, t_sync = n;
  for (size_t i = 0; i < n && t_nominal == n; i++)
    if (rotor[i] >= 0.995 * nominal) t_nominal = i;
  t_sync = t_nominal;
  for (int k = 0; k < ab_fit_n_balls(fit); k++) { /* synchronous once every ball is */
    const double *ball = ab_fit_ball_series(fit, k, AB_FS_BALL_SPEED_FIT);
    for (size_t i = t_nominal; i < n; i++)
      if (fabs(ball[i] - nominal) > 0.01 * nominal && i + 1 > t_sync) t_sync = i + 1;
  }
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
    w->p_value = fmin(w->p_value, st->p_value);
  } else if (out->n_windows < DX_MAX_WINDOWS) {
    dx_window *nw = &out->window[out->n_windows++];
    nw->t_start_s = t0, nw->t_end_s = t1, nw->phase = ph;
    nw->share = part;
    nw->chi2_per_frame = st->chi2_per_frame, nw->runs_z = st->runs_z;
    nw->excess = st->chi2 / st->floor;
    nw->p_value = st->p_value;
  }
}

/* The end of the window of WINDOW_S that starts at frame lo. */
static size_t window_end(const double *t, size_t n, size_t lo) {
  size_t hi = lo;
  while (hi < n && t[hi] < t[lo] + WINDOW_S) hi++;
  return hi;
}

/* Windows of WINDOW_S, merged where neighbours are both systematic. Each
 * is tested at WINDOWS_P over their number (Bonferroni), so that a correct
 * model's chance of a false window does not grow with the recording's
 * length: at 1e-4 a window, a bushing model fitted to its own recording
 * kept one window of noise at p 4e-5 (other noise seeds: none), and a
 * two-minute recording would raise one false window in a hundred. */
static void locate_windows(dx_mismatch *out, frames *f, const int *phase, double total, double tolerance) {
  size_t lo = 0, n = f->n;
  const double *t = f->t;
  double count = 0;
  for (size_t i = 0; i < n; i = window_end(t, n, i)) count++;
  double p_below = WINDOWS_P / fmax(count, 1);
  while (lo < n) {
    size_t hi = window_end(t, n, lo);
    stretch st;
    stretch_stats(f, lo, hi, &st, NULL);
    if (is_systematic(&st, tolerance, p_below))
      add_window(out, &st, t[lo], t[hi - 1], phase[(lo + hi - 1) / 2], total > 0 ? st.chi2 / total : 0);
    lo = hi;
  }
}

/* The statistics of each phase (its frames are contiguous). */
static int locate_phases(dx_mismatch *out, frames *f, const int *phase, double total, double tolerance) {
  int any = 0;
  size_t n = f->n;
  for (int ph = 0; ph < DX_N_PHASES; ph++) {
    dx_phase_stats *s = &out->phase[ph];
    size_t lo = 0;
    while (lo < n && phase[lo] != ph) lo++;
    size_t hi = lo;
    while (hi < n && phase[hi] == ph) hi++;
    s->t_start_s = lo < n ? f->t[lo] : NAN;
    s->t_end_s = hi > lo ? f->t[hi - 1] : NAN;
    stretch st;
    stretch_stats(f, lo, hi, &st, s->harmonic);
    s->n_frames = st.frames;
    s->chi2_per_frame = st.chi2_per_frame, s->floor_per_frame = st.floor_per_frame;
    s->drive_per_frame = st.count ? st.drive / (double)st.count : NAN;
    s->geometry_per_frame = st.count ? st.geometry / (double)st.count : NAN;
    s->excess = st.floor > 0 ? st.chi2 / st.floor : NAN;
    s->runs_z = st.runs_z, s->lag1 = st.lag1, s->p_value = st.p_value;
    s->share = total > 0 ? st.chi2 / total : 0;
    s->systematic = is_systematic(&st, tolerance, CHI2_P);
    any |= s->systematic;
  }
  return any;
}

/* chi^2 above the floor over the frames of the systematic phases and
 * windows. A model can sit below its floor on the whole recording and miss
 * one stretch by far: the floor is a sum, and where the drive's share is
 * large (a ball near sticking) it is large everywhere. On Stribeck friction
 * (through the test hook) a model stood at 0.10 of its floor with the 1-7 s
 * window at 11.6 times its own; measured on the whole alone, no misfit was
 * left and no correction was tried. */
static double local_excess(const dx_mismatch *m, const frames *f) {
  double sum = 0;
  for (size_t i = 0; i < f->n; i++) {
    if (!(f->count[i] > 0)) continue;
    int in = 0;
    for (int ph = 0; ph < DX_N_PHASES && !in; ph++)
      in = m->phase[ph].systematic && f->t[i] >= m->phase[ph].t_start_s && f->t[i] <= m->phase[ph].t_end_s;
    for (int w = 0; w < m->n_windows && !in; w++)
      in = f->t[i] >= m->window[w].t_start_s && f->t[i] <= m->window[w].t_end_s;
    if (in) sum += f->chi2[i] - f->floor[i];
  }
  return fmax(sum, 0);
}

int dx_locate(ab_ctx *ctx, const ab_fit *fit, double tolerance, dx_mismatch *out) {
  memset(out, 0, sizeof *out);
  ab_fit_summary sum;
  ab_fit_get_summary(fit, &sum);
  out->sigma_psi = sum.sigma_psi_rad;
  int kept = 0;
  ab_fit_drive_replicates(fit, &kept);
  out->drive_flipped = sum.n_drive_flipped;
  out->drive_replicates = kept + sum.n_drive_flipped;
  out->geometry_flipped = sum.n_geometry_flipped;
  frames f;
  int *phase = malloc((ab_fit_n_series(fit) + 1) * sizeof *phase);
  if (frames_of(fit, &f) != AB_OK || !phase) {
    frames_free(&f), free(phase);
    return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: diagnosis of %zu frames", ab_fit_n_series(fit));
  }
  stretch whole;
  stretch_stats(&f, 0, f.n, &whole, NULL);
  double total = whole.chi2;
  out->chi2_per_frame = whole.chi2_per_frame;
  out->floor_per_frame = whole.floor_per_frame;
  out->excess = whole.floor > 0 ? whole.chi2 / whole.floor : NAN;
  out->p_value = whole.p_value;
  phase_of_frames(fit, phase);
  int any = locate_phases(out, &f, phase, total, tolerance);
  locate_windows(out, &f, phase, total, tolerance);
  out->adequate = !any && out->n_windows == 0 && !is_systematic(&whole, tolerance, CHI2_P);
  out->local_excess_chi2 = local_excess(out, &f);
  frames_free(&f), free(phase);
  return AB_OK;
}
