/* track_impl.h -- the tracker's state, shared by track.c (every frame) and
 * track_setup.c (the first frame: circles, sizes, contrasts, ball count). */
#ifndef AB_VIDEO_TRACK_IMPL_H
#define AB_VIDEO_TRACK_IMPL_H

#include "video/profile.h"
#include "video/track.h"

/* One object followed along its circle. */
typedef struct vid_follower {
  double angle;   /* last angle found, unwrapped, rad */
  double speed;   /* rad/s */
  double t;       /* when it was found, s */
  long n_found;
} vid_follower;

/* One circle the tracker samples, with what stands out on it. */
typedef struct vid_ring {
  double r_px;        /* radius about the rim's centre */
  double band_px;     /* also sampled at r +- band (averaged) */
  size_t m;           /* samples per turn (0.5 px apart) */
  double *p;          /* this frame's profile */
  double contrast;    /* an object's peak above the background, grey levels */
  double width;       /* one object's half-height width, samples */
  double size_px;     /* its radial size (ball or marker diameter), px */
} vid_ring;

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

/* Sample ring g on this frame around the rim's centre. */
void vid_ring_sample(const vid_tracker *tr, const vid_image *im, vid_ring *g);

/* Angle (rad, [0, 2 pi)) of sample position pos on ring g. */
double vid_ring_angle(const vid_ring *g, double pos);

#endif
