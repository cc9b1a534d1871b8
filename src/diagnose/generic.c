/* generic.c -- the chosen correction family, described for people: its
 * terms with standard errors, what kind of physics has its form, and its
 * shape (force against its variable) sampled for the report's plot. */
#include <stdio.h>
#include <string.h>
#include <math.h>

#include "core/design.h"
#include "diagnose.h"
#include "model/correction.h"

void dx_generic_describe(const ab_fit *fit, int family, const dx_candidate *c, dx_generic *g) {
  const corr_family_info *info = &corr_families[family];
  memset(g, 0, sizeof *g);
  g->family = family;
  g->name = info->name;
  g->interpretation = info->interpretation;
  g->acts_on = info->acts_on;
  g->variable = info->variable;
  g->shape_unit = info->shape_unit;
  g->unit = info->unit;
  g->n_terms = info->n_terms;
  g->rms_angle_rad = c->stats.rms_angle_rad;
  g->delta_bic = c->delta_bic;
  for (int j = 0; j < info->n_terms; j++)
    g->term_name[j] = info->term[j], g->term_unit[j] = info->term_unit[j] ? info->term_unit[j] : info->unit;
  dx_generic_read_fit(fit, g);
}

int dx_generic_term_resolved(const dx_generic *g, int j) { return !g->at_bound[j] && isfinite(g->stderr_[j]); }

void dx_generic_read_fit(const ab_fit *fit, dx_generic *g) {
  for (int j = 0; j < g->n_terms; j++) {
    char key[32];
    dx_correction_key(j, key, sizeof key);
    int k = ab_fit_param_index(fit, key);
    g->value[j] = k >= 0 ? ab_fit_value(fit, k) : NAN;
    g->stderr_[j] = k >= 0 ? ab_fit_stderr(fit, k) : NAN;
    g->at_bound[j] = k >= 0 && ab_fit_at_bound(fit, k);
  }
  mdl_params p;
  char err[128];
  if (mdl_params_build(ab_fit_design(fit)->value, NULL, &p, err, sizeof err) != 0) return;
  double lo, hi;
  corr_shape_range(&p, &lo, &hi);
  for (int i = 0; i < DX_SHAPE_POINTS; i++) {
    g->shape_x[i] = lo + (hi - lo) * i / (DX_SHAPE_POINTS - 1);
    g->shape_y[i] = corr_shape(&p, g->shape_x[i]);
  }
}
