/* fuzz_drag_table.c -- libFuzzer harness of the drag table reader. An
 * accepted table has at least two rows, ln Re strictly increasing. */
#include <math.h>

#include "fuzz_input.h"
#include "io/drag_table.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ab_ctx *ctx = ab_ctx_create();
  int n = 0;
  double *re = NULL, *cd = NULL;
  if (drag_table_load(ctx, NULL, fuzz_file(data, size, ".csv"), &n, &re, &cd) == AB_OK) {
    if (n < 2) abort();
    for (int i = 1; i < n; i++)
      if (!(re[i] > re[i - 1]) || !isfinite(cd[i])) abort();
  }
  free(re), free(cd);
  ab_ctx_destroy(ctx);
  return 0;
}
