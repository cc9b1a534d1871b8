/* candidate.c -- one alternative to the current model, fitted: with a named
 * effect switched on, with a correction family, or without an effect that
 * was added before.
 *
 * Every candidate is fitted to its global optimum as far as the table
 * allows: a scan first where the effect lists one, the local fit from the
 * scan's best point, a check that the fit did not end worse than that
 * point (else it is refitted on the whole recording from there, where
 * Levenberg-Marquardt can only go down), and a refit with the bounds
 * re-centred where a parameter ended on an arbitrary bound (the factor 50
 * around its start). A parameter still on such a bound is not identified.
 * Whether it is significant is judge.c's rule.
 */
#include <gsl/gsl_cdf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <limits.h>
#include <math.h>

#include "core/ctx.h"
#include "core/design.h"
#include "diagnose.h"
#include "model/correction.h"

#define CANDIDATE_HORIZON_S 12.0 /* first window of a candidate's fit */

/* 1/2 chi^2 of a fit's psi residuals (every ball) over t <= horizon. */
static double cost_until(const ab_fit *fit, double horizon) {
  const double *t = ab_fit_series(fit, AB_FS_T), *chi2 = ab_fit_series(fit, AB_FS_PSI_CHI2);
  double cost = 0;
  for (size_t i = 0; i < ab_fit_n_series(fit) && t[i] <= horizon; i++)
    if (isfinite(chi2[i])) cost += 0.5 * chi2[i];
  return cost;
}

/* ---- the parameter list ---- */

typedef struct plist {
  int n;
  char name[AB_FIT_MAX_PARAMS][64];
} plist;

static int plist_find(const plist *p, const char *name) {
  for (int j = 0; j < p->n; j++)
    if (strcmp(p->name[j], name) == 0) return j;
  return -1;
}
static void plist_add(plist *p, const char *name) {
  if (name && plist_find(p, name) < 0 && p->n < AB_FIT_MAX_PARAMS) snprintf(p->name[p->n++], 64, "%s", name);
}
static void plist_drop(plist *p, const char *name) {
  int j = name ? plist_find(p, name) : -1;
  if (j < 0) return;
  memmove(p->name[j], p->name[j + 1], (size_t)(p->n - j - 1) * sizeof p->name[0]);
  p->n--;
}
static void plist_drop_prefix(plist *p, const char *prefix) {
  for (int j = p->n - 1; j >= 0; j--)
    if (strncmp(p->name[j], prefix, strlen(prefix)) == 0) plist_drop(p, p->name[j]);
}

/* ---- building the candidate's design ---- */

static int copy_key(ab_ctx *ctx, ab_design *d, const ab_design *from, const char *key) {
  int id = des_key_id(key);
  if (id < 0) return ab_fail(ctx, AB_ERR_SCHEMA, "diagnosis: no key '%s'", key);
  d->value[id] = from->value[id];
  return AB_OK;
}

static int switch_on(ab_ctx *ctx, ab_design *d, const dx_effect *e, plist *p) {
  int s = e->start ? e->start(ctx, d) : AB_OK;
  for (int k = 0; k < 3 && e->sets[k].key && s == AB_OK; k++) s = ab_design_set(ctx, d, e->sets[k].key, e->sets[k].value);
  for (int k = 0; k < 2; k++) plist_drop(p, e->drops[k]);
  for (int k = 0; k < 3; k++) plist_add(p, dx_effect_param(e, d, k));
  return s;
}

/* Back to the diagnosed design's law for everything e set; the parameters
 * it had dropped come back if the diagnosis fits them. */
