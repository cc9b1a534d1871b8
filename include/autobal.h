/* autobal.h -- public API of the autobal simulation core.
 *
 * A rotor with a one-plane automatic ball balancer, run up through its
 * critical speed (docs/model.md). The API follows SUNDIALS and NLopt:
 * opaque handles created from a caller-owned context, every call returns an
 * int status (AB_OK = 0, failures negative), and the context keeps the last
 * message. The library never prints and never exits. One ab_ctx per thread.
 */
#ifndef AUTOBAL_H
#define AUTOBAL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define AB_MAX_BALLS 8

/* ---- status codes ---------------------------------------------------- */

#define AB_STATUS_LIST(X)                                                  \
  X(AB_OK, 0, "success")                                                   \
  X(AB_ERR_NOMEM, -1, "out of memory")                                     \
  X(AB_ERR_ARG, -2, "invalid argument")                                    \
  X(AB_ERR_IO, -3, "cannot read or write a file")                          \
  X(AB_ERR_PARSE, -4, "malformed file")                                    \
  X(AB_ERR_SCHEMA, -5, "design does not match the schema")                 \
  X(AB_ERR_UNPHYSICAL, -6, "unphysical value")                             \
  X(AB_ERR_SOLVER, -7, "ODE solver failed")                                \
  X(AB_ERR_RECORDING, -8, "malformed recording")                           \
  X(AB_ERR_FIT, -9, "fit failed")                                          \
  X(AB_ERR_SEARCH, -10, "design search failed")                            \
  X(AB_ERR_UNSUPPORTED, -11, "not supported")

enum ab_status {
#define AB_X_ENUM(name, value, msg) name = value,
  AB_STATUS_LIST(AB_X_ENUM)
#undef AB_X_ENUM
};

/* Fixed message for a status code; never NULL, never to be freed. */
const char *ab_strerror(int status);

/* ---- context ----------------------------------------------------------- */

typedef struct ab_ctx ab_ctx;

ab_ctx *ab_ctx_create(void);
void ab_ctx_destroy(ab_ctx *ctx);
/* Last failure: its code and a message naming what failed (file, line, key,
 * solver flag). Empty string when nothing failed. Owned by ctx. */
int ab_ctx_errcode(const ab_ctx *ctx);
const char *ab_ctx_errmsg(const ab_ctx *ctx);
void ab_ctx_clear(ab_ctx *ctx);

/* ---- designs ----------------------------------------------------------- */

typedef struct ab_design ab_design;

/* Read and validate a YAML design file. Errors name file, line and key. */
int ab_design_load(ab_ctx *ctx, const char *path, ab_design **out);
/* A design with every key at its default (required keys unset). */
int ab_design_create(ab_ctx *ctx, ab_design **out);
int ab_design_copy(ab_ctx *ctx, const ab_design *src, ab_design **out);
void ab_design_destroy(ab_design *d);
/* Set any key from text, as `--set KEY=VALUE` does; validated like the file. */
int ab_design_set(ab_ctx *ctx, ab_design *d, const char *key, const char *value);
/* Apply "KEY=VALUE". */
int ab_design_set_assignment(ab_ctx *ctx, ab_design *d, const char *assignment);
int ab_design_set_number(ab_ctx *ctx, ab_design *d, const char *key, double value);
int ab_design_get_number(ab_ctx *ctx, const ab_design *d, const char *key, double *value);
/* Check required keys and physical consistency (rho_fl < rho_b, ...). */
int ab_design_validate(ab_ctx *ctx, const ab_design *d);
/* Review a design for values that are legal but probably wrong: a value far
 * outside its key's typical range (the warning names the probable unit
 * slip) and a balancing capacity sum m_e R_b far from m_u r_u; reads the
 * drive.profile file when it names one not yet read. Replaces the
 * design's warnings; ab_design_load reviews what it reads, call it again
 * after ab_design_set. Fails like ab_design_validate, or with the error of
 * reading drive.profile (file, line, column). */
