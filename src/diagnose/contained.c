/* contained.c -- an effect that contains another (static rolling friction
 * contains rolling friction) is tried again as that other one once its
 * extra size no longer holds: the backward step of select.c takes effects
 * out, this one takes a container back to what it contains.
 *
 * Why: a container can enter for another effect's misfit. On a race
 * eccentricity (49 um) with rolling friction (mu_r 1.04e-3) at 0.008 rad,
 * static rolling friction entered first with mu_s 0.00249 +- 7e-6, the
 * eccentricity next (48.6 +- 0.7 um), and with both in mu_s came out at
 * 0.00085 +- 0.00022, below mu_r: no break-away peak at all, and still
 * named. */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "search.h"

/* The current fit's values of effect e's parameters as a candidate, for
 * its size test (dx_effect.size_ok). */
static void as_now(const ab_fit *fit, dx_candidate *c) {
  memset(c, 0, sizeof *c);
  c->n_params = ab_fit_n_params(fit);
  for (int j = 0; j < c->n_params; j++) {
    snprintf(c->param_name[j], sizeof c->param_name[j], "%s", ab_fit_param_name(fit, j));
    c->param_value[j] = ab_fit_value(fit, j);
    c->param_stderr[j] = ab_fit_stderr(fit, j);
  }
}

/* Does the current model, with container e, beat the model with the
 * contained effect in its place (fit `inner`) as an effect beats a model:
 * BIC lower by more than the threshold and their likelihood ratio below
 * p_threshold? */
static int container_holds(const dx_state *st, const dx_candidate *inner) {
  const dx_options *o = st->env.o;
  int df = st->cur.stats.n_params - inner->stats.n_params;
  if (!inner->fitted) return 1;
  if (!(st->cur.stats.bic < inner->stats.bic - o->bic_threshold) || df <= 0) return 0;
  return gsl_cdf_chisq_Q(fmax(inner->stats.chi2 - st->cur.stats.chi2, 0), df) < o->p_threshold;
}

/* Container e of the current model, whose size test fails at its current
 * values, replaced by the effect it contains (fitted from the current
 * values) unless it holds against it. Returns 1 if it was replaced. */
static int demote_one(dx_state *st, int e, int *status) {
  int inner = dx_effect_index(dx_effects[e].contains), slot = dx_search_added_slot(st->r, e);
  dx_candidate now;
  as_now(st->cur.fit, &now);
  if (inner < 0 || slot < 0 || !dx_effects[e].size_ok || dx_effects[e].size_ok(&now, st->env.o->magnitude_sigmas))
    return 0;
  progress(st, "%s's size no longer holds: fitting %s in its place", dx_effects[e].name, dx_effects[inner].name);
  dx_change ch = {.kind = DX_NAMED, .add = inner, .remove = e, .start = st->cur.fit};
  dx_candidate c;
  memset(&c, 0, sizeof c);
  c.effect = dx_effects[inner].name, c.signature = dx_effects[inner].signature;
  c.kind = DX_NAMED, c.index = inner;
  ab_fit *fit = NULL;
  dx_search_fit_all(st, 1, &ch, &c, &fit);
  if (!fit || container_holds(st, &c)) {
    ab_fit_destroy(fit);
    return 0;
  }
  /* as added: what the container gained when it entered, and the swap */
  double swap_bic = c.stats.bic - st->cur.stats.bic;
  c.delta_bic = st->r->added[slot].delta_bic + swap_bic;
  c.share_explained = st->r->added[slot].share_explained;
  st->cur.has[e] = 0, st->cur.has[inner] = 1;
  st->retired[inner] = 1;
  dx_search_drop_added(st->r, e, -swap_bic);
  if (st->r->n_added < DX_MAX_ADDED) st->r->added[st->r->n_added++] = c;
  dx_model_adopt(&st->cur, fit, st->r->base_fit);
  *status = dx_search_relocate(st);
  return 1;
}

int dx_search_demote_containers(dx_state *st, int *status) {
  for (int e = 0; e < DX_N_EFFECTS && *status == AB_OK; e++)
    if (st->cur.has[e] && dx_effects[e].contains && demote_one(st, e, status)) return 1;
  return 0;
}
