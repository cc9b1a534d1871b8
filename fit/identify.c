/* identify.c -- ab_fit_run: design parameters from a recorded run-up.
 *
 * The cost over a whole run-up is rugged: psi integrates the ball's slip,
 * so a few per cent off in beta_fl shifts psi by turns late in the run, and
 * with friction free too there are several valleys. Over the acceleration
 * phase alone the cost is smooth with one minimum. So the fit runs on a
 * progressive horizon: several starts on the first window (default 8 s),
 * the best continued on windows growing by a factor (default 1.5) up to
 * the whole recording, each stage a bounded Levenberg-Marquardt (Ceres)
 * from the previous stage's optimum. Starts run in parallel (OpenMP), each
 * with its own simulation; the best is chosen by cost and then by index,
 * so the answer does not depend on the thread count.
 *
 * A fit is a sequence of stages on one job: check the options, prepare
 * (view of the measurement, bounds, evaluators), the first stage, the
 * beam, the continuation to the whole recording, the covariance with the
 * drive bootstrap, and the finish (fitted run, series).
 */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/clock.h"
#include "core/ctx.h"
#include "core/design.h"
#include "core/progress.h"
#include "fit_impl.h"

#define FIT_BEAM_MAX 8
#define FIT_STARTS_MAX 64

void ab_fit_options_default(ab_fit_options *o) {
  memset(o, 0, sizeof *o);
  o->n_params = 2;
  o->params[0] = "fluid.beta_fl";
  o->params[1] = "friction.mu";
  o->loss = AB_LOSS_NONE;
  o->loss_scale = 3.0;
  o->knot_dt_s = 1.0;
  o->drive_bootstrap = 24;
  o->geometry_tolerance = 1e-3;
  o->max_iterations = 40;
  o->beam = 3;
  o->first_horizon_s = 8.0;
  o->horizon_growth = 1.5;
  o->n_starts = 5;
}

/* In the style of Ceres's Solver::Options::IsValid: the first bad field. */
int ab_fit_options_check(ab_ctx *ctx, const ab_fit_options *o) {
#define REQUIRE(cond, ...) \
  if (!(cond)) return ab_fail(ctx, AB_ERR_ARG, "fit options: " __VA_ARGS__)
  REQUIRE(o, "NULL");
  REQUIRE(o->n_params >= 1 && o->n_params <= AB_FIT_MAX_PARAMS, "n_params %d is not 1 to %d", o->n_params,
          AB_FIT_MAX_PARAMS);
  for (int j = 0; j < o->n_params; j++) REQUIRE(o->params[j] && *o->params[j], "params[%d] is empty", j);
  REQUIRE(o->loss >= AB_LOSS_NONE && o->loss <= AB_LOSS_CAUCHY, "loss %d is not an ab_loss", o->loss);
  REQUIRE(o->loss_scale > 0, "loss_scale %g must be positive", o->loss_scale);
  REQUIRE(o->geometry_tolerance >= 0 && o->geometry_tolerance < 0.5, "geometry_tolerance %g is not in [0, 0.5)",
          o->geometry_tolerance);
  REQUIRE(o->knot_dt_s > 0, "knot_dt_s %g must be positive", o->knot_dt_s);
  REQUIRE(o->drive_bootstrap == 0 || o->drive_bootstrap >= 2, "drive_bootstrap %d: 0 (off) or at least 2",
          o->drive_bootstrap);
  REQUIRE(o->max_iterations >= 1, "max_iterations %d must be at least 1", o->max_iterations);
  REQUIRE(o->beam >= 1 && o->beam <= FIT_BEAM_MAX, "beam %d is not 1 to %d", o->beam, FIT_BEAM_MAX);
  REQUIRE(o->first_horizon_s >= 0, "first_horizon_s %g is negative", o->first_horizon_s);
  REQUIRE(o->end_s >= 0, "end_s %g is negative", o->end_s);
  REQUIRE(o->horizon_growth > 1, "horizon_growth %g must exceed 1", o->horizon_growth);
  REQUIRE(o->n_starts >= 1 && o->n_starts <= FIT_STARTS_MAX, "n_starts %d is not 1 to %d", o->n_starts,
          FIT_STARTS_MAX);
  REQUIRE(o->n_threads >= 0, "n_threads %d is negative", o->n_threads);
  REQUIRE(o->abandon_cost >= 0, "abandon_cost %g is negative", o->abandon_cost);
  REQUIRE(o->n_no_spread >= 0 && o->n_no_spread <= AB_FIT_MAX_PARAMS, "n_no_spread %d is not 0 to %d",
          o->n_no_spread, AB_FIT_MAX_PARAMS);
#undef REQUIRE
  return AB_OK;
}

