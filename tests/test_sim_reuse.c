/* test_sim_reuse.c -- one ab_sim run many times gives, bit for bit, what a
 * fresh sim gives: the solver memory kept between runs (CVodeReInit,
 * CVodeSensReInit, re-created when the state size or the sensitivity count
 * changes, order restored after the restart at synchronisation) carries
 * nothing over; and ab_sim_set_value, which checks one key
 * and rebuilds the model lazily, gives the same runs as
 * ab_design_set_number + ab_sim_update, which validate the whole design. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "fit_helpers.h"

/* A short run-up (past the kink, into synchronisation) to keep this fast. */
static ab_design *short_reference(ab_ctx *ctx) {
  ab_design *d = load_reference(ctx);
  set_number(ctx, d, "drive.end_s", 14);
  set_number(ctx, d, "solver.output_dt_s", 0.05);
  return d;
}

static void assert_same_run(const ab_sim *a, const ab_sim *b, int n_sens) {
  size_t n = ab_sim_n_samples(a);
  assert_true(n > 0);
  assert_int_equal(n, ab_sim_n_samples(b));
  for (int c = 0; c < AB_N_COLUMNS; c++)
    assert_memory_equal(ab_sim_column(a, c), ab_sim_column(b, c), n * sizeof(double));
  if (n_sens > 0) {
    assert_memory_equal(ab_sim_sens_psi(a), ab_sim_sens_psi(b), n * (size_t)n_sens * sizeof(double));
    assert_memory_equal(ab_sim_sens_ball_speed(a), ab_sim_sens_ball_speed(b),
                        n * (size_t)n_sens * sizeof(double));
  }
  ab_metrics ma, mb;
  ab_sim_metrics(a, &ma);
  ab_sim_metrics(b, &mb);
  assert_int_equal(ma.steps, mb.steps);
  assert_int_equal(ma.rhs_evals, mb.rhs_evals);
  assert_true(ma.sync_delay_s == mb.sync_delay_s);
}

/* Run a fresh sim of d with these sensitivities and compare with reused. */
static int settle = 0; /* ab_sim_set_settled_restart of the fresh sims */

