/* cmd_diagnose.c -- `autobal diagnose DESIGN REC.csv`: what the model
 * leaves out of a recording, added, refitted, and shown. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "diagnose/diagnose.h"
#include "report/diagnose_report.h"

static const char *help =
    "usage: autobal diagnose DESIGN REC.csv [--params K1,K2,...] [--set KEY=VALUE ...] [--json]\n"
    "                        [--report DIR] [--bic-threshold 10] [--no-generic] [--no-nuisance]\n"
    "                        [--geometry-tol R] [--threads N] [--columns OLD=NEW,...]\n"
    "\n"
    "1. fit DESIGN's model to the recording (parameters as in `autobal fit`, default\n"
    "   fluid.beta_fl,friction.mu);\n"
    "2. locate the mismatch: per phase of the run-up (acceleration, critical-speed passage,\n"
    "   approach to nominal speed, positioning, synchronous running) and in 1 s windows, where\n"
    "   the psi residual is systematic (chi-square against the noise, runs test), and its\n"
    "   components at harmonics of psi;\n"
    "3. name every candidate the design leaves off (drag_reynolds, rolling_friction,\n"
    "   static_rolling_friction, race_eccentricity, race_lobes, ekman_spinup, virtual_mass,\n"
    "   bushing_viscoelastic; mark_offset: the recording's rotor mark off the unbalance;\n"
    "   mark_delay: its rotor angle taken later than its ball angles) with its\n"
    "   signature, ranked against the mismatch, and every one the\n"
    "   design has on at other values (virtual_mass_values, ...: its parameters freed from the\n"
    "   design's; added only if that reaches the noise floor), the rotor's support among them\n"
    "   (rotor_support_values: natural frequency and damping ratio, or stiffness and damping in\n"
    "   N/m and N s/m where the design gives those);\n"
    "4. fit each switched on (in parallel), compare by BIC and a likelihood-ratio test;\n"
    "5. add the best significant one (BIC down by more than the threshold, LR test p < 0.01 when\n"
    "   nested, its size more than 5 standard errors from zero, no parameter left on a bound, at\n"
    "   least 20 % of the misfit above the noise floor explained) and\n"
    "   after each addition refit without each effect added before, dropping what no longer earns\n"
    "   its place; a best candidate that explains 90 % of the misfit but stops short of the floor\n"
    "   (a refit) or leaves a base value on a bound is taken tentatively for one more round, kept\n"
    "   only if an effect added there brings the model to the floor; when no named effect is\n"
    "   added, pairs of laws (drag, friction, Ekman spin-up, the support's values) are fitted\n"
    "   together afresh, and one that reaches the floor enters as two effects (where named\n"
    "   effects were added and the model still misses, on the base model, replacing them if\n"
    "   it does better);\n"
    "6. if the model is still above the noise floor (camera noise plus what the rotor angle's noise\n"
    "   does through the drive), fit a generic correction in the equations of motion from basis\n"
    "   families that each mean a kind of physics (rotor_harmonic: race geometry; lab_harmonic:\n"
    "   forces fixed in space; slip_race / slip_fluid: a friction or drag law; rotor_speed; time;\n"
    "   beta_time / beta_speed / fluid_slip: fluid coupling; rotor_side / support_law: the\n"
    "   support, linear and direction-dependent or isotropic and nonlinear; unbalance_time: an\n"
    "   unbalance that changes during the run; unbalance_step: one that changes once, its\n"
    "   onset scanned over the run), each on the current\n"
    "   model and on the base model: ranked by one Gauss-Newton step, those near the best\n"
    "   screened, the three most promising fitted in full; add the best significant one;\n"
    "7. judge the final model with the same tests as the base.\n"
    "--json prints base, mismatch, phases, added, removed, generic (with rivals: other families near\n"
    "their floor), final (with base: statistics and params, the fitted values with their standard\n"
    "errors), remaining, final_phases (a phase is sensitive where its noise floor is 5 per frame or\n"
    "more; drive_ and geometry_chi2_per_frame are the floor's two shares), verdict_class\n"
    "(adequate, explained, partly_explained, unexplained) and verdict; --report DIR writes\n"
    "DIR/index.html (a folder that cannot be written is reported before the work starts);\n"
    "--no-generic skips step 6; --no-nuisance fits the base parameters alone (by default\n"
    "rotor.unbalance_g_mm and ball.mass_g are fitted alongside in every model: a real rig's\n"
    "geometry is never the design's, and the capacity ratio decides where the ball settles);\n"
    "--geometry-tol R is the relative one-sigma tolerance of the geometry that is not fitted\n"
    "(track radius, ball diameter; default 1e-3, 0 off), added to every standard error as in\n"
    "`autobal fit`; --threads N runs the candidates on N threads; --columns maps a\n"
    "camera tool's column names as in `autobal fit`. See docs/diagnosis.md.\n";

int cli_diagnose_json(ab_ctx *ctx, const char *cmd, const dx_result *r, const char *design, const char *recording);

static void print_text(const dx_result *r) {
  printf("base model: RMS psi %.4g rad, RMS ball speed %.4g rad/s, BIC %.1f\n", r->base.rms_angle_rad,
         r->base.rms_speed_rad_s, r->base.bic);
  printf("mismatch by phase (share of squared residual, chi^2 per frame, runs z):\n");
  for (int p = 0; p < DX_N_PHASES; p++) {
    const dx_phase_stats *s = &r->mismatch.phase[p];
    printf("  %-27s %5.1f-%5.1f s  %5.1f %%  %6.2f (floor %4.2f)  %6.1f %s\n", dx_phase_name(p), s->t_start_s,
           s->t_end_s, 100 * s->share, s->chi2_per_frame, s->floor_per_frame, s->runs_z, s->systematic ? "SYSTEMATIC" : "");
  }
  for (int k = 0; k < r->n_rounds; k++) {
    printf("round %d candidates (delta BIC against the current model):\n", k + 1);
    for (int i = 0; i < r->round[k].n_candidates; i++) {
      const dx_candidate *c = &r->round[k].candidate[i];
      printf("  %s %-24s %+10.1f  %s\n", i == r->round[k].chosen ? "*" : " ", c->effect, c->delta_bic,
             c->failure); /* a fitted one's: why it is not its form */
    }
  }
  for (int i = 0; i < r->n_added; i++) {
    printf("added %s:", r->added[i].effect);
    for (int j = 0; j < r->added[i].n_params; j++) {
      if (r->added[i].param_at_bound[j]) printf(" %s = %.5g (at bound)", r->added[i].param_name[j], r->added[i].param_value[j]);
      else printf(" %s = %.5g +- %.2g", r->added[i].param_name[j], r->added[i].param_value[j], r->added[i].param_stderr[j]);
    }
    printf("\n");
  }
  for (int i = 0; i < r->n_removed; i++)
    printf("removed %s after round %d (delta BIC %+.1f)\n", r->removed[i].effect.effect, r->removed[i].round,
           r->removed[i].delta_bic);
  if (r->has_generic) {
    const dx_generic *g = &r->generic;
    printf("generic correction %s (%s):", g->name, g->unit);
    for (int j = 0; j < g->n_terms; j++) {
      /* a term in another unit than the family's says so */
      const char *unit = strcmp(g->term_unit[j], g->unit) != 0 ? g->term_unit[j] : "";
      if (g->at_bound[j]) printf(" %s = %.4g%s%s (at a bound: not resolved);", g->term_name[j], g->value[j], *unit ? " " : "", unit);
      else if (isinf(g->stderr_[j])) printf(" %s = %.4g%s%s (not resolved);", g->term_name[j], g->value[j], *unit ? " " : "", unit);
      else printf(" %s = %.4g +- %.2g%s%s;", g->term_name[j], g->value[j], g->stderr_[j], *unit ? " " : "", unit);
    }
    printf("\n");
  }
  printf("final model's parameters:");
  for (int j = 0; r->final_fit && j < ab_fit_n_params(r->final_fit); j++) {
    const ab_fit *f = r->final_fit;
    if (ab_fit_at_bound(f, j)) printf(" %s = %.6g (at bound);", ab_fit_param_name(f, j), ab_fit_value(f, j));
    else printf(" %s = %.6g +- %.2g;", ab_fit_param_name(f, j), ab_fit_value(f, j), ab_fit_stderr(f, j));
  }
  printf("\n");
  printf("final model: %s (chi^2 %.3g x the noise floor)\n", r->final_mismatch.adequate ? "adequate" : "NOT adequate",
         r->final_mismatch.excess);
  printf("verdict (%s): %s\n", dx_verdict_class_name(r->verdict_class), r->verdict);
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
  case 'g': a->o.generic = 0; return CLI_OK;
  case 'n': a->o.n_nuisance = 0; return CLI_OK;
  case 'G': return cli_geometry_tol(a->cmd, arg, &a->o.fit.geometry_tolerance);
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
  if (rc == CLI_OK && c->json) rc = cli_diagnose_json(ctx, cmd, &r, design_path, rec_path);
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
                                      {"no-generic", no_argument, 0, 'g'},
                                      {"no-nuisance", no_argument, 0, 'n'},
                                      {"geometry-tol", required_argument, 0, 'G'},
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
