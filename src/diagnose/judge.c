/* judge.c -- what the diagnosis measures a model and a candidate by: a
 * model's noise floor and the misfit above it that an effect could
 * explain, and the rule that decides whether a fitted candidate is a
 * significant improvement (split from candidate.c, which fits them).
 */
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "diagnose.h"

/* chi^2 an adequate model would leave: sum over frames of the frame's
 * floor (1 + the drive's share for every ball seen). */
double dx_floor_chi2(const ab_fit *fit) {
  const double *floor = ab_fit_series(fit, AB_FS_PSI_FLOOR);
  double sum = 0;
  for (size_t i = 0; i < ab_fit_n_series(fit); i++) sum += floor[i];
  return sum;
}

void dx_model_adopt(dx_model *m, ab_fit *fit, const ab_fit *keep) {
  if (m->fit != keep) ab_fit_destroy(m->fit);
  m->fit = fit;
  m->n_params = ab_fit_n_params(fit);
  for (int j = 0; j < m->n_params; j++) snprintf(m->params[j], 64, "%s", ab_fit_param_name(fit, j));
  dx_model_stats_of(fit, &m->stats);
  m->floor_chi2 = dx_floor_chi2(fit);
  dx_model_set_misfit(m, NULL);
}

/* A model under its floor but this many times above the camera's noise
 * alone (chi^2 over the residuals' count) earned that floor by being
 * fragile, not by fitting: see dx_model_set_misfit. */
#define DX_FAR_ABOVE_NOISE 10.0

/* What of the chi^2 an effect could explain: the excess over the floor on
 * the whole recording, or over the systematic stretches where that is more
 * (located: the model's mismatch; NULL: not located). A model within 1 %
 * of its floor on the whole has no misfit there, unless its chi^2 is more
 * than DX_FAR_ABOVE_NOISE times the noise's alone: then its misfit is the
 * chi^2 above the noise. A model whose psi answers the drive's and the
 * geometry's errors strongly earns a wide floor: on a race eccentricity
 * (49 um) with rolling friction (mu_r 1.04e-3) at 0.008 rad, static
 * rolling friction alone left 21 sigma^2 a frame under a floor of 114
 * (480 in the positioning phase, 130 of it the drive's, 349 the
 * geometry's; the base model's floor was 1.15), no round was fitted and
 * the eccentricity never tried. A fit of that model with the track radius
 * and ball diameter free stayed at RMS psi 0.031 rad (noise 0.008) with
 * the radius 7 % off: the floor's share was that model's sensitivity, not
 * an error the rig could have. */
void dx_model_set_misfit(dx_model *m, const dx_mismatch *located) {
  double whole = m->stats.chi2 - m->floor_chi2;
  if (!(whole > 0.01 * m->floor_chi2)) whole = 0;
  double noise_chi2 = (double)m->stats.n_residuals;
  if (whole == 0 && m->stats.chi2 > DX_FAR_ABOVE_NOISE * noise_chi2) whole = m->stats.chi2 - noise_chi2;
  double local = located && !located->adequate ? located->local_excess_chi2 : 0;
  m->misfit_chi2 = fmax(whole, local);
}

int dx_model_locate(ab_ctx *ctx, dx_model *m, double adequate_excess, dx_mismatch *out) {
  int status = dx_locate(ctx, m->fit, adequate_excess, out);
  if (status == AB_OK) dx_model_set_misfit(m, out);
  return status;
}

double dx_share_explained(const dx_model *current, double chi2) {
  /* a share of nothing is no number: a model at its floor has no misfit to explain */
  double excess = current->misfit_chi2;
  return excess > 0 ? (current->stats.chi2 - chi2) / excess : NAN;
}

/* How far c's size moved from where it started (c->magnitude >= 0). */
double dx_size_moved(const dx_candidate *c) {
  return fabs(c->param_value[c->magnitude] - c->magnitude_origin);
}

int dx_at_floor(const dx_candidate *c, const dx_options *o) {
  return c->fitted && c->stats.chi2 <= o->adequate_excess * c->floor_chi2;
}

int dx_completes_only(const dx_candidate *c) {
  return c->refit || (c->kind == DX_NAMED && c->index >= 0 && dx_effects[c->index].completes_only);
}

int dx_size_unmoved(const dx_candidate *c) {
  if (c->kind != DX_NAMED || c->magnitude < 0) return 0;
  return !(dx_size_moved(c) > DX_UNMOVED_SIGMAS * c->param_stderr[c->magnitude]);
}

/* Added only if BIC falls by more than the threshold, a nested effect's
 * likelihood-ratio test rejects the smaller model, no parameter sits on an
 * arbitrary bound, it explains at least min_share (20 %) of the misfit above
 * the floor, and its magnitude is more than magnitude_sigmas (5)
 * standard errors from zero: the standard error includes the drive's
 * share, which chi^2 alone does not see. The positioning phase is
 * sensitive enough that a sub-micron eccentricity can absorb the drive's
 * noise at 3 sigma on a clean recording; 5 sigma keeps such a candidate out. */
