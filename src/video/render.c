/* render.c -- simulate, draw, blur, add noise, encode.
 *
 * Times: frame i is shown at t_i = i / fps; with an exposure e it integrates
 * light over [t_i - e/2, t_i + e/2], sampled at K instants. The simulation
 * starts at rest at t = 0, so instants before 0 take the state at 0. All
 * instants (and the t_i themselves, for the truth) go into one increasing
 * output grid for a single simulation.
 */
#include "render.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"

/* Blur steps of at most this many pixels along the fastest-moving circle
 * look continuous; at most this many instants per frame. */
#define BLUR_STEP_PX 0.5
#define MAX_SUBFRAMES 64

typedef struct grid {
  size_t n_frames;
  int k;              /* instants per frame */
  size_t n;           /* output times */
  double *t;          /* output times, increasing, t[0] = 0 */
  size_t *sub;        /* n_frames * k: grid index of instant j of frame i */
  size_t *mid;        /* n_frames: grid index of t_i */
} grid;

static void grid_free(grid *g) {
  free(g->t);
  free(g->sub);
  free(g->mid);
}

/* Append time s to the grid (clamped at 0, merged with an equal last time). */
static size_t grid_add(grid *g, double s) {
  if (s <= 0) return 0;
  if (s > g->t[g->n - 1] + 1e-12) g->t[g->n++] = s;
  return g->n - 1;
}

static int grid_build(ab_ctx *ctx, grid *g, double end_s, double fps, double exposure_s, int k) {
  g->n_frames = (size_t)floor(end_s * fps + 1e-9) + 1;
  g->k = k;
  g->t = malloc(g->n_frames * (size_t)(k + 1) * sizeof *g->t);
  g->sub = malloc(g->n_frames * (size_t)k * sizeof *g->sub);
  g->mid = malloc(g->n_frames * sizeof *g->mid);
  if (!g->t || !g->sub || !g->mid) return ab_fail(ctx, AB_ERR_NOMEM, "render: %zu frames", g->n_frames);
  g->t[0] = 0;
  g->n = 1;
  for (size_t i = 0; i < g->n_frames; i++) {
    double ti = (double)i / fps;
    int mid_done = 0;
    for (int j = 0; j < k; j++) {
      double s = k == 1 ? ti : ti + exposure_s * ((j + 0.5) / k - 0.5);
      if (!mid_done && s >= ti) {
        g->mid[i] = grid_add(g, ti);
        mid_done = 1;
      }
      g->sub[i * (size_t)k + (size_t)j] = grid_add(g, s);
    }
    if (!mid_done) g->mid[i] = grid_add(g, ti);
  }
  return AB_OK;
}

/* Instants per frame: enough that the fastest point (a ball at 1.3 x the
 * nominal speed on the race) moves at most BLUR_STEP_PX between them. */
static int subframes(const ab_design *d, const vid_scene *s, double exposure_s) {
  if (!(exposure_s > 0)) return 1;
  double w = NAN;
  ab_design_get_number(NULL, d, "drive.nominal_rad_s", &w);
  double px = 1.3 * fabs(w) * exposure_s * s->race_r_px;
  int k = (int)ceil(px / BLUR_STEP_PX);
  return k < 2 ? 2 : k > MAX_SUBFRAMES ? MAX_SUBFRAMES : k;
}

static int run_sim(ab_ctx *ctx, const ab_design *d, const grid *g, ab_sim **sim) {
  int status = ab_sim_create(ctx, d, sim);
  if (!status) status = ab_sim_set_output_times(*sim, g->n, g->t);
  if (!status) status = ab_sim_run(*sim);
  return status;
}

static void pose_at(const ab_sim *sim, int n_balls, size_t i, vid_pose *p) {
  const double *phi = ab_sim_column(sim, AB_COL_ROTOR_ANGLE);
  p->x_m = ab_sim_column(sim, AB_COL_X)[i];
  p->y_m = ab_sim_column(sim, AB_COL_Y)[i];
  p->rotor_rad = phi[i];
  for (int k = 0; k < n_balls; k++) p->ball_rad[k] = phi[i] + ab_sim_ball_psi(sim, k)[i];
}

/* Where the moving layer can differ from the base in one frame: for each
 * object the box it sweeps over the exposure, and the occluder's (it is
 * drawn over the balls). Only these pixels are redrawn and averaged, so a
 * blurred frame costs little more than a sharp one. */
