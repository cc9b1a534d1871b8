/* circle.c -- the rotor disc's rim: found once, followed every frame.
 *
 * Finding: Otsu's threshold splits the image into two classes; the largest
 * connected region that does not reach across the whole image is the disc
 * (the background always does). From its centroid 180 rays look for the
 * outermost crossing out of the disc's class; each crossing is refined to
 * the strongest gradient nearby and the points get a robust circle fit. Two
 * rounds, the second from the fitted centre, make the centroid's bias (balls,
 * an occluding bar) irrelevant.
 */
#include "circle.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define N_RAYS 180
#define RAY_STEP_PX 0.5
#define MAX_RAY 4096

double vid_sample(const vid_image *im, double x, double y) {
  double fx = x - 0.5, fy = y - 0.5;
  if (!(fx >= 0 && fy >= 0 && fx <= im->w - 1 && fy <= im->h - 1)) return NAN;
  int ix = (int)fx, iy = (int)fy;
  if (ix > im->w - 2) ix = im->w - 2;
  if (iy > im->h - 2) iy = im->h - 2;
  double ax = fx - ix, ay = fy - iy;
  const uint8_t *p = im->p + (size_t)iy * (size_t)im->stride + ix;
  double top = p[0] + ax * (p[1] - p[0]);
  double bot = p[im->stride] + ax * (p[im->stride + 1] - p[im->stride]);
  return top + ay * (bot - top);
}

void vid_circle_profile(const vid_image *im, double cx, double cy, double r, double band_px,
                        size_t m, double *out) {
  double dr[3] = {-band_px, 0, band_px};
  int nr = band_px > 0 ? 3 : 1;
  for (size_t j = 0; j < m; j++) {
    double a = 2.0 * M_PI * (double)j / (double)m, c = cos(a), s = sin(a), sum = 0;
    for (int k = 0; k < nr; k++) {
      double rr = r + dr[nr == 1 ? 1 : k];
      sum += vid_sample(im, cx + rr * c, cy - rr * s);
    }
    out[j] = sum / nr;
  }
}

/* ---- circle fit ---------------------------------------------------------- */

/* Kasa fit: x^2 + y^2 + D x + E y + F = 0 in least squares, on points with
 * keep[i]; coordinates relative to their mean for conditioning. */
