/* svg_draw.c -- drawing a plot: series, annotations, axes, colour bar, the <svg> element (svg_impl.h). */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "svg_impl.h"

/* Tick label; the part after '^' becomes a raised exponent (10^-3). */
static void put_label(sbuf *b, const char *lab) {
  const char *c = strchr(lab, '^');
  if (!c) {
    rp_text_put_escaped(b, lab);
    return;
  }
  rp_text_put(b, lab, (size_t)(c - lab));
  svg_out(b, "<tspan dy=\"-0.45em\" font-size=\"0.78em\">%e</tspan>", c + 1);
}

static int inside(const layout *g, double x, double y) {
  return svg_usable(x, g->x.log) && svg_usable(y, g->y.log);
}

/* One line series as a path; each pixel column keeps only its first, min,
 * max and last point, in data order, which is what the column would show. */
static void draw_line(sbuf *b, const series *s, const layout *g) {
  size_t nv = 0;
  for (size_t i = 0; i < s->n; i++) nv += inside(g, s->x[i], s->y[i]);
  if (!nv) return;
  svg_out(b,
      "<path class=\"rp-line\" fill=\"none\" stroke=\"%e\" stroke-width=\"1.8\" "
      "stroke-linejoin=\"round\" stroke-linecap=\"round\"%s d=\"",
      s->color, s->dashed ? " stroke-dasharray=\"6 4\"" : "");
  long long col = 0, last_q[2] = {0, 0};
  size_t idx[4];           /* column bucket: first, top-most, bottom-most, last */
  double top = 0, bot = 0; /* pixel y of idx[1], idx[2] */
  int have = 0, run = 0;   /* have: bucket open; run: points emitted in this subpath */
  for (size_t i = 0; i <= s->n; i++) {
    int ok = i < s->n && inside(g, s->x[i], s->y[i]);
    double px = ok ? svg_amap(&g->x, s->x[i]) : 0, py = ok ? svg_amap(&g->y, s->y[i]) : 0;
    long long c = ok ? (long long)floor(fmax(-1e7, fmin(1e7, px))) : 0;
    if (have && (!ok || c != col)) { /* flush the column in data order */
      size_t k[4] = {idx[0], idx[1] < idx[2] ? idx[1] : idx[2], idx[1] < idx[2] ? idx[2] : idx[1],
                     idx[3]};
      for (int j = 0; j < 4; j++) {
        if (j && k[j] == k[j - 1]) continue;
        double x = fmax(-1e6, fmin(1e6, svg_amap(&g->x, s->x[k[j]])));
        double y = fmax(-1e6, fmin(1e6, svg_amap(&g->y, s->y[k[j]])));
        long long q[2] = {llround(x * 10), llround(y * 10)};
        if (run && q[0] == last_q[0] && q[1] == last_q[1]) continue; /* same pixel tenth */
        svg_out(b, run ? " %f %f" : "M%f %f", x, y);
        last_q[0] = q[0], last_q[1] = q[1], run++;
      }
      have = 0;
    }
    if (!ok) { /* gap: a lone point still shows as a dot thanks to the round cap */
      if (run == 1) svg_out(b, "h0");
      run = 0;
      continue;
    }
    if (!have) {
      idx[0] = idx[1] = idx[2] = idx[3] = i, col = c, have = 1, top = bot = py;
    } else {
      if (py < top) idx[1] = i, top = py;
      if (py > bot) idx[2] = i, bot = py;
      idx[3] = i;
    }
  }
  svg_out(b, "\"/>\n");
}

/* Scatter; above 2000 points only the last point per half-radius cell (or
 * a coarser cell on huge images) is drawn: the later points cover the rest. */
