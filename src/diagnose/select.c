/* select.c -- the diagnosis loop.
 *
 * Forward: every named effect the current model lacks is fitted switched
 * on (in parallel, with the current model refitted the same way, so a
 * candidate is not credited with a better optimum of the parameters it
 * shares); the best significant one is added. Backward: after each
 * addition every effect added before is refitted away and dropped if it no
 * longer earns its place by the same rule. When no named effect is left to
 * add and the model is still not at the noise floor, the generic
 * correction's families are fitted the same way (generic_round.c); the
 * best significant one is added, and the named effects are tested for removal in its presence
 * (a named effect that only absorbed part of something else goes). The
 * final model is judged with the tests that located the base's mismatch.
 */
#include <gsl/gsl_cdf.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/clock.h"
#include "core/ctx.h"
#include "core/design.h"
#include "core/progress.h"
#include "diagnose.h"
#include "search.h"

void dx_options_default(dx_options *o) {
  memset(o, 0, sizeof *o);
  ab_fit_options_default(&o->fit);
  o->bic_threshold = 10;
  o->p_threshold = 0.01;
  o->magnitude_sigmas = 5;
  o->refit_min_change = 0.1;
  o->min_share = 0.2;
  o->adequate_excess = 1.5;
  o->generic = 1;
  o->n_nuisance = 2;
  o->nuisance[0] = "rotor.unbalance_g_mm";
  o->nuisance[1] = "ball.mass_g";
}

/* The options every fit of the diagnosis starts from: the base parameters
 * and the nuisance ones, which start where the design has them. */
static ab_fit_options with_nuisance(const dx_options *o) {
  ab_fit_options fo = o->fit;
  for (int k = 0; k < o->n_nuisance && k < 4; k++) {
    int have = 0;
    for (int j = 0; j < fo.n_params; j++) have |= strcmp(fo.params[j], o->nuisance[k]) == 0;
    if (!have && fo.n_params < AB_FIT_MAX_PARAMS) fo.params[fo.n_params++] = o->nuisance[k];
    fo.no_spread[fo.n_no_spread++] = o->nuisance[k];
  }
  return fo;
}

/* Agreement of an effect's signature with the located mismatch. */
static double score_of(const dx_effect *e, const dx_mismatch *m) {
  double s = 0;
  for (int ph = 0; ph < DX_N_PHASES; ph++) {
    double excess = fmax(0, m->phase[ph].excess - 1) * m->phase[ph].share;
    s += e->phase_weight[ph] * (m->phase[ph].systematic ? excess : 0.1 * excess);
  }
  if (e->harmonic_evidence) {
    double h = 0;
    for (int ph = 0; ph < DX_N_PHASES; ph++)
      for (int k = 0; k < 6; k++)
        if (isfinite(m->phase[ph].harmonic[k])) h = fmax(h, m->phase[ph].harmonic[k]);
    s += m->sigma_psi > 0 ? h / m->sigma_psi : 0;
  }
  return s;
}

/* The current model becomes the base: its fit, statistics and mismatch
 * (the base fit's, and round 1's refit when it is better). */
static int become_base(dx_state *st) {
  st->r->base_fit = st->cur.fit;
  st->r->base = st->cur.stats;
  int status = dx_model_locate(st->ctx, &st->cur, st->env.o->adequate_excess, &st->r->mismatch);
  st->located = st->r->mismatch;
  return status;
}

/* The refit of the current model: adopt it if it is better; in round 1 it
 * becomes the base. */
static int adopt_refit(dx_state *st, dx_round *round, dx_candidate *refit, ab_fit **fit) {
  if (!refit->fitted || !(refit->stats.bic < st->cur.stats.bic)) return AB_OK;
  dx_model_adopt(&st->cur, *fit, st->r->base_fit);
  *fit = NULL;
  int status;
  if (st->r->n_rounds == 1) {
    ab_fit_destroy(st->r->base_fit);
    status = become_base(st);
  } else {
    status = dx_search_relocate(st);
  }
  for (int i = 0; i < round->n_candidates; i++) {
    dx_candidate *c = &round->candidate[i];
    if (!c->fitted) continue;
    c->delta_bic = c->stats.bic - st->cur.stats.bic;
    c->share_explained = dx_share_explained(&st->cur, c->stats.chi2);
    int df = c->stats.n_params - st->cur.stats.n_params;
    if (!isnan(c->lr_p_value) && df > 0) /* the p-value follows the new chi^2 gain */
      c->lr_p_value = gsl_cdf_chisq_Q(fmax(st->cur.stats.chi2 - c->stats.chi2, 0), df);
  }
  return status;
}

