/* pareto_report.c -- HTML pages of the fluid design study and the catalogue
 * sweep (see pareto_report.h), built from svg_plot and html blocks.
 *
 * Page order, optimise: summary cards; how to read it; the fronts of all
 * accelerations together; per acceleration the objective space with every
 * evaluated fluid, the catalogue and the knee; the design space coloured by
 * J1 and by J2; run-ups of the knee, the front's ends and the design's own
 * fluid; the front as a table (thinned to at most FRONT_ROWS rows, ends and
 * knee always kept) with the peak at +-10 % viscosity; method and
 * assumptions. The sweep page has the same parts for the catalogue alone.
 */
#include "pareto_report.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/design.h"
#include "design/design_json.h"
#include "design/front.h"
#include "html.h"
#include "svg_plot.h"

#define FRONT_ROWS 16 /* table rows per front */
#define MAX_TRACES 4
#define MAX_LABELLED 6 /* catalogue fluids named in an objective plot */

static const char *const ACCEL_COLOR[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                          "#E69F00", "#56B4E9", "#000000"};
#define N_ACCEL_COLOR (sizeof ACCEL_COLOR / sizeof ACCEL_COLOR[0])
#define CLOUD "#c5cbd3"
#define CATALOGUE "#E69F00"
#define CATALOGUE_TEXT "#8a5300"
#define KNEE "#B2182B"

/* ---- small helpers ------------------------------------------------------ */

typedef struct page {
  rp_html *h;
  int fail;
} page;

static void chk(page *pg, int rc) {
  if (rc != 0) pg->fail = 1;
}

/* Inline a plot's SVG (takes ownership of svg) with a caption. */
static void figure(page *pg, char *svg, const char *caption) {
  if (!svg) pg->fail = 1;
  else chk(pg, rp_html_svg(pg->h, svg, caption));
  free(svg);
}

static char *plot_svg(rp_plot *p) {
  char *svg = p ? rp_plot_svg(p) : NULL;
  rp_plot_destroy(p);
  return svg;
}

/* Two figures side by side (wrapping on narrow screens). */
static void row_open(page *pg) { chk(pg, rp_html_raw(pg->h, "<div style=\"display:flex;flex-wrap:wrap;gap:14px\">\n")); }
static void cell_open(page *pg) { chk(pg, rp_html_raw(pg->h, "<div style=\"flex:1 1 470px;min-width:0\">\n")); }
static void div_close(page *pg) { chk(pg, rp_html_raw(pg->h, "</div>\n")); }

typedef struct xy {
  double *x, *y, *v;
  size_t n, cap;
  int fail;
} xy;

static void xy_add(xy *a, double x, double y, double v) {
  if (a->fail) return;
  if (a->n == a->cap) {
    size_t cap = a->cap ? 2 * a->cap : 64;
    double *nx = realloc(a->x, cap * sizeof *nx);
    if (nx) a->x = nx;
    double *ny = nx ? realloc(a->y, cap * sizeof *ny) : NULL;
    if (ny) a->y = ny;
    double *nv = ny ? realloc(a->v, cap * sizeof *nv) : NULL;
    if (nv) a->v = nv;
    if (!nv) {
      a->fail = 1;
      return;
    }
    a->cap = cap;
  }
  a->x[a->n] = x, a->y[a->n] = y, a->v[a->n] = v;
  a->n++;
}

static void xy_free(xy *a) {
  free(a->x), free(a->y), free(a->v);
  memset(a, 0, sizeof *a);
}

static const char *design_name(const dsg_problem *pb, const char *path) {
  const char *name = pb->base ? pb->base->text[AB_KEY_NAME] : NULL;
  return name && *name ? name : path;
}

static int usable(const dsg_point *p) {
  return dsg_feasible(p) && isfinite(p->peak_amplitude_m) && isfinite(p->sync_delay_s);
}

/* A number with three decimals, "-" when there is none (a failed run). */
static const char *num(char *buf, size_t n, double v) {
  if (!isfinite(v)) snprintf(buf, n, "-");
  else snprintf(buf, n, "%.3f", v);
  return buf;
}

/* Positions in s->front of at most max rows: both ends, the knee, and points
 * nearest evenly spaced arc lengths along the front (objectives scaled to
 * the front's range), ascending. */
static size_t thin_front(const dsg_point *pts, const size_t *front, size_t m, int knee, size_t max,
                         size_t *pos) {
  if (m <= max) {
    for (size_t j = 0; j < m; j++) pos[j] = j;
    return m;
  }
  double lo1 = INFINITY, hi1 = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
  for (size_t j = 0; j < m; j++) {
    const dsg_point *p = &pts[front[j]];
    lo1 = fmin(lo1, p->peak_amplitude_m), hi1 = fmax(hi1, p->peak_amplitude_m);
    lo2 = fmin(lo2, p->sync_delay_s), hi2 = fmax(hi2, p->sync_delay_s);
  }
  double s1 = hi1 > lo1 ? hi1 - lo1 : 1, s2 = hi2 > lo2 ? hi2 - lo2 : 1;
  double *arc = malloc(m * sizeof *arc);
  unsigned char *take = calloc(m, 1);
  if (!arc || !take) {
    free(arc), free(take);
    pos[0] = 0, pos[1] = m - 1;
    return 2;
  }
  arc[0] = 0;
  for (size_t j = 1; j < m; j++) {
    const dsg_point *a = &pts[front[j - 1]], *b = &pts[front[j]];
    arc[j] = arc[j - 1] + hypot((b->sync_delay_s - a->sync_delay_s) / s2,
                                (b->peak_amplitude_m - a->peak_amplitude_m) / s1);
  }
  take[0] = take[m - 1] = 1;
  if (knee >= 0) take[knee] = 1;
  size_t slots = max - 3;
  for (size_t k = 1; k <= slots; k++) {
    double target = arc[m - 1] * (double)k / (double)(slots + 1);
    size_t best = 0;
    for (size_t j = 0; j < m; j++)
      if (fabs(arc[j] - target) < fabs(arc[best] - target)) best = j;
    take[best] = 1;
  }
  size_t n = 0;
  for (size_t j = 0; j < m; j++)
    if (take[j]) pos[n++] = j;
  free(arc), free(take);
  return n;
}

/* ---- plots ------------------------------------------------------------------ */

/* Objective space of one acceleration: every evaluated feasible fluid (the
 * archive, may be NULL), the catalogue (may be NULL), the front and its knee. */
