/* track_setup.c -- what the tracker learns from the first frame.
 *
 * The race and the marker circle are found without knowing the rig: at each
 * radius r about the rim's centre, excess(r) = brightest minus median grey
 * level over the turn. The disc, the race channel and its walls are round,
 * so their excess is ~0; a ball or the marker stands out over a run of radii
 * as wide as itself. The widest run is the balls' (they are the largest
 * bright objects), the next the marker's, unless the user gives the radii.
 * Balls are then counted on the race profile (a run of k touching balls is
 * k ball-widths long) and numbered counter-clockwise from the marker.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "track_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define RADIAL_STEP_PX 0.5
#define RADIAL_ANGLES 720
#define MAX_RUNS 16

typedef struct run {
  double r_lo, r_hi; /* half-height crossings, px */
  double peak;       /* excess at the peak, grey levels */
} run;

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Excess at radius r (NAN if most of the circle is off the image). */
static double excess_at(const vid_image *im, double cx, double cy, double r, double *buf) {
  int n = 0;
  double mx = -INFINITY;
  for (int k = 0; k < RADIAL_ANGLES; k++) {
    double a = 2.0 * M_PI * k / RADIAL_ANGLES, v = vid_sample(im, cx + r * cos(a), cy - r * sin(a));
    if (isnan(v)) continue;
    buf[n++] = v;
    if (v > mx) mx = v;
  }
  if (n < RADIAL_ANGLES / 2) return NAN;
  qsort(buf, (size_t)n, sizeof *buf, cmp_double);
  return mx - buf[n / 2];
}

/* Runs of radii where the excess rises above a third of its maximum. */
static int radial_runs(const vid_image *im, double cx, double cy, double r_max, run *runs) {
  int nr = (int)(r_max / RADIAL_STEP_PX);
  double *ex = malloc((size_t)nr * sizeof *ex), buf[RADIAL_ANGLES], top = 0;
  if (!ex) return -1;
  for (int i = 0; i < nr; i++) {
    ex[i] = excess_at(im, cx, cy, (i + 1) * RADIAL_STEP_PX, buf);
    if (isnan(ex[i])) ex[i] = 0;
    if (ex[i] > top) top = ex[i];
  }
  int n = 0;
  for (int i = 1; i < nr && n < MAX_RUNS; i++) {
    if (!(ex[i] > top / 3) || ex[i - 1] > top / 3) continue;
    int j = i, jp = i;
    while (j + 1 < nr && ex[j + 1] > top / 3) {
      j++;
      if (ex[j] > ex[jp]) jp = j;
    }
    double half = 0.5 * ex[jp];
    int lo = jp, hi = jp;
    while (lo > 0 && ex[lo - 1] >= half) lo--;
    while (hi + 1 < nr && ex[hi + 1] >= half) hi++;
    double flo = lo > 0 ? (half - ex[lo - 1]) / (ex[lo] - ex[lo - 1]) : 0;
    double fhi = hi + 1 < nr ? (ex[hi] - half) / (ex[hi] - ex[hi + 1]) : 0;
    runs[n++] = (run){.r_lo = (lo + flo) * RADIAL_STEP_PX + 0.5 * RADIAL_STEP_PX,
                      .r_hi = (hi + fhi) * RADIAL_STEP_PX + 1.5 * RADIAL_STEP_PX,
                      .peak = ex[jp]};
    i = j;
  }
  free(ex);
  return n;
}

/* The run containing radius r, else the widest one other than `not`. */
static int pick_run(const run *runs, int n, double r, int not) {
  int best = -1;
  for (int i = 0; i < n; i++) {
    if (i == not) continue;
    if (!isnan(r)) {
      if (r >= runs[i].r_lo - 2 && r <= runs[i].r_hi + 2) return i;
      continue;
    }
    if (best < 0 || runs[i].r_hi - runs[i].r_lo > runs[best].r_hi - runs[best].r_lo) best = i;
  }
  return best;
}