static int switch_off(const dx_env *env, ab_ctx *ctx, ab_design *d, const dx_effect *e, plist *p) {
  int s = AB_OK;
  for (int k = 0; k < 3 && e->sets[k].key && s == AB_OK; k++) s = copy_key(ctx, d, env->design, e->sets[k].key);
  for (int k = 0; k < 3 && e->params[k]; k++) {
    const char *key = dx_effect_param(e, env->design, k);
    if (s == AB_OK) s = copy_key(ctx, d, env->design, key);
    plist_drop(p, key);
  }
  /* an effect the design has on dropped nothing: its values were refitted */
  int refitted = e->refit_name && dx_effect_on(ctx, env->design, (int)(e - dx_effects)) == 1;
  for (int k = 0; k < 2 && e->drops[k] && !refitted; k++)
    for (int j = 0; j < env->o->fit.n_params; j++)
      if (strcmp(env->o->fit.params[j], e->drops[k]) == 0) plist_add(p, e->drops[k]);
  return s;
}

/* The values of an effect the design has on join the fit, as they are. */
static void free_values(const dx_effect *e, const ab_design *d, plist *p) {
  for (int k = 0; k < 3; k++) plist_add(p, dx_effect_param(e, d, k));
}

static int generic_on(ab_ctx *ctx, ab_design *d, const dx_change *ch, plist *p) {
  int s = ab_design_set(ctx, d, "correction.family", corr_families[ch->add].name);
  if (s == AB_OK) s = dx_generic_start(ctx, d, ch->add, ch);
  for (int j = 0; j < corr_families[ch->add].n_terms; j++) {
    char key[32];
    dx_correction_key(j, key, sizeof key);
    plist_add(p, key);
  }
  return s;
}

static int generic_off(ab_ctx *ctx, ab_design *d, plist *p) {
  plist_drop_prefix(p, "correction.");
  return ab_design_set(ctx, d, "correction.family", "none");
}

/* ---- fitting it ---- */

static ab_fit_options change_options(const dx_env *env, const dx_change *ch, const dx_model *current) {
  ab_fit_options fo = env->o->fit;
  fo.progress = NULL;
  /* Each candidate starts where the current model ended: bounded around
   * the start, beta_fl crept by 50 a fit (0.00072 to 4500 by the generic
   * round of a drag law outside the library) and every run took 3-4 times
   * the steps. */
  fo.bounds_design = env->design;
  /* every replicate of the base: the adopted candidate's floor and its
   * spread judge the final model (on rolling friction the 1-4 s window's
   * largest drive share lay in replicates 18-22) */
  fo.n_threads = 1;        /* candidates run in parallel, one a thread */
  const dx_effect *e = ch->kind == DX_NAMED && ch->add >= 0 ? &dx_effects[ch->add] : NULL;
  /* Near its floor the current model fits nearly everything: whatever is
   * still missing is small, and the current optimum is next to the
   * candidate's whatever its law (on the bushing recording, after the
   * bushing, race lobes, then fitted afresh, took 14 s of one thread to a
   * delta BIC of +7.5; from their scan's point 5 s, +7.0) */
  int near_floor = current->stats.chi2 <= env->o->adequate_excess * current->floor_chi2;
  if (e && e->fresh && (!ch->refit || !e->applicable) && !near_floor) {
    /* A different law (drag, friction, spin-up) leaves the base
     * parameters far from the candidate's optimum: fit it as afresh, from
     * the acceleration phase on, with the base fit's starts and a beam of
     * two. */
    fo.beam = 2;
    fo.max_iterations = 20;
  } else {
    /* Next to the current optimum the first window can be longer; friction
     * and race effects show from the positioning phase on, so it grows in
     * steps. The scan has found the start: one is enough. */
    fo.first_horizon_s = CANDIDATE_HORIZON_S;
    fo.max_iterations = ch->kind == DX_GENERIC ? 20 : 12;
    fo.beam = 1;
    fo.n_starts = 1;
  }
  /* A candidate that fits the first window far worse than the current
   * model does cannot win on the whole recording: stop it there. A
   * removal is a question, not a competitor: it always runs. */
  fo.abandon_cost = ch->remove >= 0 || ch->remove_generic ? 0 : 3 * cost_until(current->fit, fo.first_horizon_s) + 50;
  if (ch->start) {
    /* from a screened fit that already reached the whole recording: one
     * stage there */
    fo.first_horizon_s = 0;
    fo.abandon_cost = 0;
  }
  if (ch->screen) {
    /* Ranking only: a few Levenberg-Marquardt steps per window on windows
     * doubling to the whole recording, from the current model (the
     * correction starts at 0, where the model is the current one), no
     * bootstrap. The windows matter: a support 15 % stiffer in x moves the
     * critical-speed passage so far that LM on the whole recording at once
     * made no progress from 0 in 12 steps (RMS psi 0.448 rad), while a
     * family whose windows' optima extrapolate badly ends worse than it
     * started and is refitted on the whole recording (dx_fit_change).
     * Five steps a window, not ten: the same families won on the eight
     * out-of-library cases, in 710 s instead of 838 s (the full fits go on
     * from where the screening stopped). */
    fo.first_horizon_s = 8;
    fo.horizon_growth = 2;
    fo.max_iterations = 5;
    fo.drive_bootstrap = 0;
    fo.abandon_cost = 0;
  }
  return fo;
}

