/* svg_plot.c -- plots and stacked figures rendered to SVG text.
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
#include "svg_plot.h"
#include "text_buf.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FONT                                                                               \
  "Inter, 'Segoe UI', Roboto, 'Helvetica Neue', Arial, 'Liberation Sans', 'DejaVu Sans', " \
  "sans-serif"
/* White outline behind annotation text so it stays legible over lines. */
#define HALO " stroke=\"#fff\" stroke-width=\"3\" stroke-linejoin=\"round\" paint-order=\"stroke\""
#define MAXT 40 /* major ticks per axis */
#define MAXM 96 /* minor (log) ticks per axis */

/* Okabe-Ito, reordered so the first colours are the most distinct. */
static const char *const PALETTE[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                      "#E69F00", "#56B4E9", "#000000"};
#define NPAL (sizeof PALETTE / sizeof PALETTE[0])

/* ---------------------------------------------------------------- output */

typedef rp_text sbuf;

/* Pixel value with at most one decimal, written without printf's locale. */
static void put_px(sbuf *b, double v) {
  char o[32];
  if (!(v > -1e6)) v = -1e6; /* far off-canvas; the clip path hides it */
  if (!(v < 1e6)) v = 1e6;
  long long t = llround(v * 10);
  const char *sign = t < 0 ? "-" : "";
  if (t < 0) t = -t;
  int k = snprintf(o, sizeof o, "%s%lld", sign, t / 10);
  if (t % 10) k += snprintf(o + k, sizeof o - (size_t)k, ".%lld", t % 10);
  rp_text_put(b, o, (size_t)k);
}

/* Mini printf: %d int, %f pixel double, %s raw text, %e escaped text. */
static void out(sbuf *b, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  while (*fmt) {
    const char *q = strchr(fmt, '%');
    if (!q) q = fmt + strlen(fmt);
    rp_text_put(b, fmt, (size_t)(q - fmt));
    if (!*q || !q[1]) break;
    char o[24];
    switch (q[1]) {
      case 'd':
        rp_text_put(b, o, (size_t)snprintf(o, sizeof o, "%d", va_arg(ap, int)));
        break;
      case 'f':
        put_px(b, va_arg(ap, double));
        break;
      case 's': {
        const char *s = va_arg(ap, const char *);
        if (s) rp_text_put(b, s, strlen(s));
        break;
      }
      case 'e':
        rp_text_put_escaped(b, va_arg(ap, const char *));
        break;
      default:
        rp_text_put(b, q + 1, 1);
        break;
    }
    fmt = q + 2;
  }
  va_end(ap);
}

/* Estimated advance width of text at font size fs, from Arial/Helvetica
 * character classes (em units); text after '^' is a superscript. */
static double tw(const char *s, double fs) {
  double n = 0, k = 1;
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    double w = 0.52;
    if (c == '^')
      k = 0.75, w = 0;
    else if ((c & 0xC0) == 0x80)
      w = 0; /* UTF-8 continuation byte */
    else if (c >= 0x80)
      w = 0.62;
    else if (strchr("il.,:;'|! ", c))
      w = 0.27;
    else if (strchr("fjtrI()[]/-\"", c))
      w = 0.34;
    else if (strchr("mwMW", c))
      w = 0.84;
    else if (c >= 'A' && c <= 'Z')
      w = 0.68;
    else if (c >= '0' && c <= '9')
      w = 0.56;
    n += k * w;
  }
  return n * fs;
}

/* ------------------------------------------------------------ plot state */

enum { S_LINE, S_POINTS, S_CPOINTS };
typedef struct {
  int kind, dashed;
  char *label, *color, *cblabel;
  size_t n;
  double *x, *y, *v; /* v only for S_CPOINTS */
  double r;          /* point radius, px */
} series;

enum { A_MARKER, A_VLINE, A_BAND };
typedef struct {
  int kind;
  double x0, x1, y; /* x1 only for bands, y only for markers */
  char *text, *color;
} annot;

struct rp_plot {
  char *title, *xlabel, *ylabel;
  int w, h, xlog, ylog, xfix, yfix;
  double xlo, xhi, ylo, yhi; /* fixed ranges when xfix / yfix */
  size_t ncolor;             /* palette entries handed out so far */
  series *s;
  size_t ns;
  annot *a;
  size_t na;
};

struct rp_figure {
  char *title;
  rp_plot **p;
  size_t n;
};

