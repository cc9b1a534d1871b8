/* test_fit.c -- beta_fl and mu recovered from synthetic recordings of the
 * reference rig, starting 30 % off: three value pairs at two noise levels,
 * and with 5 % of frames dropped. Each estimate lies within 3 standard
 * errors of the truth and beta_fl within 5 %. A fit on the first half
 * only (end_s) recovers them too, with standard errors no smaller than the
 * whole recording's, and its series still cover every frame. (Recordings
 * are always wrapped to (-pi, pi], as a camera gives them.) */
#include <math.h>
#include <string.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "fit_helpers.h"

static ab_ctx *ctx;

static void recover(double beta, double mu, double noise, double dropout, unsigned long seed) {
  ab_design *d = load_reference(ctx);
  ab_recording *rec = synthetic(ctx, d, beta, mu, noise, dropout, seed);
  ab_fit *f = fit_from_off(ctx, d, rec, beta, mu);
  double truth[2] = {beta, mu};
  ab_fit_summary s;
  ab_fit_get_summary(f, &s);
  printf("beta %.4g mu %.4g noise %.3g dropout %.2g: ", beta, mu, noise, dropout);
  for (int j = 0; j < 2; j++) {
    double v = ab_fit_value(f, j), se = ab_fit_stderr(f, j);
    printf("%s = %.6g +- %.2g (%+.2f se) ", ab_fit_param_name(f, j), v, se, (v - truth[j]) / se);
    assert_true(isfinite(se) && se > 0);
    assert_true(fabs(v - truth[j]) <= 3 * se);
  }
  printf("rms %.4g rad, %ld frames, %.2f s\n", s.rms_angle_rad, s.n_frames, s.wall_time_s);
  assert_true(fabs(ab_fit_value(f, 0) / beta - 1) < 0.05);
  assert_true(s.cost_final < s.cost_initial);
  assert_int_equal(s.n_drive_flipped, 0); /* a smooth model answers the drive's noise smoothly */
  ab_fit_destroy(f);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
}

static void test_reference_pair(void **state) {
  (void)state;
  recover(720e-6, 1.5e-4, 0.004, 0, 101);
  recover(720e-6, 1.5e-4, 0.008, 0, 102);
}

static void test_low_beta_high_mu(void **state) {
  (void)state;
  recover(500e-6, 4e-4, 0.004, 0, 103);
  recover(500e-6, 4e-4, 0.008, 0, 104);
}

static void test_high_beta_low_mu(void **state) {
  (void)state;
  recover(1000e-6, 0.8e-4, 0.004, 0, 105);
  recover(1000e-6, 0.8e-4, 0.008, 0, 106);
}

static void test_dropped_frames(void **state) {
  (void)state;
  recover(720e-6, 1.5e-4, 0.004, 0.05, 107);
}

/* The diagnosis's race (select.c) stops a candidate on a window whose
 * converged cost already exceeds what another reached on the whole
 * recording: that needs a converged stage's cost to bound the final cost
 * from below. Every stage is recorded; then a check that always says stop
 * ends the fit with AB_ERR_FIT, naming the window. */
#define MAX_STAGES 64
typedef struct stage_log {
  int n;
  double cost[MAX_STAGES], horizon_s[MAX_STAGES];
  int converged[MAX_STAGES];
} stage_log;

static int record_stage(void *user, double cost, double horizon_s, int converged) {
  stage_log *log = user;
#pragma omp critical(stage_log)
  if (log->n < MAX_STAGES) {
    log->cost[log->n] = cost, log->horizon_s[log->n] = horizon_s, log->converged[log->n] = converged;
    log->n++;
  }
  return 0;
}

static int always_stop(void *user, double cost, double horizon_s, int converged) {
  (void)user, (void)cost, (void)horizon_s, (void)converged;
  return 1;
}

static void test_stage_costs_bound_the_final(void **state) {
  (void)state;
  ab_design *d = load_reference(ctx);
  ab_recording *rec = synthetic(ctx, d, 720e-6, 1.5e-4, 0.004, 0, 108);
  set_number(ctx, d, "fluid.beta_fl", 0.7 * 720e-6);
  set_number(ctx, d, "friction.mu", 1.3 * 1.5e-4);
  ab_fit_options o;
  ab_fit_options_default(&o);
  o.drive_bootstrap = 0, o.geometry_tolerance = 0;
  stage_log log = {0};
  o.stage_check = record_stage, o.stage_check_user = &log;
  ab_fit *f = NULL;
  assert_int_equal(ab_fit_run(ctx, d, rec, &o, &f), AB_OK);
  ab_fit_summary s;
  ab_fit_get_summary(f, &s);
  int converged = 0;
  for (int k = 0; k < log.n; k++) {
    printf("stage on t <= %5.1f s: cost %10.4g%s\n", log.horizon_s[k], log.cost[k], log.converged[k] ? "" : " (not converged)");
    if (log.converged[k]) converged++, assert_true(log.cost[k] <= s.cost_final * (1 + 1e-9));
  }
  printf("final cost %.6g over %d stages checked, %d converged\n", s.cost_final, log.n, converged);
  assert_true(converged >= 2);
  ab_fit_destroy(f);
  o.stage_check = always_stop;
  assert_int_equal(ab_fit_run(ctx, d, rec, &o, &f), AB_ERR_FIT);
  assert_null(f);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "abandoned"));
  ab_recording_destroy(rec);
  ab_design_destroy(d);
}