static int run_fit(ab_ctx *ctx, const dx_env *env, const ab_design *d, const plist *p, const ab_fit_options *base,
                   ab_fit **out) {
  ab_fit_options fo = *base;
  fo.n_params = p->n;
  for (int j = 0; j < p->n; j++) fo.params[j] = p->name[j];
  return ab_fit_run_prepared(ctx, d, env->m, &fo, out);
}

static int on_arbitrary_bound(const ab_fit *f, int j) {
  if (!ab_fit_at_bound(f, j)) return 0;
  int key = des_key_id(ab_fit_param_name(f, j));
  double v = ab_fit_value(f, j);
  return key < 0 || !(fabs(v - ab_keys[key].lo) <= 1e-9 * fmax(1, fabs(v)) ||
                      fabs(v - ab_keys[key].hi) <= 1e-9 * fmax(1, fabs(v)));
}

static int any_arbitrary_bound(const ab_fit *f) {
  for (int j = 0; j < ab_fit_n_params(f); j++)
    if (on_arbitrary_bound(f, j)) return 1;
  return 0;
}

static double final_cost(const ab_fit *f) {
  ab_fit_summary s;
  return ab_fit_get_summary(f, &s) == AB_OK ? s.cost_final : NAN;
}

/* Refit from the design `from` (the scan's best point, the fit's own end
 * point, or the model's optimum) on the whole recording, where LM only
 * goes down, with the bounds re-centred on it; the refit replaces *f if it
 * runs and, with only_if_better, ends with a lower cost. */
static int refit_from(ab_ctx *ctx, const dx_env *env, const plist *p, const ab_fit_options *fo,
                      const ab_design *from, int only_if_better, ab_fit **f) {
  ab_fit_options again = *fo;
  again.first_horizon_s = 0, again.n_starts = 1, again.beam = 1, again.abandon_cost = 0;
  again.bounds_design = NULL; /* re-centred on `from` */
  dx_race_rearm(&again);
  ab_fit *g = NULL;
  int status = run_fit(ctx, env, from, p, &again, &g);
  if (status == AB_OK && (!only_if_better || final_cost(g) < final_cost(*f))) {
    ab_fit_destroy(*f);
    *f = g;
  } else {
    ab_fit_destroy(g);
  }
  /* the repair could not win the race, so neither can the candidate */
  if (status != AB_OK && dx_race_stopped(&again)) return status;
  ab_ctx_clear(ctx);
  return AB_OK;
}

/* A candidate's fit must not end worse than its own scan (or be missing),
 * on an arbitrary bound, or worse than the model it extends: each is a
 * refit. */