static int is_periodic(int key) { return (ab_keys[key].flags & AB_KF_PERIODIC) != 0; }

/* Keys a rig knows better than a factor 50: a ball is weighed, and a
 * rig's unbalance is what its balancer was sized for. Fitted beside an
 * effect they stand in for, they ran away: on a washer-like rig (22 g
 * ball, 4000 g mm) with Ekman spin-up and a race eccentricity, a fit of
 * Ekman on top of rolling friction ended at 3.9 g and 257 892 g mm, and
 * the diagnosis named rolling friction plus a correction; bounded so,
 * Ekman and the eccentricity (39.97 um of 40). */
static const struct {
  const char *key;
  double factor;
} known_within[] = {{"ball.mass_g", 1.25}, {"rotor.unbalance_g_mm", 3.0}};

static double bound_factor(int key) {
  for (size_t i = 0; i < sizeof known_within / sizeof known_within[0]; i++)
    if (strcmp(ab_keys[key].name, known_within[i].key) == 0) return known_within[i].factor;
  return 50.0;
}

/* Bounds on p: within the key's physical range, and a factor 50 of
 * `centre` (the start, or its value in ab_fit_options.bounds_design) for
 * positive quantities (0 uses the range; known_within narrows it); a
 * periodic one a turn and a half either way of the start: the starts
 * cover the turn, and it has no reason to wander further. Within the
 * values that keep the design valid too (des_key_limits: the ball stays
 * denser than the fluid). */
static void bounds_of(const ab_design *d, int key, double start, double centre, double *lo, double *hi) {
  const ab_key_info *k = &ab_keys[key];
  double factor = bound_factor(key);
  *lo = k->lo, *hi = k->hi;
  if (is_periodic(key)) *lo = fmax(k->lo, start - 3 * M_PI), *hi = fmin(k->hi, start + 3 * M_PI);
  else if (centre > 0 && k->lo >= 0) *lo = fmax(k->lo, centre / factor), *hi = fmin(k->hi, centre * factor);
  des_key_limits(d, key, lo, hi);
}

/* Halton point s (s >= 1) in [0, 1) for parameter j. */
static double halton(int s, int j) {
  static const int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  double f = 1, h = 0;
  for (int i = s; i > 0; i /= primes[j]) f /= primes[j], h += f * (i % primes[j]);
  return h;
}

/* Start s (scaled x) of parameter j: the design's value for s = 0, then
 * Halton points spread over a factor 0.5 .. 2 in log space, or over a
 * whole turn for a periodic one. */
static double start_value(int s, int j, int key, double x0) {
  if (s == 0) return x0;
  double h = halton(s + 1, j); /* from index 2: index 1 is the midpoint, i.e. s = 0 again */
  if (is_periodic(key)) return x0 + 2 * M_PI * h;
  return x0 * exp2(2 * h - 1);
}

typedef struct stage_result {
  double x[AB_FIT_MAX_PARAMS];
  fit_outcome outcome;
  int status; /* 0 ran, -1 failed, -2 stopped by stage_check */
  double stopped_at_s; /* the horizon of the stage that stopped it */
} stage_result;

