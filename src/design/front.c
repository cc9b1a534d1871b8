/* front.c -- non-dominated filter, 2-D hypervolume and knee point.
 *
 * Two objectives make all three exact and cheap: after sorting by J2 (then
 * J1, then index) a point is non-dominated iff its J1 is below every J1
 * before it, and the dominated area is a staircase of rectangles.
 */
#include "front.h"

#include <math.h>
#include <stdlib.h>

int dsg_dominates(const dsg_point *a, const dsg_point *b) {
  return a->peak_amplitude_m <= b->peak_amplitude_m && a->sync_delay_s <= b->sync_delay_s &&
         (a->peak_amplitude_m < b->peak_amplitude_m || a->sync_delay_s < b->sync_delay_s);
}

static int usable(const dsg_point *p) {
  return dsg_feasible(p) && isfinite(p->peak_amplitude_m) && isfinite(p->sync_delay_s);
}

/* qsort over indices needs the array: a small context struct per sort. */
typedef struct keyed {
  double j2, j1;
  size_t i;
} keyed;

static int by_j2(const void *pa, const void *pb) {
  const keyed *a = pa, *b = pb;
  if (a->j2 != b->j2) return a->j2 < b->j2 ? -1 : 1;
  if (a->j1 != b->j1) return a->j1 < b->j1 ? -1 : 1;
  return a->i < b->i ? -1 : a->i > b->i;
}

/* Usable points of pts (through idx, or all when idx is NULL), sorted by
 * J2, J1, index. Returns the count, (size_t)-1 out of memory; *out malloc'd. */
static size_t sorted(const dsg_point *pts, const size_t *idx, size_t m, keyed **out) {
  keyed *k = malloc((m ? m : 1) * sizeof *k);
  if (!k) return (size_t)-1;
  size_t n = 0;
  for (size_t j = 0; j < m; j++) {
    size_t i = idx ? idx[j] : j;
    if (!usable(&pts[i])) continue;
    k[n].j2 = pts[i].sync_delay_s, k[n].j1 = pts[i].peak_amplitude_m, k[n].i = i;
    n++;
  }
  qsort(k, n, sizeof *k, by_j2);
  *out = k;
  return n;
}

size_t dsg_front_filter(const dsg_point *pts, size_t n, size_t *idx) {
  keyed *k;
  size_t m = sorted(pts, NULL, n, &k);
  if (m == (size_t)-1) return m;
  size_t count = 0;
  double best_j1 = INFINITY;
  for (size_t j = 0; j < m; j++) {
    /* sorted by J2 then J1: anything not strictly below the best J1 so far
     * is dominated by (or equal to) an earlier point */
    if (k[j].j1 < best_j1) {
      idx[count++] = k[j].i;
      best_j1 = k[j].j1;
    }
  }
  free(k);
  return count;
}

double dsg_hypervolume(const dsg_point *pts, const size_t *idx, size_t m, double ref_j1,
                       double ref_j2) {
  keyed *k;
  size_t n = sorted(pts, idx, m, &k);
  if (n == (size_t)-1) return -1;
  /* staircase: walking up in J2, each new lowest J1 adds the strip from
   * its J2 to the reference J2, between its J1 and the previous lowest */
  double area = 0, best_j1 = ref_j1;
  for (size_t j = 0; j < n; j++) {
    if (!(k[j].j2 < ref_j2) || !(k[j].j1 < best_j1)) continue;
    area += (best_j1 - k[j].j1) * (ref_j2 - k[j].j2);
    best_j1 = k[j].j1;
  }
  free(k);
  return area;
}

int dsg_knee(const dsg_point *pts, const size_t *idx, size_t m, double *distance,
             const char **rule) {
  double dist = 0;
  const char *why = "empty front";
  int knee = -1;
  if (m == 1) knee = 0, why = "only point of the front";
  if (m >= 2) {
    double lo1 = INFINITY, hi1 = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
    for (size_t j = 0; j < m; j++) {
      const dsg_point *p = &pts[idx[j]];
      lo1 = fmin(lo1, p->peak_amplitude_m), hi1 = fmax(hi1, p->peak_amplitude_m);
      lo2 = fmin(lo2, p->sync_delay_s), hi2 = fmax(hi2, p->sync_delay_s);
    }
    double s1 = hi1 > lo1 ? hi1 - lo1 : 1, s2 = hi2 > lo2 ? hi2 - lo2 : 1;
    /* scaled coordinates: u = J2 (0 at the first end), v = J1 */
    const dsg_point *a = &pts[idx[0]], *b = &pts[idx[m - 1]];
    double ua = (a->sync_delay_s - lo2) / s2, va = (a->peak_amplitude_m - lo1) / s1;
    double ub = (b->sync_delay_s - lo2) / s2, vb = (b->peak_amplitude_m - lo1) / s1;
    double du = ub - ua, dv = vb - va, len = hypot(du, dv);
    double side = du * (0 - va) - dv * (0 - ua) < 0 ? -1 : 1; /* the ideal corner's side */
    if (m >= 3 && len > 0) {
      for (size_t j = 1; j + 1 < m; j++) {
        const dsg_point *p = &pts[idx[j]];
        double u = (p->sync_delay_s - lo2) / s2, v = (p->peak_amplitude_m - lo1) / s1;
        /* signed distance, positive on the side of the ideal corner (0, 0) */
        double d = side * (du * (v - va) - dv * (u - ua)) / len;
        if (d > dist) dist = d, knee = (int)j;
      }
      if (knee >= 0) why = "farthest from the line between the front's ends";
    }
    if (knee < 0) {
      double best = INFINITY;
      for (size_t j = 0; j < m; j++) {
        const dsg_point *p = &pts[idx[j]];
        double u = (p->sync_delay_s - lo2) / s2, v = (p->peak_amplitude_m - lo1) / s1;
        if (hypot(u, v) < best) best = hypot(u, v), knee = (int)j;
      }
      dist = 0;
      why = "nearest the ideal point (no point below the line between the ends)";
    }
  }
  if (distance) *distance = dist;
  if (rule) *rule = why;
  return knee;
}