static int kasa(size_t n, const double *x, const double *y, const char *keep, vid_circle *c) {
  double mx = 0, my = 0;
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (keep[i]) mx += x[i], my += y[i], m++;
  if (m < 5) return -1;
  mx /= (double)m, my /= (double)m;
  double suu = 0, svv = 0, suv = 0, suuu = 0, svvv = 0, suvv = 0, svuu = 0;
  for (size_t i = 0; i < n; i++) {
    if (!keep[i]) continue;
    double u = x[i] - mx, v = y[i] - my;
    suu += u * u, svv += v * v, suv += u * v;
    suuu += u * u * u, svvv += v * v * v, suvv += u * v * v, svuu += v * u * u;
  }
  /* Centre (uc, vc) solves [suu suv; suv svv] [uc vc] = [(suuu+suvv)/2, (svvv+svuu)/2]. */
  double det = suu * svv - suv * suv;
  if (!(fabs(det) > 1e-12 * (suu * svv + 1e-300))) return -1;
  double b1 = 0.5 * (suuu + suvv), b2 = 0.5 * (svvv + svuu);
  double uc = (b1 * svv - b2 * suv) / det, vc = (suu * b2 - suv * b1) / det;
  c->cx = uc + mx;
  c->cy = vc + my;
  c->r = sqrt(uc * uc + vc * vc + (suu + svv) / (double)m);
  return isfinite(c->r) ? 0 : -1;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int vid_fit_circle(size_t n, const double *x, const double *y, vid_circle *c, int *used, double *rms) {
  if (n < 5) return -1;
  char *keep = malloc(n);
  double *res = malloc(n * sizeof *res), *sorted = malloc(n * sizeof *sorted);
  int rc = (!keep || !res || !sorted) ? -1 : 0;
  if (!rc) memset(keep, 1, n);
  for (int round = 0; round < 4 && !rc; round++) {
    if ((rc = kasa(n, x, y, keep, c))) break;
    for (size_t i = 0; i < n; i++) sorted[i] = res[i] = fabs(hypot(x[i] - c->cx, y[i] - c->cy) - c->r);
    qsort(sorted, n, sizeof *sorted, cmp_double);
    /* Outliers: beyond 3 robust sigmas of the residual, at least 0.5 px. */
    double cut = fmax(3.0 * 1.4826 * sorted[n / 2], 0.5);
    for (size_t i = 0; i < n; i++) keep[i] = res[i] <= cut;
  }
  if (!rc) {
    double ss = 0;
    int m = 0;
    for (size_t i = 0; i < n; i++)
      if (keep[i]) ss += res[i] * res[i], m++;
    *used = m;
    *rms = m ? sqrt(ss / m) : INFINITY;
    if (m < 5) rc = -1;
  }
  free(keep);
  free(res);
  free(sorted);
  return rc;
}

/* ---- finding the disc ---------------------------------------------------- */

static double otsu(const vid_image *im) {
  double hist[256] = {0}, total = (double)im->w * im->h, sum = 0;
  for (int y = 0; y < im->h; y++)
    for (int x = 0; x < im->w; x++) hist[im->p[(size_t)y * (size_t)im->stride + x]]++;
  for (int i = 0; i < 256; i++) sum += i * hist[i];
  double wb = 0, sb = 0, best = -1, t = NAN;
  for (int i = 0; i < 255; i++) {
    wb += hist[i];
    sb += i * hist[i];
    double wf = total - wb;
    if (wb == 0 || wf == 0) continue;
    double mb = sb / wb, mf = (sum - sb) / wf, between = wb * wf * (mb - mf) * (mb - mf);
    if (between > best) best = between, t = i + 0.5;
  }
  return t;
}

typedef struct region {
  long area;
  double sx, sy;
  int dark;
} region;

/* Flood-fill one region of pixels on the same side of t from (x0, y0). */
static region flood(const vid_image *im, double t, int *label, int id, int *stack, int x0, int y0,
                    int *spans) {
  int dark = im->p[(size_t)y0 * (size_t)im->stride + x0] < t;
  region g = {.dark = dark};
  int minx = x0, maxx = x0, miny = y0, maxy = y0, top = 0;
  label[y0 * im->w + x0] = id;
  stack[top++] = y0 * im->w + x0;
  while (top) {
    int q = stack[--top], x = q % im->w, y = q / im->w;
    g.area++, g.sx += x + 0.5, g.sy += y + 0.5;
    minx = x < minx ? x : minx, maxx = x > maxx ? x : maxx;
    miny = y < miny ? y : miny, maxy = y > maxy ? y : maxy;
    static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; k++) {
      int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= im->w || ny >= im->h || label[ny * im->w + nx]) continue;
      if ((im->p[(size_t)ny * (size_t)im->stride + nx] < t) != dark) continue;
      label[ny * im->w + nx] = id;
      stack[top++] = ny * im->w + nx;
    }
  }
  *spans = maxx - minx >= im->w - 2 && maxy - miny >= im->h - 2;
  return g;
}

/* The largest region that does not span the image: the disc. 0 or -1. */
static int largest_region(const vid_image *im, double t, region *best) {
  size_t n = (size_t)im->w * (size_t)im->h;
  int *label = calloc(n, sizeof *label), *stack = malloc(n * sizeof *stack);
  int rc = (!label || !stack) ? -1 : 0, id = 0;
  best->area = 0;
  for (int y = 0; y < im->h && !rc; y++)
    for (int x = 0; x < im->w; x++) {
      if (label[y * im->w + x]) continue;
      int spans;
      region g = flood(im, t, label, ++id, stack, x, y, &spans);
      if (!spans && g.area > best->area) *best = g;
    }
  free(label);
  free(stack);
  return rc || best->area < 50 ? -1 : 0;
}

