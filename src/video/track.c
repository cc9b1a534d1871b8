/* track.c -- follow the marker and the balls frame by frame.
 *
 * Each object is predicted from its last angle and speed (constant speed
 * over the gap: at 6 rad/s^2 and 25 fps the prediction misses by 0.002 rad,
 * so 2.8 rad per frame at 70 rad/s is no problem) and claims the bright run
 * on its circle that lies within a tolerance of the prediction. Balls that
 * claim the same run are touching or blurred together: they are split at the
 * dips between their highlights, or placed from the run's two ends when the
 * blur has filled the dips. The tracked angle is unwrapped against the
 * prediction.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/ctx.h"
#include "track_impl.h"
#include "video/debug_png.h"
#include "video/video_io.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define TWO_PI (2.0 * M_PI)

/* An object lost for longer than this is searched for all round its circle. */
#define LOST_S 0.5
/* Lost objects drawn in debug PNGs, besides the evenly spread frames. */
#define DEBUG_LOST_FRAMES 4

void vid_track_opts_default(vid_track_opts *o) {
  *o = (vid_track_opts){.n_balls = 1, .center_x = NAN, .center_y = NAN, .race_r_px = NAN,
                        .marker_r_px = NAN, .debug_frames = 8};
}

/* ---- prediction and claiming -------------------------------------------- */

static double predict(const vid_follower *f, double t) { return f->angle + f->speed * (t - f->t); }

/* How far (rad) the truth may be from the prediction: a quarter radian,
 * growing with the square of the frames missed (unknown acceleration). */
static double tolerance(const vid_tracker *tr, const vid_follower *f, double t) {
  double gap = (t - f->t) * tr->fps;
  if (f->n_found < 2 || t - f->t > LOST_S) return M_PI;
  return fmin(0.25 + 0.02 * gap * gap, M_PI);
}

/* Distance in samples from position pos to segment s on a ring of m
 * samples (0 inside), and pos's offset from the segment's lead edge. */
static double seg_distance(const vid_segment *s, double pos, size_t m, double *offset) {
  double d = fmod(pos - s->lead, (double)m);
  if (d < 0) d += (double)m;
  double w = s->trail - s->lead;
  if (d <= w) {
    *offset = d;
    return 0;
  }
  double after = d - w, before = (double)m - d;
  *offset = after < before ? d : d - (double)m;
  return fmin(after, before);
}

static int claim(const vid_ring *g, const vid_segment *seg, int ns, double pred, double tol_rad,
                 double *offset) {
  double m = (double)g->m, pos = vid_ring_angle(g, pred * m / TWO_PI) * m / TWO_PI;
  double tol = tol_rad * m / TWO_PI, best_d = INFINITY;
  int best = -1;
  for (int i = 0; i < ns; i++) {
    double off, d = seg_distance(&seg[i], pos, g->m, &off);
    double dc = fabs(remainder(pos - seg[i].centroid, m)); /* to its centre, either way round */
    if (d <= tol && dc < best_d) best_d = dc, best = i, *offset = off;
  }
  return best;
}

/* Unwrap a found angle against the prediction and update the follower. A
 * follower without a speed yet assumes forward rotation by less than a turn. */
static double accept(vid_follower *f, double a, double t, double tol_rad, int forward) {
  double pred = predict(f, t), d = remainder(a - pred, TWO_PI);
  if (forward && f->n_found < 2) {
    d = fmod(a - f->angle + 0.5, TWO_PI);
    if (d < 0) d += TWO_PI;
    d -= 0.5;
    pred = f->angle;
  }
  if (fabs(remainder(a - predict(f, t), TWO_PI)) > tol_rad) return NAN;
  double angle = pred + d;
  if (f->n_found > 0 && t - f->t < LOST_S) f->speed = (angle - f->angle) / (t - f->t);
  f->angle = angle;
  f->t = t;
  f->n_found++;
  return angle;
}

/* ---- one frame ---------------------------------------------------------- */

