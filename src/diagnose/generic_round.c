/* generic_round.c -- the generic round of the diagnosis: every correction
 * family on the current model and on the base model without the named
 * effects, ranked by one Gauss-Newton step, the best screened, the most
 * promising fitted in full (again afresh when none reaches the floor), the
 * best significant one added. Split from select.c, which runs the rounds
 * of named effects and calls this one when they are exhausted. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <string.h>

#include "model/correction.h"
#include "search.h"

#define DX_GENERIC_FULL_FITS 3 /* correction families fitted in full after screening */
#define DX_GENERIC_ON_BASE 2   /* of those, the best on the current model refitted on the base */
#define DX_GENERIC_SCREENS 8      /* screened at most after the linear ranking */
#define DX_GENERIC_SCREENS_MIN 4  /* and at least */
#define DX_GENERIC_RANK_FACTOR 1.5 /* all whose predicted chi^2 is within this factor of the best */

/* The screened candidates that promise most (by BIC), fitted in full. */
static void refit_best_screened(dx_state *st, dx_round *round, const dx_change *ch, ab_fit **fits) {
  int order[DX_MAX_CANDIDATES], n = round->n_candidates, k = 0;
  for (int i = 0; i < n; i++) order[i] = i;
  for (int i = 1; i < n; i++) /* insertion sort by screened delta BIC, failures last */
    for (int j = i; j > 0; j--) {
      const dx_candidate *a = &round->candidate[order[j - 1]], *b = &round->candidate[order[j]];
      double da = a->fitted ? a->delta_bic : INFINITY, db = b->fitted ? b->delta_bic : INFINITY;
      if (db < da) k = order[j], order[j] = order[j - 1], order[j - 1] = k;
    }
  int top = 0;
  dx_change full[DX_GENERIC_FULL_FITS];
  dx_candidate best[DX_GENERIC_FULL_FITS];
  ab_fit *refits[DX_GENERIC_FULL_FITS] = {0};
  for (int i = 0; i < n && top < DX_GENERIC_FULL_FITS; i++) {
    const dx_candidate *c = &round->candidate[order[i]];
    if (!c->fitted || !(c->delta_bic < -st->env.o->bic_threshold)) break;
    full[top] = ch[order[i]], full[top].screen = 0, full[top].start = fits[order[i]];
    best[top] = *c;
    memset(&best[top].stats, 0, sizeof best[top].stats);
    best[top].fitted = 0;
    top++;
  }
  if (top == 0) return;
  progress(st, "fitting the %d most promising correction families in full", top);
  dx_search_fit_all(st, top, full, best, refits);
  for (int i = 0; i < top; i++) {
    int slot = -1;
    for (int j = 0; j < n; j++)
      if (ch[j].add == full[i].add && ch[j].from == full[i].from) slot = j;
    round->candidate[slot] = best[i];
    ab_fit_destroy(fits[slot]);
    fits[slot] = refits[i];
  }
}

/* The candidate fitted in full with the best delta BIC below the
 * threshold, not yet taken (of the current model's changes only, with
 * current_only), or -1. */
static int best_full_fit(const dx_state *st, const dx_round *round, const dx_change *ch, const int *taken,
                         int current_only) {
  int best = -1;
  for (int i = 0; i < round->n_candidates; i++) {
    const dx_candidate *c = &round->candidate[i];
    if (taken[i] || (current_only && ch[i].from) || !c->fitted || c->screened ||
        !(c->delta_bic < -st->env.o->bic_threshold))
      continue;
    if (best < 0 || c->delta_bic < round->candidate[best].delta_bic) best = i;
  }
  return best;
}

/* Slot of family `add` on the base model (on_base) or the current one into
 * pick[], unless it is there already or was fitted in full. */
