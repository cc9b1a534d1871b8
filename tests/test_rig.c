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
#include "design/fluid_law.h"
#include "design/objectives.h"
#include "design/sweep.h"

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

/* ---- fluids over temperature ------------------------------------------------------ */

static dsg_visc_law law_of(const char *text) {
  dsg_visc_law law;
  char why[256];
  if (dsg_law_parse(text, &law, why, sizeof why) != 0) fail_msg("%s: %s", text, why);
  return law;
}

/* Each law, anchored at its 25 degC value, keeps the facts it is built on. */
static void test_viscosity_laws(void **state) {
  (void)state;
  /* ASTM D341 through the datasheet points: an ISO VG 10 oil of 17 mm^2/s
   * at 25 degC (the catalogue's D341 estimate) has 10 at 40 and 2.6 at 100 */
  dsg_visc_law w = law_of("walther 40:10 100:2.6");
  assert_true(fabs(dsg_law_viscosity(&w, 17.0, 40) - 10) < 0.02 * 10);
  assert_true(fabs(dsg_law_viscosity(&w, 17.0, 100) - 2.6) < 0.02 * 2.6);
  /* the silicone coefficient: nu(98.9 degC) / nu(37.8 degC) = 1 - C */
  dsg_visc_law v = law_of("vtc 0.60");
  double r = dsg_law_viscosity(&v, 10, 98.9) / dsg_law_viscosity(&v, 10, 37.8);
  assert_true(fabs(r - 0.40) < 1e-12);
  assert_true(fabs(dsg_law_viscosity(&v, 10, 25) - 10) < 1e-12);
  /* a table: its own points (scaled to the 25 degC value), nothing outside */
  dsg_visc_law t = law_of("table 0:1.792 25:0.893 50:0.553 90:0.326");
  assert_true(fabs(dsg_law_viscosity(&t, 0.893, 50) - 0.553) < 1e-12);
  assert_true(isnan(dsg_law_viscosity(&t, 0.893, -5)));
  assert_true(isnan(dsg_law_viscosity(&t, 0.893, 95)));
  double mid = dsg_law_viscosity(&t, 0.893, 10); /* between 1.792 and 0.893, monotone */
  assert_true(mid < 1.792 && mid > 0.893);
  dsg_visc_law none = law_of("");
  assert_true(dsg_law_viscosity(&none, 3.0, 80) == 3.0);
  dsg_visc_law bad;
  char why[256];
  assert_int_equal(dsg_law_parse("walther 40:10", &bad, why, sizeof why), -1);
  assert_int_equal(dsg_law_parse("vtc 1.5", &bad, why, sizeof why), -1);
  assert_int_equal(dsg_law_parse("table 30:1 40:0.8", &bad, why, sizeof why), -1); /* no 25 degC */
  assert_int_equal(dsg_law_parse("arrhenius 1", &bad, why, sizeof why), -1);
}

