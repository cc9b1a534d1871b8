/* cmd_diagnose.c -- `autobal diagnose DESIGN REC.csv`: what the model
 * leaves out of a recording, added, refitted, and shown. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "diagnose/diagnose.h"
#include "io/json.h"
#include "report/diagnose_report.h"

static const char *help =
    "usage: autobal diagnose DESIGN REC.csv [--params K1,K2,...] [--set KEY=VALUE ...] [--json]\n"
    "                        [--report DIR] [--bic-threshold 10] [--threads N]\n"
    "                        [--columns OLD=NEW,...]\n"
    "\n"
    "1. fit DESIGN's model to the recording (parameters as in `autobal fit`, default\n"
    "   fluid.beta_fl,friction.mu);\n"
    "2. locate the mismatch: per phase of the run-up (acceleration, critical-speed passage,\n"
    "   approach to nominal speed, positioning, synchronous running) and in 1 s windows, where\n"
    "   the psi residual is systematic (chi-square against the noise, runs test), and its\n"
    "   components at harmonics of psi;\n"
    "3. name every candidate the design leaves off (drag_reynolds, rolling_friction,\n"
    "   static_rolling_friction, race_eccentricity, race_lobes, ekman_spinup, virtual_mass,\n"
    "   bushing_viscoelastic) with its signature, ranked against the mismatch;\n"
    "4. fit each switched on (in parallel), compare by BIC and a likelihood-ratio test;\n"
    "5. add the best significant one (BIC down by more than the threshold, LR test p < 0.01 when\n"
    "   nested, its size more than 5 standard errors from zero) and repeat until none is.\n"
    "--json prints base, mismatch, added, final, verdict; --report DIR writes DIR/index.html\n"
    "(a folder that cannot be written is reported before the work starts); --threads N runs\n"
    "the candidates on N threads; --columns maps a camera tool's column names as in `autobal fit`.\n";

static void json_stats(json_writer *w, const char *key, const dx_model_stats *s) {
  json_begin_object(w, key);
  json_number(w, "rms_angle_rad", s->rms_angle_rad);
  json_number(w, "rms_speed_rad_s", s->rms_speed_rad_s);
  json_number(w, "bic", s->bic);
  json_number(w, "aicc", s->aicc);
  json_number(w, "chi2", s->chi2);
  json_int(w, "n_params", s->n_params);
  json_end_object(w);
}

static void json_candidate(json_writer *w, const dx_candidate *c) {
  json_begin_object(w, NULL);
  json_string(w, "effect", c->effect);
  json_begin_array(w, "params");
  for (int j = 0; j < c->n_params; j++) {
    json_begin_object(w, NULL);
    json_string(w, "name", c->param_name[j]);
    json_number(w, "value", c->param_value[j]);
    json_number(w, "stderr", c->param_stderr[j]);
    json_end_object(w);
  }
  json_end_array(w);
  json_number(w, "delta_bic", c->delta_bic);
  json_number(w, "lr_p_value", c->lr_p_value);
  json_number(w, "rms_angle_rad", c->stats.rms_angle_rad);
  json_number(w, "score", c->score);
  json_bool(w, "fitted", c->fitted);
  json_end_object(w);
}

static int emit_json(const char *cmd, const dx_result *r, const char *design, const char *recording) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_string(&w, "design", design);
  json_string(&w, "recording", recording);
  json_stats(&w, "base", &r->base);
  json_begin_array(&w, "mismatch");
  for (int i = 0; i < r->mismatch.n_windows; i++) {
    const dx_window *win = &r->mismatch.window[i];
    json_begin_object(&w, NULL);
    json_number(&w, "t_start_s", win->t_start_s);
    json_number(&w, "t_end_s", win->t_end_s);
    json_string(&w, "phase", dx_phase_name(win->phase));
    json_number(&w, "share", win->share);
    json_end_object(&w);
  }
  json_end_array(&w);
  json_begin_array(&w, "phases");
  for (int p = 0; p < DX_N_PHASES; p++) {
    const dx_phase_stats *s = &r->mismatch.phase[p];
    json_begin_object(&w, NULL);
    json_string(&w, "phase", dx_phase_name(p));
    json_number(&w, "t_start_s", s->t_start_s);
    json_number(&w, "t_end_s", s->t_end_s);
    json_number(&w, "share", s->share);
    json_number(&w, "chi2_per_frame", s->chi2_per_frame);
    json_number(&w, "runs_z", s->runs_z);
    json_bool(&w, "systematic", s->systematic);
    json_end_object(&w);
  }
  json_end_array(&w);
  json_begin_array(&w, "added");
  for (int i = 0; i < r->n_added; i++) json_candidate(&w, &r->added[i]);
  json_end_array(&w);
  json_begin_array(&w, "rounds");
  for (int k = 0; k < r->n_rounds; k++) {
    json_begin_array(&w, NULL);
    for (int i = 0; i < r->round[k].n_candidates; i++) json_candidate(&w, &r->round[k].candidate[i]);
    json_end_array(&w);
  }
  json_end_array(&w);
  json_stats(&w, "final", &r->final);
  json_string(&w, "verdict", r->verdict);
  json_number(&w, "wall_time_s", r->wall_time_s);
  json_int(&w, "fits", r->n_fits);
  json_end_object(&w);
  int rc = b.p ? cli_emit(cmd, b.p, b.len) : cli_error(cmd, "out of memory for the JSON");
  ab_buf_free(&b);
  return rc;
}

static void print_text(const dx_result *r) {
  printf("base model: RMS psi %.4g rad, RMS ball speed %.4g rad/s, BIC %.1f\n", r->base.rms_angle_rad,
         r->base.rms_speed_rad_s, r->base.bic);
  printf("mismatch by phase (share of squared residual, chi^2 per frame, runs z):\n");
  for (int p = 0; p < DX_N_PHASES; p++) {
    const dx_phase_stats *s = &r->mismatch.phase[p];
    printf("  %-27s %5.1f-%5.1f s  %5.1f %%  %6.2f  %6.1f %s\n", dx_phase_name(p), s->t_start_s,
           s->t_end_s, 100 * s->share, s->chi2_per_frame, s->runs_z, s->systematic ? "SYSTEMATIC" : "");
  }
  for (int k = 0; k < r->n_rounds; k++) {
    printf("round %d candidates (delta BIC against the current model):\n", k + 1);
    for (int i = 0; i < r->round[k].n_candidates; i++) {
      const dx_candidate *c = &r->round[k].candidate[i];
      printf("  %s %-24s %+10.1f  %s\n", i == r->round[k].chosen ? "*" : " ", c->effect, c->delta_bic,
             c->fitted ? "" : c->failure);
    }
  }
  for (int i = 0; i < r->n_added; i++) {
    printf("added %s:", r->added[i].effect);
    for (int j = 0; j < r->added[i].n_params; j++)
      printf(" %s = %.5g +- %.2g", r->added[i].param_name[j], r->added[i].param_value[j],
             r->added[i].param_stderr[j]);
    printf("\n");
  }
  printf("%s\n", r->verdict);
}

static void on_progress(void *user, const char *what) {
  (void)user;
  cli_progress("diagnose: %s", what);
}

typedef struct dx_args {
  const char *cmd, *columns;
  char *params;
  dx_options o;
} dx_args;

static int on_option(void *user, int val, const char *arg) {
  dx_args *a = user;
  switch (val) {
  case 'p':
    free(a->params);
    if (!(a->params = strdup(arg))) return cli_error(a->cmd, "out of memory");
    return cli_parse_names(a->cmd, "--params", a->params, AB_FIT_MAX_PARAMS, a->o.fit.params,
                           &a->o.fit.n_params);
  case 'b': return cli_number(a->cmd, "--bic-threshold", arg, &a->o.bic_threshold);
  default: a->columns = arg; return CLI_OK;
  }
}

static int run(const char *cmd, const cli_common *c, dx_args *a, const char *design_path,
               const char *rec_path) {
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, design_path, &c->sets);
  ab_recording *rec = NULL;
  cli_report_dir dir = {0};
  int rc = d ? CLI_OK : CLI_FAILED;
  if (rc == CLI_OK && ab_recording_load_columns(ctx, rec_path, a->columns, &rec) != AB_OK)
    rc = cli_report(ctx, cmd);
  if (rc == CLI_OK && ab_recording_check_design(ctx, rec, d) != AB_OK) rc = cli_report(ctx, cmd);
  if (rc == CLI_OK) rc = cli_report_begin(ctx, cmd, c->report, &dir);
  dx_result r;
  int have = 0;
  if (rc == CLI_OK) {
    if (dx_diagnose(ctx, d, rec, &a->o, &r) != AB_OK) rc = cli_report(ctx, cmd);
    else have = 1;
    cli_progress("%s", "");
  }
  if (rc == CLI_OK && c->report) {
    if (rp_diagnose_report_write(ctx, &r, design_path, rec_path, dir.tmp) != AB_OK) rc = cli_report(ctx, cmd);
    else rc = cli_report_commit(ctx, cmd, &dir);
  }
  if (rc == CLI_OK && c->json) rc = emit_json(cmd, &r, design_path, rec_path);
  else if (rc == CLI_OK) print_text(&r);
  cli_report_abort(&dir);
  if (have) dx_result_free(&r);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}

int cmd_diagnose(int argc, char **argv) {
  const char *cmd = "diagnose";
  dx_args a = {.cmd = cmd};
  dx_options_default(&a.o);
  a.o.fit.progress = on_progress;
  static const struct option own[] = {{"params", required_argument, 0, 'p'},
                                      {"bic-threshold", required_argument, 0, 'b'},
                                      {"columns", required_argument, 0, 'c'},
                                      {0, 0, 0, 0}};
  cli_spec spec = {cmd, help, CLI_OPT_SET | CLI_OPT_JSON | CLI_OPT_REPORT | CLI_OPT_THREADS, own,
                   on_option, &a, 2, "DESIGN and REC.csv"};
  cli_common c;
  int first, rc = cli_parse(&spec, argc, argv, &c, &first);
  if (rc == CLI_OK) {
    if (c.n_threads) a.o.n_threads = c.n_threads;
    rc = run(cmd, &c, &a, argv[first], argv[first + 1]);
  }
  free(a.params);
  return rc == CLI_HELP ? CLI_OK : rc;
}