static void draw_points(sbuf *b, const series *s, const layout *g) {
  double r = s->r, cell = fmax(1, r * 0.5);
  cell = fmax(cell, sqrt((g->R - g->L) * (g->B - g->T) / 1e6)); /* grid stays <= ~1e6 cells */
  size_t gw = (size_t)((g->R - g->L + 2 * r) / cell) + 1,
         gh = (size_t)((g->B - g->T + 2 * r) / cell) + 1;
  size_t *owner = NULL;
  if (s->n > 2000) {
    owner = malloc(gw * gh * sizeof *owner);
    if (!owner) {
      b->oom = 1;
      return;
    }
    for (size_t k = 0; k < gw * gh; k++) owner[k] = SIZE_MAX;
  }
  for (int pass = owner ? 0 : 1; pass < 2; pass++) {
    if (pass == 1 && s->kind == S_POINTS)
      svg_out(b, "<g fill=\"%e\" fill-opacity=\"0.85\" stroke=\"#fff\" stroke-width=\"0.6\">\n",
          s->color);
    if (pass == 1 && s->kind == S_CPOINTS) svg_out(b, "<g stroke=\"#fff\" stroke-width=\"0.5\">\n");
    for (size_t i = 0; i < s->n; i++) {
      if (!inside(g, s->x[i], s->y[i]) || (s->kind == S_CPOINTS && !isfinite(s->v[i]))) continue;
      double px = svg_amap(&g->x, s->x[i]), py = svg_amap(&g->y, s->y[i]);
      if (px < g->L - r || px > g->R + r || py < g->T - r || py > g->B + r) continue;
      size_t k = (size_t)((py - g->T + r) / cell) * gw + (size_t)((px - g->L + r) / cell);
      if (pass == 0) {
        owner[k] = i;
        continue;
      }
      if (owner && owner[k] != i) continue;
      svg_out(b, "<circle cx=\"%f\" cy=\"%f\" r=\"%f\"", px, py, r);
      if (s->kind == S_CPOINTS) {
        char c[8];
        svg_viridis((s->v[i] - g->c.lo) / (g->c.hi - g->c.lo), c);
        svg_out(b, " fill=\"%s\"", c);
      }
      svg_out(b, "/>\n");
    }
  }
  svg_out(b, "</g>\n");
  free(owner);
}

static void draw_annotations(sbuf *b, const rp_plot *p, const layout *g) {
  for (size_t i = 0; i < p->na; i++) {
    const annot *a = &p->a[i];
    if (a->kind != A_VLINE || !svg_usable(a->x0, g->x.log)) continue;
    double x = svg_amap(&g->x, a->x0);
    if (x < g->L - 0.01 || x > g->R + 0.01) continue;
    svg_out(b,
        "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\" stroke=\"%e\" stroke-width=\"1.2\" "
        "stroke-dasharray=\"5 4\"/>\n",
        x, g->T, x, g->B, a->color);
  }
  svg_top_labels(p, g, b);
  for (size_t i = 0; i < p->na; i++) {
    const annot *a = &p->a[i];
    if (a->kind != A_MARKER || !inside(g, a->x0, a->y)) continue;
    double px = svg_amap(&g->x, a->x0), py = svg_amap(&g->y, a->y);
    if (px < g->L - 1 || px > g->R + 1 || py < g->T - 1 || py > g->B + 1) continue;
    svg_out(b,
        "<circle cx=\"%f\" cy=\"%f\" r=\"9\" fill=\"%e\" fill-opacity=\"0.18\"/>"
        "<circle cx=\"%f\" cy=\"%f\" r=\"4.5\" fill=\"%e\" stroke=\"#fff\" "
        "stroke-width=\"1.5\"/>\n",
        px, py, a->color, px, py, a->color);
    if (!a->text || !*a->text) continue;
    double w = svg_tw(a->text, 12) * 1.05;
    int left = px + 11 + w > g->R && px - 11 - w >= g->L;
    double ty = py - 11 - 12 < g->T ? py + 21 : py - 11;
    svg_out(b,
        "<text x=\"%f\" y=\"%f\" font-size=\"12\" font-weight=\"600\" fill=\"%e\" "
        "text-anchor=\"%s\"" HALO ">%e</text>\n",
        left ? px - 11 : px + 11, ty, a->color, left ? "end" : "start", a->text);
  }
}

