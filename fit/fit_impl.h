/* fit_impl.h -- identification internals shared by the fit/ files.
 *
 * The measured side (fit_data: aligned, unwrapped psi; speeds; noise) is
 * built once per recording and read by every start and stage; each thread
 * evaluates residuals with its own fit_eval (context, design copy, sim),
 * so the starts run in parallel without sharing mutable state.
 */
#ifndef AB_FIT_IMPL_H
#define AB_FIT_IMPL_H

#include "autobal.h"
#include "ceres_adapter.h"

/* A recording prepared once (measurement.c): what depends on it alone.
 * Per-ball arrays are n_balls x n, ball k's frames from k n. */
struct ab_measurement {
  const ab_recording *rec; /* borrowed */
  char source[256];        /* for messages */
  size_t n;                /* frames */
  int n_balls;             /* balls in the recording */
  double *t;               /* frame times, s */
  double *rotor_angle;     /* unwrapped, NAN if missing */
  double *psi;             /* per ball: ball angle minus the drive, unwrapped, not yet aligned; NAN if missing */
  double *ball_speed;      /* per ball: measured (column, or central differences), NAN if unknown */
  double *rotor_speed;
  double *rotor_speed_smooth, *ball_speed_smooth, *ball_accel_smooth; /* ball 0, for C_D*(Re*) */
  double sigma_psi[AB_MAX_BALLS], sigma_speed[AB_MAX_BALLS]; /* each ball's noise */
  double sigma_rotor;      /* frame noise of the rotor angle */
  double *grid;            /* simulation output times: 0 (if the first frame is later), frames */
  size_t offset;           /* index of frame 0 in grid */
  long n_valid[AB_MAX_BALLS]; /* frames with ball k's psi */
  double knot_dt_s;
  ab_drive *drive;
  int n_boot;              /* drive bootstrap replicates */
  ab_drive **boot_drive;
  double **boot_psi;       /* per replicate, per ball */
};

/* One fit's view of a measurement: the first n_balls balls' psi, each
 * aligned to the design (a 2 pi shift), the drive of the original or of a
 * bootstrap replicate. Residuals are laid out frame by frame, and within
 * a frame ball by ball (psi, then speed when use_speed): fit_row. */
typedef struct fit_data {
  const ab_measurement *m;
  const ab_drive *drive;
  int n_balls;           /* balls fitted */
  double *psi;           /* n_balls x n, owned */
  size_t n;
  const double *t, *grid;
  const double *ball_speed; /* n_balls x n, the measurement's */
  size_t offset;
  double sigma_psi[AB_MAX_BALLS], sigma_speed[AB_MAX_BALLS];
  long n_valid;          /* finite psi values, all balls fitted */
  int use_speed;
  int loss;              /* enum fit_loss, applied per residual in residuals.c */
  double loss_scale;     /* in sigmas */
} fit_data;

/* Residuals per frame, and the row of ball k's psi (q = 0) or speed (q = 1)
 * in frame i. */
static inline int fit_per_frame(const fit_data *d) { return d->n_balls * (d->use_speed ? 2 : 1); }
static inline size_t fit_row(const fit_data *d, size_t i, int k, int q) {
  return i * (size_t)fit_per_frame(d) + (size_t)k * (d->use_speed ? 2 : 1) + (size_t)q;
}

typedef struct fit_eval {
  ab_ctx *ctx;
  ab_sim *sim;
  const fit_data *data;
  int n_params;
  const char *const *names;
  const double *scale;
  size_t n_frames;       /* frames inside the current horizon */
  int delay_param;       /* index of rotor.mark_delay_ms among the fitted, or -1 */
  double *sens_row;      /* n_params: a Jacobian row as the recording sees it (residuals.c) */
  long n_sims, n_reused;
  double cvodes_time_s;
  /* The last run of each kind (0: residuals only, 1: with the Jacobian):
   * its point, horizon and rows (residuals.c). */
  struct fit_eval_run {
    int have;
    size_t frames, cap;
    double *x, *r, *jac; /* n_params (the geometry's evaluator has more than a fit's), rows */
  } last[2];
} fit_eval;

/* The view of replicate (-1: the recording itself) of the first n_balls
 * balls, ball k aligned to start_psi[k]. */
/* The view of the recording itself with every ball, aligned to d's start
 * angles, as a fit sees it by default (cost.c). */
int fit_data_view_default(ab_ctx *ctx, const ab_design *d, const ab_measurement *m, fit_data *data);
int fit_data_view(ab_ctx *ctx, const ab_measurement *m, int replicate, int n_balls, const double *start_psi,
                  fit_data *out);
/* How many balls a fit uses: the recording's, or its first max_balls
 * (> 0); a failure code when the design has fewer (a ball the model does
 * not have cannot be fitted). */
int fit_balls_used(ab_ctx *ctx, const ab_measurement *m, int design_balls, int max_balls);
/* Every ball's psi at t = 0 in design d (AB_MAX_BALLS entries); returns the
 * design's ball count, or a failure code. */
int fit_start_psi(ab_ctx *ctx, const ab_design *d, double *start_psi);
void fit_data_free(fit_data *d);
/* Robust noise level of a smooth signal sampled at uniform frames: MAD of
 * fourth differences, which cancel any cubic trend (sigma, or NAN). */
double fit_noise_sigma(size_t n, const double *t, const double *y);

/* The recording's psi of the model's: a rotor angle taken delay_s late
 * (rotor.mark_delay_ms) is the rotor's of delay_s before, and the model
 * driven by it runs delay_s behind the ball, so the recorded psi is ahead
 * of the model's by the ball's speed times delay_s (to first order: the
 * ball's acceleration adds alpha delay_s^2 / 2, 3e-5 rad at 2 ms on the ramp). */
