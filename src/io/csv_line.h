/* csv_line.h -- one CSV line split into fields with libcsv, for readers
 * that report errors by line (recordings, fluid catalogues): each line is
 * parsed on its own, its fields kept as NUL-separated text in one buffer. */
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

#endif