/* A named candidate whose size stayed where it started but whose fit
 * ended far below the current model found another optimum of the current
 * model's parameters, not the effect (dx_size_unmoved). The current model
 * is fitted once more from that fit's values (the candidate's own keep the
 * design's) and adopted if better, as its plain refit would be. */
static int refit_from_unmoved(dx_state *st, dx_round *round, ab_fit **fits) {
  const dx_options *o = st->env.o;
  int from = -1;
  for (int i = 0; i < round->n_candidates; i++) {
    const dx_candidate *c = &round->candidate[i];
    if (!c->fitted || c->screened || !fits[i] || !dx_size_unmoved(c) ||
        !(c->stats.bic < st->cur.stats.bic - o->bic_threshold))
      continue;
    if (from < 0 || c->stats.bic < round->candidate[from].stats.bic) from = i;
  }
  if (from < 0) return AB_OK;
  progress(st, "%s ended %.1f below in BIC with its size unchanged: the current model, refitted from there",
           round->candidate[from].effect, st->cur.stats.bic - round->candidate[from].stats.bic);
  dx_change ch = {.kind = DX_NAMED, .add = -1, .remove = -1, .start = fits[from]};
  dx_candidate again;
  memset(&again, 0, sizeof again);
  ab_fit *fit = NULL;
  dx_search_fit_all(st, 1, &ch, &again, &fit);
  int status = adopt_refit(st, round, &again, &fit);
  ab_fit_destroy(fit);
  return status;
}

/* A model whose chi^2 is at its floor has no misfit for an effect to
 * explain a share of (dx_share_explained is NaN), so dx_significant would
 * refuse every candidate: the round is not fitted at all. On the bundled
 * recording this is the whole diagnosis after the base fit. */
static int misfit_left(dx_state *st) {
  if (!isnan(dx_share_explained(&st->cur, 0))) return 1;
  st->r->stopped_at_floor = 1;
  progress(st, "chi^2 is at the noise floor (%.4g of %.4g): no effect has a misfit to explain", st->cur.stats.chi2,
           st->cur.floor_chi2);
  return 0;
}

/* A model just extended that still misses is fitted once more as the base
 * model was: several starts around its values, on windows growing from
 * the start of the run-up, and kept if better. A candidate's fit is local
 * (one start, from its scan's point, a few steps a window), and where psi
 * is sensitive it can stop in a poor valley: on the two-ball spindle with
 * a 20 um race eccentricity the eccentricity's candidate ended at RMS psi
 * 0.0173 rad (eps 22.2 um), where a fit of the same parameters from
 * generic starts reaches the floor (0.0042 rad, eps 19.94 +- 0.21 um); the
 * next rounds then added race lobes of 0.04 um, or a rotor_harmonic
 * correction in the eccentricity's place. A failed fit changes nothing. */
static int polish(dx_state *st) {
  if (st->located.adequate) return AB_OK;
  ab_fit_options o = with_nuisance(st->env.o);
  o.n_threads = st->n_threads;
  o.progress = NULL;
  o.bounds_design = st->env.design;
  o.n_params = st->cur.n_params;
  for (int j = 0; j < o.n_params; j++) o.params[j] = st->cur.params[j];
  progress(st, "the model still misses: fitting it again from %d starts", o.n_starts);
  ab_fit *f = NULL;
  ab_ctx *quiet = ab_ctx_create();
  int status = quiet ? ab_fit_run_prepared(quiet, ab_fit_design(st->cur.fit), st->env.m, &o, &f) : AB_ERR_NOMEM;
  ab_ctx_destroy(quiet);
  st->r->n_fits++;
  dx_model_stats stats;
  if (status == AB_OK) dx_model_stats_of(f, &stats);
  if (status != AB_OK || !(stats.bic < st->cur.stats.bic)) {
    ab_fit_destroy(f);
    return AB_OK;
  }
  progress(st, "  refitted: BIC %.1f lower", st->cur.stats.bic - stats.bic);
  dx_model_adopt(&st->cur, f, st->r->base_fit);
  return dx_search_relocate(st);
}

