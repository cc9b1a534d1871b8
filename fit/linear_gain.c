/* linear_gain.c -- what freeing parameters would take off the chi^2,
 * without fitting them (the score test's question, answered by its
 * Gauss-Newton step).
 *
 * At the design's values one simulation with forward sensitivities gives
 * the residual r and its Jacobian J; the linear least-squares problem
 * min |r + J dx|^2 predicts the chi^2 after one step. That is one run
 * where a short fit is tens: the diagnosis ranks every correction family
 * this way and fits only the most promising in full. The step is solved
 * by truncated SVD (GSL), because a family's terms can be nearly collinear
 * with the base parameters.
 */
#include <gsl/gsl_multifit.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "core/design.h"
#include "fit_impl.h"

#define LINEAR_GAIN_SVD_TOL 1e-10 /* relative singular value below which a direction is dropped */

/* chi^2 now and after the Gauss-Newton step, on k residuals. */
static int step_chi2(double *jac, const double *r, size_t k, int np, double *now, double *after) {
  *now = 0;
  for (size_t i = 0; i < k; i++) *now += r[i] * r[i];
  *after = *now;
  if (k <= (size_t)np) return AB_OK; /* no more frames than parameters: nothing to predict */
  gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(k, (size_t)np);
  gsl_vector *y = gsl_vector_alloc(k), *c = gsl_vector_alloc((size_t)np);
  gsl_matrix *cov = gsl_matrix_alloc((size_t)np, (size_t)np);
  if (!w || !y || !c || !cov) {
    gsl_multifit_linear_free(w), gsl_vector_free(y), gsl_vector_free(c), gsl_matrix_free(cov);
    return AB_ERR_NOMEM;
  }
  for (size_t i = 0; i < k; i++) gsl_vector_set(y, i, -r[i]);
  gsl_matrix_view x = gsl_matrix_view_array(jac, k, (size_t)np);
  size_t rank;
  double chisq;
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  if (gsl_multifit_linear_tsvd(&x.matrix, y, LINEAR_GAIN_SVD_TOL, c, cov, &chisq, &rank, w) == GSL_SUCCESS &&
      isfinite(chisq))
    *after = fmin(chisq, *now);
  gsl_set_error_handler(old);
  gsl_multifit_linear_free(w), gsl_vector_free(y), gsl_vector_free(c), gsl_matrix_free(cov);
  return AB_OK;
}

int ab_fit_linear_gain(ab_ctx *ctx, const ab_design *d, const ab_measurement *m, double horizon_s, int n_params,
                       const char *const *names, double *chi2_now, double *chi2_step) {
  if (n_params < 1 || n_params > AB_FIT_MAX_PARAMS)
    return ab_fail(ctx, AB_ERR_ARG, "ab_fit_linear_gain: %d parameters", n_params);
  double scale[AB_FIT_MAX_PARAMS], x[AB_FIT_MAX_PARAMS];
  for (int j = 0; j < n_params; j++) {
    int key = des_key_id(names[j]);
    if (key < 0) return des_fail_unknown(ctx, "ab_fit_linear_gain", names[j]);
    double v = d->value[key];
    scale[j] = v != 0 && isfinite(v) ? fabs(v) : 1.0;
    x[j] = v / scale[j];
  }
  fit_data data;
  fit_eval e;
  memset(&e, 0, sizeof e);
  int status = fit_data_view_default(ctx, d, m, &data);
  if (status != AB_OK) return status;
  status = fit_eval_init(&e, d, &data, n_params, names, scale);
  if (status == AB_OK) status = fit_eval_set_horizon(&e, horizon_s);
  if (status != AB_OK) ab_fail(ctx, status, "%s", ab_ctx_errmsg(e.ctx));
  size_t nr = status == AB_OK ? fit_eval_n_residuals(&e) : 0;
  double *r = nr ? malloc(nr * sizeof *r) : NULL, *jac = nr ? malloc(nr * (size_t)n_params * sizeof *jac) : NULL;
  if (status == AB_OK && (!r || !jac)) status = ab_fail(ctx, AB_ERR_NOMEM, "out of memory: linear gain");
  if (status == AB_OK && fit_eval_residuals(&e, x, r, jac) != 0)
    status = ab_fail(ctx, AB_ERR_SOLVER, "%s", ab_ctx_errmsg(e.ctx));
  if (status == AB_OK && (status = step_chi2(jac, r, nr, n_params, chi2_now, chi2_step)) != AB_OK)
    ab_fail(ctx, status, "out of memory: linear gain");
  free(r);
  free(jac);
  fit_eval_free(&e);
  fit_data_free(&data);
  return status;
}
