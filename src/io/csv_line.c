/* csv_line.c -- libcsv, one line at a time (see csv_line.h). */
#include "csv_line.h"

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
