/* cli.h -- what every subcommand of `autobal` shares: one option parser
 * with one table of the common options (--set, --json, --report, --threads,
 * --help), the design with its --set overrides, lists and counts, the
 * clock, error reporting and exit codes, quiet-unless-terminal progress,
 * checked output (files atomically, stdout with its write errors) and
 * report folders built aside. Only the CLI prints or exits. */
#ifndef AB_CLI_H
#define AB_CLI_H

#include <getopt.h>
#include <stdio.h>

#include "autobal.h"
#include "core/atomic_file.h"

/* Exit codes; CLI_HELP is internal: --help was printed, exit 0. */
enum { CLI_OK = 0, CLI_FAILED = 1, CLI_USAGE = 2, CLI_HELP = -1 };

#define CLI_MAX_SETS 64

/* --set KEY=VALUE options gathered while parsing. */
typedef struct cli_sets {
  int n;
  const char *item[CLI_MAX_SETS];
} cli_sets;

/* ---- the command table (main.c) ---------------------------------------------- */

typedef int (*cli_command_fn)(int argc, char **argv);

typedef struct cli_command {
  const char *name;
  cli_command_fn run;
  const char *summary;
} cli_command;

/* ---- parsing ---------------------------------------------------------------------- */

/* The common options a command takes (--help always). */
enum cli_common_opt { CLI_OPT_SET = 1, CLI_OPT_JSON = 2, CLI_OPT_REPORT = 4, CLI_OPT_THREADS = 8 };

typedef struct cli_common {
  cli_sets sets;
  int json;
  const char *report; /* folder, or NULL */
  int n_threads;      /* 0: the default */
} cli_common;

/* A command's own option (getopt_long's val, < 256) with its argument
 * (NULL for a flag); returns CLI_OK or a usage code (after cli_usage). */
typedef int (*cli_option_fn)(void *user, int val, const char *arg);

typedef struct cli_spec {
  const char *cmd, *help;
  unsigned common;            /* enum cli_common_opt flags */
  const struct option *own;   /* ends with {0}; NULL for none */
  cli_option_fn on_option;
  void *user;
  int n_operands;             /* exact count of non-option arguments */
  const char *operands;       /* for the message, e.g. "one DESIGN file" */
} cli_spec;

/* Parse argv by s: CLI_OK with the operands at argv[*first ...], CLI_USAGE
 * (message printed) or CLI_HELP (help printed on stdout). */
int cli_parse(const cli_spec *s, int argc, char **argv, cli_common *c, int *first);

int cli_add_set(cli_sets *s, const char *assignment, const char *cmd);
/* Whole number in lo..hi; usage error naming option otherwise. */
int cli_parse_count(const char *cmd, const char *option, const char *text, int lo, int hi, int *out);
/* "2,6,10": at most max positive numbers. */
int cli_parse_list(const char *cmd, const char *option, const char *text, int max, double *v, int *n);
/* "a,b,c" split in place (buf is the caller's, writable): at most max names. */
int cli_parse_names(const char *cmd, const char *option, char *buf, int max, const char **names, int *n);
/* Parse a number option; prints a usage error on failure. */
int cli_number(const char *cmd, const char *option, const char *text, double *out);
/* --geometry-tol of fit and diagnose: a relative tolerance in [0, 0.5). */
int cli_geometry_tol(const char *cmd, const char *text, double *out);
/* Seconds on the monotonic clock. */

/* ---- designs, messages ---------------------------------------------------------- */

/* Load a design and apply the --set list; on failure prints and returns NULL. */
ab_design *cli_load_design(ab_ctx *ctx, const char *cmd, const char *path, const cli_sets *sets);
/* Print the design's review warnings as "autobal CMD: warning: ..." on stderr. */
void cli_print_warnings(const char *cmd, const ab_design *d);
/* Print "autobal CMD: error: message" and return CLI_FAILED. */
int cli_report(const ab_ctx *ctx, const char *cmd);
/* Print a usage error and return CLI_USAGE. */
int cli_usage(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Print "autobal CMD: error: ..." and return CLI_FAILED. */
int cli_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Progress line on stderr, only when it is a terminal. */
void cli_progress(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* ---- output ---------------------------------------------------------------------- */

/* Is path "-" (standard output)? */
int cli_is_stdout(const char *path);
/* Where the human summary goes: stderr when stdout carries data. */
FILE *cli_summary_stream(int stdout_has_data);
/* Write text to a file atomically, or to stdout for "-" (write errors
 * checked); returns CLI_* code. */
int cli_write(ab_ctx *ctx, const char *cmd, const char *path, const char *text, size_t len);
/* Text to stdout, flushed, write errors reported; CLI_* code. */
int cli_emit(const char *cmd, const char *text, size_t len);
/* At exit: flush and close stdout; a write error becomes exit 1 with its
 * reason. Returns rc, or CLI_FAILED. */
int cli_close_stdout(const char *cmd, int rc);

/* A report folder: begun before the work (so a folder that cannot be
 * written is found at once), filled in r->tmp, committed after. */
typedef struct cli_report_dir {
  const char *dir;
  char *tmp;
} cli_report_dir;
int cli_report_begin(ab_ctx *ctx, const char *cmd, const char *dir, cli_report_dir *r);
/* mkdir -p DIR (CLI_* code). */
int cli_make_dir(const char *cmd, const char *dir);
/* "TMP/name" into buf. */
const char *cli_report_file(const cli_report_dir *r, const char *name, char *buf, size_t n);
int cli_report_commit(ab_ctx *ctx, const char *cmd, cli_report_dir *r);
void cli_report_abort(cli_report_dir *r);

/* The command line joined by spaces (for metadata); malloc'd. */
char *cli_command_line(int argc, char **argv);

int cmd_simulate(int argc, char **argv);
int cmd_record(int argc, char **argv);
int cmd_drag_compare(int argc, char **argv);
int cmd_keys(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_diagnose(int argc, char **argv);
int cmd_optimise(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_track(int argc, char **argv);

#endif
