/* track_impl.h -- the tracker's state and its first-frame setup: defined
 * in track_setup.c (circles, sizes, contrasts, ball count), used by track.c
 * (every frame). The includes go one way: track.c -> track_impl.h ->
 * track_ring.h; nothing here is defined in track.c. */
#ifndef AB_VIDEO_TRACK_IMPL_H
#define AB_VIDEO_TRACK_IMPL_H

#include "track_ring.h"
#include "video/profile.h"
#include "video/track.h"

/* One object followed along its circle. */
typedef struct vid_follower {
  double angle;   /* last angle found, unwrapped, rad */
  double speed;   /* rad/s */
  double t;       /* when it was found, s */
  long n_found;
} vid_follower;

typedef struct vid_tracker {
  ab_ctx *ctx;
  const char *path;
  vid_track_opts o;
  vid_rim rim;
  int rim_fixed;      /* no rim to refit: the given centre is used throughout */
  vid_ring race, marker;
  vid_follower rotor, ball[AB_MAX_BALLS];
  vid_template ball_tmpl;  /* one sharp ball on the race profile (first frame) */
  double fps;         /* for gap lengths in frames */
} vid_tracker;

/* First frame: rim, circles, sizes, contrasts, initial angles. Errors name
 * the file and frame 0. */
int vid_track_setup(vid_tracker *tr, const vid_image *im, double t_s, double *rotor, double *balls);

#endif
