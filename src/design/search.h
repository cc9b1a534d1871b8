/* search.h -- the fluid design search: a Pareto front of J1 (peak whirl
 * amplitude) against J2 (synchronisation delay) over fluid density and
 * viscosity, at one run-up acceleration (one dsg_problem).
 *
 * Strategy (derivative-free: J2 is a last-crossing time and jumps):
 *   1. a grid over density x log10(viscosity), evaluated as one parallel batch;
 *   2. an epsilon-constraint sweep: for each epsilon, minimise J1 subject
 *      to J2 <= epsilon (and the design's residual/positioning bounds) with
 *      NLopt's DIRECT-L (global, original Gablonsky version, which accepts
 *      inequality constraints) for a starting point, then COBYLA (local);
 *      the epsilon problems run in parallel, each sequentially;
 *   3. every evaluation goes to an archive; its non-dominated feasible
 *      points are the front, measured by the hypervolume against the
 *      problem's reference point (dsg_problem.ref_peak_m, ref_delay_s).
 *
 * Over temperature (the design states fluid.temperature_min_c .. _max_c):
 * an evaluation is a fluid of that density and 25 degC viscosity whose
 * viscosity follows search.viscosity_vtc (dsg_search_viscosity_at), run at
 * each of the problem's n_temps temperatures and judged by its worst case,
 * as the catalogue sweep judges a catalogue fluid (dsg_evaluate_over_range).
 * J1 is a sawtooth in the viscosity, not monotone in temperature, so the
 * ends alone would not bound it: every temperature of the sweep is run. The
 * budget counts fluids; each costs n_temps simulations.
 *
 * Determinism: each batch item and each epsilon problem writes only its own
 * slots, evaluations depend only on the fluid, and the archive is assembled
 * in index order (seeds, grid, epsilon 0, 1, ...), so the result is the
 * same for any thread count.
 */
#ifndef AB_DESIGN_SEARCH_H
#define AB_DESIGN_SEARCH_H

#include <stddef.h>

#include "objectives.h"

#define DSG_DEFAULT_BUDGET 1500
#define DSG_MIN_BUDGET 40

typedef struct dsg_search_options {
  int budget;            /* fluids to judge, about (default DSG_DEFAULT_BUDGET); n_temps simulations each */
  int n_threads;         /* 0: OpenMP's default */
  size_t n_seeds;        /* extra fluids evaluated first and archived (e.g. a catalogue) */
  const double *seed_rho, *seed_nu; /* kg/m^3, mm^2/s; out-of-bounds ones are skipped */
  ab_progress_fn progress; /* called between stages, from one thread at a time */
  void *progress_user;
} dsg_search_options;

void dsg_search_options_default(dsg_search_options *o);

/* How a budget is spent. */
typedef struct dsg_plan {
  int n_rho, n_nu;      /* grid */
  int n_eps;            /* epsilon problems (the last one unconstrained in J2) */
  int global_evals;     /* DIRECT-L evaluations per epsilon */
  int local_evals;      /* COBYLA evaluations per epsilon */
} dsg_plan;

void dsg_plan_for_budget(int budget, dsg_plan *plan);

typedef struct dsg_eps_result {
  double eps_s;         /* J2 bound, s */
  long best;            /* archive index of the lowest J1 with J2 <= eps, or -1 */
  int global_result, local_result; /* nlopt_result codes */
  long evaluations;
} dsg_eps_result;

typedef struct dsg_search {
  double accel_rad_s2;
  dsg_point *archive;   /* every evaluation: seeds, grid, then per epsilon in order */
  size_t n_archive;
  size_t n_seeds, n_grid; /* archive[0..n_seeds) seeds, then n_grid grid points */
  size_t *front;        /* archive indices of the front, J2 ascending */
  size_t n_front;
  int knee;             /* position in front[], -1 if the front is empty */
  double knee_distance; /* scaled distance below the line between the ends */
  const char *knee_rule;/* static text: which rule chose the knee */
  double hypervolume_m_s, hypervolume_normalised; /* normalised by ref box area */
  double ref_peak_m, ref_delay_s;
  dsg_plan plan;
  dsg_eps_result *eps;  /* plan.n_eps */
  long evaluations, failed; /* fluids judged (= n_archive), of which failed */
  int n_temps;          /* temperatures each is run at (1 without a range) */
  long simulations;     /* evaluations * n_temps */
  double wall_time_s;
} dsg_search;

/* Run the search on pb. On success *out owns its arrays (dsg_search_free).
 * Fails with AB_ERR_SEARCH (NLopt's message in ctx) when NLopt rejects a
 * problem, AB_ERR_NOMEM, or the evaluator's failure. */
int dsg_search_run(ab_ctx *ctx, const dsg_problem *pb, const dsg_search_options *o,
                   dsg_search *out);
void dsg_search_free(dsg_search *s); /* NULL-safe */

/* Evaluate n fluids as one parallel batch into pts[0..n) (slot i for fluid
 * i, whatever the thread count), with n_threads evaluators (0: OpenMP's
 * default) made and freed here. Failing runs are DSG_FAILED points, not
 * errors; errors are AB_ERR_NOMEM or a design the simulation refuses. */
int dsg_evaluate_batch(ab_ctx *ctx, const dsg_problem *pb, int n_threads, size_t n,
                       const double *rho, const double *nu, dsg_point *pts);
/* The same, each fluid judged as the search judges it (worst case over the
 * temperature range, dsg_evaluate_over_range; as dsg_evaluate_batch
 * without a range). */
int dsg_evaluate_search_batch(ab_ctx *ctx, const dsg_problem *pb, int n_threads, size_t n,
                              const double *rho, const double *nu, dsg_point *pts);

#endif