static void pick_slot(const dx_round *round, const dx_change *ch, int add, int on_base, int *pick, int *k) {
  for (int j = 0; j < round->n_candidates; j++) {
    if ((ch[j].from != NULL) != on_base || ch[j].add != add ||
        (round->candidate[j].fitted && !round->candidate[j].screened))
      continue;
    for (int i = 0; i < *k; i++)
      if (pick[i] == j) return;
    pick[(*k)++] = j;
    return;
  }
}

/* Families whose coordinates are one on a ramp run-up (t / t_ramp =
 * Omega / Omega_nom until the nominal speed): only the time after the ramp
 * tells them apart, and on top of named effects that took a share of the
 * misfit one may fit where the other does not. A windage push on the ball
 * growing with Omega^2 (the test hook) left time best on the current model,
 * with a race eccentricity of round 1 (rotor_speed there: delta BIC -35411
 * against -61458); rotor_speed on the base model from zero reaches the
 * floor without the eccentricity. So the twin of each family refitted on
 * the base model is refitted there too; and with no named effect (the
 * current model is the base), the twin of each best family is fitted in
 * full beside it: a push on the ball growing with Omega left time fitted
 * in full at the floor, rotor_speed only screened (-65854 against
 * -305409 by BIC). */
#define DX_ON_BASE_MAX (2 * AB_N_CORR_FAMILIES) /* every family on both models, at most */
static const int ramp_twin[AB_N_CORR_FAMILIES] = {
    [AB_CORR_TIME] = AB_CORR_ROTOR_SPEED, [AB_CORR_ROTOR_SPEED] = AB_CORR_TIME,
    [AB_CORR_BETA_TIME] = AB_CORR_BETA_SPEED, [AB_CORR_BETA_SPEED] = AB_CORR_BETA_TIME};

/* The families fitted in full on the current model that did best, fitted
 * in full on the base model too (on_base), from their starts (generic_start.c)
 * on growing windows, with the ramp twin of each (ramp_twin: on the base
 * model, or with no named effect on the current one). A named
 * effect can take a share of physics it does not have: on a viscous race
 * film race_eccentricity entered first, and every family on top of it
 * stopped at 1.5 times the floor, while on the base model the families
 * ranked too close (85-87 % by the step) for slip_race to be screened
 * there; started where it ended on the current model, slip_race on the
 * base stopped at 6 times the floor, from zero it reached it. So is the
 * family of each named effect added (effects.c): a model that has the
 * effect and still misses has physics of that kind in another form. On
 * the anisotropic support the viscoelastic bushing entered first (99.99 %
 * of the misfit), then lobes and eccentricity; the families best on top of
 * them were a drift in time and a speed-dependent push, and rotor_side,
 * the bushing's family, was fitted on the base only through this rule.
 * So is the family of a named effect a look-ahead took and dropped
 * (select.c): it explained at least 90 % of the misfit and nothing named
 * completed it. On a support 5 % softer in x at 0.008 rad noise the
 * support's refit took 100 % and stopped at 1.66 times the floor (the
 * mean stiffness, not its direction); rotor_side, its family, was only
 * screened on the base model, where its 8 s window extrapolated badly
 * (delta BIC +87327), and support_law's isotropic terms were left at
 * 1.29 times the floor.
 * Replacing the named effects is then dx_search_choose()'s decision, by BIC. */
