/* cmd_fit.c -- `autobal fit DESIGN REC.csv`: identify design parameters from
 * a camera recording (ab_fit_run), print them as a table or JSON, and
 * optionally write the HTML report (src/report/fit_report.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "core/design.h"
#include "io/json.h"
#include "report/fit_report.h"

static const char *help =
    "usage: autobal fit DESIGN REC.csv [--params K1,K2,...] [--set KEY=VALUE ...] [--speed]\n"
    "                   [--loss none|huber|cauchy] [--loss-scale S] [--starts N] [--geometry-tol R]\n"
    "                   [--end S] [--threads N]\n"
    "                   [--columns OLD=NEW,...] [--json] [--report DIR]\n"
    "\n"
    "Identify parameters of DESIGN from a recording REC.csv (docs/recording-format.md: rotor and ball angles\n"
    "at the frame times). The rotor of the model is driven by the recorded rotor angle, smoothed\n"
    "by a cubic B-spline; residuals are on the unwrapped psi, the ball angle relative to that\n"
    "smoothed rotor angle, of every ball (ball_angle_rad, ball1_angle_rad, ...) at every frame\n"
    "where the rotor and that ball were detected, each weighted by its own ball's noise of psi\n"
    "estimated from the data, and (--speed) also on the ball speeds (the design must have as\n"
    "many balls as the recording, ball.count). Levenberg-Marquardt\n"
    "(Ceres) with CVODES sensitivities fits a short first stretch of the recording from several\n"
    "starting points, then lengthens the stretch until it covers the whole recording. Fluid\n"
    "density and viscosity stated in the recording's metadata override the design's. The start\n"
    "values are the design's (after --set); each parameter is bounded to its key's physical range\n"
    "and, for positive keys, to a factor 50 of its start (ball.mass_g 1.25, a ball is weighed;\n"
    "rotor.unbalance_g_mm 3).\n"
    "\n"
    "  --params K1,K2   design keys to fit, comma-separated (default fluid.beta_fl,friction.mu);\n"
    "                   any real-valued key of 'autobal keys' can be named, at most 16\n"
    "  --set KEY=VALUE  override a design key (repeatable); sets the start of a fitted key\n"
    "  --speed          also fit the ball speed (needs a ball_speed_rad_s column, and\n"
    "                   ball<i>_speed_rad_s for more balls, see 'autobal record --speeds')\n"
    "  --loss L         none (least squares, default), huber or cauchy: a robust loss that\n"
    "                   down-weights outlier frames (mis-detections)\n"
    "  --loss-scale S   where the robust loss starts, in noise sigmas (default 3)\n"
    "  --starts N       starting points of the first stage (default 5): the design's values and\n"
    "                   points spread over a factor 0.5..2 of them\n"
    "  --geometry-tol R relative one-sigma tolerance of the rig's geometry (track radius, ball\n"
    "                   diameter and mass, those not fitted; default 1e-3, 0 off): what it moves\n"
    "                   the fitted values by is added to their standard errors\n"
    "  --end S          fit on t <= S seconds only (the rest of the recording is still shown,\n"
    "                   the model run on past S): a stretch where the camera lost the ball, or\n"
    "                   a check that the values hold on part of the run\n"
    "  --threads N      starts run in parallel on N threads (default: OpenMP's choice)\n"
    "  --columns MAP    read a camera tool's own column names: OLD=NEW pairs, comma-separated,\n"
    "                   e.g. --columns time=t_s,disc=rotor_angle_rad,ball=ball_angle_rad\n"
    "  --json           print one JSON object: design, recording, params (name, value, stderr,\n"
    "                   initial, stderr_geometry: the geometry tolerance's part), correlation\n"
    "                   (matrix), cost_initial, cost_final (1/2 chi^2), rms_angle_rad,\n"
    "                   rms_speed_rad_s, sigma_psi_rad, geometry_tolerance, sigma_speed_rad_s\n"
    "                   (every ball's, pooled), drive_replicates_flipped (drive-bootstrap\n"
    "                   replicates the fitted model answered with a jump: it is fragile),\n"
    "                   geometry_flipped (geometry keys whose tolerance made it jump),\n"
    "                   n_frames, n_residuals, balls (one object a ball: rms_psi_rad,\n"
    "                   sigma_psi_rad, rms_speed_rad_s, n_frames),\n"
    "                   iterations, converged, stages, n_simulations, cvodes_time_s\n"
    "                   (summed over threads), wall_time_s\n"
    "  --report DIR     write DIR/index.html: a self-contained page with the fit's numbers,\n"
    "                   measured and fitted speeds and psi, residuals, and C_D* against Re*\n"
    "                   (built aside and moved in when complete; a folder that cannot be\n"
    "                   written is reported before the fit runs)\n"
    "Without --json a table is printed: parameter, fitted value +- standard error, relative\n"
    "standard error, start value; then costs, RMS residuals and the solver's effort.\n"
    "Standard errors come from the fit's covariance with the noise estimated from the data;\n"
    "they hold when the model describes the recording, i.e. when the psi residual (see\n"
    "--report) scatters like noise, and are optimistic when it shows a pattern.\n"
    "Exit status: 0 success, 1 bad design, recording or parameter, a failed fit or a write\n"
    "error (a full disk behind stdout included), 2 bad usage.\n";

static void progress(void *user, const char *what) {
  (void)user;
  cli_progress("fit: %s", what);
}

/* Every named key must be a real-valued design key: checked before the
 * recording is read, so a typo is reported at once and names the key. */