/* Does any of the round's first n candidates reach its floor? */
static int any_at_floor(const dx_state *st, const dx_round *round, int n) {
  for (int i = 0; i < n; i++)
    if (dx_at_floor(&round->candidate[i], st->env.o)) return 1;
  return 0;
}

/* Place of candidate i among the round's first n fitted ones by delta
 * BIC (1 the best), or 0 if it did not fit. */
static int bic_rank(const dx_round *round, int n, int i) {
  const dx_candidate *c = &round->candidate[i];
  if (!c->fitted) return 0;
  int rank = 1;
  for (int j = 0; j < n; j++)
    if (round->candidate[j].fitted && round->candidate[j].delta_bic < c->delta_bic) rank++;
  return rank;
}

/* When no candidate of the round reaches the floor, those with an axis
 * their fit does not move (race lobes) are fitted again with every value
 * of it afresh (dx_change.orders_afresh, candidate.c), as a race against
 * the round. Only then, and only a lobe candidate that fitted among the
 * round's best DX_RESCUE_RANK by BIC: where the fits afresh found the
 * lobes (the washer-like drum's 40 um, 58.6 um beside rolling friction),
 * the candidate's own fit had been the round's best, with 99 % and 87 %
 * of the misfit; where it was stopped or ranked lower (6th beside rolling
 * friction's round 1, the tilted axis, the unbalance step) the pass found
 * nothing and took 6-11 s each time, 9.5 s of a 33 s diagnosis. */
#define DX_RESCUE_RANK 2
static void rescue_orders(dx_state *st, dx_round *round, const dx_change *ch, ab_fit **fits, int n) {
  dx_change again[DX_MAX_CANDIDATES];
  int who[DX_MAX_CANDIDATES], k = 0;
  if (any_at_floor(st, round, n)) return;
  for (int i = 0; i < n; i++) {
    int rank = bic_rank(round, n, i);
    if (ch[i].refit || !dx_effect_fixed_axis(&dx_effects[ch[i].add]) || rank < 1 || rank > DX_RESCUE_RANK) continue;
    who[k] = i, again[k] = ch[i], again[k++].orders_afresh = 1;
  }
  if (k == 0) return;
  progress(st, "no candidate reaches the floor: fitting %d lobe candidate(s) afresh, order by order", k);
  dx_search_race_again(st, round, k, who, again, fits);
}

/* dx_candidate.adequate of the effects another contains, for
 * beats_contained. */
static void locate_contained(dx_state *st, dx_round *round, ab_fit *const *fits) {
  for (int i = 0; i < round->n_candidates; i++) {
    dx_candidate *c = &round->candidate[i];
    c->adequate = 0;
    if (!c->fitted || c->screened || !fits[i] || c->kind != DX_NAMED || !dx_effect_contained(c->index)) continue;
    dx_mismatch m;
    c->adequate = dx_locate(st->ctx, fits[i], st->env.o->adequate_excess, &m) == AB_OK && m.adequate;
  }
}

/* When no candidate of the round reaches the floor, those that fitted in
 * the round before (whatever their BIC there) but whose fit failed or was stopped
 * now are fitted again afresh (dx_change.afresh: the base parameters from
 * the design's values), as a race against the round: the model they now
 * extend is bent by what it lacks. On Ekman spin-up with a 34.7 um race
 * eccentricity the eccentricity gained 3.8e5 in BIC in round 1; with
 * Ekman added (beta_fl 0.000736, the ball 7.76 g; design and truth
 * 0.00072, 7.6) its fit was stopped at 7.8e6 on 18 s, race lobes of
 * 5.5 um and a rotor_harmonic correction took its place, while a fit
 * from the design's values reached the floor (34.65 +- 2.5 um). */
static void rescue_fallen(dx_state *st, dx_round *round, const dx_change *ch, ab_fit **fits, int n) {
  dx_change again[DX_MAX_CANDIDATES];
  int who[DX_MAX_CANDIDATES], k = 0;
  if (any_at_floor(st, round, n)) return;
  for (int i = 0; i < n; i++) {
    if (round->candidate[i].fitted || ch[i].refit || !st->fitted_last[ch[i].add]) continue;
    who[k] = i, again[k] = ch[i], again[k++].afresh = 1;
  }
  if (k == 0) return;
  progress(st, "%d effect(s) that fitted in the last round did not now: fitting them afresh from the design's values", k);
  dx_search_race_again(st, round, k, who, again, fits);
}