static void refit_on_base_and_twins(dx_state *st, dx_round *round, dx_change *ch, ab_fit **fits, int on_base) {
  int pick[DX_ON_BASE_MAX], k = 0, used[DX_MAX_CANDIDATES] = {0};
  for (int taken = 0; taken < DX_GENERIC_ON_BASE; taken++) {
    int best = best_full_fit(st, round, ch, used, 1);
    if (best < 0) break;
    used[best] = 1;
    if (on_base) pick_slot(round, ch, ch[best].add, 1, pick, &k);
    if (ramp_twin[ch[best].add] != AB_CORR_NONE) pick_slot(round, ch, ramp_twin[ch[best].add], on_base, pick, &k);
  }
  for (int e = 0; e < DX_N_EFFECTS; e++) {
    if (dx_effects[e].family == AB_CORR_NONE) continue;
    if (st->cur.has[e] && on_base) pick_slot(round, ch, dx_effects[e].family, 1, pick, &k);
    if (st->looked_ahead[e]) pick_slot(round, ch, dx_effects[e].family, on_base, pick, &k);
  }
  if (k == 0) return;
  dx_change full[DX_ON_BASE_MAX];
  dx_candidate c[DX_ON_BASE_MAX];
  ab_fit *refits[DX_ON_BASE_MAX] = {0};
  for (int i = 0; i < k; i++) {
    full[i] = ch[pick[i]], full[i].screen = 0;
    c[i] = round->candidate[pick[i]], c[i].fitted = 0;
  }
  if (on_base)
    progress(st, "fitting %d families on the base model too (the best on the current one, those of its named effects)", k);
  else
    progress(st, "fitting %d ramp twins of the best families in full", k);
  dx_search_race_all(st, k, NULL, full, c, refits, round);
  for (int i = 0; i < k; i++) {
    round->candidate[pick[i]] = c[i];
    ab_fit_destroy(fits[pick[i]]);
    fits[pick[i]] = refits[i];
  }
}

/* Index of the best-ranked candidate not yet taken (of one pass, or any
 * with pass < 0), or -1. */
static int best_ranked(const dx_round *round, const dx_change *ch, const int *taken, int pass) {
  int best = -1;
  for (int i = 0; i < round->n_candidates; i++) {
    const dx_candidate *c = &round->candidate[i];
    if (taken[i] || !isfinite(c->linear_rank) || (pass >= 0 && (ch[i].from != NULL) != pass)) continue;
    if (best < 0 || c->linear_rank < round->candidate[best].linear_rank) best = i;
  }
  return best;
}

/* Rank the changes by their linear gain (one run each) and screen those
 * whose predicted chi^2 is within DX_GENERIC_RANK_FACTOR of the best (a
 * short fit each): at least the best of each model changed (the current
 * one and the base without the named effects) and DX_GENERIC_SCREENS_MIN
 * in all, at most DX_GENERIC_SCREENS; the others keep only their predicted
 * gain. A family with a scanned term (generic_start.c) is screened on
 * both models whatever its rank: its step is taken at a grid point of the
 * onset, with the width at its start, and understates it more than a
 * linear family's. An unbalance jumping 6 % at 12 s of 25: on the base
 * model unbalance_step's step removed 90.3 %, the powers of t's 94.3 %
 * and rotor_harmonic's 92.4 %, and it went unscreened. A screening fit
 * costs about ten runs: screening all 18 was most of a diagnosis that
 * needs a correction. Families that act alike come close
 * in the ranking (a viscous race film: slip against the race 95.0 %,
 * against the fluid 95.4 %, three others between): the screening and the
 * full fits decide among them. */
