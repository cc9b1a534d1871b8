/* text_buf.c -- growable text with sticky out-of-memory (see text_buf.h). */
#include "text_buf.h"

#include <stdlib.h>
#include <string.h>

void rp_text_put(rp_text *b, const char *s, size_t n) {
  if (b->oom) return;
  if (b->len + n + 1 > b->cap) {
    size_t cap = b->cap ? b->cap : 8192;
    while (cap < b->len + n + 1) cap *= 2;
    char *t = realloc(b->s, cap);
    if (!t) {
      b->oom = 1;
      return;
    }
    b->s = t;
    b->cap = cap;
  }
  memcpy(b->s + b->len, s, n);
  b->len += n;
  b->s[b->len] = '\0';
}

void rp_text_puts(rp_text *b, const char *s) {
  if (s) rp_text_put(b, s, strlen(s));
}

void rp_text_put_escaped(rp_text *b, const char *s) {
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '&') rp_text_put(b, "&amp;", 5);
    else if (c == '<') rp_text_put(b, "&lt;", 4);
    else if (c == '>') rp_text_put(b, "&gt;", 4);
    else if (c == '"') rp_text_put(b, "&quot;", 6);
    else if (c == '\'') rp_text_put(b, "&#39;", 5);
    else if (c >= 0x20 || c == '\t' || c == '\n') rp_text_put(b, s, 1);
  }
}