/* Every fluid of the bundled catalogue has a law with its source. */
static void test_catalogue_has_laws(void **state) {
  (void)state;
  char path[1024];
  source_path(path, sizeof path, "data/fluids.csv");
  dsg_catalogue c;
  if (dsg_catalogue_load(ctx, path, &c) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  assert_true(c.n >= 27);
  assert_int_equal((int)c.n_warning, 0);
  for (size_t i = 0; i < c.n; i++) {
    assert_true(c.fluid[i].law.kind != DSG_LAW_NONE);
    assert_true(strlen(c.fluid[i].law_source) > 10);
    int expect = strncmp(c.fluid[i].name, "silicone", 8) == 0 ? DSG_LAW_VTC
                 : strncmp(c.fluid[i].name, "mineral", 7) == 0 ? DSG_LAW_WALTHER : DSG_LAW_TABLE;
    assert_int_equal(c.fluid[i].law.kind, expect);
    /* viscosity falls with temperature */
    double cold = dsg_law_viscosity(&c.fluid[i].law, c.fluid[i].viscosity_mm2_s, 10);
    double warm = dsg_law_viscosity(&c.fluid[i].law, c.fluid[i].viscosity_mm2_s, 40);
    assert_true(cold > c.fluid[i].viscosity_mm2_s && warm < c.fluid[i].viscosity_mm2_s);
  }
  dsg_catalogue_free(&c);
}

static const char *write_text(const char *name, const char *text) {
  static char path[256];
  snprintf(path, sizeof path, "/tmp/autobal-test-rig-%d-%s", (int)getpid(), name);
  FILE *f = fopen(path, "w");
  if (!f) fail_msg("cannot write %s", path);
  fputs(text, f);
  fclose(f);
  return path;
}

static void expect_catalogue_error(const char *text, const char *what) {
  const char *path = write_text("bad.csv", text);
  dsg_catalogue c;
  assert_int_equal(dsg_catalogue_load(ctx, path, &c), AB_ERR_PARSE);
  if (!strstr(ab_ctx_errmsg(ctx), what)) fail_msg("'%s' lacks '%s'", ab_ctx_errmsg(ctx), what);
  unlink(path);
}

static void test_catalogue_bad_laws(void **state) {
  (void)state;
  const char *h = "name,density_kg_m3,viscosity_mm2_s,source,viscosity_law,law_source\n";
  char buf[512];
  snprintf(buf, sizeof buf, "%soil,900,10,x,vtc 0.6,y\nbad,900,10,x,walther 40:10,y\n", h);
  expect_catalogue_error(buf, ":3: column 'viscosity_law': needs at least 2 points");
  snprintf(buf, sizeof buf, "%soil,900,10,x,table 30:1 20:2,y\n", h);
  expect_catalogue_error(buf, ":2: column 'viscosity_law': temperatures must increase");
  snprintf(buf, sizeof buf, "%soil,900,10,x,spline 3,y\n", h);
  expect_catalogue_error(buf, ":2: column 'viscosity_law': 'spline' is not a law");
  expect_catalogue_error("name;density_kg_m3;viscosity_mm2_s;source\n", "the delimiter is a comma");
  /* a unit slip is a warning, not an error */
  const char *path = write_text("slip.csv", "name,density_kg_m3,viscosity_mm2_s,source\noil,0.935,10,x\n");
  dsg_catalogue c;
  assert_int_equal(dsg_catalogue_load(ctx, path, &c), AB_OK);
  assert_int_equal((int)c.n_warning, 1);
  assert_non_null(strstr(c.warning[0], ":2: column 'density_kg_m3': 0.935 kg/m^3"));
  assert_non_null(strstr(c.warning[0], "g/cm^3"));
  dsg_catalogue_free(&c);
  unlink(path);
}

/* A fluid is judged by its worst case over the design's temperature range;
 * failures say why. */
static void test_sweep_over_temperature(void **state) {
  (void)state;
  const char *path = write_text("cat.csv",
      "name,density_kg_m3,viscosity_mm2_s,source,viscosity_law,law_source\n"
      "silicone 20,950,20,s,vtc 0.59,s\n"
      "warm-only,950,20,s,table 20:25 25:20 40:12,s\n"
      "lead,11000,20,s,vtc 0.59,s\n");
  dsg_catalogue c;
  if (dsg_catalogue_load(ctx, path, &c) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  unlink(path);
  ab_design *d = load("designs/lab-centrifuge.yaml");
  set(d, "fluid.temperature_min_c=10");
  set(d, "fluid.temperature_max_c=40");
  set(d, "search.temperature_points=3");
  dsg_problem pb;
  if (dsg_problem_init(ctx, d, NAN, &pb) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  dsg_sweep sw;
  if (dsg_sweep_run(ctx, &pb, &c, 1, &sw) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  assert_int_equal((int)sw.n_temps, 3);
  assert_true(sw.temps_c[0] == 10 && sw.temps_c[1] == 25 && sw.temps_c[2] == 40);
  const dsg_point *p = &sw.temp_points[0];
  assert_true(p[0].viscosity_mm2_s > 20 && p[2].viscosity_mm2_s < 20 && p[1].viscosity_mm2_s == 20);
  double j1 = fmax(fmax(p[0].peak_amplitude_m, p[1].peak_amplitude_m), p[2].peak_amplitude_m);
  double j2 = fmax(fmax(p[0].sync_delay_s, p[1].sync_delay_s), p[2].sync_delay_s);
  assert_true(sw.points[0].peak_amplitude_m == j1 && sw.points[0].sync_delay_s == j2);
  assert_true(sw.points[0].viscosity_mm2_s == 20); /* listed at its catalogue value */
  /* 10 degC is below the warm-only fluid's table: not valid, and why */
  assert_true(sw.points[1].infeasible & DSG_INVALID);
  assert_non_null(strstr(sw.why[1], "not a valid fluid for this design at 10 degC"));
  assert_non_null(strstr(sw.why[1], "outside the table"));
  /* denser than the ball: refused by the design, the design's reason given */
  assert_true(sw.points[2].infeasible & DSG_INVALID);
  assert_non_null(strstr(sw.why[2], "not a valid fluid for this design"));
  assert_non_null(strstr(sw.why[2], "not below"));
  assert_null(sw.why[0]);
  dsg_sweep_free(&sw);
  dsg_problem_free(&pb);
  /* a simulation that fails says so, with the solver's reason */
  set(d, "solver.max_steps=30");
  if (dsg_problem_init(ctx, d, NAN, &pb) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  if (dsg_sweep_run(ctx, &pb, &c, 1, &sw) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  assert_true((sw.points[0].infeasible & DSG_FAILED) && !(sw.points[0].infeasible & DSG_INVALID));
  assert_non_null(strstr(sw.why[0], "simulation failed at 10 degC"));
  assert_non_null(strstr(sw.why[0], "solver.max_steps"));
  dsg_sweep_free(&sw);
  dsg_problem_free(&pb);
  dsg_catalogue_free(&c);
  ab_design_destroy(d);
}

static void test_at_bound(void **state) {
  (void)state;
  ab_design *d = load("designs/lab-centrifuge.yaml");
  dsg_problem pb;
  if (dsg_problem_init(ctx, d, NAN, &pb) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  const char *keys[4];
  assert_int_equal(dsg_at_bound(&pb, 1000, 10, keys, 4), 0);
  assert_int_equal(dsg_at_bound(&pb, 1000, pb.nu_min, keys, 4), 1);
  assert_string_equal(keys[0], "search.viscosity_min_mm2_s");
  assert_int_equal(dsg_at_bound(&pb, pb.rho_max, pb.nu_max, keys, 4), 2);
  assert_string_equal(keys[0], "search.density_max_kg_m3");
  dsg_problem_free(&pb);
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
      cmocka_unit_test(test_viscosity_laws),
      cmocka_unit_test(test_catalogue_has_laws),
      cmocka_unit_test(test_catalogue_bad_laws),
      cmocka_unit_test(test_sweep_over_temperature),
      cmocka_unit_test(test_at_bound),
  };
  int failed = cmocka_run_group_tests(tests, NULL, NULL);
  ab_ctx_destroy(ctx);
  return failed;
}
