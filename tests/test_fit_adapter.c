/* test_fit_adapter.c -- the least-squares covariance of fit_ceres_solve on
 * linear problems, where it is (A'A)^-1 exactly: against GSL's
 * gsl_multifit_linear on a basis as ill-conditioned as a correction's
 * powers of t beside a parameter a hundred thousand times larger (the
 * pseudo-inverse of A'A drops such directions and reports them as known),
 * and on two equal columns, which must be marked unresolved while the
 * third parameter keeps the variance of the problem without the copy. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>

#include <gsl/gsl_multifit.h>

#include "fit/ceres_adapter.h"

#define N_ROWS 400
#define N_COLS 5

typedef struct linear_problem {
  int n_cols;
  double a[N_ROWS][N_COLS], b[N_ROWS];
} linear_problem;

static int linear_residuals(void *user, const double *x, double *r, double *jac) {
  const linear_problem *lp = user;
  for (int i = 0; i < N_ROWS; i++) {
    r[i] = -lp->b[i];
    for (int j = 0; j < lp->n_cols; j++) {
      r[i] += lp->a[i][j] * x[j];
      if (jac) jac[i * lp->n_cols + j] = lp->a[i][j];
    }
  }
  return 0;
}

/* A column of 1e5 and t .. t^4 on [0, 1], data from a known x plus a
 * deterministic wiggle (the residual's size does not enter (A'A)^-1). */
static void fill_powers(linear_problem *lp) {
  lp->n_cols = N_COLS;
  for (int i = 0; i < N_ROWS; i++) {
    double t = (double)i / (N_ROWS - 1);
    lp->a[i][0] = 1e5;
    for (int j = 1; j < N_COLS; j++) lp->a[i][j] = pow(t, j);
    lp->b[i] = 3e5 - 50 * t + 1e-3 * sin(37.0 * i);
  }
}

static void solve(linear_problem *lp, double *x, fit_outcome *out) {
  double lower[N_COLS], upper[N_COLS];
  for (int j = 0; j < lp->n_cols; j++) x[j] = 0, lower[j] = -1e12, upper[j] = 1e12;
  fit_problem p = {.n_params = lp->n_cols, .n_residuals = N_ROWS, .lower = lower, .upper = upper,
                   .residuals = linear_residuals, .user = lp, .want_covariance = 1};
  assert_int_equal(fit_ceres_solve(&p, x, out), 0);
  assert_true(out->covariance_ok);
}

/* Variances of x by GSL (SVD of the column-scaled A, its own path; the
 * weighted form, whose covariance is (A'WA)^-1 unscaled by the residual). */
static void gsl_variances(const linear_problem *lp, int n_cols, double *var) {
  gsl_matrix *a = gsl_matrix_alloc(N_ROWS, (size_t)n_cols), *cov = gsl_matrix_alloc((size_t)n_cols, (size_t)n_cols);
  gsl_vector *b = gsl_vector_alloc(N_ROWS), *c = gsl_vector_alloc((size_t)n_cols), *wt = gsl_vector_alloc(N_ROWS);
  gsl_vector_set_all(wt, 1.0);
  gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(N_ROWS, (size_t)n_cols);
  for (int i = 0; i < N_ROWS; i++) {
    gsl_vector_set(b, (size_t)i, lp->b[i]);
    for (int j = 0; j < n_cols; j++) gsl_matrix_set(a, (size_t)i, (size_t)j, lp->a[i][j]);
  }
  double chi2;
  assert_int_equal(gsl_multifit_wlinear(a, wt, b, c, cov, &chi2, w), 0);
  for (int j = 0; j < n_cols; j++) var[j] = gsl_matrix_get(cov, (size_t)j, (size_t)j);
  gsl_multifit_linear_free(w), gsl_matrix_free(a), gsl_matrix_free(cov), gsl_vector_free(b), gsl_vector_free(c), gsl_vector_free(wt);
}

static void test_ill_conditioned_powers(void **state) {
  (void)state;
  static linear_problem lp;
  fill_powers(&lp);
  double x[N_COLS], var[N_COLS];
  fit_outcome out;
  solve(&lp, x, &out);
  gsl_variances(&lp, N_COLS, var);
  for (int j = 0; j < N_COLS; j++) {
    double se = sqrt(out.covariance[j * N_COLS + j]), want = sqrt(var[j]);
    fprintf(stderr, "x%d = %.6g: se %.6g (GSL %.6g)\n", j, x[j], se, want);
    assert_false(out.unresolved[j]);
    assert_true(fabs(se - want) <= 1e-6 * want);
  }
  /* the powers trade against each other: t^4's coefficient is known to
   * tens, not to the 1e-3 of the data's wiggle */
  assert_true(sqrt(out.covariance[4 * N_COLS + 4]) > 5);
}

static void test_equal_columns_unresolved(void **state) {
  (void)state;
  static linear_problem lp, reduced;
  fill_powers(&lp);
  lp.n_cols = 3;
  for (int i = 0; i < N_ROWS; i++) lp.a[i][2] = lp.a[i][1];
  reduced = lp, reduced.n_cols = 2;
  double x[N_COLS], var[N_COLS];
  fit_outcome out;
  solve(&lp, x, &out);
  assert_false(out.unresolved[0]);
  assert_true(out.unresolved[1] && out.unresolved[2]);
  gsl_variances(&reduced, 2, var);
  double se0 = sqrt(out.covariance[0]);
  fprintf(stderr, "equal columns: se of x0 %.6g (without the copy %.6g)\n", se0, sqrt(var[0]));
  assert_true(fabs(se0 - sqrt(var[0])) <= 1e-6 * sqrt(var[0]));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ill_conditioned_powers),
      cmocka_unit_test(test_equal_columns_unresolved),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
