/* recording.c -- camera recordings (MODEL.md §7): read, validate, unwrap,
 * write.
 *
 * A file is "# abb-recording v1", then "# key: value" metadata, then a CSV
 * header and one frame per line. Lines are cut here and each is given to
 * libcsv on its own, so every message can name the exact file line (a quoted
 * field therefore cannot span lines; no column of §7 needs that).
 *
 * Unwrapping is the delicate part: at 70 rad/s and 25 fps the rotor turns
 * 2.8 rad between frames, so the nearest 2*pi branch is often the wrong one.
 * The rotor is unwrapped against a prediction from its own speed and the
 * known direction of rotation; psi = ball - rotor is slow and is unwrapped by
 * continuity; the ball is then rotor + psi. See unwrap().
 */
#define _POSIX_C_SOURCE 200809L /* newlocale/uselocale */

#include "recording.h"
#include "csv_line.h"

#include <csv.h>
#include <ctype.h>
#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/ctx.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define TWO_PI (2.0 * M_PI)

/* The rotor never turns backwards; this much is allowed as angle noise. */
#define MAX_BACK_RAD 0.5
/* An increment further than this from its prediction could as well be the
 * neighbouring branch: refuse rather than guess. */
#define MAX_ROTOR_MISS_RAD (M_PI / 2)
/* psi moves < 0.6 rad per frame at 25 fps; a larger miss is a lost ball. */
#define MAX_PSI_MISS_RAD 2.0

const char *const rec_opt_name[REC_N_OPT] = {"rotor_speed_rad_s", "ball_speed_rad_s", "x_m",
                                             "y_m"};
static const char *const req_name[3] = {"t_s", "rotor_angle_rad", "ball_angle_rad"};
static const char version_line[] = "abb-recording v1";

/* ---- messages ----------------------------------------------------------- */

/* Where frame i came from: "FILE:LINE" when lines are known, else
 * "SOURCE:frame i" (0-based index into the caller's arrays). */
typedef struct where {
  const char *name;
  const size_t *line;
} where;

static int vfail_at(ab_ctx *ctx, const where *w, size_t i, const char *fmt, va_list ap) {
  char msg[AB_ERRMSG_LEN];
  vsnprintf(msg, sizeof msg, fmt, ap);
  if (w->line) return ab_fail(ctx, AB_ERR_RECORDING, "%s:%zu: %s", w->name, w->line[i], msg);
  return ab_fail(ctx, AB_ERR_RECORDING, "%s:frame %zu: %s", w->name, i, msg);
}

static int fail_at(ab_ctx *ctx, const where *w, size_t i, const char *fmt, ...) AB_PRINTF(4, 5);
static int fail_at(ab_ctx *ctx, const where *w, size_t i, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int rc = vfail_at(ctx, w, i, fmt, ap);
  va_end(ap);
  return rc;
}

/* Numbers are read and written in the C locale whatever the caller's
 * setlocale() says, so a file means the same everywhere (thread-local). */
typedef struct numloc { locale_t c, old; } numloc;
static void numloc_enter(numloc *L) {
  L->c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  L->old = L->c ? uselocale(L->c) : (locale_t)0;
}
static void numloc_leave(numloc *L) {
  if (L->c) uselocale(L->old), freelocale(L->c);
}

/* ---- unwrapping ---------------------------------------------------------- */

static double wrap_pi(double a) { /* to (-pi, pi] */
  double r = fmod(a, TWO_PI);
  if (r > M_PI) r -= TWO_PI;
  else if (r <= -M_PI) r += TWO_PI;
  return r;
}

/* Check times, then turn r->rotor / r->ball from raw (possibly wrapped)
 * angles into unwrapped ones and fill r->psi.
 *
 * Rotor: each increment is predicted as omega * dt, omega being the last
 * unwrapped increment over its dt (0 at the start, or the first
 * rotor_speed_rad_s value; clamped at >= 0 since the rotor cannot turn
 * backwards). The branch nearest the prediction is taken, lifted by 2*pi if
 * it would go backwards beyond noise; a miss beyond pi/2 is ambiguous and an
 * error. Without a speed column the first increment has no prediction and is
 * the smallest branch >= -0.5 rad (right below (2*pi - 0.5)/dt rad/s).
 * psi: the raw difference wrapped to (-pi, pi] is put on the branch nearest
 * psi + psi_rate * dt. Missing frames only lengthen dt. */
