/* bench_optimise.c -- time the fluid design search on one acceleration.
 * usage: bench_optimise [DESIGN] [budget] [threads] [accel] [KEY=VALUE ...]
 * (defaults: designs/lab-centrifuge.yaml, 1500 fluids, all threads, the
 * design's acceleration; 0 or "-" keeps a default; KEY=VALUE as --set, e.g.
 * fluid.temperature_min_c=10 fluid.temperature_max_c=60 for the worst case
 * over a range). Prints the wall time, the simulations per second, and the
 * front it found. Goal: under 60 s on 2 cores. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "autobal.h"
#include "design/search.h"

static double cpu_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "designs/lab-centrifuge.yaml";
  dsg_search_options o;
  dsg_search_options_default(&o);
  if (argc > 2 && atoi(argv[2]) > 0) o.budget = atoi(argv[2]);
  if (argc > 3) o.n_threads = atoi(argv[3]);
  double accel = argc > 4 && atof(argv[4]) > 0 ? atof(argv[4]) : NAN;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  dsg_problem pb;
  dsg_search s;
  int status = ab_design_load(ctx, path, &d);
  for (int i = 5; i < argc && status == AB_OK; i++) status = ab_design_set_assignment(ctx, d, argv[i]);
  if (status != AB_OK || dsg_problem_init(ctx, d, accel, &pb) != AB_OK) {
    fprintf(stderr, "bench_optimise: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  double c0 = cpu_s();
  if (dsg_search_run(ctx, &pb, &o, &s) != AB_OK) {
    fprintf(stderr, "bench_optimise: %s\n", ab_ctx_errmsg(ctx));
    return 1;
  }
  double cpu = cpu_s() - c0;
  int threads = o.n_threads > 0 ? o.n_threads : omp_get_max_threads();
  printf("optimise %s at %g rad/s^2: %ld fluids x %d temperature%s = %ld simulations in %.2f s "
         "on %d threads: %.1f simulations/s (%.2f ms CPU each, %.0f %% of %d cores busy)\n",
         path, pb.accel_rad_s2, s.evaluations, s.n_temps, s.n_temps == 1 ? "" : "s",
         s.simulations, s.wall_time_s, threads, s.simulations / s.wall_time_s,
         1e3 * cpu / s.simulations, 100 * cpu / (s.wall_time_s * threads), threads);
  printf("plan: %d x %d grid, %d epsilon problems of %d DIRECT-L + %d COBYLA evaluations\n",
         s.plan.n_rho, s.plan.n_nu, s.plan.n_eps, s.plan.global_evals, s.plan.local_evals);
  printf("front: %zu point%s, hypervolume %.5g m s (%.4f of the reference box), %ld failed runs\n",
         s.n_front, s.n_front == 1 ? "" : "s", s.hypervolume_m_s, s.hypervolume_normalised, s.failed);
  if (s.knee >= 0) {
    const dsg_point *k = &s.archive[s.front[s.knee]];
    printf("knee: %.1f kg/m^3, %.4g mm^2/s%s: peak %.4g mm, delay %.4g s%s\n", k->density_kg_m3,
           k->viscosity_mm2_s, pb.has_temps ? " at 25 degC" : "", 1e3 * k->peak_amplitude_m,
           k->sync_delay_s, pb.has_temps ? " (worst cases over the temperature range)" : "");
  }
  dsg_search_free(&s);
  dsg_problem_free(&pb);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return 0;
}
