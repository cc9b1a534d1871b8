/* test_linear_gain.c -- the Gauss-Newton prediction the diagnosis ranks
 * correction families with (ab_fit_linear_gain): at the truth a step can
 * only fit noise (about one chi^2 unit per parameter); from a start a little
 * off it predicts the chi^2 of the truth; a correction family the recording
 * does not have gains only noise; a lab-fixed term that the recording has
 * (a tilted axis, simulated with the family itself) is predicted to take
 * off most of the misfit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "fit_helpers.h"

#define BETA 720e-6
#define MU 1.5e-4
static const char *const base_params[] = {"fluid.beta_fl", "friction.mu"};

static void gain(recorded_rig *f, int n, const char *const *names, double *now, double *step) {
  assert_int_equal(ab_fit_linear_gain(f->ctx, f->d, f->m, INFINITY, n, names, now, step), AB_OK);
  assert_true(*step <= *now);
}

static void test_truth_and_off(void **state) {
  (void)state;
  recorded_rig f;
  record_rig(&f, NULL, BETA, MU, 0.004, 7);
  double now_truth, step_truth, now, step;
  gain(&f, 2, base_params, &now_truth, &step_truth);
  /* At the truth the residual is the camera's noise and the drive's (the rotor
   * angle's noise through the drive spline, 1.3x in RMS on this rig): two
   * parameters absorb a little of the drive's correlated part, no more. */
  assert_true(now_truth < 2.0 * (double)ab_recording_n_frames(f.rec));
  assert_true(now_truth - step_truth < 0.15 * now_truth);
  set_number(f.ctx, f.d, "fluid.beta_fl", 1.003 * BETA);
  gain(&f, 2, base_params, &now, &step);
  assert_true(now > 3 * now_truth);          /* 0.3 % off is far outside the noise */
  /* one step takes off 98 % of the misfit (the run-up is that nonlinear in beta) */
  assert_true(step < now_truth + 0.02 * (now - now_truth));
  release_rig(&f);
}

static void test_correction_families(void **state) {
  (void)state;
  static const char *const tilted[] = {"correction.family=lab_harmonic", "correction.c1=20", NULL};
  static const char *const names[] = {"fluid.beta_fl", "friction.mu", "correction.c0", "correction.c1",
                                      "correction.c2", "correction.c3"};
  recorded_rig f;
  record_rig(&f, tilted, BETA, MU, 0.004, 7);
  double now, step;
  assert_int_equal(ab_design_set(f.ctx, f.d, "correction.family", "lab_harmonic"), AB_OK);
  gain(&f, 6, names, &now, &step);
  assert_true(now > 10 * ab_recording_n_frames(f.rec));    /* the force is far above the noise */
  assert_true(step < 0.02 * now);                           /* its own family takes off all but the noise */
  assert_int_equal(ab_design_set(f.ctx, f.d, "correction.family", "beta_time"), AB_OK);
  double now_other, step_other;
  gain(&f, 6, names, &now_other, &step_other);
  /* another family leaves far more: most of a smooth misfit is absorbed by
   * anything smooth, so the ranking goes by what is left */
  assert_true(step_other > 1.3 * step);
  release_rig(&f);
}

static void test_no_correction_gains_noise(void **state) {
  (void)state;
  static const char *const names[] = {"fluid.beta_fl", "friction.mu", "correction.c0", "correction.c1",
                                      "correction.c2", "correction.c3"};
  recorded_rig f;
  record_rig(&f, NULL, BETA, MU, 0.004, 7);
  assert_int_equal(ab_design_set(f.ctx, f.d, "correction.family", "lab_harmonic"), AB_OK);
  double now, step;
  gain(&f, 6, names, &now, &step);
  assert_true(now - step < 0.15 * now); /* six parameters on noise */
  release_rig(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_truth_and_off),
      cmocka_unit_test(test_correction_families),
      cmocka_unit_test(test_no_correction_gains_noise),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
