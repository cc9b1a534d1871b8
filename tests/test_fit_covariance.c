/* test_fit_covariance.c -- the reported standard error is right: over 20
 * noise seeds the spread of the beta_fl estimates matches the mean reported
 * standard error within a factor of 1.5 (and so does mu's). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>

#include "fit_helpers.h"

#define SEEDS 20

static void test_spread_matches_stderr(void **state) {
  (void)state;
  double est[2][SEEDS], se[2][SEEDS];
  int failed = 0;
  /* the seeds in parallel, one thread each (cmocka's asserts stay outside) */
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : failed)
  for (int s = 0; s < SEEDS; s++) {
    ab_ctx *ctx = ab_ctx_create();
    ab_design *d = load_reference(ctx);
    ab_recording *rec = synthetic(ctx, d, 720e-6, 1.5e-4, 0.004, 0, 2000 + (unsigned long)s);
    /* from the truth, one start: the spread tested is the optimum's, and
     * the path to it (fit_from_off's 30 % and five starts, tested in
     * test_fit) only costs time here */
    ab_fit_options o;
    ab_fit_options_default(&o);
    o.n_starts = 1;
    o.n_threads = 1;
    o.geometry_tolerance = 0; /* these recordings have the design's geometry exactly */
    ab_fit *f = NULL;
    if (ab_fit_run(ctx, d, rec, &o, &f) != AB_OK) {
      fprintf(stderr, "seed %d: %s\n", s, ab_ctx_errmsg(ctx));
      failed++;
    }
    for (int j = 0; j < 2; j++) est[j][s] = f ? ab_fit_value(f, j) : NAN, se[j][s] = f ? ab_fit_stderr(f, j) : NAN;
    ab_fit_destroy(f);
    ab_recording_destroy(rec);
    ab_design_destroy(d);
    ab_ctx_destroy(ctx);
  }
  assert_int_equal(failed, 0);
  for (int j = 0; j < 2; j++) {
    double mean = 0, var = 0, se_mean = 0;
    for (int s = 0; s < SEEDS; s++) mean += est[j][s] / SEEDS, se_mean += se[j][s] / SEEDS;
    for (int s = 0; s < SEEDS; s++) var += (est[j][s] - mean) * (est[j][s] - mean) / (SEEDS - 1);
    double ratio = sqrt(var) / se_mean;
    printf("%s: mean %.6g, spread %.3g, mean reported stderr %.3g, ratio %.2f\n",
           j ? "friction.mu" : "fluid.beta_fl", mean, sqrt(var), se_mean, ratio);
    assert_true(ratio > 1 / 1.5 && ratio < 1.5);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_spread_matches_stderr)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