static void draw_axes(sbuf *b, const rp_plot *p, const layout *g) {
  svg_out(b,
      "<rect class=\"rp-frame\" x=\"%f\" y=\"%f\" width=\"%f\" height=\"%f\" fill=\"none\" "
      "stroke=\"#bdbdbd\" shape-rendering=\"crispEdges\"/>\n<g stroke=\"#8c8c8c\" "
      "shape-rendering=\"crispEdges\">",
      g->L, g->T, g->R - g->L, g->B - g->T);
  for (int i = 0; i < g->x.nt; i++) {
    double x = svg_amap(&g->x, g->x.t[i]);
    svg_out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", x, g->B, x, g->B + 4);
  }
  for (int i = 0; i < g->y.nt; i++) {
    double y = svg_amap(&g->y, g->y.t[i]);
    svg_out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", g->L - 4, y, g->L, y);
  }
  svg_out(b, "</g>\n<g font-size=\"11\" fill=\"#444\">\n");
  for (int i = 0; g->show_x && i < g->x.nt; i++) {
    svg_out(b, "<text x=\"%f\" y=\"%f\" text-anchor=\"middle\">", svg_amap(&g->x, g->x.t[i]), g->B + 17);
    put_label(b, g->x.lab[i]);
    svg_out(b, "</text>\n");
  }
  for (int i = 0; i < g->y.nt; i++) {
    svg_out(b, "<text x=\"%f\" y=\"%f\" text-anchor=\"end\">", g->L - 8, svg_amap(&g->y, g->y.t[i]) + 4);
    put_label(b, g->y.lab[i]);
    svg_out(b, "</text>\n");
  }
  svg_out(b, "</g>\n");
  if (g->show_x && p->xlabel)
    svg_out(b,
        "<text x=\"%f\" y=\"%f\" font-size=\"12.5\" fill=\"#222\" "
        "text-anchor=\"middle\">%e</text>\n",
        (g->L + g->R) / 2, g->B + 38, p->xlabel);
  if (p->ylabel)
    svg_out(b,
        "<text transform=\"translate(%f %f) rotate(-90)\" font-size=\"12.5\" fill=\"#222\" "
        "text-anchor=\"middle\">%e</text>\n",
        25.0, (g->T + g->B) / 2, p->ylabel); /* baseline 25 px in: glyphs span ~16..25 */
}

static void draw_colorbar(sbuf *b, const layout *g, const char *gid) {
  double x = g->R + 18, w = 14;
  svg_out(b,
      "<rect x=\"%f\" y=\"%f\" width=\"%f\" height=\"%f\" fill=\"url(#%s)\" stroke=\"#bdbdbd\" "
      "shape-rendering=\"crispEdges\"/>\n<g font-size=\"11\" fill=\"#444\">\n",
      x, g->T, w, g->B - g->T, gid);
  for (int i = 0; i < g->c.nt; i++) {
    double y = svg_amap(&g->c, g->c.t[i]);
    svg_out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\" stroke=\"#8c8c8c\"/>", x + w, y,
        x + w + 4, y);
    svg_out(b, "<text x=\"%f\" y=\"%f\">", x + w + 7, y + 4);
    put_label(b, g->c.lab[i]);
    svg_out(b, "</text>\n");
  }
  svg_out(b, "</g>\n");
  if (g->cblabel)
    svg_out(b,
        "<text transform=\"translate(%f %f) rotate(-90)\" font-size=\"12.5\" fill=\"#222\" "
        "text-anchor=\"middle\">%e</text>\n",
        x + w + 8 + svg_max_label_w(&g->c, 11) + 18, (g->T + g->B) / 2, g->cblabel);
}

static uint64_t fnv(uint64_t h, const void *data, size_t n) {
  const unsigned char *c = data;
  for (size_t i = 0; i < n; i++) h = (h ^ c[i]) * 1099511628211ULL;
  return h;
}

/* Id from geometry and content: equal ids imply equal clip rectangles. */
static uint64_t plot_hash(const rp_plot *p, const layout *g, double oy) {
  double geo[5] = {g->L, g->T, g->R, g->B, oy};
  uint64_t h = fnv(14695981039346656037ULL, geo, sizeof geo);
  const char *txt[3] = {p->title, p->xlabel, p->ylabel};
  for (int i = 0; i < 3; i++) h = fnv(h, txt[i] ? txt[i] : "", txt[i] ? strlen(txt[i]) + 1 : 1);
  for (size_t i = 0; i < p->ns; i++) {
    h = fnv(h, &p->s[i].n, sizeof p->s[i].n);
    h = fnv(h, p->s[i].x, p->s[i].n * sizeof(double));
    h = fnv(h, p->s[i].y, p->s[i].n * sizeof(double));
  }
  return h;
}

