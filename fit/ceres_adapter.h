/* ceres_adapter.h -- bounded nonlinear least squares with covariance, by
 * Ceres, behind a C interface (Ceres's own C API has no bounds, no
 * covariance and no summary). No C++ type crosses this header; every
 * exception is caught inside and turned into a status and message.
 */
#ifndef AB_FIT_CERES_ADAPTER_H
#define AB_FIT_CERES_ADAPTER_H

#ifdef __cplusplus
extern "C" {
#endif

#define FIT_MAX_PARAMS 16

/* Residuals r (n_residuals) at x, and if jacobian != NULL the row-major
 * n_residuals x n_params matrix dr/dx. Return 0, or non-zero to make the
 * solver treat x as infeasible (the step is rejected). */
typedef int (*fit_residual_fn)(void *user, const double *x, double *residuals, double *jacobian);

enum fit_loss { FIT_LOSS_NONE, FIT_LOSS_HUBER, FIT_LOSS_CAUCHY };

typedef struct fit_problem {
  int n_params, n_residuals;
  const double *lower, *upper; /* bounds on x, n_params each */
  fit_residual_fn residuals;
  void *user;
  int loss;                    /* enum fit_loss */
  double loss_scale;           /* in residual units (residuals are in sigmas) */
  int max_iterations;
  double function_tolerance, parameter_tolerance, gradient_tolerance;
  int want_covariance;         /* 0: skip the covariance (its Jacobian costs a simulation) */
  /* Optional: why the last failed call of residuals failed (e.g. CVODES's
   * flag and time), appended to the message when Ceres gives up, so the
   * reason is not lost behind "Residual and Jacobian evaluation failed". */
  const char *(*last_failure)(void *user);
} fit_problem;

typedef struct fit_outcome {
  double cost_initial, cost_final; /* Ceres cost: 1/2 sum rho(r^2) */
  int iterations;
  int converged;                   /* Ceres reported convergence */
  int covariance_ok;               /* covariance below is valid */
  double covariance[FIT_MAX_PARAMS * FIT_MAX_PARAMS]; /* of x, row-major */
  int unresolved[FIT_MAX_PARAMS];  /* 1: moves along a direction the Jacobian does not resolve;
                                      its variance is left out of covariance (not known) */
  char message[512];               /* Ceres's termination message, or the error */
} fit_outcome;

/* Minimise from x (updated in place). Returns 0 on a solve that ran (check
 * converged), -1 when Ceres refused the problem or threw (message set). */
int fit_ceres_solve(const fit_problem *p, double *x, fit_outcome *out);

#ifdef __cplusplus
}
#endif
#endif
