/* search.c -- grid batch, epsilon-constraint sweep with NLopt (DIRECT-L for
 * a starting point, COBYLA to refine), archive and front (see search.h).
 *
 * Search variables are x in [0, 1]^2: x0 maps linearly to density, x1 to
 * log10(viscosity) between the design's search.* bounds. Objective and
 * constraints are scaled by the problem's reference point, so both are of
 * order one: J1 / ref_peak_m and (J2 - epsilon) / ref_delay_s.
 */
#include "search.h"

#include <math.h>
#include <nlopt.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "core/ctx.h"
#include "core/progress.h"
#include "front.h"

#define FAILED_OBJECTIVE 10.0 /* COBYLA needs a number; J1 / ref is about 1 at worst */
#define UNCONSTRAINED_FRACTION 0.999 /* J2 <= this * hold_s: synchronised at all */

void dsg_search_options_default(dsg_search_options *o) {
  memset(o, 0, sizeof *o);
  o->budget = DSG_DEFAULT_BUDGET;
}

void dsg_plan_for_budget(int budget, dsg_plan *plan) {
  if (budget < DSG_MIN_BUDGET) budget = DSG_MIN_BUDGET;
  int grid = budget / 5;
  plan->n_rho = (int)lround(sqrt(grid / 2.0));
  if (plan->n_rho < 3) plan->n_rho = 3;
  plan->n_nu = grid / plan->n_rho;
  if (plan->n_nu < 4) plan->n_nu = 4;
  plan->n_eps = budget / 125;
  if (plan->n_eps < 3) plan->n_eps = 3;
  if (plan->n_eps > 16) plan->n_eps = 16;
  int per = (budget - plan->n_rho * plan->n_nu) / plan->n_eps;
  if (per < 10) per = 10;
  plan->global_evals = per * 3 / 5;
  plan->local_evals = per - plan->global_evals;
}

/* ---- search variables ------------------------------------------------- */

static void to_fluid(const dsg_problem *pb, const double *x, double *rho, double *nu) {
  double x0 = fmin(fmax(x[0], 0), 1), x1 = fmin(fmax(x[1], 0), 1);
  *rho = pb->rho_min + x0 * (pb->rho_max - pb->rho_min);
  double l0 = log10(pb->nu_min), l1 = log10(pb->nu_max);
  *nu = pow(10, l0 + x1 * (l1 - l0));
  if (x1 == 0) *nu = pb->nu_min; /* exact bounds, not pow's rounding */
  if (x1 == 1) *nu = pb->nu_max;
}

static void to_x(const dsg_problem *pb, double rho, double nu, double *x) {
  double dr = pb->rho_max - pb->rho_min, l0 = log10(pb->nu_min), l1 = log10(pb->nu_max);
  x[0] = dr > 0 ? (rho - pb->rho_min) / dr : 0.5;
  x[1] = l1 > l0 ? (log10(nu) - l0) / (l1 - l0) : 0.5;
}

/* ---- evaluators and batches ------------------------------------------- */

static int threads_of(int n) { return n > 0 ? n : omp_get_max_threads(); }

static void free_evaluators(dsg_evaluator *evs, int n) {
  for (int i = 0; evs && i < n; i++) dsg_evaluator_free(&evs[i]);
  free(evs);
}

static int make_evaluators(ab_ctx *ctx, const dsg_problem *pb, int n, dsg_evaluator **out) {
  dsg_evaluator *evs = calloc((size_t)n, sizeof *evs);
  if (!evs) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design: evaluators");
  for (int i = 0; i < n; i++) {
    int status = dsg_evaluator_init(ctx, &evs[i], pb);
    if (status != AB_OK) {
      free_evaluators(evs, i);
      return status;
    }
  }
  *out = evs;
  return AB_OK;
}

/* over_range: judge each fluid as the search does (worst case over the
 * temperature range), else one run at exactly (rho, nu). */
static void batch(dsg_evaluator *evs, int n_threads, int over_range, size_t n, const double *rho,
                  const double *nu, dsg_point *pts) {
  long count = (long)n;
#pragma omp parallel for num_threads(n_threads) schedule(dynamic, 1)
  for (long i = 0; i < count; i++) {
    dsg_evaluator *ev = &evs[omp_get_thread_num()];
    if (over_range) dsg_evaluate_over_range(ev, rho[i], nu[i], &pts[i], NULL);
    else dsg_evaluate(ev, rho[i], nu[i], &pts[i]);
  }
}

