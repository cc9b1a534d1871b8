/* csv_line.c -- files as lines, lines as fields (libcsv), fields as numbers
 * (see csv_line.h). */
#include "csv_line.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"

static void on_field(void *s, size_t len, void *data) {
  csv_row *rw = data;
  if (rw->nomem || rw->n > CSV_MAX_FIELDS) return;
  rw->off[rw->n++] = rw->text.len;
  if (ab_buf_append(&rw->text, s ? s : "", s ? len : 0) || ab_buf_append(&rw->text, "", 1))
    rw->nomem = 1;
}

int csv_line_split(struct csv_parser *p, csv_row *rw, const char *s, size_t len) {
  rw->n = 0;
  rw->text.len = 0;
  if (csv_parse(p, s, len, on_field, NULL, rw) != len) return 1;
  if (csv_fini(p, on_field, NULL, rw) != 0) return 1;
  return rw->nomem ? AB_ERR_NOMEM : 0;
}

/* ---- whole files ----------------------------------------------------------- */

/* Line (1-based) of byte offset `at`, counting LF, CRLF and lone CR ends. */
static size_t line_of(const char *s, size_t at) {
  size_t ln = 1;
  for (size_t i = 0; i < at; i++)
    if (s[i] == '\n' || (s[i] == '\r' && (i + 1 >= at || s[i + 1] != '\n'))) ln++;
  return ln;
}

size_t csv_utf8_valid_prefix(const char *text, size_t n) {
  const unsigned char *s = (const unsigned char *)text;
  size_t i = 0;
  while (i < n) {
    unsigned c = s[i];
    if (c < 0x80) {
      i++;
      continue;
    }
    size_t len = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    if (!len || i + len > n) return i;
    unsigned lo = 0x80, hi = 0xBF; /* range of the second byte (RFC 3629 table) */
    if (c == 0xE0) lo = 0xA0;
    else if (c == 0xED) hi = 0x9F; /* no surrogates */
    else if (c == 0xF0) lo = 0x90;
    else if (c == 0xF4) hi = 0x8F;
    if (s[i + 1] < lo || s[i + 1] > hi) return i;
    for (size_t k = 2; k < len; k++)
      if ((s[i + k] & 0xC0) != 0x80) return i;
    i += len;
  }
  return n;
}

int csv_text_load(ab_ctx *ctx, const char *path, int utf8, int bad_code, ab_buf *b) {
  FILE *f = fopen(path, "rb");
  if (!f) return ab_fail_io(ctx, path, errno);
  char chunk[16384];
  size_t got;
  int rc = AB_OK;
  while (!rc && (got = fread(chunk, 1, sizeof chunk, f)) > 0)
    if (ab_buf_append(b, chunk, got))
      rc = ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory reading %zu bytes", path, b->len + got);
  if (!rc && ferror(f)) rc = ab_fail_io(ctx, path, errno ? errno : EIO);
  fclose(f);
  if (rc) return rc;
  const char *text = b->p ? b->p : "";
  const char *nul = memchr(text, '\0', b->len);
  if (nul)
    return ab_fail(ctx, bad_code, "%s:%zu: NUL byte (not a text file)", path,
                   line_of(text, (size_t)(nul - text)));
  size_t ok = utf8 ? csv_utf8_valid_prefix(text, b->len) : b->len;
  if (ok < b->len)
    return ab_fail(ctx, bad_code, "%s:%zu: byte 0x%02X is not UTF-8 (save the file as UTF-8)",
                   path, line_of(text, ok), (unsigned char)text[ok]);
  return AB_OK;
}

void csv_lines_init(csv_lines *L, const char *text, size_t len) {
  L->p = text ? text : "";
  L->end = L->p + (text ? len : 0);
  L->line = 0;
  if (L->end - L->p >= 3 && memcmp(L->p, "\xEF\xBB\xBF", 3) == 0) L->p += 3;
}

int csv_lines_next(csv_lines *L, const char **s, size_t *n) {
  if (L->p >= L->end) return 0;
  const char *q = L->p;
  while (q < L->end && *q != '\n' && *q != '\r') q++;
  *s = L->p;
  *n = (size_t)(q - L->p);
  if (q < L->end && *q == '\r') {
    q++;
    if (q < L->end && *q == '\n') q++; /* CRLF */
  } else if (q < L->end) {
    q++; /* LF */
  }
  L->p = q;
  L->line++;
  return 1;
}

int csv_is_blank(const char *s, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (!isspace((unsigned char)s[i])) return 0;
  return 1;
}

/* ---- fields ---------------------------------------------------------------- */

char csv_detect_delim(const char *s, size_t n) {
  if (memchr(s, ',', n)) return ',';
  if (memchr(s, ';', n)) return ';';
  if (memchr(s, '\t', n)) return '\t';
  return ',';
}

int csv_number(const char *s, int flags, double *v) {
  while (isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1])) n--;
  *v = NAN;
  if (n == 0) return 1;
  if ((flags & CSV_NUM_NAN) && n == 3 && tolower((unsigned char)s[0]) == 'n' &&
      tolower((unsigned char)s[1]) == 'a' && tolower((unsigned char)s[2]) == 'n')
    return 0;
  /* Only decimal digits, signs, '.', and an exponent: no hex, inf or nan words. */
  for (size_t i = 0; i < n; i++)
    if (!strchr("0123456789+-.eE", s[i])) return -1;
  char *end;
  errno = 0;
  double x = strtod(s, &end);
  if (end == s || (size_t)(end - s) != n || !isfinite(x)) return -1;
  if (errno == ERANGE && fabs(x) > 1) return -1; /* overflow; underflow reads as ~0 */
  *v = x;
  return 0;
}
