/* scan.c -- a candidate's global scan before its local fit.
 *
 * An angle (eccentricity direction, lobe phase), an integer (lobe order)
 * or a parameter whose cost has several valleys (break-away friction, a
 * virtual-mass coefficient from 0) cannot be trusted to a local fit from
 * one generic start: the fit would stop in whichever valley it starts in.
 * So the effect's table entry lists values per parameter, and every
 * combination is simulated once (one run each, no sensitivities) with the
 * model's other parameters at their current fit; the local fit then
 * starts from the best. The fit is checked against this point afterwards
 * (candidate.c): it must never end worse than its own scan. An axis the
 * fit does not move (the lobe order) is where a coarse grid misleads
 * most: at 20 um of n = 3 lobes, the grid's nearest phase (16 degrees off)
 * cost more than the best n = 4 point, and n = 4 fitted to 39 times the
 * floor. So on such an axis the best point of each value is ranked by
 * one Gauss-Newton step (rank_by_step): the fit starts from the grid's
 * best, and the other values follow in the step's order: the candidate is
 * fitted from them while its fits stop short of the floor.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/design.h"
#include "diagnose.h"

static int n_axes(const dx_effect *e) {
  int n = 0;
  while (n < 3 && e->scan[n].key) n++;
  return n;
}

/* Axes the local fit does not move (not among the effect's parameters):
 * a wrong value there cannot be repaired by the fit. */
static int fixed_axes(const dx_effect *e, int axes, int *fixed) {
  int any = 0;
  for (int a = 0; a < axes; a++) {
    fixed[a] = !dx_effect_has_param(e, e->scan[a].key);
    any |= fixed[a];
  }
  return any;
}

int dx_effect_fixed_axis(const dx_effect *e) {
  int fixed[3];
  return fixed_axes(e, n_axes(e), fixed);
}

static void set_point(ab_ctx *ctx, ab_design *d, int axes, const char *const *keys, const double *x) {
  for (int a = 0; a < axes; a++) {
    char text[32];
    snprintf(text, sizeof text, "%.17g", x[a]);
    ab_design_set(ctx, d, keys[a], text);
  }
}

static int same_fixed(const double *grid, int axes, const int *fixed, size_t j, size_t k) {
  int same = 1;
  for (int a = 0; a < axes; a++) same &= !fixed[a] || grid[j * (size_t)axes + a] == grid[k * (size_t)axes + a];
  return same;
}

/* Is point k the cheapest of the points that share its values on the
 * fixed axes (the first of equals)? */
static int best_of_its_values(const double *grid, const double *cost, size_t points, int axes, const int *fixed,
                              size_t k) {
  if (!isfinite(cost[k])) return 0;
  for (size_t j = 0; j < points; j++) {
    if (same_fixed(grid, axes, fixed, j, k) && isfinite(cost[j]) && (cost[j] < cost[k] || (cost[j] == cost[k] && j < k))) return 0;
  }
  return 1;
}

/* On fixed axes the grid's costs mislead: a lobe order's cost at the grid's
 * nearest amplitude and phase says little of what that order reaches. On
 * 30 um of 3 lobes the whole recording's costs of the best point of each
 * order lay within 5 % (order 6 first, 3 second and 5 third as the base
 * fit moved by 0.1 %), and the runner-up fitted from order 5 to 150 times
 * the floor. One Gauss-Newton step over the candidate's parameters from
 * each order's best point predicts what is left after the local fit far
 * better (order 3 then leaves 8.1e4 against 9.5e4 for 4 and 1.4e5 for 6,
 * and its fit reaches the floor). So the best point of each value within
 * DX_RUNNER_UP_RATIO of the best cost is ranked by that step: rank[0 ..
 * return - 1], best first. The step is a guide, not a verdict: on a
 * washer-like rig whose base fit had bent the unbalance 19 % low, 40 um of
 * three lobes ranked order 3 fourth (steps 8.4e3, 1.3e4, 2.1e4, 1.1e5 for
 * orders 5, 6, 4, 3); the caller fits down the list while the fits miss. */