static void screen_best_by_gain(dx_state *st, dx_round *round, dx_change *ch, ab_fit **fits) {
  int n = round->n_candidates, pick[DX_GENERIC_SCREENS], k = 0, taken[DX_MAX_CANDIDATES] = {0};
#pragma omp parallel for num_threads(st->n_threads) schedule(dynamic, 1)
  for (int i = 0; i < n; i++) dx_rank_change(&st->env, &st->cur, &ch[i], &round->candidate[i]);
  for (int pass = 0; pass < 2; pass++) {
    int i = best_ranked(round, ch, taken, pass);
    if (i >= 0) taken[i] = 1, pick[k++] = i;
  }
  for (int i = 0; i < n && k < DX_GENERIC_SCREENS; i++)
    if (!taken[i] && ch[i].has_scanned && isfinite(round->candidate[i].linear_rank)) taken[i] = 1, pick[k++] = i;
  const int none_taken[DX_MAX_CANDIDATES] = {0};
  int top = best_ranked(round, ch, none_taken, -1);
  while (k < DX_GENERIC_SCREENS) {
    int i = best_ranked(round, ch, taken, -1);
    if (i < 0) break;
    if (k >= DX_GENERIC_SCREENS_MIN &&
        round->candidate[i].linear_rank > round->candidate[top].linear_rank + log(DX_GENERIC_RANK_FACTOR))
      break;
    taken[i] = 1, pick[k++] = i;
  }
  dx_change sel_ch[DX_GENERIC_SCREENS];
  dx_candidate sel[DX_GENERIC_SCREENS];
  ab_fit *sel_fits[DX_GENERIC_SCREENS] = {0};
  for (int j = 0; j < k; j++) sel_ch[j] = ch[pick[j]], sel[j] = round->candidate[pick[j]];
  progress(st, "screening the %d correction families a Gauss-Newton step ranks best", k);
  dx_search_fit_all(st, k, sel_ch, sel, sel_fits);
  for (int j = 0; j < k; j++) round->candidate[pick[j]] = sel[j], fits[pick[j]] = sel_fits[j];
  for (int i = 0; i < n; i++)
    if (!taken[i])
      snprintf(round->candidate[i].failure, sizeof round->candidate[i].failure,
               "not screened: one Gauss-Newton step removes %.1f %% of chi^2, ranked below the best %d",
               100 * round->candidate[i].linear_gain, k);
}

/* The changes pick[0..k) fitted again afresh (from the design's values;
 * from_own_fit: with their own fits as the start), as a race against the
 * round's fits (dx_search_race_again). */
static void race_again_afresh(dx_state *st, dx_round *round, const dx_change *ch, ab_fit **fits, const int *pick,
                              int k, int from_own_fit) {
  dx_change again[DX_GENERIC_SCREENS] = {0};
  for (int j = 0; j < k; j++) {
    again[j] = ch[pick[j]], again[j].screen = 0, again[j].afresh = 1;
    if (from_own_fit) again[j].start = fits[pick[j]];
  }
  dx_search_race_again(st, round, k, pick, again, fits);
}

/* When no family fitted in full reaches the floor, the ranking and the
 * screening may both have misled: one Gauss-Newton step is a poor guide to
 * a misfit far above the floor, and the current optimum, bent to that
 * misfit, a poor start. A ball drag in slip_fluid's own square-root law
 * (the ball synchronised 2.7 s sooner) left the base fit with beta_fl 3.2
 * and the ball's mass 1.4 times their values; slip_fluid ranked at 90.9 %
 * against 97.6 % for rotor_speed, screened from there it removed 24 % of
 * the misfit, and the diagnosis ended partly explained with race
 * eccentricity and beta_speed, while one fit from the design's values
 * reached the floor (6.6 s of one thread; screened afresh, five LM steps a
 * window, it did not). So the best DX_GENERIC_SCREENS by rank not fitted
 * in full are fitted in full afresh, from the design's values, as a race
 * against the round's full fits: one that cannot win stops early. */
static void race_afresh(dx_state *st, dx_round *round, const dx_change *ch, ab_fit **fits) {
  int pick[DX_GENERIC_SCREENS], k = 0, taken[DX_MAX_CANDIDATES] = {0};
  for (int i = 0; i < round->n_candidates; i++)
    taken[i] = round->candidate[i].fitted && !round->candidate[i].screened;
  while (k < DX_GENERIC_SCREENS) {
    int i = best_ranked(round, ch, taken, -1);
    if (i < 0) break;
    taken[i] = 1, pick[k++] = i;
  }
  if (k == 0) return;
  progress(st, "no family reaches the floor: fitting the %d ranked best again from the design's values", k);
  race_again_afresh(st, round, ch, fits, pick, k, 0);
}

/* Does a family fitted in full reach the floor: no systematic phase,
 * window or whole (dx_locate), not merely chi^2 below 1.5 x the floor's
 * sum, which a model can meet while missing one stretch by far? */
