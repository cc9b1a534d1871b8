/* diagnose_report.c -- the diagnosis as one self-contained HTML page: the
 * verdict first, then where the mismatch was (residual over time with the
 * systematic windows shaded and the phases marked), the fit before and
 * after, and the candidates with their evidence. */
#include "diagnose_report.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "core/ctx.h"
#include "html.h"
#include "svg_plot.h"

static void add_svg(rp_html *h, char *svg, const char *caption) {
  if (svg) rp_html_svg(h, svg, caption);
  free(svg);
}

static void mark_phases(rp_plot *p, const dx_mismatch *m) {
  for (int ph = 1; ph < DX_N_PHASES; ph++)
    if (m->phase[ph].n_frames > 0) rp_plot_add_vline(p, m->phase[ph].t_start_s, dx_phase_name(ph));
}

/* psi residual before and after, in rad, with the located windows. */
static char *residual_plot(const dx_result *r) {
  const ab_fit *before = r->base_fit, *after = r->final_fit;
  size_t n = ab_fit_n_series(before);
  rp_plot *p = rp_plot_create("Residual of psi: where the base model misses", "time t [s]",
                              "psi measured - model [rad]");
  if (!p) return NULL;
  for (int i = 0; i < r->mismatch.n_windows; i++)
    rp_plot_add_band(p, r->mismatch.window[i].t_start_s, r->mismatch.window[i].t_end_s,
                     i == 0 ? "systematic (base)" : NULL, NULL);
  for (int i = 0; i < r->final_mismatch.n_windows && r->final_fit != r->base_fit; i++)
    rp_plot_add_band(p, r->final_mismatch.window[i].t_start_s, r->final_mismatch.window[i].t_end_s,
                     i == 0 ? "still systematic (final)" : NULL, "#f4c7c3");
  mark_phases(p, &r->mismatch);
  const double *t = ab_fit_series(before, AB_FS_T);
  /* every ball's residual, in the same colour: the floor is theirs together */
  for (int k = 0; k < ab_fit_n_balls(before); k++)
    rp_plot_add_points(p, k ? NULL : "base model", n, t, ab_fit_ball_series(before, k, AB_FS_PSI_RESIDUAL),
                       "#999999", 1.6);
  for (int k = 0; after != before && k < ab_fit_n_balls(after); k++)
    rp_plot_add_points(p, k ? NULL : "with the added effects", n, t, ab_fit_ball_series(after, k, AB_FS_PSI_RESIDUAL),
                       "#0072b2", 1.6);
  double floor = r->mismatch.sigma_psi * sqrt(r->mismatch.floor_per_frame);
  double band[2] = {2 * floor, -2 * floor}, ends[2] = {t[0], t[n - 1]};
  double upper[2] = {band[0], band[0]}, lower[2] = {band[1], band[1]};
  rp_plot_add_line(p, "\u00b12\u00d7 noise floor", 2, ends, upper, "#d55e00", 1);
  rp_plot_add_line(p, NULL, 2, ends, lower, "#d55e00", 1);
  rp_plot_set_size(p, 1000, 380);
  char *svg = rp_plot_svg(p);
  rp_plot_destroy(p);
  return svg;
}

static char *speed_plot(const dx_result *r) {
  const ab_fit *before = r->base_fit, *after = r->final_fit;
  size_t n = ab_fit_n_series(before);
  const double *t = ab_fit_series(before, AB_FS_T);
  rp_plot *p = rp_plot_create("Ball speed: measured, base model, final model", "time t [s]",
                              "angular speed [rad/s]");
  if (!p) return NULL;
  mark_phases(p, &r->mismatch);
  rp_plot_add_line(p, "rotor", n, t, ab_fit_series(before, AB_FS_ROTOR_SPEED_FIT), "#000000", 1);
  rp_plot_add_points(p, "ball, measured", n, t, ab_fit_series(before, AB_FS_BALL_SPEED_MEAS), "#bbbbbb", 1.5);
  rp_plot_add_line(p, "ball, base model", n, t, ab_fit_series(before, AB_FS_BALL_SPEED_FIT), "#e69f00", 0);
  if (after != before)
    rp_plot_add_line(p, "ball, final model", n, t, ab_fit_series(after, AB_FS_BALL_SPEED_FIT), "#0072b2", 0);
  rp_plot_set_size(p, 1000, 380);
  char *svg = rp_plot_svg(p);
  rp_plot_destroy(p);
  return svg;
}