#define MAX_BOXES (2 + AB_MAX_BALLS)
#define BOX_MARGIN_PX 2

typedef struct box {
  double x0, y0, x1, y1; /* pixels */
} box;

typedef struct span {
  int y, x0, x1; /* pixels [x0, x1) of row y */
} span;

typedef struct canvas {
  int stride;            /* bytes per row */
  size_t bytes;
  uint8_t *img;          /* one instant */
  uint8_t *base;         /* the layer that stays put within an exposure */
  uint16_t *sum;         /* sum over the instants, per byte (64 x 255 fits) */
  span *spans;           /* height x MAX_BOXES */
  gsl_rng *rng;
} canvas;

static void box_add(box *b, double x, double y, double r) {
  b->x0 = fmin(b->x0, x - r), b->x1 = fmax(b->x1, x + r);
  b->y0 = fmin(b->y0, y - r), b->y1 = fmax(b->y1, y + r);
}

static int moving_boxes(const vid_scene *sc, const ab_sim *sim, const grid *g, size_t i, box *b) {
  int n = 1 + sc->n_balls;
  for (int k = 0; k < n; k++) b[k] = (box){INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (int j = 0; j < g->k; j++) {
    vid_pose p;
    pose_at(sim, sc->n_balls, g->sub[i * (size_t)g->k + (size_t)j], &p);
    double x = sc->cx + p.x_m * sc->px_per_m, y = sc->cy - p.y_m * sc->px_per_m;
    box_add(&b[0], x + sc->marker_r_px * cos(p.rotor_rad), y - sc->marker_r_px * sin(p.rotor_rad),
            0.5 * sc->marker_d_px + BOX_MARGIN_PX);
    for (int k = 0; k < sc->n_balls; k++)
      box_add(&b[1 + k], x + sc->race_r_px * cos(p.ball_rad[k]), y - sc->race_r_px * sin(p.ball_rad[k]),
              0.5 * sc->ball_d_px + BOX_MARGIN_PX);
  }
  if (isfinite(sc->occluder_rad)) { /* the whole bar, from inside the race to the image edge */
    box *o = &b[n++];
    *o = (box){INFINITY, INFINITY, -INFINITY, -INFINITY};
    double c = cos(sc->occluder_rad), s = -sin(sc->occluder_rad);
    double r0 = sc->race_r_px - sc->race_half_px - 0.3 * sc->ball_d_px, r1 = sc->width + sc->height;
    box_add(o, sc->cx + r0 * c, sc->cy + r0 * s, 0.5 * sc->occluder_w_px + BOX_MARGIN_PX);
    box_add(o, sc->cx + r1 * c, sc->cy + r1 * s, 0.5 * sc->occluder_w_px + BOX_MARGIN_PX);
  }
  return n;
}

/* The boxes as merged runs of pixels, row by row, clipped to the image. */
static size_t make_spans(const box *b, int nb, int width, int height, span *out) {
  size_t n = 0;
  for (int y = 0; y < height; y++) {
    int lo[MAX_BOXES], hi[MAX_BOXES], m = 0;
    for (int k = 0; k < nb; k++) {
      if (!(y >= floor(b[k].y0) && y < ceil(b[k].y1))) continue;
      int x0 = (int)fmax(0, floor(b[k].x0)), x1 = (int)fmin(width, ceil(b[k].x1));
      if (x1 <= x0) continue;
      int j = m++;
      for (; j > 0 && lo[j - 1] > x0; j--) lo[j] = lo[j - 1], hi[j] = hi[j - 1];
      lo[j] = x0, hi[j] = x1;
    }
    for (int j = 0; j < m; j++) {
      if (n > 0 && out[n - 1].y == y && lo[j] <= out[n - 1].x1) {
        if (hi[j] > out[n - 1].x1) out[n - 1].x1 = hi[j];
      } else {
        out[n++] = (span){y, lo[j], hi[j]};
      }
    }
  }
  return n;
}

/* The K instants of frame i averaged over the base, into c->img. */
static int blur_frame(ab_ctx *ctx, const vid_scene *sc, const ab_sim *sim, const grid *g, size_t i,
                      canvas *c) {
  box b[MAX_BOXES];
  size_t ns = make_spans(b, moving_boxes(sc, sim, g, i, b), sc->width, sc->height, c->spans);
  vid_pose p;
  pose_at(sim, sc->n_balls, g->mid[i], &p);
  int status = vid_draw_base(ctx, sc, &p, c->base, c->stride);
  memcpy(c->img, c->base, c->bytes);
  for (size_t s = 0; s < ns; s++) {
    size_t off = (size_t)c->spans[s].y * (size_t)c->stride + 4 * (size_t)c->spans[s].x0;
    memset(c->sum + off, 0, 4 * (size_t)(c->spans[s].x1 - c->spans[s].x0) * sizeof *c->sum);
  }
  for (int j = 0; j < g->k && !status; j++) {
    pose_at(sim, sc->n_balls, g->sub[i * (size_t)g->k + (size_t)j], &p);
    status = vid_draw_moving(ctx, sc, &p, c->img, c->stride);
    for (size_t s = 0; s < ns; s++) {
      size_t off = (size_t)c->spans[s].y * (size_t)c->stride + 4 * (size_t)c->spans[s].x0;
      size_t len = 4 * (size_t)(c->spans[s].x1 - c->spans[s].x0);
      for (size_t q = off; q < off + len; q++) c->sum[q] = (uint16_t)(c->sum[q] + c->img[q]);
      memcpy(c->img + off, c->base + off, len); /* ready for the next instant */
    }
  }
  unsigned half = (unsigned)g->k / 2;
  for (size_t s = 0; s < ns; s++) {
    size_t off = (size_t)c->spans[s].y * (size_t)c->stride + 4 * (size_t)c->spans[s].x0;
    size_t len = 4 * (size_t)(c->spans[s].x1 - c->spans[s].x0);
    for (size_t q = off; q < off + len; q++) c->img[q] = (uint8_t)((c->sum[q] + half) / (unsigned)g->k);
  }
  return status;
}

/* Frame i into c->img, with noise. */
static int draw_frame(ab_ctx *ctx, const vid_scene *sc, const vid_render_opts *o, const ab_sim *sim,
                      const grid *g, size_t i, canvas *c) {
  vid_pose p;
  int status;
  if (g->k == 1) {
    pose_at(sim, sc->n_balls, g->sub[i], &p);
    status = vid_draw_pose(ctx, sc, &p, c->img, c->stride);
  } else {
    status = blur_frame(ctx, sc, sim, g, i, c);
  }
  if (status) return status;
  if (o->noise_grey > 0) {
    /* One draw per pixel on all three channels: noise in brightness. */
    for (int y = 0; y < sc->height; y++) {
      uint8_t *row = c->img + (size_t)y * (size_t)c->stride;
      for (int x = 0; x < sc->width; x++) {
        double e = gsl_ran_gaussian_ziggurat(c->rng, o->noise_grey);
        for (int ch = 0; ch < 3; ch++) {
          double v = row[4 * x + ch] + e;
          row[4 * x + ch] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : lrint(v));
        }
      }
    }
  }
  return AB_OK;
}