static int unwrap(ab_ctx *ctx, ab_recording *r, const where *w) {
  for (size_t i = 0; i < r->n; i++) {
    if (!isfinite(r->t[i])) return fail_at(ctx, w, i, "t_s is not finite");
    if (i > 0 && !(r->t[i] > r->t[i - 1]))
      return fail_at(ctx, w, i, "t_s not increasing (%g after %g)", r->t[i], r->t[i - 1]);
    if (isinf(r->rotor[i]) || isinf(r->ball[i]))
      return fail_at(ctx, w, i, "angle is infinite (use nan for a missing detection)");
  }
  const double *rs = r->opt[REC_ROTOR_SPEED], *bs = r->opt[REC_BALL_SPEED];
  int started = 0, predicted = 0;
  double t0 = 0, raw0 = 0, u0 = 0, omega = 0; /* last good frame; rad/s */
  double psi0 = 0, psi_rate = 0;              /* rad, rad/s */
  for (size_t i = 0; i < r->n; i++) {
    double ra = r->rotor[i], ba = r->ball[i];
    if (isnan(ra) || isnan(ba)) { /* not detected: no angle at all */
      r->rotor[i] = r->ball[i] = r->psi[i] = NAN;
      continue;
    }
    double praw = wrap_pi(ba - ra), u, psi;
    if (!started) {
      started = 1;
      u = ra;
      psi = praw;
      if (rs && isfinite(rs[i])) {
        omega = rs[i];
        predicted = 1;
        if (bs && isfinite(bs[i])) psi_rate = bs[i] - rs[i];
      }
    } else {
      double dt = r->t[i] - t0;
      double pred = (omega > 0 ? omega : 0) * dt;
      double base = ra - raw0;
      double d = base + TWO_PI * round((pred - base) / TWO_PI);
      if (d < -MAX_BACK_RAD) d += TWO_PI; /* the rotor only turns forward */
      if (predicted && fabs(d - pred) > MAX_ROTOR_MISS_RAD)
        return fail_at(ctx, w, i,
                       "rotor angle jump cannot be unwrapped (%.4f rad after %.4f rad: "
                       "increment %.3f rad in %.4g s, expected %.3f rad at %.4g rad/s)",
                       ra, raw0, d, dt, pred, omega);
      omega = d / dt;
      predicted = 1;
      u = u0 + d;

      double pp = psi0 + psi_rate * dt;
      psi = praw + TWO_PI * round((pp - praw) / TWO_PI);
      if (fabs(psi - pp) > MAX_PSI_MISS_RAD)
        return fail_at(ctx, w, i,
                       "ball angle jump cannot be unwrapped (psi = ball - rotor moves "
                       "%.3f rad in %.4g s, expected %.3f rad)",
                       psi - psi0, dt, pp - psi0);
      psi_rate = (psi - psi0) / dt;
    }
    t0 = r->t[i];
    raw0 = ra;
    u0 = u;
    psi0 = psi;
    r->rotor[i] = u;
    r->psi[i] = psi;
    r->ball[i] = u + psi;
  }
  return AB_OK;
}

/* ---- construction --------------------------------------------------------- */

void ab_recording_destroy(ab_recording *r) {
  if (!r) return;
  free(r->t);
  free(r->rotor);
  free(r->ball);
  free(r->psi);
  for (int c = 0; c < REC_N_OPT; c++) free(r->opt[c]);
  for (size_t i = 0; i < r->n_meta; i++) free(r->meta[i].key), free(r->meta[i].value);
  free(r->meta);
  free(r);
}

static char *dup_n(const char *s, size_t n) {
  char *p = malloc(n + 1);
  if (!p) return NULL;
  memcpy(p, s, n);
  p[n] = '\0';
  return p;
}