/* Everything the stages of one fit share. */
typedef struct fit_job {
  ab_ctx *ctx;
  const ab_fit_options *o;
  const ab_measurement *m;
  ab_fit *f;
  int np, key[AB_FIT_MAX_PARAMS], n_starts, n_threads, n_beam;
  double start[AB_FIT_MAX_PARAMS], scale[AB_FIT_MAX_PARAMS];
  double lower[AB_FIT_MAX_PARAMS], upper[AB_FIT_MAX_PARAMS]; /* scaled */
  double t_end, horizon; /* the fit's last time (end_s or the recording's), its current stage's */
  double t_data_end;     /* the recording's last time: the series run to it */
  double start_psi[AB_MAX_BALLS]; /* each ball's in the design */
  fit_data data;
  fit_eval *evals; /* one per thread */
  stage_result beam[FIT_BEAM_MAX], best;
  double *drive_var; /* n_balls x frames */
} fit_job;

/* The fit's start of parameter j, scaled and within its bounds. */
static double start_scaled(const fit_job *job, int j) {
  return fmin(fmax(job->start[j] / job->scale[j], job->lower[j]), job->upper[j]);
}

static void solve_stage(fit_job *job, fit_eval *e, double horizon, stage_result *res) {
  res->status = fit_eval_set_horizon(e, horizon) == AB_OK ? 0 : -1;
  if (res->status != 0) {
    snprintf(res->outcome.message, sizeof res->outcome.message, "%s", ab_ctx_errmsg(e->ctx));
    return;
  }
  fit_problem p = {.n_params = e->n_params, .n_residuals = (int)fit_eval_n_residuals(e),
                   .lower = job->lower, .upper = job->upper, .residuals = fit_eval_residuals, .user = e,
                   .last_failure = fit_eval_last_failure,
                   .loss = FIT_LOSS_NONE, .max_iterations = job->o->max_iterations,
                   .want_covariance = horizon >= job->t_end - 1e-9}; /* only the last stage's is used */
  res->status = fit_ceres_solve(&p, res->x, &res->outcome);
  if (res->status != 0 && e->ctx->errmsg[0]) /* the evaluator's reason (CVODE's flag) */
    snprintf(res->outcome.message, sizeof res->outcome.message, "%s", ab_ctx_errmsg(e->ctx));
}

/* The caller's stage check (options): -2 into res if it says stop. */
static void check_stage(fit_job *job, double horizon, stage_result *res) {
  const ab_fit_options *o = job->o;
  if (res->status == 0 && o->stage_check &&
      o->stage_check(o->stage_check_user, res->outcome.cost_final, horizon, res->outcome.converged))
    res->status = -2, res->stopped_at_s = horizon;
}

static int fail_stage(fit_job *job, const stage_result *r, double horizon) {
  if (r->status == -2)
    return ab_fail(job->ctx, AB_ERR_FIT, "abandoned: cost %.4g on t <= %.1f s cannot win (stage check)",
                   r->outcome.cost_final, r->stopped_at_s);
  return ab_fail(job->ctx, AB_ERR_FIT, "fit on t <= %.2f s failed: %s", horizon, r->outcome.message);
}

static int check_params(fit_job *job) {
  const ab_fit_options *o = job->o;
  const ab_design *d = job->f->fitted;
  for (int j = 0; j < o->n_params; j++) {
    int key = job->key[j] = des_key_id(o->params[j]);
    if (key < 0) return ab_fail(job->ctx, AB_ERR_SCHEMA, "fit parameter '%s' is not a design key", o->params[j]);
    if (ab_keys[key].type != AB_T_NUM)
      return ab_fail(job->ctx, AB_ERR_SCHEMA, "fit parameter '%s' is not a real-valued key", o->params[j]);
    job->start[j] = d->value[key];
    if (!isfinite(job->start[j]))
      return ab_fail(job->ctx, AB_ERR_SCHEMA, "fit parameter '%s' has no start value in the design", o->params[j]);
    for (int i = 0; i < j; i++)
      if (job->key[i] == key) return ab_fail(job->ctx, AB_ERR_ARG, "fit parameter '%s' named twice", o->params[j]);
  }
  return AB_OK;
}

/* The recording's fluid, when its metadata states one, overrides the design
 * file's (the recording knows what was in the rig); a --set still wins. */
