/* drive_spline.c -- the recorded rotor angle, smoothed, as the drive.
 *
 * A least-squares cubic B-spline (GSL's basis, banded QR) through the valid
 * frames, on breaks every knot_dt seconds at first: that averages the
 * camera noise over several frames. A motor that stops accelerating puts a
 * kink in the speed; a double knot is placed there by a scan (find_kinks),
 * so the spline's acceleration can jump as the motor's does. Intervals
 * whose residual is still systematic (mean square above 3 sigma^2, sigma
 * robustly from all residuals) are then halved, with their neighbours,
 * down to 2.5 frame intervals, until none is. The spline is stored
 * piecewise (Taylor coefficients at each interval's midpoint), so the
 * right-hand side evaluates it by bisection and one Horner step.
 */
#include <gsl/gsl_bspline.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_statistics_double.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "sim_impl.h"
#include "smooth.h"

#define MAX_REFINEMENTS 6
/* Knot intervals of one spline: 8x this many breaks must fit an int, and a
 * recording past ~ten million knot spans (115 days at 1 s) is no run-up. */
#define MAX_INTERVALS 10000000

typedef struct samples {
  size_t n;
  double *t, *y;
} samples;

/* Rotate the observation row (basis values v of coefficients s .. s + 3,
 * value b) into the banded triangle R (4 per row: R(j, j .. j + 3)) and its
 * right-hand side d, one Givens rotation per nonzero (Lawson & Hanson's
 * banded least squares). */
static void add_row(double *R, double *d, size_t s, double v[4], double b) {
  for (int q = 0; q < 4; q++) {
    if (v[q] == 0) continue;
    double *r = R + 4 * (s + (size_t)q);
    if (r[0] == 0) { /* an empty row of R takes the observation as it is */
      for (int k = 0; k < 4 - q; k++) r[k] = v[q + k];
      d[s + (size_t)q] = b;
      return;
    }
    double rho = sqrt(r[0] * r[0] + v[q] * v[q]), c = r[0] / rho, sn = v[q] / rho;
    r[0] = rho;
    for (int k = 1; k < 4 - q; k++) {
      double t = r[k];
      r[k] = c * t + sn * v[q + k];
      v[q + k] = c * v[q + k] - sn * t;
    }
    double t = d[s + (size_t)q];
    d[s + (size_t)q] = c * t + sn * b;
    b = c * b - sn * t;
  }
}

/* The B-spline coefficients c (ncoef) of the least-squares fit by banded
 * QR: O(frames) time and O(coefficients) memory. Returns AB_OK, 1 when a
 * coefficient is (nearly) undetermined (no frames under its support), or
 * AB_ERR_NOMEM. */
static int banded_fit(const samples *s, gsl_bspline_workspace *bw, size_t ncoef, double *c) {
  double *R = calloc(5 * ncoef, sizeof *R), *d = R + 4 * ncoef;
  gsl_vector *Bk = gsl_vector_alloc(4);
  int status = AB_ERR_NOMEM;
  if (!R || !Bk) goto done;
  for (size_t i = 0; i < s->n; i++) {
    size_t start, end;
    gsl_bspline_eval_nonzero(s->t[i], Bk, &start, &end, bw);
    double v[4] = {gsl_vector_get(Bk, 0), gsl_vector_get(Bk, 1), gsl_vector_get(Bk, 2), gsl_vector_get(Bk, 3)};
    add_row(R, d, start, v, s->y[i]);
  }
  double biggest = 0;
  for (size_t j = 0; j < ncoef; j++) biggest = fmax(biggest, fabs(R[4 * j]));
  status = 1;
  for (size_t j = 0; j < ncoef; j++)
    if (!(fabs(R[4 * j]) > 1e-10 * biggest)) goto done;
  for (size_t j = ncoef; j-- > 0;) {
    double sum = d[j];
    for (size_t k = 1; k < 4 && j + k < ncoef; k++) sum -= R[4 * j + k] * c[j + k];
    c[j] = sum / R[4 * j];
  }
  status = AB_OK;
done:
  if (Bk) gsl_vector_free(Bk);
  free(R);
  return status;
}

