/* select.c -- the diagnosis loop: fit the base model, locate its mismatch,
 * fit every candidate effect switched on (in parallel), add the best one
 * whose BIC drops by more than the threshold (and, for an effect nested in
 * the current model, whose likelihood-ratio test rejects the smaller
 * model), and repeat until no candidate is significant.
 *
 * Candidates start from the current model's fitted values; an angle
 * parameter (eccentricity direction, lobe phase) is started at three
 * angles a third of a turn apart, since its cost is periodic and a local
 * fit from one angle can stop in the wrong valley.
 */
#include <gsl/gsl_cdf.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>

#include "core/ctx.h"
#include "core/design.h"
#include "diagnose.h"

#define CANDIDATE_HORIZON_S 12.0 /* first window of a candidate's fit */


void dx_options_default(dx_options *o) {
  memset(o, 0, sizeof *o);
  ab_fit_options_default(&o->fit);
  o->bic_threshold = 10;
  o->p_threshold = 0.01;
  o->magnitude_sigmas = 5;
}

typedef struct model {
  ab_fit *fit;
  int n_params;
  char params[AB_FIT_MAX_PARAMS][64];
  dx_model_stats stats;
} model;

static int fit_with(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, const ab_fit_options *base,
                    int n, char params[][64], int n_threads, ab_fit **out) {
  ab_fit_options o = *base;
  o.n_params = n;
  for (int j = 0; j < n; j++) o.params[j] = params[j];
  o.n_threads = n_threads;
  return ab_fit_run(ctx, d, rec, &o, out);
}

/* 1/2 chi^2 of a fit's residual over t <= horizon. */
static double cost_until(const ab_fit *fit, double horizon) {
  ab_fit_summary s;
  ab_fit_get_summary(fit, &s);
  const double *t = ab_fit_series(fit, AB_FS_T), *res = ab_fit_series(fit, AB_FS_PSI_RESIDUAL);
  double cost = 0;
  for (size_t i = 0; i < ab_fit_n_series(fit) && t[i] <= horizon; i++)
    if (isfinite(res[i])) cost += 0.5 * (res[i] / s.sigma_psi_rad) * (res[i] / s.sigma_psi_rad);
  return cost;
}

/* Lobes trap a slipping ball at some amplitudes and not at others, so the
 * cost has valleys in (order, amplitude, phase) a local fit cannot cross:
 * a coarse scan of plain simulations over the whole recording picks the
 * start (over the acceleration phase alone the orders look alike: the
 * ball slips past the lobes too fast to tell 2 from 3 or 4). */
static void scan_lobes(ab_ctx *ctx, ab_design *d, const ab_recording *rec, const dx_options *o) {
  static const double amplitude_um[] = {2, 5, 10, 20, 40};
  double best = INFINITY, best_n = 3, best_a = 10, best_phase = 0;
  for (int n = 2; n <= 6; n++)
    for (int a = 0; a < 5; a++)
      for (int k = 0; k < 8; k++) {
        char order[8];
        snprintf(order, sizeof order, "%d", n);
        double phase = 2 * M_PI * k / 8, cost;
        ab_design_set(ctx, d, "race_lobes.order", order);
        ab_design_set_number(ctx, d, "race_lobes.amplitude_um", amplitude_um[a]);
        ab_design_set_number(ctx, d, "race_lobes.phase_rad", phase);
        if (ab_fit_cost(ctx, d, rec, INFINITY, o->fit.knot_dt_s, &cost) == AB_OK && cost < best)
          best = cost, best_n = n, best_a = amplitude_um[a], best_phase = phase;
      }
  char order[8];
  snprintf(order, sizeof order, "%d", (int)best_n);
  ab_design_set(ctx, d, "race_lobes.order", order);
  ab_design_set_number(ctx, d, "race_lobes.amplitude_um", best_a);
  ab_design_set_number(ctx, d, "race_lobes.phase_rad", best_phase);
}

/* How a candidate is fitted (refit of the current model: e NULL). */
static ab_fit_options candidate_options(const dx_effect *e, int angle, const model *current,
                                        const dx_options *o) {
  ab_fit_options fo = o->fit;
  fo.progress = NULL;
  fo.drive_bootstrap = 12; /* the chosen effect's errors, not a paper's */
  if (e && e->fresh) {
    /* A different law (drag, friction, spin-up), or an effect strong
     * enough to move the base parameters (lobes), leaves them far from
     * the candidate's optimum: fit it as afresh, from the acceleration
     * phase on, with the base fit's starts and a beam of two. */
    fo.beam = 2;
    fo.max_iterations = 20;
  } else {
    /* Next to the current optimum the first window can be longer; friction
     * and race effects show from the positioning phase on, so it grows in
     * steps. Nested effects start with a small magnitude: one start;
     * angles get three a third of a turn apart; the best one goes on. */
    fo.first_horizon_s = CANDIDATE_HORIZON_S;
    fo.horizon_growth = 1.5;
    fo.max_iterations = 12; /* a wrong candidate is not worth a long search */
    fo.beam = 1;
    fo.n_starts = !e || (e->nested && !angle) ? 1 : 3;
  }
  /* A candidate that fits the first window far worse than the current
   * model does cannot win on the whole recording: stop it there. */
  fo.abandon_cost = 3 * cost_until(current->fit, fo.first_horizon_s) + 50;
  return fo;
}