static int batch_with_new(ab_ctx *ctx, const dsg_problem *pb, int n_threads, int over_range,
                          size_t n, const double *rho, const double *nu, dsg_point *pts) {
  n_threads = threads_of(n_threads);
  dsg_evaluator *evs = NULL;
  int status = make_evaluators(ctx, pb, n_threads, &evs);
  if (status != AB_OK) return status;
  batch(evs, n_threads, over_range, n, rho, nu, pts);
  free_evaluators(evs, n_threads);
  return AB_OK;
}

int dsg_evaluate_batch(ab_ctx *ctx, const dsg_problem *pb, int n_threads, size_t n,
                       const double *rho, const double *nu, dsg_point *pts) {
  return batch_with_new(ctx, pb, n_threads, 0, n, rho, nu, pts);
}

int dsg_evaluate_search_batch(ab_ctx *ctx, const dsg_problem *pb, int n_threads, size_t n,
                              const double *rho, const double *nu, dsg_point *pts) {
  return batch_with_new(ctx, pb, n_threads, 1, n, rho, nu, pts);
}

/* ---- one epsilon problem ---------------------------------------------- */

typedef struct task {
  const dsg_problem *pb;
  dsg_evaluator *ev;     /* the running thread's */
  double eps;            /* J2 bound used in the constraint, s */
  int direct;            /* the global stage is running: failed points are NaN */
  dsg_point *pts;        /* this problem's evaluations, in order */
  size_t n, cap;
  int nomem;
  double last_x[2];      /* objective and constraints share one evaluation */
  int has_last;
  int global_result, local_result;
  char err[512];
} task;

static const dsg_point *eval_at(task *t, const double *x) {
  if (t->has_last && x[0] == t->last_x[0] && x[1] == t->last_x[1]) return &t->pts[t->n - 1];
  if (t->n == t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 64;
    dsg_point *p = realloc(t->pts, cap * sizeof *p);
    if (!p) {
      t->nomem = 1;
      return NULL;
    }
    t->pts = p, t->cap = cap;
  }
  double rho, nu;
  to_fluid(t->pb, x, &rho, &nu);
  dsg_evaluate_over_range(t->ev, rho, nu, &t->pts[t->n++], NULL);
  t->last_x[0] = x[0], t->last_x[1] = x[1], t->has_last = 1;
  return &t->pts[t->n - 1];
}

static int failed(const dsg_point *p) { return !p || (p->infeasible & DSG_FAILED); }

static double objective(unsigned n, const double *x, double *grad, void *data) {
  (void)n, (void)grad;
  task *t = data;
  const dsg_point *p = eval_at(t, x);
  if (failed(p)) return t->direct ? NAN : FAILED_OBJECTIVE;
  return p->peak_amplitude_m / t->pb->ref_peak_m;
}

static double c_delay(unsigned n, const double *x, double *grad, void *data) {
  (void)n, (void)grad;
  task *t = data;
  const dsg_point *p = eval_at(t, x);
  return failed(p) ? 1 : (p->sync_delay_s - t->eps) / t->pb->ref_delay_s;
}

static double c_residual(unsigned n, const double *x, double *grad, void *data) {
  (void)n, (void)grad;
  task *t = data;
  const dsg_point *p = eval_at(t, x);
  double bound = t->pb->max_residual_m, scale = bound > 0 ? bound : t->pb->ref_peak_m;
  return failed(p) ? 1 : (p->residual_amplitude_m - bound) / scale;
}

static double c_positioning(unsigned n, const double *x, double *grad, void *data) {
  (void)n, (void)grad;
  task *t = data;
  const dsg_point *p = eval_at(t, x);
  double bound = t->pb->max_pos_err_rad, scale = bound > 0 ? bound : 1;
  return failed(p) ? 1 : (fabs(p->positioning_error_rad) - bound) / scale;
}

/* Does p satisfy this problem's constraints? */
static int admissible(const task *t, const dsg_point *p) {
  return dsg_feasible(p) && p->sync_delay_s <= t->eps;
}

/* Best admissible point of pts[0..n) (lowest J1; lowest index on ties), or
 * -1; with none admissible and fallback set, the feasible-or-not point of
 * least J2 (to start COBYLA from the least violating place). */
static long best_of(const task *t, const dsg_point *pts, size_t n, int fallback) {
  long best = -1;
  for (size_t i = 0; i < n; i++)
    if (admissible(t, &pts[i]) && (best < 0 || pts[i].peak_amplitude_m < pts[best].peak_amplitude_m))
      best = (long)i;
  if (best >= 0 || !fallback) return best;
  for (size_t i = 0; i < n; i++)
    if (!failed(&pts[i]) && (best < 0 || pts[i].sync_delay_s < pts[best].sync_delay_s)) best = (long)i;
  return best;
}

