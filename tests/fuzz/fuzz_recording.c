/* fuzz_recording.c -- libFuzzer harness of the recording reader. An input
 * with a NUL byte is a column map "OLD=NEW,..." before it and the file
 * after it, so the map is fuzzed too (scripts/fuzz.sh makes such a seed).
 * Every accepted recording must keep the reader's invariants (recording.h),
 * checked here. */
#include <math.h>

#include "autobal.h"
#include "fuzz_input.h"

static void check(const ab_recording *r) {
  size_t n = ab_recording_n_frames(r);
  const double *t = ab_recording_time(r), *rot = ab_recording_rotor_angle(r);
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(t[i]) || (i && !(t[i] > t[i - 1]))) abort();
    for (int b = 0; b < ab_recording_n_balls(r); b++) {
      const double *psi = ab_recording_psi_of(r, b), *ball = ab_recording_ball_angle_of(r, b);
      if (isnan(psi[i]) != isnan(ball[i]) || (!isnan(psi[i]) && isnan(rot[i]))) abort();
    }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ab_ctx *ctx = ab_ctx_create();
  ab_recording *r = NULL;
  const uint8_t *nul = memchr(data, '\0', size);
  char *map = nul ? strndup((const char *)data, (size_t)(nul - data)) : NULL;
  const uint8_t *file = nul ? nul + 1 : data;
  size_t n = size - (size_t)(file - data);
  if (ab_recording_load_columns(ctx, fuzz_file(file, n, ".csv"), map, &r) == AB_OK) check(r);
  ab_recording_destroy(r);
  free(map);
  ab_ctx_destroy(ctx);
  return 0;
}