/* The same by GSL's truncated SVD of the dense design matrix (frames x
 * coefficients), which takes a rank-deficient fit (a gap in the frames
 * wider than a knot span) as its minimum-norm solution. */
static int dense_fit(const samples *s, gsl_bspline_workspace *bw, size_t ncoef, double *coef) {
  gsl_matrix *X = gsl_matrix_alloc(s->n, ncoef), *cov = gsl_matrix_alloc(ncoef, ncoef);
  gsl_vector *yv = gsl_vector_alloc(s->n), *B = gsl_vector_alloc(ncoef);
  gsl_vector_view c = gsl_vector_view_array(coef, ncoef);
  gsl_multifit_linear_workspace *mw = gsl_multifit_linear_alloc(s->n, ncoef);
  int status = AB_ERR_NOMEM;
  if (X && cov && yv && B && mw) {
    for (size_t i = 0; i < s->n; i++) {
      gsl_bspline_eval(s->t[i], B, bw);
      for (size_t j = 0; j < ncoef; j++) gsl_matrix_set(X, i, j, gsl_vector_get(B, j));
      gsl_vector_set(yv, i, s->y[i]);
    }
    double chisq;
    status = gsl_multifit_linear(X, yv, &c.vector, cov, &chisq, mw) == 0 ? AB_OK : AB_ERR_RECORDING;
  }
  if (mw) gsl_multifit_linear_free(mw);
  if (B) gsl_vector_free(B);
  if (yv) gsl_vector_free(yv);
  if (cov) gsl_matrix_free(cov);
  if (X) gsl_matrix_free(X);
  return status;
}

/* Residuals at the frames and the piecewise Taylor coefficients (4 per
 * interval, at its midpoint) of the spline with B-spline coefficients c. */
static int spline_output(const samples *s, gsl_bspline_workspace *bw, const double *c,
                         const double *breaks, int intervals, double *coef, double *residual) {
  gsl_vector *Bk = gsl_vector_alloc(4);
  gsl_matrix *dB = gsl_matrix_alloc(4, 4);
  if (!Bk || !dB) {
    if (Bk) gsl_vector_free(Bk);
    if (dB) gsl_matrix_free(dB);
    return AB_ERR_NOMEM;
  }
  size_t start, end;
  for (size_t i = 0; i < s->n; i++) {
    gsl_bspline_eval_nonzero(s->t[i], Bk, &start, &end, bw);
    double fit = 0;
    for (size_t q = 0; q < 4; q++) fit += gsl_vector_get(Bk, q) * c[start + q];
    residual[i] = s->y[i] - fit;
  }
  for (int k = 0; k < intervals; k++) {
    gsl_bspline_deriv_eval_nonzero(0.5 * (breaks[k] + breaks[k + 1]), 3, dB, &start, &end, bw);
    double d[4] = {0, 0, 0, 0};
    for (size_t j = 0; j < 4; j++)
      for (int q = 0; q < 4; q++) d[q] += c[start + j] * gsl_matrix_get(dB, j, (size_t)q);
    coef[4 * k + 0] = d[0];
    coef[4 * k + 1] = d[1];
    coef[4 * k + 2] = d[2] / 2.0;
    coef[4 * k + 3] = d[3] / 6.0;
  }
  gsl_matrix_free(dB);
  gsl_vector_free(Bk);
  return AB_OK;
}

/* Fit on the given breaks; fills coef (4 per interval) and residuals. The
 * banded QR first; GSL's dense SVD only when that finds the fit rank-
 * deficient. Against the dense SVD alone, which was 18 % of bench_fit's
 * instructions (O(frames x coefficients^2) for each refinement pass) and
 * held a frames x coefficients matrix (73 MB for a 60 000-frame recording
 * on 0.2 s knots): the same coefficients to rounding. */
