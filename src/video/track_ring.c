/* track_ring.c -- the tracker's sampling circles (see track_ring.h). */
#include "track_ring.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define TWO_PI (2.0 * M_PI)

void vid_ring_init(vid_ring *g, double r_px, double size_px, double contrast) {
  g->r_px = r_px;
  g->size_px = size_px;
  g->band_px = 0.2 * size_px;
  g->m = (size_t)lrint(4.0 * M_PI * r_px);
  g->contrast = contrast;
  g->width = 2.0 * size_px; /* samples are 0.5 px apart; refined on the first frame */
}

void vid_ring_sample(vid_ring *g, const vid_image *im, const vid_circle *centre) {
  vid_circle_profile(im, centre->cx, centre->cy, g->r_px, g->band_px, g->m, g->p);
}

double vid_ring_angle(const vid_ring *g, double pos) {
  double a = fmod(pos * TWO_PI / (double)g->m, TWO_PI);
  return a < 0 ? a + TWO_PI : a;
}
