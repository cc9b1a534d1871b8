/* optimise.c -- fronts over several run-up accelerations, the catalogue at
 * each, and the knee explained in words (see optimise.h).
 */
#include "optimise.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "core/ctx.h"

void dsg_knee_explain(const dsg_search *s, char *buf, size_t n) {
  if (!buf || n == 0) return;
  if (s->knee < 0 || s->n_front == 0) {
    snprintf(buf, n, "No feasible fluid was found, so there is no front and no knee.");
    return;
  }
  const dsg_point *k = &s->archive[s->front[s->knee]];
  const dsg_point *lo = &s->archive[s->front[0]];              /* shortest delay */
  const dsg_point *hi = &s->archive[s->front[s->n_front - 1]]; /* lowest peak */
  if (s->n_front == 1) {
    snprintf(buf, n,
             "The only non-dominated fluid: no fluid found has a lower peak whirl amplitude "
             "(%.3g mm) or a shorter synchronisation delay (%.3g s), so at this acceleration "
             "there is no trade-off to make.",
             1e3 * k->peak_amplitude_m, k->sync_delay_s);
    return;
  }
  size_t len = 0;
  if (strncmp(s->knee_rule, "farthest", 8) == 0)
    len = (size_t)snprintf(buf, n,
                           "Farthest (%.2f, objectives scaled to the front's range) below the "
                           "straight line between the front's ends: the best compromise. ",
                           s->knee_distance);
  else
    len = (size_t)snprintf(buf, n,
                           "No front point lies below the straight line between the front's "
                           "ends (the front bends away from the ideal corner), so this is the "
                           "point nearest the ideal corner (lowest peak, shortest delay) with "
                           "both objectives scaled to the front's range. ");
  if (len >= n) return;
  if (k != lo)
    len += (size_t)snprintf(buf + len, n - len,
                            "Going to the shortest-delay end saves %.3g s of delay for %.3g mm "
                            "more peak whirl. ",
                            k->sync_delay_s - lo->sync_delay_s,
                            1e3 * (lo->peak_amplitude_m - k->peak_amplitude_m));
  if (len >= n) return;
  if (k != hi)
    snprintf(buf + len, n - len,
             "Going to the lowest-peak end saves %.3g mm of peak whirl for %.3g s more delay.",
             1e3 * (k->peak_amplitude_m - hi->peak_amplitude_m), hi->sync_delay_s - k->sync_delay_s);
}

/* Append to why when the knee sits on a search bound: the best fluid may
 * lie beyond it. */
static void explain_bound(const dsg_problem *pb, const dsg_point *k, char *why, size_t n) {
  const char *keys[4];
  int nb = dsg_at_bound(pb, k->density_kg_m3, k->viscosity_mm2_s, keys, 4);
  for (int i = 0; i < nb; i++) {
    size_t len = strlen(why);
    snprintf(why + len, n - len,
             "%sThe knee sits on the search bound %s: the best fluid may lie beyond it; widen "
             "that bound and search again.",
             len ? " " : "", keys[i]);
  }
}

/* The knee at every temperature of the problem's range, as the search
 * judged it: a fluid of its 25 degC viscosity following search.viscosity_vtc
 * (the same runs as its worst case, so the same bits). */
static int knee_over_temperature(ab_ctx *ctx, dsg_study_front *f, int n_threads) {
  const dsg_point *k = &f->search.archive[f->search.front[f->search.knee]];
  int m = f->problem.n_temps;
  double rho[DSG_MAX_TEMPS], nu[DSG_MAX_TEMPS];
  for (int j = 0; j < m; j++)
    rho[j] = k->density_kg_m3, nu[j] = dsg_search_viscosity_at(&f->problem, k->viscosity_mm2_s, j);
  int status = dsg_evaluate_batch(ctx, &f->problem, n_threads, (size_t)m, rho, nu, f->knee_temps);
  if (status != AB_OK) return status;
  f->n_knee_temps = m;
  int hot = 0; /* where the worst peak is */
  for (int j = 1; j < m; j++)
    if (f->knee_temps[j].peak_amplitude_m > f->knee_temps[hot].peak_amplitude_m) hot = j;
  size_t len = strlen(f->knee_why);
  snprintf(f->knee_why + len, sizeof f->knee_why - len,
           " The search judged every fluid by its worst case between %g and %g degC, each taken "
           "as a silicone-oil-like fluid of its 25 degC viscosity (viscosity temperature "
           "coefficient %.2f, search.viscosity_vtc): the knee's peak is worst at %g degC "
           "(%.3g mm), its worst delay %.3g s.",
           f->problem.t_min_c, f->problem.t_max_c, f->problem.search_vtc,
           dsg_problem_temp(&f->problem, hot), 1e3 * f->knee_temps[hot].peak_amplitude_m,
           k->sync_delay_s);
  return AB_OK;
}

