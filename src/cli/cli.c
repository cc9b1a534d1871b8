/* cli.c -- helpers shared by the subcommands. */
#include "cli.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int cli_add_set(cli_sets *s, const char *assignment, const char *cmd) {
  if (s->n == CLI_MAX_SETS) return cli_usage(cmd, "at most %d --set options", CLI_MAX_SETS);
  s->item[s->n++] = assignment;
  return CLI_OK;
}

int cli_report(const ab_ctx *ctx, const char *cmd) {
  const char *msg = ab_ctx_errmsg(ctx);
  fprintf(stderr, "autobal %s: error: %s\n", cmd,
          msg && *msg ? msg : ab_strerror(ab_ctx_errcode(ctx)));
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

int cli_write(ab_ctx *ctx, const char *cmd, const char *path, const char *text, size_t len) {
  if (strcmp(path, "-") == 0) {
    fwrite(text, 1, len, stdout);
    return CLI_OK;
  }
  if (ab_file_write_atomic(ctx, path, text, len) != AB_OK) return cli_report(ctx, cmd);
  return CLI_OK;
}

int cli_number(const char *cmd, const char *option, const char *text, double *out) {
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0)
    return cli_usage(cmd, "%s: '%s' is not a number", option, text);
  *out = v;
  return CLI_OK;
}

int cli_make_dir(const char *cmd, const char *dir) {
  char path[4096];
  snprintf(path, sizeof path, "%s", dir);
  for (char *p = path + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(path, 0777) != 0 && errno != EEXIST) goto fail;
    *p = '/';
  }
  if (mkdir(path, 0777) != 0 && errno != EEXIST) goto fail;
  return CLI_OK;
fail:
  fprintf(stderr, "autobal %s: error: %s: %s\n", cmd, path, strerror(errno));
  return CLI_FAILED;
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
