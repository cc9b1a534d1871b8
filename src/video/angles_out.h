/* angles_out.h -- tracked or true angles written as a recording (docs/recording-format.md)
 * through ab_recording_write, with "# key: value" metadata. */
#ifndef AB_VIDEO_ANGLES_OUT_H
#define AB_VIDEO_ANGLES_OUT_H

#include <stddef.h>

#include "autobal.h"

#define VID_MAX_META 40

typedef struct vid_meta {
  size_t n;
  char key[VID_MAX_META][48];
  char value[VID_MAX_META][1024];
} vid_meta;

/* Append "key: printf(fmt, ...)" (ignored when full; keys are literals). */
void vid_meta_add(vid_meta *m, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Write n frames: time, rotor angle, n_balls ball angles (NAN = not found). */
int vid_write_angles(ab_ctx *ctx, const char *path, size_t n, const double *t, const double *rotor,
                     int n_balls, double *const *ball, const vid_meta *meta);

#endif
