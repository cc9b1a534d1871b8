/* test_rig.c -- a user's own rig: balancing capacity and the unbalanced
 * response, two balls settling where the capacity puts them, design review
 * warnings (typical ranges, unit slips), measured drive profiles, and fluid
 * viscosity over temperature. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "autobal.h"

static ab_ctx *ctx;

static void source_path(char *buf, size_t n, const char *rel) {
  const char *src = getenv("AUTOBAL_SOURCE_DIR");
  snprintf(buf, n, "%s/%s", src ? src : ".", rel);
}

static ab_design *load(const char *rel) {
  char path[1024];
  source_path(path, sizeof path, rel);
  ab_design *d = NULL;
  if (ab_design_load(ctx, path, &d) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  return d;
}

static void set(ab_design *d, const char *assignment) {
  if (ab_design_set_assignment(ctx, d, assignment) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
}

static double number(const ab_design *d, const char *key) {
  double v;
  if (ab_design_get_number(ctx, d, key, &v) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  return v;
}

static ab_metrics run(const ab_design *d, ab_sim **keep) {
  ab_sim *sim = NULL;
  ab_metrics m;
  if (ab_sim_create(ctx, d, &sim) != AB_OK || ab_sim_run(sim) != AB_OK ||
      ab_sim_metrics(sim, &m) != AB_OK)
    fail_msg("%s", ab_ctx_errmsg(ctx));
  if (keep) *keep = sim;
  else ab_sim_destroy(sim);
  return m;
}

/* m_e R_b of one ball from the design's numbers: (rho_b - rho_fl) V R_b,
 * V = m_b / rho_b (the balls' own density), in g mm. */
static double ball_capacity_g_mm(const ab_design *d) {
  double rho_b = number(d, "ball.density_kg_m3"), rho_fl = number(d, "fluid.density_kg_m3");
  double d_mm = number(d, "ball.diameter_mm");
  double V = isnan(d_mm) ? number(d, "ball.mass_g") * 1e-3 / rho_b : M_PI / 6 * pow(d_mm * 1e-3, 3);
  return (rho_b - rho_fl) * V * 1e3 * number(d, "ball.track_radius_mm");
}

/* ---- capacity ------------------------------------------------------------ */

static void test_capacity_ratio(void **state) {
  (void)state;
  ab_design *d = load("designs/lab-centrifuge.yaml");
  ab_metrics m = run(d, NULL);
  double expect = ball_capacity_g_mm(d) / number(d, "rotor.unbalance_g_mm");
  assert_true(fabs(m.capacity_ratio - expect) < 1e-9 * expect);
  assert_true(fabs(m.capacity_ratio - 1) < 0.002); /* eq. 9: matched to the ball */
  assert_true(m.synchronised && m.balanced);
  assert_int_equal(ab_design_n_warnings(d), 0);
  ab_design_destroy(d);
}

/* With (almost) no balancing mass the run ends in the Jeffcott rotor's
 * steady response, which the metrics predict analytically. */
static void test_unbalanced_response_is_jeffcott(void **state) {
  (void)state;
  ab_design *d = load("designs/lab-centrifuge.yaml");
  set(d, "ball.mass_g=0.01");
  set(d, "ball.diameter_mm=1.347"); /* 0.01 g of steel */
  ab_metrics m = run(d, NULL);
  double M = number(d, "rotor.mass_kg") + 760 * 60e-6 + 0.01e-3, w1 = 50, zeta = 0.08;
  double k = M * w1 * w1, c = 2 * zeta * sqrt(k * M), W = 70;
  double expect = 512e-6 * W * W / hypot(k - M * W * W, c * W);
  assert_true(fabs(m.unbalanced_amplitude_m - expect) < 1e-9 * expect);
  assert_true(fabs(m.residual_amplitude_m - expect) < 0.01 * expect);
  assert_false(m.balanced);
  ab_design_destroy(d);
}

/* The case: 3000 g mm against ~512 g mm of capacity: the ball
 * synchronises but the rotor is not balanced, and the review says why. */
static void test_synchronised_not_balanced(void **state) {
  (void)state;
  ab_design *d = load("designs/lab-centrifuge.yaml");
  set(d, "rotor.unbalance_g_mm=3000");
  assert_int_equal(ab_design_review(ctx, d), AB_OK);
  assert_int_equal(ab_design_n_warnings(d), 1);
  assert_non_null(strstr(ab_design_warning(d, 0), "cannot cancel"));
  ab_metrics m = run(d, NULL);
  assert_true(m.capacity_ratio < 0.2);
  assert_true(m.synchronised);
  assert_false(m.balanced);
  ab_design_destroy(d);
}

/* ---- two balls -------------------------------------------------------------- */

