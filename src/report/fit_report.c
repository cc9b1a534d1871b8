/* fit_report.c -- the HTML page of one identification (see fit_report.h).
 *
 * Reads only the public ab_fit getters and series and draws them with the
 * plot and page libraries (svg_plot.h, html.h).  It computes nothing about
 * the fit beyond what a picture needs: the +-2 sigma band and the share of
 * frames outside it, a moving mean of the residual, the slip speed, and the
 * drag law sampled on a Reynolds grid.  Colours are fixed across figures:
 * measured data are vermillion points, the fitted model is a blue line, the
 * rotor (the drive) black, the fluid sky blue.  Every figure is followed by
 * a caption saying what it shows and what to look for.
 */
#include "fit_report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/atomic_file.h"
#include "html.h"
#include "svg_plot.h"

#define C_MEAS "#D55E00"
#define C_FIT "#0072B2"
#define C_ROTOR "#000000"
#define C_ROTOR_MEAS "#9a9a9a"
#define C_FLUID "#56B4E9"
#define C_BAND "#CC79A7"
#define C_LAW "#009E73"
#define WIDTH 1000

/* -------------------------------------------------------------- numbers */

int rp_fit_format(double v, double e, char *vtxt, char *etxt, size_t n) {
  if (!isfinite(v)) {
    snprintf(vtxt, n, "-"), snprintf(etxt, n, "-");
    return 0;
  }
  int has_e = isfinite(e) && e > 0;
  double ref = v != 0 ? fabs(v) : has_e ? e : 1;
  int ex = (int)floor(floor(log10(ref)) / 3) * 3;
  if (ref >= 1e-2 && ref < 1e3) ex = 0; /* 0.08 and 150 read better without a power */
  double m = v / pow(10, ex);
  int dec;
  if (has_e) {
    double me = e / pow(10, ex);
    dec = 1 - (int)floor(log10(me));
    dec = dec < 0 ? 0 : dec > 9 ? 9 : dec;
    snprintf(etxt, n, "%.*f", dec, me);
  } else {
    dec = m != 0 ? 4 - (int)floor(log10(fabs(m))) : 0;
    dec = dec < 0 ? 0 : dec > 9 ? 9 : dec;
    snprintf(etxt, n, "-");
  }
  snprintf(vtxt, n, "%.*f", dec, m);
  return ex;
}

/* " x10^-6" in Unicode superscripts (the page escapes markup), "" for 0. */
static void power_text(int ex, char *buf, size_t n) {
  static const char *const sup[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                    "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  buf[0] = '\0';
  if (ex == 0) return;
  char digits[16];
  snprintf(digits, sizeof digits, "%d", ex < 0 ? -ex : ex);
  size_t k = (size_t)snprintf(buf, n, " \u00d710%s", ex < 0 ? "\u207b" : "");
  for (const char *d = digits; *d && k < n; d++)
    k += (size_t)snprintf(buf + k, n - k, "%s", sup[*d - '0']);
}

/* "720.01e-6" style text of x in the power 10^ex (numeric, so tables align it). */
static void in_power(double x, int ex, int dec_of, char *buf, size_t n) {
  if (!isfinite(x)) {
    snprintf(buf, n, "-");
    return;
  }
  double m = x / pow(10, ex);
  int dec = dec_of >= 0 ? dec_of : m != 0 ? 3 - (int)floor(log10(fabs(m))) : 0;
  dec = dec < 0 ? 0 : dec > 9 ? 9 : dec;
  if (ex)
    snprintf(buf, n, "%.*fe%d", dec, m, ex);
  else
    snprintf(buf, n, "%.*f", dec, m);
}

static const char *base_name(const char *path) {
  const char *s = strrchr(path, '/');
  return s && s[1] ? s + 1 : path;
}

/* Inline the figure's <svg> without its xmlns attribute (HTML does not need
 * it), so the page holds no URL at all. Frees svg. */
static int add_svg(rp_html *h, char *svg, const char *caption) {
  if (!svg) return -1;
  static const char ns[] = " xmlns=\"http://www.w3.org/2000/svg\"";
  char *p = strstr(svg, ns);
  if (p) memmove(p, p + sizeof ns - 1, strlen(p + sizeof ns - 1) + 1);
  int rc = rp_html_svg(h, svg, caption);
  free(svg);
  return rc;
}

/* mkdir -p DIR. */
static int make_dir(ab_ctx *ctx, const char *dir) {
  size_t n = strlen(dir);
  char *path = malloc(n + 1);
  if (!path) return ab_fail(ctx, AB_ERR_NOMEM, "report folder");
  memcpy(path, dir, n + 1);
  for (char *p = path + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(path, 0777) != 0 && errno != EEXIST) goto fail;
    *p = '/';
  }
  if (mkdir(path, 0777) != 0 && errno != EEXIST) goto fail;
  struct stat st;
  if (stat(path, &st) != 0) goto fail;
  if (!S_ISDIR(st.st_mode)) {
    errno = ENOTDIR;
    goto fail;
  }
  free(path);
  return AB_OK;
fail:;
  int e = errno;
  int rc = ab_fail_io(ctx, path, e);
  free(path);
  return rc;
}

