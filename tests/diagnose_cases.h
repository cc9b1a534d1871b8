/* diagnose_cases.h -- the proof of the diagnosis: synthetic recordings made
 * with an effect on, diagnosed from a design with it off. The diagnosis
 * must name the hidden effect first, recover its parameters within 3
 * standard errors, and improve the fit; with nothing hidden it must add
 * nothing. Each case prints a row of the README's table. */
#ifndef AB_TESTS_DIAGNOSE_CASES_H
#define AB_TESTS_DIAGNOSE_CASES_H

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "diagnose/diagnose.h"
#include "fit_helpers.h"
#include "solve/sim_impl.h"

typedef struct dx_case {
  const char *name;
  const char *record[6];   /* design settings the recording is made with */
  const char *diagnose[4]; /* settings of the design that is diagnosed */
  const char *expect[2];   /* effects that must be added, first one first */
  const char *truth_key[3];
  double truth[3];
  double noise;
  unsigned long seed;
  /* out-of-library physics through the test-only hook (NULL: none) and the
   * correction family the diagnosis must then pick (NULL: none) */
  void (*extra)(void *, const mdl_params *, const mdl_extra_state *, double *, double *, double *);
  const char *generic;
  double dropout;
  int geometry_off; /* record with ball volume and track radius 0.1 % off the design's */
  int must_explain; /* out of the library: the family must be found and reach the floor */
  const char *design; /* design file under the source folder (NULL: the reference rig) */
} dx_case;

static inline ab_design *case_design(ab_ctx *ctx, const dx_case *c) {
  return c->design ? load_design(ctx, c->design) : load_reference(ctx);
}

static inline int add_extra(ab_sim *sim, void *user) {
  mdl_extra_force f = {.fn = (void (*)(void *, const mdl_params *, const mdl_extra_state *, double *, double *,
                                       double *))user};
  return sim_set_extra_force(sim, &f);
}

/* A real rig's geometry is never the design's exactly. */
static inline void offset_geometry(ab_ctx *ctx, ab_design *d) {
  double m, dia, r;
  ab_design_get_number(ctx, d, "ball.mass_g", &m);
  ab_design_get_number(ctx, d, "ball.diameter_mm", &dia);
  ab_design_get_number(ctx, d, "ball.track_radius_mm", &r);
  set_number(ctx, d, "ball.mass_g", 1.001 * m); /* volume 0.1 % up at the same density */
  if (isfinite(dia)) set_number(ctx, d, "ball.diameter_mm", cbrt(1.001) * dia);
  set_number(ctx, d, "ball.track_radius_mm", 1.001 * r);
}

static inline void apply_all(ab_ctx *ctx, ab_design *d, const char *const *sets, int n) {
  for (int i = 0; i < n && sets[i]; i++)
    if (ab_design_set_assignment(ctx, d, sets[i]) != AB_OK) {
      fprintf(stderr, "%s\n", ab_ctx_errmsg(ctx));
      exit(1);
    }
}

static inline int added(const dx_result *r, const char *effect) {
  for (int i = 0; i < r->n_added; i++)
    if (strcmp(r->added[i].effect, effect) == 0) return 1;
  return 0;
}

/* Angles are compared modulo a turn. */
static inline double param_error(const char *key, double value, double truth) {
  double e = value - truth;
  if (strstr(key, "_rad")) e = remainder(e, 2 * M_PI);
  return e;
}

/* The final model's values of the case's truth keys, each within 3
 * standard errors of the truth; returns the failures. */
static inline int check_truth(const dx_case *c, const dx_result *r) {
  int failures = 0;
  for (int k = 0; k < 3 && c->truth_key[k]; k++) {
    int found_key = 0;
    const ab_fit *fit = r->final_fit; /* the final model has every parameter */
    for (int j = 0; j < ab_fit_n_params(fit); j++) {
      if (strcmp(ab_fit_param_name(fit, j), c->truth_key[k]) != 0) continue;
      found_key = 1;
      double v = ab_fit_value(fit, j), se = ab_fit_stderr(fit, j);
      double err = param_error(c->truth_key[k], v, c->truth[k]);
      printf("    %s = %.5g +- %.2g (truth %.5g, %+.1f se)%s\n", c->truth_key[k], v, se, c->truth[k], err / se,
             ab_fit_at_bound(fit, j) ? " AT BOUND" : "");
      if (!(fabs(err) <= 3 * se)) printf("FAIL %s: %s outside 3 standard errors\n", c->name, c->truth_key[k]), failures++;
    }
    if (!found_key) printf("FAIL %s: %s was not fitted\n", c->name, c->truth_key[k]), failures++;
  }
  return failures;
}

