/* verdict.c -- the diagnosis in one class and one paragraph.
 *
 * "leaves out X" is said only of effects that are significant and part of
 * a final model at the noise floor; otherwise the text says how much of
 * the misfit they account for and where a mismatch remains. The noise
 * floor is the camera's noise on psi plus what the rotor angle's noise
 * does through the drive (the drive bootstrap's prediction).
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <math.h>

#include "diagnose.h"

const char *dx_verdict_class_name(int c) {
  static const char *const names[] = {"adequate", "explained", "partly_explained", "unexplained"};
  return c >= 0 && c <= DX_UNEXPLAINED ? names[c] : "?";
}

static void append(char *buf, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void append(char *buf, size_t n, const char *fmt, ...) {
  size_t used = strlen(buf);
  if (used + 1 >= n) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf + used, n - used, fmt, ap);
  va_end(ap);
}

/* The effects switched on (refits 0), the effects whose design values
 * were refitted (refits 1, each also with the value that moved) or all
 * added (refits -1), each with its delta BIC. */
/* Is added[i]'s pair partner (dx_candidate.with) in the same list, after it
 * (later > 0) or before it? */
static int partner_listed(const dx_result *r, int refits, int i, int later) {
  const dx_candidate *c = &r->added[i];
  for (int j = later ? i + 1 : 0; c->with && j < (later ? r->n_added : i); j++)
    if ((refits < 0 || r->added[j].refit == refits) && strcmp(r->added[j].effect, c->with) == 0) return 1;
  return 0;
}

static int names_of(const dx_result *r, int refits, char *out, size_t n) {
  out[0] = '\0';
  int count = 0, total = 0;
  for (int i = 0; i < r->n_added; i++) total += refits < 0 || r->added[i].refit == refits;
  for (int i = 0; i < r->n_added; i++) {
    const dx_candidate *c = &r->added[i];
    if (refits >= 0 && c->refit != refits) continue;
    const char *sep = count ? (count + 1 == total ? " and " : ", ") : "";
    int j = c->magnitude;
    if (refits == 1 && j >= 0)
      append(out, n, "%s%s (%s %.4g +- %.2g, the design's %.4g; delta BIC %+.1f)", sep, dx_effects[c->index].name,
             c->param_name[j], c->param_value[j], c->param_stderr[j], c->magnitude_origin, c->delta_bic);
    else if (partner_listed(r, refits, i, 1)) append(out, n, "%s%s", sep, c->effect); /* a pair: said with the second */
    else if (partner_listed(r, refits, i, 0))
      append(out, n, "%s%s (the two fitted together: delta BIC %+.1f)", sep, c->effect, c->delta_bic);
    else append(out, n, "%s%s (delta BIC %+.1f)", sep, refits == 1 ? dx_effects[c->index].name : c->effect, c->delta_bic);
    count++;
  }
  return count;
}

/* "leaves out X" for effects switched on; "its values of Y are off" for
 * effects the design has on at values the recording does not bear out.
 * Returns how many were refits. */
static int what_is_wrong(const dx_result *r, char *out, size_t n) {
  char added[512], refitted[512];
  int n_added = names_of(r, 0, added, sizeof added), n_refit = names_of(r, 1, refitted, sizeof refitted);
  out[0] = '\0';
  if (n_added) append(out, n, "The base model leaves out %s.", added);
  for (int i = 0; i < r->n_added; i++) /* what an effect of the set-up means for the design */
    if (!r->added[i].refit && dx_effects[r->added[i].index].advice)
      append(out, n, " %s", dx_effects[r->added[i].index].advice);
  if (n_refit) append(out, n, "%sThe design's values of %s do not match the recording.", n_added ? " " : "", refitted);
  return n_refit;
}

/* Where the final model still misses: its worst systematic windows. */
static void remaining(const dx_mismatch *m, char *out, size_t n) {
  out[0] = '\0';
  int shown = 0;
  for (int i = 0; i < m->n_windows && shown < 3; i++, shown++)
    append(out, n, "%s%s (%.1f-%.1f s, %.1fx the floor)", shown ? ", " : "", dx_phase_name(m->window[i].phase),
           m->window[i].t_start_s, m->window[i].t_end_s, m->window[i].excess);
  if (!shown) append(out, n, "the whole run-up (%.1fx the floor)", m->excess);
}