/* Statistics of the psi residual the captions quote. */
typedef struct resid_stats {
  long n, outside; /* finite residuals, those beyond 2 sigma */
  double t0, t1;   /* time span of the frames */
} resid_stats;

/* Every ball's residuals, each against 2 of its own sigma. */
static resid_stats residual_stats(const ab_fit *fit) {
  size_t n = ab_fit_n_series(fit);
  const double *t = ab_fit_series(fit, AB_FS_T);
  resid_stats s = {0, 0, INFINITY, -INFINITY};
  for (size_t i = 0; i < n; i++)
    if (isfinite(t[i])) s.t0 = fmin(s.t0, t[i]), s.t1 = fmax(s.t1, t[i]);
  for (int k = 0; k < ab_fit_n_balls(fit); k++) {
    const double *r = ab_fit_ball_series(fit, k, AB_FS_PSI_RESIDUAL);
    ab_fit_ball b;
    ab_fit_get_ball(fit, k, &b);
    for (size_t i = 0; i < n; i++) {
      if (!isfinite(r[i])) continue;
      s.n++;
      if (isfinite(b.sigma_psi_rad) && fabs(r[i]) > 2 * b.sigma_psi_rad) s.outside++;
    }
  }
  return s;
}

/* Centred moving mean of y over a window of w seconds (NAN-aware, O(n)). */
static void moving_mean(size_t n, const double *t, const double *y, double w, double *out) {
  size_t lo = 0, hi = 0;
  double sum = 0;
  long cnt = 0;
  for (size_t i = 0; i < n; i++) {
    while (hi < n && t[hi] <= t[i] + w / 2) {
      if (isfinite(y[hi])) sum += y[hi], cnt++;
      hi++;
    }
    while (lo < n && t[lo] < t[i] - w / 2) {
      if (isfinite(y[lo])) sum -= y[lo], cnt--;
      lo++;
    }
    out[i] = cnt >= 3 && isfinite(y[i]) ? sum / (double)cnt : NAN;
  }
}

/* ---------------------------------------------------------------- figures */

/* Ball, fluid and rotor speed over time (the paper's fig. 9), above the
 * residual of the ball speed, where the noise and any pattern show. */