static double track_marker(vid_tracker *tr, double t) {
  vid_ring *g = &tr->marker;
  vid_levels lv;
  vid_segment seg[VID_MAX_SEGMENTS];
  vid_profile_levels(g->p, g->m, g->contrast, 0.25, &lv);
  int ns = vid_profile_segments(g->p, g->m, &lv, (long)ceil(0.5 * g->width), seg, VID_MAX_SEGMENTS);
  double tol = tolerance(tr, &tr->rotor, t), off;
  int i = claim(g, seg, ns, predict(&tr->rotor, t), tol, &off);
  if (i < 0 || seg[i].near_dark || seg[i].trail - seg[i].lead < 0.6 * g->width) return NAN;
  return accept(&tr->rotor, vid_ring_angle(g, seg[i].centroid), t, tol, 1);
}

typedef struct claim_t {
  int seg;
  double offset; /* from the segment's lead edge, samples */
} claim_t;

/* Centres (samples) of the k balls that claimed segment s, in order. 0 or -1
 * when the run cannot hold them (too narrow, next to an occluder). Touching
 * balls get the template fit: splitting at the dip would leave each ball
 * some of its neighbour's blurred light and pull the two together. */
static int place_group(const vid_tracker *tr, const vid_levels *lv, const vid_segment *s, int k,
                       double *centres) {
  const vid_ring *g = &tr->race;
  double w = s->trail - s->lead;
  if (s->near_dark || w < (k - 1 + 0.7) * g->width) return -1;
  if (k == 1) {
    centres[0] = s->centroid;
    return 0;
  }
  if (tr->ball_tmpl.half > 0 && vid_profile_fit_group(g->p, g->m, lv, s, k, &tr->ball_tmpl, centres) == 0)
    return 0;
  if (vid_profile_split(g->p, g->m, lv, s, k, fmax(3 * lv->noise, 0.05 * g->contrast), centres) == 0)
    return 0;
  /* Blurred together: the outer balls sit half a ball inside the run's ends. */
  for (int j = 0; j < k; j++) centres[j] = s->lead + 0.5 * g->width + j * (w - g->width) / (k - 1);
  return 0;
}

static void track_balls(vid_tracker *tr, double t, double *out) {
  vid_ring *g = &tr->race;
  vid_levels lv;
  vid_segment seg[VID_MAX_SEGMENTS];
  vid_profile_levels(g->p, g->m, g->contrast, 0.25, &lv);
  int ns = vid_profile_segments(g->p, g->m, &lv, (long)ceil(0.5 * g->width), seg, VID_MAX_SEGMENTS);
  int nb = tr->o.n_balls;
  claim_t cl[AB_MAX_BALLS];
  double tol[AB_MAX_BALLS];
  for (int k = 0; k < nb; k++) {
    vid_follower *f = &tr->ball[k];
    if (f->n_found < 2 && tr->rotor.n_found >= 2) f->speed = tr->rotor.speed;
    tol[k] = tolerance(tr, f, t);
    cl[k].seg = claim(g, seg, ns, predict(f, t), tol[k], &cl[k].offset);
    out[k] = NAN;
  }
  for (int i = 0; i < ns; i++) {
    int who[AB_MAX_BALLS], k = 0;
    for (int b = 0; b < nb; b++)
      if (cl[b].seg == i) who[k++] = b;
    if (!k) continue;
    /* order along the run by predicted position */
    for (int a = 1; a < k; a++)
      for (int j = a; j > 0 && cl[who[j]].offset < cl[who[j - 1]].offset; j--) {
        int x = who[j];
        who[j] = who[j - 1];
        who[j - 1] = x;
      }
    double centres[AB_MAX_BALLS];
    if (place_group(tr, &lv, &seg[i], k, centres)) continue;
    for (int j = 0; j < k; j++)
      out[who[j]] = accept(&tr->ball[who[j]], vid_ring_angle(g, centres[j]), t, tol[who[j]], 0);
  }
}