static int repair(ab_ctx *ctx, const dx_env *env, const dx_change *ch, const dx_candidate *c, const plist *p,
                  const ab_fit_options *fo, const ab_design *d, const dx_model *from, ab_fit **f) {
  double horizon = c->scan_horizon_s > 0 ? c->scan_horizon_s : INFINITY;
  int s = AB_OK;
  /* no fit at all (the race stopped it) is worse than the scan too */
  if (isfinite(c->scan_cost) && (!*f || cost_until(*f, horizon) > c->scan_cost)) s = refit_from(ctx, env, p, fo, d, 0, f);
  if (s == AB_OK && !*f) s = ab_fail(ctx, AB_ERR_FIT, "abandoned: the fit from its scan's point failed or cannot win");
  if (s == AB_OK && !ch->screen && any_arbitrary_bound(*f)) s = refit_from(ctx, env, p, fo, ab_fit_design(*f), 0, f);
  /* A fit on growing windows can end worse than the model it extends (a
   * law fitted afresh in another valley; a correction whose windows'
   * optima extrapolate turns off), and such a candidate is not tried
   * again: then it is also fitted on the whole recording from that
   * model's optimum with the change made (the design built above, where
   * LM only goes down), and the better fit kept. */
  if (s == AB_OK && ch->add >= 0 && final_cost(*f) > final_cost(from->fit)) s = refit_from(ctx, env, p, fo, d, 1, f);
  return s;
}

/* A change fitted afresh (dx_change.afresh): from the design's values of
 * the base parameters, a correction at 0 and a named effect at its scan's
 * point, on growing windows, one start, as the user would fit it. The screening starts at the current
 * model's optimum, which a model that misses has bent to the misfit: on a
 * hardening support (5 % at 1 mm) support_law from the screening ended 646
 * times the floor with damping and friction terms compensating; one start
 * from the design's values reached the floor in 5.5 s of one thread with
 * the true cubic term. */
static int run_afresh(ab_ctx *ctx, const dx_env *env, const plist *p, const ab_fit_options *fo, const ab_design *d,
                      ab_fit **f) {
  ab_design *fresh = NULL;
  int s = ab_design_copy(ctx, d, &fresh);
  const ab_fit_options *base = &env->o->fit;
  for (int j = 0; s == AB_OK && j < base->n_params; j++) s = copy_key(ctx, fresh, env->design, base->params[j]);
  for (int j = 0; s == AB_OK && j < p->n; j++)
    if (strncmp(p->name[j], "correction.", 11) == 0) s = ab_design_set_number(ctx, fresh, p->name[j], 0.0);
  ab_fit_options again = *fo;
  again.first_horizon_s = base->first_horizon_s, again.horizon_growth = base->horizon_growth;
  again.max_iterations = base->max_iterations, again.n_starts = 1, again.beam = 1, again.abandon_cost = 0;
  if (s == AB_OK) s = run_fit(ctx, env, fresh, p, &again, f);
  ab_design_destroy(fresh);
  return s;
}