/* The front as the boundary of the region it dominates: from each point
 * across to the next one's delay, then down to its peak. */
static void staircase(xy *line, const dsg_point *pts, const size_t *front, size_t n) {
  for (size_t j = 0; j < n; j++) {
    const dsg_point *q = &pts[front[j]];
    if (j > 0) xy_add(line, q->sync_delay_s, 1e3 * pts[front[j - 1]].peak_amplitude_m, 0);
    xy_add(line, q->sync_delay_s, 1e3 * q->peak_amplitude_m, 0);
  }
}

/* Labels already placed (scaled plot coordinates): a new one is skipped
 * when it would overlap one of them (labels run to the right of a point). */
typedef struct labels {
  int n;
  double u[16], v[16];
} labels;

static int label_free(labels *L, double u, double v) {
  for (int i = 0; i < L->n; i++)
    if (fabs(u - L->u[i]) < 0.16 && fabs(v - L->v[i]) < 0.06) return 0;
  if (L->n < 16) L->u[L->n] = u, L->v[L->n] = v, L->n++;
  return 1;
}

static char *objective_plot(const char *title, const dsg_point *archive, size_t n_archive,
                            const size_t *front, size_t n_front, int knee, const dsg_sweep *sw,
                            const dsg_catalogue *cat, const dsg_point *design_fluid,
                            const char *color, int w, int h) {
  rp_plot *p = rp_plot_create(title, "synchronisation delay J2 = \xce\x94t [s]",
                              "peak whirl J1 until nominal speed [mm]");
  if (!p) return NULL;
  rp_plot_set_size(p, w, h);
  xy cloud = {0}, catal = {0}, line = {0};
  double ymax = 0, xmax = 0;
  for (size_t i = 0; archive && i < n_archive; i++)
    if (usable(&archive[i])) {
      xy_add(&cloud, archive[i].sync_delay_s, 1e3 * archive[i].peak_amplitude_m, 0);
      ymax = fmax(ymax, 1e3 * archive[i].peak_amplitude_m);
      xmax = fmax(xmax, archive[i].sync_delay_s);
    }
  for (size_t i = 0; sw && i < sw->n; i++)
    if (usable(&sw->points[i])) {
      xy_add(&catal, sw->points[i].sync_delay_s, 1e3 * sw->points[i].peak_amplitude_m, 0);
      ymax = fmax(ymax, 1e3 * sw->points[i].peak_amplitude_m);
      xmax = fmax(xmax, sw->points[i].sync_delay_s);
    }
  xy pts = {0};
  for (size_t j = 0; j < n_front; j++) {
    const dsg_point *q = &archive[front[j]];
    xy_add(&pts, q->sync_delay_s, 1e3 * q->peak_amplitude_m, 0);
    ymax = fmax(ymax, 1e3 * q->peak_amplitude_m);
    xmax = fmax(xmax, q->sync_delay_s);
  }
  staircase(&line, archive, front, n_front);
  int have_design = design_fluid && usable(design_fluid);
  if (have_design) {
    ymax = fmax(ymax, 1e3 * design_fluid->peak_amplitude_m);
    xmax = fmax(xmax, design_fluid->sync_delay_s);
  }
  double xr = xmax > 0 ? xmax * 1.04 : 1, yr = ymax > 0 ? ymax * 1.08 : 1;
  int fail = cloud.fail || catal.fail || line.fail || pts.fail;
  char label[128];
  if (cloud.n) {
    snprintf(label, sizeof label, "evaluated fluids (%zu)", cloud.n);
    fail |= rp_plot_add_points(p, label, cloud.n, cloud.x, cloud.y, CLOUD, 2.2);
  }
  if (catal.n) fail |= rp_plot_add_points(p, "catalogue fluids", catal.n, catal.x, catal.y, CATALOGUE, 4.2);
  if (pts.n) {
    snprintf(label, sizeof label, "Pareto front (%zu)", pts.n);
    if (line.n > 1) fail |= rp_plot_add_line(p, "", line.n, line.x, line.y, color, 0);
    fail |= rp_plot_add_points(p, label, pts.n, pts.x, pts.y, color, 3.2);
  }
  labels L = {0};
  if (knee >= 0) {
    const dsg_point *q = &archive[front[knee]];
    snprintf(label, sizeof label, "knee: %.3g mm\xc2\xb2/s, %.0f kg/m\xc2\xb3", q->viscosity_mm2_s,
             q->density_kg_m3);
    label_free(&L, q->sync_delay_s / xr, 1e3 * q->peak_amplitude_m / yr);
    fail |= rp_plot_add_marker(p, q->sync_delay_s, 1e3 * q->peak_amplitude_m, label, KNEE);
  }
  if (have_design) {
    const dsg_point *q = design_fluid;
    snprintf(label, sizeof label, "design's fluid: %.3g mm\xc2\xb2/s", q->viscosity_mm2_s);
    if (label_free(&L, q->sync_delay_s / xr, 1e3 * q->peak_amplitude_m / yr))
      fail |= rp_plot_add_marker(p, q->sync_delay_s, 1e3 * q->peak_amplitude_m, label, "#4a4a4a");
  }
  /* name the catalogue's non-dominated fluids where the names fit */
  for (size_t k = 0, named = 0; sw && cat && k < sw->n_front && named < MAX_LABELLED; k++) {
    const dsg_point *q = &sw->points[sw->front[k]];
    if (!label_free(&L, q->sync_delay_s / xr, 1e3 * q->peak_amplitude_m / yr)) continue;
    fail |= rp_plot_add_marker(p, q->sync_delay_s, 1e3 * q->peak_amplitude_m,
                               cat->fluid[sw->front[k]].name, CATALOGUE_TEXT);
    named++;
  }
  rp_plot_set_xrange(p, 0, xr);
  rp_plot_set_yrange(p, 0, yr);
  xy_free(&cloud), xy_free(&catal), xy_free(&line), xy_free(&pts);
  if (fail) {
    rp_plot_destroy(p);
    return NULL;
  }
  return plot_svg(p);
}