int ab_design_review(ab_ctx *ctx, ab_design *d);
/* The warnings of the last review (owned by d); the library never prints. */
int ab_design_n_warnings(const ab_design *d);
const char *ab_design_warning(const ab_design *d, int i);
/* The file the design came from ("" if none); relative paths resolve from it. */
const char *ab_design_path(const ab_design *d);
/* Number of schema keys and their names/docs, for documentation. */
int ab_schema_count(void);
const char *ab_schema_name(int i);
const char *ab_schema_doc(int i);
const char *ab_schema_type(int i);
const char *ab_schema_default(int i, char *buf, size_t n);

/* ---- simulation -------------------------------------------------------- */

typedef struct ab_sim ab_sim;

/* Output columns of a run (SI units, angles in rad, fixed frame for x, y).
 * Ball quantities are those of ball 0 ("ball 0" columns); ab_sim_ball_column
 * gives the others. */
#define AB_COLUMN_LIST(X)                         \
  X(AB_COL_T, "t_s")                              \
  X(AB_COL_ROTOR_ANGLE, "rotor_angle_rad")        \
  X(AB_COL_ROTOR_SPEED, "rotor_speed_rad_s")      \
  X(AB_COL_BALL_ANGLE, "ball_angle_rad")          \
  X(AB_COL_BALL_SPEED, "ball_speed_rad_s")        \
  X(AB_COL_FLUID_SPEED, "fluid_speed_rad_s")      \
  X(AB_COL_PSI, "psi_rad")                        \
  X(AB_COL_X, "x_m")                              \
  X(AB_COL_Y, "y_m")                              \
  X(AB_COL_AMPLITUDE, "amplitude_m")              \
  X(AB_COL_RE, "re")                              \
  X(AB_COL_CD, "cd")                              \
  X(AB_COL_NORMAL, "normal_force_n")

enum ab_column {
#define AB_X_COL(name, label) name,
  AB_COLUMN_LIST(AB_X_COL)
#undef AB_X_COL
  AB_N_COLUMNS
};
const char *ab_column_name(int column);

/* Summary of a run, docs/model.md §5. */
typedef struct ab_metrics {
  double sync_delay_s;          /* Delta t; end - t_nominal when never synchronised */
  int synchronised;             /* 1 if every ball is within 1 % of nominal at the end */
  double t_nominal_s;           /* time the rotor reaches nominal speed */
  double peak_amplitude_m;      /* max whirl amplitude until nominal speed */
  double residual_amplitude_m;  /* max whirl amplitude over the last 2 s */
  double positioning_error_rad; /* psi at end minus ideal angle, in (-pi, pi] */
  long steps, rhs_evals, jac_evals, newton_iters, error_test_fails;
  double wall_time_s;
  double v_eps_m_s;             /* regularisation of sgn() in friction */
  /* Balancing capacity (docs/model.md section 5): sum m_e R_b over m_u r_u;
   * below 1 the balls cannot cancel the unbalance (INFINITY: no unbalance). */
  double capacity_ratio;
  /* Steady whirl of the Jeffcott rotor without balls at nominal speed,
   * m_u r_u Omega^2 / sqrt((k - M_tot Omega^2)^2 + (c Omega)^2), m. */
  double unbalanced_amplitude_m;
  /* 1 if synchronised and the residual vibration is below
   * AB_BALANCED_FRACTION times unbalanced_amplitude_m: synchronised balls
   * that cannot cancel the unbalance (capacity < 1) are not balanced. */
  int balanced;
} ab_metrics;

#define AB_BALANCED_FRACTION 0.2 /* "balanced": residual below this x unbalanced response */
/* Typical capacity ratios: outside [AB_CAPACITY_LOW, AB_CAPACITY_HIGH] a warning. */
#define AB_CAPACITY_LOW 0.99 /* eq. 9 rigs are "matched" to rounded dimensions */
#define AB_CAPACITY_HIGH 5.0

