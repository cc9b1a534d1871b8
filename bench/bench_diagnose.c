/* bench_diagnose.c -- the full diagnosis of a recording (default: the
 * bundled reference recording against the reference design). Prints wall
 * time, fits, and the verdict.
 * usage: bench_diagnose [DESIGN] [RECORDING] */
#include <gsl/gsl_errno.h>
#include <stdio.h>

#include "autobal.h"
#include "diagnose/diagnose.h"

int main(int argc, char **argv) {
  gsl_set_error_handler_off();
  const char *design = argc > 1 ? argv[1] : "designs/lab-centrifuge.yaml";
  const char *recording = argc > 2 ? argv[2] : "data/recordings/lab-centrifuge.csv";
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  ab_recording *rec = NULL;
  if (ab_design_load(ctx, design, &d) != AB_OK || ab_recording_load(ctx, recording, &rec) != AB_OK) {
    fprintf(stderr, "bench_diagnose: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  dx_options o;
  dx_options_default(&o);
  dx_result r;
  if (dx_diagnose(ctx, d, rec, &o, &r) != AB_OK) {
    fprintf(stderr, "bench_diagnose: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  printf("diagnosis of %s: %.1f s wall, %ld fits in %d rounds, %d effects added\n%s\n", recording,
         r.wall_time_s, r.n_fits, r.n_rounds, r.n_added, r.verdict);
  dx_result_free(&r);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return 0;
}
