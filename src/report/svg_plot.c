/* svg_plot.c -- the plot handle: plots and stacked figures rendered to SVG
 * text. This file holds the plot state (series, annotations, ranges); the
 * rest of the renderer is split along its steps, listed in svg_impl.h.
 *
 * A plot owns copies of its series and annotations; rendering is a pure
 * function of that state: layout (margins sized from label widths), axes
 * (range, nice ticks, labels), then layers back to front: bands, grid,
 * series (clipped to the plot area), vlines, markers, frame, tick labels,
 * legend (above the plot, so it never covers data), colour bar (right).
 *
 * Invariants: every number in the output goes through put_px() or a tick
 * label formatter whose decimal point is forced to '.', so bytes do not
 * depend on the locale; element ids are hashes of content and geometry, so
 * several SVGs inlined in one page do not clash and equal ids mean equal
 * definitions.  Pixel units are CSS px; y grows downwards.
 */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "svg_impl.h"

/* Okabe-Ito, reordered so the first colours are the most distinct. */
static const char *const PALETTE[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                      "#E69F00", "#56B4E9", "#000000"};
#define NPAL (sizeof PALETTE / sizeof PALETTE[0])

/* Copy of s; *fail set on out-of-memory (NULL in, NULL out is fine). */
char *svg_dup_str(const char *s, int *fail) {
  if (!s) return NULL;
  char *d = malloc(strlen(s) + 1);
  if (!d)
    *fail = 1;
  else
    strcpy(d, s);
  return d;
}

static double *dup_dbl(const double *v, size_t n, int *fail) {
  if (!v || n == 0) return NULL;
  double *d = malloc(n * sizeof *d);
  if (!d)
    *fail = 1;
  else
    memcpy(d, v, n * sizeof *d);
  return d;
}

rp_plot *rp_plot_create(const char *title, const char *xlabel, const char *ylabel) {
  rp_plot *p = calloc(1, sizeof *p);
  if (!p) return NULL;
  int fail = 0;
  p->title = svg_dup_str(title, &fail);
  p->xlabel = svg_dup_str(xlabel, &fail);
  p->ylabel = svg_dup_str(ylabel, &fail);
  p->w = 720;
  p->h = 360;
  if (fail) {
    rp_plot_destroy(p);
    return NULL;
  }
  return p;
}

void rp_plot_destroy(rp_plot *p) {
  if (!p) return;
  for (size_t i = 0; i < p->ns; i++) {
    series *s = &p->s[i];
    free(s->label), free(s->color), free(s->cblabel), free(s->x), free(s->y), free(s->v);
  }
  for (size_t i = 0; i < p->na; i++) free(p->a[i].text), free(p->a[i].color);
  free(p->s), free(p->a), free(p->title), free(p->xlabel), free(p->ylabel);
  free(p);
}

void rp_plot_set_size(rp_plot *p, int width_px, int height_px) {
  if (!p) return;
  p->w = width_px < 160 ? 160 : width_px > 20000 ? 20000 : width_px;
  p->h = height_px < 120 ? 120 : height_px > 20000 ? 20000 : height_px;
}

void rp_plot_set_log(rp_plot *p, int xlog, int ylog) {
  if (!p) return;
  p->xlog = xlog != 0;
  p->ylog = ylog != 0;
}

void rp_plot_set_xrange(rp_plot *p, double lo, double hi) {
  if (!p || !isfinite(lo) || !isfinite(hi) || !(lo < hi)) return;
  p->xfix = 1, p->xlo = lo, p->xhi = hi;
}

void rp_plot_set_yrange(rp_plot *p, double lo, double hi) {
  if (!p || !isfinite(lo) || !isfinite(hi) || !(lo < hi)) return;
  p->yfix = 1, p->ylo = lo, p->yhi = hi;
}

static int add_series(rp_plot *p, series s, const char *label, const char *color,
                      const char *cblabel, const double *x, const double *y, const double *v) {
  if (!p || (s.n && (!x || !y || (s.kind == S_CPOINTS && !v)))) return -1;
  if (s.n > SIZE_MAX / sizeof(double)) return -1;
  int fail = 0;
  int own_color = !color && s.kind != S_CPOINTS;
  s.label = svg_dup_str(label, &fail);
  s.color = svg_dup_str(own_color ? PALETTE[p->ncolor % NPAL] : color, &fail);
  s.cblabel = svg_dup_str(cblabel, &fail);
  s.x = dup_dbl(x, s.n, &fail);
  s.y = dup_dbl(y, s.n, &fail);
  s.v = s.kind == S_CPOINTS ? dup_dbl(v, s.n, &fail) : NULL;
  series *t = fail ? NULL : realloc(p->s, (p->ns + 1) * sizeof *t);
  if (!t) {
    free(s.label), free(s.color), free(s.cblabel), free(s.x), free(s.y), free(s.v);
    return -1;
  }
  p->s = t;
  p->s[p->ns++] = s;
  if (own_color) p->ncolor++;
  return 0;
}

int rp_plot_add_line(rp_plot *p, const char *label, size_t n, const double *x, const double *y,
                     const char *color, int dashed) {
  series s = {.kind = S_LINE, .dashed = dashed != 0, .n = n};
  return add_series(p, s, label, color, NULL, x, y, NULL);
}

int rp_plot_add_points(rp_plot *p, const char *label, size_t n, const double *x, const double *y,
                       const char *color, double radius_px) {
  series s = {.kind = S_POINTS, .n = n, .r = radius_px > 0 ? radius_px : 3};
  return add_series(p, s, label, color, NULL, x, y, NULL);
}

int rp_plot_add_colored_points(rp_plot *p, const char *label, size_t n, const double *x,
                               const double *y, const double *value, const char *colorbar_label,
                               double radius_px) {
  series s = {.kind = S_CPOINTS, .n = n, .r = radius_px > 0 ? radius_px : 3.5};
  return add_series(p, s, label, NULL, colorbar_label, x, y, value);
}

static int add_annot(rp_plot *p, annot a, const char *text, const char *color) {
  if (!p || !isfinite(a.x0) || !isfinite(a.x1) || !isfinite(a.y)) return -1;
  int fail = 0;
  a.text = svg_dup_str(text, &fail);
  a.color = svg_dup_str(color, &fail);
  annot *t = fail ? NULL : realloc(p->a, (p->na + 1) * sizeof *t);
  if (!t) {
    free(a.text), free(a.color);
    return -1;
  }
  p->a = t;
  p->a[p->na++] = a;
  return 0;
}

int rp_plot_add_marker(rp_plot *p, double x, double y, const char *text, const char *color) {
  annot a = {.kind = A_MARKER, .x0 = x, .x1 = x, .y = y};
  return add_annot(p, a, text, color ? color : "#B2182B");
}

int rp_plot_add_vline(rp_plot *p, double x, const char *text) {
  annot a = {.kind = A_VLINE, .x0 = x, .x1 = x};
  return add_annot(p, a, text, "#555555");
}

int rp_plot_add_band(rp_plot *p, double x0, double x1, const char *text, const char *color) {
  annot a = {.kind = A_BAND, .x0 = fmin(x0, x1), .x1 = fmax(x0, x1)};
  return add_annot(p, a, text, color ? color : "#E69F00");
}
