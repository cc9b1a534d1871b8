/* bench_simulate.c -- time a run-up of a design (the reference rig by default).
 * usage: bench_simulate [DESIGN] [repeats] [KEY=VALUE ...] [--no-reference] [--sens K1,K2,...]
 *                       [--sens-error-control] [--settle] [--no-force-columns]
 * Prints ms per run-up (in-process, one core, the solver re-armed between
 * runs as a fit or search re-arms it), the CVODES statistics of one run,
 * and how far psi and Delta t are from a run of the same design at
 * rtol 1e-9 (the accuracy every solver choice must keep: 1e-4 rad, 5 ms;
 * --no-reference skips that run, for whole-process timings). Wall and CPU
 * time are both printed: on a shared machine the CPU time is the steadier.
 * --sens adds forward sensitivities of those keys, error control off, as
 * the fits run them (--sens-error-control: on); RHS evaluations and Newton
 * iterations then include the sensitivities'. --no-force-columns samples
 * without the model's forces, as fits do (ab_sim_set_force_columns). --settle turns on ab_sim_set_settled_restart, as the
 * design search runs. */
#include <string.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "autobal.h"

static double seconds(clockid_t clock) {
  struct timespec t;
  clock_gettime(clock, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int fail(ab_ctx *ctx) {
  fprintf(stderr, "bench_simulate: %s\n", ab_ctx_errmsg(ctx));
  return 1;
}

/* Max |psi - psi_ref| over the run and |Delta t - Delta t_ref| against a run
 * at rtol 1e-9 (tolerances scaled alike). */
static int reference_gap(ab_ctx *ctx, ab_design *d, const ab_sim *sim, double *dpsi, double *ddt) {
  ab_design *ref = NULL;
  ab_sim *rs = NULL;
  double rtol, atol_m, atol_rad;
  ab_design_get_number(ctx, d, "solver.rtol", &rtol);
  ab_design_get_number(ctx, d, "solver.atol_m", &atol_m);
  ab_design_get_number(ctx, d, "solver.atol_rad", &atol_rad);
  double scale = 1e-9 / rtol;
  int status = ab_design_copy(ctx, d, &ref);
  if (status == AB_OK) status = ab_design_set_number(ctx, ref, "solver.rtol", 1e-9);
  if (status == AB_OK) status = ab_design_set_number(ctx, ref, "solver.atol_m", atol_m * scale);
  if (status == AB_OK) status = ab_design_set_number(ctx, ref, "solver.atol_rad", atol_rad * scale);
  if (status == AB_OK) status = ab_design_set_number(ctx, ref, "solver.max_steps", 1e7);
  if (status == AB_OK) status = ab_sim_create(ctx, ref, &rs);
  if (status == AB_OK) status = ab_sim_run(rs);
  if (status == AB_OK) {
    const double *a = ab_sim_column(sim, AB_COL_PSI), *b = ab_sim_column(rs, AB_COL_PSI);
    *dpsi = 0;
    for (size_t i = 0; i < ab_sim_n_samples(sim); i++) *dpsi = fmax(*dpsi, fabs(a[i] - b[i]));
    ab_metrics m, mr;
    ab_sim_metrics(sim, &m);
    ab_sim_metrics(rs, &mr);
    *ddt = fabs(m.sync_delay_s - mr.sync_delay_s);
  }
  ab_sim_destroy(rs);
  ab_design_destroy(ref);
  return status;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "designs/lab-centrifuge.yaml";
  int repeats = argc > 2 ? atoi(argv[2]) : 50;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  ab_sim *sim = NULL;
  if (ab_design_load(ctx, path, &d) != AB_OK) return fail(ctx);
  int reference = 1, n_sens = 0, settle = 0, sens_error_control = 0, force_columns = 1;
  char *sens[16];
  for (int i = 3; i < argc; i++)
    if (strcmp(argv[i], "--no-reference") == 0) reference = 0;
    else if (strcmp(argv[i], "--settle") == 0) settle = 1;
    else if (strcmp(argv[i], "--sens-error-control") == 0) sens_error_control = 1;
    else if (strcmp(argv[i], "--no-force-columns") == 0) force_columns = 0;
    else if (strcmp(argv[i], "--sens") == 0 && i + 1 < argc)
      for (char *k = strtok(argv[++i], ","); k && n_sens < 16; k = strtok(NULL, ",")) sens[n_sens++] = k;
    else if (ab_design_set_assignment(ctx, d, argv[i]) != AB_OK) return fail(ctx);
  if (ab_sim_create(ctx, d, &sim) != AB_OK ||
      ab_sim_set_sensitivity(sim, n_sens, (const char *const *)sens) != AB_OK ||
      ab_sim_set_sensitivity_error_control(sim, sens_error_control) != AB_OK || ab_sim_set_settled_restart(sim, settle) != AB_OK ||
      ab_sim_set_force_columns(sim, force_columns) != AB_OK)
    return fail(ctx);
  double t0 = seconds(CLOCK_MONOTONIC), c0 = seconds(CLOCK_PROCESS_CPUTIME_ID);
  for (int i = 0; i < repeats; i++)
    if (ab_sim_run(sim) != AB_OK) return fail(ctx);
  double total = seconds(CLOCK_MONOTONIC) - t0, cpu = seconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
  ab_metrics m;
  ab_sim_metrics(sim, &m);
  double dpsi = NAN, ddt = NAN;
  if (reference && reference_gap(ctx, d, sim, &dpsi, &ddt) != AB_OK) return fail(ctx);
  printf("run-up of %s: %.3f ms per run, %.3f ms CPU (%d runs, one core)\n", path, 1e3 * total / repeats,
         1e3 * cpu / repeats, repeats);
  printf("CVODES: %ld steps, %ld RHS evaluations (incl. %ld Jacobians by difference quotients%s), "
         "%ld Newton iterations, %ld error-test failures\n",
         m.steps, m.rhs_evals, m.jac_evals, n_sens > 0 ? " and the sensitivities' quotients" : "",
         m.newton_iters, m.error_test_fails);
  printf("sync_delay %.4f s, peak amplitude %.4g m\n", m.sync_delay_s, m.peak_amplitude_m);
  if (reference)
    printf("against rtol 1e-9: max |psi - psi_ref| %.2e rad (limit 1e-4), |dt - dt_ref| %.2e s (limit 5e-3)\n",
         dpsi, ddt);
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return 0;
}