static nlopt_opt make_opt(task *t, nlopt_algorithm alg, int maxeval) {
  nlopt_opt opt = nlopt_create(alg, 2);
  if (!opt) return NULL;
  const double lb[2] = {0, 0}, ub[2] = {1, 1};
  int ok = nlopt_set_lower_bounds(opt, lb) > 0 && nlopt_set_upper_bounds(opt, ub) > 0 &&
           nlopt_set_min_objective(opt, objective, t) > 0 && nlopt_set_maxeval(opt, maxeval) > 0 &&
           nlopt_add_inequality_constraint(opt, c_delay, t, 0) > 0;
  if (ok && isfinite(t->pb->max_residual_m))
    ok = nlopt_add_inequality_constraint(opt, c_residual, t, 0) > 0;
  if (ok && isfinite(t->pb->max_pos_err_rad))
    ok = nlopt_add_inequality_constraint(opt, c_positioning, t, 0) > 0;
  if (!ok) {
    snprintf(t->err, sizeof t->err, "NLopt %s: cannot set up the problem: %s",
             nlopt_algorithm_name(alg), nlopt_get_errmsg(opt) ? nlopt_get_errmsg(opt) : "");
    nlopt_destroy(opt);
    return NULL;
  }
  return opt;
}

/* A result that leaves nothing usable (roundoff-limited and forced stops
 * still leave their evaluations in the archive). */
static int hard_failure(nlopt_result r) {
  return r == NLOPT_FAILURE || r == NLOPT_INVALID_ARGS || r == NLOPT_OUT_OF_MEMORY;
}

static void note_failure(task *t, nlopt_opt opt, nlopt_algorithm alg, nlopt_result r) {
  const char *msg = nlopt_get_errmsg(opt);
  snprintf(t->err, sizeof t->err, "NLopt %s (J2 <= %.4g s): %s%s%s", nlopt_algorithm_name(alg),
           t->eps, nlopt_result_to_string(r), msg ? ": " : "", msg ? msg : "");
}

/* Minimise J1 subject to J2 <= eps: DIRECT-L, then COBYLA from the best
 * admissible point seen (DIRECT-L's or the pool's: grid and seeds). */
static void run_task(task *t, const dsg_plan *plan, const dsg_point *pool, size_t n_pool) {
  double x[2] = {0.5, 0.5}, f;
  t->direct = 1;
  nlopt_opt opt = make_opt(t, NLOPT_GN_ORIG_DIRECT_L, plan->global_evals);
  if (!opt) return;
  nlopt_result r = nlopt_optimize(opt, x, &f);
  t->global_result = r;
  if (t->nomem) r = NLOPT_OUT_OF_MEMORY;
  if (hard_failure(r)) note_failure(t, opt, NLOPT_GN_ORIG_DIRECT_L, r);
  nlopt_destroy(opt);
  if (t->err[0]) return;

  long own = best_of(t, t->pts, t->n, 0), other = best_of(t, pool, n_pool, 0);
  const dsg_point *start = NULL;
  if (own >= 0 && (other < 0 || t->pts[own].peak_amplitude_m <= pool[other].peak_amplitude_m))
    start = &t->pts[own];
  else if (other >= 0)
    start = &pool[other];
  else if ((own = best_of(t, t->pts, t->n, 1)) >= 0)
    start = &t->pts[own];
  if (start) to_x(t->pb, start->density_kg_m3, start->viscosity_mm2_s, x);

  t->direct = 0;
  t->has_last = 0; /* COBYLA starts afresh; its first call re-evaluates the start */
  opt = make_opt(t, NLOPT_LN_COBYLA, plan->local_evals);
  if (!opt) return;
  double dx[2] = {0.5 / (plan->n_rho - 1), 0.5 / (plan->n_nu - 1)};
  nlopt_set_initial_step(opt, dx);
  nlopt_set_xtol_abs1(opt, 1e-4);
  r = nlopt_optimize(opt, x, &f);
  t->local_result = r;
  if (t->nomem) r = NLOPT_OUT_OF_MEMORY;
  if (hard_failure(r)) note_failure(t, opt, NLOPT_LN_COBYLA, r);
  nlopt_destroy(opt);
}

/* ---- the epsilon grid -------------------------------------------------- */

/* n_eps - 1 bounds spread over the J2 range where the pool's own front
 * lies (from its lowest J2 to the J2 of its lowest J1), or, when that
 * front is a single point, over all feasible J2 of the pool (looking for a
 * lower J1 at a longer delay); the last bound leaves J2 free. */
