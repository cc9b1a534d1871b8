/* sweep.c -- the fluid catalogue reader and the catalogue sweep.
 *
 * The reader takes the file line by line (io/csv_line.h: BOM, any line
 * end, UTF-8 checked, libcsv for quoting), so every message can name the
 * line; a row must have exactly the header's fields.
 */
#include "sweep.h"

#include <csv.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/ctx.h"
#include "core/plausible.h"
#include "front.h"
#include "core/csv_line.h"
#include "search.h"

/* ---- reading ------------------------------------------------------------ */

enum { COL_NAME, COL_DENSITY, COL_VISCOSITY, COL_SOURCE, N_REQUIRED, COL_LAW = N_REQUIRED,
       COL_LAW_SOURCE, N_COLUMNS, COL_IGNORED = -1 };
static const char *const column[N_COLUMNS] = {"name", "density_kg_m3", "viscosity_mm2_s",
                                              "source", "viscosity_law", "law_source"};



static char *trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  return s;
}

typedef struct reader {
  ab_ctx *ctx;
  const char *path;
  struct csv_parser csv;
  csv_row rw;
  int col[CSV_MAX_FIELDS]; /* header column -> COL_* */
  size_t ncol;
  dsg_catalogue *cat;
  size_t cap;
} reader;

static int rfail(reader *R, size_t line, const char *fmt, ...) AB_PRINTF(3, 4);
static int rfail(reader *R, size_t line, const char *fmt, ...) {
  char msg[768];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return ab_fail(R->ctx, AB_ERR_PARSE, "%s:%zu: %s", R->path, line, msg);
}

/* Split line s into R->rw. 0, or an ab_status. */
static int split(reader *R, size_t line, const char *s, size_t len) {
  int split = csv_line_split(&R->csv, &R->rw, s, len);
  if (split == 1)
    return rfail(R, line, "malformed CSV (%s)", csv_strerror(csv_error(&R->csv)));
  if (R->rw.nomem) return ab_fail(R->ctx, AB_ERR_NOMEM, "%s: out of memory", R->path);
  if (R->rw.n > CSV_MAX_FIELDS) return rfail(R, line, "more than %d fields", CSV_MAX_FIELDS);
  return AB_OK;
}

static int header(reader *R, size_t line) {
  int seen[N_COLUMNS] = {0};
  R->ncol = R->rw.n;
  for (size_t j = 0; j < R->rw.n; j++) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s", csv_line_field(&R->rw, j));
    const char *name = trim(buf);
    R->col[j] = COL_IGNORED;
    int known = strncmp(name, "note_", 5) == 0;
    for (int k = 0; k < N_COLUMNS; k++)
      if (strcmp(name, column[k]) == 0) {
        if (seen[k]) return rfail(R, line, "column '%s' appears twice", name);
        seen[k] = 1, R->col[j] = k, known = 1;
      }
    if (!known)
      return rfail(R, line,
                   "unknown column '%s' (a fluid catalogue has name,density_kg_m3,"
                   "viscosity_mm2_s,source and optionally viscosity_law,law_source; extra columns "
                   "must start with note_)%s",
                   name, strpbrk(name, ";\t") ? "; the delimiter is a comma" : "");
  }
  for (int k = 0; k < N_REQUIRED; k++)
    if (!seen[k])
      return rfail(R, line, "header lacks column '%s' (expected name,density_kg_m3,viscosity_mm2_s,source)",
                   column[k]);
  return AB_OK;
}

/* A value far outside the typical range of its design key: a warning. */
static void check_typical(reader *R, size_t line, const char *col, const char *key, double v) {
  char msg[512], full[768];
  if (!des_plausibility(key, v, msg, sizeof msg)) return;
  snprintf(full, sizeof full, "%s:%zu: column '%s': %s", R->path, line, col, msg);
  char **w = realloc(R->cat->warning, (R->cat->n_warning + 1) * sizeof *w);
  if (!w) return; /* a warning never fails a read */
  R->cat->warning = w;
  if ((w[R->cat->n_warning] = strdup(full))) R->cat->n_warning++;
}

static int law(reader *R, size_t line, const char *text, dsg_visc_law *out) {
  char why[256];
  if (dsg_law_parse(text, out, why, sizeof why) != 0)
    return rfail(R, line, "column 'viscosity_law': %s", why);
  return AB_OK;
}

/* csv_number's syntax: a value too small for a double (1e-400) is not a
 * parse error, a hex float or "nan" is. */