/* Copy of s; *fail set on out-of-memory (NULL in, NULL out is fine). */
static char *dup_str(const char *s, int *fail) {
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
  p->title = dup_str(title, &fail);
  p->xlabel = dup_str(xlabel, &fail);
  p->ylabel = dup_str(ylabel, &fail);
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
  s.label = dup_str(label, &fail);
  s.color = dup_str(own_color ? PALETTE[p->ncolor % NPAL] : color, &fail);
  s.cblabel = dup_str(cblabel, &fail);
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
  a.text = dup_str(text, &fail);
  a.color = dup_str(color, &fail);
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

/* ------------------------------------------------------------------ ticks */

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

typedef struct {
  int log, nt, nm;
  double lo, hi;   /* range, data units */
  double flo, fhi; /* lo, hi in mapped units (log10 on a log axis) */
  double p0, p1;   /* pixel positions of lo and hi */
  double t[MAXT], m[MAXM];
  char lab[MAXT][32]; /* '^' starts a superscript */
} axis;

static double amap(const axis *a, double v) {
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

typedef struct {
  double lo, hi;
  int ok;
} span;

static void span_add(span *r, double v) {
  if (!r->ok)
    r->lo = r->hi = v, r->ok = 1;
  else
    r->lo = fmin(r->lo, v), r->hi = fmax(r->hi, v);
}

static int usable(double v, int log) { return isfinite(v) && (!log || v > 0); }

/* Range for an axis: fixed, or the data span widened by pad (a fraction of
 * the span; y axes use it so curves do not touch the frame) and rounded out
 * to the next tick (decade on a log axis) when that adds at most snap. */
static void axis_setup(axis *a, int log, int fixed, double flo, double fhi, span r, int maxt,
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

static double max_label_w(const axis *a, double fs) {
  double w = 0;
  for (int i = 0; i < a->nt; i++) w = fmax(w, tw(a->lab[i], fs));
  return w;
}

/* Horizontal axis over width px with as many ticks as fit without labels
 * touching; pad as for axis_setup. */
static void x_axis_fit(axis *a, int log, int fixed, double lo, double hi, span r, double width,
                       double pad) {
  for (int maxt = (int)(width / 100) + 2; maxt >= 2; maxt--) {
    axis_setup(a, log, fixed, lo, hi, r, maxt, pad, 0.025);
    a->p0 = 0, a->p1 = width;
    int ok = 1;
    for (int i = 1; i < a->nt && ok; i++)
      ok = amap(a, a->t[i]) - amap(a, a->t[i - 1]) >=
           (tw(a->lab[i], 11) + tw(a->lab[i - 1], 11)) / 2 + 14;
    if (ok) break;
  }
}

/* Extent of drawable x values: points whose x and y both fit the axes. */
static span x_span(const rp_plot *p, int xlog) {
  span r = {0, 0, 0};
  for (size_t i = 0; i < p->ns; i++)
    for (size_t j = 0; j < p->s[i].n; j++)
      if (usable(p->s[i].x[j], xlog) && usable(p->s[i].y[j], p->ylog)) span_add(&r, p->s[i].x[j]);
  for (size_t i = 0; i < p->na; i++)
    if (usable(p->a[i].x0, xlog)) span_add(&r, p->a[i].x0), span_add(&r, p->a[i].x1);
  return r;
}

/* Curves may end at the frame; scatter points would be cut in half there. */
static double x_pad(const rp_plot *p) {
  for (size_t i = 0; i < p->ns; i++)
    if (p->s[i].kind != S_LINE) return 0.03;
  return 0;
}

/* Extent of y over the points visible in the x range, so a zoom refits y. */
static span y_span(const rp_plot *p, const axis *xa) {
  span r = {0, 0, 0};
  double tol = 1e-9 * (xa->hi - xa->lo);
  for (size_t i = 0; i < p->ns; i++)
    for (size_t j = 0; j < p->s[i].n; j++) {
      double x = p->s[i].x[j], y = p->s[i].y[j];
      if (usable(x, xa->log) && usable(y, p->ylog) && x >= xa->lo - tol && x <= xa->hi + tol)
        span_add(&r, y);
    }
  for (size_t i = 0; i < p->na; i++)
    if (p->a[i].kind == A_MARKER && usable(p->a[i].y, p->ylog)) span_add(&r, p->a[i].y);
  return r;
}

/* ------------------------------------------------------------- layout */

typedef struct {
  double W, H;                  /* image size */
  double L, T, R, B;            /* plot area edges */
  double title_y, leg_x, leg_y; /* baselines; leg_*: first legend entry */
  int show_x, has_c;
  const char *cblabel;
  axis x, y, c; /* c: colour scale when has_c */
} layout;

static void viridis(double t, char o[8]) {
  static const unsigned char C[11][3] = {{68, 1, 84},    {72, 36, 117},  {65, 68, 135},
                                         {53, 95, 141},  {42, 120, 142}, {33, 145, 140},
                                         {34, 168, 132}, {68, 191, 112}, {122, 209, 81},
                                         {189, 223, 38}, {253, 231, 37}};
  t = !(t > 0) ? 0 : t > 1 ? 1 : t;
  int i = (int)(t * 10);
  if (i > 9) i = 9;
  double u = t * 10 - i;
  int rgb[3];
  for (int k = 0; k < 3; k++) rgb[k] = (int)lround(C[i][k] + u * (C[i + 1][k] - C[i][k]));
  snprintf(o, 8, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
}

/* Lays out (b == NULL) or draws the legend: entries flow left to right from
 * x0 and wrap within avail px.  Returns the number of rows; *width (may be
 * NULL) gets the widest row in px. */
static int legend(const rp_plot *p, double x0, double yc, double avail, sbuf *b, double *width) {
  double x = x0, wmax = 0;
  int rows = 0;
  for (size_t i = 0; i < p->ns; i++) {
    const series *s = &p->s[i];
    if (!s->label || !*s->label) continue;
    double w = 28 + tw(s->label, 12) * 1.06;
    if (!rows)
      rows = 1;
    else if (x + w > x0 + avail && x > x0)
      rows++, x = x0;
    double y = yc + (rows - 1) * 18;
    if (b && s->kind == S_LINE) {
      out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\" stroke=\"%e\" stroke-width=\"2.2\"%s/>",
          x, y, x + 20, y, s->color, s->dashed ? " stroke-dasharray=\"5 3\"" : "");
    } else if (b && s->kind == S_POINTS) {
      out(b, "<circle cx=\"%f\" cy=\"%f\" r=\"%f\" fill=\"%e\"/>", x + 10, y, fmin(s->r, 5.0),
          s->color);
    } else if (b) {
      char c[8];
      for (int k = 0; k < 3; k++) {
        viridis(0.15 + 0.35 * k, c);
        out(b, "<circle cx=\"%f\" cy=\"%f\" r=\"3.2\" fill=\"%s\"/>", x + 3 + 7 * k, y, c);
      }
    }
    if (b)
      out(b, "<text x=\"%f\" y=\"%f\" font-size=\"12\" fill=\"#333\">%e</text>\n", x + 26, y + 4,
          s->label);
    wmax = fmax(wmax, x + w - x0);
    x += w + 20;
  }
  if (width) *width = wmax;
  return rows;
}

/* Lays out (b == NULL) or draws the labels of vlines and bands in rows
 * just above the plot area, so they never hide data: each label goes to the
 * lowest row where it clears the labels already there (at most 3 rows).
 * Needs the x mapping; returns the rows used. */
static int top_labels(const rp_plot *p, const layout *g, sbuf *b) {
  double end[3] = {-1e9, -1e9, -1e9};
  int used = 0;
  for (size_t i = 0; i < p->na; i++) {
    const annot *a = &p->a[i];
    if (a->kind == A_MARKER || !a->text || !*a->text || !usable(a->x0, g->x.log)) continue;
    double x0 = fmax(g->L, amap(&g->x, a->x0)), x1 = fmin(g->R, amap(&g->x, a->x1));
    if (x1 < x0 - 0.01) continue; /* outside the x range */
    double w = tw(a->text, 11) * 1.04, cx = fmin(fmax((x0 + x1) / 2, g->L + w / 2), g->R - w / 2);
    int r = 0;
    while (r < 2 && cx - w / 2 < end[r] + 10) r++;
    end[r] = cx + w / 2;
    if (r + 1 > used) used = r + 1;
    if (b)
      out(b,
          "<text x=\"%f\" y=\"%f\" font-size=\"11\" fill=\"%e\" text-anchor=\"middle\">%e</text>\n",
          cx, g->T - 5 - 15 * r, a->kind == A_BAND ? "#333" : a->color, a->text);
  }
  return used;
}

/* Margins, axes and pixel mapping of one plot drawn W px wide.  xs: shared x
 * axis (figures) or NULL; Lmin, Rmin: least left / right margins. */
static void layout_plot(const rp_plot *p, layout *g, double W, const axis *xs, int show_x,
                        double Lmin, double Rmin) {
  memset(g, 0, sizeof *g);
  g->W = W, g->H = p->h, g->show_x = show_x;
  double top = 8;
  if (p->title) g->title_y = top + 15, top += 24;
  span cs = {0, 0, 0};
  for (size_t i = 0; i < p->ns; i++) {
    const series *s = &p->s[i];
    if (s->kind != S_CPOINTS) continue;
    g->has_c = 1;
    if (!g->cblabel) g->cblabel = s->cblabel;
    for (size_t j = 0; j < s->n; j++)
      if (isfinite(s->v[j])) span_add(&cs, s->v[j]);
  }
  double rm = 22;
  if (g->has_c) {
    axis_setup(&g->c, 0, 0, 0, 0, cs, (int)((g->H - top - 60) / 34) + 1, 0, 0.025);
    rm = 18 + 14 + 8 + max_label_w(&g->c, 11) + (g->cblabel ? 26 : 0) + 8;
  }
  g->R = W - fmax(rm, Rmin);
  g->B = g->H - (show_x ? (p->xlabel ? 48 : 30) : 14);
  g->L = fmax(Lmin, 60);
  for (int pass = 0; pass < 2; pass++) { /* legend rows depend on L, L on y labels */
    double lw, avail = g->R - g->L;
    int rows = legend(p, 0, 0, avail, NULL, &lw);
    g->leg_x = g->L, g->leg_y = top + 9;
    if (p->title && rows == 1 && lw <= avail - tw(p->title, 14) - 30) { /* beside the title */
      g->leg_x = g->R - lw, g->leg_y = g->title_y - 4, rows = 0;
    }
    g->T = top + rows * 18 + (rows ? 8 : 6);
    g->T = fmax(g->T, 14); /* room for the top y tick label */
    if (xs)
      g->x = *xs;
    else
      x_axis_fit(&g->x, p->xlog, p->xfix, p->xlo, p->xhi, x_span(p, p->xlog), g->R - g->L,
                 x_pad(p));
    g->x.p0 = g->L, g->x.p1 = g->R;
    g->T += 15 * top_labels(p, g, NULL);
    axis_setup(&g->y, p->ylog, p->yfix, p->ylo, p->yhi, y_span(p, &g->x),
               (int)((g->B - g->T) / 38) + 1, 0.04, 0.06);
    g->L = fmax(Lmin, 12 + (p->ylabel ? 20 : 0) + max_label_w(&g->y, 11) + 10);
  }
  g->L = fmin(g->L, g->R - 16); /* tiny image, wide margins: squeeze, never invert */
  g->T = fmin(g->T, g->B - 16);
  g->x.p0 = g->L, g->x.p1 = g->R;
  g->y.p0 = g->B, g->y.p1 = g->T;
  g->c.p0 = g->B, g->c.p1 = g->T;
}

/* --------------------------------------------------------------- drawing */

/* Tick label; the part after '^' becomes a raised exponent (10^-3). */
static void put_label(sbuf *b, const char *lab) {
  const char *c = strchr(lab, '^');
  if (!c) {
    rp_text_put_escaped(b, lab);
    return;
  }
  rp_text_put(b, lab, (size_t)(c - lab));
  out(b, "<tspan dy=\"-0.45em\" font-size=\"0.78em\">%e</tspan>", c + 1);
}

static int inside(const layout *g, double x, double y) {
  return usable(x, g->x.log) && usable(y, g->y.log);
}

/* One line series as a path; each pixel column keeps only its first, min,
 * max and last point, in data order, which is what the column would show. */
static void draw_line(sbuf *b, const series *s, const layout *g) {
  size_t nv = 0;
  for (size_t i = 0; i < s->n; i++) nv += inside(g, s->x[i], s->y[i]);
  if (!nv) return;
  out(b,
      "<path class=\"rp-line\" fill=\"none\" stroke=\"%e\" stroke-width=\"1.8\" "
      "stroke-linejoin=\"round\" stroke-linecap=\"round\"%s d=\"",
      s->color, s->dashed ? " stroke-dasharray=\"6 4\"" : "");
  long long col = 0, last_q[2] = {0, 0};
  size_t idx[4];           /* column bucket: first, top-most, bottom-most, last */
  double top = 0, bot = 0; /* pixel y of idx[1], idx[2] */
  int have = 0, run = 0;   /* have: bucket open; run: points emitted in this subpath */
  for (size_t i = 0; i <= s->n; i++) {
    int ok = i < s->n && inside(g, s->x[i], s->y[i]);
    double px = ok ? amap(&g->x, s->x[i]) : 0, py = ok ? amap(&g->y, s->y[i]) : 0;
    long long c = ok ? (long long)floor(fmax(-1e7, fmin(1e7, px))) : 0;
    if (have && (!ok || c != col)) { /* flush the column in data order */
      size_t k[4] = {idx[0], idx[1] < idx[2] ? idx[1] : idx[2], idx[1] < idx[2] ? idx[2] : idx[1],
                     idx[3]};
      for (int j = 0; j < 4; j++) {
        if (j && k[j] == k[j - 1]) continue;
        double x = fmax(-1e6, fmin(1e6, amap(&g->x, s->x[k[j]])));
        double y = fmax(-1e6, fmin(1e6, amap(&g->y, s->y[k[j]])));
        long long q[2] = {llround(x * 10), llround(y * 10)};
        if (run && q[0] == last_q[0] && q[1] == last_q[1]) continue; /* same pixel tenth */
        out(b, run ? " %f %f" : "M%f %f", x, y);
        last_q[0] = q[0], last_q[1] = q[1], run++;
      }
      have = 0;
    }
    if (!ok) { /* gap: a lone point still shows as a dot thanks to the round cap */
      if (run == 1) out(b, "h0");
      run = 0;
      continue;
    }
    if (!have) {
      idx[0] = idx[1] = idx[2] = idx[3] = i, col = c, have = 1, top = bot = py;
    } else {
      if (py < top) idx[1] = i, top = py;
      if (py > bot) idx[2] = i, bot = py;
      idx[3] = i;
    }
  }
  out(b, "\"/>\n");
}

/* Scatter; above 2000 points only the last point per half-radius cell (or
 * a coarser cell on huge images) is drawn: the later points cover the rest. */
static void draw_points(sbuf *b, const series *s, const layout *g) {
  double r = s->r, cell = fmax(1, r * 0.5);
  cell = fmax(cell, sqrt((g->R - g->L) * (g->B - g->T) / 1e6)); /* grid stays <= ~1e6 cells */
  size_t gw = (size_t)((g->R - g->L + 2 * r) / cell) + 1,
         gh = (size_t)((g->B - g->T + 2 * r) / cell) + 1;
  size_t *owner = NULL;
  if (s->n > 2000) {
    owner = malloc(gw * gh * sizeof *owner);
    if (!owner) {
      b->oom = 1;
      return;
    }
    for (size_t k = 0; k < gw * gh; k++) owner[k] = SIZE_MAX;
  }
  for (int pass = owner ? 0 : 1; pass < 2; pass++) {
    if (pass == 1 && s->kind == S_POINTS)
      out(b, "<g fill=\"%e\" fill-opacity=\"0.85\" stroke=\"#fff\" stroke-width=\"0.6\">\n",
          s->color);
    if (pass == 1 && s->kind == S_CPOINTS) out(b, "<g stroke=\"#fff\" stroke-width=\"0.5\">\n");
    for (size_t i = 0; i < s->n; i++) {
      if (!inside(g, s->x[i], s->y[i]) || (s->kind == S_CPOINTS && !isfinite(s->v[i]))) continue;
      double px = amap(&g->x, s->x[i]), py = amap(&g->y, s->y[i]);
      if (px < g->L - r || px > g->R + r || py < g->T - r || py > g->B + r) continue;
      size_t k = (size_t)((py - g->T + r) / cell) * gw + (size_t)((px - g->L + r) / cell);
      if (pass == 0) {
        owner[k] = i;
        continue;
      }
      if (owner && owner[k] != i) continue;
      out(b, "<circle cx=\"%f\" cy=\"%f\" r=\"%f\"", px, py, r);
      if (s->kind == S_CPOINTS) {
        char c[8];
        viridis((s->v[i] - g->c.lo) / (g->c.hi - g->c.lo), c);
        out(b, " fill=\"%s\"", c);
      }
      out(b, "/>\n");
    }
  }
  out(b, "</g>\n");
  free(owner);
}

static void draw_annotations(sbuf *b, const rp_plot *p, const layout *g) {
  for (size_t i = 0; i < p->na; i++) {
    const annot *a = &p->a[i];
    if (a->kind != A_VLINE || !usable(a->x0, g->x.log)) continue;
    double x = amap(&g->x, a->x0);
    if (x < g->L - 0.01 || x > g->R + 0.01) continue;
    out(b,
        "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\" stroke=\"%e\" stroke-width=\"1.2\" "
        "stroke-dasharray=\"5 4\"/>\n",
        x, g->T, x, g->B, a->color);
  }
  top_labels(p, g, b);
  for (size_t i = 0; i < p->na; i++) {
    const annot *a = &p->a[i];
    if (a->kind != A_MARKER || !inside(g, a->x0, a->y)) continue;
    double px = amap(&g->x, a->x0), py = amap(&g->y, a->y);
    if (px < g->L - 1 || px > g->R + 1 || py < g->T - 1 || py > g->B + 1) continue;
    out(b,
        "<circle cx=\"%f\" cy=\"%f\" r=\"9\" fill=\"%e\" fill-opacity=\"0.18\"/>"
        "<circle cx=\"%f\" cy=\"%f\" r=\"4.5\" fill=\"%e\" stroke=\"#fff\" "
        "stroke-width=\"1.5\"/>\n",
        px, py, a->color, px, py, a->color);
    if (!a->text || !*a->text) continue;
    double w = tw(a->text, 12) * 1.05;
    int left = px + 11 + w > g->R && px - 11 - w >= g->L;
    double ty = py - 11 - 12 < g->T ? py + 21 : py - 11;
    out(b,
        "<text x=\"%f\" y=\"%f\" font-size=\"12\" font-weight=\"600\" fill=\"%e\" "
        "text-anchor=\"%s\"" HALO ">%e</text>\n",
        left ? px - 11 : px + 11, ty, a->color, left ? "end" : "start", a->text);
  }
}

static void draw_axes(sbuf *b, const rp_plot *p, const layout *g) {
  out(b,
      "<rect class=\"rp-frame\" x=\"%f\" y=\"%f\" width=\"%f\" height=\"%f\" fill=\"none\" "
      "stroke=\"#bdbdbd\" shape-rendering=\"crispEdges\"/>\n<g stroke=\"#8c8c8c\" "
      "shape-rendering=\"crispEdges\">",
      g->L, g->T, g->R - g->L, g->B - g->T);
  for (int i = 0; i < g->x.nt; i++) {
    double x = amap(&g->x, g->x.t[i]);
    out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", x, g->B, x, g->B + 4);
  }
  for (int i = 0; i < g->y.nt; i++) {
    double y = amap(&g->y, g->y.t[i]);
    out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", g->L - 4, y, g->L, y);
  }
  out(b, "</g>\n<g font-size=\"11\" fill=\"#444\">\n");
  for (int i = 0; g->show_x && i < g->x.nt; i++) {
    out(b, "<text x=\"%f\" y=\"%f\" text-anchor=\"middle\">", amap(&g->x, g->x.t[i]), g->B + 17);
    put_label(b, g->x.lab[i]);
    out(b, "</text>\n");
  }
  for (int i = 0; i < g->y.nt; i++) {
    out(b, "<text x=\"%f\" y=\"%f\" text-anchor=\"end\">", g->L - 8, amap(&g->y, g->y.t[i]) + 4);
    put_label(b, g->y.lab[i]);
    out(b, "</text>\n");
  }
  out(b, "</g>\n");
  if (g->show_x && p->xlabel)
    out(b,
        "<text x=\"%f\" y=\"%f\" font-size=\"12.5\" fill=\"#222\" "
        "text-anchor=\"middle\">%e</text>\n",
        (g->L + g->R) / 2, g->B + 38, p->xlabel);
  if (p->ylabel)
    out(b,
        "<text transform=\"translate(%f %f) rotate(-90)\" font-size=\"12.5\" fill=\"#222\" "
        "text-anchor=\"middle\">%e</text>\n",
        25.0, (g->T + g->B) / 2, p->ylabel); /* baseline 25 px in: glyphs span ~16..25 */
}

static void draw_colorbar(sbuf *b, const layout *g, const char *gid) {
  double x = g->R + 18, w = 14;
  out(b,
      "<rect x=\"%f\" y=\"%f\" width=\"%f\" height=\"%f\" fill=\"url(#%s)\" stroke=\"#bdbdbd\" "
      "shape-rendering=\"crispEdges\"/>\n<g font-size=\"11\" fill=\"#444\">\n",
      x, g->T, w, g->B - g->T, gid);
  for (int i = 0; i < g->c.nt; i++) {
    double y = amap(&g->c, g->c.t[i]);
    out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\" stroke=\"#8c8c8c\"/>", x + w, y,
        x + w + 4, y);
    out(b, "<text x=\"%f\" y=\"%f\">", x + w + 7, y + 4);
    put_label(b, g->c.lab[i]);
    out(b, "</text>\n");
  }
  out(b, "</g>\n");
  if (g->cblabel)
    out(b,
        "<text transform=\"translate(%f %f) rotate(-90)\" font-size=\"12.5\" fill=\"#222\" "
        "text-anchor=\"middle\">%e</text>\n",
        x + w + 8 + max_label_w(&g->c, 11) + 18, (g->T + g->B) / 2, g->cblabel);
}

static uint64_t fnv(uint64_t h, const void *data, size_t n) {
  const unsigned char *c = data;
  for (size_t i = 0; i < n; i++) h = (h ^ c[i]) * 1099511628211ULL;
  return h;
}

/* Id from geometry and content: equal ids imply equal clip rectangles. */
static uint64_t plot_hash(const rp_plot *p, const layout *g, double oy) {
  double geo[5] = {g->L, g->T, g->R, g->B, oy};
  uint64_t h = fnv(14695981039346656037ULL, geo, sizeof geo);
  const char *txt[3] = {p->title, p->xlabel, p->ylabel};
  for (int i = 0; i < 3; i++) h = fnv(h, txt[i] ? txt[i] : "", txt[i] ? strlen(txt[i]) + 1 : 1);
  for (size_t i = 0; i < p->ns; i++) {
    h = fnv(h, &p->s[i].n, sizeof p->s[i].n);
    h = fnv(h, p->s[i].x, p->s[i].n * sizeof(double));
    h = fnv(h, p->s[i].y, p->s[i].n * sizeof(double));
  }
  return h;
}

static void draw_plot(sbuf *b, const rp_plot *p, const layout *g, double oy) {
  char id[24];
  snprintf(id, sizeof id, "rp%012llx",
           (unsigned long long)(plot_hash(p, g, oy) & 0xFFFFFFFFFFFFULL));
  if (oy != 0)
    out(b, "<g transform=\"translate(0 %f)\">\n", oy);
  else
    out(b, "<g>\n");
  out(b,
      "<defs><clipPath id=\"%s\"><rect x=\"%f\" y=\"%f\" width=\"%f\" height=\"%f\"/></clipPath>",
      id, g->L, g->T, g->R - g->L, g->B - g->T);
  if (g->has_c) {
    out(b, "<linearGradient id=\"%sg\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">", id);
    for (int i = 0; i <= 10; i++) {
      char c[8];
      viridis(i / 10.0, c);
      out(b, "<stop offset=\"%d%%\" stop-color=\"%s\"/>", i * 10, c);
    }
    out(b, "</linearGradient>");
  }
  out(b, "</defs>\n");
  if (p->title)
    out(b,
        "<text x=\"%f\" y=\"%f\" font-size=\"14\" font-weight=\"600\" fill=\"#1a1a1a\">%e</text>\n",
        g->L, g->title_y, p->title);
  legend(p, g->leg_x, g->leg_y, g->R - g->leg_x, b, NULL);
  out(b, "<g clip-path=\"url(#%s)\">\n", id);
  for (size_t i = 0; i < p->na; i++) {
    const annot *a = &p->a[i];
    if (a->kind != A_BAND || !usable(a->x0, g->x.log)) continue;
    double x0 = amap(&g->x, a->x0), x1 = amap(&g->x, a->x1);
    out(b,
        "<rect x=\"%f\" y=\"%f\" width=\"%f\" height=\"%f\" fill=\"%e\" fill-opacity=\"0.16\"/>\n",
        x0, g->T, fmax(x1 - x0, 1.0), g->B - g->T, a->color);
  }
  out(b, "<g stroke=\"#f1f1f1\" shape-rendering=\"crispEdges\">");
  for (int i = 0; i < g->x.nm; i++) {
    double x = amap(&g->x, g->x.m[i]);
    out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", x, g->T, x, g->B);
  }
  for (int i = 0; i < g->y.nm; i++) {
    double y = amap(&g->y, g->y.m[i]);
    out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", g->L, y, g->R, y);
  }
  out(b, "</g>\n<g stroke=\"#e3e3e3\" shape-rendering=\"crispEdges\">");
  for (int i = 0; i < g->x.nt; i++) {
    double x = amap(&g->x, g->x.t[i]);
    out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", x, g->T, x, g->B);
  }
  for (int i = 0; i < g->y.nt; i++) {
    double y = amap(&g->y, g->y.t[i]);
    out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", g->L, y, g->R, y);
  }
  out(b, "</g>\n");
  for (size_t i = 0; i < p->ns; i++) {
    if (p->s[i].kind == S_LINE)
      draw_line(b, &p->s[i], g);
    else
      draw_points(b, &p->s[i], g);
  }
  out(b, "</g>\n");
  draw_annotations(b, p, g);
  draw_axes(b, p, g);
  if (g->has_c) {
    char gid[32];
    snprintf(gid, sizeof gid, "%sg", id);
    draw_colorbar(b, g, gid);
  }
  out(b, "</g>\n");
}

static void svg_open(sbuf *b, double W, double H, const char *title) {
  out(b,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%f\" height=\"%f\" viewBox=\"0 0 %f %f\" "
      "font-family=\"%s\" role=\"img\"><title>%e</title>\n<rect width=\"%f\" height=\"%f\" "
      "fill=\"#fff\"/>\n",
      W, H, W, H, FONT, title ? title : "plot", W, H);
}

static char *svg_close(sbuf *b) {
  rp_text_put(b, "</svg>", 6);
  if (b->oom) {
    free(b->s);
    return NULL;
  }
  return b->s;
}

char *rp_plot_svg(const rp_plot *p) {
  if (!p) return NULL;
  layout *g = malloc(sizeof *g); /* three axes with labels: keep them off the stack */
  if (!g) return NULL;
  layout_plot(p, g, p->w, NULL, 1, 0, 0);
  sbuf b = {NULL, 0, 0, 0};
  svg_open(&b, g->W, g->H, p->title);
  draw_plot(&b, p, g, 0);
  free(g);
  return svg_close(&b);
}

/* --------------------------------------------------------------- figures */

rp_figure *rp_figure_create(const char *title) {
  rp_figure *f = calloc(1, sizeof *f);
  int fail = 0;
  if (f) f->title = dup_str(title, &fail);
  if (f && fail) free(f), f = NULL;
  return f;
}

void rp_figure_destroy(rp_figure *f) {
  if (!f) return;
  for (size_t i = 0; i < f->n; i++) rp_plot_destroy(f->p[i]);
  free(f->p), free(f->title), free(f);
}

int rp_figure_add(rp_figure *f, rp_plot *panel) {
  rp_plot **t = f && panel ? realloc(f->p, (f->n + 1) * sizeof *t) : NULL;
  if (!t) {
    rp_plot_destroy(panel);
    return -1;
  }
  f->p = t;
  f->p[f->n++] = panel;
  return 0;
}

char *rp_figure_svg(const rp_figure *f) {
  if (!f) return NULL;
  double W = 720, top = f->title ? 36 : 0, H = top;
  for (size_t i = 0; i < f->n; i++) W = i ? fmax(W, f->p[i]->w) : f->p[i]->w;
  for (size_t i = 0; i < f->n; i++) H += f->p[i]->h;
  layout *g = malloc((f->n + 1) * sizeof *g); /* g[n]: scratch for the shared x axis */
  if (!g) return NULL;
  int xlog = f->n ? f->p[0]->xlog : 0, fixed = 0;
  double flo = 0, fhi = 0, pad = 0;
  span xr = {0, 0, 0};
  for (size_t i = 0; i < f->n; i++) {
    const rp_plot *p = f->p[i];
    if (p->xfix && !fixed) fixed = 1, flo = p->xlo, fhi = p->xhi;
    span s = x_span(p, xlog);
    pad = fmax(pad, x_pad(p));
    if (s.ok) span_add(&xr, s.lo), span_add(&xr, s.hi);
  }
  /* Panels align on the widest margins; the shared axis depends on the
   * resulting width, y labels on the x range: iterate to a fixed point. */
  double Lc = 0, Rc = 0;
  axis *xa = &g[f->n].x;
  for (int iter = 0; iter < 4; iter++) {
    double L = Lc, R = Rc;
    for (size_t i = 0; i < f->n; i++) {
      layout_plot(f->p[i], &g[i], W, iter ? xa : NULL, i + 1 == f->n, Lc, Rc);
      L = fmax(L, g[i].L), R = fmax(R, W - g[i].R);
    }
    if (iter && L == Lc && R == Rc) break;
    Lc = L, Rc = R;
    x_axis_fit(xa, xlog, fixed, flo, fhi, xr, W - Lc - Rc, pad);
  }
  sbuf b = {NULL, 0, 0, 0};
  svg_open(&b, W, H, f->title);
  if (f->title)
    out(&b,
        "<text x=\"%f\" y=\"24\" font-size=\"16\" font-weight=\"600\" fill=\"#111\">%e</text>\n",
        f->n ? g[0].L : 12.0, f->title);
  for (size_t i = 0; i < f->n; i++) {
    draw_plot(&b, f->p[i], &g[i], top);
    top += f->p[i]->h;
  }
  free(g);
  return svg_close(&b);
}
