/* cli.h -- what every subcommand of `autobal` shares: the design with its
 * --set overrides, error reporting and exit codes, quiet-unless-terminal
 * progress, and atomic output files. Only the CLI prints or exits. */
#ifndef AB_CLI_H
#define AB_CLI_H

#include "autobal.h"
#include "core/atomic_file.h"

enum { CLI_OK = 0, CLI_FAILED = 1, CLI_USAGE = 2 };

#define CLI_MAX_SETS 64

/* --set KEY=VALUE options gathered while parsing. */
typedef struct cli_sets {
  int n;
  const char *item[CLI_MAX_SETS];
} cli_sets;

typedef int (*cli_command_fn)(int argc, char **argv);

typedef struct cli_command {
  const char *name;
  cli_command_fn run;
  const char *summary;
} cli_command;

int cli_add_set(cli_sets *s, const char *assignment, const char *cmd);
/* Load a design and apply the --set list; on failure prints and returns NULL. */
ab_design *cli_load_design(ab_ctx *ctx, const char *cmd, const char *path, const cli_sets *sets);
/* Print the design's review warnings as "autobal CMD: warning: ..." on stderr. */
void cli_print_warnings(const char *cmd, const ab_design *d);
/* Print "autobal CMD: error: message" and return CLI_FAILED. */
int cli_report(const ab_ctx *ctx, const char *cmd);
/* Print a usage error and return CLI_USAGE. */
int cli_usage(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Progress line on stderr, only when it is a terminal. */
void cli_progress(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* Write text to a file atomically, or to stdout for "-"; returns CLI_* code. */
int cli_write(ab_ctx *ctx, const char *cmd, const char *path, const char *text, size_t len);
/* Parse a number option; prints a usage error on failure. */
int cli_number(const char *cmd, const char *option, const char *text, double *out);
/* mkdir -p for a report folder; CLI_* code. */
int cli_make_dir(const char *cmd, const char *dir);
/* The command line joined by spaces (for metadata); static buffer per call site not needed: malloc'd. */
char *cli_command_line(int argc, char **argv);

int cmd_simulate(int argc, char **argv);
int cmd_record(int argc, char **argv);
int cmd_drag_compare(int argc, char **argv);
int cmd_keys(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_diagnose(int argc, char **argv);
int cmd_optimise(int argc, char **argv);
int cmd_sweep(int argc, char **argv);

#endif
