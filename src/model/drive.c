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

static void piecewise(const mdl_drive *d, double t, double *phi, double *omega, double *alpha) {
  /* Outside the breaks the end pieces are extended: the solver may step a
   * little past the last frame before interpolating back. */
  int lo = 0, hi = d->n; /* breaks[lo] <= t < breaks[hi], by bisection */
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (d->breaks[mid] <= t) lo = mid; else hi = mid;
  }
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
