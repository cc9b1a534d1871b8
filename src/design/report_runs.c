/* report_runs.c -- the run-ups and margin evaluations a fluid design report
 * shows (report_runs.h). */
#include "report_runs.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/ctx.h"
#include "design/search.h"

size_t dsg_thin_front(const dsg_point *pts, const size_t *front, size_t m, int knee, size_t max,
                      size_t *pos) {
  if (m <= max) {
    for (size_t j = 0; j < m; j++) pos[j] = j;
    return m;
  }
  double lo1 = INFINITY, hi1 = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
  for (size_t j = 0; j < m; j++) {
    const dsg_point *p = &pts[front[j]];
    lo1 = fmin(lo1, p->peak_amplitude_m), hi1 = fmax(hi1, p->peak_amplitude_m);
    lo2 = fmin(lo2, p->sync_delay_s), hi2 = fmax(hi2, p->sync_delay_s);
  }
  double s1 = hi1 > lo1 ? hi1 - lo1 : 1, s2 = hi2 > lo2 ? hi2 - lo2 : 1;
  double *arc = malloc(m * sizeof *arc);
  unsigned char *take = calloc(m, 1);
  if (!arc || !take) {
    free(arc), free(take);
    pos[0] = 0, pos[1] = m - 1;
    return 2;
  }
  arc[0] = 0;
  for (size_t j = 1; j < m; j++) {
    const dsg_point *a = &pts[front[j - 1]], *b = &pts[front[j]];
    arc[j] = arc[j - 1] + hypot((b->sync_delay_s - a->sync_delay_s) / s2,
                                (b->peak_amplitude_m - a->peak_amplitude_m) / s1);
  }
  take[0] = take[m - 1] = 1;
  if (knee >= 0) take[knee] = 1;
  size_t slots = max - 3;
  for (size_t k = 1; k <= slots; k++) {
    double target = arc[m - 1] * (double)k / (double)(slots + 1);
    size_t best = 0;
    for (size_t j = 0; j < m; j++)
      if (fabs(arc[j] - target) < fabs(arc[best] - target)) best = j;
    take[best] = 1;
  }
  size_t n = 0;
  for (size_t j = 0; j < m; j++)
    if (take[j]) pos[n++] = j;
  free(arc), free(take);
  return n;
}

/* Add the run-up of a fluid unless one with the same fluid is there. */
static void trace_add(ab_ctx *ctx, const dsg_problem *pb, dsg_traces *t, double rho, double nu, int role) {
  for (int i = 0; i < t->n; i++)
    if (t->tr[i].point.density_kg_m3 == rho && t->tr[i].point.viscosity_mm2_s == nu) return;
  if (t->n == DSG_MAX_TRACES) return;
  if (dsg_trace_run(ctx, pb, rho, nu, &t->tr[t->n]) != AB_OK) {
    ab_ctx_clear(ctx); /* a failing run is left out of the picture, not the report */
    return;
  }
  t->role[t->n++] = role;
}

void dsg_traces_run(ab_ctx *ctx, const dsg_problem *pb, const dsg_point *pts, const size_t *front,
                    size_t n_front, int knee, dsg_traces *out) {
  memset(out, 0, sizeof *out);
  trace_add(ctx, pb, out, pb->rho_ref, pb->nu_ref, DSG_TRACE_DESIGN);
  if (knee < 0 || n_front == 0) return;
  const dsg_point *k = &pts[front[knee]], *lo = &pts[front[0]], *hi = &pts[front[n_front - 1]];
  trace_add(ctx, pb, out, k->density_kg_m3, k->viscosity_mm2_s, DSG_TRACE_KNEE);
  trace_add(ctx, pb, out, lo->density_kg_m3, lo->viscosity_mm2_s, DSG_TRACE_SHORTEST);
  trace_add(ctx, pb, out, hi->density_kg_m3, hi->viscosity_mm2_s, DSG_TRACE_LOWEST);
}

void dsg_traces_free(dsg_traces *t) {
  for (int i = 0; i < t->n; i++) dsg_trace_free(&t->tr[i]);
  t->n = 0;
}

const dsg_trace *dsg_traces_find(const dsg_traces *t, int role) {
  for (int i = 0; i < t->n; i++)
    if (t->role[i] == role) return &t->tr[i];
  return NULL;
}

int dsg_front_rows_run(ab_ctx *ctx, const dsg_search *r, const dsg_problem *pb, int n_threads,
                       dsg_front_rows *out) {
  memset(out, 0, sizeof *out);
  if (r->n_front == 0) return AB_OK;
  out->n = dsg_thin_front(r->archive, r->front, r->n_front, r->knee, DSG_FRONT_ROWS, out->pos);
  double rho[2 * DSG_FRONT_ROWS], nu[2 * DSG_FRONT_ROWS];
  dsg_point pts[2 * DSG_FRONT_ROWS];
  for (size_t j = 0; j < out->n; j++) {
    const dsg_point *q = &r->archive[r->front[out->pos[j]]];
    rho[2 * j] = rho[2 * j + 1] = q->density_kg_m3;
    nu[2 * j] = 0.9 * q->viscosity_mm2_s, nu[2 * j + 1] = 1.1 * q->viscosity_mm2_s;
  }
  int status = dsg_evaluate_search_batch(ctx, pb, n_threads, 2 * out->n, rho, nu, pts);
  for (size_t j = 0; status == AB_OK && j < out->n; j++) out->lo[j] = pts[2 * j], out->hi[j] = pts[2 * j + 1];
  return status;
}

int dsg_study_shown_run(ab_ctx *ctx, const dsg_study *s, int n_threads, dsg_study_shown *out) {
  memset(out, 0, sizeof *out);
  int status = AB_OK;
  for (int i = 0; i < s->n && status == AB_OK; i++, out->n = i) {
    const dsg_study_front *f = &s->front[i];
    const dsg_search *r = &f->search;
    dsg_traces_run(ctx, &f->problem, r->archive, r->front, r->n_front, r->knee, &out->traces[i]);
    status = dsg_front_rows_run(ctx, r, &f->problem, n_threads, &out->rows[i]);
  }
  return status;
}

void dsg_study_shown_free(dsg_study_shown *out) {
  for (int i = 0; i < DSG_MAX_ACCELS; i++) dsg_traces_free(&out->traces[i]);
  out->n = 0;
}
