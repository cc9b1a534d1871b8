/* profile.c -- segments, centroids and splits on a circular profile.
 *
 * Why centroids: the image of a ball (or the marker) on its circle is
 * symmetric about its centre, and so is a motion-blurred one (the blur is a
 * box over the exposure, symmetric in time about the frame's instant), so
 * the brightness-weighted centre of the run of bright samples is the centre
 * to a fraction of a sample, whatever the blur. Touching balls are split at
 * the dip between their shaded highlights.
 */
#include "profile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SMOOTH(p, m, j) ((at(p, m, (j) - 1) + at(p, m, j) + at(p, m, (j) + 1)) / 3.0)

static double at(const double *p, size_t m, long j) {
  long mm = (long)m;
  j %= mm;
  if (j < 0) j += mm;
  double v = p[j];
  return isnan(v) ? 0 : v; /* off the image: dark */
}

/* Median of values in [0, 255] to 1/4 level, by histogram. */
static double hist_median(const double *v, size_t n, int absdiff) {
  enum { BINS = 1024 };
  size_t h[BINS] = {0}, total = 0;
  for (size_t i = 0; i < n; i++) {
    double x = absdiff ? fabs(v[(i + 1) % n] - v[i]) : v[i];
    if (isnan(x)) continue;
    long b = lrint(x * 4);
    h[b < 0 ? 0 : b >= BINS ? BINS - 1 : b]++;
    total++;
  }
  size_t acc = 0;
  for (int b = 0; b < BINS; b++)
    if ((acc += h[b]) * 2 >= total) return b / 4.0;
  return 0;
}

void vid_profile_levels(const double *p, size_t m, double contrast, double contrast_frac,
                        vid_levels *lv) {
  lv->bg = hist_median(p, m, 0);
  /* Differences of neighbours: objects change slowly on this scale, noise does not. */
  lv->noise = 1.4826 * hist_median(p, m, 1) / sqrt(2.0);
  double step = fmax(contrast_frac * contrast, 4.0 * lv->noise);
  lv->bright = lv->bg + step;
  lv->dark = lv->bg - step;
}

/* Sub-sample position where the profile crosses `level` going up from
 * below on the left (dir = +1) or on the right (dir = -1) of sample j0. */
static double crossing(const double *p, size_t m, long j0, double level, int dir, long limit) {
  long j = j0;
  if (at(p, m, j) < level) {
    for (long s = 0; s < limit && at(p, m, j) < level; s++) j += dir;
  } else {
    for (long s = 0; s < limit && at(p, m, j - dir) >= level; s++) j -= dir;
  }
  double hi = at(p, m, j), lo = at(p, m, j - dir);
  double f = hi != lo ? (level - lo) / (hi - lo) : 0.5;
  return (double)(j - dir) + dir * f;
}

static void describe(const double *p, size_t m, const vid_levels *lv, long guard, vid_segment *s) {
  s->peak = -INFINITY;
  double sw = 0, swx = 0;
  for (long j = s->i0; j <= s->i1; j++) {
    double v = SMOOTH(p, m, j), w = at(p, m, j) - lv->bg;
    if (v > s->peak) s->peak = v;
    sw += w, swx += w * (double)j;
  }
  s->centroid = sw > 0 ? swx / sw : 0.5 * (double)(s->i0 + s->i1);
  double half = lv->bg + 0.5 * (s->peak - lv->bg);
  long len = s->i1 - s->i0 + 3;
  s->lead = crossing(p, m, s->i0, half, +1, len);
  s->trail = crossing(p, m, s->i1, half, -1, len);
  s->near_dark = 0;
  for (long g = 1; g <= guard; g++)
    if (at(p, m, s->i0 - g) < lv->dark || at(p, m, s->i1 + g) < lv->dark) s->near_dark = 1;
}

int vid_profile_segments(const double *p, size_t m, const vid_levels *lv, long guard,
                         vid_segment *out, int max) {
  long mm = (long)m, start = -1;
  for (long j = 0; j < mm && start < 0; j++)
    if (at(p, m, j) < lv->bright) start = j;
  if (start < 0) return 0;
  int n = 0;
  long j = start + 1;
  while (j <= start + mm && n < max) {
    if (at(p, m, j) < lv->bright) {
      j++;
      continue;
    }
    vid_segment s = {.i0 = j};
    while (j <= start + mm && at(p, m, j) >= lv->bright) j++;
    s.i1 = j - 1;
    if (s.i0 >= mm) s.i0 -= mm, s.i1 -= mm;
    describe(p, m, lv, guard, &s);
    out[n++] = s;
  }
  return n;
}

