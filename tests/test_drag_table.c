/* test_drag_table.c -- the design store reads the table drag.table names
 * when the key is set, from the design file or --set, so the sim takes it
 * from the design and never opens a file: a --set table runs like the same
 * table named in a file would, a copy of the design carries it, and a bad
 * table fails at the set with the table's file and line and the setting's
 * origin, leaving the design as it was. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "core/design.h"
#include "fit_helpers.h"

static void table_path(char *buf, size_t n, const char *name) {
  const char *src = getenv("AUTOBAL_SOURCE_DIR");
  snprintf(buf, n, "drag.table=%s/data/drag/%s", src ? src : ".", name);
}

static double delay_of(ab_ctx *ctx, const ab_design *d) {
  ab_sim *sim = NULL;
  if (ab_sim_create(ctx, d, &sim) != AB_OK || ab_sim_run(sim) != AB_OK) fail_msg("%s", ab_ctx_errmsg(ctx));
  ab_metrics m;
  ab_sim_metrics(sim, &m);
  ab_sim_destroy(sim);
  return m.sync_delay_s;
}

static void test_set_table_is_read_and_copied(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = load_reference(ctx), *copy = NULL;
  set_number(ctx, d, "drive.end_s", 16);
  set_number(ctx, d, "solver.output_dt_s", 0.05);
  double wall = delay_of(ctx, d);
  char set[1200];
  table_path(set, sizeof set, "wall-standin.csv");
  assert_int_equal(ab_design_set_assignment(ctx, d, "drag.law=table"), AB_OK);
  assert_int_equal(ab_design_set_assignment(ctx, d, set), AB_OK);
  assert_int_equal(ab_design_copy(ctx, d, &copy), AB_OK);
  ab_design_destroy(d); /* the copy holds its own table */
  double table = delay_of(ctx, copy);
  printf("wall law dt %.4f s, its table %.4f s\n", wall, table);
  assert_true(fabs(table / wall - 1) < 0.01);
  ab_design_destroy(copy);
  ab_ctx_destroy(ctx);
}

static void test_bad_table_fails_at_the_set(void **state) {
  (void)state;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = load_reference(ctx);
  char dir[] = "/tmp/autobal-drag-XXXXXX", csv[600], set[700];
  if (!mkdtemp(dir)) fail();
  snprintf(csv, sizeof csv, "%s/bad.csv", dir);
  FILE *f = fopen(csv, "w");
  fputs("# a table whose Re goes back\nre,cd\n10,4\n100,1.2\n50,1.5\n", f);
  fclose(f);
  snprintf(set, sizeof set, "drag.table=%s", csv);
  assert_int_equal(ab_design_set_assignment(ctx, d, set), AB_ERR_PARSE);
  const char *msg = ab_ctx_errmsg(ctx);
  printf("%s\n", msg);
  assert_non_null(strstr(msg, "--set drag.table="));
  assert_non_null(strstr(msg, "bad.csv:5: drag table: re must increase"));
  assert_int_equal(d->drag_n, 0); /* unchanged: no table, no text */
  assert_null(d->text[AB_KEY_DRAG_TABLE]);
  snprintf(set, sizeof set, "drag.table=%s/missing.csv", dir);
  assert_int_equal(ab_design_set_assignment(ctx, d, set), AB_ERR_IO);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "missing.csv"));
  /* the law without a table is refused by the sim, with the reason */
  assert_int_equal(ab_design_set_assignment(ctx, d, "drag.law=table"), AB_OK);
  ab_sim *sim = NULL;
  assert_int_not_equal(ab_sim_create(ctx, d, &sim), AB_OK);
  assert_non_null(strstr(ab_ctx_errmsg(ctx), "drag.table"));
  unlink(csv);
  rmdir(dir);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_set_table_is_read_and_copied),
      cmocka_unit_test(test_bad_table_fails_at_the_set),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
