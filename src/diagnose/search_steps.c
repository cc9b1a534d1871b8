/* search_steps.c -- the steps the diagnosis's rounds share: fitting a
 * round's changes (in parallel, or as a race), choosing the best
 * significant candidate, locating the current model again, taking an added
 * effect out of the result. The rounds themselves call these: select.c
 * (the loop, the named rounds, backward), generic_round.c (the correction
 * families) and contained.c (a container back to what it contains); kept
 * apart from select.c so that none of those calls back up into the loop. */
#include <gsl/gsl_cdf.h>
#include <omp.h>
#include <string.h>

#include "search.h"

/* Fit n changes of the current model in parallel. */
void dx_search_fit_all(dx_state *st, int n, const dx_change *ch, dx_candidate *c, ab_fit **fits) {
#pragma omp parallel for num_threads(st->n_threads) schedule(dynamic, 1)
  for (int i = 0; i < n; i++) dx_fit_change(&st->env, &st->cur, &ch[i], &c[i], &fits[i]);
  st->r->n_fits += n;
}

/* ... as a race (race.c), in the order given (NULL: as they come). */
void dx_search_race_all(dx_state *st, int n, const int *order, const dx_change *ch, dx_candidate *c, ab_fit **fits,
                        const dx_round *so_far) {
  dx_race_all(&st->env, &st->cur, st->n_threads, n, order, ch, c, fits, so_far);
  st->r->n_fits += n;
}

int dx_search_relocate(dx_state *st) {
  return dx_model_locate(st->ctx, &st->cur, st->env.o->adequate_excess, &st->located);
}

/* Does container c beat inner, the significant effect it contains, by
 * their likelihood ratio, whatever its own size test says? A break-away
 * peak is no local quantity: above the torque that holds the ball any
 * mu_s gives nearly the same run, so its standard error says little. On a washer-like rig (mu_s 4e-3 over mu_r
 * 1e-3) the static law's fit lowered chi^2 by 369 below rolling friction's
 * and reached the floor, with mu_s = 0.0065 +- 0.0051; rolling was added
 * and the rest went to a correction. The likelihood ratio between the two
 * is the test of the peak, with BIC, and the container must reach the floor
 * (nothing else it could be absorbing) and have a peak (its size test at
 * 0 standard errors). And the contained effect must itself miss
 * (inner->adequate 0): a fit that leaves only the noise and the drive's
 * share has nothing left for the peak but that share, and a ball that
 * sticks does not answer the drive's error. On a rolling-friction
 * recording of the reference rig (mu_r 1.57e-3, seed 685688) rolling
 * friction reached the floor (RMS psi 0.00421 rad, floor 0.00408) and the
 * static law went below it with mu_s = 0.058 +- 0.23, chi^2 lower by 60
 * (the drive's mean share there about 54), and was named. */
static int beats_contained(const dx_candidate *c, const dx_candidate *inner, const dx_options *o) {
  const dx_effect *e = &dx_effects[c->index];
  if (!c->fitted || c->screened || !c->identified || !e->contains || strcmp(e->contains, inner->effect) != 0) return 0;
  if (inner->adequate) return 0;
  if (!dx_at_floor(c, o) || !(c->stats.bic - inner->stats.bic < -o->bic_threshold)) return 0;
  int df = c->stats.n_params - inner->stats.n_params;
  if (df <= 0 || !(gsl_cdf_chisq_Q(inner->stats.chi2 - c->stats.chi2, df) < o->p_threshold)) return 0;
  return !e->size_ok || e->size_ok(c, 0);
}

/* Among significant candidates the best by BIC; an effect that contains
 * another (static rolling contains rolling) must beat that one as an
 * effect beats the model, or by beats_contained (then its size_by_lr). */
int dx_search_choose(const dx_state *st, dx_round *round) {
  const dx_options *o = st->env.o;
  int best = -1;
  for (int i = 0; i < round->n_candidates; i++)
    if (dx_significant(&round->candidate[i], o, st->cur.stats.chi2) &&
        (best < 0 || round->candidate[i].delta_bic < round->candidate[best].delta_bic))
      best = i;
  if (best < 0 || round->kind != DX_NAMED) return best;
  const char *contained = dx_effects[round->candidate[best].index].contains;
  for (int i = 0; contained && i < round->n_candidates; i++) {
    const dx_candidate *inner = &round->candidate[i];
    if (strcmp(inner->effect, contained) != 0 || !dx_significant(inner, o, st->cur.stats.chi2)) continue;
    dx_candidate against = round->candidate[best];
    against.delta_bic = against.stats.bic - inner->stats.bic;
    if (!dx_significant(&against, o, inner->stats.chi2)) best = i;
  }
  for (int i = 0; i < round->n_candidates; i++) {
    dx_candidate *c = &round->candidate[i];
    if (i == best || !beats_contained(c, &round->candidate[best], o)) continue;
    const dx_effect *e = &dx_effects[c->index];
    c->size_by_lr = e->size_ok && !e->size_ok(c, o->magnitude_sigmas);
    return i;
  }
  return best;
}

