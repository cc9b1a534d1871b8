/* draw.h -- the rig seen from above, drawn with cairo.
 *
 * Image convention, shared with the tracker: angles are counter-clockwise on
 * the screen from the +x (right) axis, i.e. a pixel at angle a and radius r
 * from the centre (cx, cy) is (cx + r cos a, cy - r sin a), y pointing down.
 */
#ifndef AB_VIDEO_DRAW_H
#define AB_VIDEO_DRAW_H

#include <stdint.h>

#include "autobal.h"

/* What stays the same in every frame: sizes in pixels. */
typedef struct vid_scene {
  int width, height;       /* pixels */
  double cx, cy;           /* rotor centre at rest, pixels */
  double px_per_m;         /* image scale */
  double disc_r_px;        /* rotor disc (its rim is the tracked circle) */
  double race_r_px;        /* ball track radius */
  double race_half_px;     /* half the race channel's width */
  double marker_r_px;      /* radius of the rotor's marker (unbalance mark) */
  double marker_d_px;      /* marker dot diameter */
  double ball_d_px;        /* ball diameter */
  int n_balls;
  double occluder_rad;     /* a dark bar over the race at this angle; NAN: none */
  double occluder_w_px;    /* its width */
} vid_scene;

/* What moves: the rotor's displacement and the angles at one instant. */
typedef struct vid_pose {
  double x_m, y_m;                 /* rotor centre displacement, fixed frame, m */
  double rotor_rad;                /* marker angle */
  double ball_rad[AB_MAX_BALLS];   /* ball centre angles */
} vid_pose;

/* Geometry of a design at an image size: the disc fills 90 % of the smaller
 * side. d must be validated. */
int vid_scene_from_design(ab_ctx *ctx, const ab_design *d, int width, int height, vid_scene *s);

/* Draw one instant into an ARGB32 buffer (cairo's layout; stride in bytes). */
int vid_draw_pose(ab_ctx *ctx, const vid_scene *s, const vid_pose *p, uint8_t *argb, int stride);
/* The same in two layers, for motion blur: what hardly moves within an
 * exposure (table, disc, race: the whirl moves them by a fraction of a pixel),
 * then over it what does (marker, balls, and the occluder above them). */
int vid_draw_base(ab_ctx *ctx, const vid_scene *s, const vid_pose *p, uint8_t *argb, int stride);
int vid_draw_moving(ab_ctx *ctx, const vid_scene *s, const vid_pose *p, uint8_t *argb, int stride);

#endif
