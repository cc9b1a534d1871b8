/* test_design_search.c -- the fluid design search (issue 5): fronts are
 * non-dominated and beat the catalogue, the hypervolume and knee are exact
 * on known sets, the result does not depend on the thread count, bad
 * bounds and bad catalogues are errors, the physical trade-off on the
 * reference rig over the silicone-oil series, and the search's worst case
 * over a temperature range. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "autobal.h"
#include "design/front.h"
#include "design/search.h"
#include "design/sweep.h"

/* Searches are cut down under the sanitizers (several times slower). */
#if defined(__SANITIZE_ADDRESS__)
#define BUDGET 120
#else
#define BUDGET 300
#endif

static ab_ctx *ctx;

/* this cmocka has no assert_double_equal */
#define assert_close(a, b, tol) assert_true(fabs((a) - (b)) <= (tol))

static const char *src_dir(void) {
  const char *s = getenv("AUTOBAL_SOURCE_DIR");
  return s ? s : ".";
}

static ab_design *reference(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/designs/lab-centrifuge.yaml", src_dir());
  ab_design *d = NULL;
  if (ab_design_load(ctx, path, &d) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  return d;
}

static void catalogue(dsg_catalogue *c) {
  char path[1024];
  snprintf(path, sizeof path, "%s/data/fluids.csv", src_dir());
  if (dsg_catalogue_load(ctx, path, c) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
}

static void problem(const ab_design *d, double accel, dsg_problem *pb) {
  if (dsg_problem_init(ctx, d, accel, pb) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
}

static dsg_point pt(double j1, double j2) {
  dsg_point p = {0};
  p.peak_amplitude_m = j1, p.sync_delay_s = j2;
  return p;
}

/* ---- front, hypervolume, knee on known sets ------------------------------ */

static void test_front_filter(void **state) {
  (void)state;
  dsg_point p[8] = {pt(4, 1), pt(3, 2), pt(3.5, 2.5) /* dominated by [1] */, pt(1, 4),
                    pt(2, 3), pt(2, 3) /* duplicate of [4] */, pt(0.5, 5), pt(0.1, 0.1)};
  p[7].infeasible = DSG_NOT_SYNCHRONISED; /* would dominate all, but is infeasible */
  size_t idx[8];
  size_t m = dsg_front_filter(p, 8, idx);
  assert_int_equal(m, 5);
  const size_t want[5] = {0, 1, 4, 3, 6}; /* J2 ascending; first of the duplicates */
  for (size_t j = 0; j < m; j++) assert_int_equal(idx[j], want[j]);
  assert_true(dsg_dominates(&p[1], &p[2]));
  assert_false(dsg_dominates(&p[4], &p[5]));
}

static void test_hypervolume_exact(void **state) {
  (void)state;
  dsg_point p[4] = {pt(3, 1), pt(2, 2), pt(1, 3), pt(5, 0.5) /* beyond the reference J1 */};
  /* reference (4, 4): staircase 1x3 + 1x2 + 1x1 = 6 */
  assert_close(dsg_hypervolume(p, NULL, 3, 4, 4), 6.0, 1e-12);
  assert_close(dsg_hypervolume(p, NULL, 4, 4, 4), 6.0, 1e-12);
  /* dominated and repeated points add nothing */
  dsg_point q[6] = {pt(3, 1), pt(2, 2), pt(1, 3), pt(3, 3), pt(2, 2), pt(3.5, 1.5)};
  assert_close(dsg_hypervolume(q, NULL, 6, 4, 4), 6.0, 1e-12);
  /* one point: a rectangle */
  assert_close(dsg_hypervolume(p, NULL, 1, 4, 4), 3.0, 1e-12);
  size_t idx[1] = {1};
  assert_close(dsg_hypervolume(p, idx, 1, 4, 4), 4.0, 1e-12);
}

static void test_knee(void **state) {
  (void)state;
  /* convex front: (J1, J2) = (1, 0), (0.2, 0.2), (0, 1): the middle one */
  dsg_point c[3] = {pt(1, 0), pt(0.2, 0.2), pt(0, 1)};
  size_t idx[3] = {0, 1, 2};
  double dist;
  const char *rule;
  assert_int_equal(dsg_knee(c, idx, 3, &dist, &rule), 1);
  assert_close(dist, 0.6 / sqrt(2.0), 1e-12);
  assert_non_null(strstr(rule, "farthest"));
  /* concave: nothing below the line, nearest the ideal corner */
  dsg_point v[3] = {pt(1, 0), pt(0.9, 0.9), pt(0, 1)};
  int k = dsg_knee(v, idx, 3, &dist, &rule);
  assert_true(k == 0 || k == 2);
  assert_non_null(strstr(rule, "nearest the ideal"));
  assert_int_equal(dsg_knee(c, idx, 1, NULL, &rule), 0);
  assert_non_null(strstr(rule, "only point"));
  assert_int_equal(dsg_knee(c, idx, 0, NULL, NULL), -1);
}

/* ---- the search on the reference rig -------------------------------------- */

/* Every front point feasible and dominated by no evaluated point. */
static void assert_nondominated(const dsg_search *s) {
  assert_true(s->n_front > 0);
  for (size_t j = 0; j < s->n_front; j++) {
    const dsg_point *f = &s->archive[s->front[j]];
    assert_true(dsg_feasible(f));
    for (size_t i = 0; i < s->n_archive; i++)
      if (dsg_feasible(&s->archive[i]) && dsg_dominates(&s->archive[i], f))
        fail_msg("front point %zu is dominated by archive point %zu", s->front[j], i);
  }
}

static void test_front_beats_catalogue(void **state) {
  (void)state;
  ab_design *d = reference();
  dsg_catalogue cat;
  catalogue(&cat);
  const double accels[2] = {6, 10};
  for (int a = 0; a < 2; a++) {
    dsg_problem pb;
    problem(d, accels[a], &pb);
    dsg_search_options o;
    dsg_search_options_default(&o);
    o.budget = BUDGET; /* no catalogue seeds: the search alone */
    dsg_search s;
    if (dsg_search_run(ctx, &pb, &o, &s) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
    assert_nondominated(&s);
    dsg_sweep sw;
    if (dsg_sweep_run(ctx, &pb, &cat, 0, &sw) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
    printf("# a = %g: %ld evaluations, front %zu, hypervolume %.5g m s (catalogue in bounds %.5g)\n",
           accels[a], s.evaluations, s.n_front, s.hypervolume_m_s, sw.hypervolume_in_bounds_m_s);
    assert_true(s.hypervolume_m_s >= sw.hypervolume_in_bounds_m_s);
    assert_true(s.hypervolume_m_s > 0 && s.hypervolume_normalised <= 1);
    /* the reported hypervolume is that of the reported front */
    assert_close(s.hypervolume_m_s,
                        dsg_hypervolume(s.archive, NULL, s.n_archive, s.ref_peak_m, s.ref_delay_s),
                        1e-15);
    dsg_sweep_free(&sw);
    dsg_search_free(&s);
    dsg_problem_free(&pb);
  }
  dsg_catalogue_free(&cat);
  ab_design_destroy(d);
}

static void same_points(const dsg_point *a, const dsg_point *b, size_t n) {
  for (size_t i = 0; i < n; i++) {
    /* bitwise: the same simulations in the same order */
    assert_memory_equal(&a[i].density_kg_m3, &b[i].density_kg_m3, sizeof(double));
    assert_memory_equal(&a[i].viscosity_mm2_s, &b[i].viscosity_mm2_s, sizeof(double));
    assert_memory_equal(&a[i].peak_amplitude_m, &b[i].peak_amplitude_m, sizeof(double));
    assert_memory_equal(&a[i].sync_delay_s, &b[i].sync_delay_s, sizeof(double));
    assert_memory_equal(&a[i].residual_amplitude_m, &b[i].residual_amplitude_m, sizeof(double));
    assert_int_equal(a[i].infeasible, b[i].infeasible);
  }
}

static void test_threads_same_front(void **state) {
  (void)state;
  ab_design *d = reference();
  dsg_problem pb;
  problem(d, 10, &pb);
  dsg_search s[2];
  for (int k = 0; k < 2; k++) {
    dsg_search_options o;
    dsg_search_options_default(&o);
    o.budget = BUDGET / 2;
    o.n_threads = k + 1;
    if (dsg_search_run(ctx, &pb, &o, &s[k]) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  }
  assert_int_equal(s[0].n_archive, s[1].n_archive);
  same_points(s[0].archive, s[1].archive, s[0].n_archive);
  assert_int_equal(s[0].n_front, s[1].n_front);
  for (size_t j = 0; j < s[0].n_front; j++) assert_int_equal(s[0].front[j], s[1].front[j]);
  assert_memory_equal(&s[0].hypervolume_m_s, &s[1].hypervolume_m_s, sizeof(double));
  assert_int_equal(s[0].knee, s[1].knee);
  dsg_search_free(&s[0]), dsg_search_free(&s[1]);
  dsg_problem_free(&pb);
  ab_design_destroy(d);
}

/* ---- the search over a temperature range ---------------------------------- */

static void set(ab_design *d, const char *assignment) {
  if (ab_design_set_assignment(ctx, d, assignment) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
}

/* With fluid.temperature_min_c .. _max_c the search judges each fluid by its
 * worst case over the range: the optimum's J1 and J2 are the largest of the
 * fluid run at the range's ends on their own (viscosity by Andrade's law
 * through search.viscosity_vtc, written out here from fluid_law.h's vtc),
 * and the optimum is not the one found without the range. */
static void test_search_over_temperature(void **state) {
  (void)state;
  ab_design *d = reference(), *dt = NULL;
  if (ab_design_copy(ctx, d, &dt) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  set(dt, "fluid.temperature_min_c=10");
  set(dt, "fluid.temperature_max_c=60");
  set(dt, "search.temperature_points=2"); /* the ends only: half the cost of 3 */
  dsg_problem pb[2];
  problem(d, 6, &pb[0]);
  problem(dt, 6, &pb[1]);
  dsg_search s[2];
  for (int k = 0; k < 2; k++) {
    dsg_search_options o;
    dsg_search_options_default(&o);
    o.budget = BUDGET / 2;
    if (dsg_search_run(ctx, &pb[k], &o, &s[k]) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
    assert_true(s[k].knee >= 0);
  }
  assert_int_equal(s[0].n_temps, 1);
  assert_int_equal(s[1].n_temps, 2);
  assert_int_equal(s[1].simulations, 2 * s[1].evaluations);
  const dsg_point *k0 = &s[0].archive[s[0].front[s[0].knee]];
  const dsg_point *k1 = &s[1].archive[s[1].front[s[1].knee]];

  /* Andrade through the coefficient: ln nu = a + b / T, nu(98.9) / nu(37.8) = 1 - vtc */
  const double K = 273.15, vtc = 0.59;
  double b = -log(1 - vtc) / (1 / (37.8 + K) - 1 / (98.9 + K));
  double rho[2] = {k1->density_kg_m3, k1->density_kg_m3}, nu[2];
  const double t_c[2] = {10, 60};
  for (int j = 0; j < 2; j++) {
    nu[j] = k1->viscosity_mm2_s * exp(b / (t_c[j] + K) - b / (25 + K));
    assert_close(nu[j], dsg_search_viscosity_at(&pb[1], k1->viscosity_mm2_s, j), 1e-12 * nu[j]);
    nu[j] = dsg_search_viscosity_at(&pb[1], k1->viscosity_mm2_s, j); /* the same bits as the search */
  }
  dsg_point ends[2];
  if (dsg_evaluate_batch(ctx, &pb[1], 1, 2, rho, nu, ends) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  printf("# over 10..60 degC: knee %.1f kg/m^3, %.4g mm^2/s at 25 degC (%.4g / %.4g at the ends): "
         "worst J1 %.6g mm, J2 %.4g s; J1 at the ends %.6g / %.6g mm\n",
         k1->density_kg_m3, k1->viscosity_mm2_s, nu[0], nu[1], 1e3 * k1->peak_amplitude_m,
         k1->sync_delay_s, 1e3 * ends[0].peak_amplitude_m, 1e3 * ends[1].peak_amplitude_m);
  printf("# at 25 degC only: knee %.1f kg/m^3, %.4g mm^2/s, J1 %.6g mm, J2 %.4g s\n",
         k0->density_kg_m3, k0->viscosity_mm2_s, 1e3 * k0->peak_amplitude_m, k0->sync_delay_s);
  assert_true(dsg_feasible(&ends[0]) && dsg_feasible(&ends[1]));
  /* bitwise: a re-armed simulation gives the same bits as a fresh one */
  double j1 = fmax(ends[0].peak_amplitude_m, ends[1].peak_amplitude_m);
  double j2 = fmax(ends[0].sync_delay_s, ends[1].sync_delay_s);
  assert_memory_equal(&k1->peak_amplitude_m, &j1, sizeof j1);
  assert_memory_equal(&k1->sync_delay_s, &j2, sizeof j2);
  /* the range changes the answer */
  assert_true(k1->density_kg_m3 != k0->density_kg_m3 || k1->viscosity_mm2_s != k0->viscosity_mm2_s);
  assert_true(fabs(k1->peak_amplitude_m - k0->peak_amplitude_m) > 1e-3 * k0->peak_amplitude_m);
  for (int k = 0; k < 2; k++) dsg_search_free(&s[k]), dsg_problem_free(&pb[k]);
  ab_design_destroy(dt);
  ab_design_destroy(d);
}

/* ---- bad bounds and bad catalogues ---------------------------------------- */

static void test_bad_bounds(void **state) {
  (void)state;
  ab_design *d = reference();
  dsg_problem pb;
  static const struct {
    const char *key;
    double value;
    const char *text;
  } bad[] = {{"search.density_min_kg_m3", 1400, "search.density"},
             {"search.viscosity_min_mm2_s", 2000, "search.viscosity"},
             {"search.density_max_kg_m3", 7850, "search.density_max_kg_m3"},
             {"search.density_max_kg_m3", 9000, "search.density_max_kg_m3"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    ab_design *c = NULL;
    assert_int_equal(ab_design_copy(ctx, d, &c), AB_OK);
    assert_int_equal(ab_design_set_number(ctx, c, bad[i].key, bad[i].value), AB_OK);
    assert_true(ab_design_validate(ctx, c) < 0);
    assert_non_null(strstr(ab_ctx_errmsg(ctx), bad[i].text));
    assert_true(dsg_problem_init(ctx, c, NAN, &pb) < 0);
    assert_null(pb.base);
    ab_design_destroy(c);
  }
  assert_true(dsg_problem_init(ctx, d, -1, &pb) < 0);
  ab_design_destroy(d);
}

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static void test_bad_catalogue(void **state) {
  (void)state;
  static const struct {
    const char *text, *message;
  } bad[] = {
      {"name,density_kg_m3,viscosity_mm2_s\nwater,997,0.89\n", ":1: header lacks column 'source'"},
      {"name,density_kg_m3,viscosity_mm2_s,source,colour\n", ":1: unknown column 'colour'"},
      {"# c\nname,density_kg_m3,viscosity_mm2_s,source\nwater,997,0.89,x\noil,abc,3,y\n",
       ":4: column 'density_kg_m3': 'abc' is not a number"},
      {"name,density_kg_m3,viscosity_mm2_s,source\nwater,997,0.89\n", ":2: 3 fields, the header has 4"},
      {"name,density_kg_m3,viscosity_mm2_s,source\nwater,997,-1,x\n", ":2: column 'viscosity_mm2_s'"},
      {"name,density_kg_m3,viscosity_mm2_s,source\n", "no fluids"},
      {"# only comments\n", "no header"},
      {"name,density_kg_m3,viscosity_mm2_s,source\n\"water,997,0.89,x\n", ":2: malformed CSV"},
  };
  char path[] = "/tmp/autobal-catalogue-XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    write_file(path, bad[i].text);
    dsg_catalogue c;
    assert_int_equal(dsg_catalogue_load(ctx, path, &c), AB_ERR_PARSE);
    assert_non_null(strstr(ab_ctx_errmsg(ctx), path));
    if (!strstr(ab_ctx_errmsg(ctx), bad[i].message))
      fail_msg("case %zu: '%s' lacks '%s'", i, ab_ctx_errmsg(ctx), bad[i].message);
    assert_int_equal(c.n, 0);
  }
  remove(path);
  dsg_catalogue c;
  assert_int_equal(dsg_catalogue_load(ctx, "/nonexistent/fluids.csv", &c), AB_ERR_IO);
}

static void test_catalogue_contents(void **state) {
  (void)state;
  dsg_catalogue c;
  catalogue(&c);
  assert_true(c.n >= 20);
  static const char *const must[] = {"silicone oil 0.65 cSt", "silicone oil 1000 cSt", "water",
                                     "ethanol", "ethylene glycol", "glycerol", "glycerol-water",
                                     "mineral oil"};
  for (size_t k = 0; k < sizeof must / sizeof must[0]; k++) {
    int found = 0;
    for (size_t i = 0; i < c.n; i++) found |= strncmp(c.fluid[i].name, must[k], strlen(must[k])) == 0;
    if (!found) fail_msg("catalogue lacks '%s'", must[k]);
  }
  for (size_t i = 0; i < c.n; i++) {
    assert_true(c.fluid[i].density_kg_m3 > 500 && c.fluid[i].density_kg_m3 < 1500);
    assert_true(c.fluid[i].viscosity_mm2_s > 0.3 && c.fluid[i].viscosity_mm2_s < 2000);
    assert_true(strlen(c.fluid[i].source) > 0);
  }
  dsg_catalogue_free(&c);
}

/* ---- the physical trade-off over the silicone-oil series ------------------ */

typedef struct run {
  double nu, j1, j2, slip_rev, cos_psi_peak;
} run;

/* Run every silicone oil of the catalogue at accel: J1, J2, the revolutions
 * the ball has slipped behind the rotor when the rotor passes the critical
 * speed, and cos psi at the peak (1: ball on the unbalance's side, -1:
 * opposite it). */
static size_t silicone_runs(const ab_design *d, double accel, run *out) {
  dsg_catalogue cat;
  catalogue(&cat);
  dsg_problem pb;
  problem(d, accel, &pb);
  double w1;
  if (ab_design_get_number(ctx, d, "rotor.natural_frequency_rad_s", &w1)) fail_msg("%s", ab_ctx_errmsg(ctx));
  double t_crit = w1 / accel; /* the rotor passes the critical speed */
  size_t n = 0;
  for (size_t i = 0; i < cat.n; i++) {
    if (strncmp(cat.fluid[i].name, "silicone oil", 12) != 0) continue;
    double rho = cat.fluid[i].density_kg_m3, nu = cat.fluid[i].viscosity_mm2_s;
    ab_design *c = NULL;
    ab_sim *sim = NULL;
    ab_metrics m;
    if (ab_design_copy(ctx, pb.base, &c) || ab_design_set_number(ctx, c, "fluid.density_kg_m3", rho) ||
        ab_design_set_number(ctx, c, "fluid.viscosity_mm2_s", nu) ||
        ab_design_set_number(ctx, c, "fluid.beta_fl", dsg_beta_for(&pb, rho, nu)) ||
        ab_sim_create(ctx, c, &sim) || ab_sim_run(sim) || ab_sim_metrics(sim, &m))
      fail_msg("%s", ab_ctx_errmsg(ctx));
    const double *t = ab_sim_column(sim, AB_COL_T), *amp = ab_sim_column(sim, AB_COL_AMPLITUDE);
    const double *psi = ab_sim_ball_psi(sim, 0);
    size_t peak = 0, crit = 0;
    for (size_t k = 0; k < ab_sim_n_samples(sim); k++) {
      if (t[k] <= m.t_nominal_s && amp[k] > amp[peak]) peak = k;
      if (t[k] <= t_crit) crit = k;
    }
    run r = {nu, m.peak_amplitude_m, m.sync_delay_s, (psi[0] - psi[crit]) / (2 * M_PI), cos(psi[peak])};
    out[n++] = r;
    printf("# a = %g, %-22s J1 %.3f mm, J2 %.3f s, slip at critical speed %.3f rev, cos psi at peak %+.2f\n", accel,
           cat.fluid[i].name, 1e3 * r.j1, r.j2, r.slip_rev, r.cos_psi_peak);
    ab_sim_destroy(sim);
    ab_design_destroy(c);
  }
  dsg_problem_free(&pb);
  dsg_catalogue_free(&cat);
  return n;
}

/* Spearman rank correlation (no ties expected but handled by average ranks). */
static double ranks_corr(const double *x, const double *y, size_t n) {
  double rx[32], ry[32];
  for (size_t i = 0; i < n; i++) {
    double a = 0, b = 0, ea = 0, eb = 0;
    for (size_t j = 0; j < n; j++) {
      a += x[j] < x[i], ea += x[j] == x[i];
      b += y[j] < y[i], eb += y[j] == y[i];
    }
    rx[i] = a + (ea + 1) / 2, ry[i] = b + (eb + 1) / 2;
  }
  double mx = 0, my = 0, sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < n; i++) mx += rx[i] / n, my += ry[i] / n;
  for (size_t i = 0; i < n; i++)
    sxy += (rx[i] - mx) * (ry[i] - my), sxx += (rx[i] - mx) * (rx[i] - mx), syy += (ry[i] - my) * (ry[i] - my);
  return sxy / sqrt(sxx * syy);
}

/* Over the silicone oils 0.65 .. 1000 mm^2/s on the reference rig:
 *  - more drag makes the ball follow sooner: the slip behind the rotor
 *    when the rotor passes the critical speed falls strictly with viscosity
 *    (at 2 and 6 rad/s^2);
 *  - it synchronises sooner: Delta t falls with viscosity (rank correlation
 *    below -0.8; not strictly: J2 is a last-crossing time, and 1.5 cSt at
 *    6 rad/s^2 crosses into the band just at nominal speed);
 *  - the peak rises with viscosity, the paper's price, only where the ball
 *    is caught before it has slipped a revolution: at 6 rad/s^2 from 100 to
 *    500 mm^2/s, and at the slow 2 rad/s^2 ramp from 3 mm^2/s up. Elsewhere
 *    J1 is a sawtooth in viscosity, because it is set by where the ball sits
 *    at the passage (cos psi there correlates with J1), i.e. by the slip
 *    modulo one revolution, not by the drag itself. */
static void test_silicone_tradeoff(void **state) {
  (void)state;
  ab_design *d = reference();
  run r6[16], r2[16];
  size_t n = silicone_runs(d, 6, r6);
  assert_int_equal(silicone_runs(d, 2, r2), n);
  assert_true(n >= 14);
  double nu[16] = {0}, j1[16] = {0}, j2[16] = {0}, cs[16] = {0};
  for (size_t i = 0; i < n; i++) nu[i] = r6[i].nu, j1[i] = r6[i].j1, j2[i] = r6[i].j2, cs[i] = r6[i].cos_psi_peak;
  for (size_t i = 1; i < n; i++) {
    assert_true(r6[i].nu > r6[i - 1].nu); /* catalogue order */
    assert_true(r6[i].slip_rev < r6[i - 1].slip_rev);
    assert_true(r2[i].slip_rev < r2[i - 1].slip_rev);
  }
  double rho_dt = ranks_corr(nu, j2, n), rho_cos = ranks_corr(j1, cs, n);
  printf("# 6 rad/s^2: rank correlation of nu with Delta t %.2f, of J1 with cos psi at the peak %.2f\n",
         rho_dt, rho_cos);
  assert_true(rho_dt < -0.8);
  assert_true(r6[n - 1].j2 < r6[0].j2);
  assert_true(rho_cos > 0.5);
  /* the last tooth at 6 rad/s^2: 100, 200, 350, 500 mm^2/s */
  size_t k100 = 0;
  while (k100 < n && r6[k100].nu < 100) k100++;
  for (size_t i = k100 + 1; i < n && r6[i].nu <= 500; i++) assert_true(r6[i].j1 > r6[i - 1].j1);
  /* the slow ramp: Delta t never rises, J1 rises from 3 mm^2/s on */
  for (size_t i = 1; i < n; i++) {
    assert_true(r2[i].j2 <= r2[i - 1].j2 + 1e-9);
    if (r2[i - 1].nu >= 3) assert_true(r2[i].j1 > r2[i - 1].j1);
  }
  ab_design_destroy(d);
}

int main(void) {
  ctx = ab_ctx_create();
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_front_filter),       cmocka_unit_test(test_hypervolume_exact),
      cmocka_unit_test(test_knee),               cmocka_unit_test(test_bad_bounds),
      cmocka_unit_test(test_bad_catalogue),      cmocka_unit_test(test_catalogue_contents),
      cmocka_unit_test(test_front_beats_catalogue), cmocka_unit_test(test_threads_same_front),
      cmocka_unit_test(test_silicone_tradeoff), cmocka_unit_test(test_search_over_temperature),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  ab_ctx_destroy(ctx);
  return rc;
}
