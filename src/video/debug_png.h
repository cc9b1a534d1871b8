/* debug_png.h -- one tracked frame drawn for a person to check: the frame,
 * the fitted rim, the race and marker circles, and what was found where. */
#ifndef AB_VIDEO_DEBUG_PNG_H
#define AB_VIDEO_DEBUG_PNG_H

#include "autobal.h"
#include "video/circle.h"

typedef struct vid_debug_info {
  const char *source;             /* video file, for the caption */
  long frame;
  double t_s;
  vid_circle rim;                 /* this frame's rim (centre of the circles) */
  double race_r_px, marker_r_px, ball_d_px;
  double rotor_rad;               /* NAN: not found */
  int n_balls;
  const double *ball_rad;         /* n_balls angles, NAN: not found */
} vid_debug_info;

/* Write DIR/frame-NNNNNN.png atomically. */
int vid_debug_png(ab_ctx *ctx, const char *dir, const vid_image *im, const vid_debug_info *d);

/* Release cairo's and fontconfig's process-wide caches (the captions' fonts),
 * so a leak checker sees none. Process-wide: only a program calls it, once,
 * when no other thread draws. */
void vid_debug_release_fonts(void);

#endif
