/* cmd_optimise.c -- `autobal optimise DESIGN`: Pareto fronts of peak whirl
 * amplitude against synchronisation delay over fluid density and
 * viscosity, one per run-up acceleration. */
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

typedef struct opt_args {
  const char *cmd, *fluids;
  int n_accel;
  double accel[DSG_MAX_ACCELS];
  dsg_search_options o;
} opt_args;

static int on_option(void *user, int val, const char *arg) {
  opt_args *a = user;
  switch (val) {
  case 'a': return cli_parse_list(a->cmd, "--accel", arg, DSG_MAX_ACCELS, a->accel, &a->n_accel);
  case 'f': a->fluids = arg; return CLI_OK;
  default: return cli_parse_count(a->cmd, "--budget", arg, DSG_MIN_BUDGET, 10000000, &a->o.budget);
  }
}

static int emit_json(const char *cmd, const char *path, const dsg_study *study,
                     const dsg_catalogue *cat) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_string(&w, "design", path);
  if (study->n > 0) dsg_json_problem(&w, &study->front[0].problem);
  dsg_json_study(&w, study, cat);
  json_end_object(&w);
  int rc = b.p ? cli_emit(cmd, b.p, b.len) : cli_error(cmd, "out of memory for the JSON");
  ab_buf_free(&b);
  return rc;
}

static int write_report(ab_ctx *ctx, const char *cmd, int argc, char **argv, const char *path,
                        const opt_args *a, const dsg_study *study, const dsg_catalogue *cat,
                        cli_report_dir *dir) {
  char *line = cli_command_line(argc, argv); /* argv[0] is "optimise" */
  char file[4096];
  cli_report_file(dir, "index.html", file, sizeof file);
  cli_progress("optimise: writing %s/index.html", dir->dir);
  dsg_study_shown shown;
  int rc = dsg_study_shown_run(ctx, study, a->o.n_threads, &shown) == AB_OK &&
                   rp_pareto_optimise_report(ctx, file, path, line ? line : "autobal optimise", study, &shown,
                                             cat) == AB_OK
               ? cli_report_commit(ctx, cmd, dir)
               : cli_report(ctx, cmd);
  dsg_study_shown_free(&shown);
  cli_progress("%s", "");
  free(line);
  return rc;
}

int cmd_optimise(int argc, char **argv) {
  const char *cmd = "optimise";
  opt_args a = {.cmd = cmd};
  dsg_search_options_default(&a.o);
  static const struct option own[] = {{"accel", required_argument, 0, 'a'},
                                      {"fluids", required_argument, 0, 'f'},
                                      {"budget", required_argument, 0, 'b'},
                                      {0, 0, 0, 0}};
  cli_spec spec = {cmd, help, CLI_OPT_SET | CLI_OPT_JSON | CLI_OPT_REPORT | CLI_OPT_THREADS, own,
                   on_option, &a, 1, "one DESIGN file"};
  cli_common c;
  int first, rc = cli_parse(&spec, argc, argv, &c, &first);
  if (rc) return rc == CLI_HELP ? CLI_OK : rc;
  if (c.n_threads) a.o.n_threads = c.n_threads;
  const char *path = argv[first];

  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, path, &c.sets);
  rc = d ? CLI_OK : CLI_FAILED;
  dsg_catalogue cat = {0};
  const dsg_catalogue *catp = a.fluids ? &cat : NULL;
  cli_report_dir dir = {0};
  if (rc == CLI_OK && a.fluids && dsg_catalogue_load(ctx, a.fluids, &cat) != AB_OK) rc = cli_report(ctx, cmd);
  for (size_t i = 0; rc == CLI_OK && i < cat.n_warning; i++)
    fprintf(stderr, "autobal %s: warning: %s\n", cmd, cat.warning[i]);
  if (rc == CLI_OK) rc = cli_report_begin(ctx, cmd, c.report, &dir);
  dsg_study study = {0};
  if (rc == CLI_OK) {
    a.o.progress = on_progress;
    if (dsg_study_run(ctx, d, a.n_accel ? a.n_accel : 1, a.n_accel ? a.accel : NULL, catp, &a.o,
                      &study) != AB_OK)
      rc = cli_report(ctx, cmd);
    cli_progress("%s", "");
  }
  if (rc == CLI_OK && c.report) rc = write_report(ctx, cmd, argc, argv, path, &a, &study, catp, &dir);
  if (rc == CLI_OK && c.json) rc = emit_json(cmd, path, &study, catp);
  else if (rc == CLI_OK) print_summary(path, &study, &cat);
  cli_report_abort(&dir);
  dsg_study_free(&study);
  dsg_catalogue_free(&cat);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