/* ---- the video ---------------------------------------------------------- */

static int grow(ab_ctx *ctx, vid_track_result *r, size_t *cap) {
  if (r->n < *cap) return AB_OK;
  size_t nc = *cap ? 2 * *cap : 1024;
  double **arrays[2 + AB_MAX_BALLS] = {&r->t, &r->rotor};
  for (int k = 0; k < r->n_balls; k++) arrays[2 + k] = &r->ball[k];
  for (int i = 0; i < 2 + r->n_balls; i++) {
    double *p = realloc(*arrays[i], nc * sizeof *p);
    if (!p) return ab_fail(ctx, AB_ERR_NOMEM, "tracking: %zu frames", nc);
    *arrays[i] = p;
  }
  *cap = nc;
  return AB_OK;
}

static int want_debug(const vid_tracker *tr, const vid_track_result *r, long index, long every,
                      int *lost_left) {
  if (!tr->o.debug_dir) return 0;
  if (index % every == 0) return 1;
  size_t i = r->n - 1;
  if (i == 0 || *lost_left <= 0) return 0;
  int lost = isnan(r->rotor[i]) && !isnan(r->rotor[i - 1]);
  for (int k = 0; k < r->n_balls; k++) lost |= isnan(r->ball[k][i]) && !isnan(r->ball[k][i - 1]);
  if (lost) (*lost_left)--;
  return lost;
}

static int write_debug(vid_tracker *tr, const vid_image *im, const vid_frame *f, vid_track_result *r) {
  size_t i = r->n - 1;
  double balls[AB_MAX_BALLS];
  for (int k = 0; k < r->n_balls; k++) balls[k] = r->ball[k][i];
  vid_debug_info d = {.source = tr->path, .frame = f->index, .t_s = f->t_s, .rim = tr->rim.c,
                      .race_r_px = tr->race.r_px, .marker_r_px = tr->marker.r_px,
                      .ball_d_px = tr->race.size_px, .rotor_rad = r->rotor[i],
                      .n_balls = r->n_balls, .ball_rad = balls};
  if (tr->rim_fixed) d.rim.r = tr->race.r_px + tr->race.size_px;
  r->debug_written++;
  return vid_debug_png(tr->ctx, tr->o.debug_dir, im, &d);
}

/* Track one decoded frame into row r->n - 1. */
static int track_frame(vid_tracker *tr, const vid_image *im, const vid_frame *f, vid_track_result *r) {
  size_t i = r->n - 1;
  r->t[i] = f->t_s;
  double balls[AB_MAX_BALLS];
  if (f->index == 0) {
    int status = vid_track_setup(tr, im, f->t_s, &r->rotor[i], balls);
    if (status) return status;
    r->rim = tr->rim.c;
  } else {
    if (!tr->rim_fixed && vid_refine_rim(im, fmax(3.0, 0.03 * tr->rim.c.r), &tr->rim) != 0) r->rim_lost++;
    vid_ring_sample(&tr->marker, im, &tr->rim.c);
    vid_ring_sample(&tr->race, im, &tr->rim.c);
    r->rotor[i] = track_marker(tr, f->t_s);
    track_balls(tr, f->t_s, balls);
  }
  r->rotor_missing += isnan(r->rotor[i]);
  for (int k = 0; k < r->n_balls; k++) {
    r->ball[k][i] = balls[k];
    r->ball_missing[k] += isnan(balls[k]);
  }
  return AB_OK;
}