/* The fronts of every acceleration in one objective plot. */
static char *fronts_plot(const dsg_study *s) {
  rp_plot *p = rp_plot_create("Pareto fronts by run-up acceleration",
                              "synchronisation delay J2 = \xce\x94t [s]",
                              "peak whirl J1 until nominal speed [mm]");
  if (!p) return NULL;
  rp_plot_set_size(p, 1000, 420);
  int fail = 0;
  double ymax = 0, xmax = 0;
  for (int i = 0; i < s->n; i++) {
    const dsg_search *r = &s->front[i].search;
    xy line = {0}, pts = {0};
    for (size_t j = 0; j < r->n_front; j++) {
      const dsg_point *q = &r->archive[r->front[j]];
      xy_add(&pts, q->sync_delay_s, 1e3 * q->peak_amplitude_m, 0);
      ymax = fmax(ymax, 1e3 * q->peak_amplitude_m), xmax = fmax(xmax, q->sync_delay_s);
    }
    staircase(&line, r->archive, r->front, r->n_front);
    const char *color = ACCEL_COLOR[i % N_ACCEL_COLOR];
    char label[96];
    snprintf(label, sizeof label, "a = %g rad/s\xc2\xb2 (%zu point%s)", r->accel_rad_s2, r->n_front,
             r->n_front == 1 ? "" : "s");
    fail |= line.fail || pts.fail;
    if (line.n > 1) fail |= rp_plot_add_line(p, "", line.n, line.x, line.y, color, 0);
    if (pts.n) fail |= rp_plot_add_points(p, label, pts.n, pts.x, pts.y, color, 3.6);
    if (r->knee >= 0) {
      const dsg_point *q = &r->archive[r->front[r->knee]];
      snprintf(label, sizeof label, "knee %g rad/s\xc2\xb2", r->accel_rad_s2);
      fail |= rp_plot_add_marker(p, q->sync_delay_s, 1e3 * q->peak_amplitude_m, label, color);
    }
    xy_free(&line), xy_free(&pts);
  }
  rp_plot_set_xrange(p, 0, xmax > 0 ? xmax * 1.06 : 1);
  rp_plot_set_yrange(p, 0, ymax > 0 ? ymax * 1.12 : 1);
  if (fail) {
    rp_plot_destroy(p);
    return NULL;
  }
  return plot_svg(p);
}

/* Density against viscosity (log), coloured by J1 (which = 1) or J2.
 * Points pts[big_lo, big_hi) (a grid) are drawn large, like a coarse map,
 * the others (the search's own evaluations) small on top of it. */
static char *design_space_plot(const char *title, const dsg_point *pts, size_t n, size_t big_lo,
                               size_t big_hi, double big_r, const size_t *front, size_t n_front,
                               const dsg_sweep *sw, const dsg_problem *pb, int which) {
  rp_plot *p = rp_plot_create(title, "kinematic viscosity \xce\xbd [mm\xc2\xb2/s]",
                              "density \xcf\x81 [kg/m\xc2\xb3]");
  if (!p) return NULL;
  rp_plot_set_size(p, 500, 390);
  rp_plot_set_log(p, 1, 0);
  xy big = {0}, small = {0}, bad = {0}, fr = {0}, catal = {0};
  for (size_t i = 0; i < n; i++) {
    const dsg_point *q = &pts[i];
    double v = which == 1 ? 1e3 * q->peak_amplitude_m : q->sync_delay_s;
    if (!usable(q)) xy_add(&bad, q->viscosity_mm2_s, q->density_kg_m3, 0);
    else xy_add(i >= big_lo && i < big_hi ? &big : &small, q->viscosity_mm2_s, q->density_kg_m3, v);
  }
  for (size_t j = 0; front && j < n_front; j++)
    xy_add(&fr, pts[front[j]].viscosity_mm2_s, pts[front[j]].density_kg_m3, 0);
  for (size_t i = 0; sw && i < sw->n; i++)
    xy_add(&catal, sw->points[i].viscosity_mm2_s, sw->points[i].density_kg_m3, 0);
  int fail = big.fail || small.fail || bad.fail || fr.fail || catal.fail;
  const char *bar = which == 1 ? "peak whirl J1 [mm]" : "delay J2 [s]";
  if (big.n) fail |= rp_plot_add_colored_points(p, "", big.n, big.x, big.y, big.v, bar, big_r);
  if (small.n) fail |= rp_plot_add_colored_points(p, "", small.n, small.x, small.y, small.v, bar, 2.6);
  if (bad.n) fail |= rp_plot_add_points(p, "infeasible", bad.n, bad.x, bad.y, "#9aa0a6", 2.4);
  if (catal.n) {
    fail |= rp_plot_add_points(p, "catalogue", catal.n, catal.x, catal.y, "#000000", 4.4);
    fail |= rp_plot_add_points(p, "", catal.n, catal.x, catal.y, "#ffffff", 2.6);
  }
  if (fr.n) {
    fail |= rp_plot_add_points(p, "", fr.n, fr.x, fr.y, "#ffffff", 3.8);
    fail |= rp_plot_add_points(p, "front", fr.n, fr.x, fr.y, "#e8175d", 2.6);
  }
  rp_plot_set_xrange(p, pb->nu_min, pb->nu_max);
  double pad = 0.03 * (pb->rho_max - pb->rho_min) + 1;
  rp_plot_set_yrange(p, pb->rho_min - pad, pb->rho_max + pad);
  xy_free(&big), xy_free(&small), xy_free(&bad), xy_free(&fr), xy_free(&catal);
  if (fail) {
    rp_plot_destroy(p);
    return NULL;
  }
  return plot_svg(p);
}

typedef struct trace_set {
  int n;
  dsg_trace tr[MAX_TRACES];
  const char *label[MAX_TRACES];
  const char *color[MAX_TRACES];
} trace_set;

static void traces_free(trace_set *t) {
  for (int i = 0; i < t->n; i++) dsg_trace_free(&t->tr[i]);
  t->n = 0;
}

/* Add the run-up of a fluid unless one with the same fluid is there. */
static int trace_add(ab_ctx *ctx, const dsg_problem *pb, trace_set *t, double rho, double nu,
                     const char *label, const char *color) {
  for (int i = 0; i < t->n; i++)
    if (t->tr[i].point.density_kg_m3 == rho && t->tr[i].point.viscosity_mm2_s == nu) return AB_OK;
  if (t->n == MAX_TRACES) return AB_OK;
  int status = dsg_trace_run(ctx, pb, rho, nu, &t->tr[t->n]);
  if (status != AB_OK) {
    /* a failing run is left out of the picture, not the report */
    ab_ctx_clear(ctx);
    return AB_OK;
  }
  t->label[t->n] = label, t->color[t->n] = color;
  t->n++;
  return AB_OK;
}