static void assert_as_fresh(ab_ctx *ctx, const ab_design *d, ab_sim *reused, int n_sens,
                            const char *const *keys) {
  ab_sim *fresh = NULL;
  assert_int_equal(ab_sim_create(ctx, d, &fresh), AB_OK);
  assert_int_equal(ab_sim_set_settled_restart(fresh, settle), AB_OK);
  assert_int_equal(ab_sim_set_sensitivity(fresh, n_sens, keys), AB_OK);
  assert_int_equal(ab_sim_set_sensitivity(reused, n_sens, keys), AB_OK);
  if (ab_sim_run(fresh) != AB_OK || ab_sim_run(reused) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  assert_same_run(fresh, reused, n_sens);
  ab_sim_destroy(fresh);
}

static void test_reused_solver_equals_fresh(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = short_reference(ctx);
  ab_sim *sim = NULL;
  assert_int_equal(ab_sim_create(ctx, d, &sim), AB_OK);
  const char *two[] = {"fluid.beta_fl", "friction.mu"}, *one[] = {"ball.track_radius_mm"};
  assert_as_fresh(ctx, d, sim, 0, NULL);
  assert_as_fresh(ctx, d, sim, 0, NULL);     /* re-armed, same size */
  assert_as_fresh(ctx, d, sim, 2, two);      /* sensitivities switched on */
  assert_as_fresh(ctx, d, sim, 2, two);      /* CVodeSensReInit */
  assert_as_fresh(ctx, d, sim, 1, one);      /* another count: re-initialised */
  assert_as_fresh(ctx, d, sim, 0, NULL);     /* switched off again */
  /* the bushing adds two states: the memory is re-created */
  set_number(ctx, d, "bushing_viscoelastic.enabled", 1);
  set_number(ctx, d, "bushing_viscoelastic.stiffness2_n_m", 2000);
  assert_int_equal(ab_sim_update(sim, d), AB_OK);
  assert_as_fresh(ctx, d, sim, 2, two);
  set_number(ctx, d, "bushing_viscoelastic.enabled", 0);
  assert_int_equal(ab_sim_update(sim, d), AB_OK);
  assert_as_fresh(ctx, d, sim, 1, one);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

/* A whole run-up: the run restarts at low order once the ball has settled
 * (integrate.c), and the next run must start at full order again. */
static void test_reuse_after_settling(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = load_reference(ctx);
  set_number(ctx, d, "solver.output_dt_s", 0.05);
  ab_sim *sim = NULL;
  assert_int_equal(ab_sim_create(ctx, d, &sim), AB_OK);
  assert_int_equal(ab_sim_set_settled_restart(sim, 1), AB_OK);
  settle = 1;
  const char *two[] = {"fluid.beta_fl", "friction.mu"};
  assert_as_fresh(ctx, d, sim, 0, NULL);
  assert_as_fresh(ctx, d, sim, 0, NULL);
  assert_as_fresh(ctx, d, sim, 2, two);
  assert_as_fresh(ctx, d, sim, 2, two);
  settle = 0;
  ab_metrics m;
  ab_sim_metrics(sim, &m);
  assert_true(m.synchronised);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

static void test_set_value_equals_update(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = short_reference(ctx);
  ab_sim *by_value = NULL, *by_update = NULL;
  assert_int_equal(ab_sim_create(ctx, d, &by_value), AB_OK);
  assert_int_equal(ab_sim_create(ctx, d, &by_update), AB_OK);
  const char *two[] = {"fluid.beta_fl", "friction.mu"};
  assert_int_equal(ab_sim_set_sensitivity(by_value, 2, two), AB_OK);
  assert_int_equal(ab_sim_set_sensitivity(by_update, 2, two), AB_OK);
  /* a fit's few evaluations: by name, by schema index, and a key that moves
   * the output grid (drive.end_s) */
  int mu_id = -1;
  for (int i = 0; i < ab_schema_count(); i++)
    if (strcmp(ab_schema_name(i), "friction.mu") == 0) mu_id = i;
  assert_true(mu_id >= 0);
  const struct { const char *key; double value; } steps[] = {
      {"fluid.beta_fl", 650e-6}, {"friction.mu", 3e-4}, {"drive.end_s", 13}, {"fluid.beta_fl", 800e-6}};
  for (size_t k = 0; k < sizeof steps / sizeof steps[0]; k++) {
    int by_id = strcmp(steps[k].key, "friction.mu") == 0;
    assert_int_equal(ab_sim_set_value(by_value, by_id ? NULL : steps[k].key, by_id ? mu_id : -1,
                                      steps[k].value), AB_OK);
    set_number(ctx, d, steps[k].key, steps[k].value);
    assert_int_equal(ab_sim_update(by_update, d), AB_OK);
    if (ab_sim_run(by_value) != AB_OK || ab_sim_run(by_update) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
    assert_same_run(by_value, by_update, 2);
    double v = 0;
    assert_int_equal(ab_sim_get_value(by_value, steps[k].key, -1, &v), AB_OK);
    assert_true(v == steps[k].value);
  }
  assert_int_equal(ab_sim_n_samples(by_value), 261); /* 0 .. 13 s by 0.05 s */
  ab_sim_destroy(by_value);
  ab_sim_destroy(by_update);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

/* The stall limit (fits) leaves a run that does not stall as it was, bit
 * for bit; one that cannot be met (2 000 steps must cover 1 000 turns)
 * stops the run at its first block of 2 000 steps, with the reason; the
 * sim runs again once the limit is off. */
static void test_stall_limit(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = short_reference(ctx);
  ab_sim *sim = NULL;
  assert_int_equal(ab_sim_create(ctx, d, &sim), AB_OK);
  assert_int_equal(ab_sim_set_stall_limit(sim, 0.1), AB_OK);
  assert_as_fresh(ctx, d, sim, 0, NULL);
  assert_int_equal(ab_sim_set_stall_limit(sim, 1e3), AB_OK);
  assert_int_equal(ab_sim_run(sim), AB_ERR_SOLVER);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "CVODES stalled: 2000 steps advanced the run by"));
  assert_int_equal(ab_sim_set_stall_limit(sim, -1), AB_ERR_ARG);
  assert_int_equal(ab_sim_set_stall_limit(sim, NAN), AB_ERR_ARG);
  assert_int_equal(ab_sim_set_stall_limit(sim, 0), AB_OK);
  assert_as_fresh(ctx, d, sim, 0, NULL);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

static void test_set_value_checks_the_key(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = short_reference(ctx);
  ab_sim *sim = NULL;
  assert_int_equal(ab_sim_create(ctx, d, &sim), AB_OK);
  assert_int_equal(ab_sim_set_value(sim, "friction.muu", -1, 1e-4), AB_ERR_SCHEMA);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "friction.mu")); /* did you mean */
  assert_int_equal(ab_sim_set_value(sim, "fluid.beta_fl", -1, -1.0), AB_ERR_UNPHYSICAL);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "fluid.beta_fl"));
  assert_int_equal(ab_sim_set_value(sim, "friction.model", -1, 1.5), AB_ERR_SCHEMA);
  assert_int_equal(ab_sim_set_value(sim, "drag.table", -1, 1.0), AB_ERR_ARG);
  assert_int_equal(ab_sim_set_value(sim, NULL, ab_schema_count(), 1.0), AB_ERR_ARG);
  /* a rejected value leaves the sim as it was: the run matches a fresh one */
  assert_as_fresh(ctx, d, sim, 0, NULL);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reused_solver_equals_fresh),
      cmocka_unit_test(test_reuse_after_settling),
      cmocka_unit_test(test_set_value_equals_update),
      cmocka_unit_test(test_set_value_checks_the_key),
      cmocka_unit_test(test_stall_limit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
