/* cmd_optimise.c -- `autobal optimise DESIGN`: Pareto fronts of peak whirl
 * amplitude against synchronisation delay over fluid density and
 * viscosity, one per run-up acceleration. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "design/design_json.h"
#include "design/optimise.h"
#include "report/pareto_report.h"

static const char *help =
    "usage: autobal optimise DESIGN [--accel 2,6,10] [--set KEY=VALUE ...] [--fluids FILE]\n"
    "                        [--budget N] [--threads N] [--json] [--report DIR]\n"
    "\n"
    "Search the fluid (density and viscosity within the design's search.* bounds) for the\n"
    "trade-off between J1, the peak whirl amplitude until nominal speed, and J2, the\n"
    "synchronisation delay: one Pareto front per run-up acceleration. beta_fl follows each\n"
    "fluid by the Ekman scaling beta ~ rho sqrt(nu) from the design's fluid (pass a fitted\n"
    "value with --set fluid.beta_fl=...). Runs that never synchronise, or break\n"
    "search.max_residual_m / search.max_positioning_error_rad, are infeasible.\n"
    "  --accel LIST     run-up accelerations, rad/s^2, comma-separated (default: the design's);\n"
    "                   the time held at nominal speed stays the design's\n"
    "  --set KEY=VALUE  override a design key (repeatable)\n"
    "  --fluids FILE    a fluid catalogue (CSV: name,density_kg_m3,viscosity_mm2_s,source),\n"
    "                   evaluated at each acceleration, shown in the report and used as\n"
    "                   extra starting points\n"
    "  --budget N       simulations per acceleration, about (default 1500; at least 40)\n"
    "  --threads N      OpenMP threads (default: all); the result does not depend on it\n"
    "  --json           print fronts, hypervolume, knee, evaluations, wall_time_s as JSON\n"
    "  --report DIR     write DIR/index.html: fronts, design space, run-ups, table\n";

/* "2,6,10" -> values; CLI_* code. */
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
  if (*n == 0) return cli_usage(cmd, "--accel: no value");
  return CLI_OK;
}

static int parse_count(const char *cmd, const char *option, const char *text, int lo, int *out) {
  double v;
  if (cli_number(cmd, option, text, &v) != CLI_OK) return CLI_USAGE;
  if (v != floor(v) || v < lo || v > 1e7) return cli_usage(cmd, "%s: '%s' is not a whole number >= %d", option, text, lo);
  *out = (int)v;
  return CLI_OK;
}

static void on_progress(void *user, const char *what) {
  (void)user;
  cli_progress("optimise: %s", what);
}

static void print_summary(const char *path, const dsg_study *s, const dsg_catalogue *cat) {
  printf("%s: fluid design, %ld simulations in %.1f s\n", path, s->evaluations, s->wall_time_s);
  for (int i = 0; i < s->n; i++) {
    const dsg_study_front *f = &s->front[i];
    const dsg_search *r = &f->search;
    printf("\na = %g rad/s^2: front of %zu fluid%s, hypervolume %.4g m s (%.3f of the reference box)\n",
           r->accel_rad_s2, r->n_front, r->n_front == 1 ? "" : "s", r->hypervolume_m_s, r->hypervolume_normalised);
    if (r->knee >= 0) {
      const dsg_point *k = &r->archive[r->front[r->knee]];
      printf("  knee: density %.0f kg/m^3, viscosity %.3g mm^2/s: peak %.3g mm, delay %.3g s\n",
             k->density_kg_m3, k->viscosity_mm2_s, 1e3 * k->peak_amplitude_m, k->sync_delay_s);
      printf("  %s\n", f->knee_why);
    }
    if (f->have_sweep) {
      printf("  catalogue (%s): hypervolume %.4g m s; non-dominated:", cat->path,
             f->sweep.hypervolume_m_s);
      for (size_t j = 0; j < f->sweep.n_front; j++)
        printf("%s %s", j ? "," : "", cat->fluid[f->sweep.front[j]].name);
      printf("\n");
    }
  }
}

