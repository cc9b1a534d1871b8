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
#include <limits.h>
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
  if (c->fitted)
    ab_progressf(o->progress, o->progress_user, "  %d/%d %s: delta BIC %+.1f", count, n, name, c->delta_bic);
  else
    ab_progressf(o->progress, o->progress_user, "  %d/%d %s: %s", count, n, name,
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

/* ---- a candidate's stage check, which reads the bar (candidate.c enters it) ---- */


static int is_contained(const dx_change *ch) {
  if (ch->kind != DX_NAMED || ch->add < 0) return 0;
  for (int e = 0; e < DX_N_EFFECTS; e++)
    if (dx_effects[e].contains && strcmp(dx_effects[e].contains, dx_effects[ch->add].name) == 0) return 1;
  return 0;
}

static int beyond_bars(const dx_race_entry *r, double cost, int converged) {
  double best;
#pragma omp atomic read
  best = r->race->best;
  /* a stage that ran out of iterations is no optimum of its window: its
   * cost may still fall (slip_race from zero on a viscous film: 555 on
   * t <= 12 s unconverged, about 330 on the whole recording at the end) */
  double factor = converged ? 1 : DX_RACE_UNCONVERGED;
  double bic_cost = cost + r->n_params * r->race->half_log_n, max_cost = r->race->max_cost;
  return (!r->contained && bic_cost > factor * best + DX_RACE_SLACK(best)) ||
         cost > factor * max_cost + DX_RACE_SLACK(max_cost);
}

/* The stage check (a candidate runs on one thread; the bar is shared). */
int dx_race_stage_check(void *user, double cost, double horizon_s, int converged) {
  (void)horizon_s;
  dx_race_entry *r = user;
  int first = INT_MAX;
  if (r->first_rescued) {
#pragma omp atomic read
    first = *r->first_rescued;
  }
  r->stopped = first < r->value || (r->race && beyond_bars(r, cost, converged));
  return r->stopped;
}

int dx_race_could_win_from(const ab_fit_options *fo, double cost) {
  const dx_race_entry *r = dx_race_entry_of(fo);
  return !r || !r->race || !beyond_bars(r, cost, 0);
}

void dx_race_enter(const dx_race *race, const dx_change *ch, int n_params, dx_race_entry *entry,
                   ab_fit_options *fo) {
  *entry = (dx_race_entry){race, n_params, is_contained(ch), 0, 0, NULL};
  fo->stage_check = dx_race_stage_check, fo->stage_check_user = entry;
}

dx_race_entry *dx_race_entry_of(const ab_fit_options *fo) {
  return fo->stage_check == dx_race_stage_check ? fo->stage_check_user : NULL;
}

void dx_race_rearm(const ab_fit_options *fo) {
  dx_race_entry *r = dx_race_entry_of(fo);
  if (r) r->stopped = 0;
}

int dx_race_stopped(const ab_fit_options *fo) {
  const dx_race_entry *r = dx_race_entry_of(fo);
  return r && r->stopped;
}
