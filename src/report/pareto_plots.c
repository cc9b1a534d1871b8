/* pareto_plots.c -- the fluid design report's figures (pareto_impl.h):
 * objective space, all fronts, the design space, run-ups. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/design.h"
#include "design/front.h"
#include "pareto_impl.h"

static char *plot_svg(rp_plot *p) {
  char *svg = p ? rp_plot_svg(p) : NULL;
  rp_plot_destroy(p);
  return svg;
}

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

static int usable(const dsg_point *p) {
  return dsg_feasible(p) && isfinite(p->peak_amplitude_m) && isfinite(p->sync_delay_s);
}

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

char *rpp_objective_plot(const char *title, const dsg_point *archive, size_t n_archive,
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
char *rpp_fronts_plot(const dsg_study *s) {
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
char *rpp_design_space_plot(const char *title, const dsg_point *pts, size_t n, size_t big_lo,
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

/* Name and colour of each run-up role (design/report_runs.h). */
static const struct { const char *label, *color; } ROLE[DSG_N_TRACE_ROLES] = {
    [DSG_TRACE_DESIGN] = {"design's fluid", "#6b6b6b"},
    [DSG_TRACE_KNEE] = {"knee", KNEE},
    [DSG_TRACE_SHORTEST] = {"shortest delay", "#0072B2"},
    [DSG_TRACE_LOWEST] = {"lowest peak", "#009E73"},
};

char *rpp_traces_figure(const char *title, const dsg_traces *t, const dsg_problem *pb) {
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
      snprintf(label, sizeof label, "%s: %.3g mm\xc2\xb2/s, %.0f kg/m\xc2\xb3", ROLE[t->role[i]].label,
               r->point.viscosity_mm2_s, r->point.density_kg_m3);
      double *mm = malloc(r->n * sizeof *mm);
      if (!mm) {
        fail = 1;
        break;
      }
      for (size_t k = 0; k < r->n; k++) mm[k] = 1e3 * r->amplitude[k];
      fail |= rp_plot_add_line(speed, label, r->n, r->t, r->ball_speed, ROLE[t->role[i]].color, 0);
      fail |= rp_plot_add_line(amp, "", r->n, r->t, mm, ROLE[t->role[i]].color, 0);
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

