/* cli_output.c -- everything the CLI writes: files atomically, standard
 * output with its write errors checked (a full disk behind `> file` is an
 * error, not exit 0), and report folders built aside and renamed in. */
#include <errno.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

int cli_is_stdout(const char *path) { return path && strcmp(path, "-") == 0; }

FILE *cli_summary_stream(int stdout_has_data) { return stdout_has_data ? stderr : stdout; }

static int stdout_error(const char *cmd, int err) {
  if (err) return cli_error(cmd, "standard output: %s", strerror(err));
  return cli_error(cmd, "standard output: write error");
}

int cli_emit(const char *cmd, const char *text, size_t len) {
  errno = 0;
  if ((len && fwrite(text, 1, len, stdout) != len) || fflush(stdout) != 0)
    return stdout_error(cmd, errno);
  return CLI_OK;
}

int cli_write(ab_ctx *ctx, const char *cmd, const char *path, const char *text, size_t len) {
  if (cli_is_stdout(path)) return cli_emit(cmd, text, len);
  if (ab_file_write_atomic(ctx, path, text, len) != AB_OK) return cli_report(ctx, cmd);
  return CLI_OK;
}

int cli_close_stdout(const char *cmd, int rc) {
  errno = 0;
  int earlier = ferror(stdout);
  int closed = fclose(stdout) == 0;
  int err = errno;
  /* A command that failed has said why (a failed cli_emit included). */
  if (rc == CLI_OK && (earlier || !closed)) return stdout_error(cmd, closed ? 0 : err);
  return rc;
}

/* ---- report folders ------------------------------------------------------------ */

/* mkdir -p of the folders above dir (the report folder itself is made by
 * the commit). CLI_* code. */
static int make_parents(const char *cmd, const char *dir) {
  char path[4096];
  if (snprintf(path, sizeof path, "%s", dir) >= (int)sizeof path)
    return cli_error(cmd, "%s: path too long", dir);
  char *last = strrchr(path, '/');
  if (!last || last == path) return CLI_OK;
  *last = '\0';
  for (char *p = path + 1;; p++) {
    char c = *p;
    if (c != '/' && c != '\0') continue;
    *p = '\0';
    if (mkdir(path, 0777) != 0 && errno != EEXIST) return cli_error(cmd, "%s: %s", path, strerror(errno));
    *p = c;
    if (!c) break;
  }
  return CLI_OK;
}

/* mkdir -p dir itself (a folder of loose files, e.g. track's debug frames). */
int cli_make_dir(const char *cmd, const char *dir) {
  int rc = make_parents(cmd, dir);
  if (rc == CLI_OK && mkdir(dir, 0777) != 0 && errno != EEXIST) return cli_error(cmd, "%s: %s", dir, strerror(errno));
  return rc;
}

int cli_report_begin(ab_ctx *ctx, const char *cmd, const char *dir, cli_report_dir *r) {
  r->dir = dir;
  r->tmp = NULL;
  if (!dir) return CLI_OK;
  int rc = make_parents(cmd, dir);
  if (rc) return rc;
  if (ab_dir_begin(ctx, dir, &r->tmp) != AB_OK) return cli_report(ctx, cmd);
  return CLI_OK;
}

const char *cli_report_file(const cli_report_dir *r, const char *name, char *buf, size_t n) {
  snprintf(buf, n, "%s/%s", r->tmp, name);
  return buf;
}

int cli_report_commit(ab_ctx *ctx, const char *cmd, cli_report_dir *r) {
  if (!r->tmp) return CLI_OK;
  int status = ab_dir_commit(ctx, r->tmp, r->dir);
  r->tmp = NULL;
  return status == AB_OK ? CLI_OK : cli_report(ctx, cmd);
}

void cli_report_abort(cli_report_dir *r) {
  ab_dir_abort(r->tmp);
  r->tmp = NULL;
}
