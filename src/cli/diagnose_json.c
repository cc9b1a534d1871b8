/* diagnose_json.c -- `autobal diagnose --json`: the result as JSON.
 *
 * base / final: the models' statistics and whether they reach the noise
 * floor; mismatch / remaining: the systematic windows of the base and the
 * final model; added / removed: named effects (with the round a removed one
 * went in); generic: null or the correction family; verdict_class: adequate,
 * explained, partly_explained or unexplained. base and final also hold
 * their fitted parameters (the final model's values are the diagnosis's
 * answer: with every effect it kept). A parameter on a bound has
 * "at_bound": true and a null standard error; one the recording does not
 * resolve (it trades exactly against others) "resolved": false and a null
 * standard error.
 */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "diagnose/diagnose.h"
#include "io/json.h"

/* A fit's parameters: name, value, stderr (null on a bound or unresolved),
 * at_bound, resolved. */
static void json_fit_params(json_writer *w, const ab_fit *f) {
  json_begin_array(w, "params");
  for (int j = 0; f && j < ab_fit_n_params(f); j++) {
    int at_bound = ab_fit_at_bound(f, j);
    json_begin_object(w, NULL);
    json_string(w, "name", ab_fit_param_name(f, j));
    json_number(w, "value", ab_fit_value(f, j));
    if (at_bound) json_null(w, "stderr");
    else json_number(w, "stderr", ab_fit_stderr(f, j));
    json_bool(w, "at_bound", at_bound);
    json_bool(w, "resolved", ab_fit_resolved(f, j));
    json_end_object(w);
  }
  json_end_array(w);
}

static void json_model(json_writer *w, const char *key, const dx_model_stats *s, const dx_mismatch *m,
                       const ab_fit *f) {
  json_begin_object(w, key);
  json_fit_params(w, f);
  json_number(w, "rms_angle_rad", s->rms_angle_rad);
  json_number(w, "rms_speed_rad_s", s->rms_speed_rad_s);
  json_number(w, "bic", s->bic);
  json_number(w, "aicc", s->aicc);
  json_number(w, "chi2", s->chi2);
  json_int(w, "n_params", s->n_params);
  json_bool(w, "adequate", m->adequate);
  json_number(w, "chi2_per_frame", m->chi2_per_frame);
  json_number(w, "floor_chi2_per_frame", m->floor_per_frame);
  json_number(w, "excess", m->excess);
  json_number(w, "p_value", m->p_value);
  json_number(w, "noise_sigma_rad", m->sigma_psi);
  json_int(w, "drive_replicates_flipped", m->drive_flipped);
  json_int(w, "geometry_flipped", m->geometry_flipped);
  json_end_object(w);
}

static void json_windows(json_writer *w, const char *key, const dx_mismatch *m) {
  json_begin_array(w, key);
  for (int i = 0; i < m->n_windows; i++) {
    const dx_window *win = &m->window[i];
    json_begin_object(w, NULL);
    json_number(w, "t_start_s", win->t_start_s);
    json_number(w, "t_end_s", win->t_end_s);
    json_string(w, "phase", dx_phase_name(win->phase));
    json_number(w, "share", win->share);
    json_number(w, "chi2_per_frame", win->chi2_per_frame);
    json_number(w, "excess", win->excess);
    json_number(w, "p_value", win->p_value);
    json_end_object(w);
  }
  json_end_array(w);
}

static void json_phases(json_writer *w, const char *key, const dx_mismatch *m) {
  json_begin_array(w, key);
  for (int p = 0; p < DX_N_PHASES; p++) {
    const dx_phase_stats *s = &m->phase[p];
    json_begin_object(w, NULL);
    json_string(w, "phase", dx_phase_name(p));
    json_number(w, "t_start_s", s->t_start_s);
    json_number(w, "t_end_s", s->t_end_s);
    json_number(w, "share", s->share);
    json_number(w, "chi2_per_frame", s->chi2_per_frame);
    json_number(w, "floor_chi2_per_frame", s->floor_per_frame);
    json_number(w, "drive_chi2_per_frame", s->drive_per_frame);       /* the floor's shares */
    json_number(w, "geometry_chi2_per_frame", s->geometry_per_frame);
    json_number(w, "excess", s->excess);
    json_number(w, "runs_z", s->runs_z);
    json_number(w, "p_value", s->p_value);
    json_bool(w, "systematic", s->systematic);
    json_bool(w, "sensitive", dx_phase_sensitive(s));
    json_end_object(w);
  }
  json_end_array(w);
}

/* confirmed: 1 or 0 for an added effect (is it part of a final model at
 * the noise floor?), -1 for a round's candidate (not written). */
