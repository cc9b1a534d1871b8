/* test_corrections.c -- the correction families that act on the rotor and
 * the fluid against the same physics written independently, in the fixed
 * frame, through the test-only force hook (mdl_extra_force): the run-ups
 * must agree to the solver's tolerance. This checks the rotor-frame
 * transformations, signs and scales of correction.c, which the diagnosis
 * relies on when it reports a coefficient in physical units. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

#include "extra_forces.h"
#include "fit_helpers.h"
#include "model/params.h"
#include "solve/sim_impl.h"

#define DRY_N 0.2           /* bearing friction, N */
#define TURBULENT 0.3       /* quadratic spin-up torque at the reference lag, of beta D_ref */

static ab_ctx *ctx;

typedef void (*mdl_extra_fn)(void *, const mdl_params *, const mdl_extra_state *, double *, double *, double *);

static ab_design *tight_reference(void) {
  ab_design *d = load_reference(ctx);
  if (ab_design_set_assignment(ctx, d, "solver.rtol=1e-10") != AB_OK ||
      ab_design_set_assignment(ctx, d, "solver.atol_m=1e-13") != AB_OK)
    fail_msg("%s", ab_ctx_errmsg(ctx));
  return d;
}

static void bearing_friction_as_family(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball,
                                       double *rotor, double *fluid) {
  (void)u, (void)ball, (void)fluid;
  double eps = p->unbalance / p->M_tot, v0 = 0.01 * eps * p->nominal; /* the family's smoothing */
  double speed = hypot(hypot(s->vx, s->vy), v0);
  rotor[0] -= DRY_N * s->vx / speed;
  rotor[1] -= DRY_N * s->vy / speed;
}

static void turbulent_spinup(void *u, const mdl_params *p, const mdl_extra_state *s, double *ball, double *rotor,
                             double *fluid) {
  (void)u, (void)ball, (void)rotor;
  for (int j = 0; j < p->n_races; j++) {
    double ref = p->accel * p->race[j].J_fl / p->race[j].beta, lag = s->omega - s->fluid_speed[j];
    fluid[j] += TURBULENT * p->race[j].beta * ref * (lag / ref) * fabs(lag / ref);
  }
}

/* Largest psi difference between the family at coefficients c[0 .. n_terms)
 * (the others 0) and the hook's force; prints both runs' peak amplitude. */