static int find_rings(vid_tracker *tr, const vid_image *im) {
  const vid_track_opts *o = &tr->o;
  double cx = tr->rim.c.cx, cy = tr->rim.c.cy, r_max = tr->rim.c.r;
  if (tr->rim_fixed) /* no rim: as far as the image reaches */
    r_max = fmin(fmin(cx, im->w - cx), fmin(cy, im->h - cy));
  run runs[MAX_RUNS];
  int n = radial_runs(im, cx, cy, 0.98 * r_max, runs);
  if (n < 0) return ab_fail(tr->ctx, AB_ERR_NOMEM, "%s: out of memory", tr->path);
  int ir = pick_run(runs, n, o->race_r_px, -1);
  if (ir < 0)
    return ab_fail(tr->ctx, AB_ERR_PARSE,
                   "%s: frame 0: no ball stands out on the rotor (nothing bright on a circle about "
                   "the centre %.1f, %.1f)%s",
                   tr->path, cx, cy, isnan(o->race_r_px) ? "" : " near --race-radius");
  int im_ = pick_run(runs, n, o->marker_r_px, ir);
  if (im_ < 0 && isnan(o->marker_r_px))
    return ab_fail(tr->ctx, AB_ERR_PARSE,
                   "%s: frame 0: found the balls' circle (r = %.1f px) but no rotor marker on "
                   "another circle; give --marker-radius",
                   tr->path, 0.5 * (runs[ir].r_lo + runs[ir].r_hi));
  const run *rr = &runs[ir];
  vid_ring_init(&tr->race, isnan(o->race_r_px) ? 0.5 * (rr->r_lo + rr->r_hi) : o->race_r_px,
            rr->r_hi - rr->r_lo, rr->peak);
  if (im_ >= 0) {
    const run *mr = &runs[im_];
    vid_ring_init(&tr->marker, isnan(o->marker_r_px) ? 0.5 * (mr->r_lo + mr->r_hi) : o->marker_r_px,
              mr->r_hi - mr->r_lo, mr->peak);
  } else { /* given radius with no run there: assume a marker half a ball wide */
    vid_ring_init(&tr->marker, o->marker_r_px, 0.5 * tr->race.size_px, rr->peak);
  }
  tr->race.p = malloc(tr->race.m * sizeof *tr->race.p);
  tr->marker.p = malloc(tr->marker.m * sizeof *tr->marker.p);
  if (!tr->race.p || !tr->marker.p) return ab_fail(tr->ctx, AB_ERR_NOMEM, "%s: profiles", tr->path);
  return AB_OK;
}

static int find_rim(vid_tracker *tr, const vid_image *im) {
  const vid_track_opts *o = &tr->o;
  int given = isfinite(o->center_x) && isfinite(o->center_y);
  double centre[2] = {o->center_x, o->center_y};
  if (vid_find_rim(im, given ? centre : NULL, &tr->rim) == 0) return AB_OK;
  if (!given)
    return ab_fail(tr->ctx, AB_ERR_PARSE,
                   "%s: frame 0: no rotor disc found (no circular rim that stands out from its "
                   "surroundings); give --center X,Y",
                   tr->path);
  tr->rim = (vid_rim){.c = {o->center_x, o->center_y, NAN}};
  tr->rim_fixed = 1;
  return AB_OK;
}

/* Place the first frame's balls: each run of k balls split at its dips, or
 * by its ends when they show none. centres[] in samples; returns how many. */