static double floor_rms(const dx_mismatch *m) { return m->sigma_psi * sqrt(m->floor_per_frame); }

/* An adequate model's chi^2 may stand above the floor's mean where the
 * drive's share spreads widely: say so rather than "at the floor". */
static void at_floor(const dx_mismatch *m, char *out, size_t n) {
  out[0] = '\0';
  if (m->excess <= 1.1) append(out, n, "at the noise floor");
  else append(out, n, "within the spread the noise and the drive allow (chi^2 %.2f times the floor's mean, p = %.2g)",
              m->excess, m->p_value);
}

/* Terms the recording does not resolve: the fit left them on a bound of
 * their range, or they trade exactly against others. A coupling's change
 * after the ball has synchronised moves nothing (the fluid turns with the
 * rotor and the balls): a warming fluid's last B-spline term ran to -1000 %. */
static void unresolved_terms_sentence(const dx_generic *g, char *out, size_t n) {
  int k = 0;
  for (int j = 0; j < g->n_terms; j++) {
    if (dx_generic_term_resolved(g, j)) continue;
    append(out, n, "%s%s (%s)", k++ ? ", " : " The recording does not resolve its term ", g->term_name[j],
           g->at_bound[j] ? "at a bound of its range" : "it trades exactly against the others");
  }
  if (k > 0)
    append(out, n, ": the correction's shape where %s is not known, and its size there means nothing.",
           k > 1 ? "they act" : "it acts");
}

static void generic_sentence(const dx_result *r, char *out, size_t n) {
  if (!r->has_generic) return;
  const dx_generic *g = &r->generic;
  append(out, n, " A generic correction of the %s family (%s; delta BIC %+.1f) has the form of %s.", g->name,
         g->acts_on, g->delta_bic, g->interpretation);
  for (int k = 0; k < g->n_rivals; k++)
    append(out, n, "%s%s (BIC higher by %.1f)%s", k ? ", " : " Other forms come near the floor too: ", g->rival[k],
           g->rival_bic_above[k], k + 1 == g->n_rivals ? "; the recording tells them apart by BIC only." : "");
  unresolved_terms_sentence(g, out, n);
}

/* A model that answers the rotor angle's noise with jumps is fragile:
 * its floor leaves those replicates out, and the verdict says so. */
static void fragile_sentence(const dx_mismatch *m, char *out, size_t n) {
  if (m->drive_flipped > 0)
    append(out, n, " %d of the %d drive-bootstrap replicates made this model jump (a ball near a friction "
           "threshold sticks or slips for longer): its prediction is fragile to the rotor angle's noise, and "
           "the floor leaves those replicates out.", m->drive_flipped, m->drive_replicates);
  if (m->geometry_flipped > 0)
    append(out, n, " Moved by its tolerance, %d of the rig's geometry values made this model's run go another "
           "way: its prediction is fragile to the geometry, and the standard errors and the floor leave %s out.",
           m->geometry_flipped, m->geometry_flipped > 1 ? "those changes" : "that change");
}

/* Stretches where psi depends on the rotor angle's noise or on the rig's
 * geometry many times more than on the camera's noise
 * (dx_phase_sensitive): the same sensitivity to the parameters makes the
 * fit's optimum one of many there. The larger share is named: on a
 * washer-like rig near capacity ratio 1 it was the geometry tolerance
 * (17 per frame in positioning, the drive's 0.02), which the sentence had
 * put on the drive. */
