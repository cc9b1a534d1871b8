/* svg_axes.c -- nice ticks, tick labels, axis ranges (svg_impl.h). */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "svg_impl.h"

typedef struct {
  double v; /* step = m * 10^e; v == 0 when no step fits */
  int m, e;
} step_t;

static double step_mul(step_t st, double k) { /* k*step without 0.1-style drift */
  return st.e < 0 ? k * st.m / pow(10, -st.e) : k * st.m * pow(10, st.e);
}

static long long tick_count(double lo, double hi, double st) {
  return (long long)floor(hi / st + 1e-9) - (long long)ceil(lo / st - 1e-9) + 1;
}

static step_t nice_step(double lo, double hi, int maxt) {
  step_t st = {0, 0, 0};
  if (!isfinite(lo) || !isfinite(hi) || !(hi > lo) || maxt < 2) return st;
  double raw = (hi - lo) / (maxt - 1);
  if (!isfinite(raw) || !(raw > 0)) return st;
  int e0 = (int)floor(log10(raw)) - 1;
  static const int M[3] = {1, 2, 5};
  for (int i = 0; i < 12; i++) { /* smallest 1-2-5 step that fits */
    step_t c = {0, M[i % 3], e0 + i / 3};
    c.v = step_mul(c, 1);
    if (tick_count(lo, hi, c.v) <= maxt) return c;
  }
  return st;
}

static int fill_ticks(double lo, double hi, step_t st, int maxt, double *t) {
  if (!(st.v > 0)) return 0;
  long long k0 = (long long)ceil(lo / st.v - 1e-9), k1 = (long long)floor(hi / st.v + 1e-9);
  int n = 0;
  for (long long k = k0; k <= k1 && n < maxt; k++) t[n++] = k == 0 ? 0.0 : step_mul(st, (double)k);
  return n;
}

int rp_nice_ticks(double lo, double hi, int max_ticks, double *ticks) {
  if (!ticks) return 0;
  return fill_ticks(lo, hi, nice_step(lo, hi, max_ticks), max_ticks, ticks);
}

/* printf's decimal point follows LC_NUMERIC; SVG needs '.'. */
static void delocal(char *s) {
  for (; *s; s++)
    if (!strchr("0123456789-+e", *s)) *s = '.';
}

/* Linear tick label: fixed decimals that resolve the step while numbers stay
 * short, else mantissa-exponent ("2e-3", "1.5e5"). */
static void lin_label(char *o, size_t n, double v, double step, int use_exp) {
  int sd = (int)floor(log10(step) + 1e-9); /* decade of the step */
  if (fabs(v) < step * 1e-9) v = 0;
  if (use_exp && v == 0) {
    snprintf(o, n, "0");
  } else if (!use_exp) {
    snprintf(o, n, "%.*f", sd < 0 ? (sd < -15 ? 15 : -sd) : 0, v);
  } else {
    int e = (int)floor(log10(fabs(v)));
    int d = e - sd < 0 ? 0 : e - sd > 15 ? 15 : e - sd;
    double m = v / pow(10, e), q = pow(10, d);
    if (fabs(round(m * q) / q) >= 10) e++, m /= 10; /* 9.99 rounding up to 10.0 */
    char t[40];
    snprintf(t, sizeof t, "%.*f", d, m);
    if (strchr(t, '.') || strchr(t, ',')) { /* "1.50" -> "1.5", "2.0" -> "2" */
      size_t k = strlen(t);
      while (k && t[k - 1] == '0') t[--k] = '\0';
      if (k && (t[k - 1] == '.' || t[k - 1] == ',')) t[--k] = '\0';
    }
    snprintf(o, n, "%se%d", t, e);
  }
  delocal(o);
}

/* --------------------------------------------------------------- axes */


double svg_amap(const axis *a, double v) {
  double f = a->log ? log10(v) : v;
  return a->p0 + (f - a->flo) / (a->fhi - a->flo) * (a->p1 - a->p0);
}