void dx_describe(const dx_model *current, const dx_change *ch, const ab_fit *f, dx_candidate *c) {
  const dx_effect *e = ch->kind == DX_NAMED && ch->add >= 0 ? &dx_effects[ch->add] : NULL;
  c->kind = ch->kind;
  c->index = ch->add;
  c->fitted = 1;
  dx_model_stats_of(f, &c->stats);
  c->delta_bic = c->stats.bic - current->stats.bic;
  int df = c->stats.n_params - current->stats.n_params;
  double gain = current->stats.chi2 - c->stats.chi2;
  /* a refit is the current model at other values: nested */
  int nested = (e && (e->nested || ch->refit)) || (ch->kind == DX_GENERIC && ch->add >= 0);
  c->lr_p_value = nested && df > 0 ? gsl_cdf_chisq_Q(fmax(gain, 0), df) : NAN;
  c->share_explained = dx_share_explained(current, c->stats.chi2);
  c->n_params = ab_fit_n_params(f);
  c->identified = !any_arbitrary_bound(f);
  if (ch->kind == DX_GENERIC && !dx_generic_form_ok(ch->add, f, c->failure, sizeof c->failure)) c->identified = 0;
  c->magnitude = -1;
  c->magnitude_origin = 0;
  c->floor_chi2 = dx_floor_chi2(f);
  if (!isfinite(c->floor_chi2)) c->floor_chi2 = current->floor_chi2;
  c->refit = ch->refit;
  /* a refit's size is how far its first value moved from the design's */
  int size_at = e ? (e->size >= 0 ? e->size : ch->refit ? 0 : -1) : -1;
  const char *size_key = size_at >= 0 ? dx_effect_param(e, ab_fit_design(f), size_at) : NULL;
  double best_z = -1;
  for (int j = 0; j < c->n_params; j++) {
    const char *name = ab_fit_param_name(f, j);
    snprintf(c->param_name[j], sizeof c->param_name[j], "%s", name);
    c->param_value[j] = ab_fit_value(f, j);
    c->param_stderr[j] = ab_fit_stderr(f, j);
    c->param_at_bound[j] = ab_fit_at_bound(f, j);
    if (size_key && strcmp(name, size_key) == 0) {
      c->magnitude = j;
      if (ch->refit) c->magnitude_origin = ab_fit_design(current->fit)->value[des_key_id(name)];
    }
    /* a refit of several values: the one that moved most */
    if (e && e->size_any && ch->refit && c->magnitude >= 0 && j != c->magnitude && dx_effect_has_param(e, name)) {
      double origin = ab_fit_design(current->fit)->value[des_key_id(name)];
      double z = fabs(c->param_value[j] - origin) / c->param_stderr[j];
      double z_now = dx_size_moved(c) / c->param_stderr[c->magnitude];
      if (z > z_now) c->magnitude = j, c->magnitude_origin = origin;
    }
    /* a correction's size: its clearest coefficient */
    double z = fabs(c->param_value[j] / c->param_stderr[j]);
    if (ch->kind == DX_GENERIC && strncmp(name, "correction.", 11) == 0 && z > best_z) best_z = z, c->magnitude = j;
  }
  if (isfinite(c->scan_cost)) c->fit_cost = cost_until(f, c->scan_horizon_s > 0 ? c->scan_horizon_s : INFINITY);
  c->joint_z = ch->kind == DX_GENERIC ? dx_correction_joint_z(f) : NAN;
}

/* The design and parameter list of the change. */
static int build_change(const dx_env *env, ab_ctx *ctx, const dx_model *current, const dx_change *ch,
                        ab_design *d, plist *p, dx_candidate *c, ab_design **alt, int *n_alt) {
  p->n = current->n_params;
  for (int j = 0; j < p->n; j++) snprintf(p->name[j], 64, "%s", current->params[j]);
  int s = AB_OK;
  if (ch->remove >= 0) s = switch_off(env, ctx, d, &dx_effects[ch->remove], p);
  if (s == AB_OK && ch->remove_generic) s = generic_off(ctx, d, p);
  if (s == AB_OK && ch->add >= 0 && ch->kind == DX_GENERIC) s = generic_on(ctx, d, ch, p);
  if (s == AB_OK && ch->add >= 0 && ch->kind == DX_NAMED) {
    const dx_effect *e = &dx_effects[ch->add];
    /* A refit starts at the design's values, the current optimum, where
     * LM only goes down: a grid point there could be worse than the model
     * it extends (on the bushing recording the wall law's kappa from its
     * scan ended 3x worse on the scan's window than the scan) */
    if (ch->refit) free_values(e, d, p);
    else s = switch_on(ctx, d, e, p);
    /* a pair's second effect is on before the first's scan */
    if (s == AB_OK && ch->also && ch->also_refit) free_values(ch->also, d, p);
    else if (s == AB_OK && ch->also) s = switch_on(ctx, d, ch->also, p);
    c->scan_horizon_s = e->scan_horizon_s;
    if (s == AB_OK && !ch->refit && !ch->start) { /* a start needs no scan */
      dx_scan_params sp = {.n = p->n};
      for (int j = 0; j < p->n; j++) sp.names[j] = p->name[j];
      c->scan_cost = dx_scan(env, e, ctx, d, &sp, alt, n_alt);
    }
  }
  /* the start's values of the parameters this change fits (a value it
   * fixes stays the design's), after the effect is on: a contained effect
   * in its container's place starts from the container's values */
  for (int j = 0; s == AB_OK && ch->start && j < ab_fit_n_params(ch->start); j++)
    if (plist_find(p, ab_fit_param_name(ch->start, j)) >= 0)
      s = ab_design_set_number(ctx, d, ab_fit_param_name(ch->start, j), ab_fit_value(ch->start, j));
  return s;
}