static char *speeds_svg(const ab_fit *fit) {
  size_t n = ab_fit_n_series(fit), m = n ? n : 1;
  const double *t = ab_fit_series(fit, AB_FS_T);
  const double *ball_m = ab_fit_series(fit, AB_FS_BALL_SPEED_MEAS);
  const double *ball_f = ab_fit_series(fit, AB_FS_BALL_SPEED_FIT);
  double *res = malloc(m * sizeof *res), *mean = malloc(m * sizeof *mean);
  rp_figure *f = rp_figure_create(NULL);
  rp_plot *a = rp_plot_create("Speeds", "time t [s]", "angular speed [rad/s]");
  rp_plot *b = rp_plot_create("Residual of the ball speed, measured \u2212 fitted", "time t [s]",
                              "residual [rad/s]");
  char *svg = NULL;
  if (res && mean && f && a && b) {
    size_t finite = 0;
    for (size_t i = 0; i < n; i++) {
      res[i] = ball_m[i] - ball_f[i];
      if (isfinite(res[i])) finite++;
    }
    moving_mean(n, t, res, 1.0, mean);
    rp_plot_add_points(a, "rotor, measured", n, t, ab_fit_series(fit, AB_FS_ROTOR_SPEED_MEAS),
                       C_ROTOR_MEAS, 1.3);
    rp_plot_add_points(a, "ball, measured", n, t, ball_m, C_MEAS, 2.8);
    rp_plot_add_line(a, "rotor (model drive)", n, t, ab_fit_series(fit, AB_FS_ROTOR_SPEED_FIT),
                     C_ROTOR, 0);
    rp_plot_add_line(a, "fluid (model)", n, t, ab_fit_series(fit, AB_FS_FLUID_SPEED_FIT), C_FLUID, 1);
    rp_plot_add_line(a, "ball, fitted", n, t, ball_f, C_FIT, 0);
    rp_plot_set_size(a, WIDTH, 400);
    rp_figure_add(f, a);
    a = NULL;
    if (finite > 0) {
      rp_plot_add_points(b, "residual", n, t, res, C_MEAS, 1.8);
      rp_plot_add_line(b, "moving mean (1 s)", n, t, mean, C_ROTOR, 0);
      rp_plot_set_size(b, WIDTH, 240);
      rp_figure_add(f, b);
      b = NULL;
    }
    svg = rp_figure_svg(f);
  }
  rp_plot_destroy(a);
  rp_plot_destroy(b);
  rp_figure_destroy(f);
  free(res);
  free(mean);
  return svg;
}

/* Colours of ball k: measured, fitted (ball 0 in the page's own). */
static const char *ball_colour(int k, int fitted) {
  static const char *const measured[] = {C_MEAS, "#E69F00", "#8B4513", "#B8860B"};
  static const char *const model[] = {C_FIT, "#009E73", "#4B0082", "#2F4F4F"};
  return (fitted ? model : measured)[k % 4];
}

/* Ball k's psi (to a) and residual in mrad with its moving mean (to r);
 * res and mean are scratch of n. */
static void add_ball_psi(const ab_fit *fit, int k, rp_plot *a, rp_plot *r, double *res, double *mean) {
  size_t n = ab_fit_n_series(fit);
  const double *t = ab_fit_series(fit, AB_FS_T), *rr = ab_fit_ball_series(fit, k, AB_FS_PSI_RESIDUAL);
  int several = ab_fit_n_balls(fit) > 1;
  char meas[64], model[64], resid[64], avg[64];
  snprintf(meas, sizeof meas, several ? "ball %d, measured" : "measured (camera)", k);
  snprintf(model, sizeof model, several ? "ball %d, fitted" : "fitted model", k);
  snprintf(resid, sizeof resid, several ? "ball %d" : "residual", k);
  snprintf(avg, sizeof avg, several ? "ball %d, moving mean (1 s)" : "moving mean (1 s)", k);
  for (size_t i = 0; i < n; i++) res[i] = 1e3 * rr[i];
  moving_mean(n, t, res, 1.0, mean);
  rp_plot_add_points(a, meas, n, t, ab_fit_ball_series(fit, k, AB_FS_PSI_MEAS), ball_colour(k, 0), 2.8);
  rp_plot_add_line(a, model, n, t, ab_fit_ball_series(fit, k, AB_FS_PSI_FIT), ball_colour(k, 1), 0);
  rp_plot_add_points(r, resid, n, t, res, ball_colour(k, 0), 1.8);
  rp_plot_add_line(r, avg, n, t, mean, k ? ball_colour(k, 1) : C_ROTOR, 0);
}

