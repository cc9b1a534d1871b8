/* run_plot.h -- the standard pictures of a run-up, as SVG text. */
#ifndef AB_REPORT_RUN_PLOT_H
#define AB_REPORT_RUN_PLOT_H

#include "autobal.h"
#include "design/drag_compare.h"

/* Rotor, ball and fluid speed over time above the whirl amplitude (mm),
 * with the time nominal speed is reached and the synchronisation marked.
 * malloc'd SVG, NULL on out-of-memory. */
char *rp_run_figure_svg(const ab_sim *sim, const char *title);
/* Ball speed of the four drag models over time, as the paper's fig. 11. */
char *rp_drag_compare_svg(const dsg_drag_compare *c, const char *title);

#endif
