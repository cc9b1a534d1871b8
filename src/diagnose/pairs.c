/* pairs.c -- two laws switched on at once, when no named effect alone helps.
 *
 * A law (a drag law, a friction law, Ekman spin-up, the support's own
 * values: the effects the table marks fresh) changes how the ball follows
 * the fluid or the rotor throughout the run-up, and the base model bends
 * beta_fl, the friction and the nuisance values to what it lacks. With two
 * laws missing, each alone can fit worse than that bent model, or be
 * stopped in the race, so no forward round adds either: on Ekman spin-up
 * with rolling friction (mu_r 1.74e-3) both were "not competitive" in
 * round 1, nothing was added and the diagnosis ended partly explained with
 * a rotor_speed correction, while the two fitted together from the design's
 * values reach the floor (RMS psi 0.00468 rad, noise 0.004) in 2.4 s.
 *
 * So once the named rounds add nothing and the model is not adequate,
 * every pair of such laws of different kinds (their correction families
 * differ) is fitted afresh, together, as a race. Where the named rounds did
 * add effects and the model still misses, those effects may be what the
 * missing laws bent: on Ekman spin-up with static rolling friction a race
 * eccentricity of 431 um entered first; on the wall drag law with static
 * friction under a constant-C_D design rolling friction and then race
 * lobes of 14 um did. There the pairs are fitted on the base model, and
 * one that reaches the floor with a BIC lower than the current model's
 * replaces the named effects found. A pair is two guesses at
 * once: it is taken only if it reaches the floor, with BIC down by more
 * than the threshold and every parameter identified; both effects then
 * enter the model as their own entries, and the backward step tests each
 * for removal as it does any added effect.
 */
#include <string.h>

#include "search.h"

/* Can effect e join a pair in the model of design d (and as a refit of the
 * design's values?): the conditions of a named round's candidate; on the
 * base model (on_base) whatever the current model holds. */
static int pair_member(const dx_state *st, const ab_design *d, int on_base, int e, int *refit) {
  if (!dx_effects[e].fresh || (!on_base && (st->cur.has[e] || st->retired[e]))) return 0;
  return dx_search_candidate_kind(st, d, e, refit);
}

static int related(const dx_effect *a, const dx_effect *b) {
  return a->family == b->family || (a->contains && strcmp(a->contains, b->name) == 0) ||
         (b->contains && strcmp(b->contains, a->name) == 0);
}

/* The round's pairs on the base model (NULL: on the current one) into
 * round->candidate[] and ch[]; their count. */
static int list_pairs(const dx_state *st, const dx_model *base, dx_round *round, dx_change *ch) {
  const ab_design *d = ab_fit_design(base ? base->fit : st->cur.fit);
  int n = 0, refit_a, refit_b, on_base = base != NULL;
  for (int a = 0; a < DX_N_EFFECTS; a++) {
    if (!pair_member(st, d, on_base, a, &refit_a)) continue;
    for (int b = a + 1; b < DX_N_EFFECTS && n < DX_MAX_CANDIDATES; b++) {
      if (!pair_member(st, d, on_base, b, &refit_b) || related(&dx_effects[a], &dx_effects[b])) continue;
      dx_candidate *c = &round->candidate[n];
      c->effect = refit_a ? dx_effects[a].refit_name : dx_effects[a].name;
      c->with = refit_b ? dx_effects[b].refit_name : dx_effects[b].name;
      c->with_index = b, c->with_refit = refit_b;
      c->signature = "two laws at once, fitted afresh: alone, each left the base parameters bent by the other";
      c->kind = DX_NAMED, c->index = a, c->refit = refit_a;
      ch[n++] = (dx_change){.kind = DX_NAMED, .add = a, .remove = -1, .refit = refit_a, .afresh = 1,
                            .also = &dx_effects[b], .also_refit = refit_b, .from = base};
    }
  }
  return n;
}

/* The rule for a pair: at the floor, BIC down by more than the threshold,
 * nothing on an arbitrary bound, a real share of the misfit explained. */
static int pair_significant(const dx_candidate *c, const dx_options *o) {
  return c->fitted && !c->screened && c->identified && c->delta_bic < -o->bic_threshold && dx_at_floor(c, o) &&
         c->share_explained >= o->min_share;
}

/* The named effects of the current model out (into removed[]), for a
 * pair on the base model that does better than all of them. */
static void drop_named(dx_state *st) {
  for (int e = 0; e < DX_N_EFFECTS; e++)
    if (st->cur.has[e]) st->cur.has[e] = 0, dx_search_drop_added(st->r, e, NAN);
}

int dx_forward_pairs(dx_state *st, int on_base, int *status) {
  dx_change ch[DX_MAX_CANDIDATES];
  dx_round *round = dx_search_new_round(st, DX_NAMED);
  if (!round) return 0;
  dx_model base = {0};
  if (on_base) dx_model_adopt(&base, st->r->base_fit, NULL);
  int n = list_pairs(st, on_base ? &base : NULL, round, ch);
  round->n_candidates = n;
  if (n == 0) {
    st->r->n_rounds--;
    return 0;
  }
  progress(st, on_base ? "round %d: the named effects found leave the model short of the floor; fitting %d pairs of "
                         "laws together on the base model, afresh"
                       : "round %d: no named effect alone helps; fitting %d pairs of laws together, afresh",
           st->r->n_rounds, n);
  ab_fit *fits[DX_MAX_CANDIDATES] = {0};
  dx_search_race_all(st, n, NULL, ch, round->candidate, fits, NULL);
  int best = -1;
  for (int i = 0; i < n; i++)
    if (pair_significant(&round->candidate[i], st->env.o) &&
        (best < 0 || round->candidate[i].delta_bic < round->candidate[best].delta_bic))
      best = i;
  if (best >= 0) {
    round->chosen = best;
    if (on_base) drop_named(st);
    dx_search_take_named(st, &round->candidate[best], &fits[best]);
    *status = dx_search_relocate(st);
  }
  for (int i = 0; i < n; i++) ab_fit_destroy(fits[i]);
  return best >= 0;
}
