/* cmd_drag_compare.c -- `autobal drag-compare DESIGN`: the paper's Table 1. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "design/drag_compare.h"
#include "io/json.h"
#include "report/run_plot.h"

static const char *help =
    "usage: autobal drag-compare DESIGN [--set KEY=VALUE ...] [--plot fig11.svg] [--json] [--markdown]\n"
    "\n"
    "Run DESIGN with the four drag models of the seed paper's Table 1 (constant C_D = 0.74, 2.0,\n"
    "3.7 and the wall-contact law) and print the synchronisation delay of each and its deviation\n"
    "from the wall law, beside the paper's numbers. --plot draws the ball speeds (the paper's\n"
    "fig. 11); --markdown prints the table for a README. The paper's numbers are shown only\n"
    "for the paper's own rig (docs/model.md section 6), and a deviation only when the wall law's\n"
    "delay is not zero.\n";

/* The paper's columns only on the paper's rig; a deviation only where the
 * wall law's delay is not zero. */
static void print_table(FILE *to, const dsg_drag_compare *r, int markdown) {
  int paper = r->paper_rig;
  if (markdown) {
    fprintf(to, "| drag model | \u0394t [s] (autobal) | deviation from wall law |%s\n",
            paper ? " \u0394t [s] (paper) | deviation (paper) |" : "");
    fprintf(to, "|---|---|---|%s\n", paper ? "---|---|" : "");
  } else {
    fprintf(to, "%-16s %12s %12s", "drag model", "dt [s]", "deviation");
    fprintf(to, paper ? " %12s %12s\n" : "\n", "paper dt", "paper dev");
  }
  const double paper_wall = r->cases[DSG_DRAG_CASES - 1].paper_sync_delay_s;
  for (int i = 0; i < DSG_DRAG_CASES; i++) {
    const dsg_drag_case *c = &r->cases[i];
    double paper_dev = c->paper_sync_delay_s / paper_wall - 1.0;
    int is_wall = i == DSG_DRAG_CASES - 1;
    char dev[32], pdev[32];
    snprintf(dev, sizeof dev, is_wall || !isfinite(c->deviation) ? "\u2014" : "%+.0f %%", 100 * c->deviation);
    snprintf(pdev, sizeof pdev, is_wall ? "\u2014" : "%+.0f %%", 100 * paper_dev);
    if (markdown) {
      fprintf(to, "| %s | %.2f%s | %s |", c->label, c->metrics.sync_delay_s,
              c->metrics.synchronised ? "" : " (not synchronised)", dev);
      if (paper) fprintf(to, " %.2f | %s |", c->paper_sync_delay_s, pdev);
      fprintf(to, "\n");
    } else {
      fprintf(to, "%-16s %12.2f %12s", c->label, c->metrics.sync_delay_s, dev);
      if (paper) fprintf(to, " %12.2f %12s", c->paper_sync_delay_s, pdev);
      fprintf(to, "\n");
    }
  }
  if (!paper)
    fprintf(to, "%sThe paper's Table 1 numbers are for its own rig (docs/model.md section 6) and are "
                "not shown for this design.\n", markdown ? "\n" : "");
  if (!isfinite(r->cases[0].deviation))
    fprintf(to, "%sThe wall law synchronises by the time the rotor reaches nominal speed "
                "(\u0394t = 0): no relative deviation.\n", markdown ? "\n" : "");
}

typedef struct dc_args {
  const char *plot;
  int markdown;
} dc_args;

static int on_option(void *user, int val, const char *arg) {
  dc_args *a = user;
  if (val == 'p') a->plot = arg;
  else a->markdown = 1;
  return CLI_OK;
}

static int emit_json(const char *cmd, const dsg_drag_compare *r) {
  ab_buf b = {0};
  json_writer w;
  json_init(&w, &b, 1);
  json_begin_object(&w, NULL);
  json_begin_array(&w, "cases");
  for (int i = 0; i < DSG_DRAG_CASES; i++) {
    json_begin_object(&w, NULL);
    json_string(&w, "model", r->cases[i].label);
    json_number(&w, "cd", r->cases[i].cd);
    json_number(&w, "sync_delay_s", r->cases[i].metrics.sync_delay_s);
    json_bool(&w, "synchronised", r->cases[i].metrics.synchronised);
    json_number(&w, "deviation", r->cases[i].deviation);
    if (r->paper_rig) json_number(&w, "paper_sync_delay_s", r->cases[i].paper_sync_delay_s);
    json_end_object(&w);
  }
  json_end_array(&w);
  json_bool(&w, "paper_rig", r->paper_rig);
  json_end_object(&w);
  int rc = b.p ? cli_emit(cmd, b.p, b.len) : cli_error(cmd, "out of memory for the JSON");
  ab_buf_free(&b);
  return rc;
}

int cmd_drag_compare(int argc, char **argv) {
  const char *cmd = "drag-compare";
  dc_args a = {0};
  static const struct option own[] = {{"plot", required_argument, 0, 'p'},
                                      {"markdown", no_argument, 0, 'm'},
                                      {0, 0, 0, 0}};
  cli_spec spec = {cmd, help, CLI_OPT_SET | CLI_OPT_JSON, own, on_option, &a, 1, "one DESIGN file"};
  cli_common c;
  int first, rc = cli_parse(&spec, argc, argv, &c, &first);
  if (rc) return rc == CLI_HELP ? CLI_OK : rc;
  int plot_on_stdout = cli_is_stdout(a.plot);
  if (plot_on_stdout && c.json)
    return cli_usage(cmd, "--json and --plot - would mix two streams on stdout; write the plot to a file");
  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, argv[first], &c.sets);
  dsg_drag_compare r;
  rc = d ? CLI_OK : CLI_FAILED;
  if (rc == CLI_OK && dsg_drag_compare_run(ctx, d, &r) != AB_OK) rc = cli_report(ctx, cmd);
  if (rc == CLI_OK) {
    if (c.json) rc = emit_json(cmd, &r);
    else print_table(cli_summary_stream(plot_on_stdout), &r, a.markdown);
    if (rc == CLI_OK && a.plot) {
      char *svg = rp_drag_compare_svg(&r, "Ball speed with four drag models (cf. the paper's fig. 11)");
      rc = svg ? cli_write(ctx, cmd, a.plot, svg, strlen(svg)) : cli_error(cmd, "out of memory for the plot");
      free(svg);
    }
    dsg_drag_compare_free(&r);
  }
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