int dsg_study_run(ab_ctx *ctx, const ab_design *d, int n, const double *accels,
                  const dsg_catalogue *cat, const dsg_search_options *opts, dsg_study *out) {
  memset(out, 0, sizeof *out);
  if (n < 1 || n > DSG_MAX_ACCELS)
    return ab_fail(ctx, AB_ERR_ARG, "fluid design: %d accelerations (1 to %d)", n, DSG_MAX_ACCELS);
  double t0 = ab_clock_s();
  dsg_search_options o;
  if (opts) o = *opts;
  else dsg_search_options_default(&o);
  double *rho = NULL, *nu = NULL;
  if (cat && cat->n) {
    rho = malloc(cat->n * sizeof *rho), nu = malloc(cat->n * sizeof *nu);
    if (!rho || !nu) {
      free(rho), free(nu);
      return ab_fail(ctx, AB_ERR_NOMEM, "fluid design: seeds");
    }
    for (size_t i = 0; i < cat->n; i++)
      rho[i] = cat->fluid[i].density_kg_m3, nu[i] = cat->fluid[i].viscosity_mm2_s;
    o.n_seeds = cat->n, o.seed_rho = rho, o.seed_nu = nu;
  }
  int status = AB_OK;
  for (int i = 0; i < n && status == AB_OK; i++) {
    dsg_study_front *f = &out->front[i];
    status = dsg_problem_init(ctx, d, accels ? accels[i] : NAN, &f->problem);
    if (status != AB_OK) break;
    out->n = i + 1;
    status = dsg_search_run(ctx, &f->problem, &o, &f->search);
    if (status != AB_OK) break;
    out->evaluations += f->search.simulations;
    dsg_knee_explain(&f->search, f->knee_why, sizeof f->knee_why);
    if (f->search.knee >= 0) {
      const dsg_point *k = &f->search.archive[f->search.front[f->search.knee]];
      explain_bound(&f->problem, k, f->knee_why, sizeof f->knee_why);
      double r2[2] = {k->density_kg_m3, k->density_kg_m3};
      double n2[2] = {0.9 * k->viscosity_mm2_s, 1.1 * k->viscosity_mm2_s};
      dsg_point p2[2];
      status = dsg_evaluate_search_batch(ctx, &f->problem, o.n_threads, 2, r2, n2, p2);
      if (status != AB_OK) break;
      f->knee_lo = p2[0], f->knee_hi = p2[1];
      out->evaluations += 2 * f->search.n_temps;
      size_t len = strlen(f->knee_why);
      snprintf(f->knee_why + len, sizeof f->knee_why - len,
               "%sWith the viscosity 10 %% lower or higher (about 5 K on a silicone oil) the peak "
               "would be %.3g or %.3g mm%s%s.",
               len ? " " : "", 1e3 * p2[0].peak_amplitude_m, 1e3 * p2[1].peak_amplitude_m,
               f->problem.has_temps ? " (worst cases over the temperature range)" : "",
               fmax(p2[0].peak_amplitude_m, p2[1].peak_amplitude_m) > 1.5 * k->peak_amplitude_m
                   ? ": the knee sits on a narrow minimum, check the fluid's temperature range"
                   : "");
    }
    if (status == AB_OK && f->search.knee >= 0 && f->problem.has_temps) {
      status = knee_over_temperature(ctx, f, o.n_threads);
      out->evaluations += f->n_knee_temps;
    }
    if (status == AB_OK && cat && cat->n) {
      status = dsg_sweep_run(ctx, &f->problem, cat, o.n_threads, &f->sweep);
      if (status != AB_OK) break;
      f->have_sweep = 1;
      out->evaluations += (long)(cat->n * f->sweep.n_temps);
    }
  }
  free(rho), free(nu);
  out->wall_time_s = ab_clock_s() - t0;
  return status;
}

void dsg_study_free(dsg_study *s) {
  if (!s) return;
  for (int i = 0; i < s->n; i++) {
    dsg_search_free(&s->front[i].search);
    dsg_sweep_free(&s->front[i].sweep);
    dsg_problem_free(&s->front[i].problem);
  }
  s->n = 0;
}