static int check_params(ab_ctx *ctx, const char *cmd, const ab_fit_options *o) {
  for (int j = 0; j < o->n_params; j++) {
    int id = des_key_id(o->params[j]);
    if (id < 0) {
      des_fail_unknown(ctx, "--params", o->params[j]);
      return cli_report(ctx, cmd);
    }
    if (ab_keys[id].type != AB_T_NUM) {
      return cli_error(cmd, "--params: key '%s' has type %s; only number keys can be fitted",
                       o->params[j], ab_schema_type(id));
    }
  }
  return CLI_OK;
}

static int emit_json(const char *cmd, const char *design, const char *rec, const ab_fit *fit,
                     const ab_fit_summary *s, double end_s) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  int np = ab_fit_n_params(fit);
  json_begin_object(&w, NULL);
  json_string(&w, "design", design);
  json_string(&w, "recording", rec);
  json_number(&w, "end_s", end_s > 0 ? end_s : NAN); /* null: the whole recording */
  json_begin_array(&w, "params");
  for (int i = 0; i < np; i++) {
    json_begin_object(&w, NULL);
    json_string(&w, "name", ab_fit_param_name(fit, i));
    json_number(&w, "value", ab_fit_value(fit, i));
    json_number(&w, "stderr", ab_fit_stderr(fit, i));
    json_number(&w, "initial", ab_fit_initial_value(fit, i));
    json_number(&w, "stderr_geometry", ab_fit_stderr_geometry(fit, i));
    json_bool(&w, "at_bound", ab_fit_at_bound(fit, i));
    json_bool(&w, "resolved", ab_fit_resolved(fit, i)); /* false: the recording does not determine it */
    json_end_object(&w);
  }
  json_end_array(&w);
  json_begin_array(&w, "correlation");
  for (int i = 0; i < np; i++) {
    json_begin_array(&w, NULL);
    for (int j = 0; j < np; j++) json_number(&w, NULL, ab_fit_correlation(fit, i, j));
    json_end_array(&w);
  }
  json_end_array(&w);
  json_number(&w, "cost_initial", s->cost_initial);
  json_number(&w, "cost_final", s->cost_final);
  json_number(&w, "rms_angle_rad", s->rms_angle_rad);
  json_number(&w, "rms_speed_rad_s", s->rms_speed_rad_s);
  json_number(&w, "sigma_psi_rad", s->sigma_psi_rad);
  json_number(&w, "geometry_tolerance", s->geometry_tolerance);
  json_number(&w, "sigma_speed_rad_s", s->sigma_speed_rad_s);
  json_int(&w, "drive_replicates_flipped", s->n_drive_flipped);
  json_int(&w, "geometry_flipped", s->n_geometry_flipped);
  json_int(&w, "n_frames", s->n_frames);
  json_int(&w, "n_residuals", s->n_residuals);
  json_begin_array(&w, "balls");
  for (int k = 0; k < ab_fit_n_balls(fit); k++) {
    ab_fit_ball ball;
    ab_fit_get_ball(fit, k, &ball);
    json_begin_object(&w, NULL);
    json_number(&w, "rms_psi_rad", ball.rms_psi_rad);
    json_number(&w, "sigma_psi_rad", ball.sigma_psi_rad);
    json_number(&w, "rms_speed_rad_s", ball.rms_speed_rad_s);
    json_int(&w, "n_frames", ball.n_frames);
    json_end_object(&w);
  }
  json_end_array(&w);
  json_int(&w, "iterations", s->iterations);
  json_bool(&w, "converged", s->converged);
  json_int(&w, "stages", s->n_stages);
  json_int(&w, "n_simulations", s->n_simulations);
  json_number(&w, "cvodes_time_s", s->cvodes_time_s);
  json_number(&w, "wall_time_s", s->wall_time_s);
  json_end_object(&w);
  int rc = b.p ? cli_emit(cmd, b.p, b.len) : cli_error(cmd, "out of memory for the JSON");
  ab_buf_free(&b);
  return rc;
}

