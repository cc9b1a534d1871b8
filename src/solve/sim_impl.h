/* sim_impl.h -- the simulation handle behind ab_sim.
 *
 * An ab_sim owns a copy of the design's numbers (the array CVODES perturbs
 * for sensitivities), the model parameters built from them, the drive, the
 * output grid and the results of the last run. CVODES memory is created per
 * run and freed at its end, so a handle holds no solver state between runs.
 */
#ifndef AB_SOLVE_SIM_IMPL_H
#define AB_SOLVE_SIM_IMPL_H

#include "core/design.h"
#include "model/drive.h"
#include "model/dynamics.h"
#include "model/params.h"

#define SIM_MAX_SENS 16
/* Per-ball outputs beyond psi and speed, in ball_extra, in this order. */
enum { SIM_BX_ANGLE, SIM_BX_RE, SIM_BX_CD, SIM_BX_NORMAL, SIM_BX_FLUID, SIM_BALL_EXTRA };
static inline size_t sim_bx(size_t n_out, int n_balls, int q, int k, size_t i) {
  return ((size_t)q * (size_t)n_balls + (size_t)k) * n_out + i;
}

struct ab_sim {
  ab_ctx *ctx;
  double value[AB_N_KEYS];    /* design numbers; CVODES perturbs entries of it */
  double built[AB_N_KEYS];    /* the numbers params was last built from */
  mdl_params params;
  mdl_drive drive;
  char *design_path;          /* for messages and relative paths */

  double *table_re, *table_cd; /* drag table (ln Re, ln C_D), owned */
  int table_n;
  char *table_path;           /* drag.table the table was read from, owned */

  double *spline_coef;        /* piecewise-cubic drive, owned, or NULL */
  int drive_source;           /* SIM_DRIVE_*: what sim->drive was built from */
  char *profile_path;         /* drive.profile the drive was built from, owned */

  size_t n_out;               /* output grid */
  double *t_out;
  int custom_grid;

  /* results: column-major by column, n_out each */
  double *col[AB_N_COLUMNS];
  double *ball_psi, *ball_speed; /* n_balls x n_out */
  double *ball_extra;         /* SIM_BALL_EXTRA x n_balls x n_out: angle, Re, C_D, N, fluid speed */
  int n_sens;
  int sens_error_control;     /* sensitivities in CVODES's error test (default on) */
  int sens_key[SIM_MAX_SENS];
  double *sens_psi, *sens_speed; /* n_out x n_sens */
  ab_metrics metrics;
  int have_run;

  char solver_msg[512];       /* CVODES's own message of the last failure */
  mdl_extra_force extra;      /* test-only force (fn NULL: none) */
};

enum { SIM_DRIVE_RAMP, SIM_DRIVE_PROFILE, SIM_DRIVE_SAMPLES };

/* Tests only: a force the model does not know (params.h), copied. */
int sim_set_extra_force(ab_sim *sim, const mdl_extra_force *extra);

/* Rebuild params (and a ramp drive) if any design number changed since the
 * last build; returns 0 or -1 (message in err). Called in the RHS, where
 * CVODES's difference quotients perturb sim->value. */
int sim_refresh_params(ab_sim *sim, char *err, size_t errlen);
/* Integrate over the output grid, filling the result arrays. */
int sim_integrate(ab_sim *sim);
/* Fill metrics from the result arrays. */
void sim_compute_metrics(ab_sim *sim, double t_nominal);
/* Least-squares cubic B-spline of phi(t) -> piecewise cubic coefficients. */
int sim_fit_drive_spline(ab_ctx *ctx, size_t n, const double *t, const double *phi,
                         double knot_dt, mdl_drive *drive, double **coef);

/* Build the drive from the design's drive.profile (drive_profile.c), or go
 * back to the ramp without one; a drive from samples is kept. */
int sim_drive_profile(ab_sim *sim, const ab_design *d);
/* AB_OK, or an error naming the keys when the run has one sample or ends
 * before the rotor reaches nominal speed (not checked for a sample drive). */
int sim_check_run_length(const ab_sim *sim);
/* When the rotor reaches nominal speed (integrate.c). */
double sim_nominal_time(const ab_sim *sim);

#endif
