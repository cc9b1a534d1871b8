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

#include "diagnose/diagnose.h"
#include "fit_helpers.h"

typedef struct dx_case {
  const char *name;
  const char *record[6];   /* design settings the recording is made with */
  const char *diagnose[4]; /* settings of the design that is diagnosed */
  const char *expect[2];   /* effects that must be added, first one first */
  const char *truth_key[3];
  double truth[3];
  double noise;
  unsigned long seed;
} dx_case;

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

static inline int run_case(const dx_case *c) {
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = load_reference(ctx);
  apply_all(ctx, d, c->record, 6);
  char dir[] = "/tmp/autobal-dx-XXXXXX", path[512];
  if (!mkdtemp(dir)) return 1;
  snprintf(path, sizeof path, "%s/rec.csv", dir);
  io_record_opts ro = {.fps = 25, .noise_rad = c->noise > 0 ? c->noise : 0.004, .seed = c->seed};
  ab_recording *rec = NULL;
  if (io_make_recording(ctx, d, &ro, path, NULL) != AB_OK || ab_recording_load(ctx, path, &rec) != AB_OK) {
    fprintf(stderr, "%s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  unlink(path);
  rmdir(dir);
  ab_design_destroy(d);
  d = load_reference(ctx);
  apply_all(ctx, d, c->diagnose, 4);
  dx_options o;
  dx_options_default(&o);
  dx_result r;
  if (dx_diagnose(ctx, d, rec, &o, &r) != AB_OK) {
    fprintf(stderr, "diagnose: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  int failures = 0;
  char found[256] = "nothing";
  if (r.n_added) found[0] = '\0';
  for (int i = 0; i < r.n_added; i++) {
    strncat(found, i ? ", " : "", sizeof found - strlen(found) - 1);
    strncat(found, r.added[i].effect, sizeof found - strlen(found) - 1);
  }
  double dbic = 0;
  for (int i = 0; i < r.n_added; i++) dbic += r.added[i].delta_bic;
  printf("| %s | %s | %.1f | %.4f \u2192 %.4f | %.0f s |\n", c->name, found, dbic, r.base.rms_angle_rad,
         r.final.rms_angle_rad, r.wall_time_s);
  if (!c->expect[0]) {
    if (r.n_added != 0) printf("FAIL %s: added %s to an adequate model\n", c->name, found), failures++;
  } else {
    if (r.n_added == 0 || strcmp(r.added[0].effect, c->expect[0]) != 0)
      printf("FAIL %s: first added is %s, expected %s\n", c->name, found, c->expect[0]), failures++;
    for (int e = 0; e < 2 && c->expect[e]; e++)
      if (!added(&r, c->expect[e])) printf("FAIL %s: %s not found\n", c->name, c->expect[e]), failures++;
    if (!(r.final.rms_angle_rad < r.base.rms_angle_rad)) printf("FAIL %s: fit did not improve\n", c->name), failures++;
    const dx_candidate *last = r.n_added ? &r.added[r.n_added - 1] : NULL; /* has every parameter */
    for (int k = 0; k < 3 && c->truth_key[k] && last; k++) {
      int found_key = 0;
      for (int j = 0; j < last->n_params; j++) {
        if (strcmp(last->param_name[j], c->truth_key[k]) != 0) continue;
        found_key = 1;
        double err = param_error(c->truth_key[k], last->param_value[j], c->truth[k]);
        printf("    %s = %.5g +- %.2g (truth %.5g, %+.1f se)\n", c->truth_key[k], last->param_value[j],
               last->param_stderr[j], c->truth[k], err / last->param_stderr[j]);
        if (!(fabs(err) <= 3 * last->param_stderr[j]))
          printf("FAIL %s: %s outside 3 standard errors\n", c->name, c->truth_key[k]), failures++;
      }
      if (!found_key) printf("FAIL %s: %s was not fitted\n", c->name, c->truth_key[k]), failures++;
    }
  }
  dx_result_free(&r);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return failures;
}

static inline int run_cases(const dx_case *cases, int n) {
  int failures = 0;
  printf("| hidden effect | found | \u0394BIC | RMS \u03c8 before \u2192 after [rad] | time |\n|---|---|---|---|---|\n");
  for (int i = 0; i < n; i++) failures += run_case(&cases[i]);
  printf("%d passed, %d failed\n", n - (failures > 0), failures > 0);
  return failures > 0;
}

#endif
