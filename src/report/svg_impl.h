/* svg_impl.h -- shared by the SVG plot files (svg_plot.h is the public
 * face): the plot state, axes and layout types, and the functions one file
 * hands another. The files follow svg_plot.c's own sections:
 *   svg_out.c     number and text output, text widths
 *   svg_plot.c    the plot and figure handles, their series and annotations
 *   svg_axes.c    nice ticks, tick labels, axis ranges
 *   svg_layout.c  margins, legend, colour scale, plot area
 *   svg_draw.c    drawing a plot and rp_plot_svg
 *   svg_figure.c  panels stacked on one x axis
 * Invariants (svg_plot.c's): every number goes through the pixel writer or a
 * tick-label formatter with '.' forced, so bytes do not depend on the
 * locale; element ids are hashes of content and geometry.
 */
#ifndef AB_REPORT_SVG_IMPL_H
#define AB_REPORT_SVG_IMPL_H

#include <stddef.h>

#include "svg_plot.h"
#include "text_buf.h"

#define FONT                                                                               \
  "Inter, 'Segoe UI', Roboto, 'Helvetica Neue', Arial, 'Liberation Sans', 'DejaVu Sans', " \
  "sans-serif"
/* White outline behind annotation text so it stays legible over lines. */
#define HALO " stroke=\"#fff\" stroke-width=\"3\" stroke-linejoin=\"round\" paint-order=\"stroke\""
#define MAXT 40 /* major ticks per axis */
#define MAXM 96 /* minor (log) ticks per axis */

typedef rp_text sbuf;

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

typedef struct {
  int log, nt, nm;
  double lo, hi;   /* range, data units */
  double flo, fhi; /* lo, hi in mapped units (log10 on a log axis) */
  double p0, p1;   /* pixel positions of lo and hi */
  double t[MAXT], m[MAXM];
  char lab[MAXT][32]; /* '^' starts a superscript */
} axis;

typedef struct {
  double lo, hi;
  int ok;
} span;

typedef struct {
  double W, H;                  /* image size */
  double L, T, R, B;            /* plot area edges */
  double title_y, leg_x, leg_y; /* baselines; leg_*: first legend entry */
  int show_x, has_c;
  const char *cblabel;
  axis x, y, c; /* c: colour scale when has_c */
} layout;


/* ---- svg_out.c */
/* Mini printf: %d int, %f pixel double, %s raw text, %e escaped text. */
void svg_out(sbuf *b, const char *fmt, ...);
/* Estimated advance width of text at font size fs, from Arial/Helvetica
 * character classes (em units); text after '^' is a superscript. */
double svg_tw(const char *s, double fs);

/* ---- svg_plot.c */
/* Copy of s; *fail set on out-of-memory (NULL in, NULL out is fine). */
char *svg_dup_str(const char *s, int *fail);

/* ---- svg_axes.c */
/* Pixel position of data value v on axis a. */
double svg_amap(const axis *a, double v);
/* Widen r to hold v. */
void svg_span_add(span *r, double v);
/* Can v be drawn on a (log) axis: finite, and positive on a log axis? */
int svg_usable(double v, int log);
/* Range for an axis: fixed, or the data span widened by pad (a fraction of
 * the span; y axes use it so curves do not touch the frame) and rounded out
 * to the next tick (decade on a log axis) when that adds at most snap. */
void svg_axis_setup(axis *a, int log, int fixed, double flo, double fhi, span r, int maxt,
                    double pad, double snap);
/* Width in px of the widest tick label of a at font size fs. */
double svg_max_label_w(const axis *a, double fs);
/* Horizontal axis over width px with as many ticks as fit without labels
 * touching; pad as for axis_setup. */
void svg_x_axis_fit(axis *a, int log, int fixed, double lo, double hi, span r, double width,
                    double pad);
/* Extent of drawable x values: points whose x and y both fit the axes. */
span svg_x_span(const rp_plot *p, int xlog);
/* Curves may end at the frame; scatter points would be cut in half there. */
double svg_x_pad(const rp_plot *p);
/* Extent of y over the points visible in the x range, so a zoom refits y. */
span svg_y_span(const rp_plot *p, const axis *xa);

/* ---- svg_layout.c */
/* Colour of t in [0, 1] on the viridis scale as "#rrggbb". */
void svg_viridis(double t, char o[8]);
/* Lays out (b == NULL) or draws the legend: entries flow left to right from
 * x0 and wrap within avail px.  Returns the number of rows; *width (may be
 * NULL) gets the widest row in px. */
int svg_legend(const rp_plot *p, double x0, double yc, double avail, sbuf *b, double *width);
/* Lays out (b == NULL) or draws the labels of vlines and bands in rows
 * just above the plot area, so they never hide data: each label goes to the
 * lowest row where it clears the labels already there (at most 3 rows).
 * Needs the x mapping; returns the rows used. */
int svg_top_labels(const rp_plot *p, const layout *g, sbuf *b);
/* Margins, axes and pixel mapping of one plot drawn W px wide.  xs: shared x
 * axis (figures) or NULL; Lmin, Rmin: least left / right margins. */
void svg_layout_plot(const rp_plot *p, layout *g, double W, const axis *xs, int show_x,
                     double Lmin, double Rmin);

/* ---- svg_draw.c */
/* Plot p laid out as g, shifted down by oy px (a figure's panel). */
void svg_draw_plot(sbuf *b, const rp_plot *p, const layout *g, double oy);
/* The <svg> element's opening (white background) and its end: svg_close
 * returns the text (malloc'd) or NULL when memory ran out. */
void svg_open(sbuf *b, double W, double H, const char *title);
char *svg_close(sbuf *b);

#endif