static int epsilon_grid(const dsg_problem *pb, const dsg_point *pool, size_t n, int n_eps,
                        double *eps) {
  size_t *idx = malloc((n ? n : 1) * sizeof *idx);
  if (!idx) return AB_ERR_NOMEM;
  size_t m = dsg_front_filter(pool, n, idx);
  if (m == (size_t)-1) {
    free(idx);
    return AB_ERR_NOMEM;
  }
  double top = UNCONSTRAINED_FRACTION * pb->hold_s;
  double lo = 0, hi = top;
  if (m > 0) {
    lo = pool[idx[0]].sync_delay_s;
    hi = pool[idx[m - 1]].sync_delay_s;
    double j2max = lo;
    for (size_t i = 0; i < n; i++)
      if (dsg_feasible(&pool[i]) && pool[i].sync_delay_s > j2max) j2max = pool[i].sync_delay_s;
    if (m == 1 || hi - lo <= 0.01 * (j2max - lo)) hi = j2max;
  }
  free(idx);
  int k = n_eps - 1;
  for (int i = 0; i < k; i++) eps[i] = k > 1 ? lo + (hi - lo) * i / (k - 1) : lo;
  eps[k] = top;
  return AB_OK;
}

/* ---- the whole search -------------------------------------------------- */

/* Seeds inside the bounds, then the grid: the pool every epsilon problem
 * may start from. Fills rho, nu (room for n_seeds + grid). */
static size_t pool_fluids(const dsg_problem *pb, const dsg_search_options *o, const dsg_plan *plan,
                          double *rho, double *nu, size_t *n_seeds) {
  size_t n = 0;
  for (size_t i = 0; i < o->n_seeds; i++) {
    double r = o->seed_rho[i], v = o->seed_nu[i];
    if (r >= pb->rho_min && r <= pb->rho_max && v >= pb->nu_min && v <= pb->nu_max)
      rho[n] = r, nu[n] = v, n++;
  }
  *n_seeds = n;
  for (int a = 0; a < plan->n_rho; a++)
    for (int b = 0; b < plan->n_nu; b++) {
      double x[2] = {plan->n_rho > 1 ? (double)a / (plan->n_rho - 1) : 0.5,
                     plan->n_nu > 1 ? (double)b / (plan->n_nu - 1) : 0.5};
      to_fluid(pb, x, &rho[n], &nu[n]);
      n++;
    }
  return n;
}

static int assemble(ab_ctx *ctx, dsg_search *s, const dsg_point *pool, size_t n_pool, task *tasks) {
  size_t total = n_pool;
  for (int k = 0; k < s->plan.n_eps; k++) total += tasks[k].n;
  s->archive = malloc(total * sizeof *s->archive);
  s->front = malloc(total * sizeof *s->front);
  if (!s->archive || !s->front) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design: archive");
  memcpy(s->archive, pool, n_pool * sizeof *pool);
  size_t n = n_pool;
  for (int k = 0; k < s->plan.n_eps; k++) {
    if (tasks[k].n) memcpy(s->archive + n, tasks[k].pts, tasks[k].n * sizeof *pool);
    s->eps[k].evaluations = (long)tasks[k].n;
    s->eps[k].global_result = tasks[k].global_result;
    s->eps[k].local_result = tasks[k].local_result;
    long own = best_of(&tasks[k], tasks[k].pts, tasks[k].n, 0);
    long other = best_of(&tasks[k], pool, n_pool, 0);
    if (own >= 0 && (other < 0 || tasks[k].pts[own].peak_amplitude_m < pool[other].peak_amplitude_m))
      s->eps[k].best = (long)n + own;
    else
      s->eps[k].best = other;
    n += tasks[k].n;
  }
  s->n_archive = n;
  s->evaluations = (long)n;
  s->simulations = s->evaluations * s->n_temps;
  for (size_t i = 0; i < n; i++)
    if (s->archive[i].infeasible & DSG_FAILED) s->failed++;
  s->n_front = dsg_front_filter(s->archive, n, s->front);
  if (s->n_front == (size_t)-1) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design: front");
  s->knee = dsg_knee(s->archive, s->front, s->n_front, &s->knee_distance, &s->knee_rule);
  s->hypervolume_m_s = dsg_hypervolume(s->archive, s->front, s->n_front, s->ref_peak_m, s->ref_delay_s);
  if (s->hypervolume_m_s < 0) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design: hypervolume");
  s->hypervolume_normalised = s->hypervolume_m_s / (s->ref_peak_m * s->ref_delay_s);
  return AB_OK;
}

