/* cli.c -- messages and designs shared by the subcommands. */
#include "cli.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cli_report(const ab_ctx *ctx, const char *cmd) {
  const char *msg = ab_ctx_errmsg(ctx);
  int code = ab_ctx_errcode(ctx);
  if (!msg || !*msg) msg = ab_strerror(code);
  /* Say it plainly, whatever the layer that ran out named. */
  const char *oom = code == AB_ERR_NOMEM && !strstr(msg, "out of memory") ? "out of memory: " : "";
  fprintf(stderr, "autobal %s: error: %s%s\n", cmd, oom, msg);
  return CLI_FAILED;
}

int cli_usage(const char *cmd, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "autobal %s: ", cmd);
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\nTry 'autobal %s --help'.\n", cmd);
  va_end(ap);
  return CLI_USAGE;
}

int cli_error(const char *cmd, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "autobal %s: error: ", cmd);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
  return CLI_FAILED;
}

void cli_progress(const char *fmt, ...) {
  if (!isatty(STDERR_FILENO)) return;
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "\r\033[K");
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fflush(stderr);
}

ab_design *cli_load_design(ab_ctx *ctx, const char *cmd, const char *path, const cli_sets *sets) {
  ab_design *d = NULL;
  if (ab_design_load(ctx, path, &d) != AB_OK) {
    cli_report(ctx, cmd);
    return NULL;
  }
  for (int i = 0; sets && i < sets->n; i++) {
    if (ab_design_set_assignment(ctx, d, sets->item[i]) != AB_OK) {
      cli_report(ctx, cmd);
      ab_design_destroy(d);
      return NULL;
    }
  }
  if (sets && sets->n > 0 && ab_design_review(ctx, d) != AB_OK) {
    cli_report(ctx, cmd);
    ab_design_destroy(d);
    return NULL;
  }
  cli_print_warnings(cmd, d);
  return d;
}

void cli_print_warnings(const char *cmd, const ab_design *d) {
  for (int i = 0; i < ab_design_n_warnings(d); i++)
    fprintf(stderr, "autobal %s: warning: %s\n", cmd, ab_design_warning(d, i));
}

char *cli_command_line(int argc, char **argv) {
  size_t len = 1;
  for (int i = 0; i < argc; i++) len += strlen(argv[i]) + 1;
  char *s = malloc(len);
  if (!s) return NULL;
  s[0] = '\0';
  for (int i = 0; i < argc; i++) {
    if (i) strcat(s, " ");
    strcat(s, argv[i]);
  }
  return s;
}
