/* drive.c -- evaluation of the ramp and of the piecewise-cubic drive. */
#include "drive.h"

#include <math.h>

double mdl_drive_t_nominal(const mdl_drive *d) { return d->nominal / d->accel; }

static void ramp(const mdl_drive *d, double t, double *phi, double *omega, double *alpha) {
  double t_n = mdl_drive_t_nominal(d);
  if (t <= 0) {
    *phi = 0, *omega = 0, *alpha = t < 0 ? 0 : d->accel;
  } else if (t < t_n) {
    *phi = 0.5 * d->accel * t * t, *omega = d->accel * t, *alpha = d->accel;
  } else {
    *phi = 0.5 * d->accel * t_n * t_n + d->nominal * (t - t_n);
    *omega = d->nominal, *alpha = 0;
  }
}

/* The interval i < n with breaks[i] <= t < breaks[i + 1] (the first or
 * the last one outside the breaks): guessed from t's place between the
 * first and the last break, exact for uniform breaks, then a galloping
 * search from the guess, so a recording's drive refined in a few places
 * costs a few comparisons. A bisection over all breaks was 6 % of a fit
 * of a 60 000-frame recording (its drive has thousands of intervals). */
static int find_interval(const mdl_drive *d, double t) {
  const double *b = d->breaks;
  const int n = d->n;
  double span = b[n] - b[0];
  int lo = span > 0 && t > b[0] ? (int)fmin((t - b[0]) / span * n, n - 1) : 0, hi;
  if (lo == 0 || b[lo] <= t) { /* search up: lo holds, hi = lo + 1, 2, 4 ... */
    int step = 1;
    for (hi = lo + 1; hi < n && b[hi] <= t; step *= 2) lo = hi, hi = lo + 2 * step;
    if (hi > n) hi = n;
  } else { /* search down */
    int step = 1;
    for (hi = lo, lo = hi - 1; lo > 0 && b[lo] > t; step *= 2) hi = lo, lo = hi - 2 * step;
    if (lo < 0) lo = 0;
  }
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (b[mid] <= t) lo = mid; else hi = mid;
  }
  return lo;
}

static void piecewise(const mdl_drive *d, double t, double *phi, double *omega, double *alpha) {
  /* Outside the breaks the end pieces are extended: the solver may step a
   * little past the last frame before interpolating back. */
  int lo = find_interval(d, t);
  const double *c = d->coef + 4 * lo;
  double s = t - 0.5 * (d->breaks[lo] + d->breaks[lo + 1]);
  *phi = c[0] + s * (c[1] + s * (c[2] + s * c[3]));
  *omega = c[1] + s * (2 * c[2] + s * 3 * c[3]);
  *alpha = 2 * c[2] + 6 * c[3] * s;
}

void mdl_drive_eval(const mdl_drive *d, double t, double *phi, double *omega, double *alpha) {
  if (d->kind == MDL_DRIVE_RAMP) ramp(d, t, phi, omega, alpha);
  else piecewise(d, t, phi, omega, alpha);
}
