/* test_fit_balls.c -- fits that use every ball: beta_fl and mu recovered
 * from synthetic recordings of the two-ball spindle and of a three-ball
 * variant (ball.count=3), starting 30 % off, each within 3 standard errors
 * of the truth (as in test_fit); with more balls the least-squares standard errors are
 * smaller than the same recording's ball 0 alone gives (max_balls = 1). A
 * ball hidden in some frames (another still seen) drops only its own
 * residuals.
 *
 * Run all, or the tests whose indices are given (0 two balls, 1 three
 * balls, 2 hidden frames, 3 a fit not worse than its start), as
 * tests/CMakeLists.txt registers them. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "diagnose/diagnose.h"
#include "fit_helpers.h"

#define BETA 1.5e-3 /* the spindle's own values */
#define MU 1.5e-4

static ab_ctx *ctx;

/* The spindle, with one more setting (or NULL). */
static ab_design *spindle(const char *set) {
  ab_design *d = load_design(ctx, "designs/two-ball-spindle.yaml");
  if (set && ab_design_set_assignment(ctx, d, set) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  return d;
}

/* beta_fl and mu from 30 % off, on the first max_balls balls (0: all). */
static ab_fit *fit_balls(ab_design *d, const ab_recording *rec, int max_balls) {
  set_number(ctx, d, "fluid.beta_fl", 0.7 * BETA);
  set_number(ctx, d, "friction.mu", 1.3 * MU);
  ab_fit_options o;
  ab_fit_options_default(&o);
  o.max_balls = max_balls;
  ab_fit *f = NULL;
  if (ab_fit_run(ctx, d, rec, &o, &f) != AB_OK) fail_msg("fit: %s", ab_ctx_errmsg(ctx));
  return f;
}

/* Each parameter within 3 standard errors; prints the README's numbers. */
static void check_truth(const ab_fit *f, const char *what) {
  const double truth[2] = {BETA, MU};
  ab_fit_summary s;
  ab_fit_get_summary(f, &s);
  printf("%s (%d balls, %ld residuals): ", what, s.n_balls, s.n_residuals);
  for (int j = 0; j < 2; j++) {
    double v = ab_fit_value(f, j), se = ab_fit_stderr(f, j);
    printf("%s = %.6g +- %.2g (%+.2f se) ", ab_fit_param_name(f, j), v, se, (v - truth[j]) / se);
    assert_true(isfinite(se) && se > 0);
    assert_true(fabs(v - truth[j]) <= 3 * se);
  }
  printf("rms %.4g rad (sigma %.4g), %.1f s\n", s.rms_angle_rad, s.sigma_psi_rad, s.wall_time_s);
  for (int k = 0; k < ab_fit_n_balls(f); k++) {
    ab_fit_ball b;
    assert_int_equal(ab_fit_get_ball(f, k, &b), AB_OK);
    printf("    ball %d: rms %.4g rad, sigma %.4g rad, %ld frames\n", k, b.rms_psi_rad, b.sigma_psi_rad, b.n_frames);
    /* each ball's own noise, estimated from its own psi */
    assert_true(fabs(b.sigma_psi_rad / 0.004 - 1) < 0.3);
  }
}

/* Ball 0 alone at the parameters of another fit: one Levenberg-Marquardt
 * step on the whole recording, so that its covariance is taken (nearly) at
 * the same point. On the two-ball spindle psi moves by 80 rad per unit of
 * ln beta_fl where the balls part, so two optima 0.3 % apart in mu have
 * Jacobians different enough that their own covariances do not compare:
 * ball 0 alone at its own optimum gave 4.25e-8 for beta_fl's least-squares
 * error, every ball at theirs 4.83e-8. */
static ab_fit *ball0_at(ab_design *d, const ab_recording *rec, const ab_fit *at) {
  for (int j = 0; j < ab_fit_n_params(at); j++) set_number(ctx, d, ab_fit_param_name(at, j), ab_fit_value(at, j));
  ab_fit_options o;
  ab_fit_options_default(&o);
  o.max_balls = 1;
  o.n_starts = 1;
  o.max_iterations = 1;
  o.first_horizon_s = 1e9;
  o.drive_bootstrap = 0;
  ab_fit *f = NULL;
  if (ab_fit_run(ctx, d, rec, &o, &f) != AB_OK) fail_msg("fit: %s", ab_ctx_errmsg(ctx));
  return f;
}

/* All balls against ball 0 alone of the same recording. */
static void more_balls_than_one(const char *set, int n_balls, unsigned long seed) {
  ab_design *d = spindle(set);
  ab_recording *rec = synthetic(ctx, d, BETA, MU, 0.004, 0, seed);
  assert_int_equal(ab_recording_n_balls(rec), n_balls);
  ab_fit *all = fit_balls(d, rec, 0), *one = fit_balls(d, rec, 1);
  assert_int_equal(ab_fit_n_balls(all), n_balls);
  assert_int_equal(ab_fit_n_balls(one), 1);
  check_truth(all, "every ball");
  check_truth(one, "ball 0 alone");
  /* The camera's noise is each ball's own, so more balls shrink the
   * least-squares part at the same parameters; the drive's share (the
   * bootstrap) comes from the one rotor angle that drives every ball and is
   * not expected to shrink. */
  ab_fit *same = ball0_at(d, rec, all);
  for (int j = 0; j < 2; j++) {
    double ls_all = ab_fit_stderr_least_squares(all, j), ls_one = ab_fit_stderr_least_squares(one, j);
    double ls_same = ab_fit_stderr_least_squares(same, j);
    printf("  %s: standard error %.3g (least squares %.3g) with every ball, %.3g (%.3g) with ball 0 alone; "
           "ratio %.2f (%.2f)\n", ab_fit_param_name(all, j), ab_fit_stderr(all, j), ls_all, ab_fit_stderr(one, j),
           ls_one, ab_fit_stderr(all, j) / ab_fit_stderr(one, j), ls_all / ls_one);
    printf("    least squares of ball 0 alone at every ball's optimum: %.3g, ratio %.2f\n", ls_same, ls_all / ls_same);
    assert_true(ls_all < ls_same);
  }
  ab_fit_destroy(same);
  ab_fit_destroy(all);
  ab_fit_destroy(one);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
}

static void test_two_balls(void **state) {
  (void)state;
  more_balls_than_one(NULL, 2, 301);
}

static void test_three_balls(void **state) {
  (void)state;
  more_balls_than_one("ball.count=3", 3, 302);
}

/* The recording with ball `ball` hidden over frames [lo, hi). */
static ab_recording *hide(const ab_recording *rec, int ball, size_t lo, size_t hi, double *store) {
  size_t n = ab_recording_n_frames(rec);
  memcpy(store, ab_recording_ball_angle_of(rec, ball), n * sizeof *store);
  for (size_t i = lo; i < hi && i < n; i++) store[i] = NAN;
  ab_frames f = {.n = n, .t = ab_recording_time(rec), .rotor_angle = ab_recording_rotor_angle(rec),
                 .ball_angle = ab_recording_ball_angle_of(rec, 0), .n_balls = ab_recording_n_balls(rec)};
  for (int k = 1; k < f.n_balls; k++) f.more_ball_angle[k] = ab_recording_ball_angle_of(rec, k);
  if (ball == 0) f.ball_angle = store;
  else f.more_ball_angle[ball] = store;
  ab_recording *out = NULL;
  if (ab_recording_from_frames(ctx, &f, "hidden frames", &out) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  return out;
}

/* Ball 1 hidden for 4 s once synchronised, ball 0 for 2 s in the run-up
 * (longer through the critical speed, where psi runs at 16 rad/s, and the
 * reader refuses the gap: it cannot tell the turns the ball slipped):
 * the fit still recovers both, and counts each ball's frames. */
static void test_hidden_frames(void **state) {
  (void)state;
  ab_design *d = spindle(NULL);
  ab_recording *rec = synthetic(ctx, d, BETA, MU, 0.004, 0, 303);
  size_t n = ab_recording_n_frames(rec);
  double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
  ab_recording *r1 = hide(rec, 1, 400, 500, a); /* 16 .. 20 s */
  ab_recording *r2 = hide(r1, 0, 75, 125, b);   /* 3 .. 5 s */
  ab_fit *f = fit_balls(d, r2, 0);
  check_truth(f, "ball 1 hidden 16-20 s, ball 0 3-5 s");
  ab_fit_summary s;
  ab_fit_get_summary(f, &s);
  assert_int_equal(s.n_residuals, 2 * (long)n - 100 - 50);
  assert_int_equal(s.n_frames, (long)n); /* some ball is seen in every frame */
  ab_fit_ball b0, b1;
  ab_fit_get_ball(f, 0, &b0), ab_fit_get_ball(f, 1, &b1);
  assert_int_equal(b0.n_frames, (long)n - 50);
  assert_int_equal(b1.n_frames, (long)n - 100);
  const double *r = ab_fit_ball_series(f, 1, AB_FS_PSI_RESIDUAL), *count = ab_fit_series(f, AB_FS_PSI_COUNT);
  assert_true(isnan(r[450]) && isfinite(ab_fit_ball_series(f, 0, AB_FS_PSI_RESIDUAL)[450]));
  assert_true(count[450] == 1 && count[100] == 1 && count[300] == 2);
  ab_fit_destroy(f);
  ab_recording_destroy(r2);
  ab_recording_destroy(r1);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
  free(a), free(b);
}

/* A fit never ends worse on the whole recording than where it started. On
 * the two-ball spindle with a 20 um race eccentricity, psi is so sensitive
 * where the balls approach synchronisation that 1e-6 of the ball mass
 * moves 1/2 chi^2 between 1400 and 4800; started at the optimum of beta,
 * mu and the eccentricity (1/2 chi^2 669) with the unbalance and the ball
 * mass freed as well, the growing windows led the fit into another valley
 * (1459) until the start was checked against the continuation's end.
 * That stretch is the one the diagnosis calls sensitive. */
static void test_not_worse_than_start(void **state) {
  (void)state;
  ab_design *d = spindle("race_eccentricity.enabled=true");
  set_number(ctx, d, "race_eccentricity.eps_um", 20);
  set_number(ctx, d, "race_eccentricity.theta_rad", 4);
  ab_recording *rec = synthetic(ctx, d, BETA, MU, 0.004, 0, 17);
  const double start[] = {1.498897e-3, 1.5081e-4, 300, 5, 19.915, 4.00419};
  ab_fit_options o;
  ab_fit_options_default(&o);
  const char *names[] = {"fluid.beta_fl", "friction.mu", "rotor.unbalance_g_mm", "ball.mass_g",
                         "race_eccentricity.eps_um", "race_eccentricity.theta_rad"};
  o.n_params = 6;
  for (int j = 0; j < 6; j++) o.params[j] = names[j], set_number(ctx, d, names[j], start[j]);
  o.n_starts = 1;
  ab_fit *f = NULL;
  if (ab_fit_run(ctx, d, rec, &o, &f) != AB_OK) fail_msg("fit: %s", ab_ctx_errmsg(ctx));
  ab_fit_summary s;
  ab_fit_get_summary(f, &s);
  printf("1/2 chi^2 %.6g at the start, %.6g at the fit; eccentricity %.4g +- %.2g um\n", s.cost_initial,
         s.cost_final, ab_fit_value(f, 4), ab_fit_stderr(f, 4));
  assert_true(s.cost_final <= s.cost_initial);
  assert_true(fabs(ab_fit_value(f, 4) - 20) <= 3 * ab_fit_stderr(f, 4));
  /* and the diagnosis says where: the approach to nominal speed, whose
   * floor (the drive's share) is many times the camera's noise */
  dx_mismatch m;
  assert_int_equal(dx_locate(ctx, f, 1.5, &m), AB_OK);
  for (int p = 0; p < DX_N_PHASES; p++)
    printf("  %s: floor %.3g per frame%s\n", dx_phase_name(p), m.phase[p].floor_per_frame,
           dx_phase_sensitive(&m.phase[p]) ? ", sensitive" : "");
  assert_true(dx_phase_sensitive(&m.phase[DX_APPROACH]));
  assert_false(dx_phase_sensitive(&m.phase[DX_ACCELERATION]));
  ab_fit_destroy(f);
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

int main(int argc, char **argv) {
  const struct CMUnitTest all[] = {
      cmocka_unit_test(test_two_balls),
      cmocka_unit_test(test_three_balls),
      cmocka_unit_test(test_hidden_frames),
      cmocka_unit_test(test_not_worse_than_start),
  };
  struct CMUnitTest chosen[4];
  size_t n = 0;
  for (size_t i = 0; i < 4; i++) {
    int take = argc <= 1;
    for (int a = 1; a < argc; a++) take |= (size_t)atoi(argv[a]) == i;
    if (take) chosen[n++] = all[i];
  }
  return _cmocka_run_group_tests("test_fit_balls", chosen, n, setup, teardown);
}
