/* race.c -- a forward round's candidates fitted side by side as a race.
 *
 * Every candidate of a round is fitted (in parallel, one a thread), and
 * only the best by BIC can be chosen. A window's converged optimum bounds
 * a candidate's cost on the whole recording from below (test_fit checks
 * it), so the fit asks, at the end of every stage of its growing windows
 * (ab_fit_options.stage_check, set in candidate.c against the bar kept
 * here), whether the candidate can still win:
 *   - its cost there plus its parameters' BIC share (k ln n / 2) must not
 *     exceed the best finished significant candidate's (dx_race.best);
 *   - its cost there must still leave min_share of the misfit above the
 *     floor explainable (dx_race.max_cost), or it could never be added.
 * Each bar has a slack of 5 + 5 %; a stage that ran out of iterations is no
 * optimum and must exceed four times the bar. An effect that another
 * contains (rolling in static rolling friction) faces only the second bar:
 * the container must beat it by more than BIC (select.c, dx_search_choose()), and
 * with rolling stopped, static rolling friction won on eccentricity +
 * rolling friction. Drag law 57 -> 18-20 s, tilted axis 65 -> 43 s.
 */
#include <math.h>
#include <string.h>

#include "core/progress.h"
#include "diagnose.h"

void dx_by_score(const dx_candidate *c, int n, int *order) {
  for (int i = 0; i < n; i++) {
    int k = i;
    while (k > 0 && c[order[k - 1]].score < c[i].score) order[k] = order[k - 1], k--;
    order[k] = i;
  }
}

/* One line per finished candidate: a race takes a while. */
static void report(const dx_env *env, const dx_candidate *c, int is_refit, int count, int n) {
  const ab_fit_options *o = &env->o->fit;
  const char *name = is_refit ? "the current model, refitted" : c->effect;
  const char *plus = c->with ? " + " : "", *with = c->with ? c->with : "";
  if (c->fitted)
    ab_progressf(o->progress, o->progress_user, "  %d/%d %s%s%s: delta BIC %+.1f", count, n, name, plus, with,
                 c->delta_bic);
  else
    ab_progressf(o->progress, o->progress_user, "  %d/%d %s%s%s: %s", count, n, name, plus, with,
                 strncmp(c->failure, "abandoned", 9) == 0 ? "not competitive" : "fit failed");
}

static double race_cost(const dx_candidate *c, double half_log_n) {
  return 0.5 * c->stats.chi2 + c->stats.n_params * half_log_n;
}

/* A candidate that bounds the others: significant, and not one whose size
 * did not move (its gain may be the current model's own better optimum,
 * dx_significant). */
static int sets_bar(const dx_candidate *c, const dx_options *o, double chi2) {
  return dx_significant(c, o, chi2) && !dx_size_unmoved(c);
}

void dx_race_all(const dx_env *env, const dx_model *cur, int n_threads, int n, const int *order, const dx_change *ch,
                 dx_candidate *c, ab_fit **fits, const dx_round *so_far) {
  double chi2 = cur->stats.chi2, excess = cur->misfit_chi2;
  dx_race race = {.best = INFINITY, .half_log_n = 0.5 * log((double)cur->stats.n_residuals),
                  .max_cost = 0.5 * (chi2 - env->o->min_share * excess)};
  for (int i = 0; so_far && i < so_far->n_candidates; i++) /* those that finished before */
    if (sets_bar(&so_far->candidate[i], env->o, chi2))
      race.best = fmin(race.best, race_cost(&so_far->candidate[i], race.half_log_n));
  dx_env raced = *env;
  raced.race = &race;
  int done = 0;
#pragma omp parallel for num_threads(n_threads) schedule(dynamic, 1)
  for (int k = 0; k < n; k++) {
    int i = order ? order[k] : k;
    dx_fit_change(&raced, cur, &ch[i], &c[i], &fits[i]);
    int count;
#pragma omp atomic capture
    count = ++done;
    report(env, &c[i], ch[i].add < 0, count, n);
    if (ch[i].add < 0 || !sets_bar(&c[i], env->o, chi2)) continue;
    double mine = race_cost(&c[i], race.half_log_n);
#pragma omp critical(dx_race)
    if (mine < race.best) {
#pragma omp atomic write
      race.best = mine;
    }
  }
}
