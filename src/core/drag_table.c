/* drag_table.c -- the measured C_D(Re) curve a design's drag.table names.
 *
 * Read by the design store when drag.table is set (from the design file or
 * --set), so a design always holds the table its text names and the layers
 * above (the sim) take it from the design, never from a file. The same text
 * layer as the recordings and the catalogue (csv_line.h): the whole file,
 * any line end, a BOM, comments of any length, libcsv for the fields, one
 * number syntax; every message names file and line.
 */
#include "design.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv_line.h"
#include "ctx.h"

/* A measured curve has tens to hundreds of points; this bounds a runaway file. */
#define MAX_ROWS 1000000

typedef struct table_reader {
  ab_ctx *ctx;
  const char *path;
  struct csv_parser csv;
  csv_row rw;
  int rows, cap;
  double *re, *cd; /* ln Re, ln C_D */
} table_reader;

static int tfail(table_reader *T, int code, size_t line, const char *fmt, ...) AB_PRINTF(4, 5);
static int tfail(table_reader *T, int code, size_t line, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return ab_fail(T->ctx, code, "%s:%zu: drag table: %s", T->path, line, msg);
}

static int split(table_reader *T, const char *s, size_t n, size_t line) {
  int rc = csv_line_split(&T->csv, &T->rw, s, n);
  if (rc == 1)
    return tfail(T, AB_ERR_PARSE, line, "malformed CSV (%s)", csv_strerror(csv_error(&T->csv)));
  if (rc) return ab_fail(T->ctx, AB_ERR_NOMEM, "%s: out of memory reading the drag table", T->path);
  return AB_OK;
}

/* The header is exactly the two columns re and cd. */
static int header(table_reader *T, const char *s, size_t n, size_t line) {
  if (T->rw.n == 2 && strcmp(csv_line_field(&T->rw, 0), "re") == 0 &&
      strcmp(csv_line_field(&T->rw, 1), "cd") == 0)
    return AB_OK;
  return tfail(T, AB_ERR_PARSE, line, "expected the header 're,cd', found '%.*s%s'",
               (int)(n < 60 ? n : 60), s, n > 60 ? "..." : "");
}

static int add_row(table_reader *T, double r, double c, size_t line) {
  if (T->rows > 0 && !(log(r) > T->re[T->rows - 1]))
    return tfail(T, AB_ERR_PARSE, line, "re must increase (%g after %g)", r, exp(T->re[T->rows - 1]));
  if (T->rows == MAX_ROWS) return tfail(T, AB_ERR_PARSE, line, "more than %d rows", MAX_ROWS);
  if (T->rows == T->cap) {
    int cap = T->cap ? 2 * T->cap : 64;
    double *re = realloc(T->re, (size_t)cap * sizeof *re);
    if (re) T->re = re;
    double *cd = re ? realloc(T->cd, (size_t)cap * sizeof *cd) : NULL;
    if (!cd) return ab_fail(T->ctx, AB_ERR_NOMEM, "%s: out of memory for %d drag table rows", T->path, cap);
    T->cd = cd, T->cap = cap;
  }
  T->re[T->rows] = log(r), T->cd[T->rows] = log(c);
  T->rows++;
  return AB_OK;
}

static int row(table_reader *T, size_t line) {
  double v[2];
  if (T->rw.n != 2)
    return tfail(T, AB_ERR_PARSE, line, "expected two numbers 're,cd', found %zu fields", T->rw.n);
  for (int k = 0; k < 2; k++)
    if (csv_number(csv_line_field(&T->rw, (size_t)k), 0, &v[k]) != 0)
      return tfail(T, AB_ERR_PARSE, line, "%s: '%.40s' is not a number", k ? "cd" : "re",
                   csv_line_field(&T->rw, (size_t)k));
  if (!(v[0] > 0) || !(v[1] > 0))
    return tfail(T, AB_ERR_UNPHYSICAL, line, "re and cd must be positive (%g, %g)", v[0], v[1]);
  return add_row(T, v[0], v[1], line);
}

static int parse(table_reader *T, const char *text, size_t len) {
  csv_lines L;
  csv_lines_init(&L, text, len);
  const char *s;
  size_t n;
  int header_seen = 0, rc = AB_OK;
  while (!rc && csv_lines_next(&L, &s, &n)) {
    size_t k = 0;
    while (k < n && (s[k] == ' ' || s[k] == '\t')) k++;
    if (k == n || s[k] == '#') continue; /* blank or comment, whatever its length */
    rc = split(T, s, n, L.line);
    if (!rc) rc = header_seen ? row(T, L.line) : header(T, s, n, L.line);
    header_seen = 1;
  }
  if (!rc && T->rows < 2)
    rc = ab_fail(T->ctx, AB_ERR_PARSE, "%s: drag table: needs at least two rows after the header 're,cd'",
                 T->path);
  return rc;
}

/* Read "re,cd" rows (comment lines '#', one header line) from path (already
 * resolved against the design file's folder by design.c); Re strictly
 * increasing, both positive. Returns ln Re and ln C_D arrays (malloc'd).
 * Errors name file and line. */
static int read_table(ab_ctx *ctx, const char *path, int *n, double **log_re, double **log_cd) {
  table_reader T = {.ctx = ctx, .path = path};
  csv_init(&T.csv, CSV_STRICT | CSV_STRICT_FINI);
  ab_buf text = {0};
  int rc = csv_text_load(ctx, path, 0, AB_ERR_PARSE, &text);
  if (rc == AB_ERR_IO) { /* say which key named the file */
    char why[AB_ERRMSG_LEN];
    snprintf(why, sizeof why, "%s", ab_ctx_errmsg(ctx));
    rc = ab_fail(ctx, AB_ERR_IO, "drag.table: %s", why);
  } else if (!rc) rc = parse(&T, text.p, text.len);
  csv_free(&T.csv);
  ab_buf_free(&T.rw.text);
  ab_buf_free(&text);
  if (rc) {
    free(T.re), free(T.cd);
    return rc;
  }
  *n = T.rows, *log_re = T.re, *log_cd = T.cd;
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
