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
 * (candidate.c): it must never end worse than its own scan.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/design.h"
#include "diagnose.h"

static int n_axes(const dx_effect *e) {
  int n = 0;
  while (n < 3 && e->scan[n].key) n++;
  return n;
}

double dx_scan(const dx_env *env, const dx_effect *e, ab_ctx *ctx, ab_design *d) {
  int axes = n_axes(e);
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
    for (size_t k = 0; k < points; k++) /* mixed radix: axis 0 fastest */
      for (size_t a = 0, rest = k; a < (size_t)axes; rest /= (size_t)e->scan[a].n, a++)
        grid[k * (size_t)axes + a] = e->scan[a].value[rest % (size_t)e->scan[a].n];
    double horizon = e->scan_horizon_s > 0 ? e->scan_horizon_s : INFINITY;
    if (ab_fit_cost_points(ctx, d, env->m, horizon, axes, keys, points, grid, cost) == AB_OK)
      for (size_t k = 0; k < points; k++)
        if (isfinite(cost[k]) && !(cost[k] >= best)) best = cost[k], at = k;
  }
  for (int a = 0; a < axes && isfinite(best); a++) {
    char text[32];
    snprintf(text, sizeof text, "%.17g", grid[at * (size_t)axes + a]);
    ab_design_set(ctx, d, keys[a], text);
  }
  ab_ctx_clear(ctx);
  free(grid), free(cost);
  return best;
}