int ab_sim_create(ab_ctx *ctx, const ab_design *d, ab_sim **out);
void ab_sim_destroy(ab_sim *sim);
/* Output at these times instead of the design's uniform grid (sorted). */
int ab_sim_set_output_times(ab_sim *sim, size_t n, const double *t);
/* Drive the rotor by a measured angle phi(t) (smoothed by a least-squares
 * cubic B-spline, knots every knot_dt_s) instead of the design's ramp. */
int ab_sim_set_drive_samples(ab_sim *sim, size_t n, const double *t,
                             const double *phi, double knot_dt_s);
/* A measured drive: the spline above, built once and lent to any number of
 * sims (ab_sim_use_drive borrows it: it must outlive their runs). */
typedef struct ab_drive ab_drive;
int ab_drive_from_samples(ab_ctx *ctx, size_t n, const double *t, const double *phi,
                          double knot_dt_s, ab_drive **out);
/* The same, for samples of the same run as `like`'s (a bootstrap replicate):
 * kinks are sought only within a second of like's, at a third of the cost. */
int ab_drive_from_samples_like(ab_ctx *ctx, const ab_drive *like, size_t n, const double *t, const double *phi,
                               double knot_dt_s, ab_drive **out);
/* The drive's kinks (double knots, where the acceleration jumps): their
 * count, and their times into kink_s (up to 4; may be NULL). */
int ab_drive_n_kinks(const ab_drive *d, double *kink_s);
void ab_drive_destroy(ab_drive *d);
/* Angle, speed and acceleration of the drive at t (any may be NULL). */
int ab_drive_eval(const ab_drive *d, double t, double *phi, double *omega, double *alpha);
int ab_sim_use_drive(ab_sim *sim, const ab_drive *d);
/* Re-read the design's numbers (after ab_design_set_number on it); the
 * whole design is validated again. */
int ab_sim_update(ab_sim *sim, const ab_design *d);
/* Set one number of the sim's own copy of the design: the key named key, or
 * when key is NULL the key of schema index key_id (ab_schema_name). Checks
 * only that key's type and range, as ab_design_set_number does; the model
 * parameters are rebuilt at the next ab_sim_run, which fails with
 * AB_ERR_UNPHYSICAL if the combination is not physical. For a fit or a
 * search that moves a few numbers of a design validated once: a run after
 * ab_sim_set_value gives the same results as ab_design_set_number followed
 * by ab_sim_update. */
int ab_sim_set_value(ab_sim *sim, const char *key, int key_id, double value);
/* The sim's current number of a key (key, or key_id when key is NULL). */
int ab_sim_get_value(ab_sim *sim, const char *key, int key_id, double *value);
int ab_sim_run(ab_sim *sim);
size_t ab_sim_n_samples(const ab_sim *sim);
const double *ab_sim_column(const ab_sim *sim, int column);
int ab_sim_n_balls(const ab_sim *sim);
/* psi (unwrapped) and speed of ball b. */
const double *ab_sim_ball_psi(const ab_sim *sim, int ball);
const double *ab_sim_ball_speed(const ab_sim *sim, int ball);
/* A ball column of ball b: AB_COL_BALL_ANGLE, AB_COL_BALL_SPEED, AB_COL_PSI,
 * AB_COL_RE, AB_COL_CD, AB_COL_NORMAL or AB_COL_FLUID_SPEED (its race's
 * fluid); NULL for other columns or before a run. Owned by the sim. */
const double *ab_sim_ball_column(const ab_sim *sim, int ball, int column);
int ab_sim_metrics(const ab_sim *sim, ab_metrics *m);

/* Forward sensitivities (CVODES) of every ball's psi and speed with
 * respect to named numeric design keys; run with ab_sim_run afterwards.
 * nparams = 0 switches them off. */
int ab_sim_set_sensitivity(ab_sim *sim, int nparams, const char *const *keys);
/* With error control on (the default) the sensitivities pass CVODES's error
 * test like the state and agree with central differences to ~5e-5; off,
 * a run costs half as much and they are good to a few per cent, enough
 * for a Levenberg-Marquardt Jacobian (the fits use it off). */
