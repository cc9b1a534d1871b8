/* svg_plot.h -- dependency-free 2-D plots written as standalone SVG text.
 *
 * One opaque handle per plot: create it, add series and annotations, ask for
 * the SVG, destroy it.  The plot copies everything it is given (labels, data
 * arrays), so callers may free their buffers right after each call.
 *
 * Rendering rules every caller can rely on:
 *  - non-finite points (and non-positive ones on a log axis) are skipped and
 *    break the line, so gaps in a recording stay visible as gaps;
 *  - long series are reduced to the first/min/max/last point of each pixel
 *    column, which draws the same picture in a fraction of the bytes;
 *  - all text is XML-escaped; output depends only on the inputs (no clock,
 *    no randomness, no locale), so the same plot gives the same bytes.
 *
 * Functions returning int give 0 on success and -1 on a bad argument or when
 * memory runs out; the plot is left unchanged by a failed call.
 */
#ifndef AB_REPORT_SVG_PLOT_H
#define AB_REPORT_SVG_PLOT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rp_plot rp_plot;

/* New empty plot; any text may be NULL (omitted). NULL on out-of-memory. */
rp_plot *rp_plot_create(const char *title, const char *xlabel, const char *ylabel);
void rp_plot_destroy(rp_plot *p); /* NULL-safe */

/* Whole-image size in CSS pixels, default 720x360; clamped to >= 160x120. */
void rp_plot_set_size(rp_plot *p, int width_px, int height_px);
/* Non-zero selects a base-10 axis with decade ticks. */
void rp_plot_set_log(rp_plot *p, int xlog, int ylog);
/* Fixed axis range; ignored unless lo < hi (and lo > 0 on a log axis).
 * Without one the range is taken from the data and rounded to nice ticks. */
void rp_plot_set_xrange(rp_plot *p, double lo, double hi);
void rp_plot_set_yrange(rp_plot *p, double lo, double hi);

/* Line through n points (x[i], y[i]).  color is any SVG colour ("#d55e00"),
 * NULL picks the next entry of a colour-blind-safe palette (Okabe-Ito).
 * label NULL or "" keeps the series out of the legend. */
int rp_plot_add_line(rp_plot *p, const char *label, size_t n, const double *x, const double *y,
                     const char *color, int dashed);
/* Scatter of filled circles of radius_px (<= 0: 3 px). */
int rp_plot_add_points(rp_plot *p, const char *label, size_t n, const double *x, const double *y,
                       const char *color, double radius_px);
/* Scatter coloured by value[i] through viridis, with a colour bar titled
 * colorbar_label at the right.  Several such series share one colour scale. */
int rp_plot_add_colored_points(rp_plot *p, const char *label, size_t n, const double *x,
                               const double *y, const double *value, const char *colorbar_label,
                               double radius_px);
/* Highlighted, labelled point (e.g. a knee point); color NULL: dark red. */
int rp_plot_add_marker(rp_plot *p, double x, double y, const char *text, const char *color);
/* Vertical dashed line across the plot with a label at its top. */
int rp_plot_add_vline(rp_plot *p, double x, const char *text);
/* Shaded window x0..x1 (any order) with a label; color NULL: orange. */
int rp_plot_add_band(rp_plot *p, double x0, double x1, const char *text, const char *color);

/* The plot as one <svg> element.  Returns malloc'd text the caller frees,
 * NULL on out-of-memory. */
char *rp_plot_svg(const rp_plot *p);

/* Panels stacked top to bottom on one shared x axis: the x range is the union
 * of the panels' ranges (or the first fixed one), the first panel decides
 * log/linear, and only the bottom panel carries x tick labels and x label.
 * Each panel keeps its height; all are drawn as wide as the widest. */
typedef struct rp_figure rp_figure;

rp_figure *rp_figure_create(const char *title); /* NULL on out-of-memory */
/* Appends panel and takes ownership of it, also when the call fails. */
int rp_figure_add(rp_figure *f, rp_plot *panel);
char *rp_figure_svg(const rp_figure *f); /* malloc'd, caller frees; NULL on OOM */
void rp_figure_destroy(rp_figure *f);    /* NULL-safe; destroys the panels */

/* Up to max_ticks ascending values k*step in [lo, hi], step = 1, 2 or 5 times
 * a power of ten, choosing the smallest step that fits (so ticks are as dense
 * as allowed and the first/last tick lie within one step of lo/hi).  Values
 * within 1e-9 step of zero are written as exactly 0.  Returns the count, 0
 * when lo, hi are not finite, hi <= lo, or max_ticks < 2. */
int rp_nice_ticks(double lo, double hi, int max_ticks, double *ticks);

#ifdef __cplusplus
}
#endif

#endif
