/* pareto_tables.c -- the fluid design report's tables and its method
 * text (pareto_impl.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "core/ctx.h"
#include "core/design.h"
#include "design/design_json.h"
#include "design/front.h"
#include "pareto_impl.h"

/* A number with three decimals, "-" when there is none (a failed run). */
static const char *num(char *buf, size_t n, double v) {
  if (!isfinite(v)) snprintf(buf, n, "-");
  else snprintf(buf, n, "%.3f", v);
  return buf;
}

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

void rpp_glance_table(page *pg, const dsg_study *s, const dsg_catalogue *cat) {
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
  table_emit(pg, &t,
             "At a glance: the knee of each front, its peak if the viscosity is 10 % off, and the "
             "hypervolumes (fraction of the reference box) of the front and of the catalogue alone",
             header);
}

void rpp_front_table(page *pg, const dsg_search *r, const dsg_front_rows *sn) {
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

void rpp_catalogue_table(page *pg, const dsg_sweep *sw, const dsg_catalogue *cat, int only_front) {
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

void rpp_method_text(page *pg, const dsg_problem *pb, const dsg_search *r) {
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
           r->simulations, r->plan.n_rho, r->plan.n_nu, r->plan.n_eps, r->plan.global_evals,
           r->plan.local_evals, c1, c2);
  chk(pg, rp_html_paragraph(pg->h, p));
  if (pb->has_temps) {
    snprintf(p, sizeof p,
             "Over temperature: the search is worst-case over the design's range %g .. %g "
             "\xc2\xb0" "C. A searched viscosity is the fluid's at 25 \xc2\xb0" "C; over the range it "
             "follows Andrade's law (ln \xce\xbd linear in 1/T) through the viscosity temperature "
             "coefficient %.2f (search.viscosity_vtc; 1 \xe2\x88\x92 \xce\xbd(98.9 \xc2\xb0" "C) / "
             "\xce\xbd(37.8 \xc2\xb0" "C)), as a silicone oil. Every point, the knee and its 0.9\xce\xbd "
             "/ 1.1\xce\xbd neighbours are run at %d temperatures and judged by the largest J1 and J2 "
             "(infeasible if any temperature is), as each catalogue fluid is by its own law. The "
             "run-up plots show the fluids at 25 \xc2\xb0" "C.",
             pb->t_min_c, pb->t_max_c, pb->search_vtc, pb->n_temps);
    chk(pg, rp_html_paragraph(pg->h, p));
  }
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

void rpp_temperature_table(page *pg, const dsg_problem *pb, const dsg_point *knee, int n_knee,
                           const dsg_sweep *sw, const dsg_catalogue *cat) {
  static const char *const header[] = {"fluid", "T [\302\260C]", "\xce\xbd [mm\xc2\xb2/s]",
                                       "J1 peak [mm]", "J2 \xce\x94t [s]", "status"};
  table t = {.ncols = 6};
  char why[256];
  for (int k = 0; knee && k < n_knee; k++) {
    cell(&t, "%s", k ? "" : "knee (as a silicone oil, search.viscosity_vtc)");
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
           "Over the design's temperature range %g .. %g \xc2\xb0" "C: each fluid is judged by its "
           "worst case (viscosity from each fluid's viscosity_law)", pb->t_min_c, pb->t_max_c);
  if (t.n) table_emit(pg, &t, caption, header);
}
