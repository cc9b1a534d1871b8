/* test_report.c -- SVG plots and HTML reports: structure, data handling
 * (NaN gaps, decimation), tick choice, escaping, atomic file writes. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, opendir */

/* cmocka.h needs these four before it. */
/* clang-format off */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
/* clang-format on */

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "report/html.h"
#include "report/svg_plot.h"

/* ------------------------------------------------------------ helpers */

static size_t count(const char *s, const char *needle) {
  size_t n = 0, k = strlen(needle);
  for (const char *p = strstr(s, needle); p; p = strstr(p + k, needle)) n++;
  return n;
}

/* Starts with <svg, ends with </svg>, <g> groups balanced and never closed
 * before they are opened, exactly one <svg> element. */
static void assert_svg_shape(const char *svg) {
  assert_non_null(svg);
  assert_int_equal(strncmp(svg, "<svg", 4), 0);
  size_t n = strlen(svg);
  while (n && (svg[n - 1] == '\n' || svg[n - 1] == ' ')) n--;
  assert_true(n >= 6);
  assert_int_equal(strncmp(svg + n - 6, "</svg>", 6), 0);
  long depth = 0;
  for (const char *p = svg; *p; p++) {
    if (p[0] == '<' && p[1] == 'g' && (p[2] == ' ' || p[2] == '>')) depth++;
    if (strncmp(p, "</g>", 4) == 0) depth--;
    assert_true(depth >= 0);
  }
  assert_int_equal(depth, 0);
  assert_int_equal(count(svg, "<svg"), 1);
  assert_int_equal(count(svg, "</svg>"), 1);
  assert_null(strstr(svg, "nan"));
  assert_null(strstr(svg, "inf"));
}

/* Attribute value of name="..." after p, as a number. */
static double attr(const char *p, const char *name) {
  char key[32];
  snprintf(key, sizeof key, " %s=\"", name);
  const char *q = strstr(p, key);
  assert_non_null(q);
  return strtod(q + strlen(key), NULL);
}

/* y extent of all coordinates in the d attribute of the path at p. */
static void path_y_extent(const char *p, double *ymin, double *ymax, int *subpaths) {
  const char *d = strstr(p, " d=\"");
  assert_non_null(d);
  d += 4;
  *ymin = INFINITY, *ymax = -INFINITY, *subpaths = 0;
  int k = 0; /* coordinate index within the path: even x, odd y */
  while (*d && *d != '"') {
    if (*d == 'M') (*subpaths)++;
    if (*d == 'M' || *d == ' ' || *d == 'h') {
      if (*d == 'h') k++, d++; /* "h0" carries one number, an x step */
      d++;
      continue;
    }
    char *end;
    double v = strtod(d, &end);
    assert_true(end > d);
    if (k++ % 2) *ymin = fmin(*ymin, v), *ymax = fmax(*ymax, v);
    d = end;
  }
}

static char *make_temp_dir(void) {
  char tmpl[] = "/tmp/test_report.XXXXXX";
  char *d = mkdtemp(tmpl);
  assert_non_null(d);
  return strdup(d);
}

static int dir_entries(const char *dir) {
  DIR *dp = opendir(dir);
  assert_non_null(dp);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(dp)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(dp);
  return n;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  return buf;
}

