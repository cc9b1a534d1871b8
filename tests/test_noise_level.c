/* test_noise_level.c -- the angle noise a fit weights by and judges the
 * floor against is read from the recording (fit_noise_sigma: the median
 * absolute fourth difference over runs of five frames at the frame
 * interval). Frames a camera drops must not move the frame interval: with
 * the first interval taken as the frame's, a 50 fps recording whose second
 * frame was missing found no run at 0.06 s, read its noise as 0 and judged
 * the true model 5e6 times its floor. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "fit/fit_impl.h"

#define N_FRAMES 60000 /* 20 min at 50 fps: the estimate's spread is then 1-2 % */
#define FPS 50.0
#define SIGMA 0.002

/* A smooth run-up angle plus white noise, frames kept with probability
 * keep (the first two frames: kept, dropped). Returns the frames kept. */
static size_t recording(double keep, double *t, double *y) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 17);
  size_t n = 0;
  for (size_t i = 0; i < N_FRAMES; i++) {
    double ti = i / FPS, noise = gsl_ran_gaussian(rng, SIGMA);
    int kept = i == 0 || (i > 1 && gsl_rng_uniform(rng) < keep);
    if (!kept) continue;
    t[n] = ti;
    y[n++] = 0.5 * 3.0 * ti * ti / (1 + ti / 20) + 0.3 * sin(0.7 * ti) + noise;
  }
  gsl_rng_free(rng);
  return n;
}

/* jitter: timestamps moved by up to this, in s (well inside the 1e-3
 * frame tolerance) */
static void assert_noise(double keep, double jitter_s) {
  double *t = malloc(N_FRAMES * sizeof *t), *y = malloc(N_FRAMES * sizeof *y);
  assert_non_null(t);
  assert_non_null(y);
  size_t n = recording(keep, t, y);
  for (size_t i = 0; i < n; i++) t[i] += jitter_s * sin(3.0 * i);
  double sigma = fit_noise_sigma(n, t, y);
  /* MAD of the fourth differences: about 6.4 % spread on 625 runs, so
   * under 2 % on the 60 000 x keep^5 runs here; 6 % is 3 of those */
  assert_true(fabs(sigma / SIGMA - 1) < 0.06);
  free(t), free(y);
}

/* only the second frame missing: the first interval is two frames */
static void second_dropped(void **state) {
  (void)state;
  assert_noise(1.0, 0);
}

/* 20 % dropped, the second frame among them: a third of the runs remain */
static void a_fifth_dropped(void **state) {
  (void)state;
  assert_noise(0.8, 0);
}

/* half dropped: 3 % of the runs remain, still over a thousand */
static void half_dropped(void **state) {
  (void)state;
  assert_noise(0.5, 0);
}

/* Timestamps with jitter well inside the tolerance still make runs. */
static void jittered_times(void **state) {
  (void)state;
  assert_noise(0.8, 1e-7);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(second_dropped),
      cmocka_unit_test(a_fifth_dropped),
      cmocka_unit_test(half_dropped),
      cmocka_unit_test(jittered_times),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