static int open_video(ab_ctx *ctx, const ab_design *d, const vid_render_opts *o, const char *path,
                      vid_writer **w) {
  char fps[32], exposure[32], noise[32], seed[32];
  snprintf(fps, sizeof fps, "%g", o->fps);
  snprintf(exposure, sizeof exposure, "%g", o->exposure_s);
  snprintf(noise, sizeof noise, "%g", o->noise_grey);
  snprintf(seed, sizeof seed, "%lu", o->seed);
  const char *keys[] = {"title", "made_by", "design", "synthetic", "fps", "exposure_s",
                        "noise_grey", "seed"};
  const char *values[] = {"autobal render", o->command ? o->command : "autobal render",
                          ab_design_path(d), "true", fps, exposure, noise, seed};
  vid_writer_opts wo = {.width = o->width, .height = o->height, .fps = o->fps, .codec = o->codec,
                        .crf = o->crf, .n_meta = sizeof keys / sizeof keys[0],
                        .meta_keys = keys, .meta_values = values};
  return vid_writer_open(ctx, path, &wo, w);
}

static int keep_truth(ab_ctx *ctx, const ab_sim *sim, const grid *g, double fps, vid_truth *tr) {
  tr->n = g->n_frames;
  tr->t = malloc(tr->n * sizeof *tr->t);
  tr->rotor = malloc(tr->n * sizeof *tr->rotor);
  int oom = !tr->t || !tr->rotor;
  for (int k = 0; k < tr->n_balls; k++) oom |= !(tr->ball[k] = malloc(tr->n * sizeof *tr->ball[k]));
  if (oom) return ab_fail(ctx, AB_ERR_NOMEM, "render: truth");
  for (size_t i = 0; i < tr->n; i++) {
    vid_pose p;
    pose_at(sim, tr->n_balls, g->mid[i], &p);
    tr->t[i] = (double)i / fps;
    tr->rotor[i] = p.rotor_rad;
    for (int k = 0; k < tr->n_balls; k++) tr->ball[k][i] = p.ball_rad[k];
  }
  return ab_sim_metrics(sim, &tr->metrics);
}