/* psi measured and fitted, every ball, above the residuals with a 1 s
 * moving mean and the +-2 sigma band. */
static char *psi_svg(const ab_fit *fit, double sigma, const resid_stats *st) {
  size_t n = ab_fit_n_series(fit);
  rp_figure *f = rp_figure_create(NULL);
  rp_plot *a = rp_plot_create("Ball angle relative to the rotor, psi", "time t [s]", "psi [rad]");
  rp_plot *r = rp_plot_create("Residual of psi, measured \u2212 fitted", "time t [s]",
                              "residual [mrad]");
  double *res = malloc((n ? n : 1) * sizeof *res), *mean = malloc((n ? n : 1) * sizeof *mean);
  char *svg = NULL;
  if (f && a && r && res && mean) {
    for (int k = 0; k < ab_fit_n_balls(fit); k++) add_ball_psi(fit, k, a, r, res, mean);
    if (isfinite(sigma) && st->t1 > st->t0) {
      double bx[2] = {st->t0, st->t1}, hi[2] = {2e3 * sigma, 2e3 * sigma},
             lo[2] = {-2e3 * sigma, -2e3 * sigma};
      char label[96];
      snprintf(label, sizeof label, "\u00b12\u03c3 (\u03c3 = %.2f mrad, estimated from the data)",
               1e3 * sigma);
      rp_plot_add_line(r, label, 2, bx, hi, C_BAND, 1);
      rp_plot_add_line(r, NULL, 2, bx, lo, C_BAND, 1);
    }
    rp_plot_set_size(a, WIDTH, 330);
    rp_plot_set_size(r, WIDTH, 290);
    rp_figure_add(f, a);
    rp_figure_add(f, r);
    a = r = NULL;
    svg = rp_figure_svg(f);
  }
  rp_plot_destroy(a);
  rp_plot_destroy(r);
  rp_figure_destroy(f);
  free(res);
  free(mean);
  return svg;
}

/* C_D* against Re* from the measurement, coloured by time, beside the drag
 * law of the fitted design (the paper's fig. 10), when law->have. */
static char *drag_svg(const ab_fit *fit, const fit_drag_law *law) {
  size_t n = ab_fit_n_series(fit);
  rp_plot *p = rp_plot_create("Drag coefficient recovered from the measurement",
                              "Re* (ball speed relative to the rotor)", "C_D*");
  if (!p) return NULL;
  rp_plot_set_log(p, 1, 1);
  rp_plot_add_colored_points(p, "C_D* from the measured speeds", n,
                             ab_fit_series(fit, AB_FS_RE_STAR), ab_fit_series(fit, AB_FS_CD_STAR),
                             ab_fit_series(fit, AB_FS_T), "time t [s]", 2.6);
  if (law->have)
    rp_plot_add_line(p, "drag law of the fitted design", FIT_DRAG_LAW_POINTS, law->re, law->cd, C_LAW, 0);
  rp_plot_set_size(p, WIDTH, 460);
  char *svg = rp_plot_svg(p);
  rp_plot_destroy(p);
  return svg;
}

/* ----------------------------------------------------------------- tables */