static char *traces_figure(const char *title, const trace_set *t, const dsg_problem *pb) {
  rp_figure *f = rp_figure_create(title);
  rp_plot *speed = rp_plot_create(NULL, NULL, "ball speed [rad/s]");
  rp_plot *amp = rp_plot_create(NULL, "time [s]", "whirl amplitude [mm]");
  int fail = !f || !speed || !amp;
  if (!fail) {
    rp_plot_set_size(speed, 1000, 300);
    rp_plot_set_size(amp, 1000, 230);
    const dsg_trace *r0 = &t->tr[0];
    if (t->n > 0)
      fail |= rp_plot_add_line(speed, "rotor", r0->n, r0->t, r0->rotor_speed, "#9aa0a6", 1);
    for (int i = 0; i < t->n && !fail; i++) {
      const dsg_trace *r = &t->tr[i];
      char label[200];
      snprintf(label, sizeof label, "%s: %.3g mm\xc2\xb2/s, %.0f kg/m\xc2\xb3", t->label[i],
               r->point.viscosity_mm2_s, r->point.density_kg_m3);
      double *mm = malloc(r->n * sizeof *mm);
      if (!mm) {
        fail = 1;
        break;
      }
      for (size_t k = 0; k < r->n; k++) mm[k] = 1e3 * r->amplitude[k];
      fail |= rp_plot_add_line(speed, label, r->n, r->t, r->ball_speed, t->color[i], 0);
      fail |= rp_plot_add_line(amp, "", r->n, r->t, mm, t->color[i], 0);
      free(mm);
    }
    double t_nom = pb->base->value[AB_KEY_DRIVE_NOMINAL] / pb->accel_rad_s2;
    fail |= rp_plot_add_vline(speed, t_nom, "nominal speed");
    fail |= rp_plot_add_vline(amp, t_nom, "");
  }
  if (fail) {
    rp_figure_destroy(f), rp_plot_destroy(speed), rp_plot_destroy(amp);
    return NULL;
  }
  int rc = rp_figure_add(f, speed);
  rc |= rp_figure_add(f, amp);
  char *svg = rc ? NULL : rp_figure_svg(f);
  rp_figure_destroy(f);
  return svg;
}

/* ---- tables ------------------------------------------------------------------ */

typedef struct table {
  int ncols, n, cap; /* n cells written, row-major */
  char **cells;
  int fail;
} table;

static void cell(table *t, const char *fmt, ...) AB_PRINTF(2, 3);
static void cell(table *t, const char *fmt, ...) {
  if (t->fail) return;
  if (t->n == t->cap) {
    int cap = t->cap ? 2 * t->cap : 64;
    char **c = realloc(t->cells, (size_t)cap * sizeof *c);
    if (!c) {
      t->fail = 1;
      return;
    }
    t->cells = c, t->cap = cap;
  }
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (!(t->cells[t->n] = strdup(buf))) t->fail = 1;
  else t->n++;
}

static void table_emit(page *pg, table *t, const char *caption, const char *const *header) {
  if (t->fail || t->n % t->ncols) pg->fail = 1;
  else chk(pg, rp_html_table(pg->h, caption, t->ncols, header, t->n / t->ncols,
                             (const char *const *)t->cells));
  for (int i = 0; i < t->n; i++) free(t->cells[i]);
  free(t->cells);
  memset(t, 0, sizeof *t);
}

/* ---- the optimise page ------------------------------------------------------- */

typedef struct sens {
  size_t n;
  size_t pos[FRONT_ROWS]; /* thinned positions in the front */
  dsg_point lo[FRONT_ROWS], hi[FRONT_ROWS]; /* at 0.9 nu and 1.1 nu */
} sens;

static int sensitivity(ab_ctx *ctx, const dsg_search *r, const dsg_problem *pb, int n_threads,
                       sens *out) {
  out->n = thin_front(r->archive, r->front, r->n_front, r->knee, FRONT_ROWS, out->pos);
  double rho[2 * FRONT_ROWS], nu[2 * FRONT_ROWS];
  dsg_point pts[2 * FRONT_ROWS];
  for (size_t j = 0; j < out->n; j++) {
    const dsg_point *q = &r->archive[r->front[out->pos[j]]];
    rho[2 * j] = rho[2 * j + 1] = q->density_kg_m3;
    nu[2 * j] = 0.9 * q->viscosity_mm2_s, nu[2 * j + 1] = 1.1 * q->viscosity_mm2_s;
  }
  int status = dsg_evaluate_batch(ctx, pb, n_threads, 2 * out->n, rho, nu, pts);
  for (size_t j = 0; status == AB_OK && j < out->n; j++) out->lo[j] = pts[2 * j], out->hi[j] = pts[2 * j + 1];
  return status;
}

static void front_table(page *pg, const dsg_search *r, const sens *sn) {
  static const char *const header[] = {"", "\xcf\x81 [kg/m\xc2\xb3]", "\xce\xbd [mm\xc2\xb2/s]",
                                       "\xce\xb2_fl [N m s/rad]", "J1 peak [mm]",
                                       "J1 at 0.9\xce\xbd / 1.1\xce\xbd [mm]", "J2 \xce\x94t [s]",
                                       "residual [\xc2\xb5m]", "pos. error [mrad]"};
  table t = {.ncols = 9};
  char a[32], b[32];
  for (size_t j = 0; j < sn->n; j++) {
    size_t pos = sn->pos[j];
    const dsg_point *q = &r->archive[r->front[pos]];
    const char *role = (int)pos == r->knee ? "knee" : pos == 0 ? "shortest delay" : pos + 1 == r->n_front ? "lowest peak" : "";
    if ((int)pos == r->knee && r->n_front == 1) role = "knee (only point)";
    cell(&t, "%s", role);
    cell(&t, "%.1f", q->density_kg_m3);
    cell(&t, "%.4g", q->viscosity_mm2_s);
    cell(&t, "%.3g", q->beta_fl);
    cell(&t, "%.3f", 1e3 * q->peak_amplitude_m);
    cell(&t, "%s / %s", num(a, sizeof a, 1e3 * sn->lo[j].peak_amplitude_m),
         num(b, sizeof b, 1e3 * sn->hi[j].peak_amplitude_m));
    cell(&t, "%.3f", q->sync_delay_s);
    cell(&t, "%.2f", 1e6 * q->residual_amplitude_m);
    cell(&t, "%.1f", 1e3 * q->positioning_error_rad);
  }
  char caption[160];
  snprintf(caption, sizeof caption, "a = %g rad/s\xc2\xb2: %zu of %zu front points (ends and knee always shown)",
           r->accel_rad_s2, sn->n, r->n_front);
  table_emit(pg, &t, caption, header);
}