int ab_sim_set_sensitivity_error_control(ab_sim *sim, int on);
/* On: once the ball has stayed within 0.5 % of nominal speed for 1 s after
 * the ramp, the run restarts there at BDF order <= 2, which the whirl modes
 * no longer hold to small steps (11 % less work on the reference rig, 34 %
 * with eccentricity, lobes, static friction and a viscoelastic bushing;
 * psi and Delta t as accurate). Off by default, and in fits: the restart
 * time moves in steps with the parameters, small jumps in a least-squares
 * cost that move the drive bootstrap's standard errors by up to 30 %.
 * The design search turns it on. */
int ab_sim_set_settled_restart(ab_sim *sim, int on);
/* On (the default), every sample evaluates the model's forces for the Re,
 * C_D and normal-force columns (AB_COL_RE, AB_COL_CD, AB_COL_NORMAL and each
 * ball's own); off, those columns are NaN and a sample costs CVODES's
 * interpolation alone: fits, which read angles and speeds, turn them off. */
int ab_sim_set_force_columns(ab_sim *sim, int on);
/* With min_turns > 0 a run fails ("CVODES stalled") once 2 000 steps in a
 * row advance it by less than min_turns of the fastest turn (of the rotor
 * at nominal speed or of the support's natural frequency), instead of going
 * on to solver.max_steps: for fits, where such a trial point is refused
 * and the step shrunk (fits use 0.1). 0, the default: off. AB_ERR_ARG for
 * a negative or NaN limit. */
int ab_sim_set_stall_limit(ab_sim *sim, double min_turns);
/* d psi(t_i) / d p_j of ball 0 at sample i, as n_samples x nparams,
 * row-major (NULL before a run or without sensitivities); owned by the sim. */
const double *ab_sim_sens_psi(const ab_sim *sim);
const double *ab_sim_sens_ball_speed(const ab_sim *sim);
/* The same of ball b (0 .. ab_sim_n_balls - 1; NULL for another). */
const double *ab_sim_sens_psi_of(const ab_sim *sim, int ball);
const double *ab_sim_sens_ball_speed_of(const ab_sim *sim, int ball);


/* ---- recordings (docs/model.md §7) ----------------------------------------- */

typedef struct ab_recording ab_recording;

/* Frames as a camera tool gives them: absolute angles, possibly wrapped to
 * (-pi, pi], NAN where not detected (a ball occluded, or swapped with
 * another so that neither can be told apart, is NAN in those frames).
 * Optional columns may be NULL. Several balls: n_balls (0 is read as 1),
 * ball 0 in ball_angle/ball_speed, ball i >= 1 in more_ball_angle[i] and
 * more_ball_speed[i] ([0] unused; a speed may be NULL). */
typedef struct ab_frames {
  size_t n;
  const double *t;           /* s, strictly increasing */
  const double *rotor_angle; /* rad */
  const double *ball_angle;  /* rad, ball 0 */
  const double *rotor_speed; /* rad/s or NULL */
  const double *ball_speed;  /* rad/s or NULL, ball 0 */
  const double *x, *y;       /* m or NULL */
  size_t n_meta;             /* "# key: value" metadata lines */
  const char *const *meta_keys;
  const char *const *meta_values;
  int n_balls;
  const double *more_ball_angle[AB_MAX_BALLS]; /* rad, ball i >= 1 */
  const double *more_ball_speed[AB_MAX_BALLS]; /* rad/s or NULL */
} ab_frames;

/* Read a recording (docs/recording-format.md); errors name file and line.
 * Angles are unwrapped. A UTF-8 BOM, CRLF or CR line ends and ';' or tab
 * delimiters are accepted. */
int ab_recording_load(ab_ctx *ctx, const char *path, ab_recording **out);
/* The same with a column map "OLD=NEW,...": header names OLD (a camera
 * tool's own) are read as the format's NEW; NULL = none. */