static int params_table(rp_html *h, const ab_fit *fit) {
  int np = ab_fit_n_params(fit);
  enum { NC = 6, W = 48 };
  static const char *const header[NC] = {"parameter", "start", "fitted", "standard error",
                                         "relative error", "fitted / start"};
  char(*txt)[W] = calloc((size_t)np * NC, sizeof *txt);
  const char **cells = calloc((size_t)np * NC, sizeof *cells);
  int rc = -1;
  if (txt && cells) {
    for (int i = 0; i < np; i++) {
      double v = ab_fit_value(fit, i), e = ab_fit_stderr(fit, i), s = ab_fit_initial_value(fit, i);
      char(*row)[W] = txt + (size_t)i * NC, vt[W], et[W];
      int ex = rp_fit_format(v, e, vt, et, W);
      snprintf(row[0], W, "%s", ab_fit_param_name(fit, i));
      in_power(s, ex, -1, row[1], W);
      snprintf(row[2], W, ex ? "%se%d" : "%s", vt, ex);
      if (strcmp(et, "-") == 0) snprintf(row[3], W, "-");
      else snprintf(row[3], W, ex ? "%se%d" : "%s", et, ex);
      if (isfinite(e) && v != 0) snprintf(row[4], W, "%.2g%%", 100 * e / fabs(v));
      else snprintf(row[4], W, "-");
      if (s != 0 && isfinite(s)) snprintf(row[5], W, "%.3f", v / s);
      else snprintf(row[5], W, "-");
      for (int c = 0; c < NC; c++) cells[(size_t)i * NC + c] = row[c];
    }
    rc = rp_html_table(h, "Fitted parameters: start values are the design's (after --set); "
                          "standard errors from the fit's covariance, with the noise "
                          "estimated from the data", NC, header, np, cells);
  }
  free(txt);
  free(cells);
  return rc;
}

static void put_escaped(ab_buf *b, const char *s) {
  for (; *s; s++) {
    switch (*s) {
    case '&': ab_buf_append(b, "&amp;", 5); break;
    case '<': ab_buf_append(b, "&lt;", 4); break;
    case '>': ab_buf_append(b, "&gt;", 4); break;
    case '"': ab_buf_append(b, "&quot;", 6); break;
    default: ab_buf_append(b, s, 1);
    }
  }
}

/* Correlation matrix as a table whose cells are shaded by |r| (blue for
 * positive, vermillion for negative), so strongly coupled pairs stand out. */
static int correlation_table(rp_html *h, const ab_fit *fit) {
  int np = ab_fit_n_params(fit);
  ab_buf b = {0};
  ab_buf_printf(&b, "<div class=\"tbl\"><table>\n<caption>Correlation of the parameter "
                    "estimates</caption>\n<thead><tr><th></th>");
  for (int j = 0; j < np; j++) {
    ab_buf_printf(&b, "<th class=\"num\">");
    put_escaped(&b, ab_fit_param_name(fit, j));
    ab_buf_printf(&b, "</th>");
  }
  ab_buf_printf(&b, "</tr></thead>\n<tbody>\n");
  for (int i = 0; i < np; i++) {
    ab_buf_printf(&b, "<tr><th>");
    put_escaped(&b, ab_fit_param_name(fit, i));
    ab_buf_printf(&b, "</th>");
    for (int j = 0; j < np; j++) {
      double r = ab_fit_correlation(fit, i, j);
      if (!isfinite(r)) {
        ab_buf_printf(&b, "<td class=\"num\">-</td>");
        continue;
      }
      if (i == j) {
        ab_buf_printf(&b, "<td class=\"num\" style=\"color:#8a939c\">%+.3f</td>", r);
        continue;
      }
      ab_buf_printf(&b, "<td class=\"num\" style=\"background:rgba(%s,%.2f)%s\">%+.3f</td>",
                    r >= 0 ? "0,114,178" : "213,94,0", 0.6 * fmin(fabs(r), 1.0),
                    fabs(r) > 0.9 ? ";font-weight:700" : "", r);
    }
    ab_buf_printf(&b, "</tr>\n");
  }
  ab_buf_printf(&b, "</tbody></table></div>");
  int rc = b.p ? rp_html_raw(h, b.p) : -1;
  ab_buf_free(&b);
  return rc;
}

