/* drive_profile.c -- a measured motor run-up, as the drive of a design.
 *
 * The file is what a drive logger or an encoder gives: time and rotor
 * speed, or time and (unwrapped) rotor angle. Lines are split one at a time
 * with libcsv, so every message names its line and column. Invariants of a
 * profile that loads: t[0] = 0, t strictly increasing, every value finite,
 * speeds >= 0 and angles never falling by more than MAX_BACK_RAD (the rotor
 * turns one way; the allowance is encoder or camera noise).
 */
#include "drive_profile.h"

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/ctx.h"
#include "core/csv_line.h"

#define MAX_BACK_RAD 0.5
#define MIN_SPEED_ROWS 2
#define MIN_ANGLE_ROWS 8 /* the smoothing spline's minimum */

static const char *const value_col[2] = {"rotor_speed_rad_s", "rotor_angle_rad"};

typedef struct reader {
  ab_ctx *ctx;
  const char *path;
  struct csv_parser csv;
  csv_row rw;
  size_t ncol, col_t, col_v, header_line;
  des_profile *out;
  size_t cap;
} reader;

static int rfail(reader *R, int code, size_t line, const char *fmt, ...) AB_PRINTF(4, 5);
static int rfail(reader *R, int code, size_t line, const char *fmt, ...) {
  char msg[768];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return ab_fail(R->ctx, code, "%s:%zu: drive.profile: %s", R->path, line, msg);
}

static int header(reader *R, size_t line) {
  int have_t = 0, have_v = 0;
  for (size_t j = 0; j < R->rw.n; j++) {
    const char *name = csv_line_field(&R->rw, j);
    if (strcmp(name, "t_s") == 0) {
      if (have_t++) return rfail(R, AB_ERR_PARSE, line, "column 't_s' appears twice");
      R->col_t = j;
      continue;
    }
    int k = strcmp(name, value_col[0]) == 0 ? 0 : strcmp(name, value_col[1]) == 0 ? 1 : -1;
    if (k >= 0) {
      if (have_v++)
        return rfail(R, AB_ERR_PARSE, line,
                     "give rotor_speed_rad_s or rotor_angle_rad, not both (column %zu)", j + 1);
      R->col_v = j, R->out->kind = k ? DES_PROFILE_ANGLE : DES_PROFILE_SPEED;
      continue;
    }
    if (strncmp(name, "note_", 5) == 0) continue;
    return rfail(R, AB_ERR_PARSE, line,
                 "unknown column %zu '%.60s' (expected t_s and rotor_speed_rad_s or "
                 "rotor_angle_rad; other columns must start with note_)", j + 1, name);
  }
  if (!have_t || !have_v)
    return rfail(R, AB_ERR_PARSE, line, "header lacks %s (expected t_s and rotor_speed_rad_s or rotor_angle_rad)",
                 have_t ? "rotor_speed_rad_s or rotor_angle_rad" : "t_s");
  R->ncol = R->rw.n;
  R->header_line = line;
  return AB_OK;
}

static int number(reader *R, size_t line, size_t col, double *v) {
  const char *name = col == R->col_t ? "t_s" : value_col[R->out->kind == DES_PROFILE_ANGLE];
  if (csv_number(csv_line_field(&R->rw, col), 0, v) != 0)
    return rfail(R, AB_ERR_PARSE, line, "column %zu '%s': '%.40s' is not a finite number",
                 col + 1, name, csv_line_field(&R->rw, col));
  return AB_OK;
}

