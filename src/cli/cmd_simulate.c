/* cmd_simulate.c -- `autobal simulate DESIGN`: one run-up. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "io/json.h"
#include "output/run_output.h"
#include "report/run_plot.h"

static const char *help =
    "usage: autobal simulate DESIGN [--set KEY=VALUE ...] [--out run.csv] [--plot run.svg] [--json]\n"
    "\n"
    "Simulate the run-up of DESIGN (a YAML design file, keys: autobal keys).\n"
    "  --set KEY=VALUE  override a design key (repeatable), e.g. --set drag.law=constant\n"
    "  --out FILE       write the samples as CSV: time, rotor/ball/fluid speed, psi, x, y,\n"
    "                   whirl amplitude, Re, C_D, normal force ('-' = stdout; the summary\n"
    "                   then goes to stderr)\n"
    "  --plot FILE      write an SVG of speeds and whirl amplitude over time ('-' = stdout)\n"
    "  --json           print a JSON summary: sync_delay_s, synchronised, balanced,\n"
    "                   capacity_ratio, unbalanced_amplitude_m, peak_amplitude_m,\n"
    "                   residual_amplitude_m, positioning_error_rad, steps, rhs_evals, wall_time_s,\n"
    "                   warnings (not with --out - or --plot -: stdout holds one stream)\n"
    "Without --json a short human summary is printed.\n"
    "'synchronised': every ball within 1 % of nominal speed at the end; 'balanced': synchronised\n"
    "and the residual vibration below 0.2 x the rotor's steady response without balls at nominal\n"
    "speed. A capacity sum m_e R_b below m_u r_u (capacity_ratio < 1) or far above it (> 5) and\n"
    "values far outside a key's typical range are warned about on stderr.\n"
    "Exit status: 0 success, 1 bad design, failed run or write error, 2 bad usage.\n";

typedef struct sim_args {
  const char *out, *plot;
} sim_args;

static int on_option(void *user, int val, const char *arg) {
  sim_args *a = user;
  if (val == 'o') a->out = arg;
  else a->plot = arg;
  return CLI_OK;
}

static void print_summary(FILE *to, const char *path, const ab_metrics *m, int n_balls) {
  fprintf(to, "%s: rotor at nominal speed at %.3f s; %s %s after %.3f s; %s\n", path,
          m->t_nominal_s, n_balls > 1 ? "balls" : "ball",
          m->synchronised ? "synchronised" : "NOT synchronised", m->sync_delay_s,
          m->balanced ? "balanced" : "NOT balanced");
  fprintf(to, "  capacity sum m_e R_b / m_u r_u = %.3g; unbalanced response at nominal speed %.4g mm"
              " (balanced: residual below %.2g of it)\n",
          m->capacity_ratio, 1e3 * m->unbalanced_amplitude_m, AB_BALANCED_FRACTION);
  fprintf(to, "  peak whirl until nominal %.4g mm, residual (last 2 s) %.4g mm, positioning error %.4g rad\n",
          1e3 * m->peak_amplitude_m, 1e3 * m->residual_amplitude_m, m->positioning_error_rad);
  fprintf(to, "  CVODES: %ld steps, %ld RHS evaluations, %ld Jacobians, %.2f ms\n", m->steps,
          m->rhs_evals, m->jac_evals, 1e3 * m->wall_time_s);
}

static int emit_json(const char *cmd, const char *path, const ab_metrics *m, const ab_design *d) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_string(&w, "design", path);
  io_json_metrics(&w, m);
  json_begin_array(&w, "warnings");
  for (int i = 0; i < ab_design_n_warnings(d); i++) json_string(&w, NULL, ab_design_warning(d, i));
  json_end_array(&w);
  json_end_object(&w);
  int rc = b.p ? cli_emit(cmd, b.p, b.len) : cli_error(cmd, "out of memory for the JSON summary");
  ab_buf_free(&b);
  return rc;
}

static int write_outputs(ab_ctx *ctx, const char *cmd, const char *path, const sim_args *a,
                         const ab_sim *sim) {
  int rc = CLI_OK;
  if (a->out) {
    ab_buf csv = {0};
    if (io_run_csv_text(ctx, sim, &csv) != AB_OK) rc = cli_report(ctx, cmd);
    else rc = cli_write(ctx, cmd, a->out, csv.p, csv.len);
    ab_buf_free(&csv);
  }
  if (rc == CLI_OK && a->plot) {
    char title[512];
    snprintf(title, sizeof title, "Run-up of %s", path);
    char *svg = rp_run_figure_svg(sim, title);
    rc = svg ? cli_write(ctx, cmd, a->plot, svg, strlen(svg)) : cli_error(cmd, "out of memory for the plot");
    free(svg);
  }
  return rc;
}

int cmd_simulate(int argc, char **argv) {
  const char *cmd = "simulate";
  sim_args a = {0};
  static const struct option own[] = {{"out", required_argument, 0, 'o'},
                                      {"plot", required_argument, 0, 'p'},
                                      {0, 0, 0, 0}};
  cli_spec spec = {cmd, help, CLI_OPT_SET | CLI_OPT_JSON, own, on_option, &a, 1, "one DESIGN file"};
  cli_common c;
  int first, rc = cli_parse(&spec, argc, argv, &c, &first);
  if (rc) return rc == CLI_HELP ? CLI_OK : rc;
  int data_on_stdout = cli_is_stdout(a.out) + cli_is_stdout(a.plot);
  if (data_on_stdout > 1) return cli_usage(cmd, "--out - and --plot - cannot both go to stdout");
  if (data_on_stdout && c.json)
    return cli_usage(cmd, "--json and '-' (stdout) for --out/--plot would mix two streams on "
                          "stdout; write one of them to a file");
  const char *path = argv[first];

  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, path, &c.sets);
  ab_sim *sim = NULL;
  rc = d ? CLI_OK : CLI_FAILED;
  if (rc == CLI_OK && (ab_sim_create(ctx, d, &sim) != AB_OK || ab_sim_run(sim) != AB_OK))
    rc = cli_report(ctx, cmd);
  if (rc == CLI_OK) rc = write_outputs(ctx, cmd, path, &a, sim);
  ab_metrics m;
  if (rc == CLI_OK && ab_sim_metrics(sim, &m) != AB_OK) rc = cli_report(ctx, cmd);
  if (rc == CLI_OK && c.json) rc = emit_json(cmd, path, &m, d);
  else if (rc == CLI_OK) print_summary(cli_summary_stream(data_on_stdout), path, &m, ab_sim_n_balls(sim));
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
