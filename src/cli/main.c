/* main.c -- `autobal SUBCOMMAND ...`: dispatch, and the process-wide
 * settings a library may not make (GSL's abort-on-error handler off).
 * A new subcommand is one line in the table below (and its cmd_*.c). */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const cli_command commands[] = {
    {"simulate", cmd_simulate, "simulate a run-up of a design (CSV, plot, JSON summary)"},
    {"record", cmd_record, "make a synthetic camera recording with its ground truth"},
    {"drag-compare", cmd_drag_compare, "the paper's Table 1: four drag models on a design"},
    {"fit", cmd_fit, "identify design parameters (beta_fl, friction, ...) from a recording"},
    {"diagnose", cmd_diagnose, "find the physics a fitted model leaves out, add it, refit"},
    {"optimise", cmd_optimise, "search fluid density and viscosity: Pareto fronts per acceleration"},
    {"sweep", cmd_sweep, "evaluate every fluid of a catalogue on a design"},
    {"render", cmd_render, "film a simulated run-up from above: a test video and its true angles"},
    {"track", cmd_track, "follow the rotor marker and the balls in a video: a recording"},
    {"keys", cmd_keys, "list every design-file key with its unit and meaning"},
};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *to) {
  fprintf(to, "usage: autobal COMMAND [options]\n\nAutomatic ball balancer run-up simulation, "
              "identification, diagnosis and fluid design.\n\ncommands:\n");
  for (size_t i = 0; i < N_COMMANDS; i++) fprintf(to, "  %-14s %s\n", commands[i].name, commands[i].summary);
  fprintf(to, "\n'autobal COMMAND --help' describes each.\n");
}

int main(int argc, char **argv) {
  gsl_set_error_handler_off(); /* the library checks GSL's return codes */
  if (argc < 2) {
    usage(stderr);
    return CLI_USAGE;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
    usage(stdout);
    return cli_close_stdout("help", CLI_OK);
  }
  for (size_t i = 0; i < N_COMMANDS; i++)
    if (strcmp(argv[1], commands[i].name) == 0)
      return cli_close_stdout(commands[i].name, commands[i].run(argc - 1, argv + 1));
  fprintf(stderr, "autobal: unknown command '%s'\n", argv[1]);
  usage(stderr);
  return CLI_USAGE;
}
