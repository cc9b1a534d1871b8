/* progress.c -- the progress formatter (see progress.h). */
#include "core/progress.h"

#include <stdarg.h>
#include <stdio.h>

void ab_progressf(ab_progress_fn fn, void *user, const char *fmt, ...) {
  if (!fn) return;
  char text[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  fn(user, text);
}
