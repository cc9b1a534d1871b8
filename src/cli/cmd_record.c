/* cmd_record.c -- `autobal record DESIGN --out rec.csv`: a synthetic recording. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "io/synthetic.h"

static const char *help =
    "usage: autobal record DESIGN --out rec.csv [--truth truth.json] [--fps 25] [--noise-rad 0.004]\n"
    "                      [--dropout 0] [--seed N] [--speeds] [--set KEY=VALUE ...]\n"
    "\n"
    "Simulate DESIGN and write what a camera above the rig would give (docs/recording-format.md): rotor and\n"
    "ball angles at the frame times, with Gaussian noise, wrapped to (-pi, pi], frames dropped\n"
    "at random. The ground truth (every design value, the noise, the seed and the run's metrics)\n"
    "goes to --truth as JSON.\n"
    "  --fps F          frames per second (default 25)\n"
    "  --noise-rad S    angle noise sigma in rad (default 0.004)\n"
    "  --dropout P      probability that a frame is missing (default 0)\n"
    "  --seed N         random seed (default 1)\n"
    "  --speeds         also write rotor_speed_rad_s, ball_speed_rad_s (central differences)\n";

int cmd_record(int argc, char **argv) {
  const char *cmd = "record", *out = NULL, *truth = NULL;
  io_record_opts o = {.fps = 25, .noise_rad = 0.004, .dropout = 0, .seed = 1};
  cli_sets sets = {0};
  static const struct option options[] = {{"set", required_argument, 0, 's'},
                                          {"out", required_argument, 0, 'o'},
                                          {"truth", required_argument, 0, 't'},
                                          {"fps", required_argument, 0, 'f'},
                                          {"noise-rad", required_argument, 0, 'n'},
                                          {"dropout", required_argument, 0, 'd'},
                                          {"seed", required_argument, 0, 'r'},
                                          {"speeds", no_argument, 0, 'v'},
                                          {"help", no_argument, 0, 'h'},
                                          {0, 0, 0, 0}};
  optind = 1;
  int c;
  double seed = 1;
  while ((c = getopt_long(argc, argv, "", options, NULL)) != -1) {
    int bad = 0;
    switch (c) {
    case 's': bad = cli_add_set(&sets, optarg, cmd); break;
    case 'o': out = optarg; break;
    case 't': truth = optarg; break;
    case 'f': bad = cli_number(cmd, "--fps", optarg, &o.fps); break;
    case 'n': bad = cli_number(cmd, "--noise-rad", optarg, &o.noise_rad); break;
    case 'd': bad = cli_number(cmd, "--dropout", optarg, &o.dropout); break;
    case 'r': bad = cli_number(cmd, "--seed", optarg, &seed); break;
    case 'v': o.speeds = 1; break;
    case 'h': fputs(help, stdout); return CLI_OK;
    default: return cli_usage(cmd, "unknown option");
    }
    if (bad) return CLI_USAGE;
  }
  if (optind != argc - 1) return cli_usage(cmd, "expected one DESIGN file");
  if (!out) return cli_usage(cmd, "--out is required");
  if (!(o.fps > 0)) return cli_usage(cmd, "--fps must be positive");
  if (!(o.noise_rad >= 0)) return cli_usage(cmd, "--noise-rad must not be negative");
  if (!(o.dropout >= 0 && o.dropout < 1)) return cli_usage(cmd, "--dropout must be in [0, 1)");
  if (!(seed >= 0)) return cli_usage(cmd, "--seed must not be negative");
  o.seed = (unsigned long)seed;

  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, argv[optind], &sets);
  char *line = cli_command_line(argc, argv);
  char made_by[4096];
  snprintf(made_by, sizeof made_by, "autobal %s", line ? line : "record");
  o.command = made_by;
  int rc = d ? CLI_OK : CLI_FAILED;
  if (rc == CLI_OK && io_make_recording(ctx, d, &o, out, truth) != AB_OK) rc = cli_report(ctx, cmd);
  free(line);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
