/* drive.c -- a measured rotor drive, built once and borrowed.
 *
 * Fitting the drive spline through a recording's rotor angle is the most
 * expensive preparation of a fit (a least-squares B-spline with kink
 * refinement), and every simulation of that recording needs the same one:
 * every start, stage, candidate effect and scan point of a diagnosis. So
 * the spline is an object of its own, made once per recording (and per
 * bootstrap replicate) and lent to any number of sims.
 */
#include <stdlib.h>

#include "core/ctx.h"
#include "sim_impl.h"

struct ab_drive {
  mdl_drive drive; /* breaks and coef point into block */
  double *block;
  double kink_s[SIM_MAX_KINKS]; /* where its double knots went */
  int n_kinks;
};

static int drive_fit(ab_ctx *ctx, size_t n, const double *t, const double *phi, double knot_dt_s,
                     const ab_drive *like, ab_drive **out) {
  *out = NULL;
  ab_drive *d = calloc(1, sizeof *d);
  if (!d) return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: drive of %zu samples", n);
  sim_spline_opts o = {.knot_dt = knot_dt_s, .kinks = 1, .kink_s = d->kink_s, .n_kinks = &d->n_kinks};
  if (like) o.local = 1, o.n_near = like->n_kinks, o.near_s = like->kink_s;
  int status = sim_fit_spline(ctx, n, t, phi, &o, &d->drive, &d->block);
  if (status != AB_OK) {
    free(d);
    return status;
  }
  *out = d;
  return AB_OK;
}

int ab_drive_from_samples(ab_ctx *ctx, size_t n, const double *t, const double *phi,
                          double knot_dt_s, ab_drive **out) {
  return drive_fit(ctx, n, t, phi, knot_dt_s, NULL, out);
}

int ab_drive_from_samples_like(ab_ctx *ctx, const ab_drive *like, size_t n, const double *t, const double *phi,
                               double knot_dt_s, ab_drive **out) {
  if (!like) {
    *out = NULL;
    return ab_fail(ctx, AB_ERR_ARG, "ab_drive_from_samples_like: NULL drive");
  }
  return drive_fit(ctx, n, t, phi, knot_dt_s, like, out);
}

int ab_drive_n_kinks(const ab_drive *d, double *kink_s) {
  if (!d) return 0;
  for (int j = 0; kink_s && j < d->n_kinks; j++) kink_s[j] = d->kink_s[j];
  return d->n_kinks;
}

void ab_drive_destroy(ab_drive *d) {
  if (!d) return;
  free(d->block);
  free(d);
}

int ab_drive_eval(const ab_drive *d, double t, double *phi, double *omega, double *alpha) {
  if (!d) return AB_ERR_ARG;
  double p, w, a;
  mdl_drive_eval(&d->drive, t, &p, &w, &a);
  if (phi) *phi = p;
  if (omega) *omega = w;
  if (alpha) *alpha = a;
  return AB_OK;
}

int ab_sim_use_drive(ab_sim *sim, const ab_drive *d) {
  if (!sim || !d) return AB_ERR_ARG;
  free(sim->spline_coef); /* a drive the sim owned is replaced */
  sim->spline_coef = NULL;
  sim->drive = d->drive;
  sim->drive.nominal = sim->params.nominal;
  sim->drive.accel = sim->params.accel;
  sim->drive_source = SIM_DRIVE_SAMPLES; /* a measured drive: the design's ramp or profile no more */
  return AB_OK;
}