static int first_balls(vid_tracker *tr, const vid_levels *lv, const vid_segment *s, int ns,
                       double *centres) {
  vid_ring *g = &tr->race;
  int n = 0, n_single = 0;
  double single_w = 0;
  for (int i = 0; i < ns; i++) {
    double w = s[i].trail - s[i].lead;
    int k = (int)lrint(w / g->width);
    if (k < 1) k = 1;
    if (n + k > AB_MAX_BALLS) return AB_MAX_BALLS + 1;
    if (k == 1) {
      centres[n++] = s[i].centroid;
      single_w += w, n_single++;
    } else if (vid_profile_split(g->p, g->m, lv, &s[i], k, fmax(3 * lv->noise, 0.05 * g->contrast),
                                 centres + n) != 0) {
      for (int j = 0; j < k; j++)
        centres[n + j] = s[i].lead + 0.5 * g->width + j * (w - g->width) / (k - 1);
      n += k;
    } else {
      n += k;
    }
  }
  if (n_single) g->width = single_w / n_single;
  /* the first ball's lead side is free of neighbours in its run */
  if (n > 0 && n <= AB_MAX_BALLS)
    vid_template_take(g->p, g->m, lv, centres[0], -1, (int)(0.7 * g->width + 3), &tr->ball_tmpl);
  return n;
}

/* Order of the balls: counter-clockwise from the marker. */
static double ccw_from(double a, double from) {
  double d = fmod(a - from, 2.0 * M_PI);
  return d < 0 ? d + 2.0 * M_PI : d;
}

int vid_track_setup(vid_tracker *tr, const vid_image *im, double t_s, double *rotor, double *balls) {
  int status = find_rim(tr, im);
  if (!status) status = find_rings(tr, im);
  if (status) return status;
  vid_segment seg[VID_MAX_SEGMENTS];
  vid_levels lv;
  vid_ring_sample(&tr->marker, im, &tr->rim.c);
  vid_profile_levels(tr->marker.p, tr->marker.m, tr->marker.contrast, 0.25, &lv);
  int ns = vid_profile_segments(tr->marker.p, tr->marker.m, &lv, 0, seg, VID_MAX_SEGMENTS);
  if (ns < 1)
    return ab_fail(tr->ctx, AB_ERR_PARSE, "%s: frame 0: no marker on its circle (r = %.1f px)",
                   tr->path, tr->marker.r_px);
  int best = 0;
  for (int i = 1; i < ns; i++)
    if (seg[i].peak > seg[best].peak) best = i;
  tr->marker.width = seg[best].trail - seg[best].lead;
  *rotor = vid_ring_angle(&tr->marker, seg[best].centroid);

  vid_ring_sample(&tr->race, im, &tr->rim.c);
  vid_profile_levels(tr->race.p, tr->race.m, tr->race.contrast, 0.25, &lv);
  ns = vid_profile_segments(tr->race.p, tr->race.m, &lv, 0, seg, VID_MAX_SEGMENTS);
  double centres[AB_MAX_BALLS + 1];
  int n = first_balls(tr, &lv, seg, ns, centres);
  if (n != tr->o.n_balls)
    return ab_fail(tr->ctx, AB_ERR_ARG,
                   "%s: frame 0: %s%d ball%s on the race circle (r = %.1f px), but --balls %d",
                   tr->path, n > AB_MAX_BALLS ? "more than " : "", n > AB_MAX_BALLS ? AB_MAX_BALLS : n,
                   n == 1 ? "" : "s", tr->race.r_px, tr->o.n_balls);
  for (int k = 0; k < n; k++) balls[k] = vid_ring_angle(&tr->race, centres[k]);
  /* sort counter-clockwise from the marker (n is small) */
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && ccw_from(balls[j], *rotor) < ccw_from(balls[j - 1], *rotor); j--) {
      double x = balls[j];
      balls[j] = balls[j - 1];
      balls[j - 1] = x;
    }
  /* start in (-pi, pi], as a camera tool reports angles */
  *rotor = remainder(*rotor, 2.0 * M_PI);
  for (int k = 0; k < n; k++) balls[k] = remainder(balls[k], 2.0 * M_PI);
  tr->rotor = (vid_follower){.angle = *rotor, .t = t_s, .n_found = 1};
  for (int k = 0; k < n; k++) tr->ball[k] = (vid_follower){.angle = balls[k], .t = t_s, .n_found = 1};
  return AB_OK;
}
