/* recording_write.c -- frames to a recording file, atomically
 * (docs/recording-format.md): t_s, rotor_angle_rad, then every ball's
 * angle, then the optional columns (rotor speed, every ball's speed, x, y).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/ctx.h"
#include "recording_impl.h"

static const char version_line[] = "abb-recording v1";

/* The columns of frames f in file order, with their format. */
typedef struct out_col {
  const char *name;
  const double *v;
  const char *fmt;
} out_col;

static int out_columns(const ab_frames *f, out_col *c, char names[][32]) {
  int nb = f->n_balls ? f->n_balls : 1, k = 0;
  c[k++] = (out_col){"rotor_angle_rad", f->rotor_angle, ",%.6f"};
  for (int b = 0; b < nb; b++)
    c[k] = (out_col){rec_ball_column(b, 0, names[k], 32), b ? f->more_ball_angle[b] : f->ball_angle,
                     ",%.6f"}, k++;
  if (f->rotor_speed) c[k++] = (out_col){"rotor_speed_rad_s", f->rotor_speed, ",%.6g"};
  for (int b = 0; b < nb; b++) {
    const double *s = b ? f->more_ball_speed[b] : f->ball_speed;
    if (s) c[k] = (out_col){rec_ball_column(b, 1, names[k], 32), s, ",%.6g"}, k++;
  }
  if (f->x) c[k++] = (out_col){"x_m", f->x, ",%.6g"};
  if (f->y) c[k++] = (out_col){"y_m", f->y, ",%.6g"};
  return k;
}

/* One value; nan for a missing one. 0, or -1 for inf (unreadable later). */
static int put_num(ab_buf *b, const char *fmt, double v, int *oom) {
  if (isinf(v)) return -1;
  int rc = isnan(v) ? ab_buf_append(b, ",nan", 4) : ab_buf_printf(b, fmt, v);
  if (rc) *oom = 1;
  return 0;
}

static int write_text(ab_ctx *ctx, const char *path, const ab_frames *f, ab_buf *b) {
  int oom = 0;
  out_col col[2 * AB_MAX_BALLS + 4];
  char names[2 * AB_MAX_BALLS + 4][32];
  int nc = out_columns(f, col, names);
  oom |= ab_buf_printf(b, "# %s\n", version_line) != 0;
  for (size_t i = 0; i < f->n_meta; i++)
    oom |= ab_buf_printf(b, "# %s: %s\n", f->meta_keys[i], f->meta_values[i]) != 0;
  oom |= ab_buf_append(b, "t_s", 3) != 0;
  for (int c = 0; c < nc; c++) oom |= ab_buf_printf(b, ",%s", col[c].name) != 0;
  oom |= ab_buf_append(b, "\n", 1) != 0;
  double last = -INFINITY;
  for (size_t i = 0; i < f->n && !oom; i++) {
    /* Times must still increase after rounding to the written digits. */
    char ts[64];
    if (!isfinite(f->t[i]))
      return ab_fail(ctx, AB_ERR_ARG, "%s: frame %zu: t_s is not finite", path, i);
    snprintf(ts, sizeof ts, "%.6f", f->t[i]);
    double tw = strtod(ts, NULL);
    if (!(tw > last))
      return ab_fail(ctx, AB_ERR_ARG, "%s: frame %zu: t_s not increasing at 1 us resolution (%s)",
                     path, i, ts);
    last = tw;
    oom |= ab_buf_append(b, ts, strlen(ts)) != 0;
    int bad = 0;
    for (int c = 0; c < nc; c++) bad |= put_num(b, col[c].fmt, col[c].v[i], &oom);
    if (bad) return ab_fail(ctx, AB_ERR_ARG, "%s: frame %zu: infinite value", path, i);
    oom |= ab_buf_append(b, "\n", 1) != 0;
  }
  if (oom) return ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory for the text of %zu frames", path, f->n);
  return AB_OK;
}

int rec_text(ab_ctx *ctx, const char *path, const ab_frames *f, ab_buf *b) {
  if (!path) return ab_fail(ctx, AB_ERR_ARG, "ab_recording_write: NULL argument");
  int rc = rec_frames_check(ctx, f, path, "ab_recording_write", AB_ERR_ARG);
  if (rc) return rc == AB_ERR_RECORDING ? ab_fail(ctx, AB_ERR_ARG, "%s: no frames to write", path) : rc;
  rec_numloc loc;
  rec_numloc_enter(&loc);
  rc = write_text(ctx, path, f, b);
  rec_numloc_leave(&loc);
  return rc;
}

int ab_recording_write(ab_ctx *ctx, const char *path, const ab_frames *f) {
  ab_buf b = {0};
  int rc = rec_text(ctx, path, f, &b);
  if (!rc) rc = ab_file_write_atomic(ctx, path, b.p, b.len);
  ab_buf_free(&b);
  return rc;
}