static int apply_metadata(ab_ctx *ctx, ab_design *d, const ab_recording *rec) {
  static const char *const meta[][2] = {{"fluid_density_kg_m3", "fluid.density_kg_m3"},
                                        {"fluid_viscosity_mm2_s", "fluid.viscosity_mm2_s"}};
  for (int i = 0; i < 2; i++) {
    const char *v = ab_recording_meta(rec, meta[i][0]);
    int key = des_key_id(meta[i][1]);
    if (d->line[key] == -1) continue; /* a --set on the command line wins */
    if (v && ab_design_set(ctx, d, meta[i][1], v) != AB_OK) return ctx->errcode;
  }
  return ab_design_validate(ctx, d);
}

/* Stage 0: options, design, parameters. */
static int job_check(fit_job *job, const ab_design *d) {
  int status = ab_fit_options_check(job->ctx, job->o);
  if (status == AB_OK) status = ab_design_copy(job->ctx, d, &job->f->fitted);
  if (status == AB_OK) status = apply_metadata(job->ctx, job->f->fitted, job->m->rec);
  if (status == AB_OK) status = check_params(job);
  return status;
}

/* Stage 1: the measurement's view, scales and bounds, one evaluator a thread. */
static int job_prepare(fit_job *job) {
  const ab_fit_options *o = job->o;
  ab_fit *f = job->f;
  int n_design = fit_start_psi(job->ctx, f->fitted, job->start_psi);
  int n_balls = n_design < 0 ? n_design : fit_balls_used(job->ctx, job->m, n_design, o->max_balls);
  if (n_balls < 0) return n_balls;
  int status = fit_data_view(job->ctx, job->m, -1, n_balls, job->start_psi, &job->data);
  if (status != AB_OK) return status;
  f->n_balls = n_balls;
  for (int k = 0; o->use_speed && k < n_balls; k++) /* %.0d: ball 0's column has no number */
    if (!ab_recording_ball_speed_of(job->m->rec, k))
      return ab_fail(job->ctx, AB_ERR_ARG, "residuals on ball speed need a %s%.0d_speed_rad_s column",
                     "ball", k);
  job->data.use_speed = o->use_speed;
  job->data.loss = o->loss;
  job->data.loss_scale = o->loss_scale;
  job->np = f->n = o->n_params;
  for (int j = 0; j < job->np; j++) {
    if (!(f->name[j] = strdup(o->params[j]))) return ab_fail(job->ctx, AB_ERR_NOMEM, "out of memory");
    f->initial[j] = job->start[j];
    job->scale[j] = job->start[j] != 0 ? fabs(job->start[j]) : 1.0;
    double centre = o->bounds_design ? o->bounds_design->value[job->key[j]] : NAN;
    bounds_of(f->fitted, job->key[j], job->start[j], centre > 0 ? centre : job->start[j], &f->lower[j], &f->upper[j]);
    job->lower[j] = f->lower[j] / job->scale[j], job->upper[j] = f->upper[j] / job->scale[j];
  }
  job->n_starts = o->n_starts;
  job->n_threads = o->n_threads > 0 ? o->n_threads : omp_get_max_threads();
  if (job->n_threads > job->n_starts) job->n_threads = job->n_starts;
  job->evals = calloc((size_t)job->n_threads, sizeof *job->evals);
  job->drive_var = calloc(job->m->n * (size_t)n_balls, sizeof *job->drive_var);
  if (!job->evals || !job->drive_var) return ab_fail(job->ctx, AB_ERR_NOMEM, "out of memory: fit evaluators");
  for (int k = 0; k < job->n_threads; k++) {
    status = fit_eval_init(&job->evals[k], f->fitted, &job->data, job->np, (const char *const *)f->name, job->scale);
    if (status != AB_OK)
      return ab_fail(job->ctx, status, "%s", job->evals[k].ctx ? ab_ctx_errmsg(job->evals[k].ctx) : "fit evaluator");
  }
  job->t_data_end = job->t_end = job->data.t[job->data.n - 1];
  if (o->end_s > 0) job->t_end = fmin(job->t_end, o->end_s);
  if (o->end_s > 0 && job->t_end < job->data.t[0] + 1.0)
    return ab_fail(job->ctx, AB_ERR_ARG, "end_s %g leaves less than 1 s of the recording (it starts at %g s)", o->end_s,
                   job->data.t[0]);
  job->horizon = fmin(o->first_horizon_s > 0 ? o->first_horizon_s : job->t_end, job->t_end);
  return AB_OK;
}