/* Append one metadata pair (copied). AB_OK or AB_ERR_NOMEM. */
static int add_meta(ab_recording *r, const char *k, size_t kn, const char *v, size_t vn) {
  rec_meta *m = realloc(r->meta, (r->n_meta + 1) * sizeof *m);
  if (!m) return AB_ERR_NOMEM;
  r->meta = m;
  m[r->n_meta] = (rec_meta){dup_n(k, kn), dup_n(v, vn)};
  if (!m[r->n_meta].key || !m[r->n_meta].value) {
    free(m[r->n_meta].key);
    free(m[r->n_meta].value);
    return AB_ERR_NOMEM;
  }
  r->n_meta++;
  return AB_OK;
}

/* Parse a number field. Returns 0 (number, or NAN for "nan" in any case),
 * 1 (empty: NAN) or -1 (not a finite number; inf is no measurement). */
static int parse_num(const char *s, double *v) {
  while (isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1])) n--;
  *v = NAN;
  if (n == 0) return 1;
  if (n == 3 && tolower((unsigned char)s[0]) == 'n' && tolower((unsigned char)s[1]) == 'a' &&
      tolower((unsigned char)s[2]) == 'n')
    return 0;
  char *end;
  double x = strtod(s, &end);
  if (end == s || (size_t)(end - s) != n || !isfinite(x)) return -1;
  *v = x;
  return 0;
}

/* "fps", when given, must be usable as a frame rate. */
static int fps_ok(const char *key, const char *value) {
  if (strcmp(key, "fps") != 0) return 1;
  double v;
  return parse_num(value, &v) == 0 && v > 0;
}

/* ---- reading a file ------------------------------------------------------- */

/* Column map of the header: 0..2 required, 3.. optional, -1 note_*. */
#define COL_NOTE (-1)
#define COL_OPT0 3

typedef struct loader {
  ab_ctx *ctx;
  const char *path;
  ab_recording *r;
  struct csv_parser csv;
  csv_row rw;
  int col[CSV_MAX_FIELDS];
  size_t ncol, header_line, cap;
  size_t *line; /* file line of each frame */
} loader;

static int nomem(loader *L) { return ab_fail(L->ctx, AB_ERR_NOMEM, "%s: out of memory", L->path); }

/* AB_ERR_RECORDING with "PATH:LN: " in front. */
static int lfail(loader *L, size_t ln, const char *fmt, ...) AB_PRINTF(3, 4);
static int lfail(loader *L, size_t ln, const char *fmt, ...) {
  where w = {L->path, &ln};
  va_list ap;
  va_start(ap, fmt);
  int rc = vfail_at(L->ctx, &w, 0, fmt, ap);
  va_end(ap);
  return rc;
}

static int csv_bad(loader *L, size_t ln) {
  return lfail(L, ln, "malformed CSV (%s)", csv_strerror(csv_error(&L->csv)));
}

static int is_blank(const char *s, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (!isspace((unsigned char)s[i])) return 0;
  return 1;
}

/* "# key: value": kept in order. A comment without "key:" is free text. */
static int read_meta(loader *L, const char *s, size_t n, size_t ln) {
  const char *end = s + n;
  s = memchr(s, '#', n) + 1;
  const char *colon = memchr(s, ':', (size_t)(end - s));
  if (!colon) return AB_OK;
  const char *k = s, *ke = colon, *v = colon + 1, *ve = end;
  while (k < ke && isspace((unsigned char)*k)) k++;
  while (ke > k && isspace((unsigned char)ke[-1])) ke--;
  while (v < ve && isspace((unsigned char)*v)) v++;
  while (ve > v && isspace((unsigned char)ve[-1])) ve--;
  if (k == ke) return AB_OK;
  if (add_meta(L->r, k, (size_t)(ke - k), v, (size_t)(ve - v))) return nomem(L);
  const rec_meta *m = &L->r->meta[L->r->n_meta - 1];
  if (!fps_ok(m->key, m->value))
    return lfail(L, ln, "metadata 'fps': '%.40s' is not a positive number", m->value);
  return AB_OK;
}