static void add_removed(dx_result *r, const dx_candidate *c, double delta_bic) {
  if (r->n_removed == DX_MAX_ADDED) return;
  dx_removed *rm = &r->removed[r->n_removed++];
  rm->effect = *c;
  rm->round = r->n_rounds;
  rm->delta_bic = delta_bic;
}

int dx_search_added_slot(const dx_result *r, int effect) {
  for (int i = 0; i < r->n_added; i++)
    if (r->added[i].index == effect) return i;
  return -1;
}

void dx_search_drop_added(dx_result *r, int effect, double delta_bic) {
  int i = dx_search_added_slot(r, effect);
  if (i < 0) return;
  add_removed(r, &r->added[i], delta_bic);
  memmove(&r->added[i], &r->added[i + 1], (size_t)(r->n_added - i - 1) * sizeof r->added[0]);
  r->n_added--;
}

int dx_search_candidate_kind(const dx_state *st, const ab_design *d, int e, int *refit) {
  *refit = !dx_effects[e].applicable || !dx_effects[e].applicable(d); /* NULL: always in the model */
  return !*refit || (dx_effects[e].refit_name && dx_effect_on(st->ctx, st->env.design, e) == 1);
}

/* One effect of a chosen candidate into the model: what it retires goes
 * (replaced), it is retired itself, and it joins the result's list. */
static void take_one(dx_state *st, dx_candidate *entry) {
  const dx_effect *e = &dx_effects[entry->index];
  for (int k = 0; k < 2 && e->retires[k]; k++) {
    int alt = dx_effect_index(e->retires[k]);
    st->retired[alt] = 1;
    if (st->cur.has[alt]) st->cur.has[alt] = 0, dx_search_drop_added(st->r, alt, NAN); /* replaced */
  }
  st->retired[entry->index] = 1;
  st->cur.has[entry->index] = 1;
  if (st->r->n_added < DX_MAX_ADDED) st->r->added[st->r->n_added++] = *entry;
}

void dx_search_take_named(dx_state *st, const dx_candidate *c, ab_fit **fit) {
  dx_candidate first = *c;
  take_one(st, &first);
  if (c->with) { /* a pair: its second effect is in the model as its own entry, with the pair's fit */
    dx_candidate second = first;
    const dx_effect *e = &dx_effects[c->with_index];
    second.index = c->with_index, second.refit = c->with_refit;
    second.effect = c->with;
    second.signature = e->signature;
    second.with = first.effect, second.with_index = first.index, second.with_refit = first.refit;
    take_one(st, &second);
  }
  dx_model_adopt(&st->cur, *fit, st->r->base_fit);
  *fit = NULL;
}

dx_round *dx_search_new_round(dx_state *st, int kind) {
  if (st->r->n_rounds == DX_MAX_ROUNDS) return NULL;
  dx_round *round = &st->r->round[st->r->n_rounds++];
  memset(round, 0, sizeof *round);
  round->kind = kind;
  round->chosen = -1;
  return round;
}

/* The changes again[0..k) of slots pick[] of the round, fitted as a race
 * against its fits; a slot takes the new fit where its old one did not run
 * or ends worse. */
void dx_search_race_again(dx_state *st, dx_round *round, int k, const int *pick, const dx_change *again,
                          ab_fit **fits) {
  dx_candidate c[DX_MAX_CANDIDATES];
  ab_fit *refits[DX_MAX_CANDIDATES] = {0};
  for (int j = 0; j < k; j++) c[j] = round->candidate[pick[j]], c[j].fitted = 0;
  dx_search_race_all(st, k, NULL, again, c, refits, round);
  for (int j = 0; j < k; j++) {
    dx_candidate *old = &round->candidate[pick[j]];
    if (old->fitted && (!c[j].fitted || !(c[j].stats.chi2 < old->stats.chi2))) { /* the old fit stays */
      ab_fit_destroy(refits[j]);
      continue;
    }
    *old = c[j];
    ab_fit_destroy(fits[pick[j]]);
    fits[pick[j]] = refits[j];
  }
}