int dsg_search_run(ab_ctx *ctx, const dsg_problem *pb, const dsg_search_options *opts,
                   dsg_search *s) {
  memset(s, 0, sizeof *s);
  if (!pb || !pb->base) return ab_fail(ctx, AB_ERR_ARG, "fluid design: no problem");
  dsg_search_options def;
  if (!opts) dsg_search_options_default(&def), opts = &def;
  double t0 = ab_clock_s();
  s->accel_rad_s2 = pb->accel_rad_s2;
  s->ref_peak_m = pb->ref_peak_m, s->ref_delay_s = pb->ref_delay_s;
  s->knee = -1;
  s->n_temps = pb->n_temps > 0 ? pb->n_temps : 1;
  dsg_plan_for_budget(opts->budget > 0 ? opts->budget : DSG_DEFAULT_BUDGET, &s->plan);
  const dsg_plan *plan = &s->plan;
  int n_threads = threads_of(opts->n_threads);

  size_t cap = opts->n_seeds + (size_t)plan->n_rho * (size_t)plan->n_nu;
  double *rho = malloc(cap * sizeof *rho), *nu = malloc(cap * sizeof *nu), *eps = NULL;
  dsg_point *pool = malloc(cap * sizeof *pool);
  task *tasks = calloc((size_t)plan->n_eps, sizeof *tasks);
  s->eps = calloc((size_t)plan->n_eps, sizeof *s->eps);
  dsg_evaluator *evs = NULL;
  int status = rho && nu && pool && tasks && s->eps ? AB_OK
                                                    : ab_fail(ctx, AB_ERR_NOMEM, "fluid design: search");
  if (status == AB_OK) status = make_evaluators(ctx, pb, n_threads, &evs);
  size_t n_pool = 0;
  if (status == AB_OK) {
    n_pool = pool_fluids(pb, opts, plan, rho, nu, &s->n_seeds);
    s->n_grid = n_pool - s->n_seeds;
    ab_progressf(opts->progress, opts->progress_user, "a = %g rad/s^2: grid of %zu fluids",
                 pb->accel_rad_s2, n_pool);
    batch(evs, n_threads, 1, n_pool, rho, nu, pool);
    eps = malloc((size_t)plan->n_eps * sizeof *eps);
    if (!eps) status = ab_fail(ctx, AB_ERR_NOMEM, "fluid design: search");
    else if (epsilon_grid(pb, pool, n_pool, plan->n_eps, eps) != AB_OK)
      status = ab_fail(ctx, AB_ERR_NOMEM, "fluid design: search");
  }
  if (status == AB_OK) {
    int done = 0;
    for (int k = 0; k < plan->n_eps; k++) {
      tasks[k].pb = pb;
      tasks[k].eps = eps[k];
      s->eps[k].eps_s = k == plan->n_eps - 1 ? INFINITY : eps[k];
    }
#pragma omp parallel for num_threads(n_threads) schedule(dynamic, 1)
    for (int k = 0; k < plan->n_eps; k++) {
      tasks[k].ev = &evs[omp_get_thread_num()];
      run_task(&tasks[k], plan, pool, n_pool);
      tasks[k].ev = NULL;
#pragma omp critical(dsg_progress)
      ab_progressf(opts->progress, opts->progress_user,
                   "a = %g rad/s^2: epsilon-constraint problems %d/%d", pb->accel_rad_s2, ++done,
                   plan->n_eps);
    }
    /* report the first failure in epsilon order, whatever thread saw it */
    for (int k = 0; k < plan->n_eps && status == AB_OK; k++) {
      if (tasks[k].nomem) status = ab_fail(ctx, AB_ERR_NOMEM, "fluid design: evaluations");
      else if (tasks[k].err[0]) status = ab_fail(ctx, AB_ERR_SEARCH, "%s", tasks[k].err);
    }
  }
  if (status == AB_OK) status = assemble(ctx, s, pool, n_pool, tasks);
  for (int k = 0; tasks && k < plan->n_eps; k++) free(tasks[k].pts);
  free(tasks), free(eps), free(pool), free(rho), free(nu);
  free_evaluators(evs, n_threads);
  s->wall_time_s = ab_clock_s() - t0;
  if (status != AB_OK) dsg_search_free(s);
  return status;
}

void dsg_search_free(dsg_search *s) {
  if (!s) return;
  free(s->archive), free(s->front), free(s->eps);
  s->archive = NULL, s->front = NULL, s->eps = NULL;
  s->n_archive = s->n_front = 0;
}
