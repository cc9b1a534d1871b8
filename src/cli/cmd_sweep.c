/* cmd_sweep.c -- `autobal sweep DESIGN --fluids FILE`: every fluid of a
 * catalogue on a design, at one or more run-up accelerations. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "design/design_json.h"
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

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int parse_list(const char *cmd, const char *text, int *n, double *v) {
  char buf[512];
  snprintf(buf, sizeof buf, "%s", text);
  *n = 0;
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    if (*n == DSG_MAX_ACCELS) return cli_usage(cmd, "--accel: at most %d values", DSG_MAX_ACCELS);
    if (cli_number(cmd, "--accel", tok, &v[*n]) != CLI_OK) return CLI_USAGE;
    if (!(v[*n] > 0)) return cli_usage(cmd, "--accel: %s is not a positive acceleration", tok);
    (*n)++;
  }
  return *n ? CLI_OK : cli_usage(cmd, "--accel: no value");
}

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

int cmd_sweep(int argc, char **argv) {
  const char *cmd = "sweep", *report = NULL, *fluids = NULL;
  int json = 0, n_accel = 0, n_threads = 0;
  double accel[DSG_MAX_ACCELS];
  cli_sets sets = {0};
  static const struct option options[] = {{"fluids", required_argument, 0, 'f'},
                                          {"accel", required_argument, 0, 'a'},
                                          {"set", required_argument, 0, 's'},
                                          {"threads", required_argument, 0, 't'},
                                          {"json", no_argument, 0, 'j'},
                                          {"report", required_argument, 0, 'r'},
                                          {"help", no_argument, 0, 'h'},
                                          {0, 0, 0, 0}};
  optind = 1;
  int c;
  double v;
  while ((c = getopt_long(argc, argv, "", options, NULL)) != -1) {
    switch (c) {
    case 'f': fluids = optarg; break;
    case 'a': if (parse_list(cmd, optarg, &n_accel, accel)) return CLI_USAGE; break;
    case 's': if (cli_add_set(&sets, optarg, cmd)) return CLI_USAGE; break;
    case 't':
      if (cli_number(cmd, "--threads", optarg, &v) != CLI_OK) return CLI_USAGE;
      if (v != floor(v) || v < 1 || v > 4096) return cli_usage(cmd, "--threads: '%s' is not a count", optarg);
      n_threads = (int)v;
      break;
    case 'j': json = 1; break;
    case 'r': report = optarg; break;
    case 'h': fputs(help, stdout); return CLI_OK;
    default: return cli_usage(cmd, "unknown option");
    }
  }
  if (optind != argc - 1) return cli_usage(cmd, "expected one DESIGN file");
  if (!fluids) return cli_usage(cmd, "--fluids FILE is required (e.g. data/fluids.csv)");
  const char *path = argv[optind];
  if (!n_accel) accel[0] = NAN, n_accel = 1;

  double t0 = now_s();
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, path, &sets);
  int rc = d ? CLI_OK : CLI_FAILED;
  dsg_catalogue cat = {0};
  if (rc == CLI_OK && dsg_catalogue_load(ctx, fluids, &cat) != AB_OK) rc = cli_report(ctx, cmd);
  for (size_t i = 0; rc == CLI_OK && i < cat.n_warning; i++)
    fprintf(stderr, "autobal %s: warning: %s\n", cmd, cat.warning[i]);
  if (rc == CLI_OK && report) rc = cli_make_dir(cmd, report);
  dsg_problem pb[DSG_MAX_ACCELS] = {0};
  dsg_sweep sw[DSG_MAX_ACCELS] = {0};
  int n = n_accel;
  for (int i = 0; rc == CLI_OK && i < n_accel; i++) {
    cli_progress("sweep: %zu fluids at %d of %d accelerations", cat.n, i + 1, n_accel);
    if (dsg_problem_init(ctx, d, accel[i], &pb[i]) != AB_OK ||
        dsg_sweep_run(ctx, &pb[i], &cat, n_threads, &sw[i]) != AB_OK)
      rc = cli_report(ctx, cmd);
  }
  cli_progress("%s", "");
  if (rc == CLI_OK && report) {
    char file[4096];
    snprintf(file, sizeof file, "%s/index.html", report);
    char *line = cli_command_line(argc, argv);
    if (rp_pareto_sweep_report(ctx, file, path, line ? line : "autobal sweep", n, pb, sw, &cat,
                               n_threads) != AB_OK)
      rc = cli_report(ctx, cmd);
    free(line);
  }
  if (rc == CLI_OK) {
    if (json) {
      ab_buf b = {0};
      json_writer w;
      json_init(&w, &b, 1);
      json_begin_object(&w, NULL);
      json_string(&w, "design", path);
      json_string(&w, "catalogue", fluids);
      dsg_json_problem(&w, &pb[0]);
      dsg_json_sweeps(&w, n, pb, sw, &cat);
      json_int(&w, "evaluations", (long)(cat.n * (size_t)n));
      json_number(&w, "wall_time_s", now_s() - t0);
      json_end_object(&w);
      fputs(b.p, stdout);
      ab_buf_free(&b);
    } else {
      printf("%s: %zu fluids of %s", path, cat.n, fluids);
      for (int i = 0; i < n; i++) print_table(&sw[i], &cat);
    }
  }
  for (int i = 0; i < n_accel; i++) dsg_sweep_free(&sw[i]), dsg_problem_free(&pb[i]);
  dsg_catalogue_free(&cat);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
