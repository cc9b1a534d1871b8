/* track_ring.h -- one circle the tracker samples (the race or the marker's),
 * with what stands out on it: shared by the first-frame setup
 * (track_setup.c), which sizes it, and the frame loop (track.c), which
 * samples it every frame. It knows nothing of the tracker, so both depend
 * on it and it on neither.
 *
 * Invariant: p holds m samples, 0.5 px of arc apart, sample 0 at angle 0
 * (counter-clockwise on the screen from +x).
 */
#ifndef AB_VIDEO_TRACK_RING_H
#define AB_VIDEO_TRACK_RING_H

#include <stddef.h>

#include "video/circle.h"

typedef struct vid_ring {
  double r_px;        /* radius about the rim's centre */
  double band_px;     /* also sampled at r +- band (averaged) */
  size_t m;           /* samples per turn (0.5 px apart) */
  double *p;          /* this frame's profile (malloc'd by the tracker's setup) */
  double contrast;    /* an object's peak above the background, grey levels */
  double width;       /* one object's half-height width, samples */
  double size_px;     /* its radial size (ball or marker diameter), px */
} vid_ring;

/* Size ring g for objects of size_px at radius r_px that stand contrast
 * grey levels above the background; p is left alone. */
void vid_ring_init(vid_ring *g, double r_px, double size_px, double contrast);

/* Sample ring g on image im around centre's centre (g->p has room for g->m). */
void vid_ring_sample(vid_ring *g, const vid_image *im, const vid_circle *centre);

/* Angle (rad, [0, 2 pi)) of sample position pos on ring g. */
double vid_ring_angle(const vid_ring *g, double pos);

#endif
