/* cmd_sweep.c -- `autobal sweep DESIGN --fluids FILE`: every fluid of a
 * catalogue on a design, at one or more run-up accelerations. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "cli.h"
#include "design/design_json.h"
#include "design/front.h"
#include "report/pareto_report.h"

static const char *help =
    "usage: autobal sweep DESIGN --fluids FILE [--accel 2,6,10] [--set KEY=VALUE ...]\n"
    "                     [--threads N] [--json] [--report DIR]\n"
    "\n"
    "Evaluate every fluid of a catalogue on DESIGN: peak whirl amplitude until nominal\n"
    "speed, synchronisation delay, residual vibration and positioning error, with beta_fl\n"
    "carried from the design's fluid by the Ekman scaling beta ~ rho sqrt(nu).\n"
    "  --fluids FILE    CSV with header name,density_kg_m3,viscosity_mm2_s,source (25 degC\n"
    "                   values; data/fluids.csv is the bundled catalogue)\n"
    "  --accel LIST     run-up accelerations, rad/s^2, comma-separated (default: the design's)\n"
    "  --set KEY=VALUE  override a design key (repeatable)\n"
    "  --threads N      OpenMP threads (default: all)\n"
    "  --json           print every fluid's objectives, the non-dominated ones, hypervolumes\n"
    "  --report DIR     write DIR/index.html: the fluids in objective and design space\n";

static void print_table(const dsg_sweep *s, const dsg_catalogue *cat) {
  printf("\na = %g rad/s^2 (hypervolume %.4g m s, %.3f of the reference box)\n", s->accel_rad_s2,
         s->hypervolume_m_s, s->hypervolume_normalised);
  printf("  %-28s %9s %10s %10s %9s  %s\n", "fluid", "rho kg/m3", "nu mm2/s", "peak mm",
         "delay s", "");
  for (size_t j = 0; j < s->n; j++) {
    const dsg_point *p = &s->points[j];
    int on_front = 0;
    for (size_t k = 0; k < s->n_front; k++) on_front |= s->front[k] == j;
    char why[256];
    printf("  %-28s %9.1f %10.4g %10.4g %9.3f  %s%s\n", cat->fluid[j].name, p->density_kg_m3,
           p->viscosity_mm2_s, 1e3 * p->peak_amplitude_m, p->sync_delay_s,
           on_front ? "non-dominated" : "", dsg_feasible(p) ? "" : dsg_infeasible_text(p->infeasible, why, sizeof why));
    if (s->why && s->why[j]) printf("  %-28s   %s\n", "", s->why[j]);
  }
}

typedef struct sweep_args {
  const char *cmd, *fluids;
  int n_accel;
  double accel[DSG_MAX_ACCELS];
} sweep_args;

static int on_option(void *user, int val, const char *arg) {
  sweep_args *a = user;
  if (val == 'f') return a->fluids = arg, CLI_OK;
  return cli_parse_list(a->cmd, "--accel", arg, DSG_MAX_ACCELS, a->accel, &a->n_accel);
}

static int emit_json(const char *cmd, const char *path, const char *fluids, int n,
                     const dsg_problem *pb, const dsg_sweep *sw, const dsg_catalogue *cat,
                     double t0) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_string(&w, "design", path);
  json_string(&w, "catalogue", fluids);
  dsg_json_problem(&w, &pb[0]);
  dsg_json_sweeps(&w, n, pb, sw, cat);
  json_int(&w, "evaluations", (long)(cat->n * (size_t)n));
  json_number(&w, "wall_time_s", ab_clock_s() - t0);
  json_end_object(&w);
  int rc = b.p ? cli_emit(cmd, b.p, b.len) : cli_error(cmd, "out of memory for the JSON");
  ab_buf_free(&b);
  return rc;
}

int cmd_sweep(int argc, char **argv) {
  const char *cmd = "sweep";
  sweep_args a = {.cmd = cmd};
  static const struct option own[] = {{"fluids", required_argument, 0, 'f'},
                                      {"accel", required_argument, 0, 'a'},
                                      {0, 0, 0, 0}};
  cli_spec spec = {cmd, help, CLI_OPT_SET | CLI_OPT_JSON | CLI_OPT_REPORT | CLI_OPT_THREADS, own,
                   on_option, &a, 1, "one DESIGN file"};
  cli_common c;
  int first, rc = cli_parse(&spec, argc, argv, &c, &first);
  if (rc) return rc == CLI_HELP ? CLI_OK : rc;
  if (!a.fluids) return cli_usage(cmd, "--fluids FILE is required (e.g. data/fluids.csv)");
  const char *path = argv[first];
  if (!a.n_accel) a.accel[0] = NAN, a.n_accel = 1;
  int n = a.n_accel;

  double t0 = ab_clock_s();
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, path, &c.sets);
  rc = d ? CLI_OK : CLI_FAILED;
  dsg_catalogue cat = {0};
  cli_report_dir dir = {0};
  if (rc == CLI_OK && dsg_catalogue_load(ctx, a.fluids, &cat) != AB_OK) rc = cli_report(ctx, cmd);
  for (size_t i = 0; rc == CLI_OK && i < cat.n_warning; i++)
    fprintf(stderr, "autobal %s: warning: %s\n", cmd, cat.warning[i]);
  if (rc == CLI_OK) rc = cli_report_begin(ctx, cmd, c.report, &dir);
  dsg_problem pb[DSG_MAX_ACCELS] = {0};
  dsg_sweep sw[DSG_MAX_ACCELS] = {0};
  for (int i = 0; rc == CLI_OK && i < n; i++) {
    cli_progress("sweep: %zu fluids at %d of %d accelerations", cat.n, i + 1, n);
    if (dsg_problem_init(ctx, d, a.accel[i], &pb[i]) != AB_OK ||
        dsg_sweep_run(ctx, &pb[i], &cat, c.n_threads, &sw[i]) != AB_OK)
      rc = cli_report(ctx, cmd);
  }
  cli_progress("%s", "");
  if (rc == CLI_OK && c.report) {
    char file[4096];
    char *line = cli_command_line(argc, argv);
    dsg_traces traces[DSG_MAX_ACCELS];
    for (int i = 0; i < n; i++)
      dsg_traces_run(ctx, &pb[i], sw[i].points, sw[i].front, sw[i].n_front,
                     dsg_knee(sw[i].points, sw[i].front, sw[i].n_front, NULL, NULL), &traces[i]);
    if (rp_pareto_sweep_report(ctx, cli_report_file(&dir, "index.html", file, sizeof file), path,
                               line ? line : "autobal sweep", n, pb, sw, traces, &cat) != AB_OK)
      rc = cli_report(ctx, cmd);
    else rc = cli_report_commit(ctx, cmd, &dir);
    for (int i = 0; i < n; i++) dsg_traces_free(&traces[i]);
    free(line);
  }
  if (rc == CLI_OK && c.json) rc = emit_json(cmd, path, a.fluids, n, pb, sw, &cat, t0);
  else if (rc == CLI_OK) {
    printf("%s: %zu fluids of %s", path, cat.n, a.fluids);
    for (int i = 0; i < n; i++) print_table(&sw[i], &cat);
  }
  cli_report_abort(&dir);
  for (int i = 0; i < n; i++) dsg_sweep_free(&sw[i]), dsg_problem_free(&pb[i]);
  dsg_catalogue_free(&cat);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