void svg_draw_plot(sbuf *b, const rp_plot *p, const layout *g, double oy) {
  char id[24];
  snprintf(id, sizeof id, "rp%012llx",
           (unsigned long long)(plot_hash(p, g, oy) & 0xFFFFFFFFFFFFULL));
  if (oy != 0)
    svg_out(b, "<g transform=\"translate(0 %f)\">\n", oy);
  else
    svg_out(b, "<g>\n");
  svg_out(b,
      "<defs><clipPath id=\"%s\"><rect x=\"%f\" y=\"%f\" width=\"%f\" height=\"%f\"/></clipPath>",
      id, g->L, g->T, g->R - g->L, g->B - g->T);
  if (g->has_c) {
    svg_out(b, "<linearGradient id=\"%sg\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">", id);
    for (int i = 0; i <= 10; i++) {
      char c[8];
      svg_viridis(i / 10.0, c);
      svg_out(b, "<stop offset=\"%d%%\" stop-color=\"%s\"/>", i * 10, c);
    }
    svg_out(b, "</linearGradient>");
  }
  svg_out(b, "</defs>\n");
  if (p->title)
    svg_out(b,
        "<text x=\"%f\" y=\"%f\" font-size=\"14\" font-weight=\"600\" fill=\"#1a1a1a\">%e</text>\n",
        g->L, g->title_y, p->title);
  svg_legend(p, g->leg_x, g->leg_y, g->R - g->leg_x, b, NULL);
  svg_out(b, "<g clip-path=\"url(#%s)\">\n", id);
  for (size_t i = 0; i < p->na; i++) {
    const annot *a = &p->a[i];
    if (a->kind != A_BAND || !svg_usable(a->x0, g->x.log)) continue;
    double x0 = svg_amap(&g->x, a->x0), x1 = svg_amap(&g->x, a->x1);
    svg_out(b,
        "<rect x=\"%f\" y=\"%f\" width=\"%f\" height=\"%f\" fill=\"%e\" fill-opacity=\"0.16\"/>\n",
        x0, g->T, fmax(x1 - x0, 1.0), g->B - g->T, a->color);
  }
  svg_out(b, "<g stroke=\"#f1f1f1\" shape-rendering=\"crispEdges\">");
  for (int i = 0; i < g->x.nm; i++) {
    double x = svg_amap(&g->x, g->x.m[i]);
    svg_out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", x, g->T, x, g->B);
  }
  for (int i = 0; i < g->y.nm; i++) {
    double y = svg_amap(&g->y, g->y.m[i]);
    svg_out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", g->L, y, g->R, y);
  }
  svg_out(b, "</g>\n<g stroke=\"#e3e3e3\" shape-rendering=\"crispEdges\">");
  for (int i = 0; i < g->x.nt; i++) {
    double x = svg_amap(&g->x, g->x.t[i]);
    svg_out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", x, g->T, x, g->B);
  }
  for (int i = 0; i < g->y.nt; i++) {
    double y = svg_amap(&g->y, g->y.t[i]);
    svg_out(b, "<line x1=\"%f\" y1=\"%f\" x2=\"%f\" y2=\"%f\"/>", g->L, y, g->R, y);
  }
  svg_out(b, "</g>\n");
  for (size_t i = 0; i < p->ns; i++) {
    if (p->s[i].kind == S_LINE)
      draw_line(b, &p->s[i], g);
    else
      draw_points(b, &p->s[i], g);
  }
  svg_out(b, "</g>\n");
  draw_annotations(b, p, g);
  draw_axes(b, p, g);
  if (g->has_c) {
    char gid[32];
    snprintf(gid, sizeof gid, "%sg", id);
    draw_colorbar(b, g, gid);
  }
  svg_out(b, "</g>\n");
}

void svg_open(sbuf *b, double W, double H, const char *title) {
  svg_out(b,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%f\" height=\"%f\" viewBox=\"0 0 %f %f\" "
      "font-family=\"%s\" role=\"img\"><title>%e</title>\n<rect width=\"%f\" height=\"%f\" "
      "fill=\"#fff\"/>\n",
      W, H, W, H, FONT, title ? title : "plot", W, H);
}

char *svg_close(sbuf *b) {
  rp_text_put(b, "</svg>", 6);
  if (b->oom) {
    free(b->s);
    return NULL;
  }
  return b->s;
}

char *rp_plot_svg(const rp_plot *p) {
  if (!p) return NULL;
  layout *g = malloc(sizeof *g); /* three axes with labels: keep them off the stack */
  if (!g) return NULL;
  svg_layout_plot(p, g, p->w, NULL, 1, 0, 0);
  sbuf b = {NULL, 0, 0, 0};
  svg_open(&b, g->W, g->H, p->title);
  svg_draw_plot(&b, p, g, 0);
  free(g);
  return svg_close(&b);
}