/* The generic correction's shape: the force (or factor) against its variable. */
static char *shape_plot(const dx_result *r) {
  const dx_generic *g = &r->generic;
  char title[160], ylabel[96];
  snprintf(title, sizeof title, "Generic correction %s: its shape", g->name);
  snprintf(ylabel, sizeof ylabel, "correction [%s]", g->shape_unit);
  rp_plot *p = rp_plot_create(title, g->variable, ylabel);
  if (!p) return NULL;
  rp_plot_add_line(p, g->name, DX_SHAPE_POINTS, g->shape_x, g->shape_y, "#0072b2", 0);
  rp_plot_set_size(p, 700, 340);
  char *svg = rp_plot_svg(p);
  rp_plot_destroy(p);
  return svg;
}

static void generic_section(rp_html *h, const dx_result *r) {
  const dx_generic *g = &r->generic;
  char text[1024];
  rp_html_heading(h, 2, "What no named effect explains");
  snprintf(text, sizeof text, "The best generic correction is the %s family (acting on the %s; \u0394BIC %+.1f, "
           "RMS \u03c8 %.4g rad with it). A correction of this form is %s.", g->name, g->acts_on, g->delta_bic,
           g->rms_angle_rad, g->interpretation);
  rp_html_paragraph(h, text);
  char caption[512] = "The fitted correction against its own variable: the shape of the missing physics.";
  int k = 0; /* the verdict's unresolved terms, where the curve shows them */
  for (int j = 0; j < g->n_terms; j++)
    if (!dx_generic_term_resolved(g, j))
      snprintf(caption + strlen(caption), sizeof caption - strlen(caption), "%s%s", k++ ? ", " : " Not resolved: ",
               g->term_name[j]);
  if (k > 0)
    snprintf(caption + strlen(caption), sizeof caption - strlen(caption),
             " (the table); where %s the shape is not known.", k > 1 ? "they act" : "it acts");
  add_svg(h, shape_plot(r), caption);
  static const char *header[] = {"term", "coefficient", "standard error", "unit"};
  char cells[AB_CORR_MAX_TERMS][4][64];
  const char *ptr[AB_CORR_MAX_TERMS * 4];
  for (int j = 0; j < g->n_terms; j++) {
    snprintf(cells[j][0], 64, "%s", g->term_name[j]);
    snprintf(cells[j][1], 64, "%.4g", g->value[j]);
    if (g->at_bound[j]) snprintf(cells[j][2], 64, "not resolved (at a bound of its range)");
    else if (isinf(g->stderr_[j])) snprintf(cells[j][2], 64, "not resolved (trades against the others)");
    else snprintf(cells[j][2], 64, "%.2g", g->stderr_[j]);
    snprintf(cells[j][3], 64, "%s", g->term_unit[j]);
    for (int c = 0; c < 4; c++) ptr[j * 4 + c] = cells[j][c];
  }
  rp_html_table(h, "Coefficients of the correction", 4, header, g->n_terms, ptr);
}

/* The final model's fitted values: the diagnosis's answer. */
static void params_table(rp_html *h, const ab_fit *f) {
  enum { COLS = 3 };
  static const char *header[COLS] = {"parameter", "value", "standard error"};
  int n = f ? ab_fit_n_params(f) : 0;
  char cells[AB_FIT_MAX_PARAMS][COLS][64];
  const char *ptr[AB_FIT_MAX_PARAMS * COLS];
  for (int j = 0; j < n; j++) {
    snprintf(cells[j][0], 64, "%s", ab_fit_param_name(f, j));
    snprintf(cells[j][1], 64, "%.6g", ab_fit_value(f, j));
    if (ab_fit_at_bound(f, j)) snprintf(cells[j][2], 64, "at a bound: not identified");
    else snprintf(cells[j][2], 64, "%.2g", ab_fit_stderr(f, j));
    for (int c = 0; c < COLS; c++) ptr[j * COLS + c] = cells[j][c];
  }
  rp_html_table(h, "The final model's fitted values (standard errors with the drive's and the geometry's shares)",
                COLS, header, n, ptr);
}

static void phase_table(rp_html *h, const dx_mismatch *m, const char *caption) {
  enum { COLS = 10 };
  static const char *header[COLS] = {"phase", "from [s]", "to [s]", "frames", "share of residual",
                                     "\u03c7\u00b2 per frame", "floor per frame", "p", "runs z", "verdict"};
  char cells[DX_N_PHASES][COLS][64];
  const char *ptr[DX_N_PHASES * COLS];
  for (int p = 0; p < DX_N_PHASES; p++) {
    const dx_phase_stats *s = &m->phase[p];
    snprintf(cells[p][0], 64, "%s", dx_phase_name(p));
    snprintf(cells[p][1], 64, "%.2f", s->t_start_s);
    snprintf(cells[p][2], 64, "%.2f", s->t_end_s);
    snprintf(cells[p][3], 64, "%ld", s->n_frames);
    snprintf(cells[p][4], 64, "%.1f %%", 100 * s->share);
    snprintf(cells[p][5], 64, "%.2f", s->chi2_per_frame);
    snprintf(cells[p][6], 64, "%.2f", s->floor_per_frame);
    snprintf(cells[p][7], 64, "%.2g", s->p_value);
    snprintf(cells[p][8], 64, "%.1f", s->runs_z);
    snprintf(cells[p][9], 64, "%s%s", s->systematic ? "systematic" : "noise", dx_phase_sensitive(s) ? ", sensitive" : "");
    for (int c = 0; c < COLS; c++) ptr[p * COLS + c] = cells[p][c];
  }
  rp_html_table(h, caption, COLS, header, DX_N_PHASES, ptr);
}

