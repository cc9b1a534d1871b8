/* test_fit_covariance.c -- the reported standard error is right: over 20
 * noise seeds the spread of the beta_fl estimates matches the mean reported
 * standard error within a factor of 1.5 (and so does mu's). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "fit_helpers.h"

#define SEEDS 20

static void test_spread_matches_stderr(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  double est[2][SEEDS], se[2][SEEDS];
  for (int s = 0; s < SEEDS; s++) {
    ab_design *d = load_reference(ctx);
    ab_recording *rec = synthetic(ctx, d, 720e-6, 1.5e-4, 0.004, 0, 2000 + (unsigned long)s);
    ab_fit *f = fit_from_off(ctx, d, rec, 720e-6, 1.5e-4);
    for (int j = 0; j < 2; j++) est[j][s] = ab_fit_value(f, j), se[j][s] = ab_fit_stderr(f, j);
    ab_fit_destroy(f);
    ab_recording_destroy(rec);
    ab_design_destroy(d);
  }
  for (int j = 0; j < 2; j++) {
    double mean = 0, var = 0, se_mean = 0;
    for (int s = 0; s < SEEDS; s++) mean += est[j][s] / SEEDS, se_mean += se[j][s] / SEEDS;
    for (int s = 0; s < SEEDS; s++) var += (est[j][s] - mean) * (est[j][s] - mean) / (SEEDS - 1);
    double ratio = sqrt(var) / se_mean;
    printf("%s: mean %.6g, spread %.3g, mean reported stderr %.3g, ratio %.2f\n",
           j ? "friction.mu" : "fluid.beta_fl", mean, sqrt(var), se_mean, ratio);
    assert_true(ratio > 1 / 1.5 && ratio < 1.5);
  }
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_spread_matches_stderr)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
