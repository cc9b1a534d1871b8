/* test_correction_fit.c -- a coupling that changes during the run
 * (beta_time) fitted beside beta_fl itself: the family is zero at the
 * start, so beta_fl is the coupling there and no direction of the
 * coefficients is beta_fl's. With the six B-splines, which sum to one, a
 * warming fluid's coefficients came out at +-7e4 % each and beta_fl's
 * standard error with them. Here the recording's coupling falls by up to
 * 22 % over the run from a beta_fl 5 % above the design's; the fit starts
 * at the design's values with no correction. beta_fl, mu and the three
 * terms that begin with the run (B1-B3) must come back within three
 * standard errors, beta_fl's below 1 %. The last two begin at 8.3 and
 * 16.7 s and weigh most once the ball has synchronised, where the fluid
 * turns with the rotor and the balls and its coupling moves nothing: the
 * recording need not resolve them (B5 ran to its bound, +1000 %). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "fit_helpers.h"

#define BETA 720e-6
#define MU 1.5e-4
#define N_TERMS 5

static const double coefficient_pct[N_TERMS] = {-5, -10, -15, -20, -22};

/* The fit's design: the family on, no correction yet. */
static void set_family(recorded_rig *f) {
  assert_int_equal(ab_design_set(f->ctx, f->d, "correction.family", "beta_time"), AB_OK);
  for (int j = 0; j < N_TERMS; j++) {
    char key[32];
    snprintf(key, sizeof key, "correction.c%d", j);
    set_number(f->ctx, f->d, key, 0.0);
  }
}

static void test_warming_beside_beta(void **state) {
  (void)state;
  static const char *const warming[] = {"correction.family=beta_time", "correction.c0=-5", "correction.c1=-10",
                                        "correction.c2=-15", "correction.c3=-20", "correction.c4=-22", NULL};
  recorded_rig f;
  record_rig(&f, warming, 1.05 * BETA, MU, 0.004, 21);
  set_family(&f);
  ab_fit_options o;
  ab_fit_options_default(&o);
  static const char *const names[] = {"fluid.beta_fl", "friction.mu", "correction.c0", "correction.c1",
                                      "correction.c2", "correction.c3", "correction.c4"};
  o.n_params = 7;
  memcpy(o.params, names, sizeof names);
  ab_fit *fit = NULL;
  assert_int_equal(ab_fit_run_prepared(f.ctx, f.d, f.m, &o, &fit), AB_OK);
  const double truth[] = {1.05 * BETA, MU, coefficient_pct[0], coefficient_pct[1], coefficient_pct[2],
                          coefficient_pct[3], coefficient_pct[4]};
  for (int i = 0; i < 5; i++) {
    int k = ab_fit_param_index(fit, names[i]);
    assert_true(k >= 0);
    double v = ab_fit_value(fit, k), se = ab_fit_stderr(fit, k);
    printf("%-16s %12.6g +- %-10.3g truth %12.6g (%+.1f se)\n", names[i], v, se, truth[i], (v - truth[i]) / se);
    assert_true(ab_fit_resolved(fit, k) && isfinite(se) && se > 0);
    assert_true(fabs(v - truth[i]) < 3 * se);
    if (i >= 2) assert_true(se < 15.0); /* percent of beta_fl, not 7e4 */
  }
  int b = ab_fit_param_index(fit, "fluid.beta_fl");
  assert_true(ab_fit_stderr(fit, b) < 0.01 * ab_fit_value(fit, b));
  ab_fit_destroy(fit);
  release_rig(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_warming_beside_beta)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