/* A fit that needs no rescue: within 20 % of the current model's floor. */
static int needs_rescue(const dx_model *current, const ab_fit *f) {
  return !f || 2 * final_cost(f) > 1.2 * current->floor_chi2;
}

/* A fit made, with what take_better needs of it: its status and failure,
 * and whether the race stopped it. */
typedef struct fit_outcome {
  ab_fit *f;
  int status, stopped;
  char why[256];
} fit_outcome;

/* Keep the better of *f and r's fit (which it takes or destroys); the
 * race entry holds whether r was stopped, ctx r's failure while nothing
 * has run. Returns the status of what *f now holds. */
static int take_better(ab_ctx *ctx, const ab_fit_options *fo, fit_outcome *r, int status, ab_fit **f) {
  if (dx_race_entry_of(fo)) dx_race_entry_of(fo)->stopped = r->stopped;
  if (r->status == AB_OK && (!*f || final_cost(r->f) < final_cost(*f))) {
    ab_fit_destroy(*f);
    *f = r->f, r->f = NULL;
    status = AB_OK;
  } else if (r->status != AB_OK && status != AB_OK) {
    ab_fail(ctx, r->status, "%s", r->why);
  }
  ab_fit_destroy(r->f);
  r->f = NULL;
  if (status == AB_OK) ab_ctx_clear(ctx);
  return status;
}

/* Keep the better of *f and the fit from `from`. */
static int keep_better(ab_ctx *ctx, const dx_env *env, const plist *p, const ab_fit_options *fo,
                       const ab_design *from, int status, ab_fit **f) {
  dx_race_rearm(fo);
  fit_outcome r = {0};
  r.status = run_fit(ctx, env, from, p, fo, &r.f);
  r.stopped = dx_race_stopped(fo);
  snprintf(r.why, sizeof r.why, "%s", ab_ctx_errmsg(ctx));
  return take_better(ctx, fo, &r, status, f);
}

/* One value of the axis fitted afresh, as an OpenMP task: its own context
 * and its own race entry, which also stops it once an earlier value has
 * needed no rescue. */

static void fit_order_afresh(const dx_env *env, const dx_model *current, const plist *p, const ab_fit_options *fo,
                             const ab_design *from, int value, int *first_rescued, fit_outcome *out) {
  ab_fit_options mine = *fo;
  dx_race_entry entry = {0};
  if (dx_race_entry_of(fo)) entry = *dx_race_entry_of(fo);
  entry.stopped = 0, entry.value = value, entry.first_rescued = first_rescued;
  mine.stage_check = dx_race_stage_check, mine.stage_check_user = &entry;
  out->f = NULL, out->stopped = 1;
  int first;
#pragma omp atomic read
  first = *first_rescued;
  snprintf(out->why, sizeof out->why, "abandoned: an earlier value needed no rescue");
  out->status = AB_ERR_FIT;
  if (first < value) return;
  ab_ctx *ctx = ab_ctx_create();
  out->status = ctx ? run_afresh(ctx, env, p, &mine, from, &out->f) : AB_ERR_NOMEM;
  snprintf(out->why, sizeof out->why, "%s", ctx ? ab_ctx_errmsg(ctx) : "out of memory");
  out->stopped = entry.stopped;
  ab_ctx_destroy(ctx);
  if (out->status == AB_OK && !needs_rescue(current, out->f)) {
#pragma omp critical(dx_first_rescued)
    if (value < *first_rescued) {
#pragma omp atomic write
      *first_rescued = value;
    }
  }
}

