/* recording_read.c -- a recording file into an ab_recording.
 *
 * A file is "# abb-recording v1", then "# key: value" metadata, then a CSV
 * header and one frame per line (docs/recording-format.md). What camera
 * tools write is accepted as it comes: a UTF-8 BOM, LF, CRLF or CR-only line
 * ends (csv_line.h), ',' or ';' or tab between fields (detected on the
 * header), and the tool's own column names through a column map
 * "OLD=NEW,...". Every message names the file and its line.
 */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "core/csv_line.h"
#include "recording_impl.h"

static const char version_line[] = "abb-recording v1";

/* What a header column holds. */
enum col_kind { CK_T, CK_ROTOR, CK_BALL, CK_BALL_SPEED, CK_OPT, CK_NOTE, CK_N };
typedef struct col {
  int kind, index; /* index: ball for CK_BALL*, enum rec_opt for CK_OPT */
} col;

/* OLD=NEW renames of header names. */
typedef struct col_map {
  size_t n;
  char *old[CSV_MAX_FIELDS], *new_[CSV_MAX_FIELDS];
  int used[CSV_MAX_FIELDS];
} col_map;

typedef struct loader {
  ab_ctx *ctx;
  const char *path;
  ab_recording *r;
  struct csv_parser csv;
  csv_row rw;
  col col[CSV_MAX_FIELDS];
  col_map map;
  size_t ncol, header_line, cap;
  size_t *line; /* file line of each frame */
} loader;

static int nomem(loader *L, const char *what) {
  return ab_fail(L->ctx, AB_ERR_NOMEM, "%s: out of memory (%s)", L->path, what);
}

/* AB_ERR_RECORDING with "PATH:LN: " in front. */
static int lfail(loader *L, size_t ln, const char *fmt, ...) AB_PRINTF(3, 4);
static int lfail(loader *L, size_t ln, const char *fmt, ...) {
  rec_where w = {L->path, &ln};
  va_list ap;
  va_start(ap, fmt);
  int rc = rec_vfail_at(L->ctx, &w, 0, fmt, ap);
  va_end(ap);
  return rc;
}

static int split(loader *L, const char *s, size_t n, size_t ln) {
  int rc = csv_line_split(&L->csv, &L->rw, s, n);
  if (rc == 1) return lfail(L, ln, "malformed CSV (%s)", csv_strerror(csv_error(&L->csv)));
  if (rc) return nomem(L, "a line's fields");
  return AB_OK;
}

/* ---- column names ------------------------------------------------------------- */

/* "ball<i>_angle_rad" / "ball<i>_speed_rad_s", i = 1..AB_MAX_BALLS-1:
 * 1 and *c, 0 when name is not of that form, -1 when i is out of range. */
static int numbered_ball(const char *name, col *c) {
  if (strncmp(name, "ball", 4) != 0 || !isdigit((unsigned char)name[4])) return 0;
  char *end;
  long i = strtol(name + 4, &end, 10);
  int kind = strcmp(end, "_angle_rad") == 0 ? CK_BALL : strcmp(end, "_speed_rad_s") == 0 ? CK_BALL_SPEED : -1;
  if (kind < 0) return 0;
  if (i < 1 || i >= AB_MAX_BALLS) return -1;
  *c = (col){kind, (int)i};
  return 1;
}

/* Kind of a column name: 0 known (*c set), -1 unknown, -2 a bad ball number. */
static int column_of(const char *name, col *c) {
  static const struct { const char *name; col c; } fixed[] = {
      {"t_s", {CK_T, 0}},
      {"rotor_angle_rad", {CK_ROTOR, 0}},
      {"ball_angle_rad", {CK_BALL, 0}},
      {"ball_speed_rad_s", {CK_BALL_SPEED, 0}},
      {"rotor_speed_rad_s", {CK_OPT, REC_ROTOR_SPEED}},
      {"x_m", {CK_OPT, REC_X}},
      {"y_m", {CK_OPT, REC_Y}},
  };
  for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
    if (strcmp(name, fixed[k].name) == 0) return *c = fixed[k].c, 0;
  if (strncmp(name, "note_", 5) == 0) return *c = (col){CK_NOTE, 0}, 0;
  int b = numbered_ball(name, c);
  return b > 0 ? 0 : b < 0 ? -2 : -1;
}

static const char *col_name(col c, char *buf, size_t n) {
  switch (c.kind) {
  case CK_T: return "t_s";
  case CK_ROTOR: return "rotor_angle_rad";
  case CK_BALL: return rec_ball_column(c.index, 0, buf, n);
  case CK_BALL_SPEED: return rec_ball_column(c.index, 1, buf, n);
  case CK_OPT: return rec_opt_name[c.index];
  default: return "note";
  }
}

