/* test_physics.c -- the simulation core against facts that do not depend on
 * it: the Jeffcott rotor, exponential fluid spin-up, Morrison's curve,
 * friction sticking, self-balancing above the critical speed, and the order
 * of the seed paper's Table 1. */
#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

#include "autobal.h"
#include "design/drag_compare.h"

static ab_ctx *ctx;

static ab_design *reference(void) {
  char path[1024];
  const char *src = getenv("AUTOBAL_SOURCE_DIR");
  snprintf(path, sizeof path, "%s/designs/lab-centrifuge.yaml", src ? src : ".");
  ab_design *d = NULL;
  if (ab_design_load(ctx, path, &d) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  return d;
}

static void set(ab_design *d, const char *assignment) {
  if (ab_design_set_assignment(ctx, d, assignment) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
}

static ab_sim *run(const ab_design *d) {
  ab_sim *sim = NULL;
  if (ab_sim_create(ctx, d, &sim) != AB_OK || ab_sim_run(sim) != AB_OK)
    fail_msg("%s", ab_ctx_errmsg(ctx));
  return sim;
}

static double number(const ab_design *d, const char *key) {
  double v;
  if (ab_design_get_number(ctx, d, key, &v) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  return v;
}

/* Mean of a column over samples with t in [t0, t1]. */
static double mean_over(const ab_sim *sim, int column, double t0, double t1) {
  const double *t = ab_sim_column(sim, AB_COL_T), *v = ab_sim_column(sim, column);
  double sum = 0;
  int count = 0;
  for (size_t i = 0; i < ab_sim_n_samples(sim); i++)
    if (t[i] >= t0 && t[i] <= t1) sum += v[i], count++;
  return sum / count;
}

/* The rig's masses, computed here from the design's numbers (independently
 * of the model's own derivation). */
typedef struct rig {
  double M_tot, k, c, m_e_R, unbalance;
} rig;

static rig rig_of(const ab_design *d) {
  double d_m = 1e-3 * number(d, "ball.diameter_mm"), V = M_PI * d_m * d_m * d_m / 6;
  double rho_fl = number(d, "fluid.density_kg_m3");
  rig r;
  r.M_tot = number(d, "rotor.mass_kg") + rho_fl * 1e-6 * number(d, "fluid.volume_ml") +
            1e-3 * number(d, "ball.mass_g");
  double w1 = number(d, "rotor.natural_frequency_rad_s");
  r.k = r.M_tot * w1 * w1;
  r.c = 2 * number(d, "rotor.damping_ratio") * sqrt(r.k * r.M_tot);
  r.m_e_R = (number(d, "ball.density_kg_m3") - rho_fl) * V * 1e-3 * number(d, "ball.track_radius_mm");
  r.unbalance = 1e-6 * number(d, "rotor.unbalance_g_mm");
  return r;
}

static double jeffcott(const rig *r, double U, double omega) {
  double w2 = omega * omega;
  return U * w2 / hypot(r->k - r->M_tot * w2, r->c * omega);
}

/* Ball held to the rotor by high friction at psi = 1 rad, constant speed:
 * the steady whirl is the Jeffcott response to the net unbalance. */
static void jeffcott_case(double omega) {
  ab_design *d = reference();
  char a[64];
  snprintf(a, sizeof a, "drive.nominal_rad_s=%g", omega);
  set(d, a);
  set(d, "drive.accel_rad_s2=2000"); /* the ball's inertia stays below its grip */
  set(d, "drive.end_s=6");
  set(d, "friction.mu=200");
  set(d, "ball.start_psi_rad=1.0");
  set(d, "solver.rtol=1e-9");
  set(d, "solver.atol_m=1e-12");
  ab_sim *sim = run(d);
  rig r = rig_of(d);
  size_t last = ab_sim_n_samples(sim) - 1;
  double psi = ab_sim_column(sim, AB_COL_PSI)[last];
  assert_true(fabs(psi - 1.0) < 1e-3); /* held */
  double U = cabs(r.unbalance + r.m_e_R * cexp(I * psi));
  double expected = jeffcott(&r, U, omega);
  double got = mean_over(sim, AB_COL_AMPLITUDE, 5.0, 6.0);
  printf("Jeffcott at %g rad/s: |X| = %.6e m, analytic %.6e m, rel. error %.2e\n", omega, got,
         expected, got / expected - 1);
  assert_true(fabs(got / expected - 1) < 1e-3);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
}

static void test_jeffcott_below_critical(void **state) {
  (void)state;
  jeffcott_case(30.0);
}

static void test_jeffcott_above_critical(void **state) {
  (void)state;
  jeffcott_case(70.0);
}

/* With drag, friction and virtual mass off, the ring obeys
 * J_fl omega_fl' = beta (Omega - omega_fl): after a speed step it follows
 * Omega (1 - exp(-t beta / J_fl)). */
static void test_fluid_spinup(void **state) {
  (void)state;
  ab_design *d = reference();
  set(d, "drag.law=constant");
  set(d, "drag.cd=0");
  set(d, "friction.model=none");
  set(d, "virtual_mass.enabled=false");
  set(d, "drive.accel_rad_s2=1e8");
  set(d, "drive.end_s=2");
  set(d, "solver.rtol=1e-9");
  ab_sim *sim = run(d);
  double omega = number(d, "drive.nominal_rad_s");
  double R = 1e-3 * number(d, "ball.track_radius_mm");
  double J = number(d, "fluid.density_kg_m3") * 1e-6 * number(d, "fluid.volume_ml") * R * R;
  double beta = number(d, "fluid.beta_fl");
  const double *t = ab_sim_column(sim, AB_COL_T), *w = ab_sim_column(sim, AB_COL_FLUID_SPEED);
  double worst = 0;
  for (size_t i = 1; i < ab_sim_n_samples(sim); i++) {
    double expected = omega * (1 - exp(-t[i] * beta / J));
    worst = fmax(worst, fabs(w[i] - expected) / omega);
  }
  printf("fluid spin-up: tau = J/beta = %.4f s, worst deviation %.2e of Omega\n", J / beta, worst);
  assert_true(worst < 1e-4);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
}

static void test_morrison_values(void **state) {
  (void)state;
  const double re[] = {1, 10, 1e3, 1e4}, cd[] = {24.67, 3.968, 0.4838, 0.3926};
  for (int i = 0; i < 4; i++) {
    printf("Morrison C_D(%g) = %.5g (expected %.4g)\n", re[i], ab_cd_morrison(re[i]), cd[i]);
    assert_true(fabs(ab_cd_morrison(re[i]) / cd[i] - 1) < 6e-4);
  }
  /* The wall law: kappa_0 at creeping flow, kappa_inf at high Re. */
  assert_true(fabs(ab_cd_wall(1e-4, 4.9, 1.6, 1000) / ab_cd_morrison(1e-4) / 4.9 - 1) < 1e-6);
  assert_true(fabs(ab_cd_wall(1e4, 4.9, 1.6, 1000) / 0.74 - 1) < 0.03);
}

/* Above the critical speed, off its balancing position, a ball whose
 * friction exceeds the positioning force stays where it is: it creeps no
 * faster than the regularisation allows. With the reference friction it
 * is free, and moves to the balancing angle. */
static double drift_case(const char *mu, double *psi_end) {
  ab_design *d = reference();
  set(d, "drive.accel_rad_s2=1e5");
  set(d, "drive.end_s=8");
  set(d, "ball.start_psi_rad=2.6");
  char a[64];
  snprintf(a, sizeof a, "friction.mu=%s", mu);
  set(d, a);
  ab_sim *sim = run(d);
  const double *t = ab_sim_column(sim, AB_COL_T), *psi = ab_sim_column(sim, AB_COL_PSI);
  size_t n = ab_sim_n_samples(sim), i4 = 0;
  while (t[i4] < 4.0) i4++;
  double R = 1e-3 * number(d, "ball.track_radius_mm");
  double creep = fabs(psi[n - 1] - psi[i4]) * R / (t[n - 1] - t[i4]);
  *psi_end = psi[n - 1];
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  return creep;
}

static void test_friction_holds_ball(void **state) {
  (void)state;
  double psi_held, psi_free;
  double creep_held = drift_case("0.05", &psi_held);
  double creep_free = drift_case("1e-4", &psi_free);
  printf("held ball: creep %.3e m/s at psi %.4f; free ball: creep %.3e m/s, ends at psi %.4f\n",
         creep_held, psi_held, creep_free, psi_free);
  assert_true(creep_held < 1e-4);           /* below v_eps */
  assert_true(fabs(psi_held - M_PI) > 0.3); /* still away from balance */
  assert_true(creep_free > 10 * 1e-4);       /* above break-away it slides */
}

/* The reference rig: the ball's capacity matches the unbalance; above the
 * critical speed it settles at pi and the whirl nearly vanishes. */
static void test_self_balancing(void **state) {
  (void)state;
  ab_design *d = reference();
  ab_sim *sim = run(d);
  ab_metrics m;
  assert_int_equal(ab_sim_metrics(sim, &m), AB_OK);
  rig r = rig_of(d);
  double unbalanced = jeffcott(&r, r.unbalance, number(d, "drive.nominal_rad_s"));
  printf("self-balancing: positioning error %.4f rad, residual %.3e m = %.2f %% of unbalanced %.3e m\n",
         m.positioning_error_rad, m.residual_amplitude_m, 100 * m.residual_amplitude_m / unbalanced,
         unbalanced);
  assert_true(m.synchronised);
  assert_true(fabs(m.positioning_error_rad) < 0.02);
  assert_true(m.residual_amplitude_m < 0.01 * unbalanced);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
}

static void test_table1_order(void **state) {
  (void)state;
  ab_design *d = reference();
  dsg_drag_compare c;
  assert_int_equal(dsg_drag_compare_run(ctx, d, &c), AB_OK);
  double dt074 = c.cases[0].metrics.sync_delay_s, dt2 = c.cases[1].metrics.sync_delay_s,
         dt37 = c.cases[2].metrics.sync_delay_s, wall = c.cases[3].metrics.sync_delay_s;
  printf("Table 1: 0.74 %.2f s, wall %.2f s, 2.0 %.2f s, 3.7 %.2f s\n", dt074, wall, dt2, dt37);
  assert_true(dt074 > wall);
  assert_true(wall > dt2);
  assert_true(dt2 > dt37);
  dsg_drag_compare_free(&c);
  ab_design_destroy(d);
}

/* The table law, fed the wall law sampled at 12 points per decade, gives
 * the wall law's run-up: same Delta t to 1 %, same peak to 0.5 %. */
static void test_table_law_matches_wall(void **state) {
  (void)state;
  ab_design *d = reference();
  ab_sim *wall = run(d);
  char path[1024];
  const char *src = getenv("AUTOBAL_SOURCE_DIR");
  snprintf(path, sizeof path, "drag.table=%s/data/drag/wall-standin.csv", src ? src : ".");
  set(d, "drag.law=table");
  set(d, path);
  ab_sim *table = run(d);
  ab_metrics a, b;
  ab_sim_metrics(wall, &a);
  ab_sim_metrics(table, &b);
  printf("wall law dt %.3f s peak %.4g m; table law dt %.3f s peak %.4g m\n", a.sync_delay_s,
         a.peak_amplitude_m, b.sync_delay_s, b.peak_amplitude_m);
  assert_true(fabs(b.sync_delay_s / a.sync_delay_s - 1) < 0.01);
  assert_true(fabs(b.peak_amplitude_m / a.peak_amplitude_m - 1) < 0.005);
  ab_sim_destroy(wall);
  ab_sim_destroy(table);
  ab_design_destroy(d);
}

/* The support_law correction's linear terms are a stiffer, more damped
 * support: c0 = 10 and c2 = 20 (% of k eps at eps and eps Omega_nom) give
 * the run-up of a design with k 10 % up and c up by 0.2 k / Omega_nom,
 * computed here from the design's numbers. The run starts with the ball
 * off the unbalance's side, so the whirl, which the law acts on, is
 * large through the critical speed. */
/* Largest |psi_a + psi_shift - psi_b| and |amplitude_a - amplitude_b| over
 * two runs on the same output grid, and b's largest amplitude. */
static void run_differences(const ab_sim *a, const ab_sim *b, double psi_shift, double *psi_diff, double *amp_diff,
                            double *amp_max) {
  size_t n = ab_sim_n_samples(b);
  assert_int_equal(ab_sim_n_samples(a), n);
  const double *psi_a = ab_sim_column(a, AB_COL_PSI), *psi_b = ab_sim_column(b, AB_COL_PSI);
  const double *amp_a = ab_sim_column(a, AB_COL_AMPLITUDE), *amp_b = ab_sim_column(b, AB_COL_AMPLITUDE);
  *psi_diff = *amp_diff = *amp_max = 0;
  for (size_t i = 0; i < n; i++) {
    *psi_diff = fmax(*psi_diff, fabs(psi_a[i] + psi_shift - psi_b[i]));
    *amp_diff = fmax(*amp_diff, fabs(amp_a[i] - amp_b[i]));
    *amp_max = fmax(*amp_max, amp_b[i]);
  }
}

static void test_support_law_linear_terms(void **state) {
  (void)state;
  ab_design *d = reference();
  set(d, "solver.rtol=1e-9");
  set(d, "solver.atol_m=1e-12");
  rig r = rig_of(d);
  double nominal = number(d, "drive.nominal_rad_s"), c_new = r.c + 0.2 * r.k / nominal, k_new = 1.1 * r.k;
  char a[96];
  snprintf(a, sizeof a, "rotor.natural_frequency_rad_s=%.17g", sqrt(k_new / r.M_tot));
  ab_design *stiffer = NULL;
  if (ab_design_copy(ctx, d, &stiffer) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  set(stiffer, a);
  snprintf(a, sizeof a, "rotor.damping_ratio=%.17g", c_new / (2 * sqrt(k_new * r.M_tot)));
  set(stiffer, a);
  set(d, "correction.family=support_law");
  set(d, "correction.c0=10");
  set(d, "correction.c2=20");
  ab_sim *law = run(d), *direct = run(stiffer);
  double psi_diff, amp_diff, amp_max;
  run_differences(law, direct, 0, &psi_diff, &amp_diff, &amp_max);
  ab_metrics plain;
  ab_design *unchanged = reference();
  ab_sim *base = run(unchanged);
  ab_sim_metrics(base, &plain);
  printf("support_law c0 10, c2 20 vs k x1.1, c %.2f -> %.2f N s/m: max |dpsi| %.2e rad, max |damp| %.2e m "
         "(peak %.3e m; without the change %.3e m)\n", r.c, c_new, psi_diff, amp_diff, amp_max,
         plain.peak_amplitude_m);
  assert_true(psi_diff < 1e-5);
  assert_true(amp_diff < 1e-5 * amp_max);
  assert_true(fabs(plain.peak_amplitude_m / amp_max - 1) > 0.1); /* the change is not small */
  ab_sim_destroy(base);
  ab_design_destroy(unchanged);
  ab_sim_destroy(law);
  ab_sim_destroy(direct);
  ab_design_destroy(stiffer);
  ab_design_destroy(d);
}

/* The mark's offset is the set-up, not the physics: psi as recorded is
 * psi from the unbalance minus the offset, every sample, and the rotor
 * and the metrics are those of the rig without it. */
static void test_mark_offset_shifts_psi_only(void **state) {
  (void)state;
  const double offset_rad = 0.4;
  ab_design *d = reference(), *marked = reference();
  set(d, "solver.rtol=1e-9");
  set(marked, "solver.rtol=1e-9");
  set(marked, "rotor.mark_offset_rad=0.4");
  ab_sim *plain = run(d), *shifted = run(marked);
  double psi_diff, amp_diff, amp_max;
  run_differences(shifted, plain, offset_rad, &psi_diff, &amp_diff, &amp_max);
  ab_metrics a, b;
  ab_sim_metrics(plain, &a);
  ab_sim_metrics(shifted, &b);
  printf("mark offset 0.4 rad: max |psi_recorded + 0.4 - psi| %.2e rad, max |d amplitude| %.2e m of %.3e m, "
         "positioning error %.5f / %.5f rad\n", psi_diff, amp_diff, amp_max, a.positioning_error_rad,
         b.positioning_error_rad);
  /* the state is shifted, so CVODES's error weights and steps differ a
   * little: 7e-6 rad at rtol 1e-9, of psi reaching -300 rad unwrapped */
  assert_true(psi_diff < 3e-5);
  assert_true(amp_diff < 1e-5 * amp_max);
  assert_true(fabs(a.positioning_error_rad - b.positioning_error_rad) < 1e-6);
  ab_sim_destroy(plain);
  ab_sim_destroy(shifted);
  ab_design_destroy(d);
  ab_design_destroy(marked);
}

/* Status codes: unique values, distinct messages (STYLE.md). */
static void test_status_codes(void **state) {
  (void)state;
  int codes[] = {
#define AB_X_CODE(name, value, msg) value,
      AB_STATUS_LIST(AB_X_CODE)
#undef AB_X_CODE
  };
  int n = sizeof codes / sizeof codes[0];
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      assert_int_not_equal(codes[i], codes[j]);
      assert_string_not_equal(ab_strerror(codes[i]), ab_strerror(codes[j]));
    }
  assert_non_null(ab_strerror(12345));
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jeffcott_below_critical),
      cmocka_unit_test(test_jeffcott_above_critical),
      cmocka_unit_test(test_fluid_spinup),
      cmocka_unit_test(test_morrison_values),
      cmocka_unit_test(test_friction_holds_ball),
      cmocka_unit_test(test_self_balancing),
      cmocka_unit_test(test_table1_order),
      cmocka_unit_test(test_table_law_matches_wall),
      cmocka_unit_test(test_support_law_linear_terms),
      cmocka_unit_test(test_mark_offset_shifts_psi_only),
      cmocka_unit_test(test_status_codes),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