static int fit_on_breaks(const samples *s, const double *breaks, int nb, double *coef,
                         double *residual) {
  int intervals = nb - 1;
  size_t ncoef = (size_t)intervals + 3;
  if (s->n < ncoef + 2) return AB_ERR_RECORDING;
  gsl_bspline_workspace *bw = gsl_bspline_alloc(4, (size_t)nb);
  double *c = malloc(ncoef * sizeof *c);
  gsl_vector_const_view bv = gsl_vector_const_view_array(breaks, (size_t)nb);
  int status = AB_ERR_NOMEM;
  if (bw && c) {
    gsl_bspline_knots(&bv.vector, bw);
    status = banded_fit(s, bw, ncoef, c);
    if (status == 1) status = dense_fit(s, bw, ncoef, c);
    if (status == AB_OK) status = spline_output(s, bw, c, breaks, intervals, coef, residual);
  }
  free(c);
  if (bw) gsl_bspline_free(bw);
  return status;
}

/* sigma^2 of a residual from its median absolute value (GSL's
 * quickselect, not a sort: the sort was 7 % of a 60 000-frame fit). */
static double robust_sigma2(const double *residual, size_t n) {
  double *a = malloc(n * sizeof *a);
  if (!a) return NAN;
  for (size_t i = 0; i < n; i++) a[i] = fabs(residual[i]);
  double sigma = 1.4826 * gsl_stats_median(a, 1, n);
  free(a);
  return sigma * sigma;
}

/* Halve every interval (and its neighbours) whose residual is systematic;
 * returns the new number of breaks (nb if none was split). */
static int refine(const samples *s, const double *residual, double min_width, double *breaks,
                  int nb, int cap) {
  int intervals = nb - 1;
  double *sum = calloc((size_t)intervals, sizeof *sum);
  int *count = calloc((size_t)intervals, sizeof *count), *split = calloc((size_t)intervals, sizeof *split);
  int out = nb;
  if (!sum || !count || !split) goto done;
  double sigma2 = robust_sigma2(residual, s->n);
  int k = 0;
  for (size_t i = 0; i < s->n; i++) {
    while (k < intervals - 1 && s->t[i] >= breaks[k + 1]) k++;
    sum[k] += residual[i] * residual[i];
    count[k]++;
  }
  for (k = 0; k < intervals; k++)
    if (count[k] >= 3 && sum[k] / count[k] > 3 * sigma2)
      for (int q = k - 1; q <= k + 1; q++)
        if (q >= 0 && q < intervals && breaks[q + 1] - breaks[q] >= 2 * min_width) split[q] = 1;
  int extra = 0;
  for (k = 0; k < intervals; k++) extra += split[k];
  if (extra == 0 || nb + extra > cap) goto done;
  for (k = intervals - 1; k >= 0; k--) { /* insert midpoints from the back */
    if (!split[k]) continue;
    memmove(&breaks[k + 2], &breaks[k + 1], (size_t)(out - k - 1) * sizeof *breaks);
    breaks[k + 1] = 0.5 * (breaks[k] + breaks[k + 2]);
    out++;
  }
done:
  free(sum), free(count), free(split);
  return out;
}

/* Where a motor reaches its speed (or starts from rest inside the
 * recording) the rotor's acceleration jumps. A cubic on uniform breaks
 * smears the jump over a break interval and leaves a bend in the drive's
 * speed that the ball answers for seconds (on the reference rig: the window
 * at the ramp's end 2.6 times its floor under the true model); halving the
 * interval (refine) only narrows it. A double knot lets the spline's
 * acceleration jump (continuity C1), and its place is found by a scan:
 * every candidate time is fitted and the one with the least residual kept,
 * if it lowers the residual sum of squares by more than KINK_MIN_DROP
 * sigma^2 (two coefficients and a place bought). The scan fits a thinned
 * copy of a long recording, so that its cost stays bounded. */
#define MAX_KINKS SIM_MAX_KINKS
#define KINK_CANDIDATES 100    /* evenly spread, then every frame around the best */
#define KINK_SEARCH_FRAMES 4000
#define KINK_MIN_DROP 30.0

