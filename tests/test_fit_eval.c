/* test_fit_eval.c -- a fit evaluator hands its last run of each kind out
 * again, bit for bit, and never answers a cost from a run with
 * sensitivities (those take other steps); with more parameters than a fit
 * has (the geometry tolerance's evaluator) the kept point must still fit:
 * a fixed array of AB_FIT_MAX_PARAMS overflowed there (a crash in the
 * anisotropic-support diagnosis). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "fit/fit_impl.h"
#include "fit_helpers.h"

#define N_MANY 19 /* more than AB_FIT_MAX_PARAMS (16) */

static const char *const many[N_MANY] = {
    "fluid.beta_fl", "friction.mu", "rotor.unbalance_g_mm", "ball.mass_g", "correction.c0", "correction.c1",
    "correction.c2", "correction.c3", "correction.c4", "correction.c5", "correction.c6", "correction.c7",
    "ball.track_radius_mm", "ball.diameter_mm", "rotor.mass_kg", "rotor.natural_frequency_rad_s",
    "rotor.damping_ratio", "fluid.volume_ml", "fluid.density_kg_m3"};

typedef struct fixture {
  ab_ctx *ctx;
  ab_design *d;
  ab_recording *rec;
  ab_measurement *m;
  fit_data data;
} fixture;

static int setup(void **state) {
  fixture *f = calloc(1, sizeof *f);
  f->ctx = ab_ctx_create();
  f->d = load_reference(f->ctx);
  set_number(f->ctx, f->d, "drive.end_s", 14);
  f->rec = synthetic(f->ctx, f->d, 720e-6, 1.5e-4, 0.004, 0, 11);
  if (ab_measurement_prepare(f->ctx, f->rec, 1.0, 0, &f->m) != AB_OK ||
      fit_data_view_default(f->ctx, f->d, f->m, &f->data) != AB_OK)
    return -1;
  *state = f;
  return 0;
}

static int teardown(void **state) {
  fixture *f = *state;
  fit_data_free(&f->data);
  ab_measurement_destroy(f->m);
  ab_recording_destroy(f->rec);
  ab_design_destroy(f->d);
  ab_ctx_destroy(f->ctx);
  free(f);
  return 0;
}

/* An evaluator of the first n keys at the design's values (x = 1). */
static void eval_init(fixture *f, fit_eval *e, int n, double *scale, double *x) {
  for (int j = 0; j < n; j++) {
    double v = NAN;
    if (ab_design_get_number(f->ctx, f->d, many[j], &v) != AB_OK || isnan(v)) v = 0; /* the corrections */
    ab_ctx_clear(f->ctx);
    scale[j] = v != 0 ? fabs(v) : 1.0, x[j] = v / scale[j];
  }
  assert_int_equal(fit_eval_init(e, f->d, &f->data, n, many, scale), AB_OK);
  assert_int_equal(fit_eval_set_horizon(e, 14), AB_OK);
}

static void test_more_parameters_than_a_fit(void **state) {
  fixture *f = *state;
  fit_eval e;
  double scale[N_MANY], x[N_MANY];
  eval_init(f, &e, N_MANY, scale, x);
  size_t n = fit_eval_n_residuals(&e);
  double *r1 = malloc(n * sizeof *r1), *r2 = malloc(n * sizeof *r2);
  assert_int_equal(fit_eval_residuals(&e, x, r1, NULL), 0);
  assert_int_equal(fit_eval_residuals(&e, x, r2, NULL), 0);
  assert_int_equal(e.n_sims, 1);
  assert_int_equal(e.n_reused, 1);
  assert_memory_equal(r1, r2, n * sizeof *r1);
  x[N_MANY - 1] *= 1.001; /* another point: simulated */
  assert_int_equal(fit_eval_residuals(&e, x, r2, NULL), 0);
  assert_int_equal(e.n_sims, 2);
  free(r1), free(r2);
  fit_eval_free(&e);
}

static void test_kinds_kept_apart(void **state) {
  fixture *f = *state;
  fit_eval e;
  double scale[4], x[4];
  eval_init(f, &e, 4, scale, x);
  size_t n = fit_eval_n_residuals(&e);
  double *r = malloc(n * sizeof *r), *r_plain = malloc(n * sizeof *r), *J1 = malloc(4 * n * sizeof *J1),
         *J2 = malloc(4 * n * sizeof *J2);
  assert_int_equal(fit_eval_residuals(&e, x, r, J1), 0);
  assert_int_equal(fit_eval_residuals(&e, x, r, J2), 0); /* the same Jacobian, kept */
  assert_int_equal(e.n_sims, 1);
  assert_memory_equal(J1, J2, 4 * n * sizeof *J1);
  assert_int_equal(fit_eval_residuals(&e, x, r_plain, NULL), 0); /* a cost: its own run */
  assert_int_equal(e.n_sims, 2);
  assert_int_equal(fit_eval_residuals(&e, x, r, NULL), 0); /* kept */
  assert_int_equal(e.n_sims, 2);
  assert_memory_equal(r, r_plain, n * sizeof *r);
  assert_int_equal(fit_eval_residuals(&e, x, r, J2), 0); /* the Jacobian's run is still kept */
  assert_int_equal(e.n_sims, 2);
  assert_memory_equal(J1, J2, 4 * n * sizeof *J1);
  fit_eval_forget(&e);
  assert_int_equal(fit_eval_residuals(&e, x, r, NULL), 0);
  assert_int_equal(e.n_sims, 3);
  assert_memory_equal(r, r_plain, n * sizeof *r); /* a run gives the same bits again */
  free(r), free(r_plain), free(J1), free(J2);
  fit_eval_free(&e);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_more_parameters_than_a_fit),
                                     cmocka_unit_test(test_kinds_kept_apart)};
  return cmocka_run_group_tests(tests, setup, teardown);
}