static void spit(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* ------------------------------------------------------------- plots */

static void test_svg_well_formed(void **state) {
  (void)state;
  double x[50], y[50], v[50];
  for (int i = 0; i < 50; i++) x[i] = i * 0.1, y[i] = sin(x[i]), v[i] = i;
  rp_plot *p = rp_plot_create("All features", "t [s]", "y [-]");
  assert_non_null(p);
  assert_int_equal(rp_plot_add_line(p, "sin", 50, x, y, NULL, 0), 0);
  assert_int_equal(rp_plot_add_line(p, "dashed", 50, x, v, "#123456", 1), 0);
  assert_int_equal(rp_plot_add_points(p, "pts", 50, x, y, NULL, 2), 0);
  assert_int_equal(rp_plot_add_colored_points(p, "cpts", 50, x, y, v, "index", 3), 0);
  assert_int_equal(rp_plot_add_marker(p, 1.5, sin(1.5), "peak", NULL), 0);
  assert_int_equal(rp_plot_add_vline(p, 2.0, "nominal speed reached"), 0);
  assert_int_equal(rp_plot_add_band(p, 3.0, 2.5, "mismatch", NULL), 0);
  char *svg = rp_plot_svg(p);
  assert_svg_shape(svg);
  assert_non_null(strstr(svg, "width=\"720\" height=\"360\""));
  assert_non_null(strstr(svg, "<linearGradient")); /* colour bar */
  assert_non_null(strstr(svg, "nominal speed reached"));
  assert_non_null(strstr(svg, "#123456"));
  /* every url(#id) refers to an id defined in the same SVG */
  for (const char *u = strstr(svg, "url(#"); u; u = strstr(u + 1, "url(#")) {
    char id[64], def[80];
    sscanf(u + 5, "%63[^)]", id);
    snprintf(def, sizeof def, "id=\"%s\"", id);
    assert_non_null(strstr(svg, def));
  }
  char *again = rp_plot_svg(p); /* deterministic */
  assert_string_equal(svg, again);
  free(again);
  free(svg);
  rp_plot_destroy(p);
}

static void test_bad_arguments(void **state) {
  (void)state;
  double x[2] = {0, 1};
  rp_plot *p = rp_plot_create(NULL, NULL, NULL);
  assert_int_equal(rp_plot_add_line(NULL, "a", 2, x, x, NULL, 0), -1);
  assert_int_equal(rp_plot_add_line(p, "a", 2, NULL, x, NULL, 0), -1);
  assert_int_equal(rp_plot_add_colored_points(p, "a", 2, x, x, NULL, NULL, 0), -1);
  assert_int_equal(rp_plot_add_vline(p, NAN, "x"), -1);
  assert_int_equal(rp_plot_add_line(p, NULL, 0, NULL, NULL, NULL, 0), 0); /* empty is fine */
  char *svg = rp_plot_svg(p);                                             /* empty plot draws */
  assert_svg_shape(svg);
  free(svg);
  assert_null(rp_plot_svg(NULL));
  rp_plot_destroy(p);
  rp_plot_destroy(NULL);
  assert_int_equal(rp_figure_add(NULL, rp_plot_create("t", 0, 0)), -1); /* freed, ASan checks */
}

static void test_palette_distinct(void **state) {
  (void)state;
  double x[2] = {0, 1}, y[2] = {1, 2};
  rp_plot *p = rp_plot_create(NULL, NULL, NULL);
  rp_plot_add_line(p, "a", 2, x, y, NULL, 0);
  rp_plot_add_line(p, "b", 2, x, y, NULL, 0);
  char *svg = rp_plot_svg(p);
  const char *l1 = strstr(svg, "class=\"rp-line\""), *l2 = strstr(l1 + 1, "class=\"rp-line\"");
  assert_non_null(l2);
  char c1[16], c2[16];
  sscanf(strstr(l1, "stroke=\"") + 8, "%15[^\"]", c1);
  sscanf(strstr(l2, "stroke=\"") + 8, "%15[^\"]", c2);
  assert_string_not_equal(c1, c2);
  free(svg);
  rp_plot_destroy(p);
}

static void test_nan_points_skipped(void **state) {
  (void)state;
  double x[7] = {0, 1, 2, 3, 4, 5, 6}, y[7] = {0, 1, NAN, 3, INFINITY, 5, 6};
  rp_plot *p = rp_plot_create("gaps", "x", "y");
  rp_plot_add_line(p, "line", 7, x, y, NULL, 0);
  rp_plot_add_points(p, NULL, 7, x, y, NULL, 3); /* unlabelled: no legend circle */
  char *svg = rp_plot_svg(p);
  assert_svg_shape(svg); /* also: no "nan"/"inf" text anywhere */
  double ymin, ymax;
  int sub;
  path_y_extent(strstr(svg, "class=\"rp-line\""), &ymin, &ymax, &sub);
  assert_int_equal(sub, 3);                       /* {0,1} {3} {5,6}: each gap breaks the line */
  assert_int_equal(count(svg, "h0"), 1);          /* the lone point still shows as a dot */
  assert_int_equal(count(svg, "<circle cx="), 5); /* finite points only */
  free(svg);
  rp_plot_destroy(p);
}

static void test_decimation_bounds_size_keeps_extremes(void **state) {
  (void)state;
  enum { N = 100000 };
  double *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y);
  for (int i = 0; i < N; i++) x[i] = i * 1e-4, y[i] = 5 * sin(i * 0.37) * cos(i * 0.0011);
  y[54321] = 10, y[77777] = -10; /* isolated one-sample extremes */
  rp_plot *p = rp_plot_create("1e5 points", "t [s]", "y");
  rp_plot_set_yrange(p, -10, 10);
  rp_plot_add_line(p, "signal", N, x, y, NULL, 0);
  char *svg = rp_plot_svg(p);
  assert_svg_shape(svg);
  assert_true(strlen(svg) < 300000);
  const char *frame = strstr(svg, "class=\"rp-frame\"");
  assert_non_null(frame);
  double top = attr(frame, "y"), bottom = top + attr(frame, "height"), ymin, ymax;
  int sub;
  path_y_extent(strstr(svg, "class=\"rp-line\""), &ymin, &ymax, &sub);
  assert_int_equal(sub, 1);
  assert_true(fabs(ymin - top) < 0.051);    /* y = +10 reaches the top edge */
  assert_true(fabs(ymax - bottom) < 0.051); /* y = -10 reaches the bottom edge */
  free(svg);
  rp_plot_destroy(p);
  /* scatter of 1e5 points is bounded too */
  p = rp_plot_create(NULL, NULL, NULL);
  rp_plot_add_points(p, NULL, N, x, y, NULL, 2);
  svg = rp_plot_svg(p);
  assert_svg_shape(svg);
  assert_true(strlen(svg) < 3000000);
  free(svg);
  rp_plot_destroy(p);
  free(x), free(y);
}