static void catalogue_table(page *pg, const dsg_sweep *sw, const dsg_catalogue *cat, int only_front) {
  static const char *const header[] = {"fluid", "\xcf\x81 [kg/m\xc2\xb3]", "\xce\xbd [mm\xc2\xb2/s]",
                                       "J1 peak [mm]", "J2 \xce\x94t [s]", "residual [\xc2\xb5m]",
                                       "status", "source"};
  table t = {.ncols = 8};
  for (size_t i = 0; i < sw->n; i++) {
    const dsg_point *q = &sw->points[i];
    int on = 0;
    for (size_t k = 0; k < sw->n_front; k++) on |= sw->front[k] == i;
    if (only_front && !on) continue;
    char why[256];
    cell(&t, "%s", cat->fluid[i].name);
    cell(&t, "%.1f", q->density_kg_m3);
    cell(&t, "%.4g", q->viscosity_mm2_s);
    cell(&t, "%.3f", 1e3 * q->peak_amplitude_m);
    cell(&t, "%.3f", q->sync_delay_s);
    cell(&t, "%.2f", 1e6 * q->residual_amplitude_m);
    cell(&t, "%s%s", on ? "non-dominated" : dsg_feasible(q) ? "dominated" : "infeasible: ",
         dsg_feasible(q) ? "" : sw->why && sw->why[i] ? sw->why[i]
                              : dsg_infeasible_text(q->infeasible, why, sizeof why));
    cell(&t, "%s", cat->fluid[i].source);
  }
  char caption[128];
  snprintf(caption, sizeof caption, "a = %g rad/s\xc2\xb2: %s", sw->accel_rad_s2,
           only_front ? "the catalogue's non-dominated fluids" : "every catalogue fluid");
  table_emit(pg, &t, caption, header);
}

/* J1 and J2 against temperature: the knee (as a silicone oil; may be NULL)
 * and the catalogue's non-dominated fluids (sw may be NULL). */
static void temperature_table(page *pg, const dsg_problem *pb, const dsg_point *knee, int n_knee,
                              const dsg_sweep *sw, const dsg_catalogue *cat) {
  static const char *const header[] = {"fluid", "T [Â°" "C]", "Î½ [mmÂ²/s]",
                                       "J1 peak [mm]", "J2 Ît [s]", "status"};
  table t = {.ncols = 6};
  char why[256];
  for (int k = 0; knee && k < n_knee; k++) {
    cell(&t, "%s", k ? "" : "knee (as a silicone oil)");
    cell(&t, "%g", dsg_problem_temp(pb, k));
    cell(&t, "%.4g", knee[k].viscosity_mm2_s);
    cell(&t, "%.3f", 1e3 * knee[k].peak_amplitude_m);
    cell(&t, "%.3f", knee[k].sync_delay_s);
    cell(&t, "%s", dsg_feasible(&knee[k]) ? "" : dsg_infeasible_text(knee[k].infeasible, why, sizeof why));
  }
  for (size_t j = 0; sw && sw->temp_points && j < sw->n_front; j++) {
    size_t i = sw->front[j];
    for (size_t k = 0; k < sw->n_temps; k++) {
      const dsg_point *q = &sw->temp_points[i * sw->n_temps + k];
      cell(&t, "%s", k ? "" : cat->fluid[i].name);
      cell(&t, "%g", sw->temps_c[k]);
      cell(&t, "%.4g", q->viscosity_mm2_s);
      cell(&t, "%.3f", 1e3 * q->peak_amplitude_m);
      cell(&t, "%.3f", q->sync_delay_s);
      cell(&t, "%s", dsg_feasible(q) ? "" : dsg_infeasible_text(q->infeasible, why, sizeof why));
    }
  }
  char caption[256];
  snprintf(caption, sizeof caption,
           "Over the design's temperature range %g .. %g Â°" "C: each fluid is judged by its "
           "worst case (viscosity from each fluid's viscosity_law)", pb->t_min_c, pb->t_max_c);
  if (t.n) table_emit(pg, &t, caption, header);
}

static void method_text(page *pg, const dsg_problem *pb, const dsg_search *r) {
  char p[1600];
  snprintf(p, sizeof p,
           "Decision variables: fluid density %.0f to %.0f kg/m\xc2\xb3 and viscosity %.3g to %.3g "
           "mm\xc2\xb2/s (searched in log10), from the design's search.* keys. The ball's "
           "balancing capacity follows the density, m_e = (\xcf\x81_b \xe2\x88\x92 \xcf\x81_fl) V. "
           "\xce\xb2_fl of each fluid is carried from the design's fluid (\xcf\x81 = %.0f kg/m\xc2\xb3, "
           "\xce\xbd = %.3g mm\xc2\xb2/s, \xce\xb2_fl = %.3g N m s/rad) by the Ekman scaling "
           "\xce\xb2 \xe2\x88\x9d \xcf\x81 \xe2\x88\x9a\xce\xbd (docs/model.md \xc2\xa7" "4): a modelling "
           "assumption, not a measurement. Every run holds nominal speed for %.3g s after the ramp, "
           "whatever the acceleration.",
           pb->rho_min, pb->rho_max, pb->nu_min, pb->nu_max, pb->rho_ref, pb->nu_ref, pb->beta_ref,
           pb->hold_s);
  chk(pg, rp_html_paragraph(pg->h, p));
  char c1[64] = "none", c2[64] = "none";
  if (isfinite(pb->max_residual_m)) snprintf(c1, sizeof c1, "%.3g \xc2\xb5m", 1e6 * pb->max_residual_m);
  if (isfinite(pb->max_pos_err_rad)) snprintf(c2, sizeof c2, "%.3g rad", pb->max_pos_err_rad);
  snprintf(p, sizeof p,
           "Search, per acceleration (%ld simulations at the last one): a %d \xc3\x97 %d grid of "
           "density \xc3\x97 log viscosity, then an \xce\xb5-constraint sweep over %d bounds: "
           "minimise J1 subject to J2 \xe2\x89\xa4 \xce\xb5 with NLopt's DIRECT-L (%d evaluations, "
           "global) for a starting point and COBYLA (%d, local) from the best admissible point "
           "seen. J2 is the last time the ball leaves the 1 %% band, so it jumps with the "
           "parameters: both methods are derivative-free. Every evaluation is kept; the "
           "non-dominated feasible ones form the front. Constraints: residual vibration %s, "
           "positioning error %s; a run that never synchronises is infeasible.",
           r->evaluations, r->plan.n_rho, r->plan.n_nu, r->plan.n_eps, r->plan.global_evals,
           r->plan.local_evals, c1, c2);
  chk(pg, rp_html_paragraph(pg->h, p));
  snprintf(p, sizeof p,
           "Hypervolume: the area of objective space the front dominates, up to the reference point "
           "J1 = %.3g mm (the steady resonance amplitude with the balls' whole capacity on the heavy "
           "side, (m_u r_u + \xce\xa3 m_e R_b) \xcf\x89\xe2\x82\x81 / c, at the lowest density) and "
           "J2 = %.3g s (never synchronised); normalised, it is that area over the reference box. "
           "The knee is the front point farthest below the straight line between the front's ends, "
           "both objectives scaled to the front's range.",
           1e3 * pb->ref_peak_m, pb->ref_delay_s);
  chk(pg, rp_html_paragraph(pg->h, p));
}

