/* track.h -- rotor marker and balls followed through a video.
 *
 * First frame: the rotor disc's rim (circle.h), then the ball race and the
 * marker circle from the radial profile of "brightest minus typical" grey
 * level (a ball and the marker stand out on their circles, nothing else
 * does), the ball size from the race run's width, the ball count checked.
 * Every frame: the rim is refitted (the rotor whirls, the camera may shake),
 * the image is sampled on the two circles around the rim's centre, and each
 * object is located as the centroid of its bright run, chosen by the
 * prediction from its last angle and speed. Balls in one race keep their
 * order; they are numbered counter-clockwise from the marker in the first
 * frame. An object whose run is missing, too narrow (partly hidden) or next
 * to something darker than the race (an occluder) is NAN in that frame.
 */
#ifndef AB_VIDEO_TRACK_H
#define AB_VIDEO_TRACK_H

#include <stddef.h>

#include "autobal.h"
#include "video/circle.h"
#include "video/render.h"

typedef struct vid_track_opts {
  int n_balls;              /* balls on the race (1 .. AB_MAX_BALLS) */
  double center_x, center_y;/* rotor centre in the first frame, px; NAN = find */
  double race_r_px;         /* ball circle radius; NAN = find */
  double marker_r_px;       /* marker circle radius; NAN = find */
  int roi_x, roi_y, roi_w, roi_h; /* track only this rectangle (roi_w = 0: whole frame);
                               centre and results stay in whole-frame pixels */
  int threads;              /* decoder threads (0 = FFmpeg's choice) */
  const char *debug_dir;    /* annotated PNGs go here; NULL = none */
  int debug_frames;         /* how many, spread over the video, plus lost ones */
  vid_progress_fn progress; /* after each frame: done, estimated total */
  void *progress_user;
} vid_track_opts;

void vid_track_opts_default(vid_track_opts *o);

typedef struct vid_track_result {
  size_t n;
  double *t;                      /* video timestamps, s */
  double *rotor;                  /* marker angle, rad, unwrapped; NAN not found */
  double *ball[AB_MAX_BALLS];     /* ball centre angles, rad, unwrapped; NAN not found */
  int n_balls;
  vid_circle rim;                 /* the disc's rim in the first frame */
  double race_r_px, marker_r_px, ball_d_px;
  int width, height;
  double fps;                     /* the container's average frame rate */
  char codec[32];
  long rotor_missing, ball_missing[AB_MAX_BALLS];
  long rim_lost;                  /* frames where the rim could not be refitted */
  int debug_written;
} vid_track_result;

/* Track the video at path. On success *res is filled (free with
 * vid_track_result_free); errors name the file and the frame. */
int vid_track_file(ab_ctx *ctx, const char *path, const vid_track_opts *o, vid_track_result *res);
void vid_track_result_free(vid_track_result *res);

#endif
