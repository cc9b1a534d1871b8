/* csv_line.h -- the text layer under every line-oriented reader (recordings,
 * fluid catalogues, drag tables): a whole file read once, cut into lines
 * whatever the line ends (LF, CRLF, CR alone) after an optional UTF-8 BOM,
 * each line split into fields with libcsv on its own, so every message can
 * name the exact file line (a quoted field therefore cannot span lines; no
 * format here needs that), and one strict number syntax for all of them.
 */
#ifndef AB_IO_CSV_LINE_H
#define AB_IO_CSV_LINE_H

#include <csv.h>
#include <stddef.h>

#include "core/atomic_file.h"

/* Lines of more than CSV_MAX_FIELDS fields are refused (n is then
 * CSV_MAX_FIELDS + 1), so the offsets need no heap. */
#define CSV_MAX_FIELDS 64

typedef struct csv_row {
  ab_buf text;
  size_t off[CSV_MAX_FIELDS + 1], n;
  int nomem;
} csv_row;

/* Split s (len bytes, no line end) into rw with parser p (CSV_STRICT |
 * CSV_STRICT_FINI). 0, 1 (malformed CSV) or AB_ERR_NOMEM. */
int csv_line_split(struct csv_parser *p, csv_row *rw, const char *s, size_t len);
/* Field j of the last split line (NUL-terminated). */
static inline const char *csv_line_field(const csv_row *rw, size_t j) { return rw->text.p + rw->off[j]; }

/* ---- whole files ----------------------------------------------------------- */

/* Read all of PATH into b (the caller's, freed with ab_buf_free), refusing a
 * file with a NUL byte ("PATH:LINE: NUL byte (not a text file)") and, when
 * utf8 is set, one that is not UTF-8 ("PATH:LINE: byte 0xE9 is not UTF-8").
 * AB_OK, AB_ERR_IO, AB_ERR_NOMEM or bad_code (the caller's code for a
 * malformed file). */
int csv_text_load(ab_ctx *ctx, const char *path, int utf8, int bad_code, ab_buf *b);

/* Offset of the first byte of s[0..n) that does not belong to valid UTF-8
 * (overlong forms and surrogates are invalid), or n when all is valid. */
size_t csv_utf8_valid_prefix(const char *s, size_t n);

/* Lines of a text: after an optional UTF-8 BOM, each ending at LF, CRLF or a
 * lone CR (old Mac tools), the last one possibly without an end. */
typedef struct csv_lines {
  const char *p, *end;
  size_t line; /* 1-based number of the line last returned */
} csv_lines;

void csv_lines_init(csv_lines *L, const char *text, size_t len);
/* Next line without its end: 1 and (*s, *n), or 0 at the end of the text. */
int csv_lines_next(csv_lines *L, const char **s, size_t *n);

/* 1 when s[0..n) is only blanks. */
int csv_is_blank(const char *s, size_t n);

/* ---- fields ---------------------------------------------------------------- */

/* The delimiter of a header line: ',' unless the line has no comma and has
 * ';' or a tab (European spreadsheets and some camera tools write those). */
char csv_detect_delim(const char *s, size_t n);

/* Number syntax shared by the readers: optional blanks, then a decimal
 * number as strtod reads it in the C locale, then optional blanks. Refused:
 * hexadecimal ("0x1p3": a typo more often than a choice), infinities, and
 * "nan" unless CSV_NUM_NAN is given (then any case of "nan" is NAN). A value
 * too small for a double (1e-400) is read as the nearest one (ERANGE from
 * underflow is not a parse error); one too large is refused.
 * Returns 0 (number), 1 (empty field: *v = NAN) or -1 (not a number). */
enum { CSV_NUM_NAN = 1 };
int csv_number(const char *s, int flags, double *v);

#endif