/* The part of the frame to track: the ROI, clipped to the frame. */
static int crop(ab_ctx *ctx, const char *path, const vid_track_opts *o, int w, int h, int *x0, int *y0,
                int *cw, int *ch) {
  *x0 = 0, *y0 = 0, *cw = w, *ch = h;
  if (o->roi_w <= 0) return AB_OK;
  if (o->roi_x + 16 > w || o->roi_y + 16 > h || o->roi_w < 16 || o->roi_h < 16)
    return ab_fail(ctx, AB_ERR_ARG, "%s: --roi %d,%d,%d,%d does not leave 16x16 pixels of a %dx%d frame",
                   path, o->roi_x, o->roi_y, o->roi_w, o->roi_h, w, h);
  *x0 = o->roi_x, *y0 = o->roi_y;
  *cw = o->roi_x + o->roi_w > w ? w - o->roi_x : o->roi_w;
  *ch = o->roi_y + o->roi_h > h ? h - o->roi_y : o->roi_h;
  return AB_OK;
}

static int check_opts(ab_ctx *ctx, const char *path, const vid_track_opts *o) {
  if (o->n_balls < 1 || o->n_balls > AB_MAX_BALLS)
    return ab_fail(ctx, AB_ERR_ARG, "%s: --balls must be 1 .. %d", path, AB_MAX_BALLS);
  if (o->debug_dir) {
    struct stat st;
    if (stat(o->debug_dir, &st) != 0 || !S_ISDIR(st.st_mode))
      return ab_fail(ctx, AB_ERR_IO, "%s: not a directory", o->debug_dir);
  }
  return AB_OK;
}

static void describe_video(vid_track_result *r, const vid_reader *rd) {
  r->width = vid_reader_width(rd);
  r->height = vid_reader_height(rd);
  r->fps = vid_reader_fps(rd);
  snprintf(r->codec, sizeof r->codec, "%s", vid_reader_codec(rd));
}

int vid_track_file(ab_ctx *ctx, const char *path, const vid_track_opts *o, vid_track_result *r) {
  memset(r, 0, sizeof *r);
  r->n_balls = o->n_balls;
  int status = check_opts(ctx, path, o);
  vid_reader *rd = NULL;
  if (!status) status = vid_reader_open(ctx, path, o->threads, &rd);
  if (status) return status;
  describe_video(r, rd);
  int x0, y0, cw, ch;
  if ((status = crop(ctx, path, o, r->width, r->height, &x0, &y0, &cw, &ch))) {
    vid_reader_destroy(rd);
    return status;
  }
  vid_tracker tr = {.ctx = ctx, .path = path, .o = *o, .fps = r->fps > 0 ? r->fps : 25};
  tr.o.center_x -= x0, tr.o.center_y -= y0; /* NAN stays NAN */
  long total = (long)lrint(vid_reader_duration(rd) * tr.fps);
  long every = o->debug_frames > 0 && total > 0 ? (total + o->debug_frames - 1) / o->debug_frames : 1 << 30;
  int lost_left = DEBUG_LOST_FRAMES;
  size_t cap = 0;
  vid_frame f;
  int got;
  while (!status && (got = vid_reader_next(rd, &f)) == 1) {
    vid_image im = {.p = f.luma + (size_t)y0 * (size_t)f.stride + (size_t)x0, .w = cw, .h = ch,
                    .stride = f.stride};
    if (!(status = grow(ctx, r, &cap))) {
      r->n++;
      status = track_frame(&tr, &im, &f, r);
    }
    if (!status && want_debug(&tr, r, f.index, every, &lost_left)) status = write_debug(&tr, &im, &f, r);
    if (o->progress) o->progress(o->progress_user, f.index + 1, total);
  }
  if (!status && got < 0) status = got;
  r->rim.cx += x0, r->rim.cy += y0;
  r->race_r_px = tr.race.r_px;
  r->marker_r_px = tr.marker.r_px;
  r->ball_d_px = tr.race.size_px;
  free(tr.race.p);
  free(tr.marker.p);
  vid_reader_destroy(rd);
  if (status) vid_track_result_free(r);
  return status;
}

void vid_track_result_free(vid_track_result *r) {
  if (!r) return;
  free(r->t);
  free(r->rotor);
  for (int k = 0; k < AB_MAX_BALLS; k++) free(r->ball[k]);
  memset(r, 0, sizeof *r);
}