double vid_profile_width(const double *p, size_t m, const vid_levels *lv, double a, double b) {
  long ja = (long)floor(a), jb = (long)ceil(b);
  double peak = -INFINITY;
  long jp = ja;
  for (long j = ja; j <= jb; j++)
    if (SMOOTH(p, m, j) > peak) peak = SMOOTH(p, m, j), jp = j;
  double half = lv->bg + 0.5 * (peak - lv->bg);
  long len = jb - ja + 3;
  /* outward from the peak to the half-height on each side */
  long l = jp, r = jp;
  while (l > ja - len && at(p, m, l - 1) >= half) l--;
  while (r < jb + len && at(p, m, r + 1) >= half) r++;
  double lo = at(p, m, l - 1), hi = at(p, m, l), ro = at(p, m, r + 1), rh = at(p, m, r);
  double left = (double)(l - 1) + (hi != lo ? (half - lo) / (hi - lo) : 0.5);
  double right = (double)r + (rh != ro ? (rh - half) / (rh - ro) : 0.5);
  return right - left;
}

typedef struct peak {
  long j;
  double v;
} peak;

int vid_profile_split(const double *p, size_t m, const vid_levels *lv, const vid_segment *s, int k,
                      double min_dip, double *centres) {
  peak pk[VID_MAX_SEGMENTS];
  int n = 0;
  for (long j = s->i0; j <= s->i1 && n < VID_MAX_SEGMENTS; j++) {
    double v = SMOOTH(p, m, j);
    if (v > SMOOTH(p, m, j - 1) && v >= SMOOTH(p, m, j + 1)) pk[n++] = (peak){j, v};
  }
  /* Merge the least prominent neighbours until k maxima, each separated by
   * a dip of at least min_dip, remain. */
  for (;;) {
    int worst = -1;
    double worst_prom = INFINITY;
    for (int i = 0; i + 1 < n; i++) {
      double dip = INFINITY;
      for (long j = pk[i].j; j <= pk[i + 1].j; j++) dip = fmin(dip, SMOOTH(p, m, j));
      double prom = fmin(pk[i].v, pk[i + 1].v) - dip;
      if (prom < worst_prom) worst_prom = prom, worst = i;
    }
    if (worst < 0 || (n <= k && worst_prom >= min_dip)) break;
    int drop = pk[worst].v < pk[worst + 1].v ? worst : worst + 1;
    memmove(pk + drop, pk + drop + 1, (size_t)(n - drop - 1) * sizeof *pk);
    n--;
  }
  if (n != k) return -1;
  long from = s->i0;
  for (int i = 0; i < k; i++) {
    long to = s->i1;
    if (i + 1 < k) { /* the dip between maxima i and i + 1 */
      double dip = INFINITY;
      for (long j = pk[i].j; j <= pk[i + 1].j; j++)
        if (SMOOTH(p, m, j) < dip) dip = SMOOTH(p, m, j), to = j;
    }
    double sw = 0, swx = 0;
    for (long j = from; j <= to; j++) {
      /* the dip sample is shared by both neighbours */
      double w = (at(p, m, j) - lv->bg) * ((j == from && i > 0) || (j == to && i + 1 < k) ? 0.5 : 1);
      if (w > 0) sw += w, swx += w * (double)j;
    }
    centres[i] = sw > 0 ? swx / sw : 0.5 * (double)(from + to);
    from = to;
  }
  return 0;
}

/* ---- template fit of a blurred group ------------------------------------ */

static double lerp_at(const double *p, size_t m, double x) {
  long j = (long)floor(x);
  double f = x - (double)j;
  return (1 - f) * at(p, m, j) + f * at(p, m, j + 1);
}

void vid_template_take(const double *p, size_t m, const vid_levels *lv, double c, int side, int half,
                       vid_template *tp) {
  if (half > (VID_MAX_TEMPLATE - 1) / 2) half = (VID_MAX_TEMPLATE - 1) / 2;
  tp->half = half;
  for (int u = 0; u <= half; u++) {
    double v = fmax(lerp_at(p, m, c + side * u) - lv->bg, 0);
    tp->t[half + u] = tp->t[half - u] = v;
  }
}

/* Template blurred by a box of 2q + 1 samples, centred: out[u + half + q]
 * (running sums: linear in the template's length whatever q). */
static int blur_template(const vid_template *tp, int q, double *out) {
  int n = 2 * (tp->half + q) + 1, len = 2 * tp->half + 1;
  double run = 0;
  for (int i = 0; i < n; i++) {
    /* window over tp->t[i - 2q .. i] */
    if (i < len) run += tp->t[i];
    if (i - 2 * q - 1 >= 0 && i - 2 * q - 1 < len) run -= tp->t[i - 2 * q - 1];
    out[i] = run / (2 * q + 1);
  }
  return n;
}