static int number(reader *R, size_t line, const char *column, const char *text, double *out) {
  double v;
  if (csv_number(text, 0, &v) != 0) {
    char buf[128];
    snprintf(buf, sizeof buf, "%s", text);
    return rfail(R, line, "column '%s': '%s' is not a number", column, trim(buf));
  }
  if (!(v > 0)) return rfail(R, line, "column '%s': %g is not positive", column, v);
  *out = v;
  return AB_OK;
}

static char *dup_trimmed(const char *s) {
  char *copy = strdup(s);
  if (!copy) return NULL;
  char *t = trim(copy);
  memmove(copy, t, strlen(t) + 1);
  return copy;
}

static int fluid_row(reader *R, size_t line) {
  if (R->rw.n != R->ncol)
    return rfail(R, line, "%zu fields, the header has %zu", R->rw.n, R->ncol);
  if (R->cat->n == R->cap) {
    size_t cap = R->cap ? 2 * R->cap : 32;
    dsg_fluid *f = realloc(R->cat->fluid, cap * sizeof *f);
    if (!f) return ab_fail(R->ctx, AB_ERR_NOMEM, "%s: out of memory", R->path);
    R->cat->fluid = f, R->cap = cap;
  }
  dsg_fluid fl = {0};
  fl.line = (int)line;
  for (size_t j = 0; j < R->ncol; j++) {
    const char *text = csv_line_field(&R->rw, j);
    int status = AB_OK;
    switch (R->col[j]) {
    case COL_NAME: status = (fl.name = dup_trimmed(text)) ? AB_OK : AB_ERR_NOMEM; break;
    case COL_SOURCE: status = (fl.source = dup_trimmed(text)) ? AB_OK : AB_ERR_NOMEM; break;
    case COL_DENSITY: status = number(R, line, "density_kg_m3", text, &fl.density_kg_m3); break;
    case COL_VISCOSITY: status = number(R, line, "viscosity_mm2_s", text, &fl.viscosity_mm2_s); break;
    case COL_LAW: status = law(R, line, text, &fl.law); break;
    case COL_LAW_SOURCE: status = (fl.law_source = dup_trimmed(text)) ? AB_OK : AB_ERR_NOMEM; break;
    default: break;
    }
    if (status == AB_ERR_NOMEM) status = ab_fail(R->ctx, AB_ERR_NOMEM, "%s: out of memory", R->path);
    if (status != AB_OK) {
      free(fl.name), free(fl.source), free(fl.law_source);
      return status;
    }
  }
  if (!fl.law_source && !(fl.law_source = strdup(""))) {
    free(fl.name), free(fl.source);
    return ab_fail(R->ctx, AB_ERR_NOMEM, "%s: out of memory", R->path);
  }
  if (!fl.name[0]) {
    free(fl.name), free(fl.source), free(fl.law_source);
    return rfail(R, line, "column 'name' is empty");
  }
  check_typical(R, line, "density_kg_m3", "fluid.density_kg_m3", fl.density_kg_m3);
  check_typical(R, line, "viscosity_mm2_s", "fluid.viscosity_mm2_s", fl.viscosity_mm2_s);
  R->cat->fluid[R->cat->n++] = fl;
  return AB_OK;
}

/* The lines of the file text (csv_line.h: BOM, any line end). */
static int read_lines(reader *R, const char *text, size_t len) {
  csv_lines L;
  csv_lines_init(&L, text, len);
  const char *s;
  size_t n, ln = 0;
  int have_header = 0, status = AB_OK;
  while (status == AB_OK && csv_lines_next(&L, &s, &n)) {
    ln = L.line;
    size_t k = 0;
    while (k < n && (s[k] == ' ' || s[k] == '\t')) k++;
    if (csv_is_blank(s, n) || s[k] == '#') continue;
    status = split(R, ln, s, n);
    if (status != AB_OK) break;
    if (!have_header) status = header(R, ln), have_header = 1;
    else status = fluid_row(R, ln);
  }
  if (status == AB_OK && !have_header)
    status = rfail(R, ln ? ln : 1, "no header (expected name,density_kg_m3,viscosity_mm2_s,source)");
  else if (status == AB_OK && R->cat->n == 0)
    status = rfail(R, ln, "no fluids after the header");
  return status;
}

