/* cmd_record.c -- `autobal record DESIGN --out rec.csv`: a synthetic recording. */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "output/synthetic.h"

static const char *help =
    "usage: autobal record DESIGN --out rec.csv [--truth truth.json] [--fps 25] [--noise-rad 0.004]\n"
    "                      [--dropout 0] [--seed N] [--speeds] [--set KEY=VALUE ...]\n"
    "\n"
    "Simulate DESIGN and write what a camera above the rig would give (docs/recording-format.md): rotor and\n"
    "ball angles at the frame times, with Gaussian noise, wrapped to (-pi, pi], frames dropped\n"
    "at random. The ground truth (every design value, the noise, the seed and the run's metrics)\n"
    "goes to --truth as JSON; the recording and its truth appear together or not at all.\n"
    "  --fps F          frames per second (default 25)\n"
    "  --noise-rad S    angle noise sigma in rad (default 0.004)\n"
    "  --dropout P      probability that a frame is missing (default 0)\n"
    "  --seed N         random seed (default 1)\n"
    "  --speeds         also write rotor_speed_rad_s, ball_speed_rad_s (central differences)\n";

typedef struct rec_args {
  const char *cmd, *out, *truth;
  double seed;
  io_record_opts o;
} rec_args;

static int on_option(void *user, int val, const char *arg) {
  rec_args *a = user;
  switch (val) {
  case 'o': a->out = arg; return CLI_OK;
  case 't': a->truth = arg; return CLI_OK;
  case 'f': return cli_number(a->cmd, "--fps", arg, &a->o.fps);
  case 'n': return cli_number(a->cmd, "--noise-rad", arg, &a->o.noise_rad);
  case 'd': return cli_number(a->cmd, "--dropout", arg, &a->o.dropout);
  case 'r': return cli_number(a->cmd, "--seed", arg, &a->seed);
  default: a->o.speeds = 1; return CLI_OK;
  }
}

static int check_args(const rec_args *a) {
  const char *cmd = a->cmd;
  if (!a->out) return cli_usage(cmd, "--out is required");
  if (cli_is_stdout(a->out) || cli_is_stdout(a->truth))
    return cli_usage(cmd, "--out and --truth are files ('-' is not supported: they are written "
                          "together, atomically)");
  if (!(a->o.fps > 0)) return cli_usage(cmd, "--fps must be positive");
  if (!(a->o.noise_rad >= 0)) return cli_usage(cmd, "--noise-rad must not be negative");
  if (!(a->o.dropout >= 0 && a->o.dropout < 1)) return cli_usage(cmd, "--dropout must be in [0, 1)");
  if (!(a->seed >= 0 && a->seed < 1.8e19)) return cli_usage(cmd, "--seed must be a whole number >= 0");
  return CLI_OK;
}

int cmd_record(int argc, char **argv) {
  const char *cmd = "record";
  rec_args a = {.cmd = cmd, .seed = 1, .o = {.fps = 25, .noise_rad = 0.004, .dropout = 0, .seed = 1}};
  static const struct option own[] = {{"out", required_argument, 0, 'o'},
                                      {"truth", required_argument, 0, 't'},
                                      {"fps", required_argument, 0, 'f'},
                                      {"noise-rad", required_argument, 0, 'n'},
                                      {"dropout", required_argument, 0, 'd'},
                                      {"seed", required_argument, 0, 'r'},
                                      {"speeds", no_argument, 0, 'v'},
                                      {0, 0, 0, 0}};
  cli_spec spec = {cmd, help, CLI_OPT_SET, own, on_option, &a, 1, "one DESIGN file"};
  cli_common c;
  int first, rc = cli_parse(&spec, argc, argv, &c, &first);
  if (rc) return rc == CLI_HELP ? CLI_OK : rc;
  if ((rc = check_args(&a))) return rc;
  a.o.seed = (unsigned long)a.seed;

  ab_ctx *ctx = ab_ctx_create();
  ab_design *d = cli_load_design(ctx, cmd, argv[first], &c.sets);
  char *line = cli_command_line(argc, argv);
  char made_by[4096];
  snprintf(made_by, sizeof made_by, "autobal %s", line ? line : "record");
  a.o.command = made_by;
  rc = d ? CLI_OK : CLI_FAILED;
  if (rc == CLI_OK && io_make_recording(ctx, d, &a.o, a.out, a.truth) != AB_OK) rc = cli_report(ctx, cmd);
  free(line);
  ab_design_destroy(d);
  ab_ctx_destroy(ctx);
  return rc;
}
