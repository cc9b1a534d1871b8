/* test_floor_tail.c -- the tail of a weighted sum of chi-squares (plus a
 * normal) that judges a stretch's chi^2 against its floor, against sums
 * whose distribution is known in closed form. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>
#include <gsl/gsl_cdf.h>

#include "diagnose/diagnose.h"

static void check_rel(double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * want)) fail_msg("tail %.10g, expected %.10g (rel %.2g)", got, want, rel);
}

/* One term: the chi-square itself, into the far tail. */
static void plain_chi_square(void **state) {
  (void)state;
  dx_chi2_mix q;
  assert_int_equal(dx_mix_init(&q, 4), 0);
  dx_mix_add(&q, 1, 25);
  const double x[] = {5, 25, 45, 60, 75};
  for (int i = 0; i < 5; i++) check_rel(dx_mix_tail(&q, x[i]), gsl_cdf_chisq_Q(x[i], 25), 1e-6);
  dx_mix_free(&q);
}

/* sum_j a_j chi2_2 with distinct a_j is a sum of exponentials of means
 * m_j = 2 a_j: P(Q > x) = sum_j prod_(l != j) m_j / (m_j - m_l) e^(-x / m_j). */
static void sum_of_exponentials(void **state) {
  (void)state;
  dx_chi2_mix q;
  const double a[] = {3.0, 2.0, 1.5, 1.0, 0.7, 0.5};
  assert_int_equal(dx_mix_init(&q, 6), 0);
  for (int j = 0; j < 6; j++) dx_mix_add(&q, a[j], 2);
  const double x[] = {2, 10, 20, 40, 80};
  for (int i = 0; i < 5; i++) {
    double want = 0;
    for (int j = 0; j < 6; j++) {
      double c = 1;
      for (int l = 0; l < 6; l++)
        if (l != j) c *= a[j] / (a[j] - a[l]);
      want += c * exp(-x[i] / (2 * a[j]));
    }
    check_rel(dx_mix_tail(&q, x[i]), want, 1e-6);
  }
  dx_mix_free(&q);
}

/* An exponential of mean m (2 chi2_2 / 2 ...) plus a normal of sd s is the
 * exponentially modified Gaussian: P(Q > x) = Q(x / s) +
 * exp(-x / m + s^2 / 2 m^2) Phi(x / s - s / m). */
static void exponential_and_normal(void **state) {
  (void)state;
  dx_chi2_mix q;
  assert_int_equal(dx_mix_init(&q, 4), 0);
  double m = 4.0, s = 1.5;
  dx_mix_add(&q, m / 2, 2);
  q.normal_var = s * s;
  const double x[] = {0.5, 4, 12, 30, 50};
  for (int i = 0; i < 5; i++) {
    double want = gsl_cdf_ugaussian_Q(x[i] / s) + exp(-x[i] / m + s * s / (2 * m * m)) * gsl_cdf_ugaussian_P(x[i] / s - s / m);
    check_rel(dx_mix_tail(&q, x[i]), want, 1e-6);
  }
  dx_mix_free(&q);
}

/* The case it was built for: 25 frames of noise and one direction of the
 * drive's share with mean 5.2 (its weight). At chi^2 = 85 the scaled
 * chi-square of the same two moments says 1e-4; the sum's own tail,
 * P(chi2_25 + 5.2 chi2_1 > 85), is ten times that (by the convolution
 * integral over chi2_1, done here by a fine midpoint rule). */
static void one_long_direction(void **state) {
  (void)state;
  dx_chi2_mix q;
  assert_int_equal(dx_mix_init(&q, 4), 0);
  dx_mix_add(&q, 1, 25), dx_mix_add(&q, 5.2, 1);
  double x = 85, want = 0;
  int steps = 400000;
  for (int i = 0; i < steps; i++) { /* u = sqrt(chi2_1) on [0, 12]: P = E[Q_25(x - 5.2 u^2)] */
    double u = (i + 0.5) * 12.0 / steps, rest = x - 5.2 * u * u;
    double q25 = rest > 0 ? gsl_cdf_chisq_Q(rest, 25) : 1.0;
    want += q25 * 2 * exp(-u * u / 2) / sqrt(2 * M_PI) * 12.0 / steps;
  }
  double got = dx_mix_tail(&q, x);
  check_rel(got, want, 1e-4);
  double var = dx_mix_var(&q), mean = dx_mix_mean(&q), g = var / (2 * mean);
  assert_true(got > 5 * gsl_cdf_chisq_Q(x / g, 2 * mean * mean / var));
  dx_mix_free(&q);
}

/* Gram eigenvalues: a rank-one Gram matrix v v' gives one term |v|^2. */
static void rank_one_gram(void **state) {
  (void)state;
  dx_chi2_mix q;
  assert_int_equal(dx_mix_init(&q, 8), 0);
  double v[3] = {1, 2, -2}, gram[9];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) gram[a * 3 + b] = v[a] * v[b];
  assert_int_equal(dx_mix_add_gram(&q, 3, gram, 0.5), 0);
  assert_int_equal(q.n, 1);
  assert_true(fabs(q.weight[0] - 4.5) < 1e-12);
  dx_mix_free(&q);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(plain_chi_square),   cmocka_unit_test(sum_of_exponentials),
      cmocka_unit_test(exponential_and_normal), cmocka_unit_test(one_long_direction),
      cmocka_unit_test(rank_one_gram),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