int ab_recording_load_columns(ab_ctx *ctx, const char *path, const char *columns,
                              ab_recording **out);
/* The same from frames in memory (source names the origin in messages). */
int ab_recording_from_frames(ab_ctx *ctx, const ab_frames *f, const char *source,
                             ab_recording **out);
void ab_recording_destroy(ab_recording *r);
size_t ab_recording_n_frames(const ab_recording *r);
const double *ab_recording_time(const ab_recording *r);
/* Unwrapped rotor angle: NAN where the rotor was not detected. */
const double *ab_recording_rotor_angle(const ab_recording *r);
/* Ball 0: unwrapped angle and psi = ball - rotor, NAN where the ball or the
 * rotor is missing. */
const double *ab_recording_ball_angle(const ab_recording *r);
const double *ab_recording_psi(const ab_recording *r);
/* Several balls: their number (>= 1), and ball b's unwrapped angle, psi
 * (ball minus rotor, NAN where either is missing) and measured speed (NULL
 * when the file has no such column); NULL for b outside 0..n_balls-1. */
int ab_recording_n_balls(const ab_recording *r);
const double *ab_recording_ball_angle_of(const ab_recording *r, int ball);
const double *ab_recording_psi_of(const ab_recording *r, int ball);
const double *ab_recording_ball_speed_of(const ab_recording *r, int ball);
/* Column by name (rotor_speed_rad_s, ball_speed_rad_s, ball2_angle_rad,
 * x_m, y_m, psi_rad, ...), or NULL when the file has none. */
const double *ab_recording_column(const ab_recording *r, const char *name);
/* Metadata value of "# key: value", or NULL. */
const char *ab_recording_meta(const ab_recording *r, const char *key);
size_t ab_recording_n_meta(const ab_recording *r);
const char *ab_recording_meta_key(const ab_recording *r, size_t i);
const char *ab_recording_meta_value(const ab_recording *r, size_t i);
/* File line of metadata i (0 when it did not come from a file), and the
 * file name or source the recording came from: for messages that must
 * point into the recording. */
size_t ab_recording_meta_line(const ab_recording *r, size_t i);
const char *ab_recording_source(const ab_recording *r);
/* Does the fluid the recording's metadata states (fluid_density_kg_m3,
 * fluid_viscosity_mm2_s, which a fit puts in place of the design's unless
 * a --set gave them) make a valid design with d? AB_OK, or the design's
 * complaint naming the recording's file and line. */
int ab_recording_check_design(ab_ctx *ctx, const ab_recording *r, const ab_design *d);
/* Write frames in the recording format, atomically (temporary file, then
 * rename); every ball's angle and speed columns included. */
int ab_recording_write(ab_ctx *ctx, const char *path, const ab_frames *f);


/* ---- identification (fit/) -------------------------------------------- */

typedef struct ab_fit ab_fit;

#define AB_FIT_MAX_PARAMS 16

/* Called between fit stages and starts; the library never prints. */
typedef void (*ab_progress_fn)(void *user, const char *what);

/* Robust loss per frame (0, 1, 2 are also what earlier versions took). */
enum ab_loss { AB_LOSS_NONE, AB_LOSS_HUBER, AB_LOSS_CAUCHY };

