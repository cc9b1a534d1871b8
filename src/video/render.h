/* render.h -- a video of a simulated run-up, with the true angles beside it.
 *
 * The design is simulated (public ab_sim API) at every frame time and, with
 * motion blur, at K instants spread over the exposure centred on it; each
 * instant is drawn (draw.h), the K images averaged, Gaussian sensor noise
 * added, and the frame encoded (video_io.h). The truth is the state at the
 * frame time itself, the centre of the exposure.
 */
#ifndef AB_VIDEO_RENDER_H
#define AB_VIDEO_RENDER_H

#include <stddef.h>

#include "autobal.h"
#include "video/draw.h"
#include "video/video_io.h"

/* Called after each frame: frames done of total. */
typedef void (*vid_progress_fn)(void *user, long done, long total);

typedef struct vid_render_opts {
  int width, height;     /* pixels (even) */
  double fps;            /* frames per second */
  vid_codec codec;
  int crf;               /* H.264 quality (18 by default) */
  double exposure_s;     /* exposure time for motion blur; 0 = sharp frames */
  double noise_grey;     /* sensor noise sigma, in 8-bit grey levels */
  unsigned long seed;    /* noise seed */
  double occluder_rad;   /* angle of a dark bar over the race; NAN = none */
  const char *command;   /* what made it, for the metadata */
  vid_progress_fn progress;
  void *progress_user;
} vid_render_opts;

/* The true motion at the frame times (owned; vid_truth_free). */
typedef struct vid_truth {
  size_t n;
  double *t;                    /* s */
  double *rotor;                /* marker angle, rad, unwrapped */
  double *ball[AB_MAX_BALLS];   /* ball centre angles, rad, unwrapped */
  int n_balls;
  int subframes;                /* instants averaged per frame */
  vid_scene scene;
  ab_metrics metrics;
} vid_truth;

/* Render d (validated) to video_path. On success *truth is filled. */
int vid_render(ab_ctx *ctx, const ab_design *d, const vid_render_opts *o, const char *video_path,
               vid_truth *truth);
void vid_truth_free(vid_truth *t);

#endif
