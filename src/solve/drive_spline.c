/* drive_spline.c -- the recorded rotor angle, smoothed, as the drive.
 *
 * A least-squares cubic B-spline (GSL's basis, banded QR) through the valid frames, on breaks
 * every knot_dt seconds at first: that averages the camera noise over
 * several frames. A motor that stops accelerating puts a kink in the speed,
 * which a cubic on uniform breaks smears over a break interval, and the
 * smeared drive then biases a fit of the ball. So intervals whose residual
 * is systematic (mean square above 3 sigma^2, sigma robustly from all
 * residuals) are halved, with their neighbours, down to 2.5 frame
 * intervals, until none is. The spline is then stored piecewise (Taylor
 * coefficients at each interval's midpoint), so the right-hand side
 * evaluates it by bisection and one Horner step.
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

/* Halve every interval (and its neighbours) whose residual is systematic;
 * returns the new number of breaks (nb if none was split). */
static int refine(const samples *s, const double *residual, double min_width, double *breaks,
                  int nb, int cap) {
  int intervals = nb - 1;
  double *abs_res = malloc(s->n * sizeof *abs_res);
  double *sum = calloc((size_t)intervals, sizeof *sum);
  int *count = calloc((size_t)intervals, sizeof *count), *split = calloc((size_t)intervals, sizeof *split);
  int out = nb;
  if (!abs_res || !sum || !count || !split) goto done;
  for (size_t i = 0; i < s->n; i++) abs_res[i] = fabs(residual[i]);
  /* the median by selection (GSL's quickselect, reorders abs_res), not a
   * sort: the sort was 7 % of a 60 000-frame fit */
  double sigma = 1.4826 * gsl_stats_median(abs_res, 1, s->n);
  int k = 0;
  for (size_t i = 0; i < s->n; i++) {
    while (k < intervals - 1 && s->t[i] >= breaks[k + 1]) k++;
    sum[k] += residual[i] * residual[i];
    count[k]++;
  }
  for (k = 0; k < intervals; k++)
    if (count[k] >= 3 && sum[k] / count[k] > 3 * sigma * sigma)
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
  free(abs_res), free(sum), free(count), free(split);
  return out;
}

int sim_fit_drive_spline(ab_ctx *ctx, size_t n, const double *t, const double *phi,
                         double knot_dt, mdl_drive *drive, double **coef_out) {
  if (!(knot_dt > 0)) return ab_fail(ctx, AB_ERR_ARG, "drive spline: knot spacing must be positive");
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
  double span_knots = ceil((t_hi - t_lo) / knot_dt - 1e-9);
  if (!(span_knots <= MAX_INTERVALS)) {
    status = ab_fail(ctx, AB_ERR_RECORDING,
                     "drive spline: %g s of rotor frames at %g s knot spacing would need %.3g "
                     "intervals, more than %d",
                     t_hi - t_lo, knot_dt, span_knots, MAX_INTERVALS);
    goto done;
  }
  int intervals = span_knots < 1 ? 1 : (int)span_knots;
  /* one allocation: breaks (cap) then coefficients (4 per interval) */
  size_t cap_n = 8 * (size_t)intervals + 8;
  int cap = (int)cap_n;
  block = malloc(5 * cap_n * sizeof *block);
  if (!block) {
    status = ab_fail(ctx, AB_ERR_NOMEM, "drive spline: out of memory for %d intervals", intervals);
    goto done;
  }
  double *breaks = block, *coef = block + cap;
  int nb = intervals + 1;
  for (int k = 0; k < nb; k++) breaks[k] = t_lo + (t_hi - t_lo) * k / intervals;
  for (int pass = 0; pass <= MAX_REFINEMENTS; pass++) {
    status = fit_on_breaks(&s, breaks, nb, coef, residual);
    if (status != AB_OK) {
      status = ab_fail(ctx, status, "drive spline: least-squares fit on %d intervals failed (%zu frames)",
                       nb - 1, s.n);
      goto done;
    }
    int grown = pass < MAX_REFINEMENTS ? refine(&s, residual, min_width, breaks, nb, cap) : nb;
    if (grown == nb) break;
    nb = grown;
  }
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
  int status = sim_fit_drive_spline(ctx, n, t, angle, knot_dt, &spline, &coef);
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