static double compare(const char *family, int n_terms, const double *c, mdl_extra_fn fn, double *effect_rad) {
  ab_design *with_corr = tight_reference(), *plain = tight_reference();
  char a[64];
  snprintf(a, sizeof a, "correction.family=%s", family);
  if (ab_design_set_assignment(ctx, with_corr, a) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  for (int j = 0; j < n_terms; j++) {
    snprintf(a, sizeof a, "correction.c%d=%.17g", j, c[j]);
    if (ab_design_set_assignment(ctx, with_corr, a) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  }
  ab_sim *corr = NULL, *hook = NULL, *none = NULL;
  mdl_extra_force f = {.fn = fn};
  if (ab_sim_create(ctx, with_corr, &corr) != AB_OK || ab_sim_run(corr) != AB_OK ||
      ab_sim_create(ctx, plain, &none) != AB_OK || ab_sim_run(none) != AB_OK ||
      ab_sim_create(ctx, plain, &hook) != AB_OK || sim_set_extra_force(hook, &f) != AB_OK || ab_sim_run(hook) != AB_OK)
    fail_msg("%s", ab_ctx_errmsg(ctx));
  size_t n = ab_sim_n_samples(corr);
  assert_int_equal(n, ab_sim_n_samples(hook));
  double diff = 0, effect = 0;
  const double *pc = ab_sim_column(corr, AB_COL_PSI), *ph = ab_sim_column(hook, AB_COL_PSI),
               *p0 = ab_sim_column(none, AB_COL_PSI);
  for (size_t i = 0; i < n; i++) diff = fmax(diff, fabs(pc[i] - ph[i])), effect = fmax(effect, fabs(ph[i] - p0[i]));
  printf("%s: max |psi(correction) - psi(hook)| %.2e rad; the effect itself moves psi by %.3f rad\n", family,
         diff, effect);
  *effect_rad = effect;
  ab_sim_destroy(corr), ab_sim_destroy(hook), ab_sim_destroy(none);
  ab_design_destroy(with_corr), ab_design_destroy(plain);
  return diff;
}

static mdl_params reference_params(void) {
  ab_design *d = load_reference(ctx);
  mdl_params p;
  char err[128];
  if (mdl_params_build(d->value, NULL, &p, err, sizeof err) != 0) fail_msg("%s", err);
  ab_design_destroy(d);
  return p;
}

static void test_support_law_dry_friction(void **state) {
  (void)state;
  mdl_params p = reference_params();
  double k_eps = p.k * p.unbalance / p.M_tot, effect;
  const double c[] = {0, 0, 0, 100 * DRY_N / k_eps};
  assert_true(compare("support_law", 4, c, bearing_friction_as_family, &effect) < 1e-6);
  assert_true(effect > 0.05);
}

static void test_unbalance_time_linear_growth(void **state) {
  (void)state;
  mdl_params p = reference_params();
  double effect;
  const double c[] = {1e6 * EXTRA_UNBALANCE_GROWTH * p.unbalance};
  assert_true(compare("unbalance_time", 1, c, growing_unbalance, &effect) < 1e-6);
  assert_true(effect > 0.01);
}

static void test_fluid_slip_quadratic(void **state) {
  (void)state;
  double effect;
  const double c[] = {0, 0, 100 * TURBULENT};
  assert_true(compare("fluid_slip", 3, c, turbulent_spinup, &effect) < 1e-6);
  assert_true(effect > 0.005);
}

/* A jump of the unbalance along its mark, as the hook writes it (a tanh
 * of width 0.5 s: c3 with hypot(c3, 0.02 s) = 0.5 s). */
static void test_unbalance_step_jump(void **state) {
  (void)state;
  mdl_params p = reference_params();
  double effect, width_s = sqrt(EXTRA_JUMP_WIDTH_S * EXTRA_JUMP_WIDTH_S - 0.02 * 0.02);
  const double c[] = {1e6 * EXTRA_JUMP_SHARE * p.unbalance, 0, EXTRA_JUMP_AT_S, width_s};
  assert_true(compare("unbalance_step", 4, c, unbalance_jump, &effect) < 1e-6);
  assert_true(effect > 0.01);
}

/* The analytic limit: a step long before the run is a larger unbalance
 * from the start, the same run as the design with that unbalance. */
static void test_unbalance_step_early_is_unbalance(void **state) {
  (void)state;
  ab_design *stepped = tight_reference(), *larger = tight_reference();
  mdl_params p = reference_params();
  const char *set[] = {"correction.family=unbalance_step", "correction.c0=20", "correction.c2=-50"};
  for (int k = 0; k < 3; k++)
    if (ab_design_set_assignment(ctx, stepped, set[k]) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  if (ab_design_set_number(ctx, larger, "rotor.unbalance_g_mm", 1e6 * p.unbalance + 20) != AB_OK)
    fail_msg("%s", ab_ctx_errmsg(ctx));
  ab_sim *a = NULL, *b = NULL;
  if (ab_sim_create(ctx, stepped, &a) != AB_OK || ab_sim_run(a) != AB_OK || ab_sim_create(ctx, larger, &b) != AB_OK ||
      ab_sim_run(b) != AB_OK)
    fail_msg("%s", ab_ctx_errmsg(ctx));
  assert_int_equal(ab_sim_n_samples(a), ab_sim_n_samples(b));
  const double *pa = ab_sim_column(a, AB_COL_PSI), *pb = ab_sim_column(b, AB_COL_PSI);
  double diff = 0;
  for (size_t i = 0; i < ab_sim_n_samples(a); i++) diff = fmax(diff, fabs(pa[i] - pb[i]));
  printf("unbalance_step long before the run against 20 g mm more unbalance: max |d psi| %.2e rad\n", diff);
  assert_true(diff < 1e-6);
  ab_sim_destroy(a), ab_sim_destroy(b);
  ab_design_destroy(stepped), ab_design_destroy(larger);
}

int main(void) {
  ctx = ab_ctx_create();
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_support_law_dry_friction),
      cmocka_unit_test(test_unbalance_time_linear_growth),
      cmocka_unit_test(test_fluid_slip_quadratic),
      cmocka_unit_test(test_unbalance_step_jump),
      cmocka_unit_test(test_unbalance_step_early_is_unbalance),
  };
  int failed = cmocka_run_group_tests(tests, NULL, NULL);
  ab_ctx_destroy(ctx);
  return failed;
}