/* ---- the column map -------------------------------------------------------------- */

static void map_free(col_map *m) {
  for (size_t i = 0; i < m->n; i++) free(m->old[i]), free(m->new_[i]);
  m->n = 0;
}

/* "OLD=NEW,OLD2=NEW2" (blanks around names ignored). */
static int map_parse(ab_ctx *ctx, const char *text, col_map *m) {
  const char *p = text;
  while (*p) {
    const char *e = strchr(p, ',');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    const char *eq = memchr(p, '=', n);
    char item[256];
    snprintf(item, sizeof item, "%.*s", (int)n, p);
    if (!eq) return ab_fail(ctx, AB_ERR_ARG, "column map '%s': expected OLD=NEW", item);
    const char *a = p, *ae = eq, *b = eq + 1, *be = p + n;
    while (a < ae && isspace((unsigned char)*a)) a++;
    while (ae > a && isspace((unsigned char)ae[-1])) ae--;
    while (b < be && isspace((unsigned char)*b)) b++;
    while (be > b && isspace((unsigned char)be[-1])) be--;
    col c;
    char nb[256];
    snprintf(nb, sizeof nb, "%.*s", (int)(be - b), b);
    if (a == ae || b == be) return ab_fail(ctx, AB_ERR_ARG, "column map '%s': expected OLD=NEW", item);
    if (column_of(nb, &c) != 0)
      return ab_fail(ctx, AB_ERR_ARG,
                     "column map '%s': '%s' is not a recording column (t_s, rotor_angle_rad, "
                     "ball_angle_rad, ball1_angle_rad, ..., note_*)",
                     item, nb);
    if (m->n == CSV_MAX_FIELDS) return ab_fail(ctx, AB_ERR_ARG, "column map: more than %d renames", CSV_MAX_FIELDS);
    m->old[m->n] = strndup(a, (size_t)(ae - a));
    m->new_[m->n] = strdup(nb);
    m->used[m->n] = 0;
    if (!m->old[m->n] || !m->new_[m->n]) {
      free(m->old[m->n]), free(m->new_[m->n]);
      return ab_fail(ctx, AB_ERR_NOMEM, "column map: out of memory");
    }
    m->n++;
    p += n + (e != NULL);
  }
  return AB_OK;
}

static const char *map_name(col_map *m, const char *name) {
  for (size_t i = 0; i < m->n; i++)
    if (strcmp(m->old[i], name) == 0) return m->used[i] = 1, m->new_[i];
  return name;
}

/* ---- metadata and header ---------------------------------------------------------- */

/* "# key: value": kept in order. A comment without "key:" is free text. */
static int read_meta(loader *L, const char *s, size_t n, size_t ln) {
  const char *end = s + n;
  s = (const char *)memchr(s, '#', n) + 1;
  const char *colon = memchr(s, ':', (size_t)(end - s));
  if (!colon) return AB_OK;
  const char *k = s, *ke = colon, *v = colon + 1, *ve = end;
  while (k < ke && isspace((unsigned char)*k)) k++;
  while (ke > k && isspace((unsigned char)ke[-1])) ke--;
  while (v < ve && isspace((unsigned char)*v)) v++;
  while (ve > v && isspace((unsigned char)ve[-1])) ve--;
  if (k == ke) return AB_OK;
  if (rec_add_meta(L->r, k, (size_t)(ke - k), v, (size_t)(ve - v), ln)) return nomem(L, "metadata");
  const rec_meta *m = &L->r->meta[L->r->n_meta - 1];
  char why[256];
  if (rec_meta_value_problem(m->key, m->value, why, sizeof why)) return lfail(L, ln, "%s", why);
  return AB_OK;
}

/* The column of header field name (after the map), or an error. */
static int header_column(loader *L, const char *raw, size_t ln, col *c) {
  const char *name = map_name(&L->map, raw);
  int k = column_of(name, c);
  if (k == -2)
    return lfail(L, ln, "column '%.60s': balls are numbered 1..%d after ball 0 (ball_angle_rad)",
                 name, AB_MAX_BALLS - 1);
  if (k < 0)
    return lfail(L, ln,
                 "unknown column '%.60s' (a recording has t_s, rotor_angle_rad, ball_angle_rad, "
                 "ball1_angle_rad, ...; rename a camera tool's columns with a column map "
                 "OLD=NEW, or prefix extra ones with note_)%s",
                 name, strpbrk(name, "|: ") ? "; fields are separated by ',', ';' or a tab" : "");
  return AB_OK;
}