static void lin_ticks(axis *a, int maxt) {
  step_t st = nice_step(a->lo, a->hi, maxt);
  a->nt = fill_ticks(a->lo, a->hi, st, maxt, a->t);
  double big = 0;
  for (int i = 0; i < a->nt; i++) big = fmax(big, fabs(a->t[i]));
  int use_exp = big >= 1e5 || st.v < 1e-3;
  for (int i = 0; i < a->nt; i++) lin_label(a->lab[i], sizeof a->lab[i], a->t[i], st.v, use_exp);
}

/* Decade ticks; 2x and 5x ticks when few decades fit, every n-th decade when
 * many; plain labels ("0.01") between 1e-2 and 1e4, else 10^k. */
static void log_ticks(axis *a, int maxt) {
  int k0 = (int)ceil(a->flo - 1e-9), k1 = (int)floor(a->fhi + 1e-9);
  if (k1 - k0 + 1 < 2) { /* less than two decades shown: linear ticks read better */
    lin_ticks(a, maxt);
    return;
  }
  int every = 1;
  while ((k1 - k0) / every + 1 > maxt) every++;
  int sub = every == 1 && 3 * (k1 - k0 + 1) <= maxt; /* room for 2x and 5x? */
  int tk[MAXT], tm[MAXT], plain = 1;
  for (int k = k0 - 1; k <= k1; k++) {
    for (int m = 1; m <= 9; m++) {
      double v = m * pow(10, k);
      if (log10(v) < a->flo - 1e-9 || log10(v) > a->fhi + 1e-9) continue;
      int major = m == 1 ? ((k % every) + every) % every == 0 : sub && (m == 2 || m == 5);
      int minor = !major && (m == 1 || (every == 1 && k1 - k0 <= 8));
      if (minor && a->nm < MAXM) a->m[a->nm++] = v;
      if (!major || a->nt >= MAXT) continue;
      plain = plain && k >= -2 && k < 4;
      tk[a->nt] = k, tm[a->nt] = m, a->t[a->nt++] = v;
    }
  }
  for (int i = 0; i < a->nt; i++) {
    char *o = a->lab[i];
    if (plain)
      snprintf(o, sizeof a->lab[0], "%.*f", tk[i] < 0 ? -tk[i] : 0, a->t[i]), delocal(o);
    else if (tm[i] == 1)
      snprintf(o, sizeof a->lab[0], "10^%d", tk[i]);
    else
      snprintf(o, sizeof a->lab[0],
               "%d\xC3\x97"
               "10^%d",
               tm[i], tk[i]);
  }
}


void svg_span_add(span *r, double v) {
  if (!r->ok)
    r->lo = r->hi = v, r->ok = 1;
  else
    r->lo = fmin(r->lo, v), r->hi = fmax(r->hi, v);
}

int svg_usable(double v, int log) { return isfinite(v) && (!log || v > 0); }

/* Range for an axis: fixed, or the data span widened by pad (a fraction of
 * the span; y axes use it so curves do not touch the frame) and rounded out
 * to the next tick (decade on a log axis) when that adds at most snap. */