int rp_pareto_optimise_html(ab_ctx *ctx, const char *design_path, const char *command,
                            const dsg_study *s, const dsg_catalogue *cat, int n_threads,
                            char **html) {
  *html = NULL;
  if (!s || s->n < 1) return ab_fail(ctx, AB_ERR_ARG, "fluid design report: no fronts");
  const dsg_problem *pb0 = &s->front[0].problem;
  char title[512];
  snprintf(title, sizeof title, "Fluid design: %s", design_name(pb0, design_path));
  page pg = {rp_html_create(title), 0};
  if (!pg.h) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design report");
  int status = AB_OK;
  char buf[1600], v[256];

  /* summary cards */
  chk(&pg, rp_html_keyvalue(pg.h, "design", design_path));
  if (s->n > 0) chk(&pg, rp_html_design_warnings(pg.h, s->front[0].problem.base));
  size_t len = 0;
  for (int i = 0; i < s->n && len < sizeof v; i++)
    len += (size_t)snprintf(v + len, sizeof v - len, "%s%g", i ? ", " : "", s->front[i].search.accel_rad_s2);
  snprintf(buf, sizeof buf, "%s rad/s\xc2\xb2", v);
  chk(&pg, rp_html_keyvalue(pg.h, "run-up accelerations", buf));
  snprintf(buf, sizeof buf, "%ld in %.1f s", s->evaluations, s->wall_time_s);
  chk(&pg, rp_html_keyvalue(pg.h, "simulations", buf));
  /* the recommendation at the design's own acceleration (else the first) */
  int home = 0;
  for (int i = 0; i < s->n; i++)
    if (s->front[i].search.accel_rad_s2 == pb0->design_accel_rad_s2) home = i;
  const dsg_search *hr = &s->front[home].search;
  if (hr->knee >= 0) {
    const dsg_point *q = &hr->archive[hr->front[hr->knee]];
    char key[96];
    snprintf(key, sizeof key, "knee at %g rad/s\xc2\xb2", hr->accel_rad_s2);
    snprintf(buf, sizeof buf, "%.3g mm\xc2\xb2/s, %.0f kg/m\xc2\xb3", q->viscosity_mm2_s, q->density_kg_m3);
    chk(&pg, rp_html_keyvalue(pg.h, key, buf));
  }
  chk(&pg, rp_html_paragraph(pg.h,
      "The fluid sets how fast the ball follows the rotor. J1 is the peak whirl amplitude of the "
      "rotor until it reaches nominal speed (passing the critical speed), J2 the synchronisation "
      "delay \xce\x94t: how long after reaching nominal speed the ball last leaves the 1 % band "
      "around it. Both are minimised. Each front holds the fluids no other evaluated fluid beats "
      "in both; the knee is the recommended compromise."));

  /* at a glance: one row per acceleration */
  {
    static const char *const header[] = {"a [rad/s\xc2\xb2]", "front points", "knee \xcf\x81 [kg/m\xc2\xb3]",
                                         "knee \xce\xbd [mm\xc2\xb2/s]", "J1 [mm]",
                                         "J1 at 0.9\xce\xbd / 1.1\xce\xbd [mm]", "J2 [s]",
                                         "hypervolume", "catalogue", "catalogue's knee"};
    table t = {.ncols = 10};
    for (int i = 0; i < s->n; i++) {
      const dsg_study_front *f = &s->front[i];
      const dsg_search *r = &f->search;
      cell(&t, "%g", r->accel_rad_s2);
      cell(&t, "%zu", r->n_front);
      if (r->knee >= 0) {
        const dsg_point *k = &r->archive[r->front[r->knee]];
        cell(&t, "%.0f", k->density_kg_m3);
        cell(&t, "%.3g", k->viscosity_mm2_s);
        cell(&t, "%.3f", 1e3 * k->peak_amplitude_m);
        cell(&t, "%.3f / %.3f", 1e3 * f->knee_lo.peak_amplitude_m, 1e3 * f->knee_hi.peak_amplitude_m);
        cell(&t, "%.3f", k->sync_delay_s);
      } else {
        for (int c = 0; c < 5; c++) cell(&t, "-");
      }
      cell(&t, "%.3f", r->hypervolume_normalised);
      if (f->have_sweep) {
        int ck = dsg_knee(f->sweep.points, f->sweep.front, f->sweep.n_front, NULL, NULL);
        cell(&t, "%.3f", f->sweep.hypervolume_normalised);
        cell(&t, "%s", ck >= 0 ? cat->fluid[f->sweep.front[ck]].name : "-");
      } else {
        cell(&t, "-"), cell(&t, "-");
      }
    }
    table_emit(&pg, &t,
               "At a glance: the knee of each front, its peak if the viscosity is 10 % off, and the "
               "hypervolumes (fraction of the reference box) of the front and of the catalogue alone",
               header);
  }

  chk(&pg, rp_html_heading(pg.h, 2, "Trade-off fronts"));
  figure(&pg, fronts_plot(s),
         "Each acceleration's front (lower left is better). A front of one point means one fluid "
         "was best in both objectives at that acceleration.");

  /* run-ups first: the design's own fluid also goes into the objective plots */
  trace_set *traces = calloc((size_t)s->n, sizeof *traces);
  if (!traces) status = ab_fail(ctx, AB_ERR_NOMEM, "fluid design report");
  for (int i = 0; i < s->n && status == AB_OK; i++) {
    const dsg_study_front *f = &s->front[i];
    const dsg_search *r = &f->search;
    trace_set *t = &traces[i];
    trace_add(ctx, &f->problem, t, f->problem.rho_ref, f->problem.nu_ref, "design's fluid", "#6b6b6b");
    if (r->knee >= 0) {
      const dsg_point *k = &r->archive[r->front[r->knee]];
      const dsg_point *lo = &r->archive[r->front[0]], *hi = &r->archive[r->front[r->n_front - 1]];
      trace_add(ctx, &f->problem, t, k->density_kg_m3, k->viscosity_mm2_s, "knee", KNEE);
      trace_add(ctx, &f->problem, t, lo->density_kg_m3, lo->viscosity_mm2_s, "shortest delay", "#0072B2");
      trace_add(ctx, &f->problem, t, hi->density_kg_m3, hi->viscosity_mm2_s, "lowest peak", "#009E73");
    }
  }

  /* per acceleration: objective space and the knee in words */
  for (int i = 0; i < s->n && status == AB_OK; i++) {
    const dsg_study_front *f = &s->front[i];
    const dsg_search *r = &f->search;
    snprintf(buf, sizeof buf, "a = %g rad/s\xc2\xb2", r->accel_rad_s2);
    chk(&pg, rp_html_heading(pg.h, 3, buf));
    char caption[600], failed[96] = "";
    if (r->failed)
      snprintf(failed, sizeof failed, " %ld run%s failed in the solver and %s left out.", r->failed,
               r->failed == 1 ? "" : "s", r->failed == 1 ? "is" : "are");
    snprintf(caption, sizeof caption,
             "Objective space at %g rad/s\xc2\xb2: %ld simulations, %zu on the front (the line is "
             "the edge of what it dominates), hypervolume %.4g m s (%.3f of the reference box)%s.%s",
             r->accel_rad_s2, r->evaluations, r->n_front, r->hypervolume_m_s, r->hypervolume_normalised,
             f->have_sweep ? "; catalogue fluids in orange, the non-dominated ones named" : "", failed);
    const dsg_point *design_fluid = traces[i].n ? &traces[i].tr[0].point : NULL;
    figure(&pg,
           objective_plot(NULL, r->archive, r->n_archive, r->front, r->n_front, r->knee,
                          f->have_sweep ? &f->sweep : NULL, cat, design_fluid,
                          ACCEL_COLOR[i % N_ACCEL_COLOR], 1000, 400),
           caption);
    snprintf(buf, sizeof buf, "Knee: %s", f->knee_why);
    chk(&pg, rp_html_paragraph(pg.h, buf));
    if (f->have_sweep) {
      snprintf(buf, sizeof buf,
               "Catalogue at %g rad/s\xc2\xb2: hypervolume %.4g m s (the front: %.4g m s).",
               r->accel_rad_s2, f->sweep.hypervolume_m_s, r->hypervolume_m_s);
      chk(&pg, rp_html_paragraph(pg.h, buf));
    }
  }

  chk(&pg, rp_html_heading(pg.h, 2, "Design space"));
  chk(&pg, rp_html_paragraph(pg.h,
      "Every evaluated fluid, coloured by each objective: the large dots are the search's grid, "
      "the small ones its DIRECT-L and COBYLA evaluations, which gather where the front is. Front "
      "points are pink, catalogue fluids open circles. Bands across the viscosity axis in J1 are "
      "the ball slipping one revolution more or less against the rotor before the critical speed: "
      "where it is at the passage sets the peak."));
  for (int i = 0; i < s->n && status == AB_OK; i++) {
    const dsg_study_front *f = &s->front[i];
    const dsg_search *r = &f->search;
    double dx = 350.0 / (r->plan.n_nu > 1 ? r->plan.n_nu - 1 : 1);
    double dy = 290.0 / (r->plan.n_rho > 1 ? r->plan.n_rho - 1 : 1);
    double big_r = fmin(fmax(0.55 * fmin(dx, dy), 3), 12);
    row_open(&pg);
    for (int which = 1; which <= 2; which++) {
      snprintf(buf, sizeof buf, "%s at %g rad/s\xc2\xb2", which == 1 ? "J1 peak whirl" : "J2 delay",
               r->accel_rad_s2);
      cell_open(&pg);
      figure(&pg, design_space_plot(buf, r->archive, r->n_archive, r->n_seeds, r->n_seeds + r->n_grid,
                                    big_r, r->front, r->n_front, f->have_sweep ? &f->sweep : NULL,
                                    &f->problem, which),
             NULL);
      div_close(&pg);
    }
    div_close(&pg);
  }

  chk(&pg, rp_html_heading(pg.h, 2, "Run-ups along the fronts"));
  for (int i = 0; i < s->n && status == AB_OK; i++) {
    snprintf(buf, sizeof buf, "Run-up at %g rad/s\xc2\xb2", s->front[i].search.accel_rad_s2);
    if (traces[i].n > 0)
      figure(&pg, traces_figure(buf, &traces[i], &s->front[i].problem),
             "Ball speed (top, rotor dashed) and whirl amplitude (bottom) for the knee, the front's "
             "ends and the design's own fluid.");
  }
  for (int i = 0; traces && i < s->n; i++) traces_free(&traces[i]);
  free(traces);

  chk(&pg, rp_html_heading(pg.h, 2, "The fronts in numbers"));
  chk(&pg, rp_html_paragraph(pg.h,
      "J1 at 0.9\xce\xbd / 1.1\xce\xbd is the peak whirl if the viscosity is 10 % off (about 5 K "
      "for a silicone oil): a large change there means the point sits on a narrow minimum."));
  for (int i = 0; i < s->n && status == AB_OK; i++) {
    const dsg_study_front *f = &s->front[i];
    if (f->search.n_front == 0) continue;
    sens sn;
    status = sensitivity(ctx, &f->search, &f->problem, n_threads, &sn);
    if (status == AB_OK) front_table(&pg, &f->search, &sn);
    if (status == AB_OK && f->have_sweep && f->sweep.n_front) catalogue_table(&pg, &f->sweep, cat, 1);
    if (status == AB_OK && f->problem.has_temps)
      temperature_table(&pg, &f->problem, f->knee_temps, f->n_knee_temps,
                        f->have_sweep ? &f->sweep : NULL, cat);
  }

  chk(&pg, rp_html_heading(pg.h, 2, "Method and assumptions"));
  method_text(&pg, pb0, &s->front[s->n - 1].search);
  snprintf(buf, sizeof buf, "Made by: %s", command ? command : "autobal optimise");
  chk(&pg, rp_html_paragraph(pg.h, buf));

  if (status == AB_OK && !pg.fail) *html = rp_html_string(pg.h);
  rp_html_destroy(pg.h);
  if (status != AB_OK) return status;
  if (!*html) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design report");
  return AB_OK;
}

