/* svg_figure.c -- panels stacked on one x axis (svg_impl.h). */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "svg_impl.h"

rp_figure *rp_figure_create(const char *title) {
  rp_figure *f = calloc(1, sizeof *f);
  int fail = 0;
  if (f) f->title = svg_dup_str(title, &fail);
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
    span s = svg_x_span(p, xlog);
    pad = fmax(pad, svg_x_pad(p));
    if (s.ok) svg_span_add(&xr, s.lo), svg_span_add(&xr, s.hi);
  }
  /* Panels align on the widest margins; the shared axis depends on the
   * resulting width, y labels on the x range: iterate to a fixed point. */
  double Lc = 0, Rc = 0;
  axis *xa = &g[f->n].x;
  for (int iter = 0; iter < 4; iter++) {
    double L = Lc, R = Rc;
    for (size_t i = 0; i < f->n; i++) {
      svg_layout_plot(f->p[i], &g[i], W, iter ? xa : NULL, i + 1 == f->n, Lc, Rc);
      L = fmax(L, g[i].L), R = fmax(R, W - g[i].R);
    }
    if (iter && L == Lc && R == Rc) break;
    Lc = L, Rc = R;
    svg_x_axis_fit(xa, xlog, fixed, flo, fhi, xr, W - Lc - Rc, pad);
  }
  sbuf b = {NULL, 0, 0, 0};
  svg_open(&b, W, H, f->title);
  if (f->title)
    svg_out(&b,
        "<text x=\"%f\" y=\"24\" font-size=\"16\" font-weight=\"600\" fill=\"#111\">%e</text>\n",
        f->n ? g[0].L : 12.0, f->title);
  for (size_t i = 0; i < f->n; i++) {
    svg_draw_plot(&b, f->p[i], &g[i], top);
    top += f->p[i]->h;
  }
  free(g);
  return svg_close(&b);
}