static void sensitive_sentence(const dx_mismatch *m, char *out, size_t n) {
  int shown = 0;
  double drive = 0, geometry = 0;
  for (int p = 0; p < DX_N_PHASES; p++) {
    const dx_phase_stats *s = &m->phase[p];
    if (!dx_phase_sensitive(s)) continue;
    append(out, n, "%s%s (%.1f-%.1f s, floor %.1f per frame)", shown++ ? ", " : " In ", dx_phase_name(p),
           s->t_start_s, s->t_end_s, s->floor_per_frame);
    if (isfinite(s->drive_per_frame)) drive += s->drive_per_frame;
    if (isfinite(s->geometry_per_frame)) geometry += s->geometry_per_frame;
  }
  if (!shown) return;
  const char *cause = geometry > drive ? "an error of the rig's geometry within its tolerance (--geometry-tol, which the floor allows for)"
                                       : "the rotor angle's own noise, through the drive,";
  append(out, n, " psi is so sensitive that %s moves it more than four times as much as the camera's noise does: fits "
         "from other starts can end in other optima of nearly the same chi^2 there, and what rests on %s is uncertain "
         "beyond its standard errors.", cause, shown > 1 ? "those stretches" : "that stretch");
}

/* The effect's own parameter the final fit knows least, relatively. */
static int least_known(const ab_fit *fit, const dx_effect *e) {
  int at = -1;
  double worst = -1;
  for (int k = 0; k < 3 && e->params[k]; k++) {
    int j = ab_fit_param_index(fit, e->params[k]);
    double rel = j < 0 ? NAN : ab_fit_stderr(fit, j) / fabs(ab_fit_value(fit, j));
    if (j >= 0 && rel > worst) worst = rel, at = j;
  }
  return at;
}

int dx_size_unsure(const dx_result *r, int i, dx_unsure *u) {
  return dx_size_unsure_in(r->final_fit, &r->added[i], u);
}

int dx_size_unsure_in(const ab_fit *fit, const dx_candidate *c, dx_unsure *u) {
  if (!fit || (c->magnitude < 0 && !c->size_by_lr)) return 0;
  int at = c->size_by_lr ? least_known(fit, &dx_effects[c->index]) : ab_fit_param_index(fit, c->param_name[c->magnitude]);
  if (at < 0) return 0;
  u->name = ab_fit_param_name(fit, at);
  u->value = ab_fit_value(fit, at), u->stderr_ = ab_fit_stderr(fit, at);
  if (!c->size_by_lr && !(fabs(u->value - c->magnitude_origin) <= DX_UNMOVED_SIGMAS * u->stderr_)) return 0;
  u->with = NULL, u->correlation = NAN;
  for (int j = 0; j < ab_fit_n_params(fit); j++) {
    double rho = ab_fit_correlation(fit, at, j);
    if (j != at && (!u->with || fabs(rho) > fabs(u->correlation))) u->with = ab_fit_param_name(fit, j), u->correlation = rho;
  }
  return 1;
}

static void unsure_size_sentence(const dx_result *r, char *out, size_t n) {
  dx_unsure u;
  for (int i = 0; i < r->n_added; i++) {
    if (!dx_size_unsure(r, i, &u)) continue;
    const dx_candidate *c = &r->added[i];
    if (c->size_by_lr)
      append(out, n, " The recording shows %s (its fit beats that of %s, which it contains, by their likelihood "
             "ratio) but not its size: %s = %.4g +- %.2g", c->effect, dx_effects[c->index].contains, u.name, u.value,
             u.stderr_);
    else
      append(out, n, " The recording shows %s but not its size: %s = %.4g +- %.2g is within %.0f standard errors of "
             "%.4g", c->effect, u.name, u.value, u.stderr_, DX_UNMOVED_SIGMAS, c->magnitude_origin);
    if (u.with) append(out, n, " (it trades against %s, correlation %.2f)", u.with, u.correlation);
    append(out, n, ".");
  }
}

/* Named effects the correction on the base model replaced. */
static void replaced_sentence(const dx_result *r, char *out, size_t n) {
  for (int i = 0; i < r->n_removed; i++)
    if (r->removed[i].by_correction)
      append(out, n, " %s, added first, was replaced by the correction (BIC %.1f higher with it).",
             r->removed[i].effect.effect, r->removed[i].delta_bic);
}

