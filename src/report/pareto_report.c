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
#include "design/front.h"
#include "pareto_impl.h"


static const char *design_name(const dsg_problem *pb, const char *path) {
  const char *name = pb->base ? pb->base->text[AB_KEY_NAME] : NULL;
  return name && *name ? name : path;
}

int rp_pareto_optimise_html(ab_ctx *ctx, const char *design_path, const char *command,
                            const dsg_study *s, const dsg_study_shown *shown,
                            const dsg_catalogue *cat, char **html) {
  *html = NULL;
  if (!s || s->n < 1) return ab_fail(ctx, AB_ERR_ARG, "fluid design report: no fronts");
  if (!shown || shown->n != s->n)
    return ab_fail(ctx, AB_ERR_ARG, "fluid design report: the shown runs do not match the study");
  const dsg_problem *pb0 = &s->front[0].problem;
  char title[512];
  snprintf(title, sizeof title, "Fluid design: %s", design_name(pb0, design_path));
  page pg = {rp_html_create(title), 0};
  if (!pg.h) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design report");
  char buf[1600], v[256];

  /* summary cards */
  chk(&pg, rp_html_keyvalue(pg.h, "design", design_path));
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

  rpp_glance_table(&pg, s, cat);

  if (s->n > 0) chk(&pg, rp_html_design_warnings(pg.h, s->front[0].problem.base));
  chk(&pg, rp_html_heading(pg.h, 2, "Trade-off fronts"));
  figure(&pg, rpp_fronts_plot(s),
         "Each acceleration's front (lower left is better). A front of one point means one fluid "
         "was best in both objectives at that acceleration.");

  /* per acceleration: objective space and the knee in words */
  for (int i = 0; i < s->n; i++) {
    const dsg_study_front *f = &s->front[i];
    const dsg_search *r = &f->search;
    snprintf(buf, sizeof buf, "a = %g rad/s\xc2\xb2", r->accel_rad_s2);
    chk(&pg, rp_html_heading(pg.h, 3, buf));
    char caption[800], failed[96] = "", worst[200] = "";
    if (r->failed)
      snprintf(failed, sizeof failed, " %ld run%s failed in the solver and %s left out.", r->failed,
               r->failed == 1 ? "" : "s", r->failed == 1 ? "is" : "are");
    if (f->problem.has_temps)
      snprintf(worst, sizeof worst, " Each point is a fluid's worst case over %g .. %g \xc2\xb0" "C "
               "(%d temperatures, %ld simulations).", f->problem.t_min_c, f->problem.t_max_c,
               r->n_temps, r->simulations);
    snprintf(caption, sizeof caption,
             "Objective space at %g rad/s\xc2\xb2: %ld fluids, %zu on the front (the line is "
             "the edge of what it dominates), hypervolume %.4g m s (%.3f of the reference box)%s.%s%s",
             r->accel_rad_s2, r->evaluations, r->n_front, r->hypervolume_m_s, r->hypervolume_normalised,
             f->have_sweep ? "; catalogue fluids in orange, the non-dominated ones named" : "", worst,
             failed);
    const dsg_trace *own = dsg_traces_find(&shown->traces[i], DSG_TRACE_DESIGN);
    figure(&pg,
           rpp_objective_plot(NULL, r->archive, r->n_archive, r->front, r->n_front, r->knee,
                          f->have_sweep ? &f->sweep : NULL, cat, own ? &own->point : NULL,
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
  for (int i = 0; i < s->n; i++) {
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
      figure(&pg, rpp_design_space_plot(buf, r->archive, r->n_archive, r->n_seeds, r->n_seeds + r->n_grid,
                                    big_r, r->front, r->n_front, f->have_sweep ? &f->sweep : NULL,
                                    &f->problem, which),
             NULL);
      div_close(&pg);
    }
    div_close(&pg);
  }

  chk(&pg, rp_html_heading(pg.h, 2, "Run-ups along the fronts"));
  for (int i = 0; i < s->n; i++) {
    snprintf(buf, sizeof buf, "Run-up at %g rad/s\xc2\xb2", s->front[i].search.accel_rad_s2);
    if (shown->traces[i].n > 0)
      figure(&pg, rpp_traces_figure(buf, &shown->traces[i], &s->front[i].problem),
             "Ball speed (top, rotor dashed) and whirl amplitude (bottom) for the knee, the front's "
             "ends and the design's own fluid.");
  }

  chk(&pg, rp_html_heading(pg.h, 2, "The fronts in numbers"));
  chk(&pg, rp_html_paragraph(pg.h,
      "J1 at 0.9\xce\xbd / 1.1\xce\xbd is the peak whirl if the viscosity is 10 % off (about 5 K "
      "for a silicone oil): a large change there means the point sits on a narrow minimum."));
  for (int i = 0; i < s->n; i++) {
    const dsg_study_front *f = &s->front[i];
    if (f->search.n_front == 0) continue;
    rpp_front_table(&pg, &f->search, &shown->rows[i]);
    if (f->have_sweep && f->sweep.n_front) rpp_catalogue_table(&pg, &f->sweep, cat, 1);
    if (f->problem.has_temps)
      rpp_temperature_table(&pg, &f->problem, f->knee_temps, f->n_knee_temps,
                            f->have_sweep ? &f->sweep : NULL, cat);
  }

  chk(&pg, rp_html_heading(pg.h, 2, "Method and assumptions"));
  rpp_method_text(&pg, pb0, &s->front[s->n - 1].search);
  snprintf(buf, sizeof buf, "Made by: %s", command ? command : "autobal optimise");
  chk(&pg, rp_html_paragraph(pg.h, buf));

  if (!pg.fail) *html = rp_html_string(pg.h);
  rp_html_destroy(pg.h);
  if (!*html) return ab_fail(ctx, AB_ERR_NOMEM, "fluid design report");
  return AB_OK;
}

int rp_pareto_optimise_report(ab_ctx *ctx, const char *file, const char *design_path,
                              const char *command, const dsg_study *s, const dsg_study_shown *shown,
                              const dsg_catalogue *cat) {
  char *html;
  int status = rp_pareto_optimise_html(ctx, design_path, command, s, shown, cat, &html);
  if (status != AB_OK) return status;
  status = ab_file_write_atomic(ctx, file, html, strlen(html));
  free(html);
  return status;
}

/* ---- the sweep page ------------------------------------------------------------ */

int rp_pareto_sweep_html(ab_ctx *ctx, const char *design_path, const char *command, int n,
                         const dsg_problem *pb, const dsg_sweep *sw, const dsg_traces *traces,
                         const dsg_catalogue *cat, char **html) {
  *html = NULL;
  if (n < 1) return ab_fail(ctx, AB_ERR_ARG, "fluid sweep report: nothing swept");
  char title[512], buf[1024];
  snprintf(title, sizeof title, "Fluid catalogue on %s", design_name(&pb[0], design_path));
  page pg = {rp_html_create(title), 0};
  if (!pg.h) return ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep report");
  chk(&pg, rp_html_keyvalue(pg.h, "design", design_path));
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
  chk(&pg, rp_html_design_warnings(pg.h, pb[0].base));
  for (int i = 0; i < n; i++) {
    const dsg_sweep *s = &sw[i];
    snprintf(buf, sizeof buf, "a = %g rad/s\xc2\xb2", s->accel_rad_s2);
    chk(&pg, rp_html_heading(pg.h, 2, buf));
    int knee = dsg_knee(s->points, s->front, s->n_front, NULL, NULL);
    const dsg_traces *t = &traces[i];
    const dsg_trace *own = dsg_traces_find(t, DSG_TRACE_DESIGN);
    char caption[300];
    snprintf(caption, sizeof caption,
             "Catalogue fluids in objective space; the line is the edge of what the non-dominated "
             "ones dominate (hypervolume %.4g m s, %.3f of the reference box).",
             s->hypervolume_m_s, s->hypervolume_normalised);
    figure(&pg, rpp_objective_plot(NULL, s->points, 0, s->front, s->n_front, knee, s, cat,
                                   own ? &own->point : NULL, ACCEL_COLOR[i % N_ACCEL_COLOR], 1000, 400),
           caption);
    row_open(&pg);
    for (int which = 1; which <= 2; which++) {
      snprintf(buf, sizeof buf, "%s at %g rad/s\xc2\xb2", which == 1 ? "J1 peak whirl" : "J2 delay",
               s->accel_rad_s2);
      cell_open(&pg);
      figure(&pg, rpp_design_space_plot(buf, s->points, s->n, 0, s->n, 5.0, s->front, s->n_front, NULL,
                                    &pb[i], which),
             NULL);
      div_close(&pg);
    }
    div_close(&pg);
    snprintf(buf, sizeof buf, "Run-up at %g rad/s\xc2\xb2", s->accel_rad_s2);
    if (t->n > 0)
      figure(&pg, rpp_traces_figure(buf, t, &pb[i]),
             "Ball speed (top, rotor dashed) and whirl amplitude (bottom) for the catalogue's knee, "
             "its ends and the design's own fluid.");
    rpp_catalogue_table(&pg, s, cat, 0);
    if (pb[i].has_temps) rpp_temperature_table(&pg, &pb[i], NULL, 0, s, cat);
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
                           const dsg_traces *traces, const dsg_catalogue *cat) {
  char *html;
  int status = rp_pareto_sweep_html(ctx, design_path, command, n, pb, sw, traces, cat, &html);
  if (status != AB_OK) return status;
  status = ab_file_write_atomic(ctx, file, html, strlen(html));
  free(html);
  return status;
}