/* Ticks ascend by one 1-2-5 step, lie in [lo, hi] and reach within a step
 * of both ends. */
static void check_ticks(double lo, double hi, int maxt) {
  double t[64];
  int n = rp_nice_ticks(lo, hi, maxt, t);
  assert_true(n >= 2 && n <= maxt);
  double step = t[1] - t[0], e = floor(log10(step) + 1e-9), m = step / pow(10, e);
  assert_true(fabs(m - 1) < 1e-6 || fabs(m - 2) < 1e-6 || fabs(m - 5) < 1e-6);
  double tol = 1e-9 * step;
  assert_true(t[0] >= lo - tol && t[0] < lo + step + tol);
  assert_true(t[n - 1] <= hi + tol && t[n - 1] > hi - step - tol);
  for (int i = 0; i < n; i++) {
    if (i) assert_true(fabs(t[i] - t[i - 1] - step) < 1e-6 * step);
    double k = t[i] / step; /* a multiple of the step */
    assert_true(fabs(k - round(k)) < 1e-6);
  }
}

static void test_nice_ticks(void **state) {
  (void)state;
  double t[16];
  assert_int_equal(rp_nice_ticks(0, 1, 6, t), 6);
  const double want[6] = {0, 0.2, 0.4, 0.6, 0.8, 1.0};
  for (int i = 0; i < 6; i++) assert_true(fabs(t[i] - want[i]) < 1e-12);
  assert_int_equal(rp_nice_ticks(0, 70, 8, t), 8); /* 0, 10, ..., 70 */
  assert_true(t[7] == 70.0);
  assert_int_equal(rp_nice_ticks(-1, 1, 5, t), 5); /* -1, -0.5, 0, 0.5, 1 */
  assert_true(t[2] == 0.0 && !signbit(t[2]));
  check_ticks(0, 25, 8);
  check_ticks(-3.7, 12.2, 10);
  check_ticks(0.0013, 0.0042, 7);
  check_ticks(123456, 123999, 6);
  check_ticks(-9.3e-7, -1.2e-7, 5);
  check_ticks(1e6, 1e6 + 3, 4);
  check_ticks(0.3, 0.7, 2);
  assert_int_equal(rp_nice_ticks(1, 1, 5, t), 0);
  assert_int_equal(rp_nice_ticks(2, 1, 5, t), 0);
  assert_int_equal(rp_nice_ticks(0, NAN, 5, t), 0);
  assert_int_equal(rp_nice_ticks(0, INFINITY, 5, t), 0);
  assert_int_equal(rp_nice_ticks(0, 1, 1, t), 0);
}