int dx_significant(const dx_candidate *c, const dx_options *o, double current_chi2) {
  if (!c->fitted || c->screened || !c->identified || !(c->delta_bic < -o->bic_threshold)) return 0;
  /* Far above the floor every extra freedom lowers BIC: an effect must
   * explain a real part of the misfit, not nibble at something it is not. */
  if (!(c->share_explained >= o->min_share)) return 0;
  /* A design's value is called off only when the recording bears out
   * another one: its refit must reach the floor (within adequate_excess).
   * Freed, a virtual-mass coefficient or a wall-law constant absorbs a
   * share of physics that is not theirs: on a tilted axis C_A took 82 % of
   * the misfit, on a viscous race film kappa and C_A entered beside the
   * eccentricity and no correction reached the floor. */
  if (dx_completes_only(c) && !dx_at_floor(c, o)) return 0;
  if (!isnan(c->lr_p_value) && !(c->lr_p_value < o->p_threshold)) return 0;
  /* An effect that halves chi^2 is no absorbed drive noise (that buys a
   * few tens of per cent at most): its size need not be tested. An effect
   * whose size stayed where it started (0, or a refit's design value) may
   * instead have let the other parameters find a better optimum of the
   * current model: select.c refits the current model from its values
   * first, and only a gain that survives that counts. Until then its size
   * is no evidence either way: a race eccentricity on a rig where it
   * trades against the unbalance came out at 38.5 +- 26 um (truth 40,
   * 1.5 sigma) with chi^2 from 138 581 to 1 000, while a virtual-mass
   * coefficient at 2.002 +- 0.048 (the design's 2) had only moved the
   * eccentricity beside it, which the refit from its values then did
   * without it. */
  if (c->stats.chi2 < 0.5 * current_chi2) return 1;
  if (dx_size_unmoved(c)) return 0;
  if (c->magnitude >= 0) {
    int j = c->magnitude;
    double moved = dx_size_moved(c);
    /* or, for a correction, its coefficients together (dx_correction_joint_z) */
    if (!(moved > o->magnitude_sigmas * c->param_stderr[j]) &&
        !(c->kind == DX_GENERIC && c->joint_z > o->magnitude_sigmas))
      return 0;
    /* a design value a few per cent off, beside another change, is not
     * borne out by the recording (options: refit_min_change) */
    double min_change = c->index >= 0 && dx_effects[c->index].min_change > 0 ? dx_effects[c->index].min_change
                                                                               : o->refit_min_change;
    if (c->refit && !(moved > min_change * fabs(c->magnitude_origin))) return 0;
  }
  if (c->kind == DX_NAMED && c->index >= 0 && dx_effects[c->index].size_ok &&
      !dx_effects[c->index].size_ok(c, o->magnitude_sigmas))
    return 0;
  return 1;
}

/* The correction's coefficients tested together: the Wald statistic
 * c' S^-1 c on their covariance (correlations and standard errors that
 * hold the drive's share), as the normal z of the same p-value. One
 * coefficient at a time can miss a term the recording bears out: on an
 * unbalance growing during the run, unbalance_time took chi^2 from 962 to
 * 640, and its clearest coefficient was 34.7 +- 55.9 (the powers of t are
 * nearly collinear). S is inverted on the eigenvectors of the correlation
 * matrix, each direction counted once as a degree of freedom: directions
 * with no information (an eigenvalue below 1e-12 of the largest, where the
 * powers trade exactly) and coefficients the fit does not resolve (an
 * infinite standard error) add nothing to the statistic, as they should,
 * where a Cholesky factor of S fails on them. NAN when nothing is left. */
double dx_correction_joint_z(const ab_fit *f) {
  int idx[AB_FIT_MAX_PARAMS], k = 0;
  for (int j = 0; j < ab_fit_n_params(f); j++)
    if (strncmp(ab_fit_param_name(f, j), "correction.", 11) == 0 && isfinite(ab_fit_stderr(f, j)) &&
        ab_fit_stderr(f, j) > 0)
      idx[k++] = j;
  if (k == 0) return NAN;
  gsl_matrix *r = gsl_matrix_alloc((size_t)k, (size_t)k), *u = gsl_matrix_alloc((size_t)k, (size_t)k);
  gsl_vector *lambda = gsl_vector_alloc((size_t)k);
  gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc((size_t)k);
  double z = NAN;
  if (r && u && lambda && ws) {
    for (int a = 0; a < k; a++)
      for (int b = 0; b < k; b++) gsl_matrix_set(r, (size_t)a, (size_t)b, a == b ? 1 : ab_fit_correlation(f, idx[a], idx[b]));
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    if (gsl_eigen_symmv(r, lambda, u, ws) == GSL_SUCCESS) {
      double top = gsl_vector_max(lambda), wald = 0;
      int df = 0;
      for (int i = 0; i < k; i++) {
        double l = gsl_vector_get(lambda, (size_t)i), proj = 0;
        if (!(l > 1e-12 * top)) continue;
        for (int a = 0; a < k; a++) proj += gsl_matrix_get(u, (size_t)a, (size_t)i) * ab_fit_value(f, idx[a]) / ab_fit_stderr(f, idx[a]);
        wald += proj * proj / l, df++;
      }
      if (df > 0) {
        double p = gsl_cdf_chisq_Q(wald, df);
        z = p > 0 ? gsl_cdf_ugaussian_Qinv(0.5 * p) : sqrt(wald);
      }
    }
    gsl_set_error_handler(old);
  }
  gsl_matrix_free(r), gsl_matrix_free(u), gsl_vector_free(lambda), gsl_eigen_symmv_free(ws);
  return z;
}