static int encode_all(ab_ctx *ctx, const vid_render_opts *o, const vid_scene *sc, const ab_sim *sim,
                      const grid *g, vid_writer *w) {
  canvas c = {.stride = 4 * sc->width};
  c.bytes = (size_t)c.stride * (size_t)sc->height;
  c.img = malloc(c.bytes);
  c.sum = g->k > 1 ? malloc(c.bytes * sizeof *c.sum) : NULL;
  c.base = g->k > 1 ? malloc(c.bytes) : NULL;
  c.spans = g->k > 1 ? malloc((size_t)sc->height * MAX_BOXES * sizeof *c.spans) : NULL;
  c.rng = gsl_rng_alloc(gsl_rng_mt19937);
  int status = (!c.img || (g->k > 1 && (!c.sum || !c.base || !c.spans)) || !c.rng)
                   ? ab_fail(ctx, AB_ERR_NOMEM, "render: image")
                   : AB_OK;
  if (c.rng) gsl_rng_set(c.rng, o->seed);
  for (size_t i = 0; i < g->n_frames && !status; i++) {
    status = draw_frame(ctx, sc, o, sim, g, i, &c);
    if (!status) status = vid_writer_put(w, c.img, c.stride, (double)i / o->fps);
    if (o->progress) o->progress(o->progress_user, (long)i + 1, (long)g->n_frames);
  }
  free(c.img);
  free(c.base);
  free(c.sum);
  free(c.spans);
  gsl_rng_free(c.rng);
  return status;
}

int vid_render(ab_ctx *ctx, const ab_design *d, const vid_render_opts *o, const char *video_path,
               vid_truth *truth) {
  memset(truth, 0, sizeof *truth);
  if (!(o->fps > 0) || !(o->exposure_s >= 0 && o->exposure_s < 1.0 / o->fps) || !(o->noise_grey >= 0))
    return ab_fail(ctx, AB_ERR_ARG, "render: need fps > 0, 0 <= exposure < 1/fps, noise >= 0");
  int status = vid_scene_from_design(ctx, d, o->width, o->height, &truth->scene);
  if (status) return status;
  truth->scene.occluder_rad = o->occluder_rad;
  truth->n_balls = truth->scene.n_balls;
  double end_s = NAN;
  ab_design_get_number(ctx, d, "drive.end_s", &end_s);
  grid g = {0};
  ab_sim *sim = NULL;
  vid_writer *w = NULL;
  truth->subframes = subframes(d, &truth->scene, o->exposure_s);
  status = grid_build(ctx, &g, end_s, o->fps, o->exposure_s, truth->subframes);
  if (!status) status = run_sim(ctx, d, &g, &sim);
  if (!status) status = open_video(ctx, d, o, video_path, &w);
  if (!status) status = encode_all(ctx, o, &truth->scene, sim, &g, w);
  if (!status) status = vid_writer_finish(w);
  if (!status) status = keep_truth(ctx, sim, &g, o->fps, truth);
  vid_writer_destroy(w);
  ab_sim_destroy(sim);
  grid_free(&g);
  if (status) vid_truth_free(truth);
  return status;
}

void vid_truth_free(vid_truth *t) {
  if (!t) return;
  free(t->t);
  free(t->rotor);
  for (int k = 0; k < AB_MAX_BALLS; k++) free(t->ball[k]);
  memset(t, 0, sizeof *t);
}