static int any_at_floor(const dx_state *st, const dx_round *round, ab_fit *const *fits) {
  for (int i = 0; i < round->n_candidates; i++) {
    const dx_candidate *c = &round->candidate[i];
    if (!c->fitted || c->screened || !fits[i] || !(c->stats.chi2 <= st->env.o->adequate_excess * st->cur.floor_chi2))
      continue;
    dx_mismatch m;
    if (dx_locate(st->ctx, fits[i], st->env.o->adequate_excess, &m) == AB_OK && m.adequate) return 1;
  }
  return 0;
}

/* When no family fitted in full (from its screening, or on the base)
 * reaches the floor, the best DX_GENERIC_FULL_FITS of them are fitted again
 * afresh (dx_change.afresh: from the design's values, where the
 * screening's start may have led them astray) and the better fits kept.
 * Only then: each such fit costs 5-30 s of a thread, and they run as a
 * race against the round's full fits (their own first ones among them):
 * on a drag law far outside the library, where every run took 3-4 times
 * the steps, one of them took over 250 s to lose. Tried after the
 * screening's full fits alone, it ran on the anisotropic support (where
 * rotor_side on the base reaches the floor next) and took 214 -> 309 s;
 * tried whenever one family stopped above the floor, it added 6-22 s to
 * the out-of-library cases that end explained. */
static void refit_afresh(dx_state *st, dx_round *round, const dx_change *ch, ab_fit **fits) {
  int pick[DX_GENERIC_FULL_FITS], k = 0, taken[DX_MAX_CANDIDATES] = {0};
  while (k < DX_GENERIC_FULL_FITS) {
    int best = best_full_fit(st, round, ch, taken, 0);
    if (best < 0) break;
    taken[best] = 1, pick[k++] = best;
  }
  if (k == 0) return;
  progress(st, "no family reaches the floor: fitting the best %d again from the design's values", k);
  race_again_afresh(st, round, ch, fits, pick, k, 1);
}

/* The families of the round, other than the chosen one, that were fitted
 * in full and came within adequate_excess of their own floor: a single
 * run-up can leave two forms both near the noise (during one ramp the
 * slip, the load and the time are all functions of the rotor speed), and
 * the verdict names them beside the chosen one. */
static void note_rivals(const dx_state *st, const dx_round *round, int best, dx_generic *g) {
  const dx_candidate *chosen = &round->candidate[best];
  g->n_rivals = 0;
  for (;;) {
    int next = -1;
    for (int i = 0; i < round->n_candidates; i++) {
      const dx_candidate *c = &round->candidate[i];
      if (i == best || !c->fitted || c->screened || !c->identified || strcmp(c->effect, chosen->effect) == 0 ||
          !dx_at_floor(c, st->env.o))
        continue;
      int seen = 0;
      for (int k = 0; k < g->n_rivals; k++) seen |= strcmp(g->rival[k], c->effect) == 0;
      if (!seen && (next < 0 || c->stats.bic < round->candidate[next].stats.bic)) next = i;
    }
    if (next < 0 || g->n_rivals == DX_MAX_RIVALS) return;
    g->rival[g->n_rivals] = round->candidate[next].effect;
    g->rival_bic_above[g->n_rivals++] = round->candidate[next].stats.bic - chosen->stats.bic;
  }
}

/* Adopt candidate best of a generic round (its fit leaves fits[]); a
 * correction on the base model replaces the named effects (their BIC
 * against it: delta_bic of each removal). */
static void take_generic(dx_state *st, dx_round *round, const dx_change *ch, ab_fit **fits, int best, int *status) {
  round->chosen = best;
  dx_candidate *c = &round->candidate[best];
  if (ch[best].from) /* the base model with the correction: the named effects go */
    for (int e = 0; e < DX_N_EFFECTS; e++)
      if (st->cur.has[e]) {
        st->cur.has[e] = 0;
        int before = st->r->n_removed;
        dx_search_drop_added(st->r, e, st->cur.stats.bic - c->stats.bic);
        if (st->r->n_removed > before) st->r->removed[before].by_correction = 1;
      }
  st->cur.generic = ch[best].add;
  st->r->has_generic = 1;
  dx_generic_describe(fits[best], ch[best].add, c, &st->r->generic);
  note_rivals(st, round, best, &st->r->generic);
  dx_model_adopt(&st->cur, fits[best], st->r->base_fit);
  fits[best] = NULL;
  *status = dx_search_relocate(st);
}