static int read_header(loader *L, const char *s, size_t n, size_t ln) {
  int rc = csv_line_split(&L->csv, &L->rw, s, n);
  if (rc == 1) return csv_bad(L, ln);
  if (rc) return nomem(L);
  double v;
  if (L->rw.n > 0 && parse_num(csv_line_field(&L->rw, 0), &v) == 0)
    return lfail(L, ln, "no header (expected 't_s,rotor_angle_rad,ball_angle_rad,...' "
                        "before the data)");
  if (L->rw.n > CSV_MAX_FIELDS) return lfail(L, ln, "more than %d columns", CSV_MAX_FIELDS);
  int seen[COL_OPT0 + REC_N_OPT] = {0};
  for (size_t j = 0; j < L->rw.n; j++) {
    const char *name = csv_line_field(&L->rw, j);
    int c = -2;
    for (int k = 0; k < 3; k++)
      if (strcmp(name, req_name[k]) == 0) c = k;
    for (int k = 0; k < REC_N_OPT; k++)
      if (strcmp(name, rec_opt_name[k]) == 0) c = COL_OPT0 + k;
    if (strncmp(name, "note_", 5) == 0) c = COL_NOTE;
    if (c == -2) return lfail(L, ln, "unknown column '%.60s'", name);
    if (c >= 0 && seen[c]++) return lfail(L, ln, "column '%.60s' appears twice", name);
    L->col[j] = c;
  }
  for (int k = 0; k < 3; k++)
    if (!seen[k])
      return lfail(L, ln, "header lacks the column '%s'", req_name[k]);
  L->ncol = L->rw.n;
  L->header_line = ln;
  for (int k = 0; k < REC_N_OPT; k++)
    if (seen[COL_OPT0 + k] && !(L->r->opt[k] = malloc(sizeof(double)))) return nomem(L);
  return AB_OK;
}

/* Make room for one more frame in every present column. */
static int grow(loader *L) {
  ab_recording *r = L->r;
  if (r->n < L->cap) return AB_OK;
  size_t cap = L->cap ? 2 * L->cap : 1024;
  double **cols[3 + REC_N_OPT] = {&r->t, &r->rotor, &r->ball};
  for (int k = 0; k < REC_N_OPT; k++) cols[3 + k] = r->opt[k] ? &r->opt[k] : NULL;
  for (int k = 0; k < 3 + REC_N_OPT; k++) {
    if (!cols[k]) continue;
    double *p = realloc(*cols[k], cap * sizeof *p);
    if (!p) return nomem(L);
    *cols[k] = p;
  }
  size_t *ln = realloc(L->line, cap * sizeof *ln);
  if (!ln) return nomem(L);
  L->line = ln;
  L->cap = cap;
  return AB_OK;
}

static int read_frame(loader *L, const char *s, size_t n, size_t ln) {
  int rc = csv_line_split(&L->csv, &L->rw, s, n);
  if (rc == 1) return csv_bad(L, ln);
  if (rc) return nomem(L);
  if (L->rw.n != L->ncol)
    return lfail(L, ln, "%s%zu fields, but the header (line %zu) has %zu columns",
                 L->rw.n > CSV_MAX_FIELDS ? "over " : "", L->rw.n - (L->rw.n > CSV_MAX_FIELDS),
                 L->header_line, L->ncol);
  if ((rc = grow(L))) return rc;
  ab_recording *r = L->r;
  size_t i = r->n;
  for (size_t j = 0; j < L->ncol; j++) {
    int c = L->col[j];
    if (c == COL_NOTE) continue;
    double v;
    int pr = parse_num(csv_line_field(&L->rw, j), &v);
    const char *name = c < COL_OPT0 ? req_name[c] : rec_opt_name[c - COL_OPT0];
    if (pr < 0 || (pr == 1 && c == 0))
      return lfail(L, ln, "column '%s': '%.40s' is not a number", name, csv_line_field(&L->rw, j));
    double *dst = c == 0 ? r->t : c == 1 ? r->rotor : c == 2 ? r->ball : r->opt[c - COL_OPT0];
    dst[i] = v;
  }
  L->line[i] = ln;
  r->n++;
  return AB_OK;
}