static int rank_by_step(const dx_env *env, ab_ctx *ctx, ab_design *d, const dx_scan_params *sp, int axes,
                        const char *const *keys, const int *fixed, const double *grid, const double *cost,
                        size_t points, double best, size_t *rank, int max_rank) {
  double step_of[DX_MAX_ALTERNATIVES + 1];
  int n = 0;
  for (size_t k = 0; k < points; k++) {
    if (!(cost[k] <= DX_RUNNER_UP_RATIO * best) || !best_of_its_values(grid, cost, points, axes, fixed, k)) continue;
    set_point(ctx, d, axes, keys, grid + k * (size_t)axes);
    double now, step;
    if (ab_fit_linear_gain(ctx, d, env->m, sp->horizon_s, sp->n, sp->names, &now, &step) != AB_OK || !isfinite(step))
      continue;
    int at = n < max_rank ? n++ : max_rank; /* insertion into the sorted list, the worst falls off */
    while (at > 0 && step < step_of[at - 1]) {
      if (at < max_rank) rank[at] = rank[at - 1], step_of[at] = step_of[at - 1];
      at--;
    }
    if (at < max_rank) rank[at] = k, step_of[at] = step;
  }
  ab_ctx_clear(ctx);
  return n;
}

/* The grid, mixed radix with axis 0 fastest. */
static void fill_grid(const dx_effect *e, int axes, size_t points, double *grid) {
  for (size_t k = 0; k < points; k++)
    for (size_t a = 0, rest = k; a < (size_t)axes; rest /= (size_t)e->scan[a].n, a++)
      grid[k * (size_t)axes + a] = e->scan[a].value[rest % (size_t)e->scan[a].n];
}

double dx_scan(const dx_env *env, const dx_effect *e, ab_ctx *ctx, ab_design *d, const dx_scan_params *sp,
               ab_design **alt, int *n_alt) {
  int axes = n_axes(e), fixed[3];
  if (n_alt) *n_alt = 0;
  if (axes <= 0) return NAN;
  size_t points = 1;
  for (int a = 0; a < axes; a++) {
    int most = (int)(sizeof e->scan[a].value / sizeof e->scan[a].value[0]);
    if (e->scan[a].n <= 0 || e->scan[a].n > most) return NAN; /* an empty axis: nothing to scan */
    points *= (size_t)e->scan[a].n;
  }
  double *grid = malloc(points * (size_t)axes * sizeof *grid), *cost = malloc(points * sizeof *cost);
  const char *keys[3];
  for (int a = 0; a < axes; a++) keys[a] = e->scan[a].key;
  double best = NAN;
  size_t at = 0, rank[DX_MAX_ALTERNATIVES + 1];
  int n_rank = 0;
  double horizon = e->scan_horizon_s > 0 ? e->scan_horizon_s : INFINITY;
  if (grid && cost) {
    fill_grid(e, axes, points, grid);
    if (ab_fit_cost_points(ctx, d, env->m, horizon, axes, keys, points, grid, cost) == AB_OK)
      for (size_t k = 0; k < points; k++)
        if (isfinite(cost[k]) && !(cost[k] >= best)) best = cost[k], at = k;
  }
  if (isfinite(best) && alt && n_alt && sp && fixed_axes(e, axes, fixed)) {
    dx_scan_params at_horizon = *sp;
    at_horizon.horizon_s = horizon;
    n_rank = rank_by_step(env, ctx, d, &at_horizon, axes, keys, fixed, grid, cost, points, best, rank,
                          DX_MAX_ALTERNATIVES + 1);
  }
  if (isfinite(best)) {
    best = cost[at];
    set_point(ctx, d, axes, keys, grid + at * (size_t)axes);
    /* the grid's best stays first; the others in the step's order */
    for (int r = 0; r < n_rank && *n_alt < DX_MAX_ALTERNATIVES; r++) {
      if (same_fixed(grid, axes, fixed, rank[r], at) || ab_design_copy(ctx, d, &alt[*n_alt]) != AB_OK) continue;
      set_point(ctx, alt[*n_alt], axes, keys, grid + rank[r] * (size_t)axes);
      (*n_alt)++;
    }
  }
  ab_ctx_clear(ctx);
  free(grid), free(cost);
  return best;
}
