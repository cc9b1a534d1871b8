/* cost.c -- the cost of designs against a prepared recording, without a
 * fit: one simulation per point (no sensitivities), for scans. A scan of
 * many points runs them all on one evaluator, setting only the scanned
 * numbers between runs (ab_sim_set_value): the design is validated and the
 * solver memory made once. */
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "core/design.h"
#include "fit_impl.h"

int fit_data_view_default(ab_ctx *ctx, const ab_design *d, const ab_measurement *m, fit_data *data) {
  double start[AB_MAX_BALLS];
  int n = fit_start_psi(ctx, d, start);
  if (n < 0) return n;
  int used = fit_balls_used(ctx, m, n, 0);
  return used < 0 ? used : fit_data_view(ctx, m, -1, used, start, data);
}

static double cost_of(fit_eval *e, double *r) {
  if (fit_eval_residuals(e, NULL, r, NULL) != 0) return NAN;
  double cost = 0;
  for (size_t i = 0; i < fit_eval_n_residuals(e); i++) cost += 0.5 * r[i] * r[i];
  return cost;
}

int ab_fit_cost_points(ab_ctx *ctx, const ab_design *d, const ab_measurement *m, double horizon_s, int n_keys,
                       const char *const *keys, size_t n_points, const double *points, double *costs) {
  fit_data data;
  fit_eval e;
  memset(&e, 0, sizeof e);
  for (size_t k = 0; k < n_points; k++) costs[k] = NAN;
  int status = fit_data_view_default(ctx, d, m, &data);
  if (status != AB_OK) return status;
  status = fit_eval_init(&e, d, &data, 0, NULL, NULL);
  if (status == AB_OK) status = fit_eval_set_horizon(&e, horizon_s);
  if (status != AB_OK) ab_fail(ctx, status, "%s", ab_ctx_errmsg(e.ctx));
  size_t nr = status == AB_OK ? fit_eval_n_residuals(&e) : 0;
  double *r = nr ? malloc(nr * sizeof *r) : NULL;
  if (status == AB_OK && !r) status = ab_fail(ctx, AB_ERR_NOMEM, "out of memory: residuals");
  for (size_t k = 0; status == AB_OK && k < n_points; k++) {
    int ok = 1;
    for (int j = 0; j < n_keys && ok; j++) ok = ab_sim_set_value(e.sim, keys[j], -1, points[k * (size_t)n_keys + j]) == AB_OK;
    if (ok) costs[k] = cost_of(&e, r); /* a point the model refuses stays NAN */
  }
  free(r);
  fit_eval_free(&e);
  fit_data_free(&data);
  return status;
}

int ab_fit_cost_prepared(ab_ctx *ctx, const ab_design *d, const ab_measurement *m, double horizon_s, double *cost) {
  fit_data data;
  fit_eval e;
  memset(&e, 0, sizeof e);
  *cost = NAN;
  int status = fit_data_view_default(ctx, d, m, &data);
  if (status != AB_OK) return status;
  status = fit_eval_init(&e, d, &data, 0, NULL, NULL);
  if (status == AB_OK) status = fit_eval_set_horizon(&e, horizon_s);
  size_t nr = status == AB_OK ? fit_eval_n_residuals(&e) : 0;
  double *r = nr ? malloc(nr * sizeof *r) : NULL;
  if (status == AB_OK && !r) status = ab_fail(ctx, AB_ERR_NOMEM, "out of memory: residuals");
  if (status == AB_OK && isnan(*cost = cost_of(&e, r)))
    status = ab_fail(ctx, AB_ERR_SOLVER, "%s", ab_ctx_errmsg(e.ctx));
  free(r);
  fit_eval_free(&e);
  fit_data_free(&data);
  return status;
}

int ab_fit_cost(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, double horizon_s, double knot_dt_s,
                double *cost) {
  ab_measurement *m = NULL;
  int status = ab_measurement_prepare(ctx, rec, knot_dt_s > 0 ? knot_dt_s : 1.0, 0, &m);
  if (status == AB_OK) status = ab_fit_cost_prepared(ctx, d, m, horizon_s, cost);
  ab_measurement_destroy(m);
  return status;
}