/* Walk the lines of the whole file text. */
static int parse_text(loader *L, const char *buf, size_t len) {
  const char *nul = memchr(buf, '\0', len);
  if (nul) {
    size_t ln = 1;
    for (const char *q = buf; q < nul; q++) ln += *q == '\n';
    return lfail(L, ln, "NUL byte (not a text file)");
  }
  const char *p = buf, *end = buf + len;
  size_t ln = 0;
  int state = 0; /* 0: first line next, 1: metadata, 2: frames */
  while (p < end) {
    const char *nl = memchr(p, '\n', (size_t)(end - p));
    const char *s = p;
    size_t n = (size_t)((nl ? nl : end) - p);
    p = nl ? nl + 1 : end;
    ln++;
    if (n && s[n - 1] == '\r') n--;
    int rc = AB_OK;
    if (state == 0) {
      if (n >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0) s += 3, n -= 3; /* UTF-8 BOM */
      int hash = n > 0 && s[0] == '#';
      size_t k = hash, vl = sizeof version_line - 1;
      while (k < n && (s[k] == ' ' || s[k] == '\t')) k++;
      if (!(hash && n >= k + vl && memcmp(s + k, version_line, vl) == 0 &&
            is_blank(s + k + vl, n - k - vl)))
        return lfail(L, 1, "not a recording: the first line must be '# %s'", version_line);
      state = 1;
      continue;
    }
    if (is_blank(s, n)) continue;
    size_t k = 0;
    while (k < n && isspace((unsigned char)s[k])) k++;
    int comment = s[k] == '#';
    if (state == 1 && comment) rc = read_meta(L, s, n, ln);
    else if (state == 1) rc = read_header(L, s, n, ln), state = 2;
    else if (comment)
      rc = lfail(L, ln, "comment after the header (metadata goes before it)");
    else rc = read_frame(L, s, n, ln);
    if (rc) return rc;
  }
  if (state == 0)
    return lfail(L, 1, "empty file (expected '# %s')", version_line);
  if (state == 1)
    return lfail(L, ln, "no header: the file ends after the metadata");
  if (L->r->n == 0)
    return lfail(L, L->header_line, "no frames after the header");
  return AB_OK;
}

/* Whole file into B (recordings are a few MB at most); B is the caller's. */
static int slurp(ab_ctx *ctx, const char *path, ab_buf *b) {
  FILE *f = fopen(path, "rb");
  if (!f) return ab_fail_io(ctx, path, errno);
  char chunk[16384];
  size_t got;
  int rc = AB_OK;
  while (!rc && (got = fread(chunk, 1, sizeof chunk, f)) > 0)
    if (ab_buf_append(b, chunk, got)) rc = ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  if (!rc && ferror(f)) rc = ab_fail(ctx, AB_ERR_IO, "%s: read error", path);
  fclose(f);
  return rc;
}

int ab_recording_load(ab_ctx *ctx, const char *path, ab_recording **out) {
  if (!path || !out) return ab_fail(ctx, AB_ERR_ARG, "ab_recording_load: NULL argument");
  *out = NULL;
  loader L = {.ctx = ctx, .path = path};
  csv_init(&L.csv, CSV_STRICT | CSV_STRICT_FINI); /* allocates nothing yet */
  ab_buf text = {0};
  int rc = slurp(ctx, path, &text);
  if (!rc && !(L.r = calloc(1, sizeof *L.r))) rc = nomem(&L);
  if (!rc) {
    numloc loc;
    numloc_enter(&loc);
    rc = parse_text(&L, text.p ? text.p : "", text.len);
    numloc_leave(&loc);
  }
  if (!rc && !(L.r->psi = malloc(L.r->n * sizeof(double)))) rc = nomem(&L);
  if (!rc) {
    where w = {path, L.line};
    rc = unwrap(ctx, L.r, &w);
  }
  csv_free(&L.csv);
  ab_buf_free(&L.rw.text);
  ab_buf_free(&text);
  free(L.line);
  if (rc) {
    ab_recording_destroy(L.r);
    return rc;
  }
  *out = L.r;
  return AB_OK;
}

/* ---- frames in memory ----------------------------------------------------- */