typedef struct ab_fit_options {
  int n_params;                            /* design keys to fit */
  const char *params[AB_FIT_MAX_PARAMS];   /* default fluid.beta_fl, friction.mu */
  int use_speed;          /* also residuals on ball speed (needs the column) */
  int loss;               /* enum ab_loss */
  double loss_scale;      /* in noise sigmas */
  double knot_dt_s;       /* drive spline knot spacing before refinement (default 1 s) */
  int drive_bootstrap;    /* replicates for the drive's share of the covariance (24; 0 off) */
  double geometry_tolerance; /* relative one-sigma error of the geometry keys not fitted (track
                                radius, ball diameter and mass), added to the covariance (1e-3; 0 off;
                                one ball per design only, see the summary) */
  int max_iterations;     /* Levenberg-Marquardt iterations per stage (default 40) */
  int beam;               /* best distinct first-stage optima carried to the end (default 3) */
  double abandon_cost;    /* stop with AB_ERR_FIT if the first stage's best cost is above (0: never) */
  /* Called at the end of every stage with the cost (1/2 chi^2) it reached
   * on t <= horizon_s and whether Levenberg-Marquardt converged there;
   * nonzero stops that start with AB_ERR_FIT. A window's optimum bounds the
   * whole recording's cost from below (a stage that ran out of iterations
   * is no optimum), so a race of fits can stop those that can no longer
   * win. Called from the fit's threads (NULL: never). */
  int (*stage_check)(void *user, double cost, double horizon_s, int converged);
  void *stage_check_user;
  double first_horizon_s; /* progressive horizon starts here (default 8 s) */
  double end_s;           /* fit on t <= end_s only (0: the whole recording); the series and the
                             summary's RMS still cover every frame, the model run on past end_s
                             (past it the floor holds the camera's noise only, no drive share) */
  double horizon_growth;  /* and grows by this factor (default 1.5) */
  int n_starts;           /* starting points of the first stage (default 5) */
  int n_threads;          /* starts run in parallel (default 0 = OpenMP's choice) */
  int n_no_spread;        /* parameters that start at their design value in every start */
  const char *no_spread[AB_FIT_MAX_PARAMS];
  int max_balls;          /* fit the first max_balls balls of the recording (default 0: every ball) */
  /* Positive parameters are bounded to a factor 50 of their value in this
   * design where it is positive (NULL, or 0 there: of their start). A
   * chain of fits, each starting where the last ended, then keeps the first
   * one's bounds instead of moving them by 50 each time. */
  const ab_design *bounds_design;
  ab_progress_fn progress;
  void *progress_user;
} ab_fit_options;

typedef struct ab_fit_summary {
  double cost_initial, cost_final; /* 1/2 chi^2 at the start values / at the fit */
  double rms_angle_rad;            /* RMS of the psi residual, whole recording, every ball */
  double rms_speed_rad_s;          /* RMS of the ball speed residual, every ball */
  /* Noise of psi estimated from the data: each ball's (ab_fit_get_ball)
   * pooled as sqrt(sum n_k sigma_k^2 / sum n_k), so that rms_angle_rad /
   * sigma_psi_rad is 1 for a model that leaves only the camera's noise;
   * with one ball, that ball's. */
  double sigma_psi_rad;
  double sigma_speed_rad_s;
  long n_frames;                   /* frames with the rotor and at least one ball */
  long n_residuals;                /* finite residuals: every ball's psi (and speed with use_speed) */
  int n_balls;                     /* balls fitted */
  double geometry_tolerance;       /* the relative geometry tolerance in the standard errors (0: none;
                                      not applied to several balls, see geometry_tolerance.c) */
  int n_drive_flipped;             /* drive-bootstrap replicates the model answered with a jump, not a
                                      small change (left out of the floor: the model is fragile) */
  int n_geometry_flipped;          /* geometry keys whose tolerance made the run jump (left out of the
                                      standard errors and the floor: the model is fragile) */
  int iterations;                  /* Levenberg-Marquardt iterations, all stages */
  int converged;
  long n_simulations;
  double wall_time_s, cvodes_time_s;
  int n_stages;
} ab_fit_summary;

/* Every field at its default; the only place defaults live. */
void ab_fit_options_default(ab_fit_options *o);
/* AB_OK, or AB_ERR_ARG with a message naming the first invalid field. */
int ab_fit_options_check(ab_ctx *ctx, const ab_fit_options *o);

/* A recording prepared for fitting, once: psi against the smoothed rotor
 * angle (the drive), speeds, noise levels, the drive spline and n_boot
 * drive-bootstrap replicates. Every fit and cost evaluation of the same
 * recording borrows it (it borrows rec, which must outlive it). */