static double sum_sq(const double *r, size_t n) {
  double sum = 0;
  for (size_t i = 0; i < n; i++) sum += r[i] * r[i];
  return sum;
}

/* breaks with a double knot at tk (into out, at most nb + 2 entries): an
 * inner single break closer than min_width moves there, so that no sliver
 * of an interval is left. */
static int single_inner(const double *b, int nb, int k) {
  return k > 0 && k < nb - 1 && b[k - 1] != b[k] && b[k + 1] != b[k];
}

static int with_kink(const double *breaks, int nb, double tk, double min_width, double *out) {
  int m = 0, placed = 0;
  for (int k = 0; k < nb; k++) {
    if (!placed && breaks[k] >= tk) {
      if (m > 0 && tk - out[m - 1] < min_width && single_inner(breaks, nb, k - 1)) m--;
      out[m++] = tk, out[m++] = tk, placed = 1;
      if (breaks[k] - tk < min_width && single_inner(breaks, nb, k)) continue;
    }
    out[m++] = breaks[k];
  }
  return m;
}

static int is_kink(const double *breaks, int nb, double tk, double min_width) {
  for (int k = 1; k < nb; k++)
    if (breaks[k] == breaks[k - 1] && fabs(breaks[k] - tk) < 2 * min_width) return 1;
  return 0;
}

typedef struct kink_scan {
  const samples *s;
  const double *breaks;
  int nb;
  double min_width, *trial, *coef, *residual;
  const sim_spline_opts *o; /* local: only near its kinks */
} kink_scan;

/* Time tk is worth a trial: anywhere, or near a kink the recording had. */
static int in_scope(const kink_scan *k, double tk) {
  if (!k->o->local) return 1;
  for (int j = 0; j < k->o->n_near; j++)
    if (fabs(tk - k->o->near_s[j]) <= SIM_KINK_NEAR_S) return 1;
  return 0;
}

static double rss_at(kink_scan *k, double tk) {
  if (is_kink(k->breaks, k->nb, tk, k->min_width)) return INFINITY;
  int m = with_kink(k->breaks, k->nb, tk, k->min_width, k->trial);
  if (fit_on_breaks(k->s, k->trial, m, k->coef, k->residual) != AB_OK) return INFINITY;
  return sum_sq(k->residual, k->s->n);
}

/* The best place for one more kink and its residual sum of squares. */
static double best_kink(kink_scan *k, double *tk_best) {
  const samples *s = k->s;
  double best = INFINITY;
  size_t stride = s->n > KINK_CANDIDATES ? s->n / KINK_CANDIDATES : 1, at = 0;
  *tk_best = NAN;
  for (size_t i = 2; i + 2 < s->n; i += stride) {
    double rss = in_scope(k, s->t[i]) ? rss_at(k, s->t[i]) : INFINITY;
    if (rss < best) best = rss, at = i;
  }
  if (at == 0) return INFINITY; /* nothing in scope */
  size_t lo = at > stride ? at - stride : 2, hi = at + stride < s->n - 2 ? at + stride : s->n - 2;
  for (size_t i = lo; stride > 1 && i < hi; i++) {
    double rss = rss_at(k, s->t[i]);
    if (rss < best) best = rss, at = i;
  }
  /* the motor's kink falls between frames: golden section between the
   * best frame's neighbours (a frame off is 0.04 s of 6 rad/s^2 at 25 fps) */
  double a = s->t[at - 1], b = s->t[at + 1], g = 0.5 * (sqrt(5.0) - 1);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = rss_at(k, x1), f2 = rss_at(k, x2);
  for (int it = 0; it < 10; it++) { /* the bracket of 2 frames to 1 % of a frame */
    if (f1 < f2) b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = rss_at(k, x1);
    else a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = rss_at(k, x2);
  }
  double tk = f1 < f2 ? x1 : x2, f = fmin(f1, f2);
  *tk_best = f < best ? tk : s->t[at];
  return fmin(f, best);
}