/* Keep a beam of the best distinct stage-1 optima: a parameter the first
 * window hardly sees (friction) can sit in any of several valleys of the
 * later ones, so each is carried through every stage and the best wins.
 * Starts that end within FIT_SAME_POINT of each other (largest relative
 * difference of a scaled parameter) are one point: the valleys of the
 * later windows lie factors apart, and when the model misses the data the
 * starts stop on the first window's iteration limit near one point, not at
 * it (rolling friction fitted with Coulomb's law: three of five starts
 * within 1.1e-3, all three carried on: the diagnosis's base fit took 7.3 s,
 * 4.2 s with one of them, the same optimum). */
#define FIT_SAME_POINT 1e-2
static void choose_beam(fit_job *job, const stage_result *starts) {
  int taken[FIT_STARTS_MAX] = {0}, np = job->np;
  job->n_beam = 0;
  while (job->n_beam < job->o->beam) {
    int best = -1;
    for (int s = 0; s < job->n_starts; s++) {
      if (taken[s] || starts[s].status != 0) continue;
      int duplicate = 0;
      for (int k = 0; k < job->n_beam; k++) {
        double dist = 0;
        for (int j = 0; j < np; j++)
          dist = fmax(dist, fabs(starts[s].x[j] - job->beam[k].x[j]) / fmax(fabs(job->beam[k].x[j]), 1e-3));
        duplicate |= dist < FIT_SAME_POINT;
      }
      if (duplicate) taken[s] = 1;
      else if (best < 0 || starts[s].outcome.cost_final < starts[best].outcome.cost_final) best = s;
    }
    if (best < 0) break;
    taken[best] = 1;
    job->beam[job->n_beam++] = starts[best];
  }
}

/* Stage 2: every start on the first window, in parallel; the beam. */
static int job_first_stage(fit_job *job) {
  stage_result starts[FIT_STARTS_MAX];
  memset(starts, 0, sizeof starts);
  ab_progressf(job->o->progress, job->o->progress_user, "stage 1: %d starts on t <= %.1f s",
               job->n_starts, job->horizon);
  int spread[AB_FIT_MAX_PARAMS];
  for (int j = 0; j < job->np; j++) {
    spread[j] = 1;
    for (int k = 0; k < job->o->n_no_spread; k++) spread[j] &= strcmp(job->o->params[j], job->o->no_spread[k]) != 0;
  }
#pragma omp parallel for num_threads(job->n_threads) schedule(dynamic, 1)
  for (int s = 0; s < job->n_starts; s++) {
    for (int j = 0; j < job->np; j++)
      starts[s].x[j] = fmin(fmax(start_value(spread[j] ? s : 0, j, job->key[j], job->start[j] / job->scale[j]),
                                 job->lower[j]), job->upper[j]);
    solve_stage(job, &job->evals[omp_get_thread_num()], job->horizon, &starts[s]);
  }
  for (int s = 0; s < job->n_starts; s++) job->f->summary.iterations += starts[s].outcome.iterations;
  choose_beam(job, starts);
  if (job->n_beam == 0) return fail_stage(job, &starts[0], job->horizon);
  double abandon = job->o->abandon_cost;
  if (abandon > 0 && job->beam[0].outcome.cost_final > abandon)
    return ab_fail(job->ctx, AB_ERR_FIT, "abandoned: cost %.4g on t <= %.1f s, worse than %.4g",
                   job->beam[0].outcome.cost_final, job->horizon, abandon);
  check_stage(job, job->horizon, &job->beam[0]); /* the beam's best: the others are worse */
  if (job->beam[0].status != 0) return fail_stage(job, &job->beam[0], job->horizon);
  job->f->summary.n_stages = 1;
  return AB_OK;
}

