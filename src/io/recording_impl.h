/* recording_impl.h -- private layout of ab_recording (docs/recording-format.md),
 * shared by recording.c (construction, metadata, getters), recording_read.c
 * (files), recording_unwrap.c (checks and unwrapping), recording_write.c.
 *
 * Invariants: t is strictly increasing and finite, with no gap far beyond
 * the frame interval; rotor is the unwrapped rotor angle, NAN exactly where
 * the rotor was not detected; for each ball b < n_balls, ball[b] and psi[b]
 * are its unwrapped angle and ball - rotor, NAN together exactly where the
 * ball or the rotor is missing, ball[b] = rotor + psi[b] elsewhere.
 * ball_speed[b] and opt[c] are NULL when the source had no such column.
 * Everything is owned by the recording and freed by ab_recording_destroy.
 */
#ifndef AB_IO_RECORDING_IMPL_H
#define AB_IO_RECORDING_IMPL_H

#include <stdarg.h>
#include <stddef.h>

#include "autobal.h"

/* Optional columns other than the ball speeds, in the order they are written. */
enum rec_opt { REC_ROTOR_SPEED, REC_X, REC_Y, REC_N_OPT };

typedef struct rec_meta {
  char *key, *value; /* trimmed, NUL-terminated */
  size_t line;       /* file line, 0 when not from a file */
} rec_meta;

struct ab_recording {
  size_t n;                          /* frames */
  double *t;                         /* s */
  double *rotor;                     /* unwrapped rotor angle, rad */
  int n_balls;                       /* >= 1 */
  double *ball[AB_MAX_BALLS];        /* unwrapped ball angles, rad */
  double *psi[AB_MAX_BALLS];         /* ball - rotor, unwrapped, rad */
  double *ball_speed[AB_MAX_BALLS];  /* rad/s or NULL */
  double *opt[REC_N_OPT];            /* rad/s, m, m, or NULL */
  size_t n_meta, meta_cap;           /* "# key: value" lines, in file order */
  rec_meta *meta;
  char *source;                      /* file name or the caller's source, for messages */
};

/* Column names of enum rec_opt ("rotor_speed_rad_s", "x_m", "y_m"). */
extern const char *const rec_opt_name[REC_N_OPT];

/* Name of ball b's angle or speed column into buf ("ball_angle_rad",
 * "ball2_speed_rad_s"); returns buf. */
const char *rec_ball_column(int b, int speed, char *buf, size_t n);

/* Where frame i came from, for messages: "NAME:LINE" when lines are known,
 * else "NAME:frame i" (0-based index into the caller's arrays). */
typedef struct rec_where {
  const char *name;
  const size_t *line;
} rec_where;

int rec_vfail_at(ab_ctx *ctx, const rec_where *w, size_t i, const char *fmt, va_list ap);
int rec_fail_at(ab_ctx *ctx, const rec_where *w, size_t i, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Append one metadata pair (copied, geometric growth). AB_OK or AB_ERR_NOMEM. */
int rec_add_meta(ab_recording *r, const char *k, size_t kn, const char *v, size_t vn, size_t line);
/* What is wrong with metadata value v of key k (a number key out of its
 * range, see the table in recording.c), or NULL; why has room for 200 bytes. */
const char *rec_meta_value_problem(const char *k, const char *v, char *why, size_t n);

/* Check the times and angles of r (frames filled, angles raw) and unwrap
 * them in place, filling psi. Messages start with w. */
int rec_unwrap(ab_ctx *ctx, ab_recording *r, const rec_where *w);

/* Arguments of frames f for function fn: NULL pointers, n_balls, metadata
 * (meta_code when bad), no frames (AB_ERR_RECORDING). Messages name source. */
int rec_frames_check(ab_ctx *ctx, const ab_frames *f, const char *source, const char *fn,
                     int meta_code);

/* The file text of frames f (for a write that pairs it with another
 * file); path names the target in messages. */
struct ab_buf;
int rec_text(ab_ctx *ctx, const char *path, const ab_frames *f, struct ab_buf *b);

/* Allocate n doubles; NULL when n is 0 or out of memory. */
double *rec_alloc(size_t n);

/* Numbers are read and written in the C locale whatever the caller's
 * setlocale() says, so a file means the same everywhere (thread-local). */
typedef struct rec_numloc {
  void *c, *old;
} rec_numloc;
void rec_numloc_enter(rec_numloc *L);
void rec_numloc_leave(rec_numloc *L);

#endif