static inline double fit_recorded_psi(double psi, double ball_speed_rad_s, double delay_s) {
  return psi + ball_speed_rad_s * delay_s;
}
/* The delay of e's sim as it stands, s. */
double fit_eval_delay_s(fit_eval *e);

/* A residual evaluator on its own sim, driven by the recorded rotor angle. */
int fit_eval_init(fit_eval *e, const ab_design *d, const fit_data *data, int n_params, const char *const *names, const double *scale);
void fit_eval_free(fit_eval *e);
/* Restrict residuals to frames with t <= horizon. */
int fit_eval_set_horizon(fit_eval *e, double horizon);
size_t fit_eval_n_residuals(const fit_eval *e);
/* fit_residual_fn for the Ceres adapter. */
int fit_eval_residuals(void *user, const double *x, double *r, double *jacobian);
/* Forget the kept runs, so that the next call simulates and the sim holds
 * its run (a kept answer leaves the sim holding whatever ran last). */
void fit_eval_forget(fit_eval *e);
/* The message of the last failed fit_eval_residuals call, or NULL (for
 * fit_problem.last_failure). */
const char *fit_eval_last_failure(void *user);

/* What the drive bootstrap needs of the fit. */
typedef struct fit_drive_setup {
  int n_params;
  const char *const *names;
  const double *scale;
  const double *x;       /* fitted, scaled */
  const double *cov_x;   /* least-squares covariance of x, n_params^2 */
  const double *start_psi; /* per ball */
  int n_boot, n_threads;
  double t_end_s;        /* the fit's last time: residuals on t <= t_end_s */
} fit_drive_setup;

/* dx = -cov_x J^T (r - r0): the Gauss-Newton step of a residual change
 * (r0 NULL: r is the change; J nr x np row-major, cov_x = (J^T J)^-1). */
void fit_gauss_newton_step(int np, size_t nr, const double *J, const double *r, const double *r0,
                           const double *cov_x, double *dx);

/* A replicate (drive bootstrap) or geometry change that leaves more than
 * FIT_FLIP_CHI2 sigma^2 per residual after its Gauss-Newton step made the
 * run jump, not move a little: it is left out of the floor (and, for the
 * geometry, the covariance) and counted. See drive_bootstrap.c and
 * geometry_tolerance.c for the cases that set it. */
#define FIT_FLIP_CHI2 100.0

/* Covariance of x caused by the rotor angle's noise through the drive
 * (drive_bootstrap.c); e0 evaluates the original recording. drive_var, if
 * not NULL (n_balls x n), receives per ball and frame the mean square
 * change of the psi residual (in that ball's sigma^2) across replicates:
 * the floor the drive's noise adds; drive_rep, if not NULL, receives a
 * malloc'd (n_rep x n_balls) x n matrix (caller frees): replicate b's
 * signed change of ball k's residual at each frame, in sigma, in row
 * b n_balls + k (the floor's spread: the drive's share is correlated over
 * seconds and heavy-tailed). Replicates
 * the model answers with a jump are left out of both; their count goes to
 * *n_flipped. */
int fit_drive_covariance(ab_ctx *ctx, const ab_design *d, const fit_data *base, fit_eval *e0,
                         const fit_drive_setup *s, double *cov_drive, double *drive_var, double **drive_rep,
                         int *n_rep, int *n_flipped);

/* Covariance of x caused by the geometry's tolerance (rel_tol of each
 * geometry key not fitted, as one-sigma errors; geometry_tolerance.c);
 * *applied is rel_tol, or 0 where none was applied (several balls).
 * *geom_dev (malloc'd, n_geom x n, caller frees; NULL when none) receives
 * each key's change of ball 0's psi residual at each frame, in sigma, left
 * after the step: what a fit cannot absorb of a one-sigma geometry error. */
int fit_geometry_covariance(ab_ctx *ctx, const ab_design *d, const fit_data *data, const fit_drive_setup *s,
                            double rel_tol, double *cov_geom, double *applied, double **geom_dev, int *n_geom,
                            int *n_flipped);

/* The result handle (identify.c fills it, fit_result.c reads it). */
struct ab_fit {
  int n;
  char *name[AB_FIT_MAX_PARAMS];
  double initial[AB_FIT_MAX_PARAMS], value[AB_FIT_MAX_PARAMS], stderr_[AB_FIT_MAX_PARAMS];
  double stderr_ls[AB_FIT_MAX_PARAMS]; /* least-squares part only, without the drive's */
  double stderr_geom[AB_FIT_MAX_PARAMS]; /* the geometry tolerance's part alone */
  double lower[AB_FIT_MAX_PARAMS], upper[AB_FIT_MAX_PARAMS]; /* search box, in p */
  int at_bound[AB_FIT_MAX_PARAMS];
  double corr[AB_FIT_MAX_PARAMS * AB_FIT_MAX_PARAMS];
  ab_fit_summary summary;
  ab_design *fitted;
  size_t n_series;
  int n_balls;                    /* balls fitted */
  ab_fit_ball ball[AB_MAX_BALLS];
  /* series[k]: ball k's; the series that are not per ball (fit_series_per_ball)
   * exist for k = 0 only */
  double *series[AB_MAX_BALLS][AB_N_FIT_SERIES];
  double *drive_rep; /* (n_drive_rep x n_balls) x n_series (fit_drive_covariance), owned */
  int n_drive_rep;
  double *geom_dev; /* n_geom x n_series (fit_geometry_covariance), owned */
  int n_geom;
};

/* Fill the series of f from the evaluator e at the fitted values (its
 * sim has just run on the whole recording); drive_var per ball, in sigma^2. */
int fit_fill_series(ab_ctx *ctx, ab_fit *f, const fit_data *data, fit_eval *e, const double *drive_var);

#endif