int dsg_catalogue_load(ab_ctx *ctx, const char *path, dsg_catalogue *out) {
  memset(out, 0, sizeof *out);
  if (!path) return ab_fail(ctx, AB_ERR_ARG, "fluid catalogue: no path");
  reader R = {.ctx = ctx, .path = path, .cat = out};
  csv_init(&R.csv, CSV_STRICT | CSV_STRICT_FINI);
  ab_buf text = {0};
  /* UTF-8 checked on input: names go into JSON and HTML as they are. */
  int status = csv_text_load(ctx, path, 1, AB_ERR_PARSE, &text);
  if (status == AB_OK) {
    out->path = strdup(path);
    status = out->path ? read_lines(&R, text.p, text.len)
                       : ab_fail(ctx, AB_ERR_NOMEM, "%s: out of memory", path);
  }
  ab_buf_free(&text);
  csv_free(&R.csv);
  ab_buf_free(&R.rw.text);
  if (status != AB_OK) dsg_catalogue_free(out);
  return status;
}

void dsg_catalogue_free(dsg_catalogue *c) {
  if (!c) return;
  for (size_t i = 0; i < c->n; i++)
    free(c->fluid[i].name), free(c->fluid[i].source), free(c->fluid[i].law_source);
  free(c->fluid);
  free(c->path);
  for (size_t i = 0; i < c->n_warning; i++) free(c->warning[i]);
  free(c->warning);
  memset(c, 0, sizeof *c);
}

/* ---- the sweep ------------------------------------------------------------ */

int dsg_sweep_from_points(ab_ctx *ctx, const dsg_problem *pb, const dsg_catalogue *c,
                          const dsg_point *points, dsg_sweep *s) {
  memset(s, 0, sizeof *s);
  size_t n = c->n;
  s->n = n;
  s->accel_rad_s2 = pb->accel_rad_s2;
  s->ref_peak_m = pb->ref_peak_m, s->ref_delay_s = pb->ref_delay_s;
  s->points = malloc(n * sizeof *s->points);
  s->in_bounds = malloc(n);
  s->front = malloc(n * sizeof *s->front);
  s->front_in_bounds = malloc(n * sizeof *s->front_in_bounds);
  dsg_point *inside = malloc(n * sizeof *inside);
  size_t *map = malloc(n * sizeof *map);
  int status = AB_OK;
  if (!s->points || !s->in_bounds || !s->front || !s->front_in_bounds || !inside || !map)
    status = ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep");
  if (status == AB_OK) {
    memcpy(s->points, points, n * sizeof *points);
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
      const dsg_fluid *f = &c->fluid[i];
      s->in_bounds[i] = f->density_kg_m3 >= pb->rho_min && f->density_kg_m3 <= pb->rho_max &&
                        f->viscosity_mm2_s >= pb->nu_min && f->viscosity_mm2_s <= pb->nu_max;
      if (s->in_bounds[i]) inside[m] = points[i], map[m++] = i;
    }
    s->n_front = dsg_front_filter(s->points, n, s->front);
    s->n_front_in_bounds = dsg_front_filter(inside, m, s->front_in_bounds);
    s->hypervolume_m_s = dsg_hypervolume(s->points, NULL, n, s->ref_peak_m, s->ref_delay_s);
    s->hypervolume_in_bounds_m_s = dsg_hypervolume(inside, NULL, m, s->ref_peak_m, s->ref_delay_s);
    if (s->n_front == (size_t)-1 || s->n_front_in_bounds == (size_t)-1 || s->hypervolume_m_s < 0 ||
        s->hypervolume_in_bounds_m_s < 0)
      status = ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep");
    else
      for (size_t j = 0; j < s->n_front_in_bounds; j++)
        s->front_in_bounds[j] = map[s->front_in_bounds[j]];
    s->hypervolume_normalised = s->hypervolume_m_s / (s->ref_peak_m * s->ref_delay_s);
  }
  free(inside), free(map);
  if (status != AB_OK) dsg_sweep_free(s);
  return status;
}

double dsg_fluid_viscosity_at(const dsg_problem *pb, const dsg_fluid *f, int k) {
  if (!pb->has_temps) return f->viscosity_mm2_s;
  return dsg_law_viscosity(&f->law, f->viscosity_mm2_s, dsg_problem_temp(pb, k));
}

/* A fluid's worst case with its own density and 25 degC viscosity. */
static dsg_point worst_case(const dsg_fluid *f, const dsg_point *p, int m) {
  dsg_point w = dsg_worst_case(p, m);
  w.density_kg_m3 = f->density_kg_m3, w.viscosity_mm2_s = f->viscosity_mm2_s;
  return w;
}

/* Why each failed fluid failed: its first failing temperature run again on
 * its own (failures are rare; a batch keeps no messages). */
