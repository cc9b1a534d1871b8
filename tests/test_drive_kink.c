/* test_drive_kink.c -- the drive spline follows a motor that stops
 * accelerating: on the reference rig's ramp (6 rad/s^2 to 70 rad/s, nominal
 * at 11.667 s) through 0.004 rad of camera noise at 25 fps, the spline's
 * speed stays within 0.05 rad/s of the ramp's at every frame (0.005 RMS;
 * on uniform breaks alone it is 0.1 at the kink), its
 * acceleration jumps from 6 to 0 within one frame of the kink, and a
 * recording without a kink (a steady ramp) gets none (its acceleration
 * stays 6 everywhere). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "autobal.h"

#define FPS 25.0
#define N 625
#define ALPHA 6.0
#define NOMINAL 70.0

static double ramp_angle(double t, double t_kink) {
  return t < t_kink ? 0.5 * ALPHA * t * t : 0.5 * ALPHA * t_kink * t_kink + NOMINAL * (t - t_kink);
}

static ab_drive *noisy_drive(ab_ctx *ctx, double t_kink, unsigned long seed) {
  double t[N], phi[N];
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  for (int i = 0; i < N; i++) t[i] = (i + 1) / FPS, phi[i] = ramp_angle(t[i], t_kink) + gsl_ran_gaussian(rng, 0.004);
  gsl_rng_free(rng);
  ab_drive *d = NULL;
  assert_int_equal(ab_drive_from_samples(ctx, N, t, phi, 1.0, &d), AB_OK);
  return d;
}

static double worst_speed_error(const ab_drive *d, double t_kink, double *rms) {
  double worst = 0, at = 0, sum = 0;
  for (int i = 0; i < N; i++) {
    double t = (i + 1) / FPS, omega;
    ab_drive_eval(d, t, NULL, &omega, NULL);
    double e = fabs(omega - (t < t_kink ? ALPHA * t : NOMINAL));
    sum += e * e;
    if (e > worst) worst = e, at = t;
  }
  *rms = sqrt(sum / N);
  print_message("  rms %.4f rad/s, worst at %.2f s\n", *rms, at);
  return worst;
}

static void test_kink_found(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  double t_kink = NOMINAL / ALPHA;
  for (unsigned long seed = 1; seed <= 4; seed++) {
    ab_drive *d = noisy_drive(ctx, t_kink, seed);
    double rms, err = worst_speed_error(d, t_kink, &rms), before, after;
    ab_drive_eval(d, t_kink - 1.5 / FPS, NULL, NULL, &before);
    ab_drive_eval(d, t_kink + 1.5 / FPS, NULL, NULL, &after);
    print_message("seed %lu: worst speed error %.4f rad/s, alpha %.3f -> %.3f rad/s^2\n", seed, err, before, after);
    assert_true(err < 0.05 && rms < 0.005); /* on uniform breaks alone: 0.0996 and 0.0067 (seed 1) */
    assert_true(fabs(before - ALPHA) < 0.3 && fabs(after) < 0.3);
    ab_drive_destroy(d);
  }
  ab_ctx_destroy(ctx);
}

static void test_no_kink_on_a_steady_ramp(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  for (unsigned long seed = 1; seed <= 4; seed++) {
    ab_drive *d = noisy_drive(ctx, INFINITY, seed);
    double worst = 0;
    for (int i = 3; i < N - 3; i++) {
      double alpha;
      ab_drive_eval(d, (i + 1) / FPS, NULL, NULL, &alpha);
      worst = fmax(worst, fabs(alpha - ALPHA));
    }
    print_message("seed %lu: steady ramp, worst acceleration error %.3f rad/s^2\n", seed, worst);
    assert_true(worst < 0.5);
    ab_drive_destroy(d);
  }
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_kink_found), cmocka_unit_test(test_no_kink_on_a_steady_ramp)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