/* Every ball from 0 to the highest has its angle; a speed has its ball. */
static int header_balls(loader *L, const int *angle, const int *speed, size_t ln) {
  int top = 0;
  for (int b = 0; b < AB_MAX_BALLS; b++)
    if (angle[b]) top = b;
  char n1[32], n2[32];
  for (int b = 0; b <= top; b++)
    if (!angle[b])
      return lfail(L, ln, "header has %s but lacks the column '%s'",
                   rec_ball_column(top, 0, n1, sizeof n1), rec_ball_column(b, 0, n2, sizeof n2));
  for (int b = 0; b < AB_MAX_BALLS; b++)
    if (speed[b] && !angle[b])
      return lfail(L, ln, "column '%s' without '%s'", rec_ball_column(b, 1, n1, sizeof n1),
                   rec_ball_column(b, 0, n2, sizeof n2));
  L->r->n_balls = top + 1;
  return AB_OK;
}

static int check_map_used(loader *L, size_t ln) {
  for (size_t i = 0; i < L->map.n; i++)
    if (!L->map.used[i])
      return lfail(L, ln, "column map '%s=%s': the header has no column '%s'", L->map.old[i],
                   L->map.new_[i], L->map.old[i]);
  return AB_OK;
}

static int read_header(loader *L, const char *s, size_t n, size_t ln) {
  csv_set_delim(&L->csv, (unsigned char)csv_detect_delim(s, n));
  int rc = split(L, s, n, ln);
  if (rc) return rc;
  double v;
  if (L->rw.n > 0 && csv_number(csv_line_field(&L->rw, 0), CSV_NUM_NAN, &v) == 0)
    return lfail(L, ln, "no header (expected 't_s,rotor_angle_rad,ball_angle_rad,...' "
                        "before the data)");
  if (L->rw.n > CSV_MAX_FIELDS) return lfail(L, ln, "more than %d columns", CSV_MAX_FIELDS);
  int seen[CK_N][AB_MAX_BALLS] = {{0}};
  for (size_t j = 0; j < L->rw.n; j++) {
    col c;
    if ((rc = header_column(L, csv_line_field(&L->rw, j), ln, &c))) return rc;
    char buf[32];
    if (c.kind != CK_NOTE && seen[c.kind][c.index]++)
      return lfail(L, ln, "column '%s' appears twice", col_name(c, buf, sizeof buf));
    L->col[j] = c;
  }
  if ((rc = check_map_used(L, ln))) return rc;
  static const char *const required[] = {"t_s", "rotor_angle_rad", "ball_angle_rad"};
  const int have[] = {seen[CK_T][0], seen[CK_ROTOR][0], seen[CK_BALL][0]};
  for (int k = 0; k < 3; k++)
    if (!have[k]) return lfail(L, ln, "header lacks the column '%s'", required[k]);
  if ((rc = header_balls(L, seen[CK_BALL], seen[CK_BALL_SPEED], ln))) return rc;
  L->ncol = L->rw.n;
  L->header_line = ln;
  return AB_OK;
}

/* ---- frames ------------------------------------------------------------------------ */

/* Where column c's values go (the array pointer inside r). */
static double **series(ab_recording *r, col c) {
  switch (c.kind) {
  case CK_T: return &r->t;
  case CK_ROTOR: return &r->rotor;
  case CK_BALL: return &r->ball[c.index];
  case CK_BALL_SPEED: return &r->ball_speed[c.index];
  case CK_OPT: return &r->opt[c.index];
  default: return NULL;
  }
}

/* Make room for one more frame in every present column (doubling). */
static int grow(loader *L) {
  if (L->r->n < L->cap) return AB_OK;
  size_t cap = L->cap ? 2 * L->cap : 1024;
  for (size_t j = 0; j < L->ncol; j++) {
    double **s = series(L->r, L->col[j]);
    if (!s) continue;
    double *p = realloc(*s, cap * sizeof *p);
    if (!p) return nomem(L, "frames");
    *s = p;
  }
  size_t *ln = realloc(L->line, cap * sizeof *ln);
  if (!ln) return nomem(L, "frames");
  L->line = ln;
  L->cap = cap;
  return AB_OK;
}