/* Every value afresh, the scan's best first, until one needs no rescue.
 * A round's rescue pass races one or two lobe candidates on a team of
 * threads, so the values are fitted as tasks (a thread that waits at the
 * race's barrier takes them), and a value stops once an earlier one needed
 * no rescue; they are then taken in their order as one after another would
 * be, so the fit is the same as fitted one by one (the pass took 9-10 s of
 * one thread on the strong slip_fluid drag, twice). */
static int fit_orders_afresh(ab_ctx *ctx, const dx_env *env, const dx_model *current, const plist *p,
                             const ab_fit_options *fo, const ab_design *first, ab_design *const *alt, int n_alt,
                             int status, ab_fit **f) {
  const ab_design *value[DX_MAX_ALTERNATIVES + 1] = {first};
  for (int k = 0; k < n_alt; k++) value[k + 1] = alt[k];
  int n = n_alt + 1, first_rescued = INT_MAX;
  fit_outcome r[DX_MAX_ALTERNATIVES + 1];
  for (int k = 0; k < n; k++) {
#pragma omp task default(none) shared(env, current, p, fo, value, r, first_rescued) firstprivate(k)
    fit_order_afresh(env, current, p, fo, value[k], k, &first_rescued, &r[k]);
  }
#pragma omp taskwait
  for (int k = 0; k < n; k++) {
    if (needs_rescue(current, *f)) status = take_better(ctx, fo, &r[k], status, f);
    ab_fit_destroy(r[k].f);
  }
  return status;
}

/* On an axis the fit does not move (a lobe order) the fit from the scan's
 * best (first) may sit on the wrong value. A first fit that stops short of
 * the floor, or that the race stopped, is rescued by the scan's best other
 * value (alt[0]), fitted locally. With orders_afresh (a second pass of the
 * round, select.c) every value is fitted afresh instead (fit_orders_afresh),
 * from the design's values of the base parameters on windows from the start,
 * the scan's best first and the others in its ranking, until one needs no
 * rescue: the current model's values may be bent by what it lacks. On a
 * washer-like rig with 40 um of three lobes the base fit had put the
 * unbalance at 2521 g mm (design and truth 4000) and the ball at 19.6 g
 * (22); from there order 3 stopped at 220 times the floor and order 4
 * reached 2.4 times and was named, while afresh order 3 reached the floor
 * (40.03 um) in 3.8 s of one thread. Returns the status of what *f now
 * holds. */
static int try_other_orders(ab_ctx *ctx, const dx_env *env, const dx_model *current, const plist *p,
                            const ab_fit_options *fo, const ab_design *first, ab_design *const *alt, int n_alt,
                            int orders_afresh, int status, ab_fit **f) {
  if (!orders_afresh) {
    int wanted = status == AB_OK ? needs_rescue(current, *f) : dx_race_stopped(fo);
    return n_alt > 0 && wanted ? keep_better(ctx, env, p, fo, alt[0], status, f) : status;
  }
  return fit_orders_afresh(ctx, env, current, p, fo, first, alt, n_alt, status, f);
}