static double *dup_d(const double *a, size_t n) {
  double *p = malloc(n * sizeof *p);
  if (p) memcpy(p, a, n * sizeof *p);
  return p;
}

/* Shared checks of the metadata in an ab_frames: NULL, empty key, and
 * characters that would break the "# key: value" line. 0 or error text. */
static const char *meta_problem(const ab_frames *f, size_t i) {
  const char *k = f->meta_keys[i], *v = f->meta_values[i];
  if (!k || !v) return "NULL key or value";
  if (!*k || strpbrk(k, ":\r\n")) return "key empty or containing ':' or a line break";
  if (strpbrk(v, "\r\n")) return "value containing a line break";
  if (!fps_ok(k, v)) return "'fps' is not a positive number";
  return NULL;
}

int ab_recording_from_frames(ab_ctx *ctx, const ab_frames *f, const char *source,
                             ab_recording **out) {
  if (!f || !out || !f->t || !f->rotor_angle || !f->ball_angle ||
      (f->n_meta && (!f->meta_keys || !f->meta_values)))
    return ab_fail(ctx, AB_ERR_ARG, "ab_recording_from_frames: NULL argument");
  *out = NULL;
  if (!source) source = "frames";
  if (f->n == 0) return ab_fail(ctx, AB_ERR_RECORDING, "%s: no frames", source);
  ab_recording *r = calloc(1, sizeof *r);
  if (!r) return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", source);
  size_t n = f->n;
  r->n = n;
  const double *opt[REC_N_OPT] = {f->rotor_speed, f->ball_speed, f->x, f->y};
  int bad = !(r->t = dup_d(f->t, n)) || !(r->rotor = dup_d(f->rotor_angle, n)) ||
            !(r->ball = dup_d(f->ball_angle, n)) || !(r->psi = malloc(n * sizeof(double)));
  for (int c = 0; c < REC_N_OPT && !bad; c++) bad = opt[c] && !(r->opt[c] = dup_d(opt[c], n));
  int rc = bad ? ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", source) : AB_OK;
  for (size_t i = 0; i < f->n_meta && !rc; i++) {
    const char *why = meta_problem(f, i);
    if (why) rc = ab_fail(ctx, AB_ERR_RECORDING, "%s: metadata %zu: %s", source, i, why);
    else if (add_meta(r, f->meta_keys[i], strlen(f->meta_keys[i]), f->meta_values[i],
                      strlen(f->meta_values[i])))
      rc = ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", source);
  }
  if (!rc) {
    where w = {source, NULL};
    rc = unwrap(ctx, r, &w);
  }
  if (rc) {
    ab_recording_destroy(r);
    return rc;
  }
  *out = r;
  return AB_OK;
}

/* ---- getters -------------------------------------------------------------- */

size_t ab_recording_n_frames(const ab_recording *r) { return r ? r->n : 0; }
const double *ab_recording_time(const ab_recording *r) { return r ? r->t : NULL; }
const double *ab_recording_rotor_angle(const ab_recording *r) { return r ? r->rotor : NULL; }
const double *ab_recording_ball_angle(const ab_recording *r) { return r ? r->ball : NULL; }
const double *ab_recording_psi(const ab_recording *r) { return r ? r->psi : NULL; }

/* Optional columns by name; the always-present series answer too. */
const double *ab_recording_column(const ab_recording *r, const char *name) {
  if (!r || !name) return NULL;
  for (int c = 0; c < REC_N_OPT; c++)
    if (strcmp(name, rec_opt_name[c]) == 0) return r->opt[c];
  if (strcmp(name, "t_s") == 0) return r->t;
  if (strcmp(name, "rotor_angle_rad") == 0) return r->rotor;
  if (strcmp(name, "ball_angle_rad") == 0) return r->ball;
  if (strcmp(name, "psi_rad") == 0) return r->psi;
  return NULL;
}

/* First value of KEY (metadata keys may repeat; all are kept in order). */
const char *ab_recording_meta(const ab_recording *r, const char *key) {
  if (!r || !key) return NULL;
  for (size_t i = 0; i < r->n_meta; i++)
    if (strcmp(r->meta[i].key, key) == 0) return r->meta[i].value;
  return NULL;
}

