/* cmd_simulate.c -- `autobal simulate DESIGN`: one run-up. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "io/json.h"
#include "io/run_output.h"
#include "report/run_plot.h"

static const char *help =
    "usage: autobal simulate DESIGN [--set KEY=VALUE ...] [--out run.csv] [--plot run.svg] [--json]\n"
    "\n"
    "Simulate the run-up of DESIGN (a YAML design file, keys: autobal keys).\n"
    "  --set KEY=VALUE  override a design key (repeatable), e.g. --set drag.law=constant\n"
    "  --out FILE       write the samples as CSV: time, rotor/ball/fluid speed, psi, x, y,\n"
    "                   whirl amplitude, Re, C_D, normal force ('-' = stdout)\n"
    "  --plot FILE      write an SVG of speeds and whirl amplitude over time\n"
    "  --json           print a JSON summary: sync_delay_s, synchronised, balanced,\n"
    "                   capacity_ratio, unbalanced_amplitude_m, peak_amplitude_m,\n"
    "                   residual_amplitude_m, positioning_error_rad, steps, rhs_evals, wall_time_s,\n"
    "                   warnings\n"
    "'synchronised': every ball within 1 % of nominal speed at the end; 'balanced': synchronised\n"
    "and the residual vibration below 0.2 x the rotor's steady response without balls at nominal\n"
    "speed. A capacity sum m_e R_b below m_u r_u (capacity_ratio < 1) or far above it (> 5) and\n"
    "values far outside a key's typical range are warned about on stderr.\n"
    "Without --json a short human summary is printed.\n";

int cmd_simulate(int argc, char **argv) {
  const char *cmd = "simulate", *out = NULL, *plot = NULL;
  int json = 0;
  cli_sets sets = {0};
  static const struct option options[] = {{"set", required_argument, 0, 's'},
                                          {"out", required_argument, 0, 'o'},
                                          {"plot", required_argument, 0, 'p'},
                                          {"json", no_argument, 0, 'j'},
                                          {"help", no_argument, 0, 'h'},
                                          {0, 0, 0, 0}};
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "", options, NULL)) != -1) {
    switch (c) {
    case 's': if (cli_add_set(&sets, optarg, cmd)) return CLI_USAGE; break;
    case 'o': out = optarg; break;
    case 'p': plot = optarg; break;
    case 'j': json = 1; break;
    case 'h': fputs(help, stdout); return CLI_OK;
    default: return cli_usage(cmd, "unknown option");
    }
  }
  if (optind != argc - 1) return cli_usage(cmd, "expected one DESIGN file");
  const char *path = argv[optind];

  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, path, &sets);
  ab_sim *sim = NULL;
  int rc = d ? CLI_OK : CLI_FAILED;
  if (rc == CLI_OK && (ab_sim_create(ctx, d, &sim) != AB_OK || ab_sim_run(sim) != AB_OK))
    rc = cli_report(ctx, cmd);
  if (rc == CLI_OK && out) {
    ab_buf csv = {0};
    if (io_run_csv_text(ctx, sim, &csv) != AB_OK) rc = cli_report(ctx, cmd);
    else rc = cli_write(ctx, cmd, out, csv.p, csv.len); /* "-" is stdout */
    ab_buf_free(&csv);
  }
  if (rc == CLI_OK && plot) {
    char title[512];
    snprintf(title, sizeof title, "Run-up of %s", path);
    char *svg = rp_run_figure_svg(sim, title);
    rc = svg ? cli_write(ctx, cmd, plot, svg, strlen(svg)) : CLI_FAILED;
    free(svg);
  }
  ab_metrics m;
  if (rc == CLI_OK && ab_sim_metrics(sim, &m) == AB_OK) {
    if (json) {
      ab_buf b = {0};
      json_writer w;
      json_init(&w, &b, 1);
      json_begin_object(&w, NULL);
      json_string(&w, "design", path);
      io_json_metrics(&w, &m);
      json_begin_array(&w, "warnings");
      for (int i = 0; i < ab_design_n_warnings(d); i++) json_string(&w, NULL, ab_design_warning(d, i));
      json_end_array(&w);
      json_end_object(&w);
      fputs(b.p, stdout);
      ab_buf_free(&b);
    } else {
      printf("%s: rotor at nominal speed at %.3f s; %s %s", path, m.t_nominal_s,
             ab_sim_n_balls(sim) > 1 ? "balls" : "ball",
             m.synchronised ? "synchronised" : "NOT synchronised");
      printf(" after %.3f s; %s\n", m.sync_delay_s,
             m.balanced ? "balanced" : "NOT balanced");
      printf("  capacity sum m_e R_b / m_u r_u = %.3g; unbalanced response at nominal speed %.4g mm"
             " (balanced: residual below %.2g of it)\n",
             m.capacity_ratio, 1e3 * m.unbalanced_amplitude_m, AB_BALANCED_FRACTION);
      printf("  peak whirl until nominal %.4g mm, residual (last 2 s) %.4g mm, positioning error %.4g rad\n",
             1e3 * m.peak_amplitude_m, 1e3 * m.residual_amplitude_m, m.positioning_error_rad);
      printf("  CVODES: %ld steps, %ld RHS evaluations, %ld Jacobians, %.2f ms\n", m.steps,
             m.rhs_evals, m.jac_evals, 1e3 * m.wall_time_s);
    }
  }
  ab_sim_destroy(sim);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