typedef struct ab_measurement ab_measurement;
int ab_measurement_prepare(ab_ctx *ctx, const ab_recording *rec, double knot_dt_s, int n_boot,
                           ab_measurement **out);
void ab_measurement_destroy(ab_measurement *m);
double ab_measurement_sigma_psi(const ab_measurement *m); /* ball 0's */
double ab_measurement_sigma_psi_of(const ab_measurement *m, int ball);
int ab_measurement_n_balls(const ab_measurement *m);
int ab_measurement_n_boot(const ab_measurement *m);

/* Fit o->params of d to the recording (prepared here, once). */
int ab_fit_run(ab_ctx *ctx, const ab_design *d, const ab_recording *rec,
               const ab_fit_options *o, ab_fit **out);
/* The same on a prepared measurement (its knot spacing; at most its
 * replicates). */
int ab_fit_run_prepared(ab_ctx *ctx, const ab_design *d, const ab_measurement *m,
                        const ab_fit_options *o, ab_fit **out);
void ab_fit_destroy(ab_fit *f);
int ab_fit_n_params(const ab_fit *f);
const char *ab_fit_param_name(const ab_fit *f, int i);
/* Index of the fitted parameter of design key `name`, -1 if it was not fitted. */
int ab_fit_param_index(const ab_fit *f, const char *name);
double ab_fit_value(const ab_fit *f, int i);
double ab_fit_initial_value(const ab_fit *f, int i);
/* Standard error: least squares plus the drive's share (drive_bootstrap)
 * and the geometry's (geometry_tolerance). INFINITY when the recording does
 * not resolve the parameter (it trades exactly against others, or moves
 * nothing): its uncertainty is not known, and its correlations are NAN. */
double ab_fit_stderr(const ab_fit *f, int i);
double ab_fit_stderr_least_squares(const ab_fit *f, int i);
/* The part of the standard error the geometry tolerance alone gives. */
double ab_fit_stderr_geometry(const ab_fit *f, int i);
/* 1 if parameter i ended on a bound of its search box (its standard error
 * is then NAN: the curvature there says nothing about the uncertainty). */
int ab_fit_at_bound(const ab_fit *f, int i);
/* 1 if the recording resolves parameter i (its standard error is finite or,
 * at a bound, NAN), 0 if it does not (INFINITY, above). */
int ab_fit_resolved(const ab_fit *f, int i);
double ab_fit_lower_bound(const ab_fit *f, int i);
double ab_fit_upper_bound(const ab_fit *f, int i);
double ab_fit_correlation(const ab_fit *f, int i, int j);
int ab_fit_get_summary(const ab_fit *f, ab_fit_summary *s);
/* The design with the fitted values (owned by the fit). */
const ab_design *ab_fit_design(const ab_fit *f);
/* Series at the recording's frames: time, measured and fitted psi, residual
 * psi (rad), measured and fitted ball speed, measured and model rotor speed;
 * NAN where a frame is missing. Owned by the fit, n = ab_fit_n_series.
 * The psi, ball speed and DRIVE_VAR series are per ball (ab_fit_ball_series;
 * ab_fit_series gives ball 0's); the others belong to the whole frame. */
