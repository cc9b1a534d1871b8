/* recording.h -- private layout of ab_recording (MODEL.md §7).
 *
 * Invariants: t is strictly increasing and finite; rotor, ball and psi are
 * the unwrapped angles (rad) and are NAN together, exactly in the frames
 * where the source had either angle missing; ball = rotor + psi elsewhere.
 * opt[c] is NULL when the source had no such column. Everything is owned by
 * the recording and freed by ab_recording_destroy.
 */
#ifndef AB_IO_RECORDING_H
#define AB_IO_RECORDING_H

#include <stddef.h>

#include "autobal.h"

/* Optional columns, in the order they are written. */
enum rec_opt { REC_ROTOR_SPEED, REC_BALL_SPEED, REC_X, REC_Y, REC_N_OPT };

typedef struct rec_meta {
  char *key, *value; /* trimmed, NUL-terminated */
} rec_meta;

struct ab_recording {
  size_t n;             /* frames */
  double *t;            /* s */
  double *rotor;        /* unwrapped rotor angle, rad */
  double *ball;         /* unwrapped ball angle, rad */
  double *psi;          /* ball - rotor, unwrapped, rad */
  double *opt[REC_N_OPT]; /* rad/s, rad/s, m, m, or NULL */
  size_t n_meta;        /* "# key: value" lines, in file order */
  rec_meta *meta;
};

/* Column names of enum rec_opt ("rotor_speed_rad_s", ...). */
extern const char *const rec_opt_name[REC_N_OPT];

#endif