static inline void case_progress(void *user, const char *what) {
  (void)user;
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  fprintf(stderr, "  [diagnose %.1f] %s\n", (double)now.tv_sec + 1e-9 * (double)now.tv_nsec, what);
}

static inline int run_case(const dx_case *c) {
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = case_design(ctx, c);
  apply_all(ctx, d, c->record, 6);
  if (c->geometry_off && !getenv("AUTOBAL_TEST_EXACT_GEOMETRY")) offset_geometry(ctx, d);
  char dir[] = "/tmp/autobal-dx-XXXXXX", path[512];
  if (!mkdtemp(dir)) return 1;
  snprintf(path, sizeof path, "%s/rec.csv", dir);
  io_record_opts ro = {.fps = 25, .noise_rad = c->noise > 0 ? c->noise : 0.004, .seed = c->seed,
                       .dropout = c->dropout, .prepare = c->extra ? add_extra : NULL, .prepare_user = (void *)c->extra};
  ab_recording *rec = NULL;
  if (io_make_recording(ctx, d, &ro, path, NULL) != AB_OK || ab_recording_load(ctx, path, &rec) != AB_OK) {
    fprintf(stderr, "%s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  /* AUTOBAL_TEST_KEEP=DIR (on the same file system as /tmp) keeps the
   * recording as DIR/<case name>.csv, to study a case with the CLI;
   * AUTOBAL_TEST_EXACT_GEOMETRY records with the design's geometry and
   * AUTOBAL_TEST_KNOT=S diagnoses on drive knots every S seconds, to tell
   * a geometry's or a drive's part in a case's result from the search's */
  const char *keep = getenv("AUTOBAL_TEST_KEEP");
  char kept[600];
  snprintf(kept, sizeof kept, "%s/%s.csv", keep ? keep : ".", c->name);
  for (char *q = kept + strlen(keep ? keep : ".") + 1; *q; q++)
    if (*q == '/' || *q == ' ') *q = '_';
  if (!keep || rename(path, kept) != 0) unlink(path);
  rmdir(dir);
  ab_design_destroy(d);
  d = case_design(ctx, c);
  apply_all(ctx, d, c->diagnose, 4);
  dx_options o;
  dx_options_default(&o);
  if (getenv("AUTOBAL_TEST_VERBOSE")) o.fit.progress = case_progress;
  if (getenv("AUTOBAL_TEST_KNOT")) o.fit.knot_dt_s = atof(getenv("AUTOBAL_TEST_KNOT"));
  dx_result r;
  if (dx_diagnose(ctx, d, rec, &o, &r) != AB_OK) {
    fprintf(stderr, "diagnose: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  int failures = 0;
  char found[256] = "nothing";
  if (r.n_added || r.has_generic) found[0] = '\0';
  for (int i = 0; i < r.n_added; i++) {
    strncat(found, i ? ", " : "", sizeof found - strlen(found) - 1);
    strncat(found, r.added[i].effect, sizeof found - strlen(found) - 1);
  }
  if (r.has_generic) {
    strncat(found, r.n_added ? ", " : "", sizeof found - strlen(found) - 1);
    strncat(found, "generic ", sizeof found - strlen(found) - 1);
    strncat(found, r.generic.name, sizeof found - strlen(found) - 1);
  }
  double dbic = 0;
  for (int i = 0; i < r.n_added; i++) dbic += r.added[i].delta_bic;
  if (r.has_generic) dbic += r.generic.delta_bic;
  printf("| %s | %s | %s | %.1f | %.4f \u2192 %.4f (floor %.4f) | %.0f s |\n", c->name, found,
         dx_verdict_class_name(r.verdict_class), dbic, r.base.rms_angle_rad, r.final.rms_angle_rad,
         r.final_mismatch.sigma_psi * sqrt(r.final_mismatch.floor_per_frame), r.wall_time_s);
  printf("    verdict: %s\n", r.verdict);
  for (int j = 0; r.has_generic && j < r.generic.n_terms; j++)
    printf("    %s %s: %.4g +- %.2g %s\n", r.generic.name, r.generic.term_name[j], r.generic.value[j],
           r.generic.stderr_[j], r.generic.term_unit[j]);
  for (int k = 0; getenv("AUTOBAL_TEST_VERBOSE") && k < r.n_rounds; k++)
    for (int i = 0; i < r.round[k].n_candidates; i++) {
      const dx_candidate *cd = &r.round[k].candidate[i];
      printf("    round %d %s%-24s %s dBIC %+.1f %s\n", k + 1, i == r.round[k].chosen ? "*" : " ", cd->effect,
             cd->fitted ? (cd->screened ? "screened" : "fitted") : "FAILED", cd->delta_bic, cd->failure);
    }
  if (c->generic) {
    /* Out of the library: no named effect may be given as the explanation;
     * the right family reaches the floor, or the verdict says that a
     * mismatch remains and where. */
    if (r.verdict_class == DX_EXPLAINED && r.n_added)
      printf("FAIL %s: claimed library effect %s\n", c->name, found), failures++;
    if (r.verdict_class == DX_EXPLAINED && (!r.has_generic || strcmp(r.generic.name, c->generic) != 0))
      printf("FAIL %s: explained by %s, expected %s\n", c->name, r.has_generic ? r.generic.name : "no correction",
             c->generic), failures++;
    if (r.verdict_class != DX_EXPLAINED && (r.verdict_class == DX_ADEQUATE || r.final_mismatch.adequate))
      printf("FAIL %s: class %s\n", c->name, dx_verdict_class_name(r.verdict_class)), failures++;
    if (r.verdict_class != DX_EXPLAINED) printf("    (a mismatch remains: %d windows located)\n", r.final_mismatch.n_windows);
    if (c->must_explain && r.verdict_class != DX_EXPLAINED)
      printf("FAIL %s: class %s, the %s family does not reach the floor\n", c->name,
             dx_verdict_class_name(r.verdict_class), c->generic), failures++;
    if (c->must_explain && r.n_added) printf("FAIL %s: library effect %s kept\n", c->name, found), failures++;
    if (r.verdict_class == DX_EXPLAINED) failures += check_truth(c, &r);
  } else {
    if (!r.final_mismatch.adequate)
      printf("FAIL %s: final model not adequate (%.2fx the floor)\n", c->name, r.final_mismatch.excess), failures++;
    if (r.has_generic) printf("FAIL %s: generic %s added to an in-library case\n", c->name, r.generic.name), failures++;
  }
  if (!c->expect[0] && !c->generic) {
    if (r.n_added != 0) printf("FAIL %s: added %s to an adequate model\n", c->name, found), failures++;
    if (r.verdict_class != DX_ADEQUATE) printf("FAIL %s: class %s\n", c->name, dx_verdict_class_name(r.verdict_class)), failures++;
  } else if (c->expect[0]) {
    for (int e = 0; e < 2 && c->expect[e]; e++)
      if (!added(&r, c->expect[e])) printf("FAIL %s: %s not found\n", c->name, c->expect[e]), failures++;
    int expected = c->expect[1] ? 2 : 1;
    if (r.n_added > expected) printf("FAIL %s: more effects than hidden: %s\n", c->name, found), failures++;
    if (!(r.final.rms_angle_rad < r.base.rms_angle_rad)) printf("FAIL %s: fit did not improve\n", c->name), failures++;
    failures += check_truth(c, &r);
  }
  /* every candidate scanned over the whole recording ends at least as
   * good as its own scan there. A scan over the first seconds only (the
   * drag law's, t <= 8 s) is repaired by a fit from its point on the whole
   * recording, which goes down there but may rise on those seconds: beside
   * a bushing under a constant-C_D design the drag law's cost on t <= 8 s
   * went from the scan's 7.8e6 to 1.1e7 as the whole fell */
  for (int k = 0; k < r.n_rounds; k++)
    for (int i = 0; i < r.round[k].n_candidates; i++) {
      const dx_candidate *cd = &r.round[k].candidate[i];
      if (cd->fitted && isfinite(cd->scan_cost) && !(cd->scan_horizon_s > 0) &&
          !(cd->fit_cost <= cd->scan_cost * (1 + 1e-9)))
        printf("FAIL %s: %s fit %.6g worse than its scan %.6g\n", c->name, cd->effect, cd->fit_cost, cd->scan_cost),
            failures++;
    }
  dx_result_free(&r);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return failures;
}

/* All cases, or those whose index is given on the command line. */
static inline int run_cases_argv(const dx_case *cases, int n, int argc, char **argv) {
  int failed = 0, run = 0;
  printf("| hidden effect | found | class | \u0394BIC | RMS \u03c8 before \u2192 after [rad] | time |\n"
         "|---|---|---|---|---|---|\n");
  for (int i = 0; i < n; i++) {
    int chosen = argc <= 1;
    for (int a = 1; a < argc; a++) chosen |= atoi(argv[a]) == i;
    if (!chosen) continue;
    run++;
    failed += run_case(&cases[i]) > 0;
    fflush(stdout);
  }
  printf("%d passed, %d failed\n", run - failed, failed);
  return failed > 0;
}
static inline int run_cases(const dx_case *cases, int n) { return run_cases_argv(cases, n, 1, NULL); }

#endif