enum ab_fit_series {
  AB_FS_T, AB_FS_PSI_MEAS, AB_FS_PSI_FIT, AB_FS_PSI_RESIDUAL, AB_FS_BALL_SPEED_MEAS,
  AB_FS_BALL_SPEED_FIT, AB_FS_ROTOR_SPEED_MEAS, AB_FS_ROTOR_SPEED_FIT, AB_FS_FLUID_SPEED_FIT,
  AB_FS_RE_STAR, AB_FS_CD_STAR, AB_FS_CD_LAW, /* ball 0's speeds (the paper's fig. 9) */
  AB_FS_DRIVE_VAR, /* mean square change of the psi residual the drive's noise causes, rad^2
                      (drive bootstrap; 0 without it): the noise floor is sigma^2 + this */
  /* Every ball combined, frame by frame (what the diagnosis tests): */
  AB_FS_PSI_CHI2,  /* sum over the balls seen of (psi residual / that ball's sigma)^2; NAN if none */
  AB_FS_PSI_FLOOR, /* its expectation for an adequate model: sum over them of 1 + DRIVE_VAR / sigma^2 */
  AB_FS_PSI_COUNT, /* balls seen (psi residuals) in the frame */
  AB_N_FIT_SERIES
};
size_t ab_fit_n_series(const ab_fit *f);
const double *ab_fit_series(const ab_fit *f, int which);
/* The drive bootstrap's replicates (n_replicates, 0 without the
 * bootstrap): row b * ab_fit_n_balls + k, n = ab_fit_n_series long, is
 * replicate b's change of ball k's psi residual at each frame, signed, in
 * that ball's sigma (0 where the ball is not seen). The mean of their
 * squares, summed over the balls, is PSI_FLOOR - PSI_COUNT; how they
 * correlate over a stretch says how far a correct model's chi^2 there may
 * stray above it. Owned by the fit. */
const double *ab_fit_drive_replicates(const ab_fit *f, int *n_replicates);
/* The geometry tolerance's share (ab_fit_options.geometry_tolerance): row g
 * of n_keys (0 where none was applied), n = ab_fit_n_series each: ball 0's
 * psi residual change, in sigma, that a one-sigma error of geometry key g
 * leaves after the fitted parameters absorb what they can. Their squares
 * are part of PSI_FLOOR. Owned by the fit. */
const double *ab_fit_geometry_deviations(const ab_fit *f, int *n_keys);
/* Balls fitted, and what the fit says of ball b: its residual RMS, its
 * noise estimated from the data, its frames. */
typedef struct ab_fit_ball {
  double rms_psi_rad, sigma_psi_rad;
  double rms_speed_rad_s, sigma_speed_rad_s;
  long n_frames; /* frames with the rotor and this ball */
} ab_fit_ball;
int ab_fit_n_balls(const ab_fit *f);
int ab_fit_get_ball(const ab_fit *f, int ball, ab_fit_ball *out);
/* Series `which` of ball b: its own for the per-ball series, the frame's
 * for the others; NULL for b outside 0 .. ab_fit_n_balls - 1. */
const double *ab_fit_ball_series(const ab_fit *f, int ball, int which);
/* 1/2 chi^2 of the design against the recording over t <= horizon_s, driven
 * by the recorded rotor angle: one simulation, no fit (for scans). */
int ab_fit_cost(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, double horizon_s,
                double knot_dt_s, double *cost);
int ab_fit_cost_prepared(ab_ctx *ctx, const ab_design *d, const ab_measurement *m,
                         double horizon_s, double *cost);
/* costs[k] for d with keys[j] = points[k * n_keys + j], one evaluator for
 * all (NAN where the model refuses a point). */
int ab_fit_cost_points(ab_ctx *ctx, const ab_design *d, const ab_measurement *m, double horizon_s, int n_keys,
                       const char *const *keys, size_t n_points, const double *points, double *costs);
/* What freeing names[] (at their values in d; new terms at 0) would take
 * off the chi^2 over t <= horizon_s: one simulation with sensitivities,
 * then the Gauss-Newton step; *chi2_now and the predicted *chi2_step (the
 * score test's question, without a fit). */
int ab_fit_linear_gain(ab_ctx *ctx, const ab_design *d, const ab_measurement *m, double horizon_s, int n_params,
                       const char *const *names, double *chi2_now, double *chi2_step);
/* Drag law of a sim's design at Reynolds numbers re[i]. */
int ab_sim_drag_cd(const ab_sim *sim, size_t n, const double *re, double *cd);

/* ---- analytic helpers (for tests and reports) ------------------------- */

/* Drag coefficient of a law at Reynolds number re (table law not included). */
double ab_cd_morrison(double re);
double ab_cd_wall(double re, double kappa0, double kappa_inf, double re_t);

#ifdef __cplusplus
}
#endif
#endif