/* One stage of the continuation. A window's optimum can extrapolate into a
 * run the solver cannot finish on the longer window: a correction term
 * grown large where the window does not see it (on a drag law outside the
 * library, rotor_speed's fit from zero stopped on "more than
 * solver.max_steps" at t = 12.4 s, on both models it was tried on). The
 * stage then starts again from points back toward the fit's start, which
 * ran: half, a quarter, none of the way. */
static void continue_stage(fit_job *job, fit_eval *e, double horizon, stage_result *res) {
  static const double toward[] = {0.5, 0.25, 0.0};
  double from[AB_FIT_MAX_PARAMS];
  memcpy(from, res->x, sizeof from);
  solve_stage(job, e, horizon, res);
  /* only a start that does not run: a solve that failed later has cost its iterations */
  for (int i = 0; res->status == -1 && res->outcome.iterations <= 0 && i < (int)(sizeof toward / sizeof toward[0]);
       i++) {
    for (int j = 0; j < job->np; j++) {
      double x0 = start_scaled(job, j);
      res->x[j] = x0 + toward[i] * (from[j] - x0);
    }
    solve_stage(job, e, horizon, res);
  }
}

/* Stage 3: each beam member on growing windows to the whole recording. */
static int job_continue(fit_job *job) {
  int n_beam = job->n_beam, threads = job->n_threads < n_beam ? job->n_threads : n_beam;
  int its[FIT_BEAM_MAX] = {0}, stages = 1;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1) reduction(max : stages)
  for (int k = 0; k < n_beam; k++) {
    fit_eval *e = &job->evals[omp_get_thread_num()];
    double h = job->horizon;
    int count = 1;
    while (job->beam[k].status == 0 && h < job->t_end - 1e-9) {
      h = fmin(h * job->o->horizon_growth, job->t_end);
      if (job->t_end - h < 1.0) h = job->t_end; /* no sliver of a last stage */
      continue_stage(job, e, h, &job->beam[k]);
      check_stage(job, h, &job->beam[k]); /* the last too: a loser needs no covariance */
      its[k] += job->beam[k].outcome.iterations;
      count++;
    }
    stages = count > stages ? count : stages;
  }
  int chosen = -1;
  for (int k = 0; k < n_beam; k++) {
    job->f->summary.iterations += its[k];
    if (job->beam[k].status == 0 && (chosen < 0 || job->beam[k].outcome.cost_final < job->beam[chosen].outcome.cost_final))
      chosen = k;
  }
  if (chosen < 0) return fail_stage(job, &job->beam[0], job->t_end);
  job->best = job->beam[chosen];
  job->f->summary.n_stages = stages;
  job->f->summary.cost_final = job->best.outcome.cost_final;
  job->f->summary.converged = job->best.outcome.converged;
  ab_progressf(job->o->progress, job->o->progress_user, "best of %d continued starts: cost %.4g",
               n_beam, job->best.outcome.cost_final);
  return AB_OK;
}

static double cost_at(fit_eval *e, const double *x, double *r) {
  if (fit_eval_residuals(e, x, r, NULL) != 0) return NAN;
  double cost = 0;
  for (size_t i = 0; i < fit_eval_n_residuals(e); i++) cost += 0.5 * r[i] * r[i];
  return cost;
}

/* Stage 3b: the start against the continuation's end, on the whole
 * recording. The windows can lead away from a start that was already near
 * the whole recording's optimum: where a short window hardly sees a
 * parameter (the unbalance and the ball mass of the two-ball spindle with
 * a race eccentricity, started at that fit's own optimum: 1/2 chi^2 669),
 * its first windows moved it off and the continuation ended in another
 * valley (1459). So a start that costs less on the whole recording than
 * where the continuation ended is fitted on the whole recording from
 * there too (one stage, Levenberg-Marquardt only goes down), and the
 * better of the two kept. It costs one run when the continuation won. */