/* Two equal balls in one race settle at pi +- D, cos D = m_u r_u / (2 m_e R_b):
 * their resultant then cancels the unbalance exactly. */
static void test_two_balls_settle_at_capacity_angle(void **state) {
  (void)state;
  ab_design *d = load("designs/two-ball-spindle.yaml");
  ab_sim *sim = NULL;
  ab_metrics m = run(d, &sim);
  assert_int_equal(ab_sim_n_balls(sim), 2);
  double D = acos(number(d, "rotor.unbalance_g_mm") / (2 * ball_capacity_g_mm(d)));
  assert_true(fabs(D - 0.71) < 0.01);
  size_t last = ab_sim_n_samples(sim) - 1;
  double off[2];
  for (int k = 0; k < 2; k++) off[k] = remainder(ab_sim_ball_psi(sim, k)[last] - M_PI, 2 * M_PI);
  assert_true(off[0] * off[1] < 0); /* one on each side of pi */
  for (int k = 0; k < 2; k++) assert_true(fabs(fabs(off[k]) - D) < 0.03);
  assert_true(m.synchronised && m.balanced);
  /* every ball has its own columns */
  const double *re1 = ab_sim_ball_column(sim, 1, AB_COL_RE), *n1 = ab_sim_ball_column(sim, 1, AB_COL_NORMAL);
  const double *a1 = ab_sim_ball_column(sim, 1, AB_COL_BALL_ANGLE), *phi = ab_sim_column(sim, AB_COL_ROTOR_ANGLE);
  assert_non_null(re1);
  assert_true(n1[last] > 0);
  assert_true(fabs(a1[last] - phi[last] - ab_sim_ball_psi(sim, 1)[last]) < 1e-9);
  assert_null(ab_sim_ball_column(sim, 2, AB_COL_RE));
  assert_null(ab_sim_ball_column(sim, 0, AB_COL_X));
  assert_true(ab_sim_ball_column(sim, 0, AB_COL_RE) != ab_sim_ball_column(sim, 1, AB_COL_RE));
  ab_sim_destroy(sim);
  ab_design_destroy(d);
}

/* ---- plausibility -------------------------------------------------------------- */

static int has_warning(const ab_design *d, const char *a, const char *b) {
  for (int i = 0; i < ab_design_n_warnings(d); i++)
    if (strstr(ab_design_warning(d, i), a) && strstr(ab_design_warning(d, i), b)) return 1;
  return 0;
}

static void test_unit_slips_are_named(void **state) {
  (void)state;
  ab_design *d = load("designs/lab-centrifuge.yaml");
  set(d, "fluid.viscosity_mm2_s=1e-5");  /* m^2/s */
  set(d, "ball.mass_g=0.0076");          /* kg */
  set(d, "ball.diameter_mm=0.01227");    /* m */
  set(d, "rotor.mass_kg=2900");          /* g: inside 0.01 .. 1000 kg? no: warned */
  assert_int_equal(ab_design_review(ctx, d), AB_OK);
  assert_true(has_warning(d, "fluid.viscosity_mm2_s", "m^2/s?"));
  assert_true(has_warning(d, "ball.mass_g", "in kg?"));
  assert_true(has_warning(d, "ball.diameter_mm", "in m?"));
  assert_true(has_warning(d, "rotor.mass_kg", "in g?"));
  assert_true(has_warning(d, "--set ball.mass_g=0.0076", "typical range 0.1 .. 500 g"));
  /* back to typical values: the warnings go */
  set(d, "fluid.viscosity_mm2_s=10");
  set(d, "ball.mass_g=7.6");
  set(d, "ball.diameter_mm=12.27");
  set(d, "rotor.mass_kg=2.9");
  assert_int_equal(ab_design_review(ctx, d), AB_OK);
  assert_int_equal(ab_design_n_warnings(d), 0);
  ab_design_destroy(d);
}


/* ---- measured drive ------------------------------------------------------------ */

/* A profile file in the temporary directory; returns its path (static). */
static const char *write_profile(const char *name, const char *header, int n, const double *t,
                                 const double *v) {
  static char path[256];
  snprintf(path, sizeof path, "/tmp/autobal-test-rig-%d-%s", (int)getpid(), name);
  FILE *f = fopen(path, "w");
  if (!f) fail_msg("cannot write %s", path);
  fprintf(f, "# test profile\n%s\n", header);
  for (int i = 0; i < n; i++) fprintf(f, "%.17g,%.17g\n", t[i], v[i]);
  fclose(f);
  return path;
}