/* Agreement of an effect's signature with the located mismatch. */
static double score_of(const dx_effect *e, const dx_mismatch *m) {
  double s = 0;
  for (int ph = 0; ph < DX_N_PHASES; ph++) {
    double excess = fmax(0, m->phase[ph].chi2_per_frame - 1) * m->phase[ph].share;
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

/* Fit one candidate: the current model with effect e switched on. */
static void fit_candidate(const dx_effect *e, const model *current, const dx_mismatch *m,
                          const ab_recording *rec, const dx_options *o, dx_candidate *c, ab_fit **out) {
  *out = NULL;
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = NULL;
  char params[AB_FIT_MAX_PARAMS][64];
  const char *extra[4];
  int n_extra = 0, drops_mu = 0, n = 0;
  int status = ctx ? ab_design_copy(ctx, ab_fit_design(current->fit), &d) : AB_ERR_NOMEM;
  if (status == AB_OK && e) status = e->apply(ctx, d, m, &n_extra, extra, &drops_mu);
  if (status == AB_OK && e && strcmp(e->name, "race_lobes") == 0) scan_lobes(ctx, d, rec, o);
  if (status == AB_OK) {
    for (int j = 0; j < current->n_params; j++) {
      if (drops_mu && (strcmp(current->params[j], "friction.mu") == 0 ||
                       strcmp(current->params[j], "friction.mu_r") == 0))
        continue;
      snprintf(params[n++], 64, "%s", current->params[j]);
    }
    for (int j = 0; j < n_extra && n < AB_FIT_MAX_PARAMS; j++) snprintf(params[n++], 64, "%s", extra[j]);
    int angle = 0;
    for (int j = 0; j < n_extra; j++) angle |= strstr(extra[j], "_rad") != NULL;
    ab_fit_options fo = candidate_options(e, angle, current, o);
    ab_fit *f = NULL;
    if (fit_with(ctx, d, rec, &fo, n, params, 1, &f) != AB_OK)
      snprintf(c->failure, sizeof c->failure, "%s", ab_ctx_errmsg(ctx));
    else
      *out = f;
  } else {
    snprintf(c->failure, sizeof c->failure, "%s", ab_ctx_errmsg(ctx));
  }
  if (*out) {
    c->fitted = 1;
    dx_model_stats_of(*out, &c->stats);
    c->delta_bic = c->stats.bic - current->stats.bic;
    int df = c->stats.n_params - current->stats.n_params;
    double gain = current->stats.chi2 - c->stats.chi2;
    c->lr_p_value = e && e->nested && df > 0 ? gsl_cdf_chisq_Q(fmax(gain, 0), df) : NAN;
    c->n_params = ab_fit_n_params(*out);
    c->magnitude = e && e->nested && n_extra > 0 ? n - n_extra : -1;
    for (int j = 0; j < c->n_params; j++) {
      snprintf(c->param_name[j], sizeof c->param_name[j], "%s", ab_fit_param_name(*out, j));
      c->param_value[j] = ab_fit_value(*out, j);
      c->param_stderr[j] = ab_fit_stderr(*out, j);
    }
  }
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
}

/* Added only if BIC falls by more than the threshold, a nested effect's
 * likelihood-ratio test rejects the smaller model, and its magnitude (its
 * first parameter) is more than magnitude_sigmas (5) standard errors from
 * zero: the standard error includes the drive's share, which chi^2 alone
 * does not see. The positioning phase is sensitive enough that a sub-micron
 * eccentricity can absorb the drive's noise at 3 sigma on a clean
 * recording; 5 sigma keeps such a candidate out. */
static int significant(const dx_candidate *c, const dx_options *o, double current_chi2) {
  if (!c->fitted || !(c->delta_bic < -o->bic_threshold)) return 0;
  if (!isnan(c->lr_p_value) && !(c->lr_p_value < o->p_threshold)) return 0;
  /* An effect that halves chi^2 is no absorbed drive noise (that buys a
   * few tens of per cent at most): its size need not be tested. */
  if (c->stats.chi2 < 0.5 * current_chi2) return 1;
  if (c->magnitude >= 0) {
    int j = c->magnitude;
    if (!(fabs(c->param_value[j]) > o->magnitude_sigmas * c->param_stderr[j])) return 0;
  }
  if (strcmp(c->effect, "static_rolling_friction") == 0) {
    /* its size is the break-away peak mu_s - mu_r, which must be a peak */
    double mu_r = NAN, mu_s = NAN, se = NAN;
    for (int j = 0; j < c->n_params; j++) {
      if (strcmp(c->param_name[j], "friction.mu_r") == 0) mu_r = c->param_value[j];
      if (strcmp(c->param_name[j], "friction.mu_s") == 0) mu_s = c->param_value[j], se = c->param_stderr[j];
    }
    if (!(mu_s - mu_r > o->magnitude_sigmas * se)) return 0;
  }
  return 1;
}

/* Make fit the current model; the one it replaces is freed unless it is
 * keep (the base fit, kept for the before/after pictures). */
static void adopt(model *m, ab_fit *fit, const ab_fit *keep) {
  if (m->fit != keep) ab_fit_destroy(m->fit);
  m->fit = fit;
  m->n_params = ab_fit_n_params(fit);
  for (int j = 0; j < m->n_params; j++) snprintf(m->params[j], 64, "%s", ab_fit_param_name(fit, j));
  dx_model_stats_of(fit, &m->stats);
}

static void write_verdict(dx_result *r) {
  if (r->n_added == 0) {
    double best = INFINITY;
    const char *name = "none";
    for (int i = 0; i < r->round[0].n_candidates; i++)
      if (r->round[0].candidate[i].fitted && r->round[0].candidate[i].delta_bic < best)
        best = r->round[0].candidate[i].delta_bic, name = r->round[0].candidate[i].effect;
    snprintf(r->verdict, sizeof r->verdict,
             "The base model is adequate: no candidate effect improves the fit significantly "
             "(best: %s, delta BIC %+.1f), so nothing was added; RMS psi %.4g rad at a noise level of %.4g rad.",
             name, best, r->base.rms_angle_rad, r->mismatch.sigma_psi);
    return;
  }
  char names[256] = "";
  for (int i = 0; i < r->n_added; i++) {
    char part[96];
    snprintf(part, sizeof part, "%s%s (delta BIC %+.1f)", i ? (i + 1 == r->n_added ? " and " : ", ") : "",
             r->added[i].effect, r->added[i].delta_bic);
    strncat(names, part, sizeof names - strlen(names) - 1);
  }
  snprintf(r->verdict, sizeof r->verdict,
           "The base model leaves out %s; with %s added, RMS psi falls from %.4g to %.4g rad and "
           "BIC from %.1f to %.1f.",
           names, r->n_added > 1 ? "them" : "it", r->base.rms_angle_rad, r->final.rms_angle_rad,
           r->base.bic, r->final.bic);
}

int dx_diagnose(ab_ctx *ctx, const ab_design *d, const ab_recording *rec, const dx_options *o,
                dx_result *r) {
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  memset(r, 0, sizeof *r);
  model current;
  memset(&current, 0, sizeof current);
  char base_params[AB_FIT_MAX_PARAMS][64];
  for (int j = 0; j < o->fit.n_params; j++) snprintf(base_params[j], 64, "%s", o->fit.params[j]);
  int n_threads = o->n_threads > 0 ? o->n_threads : omp_get_max_threads();
  if (o->fit.progress) o->fit.progress(o->fit.progress_user, "fitting the base model");
  ab_fit *base = NULL;
  int status = fit_with(ctx, d, rec, &o->fit, o->fit.n_params, base_params, n_threads, &base);
  if (status != AB_OK) return status;
  r->n_fits = 1;
  adopt(&current, base, NULL);
  r->base_fit = base;
  r->base = current.stats;
  status = dx_locate(ctx, base, &r->mismatch);
  int used[DX_N_EFFECTS] = {0};
  /* After the first round only candidates that improved the fit are tried
   * again: adding one effect does not rescue one that made it worse. */
  double previous_delta[DX_N_EFFECTS];
  for (int e = 0; e < DX_N_EFFECTS; e++) previous_delta[e] = -INFINITY;
  dx_mismatch located = r->mismatch;
  while (status == AB_OK && r->n_rounds <= DX_MAX_ADDED) {
    dx_round *round = &r->round[r->n_rounds++];
    round->chosen = -1;
    int idx[DX_N_EFFECTS];
    for (int e = 0; e < DX_N_EFFECTS; e++)
      if (!used[e] && previous_delta[e] < 0 && dx_effects[e].applicable(ab_fit_design(current.fit))) {
        dx_candidate *c = &round->candidate[round->n_candidates];
        c->effect = dx_effects[e].name;
        c->signature = dx_effects[e].signature;
        c->score = score_of(&dx_effects[e], &located);
        idx[round->n_candidates++] = e;
      }
    if (round->n_candidates == 0) break;
    ab_fit *fits[DX_N_EFFECTS + 1] = {0};
    dx_candidate refit;
    memset(&refit, 0, sizeof refit);
    if (o->fit.progress) {
      char text[96];
      snprintf(text, sizeof text, "round %d: fitting %d candidate effects", r->n_rounds, round->n_candidates);
      o->fit.progress(o->fit.progress_user, text);
    }
    /* The current model is refitted by the candidates' procedure too: a
     * candidate is then compared with the same model fitted the same way,
     * not credited with a better optimum of the parameters it shares. */
#pragma omp parallel for num_threads(n_threads) schedule(dynamic, 1)
    for (int i = 0; i <= round->n_candidates; i++) {
      if (i == round->n_candidates) fit_candidate(NULL, &current, &located, rec, o, &refit, &fits[i]);
      else fit_candidate(&dx_effects[idx[i]], &current, &located, rec, o, &round->candidate[i], &fits[i]);
    }
    r->n_fits += round->n_candidates + 1;
    if (refit.fitted && refit.stats.bic < current.stats.bic) {
      adopt(&current, fits[round->n_candidates], r->base_fit);
      fits[round->n_candidates] = NULL;
      for (int i = 0; i < round->n_candidates; i++) {
        dx_candidate *c = &round->candidate[i];
        if (!c->fitted) continue;
        c->delta_bic = c->stats.bic - current.stats.bic;
        int df = c->stats.n_params - current.stats.n_params;
        if (!isnan(c->lr_p_value) && df > 0)
          c->lr_p_value = gsl_cdf_chisq_Q(fmax(current.stats.chi2 - c->stats.chi2, 0), df);
      }
      if (r->n_rounds == 1) { /* the better-fitted base model is the base */
        ab_fit_destroy(r->base_fit);
        r->base_fit = current.fit;
        r->base = current.stats;
        status = dx_locate(ctx, current.fit, &r->mismatch);
        located = r->mismatch;
      }
    }
    for (int e = 0; e < DX_N_EFFECTS; e++) previous_delta[e] = INFINITY;
    for (int i = 0; i < round->n_candidates; i++)
      if (round->candidate[i].fitted) previous_delta[idx[i]] = round->candidate[i].delta_bic;
    int best = -1;
    for (int i = 0; i < round->n_candidates; i++)
      if (significant(&round->candidate[i], o, current.stats.chi2) &&
          (best < 0 || round->candidate[i].delta_bic < round->candidate[best].delta_bic))
        best = i;
    /* Static rolling friction contains rolling resistance (mu_s = mu_r):
     * against a competitive rolling fit it must pass the same test an
     * effect passes against the current model. */
    if (best >= 0 && strcmp(round->candidate[best].effect, "static_rolling_friction") == 0)
      for (int i = 0; i < round->n_candidates; i++) {
        const dx_candidate *rolling = &round->candidate[i];
        if (strcmp(rolling->effect, "rolling_friction") != 0 || !significant(rolling, o, current.stats.chi2)) continue;
        dx_candidate against = round->candidate[best];
        against.delta_bic = against.stats.bic - rolling->stats.bic;
        if (!significant(&against, o, rolling->stats.chi2)) best = i;
      }
    if (best >= 0) {
      round->chosen = best;
      r->added[r->n_added++] = round->candidate[best];
      used[idx[best]] = 1;
      /* friction models are alternatives: one replaces the other */
      if (strcmp(dx_effects[idx[best]].name, "static_rolling_friction") == 0)
        for (int e = 0; e < DX_N_EFFECTS; e++)
          if (strcmp(dx_effects[e].name, "rolling_friction") == 0) used[e] = 1;
      adopt(&current, fits[best], r->base_fit);
      fits[best] = NULL;
      status = dx_locate(ctx, current.fit, &located);
    }
    for (int i = 0; i <= round->n_candidates; i++) ab_fit_destroy(fits[i]);
    if (best < 0 || r->n_added == DX_MAX_ADDED) break;
  }
  r->final_fit = current.fit;
  if (status != AB_OK) {
    dx_result_free(r);
    return status;
  }
  r->final = current.stats;
  r->final_mismatch = located;
  write_verdict(r);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  r->wall_time_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  return status;
}

void dx_result_free(dx_result *r) {
  if (r->base_fit != r->final_fit) ab_fit_destroy(r->base_fit);
  ab_fit_destroy(r->final_fit);
  r->base_fit = r->final_fit = NULL;
}