void svg_axis_setup(axis *a, int log, int fixed, double flo, double fhi, span r, int maxt,
                    double pad, double snap) {
  memset(a, 0, sizeof *a);
  a->log = log;
  maxt = maxt < 2 ? 2 : maxt > MAXT ? MAXT : maxt;
  double lo, hi;
  if (fixed && (!log || flo > 0)) {
    lo = flo, hi = fhi;
  } else if (!r.ok) {
    lo = log ? 1 : 0, hi = log ? 10 : 1;
  } else if (log) {
    double f0 = log10(r.lo), f1 = log10(r.hi);
    if (f1 - f0 < 1e-9) f0 -= 0.5, f1 += 0.5; /* one value: show the decade around it */
    double w = f1 - f0, n0, n1;
    f0 -= pad * w, f1 += pad * w;
    n0 = floor(f0 + 1e-9), n1 = ceil(f1 - 1e-9);
    if (f0 - n0 <= fmax(snap * w, 0.05)) f0 = n0;
    if (n1 - f1 <= fmax(snap * w, 0.05)) f1 = n1;
    lo = pow(10, f0), hi = pow(10, f1);
  } else {
    lo = r.lo, hi = r.hi;
    if (!(hi - lo > 1e-12 * fmax(fabs(lo), fabs(hi)))) { /* flat data: open it up */
      double d = lo == 0 ? 1 : 0.1 * fabs(lo);
      lo -= d, hi += d;
    }
    double w = hi - lo, plo = lo - pad * w, phi = hi + pad * w;
    if (lo >= 0 && plo < 0) plo = 0; /* a quantity that starts at 0 keeps its 0 */
    if (hi <= 0 && phi > 0) phi = 0;
    step_t st = nice_step(plo, phi, maxt);
    if (st.v > 0) {
      double nlo = floor(plo / st.v) * st.v, nhi = ceil(phi / st.v) * st.v;
      if (plo - nlo <= snap * w) plo = nlo;
      if (nhi - phi <= snap * w) phi = nhi;
    }
    lo = plo, hi = phi;
  }
  a->lo = lo, a->hi = hi;
  a->flo = log ? log10(lo) : lo, a->fhi = log ? log10(hi) : hi;
  if (log)
    log_ticks(a, maxt);
  else
    lin_ticks(a, maxt);
}

double svg_max_label_w(const axis *a, double fs) {
  double w = 0;
  for (int i = 0; i < a->nt; i++) w = fmax(w, svg_tw(a->lab[i], fs));
  return w;
}

/* Horizontal axis over width px with as many ticks as fit without labels
 * touching; pad as for axis_setup. */
void svg_x_axis_fit(axis *a, int log, int fixed, double lo, double hi, span r, double width,
                    double pad) {
  for (int maxt = (int)(width / 100) + 2; maxt >= 2; maxt--) {
    svg_axis_setup(a, log, fixed, lo, hi, r, maxt, pad, 0.025);
    a->p0 = 0, a->p1 = width;
    int ok = 1;
    for (int i = 1; i < a->nt && ok; i++)
      ok = svg_amap(a, a->t[i]) - svg_amap(a, a->t[i - 1]) >=
           (svg_tw(a->lab[i], 11) + svg_tw(a->lab[i - 1], 11)) / 2 + 14;
    if (ok) break;
  }
}

/* Extent of drawable x values: points whose x and y both fit the axes. */
span svg_x_span(const rp_plot *p, int xlog) {
  span r = {0, 0, 0};
  for (size_t i = 0; i < p->ns; i++)
    for (size_t j = 0; j < p->s[i].n; j++)
      if (svg_usable(p->s[i].x[j], xlog) && svg_usable(p->s[i].y[j], p->ylog)) svg_span_add(&r, p->s[i].x[j]);
  for (size_t i = 0; i < p->na; i++)
    if (svg_usable(p->a[i].x0, xlog)) svg_span_add(&r, p->a[i].x0), svg_span_add(&r, p->a[i].x1);
  return r;
}

/* Curves may end at the frame; scatter points would be cut in half there. */
double svg_x_pad(const rp_plot *p) {
  for (size_t i = 0; i < p->ns; i++)
    if (p->s[i].kind != S_LINE) return 0.03;
  return 0;
}

/* Extent of y over the points visible in the x range, so a zoom refits y. */
span svg_y_span(const rp_plot *p, const axis *xa) {
  span r = {0, 0, 0};
  double tol = 1e-9 * (xa->hi - xa->lo);
  for (size_t i = 0; i < p->ns; i++)
    for (size_t j = 0; j < p->s[i].n; j++) {
      double x = p->s[i].x[j], y = p->s[i].y[j];
      if (svg_usable(x, xa->log) && svg_usable(y, p->ylog) && x >= xa->lo - tol && x <= xa->hi + tol)
        svg_span_add(&r, y);
    }
  for (size_t i = 0; i < p->na; i++)
    if (p->a[i].kind == A_MARKER && svg_usable(p->a[i].y, p->ylog)) svg_span_add(&r, p->a[i].y);
  return r;
}
