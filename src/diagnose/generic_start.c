/* generic_start.c -- where a correction family's fit starts.
 *
 * Most families are linear in their coefficients and start at 0, where the
 * model is the current one. A term that is not linear cannot start there:
 * at a force of 0 its derivative is 0 too, and Levenberg-Marquardt would
 * never move it. unbalance_step's width starts at a share of the run, and
 * its onset, which the recording decides and whose cost has a valley at
 * every stretch the step could fill, is scanned: at each of
 * GENERIC_SCAN_POINTS values across the run one run with the sensitivities
 * of the family's linear terms alone predicts, by its Gauss-Newton step,
 * what the family would leave there (ab_fit_linear_gain), and the rank and
 * the fits start from the best. A hard-coded onset (the middle of the run)
 * was a fit away from a jump at 12 s of 25 only by luck; a recording's
 * located mismatch was no guide either, since the base fit spreads a step
 * over the run (its worst window lay 5-11 s, before the jump).
 */
#include <math.h>
#include <stdio.h>

#include "core/design.h"
#include "diagnose.h"
#include "model/correction.h"

#define GENERIC_SCAN_POINTS 24 /* onsets across the run: about 1 s apart on the reference rig */

typedef struct generic_start {
  int n_linear;   /* its linear terms c0 .. c(n-1), what the scan's steps fit (0: no scan) */
  int scan_term;  /* the term scanned: a moment in the run, which must end inside it */
  double end_share[AB_CORR_MAX_TERMS]; /* start of each term, a share of the run's end time */
  int width_term;        /* a duration that makes the form what it is (0: none) */
  double max_width_share; /* ... at most this share of the run */
} generic_start;

/* unbalance_step: onset scanned; width from 1 % of the run (0.25 s on
 * 25 s), within the camera's resolution and well above the model's
 * sharpest step, and at most 10 % (a change whose tanh is wider is spread
 * over the run: unbalance_time's form). Unbounded, a step of width 26.8
 * +- 92 s centred at 7.2 +- 46 s took an unbalance falling 10 % linearly,
 * 12.7 below unbalance_time in BIC with half its terms, and was called
 * a change "around one moment". */
static const generic_start starts[AB_N_CORR_FAMILIES] = {
    [AB_CORR_UNBALANCE_STEP] = {.n_linear = 2, .scan_term = 2, .end_share = {0, 0, 0.5, 0.01}, .width_term = 3,
                                .max_width_share = 0.1},
};

void dx_correction_key(int j, char *key, size_t size) { snprintf(key, size, "correction.c%d", j); }

static double run_end_s(const ab_design *d) {
  double end = d->value[AB_KEY_DRIVE_END];
  return isfinite(end) && end > 0 ? end : 0;
}

int dx_generic_scanned(int family) { return family > 0 && family < AB_N_CORR_FAMILIES && starts[family].n_linear > 0; }

int dx_generic_start(ab_ctx *ctx, ab_design *d, int family, const dx_change *ch) {
  const generic_start *g = &starts[family];
  double end = run_end_s(d);
  int s = AB_OK;
  for (int j = 0; j < corr_families[family].n_terms && s == AB_OK; j++) {
    char key[32];
    dx_correction_key(j, key, sizeof key);
    double v = g->end_share[j] * end;
    if (dx_generic_scanned(family) && j == g->scan_term && ch && ch->has_scanned) v = ch->scanned;
    s = ab_design_set_number(ctx, d, key, v);
  }
  return s;
}

int dx_generic_scan(const dx_env *env, ab_ctx *ctx, ab_design *d, int family, dx_change *ch) {
  if (!dx_generic_scanned(family) || ch->has_scanned) return AB_OK;
  const generic_start *g = &starts[family];
  double end = run_end_s(d), best_step = INFINITY, best = g->end_share[g->scan_term] * end;
  char keys[AB_CORR_MAX_TERMS][32], scan_key[32];
  const char *names[AB_CORR_MAX_TERMS];
  for (int j = 0; j < g->n_linear; j++) dx_correction_key(j, keys[j], sizeof keys[j]), names[j] = keys[j];
  dx_correction_key(g->scan_term, scan_key, sizeof scan_key);
  int s = AB_OK;
  for (int k = 0; k < GENERIC_SCAN_POINTS && s == AB_OK && end > 0; k++) {
    double value = end * (k + 0.5) / GENERIC_SCAN_POINTS, now, step;
    s = ab_design_set_number(ctx, d, scan_key, value);
    /* a point whose run fails is no candidate; the others still are */
    if (s == AB_OK && ab_fit_linear_gain(ctx, d, env->m, INFINITY, g->n_linear, names, &now, &step) == AB_OK &&
        step < best_step)
      best_step = step, best = value;
  }
  if (s == AB_OK) s = ab_design_set_number(ctx, d, scan_key, best);
  if (s == AB_OK) ch->has_scanned = 1, ch->scanned = best;
  return s;
}

/* A fitted value of term j of fit f's correction (NAN: not fitted). */
static double fitted_term(const ab_fit *f, int j) {
  char key[32];
  dx_correction_key(j, key, sizeof key);
  int k = ab_fit_param_index(f, key);
  return k >= 0 ? ab_fit_value(f, k) : NAN;
}

int dx_generic_form_ok(int family, const ab_fit *f, char *why, size_t why_size) {
  if (!dx_generic_scanned(family)) return 1;
  const generic_start *g = &starts[family];
  const corr_family_info *info = &corr_families[family];
  double end = run_end_s(ab_fit_design(f)), at = fitted_term(f, g->scan_term);
  if (isfinite(at) && end > 0 && !(at >= 0 && at <= end)) {
    snprintf(why, why_size, "not its form: %s %.3g s outside the run (0-%.3g s)", info->term[g->scan_term], at, end);
    return 0;
  }
  double width = g->width_term > 0 ? fabs(fitted_term(f, g->width_term)) : NAN;
  if (isfinite(width) && end > 0 && width > g->max_width_share * end) {
    snprintf(why, why_size, "not its form: %s %.3g s, more than %.0f %% of the run (a change spread over it)",
             info->term[g->width_term], width, 100 * g->max_width_share);
    return 0;
  }
  return 1;
}
