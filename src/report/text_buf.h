/* text_buf.h -- the growable text the SVG and HTML writers build into.
 *
 * Out-of-memory is sticky: once an append fails nothing more is appended
 * and oom stays set, so a writer appends freely and checks once at the end.
 */
#ifndef AB_REPORT_TEXT_BUF_H
#define AB_REPORT_TEXT_BUF_H

#include <stddef.h>

typedef struct rp_text {
  char *s;    /* NUL-terminated when not NULL */
  size_t len, cap;
  int oom;    /* sticky: once set, nothing more is appended */
} rp_text;

void rp_text_put(rp_text *b, const char *s, size_t n);
void rp_text_puts(rp_text *b, const char *s); /* NULL appends nothing */
/* XML/HTML-escaped text; control characters other than tab and newline are
 * dropped (XML bans them, HTML parsers treat them as errors). */
void rp_text_put_escaped(rp_text *b, const char *s);

#endif
