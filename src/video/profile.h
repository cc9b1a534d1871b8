/* profile.h -- bright objects on a circular grey-level profile.
 *
 * The profile is the image sampled on a circle at m equal steps (circle.h).
 * A segment is a run of samples brighter than the threshold; it holds one
 * object or several touching or blurred together. Positions are in samples,
 * counter-clockwise from angle 0, and may exceed m for a segment that wraps
 * past angle 0 (take them modulo m).
 */
#ifndef AB_VIDEO_PROFILE_H
#define AB_VIDEO_PROFILE_H

#include <stddef.h>

#define VID_MAX_SEGMENTS 64

typedef struct vid_levels {
  double bg;        /* background (the median of the profile) */
  double noise;     /* noise sigma of one sample */
  double bright;    /* a sample above this belongs to a segment */
  double dark;      /* a sample below this is covered by something dark */
} vid_levels;

typedef struct vid_segment {
  long i0, i1;          /* first and last sample above `bright` (i1 >= i0, may be >= m) */
  double lead, trail;   /* half-height crossings, sub-sample */
  double peak;          /* highest smoothed sample */
  double centroid;      /* brightness-weighted centre */
  int near_dark;        /* a dark sample within `guard` samples of either end */
} vid_segment;

/* Background and noise of a profile; bright/dark at bg +- max(contrast_frac *
 * contrast, 4 noise). */
void vid_profile_levels(const double *p, size_t m, double contrast, double contrast_frac,
                        vid_levels *lv);

/* Segments of p (at most max); guard: samples checked for darkness beyond
 * each end. Returns how many (0 if the whole profile is bright or none). */
int vid_profile_segments(const double *p, size_t m, const vid_levels *lv, long guard,
                         vid_segment *out, int max);

/* Split segment s into k objects at the k - 1 deepest dips between its
 * brightest local maxima, each dip at least min_dip below the lower of its
 * two maxima; centres[] gets each part's centroid. 0, or -1 when the profile
 * does not show k separate maxima. */
int vid_profile_split(const double *p, size_t m, const vid_levels *lv, const vid_segment *s, int k,
                      double min_dip, double *centres);

/* Half-height width of the part of segment s between samples a and b
 * (a <= b), for measuring one object's size. */
double vid_profile_width(const double *p, size_t m, const vid_levels *lv, double a, double b);

/* One object's sharp profile above the background, t[u + half] for
 * u = -half .. half samples about its centre. */
#define VID_MAX_TEMPLATE 257
typedef struct vid_template {
  int half;
  double t[VID_MAX_TEMPLATE];
} vid_template;

/* The template of the object centred at c (samples), mirrored from its side
 * `side` (-1: towards lower positions, +1: higher), which must be free of
 * neighbours. half: template half-length, samples. */
void vid_template_take(const double *p, size_t m, const vid_levels *lv, double c, int side, int half,
                       vid_template *tp);

/* k equal objects blurred into one run: fit k copies of the template, each
 * blurred by the same box (the exposure's sweep), spaced s apart about the
 * run's centroid, to the profile in least squares over s and the blur.
 * centres[] gets their positions, in order. 0, or -1 if nothing fits. */
int vid_profile_fit_group(const double *p, size_t m, const vid_levels *lv, const vid_segment *s,
                          int k, const vid_template *tp, double *centres);

#endif