static void test_log_axis_decades(void **state) {
  (void)state;
  double x[6] = {1e-2, 0.1, 1, 10, 100, -5}, y[6] = {1e-2, 0.1, 1, 10, 100, 1000};
  rp_plot *p = rp_plot_create("log", "f [Hz]", "A");
  rp_plot_set_log(p, 1, 1);
  rp_plot_add_line(p, "a", 6, x, y, NULL, 0); /* x = -5 cannot be drawn: skipped */
  char *svg = rp_plot_svg(p);
  assert_svg_shape(svg);
  const char *dec[] = {">0.01</text>", ">0.1</text>", ">1</text>", ">10</text>", ">100</text>"};
  for (int i = 0; i < 5; i++) assert_true(count(svg, dec[i]) >= 2); /* on both axes */
  assert_null(strstr(svg, ">0.5</text>")); /* 5 decades: decade labels only */
  free(svg);
  rp_plot_destroy(p);
  /* far from 1: 10^k labels with a superscript exponent, decades only */
  double u[2] = {1e-6, 1e-1};
  p = rp_plot_create(NULL, NULL, NULL);
  rp_plot_set_log(p, 0, 1);
  rp_plot_add_line(p, NULL, 2, u, u, NULL, 0);
  svg = rp_plot_svg(p);
  assert_svg_shape(svg);
  for (int k = -6; k <= -1; k++) {
    char lab[80];
    snprintf(lab, sizeof lab, ">10<tspan dy=\"-0.45em\" font-size=\"0.78em\">%d</tspan></text>", k);
    assert_non_null(strstr(svg, lab));
  }
  assert_null(strstr(svg, "\xC3\x97")); /* no 2x10^k ticks when 6 decades show */
  free(svg);
  rp_plot_destroy(p);
  /* one decade: 2x and 5x ticks are labelled too */
  double w[2] = {1, 10};
  p = rp_plot_create(NULL, NULL, NULL);
  rp_plot_set_log(p, 0, 1);
  rp_plot_add_line(p, NULL, 2, w, w, NULL, 0);
  svg = rp_plot_svg(p);
  assert_non_null(strstr(svg, ">2</text>"));
  assert_non_null(strstr(svg, ">5</text>"));
  free(svg);
  rp_plot_destroy(p);
}

static void test_tick_labels(void **state) {
  (void)state;
  double x[2] = {0, 1e-3}, y[2] = {0, 2.5e6};
  rp_plot *p = rp_plot_create(NULL, NULL, NULL);
  rp_plot_add_line(p, NULL, 2, x, y, NULL, 0);
  char *svg = rp_plot_svg(p);
  assert_non_null(strstr(svg, ">0</text>")); /* not "0.0000" */
  assert_non_null(strstr(svg, ">2e-4</text>"));
  assert_non_null(strstr(svg, ">1e-3</text>"));
  assert_non_null(strstr(svg, ">2e6</text>"));
  assert_null(strstr(svg, "0.0000"));
  free(svg);
  rp_plot_destroy(p);
}

