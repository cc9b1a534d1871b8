/* angles_out.c -- one place where video angles become a recording file. */
#include "angles_out.h"

#include <stdarg.h>
#include <stdio.h>

void vid_meta_add(vid_meta *m, const char *key, const char *fmt, ...) {
  if (m->n >= VID_MAX_META) return;
  snprintf(m->key[m->n], sizeof m->key[m->n], "%s", key);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(m->value[m->n], sizeof m->value[m->n], fmt, ap);
  va_end(ap);
  /* a value is one line of the file */
  for (char *p = m->value[m->n]; *p; p++)
    if (*p == '\n' || *p == '\r') *p = ' ';
  m->n++;
}

int vid_write_angles(ab_ctx *ctx, const char *path, size_t n, const double *t, const double *rotor,
                     int n_balls, double *const *ball, const vid_meta *meta) {
  const char *keys[VID_MAX_META + 1], *values[VID_MAX_META + 1];
  size_t nm = 0;
  for (size_t i = 0; i < meta->n; i++, nm++) keys[nm] = meta->key[i], values[nm] = meta->value[i];
  ab_frames f = {.n = n, .t = t, .rotor_angle = rotor, .ball_angle = ball[0],
                 .meta_keys = keys, .meta_values = values};
  f.n_balls = n_balls;
  for (int k = 1; k < n_balls && k < AB_MAX_BALLS; k++) f.more_ball_angle[k] = ball[k];
  f.n_meta = nm;
  return ab_recording_write(ctx, path, &f);
}
