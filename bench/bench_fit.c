/* bench_fit.c -- a two-parameter fit (beta_fl, mu) of the bundled reference
 * recording from start values 30 % off. Prints wall and CPU time, the
 * simulations, and the time inside simulations (each run's own wall time,
 * summed over threads: on a loaded machine that can exceed the CPU time, so
 * it is set against wall time x threads, not CPU time).
 * usage: bench_fit [DESIGN] [RECORDING] [threads] */
#include <gsl/gsl_errno.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "autobal.h"

int main(int argc, char **argv) {
  gsl_set_error_handler_off();
  const char *design = argc > 1 ? argv[1] : "designs/lab-centrifuge.yaml";
  const char *recording = argc > 2 ? argv[2] : "data/recordings/lab-centrifuge.csv";
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  ab_recording *rec = NULL;
  ab_fit *f = NULL;
  if (ab_design_load(ctx, design, &d) != AB_OK || ab_recording_load(ctx, recording, &rec) != AB_OK) {
    fprintf(stderr, "bench_fit: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  ab_design_set_number(ctx, d, "fluid.beta_fl", 0.7 * 720e-6);
  ab_design_set_number(ctx, d, "friction.mu", 1.3 * 1.5e-4);
  ab_fit_options o;
  ab_fit_options_default(&o);
  if (argc > 3) o.n_threads = atoi(argv[3]);
  clock_t c0 = clock();
  if (ab_fit_run(ctx, d, rec, &o, &f) != AB_OK) {
    fprintf(stderr, "bench_fit: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
  ab_fit_summary s;
  ab_fit_get_summary(f, &s);
  printf("fit of %s: %.2f s wall, %.2f s CPU, %ld simulations, %d LM iterations, %d stages\n",
         recording, s.wall_time_s, cpu, s.n_simulations, s.iterations, s.n_stages);
  int threads = o.n_threads > 0 ? o.n_threads : omp_get_max_threads();
  printf("in simulations: %.2f s summed over %d threads, %.0f %% of wall time x threads\n", s.cvodes_time_s,
         threads, 100 * s.cvodes_time_s / (s.wall_time_s * threads));
  for (int j = 0; j < ab_fit_n_params(f); j++)
    printf("  %s = %.6g +- %.2g (least squares alone +- %.2g)\n", ab_fit_param_name(f, j),
           ab_fit_value(f, j), ab_fit_stderr(f, j), ab_fit_stderr_least_squares(f, j));
  ab_fit_destroy(f);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return 0;
}