static void test_escaping(void **state) {
  (void)state;
  double x[2] = {0, 1};
  rp_plot *p = rp_plot_create("a <&> b", "x \"q\"", "y 'q'");
  rp_plot_add_line(p, "<&>", 2, x, x, NULL, 0);
  rp_plot_add_marker(p, 0.5, 0.5, "<&>", NULL);
  char *svg = rp_plot_svg(p);
  assert_svg_shape(svg);
  assert_null(strstr(svg, "<&>"));
  assert_true(count(svg, "&lt;&amp;&gt;") >= 4); /* title element, title, legend, marker */
  assert_non_null(strstr(svg, "x &quot;q&quot;"));
  assert_non_null(strstr(svg, "y &#39;q&#39;"));
  free(svg);
  rp_plot_destroy(p);

  rp_html *h = rp_html_create("T <&>");
  assert_int_equal(rp_html_heading(h, 2, "H <&>"), 0);
  assert_int_equal(rp_html_paragraph(h, "P <&>"), 0);
  assert_int_equal(rp_html_keyvalue(h, "K <&>", "V <&>"), 0);
  const char *hdr[2] = {"c <&>", "n"}, *cells[4] = {"a<b", "1.5e-3", NULL, "-2"};
  assert_int_equal(rp_html_table(h, "cap <&>", 2, hdr, 2, cells), 0);
  assert_int_equal(rp_html_svg(h, "<svg></svg>", "fig <&>"), 0);
  assert_int_equal(rp_html_raw(h, "<b>raw</b>"), 0);
  char *page = rp_html_string(h);
  assert_non_null(page);
  assert_null(strstr(page, "<&>"));
  /* title twice, h2, p, key, value, th, caption, figcaption */
  assert_int_equal(count(page, "&lt;&amp;&gt;"), 9);
  assert_non_null(strstr(page, "<td>a&lt;b</td>"));
  assert_non_null(strstr(page, "<td class=\"num\">1.5e-3</td>")); /* numbers right-aligned */
  assert_non_null(strstr(page, "<b>raw</b>"));
  free(page);
  rp_html_destroy(h);
}

static void test_figure(void **state) {
  (void)state;
  double t[3] = {0, 1, 2}, a[3] = {0, 70, 70}, b[3] = {0.1, 0.5, 0.2};
  rp_figure *f = rp_figure_create("Run-up");
  rp_plot *top = rp_plot_create("Speeds", "time [s]", "rad/s");
  rp_plot_add_line(top, "rotor", 3, t, a, NULL, 0);
  rp_plot *bot = rp_plot_create("Whirl", "time [s]", "mm");
  rp_plot_add_line(bot, "whirl", 3, t, b, NULL, 0);
  assert_int_equal(rp_figure_add(f, top), 0);
  assert_int_equal(rp_figure_add(f, bot), 0);
  char *svg = rp_figure_svg(f);
  assert_svg_shape(svg);
  assert_int_equal(count(svg, "time [s]"), 1); /* x label on the bottom panel only */
  assert_int_equal(count(svg, "class=\"rp-frame\""), 2);
  /* panels share the x axis: same left and right edges */
  const char *f1 = strstr(svg, "class=\"rp-frame\""), *f2 = strstr(f1 + 1, "class=\"rp-frame\"");
  assert_true(attr(f1, "x") == attr(f2, "x"));
  assert_true(attr(f1, "width") == attr(f2, "width"));
  /* distinct clip paths */
  const char *c1 = strstr(svg, "<clipPath id=\""), *c2 = strstr(c1 + 1, "<clipPath id=\"");
  assert_non_null(c2);
  assert_true(strncmp(c1, c2, 30) != 0);
  free(svg);
  rp_figure_destroy(f);
}

/* -------------------------------------------------------------- html */

