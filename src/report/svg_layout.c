/* svg_layout.c -- margins, legend, colour scale, plot area (svg_impl.h). */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "svg_impl.h"

void svg_viridis(double t, char o[8]) {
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
int svg_legend(const rp_plot *p, double x0, double yc, double avail, sbuf *b, double *width) {
  double x = x0, wmax = 0;
  int rows = 0;
  for (size_t i = 0; i < p->ns; i++) {
    const series *s = &p->s[i];
    if (!s->label || !*s->label) continue;
    double w = 28 + svg_tw(s->label, 12) * 1.06;
    if (!rows)
      rows = 1;
    else if (x + w > x0 + avail && x > x0)
      rows++, x = x0;
    double y = yc + (rows - 1) * 18;
    if (b && s->kind == S_LINE) {
      svg_out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\" stroke=\"%e\" stroke-width=\"2.2\"%s/>",
          x, y, x + 20, y, s->color, s->dashed ? " stroke-dasharray=\"5 3\"" : "");
    } else if (b && s->kind == S_POINTS) {
      svg_out(b, "<circle cx=\"%f\" cy=\"%f\" r=\"%f\" fill=\"%e\"/>", x + 10, y, fmin(s->r, 5.0),
          s->color);
    } else if (b) {
      char c[8];
      for (int k = 0; k < 3; k++) {
        svg_viridis(0.15 + 0.35 * k, c);
        svg_out(b, "<circle cx=\"%f\" cy=\"%f\" r=\"3.2\" fill=\"%s\"/>", x + 3 + 7 * k, y, c);
      }
    }
    if (b)
      svg_out(b, "<text x=\"%f\" y=\"%f\" font-size=\"12\" fill=\"#333\">%e</text>\n", x + 26, y + 4,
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
int svg_top_labels(const rp_plot *p, const layout *g, sbuf *b) {
  double end[3] = {-1e9, -1e9, -1e9};
  int used = 0;
  for (size_t i = 0; i < p->na; i++) {
    const annot *a = &p->a[i];
    if (a->kind == A_MARKER || !a->text || !*a->text || !svg_usable(a->x0, g->x.log)) continue;
    double x0 = fmax(g->L, svg_amap(&g->x, a->x0)), x1 = fmin(g->R, svg_amap(&g->x, a->x1));
    if (x1 < x0 - 0.01) continue; /* outside the x range */
    double w = svg_tw(a->text, 11) * 1.04, cx = fmin(fmax((x0 + x1) / 2, g->L + w / 2), g->R - w / 2);
    int r = 0;
    while (r < 2 && cx - w / 2 < end[r] + 10) r++;
    end[r] = cx + w / 2;
    if (r + 1 > used) used = r + 1;
    if (b)
      svg_out(b,
          "<text x=\"%f\" y=\"%f\" font-size=\"11\" fill=\"%e\" text-anchor=\"middle\">%e</text>\n",
          cx, g->T - 5 - 15 * r, a->kind == A_BAND ? "#333" : a->color, a->text);
  }
  return used;
}

/* Margins, axes and pixel mapping of one plot drawn W px wide.  xs: shared x
 * axis (figures) or NULL; Lmin, Rmin: least left / right margins. */
void svg_layout_plot(const rp_plot *p, layout *g, double W, const axis *xs, int show_x,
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
      if (isfinite(s->v[j])) svg_span_add(&cs, s->v[j]);
  }
  double rm = 22;
  if (g->has_c) {
    svg_axis_setup(&g->c, 0, 0, 0, 0, cs, (int)((g->H - top - 60) / 34) + 1, 0, 0.025);
    rm = 18 + 14 + 8 + svg_max_label_w(&g->c, 11) + (g->cblabel ? 26 : 0) + 8;
  }
  g->R = W - fmax(rm, Rmin);
  g->B = g->H - (show_x ? (p->xlabel ? 48 : 30) : 14);
  g->L = fmax(Lmin, 60);
  for (int pass = 0; pass < 2; pass++) { /* legend rows depend on L, L on y labels */
    double lw, avail = g->R - g->L;
    int rows = svg_legend(p, 0, 0, avail, NULL, &lw);
    g->leg_x = g->L, g->leg_y = top + 9;
    if (p->title && rows == 1 && lw <= avail - svg_tw(p->title, 14) - 30) { /* beside the title */
      g->leg_x = g->R - lw, g->leg_y = g->title_y - 4, rows = 0;
    }
    g->T = top + rows * 18 + (rows ? 8 : 6);
    g->T = fmax(g->T, 14); /* room for the top y tick label */
    if (xs)
      g->x = *xs;
    else
      svg_x_axis_fit(&g->x, p->xlog, p->xfix, p->xlo, p->xhi, svg_x_span(p, p->xlog), g->R - g->L,
                 svg_x_pad(p));
    g->x.p0 = g->L, g->x.p1 = g->R;
    g->T += 15 * svg_top_labels(p, g, NULL);
    svg_axis_setup(&g->y, p->ylog, p->yfix, p->ylo, p->yhi, svg_y_span(p, &g->x),
               (int)((g->B - g->T) / 38) + 1, 0.04, 0.06);
    g->L = fmax(Lmin, 12 + (p->ylabel ? 20 : 0) + svg_max_label_w(&g->y, 11) + 10);
  }
  g->L = fmin(g->L, g->R - 16); /* tiny image, wide margins: squeeze, never invert */
  g->T = fmin(g->T, g->B - 16);
  g->x.p0 = g->L, g->x.p1 = g->R;
  g->y.p0 = g->B, g->y.p1 = g->T;
  g->c.p0 = g->B, g->c.p1 = g->T;
}