static int look_ahead(dx_state *st, dx_round *round, ab_fit **fits, int n, int *status);

/* After an effect is added, a model whose chi^2 lies above its floor by
 * no more than the noise's spread (p above DX_CONFIRM_P, no phase or
 * window systematic) gets no further named round. On the proof cases
 * every such round (static rolling friction at p 0.18, the bushing 0.38,
 * the mark offset 0.33, rolling friction at 0.008 rad 0.26, the drag law
 * beside an eccentricity 0.13) added nothing and took 6-9 s. A model
 * under its floor but far above the noise alone (a wide floor, see
 * dx_model_set_misfit) still gets its round: with rolling friction at
 * 0.008 rad static rolling friction stood at 0.19 times its floor (p
 * 0.79) and that round found a 49 um race eccentricity. */
#define DX_CONFIRM_P 0.05
static int within_noise_of_floor(dx_state *st) {
  if (st->r->n_added == 0 || st->looking_ahead || !st->located.adequate || !(st->located.p_value > DX_CONFIRM_P) ||
      !(st->cur.stats.chi2 > st->cur.floor_chi2))
    return 0;
  st->r->stopped_at_floor = 1;
  progress(st, "chi^2 is within the noise of its floor (%.3fx, p %.2g): no further effect is sought",
           st->cur.stats.chi2 / st->cur.floor_chi2, st->located.p_value);
  return 1;
}

/* One forward round over the named effects; returns 1 if one was added. */
static int forward_named(dx_state *st, int *status) {
  dx_change ch[DX_MAX_CANDIDATES];
  const ab_design *d = ab_fit_design(st->cur.fit);
  int n = 0;
  if (!misfit_left(st) || within_noise_of_floor(st)) return 0;
  dx_round *round = dx_search_new_round(st, DX_NAMED);
  if (!round) return 0;
  for (int e = 0; e < DX_N_EFFECTS; e++) {
    if (st->cur.has[e] || st->retired[e] || !(st->previous_delta[e] < 0)) continue;
    /* an effect the design has on is a candidate too, at other values */
    int refit;
    if (!dx_search_candidate_kind(st, d, e, &refit)) continue;
    dx_candidate *c = &round->candidate[n];
    c->effect = refit ? dx_effects[e].refit_name : dx_effects[e].name;
    c->signature = dx_effects[e].signature;
    c->score = score_of(&dx_effects[e], &st->located);
    c->kind = DX_NAMED, c->index = e, c->refit = refit;
    ch[n++] = (dx_change){.kind = DX_NAMED, .add = e, .remove = -1, .refit = refit};
  }
  round->n_candidates = n;
  if (n == 0) {
    st->r->n_rounds--;
    return 0;
  }
  progress(st, "round %d: fitting %d candidate effects", st->r->n_rounds, n);
  dx_candidate all[DX_MAX_CANDIDATES + 1];
  memcpy(all, round->candidate, (size_t)n * sizeof all[0]);
  memset(&all[n], 0, sizeof all[n]);
  ch[n] = (dx_change){.kind = DX_NAMED, .add = -1, .remove = -1}; /* the refit */
  ab_fit *fits[DX_MAX_CANDIDATES + 1] = {0};
  int order[DX_MAX_CANDIDATES + 1];
  dx_by_score(all, n, order);
  order[n] = n; /* the refit competes with no one */
  dx_search_race_all(st, n + 1, order, ch, all, fits, NULL);
  memcpy(round->candidate, all, (size_t)n * sizeof all[0]);
  *status = adopt_refit(st, round, &all[n], &fits[n]);
  if (*status == AB_OK) *status = refit_from_unmoved(st, round, fits);
  if (*status == AB_OK) rescue_orders(st, round, ch, fits, n);
  if (*status == AB_OK) rescue_fallen(st, round, ch, fits, n);
  /* Next round, a candidate that made the fit worse is tried once more,
   * then not again: with another effect missing it can land in a valley
   * far worse than the model and fit once that effect is in (the wall drag
   * law beside an unmodelled eccentricity: BIC +3e5; a 48.6 um
   * eccentricity beside unmodelled Ekman spin-up: +1.4e6, and a
   * rotor_harmonic correction took its place). One whose fit failed or was
   * abandoned is tried again: the model it competes with has changed. */
  for (int i = 0; i < n; i++) {
    int e = ch[i].add;
    double delta = round->candidate[i].fitted ? round->candidate[i].delta_bic : -INFINITY;
    st->fitted_last[e] = round->candidate[i].fitted;
    if (!(delta < 0) && !st->retried[e]) st->retried[e] = 1, delta = -INFINITY;
    st->previous_delta[e] = delta;
  }
  if (*status == AB_OK) locate_contained(st, round, fits);
  int best = *status == AB_OK ? dx_search_choose(st, round) : -1;
  if (best < 0 && *status == AB_OK && !st->looking_ahead) return look_ahead(st, round, fits, n, status);
  if (best >= 0) {
    round->chosen = best;
    dx_search_take_named(st, &round->candidate[best], &fits[best]);
    *status = dx_search_relocate(st);
    if (*status == AB_OK) *status = polish(st);
  }
  for (int i = 0; i <= n; i++) ab_fit_destroy(fits[i]);
  return best >= 0;
}

