/* drag_table.c -- reads a measured C_D(Re) curve for the table drag law. */
#include "drag_table.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "design_yaml.h"

#define MAX_ROWS 4096

static int parse_row(const char *line, double *re, double *cd) {
  char *end;
  *re = strtod(line, &end);
  if (end == line) return -1;
  while (*end == ' ' || *end == '\t') end++;
  if (*end != ',') return -1;
  const char *second = end + 1;
  *cd = strtod(second, &end);
  if (end == second) return -1;
  while (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n') end++;
  return *end == '\0' ? 0 : -1;
}

int drag_table_load(ab_ctx *ctx, const ab_design *d, const char *rel, int *n, double **log_re,
                    double **log_cd) {
  char *path = des_resolve_path(d, rel);
  if (!path) return ab_fail(ctx, AB_ERR_NOMEM, "drag table path");
  FILE *f = fopen(path, "r");
  if (!f) {
    int code = ab_fail(ctx, AB_ERR_IO, "%s: drag.table: %s", path, strerror(errno));
    free(path);
    return code;
  }
  double *re = malloc(MAX_ROWS * sizeof *re), *cd = malloc(MAX_ROWS * sizeof *cd);
  int rows = 0, line_no = 0, header_seen = 0, status = AB_OK;
  char line[512];
  if (!re || !cd) status = ab_fail(ctx, AB_ERR_NOMEM, "drag table");
  while (status == AB_OK && fgets(line, sizeof line, f)) {
    line_no++;
    if (line[0] == '#' || line[strspn(line, " \t\r\n")] == '\0') continue;
    if (!header_seen) {
      header_seen = 1;
      if (strncmp(line, "re,cd", 5) != 0)
        status = ab_fail(ctx, AB_ERR_PARSE, "%s:%d: expected header 're,cd'", path, line_no);
      continue;
    }
    double r, c;
    if (parse_row(line, &r, &c) != 0)
      status = ab_fail(ctx, AB_ERR_PARSE, "%s:%d: expected two numbers 're,cd'", path, line_no);
    else if (!(r > 0) || !(c > 0) || !isfinite(r) || !isfinite(c))
      status = ab_fail(ctx, AB_ERR_UNPHYSICAL, "%s:%d: re and cd must be positive", path, line_no);
    else if (rows > 0 && !(log(r) > re[rows - 1]))
      status = ab_fail(ctx, AB_ERR_PARSE, "%s:%d: re must increase", path, line_no);
    else if (rows == MAX_ROWS)
      status = ab_fail(ctx, AB_ERR_PARSE, "%s:%d: more than %d rows", path, line_no, MAX_ROWS);
    else {
      re[rows] = log(r), cd[rows] = log(c);
      rows++;
    }
  }
  fclose(f);
  if (status == AB_OK && rows < 2)
    status = ab_fail(ctx, AB_ERR_PARSE, "%s: a drag table needs at least two rows", path);
  free(path);
  if (status != AB_OK) {
    free(re), free(cd);
    return status;
  }
  *n = rows, *log_re = re, *log_cd = cd;
  return AB_OK;
}