int cmd_optimise(int argc, char **argv) {
  const char *cmd = "optimise", *report = NULL, *fluids = NULL;
  int json = 0, n_accel = 0;
  double accel[DSG_MAX_ACCELS];
  cli_sets sets = {0};
  dsg_search_options o;
  dsg_search_options_default(&o);
  static const struct option options[] = {{"accel", required_argument, 0, 'a'},
                                          {"set", required_argument, 0, 's'},
                                          {"fluids", required_argument, 0, 'f'},
                                          {"budget", required_argument, 0, 'b'},
                                          {"threads", required_argument, 0, 't'},
                                          {"json", no_argument, 0, 'j'},
                                          {"report", required_argument, 0, 'r'},
                                          {"help", no_argument, 0, 'h'},
                                          {0, 0, 0, 0}};
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", options, NULL)) != -1) {
    switch (c) {
    case 'a': if (parse_list(cmd, optarg, &n_accel, accel)) return CLI_USAGE; break;
    case 's': if (cli_add_set(&sets, optarg, cmd)) return CLI_USAGE; break;
    case 'f': fluids = optarg; break;
    case 'b': if (parse_count(cmd, "--budget", optarg, DSG_MIN_BUDGET, &o.budget)) return CLI_USAGE; break;
    case 't': if (parse_count(cmd, "--threads", optarg, 1, &o.n_threads)) return CLI_USAGE; break;
    case 'j': json = 1; break;
    case 'r': report = optarg; break;
    case 'h': fputs(help, stdout); return CLI_OK;
    default: return cli_usage(cmd, "unknown option");
    }
  }
  if (optind != argc - 1) return cli_usage(cmd, "expected one DESIGN file");
  const char *path = argv[optind];

  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, path, &sets);
  int rc = d ? CLI_OK : CLI_FAILED;
  dsg_catalogue cat = {0};
  if (rc == CLI_OK && fluids && dsg_catalogue_load(ctx, fluids, &cat) != AB_OK) rc = cli_report(ctx, cmd);
  for (size_t i = 0; rc == CLI_OK && i < cat.n_warning; i++)
    fprintf(stderr, "autobal %s: warning: %s\n", cmd, cat.warning[i]);
  if (rc == CLI_OK && report) rc = cli_make_dir(cmd, report);
  dsg_study study = {0};
  if (rc == CLI_OK) {
    o.progress = on_progress;
    if (dsg_study_run(ctx, d, n_accel ? n_accel : 1, n_accel ? accel : NULL, fluids ? &cat : NULL,
                      &o, &study) != AB_OK)
      rc = cli_report(ctx, cmd);
    cli_progress("%s", "");
  }
  if (rc == CLI_OK && report) {
    char *line = cli_command_line(argc, argv); /* argv[0] is "optimise" */
    char file[4096];
    snprintf(file, sizeof file, "%s/index.html", report);
    cli_progress("optimise: writing %s", file);
    if (rp_pareto_optimise_report(ctx, file, path, line ? line : "autobal optimise", &study,
                                  fluids ? &cat : NULL, o.n_threads) != AB_OK)
      rc = cli_report(ctx, cmd);
    cli_progress("%s", "");
    free(line);
  }
  if (rc == CLI_OK) {
    if (json) {
      ab_buf b = {0};
      json_writer w;
      json_init(&w, &b, 1);
      json_begin_object(&w, NULL);
      json_string(&w, "design", path);
      if (study.n > 0) dsg_json_problem(&w, &study.front[0].problem);
      dsg_json_study(&w, &study, fluids ? &cat : NULL);
      json_end_object(&w);
      fputs(b.p, stdout);
      ab_buf_free(&b);
    } else {
      print_summary(path, &study, &cat);
    }
  }
  dsg_study_free(&study);
  dsg_catalogue_free(&cat);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