/* Double knots where the acceleration jumps; returns the new break count. */
static int find_kinks(const samples *all, const sim_spline_opts *o, double *breaks, int nb, int cap,
                      double min_width) {
  samples s = *all;
  size_t thin = all->n > KINK_SEARCH_FRAMES ? all->n / KINK_SEARCH_FRAMES + 1 : 1;
  size_t room = all->n / thin + 1;
  double *buf = malloc((3 * room + 5 * (size_t)cap) * sizeof *buf);
  if (!buf) return nb;
  s.t = buf, s.y = buf + room, s.n = 0;
  for (size_t i = 0; i < all->n; i += thin) s.t[s.n] = all->t[i], s.y[s.n] = all->y[i], s.n++;
  double *trial = s.y + room, *coef = trial + cap, *residual = coef + 4 * (size_t)cap;
  kink_scan k = {.s = &s, .breaks = breaks, .min_width = min_width * (double)thin, .trial = trial,
                 .coef = coef, .residual = residual, .o = o};
  int found = 0;
  if (fit_on_breaks(&s, breaks, nb, coef, residual) == AB_OK) {
    double rss = sum_sq(residual, s.n), sigma2 = robust_sigma2(residual, s.n);
    for (; found < MAX_KINKS && nb + 2 <= cap && sigma2 > 0; found++) {
      k.nb = nb;
      double tk, rss_kink = best_kink(&k, &tk);
      if (!((rss - rss_kink) > KINK_MIN_DROP * sigma2)) break;
      nb = with_kink(breaks, nb, tk, k.min_width, trial);
      memcpy(breaks, trial, (size_t)nb * sizeof *breaks);
      rss = rss_kink;
      if (o->kink_s) o->kink_s[found] = tk;
    }
  }
  if (o->n_kinks) *o->n_kinks = found;
  free(buf);
  return nb;
}

/* The stored form has strictly increasing breaks: a double knot's empty
 * interval goes (its neighbours' Taylor coefficients are the spline's on
 * either side of the jump). */
static int drop_empty(double *breaks, double *coef, int nb) {
  int m = 1;
  for (int k = 1; k < nb; k++) {
    if (breaks[k] == breaks[m - 1]) continue;
    memmove(coef + 4 * (m - 1), coef + 4 * (k - 1), 4 * sizeof *coef);
    breaks[m++] = breaks[k];
  }
  return m;
}

int sim_fit_drive_spline(ab_ctx *ctx, size_t n, const double *t, const double *phi,
                         double knot_dt, mdl_drive *drive, double **coef_out) {
  sim_spline_opts o = {.knot_dt = knot_dt, .kinks = 1};
  return sim_fit_spline(ctx, n, t, phi, &o, drive, coef_out);
}

/* The breaks to start from: uniform, then kinks. */
static int first_breaks(const samples *s, const sim_spline_opts *o, double min_width, double *breaks,
                        int intervals, int cap) {
  double t_lo = s->t[0], t_hi = s->t[s->n - 1];
  int nb = intervals + 1;
  for (int k = 0; k < nb; k++) breaks[k] = t_lo + (t_hi - t_lo) * k / intervals;
  if (o->n_kinks) *o->n_kinks = 0;
  return o->kinks ? find_kinks(s, o, breaks, nb, cap, min_width) : nb;
}

/* Fit, and refine where systematic. */
static int fit_refined(ab_ctx *ctx, const samples *s, double min_width, double *breaks, int *nb, int cap,
                       double *coef, double *residual) {
  for (int pass = 0; pass <= MAX_REFINEMENTS; pass++) {
    int status = fit_on_breaks(s, breaks, *nb, coef, residual);
    if (status != AB_OK)
      return ab_fail(ctx, status, "drive spline: least-squares fit on %d intervals failed (%zu frames)", *nb - 1,
                     s->n);
    int grown = pass < MAX_REFINEMENTS ? refine(s, residual, min_width, breaks, *nb, cap) : *nb;
    if (grown == *nb) break;
    *nb = grown;
  }
  return AB_OK;
}

