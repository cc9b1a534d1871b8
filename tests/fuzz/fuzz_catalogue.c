/* fuzz_catalogue.c -- libFuzzer harness of the fluid catalogue reader.
 * What it accepts must be UTF-8 throughout (names go into JSON and HTML). */
#include "design/sweep.h"
#include "fuzz_input.h"
#include "core/csv_line.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ab_ctx *ctx = ab_ctx_create();
  dsg_catalogue cat;
  if (dsg_catalogue_load(ctx, fuzz_file(data, size, ".csv"), &cat) == AB_OK) {
    for (size_t i = 0; i < cat.n; i++) {
      const char *name = cat.fluid[i].name;
      if (csv_utf8_valid_prefix(name, strlen(name)) != strlen(name)) abort();
      if (!(cat.fluid[i].density_kg_m3 > 0) || !(cat.fluid[i].viscosity_mm2_s > 0)) abort();
    }
    dsg_catalogue_free(&cat);
  }
  ab_ctx_destroy(ctx);
  return 0;
}