static void test_html_page(void **state) {
  (void)state;
  rp_html *h = rp_html_create("Report");
  rp_html_keyvalue(h, "Peak whirl", "0.93 mm");
  rp_html_heading(h, 2, "Run-up");
  char *page = rp_html_string(h);
  assert_int_equal(strncmp(page, "<!DOCTYPE html>", 15), 0);
  assert_non_null(strstr(page, "<style>"));
  assert_non_null(strstr(page, "class=\"cards\""));
  assert_true(strstr(page, "Peak whirl") < strstr(page, "Run-up</h2>")); /* cards first */
  assert_null(strstr(page, "<script"));
  assert_null(strstr(page, "<link"));
  assert_null(strstr(page, "src="));
  assert_null(strstr(page, "http:"));
  assert_null(strstr(page, "https:"));
  size_t n = strlen(page);
  assert_string_equal(page + n - 8, "</html>\n");
  free(page);
  rp_html_destroy(h);
}

static void test_atomic_write(void **state) {
  (void)state;
  char *dir = make_temp_dir(), path[512], err[512];
  snprintf(path, sizeof path, "%s/report.html", dir);
  assert_int_equal(rp_write_file_atomic(path, "first", 5, err, sizeof err), 0);
  assert_string_equal(slurp(path), "first");
  assert_int_equal(rp_write_file_atomic(path, "second", 6, err, sizeof err), 0);
  assert_string_equal(slurp(path), "second");
  assert_int_equal(dir_entries(dir), 1); /* no temp file left behind */
  struct stat st;
  assert_int_equal(stat(path, &st), 0);
  assert_int_equal(st.st_mode & 0777, 0644);

  rp_html *h = rp_html_create("x");
  assert_int_equal(rp_html_write(h, path, err, sizeof err), 0);
  assert_non_null(strstr(slurp(path), "<!DOCTYPE html>"));
  rp_html_destroy(h);

  /* missing directory: -1 and "path: reason" */
  err[0] = '\0';
  assert_int_equal(rp_write_file_atomic("/nonexistent/dir/x.html", "x", 1, err, sizeof err), -1);
  assert_string_equal(err, "/nonexistent/dir/x.html: No such file or directory");

  /* temp file cannot be created (name too long, fails even for root): the
   * existing target keeps its content */
  char longname[256];
  memset(longname, 'a', 250), longname[250] = '\0';
  char lpath[1024];
  snprintf(lpath, sizeof lpath, "%s/%s", dir, longname);
  spit(lpath, "old");
  assert_int_equal(rp_write_file_atomic(lpath, "new", 3, err, sizeof err), -1);
  assert_non_null(strstr(err, longname));
  assert_string_equal(slurp(lpath), "old");
  assert_int_equal(dir_entries(dir), 2);
  unlink(lpath);

  /* rename fails (target is a directory): temp removed, target untouched */
  char sub[600];
  snprintf(sub, sizeof sub, "%s/adir", dir);
  assert_int_equal(mkdir(sub, 0755), 0);
  assert_int_equal(rp_write_file_atomic(sub, "x", 1, err, sizeof err), -1);
  assert_non_null(strstr(err, sub));
  assert_int_equal(dir_entries(dir), 2); /* report.html and adir */
  rmdir(sub);

  /* directory not writable (only meaningful when not root) */
  if (geteuid() != 0) {
    assert_int_equal(chmod(dir, 0555), 0);
    assert_int_equal(rp_write_file_atomic(path, "third", 5, err, sizeof err), -1);
    assert_non_null(strstr(err, "Permission denied"));
    assert_non_null(strstr(slurp(path), "<!DOCTYPE html>"));
    chmod(dir, 0755);
  }
  assert_int_equal(rp_write_file_atomic(NULL, "x", 1, err, sizeof err), -1);
  unlink(path);
  assert_int_equal(rmdir(dir), 0);
  free(dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_svg_well_formed),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_palette_distinct),
      cmocka_unit_test(test_nan_points_skipped),
      cmocka_unit_test(test_decimation_bounds_size_keeps_extremes),
      cmocka_unit_test(test_nice_ticks),
      cmocka_unit_test(test_log_axis_decades),
      cmocka_unit_test(test_tick_labels),
      cmocka_unit_test(test_escaping),
      cmocka_unit_test(test_figure),
      cmocka_unit_test(test_html_page),
      cmocka_unit_test(test_atomic_write),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