static void json_candidate(json_writer *w, const dx_candidate *c, int confirmed, int size_unsure) {
  json_begin_object(w, NULL);
  json_string(w, "effect", c->effect);
  if (c->with) json_string(w, "with", c->with); /* a pair fitted together */
  if (confirmed >= 0) json_bool(w, "confirmed", confirmed);
  /* the recording shows the effect but not its size (dx_size_unsure) */
  if (confirmed >= 0) json_bool(w, "size_unsure", size_unsure);
  json_string(w, "kind", c->kind == DX_GENERIC ? "generic" : "named");
  /* the values of an effect the design has on, fitted: which effect */
  json_bool(w, "refit", c->refit);
  if (c->kind == DX_NAMED && c->index >= 0) json_string(w, "of_effect", dx_effects[c->index].name);
  json_begin_array(w, "params");
  for (int j = 0; j < c->n_params; j++) {
    json_begin_object(w, NULL);
    json_string(w, "name", c->param_name[j]);
    json_number(w, "value", c->param_value[j]);
    if (c->param_at_bound[j]) json_null(w, "stderr");
    else json_number(w, "stderr", c->param_stderr[j]);
    json_bool(w, "at_bound", c->param_at_bound[j]);
    json_end_object(w);
  }
  json_end_array(w);
  json_bool(w, "fitted", c->fitted);
  json_bool(w, "identified", c->fitted && c->identified);
  json_bool(w, "screened_only", c->screened);
  json_number(w, "delta_bic", c->fitted ? c->delta_bic : NAN);
  json_number(w, "lr_p_value", c->fitted ? c->lr_p_value : NAN); /* no test without a fit */
  json_number(w, "share_explained", c->fitted ? c->share_explained : NAN);
  json_number(w, "rms_angle_rad", c->fitted ? c->stats.rms_angle_rad : NAN);
  json_number(w, "scan_cost", c->scan_cost);
  json_number(w, "fit_cost", c->fit_cost);
  json_number(w, "score", c->score);
  json_number(w, "linear_gain", c->kind == DX_GENERIC ? c->linear_gain : NAN);
  if (!c->fitted || c->failure[0]) json_string(w, "failure", c->failure); /* fitted: not its family's form */
  json_end_object(w);
}

static void json_generic(json_writer *w, const dx_result *r) {
  if (!r->has_generic) {
    json_null(w, "generic");
    return;
  }
  const dx_generic *g = &r->generic;
  json_begin_object(w, "generic");
  json_string(w, "family", g->name);
  json_string(w, "acts_on", g->acts_on);
  json_string(w, "unit", g->unit);
  json_begin_array(w, "terms");
  for (int j = 0; j < g->n_terms; j++) {
    json_begin_object(w, NULL);
    json_string(w, "name", g->term_name[j]);
    json_string(w, "unit", g->term_unit[j]);
    json_number(w, "value", g->value[j]);
    json_number(w, "stderr", g->stderr_[j]);
    json_bool(w, "at_bound", g->at_bound[j]);
    json_bool(w, "resolved", dx_generic_term_resolved(g, j));
    json_end_object(w);
  }
  json_end_array(w);
  json_number(w, "rms_angle_rad", g->rms_angle_rad);
  json_number(w, "delta_bic", g->delta_bic);
  json_string(w, "interpretation", g->interpretation);
  json_begin_array(w, "rivals"); /* other families near their floor, best first */
  for (int k = 0; k < g->n_rivals; k++) {
    json_begin_object(w, NULL);
    json_string(w, "family", g->rival[k]);
    json_number(w, "bic_above_chosen", g->rival_bic_above[k]);
    json_end_object(w);
  }
  json_end_array(w);
  json_end_object(w);
}

int cli_diagnose_json(ab_ctx *ctx, const char *cmd, const dx_result *r, const char *design, const char *recording) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_string(&w, "design", design);
  json_string(&w, "recording", recording);
  json_model(&w, "base", &r->base, &r->mismatch, r->base_fit);
  json_windows(&w, "mismatch", &r->mismatch);
  json_phases(&w, "phases", &r->mismatch);
  json_begin_array(&w, "added");
  for (int i = 0; i < r->n_added; i++) {
    dx_unsure u;
    json_candidate(&w, &r->added[i], r->final_mismatch.adequate, dx_size_unsure(r, i, &u));
  }
  json_end_array(&w);
  json_begin_array(&w, "removed");
  for (int i = 0; i < r->n_removed; i++) {
    json_begin_object(&w, NULL);
    json_string(&w, "effect", r->removed[i].effect.effect);
    json_int(&w, "round", r->removed[i].round);
    json_number(&w, "delta_bic", r->removed[i].delta_bic);
    json_bool(&w, "replaced_by_correction", r->removed[i].by_correction);
    json_end_object(&w);
  }
  json_end_array(&w);
  json_generic(&w, r);
  json_begin_array(&w, "rounds");
  for (int k = 0; k < r->n_rounds; k++) {
    json_begin_array(&w, NULL);
    for (int i = 0; i < r->round[k].n_candidates; i++) json_candidate(&w, &r->round[k].candidate[i], -1, 0);
    json_end_array(&w);
  }
  json_end_array(&w);
  json_model(&w, "final", &r->final, &r->final_mismatch, r->final_fit);
  json_windows(&w, "remaining", &r->final_mismatch);
  json_phases(&w, "final_phases", &r->final_mismatch);
  json_string(&w, "verdict_class", dx_verdict_class_name(r->verdict_class));
  json_string(&w, "verdict", r->verdict);
  json_number(&w, "wall_time_s", r->wall_time_s);
  json_int(&w, "fits", r->n_fits);
  json_bool(&w, "stopped_at_floor", r->stopped_at_floor);
  json_end_object(&w);
  int rc = b.p ? cli_write(ctx, cmd, "-", b.p, b.len) : CLI_FAILED;
  ab_buf_free(&b);
  return rc;
}