/* ab_fit_options.bounds_design: positive parameters bounded to a factor 50
 * of that design's value, not of the start. With beta_fl at 1e-5 there,
 * the truth (720e-6) lies above the bound 5e-4: the fit ends on it and
 * says so; from the same start without it, it stays free. */
static void test_bounds_around_a_design(void **state) {
  (void)state;
  ab_design *d = load_reference(ctx), *centre = load_reference(ctx);
  ab_recording *rec = synthetic(ctx, d, 720e-6, 1.5e-4, 0.004, 0, 109);
  set_number(ctx, d, "fluid.beta_fl", 0.7 * 720e-6);
  set_number(ctx, centre, "fluid.beta_fl", 1e-5);
  ab_fit_options o;
  ab_fit_options_default(&o);
  o.drive_bootstrap = 0, o.geometry_tolerance = 0, o.n_starts = 1;
  o.bounds_design = centre;
  ab_fit *f = NULL;
  assert_int_equal(ab_fit_run(ctx, d, rec, &o, &f), AB_OK);
  printf("bounded around 1e-5: beta_fl %.6g, at bound %d\n", ab_fit_value(f, 0), ab_fit_at_bound(f, 0));
  assert_true(ab_fit_at_bound(f, 0));
  assert_true(fabs(ab_fit_value(f, 0) / 5e-4 - 1) < 1e-6);
  ab_fit_destroy(f);
  o.bounds_design = NULL;
  assert_int_equal(ab_fit_run(ctx, d, rec, &o, &f), AB_OK);
  printf("bounded around the start: beta_fl %.6g, at bound %d\n", ab_fit_value(f, 0), ab_fit_at_bound(f, 0));
  assert_false(ab_fit_at_bound(f, 0));
  assert_true(fabs(ab_fit_value(f, 0) / 720e-6 - 1) < 0.05);
  ab_fit_destroy(f);
  ab_recording_destroy(rec);
  ab_design_destroy(centre);
  ab_design_destroy(d);
}

static void test_first_half_only(void **state) {
  (void)state;
  ab_design *d = load_reference(ctx);
  ab_recording *rec = synthetic(ctx, d, 720e-6, 1.5e-4, 0.004, 0, 110);
  ab_fit_options o;
  ab_fit_options_default(&o);
  o.n_starts = 1;
  /* the geometry's share grows where psi is sensitive, after the span
   * (beta_fl +- 1.6e-6 on the whole with it, 9.9e-8 on the first half):
   * without it the whole recording must know more than its half */
  o.geometry_tolerance = 0;
  ab_fit *whole = NULL, *half = NULL;
  assert_int_equal(ab_fit_run(ctx, d, rec, &o, &whole), AB_OK);
  o.end_s = 12.5;
  assert_int_equal(ab_fit_run(ctx, d, rec, &o, &half), AB_OK);
  double truth[2] = {720e-6, 1.5e-4};
  for (int j = 0; j < 2; j++) {
    double v = ab_fit_value(half, j), se = ab_fit_stderr(half, j), se_whole = ab_fit_stderr(whole, j);
    printf("t <= 12.5 s: %s = %.6g +- %.2g (%+.2f se; the whole: +- %.2g)\n", ab_fit_param_name(half, j), v, se,
           (v - truth[j]) / se, se_whole);
    assert_true(isfinite(se) && fabs(v - truth[j]) <= 3 * se);
    assert_true(se >= 0.9 * se_whole); /* less data: no better known (0.9 for the bootstrap's own noise) */
  }
  assert_int_equal(ab_fit_n_series(half), ab_fit_n_series(whole));
  const double *t = ab_fit_series(half, AB_FS_T), *psi = ab_fit_series(half, AB_FS_PSI_FIT);
  size_t n = ab_fit_n_series(half);
  assert_true(t[n - 1] > 20 && isfinite(psi[n - 1])); /* the model run on past end_s */
  o.end_s = 0.5; /* under 1 s of recording: refused */
  ab_fit *none = NULL;
  assert_int_equal(ab_fit_run(ctx, d, rec, &o, &none), AB_ERR_ARG);
  ab_fit_destroy(whole), ab_fit_destroy(half);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
}

static int setup(void **state) {
  (void)state;
  ctx = ab_ctx_create();
  return ctx ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  ab_ctx_destroy(ctx);
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reference_pair),
      cmocka_unit_test(test_low_beta_high_mu),
      cmocka_unit_test(test_high_beta_low_mu),
      cmocka_unit_test(test_dropped_frames),
      cmocka_unit_test(test_stage_costs_bound_the_final),
      cmocka_unit_test(test_bounds_around_a_design),
      cmocka_unit_test(test_first_half_only),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
