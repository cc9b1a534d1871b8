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

#include "core/design.h"
#include "diagnose.h"

static int n_axes(const dx_effect *e) {
  int n = 0;
  while (n < 3 && e->scan[n].key) n++;
  return n;
}

/* Set the axes to point `index` of the product (mixed radix). */
static int set_point(ab_ctx *ctx, ab_design *d, const dx_effect *e, int axes, long index, double *values) {
  for (int a = 0; a < axes; a++) {
    const dx_axis *ax = &e->scan[a];
    values[a] = ax->value[index % ax->n];
    index /= ax->n;
    char text[32];
    snprintf(text, sizeof text, "%.17g", values[a]);
    if (ab_design_set(ctx, d, ax->key, text) != AB_OK) return -1;
  }
  return 0;
}

double dx_scan(const dx_env *env, const dx_effect *e, ab_ctx *ctx, ab_design *d) {
  int axes = n_axes(e);
  if (axes == 0) return NAN;
  long points = 1;
  for (int a = 0; a < axes; a++) points *= e->scan[a].n;
  double horizon = e->scan_horizon_s > 0 ? e->scan_horizon_s : INFINITY;
  double best = INFINITY, values[3], best_values[3] = {NAN, NAN, NAN};
  for (long k = 0; k < points; k++) {
    double cost;
    if (set_point(ctx, d, e, axes, k, values) != 0) continue; /* outside a key's range */
    if (ab_fit_cost_prepared(ctx, d, env->m, horizon, &cost) == AB_OK && cost < best) {
      best = cost;
      for (int a = 0; a < axes; a++) best_values[a] = values[a];
    }
  }
  ab_ctx_clear(ctx);
  if (!isfinite(best)) return NAN;
  for (int a = 0; a < axes; a++) {
    char text[32];
    snprintf(text, sizeof text, "%.17g", best_values[a]);
    ab_design_set(ctx, d, e->scan[a].key, text);
  }
  return best;
}
