/* geometry_tolerance.c -- the part of the parameters' uncertainty that
 * comes from the rig's geometry.
 *
 * A fit takes the design's track radius and ball size as exact; a real
 * rig's are known to a tolerance, and a fitted parameter absorbs the error.
 * On the reference rig with Ekman spin-up, a recording made from a
 * geometry 0.1 % off (ball volume and track radius) put beta_fl 0.14 % off,
 * 9 of the standard errors that noise and drive alone give; from the exact
 * geometry it was 0.1 of them. So each geometry key that is not fitted is
 * moved by its relative tolerance in a plain run at the fitted values (a
 * difference, not a sensitivity: through the stiff contact of two balls the
 * sensitivities of the geometry were far off), and one Gauss-Newton step
 * gives the parameters' change, dx_g = -(J^T J)^-1 J^T (r_g - r). Their
 * outer products, summed (the tolerances taken as independent one-sigma
 * errors), are added to the covariance, as the drive's share is; and
 * what the step leaves of each change is part of a correct model's floor
 * (a recording of n = 3 lobes from a rig 0.1 % off left one positioning
 * window at 2.4 times the drive's floor, p 5e-5; from the exact geometry,
 * none).
 */
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "fit_impl.h"

/* What a camera cannot see of the rig and a fit does not fit by default. */
static const char *const geometry_keys[] = {"ball.track_radius_mm", "ball.diameter_mm", "ball.mass_g"};
#define N_GEOMETRY (int)(sizeof geometry_keys / sizeof geometry_keys[0])

static int fitted(const fit_drive_setup *s, const char *key) {
  for (int j = 0; j < s->n_params; j++)
    if (strcmp(s->names[j], key) == 0) return 1;
  return 0;
}

/* The geometry keys to move: set, non-zero and not fitted; their values.
 * None on a design with several balls: where balls touch, a 0.1 % change of
 * the mass moves their meeting and psi by radians, a Gauss-Newton step of
 * such a change means nothing (on the two-ball spindle it gave beta_fl a
 * standard error of 4-10 %, depending on the step), and only a refit with
 * the geometry moved would tell the parameters' change. */
static int geometry_of(const ab_design *d, const fit_drive_setup *s, const char **names, double *value) {
  int ng = 0;
  ab_ctx *ctx = ab_ctx_create();
  double balls = 1;
  if (ctx && ab_design_get_number(ctx, d, "ball.count", &balls) == AB_OK && balls > 1) {
    ab_ctx_destroy(ctx);
    return 0;
  }
  for (int k = 0; ctx && k < N_GEOMETRY; k++) {
    double v = NAN;
    if (fitted(s, geometry_keys[k]) || ab_design_get_number(ctx, d, geometry_keys[k], &v) != AB_OK) continue;
    if (isfinite(v) && v != 0) names[ng] = geometry_keys[k], value[ng++] = v;
  }
  ab_ctx_destroy(ctx);
  return ng;
}

/* A geometry change whose run is left with more than FIT_FLIP_CHI2
 * sigma^2 per frame after the Gauss-Newton step was not a small change:
 * the run went another way (as a flipped drive-bootstrap replicate). On the
 * reference rig with its support 10 % stiffer than designed and the
 * natural frequency and damping ratio fitted, the track radius 0.1 % up
 * moved psi by radians from the positioning phase on; its step gave mu a
 * standard error of 93 % and a floor of 7.3e4 per frame there (3.3
 * without the geometry), and every model of it was called at its floor.
 * A step of a jump is not the parameters' change: it is left out of the
 * covariance and the floor, and counted (n_geometry_flipped). */

/* cov_geom += dx dx^T for the residual change dr of one key; dev = what
 * the step leaves of dr on ball 0's psi rows. Returns 1 (dev 0, nothing
 * added) where the change flipped the run. */
