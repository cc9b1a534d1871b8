/* test_mark_delay.c -- a recording whose rotor angle is taken late
 * (rotor.mark_delay_ms: an encoder and a camera on separate clocks).
 * `record` writes the rotor's angle of delay before each frame; a fit
 * compares the recording's psi with the model's plus the ball's speed
 * times the delay (fit_recorded_psi). Both must agree: a fit of beta_fl,
 * mu and the delay recovers a 2 ms delay within three standard errors,
 * and the fitted psi at nominal speed stands ahead of the model's by
 * Omega_nom x 2 ms. Fitted without the delay, the same recording misses
 * by far more than the noise. */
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
#define DELAY_MS 2.0

static ab_fit *fit_of(recorded_rig *f, int with_delay) {
  ab_fit_options o;
  ab_fit_options_default(&o);
  static const char *const names[] = {"fluid.beta_fl", "friction.mu", "rotor.mark_delay_ms"};
  o.n_params = with_delay ? 3 : 2;
  memcpy(o.params, names, sizeof names);
  ab_fit *fit = NULL;
  assert_int_equal(ab_fit_run_prepared(f->ctx, f->d, f->m, &o, &fit), AB_OK);
  return fit;
}

static void test_delay_recovered(void **state) {
  (void)state;
  static const char *const late[] = {"rotor.mark_delay_ms=2", NULL};
  recorded_rig f;
  record_rig(&f, late, BETA, MU, 0.004, 31);
  ab_fit *without = fit_of(&f, 0);
  ab_fit_summary s0;
  assert_int_equal(ab_fit_get_summary(without, &s0), AB_OK);
  ab_fit *fit = fit_of(&f, 1);
  ab_fit_summary s;
  assert_int_equal(ab_fit_get_summary(fit, &s), AB_OK);
  int k = ab_fit_param_index(fit, "rotor.mark_delay_ms"), b = ab_fit_param_index(fit, "fluid.beta_fl");
  double delay = ab_fit_value(fit, k), se = ab_fit_stderr(fit, k);
  printf("delay %.4f +- %.4f ms (truth %.1f); beta_fl %.6g +- %.2g; RMS psi %.4f rad, %.4f without the delay\n",
         delay, se, DELAY_MS, ab_fit_value(fit, b), ab_fit_stderr(fit, b), s.rms_angle_rad, s0.rms_angle_rad);
  assert_true(isfinite(se) && se > 0 && fabs(delay - DELAY_MS) < 3 * se);
  assert_true(fabs(ab_fit_value(fit, b) - BETA) < 3 * ab_fit_stderr(fit, b));
  assert_true(s.rms_angle_rad < 1.3 * 0.004); /* the camera's noise and the drive's */
  assert_true(s0.rms_angle_rad > 3 * 0.004); /* 2 ms at 75 rad/s is 0.15 rad */
  /* at the last frame (synchronous running) the fitted psi is the model's
   * plus the ball's speed times the delay */
  const double *psi_fit = ab_fit_series(fit, AB_FS_PSI_FIT);
  size_t last = ab_fit_n_series(fit) - 1;
  ab_sim *sim = NULL;
  assert_int_equal(ab_sim_create(f.ctx, ab_fit_design(fit), &sim), AB_OK);
  assert_int_equal(ab_sim_run(sim), AB_OK);
  size_t n = ab_sim_n_samples(sim);
  double model_psi = ab_sim_ball_psi(sim, 0)[n - 1], speed = ab_sim_ball_speed(sim, 0)[n - 1];
  printf("last frame: fitted psi %.5f, model psi %.5f + %.2f rad/s x %.4f ms\n", psi_fit[last], model_psi, speed, delay);
  assert_true(fabs(psi_fit[last] - (model_psi + speed * 1e-3 * delay)) < 2e-3);
  ab_sim_destroy(sim);
  ab_fit_destroy(fit);
  ab_fit_destroy(without);
  release_rig(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_delay_recovered)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