void dx_write_verdict(dx_result *r) {
  const dx_mismatch *f = &r->final_mismatch;
  int added = r->n_added > 0 || r->has_generic;
  r->verdict_class = !added ? (r->mismatch.adequate ? DX_ADEQUATE : DX_UNEXPLAINED)
                            : (f->adequate ? DX_EXPLAINED : DX_PARTLY_EXPLAINED);
  char names[512], where[512], floor_words[160], wrong[1100];
  names_of(r, -1, names, sizeof names);
  int n_refit = what_is_wrong(r, wrong, sizeof wrong);
  int only_refits = r->n_added > 0 && n_refit == r->n_added && !r->has_generic;
  remaining(f, where, sizeof where);
  char *v = r->verdict;
  size_t n = sizeof r->verdict;
  v[0] = '\0';
  double gain = r->base.chi2 - r->final.chi2, excess0 = r->base.chi2 - r->base.chi2 / fmax(r->mismatch.excess, 1e-9);
  double share = excess0 > 0 ? fmin(100 * gain / excess0, 100) : 0;
  switch (r->verdict_class) {
  case DX_ADEQUATE:
    at_floor(&r->mismatch, floor_words, sizeof floor_words);
    append(v, n, "The base model is adequate: its residual is %s (RMS psi %.4g rad, floor %.4g rad) ", floor_words,
           r->base.rms_angle_rad, floor_rms(&r->mismatch));
    append(v, n, r->n_rounds ? "and no candidate effect improves the fit significantly, so nothing was added."
                             : "and its chi^2 leaves no misfit above the floor for an effect to explain, so none was fitted.");
    break;
  case DX_UNEXPLAINED:
    remaining(&r->mismatch, where, sizeof where);
    append(v, n, "The base model misses the recording (RMS psi %.4g rad against a noise floor of %.4g rad) in %s, "
           "but neither a named effect nor a generic correction earns its place: what is missing is nothing this "
           "tool knows by name.", r->base.rms_angle_rad, floor_rms(&r->mismatch), where);
    break;
  case DX_EXPLAINED:
    at_floor(f, floor_words, sizeof floor_words);
    if (r->n_added) append(v, n, "%s", wrong);
    append(v, n, "%sWith %s %s, RMS psi falls from %.4g to %.4g rad (noise floor %.4g rad) and BIC from %.1f to %.1f; "
           "the residual is %s.", r->n_added ? " " : "", r->n_added + r->has_generic > 1 ? "them" : "it",
           only_refits ? "refitted" : "added",
           r->base.rms_angle_rad, r->final.rms_angle_rad, floor_rms(f), r->base.bic, r->final.bic, floor_words);
    generic_sentence(r, v, n);
    if (r->has_generic) append(v, n, " No named effect explains this; the correction models it.");
    replaced_sentence(r, v, n);
    break;
  default:
    /* far from the floor "100 %" of the misfit can leave many times the noise: say both */
    if (r->n_added) append(v, n, "%s account%s for %.*f %% of the misfit", names, r->n_added > 1 ? "" : "s",
                           share >= 99 ? 2 : 0, fmin(share, 99.99));
    else append(v, n, "The generic correction accounts for %.*f %% of the misfit", share >= 99 ? 2 : 0,
                fmin(share, 99.99));
    append(v, n, " (chi^2 %.3g times the floor, from %.3g);", f->excess, r->mismatch.excess);
    append(v, n, " a mismatch remains in %s (RMS psi %.4g rad against a floor of %.4g rad), so the model is not yet "
           "adequate and the effects found are not a complete explanation.", where, r->final.rms_angle_rad, floor_rms(f));
    /* a named effect in a model that misses may stand in for what the
     * library lacks (a bearing's dry friction was fitted as a bushing plus
     * race lobes before support_law existed) */
    if (r->n_added)
      append(v, n, " The named effects are tentative: they may stand in for physics the model does not have.");
    generic_sentence(r, v, n);
  }
  unsure_size_sentence(r, v, n);
  fragile_sentence(added ? f : &r->mismatch, v, n);
  sensitive_sentence(added ? f : &r->mismatch, v, n);
}