/* A candidate that is added only where it completes the model (a refit
 * of the design's values, dx_completes_only) may explain nearly all of the
 * misfit and stop short of the floor because a second effect is missing
 * too: on a support 11 % stiffer (omega_1 55.7 rad/s against the design's
 * 50) with a 48 um race eccentricity, the support's refit took chi^2 from
 * 1.9e10 to 4.3 times the floor, nothing else came near, no named effect
 * was added and a support_law correction was left at 3.5 times. Likewise
 * a base value the second effect bends may end on a bound: on a bushing
 * (1473 N/m, 20 N s/m) under a constant-C_D design with the wall law's
 * drag in the recording, the bushing took 99.9 % of the misfit with the
 * Coulomb mu on its bound, so it was not identified, and a beta_time
 * correction was left at 1090 times the floor. Such a candidate, the
 * round's best by BIC and significant but for the floor and that bound,
 * is taken tentatively and one more named round fitted from it; it stays
 * only if an effect added there brings the model to the floor, else the
 * model is as it was (the round fitted from it stays in the report with
 * nothing chosen). */
#define DX_LOOKAHEAD_SHARE 0.9 /* of the misfit, for a completing candidate short of the floor */

static int completing_candidate(const dx_state *st, const dx_round *round) {
  const dx_options *o = st->env.o;
  int best = -1;
  for (int i = 0; i < round->n_candidates; i++)
    if (round->candidate[i].fitted && (best < 0 || round->candidate[i].delta_bic < round->candidate[best].delta_bic))
      best = i;
  if (best < 0) return -1;
  const dx_candidate *c = &round->candidate[best];
  if (dx_at_floor(c, o) || !(c->share_explained >= DX_LOOKAHEAD_SHARE)) return -1;
  if (c->identified && !dx_completes_only(c)) return -1; /* refused for reasons of its own */
  dx_options beside = *o; /* the floor is the pair's to reach */
  beside.adequate_excess = INFINITY;
  dx_candidate as_if = *c; /* a base value it left on a bound may be the second effect's doing */
  as_if.identified = 1;
  return dx_significant(&as_if, &beside, st->cur.stats.chi2) ? best : -1;
}

static int model_at_floor(const dx_state *st) {
  return st->cur.stats.chi2 <= st->env.o->adequate_excess * st->cur.floor_chi2;
}

/* What of the result a look-ahead may change. */
typedef struct added_so_far {
  int n_added, n_removed, stopped_at_floor;
  dx_candidate added[DX_MAX_ADDED];
  dx_removed removed[DX_MAX_ADDED];
} added_so_far;