static void candidate_table(rp_html *h, const dx_round *round, int k) {
  static const char *header[] = {"effect", "signature", "score", "\u0394BIC", "LR p", "fitted parameters", "added"};
  int n = round->n_candidates;
  char (*cells)[7][512] = calloc((size_t)n, sizeof *cells);
  const char **ptr = calloc((size_t)n * 7, sizeof *ptr);
  if (!cells || !ptr) {
    free(cells), free(ptr);
    return;
  }
  for (int i = 0; i < n; i++) {
    const dx_candidate *c = &round->candidate[i];
    snprintf(cells[i][0], 512, "%s%s%s", c->effect, c->with ? " + " : "", c->with ? c->with : "");
    snprintf(cells[i][1], 512, "%s", c->signature);
    snprintf(cells[i][2], 512, "%.2f", c->score);
    if (c->fitted) snprintf(cells[i][3], 512, "%+.1f", c->delta_bic);
    else snprintf(cells[i][3], 512, "%s", strncmp(c->failure, "abandoned", 9) == 0 ? "not competitive" : "fit failed");
    if (!c->fitted) cells[i][4][0] = '\0';
    else snprintf(cells[i][4], 512, isnan(c->lr_p_value) ? "not nested" : "%.2g", c->lr_p_value);
    cells[i][5][0] = '\0';
    for (int j = 0; j < c->n_params; j++) {
      char part[128];
      if (c->param_at_bound[j])
        snprintf(part, sizeof part, "%s%s = %.4g (at bound)", j ? "; " : "", c->param_name[j], c->param_value[j]);
      else
        snprintf(part, sizeof part, "%s%s = %.4g \u00b1 %.2g", j ? "; " : "", c->param_name[j],
                 c->param_value[j], c->param_stderr[j]);
      strncat(cells[i][5], part, 511 - strlen(cells[i][5]));
    }
    snprintf(cells[i][6], 512, "%s", i == round->chosen ? "yes" : "");
    for (int col = 0; col < 7; col++) ptr[i * 7 + col] = cells[i][col];
  }
  char caption[128];
  int pairs = n > 0 && round->candidate[0].with;
  snprintf(caption, sizeof caption,
           round->kind == DX_GENERIC ? "Round %d: every correction family ranked, the best screened and fitted"
           : pairs ? "Round %d: pairs of laws switched on together and fitted afresh, one taken only at the floor"
                   : "Round %d: every candidate switched on and fitted, or stopped where it could no longer win",
           k + 1);
  rp_html_table(h, caption, 7, header, n, ptr);
  free(cells), free(ptr);
}