/* The generic round: every correction family on the current model. */
int dx_forward_generic(dx_state *st, int *status) {
  dx_round *round = dx_search_new_round(st, DX_GENERIC);
  if (!round) return 0;
  dx_change ch[DX_MAX_CANDIDATES];
  int n = 0;
  /* Named effects added so far may only absorb part of physics they do not
   * have: each family is also tried on the base model, without them. */
  dx_model base = {0};
  dx_model_adopt(&base, st->r->base_fit, NULL);
  dx_model_set_misfit(&base, &st->r->mismatch);
  int on_base = st->r->n_added > 0;
  for (int pass = 0; pass <= on_base; pass++)
    for (int f = 1; f < AB_N_CORR_FAMILIES && n < DX_MAX_CANDIDATES; f++) {
      dx_candidate *c = &round->candidate[n];
      c->effect = corr_families[f].name;
      c->signature = pass ? "on the base model, without the named effects" : corr_families[f].interpretation;
      c->kind = DX_GENERIC, c->index = f;
      ch[n++] = (dx_change){.kind = DX_GENERIC, .add = f, .remove = -1, .screen = 1, .from = pass ? &base : NULL};
    }
  round->n_candidates = n;
  progress(st, "round %d: no named effect reaches the noise floor; ranking %d correction families",
           st->r->n_rounds, n);
  ab_fit *fits[DX_MAX_CANDIDATES] = {0};
  screen_best_by_gain(st, round, ch, fits);
  refit_best_screened(st, round, ch, fits);
  refit_on_base_and_twins(st, round, ch, fits, on_base);
  if (!any_at_floor(st, round, fits)) refit_afresh(st, round, ch, fits);
  if (!any_at_floor(st, round, fits)) race_afresh(st, round, ch, fits);
  int best = dx_search_choose(st, round);
  if (best >= 0) take_generic(st, round, ch, fits, best, status);
  for (int i = 0; i < n; i++) ab_fit_destroy(fits[i]);
  base.fit = NULL; /* borrowed */
  return best >= 0;
}

/* Does the current model hold a named effect whose size the recording does
 * not show (dx_size_unsure_in; not one taken by a likelihood ratio over the
 * effect it contains, whose presence that ratio shows)? */
static int holds_unsure(const dx_state *st) {
  dx_unsure u;
  for (int i = 0; i < st->r->n_added; i++)
    if (!st->r->added[i].size_by_lr && dx_size_unsure_in(st->cur.fit, &st->r->added[i], &u)) return 1;
  return 0;
}

/* Is the model adequate only at the edge of the floor's spread (its whole
 * chi^2 improbable at DX_CHALLENGE_P, though no phase or window reaches
 * the systematic test's 1e-4)? A correct model lands there one time in a
 * hundred; named effects standing in for physics they do not have land
 * there often. An unbalance shrinking 10 % during the run was taken by a
 * race eccentricity and race lobes at 1.49 times the floor (p 1.1e-4,
 * RMS psi 0.0046 rad for a noise of 0.004). */
#define DX_CHALLENGE_P 0.01
static int at_floor_edge(const dx_state *st) {
  return st->r->n_added > 0 && st->located.p_value < DX_CHALLENGE_P;
}