static int accumulate(const fit_drive_setup *s, const fit_data *data, size_t nr, const double *J, const double *dr,
                      double *cov_geom, double *dev) {
  int np = s->n_params;
  double dx[AB_FIT_MAX_PARAMS], sum = 0;
  fit_gauss_newton_step(np, nr, J, dr, NULL, s->cov_x, dx);
  size_t in_span = 0;
  for (size_t i = 0; i < data->n; i++) {
    size_t row = fit_row(data, i, 0, 0);
    dev[i] = 0;
    if (row >= nr) continue; /* past the fit's span (end_s) */
    double left = dr[row];
    for (int j = 0; j < np; j++) left += J[row * (size_t)np + j] * dx[j];
    dev[i] = isfinite(left) ? left : 0;
    sum += dev[i] * dev[i], in_span++;
  }
  if (sum > FIT_FLIP_CHI2 * (double)in_span) {
    memset(dev, 0, data->n * sizeof *dev);
    return 1;
  }
  for (int i = 0; i < np; i++)
    for (int j = 0; j < np; j++) cov_geom[i * np + j] += dx[i] * dx[j];
  return 0;
}

/* An evaluator of the fitted keys and the geometry's, on the fit's span. */
static int evaluator(fit_eval *e, const ab_design *d, const fit_data *data, int n, const char *const *names,
                     const double *scale, double t_end_s) {
  int status = fit_eval_init(e, d, data, n, names, scale);
  return status == AB_OK ? fit_eval_set_horizon(e, t_end_s) : status;
}

int fit_geometry_covariance(ab_ctx *ctx, const ab_design *d, const fit_data *data, const fit_drive_setup *s,
                            double rel_tol, double *cov_geom, double *applied, double **geom_dev, int *n_geom,
                            int *n_flipped) {
  int np = s->n_params;
  *n_flipped = 0;
  memset(cov_geom, 0, (size_t)(np * np) * sizeof *cov_geom);
  *applied = 0;
  *geom_dev = NULL, *n_geom = 0;
  const char *names[AB_FIT_MAX_PARAMS + N_GEOMETRY];
  double scale[AB_FIT_MAX_PARAMS + N_GEOMETRY], x[AB_FIT_MAX_PARAMS + N_GEOMETRY];
  int ng = rel_tol > 0 ? geometry_of(d, s, names + np, scale + np) : 0;
  if (ng == 0) return AB_OK;
  *applied = rel_tol;
  for (int j = 0; j < np; j++) names[j] = s->names[j], scale[j] = s->scale[j], x[j] = s->x[j];
  for (int k = 0; k < ng; k++) x[np + k] = 1;
  fit_eval e0, eg;
  memset(&eg, 0, sizeof eg);
  int status = evaluator(&e0, d, data, np, names, scale, s->t_end_s);
  if (status == AB_OK) status = evaluator(&eg, d, data, np + ng, names, scale, s->t_end_s);
  size_t nr = status == AB_OK ? fit_eval_n_residuals(&e0) : 0;
  double *r0 = nr ? malloc(nr * sizeof *r0) : NULL, *rg = nr ? malloc(nr * sizeof *rg) : NULL;
  double *J = nr ? malloc(nr * (size_t)np * sizeof *J) : NULL;
  double *dev = nr ? malloc((size_t)ng * data->n * sizeof *dev) : NULL;
  if (status == AB_OK && (!r0 || !rg || !J || !dev)) status = AB_ERR_NOMEM;
  if (status == AB_OK && fit_eval_residuals(&e0, x, r0, J) != 0) status = AB_ERR_FIT;
  for (int k = 0; status == AB_OK && k < ng; k++) {
    x[np + k] = 1 + rel_tol;
    if (fit_eval_residuals(&eg, x, rg, NULL) != 0) status = AB_ERR_FIT;
    x[np + k] = 1;
    for (size_t i = 0; status == AB_OK && i < nr; i++) rg[i] -= r0[i];
    if (status == AB_OK) *n_flipped += accumulate(s, data, nr, J, rg, cov_geom, dev + (size_t)k * data->n);
  }
  if (status == AB_OK) *geom_dev = dev, *n_geom = ng, dev = NULL;
  if (status != AB_OK)
    status = ab_fail(ctx, status, "geometry tolerance: a run at the fitted values failed: %s",
                     eg.ctx ? ab_ctx_errmsg(eg.ctx) : e0.ctx ? ab_ctx_errmsg(e0.ctx) : "out of memory");
  free(r0), free(rg), free(J), free(dev);
  fit_eval_free(&eg);
  fit_eval_free(&e0);
  return status;
}