int rp_diagnose_report_write(ab_ctx *ctx, const dx_result *r, const char *design_path,
                             const char *recording_path, const char *dir) {
  rp_html *h = rp_html_create("autobal diagnosis");
  if (!h) return ab_fail(ctx, AB_ERR_NOMEM, "report");
  char text[1024];
  static const char *const card[] = {"base model adequate", "explained: the added physics reaches the noise floor",
                                     "partly explained: a mismatch remains", "unexplained: nothing known earns its place"};
  rp_html_keyvalue(h, "verdict", card[r->verdict_class]);
  snprintf(text, sizeof text, "%.4g \u2192 %.4g rad", r->base.rms_angle_rad, r->final.rms_angle_rad);
  rp_html_keyvalue(h, "RMS \u03c8", text);
  snprintf(text, sizeof text, "%.1f \u2192 %.1f", r->base.bic, r->final.bic);
  rp_html_keyvalue(h, "BIC", text);
  snprintf(text, sizeof text, "%.4g rad", r->mismatch.sigma_psi);
  rp_html_keyvalue(h, "noise \u03c3(\u03c8)", text);
  text[0] = '\0';
  for (int i = 0; i < r->n_added; i++) {
    strncat(text, i ? ", " : "", sizeof text - strlen(text) - 1);
    strncat(text, r->added[i].effect, sizeof text - strlen(text) - 1);
  }
  if (r->has_generic) {
    strncat(text, r->n_added ? ", generic " : "generic ", sizeof text - strlen(text) - 1);
    strncat(text, r->generic.name, sizeof text - strlen(text) - 1);
  }
  rp_html_keyvalue(h, "added", r->n_added || r->has_generic ? text : "nothing");
  snprintf(text, sizeof text, "%s (\u03c7\u00b2 %.2f\u00d7 the floor)", r->final_mismatch.adequate ? "adequate" : "not adequate",
           r->final_mismatch.excess);
  rp_html_keyvalue(h, "final model", text);
  snprintf(text, sizeof text, "%.1f s, %ld fit%s", r->wall_time_s, r->n_fits, r->n_fits == 1 ? "" : "s");
  rp_html_keyvalue(h, "diagnosis", text);

  rp_html_heading(h, 1, "Diagnosis");
  snprintf(text, sizeof text, "Design %s, recording %s.", design_path, recording_path);
  rp_html_paragraph(h, text);
  rp_html_paragraph(h, r->verdict);
  params_table(h, r->final_fit);

  rp_html_heading(h, 2, "Where the mismatch is");
  add_svg(h, residual_plot(r),
          "The residual of the unwrapped relative angle \u03c8 over the run-up. An adequate model scatters "
          "about the \u00b12\u00d7 noise-floor lines (camera noise plus what the rotor angle's noise and the "
          "geometry's tolerance do, as far as the fit cannot absorb them); where the drive's share is large "
          "(often early in the run-up) a correct model can leave a slow wave of a few floor widths, so a "
          "stretch counts as systematic only when its \u03c7\u00b2 stands out of the floor's spread (p below "
          "1e-4 in the tables, and 1.5\u00d7 the floor in size). Shaded windows are where the base model's "
          "residual is systematic, red ones where the final model's still is. Dashed lines mark the phases.");
  phase_table(h, &r->mismatch, "Base model, by phase of the run-up");
  if (r->final_fit != r->base_fit) phase_table(h, &r->final_mismatch, "Final model, by phase of the run-up");
  if (r->n_removed) {
    text[0] = '\0';
    for (int i = 0; i < r->n_removed; i++) {
      char part[160];
      snprintf(part, sizeof part, "%s%s (after round %d)", i ? ", " : "", r->removed[i].effect.effect, r->removed[i].round);
      strncat(text, part, sizeof text - strlen(text) - 1);
    }
    char para[1200];
    snprintf(para, sizeof para, "Added earlier and removed again, because with what came later they no longer "
             "earned their place: %s.", text);
    rp_html_paragraph(h, para);
  }
  if (r->has_generic) generic_section(h, r);

  rp_html_heading(h, 2, "The fit before and after");
  add_svg(h, speed_plot(r),
          "Ball speed from the recording (central differences of the angles, points), the base model "
          "and the model with the added effects (lines), as the seed paper's fig. 9 shows it.");

  rp_html_heading(h, 2, "Candidates");
  rp_html_paragraph(h, "Each effect the design leaves off, switched on and fitted together with the base "
                       "parameters, after a scan of its angles and multimodal parameters. An effect is "
                       "added when BIC falls by more than 10, the likelihood-ratio test rejects the smaller "
                       "model (when nested), no parameter is left on a bound, and its size is more than 5 "
                       "standard errors from zero. An effect the design has on is a candidate at other values "
                       "(NAME_values: its parameters fitted from the design's), added only if that reaches the "
                       "noise floor and moves its first value more than 5 standard errors from the design's. "
                       "After each addition the effects added before are refitted "
                       "away and dropped if they no longer pass the same test. The candidates of a round "
                       "are fitted side by side as a race: one whose cost on a window of its fit already "
                       "says it cannot beat a finished candidate, or cannot explain a fifth of the misfit, is "
                       "stopped there (\"not competitive\"). A best candidate that explains 90 % of the "
                       "misfit but stops short of the floor, or leaves a base value on a bound, is taken "
                       "tentatively for one more round, and kept only if an effect added there brings the "
                       "model to the floor. When no named effect is added, pairs of laws (drag, friction, "
                       "Ekman spin-up, the support's values) are fitted together, and a pair that reaches the "
                       "floor enters as two effects.");
  for (int k = 0; k < r->n_rounds; k++) candidate_table(h, &r->round[k], k);

  char path[4096], err[512];
  snprintf(path, sizeof path, "%s/index.html", dir);
  int status = rp_html_write(h, path, err, sizeof err) == 0 ? AB_OK : ab_fail(ctx, AB_ERR_IO, "%s", err);
  rp_html_destroy(h);
  return status;
}