/* Sum of squared residuals of k copies of the blurred template tb (n
 * samples, centred) spaced sp about centre c, against win[0 .. len - 1] (the
 * profile minus its background from sample a on). Each copy's offset has the
 * same fraction at every sample, so it is one interpolation weight. */
static double group_sse(const double *win, long len, long a, const double *tb, int n, int k, double c,
                        double sp, double *model) {
  for (long t = 0; t < len; t++) model[t] = 0;
  for (int i = 0; i < k; i++) {
    double u0 = (double)a - (c + (i - 0.5 * (k - 1)) * sp) + 0.5 * (n - 1);
    long j0 = (long)floor(u0);
    double f = u0 - (double)j0;
    long t_lo = j0 < 0 ? -j0 : 0, t_hi = (n - 2) - j0; /* need 0 <= j0 + t, j0 + t + 1 <= n - 1 */
    if (t_hi > len - 1) t_hi = len - 1;
    for (long t = t_lo; t <= t_hi; t++) model[t] += (1 - f) * tb[j0 + t] + f * tb[j0 + t + 1];
  }
  double sse = 0;
  for (long t = 0; t < len; t++) {
    double r = win[t] - model[t];
    sse += r * r;
  }
  return sse;
}

#define MAX_WINDOW 4096

typedef struct group_fit {
  long a, len;                 /* samples compared: a .. a + len - 1 */
  double win[MAX_WINDOW];      /* the profile there, minus the background */
  double model[MAX_WINDOW];
  int k;
  double c;       /* the run's centroid: the group's centre */
  const vid_template *tp;
  double tb[2 * (VID_MAX_TEMPLATE + 128) + 1];
  int n, q;       /* blurred template and its blur */
} group_fit;

static double fit_sse(group_fit *g, int q, double sp) {
  if (q != g->q) g->n = blur_template(g->tp, g->q = q, g->tb);
  return group_sse(g->win, g->len, g->a, g->tb, g->n, g->k, g->c, sp, g->model);
}

/* The search: every blur (in steps of an eighth), the spacing every 2
 * samples; then every half sample at the best blur and its neighbours; then
 * a parabola through the best spacing's neighbours. */
static int fit_spacing(group_fit *g, double w, int qmax, double *centres) {
  double s_lo = 0.5 * g->tp->half, s_hi = w > s_lo ? w : s_lo + 1;
  double best = INFINITY, best_s = NAN;
  int best_q = 0;
  for (int q = 0; q <= qmax; q += 1 + q / 8)
    for (double sp = s_lo; sp <= s_hi; sp += 2.0) {
      double e = fit_sse(g, q, sp);
      if (e < best) best = e, best_s = sp, best_q = q;
    }
  if (isnan(best_s)) return -1;
  int q0 = best_q, dq = 1 + q0 / 8;
  double s0 = best_s;
  for (int q = q0 - dq < 0 ? 0 : q0 - dq; q <= q0 + dq && q <= qmax; q++)
    for (double sp = s0 - 2; sp <= s0 + 2; sp += 0.5) {
      double e = fit_sse(g, q, sp);
      if (e < best) best = e, best_s = sp, best_q = q;
    }
  double em = fit_sse(g, best_q, best_s - 0.5), e0 = fit_sse(g, best_q, best_s),
         ep = fit_sse(g, best_q, best_s + 0.5);
  double den = em - 2 * e0 + ep, off = den > 0 ? 0.25 * (em - ep) / den : 0;
  if (fabs(off) > 0.5) off = 0;
  double sp = best_s + off;
  for (int i = 0; i < g->k; i++) centres[i] = g->c + (i - 0.5 * (g->k - 1)) * sp;
  return 0;
}

int vid_profile_fit_group(const double *p, size_t m, const vid_levels *lv, const vid_segment *s,
                          int k, const vid_template *tp, double *centres) {
  double w = s->trail - s->lead;
  int qmax = (int)ceil(0.5 * w);
  if (qmax > 128) qmax = 128;
  long a = s->i0 - tp->half - qmax / 2, len = s->i1 + tp->half + qmax / 2 - a + 1;
  if (len > MAX_WINDOW) return -1;
  group_fit *g = malloc(sizeof *g); /* 70 kB: not on the stack */
  if (!g) return -1;
  g->a = a, g->len = len, g->k = k, g->c = s->centroid, g->tp = tp, g->q = -1;
  for (long t = 0; t < len; t++) g->win[t] = at(p, m, a + t) - lv->bg;
  int rc = fit_spacing(g, w, qmax, centres);
  free(g);
  return rc;
}
