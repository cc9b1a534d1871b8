/* test_drive_kink.c -- the drive spline follows a motor that stops
 * accelerating: on the reference rig's ramp (6 rad/s^2 to 70 rad/s, nominal
 * at 11.667 s) through 0.004 rad of camera noise at 25 fps, the spline's
 * speed stays within 0.05 rad/s of the ramp's at every frame (0.005 RMS;
 * on uniform breaks alone it is 0.1 at the kink), its
 * acceleration jumps from 6 to 0 within one frame of the kink, and a
 * recording without a kink (a steady ramp) gets none (its acceleration
 * stays 6 everywhere). A bootstrap replicate's spline, made with kinks
 * sought only near the recording's, is the full scan's. */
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

static void noisy_samples(double t_kink, unsigned long seed, double *t, double *phi) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  for (int i = 0; i < N; i++) t[i] = (i + 1) / FPS, phi[i] = ramp_angle(t[i], t_kink) + gsl_ran_gaussian(rng, 0.004);
  gsl_rng_free(rng);
}

static ab_drive *noisy_drive(ab_ctx *ctx, double t_kink, unsigned long seed) {
  double t[N], phi[N];
  noisy_samples(t_kink, seed, t, phi);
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

/* A bootstrap replicate (the recording with noise added again) made like
 * the recording (kinks sought within a second of its kinks) gets the
 * kinks the full scan gives it, to a hundredth of a frame, and a spline
 * that agrees with the full scan's; made like a drive without kinks, it
 * gets none. */
static void test_replicate_like_recording(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  double t_kink = NOMINAL / ALPHA;
  for (unsigned long seed = 1; seed <= 4; seed++) {
    ab_drive *rec = noisy_drive(ctx, t_kink, seed), *full = NULL, *like = NULL, *steady = NULL, *none = NULL;
    double t[N], phi[N], noise[N], k_rec[4], k_full[4], k_like[4];
    noisy_samples(t_kink, seed, t, phi);
    noisy_samples(0, 1000 + seed, t, noise); /* the ramp at t_kink = 0 is NOMINAL t: noise is what is left */
    for (int i = 0; i < N; i++) phi[i] += noise[i] - NOMINAL * t[i];
    assert_int_equal(ab_drive_from_samples(ctx, N, t, phi, 1.0, &full), AB_OK);
    assert_int_equal(ab_drive_from_samples_like(ctx, rec, N, t, phi, 1.0, &like), AB_OK);
    int n_rec = ab_drive_n_kinks(rec, k_rec), n_full = ab_drive_n_kinks(full, k_full);
    int n_like = ab_drive_n_kinks(like, k_like);
    print_message("seed %lu: kinks recording %d (%.3f s), replicate full scan %d (%.3f s), like %d (%.3f s)\n", seed,
                  n_rec, k_rec[0], n_full, k_full[0], n_like, k_like[0]);
    assert_true(n_rec >= 1 && n_like == n_full);
    for (int j = 0; j < n_full; j++) assert_true(fabs(k_like[j] - k_full[j]) < 0.01 / FPS);
    double worst = 0;
    for (int i = 0; i < N; i++) {
      double w_full, w_like;
      ab_drive_eval(full, t[i], NULL, &w_full, NULL);
      ab_drive_eval(like, t[i], NULL, &w_like, NULL);
      worst = fmax(worst, fabs(w_full - w_like));
    }
    assert_true(worst < 1e-6);
    steady = noisy_drive(ctx, INFINITY, seed);
    assert_int_equal(ab_drive_from_samples_like(ctx, steady, N, t, phi, 1.0, &none), AB_OK);
    assert_int_equal(ab_drive_n_kinks(steady, NULL), 0);
    assert_int_equal(ab_drive_n_kinks(none, NULL), 0);
    ab_drive_destroy(rec), ab_drive_destroy(full), ab_drive_destroy(like);
    ab_drive_destroy(steady), ab_drive_destroy(none);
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
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_kink_found), cmocka_unit_test(test_no_kink_on_a_steady_ramp),
                                     cmocka_unit_test(test_replicate_like_recording)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
