/* sim_impl.h -- the simulation handle behind ab_sim.
 *
 * An ab_sim owns a copy of the design's numbers (the array CVODES perturbs
 * for sensitivities), the model parameters built from them, the drive, the
 * output grid, the results of the last run, and the solver: one SUNContext,
 * CVODES memory, dense matrix and linear solver, vectors, created at the
 * first run and re-armed (CVodeReInit, CVodeSensReInit) by every later one;
 * re-created only when the state size or the sensitivity count changes.
 * Freed by ab_sim_destroy.
 */
#ifndef AB_SOLVE_SIM_IMPL_H
#define AB_SOLVE_SIM_IMPL_H

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "core/design.h"
#include "model/drive.h"
#include "model/dynamics.h"
#include "model/params.h"
#include "results.h"

#define SIM_MAX_SENS 16
#define SIM_SENS_METHOD CV_STAGGERED /* see integrate.c's top */

/* Solver memory kept between runs (integrate.c owns its contents). */
typedef struct sim_solver {
  SUNContext sunctx;          /* one per handle, NULL until the first run */
  void *cvode;
  int n;                      /* state size the memory was made for, 0 = none */
  N_Vector y, atol, yout;     /* state, absolute tolerances, a sample */
  SUNMatrix A;
  SUNLinearSolver LS;
  N_Vector *yS, *ySout;       /* n_sens_alloc vectors each, or NULL */
  int n_sens_alloc;           /* sensitivities CVodeSensInit1 was called with */
  int sens_on;                /* sensitivities active in the CVODES memory */
  double pbar[SIM_MAX_SENS];   /* scale of each sensitivity's parameter */
  mdl_params sens_params;     /* sensitivity.c's perturbed copy of params */
  char err[256];              /* the model's reason when an RHS call fails */
} sim_solver;

struct ab_sim {
  ab_ctx *ctx;
  double value[AB_N_KEYS];    /* design numbers; CVODES perturbs entries of it */
  double built[AB_N_KEYS];    /* the numbers params was last built from */
  mdl_params params;
  mdl_drive drive;
  char *design_path;          /* for messages and relative paths */

  double *table_re, *table_cd; /* drag table (ln Re, ln C_D), a copy of the design's, owned */
  int table_n;

  double *spline_coef;        /* piecewise-cubic drive, owned, or NULL */
  int drive_source;           /* SIM_DRIVE_*: what sim->drive was built from */
  char *profile_path;         /* drive.profile the drive was built from, owned */

  size_t n_out;               /* output grid */
  double *t_out;
  int custom_grid;
  double grid_end, grid_dt;   /* drive.end_s, solver.output_dt_s of the default grid */

  /* results: column-major by column, n_out each */
  double *col[AB_N_COLUMNS];
  double *ball_psi, *ball_speed; /* n_balls x n_out */
  double *ball_extra;         /* SIM_BALL_EXTRA x n_balls x n_out: angle, Re, C_D, N, fluid speed */
  int n_sens;
  int sens_error_control;     /* sensitivities in CVODES's error test (default on) */
  int settled_restart;        /* restart at low order once synchronised (default off) */
  int no_force_columns;       /* ab_sim_set_force_columns(sim, 0) (default: columns on) */
  double stall_turns;         /* ab_sim_set_stall_limit (default 0: off) */
  int sens_key[SIM_MAX_SENS];
  double *sens_psi, *sens_speed; /* n_balls x n_out x n_sens (results.h, sim_sens_at) */
  ab_metrics metrics;
  int have_run;

  char solver_msg[512];       /* CVODES's own message of the last failure */
  mdl_extra_force extra;      /* test-only force (fn NULL: none) */
  sim_solver solver;
};

enum { SIM_DRIVE_RAMP, SIM_DRIVE_PROFILE, SIM_DRIVE_SAMPLES };

/* Tests only: a force the model does not know (params.h), copied. */
int sim_set_extra_force(ab_sim *sim, const mdl_extra_force *extra);

/* Rebuild params (and a ramp drive) if any design number changed since the
 * last build; returns 0 or -1 (message in err). sim_values.c. */
int sim_refresh_params(ab_sim *sim, char *err, size_t errlen);
/* Integrate over the output grid, filling the result arrays; params must be
 * fresh. integrate.c. */
int sim_integrate(ab_sim *sim);
/* Give serial vector v (and every clone of it) the operations of
 * small_vector.c. */
void sim_vector_ops_small(N_Vector v);
/* Give dense matrix a (and its clones) the operations of small_dense.c. */
void sim_dense_matrix_ops(SUNMatrix a);
/* small_dense.c's LU solver for the n x n dense matrix a, n <= MDL_MAX_STATE,
 * or NULL (no memory, or n too large); SUNLinSolFree frees it. */
SUNLinearSolver sim_dense_solver(SUNMatrix a, SUNContext sunctx);
/* The sensitivities' CVODES memory for sim->n_sens parameters and their
 * initial values: (re)initialised when the count changed, re-armed
 * otherwise, switched off for none (sensitivity.c). */
int sim_arm_sensitivities(ab_sim *sim);
/* An AB_ERR_SOLVER failure naming CVODES's flag, the call and the time,
 * with CVODES's and the model's messages; returns the code. */
int sim_cv_fail(ab_sim *sim, int flag, const char *call, double t);
/* Free the solver memory (NULL-safe fields). */
void sim_solver_free(sim_solver *s);
/* Fill metrics from the result arrays. */
void sim_compute_metrics(ab_sim *sim, double t_nominal);
/* Least-squares cubic B-spline of phi(t) -> piecewise cubic coefficients. */
int sim_fit_drive_spline(ab_ctx *ctx, size_t n, const double *t, const double *phi,
                         double knot_dt, mdl_drive *drive, double **coef);
/* The spline in full: on uniform breaks every knot_dt, with kinks sought
 * (drives: a double knot where the acceleration jumps) and intervals
 * refined where the residual is systematic. */
#define SIM_MAX_KINKS 4
/* A replicate of a recording (its rotor angle with noise added again) has
 * the recording's kinks: they move by a frame or two, not by seconds. */
#define SIM_KINK_NEAR_S 1.0
typedef struct sim_spline_opts {
  double knot_dt;
  int kinks;
  /* with kinks: seek them only within SIM_KINK_NEAR_S of these (a
   * replicate of a recording whose kinks are known), n_near may be 0 */
  int local;
  int n_near;
  const double *near_s;
  double *kink_s; /* out (SIM_MAX_KINKS, may be NULL): where kinks went */
  int *n_kinks;
} sim_spline_opts;
int sim_fit_spline(ab_ctx *ctx, size_t n, const double *t, const double *phi, const sim_spline_opts *o,
                   mdl_drive *drive, double **coef);

/* Build the drive from the design's drive.profile (drive_profile.c), or go
 * back to the ramp without one; a drive from samples is kept. */
int sim_drive_profile(ab_sim *sim, const ab_design *d);
/* AB_OK, or an error naming the keys when the run has one sample or ends
 * before the rotor reaches nominal speed (not checked for a sample drive). */
int sim_check_run_length(const ab_sim *sim);
/* When the rotor reaches nominal speed (drive_profile.c). */
double sim_nominal_time(const ab_sim *sim);

#endif