static ab_metrics run_with_profile(const char *path, ab_design **out) {
  ab_design *d = load("designs/lab-centrifuge.yaml");
  char a[512];
  snprintf(a, sizeof a, "drive.profile=%s", path);
  set(d, a);
  set(d, "drive.accel_rad_s2=1"); /* ignored with a profile: the profile drives */
  if (ab_design_review(ctx, d) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  ab_metrics m = run(d, NULL);
  if (out) *out = d;
  else ab_design_destroy(d);
  return m;
}

/* The reference ramp written as a speed profile is the ramp: the same run. */
static void test_speed_profile_is_the_ramp(void **state) {
  (void)state;
  ab_design *d = load("designs/lab-centrifuge.yaml");
  ab_metrics ramp = run(d, NULL);
  ab_design_destroy(d);
  const double t[3] = {0, 70.0 / 6.0, 20}, w[3] = {0, 70, 70}; /* held after 20 s */
  const char *path = write_profile("ramp.csv", "t_s,rotor_speed_rad_s", 3, t, w);
  ab_metrics m = run_with_profile(path, NULL);
  unlink(path);
  /* a measured drive is at nominal speed once within 0.5 % of it (5 ms scan) */
  assert_true(fabs(m.t_nominal_s - 0.995 * ramp.t_nominal_s) < 0.006);
  /* and synchronises at the same time */
  assert_true(fabs(m.t_nominal_s + m.sync_delay_s - ramp.t_nominal_s - ramp.sync_delay_s) < 0.01);
  assert_true(fabs(m.peak_amplitude_m - ramp.peak_amplitude_m) < 1e-4 * ramp.peak_amplitude_m);
  assert_true(fabs(m.positioning_error_rad - ramp.positioning_error_rad) < 1e-3);
}

/* The ramp's rotor angle at 25 frames/s as an angle profile: smoothed by
 * the recording's B-spline (with its kink refinement), nearly the ramp. */
static void test_angle_profile_follows_the_ramp(void **state) {
  (void)state;
  ab_design *d = load("designs/lab-centrifuge.yaml");
  ab_metrics ramp = run(d, NULL);
  ab_design_destroy(d);
  enum { N = 626 };
  double t[N], phi[N], tn = 70.0 / 6.0;
  for (int i = 0; i < N; i++) {
    t[i] = i / 25.0;
    phi[i] = t[i] < tn ? 3 * t[i] * t[i] : 3 * tn * tn + 70 * (t[i] - tn);
  }
  const char *path = write_profile("angle.csv", "t_s,rotor_angle_rad", N, t, phi);
  ab_metrics m = run_with_profile(path, NULL);
  unlink(path);
  assert_true(fabs(m.t_nominal_s - 0.995 * ramp.t_nominal_s) < 0.05);
  assert_true(fabs(m.t_nominal_s + m.sync_delay_s - ramp.t_nominal_s - ramp.sync_delay_s) <
              0.02 * ramp.sync_delay_s);
  assert_true(fabs(m.peak_amplitude_m - ramp.peak_amplitude_m) < 0.02 * ramp.peak_amplitude_m);
}

/* A profile that changes between reviews is read again; removing it
 * brings the ramp back. */
static void test_profile_reread_and_removed(void **state) {
  (void)state;
  const double t[3] = {0, 10, 20}, w[3] = {0, 70, 70};
  const char *path = write_profile("slow.csv", "t_s,rotor_speed_rad_s", 3, t, w);
  ab_design *d = NULL;
  ab_metrics m = run_with_profile(path, &d);
  unlink(path);
  assert_true(fabs(m.t_nominal_s - 9.95) < 0.01); /* 0.995 x 70 rad/s on a 7 rad/s^2 line */
  ab_design *copy = NULL;
  assert_int_equal(ab_design_copy(ctx, d, &copy), AB_OK); /* the copy keeps the samples */
  ab_metrics mc = run(copy, NULL);
  assert_true(mc.sync_delay_s == m.sync_delay_s);
  set(d, "drive.accel_rad_s2=6");
  assert_int_equal(ab_design_set(ctx, d, "drive.profile", ""), AB_OK);
  assert_int_equal(ab_design_review(ctx, d), AB_OK);
  m = run(d, NULL);
  assert_true(fabs(m.t_nominal_s - 70.0 / 6.0) < 1e-9);
  ab_design_destroy(copy);
  ab_design_destroy(d);
}

int main(void) {
  ctx = ab_ctx_create();
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_capacity_ratio),
      cmocka_unit_test(test_unbalanced_response_is_jeffcott),
      cmocka_unit_test(test_synchronised_not_balanced),
      cmocka_unit_test(test_two_balls_settle_at_capacity_angle),
      cmocka_unit_test(test_unit_slips_are_named),
      cmocka_unit_test(test_speed_profile_is_the_ramp),
      cmocka_unit_test(test_angle_profile_follows_the_ramp),
      cmocka_unit_test(test_profile_reread_and_removed),
  };
  int failed = cmocka_run_group_tests(tests, NULL, NULL);
  ab_ctx_destroy(ctx);
  return failed;
}