static int look_ahead(dx_state *st, dx_round *round, ab_fit **fits, int n, int *status) {
  int i = completing_candidate(st, round);
  if (i >= 0) {
    dx_result *r = st->r;
    dx_state saved = *st;
    added_so_far kept = {.n_added = r->n_added, .n_removed = r->n_removed, .stopped_at_floor = r->stopped_at_floor};
    memcpy(kept.added, r->added, sizeof kept.added), memcpy(kept.removed, r->removed, sizeof kept.removed);
    int rounds_before = r->n_rounds;
    const dx_candidate *c = &round->candidate[i];
    progress(st, "%s explains %.0f %% of the misfit but stops at %.2fx the floor: one more round from it, kept if an "
                 "effect then completes the model", c->effect, 100 * c->share_explained, c->stats.chi2 / c->floor_chi2);
    st->cur.fit = NULL; /* saved.cur holds it */
    st->looking_ahead = 1;
    dx_search_take_named(st, &round->candidate[i], &fits[i]);
    int added = (*status = dx_search_relocate(st)) == AB_OK && forward_named(st, status);
    st->looking_ahead = 0;
    if (*status == AB_OK && added && model_at_floor(st)) {
      round->chosen = i;
      if (saved.cur.fit != r->base_fit) ab_fit_destroy(saved.cur.fit);
    } else {
      if (st->cur.fit != r->base_fit) ab_fit_destroy(st->cur.fit);
      *st = saved;
      r->n_added = kept.n_added, r->n_removed = kept.n_removed, r->stopped_at_floor = kept.stopped_at_floor;
      memcpy(r->added, kept.added, sizeof kept.added), memcpy(r->removed, kept.removed, sizeof kept.removed);
      for (int k = rounds_before; k < r->n_rounds; k++) r->round[k].chosen = -1;
      st->looked_ahead[round->candidate[i].index] = 1; /* its family is fitted in the generic round */
      if (*status == AB_OK) progress(st, "no effect completed it: the model stays as it was");
      i = -1;
    }
  }
  for (int k = 0; k <= n; k++) ab_fit_destroy(fits[k]);
  return i >= 0;
}

/* Backward: each named effect but `keep` refitted away; the one that
 * least earns its place goes if it does not pass the rule against the
 * model without it. Returns 1 if one went. */
static int backward(dx_state *st, int keep, int *status) {
  dx_change ch[DX_N_EFFECTS];
  int who[DX_N_EFFECTS], n = 0;
  for (int e = 0; e < DX_N_EFFECTS; e++)
    if (st->cur.has[e] && e != keep) who[n] = e, ch[n++] = (dx_change){.kind = DX_NAMED, .add = -1, .remove = e};
  if (n == 0) return 0;
  progress(st, "testing %d added effects for removal", n);
  dx_candidate without[DX_N_EFFECTS];
  memset(without, 0, sizeof without);
  ab_fit *fits[DX_N_EFFECTS] = {0};
  dx_search_fit_all(st, n, ch, without, fits);
  int worst = -1;
  double worst_delta = -INFINITY;
  dx_candidate against[DX_N_EFFECTS];
  for (int i = 0; i < n; i++) {
    if (!fits[i]) continue;
    dx_model reduced = {0};
    dx_model_adopt(&reduced, fits[i], NULL);
    dx_mismatch reduced_mismatch;
    if (dx_model_locate(st->ctx, &reduced, st->env.o->adequate_excess, &reduced_mismatch) != AB_OK) {
      reduced.fit = NULL;
      continue;
    }
    int slot = dx_search_added_slot(st->r, who[i]), refit = slot >= 0 && st->r->added[slot].refit;
    dx_change as_added = {.kind = DX_NAMED, .add = who[i], .remove = -1, .refit = refit};
    memset(&against[i], 0, sizeof against[i]);
    against[i].effect = refit ? dx_effects[who[i]].refit_name : dx_effects[who[i]].name;
    dx_describe(&reduced, &as_added, st->cur.fit, &against[i]);
    reduced.fit = NULL;
    if (!dx_significant(&against[i], st->env.o, reduced.stats.chi2) && against[i].delta_bic > worst_delta)
      worst = i, worst_delta = against[i].delta_bic;
  }
  if (worst >= 0) {
    st->cur.has[who[worst]] = 0;
    dx_search_drop_added(st->r, who[worst], worst_delta);
    dx_model_adopt(&st->cur, fits[worst], st->r->base_fit);
    fits[worst] = NULL;
    *status = dx_search_relocate(st);
  }
  for (int i = 0; i < n; i++) ab_fit_destroy(fits[i]);
  return worst >= 0;
}

static int base_fit(dx_state *st, const ab_design *d) {
  progress(st, "fitting the base model");
  ab_fit_options o = st->env.o->fit;
  o.n_threads = st->n_threads;
  ab_fit *base = NULL;
  int status = ab_fit_run_prepared(st->ctx, d, st->env.m, &o, &base);
  if (status != AB_OK) return status;
  st->r->n_fits = 1;
  dx_model_adopt(&st->cur, base, NULL);
  st->cur.generic = AB_CORR_NONE;
  status = become_base(st);
  for (int e = 0; e < DX_N_EFFECTS; e++) st->previous_delta[e] = -INFINITY;
  return status;
}