int sim_fit_spline(ab_ctx *ctx, size_t n, const double *t, const double *phi, const sim_spline_opts *o,
                   mdl_drive *drive, double **coef_out) {
  if (!(o->knot_dt > 0)) return ab_fail(ctx, AB_ERR_ARG, "drive spline: knot spacing must be positive");
  samples s = {0, malloc(n * sizeof(double)), malloc(n * sizeof(double))};
  double *residual = malloc(n * sizeof(double));
  if (!s.t || !s.y || !residual) {
    free(s.t), free(s.y), free(residual);
    return ab_fail(ctx, AB_ERR_NOMEM, "drive spline of %zu samples", n);
  }
  for (size_t i = 0; i < n; i++)
    if (isfinite(t[i]) && isfinite(phi[i])) s.t[s.n] = t[i], s.y[s.n] = phi[i], s.n++;
  int status = AB_OK;
  double *block = NULL;
  if (s.n < 8) {
    status = ab_fail(ctx, AB_ERR_RECORDING, "drive spline: %zu valid rotor frames, need at least 8", s.n);
    goto done;
  }
  double t_lo = s.t[0], t_hi = s.t[s.n - 1];
  double min_width = 2.5 * (t_hi - t_lo) / (double)(s.n - 1);
  /* The knot count is computed in double and bounded before it becomes an
   * int: a time column with a huge gap would otherwise overflow 8 * n. */
  double span_knots = ceil((t_hi - t_lo) / o->knot_dt - 1e-9);
  if (!(span_knots <= MAX_INTERVALS)) {
    status = ab_fail(ctx, AB_ERR_RECORDING,
                     "drive spline: %g s of rotor frames at %g s knot spacing would need %.3g "
                     "intervals, more than %d",
                     t_hi - t_lo, o->knot_dt, span_knots, MAX_INTERVALS);
    goto done;
  }
  int intervals = span_knots < 1 ? 1 : (int)span_knots;
  /* one allocation: breaks (cap) then coefficients (4 per interval) */
  size_t cap_n = 8 * (size_t)intervals + 8 + 2 * MAX_KINKS;
  int cap = (int)cap_n;
  block = malloc(5 * cap_n * sizeof *block);
  if (!block) {
    status = ab_fail(ctx, AB_ERR_NOMEM, "drive spline: out of memory for %d intervals", intervals);
    goto done;
  }
  double *breaks = block, *coef = block + cap;
  int nb = first_breaks(&s, o, min_width, breaks, intervals, cap);
  status = fit_refined(ctx, &s, min_width, breaks, &nb, cap, coef, residual);
  if (status != AB_OK) goto done;
  nb = drop_empty(breaks, coef, nb);
  /* coefficients follow the final breaks directly */
  memmove(breaks + nb, coef, (size_t)(4 * (nb - 1)) * sizeof *coef);
  drive->kind = MDL_DRIVE_PIECEWISE;
  drive->n = nb - 1;
  drive->breaks = block;
  drive->coef = block + nb;
  *coef_out = block;
  block = NULL;
done:
  free(block);
  free(s.t), free(s.y), free(residual);
  return status;
}

int sim_smooth_angle(ab_ctx *ctx, size_t n, const double *t, const double *angle,
                     double knot_dt, double *smooth, double *speed, double *accel) {
  mdl_drive spline;
  double *coef = NULL;
  sim_spline_opts o = {.knot_dt = knot_dt}; /* a ball's angle: no kinks sought */
  int status = sim_fit_spline(ctx, n, t, angle, &o, &spline, &coef);
  if (status != AB_OK) return status;
  for (size_t i = 0; i < n; i++) {
    double phi, omega, alpha;
    mdl_drive_eval(&spline, t[i], &phi, &omega, &alpha);
    if (smooth) smooth[i] = phi;
    if (speed) speed[i] = omega;
    if (accel) accel[i] = alpha;
  }
  free(coef);
  return AB_OK;
}