/* A named effect whose size stays within two standard errors of zero may
 * be standing in for physics it does not have. On the washer-like rig a
 * dry friction of 0.2 N in the rotor's bearing was taken by a viscoelastic
 * bushing of 2157 +- 1700 N/m (trading against the ball's mass at 0.85),
 * at the floor only because positioning's floor holds the geometry's
 * tolerance; support_law on the base model reaches the floor with a BIC
 * lower by 109. So a model at its floor that holds such an effect is
 * challenged: every family is ranked on the base model by its
 * Gauss-Newton step, the best DX_GENERIC_FULL_FITS are fitted in full on
 * it as a race against the current model (one whose window already costs
 * more than the whole current model stops there), and the best that
 * reaches the floor with a BIC lower by more than the threshold replaces
 * the named effects. The same challenge meets a model at the edge of its
 * floor (at_floor_edge). */
int dx_challenge_unsure(dx_state *st, int *status) {
  int unsure = holds_unsure(st);
  if (!st->located.adequate || !(unsure || at_floor_edge(st))) return 0;
  dx_round *round = dx_search_new_round(st, DX_GENERIC);
  if (!round) return 0;
  dx_model base = {0};
  dx_model_adopt(&base, st->r->base_fit, NULL);
  dx_model_set_misfit(&base, &st->r->mismatch);
  dx_change ch[DX_MAX_CANDIDATES];
  int n = 0;
  const char *why = unsure ? "on the base model, challenging an effect of unsure size"
                           : "on the base model, challenging named effects at the edge of the floor";
  for (int f = 1; f < AB_N_CORR_FAMILIES && n < DX_MAX_CANDIDATES; f++, n++) {
    dx_candidate *c = &round->candidate[n];
    c->effect = corr_families[f].name, c->signature = why;
    c->kind = DX_GENERIC, c->index = f;
    ch[n] = (dx_change){.kind = DX_GENERIC, .add = f, .remove = -1, .from = &base};
  }
  round->n_candidates = n;
  if (unsure)
    progress(st, "round %d: an added effect's size is unsure; %d correction families on the base model challenge it",
             st->r->n_rounds, n);
  else
    progress(st, "round %d: the model is at the edge of its floor (p %.2g); %d correction families on the base "
                 "model challenge its named effects", st->r->n_rounds, st->located.p_value, n);
#pragma omp parallel for num_threads(st->n_threads) schedule(dynamic, 1)
  for (int i = 0; i < n; i++) dx_rank_change(&st->env, &st->cur, &ch[i], &round->candidate[i]);
  int pick[DX_GENERIC_FULL_FITS], k = 0, taken[DX_MAX_CANDIDATES] = {0};
  for (int i; k < DX_GENERIC_FULL_FITS && (i = best_ranked(round, ch, taken, -1)) >= 0;) taken[i] = 1, pick[k++] = i;
  dx_change sel_ch[DX_GENERIC_FULL_FITS];
  dx_candidate sel[DX_GENERIC_FULL_FITS];
  ab_fit *sel_fits[DX_GENERIC_FULL_FITS] = {0}, *fits[DX_MAX_CANDIDATES] = {0};
  for (int j = 0; j < k; j++) sel_ch[j] = ch[pick[j]], sel[j] = round->candidate[pick[j]];
  dx_search_race_all(st, k, NULL, sel_ch, sel, sel_fits, NULL);
  int best = -1;
  for (int j = 0; j < k; j++) {
    round->candidate[pick[j]] = sel[j], fits[pick[j]] = sel_fits[j];
    dx_mismatch m;
    if (sel[j].fitted && sel[j].identified && sel[j].stats.bic < st->cur.stats.bic - st->env.o->bic_threshold &&
        (best < 0 || sel[j].stats.bic < round->candidate[best].stats.bic) &&
        dx_locate(st->ctx, sel_fits[j], st->env.o->adequate_excess, &m) == AB_OK && m.adequate)
      best = pick[j];
  }
  for (int i = 0; i < n; i++)
    if (!taken[i])
      snprintf(round->candidate[i].failure, sizeof round->candidate[i].failure, "not fitted: ranked below the best %d",
               k);
  if (best >= 0) take_generic(st, round, ch, fits, best, status);
  for (int i = 0; i < n; i++) ab_fit_destroy(fits[i]);
  base.fit = NULL; /* borrowed */
  return best >= 0;
}