static int explain_failures(ab_ctx *ctx, const dsg_problem *pb, const dsg_catalogue *c,
                            dsg_sweep *s) {
  size_t n = c->n, m = s->n_temps;
  if (!(s->why = calloc(n, sizeof *s->why))) return ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep");
  dsg_evaluator ev = {0};
  int have_ev = 0, status = AB_OK;
  for (size_t i = 0; i < n && status == AB_OK; i++) {
    if (!(s->points[i].infeasible & DSG_FAILED)) continue;
    size_t k = 0;
    while (k < m - 1 && !(s->temp_points[i * m + k].infeasible & DSG_FAILED)) k++;
    const dsg_fluid *f = &c->fluid[i];
    double nu = dsg_fluid_viscosity_at(pb, f, (int)k);
    char buf[768], at[64] = "";
    if (pb->has_temps) snprintf(at, sizeof at, " at %g degC", s->temps_c[k]);
    if (isnan(nu)) {
      snprintf(buf, sizeof buf, "not a valid fluid for this design%s: no viscosity there (outside "
               "the table of its viscosity_law, %g .. %g degC)", at, f->law.t_c[0],
               f->law.t_c[f->law.n - 1]);
    } else {
      if (!have_ev && (status = dsg_evaluator_init(ctx, &ev, pb)) != AB_OK) break;
      have_ev = 1;
      dsg_point p;
      dsg_evaluate(&ev, f->density_kg_m3, nu, &p);
      snprintf(buf, sizeof buf, "%s%s: %s",
               p.infeasible & DSG_INVALID ? "not a valid fluid for this design" : "simulation failed",
               at, ev.why[0] ? ev.why : "(failed in the batch only)");
    }
    if (!(s->why[i] = strdup(buf))) status = ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep");
  }
  if (have_ev) dsg_evaluator_free(&ev);
  return status;
}

int dsg_sweep_from_temp_points(ab_ctx *ctx, const dsg_problem *pb, const dsg_catalogue *c,
                               const dsg_point *tp, dsg_sweep *out) {
  memset(out, 0, sizeof *out);
  size_t n = c->n, m = (size_t)(pb->n_temps > 0 ? pb->n_temps : 1);
  dsg_point *worst = malloc((n ? n : 1) * sizeof *worst), *copy = malloc(n * m * sizeof *copy + 1);
  double *temps = malloc(m * sizeof *temps);
  int status = worst && copy && temps ? AB_OK : ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep");
  for (size_t i = 0; status == AB_OK && i < n; i++) worst[i] = worst_case(&c->fluid[i], tp + i * m, (int)m);
  if (status == AB_OK) status = dsg_sweep_from_points(ctx, pb, c, worst, out);
  if (status == AB_OK) {
    for (size_t k = 0; k < m; k++) temps[k] = dsg_problem_temp(pb, (int)k);
    memcpy(copy, tp, n * m * sizeof *copy);
    out->n_temps = m, out->temps_c = temps, out->temp_points = copy;
    temps = NULL, copy = NULL;
    status = explain_failures(ctx, pb, c, out);
    if (status != AB_OK) dsg_sweep_free(out);
  }
  free(worst), free(copy), free(temps);
  return status;
}

int dsg_sweep_run(ab_ctx *ctx, const dsg_problem *pb, const dsg_catalogue *c, int n_threads,
                  dsg_sweep *out) {
  memset(out, 0, sizeof *out);
  double t0 = ab_clock_s();
  size_t n = c->n, m = (size_t)(pb->n_temps > 0 ? pb->n_temps : 1), nm = n * m;
  double *rho = malloc(nm * sizeof *rho), *nu = malloc(nm * sizeof *nu);
  dsg_point *pts = malloc(nm * sizeof *pts);
  int status = rho && nu && pts ? AB_OK : ab_fail(ctx, AB_ERR_NOMEM, "fluid sweep");
  for (size_t i = 0; status == AB_OK && i < n; i++)
    for (size_t k = 0; k < m; k++)
      rho[i * m + k] = c->fluid[i].density_kg_m3,
      nu[i * m + k] = dsg_fluid_viscosity_at(pb, &c->fluid[i], (int)k);
  if (status == AB_OK) status = dsg_evaluate_batch(ctx, pb, n_threads, nm, rho, nu, pts);
  if (status == AB_OK) status = dsg_sweep_from_temp_points(ctx, pb, c, pts, out);
  free(rho), free(nu), free(pts);
  out->wall_time_s = ab_clock_s() - t0;
  return status;
}

void dsg_sweep_free(dsg_sweep *s) {
  if (!s) return;
  free(s->points), free(s->in_bounds), free(s->front), free(s->front_in_bounds);
  for (size_t i = 0; s->why && i < s->n; i++) free(s->why[i]);
  free(s->why), free(s->temps_c), free(s->temp_points);
  memset(s, 0, sizeof *s);
}