static int read_frame(loader *L, const char *s, size_t n, size_t ln) {
  int rc = split(L, s, n, ln);
  if (rc) return rc;
  if (L->rw.n != L->ncol)
    return lfail(L, ln, "%s%zu fields, but the header (line %zu) has %zu columns",
                 L->rw.n > CSV_MAX_FIELDS ? "over " : "", L->rw.n - (L->rw.n > CSV_MAX_FIELDS),
                 L->header_line, L->ncol);
  if ((rc = grow(L))) return rc;
  size_t i = L->r->n;
  for (size_t j = 0; j < L->ncol; j++) {
    double **dst = series(L->r, L->col[j]);
    if (!dst) continue;
    const char *text = csv_line_field(&L->rw, j);
    double v;
    int pr = csv_number(text, CSV_NUM_NAN, &v);
    if (pr < 0 || (pr == 1 && L->col[j].kind == CK_T)) {
      char buf[32];
      return lfail(L, ln, "column '%s': '%.40s' is not a number%s",
                   col_name(L->col[j], buf, sizeof buf), text,
                   strchr(text, ',') ? " (numbers use a decimal point, not a comma)" : "");
    }
    (*dst)[i] = v;
  }
  L->line[i] = ln;
  L->r->n++;
  return AB_OK;
}

/* ---- the file ---------------------------------------------------------------------- */

static int version_ok(const char *s, size_t n) {
  int hash = n > 0 && s[0] == '#';
  size_t k = hash, vl = sizeof version_line - 1;
  while (k < n && (s[k] == ' ' || s[k] == '\t')) k++;
  return hash && n >= k + vl && memcmp(s + k, version_line, vl) == 0 &&
         csv_is_blank(s + k + vl, n - k - vl);
}

/* Walk the lines of the whole file text. */
static int parse_text(loader *L, const char *buf, size_t len) {
  csv_lines lines;
  csv_lines_init(&lines, buf, len);
  const char *s;
  size_t n;
  int state = 0; /* 0: first line next, 1: metadata, 2: frames */
  while (csv_lines_next(&lines, &s, &n)) {
    size_t ln = lines.line;
    if (state == 0) {
      if (!version_ok(s, n))
        return lfail(L, 1, "not a recording: the first line must be '# %s'", version_line);
      state = 1;
      continue;
    }
    if (csv_is_blank(s, n)) continue;
    size_t k = 0;
    while (k < n && isspace((unsigned char)s[k])) k++;
    int comment = s[k] == '#', rc;
    if (state == 1 && comment) rc = read_meta(L, s, n, ln);
    else if (state == 1) rc = read_header(L, s, n, ln), state = 2;
    else if (comment) rc = lfail(L, ln, "comment after the header (metadata goes before it)");
    else rc = read_frame(L, s, n, ln);
    if (rc) return rc;
  }
  if (state == 0) return lfail(L, 1, "empty file (expected '# %s')", version_line);
  if (state == 1) return lfail(L, lines.line, "no header: the file ends after the metadata");
  if (L->r->n == 0) return lfail(L, L->header_line, "no frames after the header");
  return AB_OK;
}

static int load_text(loader *L) {
  ab_buf text = {0};
  int rc = csv_text_load(L->ctx, L->path, 0, AB_ERR_RECORDING, &text);
  if (!rc && !(L->r = calloc(1, sizeof *L->r))) rc = nomem(L, "the recording");
  if (!rc && !(L->r->source = strdup(L->path))) rc = nomem(L, "the recording");
  if (!rc) {
    rec_numloc loc;
    rec_numloc_enter(&loc);
    rc = parse_text(L, text.p, text.len);
    rec_numloc_leave(&loc);
  }
  ab_buf_free(&text);
  return rc;
}

int ab_recording_load_columns(ab_ctx *ctx, const char *path, const char *columns,
                              ab_recording **out) {
  if (!path || !out) return ab_fail(ctx, AB_ERR_ARG, "ab_recording_load: NULL argument");
  *out = NULL;
  loader L = {.ctx = ctx, .path = path};
  csv_init(&L.csv, CSV_STRICT | CSV_STRICT_FINI); /* allocates nothing yet */
  int rc = columns ? map_parse(ctx, columns, &L.map) : AB_OK;
  if (!rc) rc = load_text(&L);
  for (int b = 0; !rc && b < L.r->n_balls; b++)
    if (!(L.r->psi[b] = rec_alloc(L.r->n))) rc = nomem(&L, "psi");
  if (!rc) {
    rec_where w = {path, L.line};
    rc = rec_unwrap(ctx, L.r, &w);
  }
  csv_free(&L.csv);
  ab_buf_free(&L.rw.text);
  free(L.line);
  map_free(&L.map);
  if (rc) {
    ab_recording_destroy(L.r);
    return rc;
  }
  *out = L.r;
  return AB_OK;
}

int ab_recording_load(ab_ctx *ctx, const char *path, ab_recording **out) {
  return ab_recording_load_columns(ctx, path, NULL, out);
}
