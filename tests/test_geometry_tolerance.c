/* test_geometry_tolerance.c -- the geometry's share of the standard error
 * covers what a geometry error does to the fit: a recording of the
 * reference rig made with the track radius 0.1 % larger than the design's
 * moves beta_fl by many of the standard errors that noise and drive give,
 * and by less than 3 of the geometry's share at a 0.1 % tolerance (which is
 * then most of the total); with the tolerance off the share is 0 and the
 * fit is otherwise the same. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>

#include "fit_helpers.h"

static ab_fit *fit_with(ab_ctx *ctx, ab_design *d, const ab_recording *rec, double tolerance) {
  set_number(ctx, d, "fluid.beta_fl", 720e-6);
  set_number(ctx, d, "friction.mu", 1.5e-4);
  ab_fit_options o;
  ab_fit_options_default(&o);
  o.n_starts = 1;
  o.geometry_tolerance = tolerance;
  ab_fit *f = NULL;
  assert_int_equal(ab_fit_run(ctx, d, rec, &o, &f), AB_OK);
  return f;
}

static void test_radius_error_is_covered(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = load_reference(ctx);
  double radius;
  ab_design_get_number(ctx, d, "ball.track_radius_mm", &radius);
  set_number(ctx, d, "ball.track_radius_mm", 1.001 * radius);
  ab_recording *rec = synthetic(ctx, d, 720e-6, 1.5e-4, 0.004, 0, 4242);
  set_number(ctx, d, "ball.track_radius_mm", radius);
  ab_fit *off = fit_with(ctx, d, rec, 0), *on = fit_with(ctx, d, rec, 1e-3);
  double shift = ab_fit_value(off, 0) - 720e-6, se_off = ab_fit_stderr(off, 0);
  double se_geom = ab_fit_stderr_geometry(on, 0), se_on = ab_fit_stderr(on, 0);
  ab_fit_summary s;
  ab_fit_get_summary(on, &s);
  printf("beta_fl shift %.3g; standard error %.3g without the tolerance (%.1f of them), geometry's share %.3g "
         "(%.2f of it), total %.3g\n", shift, se_off, shift / se_off, se_geom, shift / se_geom, se_on);
  assert_true(fabs(shift) > 5 * se_off);
  assert_true(fabs(shift) < 3 * se_geom);
  assert_true(se_geom > 0.9 * se_on && se_on > se_geom);
  assert_true(ab_fit_stderr_geometry(off, 0) == 0);
  assert_true(fabs(ab_fit_value(on, 0) - ab_fit_value(off, 0)) < 1e-3 * se_off); /* the same optimum */
  assert_true(s.geometry_tolerance == 1e-3);
  ab_fit_destroy(off);
  ab_fit_destroy(on);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_radius_error_is_covered)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
