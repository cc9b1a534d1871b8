/* bench_simulate.c -- time a 25 s run-up of the reference rig.
 * usage: bench_simulate [DESIGN] [repeats]; prints ms per run-up and the
 * CVODES statistics of one run. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "autobal.h"

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "designs/lab-centrifuge.yaml";
  int repeats = argc > 2 ? atoi(argv[2]) : 50;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  ab_sim *sim = NULL;
  if (ab_design_load(ctx, path, &d) != AB_OK || ab_sim_create(ctx, d, &sim) != AB_OK) {
    fprintf(stderr, "bench_simulate: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  for (int i = 0; i < repeats; i++)
    if (ab_sim_run(sim) != AB_OK) {
      fprintf(stderr, "bench_simulate: %s\n", ab_ctx_errmsg(ctx));
      return 1;
    }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  double total = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  ab_metrics m;
  ab_sim_metrics(sim, &m);
  printf("run-up of %s: %.3f ms per run (%d runs, one core)\n", path, 1e3 * total / repeats, repeats);
  printf("CVODES: %ld steps, %ld RHS evaluations (incl. %ld Jacobians by difference quotients), "
         "%ld Newton iterations, %ld error-test failures\n",
         m.steps, m.rhs_evals, m.jac_evals, m.newton_iters, m.error_test_fails);
  printf("sync_delay %.3f s, peak amplitude %.4g m\n", m.sync_delay_s, m.peak_amplitude_m);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return 0;
}