static int job_against_start(fit_job *job) {
  fit_eval *e = &job->evals[0];
  if (fit_eval_set_horizon(e, job->t_end) != AB_OK) return ab_fail(job->ctx, AB_ERR_FIT, "%s", ab_ctx_errmsg(e->ctx));
  double *r = malloc(fit_eval_n_residuals(e) * sizeof *r);
  if (!r) return ab_fail(job->ctx, AB_ERR_NOMEM, "out of memory: residuals");
  stage_result from_start;
  memset(&from_start, 0, sizeof from_start);
  for (int j = 0; j < job->np; j++) from_start.x[j] = start_scaled(job, j);
  job->f->summary.cost_initial = cost_at(e, from_start.x, r);
  free(r);
  if (job->f->summary.cost_initial < job->best.outcome.cost_final) {
    ab_progressf(job->o->progress, job->o->progress_user, "the start costs less (%.4g): fitted from it on the whole recording",
                 job->f->summary.cost_initial);
    solve_stage(job, e, job->t_end, &from_start);
    job->f->summary.iterations += from_start.outcome.iterations;
    if (from_start.status == 0 && from_start.outcome.cost_final < job->best.outcome.cost_final) {
      job->best = from_start;
      job->f->summary.cost_final = from_start.outcome.cost_final;
      job->f->summary.converged = from_start.outcome.converged;
    }
  }
  if (!job->best.outcome.covariance_ok)
    return ab_fail(job->ctx, AB_ERR_FIT, "fit converged but its covariance is singular: "
                   "the parameters are not identifiable from this recording");
  return AB_OK;
}

static int near_bound(double x, double b) { return fabs(x - b) <= 1e-3 * fmax(fabs(b), 1e-3); }

/* Stage 4: least squares plus the drive's share; bounds reached. */
static int job_covariance(fit_job *job) {
  int np = job->np;
  ab_fit *f = job->f;
  double cov[AB_FIT_MAX_PARAMS * AB_FIT_MAX_PARAMS], cov_drive[AB_FIT_MAX_PARAMS * AB_FIT_MAX_PARAMS],
      cov_geom[AB_FIT_MAX_PARAMS * AB_FIT_MAX_PARAMS];
  memcpy(cov, job->best.outcome.covariance, (size_t)(np * np) * sizeof *cov);
  ab_progressf(job->o->progress, job->o->progress_user, "drive bootstrap: %d replicates",
               job->o->drive_bootstrap);
  fit_drive_setup setup = {.n_params = np, .names = (const char *const *)f->name, .scale = job->scale,
                           .x = job->best.x, .cov_x = cov, .start_psi = job->start_psi,
                           .n_boot = job->o->drive_bootstrap, .n_threads = job->n_threads,
                           .t_end_s = job->t_end};
  int status = fit_drive_covariance(job->ctx, f->fitted, &job->data, &job->evals[0], &setup, cov_drive,
                                    job->drive_var, &f->drive_rep, &f->n_drive_rep, &f->summary.n_drive_flipped);
  if (status == AB_OK)
    status = fit_geometry_covariance(job->ctx, f->fitted, &job->data, &setup, job->o->geometry_tolerance, cov_geom,
                                     &f->summary.geometry_tolerance, &f->geom_dev, &f->n_geom,
                                     &f->summary.n_geometry_flipped);
  if (status != AB_OK) return status;
  for (int k = 0; k < np * np; k++) cov[k] += cov_drive[k] + cov_geom[k];
  for (int j = 0; j < np; j++) {
    double x = job->best.x[j];
    f->value[j] = x * job->scale[j];
    f->at_bound[j] = near_bound(x, job->lower[j]) || near_bound(x, job->upper[j]);
    f->stderr_[j] = f->at_bound[j] ? NAN : sqrt(cov[j * np + j]) * job->scale[j];
    f->stderr_ls[j] = f->at_bound[j] ? NAN : sqrt(job->best.outcome.covariance[j * np + j]) * job->scale[j];
    f->stderr_geom[j] = f->at_bound[j] ? NAN : sqrt(cov_geom[j * np + j]) * job->scale[j];
    if (job->best.outcome.unresolved[j] && !f->at_bound[j]) f->stderr_[j] = f->stderr_ls[j] = INFINITY;
  }
  for (int i = 0; i < np; i++)
    for (int j = 0; j < np; j++) {
      double den = sqrt(cov[i * np + i] * cov[j * np + j]);
      int known = isfinite(f->stderr_[i]) && isfinite(f->stderr_[j]);
      f->corr[i * AB_FIT_MAX_PARAMS + j] = den > 0 && known ? cov[i * np + j] / den : NAN;
    }
  return AB_OK;
}

