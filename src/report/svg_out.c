/* svg_out.c -- number and text output, text widths (svg_impl.h). */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "svg_impl.h"

/* Pixel value with at most one decimal, written without printf's locale. */
static void put_px(sbuf *b, double v) {
  char o[32];
  if (!(v > -1e6)) v = -1e6; /* far off-canvas; the clip path hides it */
  if (!(v < 1e6)) v = 1e6;
  long long t = llround(v * 10);
  const char *sign = t < 0 ? "-" : "";
  if (t < 0) t = -t;
  int k = snprintf(o, sizeof o, "%s%lld", sign, t / 10);
  if (t % 10) k += snprintf(o + k, sizeof o - (size_t)k, ".%lld", t % 10);
  rp_text_put(b, o, (size_t)k);
}

/* Mini printf: %d int, %f pixel double, %s raw text, %e escaped text. */
void svg_out(sbuf *b, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  while (*fmt) {
    const char *q = strchr(fmt, '%');
    if (!q) q = fmt + strlen(fmt);
    rp_text_put(b, fmt, (size_t)(q - fmt));
    if (!*q || !q[1]) break;
    char o[24];
    switch (q[1]) {
      case 'd':
        rp_text_put(b, o, (size_t)snprintf(o, sizeof o, "%d", va_arg(ap, int)));
        break;
      case 'f':
        put_px(b, va_arg(ap, double));
        break;
      case 's': {
        const char *s = va_arg(ap, const char *);
        if (s) rp_text_put(b, s, strlen(s));
        break;
      }
      case 'e':
        rp_text_put_escaped(b, va_arg(ap, const char *));
        break;
      default:
        rp_text_put(b, q + 1, 1);
        break;
    }
    fmt = q + 2;
  }
  va_end(ap);
}

/* Estimated advance width of text at font size fs, from Arial/Helvetica
 * character classes (em units); text after '^' is a superscript. */
double svg_tw(const char *s, double fs) {
  double n = 0, k = 1;
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    double w = 0.52;
    if (c == '^')
      k = 0.75, w = 0;
    else if ((c & 0xC0) == 0x80)
      w = 0; /* UTF-8 continuation byte */
    else if (c >= 0x80)
      w = 0.62;
    else if (strchr("il.,:;'|! ", c))
      w = 0.27;
    else if (strchr("fjtrI()[]/-\"", c))
      w = 0.34;
    else if (strchr("mwMW", c))
      w = 0.84;
    else if (c >= 'A' && c <= 'Z')
      w = 0.68;
    else if (c >= '0' && c <= '9')
      w = 0.56;
    n += k * w;
  }
  return n * fs;
}