size_t ab_recording_n_meta(const ab_recording *r) { return r ? r->n_meta : 0; }
const char *ab_recording_meta_key(const ab_recording *r, size_t i) {
  return r && i < r->n_meta ? r->meta[i].key : NULL;
}
const char *ab_recording_meta_value(const ab_recording *r, size_t i) {
  return r && i < r->n_meta ? r->meta[i].value : NULL;
}

/* ---- writing -------------------------------------------------------------- */

/* One value; nan for a missing one. 0, or -1 for inf (unreadable later). */
static int put_num(ab_buf *b, const char *fmt, double v, int *nomem_flag) {
  if (isinf(v)) return -1;
  int rc = isnan(v) ? ab_buf_append(b, ",nan", 4) : ab_buf_printf(b, fmt, v);
  if (rc) *nomem_flag = 1;
  return 0;
}

static int write_text(ab_ctx *ctx, const char *path, const ab_frames *f, ab_buf *b) {
  int oom = 0;
  const double *opt[REC_N_OPT] = {f->rotor_speed, f->ball_speed, f->x, f->y};
  oom |= ab_buf_printf(b, "# %s\n", version_line) != 0;
  for (size_t i = 0; i < f->n_meta; i++) {
    const char *why = meta_problem(f, i);
    if (why) return ab_fail(ctx, AB_ERR_ARG, "%s: metadata %zu: %s", path, i, why);
    oom |= ab_buf_printf(b, "# %s: %s\n", f->meta_keys[i], f->meta_values[i]) != 0;
  }
  oom |= ab_buf_printf(b, "%s,%s,%s", req_name[0], req_name[1], req_name[2]) != 0;
  for (int c = 0; c < REC_N_OPT; c++)
    if (opt[c]) oom |= ab_buf_printf(b, ",%s", rec_opt_name[c]) != 0;
  oom |= ab_buf_append(b, "\n", 1) != 0;
  double last = -INFINITY;
  for (size_t i = 0; i < f->n && !oom; i++) {
    /* Times must still increase after rounding to the written digits. */
    char ts[64];
    if (!isfinite(f->t[i]))
      return ab_fail(ctx, AB_ERR_ARG, "%s: frame %zu: t_s is not finite", path, i);
    snprintf(ts, sizeof ts, "%.6f", f->t[i]);
    double tw = strtod(ts, NULL);
    if (!(tw > last))
      return ab_fail(ctx, AB_ERR_ARG, "%s: frame %zu: t_s not increasing at 1 us resolution (%s)",
                     path, i, ts);
    last = tw;
    oom |= ab_buf_append(b, ts, strlen(ts)) != 0;
    int bad = put_num(b, ",%.6f", f->rotor_angle[i], &oom); /* sequenced: column order */
    bad |= put_num(b, ",%.6f", f->ball_angle[i], &oom);
    for (int c = 0; c < REC_N_OPT; c++)
      if (opt[c]) bad |= put_num(b, ",%.6g", opt[c][i], &oom);
    if (bad) return ab_fail(ctx, AB_ERR_ARG, "%s: frame %zu: infinite value", path, i);
    oom |= ab_buf_append(b, "\n", 1) != 0;
  }
  if (oom) return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  return AB_OK;
}

int ab_recording_write(ab_ctx *ctx, const char *path, const ab_frames *f) {
  if (!path || !f || (f->n && (!f->t || !f->rotor_angle || !f->ball_angle)) ||
      (f->n_meta && (!f->meta_keys || !f->meta_values)))
    return ab_fail(ctx, AB_ERR_ARG, "ab_recording_write: NULL argument");
  if (f->n == 0) return ab_fail(ctx, AB_ERR_ARG, "%s: no frames to write", path);
  ab_buf b = {0};
  numloc loc;
  numloc_enter(&loc);
  int rc = write_text(ctx, path, f, &b);
  numloc_leave(&loc);
  if (!rc) rc = ab_file_write_atomic(ctx, path, b.p, b.len);
  ab_buf_free(&b);
  return rc;
}
