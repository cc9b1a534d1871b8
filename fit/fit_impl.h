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

typedef struct fit_data {
  size_t n;              /* frames */
  double *t;             /* frame times, s */
  double *psi;           /* measured ball angle minus the smoothed rotor angle (the
                            drive), unwrapped, aligned to the model's start; NAN if missing */
  double *rotor_angle;   /* unwrapped, NAN if missing */
  double *ball_speed;    /* measured (column, or central differences), NAN if unknown */
  double *rotor_speed;
  double sigma_psi, sigma_speed;
  double sigma_rotor;    /* frame noise of the rotor angle */
  int use_speed;
  int loss;              /* enum fit_loss, applied per frame in residuals.c */
  double loss_scale;     /* in sigmas */
  double *grid;          /* simulation output times: 0 (if the first frame is later), frames */
  size_t offset;         /* index of frame 0 in grid */
  long n_valid;
} fit_data;

typedef struct fit_eval {
  ab_ctx *ctx;
  ab_design *work;
  ab_sim *sim;
  const fit_data *data;
  int n_params;
  const char *const *names;
  const double *scale;
  size_t n_frames;       /* frames inside the current horizon */
  long n_sims;
  double cvodes_time_s;
} fit_eval;

/* Measured side from a recording; psi aligned to start_psi (a 2 pi shift).
 * rotor_override, if not NULL, replaces the recorded (unwrapped) rotor angle:
 * the drive bootstrap perturbs it. */
int fit_data_build(ab_ctx *ctx, const ab_recording *rec, const double *rotor_override,
                   double start_psi, int use_speed, double knot_dt, fit_data *out);
void fit_data_free(fit_data *d);
/* Robust noise level of a smooth signal sampled at uniform frames: MAD of
 * fourth differences, which cancel any cubic trend (sigma, or NAN). */
double fit_noise_sigma(size_t n, const double *t, const double *y);

/* A residual evaluator on its own sim, driven by the recorded rotor angle. */
int fit_eval_init(fit_eval *e, const ab_design *d, const fit_data *data, double knot_dt,
                  int n_params, const char *const *names, const double *scale);
void fit_eval_free(fit_eval *e);
/* Restrict residuals to frames with t <= horizon. */
int fit_eval_set_horizon(fit_eval *e, double horizon);
size_t fit_eval_n_residuals(const fit_eval *e);
/* fit_residual_fn for the Ceres adapter. */
int fit_eval_residuals(void *user, const double *x, double *r, double *jacobian);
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
  double start_psi, knot_dt;
  int n_boot, n_threads;
} fit_drive_setup;

/* Covariance of x caused by the rotor angle's noise through the drive
 * (drive_bootstrap.c); e0 evaluates the original recording. */
int fit_drive_covariance(ab_ctx *ctx, const ab_design *d, const ab_recording *rec,
                         const fit_data *base, fit_eval *e0, const fit_drive_setup *s,
                         double *cov_drive);

#endif