static int solver_table(rp_html *h, const ab_fit_summary *s) {
  enum { NR = 9, W = 64 };
  char v[NR][W];
  snprintf(v[0], W, "%.4g", s->cost_initial);
  snprintf(v[1], W, "%.4g", s->cost_final);
  snprintf(v[2], W, "%.3f", 1e3 * s->sigma_psi_rad);
  snprintf(v[3], W, isfinite(s->sigma_speed_rad_s) ? "%.3f" : "-", s->sigma_speed_rad_s);
  snprintf(v[4], W, "%d", s->n_stages);
  snprintf(v[5], W, "%d", s->iterations);
  snprintf(v[6], W, "%ld", s->n_simulations);
  snprintf(v[7], W, "%.2f", s->cvodes_time_s);
  snprintf(v[8], W, "%.2f", s->wall_time_s);
  static const char *const names[NR] = {
      "cost at the start values, whole recording (1/2 \u03c7\u00b2)", "cost at the fit (1/2 \u03c7\u00b2)",
      "noise of psi estimated from the data [mrad]", "noise of the ball speed [rad/s]",
      "stages (growing stretches of the recording)", "Levenberg-Marquardt iterations",
      "simulations", "CVODES time, summed over threads [s]", "wall time [s]"};
  const char *cells[NR * 2];
  for (int i = 0; i < NR; i++) cells[2 * i] = names[i], cells[2 * i + 1] = v[i];
  static const char *const header[2] = {"solver", "value"};
  return rp_html_table(h, "How the fit ran", 2, header, NR, cells);
}

/* ------------------------------------------------------------------- page */

static int cards(rp_html *h, const ab_fit *fit, const ab_fit_summary *s) {
  char v[160], vt[48], et[48], pw[48];
  int rc = 0;
  for (int i = 0; i < ab_fit_n_params(fit); i++) {
    int ex = rp_fit_format(ab_fit_value(fit, i), ab_fit_stderr(fit, i), vt, et, sizeof vt);
    power_text(ex, pw, sizeof pw);
    if (strcmp(et, "-") == 0) snprintf(v, sizeof v, "%s%s", vt, pw);
    else if (ex) snprintf(v, sizeof v, "(%s \u00b1 %s)%s", vt, et, pw);
    else snprintf(v, sizeof v, "%s \u00b1 %s", vt, et);
    rc |= rp_html_keyvalue(h, ab_fit_param_name(fit, i), v);
  }
  snprintf(v, sizeof v, "%.3g mrad", 1e3 * s->rms_angle_rad);
  rc |= rp_html_keyvalue(h, "RMS psi residual", v);
  for (int k = 0; ab_fit_n_balls(fit) > 1 && k < ab_fit_n_balls(fit); k++) {
    ab_fit_ball b;
    char key[64];
    ab_fit_get_ball(fit, k, &b);
    snprintf(key, sizeof key, "RMS psi, ball %d", k);
    snprintf(v, sizeof v, "%.3g mrad (noise %.3g), %ld frames", 1e3 * b.rms_psi_rad, 1e3 * b.sigma_psi_rad, b.n_frames);
    rc |= rp_html_keyvalue(h, key, v);
  }
  if (isfinite(s->rms_speed_rad_s)) snprintf(v, sizeof v, "%.3g rad/s", s->rms_speed_rad_s);
  else snprintf(v, sizeof v, "-");
  rc |= rp_html_keyvalue(h, "RMS speed residual", v);
  snprintf(v, sizeof v, "%ld", s->n_frames);
  rc |= rp_html_keyvalue(h, "frames", v);
  snprintf(v, sizeof v, "%.3g \u2192 %.3g", s->cost_initial, s->cost_final);
  rc |= rp_html_keyvalue(h, "cost start \u2192 fit", v);
  rc |= rp_html_keyvalue(h, "converged", s->converged ? "yes" : "NO");
  snprintf(v, sizeof v, "%.2f s", s->wall_time_s);
  rc |= rp_html_keyvalue(h, "wall time", v);
  return rc;
}

