/* circle.h -- the rotor's circles in an 8-bit luminance image: the disc rim
 * found from scratch in a first frame, refined frame by frame (the rotor
 * whirls), and image sampling on circles.
 *
 * Coordinates are cairo's: pixel (i, j) covers [i, i+1) x [j, j+1), so its
 * centre is (i + 0.5, j + 0.5); angles as in draw.h (counter-clockwise on the
 * screen from +x, y down).
 */
#ifndef AB_VIDEO_CIRCLE_H
#define AB_VIDEO_CIRCLE_H

#include <stddef.h>
#include <stdint.h>

typedef struct vid_image {
  const uint8_t *p;
  int w, h, stride;
} vid_image;

typedef struct vid_circle {
  double cx, cy, r; /* pixels */
} vid_circle;

/* The rim of the rotor disc: a circle and which side is brighter. */
typedef struct vid_rim {
  vid_circle c;
  int inside_dark;    /* 1: the disc is darker than what surrounds it */
  double threshold;   /* grey level between disc and surroundings */
  double rms_px;      /* RMS distance of the rim points from the circle */
  int n_points;       /* rim points used */
} vid_rim;

/* Bilinear grey level at (x, y); NAN outside the image. */
double vid_sample(const vid_image *im, double x, double y);

/* Least-squares circle through n points, refitted without outliers; 0 or -1
 * (fewer than 5 points, degenerate). *used = points kept, *rms their residual. */
int vid_fit_circle(size_t n, const double *x, const double *y, vid_circle *c, int *used,
                   double *rms);

/* Find the disc from scratch: Otsu threshold, the largest region that is not
 * the background, then its rim on 180 rays fitted by a circle. 0 found, -1
 * not (no circle of the right kind in the image). If centre is given
 * (non-NULL), the rays start there. */
int vid_find_rim(const vid_image *im, const double *centre, vid_rim *rim);

/* Move the rim to this frame: the strongest edge of the known polarity
 * within +-search_px of the previous circle on 180 rays, refitted. 0 ok,
 * -1 too few rim points (rim unchanged). */
int vid_refine_rim(const vid_image *im, double search_px, vid_rim *rim);

/* Mean grey level on a circle of radius r (band: also at r +- band_px,
 * averaged) at m equally spaced angles from 0, counter-clockwise. Samples
 * outside the image are NAN. */
void vid_circle_profile(const vid_image *im, double cx, double cy, double r, double band_px,
                        size_t m, double *out);

#endif
