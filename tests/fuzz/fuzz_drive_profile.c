/* fuzz_drive_profile.c -- libFuzzer harness of the drive profile reader
 * (drive.profile). An accepted profile starts at t = 0, its times increase,
 * its values are finite, speeds are never negative. */
#include <math.h>

#include "core/design.h"
#include "fuzz_input.h"
#include "io/drive_profile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ab_ctx *ctx = ab_ctx_create();
  des_profile p = {0};
  if (io_drive_profile_load(ctx, NULL, fuzz_file(data, size, ".csv"), &p) == AB_OK) {
    if (p.n < 2 || p.t[0] != 0) abort();
    for (size_t i = 0; i < p.n; i++) {
      if (!isfinite(p.t[i]) || !isfinite(p.v[i])) abort();
      if (i > 0 && !(p.t[i] > p.t[i - 1])) abort();
      if (p.kind == DES_PROFILE_SPEED && p.v[i] < 0) abort();
    }
  }
  des_profile_free(&p);
  ab_ctx_destroy(ctx);
  return 0;
}
