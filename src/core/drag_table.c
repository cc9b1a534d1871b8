/* drag_table.c -- the measured C_D(Re) curve a design's drag.table names.
 *
 * Read by the design store when drag.table is set (from the design file or
 * --set), so a design always holds the table its text names and the layers
 * above (the sim) take it from the design, never from a file. */
#include "design.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctx.h"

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

/* Read "re,cd" rows (comment lines '#', one header line) from path; Re
 * strictly increasing, both positive. Returns ln Re and ln C_D arrays
 * (malloc'd). Errors name file and line. */
static int read_table(ab_ctx *ctx, const char *path, int *n, double **log_re, double **log_cd) {
  FILE *f = fopen(path, "r");
  if (!f) return ab_fail(ctx, AB_ERR_IO, "%s: drag.table: %s", path, strerror(errno));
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
  if (status != AB_OK) {
    free(re), free(cd);
    return status;
  }
  *n = rows, *log_re = re, *log_cd = cd;
  return AB_OK;
}

int des_drag_table_read(ab_ctx *ctx, ab_design *d, const char *path, const char *where) {
  int n = 0;
  double *re = NULL, *cd = NULL;
  int status = read_table(ctx, path, &n, &re, &cd);
  if (status != AB_OK) {
    char reason[AB_ERRMSG_LEN];
    snprintf(reason, sizeof reason, "%s", ab_ctx_errmsg(ctx));
    return ab_fail(ctx, status, "%s: key 'drag.table': %s", where, reason);
  }
  des_drag_table_free(d);
  d->drag_n = n, d->drag_log_re = re, d->drag_log_cd = cd;
  return AB_OK;
}

void des_drag_table_free(ab_design *d) {
  free(d->drag_log_re), free(d->drag_log_cd);
  d->drag_log_re = d->drag_log_cd = NULL;
  d->drag_n = 0;
}

int des_drag_table_copy(const ab_design *src, ab_design *dst) {
  if (src->drag_n == 0) return AB_OK;
  size_t bytes = (size_t)src->drag_n * sizeof(double);
  dst->drag_log_re = malloc(bytes), dst->drag_log_cd = malloc(bytes);
  if (!dst->drag_log_re || !dst->drag_log_cd) return des_drag_table_free(dst), AB_ERR_NOMEM;
  memcpy(dst->drag_log_re, src->drag_log_re, bytes);
  memcpy(dst->drag_log_cd, src->drag_log_cd, bytes);
  dst->drag_n = src->drag_n;
  return AB_OK;
}