int rp_pareto_optimise_report(ab_ctx *ctx, const char *file, const char *design_path,
                              const char *command, const dsg_study *s, const dsg_catalogue *cat,
                              int n_threads) {
  char *html;
  int status = rp_pareto_optimise_html(ctx, design_path, command, s, cat, n_threads, &html);
  if (status != AB_OK) return status;
  status = ab_file_write_atomic(ctx, file, html, strlen(html));
  free(html);
  return status;
}

/* ---- the sweep page ------------------------------------------------------------ */

int rp_pareto_sweep_html(ab_ctx *ctx, const char *design_path, const char *command, int n,
                         const dsg_problem *pb, const dsg_sweep *sw, const dsg_catalogue *cat,
                         int n_threads, char **html) {
  (void)n_threads;
  *html = NULL;
  if (n < 1) return ab_fail(ctx, AB_ERR_ARG, "fluid sweep report: nothing swept");
  char title[512], buf[1024];
  snprintf(title, sizeof title, "Fluid catalogue on %s", design_name(&pb[0], design_path));
  page pg = {rp_html_create(title), 0};
  if (!pg.h) return ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep report");
  chk(&pg, rp_html_keyvalue(pg.h, "design", design_path));
  if (n > 0) chk(&pg, rp_html_design_warnings(pg.h, pb[0].base));
  chk(&pg, rp_html_keyvalue(pg.h, "catalogue", cat->path));
  snprintf(buf, sizeof buf, "%zu", cat->n);
  chk(&pg, rp_html_keyvalue(pg.h, "fluids", buf));
  for (int i = 0; i < n; i++) {
    char key[96];
    snprintf(key, sizeof key, "non-dominated at %g rad/s\xc2\xb2", sw[i].accel_rad_s2);
    snprintf(buf, sizeof buf, "%zu", sw[i].n_front);
    chk(&pg, rp_html_keyvalue(pg.h, key, buf));
  }
  chk(&pg, rp_html_paragraph(pg.h,
      "Every fluid of the catalogue on the design: J1, the peak whirl amplitude until nominal "
      "speed, against J2, the synchronisation delay (both minimised). \xce\xb2_fl of each fluid "
      "is carried from the design's fluid by the Ekman scaling \xce\xb2 \xe2\x88\x9d "
      "\xcf\x81 \xe2\x88\x9a\xce\xbd (an assumption). The non-dominated fluids are named."));
  for (int i = 0; i < n; i++) {
    const dsg_sweep *s = &sw[i];
    snprintf(buf, sizeof buf, "a = %g rad/s\xc2\xb2", s->accel_rad_s2);
    chk(&pg, rp_html_heading(pg.h, 2, buf));
    int knee = dsg_knee(s->points, s->front, s->n_front, NULL, NULL);
    trace_set t = {0};
    trace_add(ctx, &pb[i], &t, pb[i].rho_ref, pb[i].nu_ref, "design's fluid", "#6b6b6b");
    if (knee >= 0) {
      const dsg_point *k = &s->points[s->front[knee]];
      const dsg_point *lo = &s->points[s->front[0]], *hi = &s->points[s->front[s->n_front - 1]];
      trace_add(ctx, &pb[i], &t, k->density_kg_m3, k->viscosity_mm2_s, "knee", KNEE);
      trace_add(ctx, &pb[i], &t, lo->density_kg_m3, lo->viscosity_mm2_s, "shortest delay", "#0072B2");
      trace_add(ctx, &pb[i], &t, hi->density_kg_m3, hi->viscosity_mm2_s, "lowest peak", "#009E73");
    }
    char caption[300];
    snprintf(caption, sizeof caption,
             "Catalogue fluids in objective space; the line is the edge of what the non-dominated "
             "ones dominate (hypervolume %.4g m s, %.3f of the reference box).",
             s->hypervolume_m_s, s->hypervolume_normalised);
    figure(&pg, objective_plot(NULL, s->points, 0, s->front, s->n_front, knee, s, cat,
                               t.n ? &t.tr[0].point : NULL, ACCEL_COLOR[i % N_ACCEL_COLOR], 1000, 400),
           caption);
    row_open(&pg);
    for (int which = 1; which <= 2; which++) {
      snprintf(buf, sizeof buf, "%s at %g rad/s\xc2\xb2", which == 1 ? "J1 peak whirl" : "J2 delay",
               s->accel_rad_s2);
      cell_open(&pg);
      figure(&pg, design_space_plot(buf, s->points, s->n, 0, s->n, 5.0, s->front, s->n_front, NULL,
                                    &pb[i], which),
             NULL);
      div_close(&pg);
    }
    div_close(&pg);
    snprintf(buf, sizeof buf, "Run-up at %g rad/s\xc2\xb2", s->accel_rad_s2);
    if (t.n > 0)
      figure(&pg, traces_figure(buf, &t, &pb[i]),
             "Ball speed (top, rotor dashed) and whirl amplitude (bottom) for the catalogue's knee, "
             "its ends and the design's own fluid.");
    traces_free(&t);
    catalogue_table(&pg, s, cat, 0);
    if (pb[i].has_temps) temperature_table(&pg, &pb[i], NULL, 0, s, cat);
  }
  snprintf(buf, sizeof buf, "Made by: %s", command ? command : "autobal sweep");
  chk(&pg, rp_html_paragraph(pg.h, buf));
  if (!pg.fail) *html = rp_html_string(pg.h);
  rp_html_destroy(pg.h);
  if (!*html) return ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep report");
  return AB_OK;
}

int rp_pareto_sweep_report(ab_ctx *ctx, const char *file, const char *design_path,
                           const char *command, int n, const dsg_problem *pb, const dsg_sweep *sw,
                           const dsg_catalogue *cat, int n_threads) {
  char *html;
  int status = rp_pareto_sweep_html(ctx, design_path, command, n, pb, sw, cat, n_threads, &html);
  if (status != AB_OK) return status;
  status = ab_file_write_atomic(ctx, file, html, strlen(html));
  free(html);
  return status;
}
