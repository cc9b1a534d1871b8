/* cmd_diagnose.c -- placeholder until the subcommand lands. */
#include <stdio.h>

#include "cli.h"

int cmd_diagnose(int argc, char **argv) {
  (void)argc, (void)argv;
  fprintf(stderr, "autobal diagnose: not available yet\n");
  return CLI_FAILED;
}
