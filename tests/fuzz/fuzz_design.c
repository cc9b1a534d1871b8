/* fuzz_design.c -- libFuzzer harness of the YAML design reader. */
#include "autobal.h"
#include "fuzz_input.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  ab_design_load(ctx, fuzz_file(data, size, ".yaml"), &d);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return 0;
}
