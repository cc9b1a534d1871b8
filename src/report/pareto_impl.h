/* pareto_impl.h -- shared by the fluid design report's files: the page
 * being built, its colours, and the plots and tables each file makes.
 * pareto_plots.c draws, pareto_tables.c tabulates, pareto_report.c lays
 * out the two pages. Nothing here runs a simulation: what the pages show
 * comes from the study, the sweeps and design/report_runs.h. */
#ifndef AB_REPORT_PARETO_IMPL_H
#define AB_REPORT_PARETO_IMPL_H

#include <stdlib.h>

#include "design/report_runs.h"
#include "html.h"
#include "svg_plot.h"

#define MAX_LABELLED 6 /* catalogue fluids named in an objective plot */

static const char *const ACCEL_COLOR[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                          "#E69F00", "#56B4E9", "#000000"};
#define N_ACCEL_COLOR (sizeof ACCEL_COLOR / sizeof ACCEL_COLOR[0])
#define CLOUD "#c5cbd3"
#define CATALOGUE "#E69F00"
#define CATALOGUE_TEXT "#8a5300"
#define KNEE "#B2182B"

typedef struct page {
  rp_html *h;
  int fail;
} page;

static inline void chk(page *pg, int rc) {
  if (rc != 0) pg->fail = 1;
}

/* Inline a plot's SVG (takes ownership of svg) with a caption. */
static inline void figure(page *pg, char *svg, const char *caption) {
  if (!svg) pg->fail = 1;
  else chk(pg, rp_html_svg(pg->h, svg, caption));
  free(svg);
}

/* Two figures side by side (wrapping on narrow screens). */
static inline void row_open(page *pg) { chk(pg, rp_html_raw(pg->h, "<div style=\"display:flex;flex-wrap:wrap;gap:14px\">\n")); }
static inline void cell_open(page *pg) { chk(pg, rp_html_raw(pg->h, "<div style=\"flex:1 1 470px;min-width:0\">\n")); }
static inline void div_close(page *pg) { chk(pg, rp_html_raw(pg->h, "</div>\n")); }

/* ---- pareto_plots.c: each returns malloc'd SVG, or NULL when out of memory */

/* Objective space of one acceleration: every evaluated feasible fluid (the
 * archive, may be NULL), the catalogue (sw and cat, may be NULL), the front
 * and its knee, the design's own fluid (may be NULL). */
char *rpp_objective_plot(const char *title, const dsg_point *archive, size_t n_archive,
                         const size_t *front, size_t n_front, int knee, const dsg_sweep *sw,
                         const dsg_catalogue *cat, const dsg_point *design_fluid,
                         const char *color, int w, int h);
/* The fronts of all accelerations together. */
char *rpp_fronts_plot(const dsg_study *s);
/* Density against viscosity, coloured by objective which (1: J1, 2: J2);
 * points [big_lo, big_hi) drawn large (the grid). */
char *rpp_design_space_plot(const char *title, const dsg_point *pts, size_t n, size_t big_lo,
                            size_t big_hi, double big_r, const size_t *front, size_t n_front,
                            const dsg_sweep *sw, const dsg_problem *pb, int which);
/* Ball speed and whirl amplitude of the run-ups, named by their roles. */
char *rpp_traces_figure(const char *title, const dsg_traces *t, const dsg_problem *pb);

/* ---- pareto_tables.c: each appends to the page */

/* One row per acceleration: knee, its margins, hypervolumes. */
void rpp_glance_table(page *pg, const dsg_study *s, const dsg_catalogue *cat);
/* The front's tabulated rows with their +-10 % viscosity peaks. */
void rpp_front_table(page *pg, const dsg_search *r, const dsg_front_rows *rows);
/* The catalogue's fluids (only_front: the non-dominated ones). */
void rpp_catalogue_table(page *pg, const dsg_sweep *sw, const dsg_catalogue *cat, int only_front);
/* J1 and J2 against temperature: the knee as a silicone oil (knee may be
 * NULL) and the catalogue's non-dominated fluids (sw may be NULL). */
void rpp_temperature_table(page *pg, const dsg_problem *pb, const dsg_point *knee, int n_knee,
                           const dsg_sweep *sw, const dsg_catalogue *cat);
/* Decision variables, search, constraints, hypervolume and knee in words. */
void rpp_method_text(page *pg, const dsg_problem *pb, const dsg_search *r);

#endif