/* Why the model is judged not adequate, on the progress line. */
static void progress_inadequate(dx_state *st) {
  const dx_mismatch *m = &st->located;
  char what[256] = "";
  size_t len = 0;
  for (int ph = 0; ph < DX_N_PHASES; ph++)
    if (m->phase[ph].systematic && len < sizeof what)
      len += (size_t)snprintf(what + len, sizeof what - len, " %s (%.2fx, p %.2g, runs z %.1f);",
                              dx_phase_name(ph), m->phase[ph].excess, m->phase[ph].p_value, m->phase[ph].runs_z);
  for (int w = 0; w < m->n_windows && len < sizeof what; w++)
    len += (size_t)snprintf(what + len, sizeof what - len, " %.0f-%.0f s (%.2fx, p %.2g, runs z %.1f);",
                            m->window[w].t_start_s, m->window[w].t_end_s, m->window[w].excess, m->window[w].p_value,
                            m->window[w].runs_z);
  progress(st, "not adequate: chi^2 %.3fx its floor (p %.2g);%s", m->excess, m->p_value, what);
}

/* Forward rounds of named effects, each followed by backward steps, until
 * none is added; then, once, the pairs of laws (pairs.c), and the named
 * rounds again after a pair. */
static int named_rounds(dx_state *st) {
  int status = AB_OK, paired = 0;
  for (;;) {
    while (status == AB_OK && st->r->n_added < DX_MAX_ADDED && forward_named(st, &status)) {
      int keep = st->r->added[st->r->n_added - 1].index;
      while (status == AB_OK && backward(st, keep, &status)) {}
      if (status == AB_OK) dx_search_demote_containers(st, &status);
    }
    if (status != AB_OK || paired || st->located.adequate || st->r->n_added + 2 > DX_MAX_ADDED) return status;
    paired = 1;
    if (!dx_forward_pairs(st, st->r->n_added > 0, &status)) return status;
    while (status == AB_OK && backward(st, -1, &status)) {}
    if (status == AB_OK) dx_search_demote_containers(st, &status);
  }
}

static int search(dx_state *st) {
  int status = named_rounds(st);
  if (status == AB_OK && !st->located.adequate) progress_inadequate(st);
  if (status == AB_OK && st->env.o->generic && dx_challenge_unsure(st, &status)) return status;
  if (status == AB_OK && st->env.o->generic && !st->located.adequate && misfit_left(st) &&
      dx_forward_generic(st, &status)) {
    while (status == AB_OK && backward(st, -1, &status)) {}
    if (status == AB_OK) dx_search_demote_containers(st, &status);
    if (status == AB_OK && !st->located.adequate) progress_inadequate(st);
  }
  return status;
}

int dx_diagnose(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, const dx_options *o, dx_result *r) {
  double t0_s = ab_clock_s();
  memset(r, 0, sizeof *r);
  ab_measurement *m = NULL;
  int status = ab_fit_options_check(ctx, &o->fit);
  if (status == AB_OK) {
    ab_progressf(o->fit.progress, o->fit.progress_user, "preparing the recording");
    status = ab_measurement_prepare(ctx, rec, o->fit.knot_dt_s, o->fit.drive_bootstrap, &m);
  }
  if (status != AB_OK) return status;
  dx_options eff = *o; /* the fits see the nuisance parameters as base ones */
  eff.fit = with_nuisance(o);
  dx_state st = {.ctx = ctx, .env = {.design = d, .m = m, .o = &eff}, .r = r,
                 .n_threads = o->n_threads > 0 ? o->n_threads : omp_get_max_threads()};
  status = base_fit(&st, d);
  if (status == AB_OK) status = search(&st);
  r->final_fit = st.cur.fit;
  if (status == AB_OK) {
    if (r->has_generic) dx_generic_read_fit(st.cur.fit, &r->generic); /* removals refitted it */
    r->final = st.cur.stats;
    r->final_mismatch = st.located;
    dx_write_verdict(r);
  }
  ab_measurement_destroy(m);
  double t1_s = ab_clock_s();
  r->wall_time_s = t1_s - t0_s;
  if (status != AB_OK) dx_result_free(r);
  return status;
}

void dx_result_free(dx_result *r) {
  if (r->base_fit != r->final_fit) ab_fit_destroy(r->base_fit);
  ab_fit_destroy(r->final_fit);
  r->base_fit = r->final_fit = NULL;
}