/* The opening paragraph: what was fitted, and a first verdict. */
static int intro(rp_html *h, const ab_fit *fit, const ab_fit_summary *s, const resid_stats *st,
                 const char *design_path, const char *recording_path) {
  char text[3072];
  int k = snprintf(text, sizeof text,
                   "The model of %s is driven by the rotor angle recorded in %s (smoothed) and "
                   "its parameters", design_path, recording_path);
  int np = ab_fit_n_params(fit);
  for (int i = 0; i < np && k < (int)sizeof text; i++) {
    const char *sep = i == 0 ? "" : i + 1 == np ? " and" : ",";
    k += snprintf(text + k, sizeof text - (size_t)k, "%s %s", sep, ab_fit_param_name(fit, i));
  }
  if (k < (int)sizeof text && s->n_balls > 1)
    k += snprintf(text + k, sizeof text - (size_t)k,
                  " are adjusted until the psi of each of its %d balls, the ball angle relative to the "
                  "smoothed rotor angle, matches the frames in which the rotor and that ball were "
                  "detected (%ld residuals in %ld frames, each weighted by its own ball's noise).",
                  s->n_balls, s->n_residuals, s->n_frames);
  else if (k < (int)sizeof text)
    k += snprintf(text + k, sizeof text - (size_t)k,
                  " are adjusted until its psi, the ball angle relative to the smoothed rotor angle, "
                  "matches the %ld frames in which both angles were detected.", s->n_frames);
  int rc = rp_html_paragraph(h, text);
  double ratio = s->rms_angle_rad / s->sigma_psi_rad;
  double share = st->n ? 100.0 * (double)st->outside / (double)st->n : NAN;
  snprintf(text, sizeof text,
           "%s The RMS residual of psi is %.2f times the noise estimated from the data "
           "(%.3g mrad against %.3g mrad) and %.1f %% of the frames lie outside \u00b12\u03c3 "
           "(4.6 %% for pure Gaussian noise). %s",
           s->converged ? "The fit converged." : "The fit did NOT converge: treat the numbers "
                                                 "below as a snapshot, not an optimum.",
           ratio, 1e3 * s->rms_angle_rad, 1e3 * s->sigma_psi_rad, share,
           !isfinite(ratio) || !isfinite(share) ? ""
           : ratio < 1.1 && share < 7
               ? "The model describes the recording to within its noise."
           : ratio < 1.5
               ? "Somewhat more than the noise: look for a pattern in the residual below."
               : "Well above the noise: the model leaves something out, or the fit found a "
                 "wrong minimum; the standard errors below are then optimistic.");
  return rc | rp_html_paragraph(h, text);
}

