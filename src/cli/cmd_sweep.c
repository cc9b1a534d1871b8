/* cmd_sweep.c -- placeholder until the subcommand lands. */
#include <stdio.h>

#include "cli.h"

int cmd_sweep(int argc, char **argv) {
  (void)argc, (void)argv;
  fprintf(stderr, "autobal sweep: not available yet\n");
  return CLI_FAILED;
}