/* Strongest edge of the rim's polarity on the ray from (cx, cy) at angle a
 * within [r0, r1], where the grey level crosses the threshold; its radius
 * (sub-pixel: parabola through the gradient's peak) or NAN. */
static double ray_edge(const vid_image *im, const vid_rim *rim, double cx, double cy, double a,
                       double r0, double r1) {
  double v[MAX_RAY], c = cos(a), s = -sin(a), sign = rim->inside_dark ? 1 : -1;
  int n = 0;
  for (double r = r0; r <= r1 && n < MAX_RAY; r += RAY_STEP_PX) {
    double x = vid_sample(im, cx + r * c, cy + r * s);
    if (isnan(x)) break;
    v[n++] = x;
  }
  if (n < 4) return NAN;
  int best = 0;
  for (int i = 1; i < n - 1; i++)
    if (sign * (v[i + 1] - v[i]) > sign * (v[best + 1] - v[best])) best = i;
  /* A real rim: disc class a little inside, the other class a little outside. */
  int in = best - 4 < 0 ? 0 : best - 4, out = best + 5 > n - 1 ? n - 1 : best + 5;
  if (!(sign * (rim->threshold - v[in]) > 0 && sign * (v[out] - rim->threshold) > 0)) return NAN;
  double off = 0;
  if (best > 0 && best < n - 2) {
    double gm = v[best] - v[best - 1], g0 = v[best + 1] - v[best], gp = v[best + 2] - v[best + 1];
    double den = gm - 2 * g0 + gp;
    if (den != 0) off = 0.5 * (gm - gp) / den;
    if (!(fabs(off) <= 0.5)) off = 0;
  }
  return r0 + (best + 0.5 + off) * RAY_STEP_PX;
}

static int fit_rays(const vid_image *im, vid_rim *rim, double cx, double cy, double r0, double r1) {
  double x[N_RAYS], y[N_RAYS];
  size_t n = 0;
  for (int k = 0; k < N_RAYS; k++) {
    double a = 2.0 * M_PI * k / N_RAYS, r = ray_edge(im, rim, cx, cy, a, r0, r1);
    if (isnan(r)) continue;
    x[n] = cx + r * cos(a);
    y[n] = cy - r * sin(a);
    n++;
  }
  vid_circle c;
  int used;
  double rms;
  if (vid_fit_circle(n, x, y, &c, &used, &rms)) return -1;
  rim->c = c;
  rim->n_points = used;
  rim->rms_px = rms;
  return 0;
}

int vid_find_rim(const vid_image *im, const double *centre, vid_rim *rim) {
  double t = otsu(im);
  if (isnan(t)) return -1;
  region g;
  if (largest_region(im, t, &g)) return -1;
  *rim = (vid_rim){.inside_dark = g.dark, .threshold = t};
  double cx = centre ? centre[0] : g.sx / g.area, cy = centre ? centre[1] : g.sy / g.area;
  double r = sqrt(g.area / M_PI);
  /* Round 1 wide around the region's equivalent radius, round 2 close. */
  if (fit_rays(im, rim, cx, cy, 0.6 * r, 1.5 * r)) return -1;
  if (fit_rays(im, rim, centre ? cx : rim->c.cx, centre ? cy : rim->c.cy, 0.9 * rim->c.r,
               1.1 * rim->c.r))
    return -1;
  /* A rim is most of a circle of a few pixels' precision, not a scatter. */
  if (rim->n_points < N_RAYS / 3 || rim->rms_px > 1.5 || rim->c.r < 8) return -1;
  return 0;
}

int vid_refine_rim(const vid_image *im, double search_px, vid_rim *rim) {
  vid_rim next = *rim;
  if (fit_rays(im, &next, rim->c.cx, rim->c.cy, rim->c.r - search_px, rim->c.r + search_px)) return -1;
  if (next.n_points < N_RAYS / 4 || fabs(next.c.r - rim->c.r) > search_px) return -1;
  *rim = next;
  return 0;
}
