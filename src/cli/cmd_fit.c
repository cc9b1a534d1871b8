/* cmd_fit.c -- placeholder until the subcommand lands. */
#include <stdio.h>

#include "cli.h"

int cmd_fit(int argc, char **argv) {
  (void)argc, (void)argv;
  fprintf(stderr, "autobal fit: not available yet\n");
  return CLI_FAILED;
}
