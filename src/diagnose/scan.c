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
 * floor. So the best point of another value on such an axis is offered
 * too (runner_up), and the candidate is fitted from both.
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
    fixed[a] = 1;
    for (int j = 0; j < 3 && e->params[j]; j++) fixed[a] &= strcmp(e->params[j], e->scan[a].key) != 0;
    any |= fixed[a];
  }
  return any;
}

static void set_point(ab_ctx *ctx, ab_design *d, int axes, const char *const *keys, const double *x) {
  for (int a = 0; a < axes; a++) {
    char text[32];
    snprintf(text, sizeof text, "%.17g", x[a]);
    ab_design_set(ctx, d, keys[a], text);
  }
}

/* The best point that differs from point `best` on a fixed axis. */
static size_t runner_up_of(const double *grid, const double *cost, size_t points, int axes, const int *fixed,
                           size_t best) {
  size_t at = points;
  for (size_t k = 0; k < points; k++) {
    int differs = 0;
    for (int a = 0; a < axes; a++) differs |= fixed[a] && grid[k * (size_t)axes + a] != grid[best * (size_t)axes + a];
    if (differs && isfinite(cost[k]) && (at == points || cost[k] < cost[at])) at = k;
  }
  return at;
}

/* The grid, mixed radix with axis 0 fastest. */
static void fill_grid(const dx_effect *e, int axes, size_t points, double *grid) {
  for (size_t k = 0; k < points; k++)
    for (size_t a = 0, rest = k; a < (size_t)axes; rest /= (size_t)e->scan[a].n, a++)
      grid[k * (size_t)axes + a] = e->scan[a].value[rest % (size_t)e->scan[a].n];
}

double dx_scan(const dx_env *env, const dx_effect *e, ab_ctx *ctx, ab_design *d, ab_design **runner_up) {
  int axes = n_axes(e), fixed[3];
  if (runner_up) *runner_up = NULL;
  if (axes == 0) return NAN;
  size_t points = 1;
  for (int a = 0; a < axes; a++) {
    if (e->scan[a].n <= 0) return NAN; /* an empty axis: nothing to scan */
    points *= (size_t)e->scan[a].n;
  }
  double *grid = malloc(points * (size_t)axes * sizeof *grid), *cost = malloc(points * sizeof *cost);
  const char *keys[3];
  for (int a = 0; a < axes; a++) keys[a] = e->scan[a].key;
  double best = NAN;
  size_t at = 0;
  if (grid && cost) {
    fill_grid(e, axes, points, grid);
    double horizon = e->scan_horizon_s > 0 ? e->scan_horizon_s : INFINITY;
    if (ab_fit_cost_points(ctx, d, env->m, horizon, axes, keys, points, grid, cost) == AB_OK)
      for (size_t k = 0; k < points; k++)
        if (isfinite(cost[k]) && !(cost[k] >= best)) best = cost[k], at = k;
  }
  if (isfinite(best)) {
    set_point(ctx, d, axes, keys, grid + at * (size_t)axes);
    size_t second = runner_up && fixed_axes(e, axes, fixed) ? runner_up_of(grid, cost, points, axes, fixed, at) : points;
    if (second < points && cost[second] <= DX_RUNNER_UP_RATIO * best && ab_design_copy(ctx, d, runner_up) == AB_OK)
      set_point(ctx, *runner_up, axes, keys, grid + second * (size_t)axes);
  }
  ab_ctx_clear(ctx);
  free(grid), free(cost);
  return best;
}