int rp_fit_report_write(ab_ctx *ctx, const ab_fit *fit, const fit_drag_law *law,
                        const char *design_path, const char *recording_path, const char *dir) {
  if (!fit || !law || !dir || !*dir) return ab_fail(ctx, AB_ERR_ARG, "rp_fit_report_write: NULL argument");
  if (!design_path) design_path = ab_design_path(ab_fit_design(fit));
  if (!recording_path) recording_path = "the recording";
  ab_fit_summary s;
  if (ab_fit_get_summary(fit, &s) != AB_OK || ab_fit_n_series(fit) == 0)
    return ab_fail(ctx, AB_ERR_ARG, "fit report: the fit has no results");
  int status = make_dir(ctx, dir);
  if (status != AB_OK) return status;

  char title[1024];
  snprintf(title, sizeof title, "Fit of %s to %s", base_name(design_path), base_name(recording_path));
  rp_html *h = rp_html_create(title);
  if (!h) return ab_fail(ctx, AB_ERR_NOMEM, "fit report");
  resid_stats st = residual_stats(fit);
  int rc = cards(h, fit, &s);
  rc |= intro(h, fit, &s, &st, design_path, recording_path);
  rc |= rp_html_design_warnings(h, ab_fit_design(fit));

  rc |= rp_html_heading(h, 2, "Speeds");
  rc |= add_svg(h, speeds_svg(fit),
                "Top: ball speed measured (points, differentiated from the camera angles) and of "
                "the fitted model (line), with the rotor speed that drives the model and the "
                "model's fluid speed, as the paper's fig. 9. Bottom: measured minus fitted ball "
                "speed with its 1 s moving mean. Look for the fitted line running through the "
                "points while the ball lags in the run-up and through the oscillation after "
                "nominal speed: a line that lags or leads there means drag or fluid spin-up "
                "(beta_fl) is off, a wrong decay of the oscillation points at friction or damping.");

  char cap[1024];
  snprintf(cap, sizeof cap,
           "Top: psi, the unwrapped ball angle relative to the smoothed rotor angle, measured "
           "(points) and fitted (line); psi is what the fit minimises, and its fall shows the "
           "revolutions the ball slips before it synchronises. Bottom: the residual with its "
           "1 s moving mean and \u00b12\u03c3 of the estimated noise%s; %ld of %ld residuals "
           "(%.1f %%) lie outside their ball's band. A good fit leaves the points scattered evenly inside "
           "the band and the moving mean flat at zero; a wave or offset in one phase (run-up, "
           "synchronisation, positioning) points at physics the model leaves out.",
           s.n_balls > 1 ? " (pooled over the balls; one colour a ball)" : "", st.outside, st.n, st.n ? 100.0 * (double)st.outside / (double)st.n : 0.0);
  rc |= rp_html_heading(h, 2, "Ball angle psi and residuals");
  rc |= add_svg(h, psi_svg(fit, s.sigma_psi_rad, &st), cap);

  char *drag = drag_svg(fit, law);
  rc |= rp_html_heading(h, 2, "Drag coefficient");
  rc |= add_svg(h, drag,
                law->have
                    ? "C_D* recovered from the measured speeds (the force that accelerates the ball "
                      "over 1/2 \u03c1 A v*\u00b2, v* the ball's speed relative to the rotor) against "
                      "Re* formed with that speed, coloured by time, beside the drag law of the fitted "
                      "design, as the paper's fig. 10. Only the run-up (dark points, large Re*) measures "
                      "drag: there the cloud should follow the law. Near synchronisation v* is small and "
                      "forces other than drag (friction, the rotor's whirl, the fluid lagging the "
                      "rotor) dominate the ball's acceleration, so C_D* there rises far above the "
                      "law and is not a drag coefficient; single points scatter because C_D* comes from a "
                      "second derivative of noisy angles."
                    : "C_D* recovered from the measured speeds against Re*, coloured by time (the "
                      "drag law of the design could not be evaluated).");

  rc |= rp_html_heading(h, 2, "Parameters");
  rc |= params_table(h, fit);
  if (ab_fit_n_params(fit) > 1) {
    rc |= correlation_table(h, fit);
    rc |= rp_html_paragraph(h, "Correlations near \u00b11 mean the recording cannot tell the "
                               "parameters apart: one can be traded for the other at almost no "
                               "cost, and each is then only known together with the other.");
  }
  rc |= solver_table(h, &s);

  size_t n = strlen(dir);
  char *path = malloc(n + sizeof "/index.html");
  if (!path || rc != 0) {
    rp_html_destroy(h);
    free(path);
    return ab_fail(ctx, AB_ERR_NOMEM, "fit report: out of memory");
  }
  memcpy(path, dir, n);
  memcpy(path + n, "/index.html", sizeof "/index.html");
  char err[1024];
  status = rp_html_write(h, path, err, sizeof err) == 0 ? AB_OK : ab_fail(ctx, AB_ERR_IO, "%s", err);
  rp_html_destroy(h);
  free(path);
  return status;
}