static void print_text(const char *design, const char *rec, const ab_fit *fit,
                       const ab_fit_summary *s, double end_s) {
  int np = ab_fit_n_params(fit), w = 9;
  for (int i = 0; i < np; i++) {
    int l = (int)strlen(ab_fit_param_name(fit, i));
    if (l > w) w = l;
  }
  printf("%s fitted to %s: %ld frames, %s\n", design, rec, s->n_frames,
         s->converged ? "converged" : "NOT converged");
  if (end_s > 0) printf("  on t <= %g s only (--end); the RMS below covers every frame\n", end_s);
  printf("\n");
  printf("  %-*s  %25s  %9s  %12s\n", w, "parameter", "value +- stderr", "rel. err", "start");
  for (int i = 0; i < np; i++) {
    double v = ab_fit_value(fit, i), e = ab_fit_stderr(fit, i);
    char vt[48], et[48], ve[128], rel[32];
    int ex = rp_fit_format(v, e, vt, et, sizeof vt);
    if (ex) snprintf(ve, sizeof ve, "(%s +- %s)e%d", vt, et, ex);
    else snprintf(ve, sizeof ve, "%s +- %s", vt, et);
    if (isfinite(e) && v != 0)
      snprintf(rel, sizeof rel, "%.2g %%", 100 * e / fabs(v));
    else
      snprintf(rel, sizeof rel, "-");
    char st[48], dummy[48], start[64];
    int sx = rp_fit_format(ab_fit_initial_value(fit, i), NAN, st, dummy, sizeof st);
    snprintf(start, sizeof start, sx ? "%se%d" : "%s", st, sx);
    printf("  %-*s  %25s  %9s  %12s\n", w, ab_fit_param_name(fit, i), ve, rel, start);
  }
  for (int i = 0; i < np; i++)
    if (!ab_fit_resolved(fit, i))
      printf("\n  %s is not resolved by this recording: it trades exactly against the other parameters\n"
             "  (or moves nothing), so its standard error is not known, not small\n", ab_fit_param_name(fit, i));
  if (s->geometry_tolerance > 0)
    printf("\n  the standard errors include a %.3g %% tolerance of the rig's geometry (--geometry-tol);\n"
           "  without it %s's would be %.2g\n", 100 * s->geometry_tolerance, ab_fit_param_name(fit, 0),
           sqrt(fmax(0, pow(ab_fit_stderr(fit, 0), 2) - pow(ab_fit_stderr_geometry(fit, 0), 2))));
  if (s->n_drive_flipped > 0)
    printf("\n  %d drive-bootstrap replicates made the fitted model jump (a ball near a friction threshold):\n"
           "  its prediction is fragile to the rotor angle's noise\n", s->n_drive_flipped);
  if (s->n_geometry_flipped > 0)
    printf("\n  %d geometry key%s moved by the tolerance made the fitted model jump: left out of the standard\n"
           "  errors; its prediction is fragile to the rig's geometry\n", s->n_geometry_flipped,
           s->n_geometry_flipped == 1 ? "" : "s");
  if (np == 2) {
    printf("\n  correlation %s / %s: %+.3f\n", ab_fit_param_name(fit, 0), ab_fit_param_name(fit, 1),
           ab_fit_correlation(fit, 0, 1));
  } else if (np > 2) {
    printf("\n  %-*s", w + 6, "correlation");
    for (int j = 0; j < np; j++) printf("   [%2d]", j + 1);
    printf("\n");
    for (int i = 0; i < np; i++) {
      printf("  %-*s  [%2d]", w, ab_fit_param_name(fit, i), i + 1);
      for (int j = 0; j < np; j++) printf(" %+6.3f", ab_fit_correlation(fit, i, j));
      printf("\n");
    }
  }
  printf("\n  cost (1/2 chi^2)  %.6g at the start -> %.6g at the fit\n", s->cost_initial,
         s->cost_final);
  printf("  RMS residual      psi %.4g rad (noise estimated %.4g rad)", s->rms_angle_rad,
         s->sigma_psi_rad);
  if (isfinite(s->rms_speed_rad_s)) printf(", ball speed %.4g rad/s", s->rms_speed_rad_s);
  for (int k = 0; ab_fit_n_balls(fit) > 1 && k < ab_fit_n_balls(fit); k++) {
    ab_fit_ball ball;
    ab_fit_get_ball(fit, k, &ball);
    printf("\n    ball %d          psi %.4g rad (noise %.4g rad), %ld frames", k, ball.rms_psi_rad, ball.sigma_psi_rad,
           ball.n_frames);
  }
  printf("\n  effort            %d stages, %d iterations, %ld simulations, CVODES %.2f s (all "
         "threads), wall %.2f s\n",
         s->n_stages, s->iterations, s->n_simulations, s->cvodes_time_s, s->wall_time_s);
}