/* Stage 5: the fitted run, its series. */
static int job_finish(fit_job *job) {
  fit_eval *e = &job->evals[0];
  ab_fit *f = job->f;
  if (fit_eval_set_horizon(e, job->t_data_end) != AB_OK) return ab_fail(job->ctx, AB_ERR_FIT, "%s", ab_ctx_errmsg(e->ctx));
  double *r = malloc(fit_eval_n_residuals(e) * sizeof *r);
  if (!r) return ab_fail(job->ctx, AB_ERR_NOMEM, "out of memory: residuals");
  fit_eval_forget(e); /* the series below read the sim: it must hold this run */
  int bad = isnan(cost_at(e, job->best.x, r));
  free(r);
  if (bad) return ab_fail(job->ctx, AB_ERR_FIT, "the fitted parameters do not simulate: %s", ab_ctx_errmsg(e->ctx));
  /* an angle is reported within a turn of 0 (a lobe phase fitted from a
   * grid point three turns away ended at 13.06 rad, that is 0.494) */
  for (int j = 0; j < job->np; j++)
    if (is_periodic(job->key[j])) f->value[j] = remainder(f->value[j], 2 * M_PI);
  for (int j = 0; j < job->np; j++) ab_design_set_number(job->ctx, f->fitted, f->name[j], f->value[j]);
  return fit_fill_series(job->ctx, f, &job->data, e, job->drive_var);
}

static void job_free(fit_job *job) {
  for (int k = 0; job->evals && k < job->n_threads; k++) {
    job->f->summary.n_simulations += job->evals[k].n_sims;
    job->f->summary.cvodes_time_s += job->evals[k].cvodes_time_s;
    fit_eval_free(&job->evals[k]);
  }
  free(job->evals);
  free(job->drive_var);
  fit_data_free(&job->data);
}

int ab_fit_run_prepared(ab_ctx *ctx, const ab_design *d, const ab_measurement *m, const ab_fit_options *o,
                        ab_fit **out) {
  double t0_s = ab_clock_s();
  *out = NULL;
  if (!ctx || !d || !m || !o) return ab_fail(ctx, AB_ERR_ARG, "ab_fit_run: NULL argument");
  fit_job job = {.ctx = ctx, .o = o, .m = m, .f = calloc(1, sizeof(ab_fit))};
  if (!job.f) return ab_fail(ctx, AB_ERR_NOMEM, "out of memory: fit");
  int status = job_check(&job, d);
  if (status == AB_OK) status = job_prepare(&job);
  if (status == AB_OK) status = job_first_stage(&job);
  if (status == AB_OK) status = job_continue(&job);
  if (status == AB_OK) status = job_against_start(&job);
  if (status == AB_OK) status = job_covariance(&job);
  if (status == AB_OK) status = job_finish(&job);
  job_free(&job);
  job.f->summary.wall_time_s = ab_clock_s() - t0_s;
  if (status != AB_OK) {
    ab_fit_destroy(job.f);
    return status;
  }
  *out = job.f;
  return AB_OK;
}

int ab_fit_run(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, const ab_fit_options *o, ab_fit **out) {
  *out = NULL;
  if (!o) return ab_fail(ctx, AB_ERR_ARG, "ab_fit_run: NULL options");
  int status = ab_fit_options_check(ctx, o);
  ab_measurement *m = NULL;
  if (status == AB_OK) status = ab_measurement_prepare(ctx, rec, o->knot_dt_s, o->drive_bootstrap, &m);
  if (status == AB_OK) status = ab_fit_run_prepared(ctx, d, m, o, out);
  ab_measurement_destroy(m);
  return status;
}

