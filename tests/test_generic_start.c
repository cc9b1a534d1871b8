/* test_generic_start.c -- where a correction family's fit starts
 * (src/diagnose/generic_start.c): the linear terms at 0, unbalance_step's
 * onset and width at shares of the run, and the onset's scan, which on a
 * recording with a step must land on the grid point next to it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "diagnose/diagnose.h"
#include "fit_helpers.h"

#define BETA 720e-6
#define MU 1.5e-4
#define ONSET_S 13.3 /* between two of the scan's grid points (13.02 and 14.06 s on 25 s) */

static double value(const ab_design *d, const char *key) { return d->value[des_key_id(key)]; }

static void test_starts(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = load_reference(ctx);
  double end_s = value(d, "drive.end_s");
  assert_true(end_s > 0);
  assert_int_equal(ab_design_set(ctx, d, "correction.family", "unbalance_step"), AB_OK);
  assert_int_equal(dx_generic_start(ctx, d, AB_CORR_UNBALANCE_STEP, NULL), AB_OK);
  assert_true(value(d, "correction.c0") == 0 && value(d, "correction.c1") == 0);
  assert_true(fabs(value(d, "correction.c2") - 0.5 * end_s) < 1e-12);
  assert_true(fabs(value(d, "correction.c3") - 0.01 * end_s) < 1e-12);
  /* a scanned start given in the change is taken */
  dx_change ch = {.kind = DX_GENERIC, .add = AB_CORR_UNBALANCE_STEP, .has_scanned = 1, .scanned = 7.5};
  assert_int_equal(dx_generic_start(ctx, d, AB_CORR_UNBALANCE_STEP, &ch), AB_OK);
  assert_true(value(d, "correction.c2") == 7.5);
  /* a linear family has no scan */
  assert_false(dx_generic_scanned(AB_CORR_UNBALANCE_TIME));
  assert_true(dx_generic_scanned(AB_CORR_UNBALANCE_STEP));
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

static void test_scan_finds_onset(void **state) {
  (void)state;
  const char *step[] = {"correction.family=unbalance_step", "correction.c0=30", "correction.c2=13.3",
                        "correction.c3=0.3", NULL};
  recorded_rig f;
  record_rig(&f, step, BETA, MU, 0.004, 11);
  assert_int_equal(ab_design_set(f.ctx, f.d, "correction.family", "unbalance_step"), AB_OK);
  dx_change ch = {.kind = DX_GENERIC, .add = AB_CORR_UNBALANCE_STEP};
  assert_int_equal(dx_generic_start(f.ctx, f.d, AB_CORR_UNBALANCE_STEP, &ch), AB_OK);
  dx_env env = {.design = f.d, .m = f.m};
  assert_int_equal(dx_generic_scan(&env, f.ctx, f.d, AB_CORR_UNBALANCE_STEP, &ch), AB_OK);
  double spacing_s = value(f.d, "drive.end_s") / 24;
  printf("step at %.2f s: the scan's onset %.3f s (grid spacing %.3f s)\n", ONSET_S, ch.scanned, spacing_s);
  assert_true(ch.has_scanned);
  assert_true(fabs(ch.scanned - ONSET_S) <= spacing_s);
  assert_true(value(f.d, "correction.c2") == ch.scanned); /* the design starts there too */
  release_rig(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_starts),
      cmocka_unit_test(test_scan_finds_onset),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