void dx_fit_change(const dx_env *env, const dx_model *current, const dx_change *ch, dx_candidate *c, ab_fit **out) {
  *out = NULL;
  c->scan_cost = c->fit_cost = NAN;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  plist p;
  ab_design *alt[DX_MAX_ALTERNATIVES] = {0};
  int n_alt = 0;
  const dx_model *from = ch->from ? ch->from : current;
  int status = ctx ? ab_design_copy(ctx, ab_fit_design(from->fit), &d) : AB_ERR_NOMEM;
  if (status == AB_OK) status = build_change(env, ctx, from, ch, d, &p, c, alt, &n_alt);
  ab_fit_options fo = change_options(env, ch, current);
  dx_race_entry entry;
  if (env->race && ch->add >= 0 && ch->remove < 0 && !ch->screen) dx_race_enter(env->race, ch, p.n, &entry, &fo);
  ab_fit *f = NULL;
  if (status == AB_OK && p.n == 0) status = ab_fail(ctx, AB_ERR_ARG, "nothing left to fit");
  if (status == AB_OK && ch->orders_afresh) status = ab_fail(ctx, AB_ERR_FIT, "no lobe order fitted afresh");
  else if (status == AB_OK)
    status = ch->afresh ? run_afresh(ctx, env, &p, &fo, d, &f) : run_fit(ctx, env, d, &p, &fo, &f);
  if (n_alt > 0 || ch->orders_afresh)
    status = try_other_orders(ctx, env, current, &p, &fo, d, alt, n_alt, ch->orders_afresh, status, &f);
  /* stopped on its windows, the scan's point may still lead elsewhere on
   * the whole recording if its cost there could win: the repair refits
   * from it (f is NULL) */
  if (status != AB_OK && dx_race_stopped(&fo) && !(c->scan_horizon_s > 0) && isfinite(c->scan_cost) &&
      dx_race_could_win_from(&fo, c->scan_cost)) {
    ab_ctx_clear(ctx);
    status = AB_OK;
  }
  if (status == AB_OK) status = repair(ctx, env, ch, c, &p, &fo, d, from, &f);
  if (status == AB_OK) {
    c->failure[0] = '\0'; /* a "not screened" the ranking left, fitted afresh after all */
    dx_describe(current, ch, f, c); /* may say why a fit is not the family's form */
    c->screened = ch->screen;
    *out = f;
  } else {
    snprintf(c->failure, sizeof c->failure, "%s", ctx ? ab_ctx_errmsg(ctx) : "out of memory");
    ab_fit_destroy(f);
  }
  ab_design_destroy(d);
  for (int k = 0; k < n_alt; k++) ab_design_destroy(alt[k]);
  ab_ctx_destroy(ctx);
}

void dx_rank_change(const dx_env *env, const dx_model *current, dx_change *ch, dx_candidate *c) {
  const dx_model *from = ch->from ? ch->from : current;
  c->linear_gain = c->linear_rank = NAN;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  plist p = {0};
  dx_candidate scratch;
  memset(&scratch, 0, sizeof scratch);
  int status = ctx ? ab_design_copy(ctx, ab_fit_design(from->fit), &d) : AB_ERR_NOMEM;
  if (status == AB_OK) status = build_change(env, ctx, from, ch, d, &p, &scratch, NULL, NULL);
  if (status == AB_OK && ch->kind == DX_GENERIC) status = dx_generic_scan(env, ctx, d, ch->add, ch);
  /* Ranked by what the step leaves on the whole recording. An average over
   * the screening's windows (8 s, 16 s, all) was tried: a model that is
   * fine until the critical speed and far off after it then ranked its
   * families by the first window, where there is nothing to explain. */
  double now, step;
  const char *names[AB_FIT_MAX_PARAMS];
  for (int j = 0; j < p.n; j++) names[j] = p.name[j];
  if (status == AB_OK && ab_fit_linear_gain(ctx, d, env->m, INFINITY, p.n, names, &now, &step) == AB_OK) {
    c->linear_gain = now > 0 ? 1 - step / now : 0;
    c->linear_rank = log(fmax(step, 1e-300));
  }
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}