static int row(reader *R, size_t line) {
  if (R->rw.n != R->ncol)
    return rfail(R, AB_ERR_PARSE, line, "%zu fields, the header (line %zu) has %zu", R->rw.n,
                 R->header_line, R->ncol);
  des_profile *p = R->out;
  if (p->n == R->cap) {
    size_t cap = R->cap ? 2 * R->cap : 256;
    double *t = realloc(p->t, cap * sizeof *t);
    if (t) p->t = t;
    double *v = t ? realloc(p->v, cap * sizeof *v) : NULL;
    if (!v) return ab_fail(R->ctx, AB_ERR_NOMEM, "%s: drive.profile: out of memory", R->path);
    p->v = v, R->cap = cap;
  }
  double t, v;
  int rc = number(R, line, R->col_t, &t);
  if (!rc) rc = number(R, line, R->col_v, &v);
  if (rc) return rc;
  size_t tc = R->col_t + 1, vc = R->col_v + 1;
  if (p->n == 0 && t != 0)
    return rfail(R, AB_ERR_PARSE, line, "column %zu 't_s': the profile must start at t_s = 0, where the run starts (found %g)", tc, t);
  if (p->n > 0 && !(t > p->t[p->n - 1]))
    return rfail(R, AB_ERR_PARSE, line, "column %zu 't_s': %g does not increase (after %g)", tc, t,
                 p->t[p->n - 1]);
  if (p->kind == DES_PROFILE_SPEED && v < 0)
    return rfail(R, AB_ERR_UNPHYSICAL, line,
                 "column %zu 'rotor_speed_rad_s': %g is negative (the rotor turns one way)", vc, v);
  if (p->kind == DES_PROFILE_ANGLE && p->n > 0 && v < p->v[p->n - 1] - MAX_BACK_RAD)
    return rfail(R, AB_ERR_UNPHYSICAL, line,
                 "column %zu 'rotor_angle_rad': %g falls by %g rad (angles must be unwrapped; "
                 "the rotor turns one way)", vc, v, p->v[p->n - 1] - v);
  p->t[p->n] = t, p->v[p->n] = v, p->n++;
  return AB_OK;
}

/* One line (without its end); state 0 before the header, 1 after. The
 * header's delimiter (',' or, without a comma, ';' or tab) holds for the file. */
static int line_of(reader *R, const char *s, size_t n, size_t ln, int *state) {
  if (csv_is_blank(s, n) || s[strspn(s, " \t")] == '#') return AB_OK;
  if (*state == 0) csv_set_delim(&R->csv, csv_detect_delim(s, n));
  int split = csv_line_split(&R->csv, &R->rw, s, n);
  if (split == 1)
    return rfail(R, AB_ERR_PARSE, ln, "malformed CSV (%s)", csv_strerror(csv_error(&R->csv)));
  if (split || R->rw.nomem) return ab_fail(R->ctx, AB_ERR_NOMEM, "%s: out of memory", R->path);
  if (R->rw.n > CSV_MAX_FIELDS) return rfail(R, AB_ERR_PARSE, ln, "more than %d fields", CSV_MAX_FIELDS);
  if (*state == 0) return *state = 1, header(R, ln);
  return row(R, ln);
}

static int read_all(reader *R, const ab_buf *text) {
  csv_lines L;
  csv_lines_init(&L, text->p ? text->p : "", text->len);
  const char *s;
  size_t n;
  int state = 0, rc = AB_OK;
  while (rc == AB_OK && csv_lines_next(&L, &s, &n)) rc = line_of(R, s, n, L.line, &state);
  if (rc) return rc;
  size_t ln = L.line ? L.line : 1;
  if (state == 0)
    return rfail(R, AB_ERR_PARSE, ln, "no header (expected t_s,rotor_speed_rad_s or t_s,rotor_angle_rad)");
  size_t need = R->out->kind == DES_PROFILE_ANGLE ? MIN_ANGLE_ROWS : MIN_SPEED_ROWS;
  if (R->out->n < need)
    return rfail(R, AB_ERR_PARSE, ln, "%zu rows; a %s profile needs at least %zu", R->out->n,
                 R->out->kind == DES_PROFILE_ANGLE ? "rotor angle" : "rotor speed", need);
  return AB_OK;
}

int io_drive_profile_load(ab_ctx *ctx, const ab_design *d, const char *rel, des_profile *out) {
  des_profile_free(out);
  char *path = des_resolve_path(d, rel);
  if (!path) return ab_fail(ctx, AB_ERR_NOMEM, "drive.profile: out of memory");
  ab_buf text = {0};
  int rc = csv_text_load(ctx, path, 1, AB_ERR_PARSE, &text);
  if (rc == AB_ERR_IO) { /* say which key named the file */
    char why[AB_ERRMSG_LEN];
    snprintf(why, sizeof why, "%s", ab_ctx_errmsg(ctx));
    rc = ab_fail(ctx, AB_ERR_IO, "drive.profile: %s", why);
  }
  if (!rc) {
    reader R = {.ctx = ctx, .path = path, .out = out};
    csv_init(&R.csv, CSV_STRICT | CSV_STRICT_FINI);
    rc = read_all(&R, &text);
    csv_free(&R.csv);
    ab_buf_free(&R.rw.text);
  }
  ab_buf_free(&text);
  if (!rc && !(out->source = strdup(rel))) rc = ab_fail(ctx, AB_ERR_NOMEM, "drive.profile: out of memory");
  if (rc) des_profile_free(out);
  free(path);
  return rc;
}
