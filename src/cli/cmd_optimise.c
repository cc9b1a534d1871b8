/* cmd_optimise.c -- placeholder until the subcommand lands. */
#include <stdio.h>

#include "cli.h"

int cmd_optimise(int argc, char **argv) {
  (void)argc, (void)argv;
  fprintf(stderr, "autobal optimise: not available yet\n");
  return CLI_FAILED;
}
