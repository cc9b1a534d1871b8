/* recording_impl.c -- what every recording file shares: column names,
 * messages that name file and line, the C locale for numbers, memory.
 * Kept apart from recording.c so that recording.c, recording_read.c and
 * recording_unwrap.c all use it and none of them uses another back. */
#define _POSIX_C_SOURCE 200809L /* newlocale/uselocale */

#include "recording_impl.h"

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/ctx.h"

const char *const rec_opt_name[REC_N_OPT] = {"rotor_speed_rad_s", "x_m", "y_m"};

const char *rec_ball_column(int b, int speed, char *buf, size_t n) {
  const char *what = speed ? "speed_rad_s" : "angle_rad";
  if (b == 0) snprintf(buf, n, "ball_%s", what);
  else snprintf(buf, n, "ball%d_%s", b, what);
  return buf;
}

/* ---- messages, locale, memory ---------------------------------------------- */

int rec_vfail_at(ab_ctx *ctx, const rec_where *w, size_t i, const char *fmt, va_list ap) {
  char msg[AB_ERRMSG_LEN];
  vsnprintf(msg, sizeof msg, fmt, ap);
  if (w->line) return ab_fail(ctx, AB_ERR_RECORDING, "%s:%zu: %s", w->name, w->line[i], msg);
  return ab_fail(ctx, AB_ERR_RECORDING, "%s:frame %zu: %s", w->name, i, msg);
}

int rec_fail_at(ab_ctx *ctx, const rec_where *w, size_t i, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int rc = rec_vfail_at(ctx, w, i, fmt, ap);
  va_end(ap);
  return rc;
}

void rec_numloc_enter(rec_numloc *L) {
  locale_t c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  L->c = c;
  L->old = c ? uselocale(c) : (locale_t)0;
}

void rec_numloc_leave(rec_numloc *L) {
  if (!L->c) return;
  uselocale((locale_t)L->old);
  freelocale((locale_t)L->c);
}

double *rec_alloc(size_t n) {
  if (n == 0 || n > (size_t)-1 / sizeof(double)) return NULL;
  return malloc(n * sizeof(double));
}