typedef struct fit_args {
  const char *cmd, *columns;
  char *params_buf;
  ab_fit_options o;
} fit_args;

static int on_option(void *user, int val, const char *arg) {
  fit_args *a = user;
  ab_fit_options *o = &a->o;
  const char *cmd = a->cmd;
  switch (val) {
  case 'p':
    free(a->params_buf);
    if (!(a->params_buf = strdup(arg))) return cli_error(cmd, "out of memory");
    return cli_parse_names(cmd, "--params", a->params_buf, AB_FIT_MAX_PARAMS, o->params, &o->n_params);
  case 'v': o->use_speed = 1; return CLI_OK;
  case 'l':
    if (strcmp(arg, "none") == 0) o->loss = 0;
    else if (strcmp(arg, "huber") == 0) o->loss = 1;
    else if (strcmp(arg, "cauchy") == 0) o->loss = 2;
    else return cli_usage(cmd, "--loss: '%s' is not none, huber or cauchy", arg);
    return CLI_OK;
  case 'L':
    if (cli_number(cmd, "--loss-scale", arg, &o->loss_scale)) return CLI_USAGE;
    return o->loss_scale > 0 ? CLI_OK : cli_usage(cmd, "--loss-scale must be positive");
  case 'n': return cli_parse_count(cmd, "--starts", arg, 1, 100000, &o->n_starts);
  case 'G': return cli_geometry_tol(cmd, arg, &o->geometry_tolerance);
  case 'e':
    if (cli_number(cmd, "--end", arg, &o->end_s)) return CLI_USAGE;
    return o->end_s > 0 ? CLI_OK : cli_usage(cmd, "--end must be positive (seconds)");
  default: a->columns = arg; return CLI_OK;
  }
}

/* Design, recording and fit; the numbers are printed before the report is
 * written, so a report that cannot be written does not lose them. */
static int run(const char *cmd, const cli_common *c, fit_args *a, const char *design_path,
               const char *rec_path) {
  ab_ctx *ctx = ab_ctx_create();
  if (!ctx) return cli_error(cmd, "out of memory");
  ab_design *d = cli_load_design(ctx, cmd, design_path, &c->sets);
  ab_recording *rec = NULL;
  ab_fit *fit = NULL;
  cli_report_dir dir = {0};
  int rc = d ? check_params(ctx, cmd, &a->o) : CLI_FAILED;
  if (rc == CLI_OK && ab_recording_load_columns(ctx, rec_path, a->columns, &rec) != AB_OK)
    rc = cli_report(ctx, cmd);
  if (rc == CLI_OK && ab_recording_check_design(ctx, rec, d) != AB_OK) rc = cli_report(ctx, cmd);
  if (rc == CLI_OK) rc = cli_report_begin(ctx, cmd, c->report, &dir);
  if (rc == CLI_OK) {
    a->o.progress = progress;
    int status = ab_fit_run(ctx, d, rec, &a->o, &fit);
    cli_progress("%s", "");
    if (status != AB_OK) rc = cli_report(ctx, cmd);
  }
  ab_fit_summary s;
  if (rc == CLI_OK && ab_fit_get_summary(fit, &s) != AB_OK) rc = cli_report(ctx, cmd);
  if (rc == CLI_OK && c->json) rc = emit_json(cmd, design_path, rec_path, fit, &s, a->o.end_s);
  else if (rc == CLI_OK) print_text(design_path, rec_path, fit, &s, a->o.end_s), fflush(stdout);
  if (rc == CLI_OK && c->report) {
    cli_progress("fit: writing %s/index.html", c->report);
    fit_drag_law law;
    fit_drag_law_sample(ctx, fit, &law);
    int status = rp_fit_report_write(ctx, fit, &law, design_path, rec_path, dir.tmp);
    cli_progress("%s", "");
    rc = status == AB_OK ? cli_report_commit(ctx, cmd, &dir) : cli_report(ctx, cmd);
  }
  cli_report_abort(&dir);
  ab_fit_destroy(fit);
  ab_recording_destroy(rec);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}

int cmd_fit(int argc, char **argv) {
  const char *cmd = "fit";
  fit_args a = {.cmd = cmd};
  ab_fit_options_default(&a.o);
  static const struct option own[] = {{"params", required_argument, 0, 'p'},
                                      {"speed", no_argument, 0, 'v'},
                                      {"loss", required_argument, 0, 'l'},
                                      {"loss-scale", required_argument, 0, 'L'},
                                      {"starts", required_argument, 0, 'n'},
                                      {"geometry-tol", required_argument, 0, 'G'},
                                      {"end", required_argument, 0, 'e'},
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
  free(a.params_buf);
  return rc == CLI_HELP ? CLI_OK : rc;
}
