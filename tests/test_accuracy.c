/* test_accuracy.c -- every solver choice (BDF, one-step output from the
 * interpolant, solver memory re-armed between runs, and with
 * ab_sim_set_settled_restart the low-order restart once synchronised) keeps psi within 1e-4 rad and the synchronisation delay
 * within 5 ms of a run at rtol 1e-9, at the tolerances the designs ship
 * with: on the reference rig, with the sensitivities a fit asks for, and on
 * a rig with eccentricity, lobes, virtual mass, static rolling friction
 * and a viscoelastic bushing. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "fit_helpers.h"

#define PSI_LIMIT_RAD 1e-4
#define DELAY_LIMIT_S 5e-3

/* psi and Delta t of d, run twice on one sim (the second run re-arms the
 * solver memory), with n_sens sensitivities (error control off, as fits). */
static void run(ab_ctx *ctx, const ab_design *d, int n_sens, int settle, double **psi, size_t *n,
                double *delay) {
  const char *keys[] = {"fluid.beta_fl", "friction.mu"};
  ab_sim *sim = NULL;
  assert_int_equal(ab_sim_create(ctx, d, &sim), AB_OK);
  assert_int_equal(ab_sim_set_sensitivity(sim, n_sens, keys), AB_OK);
  assert_int_equal(ab_sim_set_sensitivity_error_control(sim, 0), AB_OK);
  assert_int_equal(ab_sim_set_settled_restart(sim, settle), AB_OK);
  for (int k = 0; k < 2; k++)
    if (ab_sim_run(sim) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  *n = ab_sim_n_samples(sim);
  *psi = malloc(*n * sizeof **psi);
  for (size_t i = 0; i < *n; i++) (*psi)[i] = ab_sim_column(sim, AB_COL_PSI)[i];
  ab_metrics m;
  ab_sim_metrics(sim, &m);
  assert_true(m.synchronised);
  *delay = m.sync_delay_s;
  ab_sim_destroy(sim);
}

/* The same design at rtol 1e-9, absolute tolerances scaled alike. */
static ab_design *tight_copy(ab_ctx *ctx, const ab_design *d) {
  ab_design *t = NULL;
  assert_int_equal(ab_design_copy(ctx, d, &t), AB_OK);
  double rtol, atol_m, atol_rad;
  ab_design_get_number(ctx, d, "solver.rtol", &rtol);
  ab_design_get_number(ctx, d, "solver.atol_m", &atol_m);
  ab_design_get_number(ctx, d, "solver.atol_rad", &atol_rad);
  set_number(ctx, t, "solver.rtol", 1e-9);
  set_number(ctx, t, "solver.atol_m", atol_m * 1e-9 / rtol);
  set_number(ctx, t, "solver.atol_rad", atol_rad * 1e-9 / rtol);
  set_number(ctx, t, "solver.max_steps", 1e7);
  return t;
}

static void check_against_tight(const ab_design *d, int n_sens, int settle, const char *what) {
  ab_ctx *ctx = ab_ctx_create();
  ab_design *tight = tight_copy(ctx, d);
  double *psi, *psi_ref, delay, delay_ref;
  size_t n, n_ref;
  run(ctx, d, n_sens, settle, &psi, &n, &delay);
  run(ctx, tight, 0, 0, &psi_ref, &n_ref, &delay_ref);
  assert_int_equal(n, n_ref);
  double worst = 0;
  for (size_t i = 0; i < n; i++) worst = fmax(worst, fabs(psi[i] - psi_ref[i]));
  printf("%s: max |psi - psi(rtol 1e-9)| %.2e rad, |dt - dt(rtol 1e-9)| %.2e s (dt %.4f s)\n", what, worst,
         fabs(delay - delay_ref), delay_ref);
  assert_true(worst < PSI_LIMIT_RAD);
  assert_true(fabs(delay - delay_ref) < DELAY_LIMIT_S);
  free(psi), free(psi_ref);
  ab_design_destroy(tight);
  ab_ctx_destroy(ctx);
}

static void test_reference_rig(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = load_reference(ctx);
  check_against_tight(d, 0, 0, "reference rig");
  check_against_tight(d, 0, 1, "reference rig, settled restart");
  check_against_tight(d, 2, 0, "reference rig, 2 sensitivities");
  check_against_tight(d, 2, 1, "reference rig, 2 sensitivities, settled restart");
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

static void test_effect_laden_rig(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = load_reference(ctx); /* virtual mass is on in the reference */
  const char *effects[] = {
      "race_eccentricity.enabled=true", "race_eccentricity.eps_um=30", "race_eccentricity.theta_rad=0.5",
      "race_lobes.enabled=true", "race_lobes.amplitude_um=20", "race_lobes.phase_rad=0.3",
      "friction.model=static_rolling", "bushing_viscoelastic.enabled=true",
      "bushing_viscoelastic.stiffness2_n_m=2000", "bushing_viscoelastic.damping2_n_s_m=10"};
  for (size_t k = 0; k < sizeof effects / sizeof effects[0]; k++)
    assert_int_equal(ab_design_set_assignment(ctx, d, effects[k]), AB_OK);
  check_against_tight(d, 0, 0, "effect-laden rig");
  check_against_tight(d, 0, 1, "effect-laden rig, settled restart");
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reference_rig),
      cmocka_unit_test(test_effect_laden_rig),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
